// The closed-form enclosures of l_p fields (src/fields/field.hpp): patches on boxes, patches
// on side segments and point values of (x - a)^p + (y - b)^p, held against the exact
// Bernstein coefficients (certify/exact/rational_patch.hpp, FLINT rationals) and exact
// values, on boxes from side 4 down to side 2^-30, far from the site, around it and on it,
// for p = 4, 6, 8 and sites given as doubles or as decimals that no double equals. For
// double sites the radius must also be the box's own: within 2^-44 of the patch's largest
// coefficient there (the split route kept the root box's: 1e-11 for l_8 on [-2, 2]^2).
#include "certify/exact/rational_patch.hpp"
#include "src/fields/field.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

using namespace algvor;

namespace {

bool within(const Rational& exact, double c, double rad) {
    const Rational d = exact - Rational::from_double(c);
    const Rational r = Rational::from_double(rad);
    return !(r < d) && !(d < Rational(0) - r);
}

double max_abs(const Patch& p) {
    double m = 0;
    for (double v : p.c)
        m = std::max(m, std::fabs(v));
    return m;
}

// A random box of side 4 * 2^-k (k in 0..30) whose lower corner is dyadic, near (sx, sy)
// or anywhere in [-2, 2]^2.
Box random_box(std::mt19937_64& rng, double sx, double sy) {
    std::uniform_real_distribution<double> u(-1, 1);
    const int k = int(rng() % 31);
    const double w = std::ldexp(4.0, -k);
    const bool near = rng() % 2 == 0;
    Box b{2, {0, 0, 0}, {0, 0, 0}};
    for (int a = 0; a < 2; ++a) {
        const double centre = near ? (a == 0 ? sx : sy) + 2 * w * u(rng) : 2 * u(rng);
        const double lo = std::ldexp(std::floor(std::ldexp(centre, 40)), -40); // dyadic
        b.lo[std::size_t(a)] = lo - 0.5 * w;
        b.hi[std::size_t(a)] = lo + 0.5 * w;
    }
    return b;
}

} // namespace

TEST_CASE("l_p patches, segment patches and values in closed form enclose the exact ones",
          "[src][fields][lp]") {
    std::mt19937_64 rng(20261218);
    std::uniform_real_distribution<double> u(-2, 2);
    for (int p : {4, 6, 8})
        for (int s = 0; s < 6; ++s) {
            // Even s: the site is a pair of doubles; odd: decimals with 20 digits (not doubles).
            const double sx = u(rng), sy = u(rng);
            char px[64], py[64];
            std::snprintf(px, sizeof px, s % 2 ? "\"%.20f\"" : "%.17g", sx);
            std::snprintf(py, sizeof py, s % 2 ? "\"%.20f\"" : "%.17g", sy);
            const std::string json = std::string("{\"domain\": [-2, 2, -2, 2], \"sites\": [") +
                                     "{\"type\": \"lp\", \"p\": [" + px + ", " + py +
                                     "], \"exponent\": " + std::to_string(p) + "}]}";
            INFO("scene " << json);
            const Scene scene = parse_scene(json);
            const FieldSet fs = make_fields(scene, false);
            const Field& f = *fs.fields[0];
            CHECK(f.fresh_patches());
            for (int t = 0; t < 40; ++t) {
                const Box box = random_box(rng, sx, sy);
                INFO("box [" << box.lo[0] << ", " << box.hi[0] << "] x [" << box.lo[1] << ", "
                             << box.hi[1] << "]");
                const Patch q = f.on_box(box);
                const RationalPatch e = exact_from_power(f.exact(), box);
                REQUIRE(q.deg == e.deg);
                for (std::size_t k = 0; k < q.c.size(); ++k)
                    CHECK(within(e.c[k], q.c[k], q.rad));
                // The box's own size, not the root's (for double sites: a decimal one is known
                // to an ulp only, which is relatively large on tiny boxes around it).
                if (s % 2 == 0)
                    CHECK(q.rad <= 0x1p-44 * max_abs(q));
                Patch r = f.on_box(Box{2, {-2, -2, 0}, {2, 2, 0}}); // storage of another box
                f.on_box_into(box, r);
                REQUIRE(r.c.size() == q.c.size());
                for (std::size_t k = 0; k < q.c.size(); ++k)
                    CHECK(r.c[k] == q.c[k]);
                CHECK(r.rad == q.rad);
                // The bottom side (y = lo) and the left side (x = lo) as segments.
                for (int fixed = 0; fixed < 2; ++fixed) {
                    const double c = box.lo[std::size_t(fixed)];
                    const int free = 1 - fixed;
                    const Patch g = f.on_segment(fixed, c, box.lo[std::size_t(free)],
                                                 box.hi[std::size_t(free)]);
                    Box line = box;
                    line.hi[std::size_t(fixed)] = c;
                    const RationalPatch el = exact_from_power(f.exact(), line);
                    REQUIRE(g.deg[0] == p);
                    for (int j = 0; j <= p; ++j)
                        CHECK(within(fixed == 0 ? el.at(0, j) : el.at(j, 0), g.c[std::size_t(j)],
                                     g.rad));
                }
                // Values at the box's centre and corners.
                for (double tx : {0.0, 0.5, 1.0})
                    for (double ty : {0.0, 0.5, 1.0}) {
                        const double x = box.lo[0] + tx * box.width(0),
                                     y = box.lo[1] + ty * box.width(1);
                        const Rational pt[2] = {Rational::from_double(x), Rational::from_double(y)};
                        const Rational v = f.exact().evaluate(pt);
                        const Interval iv = f.value(x, y);
                        CHECK(!(v < Rational::from_double(iv.lo)));
                        CHECK(!(Rational::from_double(iv.hi) < v));
                    }
                // The gradient enclosure holds the exact partial derivatives at the centre.
                const BoxEnclosure be = f.enclose(box);
                const double cx = 0.5 * (box.lo[0] + box.hi[0]), cy = 0.5 * (box.lo[1] + box.hi[1]);
                const Rational c[2] = {Rational::from_double(cx), Rational::from_double(cy)};
                const Grid<Rational> dense = f.exact().dense();
                for (int a = 0; a < 2; ++a) {
                    Rational d(0);
                    for (int j = 0; j <= dense.deg[1]; ++j)
                        for (int i = 0; i <= dense.deg[0]; ++i) {
                            const int ei = a == 0 ? i - 1 : i, ej = a == 1 ? j - 1 : j;
                            if (ei < 0 || ej < 0 || dense.at(i, j) == Rational(0))
                                continue;
                            Rational term = dense.at(i, j) * Rational(a == 0 ? i : j);
                            for (int k = 0; k < ei; ++k)
                                term = term * c[0];
                            for (int k = 0; k < ej; ++k)
                                term = term * c[1];
                            d = d + term;
                        }
                    const Interval& g = be.gradient[std::size_t(a)];
                    CHECK(!(d < Rational::from_double(g.lo)));
                    CHECK(!(Rational::from_double(g.hi) < d));
                }
            }
        }
}

TEST_CASE("points and other polynomials keep their patches", "[src][fields][lp]") {
    const Scene scene = parse_scene(
        "{\"domain\": [-2, 2, -2, 2], \"sites\": [{\"type\": \"point\", \"p\": [0.5, 0.25]}, "
        "{\"type\": \"lp\", \"p\": [0.5, 0.25], \"exponent\": 2}, "
        "{\"type\": \"polynomial\", \"f\": \"(x - 0.5)^4 + 2*(y - 0.25)^4\"}]}");
    const FieldSet fs = make_fields(scene, false);
    for (const auto& f : fs.fields)
        CHECK_FALSE(f->fresh_patches());
}

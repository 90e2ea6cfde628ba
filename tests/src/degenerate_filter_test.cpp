// The double filter of mesh_linear_leaf's exact test "q strictly inside the segment (u, v)"
// (src/mesh/degenerate.hpp, exact_filter): an enclosure holds its exact point, and no point
// strictly inside a segment is rejected, on random rational segments (dyadic and not, any
// direction, axis-parallel, a few ulps long, large and tiny magnitudes) against the exact
// construction q = u + t (v - u), 0 < t < 1. Points well outside the segment's box are
// rejected (the filter filters). Seeded by Catch's --rng-seed; failures print the inputs.
#include "src/mesh/degenerate.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

using namespace algvor;
using exact_filter::enclose;
using exact_filter::Enclosure;
using exact_filter::may_be_between;

namespace {

using Rng = std::mt19937_64;

Rng make_rng(std::uint64_t salt) {
    return Rng(std::uint64_t(Catch::rngSeed()) * 0x9E3779B97F4A7C15ull ^ salt);
}

long uniform(Rng& rng, long lo, long hi) {
    return lo + long(rng() % std::uint64_t(hi - lo + 1));
}

// A random rational of about `scale`: p / q with q a power of two or a small odd number.
Rational random_rational(Rng& rng, double scale) {
    static const unsigned long dens[] = {1, 2, 3, 7, 16, 1024, 3 * 1024, 1u << 30, 999983};
    const unsigned long q = dens[uniform(rng, 0, 8)];
    const long p = uniform(rng, -(1L << 40), 1L << 40);
    return Rational(p, q) * Rational::from_double(scale * 0x1p-40);
}

struct QP {
    Rational x, y;
};

std::string show(const QP& u, const QP& v, const Rational& t) {
    return "u = (" + u.x.str() + ", " + u.y.str() + "), v = (" + v.x.str() + ", " + v.y.str() +
           "), t = " + t.str();
}

bool holds(const Enclosure& e, const QP& p) {
    return Rational::from_double(e.x0) <= p.x && p.x <= Rational::from_double(e.x1) &&
           Rational::from_double(e.y0) <= p.y && p.y <= Rational::from_double(e.y1);
}

QP along(const QP& u, const QP& v, const Rational& t) {
    return {u.x + t * (v.x - u.x), u.y + t * (v.y - u.y)};
}

// Every point strictly inside (u, v) passes, at a few t; the enclosures hold their points.
void check_inside(const QP& u, const QP& v, Rng& rng) {
    const Enclosure eu = enclose(u.x, u.y), ev = enclose(v.x, v.y);
    for (int k = 0; k < 8; ++k) {
        const long den = uniform(rng, 2, 1L << 20);
        const Rational t = k == 0 ? Rational(1, 2) : Rational(uniform(rng, 1, den - 1), den);
        const QP q = along(u, v, t);
        const Enclosure eq = enclose(q.x, q.y);
        INFO(show(u, v, t));
        REQUIRE(holds(eu, u));
        REQUIRE(holds(eq, q));
        REQUIRE(may_be_between(eu, ev, eq));
    }
}

} // namespace

TEST_CASE("exact_filter: no point strictly inside a segment is rejected", "[degenerate]") {
    Rng rng = make_rng(0xde9e);
    for (const double scale : {1.0, 1e-3, 1e6, 1e-200, 1e200}) {
        for (int i = 0; i < 300; ++i) {
            const QP u{random_rational(rng, scale), random_rational(rng, scale)};
            const QP v{random_rational(rng, scale), random_rational(rng, scale)};
            check_inside(u, v, rng);
            // Axis-parallel: a side of a box (x or y shared exactly).
            check_inside(u, {u.x, v.y}, rng);
            check_inside(u, {v.x, u.y}, rng);
            // A few ulps long, in any direction: the enclosures overlap.
            constexpr double inf = INFINITY;
            const double ux = u.x.to_double_down(), uy = u.y.to_double_down();
            const Rational dx = u.x - Rational::from_double(ux); // in [0, 1 ulp)
            const QP w{Rational::from_double(std::nextafter(ux, inf)) + dx / Rational(3),
                       Rational::from_double(std::nextafter(uy, -inf))};
            check_inside(u, w, rng);
        }
    }
}

TEST_CASE("exact_filter: points well outside the segment's box are rejected", "[degenerate]") {
    Rng rng = make_rng(0xde9f);
    int rejected = 0, cases = 0;
    for (int i = 0; i < 500; ++i) {
        const QP u{random_rational(rng, 1.0), random_rational(rng, 1.0)};
        const QP v{random_rational(rng, 1.0), random_rational(rng, 1.0)};
        // Beyond either end by the segment's length: outside its box unless it is tiny.
        if ((v.x - u.x) * (v.x - u.x) + (v.y - u.y) * (v.y - u.y) < Rational(1, 1 << 20))
            continue;
        const Enclosure eu = enclose(u.x, u.y), ev = enclose(v.x, v.y);
        for (const Rational& t : {Rational(-1), Rational(2)}) {
            const QP q = along(u, v, t);
            INFO(show(u, v, t));
            ++cases;
            if (!may_be_between(eu, ev, enclose(q.x, q.y)))
                ++rejected;
        }
    }
    REQUIRE(cases > 800);
    CHECK(rejected == cases);
}

// Tests of the verifier's oracle for implicit sites (src/io/verify.hpp: site_distance,
// true_argmin), against answers computed here without it:
// - circles: |q - c| - r checked exactly in Q at dyadic points (the enclosure's ends squared);
// - ellipses and a support curve with harmonics: the minimum of |q - P(s)| over 20000 points
//   of the curve's own parametrization, refined by golden-section search in long double,
//   signed by whether q lies inside (the ellipse's equation; the winding of the sampled
//   support curve);
// - a support function [r, 0, 0] is the circle of radius r;
// - `implicit` g: the smallest root z >= 0 of cones and of z^2 - |q|^2, in closed form, with
//   an exact zero root and points without any root z >= 0; and an ellipse's own offset
//   equation g as an implicit site, which must agree with the parametric maximum outside it;
// - true_argmin over random mixed scenes (ellipses, circles, points) against the argmin of the
//   distances computed here, wherever the two least differ by more than 1e-9: this holds the
//   quadtree's pruning to its claim (a site pruned wrongly would show as a wrong argmin).
#include "src/io/verify.hpp"
#include "src/scene/random.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace algvor;

namespace {

Scene scene_of(const std::string& sites) {
    return parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [)" + sites + "]}");
}

using LD = long double;

/// Minimum over s of |q - P(s)| for a closed curve P, n samples then golden-section search
/// around the best few (long double: the error is far below the 1e-12 the tests allow).
template <class P> LD curve_distance(const P& point, LD qx, LD qy, int n = 20000) {
    const LD two_pi = 6.283185307179586476925286766559L;
    auto dist = [&](LD s) {
        LD x, y;
        point(s, x, y);
        return std::hypot(qx - x, qy - y);
    };
    std::vector<std::pair<LD, LD>> samples;
    samples.reserve(n);
    for (int i = 0; i < n; ++i)
        samples.push_back({dist(two_pi * i / n), two_pi * i / n});
    std::partial_sort(samples.begin(), samples.begin() + 6, samples.end());
    LD best = samples[0].first;
    const LD phi = (std::sqrt(5.0L) - 1) / 2;
    for (int k = 0; k < 6; ++k) {
        LD a = samples[std::size_t(k)].second - two_pi / n, b = a + 2 * two_pi / n;
        LD c = b - phi * (b - a), d = a + phi * (b - a);
        LD fc = dist(c), fd = dist(d);
        for (int it = 0; it < 120; ++it) {
            if (fc < fd) {
                b = d, d = c, fd = fc;
                c = b - phi * (b - a);
                fc = dist(c);
            } else {
                a = c, c = d, fc = fd;
                d = a + phi * (b - a);
                fd = dist(d);
            }
        }
        best = std::min({best, fc, fd});
    }
    return best;
}

struct Ellipse {
    LD cx, cy, a, b, angle;
    void point(LD s, LD& x, LD& y) const {
        const LD u = a * std::cos(s), v = b * std::sin(s);
        x = cx + u * std::cos(angle) - v * std::sin(angle);
        y = cy + u * std::sin(angle) + v * std::cos(angle);
    }
    bool inside(LD qx, LD qy) const {
        const LD dx = qx - cx, dy = qy - cy;
        const LD u = dx * std::cos(angle) + dy * std::sin(angle);
        const LD v = -dx * std::sin(angle) + dy * std::cos(angle);
        return (u / a) * (u / a) + (v / b) * (v / b) < 1;
    }
    LD signed_distance(LD qx, LD qy, int n = 20000) const {
        const LD d = curve_distance([&](LD s, LD& x, LD& y) { point(s, x, y); }, qx, qy, n);
        return inside(qx, qy) ? -d : d;
    }
    std::string json() const {
        std::ostringstream o;
        o.precision(17);
        o << R"({"type": "ellipse", "c": [)" << double(cx) << ", " << double(cy) << R"(], "a": )"
          << double(a) << R"(, "b": )" << double(b) << R"(, "angle": )" << double(angle) << "}";
        return o.str();
    }
};

/// The support curve's point for direction t: c + h n + h' n' (the envelope of its lines).
struct Support {
    LD cx, cy;
    std::vector<LD> f;
    void point(LD t, LD& x, LD& y) const {
        LD h = f[0], h1 = 0;
        for (std::size_t k = 1; 2 * k < f.size() + 1; ++k) {
            const LD kk = LD(k);
            h += f[2 * k - 1] * std::cos(kk * t) + f[2 * k] * std::sin(kk * t);
            h1 += kk * (-f[2 * k - 1] * std::sin(kk * t) + f[2 * k] * std::cos(kk * t));
        }
        x = cx + h * std::cos(t) - h1 * std::sin(t);
        y = cy + h * std::sin(t) + h1 * std::cos(t);
    }
    /// Winding number of the sampled curve about q (the curve is convex and simple).
    bool inside(LD qx, LD qy) const {
        const int n = 4000;
        LD total = 0, px, py;
        point(0, px, py);
        for (int i = 1; i <= n; ++i) {
            LD x, y;
            point(6.283185307179586476925286766559L * i / n, x, y);
            total += std::atan2((px - qx) * (y - qy) - (py - qy) * (x - qx),
                                (px - qx) * (x - qx) + (py - qy) * (y - qy));
            px = x, py = y;
        }
        return std::fabs(total) > 3;
    }
    LD signed_distance(LD qx, LD qy) const {
        const LD d = curve_distance([&](LD s, LD& x, LD& y) { point(s, x, y); }, qx, qy);
        return inside(qx, qy) ? -d : d;
    }
};

/// Checks that the 128-bit enclosure holds `truth` to within tol and is itself tight.
void check_near(const Interval& e, LD truth, double tol) {
    INFO("enclosure [" << e.lo << ", " << e.hi << "], independent value " << double(truth));
    CHECK(LD(e.lo) - tol <= truth);
    CHECK(truth <= LD(e.hi) + tol);
    CHECK(e.hi - e.lo <= 1e-14 * (1 + std::fabs(e.hi)));
}

} // namespace

TEST_CASE("oracle: circle distances are exact closed forms at dyadic points", "[verify]") {
    const Scene s = scene_of(R"({"type": "circle", "c": ["1/3", "-2/7"], "r": "1/5"},
                                {"type": "circle", "c": [0.5, 0.25], "r": 0})");
    const Rational cx[2] = {Rational(1, 3), Rational::from_double(0.5)};
    const Rational cy[2] = {Rational(-2, 7), Rational::from_double(0.25)};
    const Rational r[2] = {Rational(1, 5), Rational(0)};
    int checked = 0;
    for (int i = -16; i <= 16; i += 3)
        for (int j = -16; j <= 16; j += 5)
            for (int k = 0; k < 2; ++k) {
                const double x = i / 8.0, y = j / 8.0;
                const Interval e = site_distance(s.sites[std::size_t(k)], x, y);
                // d = sqrt(s2) - r: check (lo + r)^2 <= s2 <= (hi + r)^2 exactly in Q
                Rational dx, dy, s2, t;
                fmpq_sub(dx.get(), Rational::from_double(x).get(), cx[k].get());
                fmpq_sub(dy.get(), Rational::from_double(y).get(), cy[k].get());
                fmpq_mul(s2.get(), dx.get(), dx.get());
                fmpq_addmul(s2.get(), dy.get(), dy.get());
                INFO("site " << k << " at (" << x << ", " << y << "): [" << e.lo << ", " << e.hi
                             << "]");
                Rational lo = Rational::from_double(e.lo), hi = Rational::from_double(e.hi);
                fmpq_add(lo.get(), lo.get(), r[k].get());
                fmpq_add(hi.get(), hi.get(), r[k].get());
                CHECK(hi.sign() >= 0);
                fmpq_mul(t.get(), hi.get(), hi.get());
                CHECK(s2 <= t);
                if (lo.sign() > 0) {
                    fmpq_mul(t.get(), lo.get(), lo.get());
                    CHECK(t <= s2);
                }
                CHECK(e.hi - e.lo <= 1e-15);
                ++checked;
            }
    CHECK(checked == 2 * 11 * 7);
}

TEST_CASE("oracle: ellipse distances against a brute-force parametrization", "[verify]") {
    const std::vector<Ellipse> ellipses = {
        {0.25L, -0.5L, 0.6L, 0.2L, 0},    // axis-aligned, elongated
        {-0.3L, 0.4L, 0.5L, 0.45L, 0.7L}, // nearly round, rotated
        {0.1L, 0.2L, 0.8L, 0.16L, 2.5L},  // ratio 0.2, rotated past pi/2
    };
    std::mt19937_64 rng(Catch::rngSeed());
    std::uniform_real_distribution<double> U(-1.5, 1.5);
    for (const Ellipse& el : ellipses) {
        const Scene s = scene_of(el.json());
        int inside = 0, outside = 0;
        // the centre, points on the axes (the medial axis inside) and random points
        std::vector<std::array<double, 2>> pts = {{double(el.cx), double(el.cy)}};
        for (int i = 0; i < 40; ++i)
            pts.push_back({U(rng), U(rng)});
        for (int i = 0; i < 20; ++i) { // near the curve, both sides
            const double sgn = i % 2 ? 1.02 : 0.97;
            LD x, y;
            el.point(0.31L * i, x, y);
            pts.push_back({double(el.cx + (x - el.cx) * sgn), double(el.cy + (y - el.cy) * sgn)});
        }
        for (const auto& p : pts) {
            const LD truth = el.signed_distance(p[0], p[1]);
            (truth < 0 ? inside : outside)++;
            INFO("ellipse " << el.json() << " at (" << p[0] << ", " << p[1] << ")");
            check_near(site_distance(s.sites[0], p[0], p[1]), truth, 1e-12);
        }
        CHECK(inside >= 10);
        CHECK(outside >= 10);
    }
}

TEST_CASE("oracle: a support curve against its parametrization; [r, 0, 0] is a circle",
          "[verify]") {
    const Support sup{0.2L, -0.1L, {0.3L, 0, 0, 0.05L, 0.02L}};
    const Scene s = scene_of(
        R"({"type": "support", "c": [0.2, -0.1], "fourier": [0.3, 0, 0, 0.05, 0.02]},
           {"type": "support", "c": ["1/3", "1/5"], "fourier": ["3/8", 0, 0]},
           {"type": "circle", "c": ["1/3", "1/5"], "r": "3/8"})");
    std::mt19937_64 rng(Catch::rngSeed() + 1);
    std::uniform_real_distribution<double> U(-1, 1);
    int inside = 0;
    for (int i = 0; i < 50; ++i) {
        const double x = i < 10 ? 0.2 + 0.03 * i : U(rng), y = i < 10 ? -0.1 : U(rng);
        const LD truth = sup.signed_distance(x, y);
        inside += truth < 0;
        INFO("support at (" << x << ", " << y << ")");
        check_near(site_distance(s.sites[0], x, y), truth, 1e-12);
        // the round support curve and the circle: both enclosures tight, and overlapping
        const Interval a = site_distance(s.sites[1], x, y), b = site_distance(s.sites[2], x, y);
        CHECK(a.lo <= b.hi);
        CHECK(b.lo <= a.hi);
        CHECK(a.hi - a.lo <= 1e-15);
    }
    CHECK(inside >= 10);
    // at the centre of the round curve every direction is a maximum: d = -r exactly
    const Interval c = site_distance(s.sites[1], 1.0 / 3, 0.2);
    CHECK(c.lo <= -0.375 + 1e-15);
    CHECK(c.hi >= -0.375 - 1e-15);
}

// One coefficient only (no harmonic at all) is a circle too; the oracle once sampled zero
// directions for it and crashed (QA: {"fourier": [0.5]} beside another support site).
TEST_CASE("oracle: a support function with its constant term only is a circle", "[verify]") {
    const Scene s = scene_of(
        R"({"type": "support", "c": ["1/3", "1/5"], "fourier": ["3/8"]},
           {"type": "circle", "c": ["1/3", "1/5"], "r": "3/8"})");
    std::mt19937_64 rng(Catch::rngSeed() + 3);
    std::uniform_real_distribution<double> U(-2, 2);
    for (int i = 0; i < 50; ++i) {
        const double x = U(rng), y = U(rng);
        INFO("at (" << x << ", " << y << ")");
        const Interval a = site_distance(s.sites[0], x, y), b = site_distance(s.sites[1], x, y);
        CHECK(a.lo <= b.hi);
        CHECK(b.lo <= a.hi);
        CHECK(a.hi - a.lo <= 1e-14);
    }
}

TEST_CASE("oracle: implicit sites are the smallest root z >= 0 of g", "[verify]") {
    const Scene s = scene_of(R"~({"type": "implicit", "g": "(x-0.2)^2 + (y-0.1)^2 - (z+0.05)^2"},
                                {"type": "implicit", "g": "z^2 - x^2 - y^2"},
                                {"type": "implicit", "g": "(z - 1)*(z + 2)*(z - x^2 - 3)"})~");
    // the cone: |q - c| - 0.05 outside the circle, no root z >= 0 inside
    for (double x : {-1.0, 0.21, 0.5, 1.75})
        for (double y : {-0.5, 0.1, 0.125}) {
            const LD d = std::hypot(LD(x) - 0.2L, LD(y) - 0.1L) - 0.05L;
            const Interval e = site_distance(s.sites[0], x, y);
            INFO("cone at (" << x << ", " << y << ") [" << e.lo << ", " << e.hi << "]");
            if (d > 1e-9)
                check_near(e, d, 1e-15);
            else if (d < -1e-9)
                CHECK(std::isinf(e.lo));
        }
    // z^2 = |q|^2: the root |q| (exact at (3/4, 1): 5/4), 0 at the origin exactly
    Interval e = site_distance(s.sites[1], 0.75, 1.0, true);
    CHECK(e.lo <= 1.25);
    CHECK(e.hi >= 1.25);
    CHECK(e.hi - e.lo <= 1e-15);
    e = site_distance(s.sites[1], 0.0, 0.0);
    CHECK(e.lo == 0);
    CHECK(e.hi == 0);
    // roots 1, -2 and x^2 + 3: the smallest non-negative one is 1 everywhere
    e = site_distance(s.sites[2], 0.3, -1.7);
    CHECK(e.lo <= 1);
    CHECK(e.hi >= 1);
    CHECK(e.hi - e.lo <= 1e-15);
}

TEST_CASE("oracle: true_argmin on mixed scenes of ellipses, circles and points", "[verify]") {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
        // random ellipses and circles (src/scene/random.hpp), plus points
        const std::string el = random_scene_json("ellipse", 24, seed, {-2, 2, -2, 2});
        const std::string ci = random_scene_json("circle", 12, seed + 10, {-2, 2, -2, 2});
        auto sites_of = [](const std::string& json) {
            const auto a = json.find('[', json.find("\"sites\"")), b = json.rfind(']');
            return json.substr(a + 1, b - a - 1);
        };
        const Scene s = scene_of(sites_of(el) + "," + sites_of(ci) +
                                 R"(, {"type": "point", "p": [0.1, 0.3]},
                                      {"type": "point", "p": [-1.2, 0.9]})");
        // the test's own distances: ellipses by the brute force above (1000 samples: the
        // golden-section search does the rest), circles and points in closed form
        // dist[k](x, y, band): the distance, or (band) a lower and upper bound of it
        // (|q - c| - a <= d <= |q - c| - b for an ellipse: it contains the disk of radius b
        // and lies in that of radius a), so that the brute force runs only where needed
        struct Dist {
            std::function<LD(LD, LD)> exact;
            std::function<std::pair<LD, LD>(LD, LD)> band;
        };
        std::vector<Dist> dist;
        for (const Site& site : s.sites) {
            const ImplicitSite* im = site.implicit.get();
            if (site.type == SiteType::ellipse) {
                // the scene's exact rotation (rc, rs): angle = atan2(rs, rc)
                const LD angle =
                    std::atan2(LD(im->rs.to_double_down()), LD(im->rc.to_double_down()));
                const Ellipse e{im->cx.to_double_down(), im->cy.to_double_down(),
                                im->a.to_double_down(), im->b.to_double_down(), angle};
                dist.push_back({[e](LD x, LD y) { return e.signed_distance(x, y, 1000); },
                                [e](LD x, LD y) {
                                    const LD r = std::hypot(x - e.cx, y - e.cy);
                                    return std::pair<LD, LD>{r - e.a - 1e-12L, r - e.b + 1e-12L};
                                }});
            } else if (site.type == SiteType::circle) {
                const LD cx = im->cx.to_double_down(), cy = im->cy.to_double_down(),
                         r = im->r.to_double_down();
                auto d = [=](LD x, LD y) { return std::hypot(x - cx, y - cy) - r; };
                dist.push_back({d, [d](LD x, LD y) {
                                    return std::pair<LD, LD>{d(x, y), d(x, y)};
                                }});
            } else {
                const std::array<double, 2> p = *site.location;
                auto d = [p](LD x, LD y) {
                    return (x - p[0]) * (x - p[0]) + (y - p[1]) * (y - p[1]);
                };
                dist.push_back({d, [d](LD x, LD y) {
                                    return std::pair<LD, LD>{d(x, y), d(x, y)};
                                }});
            }
        }
        std::mt19937_64 rng(Catch::rngSeed() + seed);
        std::uniform_real_distribution<double> U(-2, 2);
        std::vector<Point2> pts;
        for (int i = 0; i < 400; ++i)
            pts.push_back({U(rng), U(rng)});
        const std::vector<int> got = true_argmin(s, pts);
        int compared = 0;
        for (std::size_t i = 0; i < pts.size(); ++i) {
            LD best = INFINITY, second = INFINITY, least_hi = INFINITY;
            int arg = -1;
            std::vector<std::pair<LD, LD>> bands;
            for (const Dist& d : dist) {
                bands.push_back(d.band(pts[i][0], pts[i][1]));
                least_hi = std::min(least_hi, bands.back().second);
            }
            for (std::size_t k = 0; k < dist.size(); ++k) {
                if (bands[k].first > least_hi) { // not the least: its band's floor stands in
                    second = std::min(second, bands[k].first); // for it as a second (safe)
                    continue;
                }
                const LD d = dist[k].exact(pts[i][0], pts[i][1]);
                if (d < best)
                    second = best, best = d, arg = int(k);
                else if (d < second)
                    second = d;
            }
            if (second - best < 1e-9)
                continue;
            INFO("seed " << seed << " at (" << pts[i][0] << ", " << pts[i][1] << ")");
            CHECK(got[i] == arg);
            ++compared;
        }
        CHECK(compared >= 380);
    }
}

TEST_CASE("oracle: an ellipse's own g, as an implicit site, agrees outside the ellipse",
          "[verify]") {
    // Outside a convex curve the distance is the least distance to a normal foot, and every
    // such distance is a root of the offset equation g: so the smallest root z >= 0 of g is
    // the distance there. Two unrelated computations (a root of the resultant; the maximum
    // over the parametrization) must give the same number.
    const Scene s = scene_of(R"({"type": "ellipse", "c": [0.1, 0.2], "a": 0.5, "b": 0.25,
                                 "angle": 0.5})");
    const Scene t =
        scene_of(R"({"type": "implicit", "g": ")" + s.sites[0].implicit->g.str() + R"("})");
    const Ellipse el{0.1L, 0.2L, 0.5L, 0.25L, 0.5L};
    int outside = 0;
    for (int i = 0; i < 12; ++i) {
        const double x = -1.5 + 0.27 * i, y = 1.2 - 0.23 * i;
        if (el.inside(x, y))
            continue;
        ++outside;
        const Interval a = site_distance(s.sites[0], x, y), b = site_distance(t.sites[0], x, y);
        INFO("at (" << x << ", " << y << "): parametric [" << a.lo << ", " << a.hi
                    << "], root of g [" << b.lo << ", " << b.hi << "]");
        CHECK(a.lo <= b.hi);
        CHECK(b.lo <= a.hi);
        CHECK(b.hi - b.lo <= 1e-14);
    }
    CHECK(outside >= 10);
}

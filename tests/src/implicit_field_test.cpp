// Tests of src/fields/implicit: value, range and gradient enclosures of implicit fields held
// against independent numbers: the closed form for circles (checked exactly in Q), and a
// numeric point-to-curve distance for ellipses and support curves, computed here by root
// finding on the curve's parametrization (nearest point), signed by the side of the normal.
#include "src/fields/implicit.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

using namespace algvor;

namespace {

Scene scene_of(const std::string& site) {
    return parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [)" + site + "]}");
}

/// A parametrized closed curve: point and derivatives at t.
struct Curve {
    std::function<void(double, double*, double*, double*)> eval; // P, P', P''
};

/// Signed distance from q to the convex curve: minimise |q - P(t)|^2 by sampling 4096 values
/// of t and Newton on d/dt |q - P|^2 / 2 = (P - q) . P' from the best few; the sign is that of
/// (q - P) . (outward normal), the normal being P' turned clockwise (the curves here run
/// counter-clockwise).
double numeric_distance(const Curve& c, double qx, double qy) {
    const int n = 4096;
    std::vector<std::pair<double, double>> best;
    for (int i = 0; i < n; ++i) {
        const double t = 2 * M_PI * i / n;
        double P[2], D[2], D2[2];
        c.eval(t, P, D, D2);
        best.emplace_back(std::hypot(qx - P[0], qy - P[1]), t);
    }
    std::sort(best.begin(), best.end());
    double dmin = INFINITY, sign = 1;
    for (int k = 0; k < 8; ++k) {
        double t = best[std::size_t(k)].second;
        for (int it = 0; it < 60; ++it) {
            double P[2], D[2], D2[2];
            c.eval(t, P, D, D2);
            const double f = (P[0] - qx) * D[0] + (P[1] - qy) * D[1];
            const double df = D[0] * D[0] + D[1] * D[1] + (P[0] - qx) * D2[0] + (P[1] - qy) * D2[1];
            if (df <= 0)
                break;
            const double step = f / df;
            t -= std::clamp(step, -0.01, 0.01);
            if (std::fabs(step) < 1e-16)
                break;
        }
        double P[2], D[2], D2[2];
        c.eval(t, P, D, D2);
        const double d = std::hypot(qx - P[0], qy - P[1]);
        if (d < dmin) {
            dmin = d;
            sign = ((qx - P[0]) * D[1] - (qy - P[1]) * D[0]) >= 0 ? 1 : -1;
        }
    }
    return sign * dmin;
}

Curve ellipse_curve(double cx, double cy, double a, double b, double angle) {
    const double C = std::cos(angle), S = std::sin(angle);
    return {[=](double t, double* P, double* D, double* D2) {
        const double x = a * std::cos(t), y = b * std::sin(t);
        const double dx = -a * std::sin(t), dy = b * std::cos(t);
        P[0] = cx + C * x - S * y, P[1] = cy + S * x + C * y;
        D[0] = C * dx - S * dy, D[1] = S * dx + C * dy;
        D2[0] = -(C * x - S * y), D2[1] = -(S * x + C * y);
    }};
}

/// P(t) = c + h n + h' n', P' = (h + h'') n', P'' = (h' + h''') n' - (h + h'') n.
Curve support_curve(double cx, double cy, std::vector<double> f) {
    return {[=](double t, double* P, double* D, double* D2) {
        double h = f[0], h1 = 0, h2 = 0, h3 = 0;
        for (std::size_t k = 1; 2 * k < f.size() + 1; ++k) {
            const double a = f[2 * k - 1], b = f[2 * k], kk = double(k);
            const double ck = std::cos(kk * t), sk = std::sin(kk * t);
            h += a * ck + b * sk;
            h1 += kk * (-a * sk + b * ck);
            h2 += -kk * kk * (a * ck + b * sk);
            h3 += kk * kk * kk * (a * sk - b * ck);
        }
        const double n[2] = {std::cos(t), std::sin(t)}, m[2] = {-std::sin(t), std::cos(t)};
        for (int i = 0; i < 2; ++i) {
            P[i] = (i ? cy : cx) + h * n[i] + h1 * m[i];
            D[i] = (h + h2) * m[i];
            D2[i] = (h1 + h3) * m[i] - (h + h2) * n[i];
        }
    }};
}

Box random_box(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1.9, 1.9), w(0.001, 0.3);
    const double x = u(rng), y = u(rng), s = w(rng);
    return Box{2, {x, y, 0}, {x + s, y + s, 0}};
}

} // namespace

TEST_CASE("implicit field: circle values enclose |q - c| - r, proved in Q", "[implicit]") {
    const Scene sc = scene_of(R"({"type": "circle", "c": [0.5, -0.25], "r": 0.3})");
    const ImplicitField f(sc.sites[0]);
    const Rational cx = Rational::from_double(0.5), cy = Rational::from_double(-0.25),
                   r = Rational::from_double(0.3);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-2, 2);
    for (int i = 0; i < 500; ++i) {
        const double x = u(rng), y = u(rng);
        const Interval v = f.value(x, y);
        INFO(x << ", " << y << ": [" << v.lo << ", " << v.hi << "]");
        CHECK(v.hi - v.lo < 1e-14);
        // (lo + r)^2 <= |q - c|^2 <= (hi + r)^2, exactly (lo + r >= 0 here since r < |q-c|
        // or the enclosure of a negative distance is still above -r).
        const Rational dx = Rational::from_double(x) - cx, dy = Rational::from_double(y) - cy;
        const Rational rho2 = dx * dx + dy * dy;
        const Rational lo = Rational::from_double(v.lo) + r, hi = Rational::from_double(v.hi) + r;
        CHECK(hi.sign() > 0);
        if (lo.sign() > 0)
            CHECK(lo * lo <= rho2);
        CHECK(rho2 <= hi * hi);
    }
    // Inside: negative, down to -r at the centre.
    CHECK(f.value(0.5, -0.25).contains(-0.3));
}

TEST_CASE("implicit field: ellipse and support values against a numeric distance", "[implicit]") {
    struct Case {
        std::string site;
        Curve curve;
    };
    const std::vector<Case> cases = {
        {R"({"type": "ellipse", "c": [-0.5, 0.2], "a": 0.3, "b": 0.1, "angle": 0.5})",
         ellipse_curve(-0.5, 0.2, 0.3, 0.1, 0.5)},
        {R"({"type": "ellipse", "c": [0.3, 0.1], "a": 1.2, "b": 0.7, "angle": -2.0})",
         ellipse_curve(0.3, 0.1, 1.2, 0.7, -2.0)},
        {R"({"type": "ellipse", "c": [0, 0], "a": 0.5, "b": 0.02})",
         ellipse_curve(0, 0, 0.5, 0.02, 0)},
        {R"({"type": "support", "c": [1.2, -1.2], "fourier": [0.3, 0.0, 0.0, 0.05, 0.02]})",
         support_curve(1.2, -1.2, {0.3, 0.0, 0.0, 0.05, 0.02})},
        {R"({"type": "support", "c": [0, 0.2], "fourier": [0.8, 0.1, -0.2, 0.05, 0.0, 0.0, 0.02]})",
         support_curve(0, 0.2, {0.8, 0.1, -0.2, 0.05, 0.0, 0.0, 0.02})},
    };
    std::mt19937_64 rng(5);
    for (const Case& c : cases) {
        INFO(c.site);
        const Scene sc = scene_of(c.site);
        const ImplicitField f(sc.sites[0]);
        const double cx = (*sc.sites[0].location)[0], cy = (*sc.sites[0].location)[1];
        std::uniform_real_distribution<double> near(-1.2, 1.2), far(-2, 2);
        int tight = 0;
        double worst = 0;
        for (int i = 0; i < 300; ++i) {
            // Half the points near the curve (inside and out), half anywhere in the domain.
            const double x = i % 2 ? cx + 0.5 * near(rng) : far(rng);
            const double y = i % 2 ? cy + 0.5 * near(rng) : far(rng);
            const Interval v = f.value(x, y);
            const double d = numeric_distance(c.curve, x, y);
            INFO(x << ", " << y << ": [" << v.lo << ", " << v.hi << "], numeric " << d);
            CHECK(v.lo <= d + 1e-9);
            CHECK(d - 1e-9 <= v.hi);
            CHECK(v.hi - v.lo < 1e-6);
            tight += v.hi - v.lo < 1e-10;
            worst = std::max(worst, v.hi - v.lo);
        }
        // One root isolated in the window: most values are tight far beyond the window.
        WARN("widest value enclosure " << worst << ", below 1e-10: " << tight << " of 300");
        CHECK(tight > 250);
    }
}

TEST_CASE("implicit field: Section 3.1 ranges and gradients enclose sampled values", "[implicit]") {
    const std::vector<std::string> sites = {
        R"({"type": "circle", "c": [0.5, -0.25], "r": 0.3})",
        R"({"type": "ellipse", "c": [-0.5, 0.2], "a": 0.3, "b": 0.1, "angle": 0.5})",
        R"({"type": "support", "c": [1.2, -1.2], "fourier": [0.3, 0.0, 0.0, 0.05, 0.02]})",
        R"({"type": "implicit", "g": "z^2 - (x^2 + y^2) - 1"})",
    };
    std::mt19937_64 rng(9);
    for (const std::string& site : sites) {
        INFO(site);
        const Scene sc = scene_of(site);
        const ImplicitField f(sc.sites[0]);
        int narrow = 0, with_gradient = 0, outside = 0;
        for (int b = 0; b < 60; ++b) {
            const Box box = random_box(rng);
            const Interval r = f.range(box);
            const auto grad = f.gradient(box);
            const Patch p = f.on_box(box);
            CHECK(min_bound(p) <= r.lo);
            CHECK(r.hi <= max_bound(p));
            // The segment enclosures along the box's left and bottom sides.
            const Patch left = f.on_segment(0, box.lo[0], box.lo[1], box.hi[1]);
            const Patch bottom = f.on_segment(1, box.lo[1], box.lo[0], box.hi[0]);
            for (int k = 0; k <= 8; ++k) {
                const double t = k / 8.0;
                const Interval vl = f.value(box.lo[0], box.lo[1] + t * box.width(1));
                const Interval vb = f.value(box.lo[0] + t * box.width(0), box.lo[1]);
                CHECK(min_bound(left) <= vl.lo);
                CHECK(vl.hi <= max_bound(left));
                CHECK(min_bound(bottom) <= vb.lo);
                CHECK(vb.hi <= max_bound(bottom));
            }
            std::uniform_real_distribution<double> ux(box.lo[0], box.hi[0]),
                uy(box.lo[1], box.hi[1]);
            double vmin = INFINITY, vmax = -INFINITY;
            for (int k = 0; k < 40; ++k) {
                const double x = ux(rng), y = uy(rng);
                const Interval v = f.value(x, y);
                CHECK(r.lo <= v.lo);
                CHECK(v.hi <= r.hi);
                vmin = std::min(vmin, v.lo);
                vmax = std::max(vmax, v.hi);
                // Central differences of the value, against the gradient enclosure.
                const double h = 1e-5;
                if (x - h < box.lo[0] || x + h > box.hi[0] || y - h < box.lo[1] ||
                    y + h > box.hi[1])
                    continue;
                const double gx = (f.value(x + h, y).mid() - f.value(x - h, y).mid()) / (2 * h);
                const double gy = (f.value(x, y + h).mid() - f.value(x, y - h).mid()) / (2 * h);
                CHECK(grad[0].lo <= gx + 1e-5);
                CHECK(gx - 1e-5 <= grad[0].hi);
                CHECK(grad[1].lo <= gy + 1e-5);
                CHECK(gy - 1e-5 <= grad[1].hi);
            }
            // The bound is not the trivial window: within a few box sides of the samples.
            narrow += r.hi - r.lo <= (vmax - vmin) + 4 * box.width(0);
            // On a box of side 0.002 (twice the default eps) outside the curve, where
            // the distance is smooth (inside, the medial axis is where it is not), the
            // gradient is known to within 0.5.
            const Box small{2, box.lo, {box.lo[0] + 0.002, box.lo[1] + 0.002, 0}};
            if (f.value(box.lo[0], box.lo[1]).lo > 0.02) {
                ++outside;
                const auto gs = f.gradient(small);
                with_gradient += gs[0].hi - gs[0].lo < 0.5 && gs[1].hi - gs[1].lo < 0.5;
            }
        }
        CHECK(narrow >= 50);
        CHECK(outside >= 30);
        CHECK(with_gradient == outside);
    }
}

TEST_CASE("implicit field: `implicit` takes the smallest root z >= 0", "[implicit]") {
    // The cone of a circle as `implicit`: |q - p| - r outside; inside both roots are negative,
    // so there is no root z >= 0 (distance +infinity).
    const Scene sc = scene_of(R"({"type": "implicit", "g": "(x-0.2)^2 + (y-0.1)^2 - (z+0.05)^2"})");
    const ImplicitField f(sc.sites[0]);
    const Interval v = f.value(1.2, 0.1);
    CHECK(v.contains(0.95));
    CHECK(v.hi - v.lo < 1e-9);
    CHECK(f.value(0.21, 0.1).lo == INFINITY);
    // z^2 - 3 z + 2 - x^2: roots (3 +- sqrt(1 + 4 x^2)) / 2; at x = 0.5 the smaller,
    // (3 - sqrt 2) / 2 >= 0; at x = 2 the smaller is negative, so the larger.
    const Scene s2 = scene_of(R"({"type": "implicit", "g": "z^2 - 3*z + 2 - x^2"})");
    const ImplicitField f2(s2.sites[0]);
    CHECK(f2.value(0.5, 0).contains((3 - std::sqrt(2.0)) / 2));
    CHECK(f2.value(0.5, 0).hi - f2.value(0.5, 0).lo < 1e-9);
    CHECK(f2.value(2, 0).contains((3 + std::sqrt(17.0)) / 2));
    // A root at z = 0 exactly: z (z - 1) - x at x = 0.
    const Scene s3 = scene_of(R"({"type": "implicit", "g": "z*(z-1) - x"})");
    const ImplicitField f3(s3.sites[0]);
    CHECK(f3.value(0, 0.5).contains(0));
    CHECK(f3.value(0, 0.5).hi < 1e-9);
}

TEST_CASE("implicit field: make_fields builds implicit fields beside explicit ones", "[implicit]") {
    const Scene sc = parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "point", "p": [0, 0]},
        {"type": "circle", "c": [1, 1], "r": 0.2},
        {"type": "point", "p": [1, 0]}]})");
    const FieldSet fs = make_fields(sc, true);
    REQUIRE(fs.fields.size() == 3);
    CHECK(!fs.subtracted_common); // never with implicit sites
    CHECK(dynamic_cast<const ImplicitField*>(fs.fields[1].get()) != nullptr);
    CHECK(dynamic_cast<const PolynomialField*>(fs.fields[0].get()) != nullptr);
    CHECK(fs.fields[1]->value(1, 2).contains(0.8));
    CHECK(fs.fields[1]->exact().nvars() == 3);
}

TEST_CASE("implicit field: extreme inputs give wide enclosures, not exceptions", "[implicit]") {
    const Scene e = scene_of(R"({"type": "ellipse", "c": [0, 0], "a": 0.3, "b": 0.1})");
    const ImplicitField fe(e.sites[0]);
    // Far beyond the domain: the distance is about |q| (1.4e200); the enclosure holds it.
    const Interval v = fe.value(1e200, 1e200);
    CHECK(v.lo <= 1.41421356e200);
    CHECK(v.hi >= 1.41421356e200);
    const Interval r = fe.range(Box{2, {1e200, 1e200, 0}, {1.0001e200, 1.0001e200, 0}});
    CHECK(r.lo <= v.lo);
    CHECK(r.hi >= v.hi);
    const auto g = fe.gradient(Box{2, {1e200, 1e200, 0}, {1.0001e200, 1.0001e200, 0}});
    CHECK(g[0].contains(std::sqrt(0.5)));
    // A circle whose cone overflows in doubles.
    const Scene c = scene_of(R"({"type": "circle", "c": [1e300, 0], "r": 1e300})");
    const ImplicitField fc(c.sites[0]);
    CHECK(fc.value(0, 0).contains(0));
    CHECK(fc.range(Box{2, {0, 0, 0}, {0.01, 0.01, 0}}).contains(0));
    // An implicit g of degree 48 in z (the root bound must not overflow; the enclosure is
    // valid but wide: degree 48 in doubles cannot resolve it, and no escalation exists yet).
    const Scene h = scene_of(R"({"type": "implicit", "g": "z^48 - x^48 - 1"})");
    const ImplicitField fh(h.sites[0]);
    const double truth = std::pow(std::pow(1.5, 48) + 1, 1.0 / 48);
    CHECK(fh.value(1.5, 0.2).contains(truth));
    CHECK(fh.range(Box{2, {1.5, 0.2, 0}, {1.51, 0.21, 0}}).contains(truth));
}

// Tests of certify/exact/implicitize: the offset equations vanish exactly (in Q) on offset
// points built from rational parameter values, not elsewhere, and have the documented
// degrees; the exact positivity test of trigonometric polynomials.
#include "certify/exact/implicitize.hpp"

#include <catch2/catch.hpp>
#include <flint/fmpq_mpoly.h>

#include <random>

using namespace algvor;

namespace {

Rational R(long p, unsigned long q = 1) {
    return Rational(p, q);
}

Rational value(const Polynomial& g, const Rational& x, const Rational& y, const Rational& z) {
    const Rational p[3] = {x, y, z};
    return g.evaluate(p);
}

/// g(x, y, z) for g even in z, at z^2 = z2 (z itself may be irrational).
Rational value_at_square(const Polynomial& g, const Rational& x, const Rational& y,
                         const Rational& z2) {
    const Grid<Rational> d = g.dense();
    Rational sum(0);
    for (int k = 0; k <= d.deg[2]; k += 2) { // the odd powers are zero (even_in_z)
        Rational zk(1), xi(1);
        for (int m = 0; m < k / 2; ++m)
            zk = zk * z2;
        for (int i = 0; i <= d.deg[0]; ++i, xi = xi * x) {
            Rational yj(1);
            for (int j = 0; j <= d.deg[1]; ++j, yj = yj * y)
                sum = sum + d.at(i, j, k) * xi * yj * zk;
        }
    }
    return sum;
}

bool even_in_z(const Polynomial& g) {
    const Grid<Rational> d = g.dense();
    for (int k = 1; k <= d.deg[2]; k += 2)
        for (int j = 0; j <= d.deg[1]; ++j)
            for (int i = 0; i <= d.deg[0]; ++i)
                if (d.at(i, j, k).sign() != 0)
                    return false;
    return true;
}

int total_degree(const Polynomial& g) {
    return int(fmpq_mpoly_total_degree_si(g.get(), g.ctx()));
}

/// Degree in x and y together (z not counted).
int xy_degree(const Polynomial& g) {
    const Grid<Rational> d = g.dense();
    int m = 0;
    for (int k = 0; k <= d.deg[2]; ++k)
        for (int j = 0; j <= d.deg[1]; ++j)
            for (int i = 0; i <= d.deg[0]; ++i)
                if (d.at(i, j, k).sign() != 0)
                    m = std::max(m, i + j);
    return m;
}

/// (cos kt, sin kt) for the rational point (c, s) of the unit circle, by complex powers.
std::pair<Rational, Rational> harmonic(const Rational& c, const Rational& s, int k) {
    Rational ck(1), sk(0);
    for (int m = 0; m < k; ++m) {
        const Rational nc = ck * c - sk * s, ns = sk * c + ck * s;
        ck = nc;
        sk = ns;
    }
    return {ck, sk};
}

} // namespace

TEST_CASE("implicitize: the circle's cone", "[implicitize]") {
    const Polynomial g = circle_offset(R(1, 2), R(-1, 3), R(1, 10));
    CHECK(g.degree(0) == 2);
    CHECK(g.degree(2) == 2);
    // q = c + (z + r) n for n = (3/5, 4/5) and z = 7/4: on the cone.
    const Rational z = R(7, 4), rr = z + R(1, 10);
    CHECK(value(g, R(1, 2) + rr * R(3, 5), R(-1, 3) + rr * R(4, 5), z).sign() == 0);
    CHECK(value(g, R(1, 2) + rr * R(3, 5), R(-1, 3) + rr * R(4, 5), z + R(1, 100)).sign() != 0);
    CHECK_THROWS_AS(circle_offset(R(0), R(0), R(-1)), std::invalid_argument);
}

TEST_CASE("implicitize: ellipse offsets vanish on offset points, degrees 8 and 8",
          "[implicitize]") {
    struct Case {
        Rational cx, cy, a, b, rc, rs;
    };
    const std::vector<Case> cases = {
        {R(0), R(0), R(3, 10), R(1, 10), R(1), R(0)},
        {R(-1, 2), R(1, 5), R(3, 10), R(1, 10), R(3, 5), R(4, 5)},
        {R(7, 3), R(-2), R(2), R(19, 10), R(-5, 13), R(12, 13)},
        {R(1, 8), R(1, 16), Rational::from_double(0.3), Rational::from_double(0.1), R(8, 17),
         R(-15, 17)},
    };
    std::mt19937_64 rng(7);
    for (const Case& e : cases) {
        const Polynomial g = ellipse_offset(e.cx, e.cy, e.a, e.b, e.rc, e.rs);
        INFO(g.str().substr(0, 200));
        // The documented degrees: 8 in z (only even powers), 8 in x and y together.
        CHECK(g.degree(2) == 8);
        CHECK(even_in_z(g));
        CHECK(xy_degree(g) == 8);
        CHECK(total_degree(g) == 8);
        for (int trial = 0; trial < 12; ++trial) {
            // P(s) = (a (1 - s^2), 2 b s) / (1 + s^2), outward normal N = (b (1 - s^2), 2 a s),
            // q = c + Rot (P + w N): its distance to the curve along N is |w| |N|.
            const Rational s = R(long(rng() % 41) - 20, 1 + rng() % 7);
            const Rational w = R(long(rng() % 41) - 20, 10 + rng() % 90);
            const Rational den = R(1) + s * s;
            const Rational px = e.a * (R(1) - s * s) / den, py = R(2) * e.b * s / den;
            const Rational nx = e.b * (R(1) - s * s), ny = R(2) * e.a * s;
            const Rational lx = px + w * nx, ly = py + w * ny;
            const Rational x = e.cx + e.rc * lx - e.rs * ly, y = e.cy + e.rs * lx + e.rc * ly;
            const Rational z2 = w * w * (nx * nx + ny * ny);
            CHECK(value_at_square(g, x, y, z2).sign() == 0);
            // Not at a different distance.
            CHECK(value_at_square(g, x, y, z2 + R(1, 1000)).sign() != 0);
        }
    }
    // a == b is the circle.
    CHECK(ellipse_offset(R(1), R(2), R(1, 2), R(1, 2), R(1), R(0)) ==
          circle_offset(R(1), R(2), R(1, 2)));
    CHECK_THROWS_AS(ellipse_offset(R(0), R(0), R(1, 10), R(3, 10), R(1), R(0)),
                    std::invalid_argument);
    CHECK_THROWS_AS(ellipse_offset(R(0), R(0), R(3, 10), R(0), R(1), R(0)), std::invalid_argument);
    CHECK_THROWS_AS(ellipse_offset(R(0), R(0), R(3, 10), R(1, 10), R(1), R(1, 10)),
                    std::invalid_argument);
}

TEST_CASE("implicitize: support-function offsets vanish on offset points, degrees 2K, 2K+2",
          "[implicitize]") {
    struct Case {
        Rational cx, cy;
        std::vector<Rational> f;
        int K, deg_z, deg_xy;
    };
    const std::vector<Case> cases = {
        // h constant: a circle (degree 2, 2).
        {R(1), R(-1), {R(1, 2)}, 1, 2, 2},
        // h = f0 + f1 cos t + f2 sin t: the same circle moved; still 2 and 2.
        {R(0), R(0), {R(3, 10), R(1, 10), R(0)}, 1, 2, 2},
        // FORMATS.md's example: K = 2.
        {R(6, 5), R(-6, 5), {R(3, 10), R(0), R(0), R(1, 20), R(1, 50)}, 2, 4, 6},
        {R(0), R(1, 3), {R(1), R(1, 10), R(-1, 7), R(1, 20), R(0)}, 2, 4, 6},
        // K = 3.
        {R(-1, 2), R(0), {R(1), R(0), R(0), R(0), R(0), R(1, 20), R(1, 50)}, 3, 6, 8},
    };
    std::mt19937_64 rng(11);
    for (const Case& c : cases) {
        const Polynomial g = support_offset(c.cx, c.cy, c.f);
        INFO(g.str().substr(0, 200));
        CHECK(support_harmonics(c.f) == c.K);
        CHECK(g.degree(2) == c.deg_z);
        CHECK(xy_degree(g) == c.deg_xy);
        std::vector<Rational> f = c.f;
        f.resize(std::size_t(2 * c.K + 1), R(0));
        for (int trial = 0; trial < 12; ++trial) {
            // n = ((1 - s^2), 2 s) / (1 + s^2); the curve point c + h n + h' n', and the offset
            // point at distance z along n.
            const Rational s = R(long(rng() % 41) - 20, 1 + rng() % 7);
            const Rational z = R(long(rng() % 41) - 20, 10 + rng() % 90);
            const Rational den = R(1) + s * s;
            const Rational cs = (R(1) - s * s) / den, sn = R(2) * s / den;
            Rational h = f[0], dh(0);
            for (int k = 1; k <= c.K; ++k) {
                const auto [ck, sk] = harmonic(cs, sn, k);
                h = h + f[std::size_t(2 * k - 1)] * ck + f[std::size_t(2 * k)] * sk;
                dh = dh + R(k) * (f[std::size_t(2 * k)] * ck - f[std::size_t(2 * k - 1)] * sk);
            }
            const Rational x = c.cx + (h + z) * cs - dh * sn;
            const Rational y = c.cy + (h + z) * sn + dh * cs;
            CHECK(value(g, x, y, z).sign() == 0);
            CHECK(value(g, x, y, z + R(1, 1000)).sign() != 0);
        }
        // t = pi (s at infinity) is included: n = (-1, 0).
        Rational h = f[0], dh(0);
        for (int k = 1; k <= c.K; ++k) {
            const auto [ck, sk] = harmonic(R(-1), R(0), k);
            h = h + f[std::size_t(2 * k - 1)] * ck + f[std::size_t(2 * k)] * sk;
            dh = dh + R(k) * (f[std::size_t(2 * k)] * ck - f[std::size_t(2 * k - 1)] * sk);
        }
        const Rational z = R(1, 3);
        CHECK(value(g, c.cx - (h + z), c.cy - dh, z).sign() == 0);
    }
}

TEST_CASE("implicitize: trigonometric polynomials, rational form and exact positivity",
          "[implicitize]") {
    // trig_to_rational at s equals (1 + s^2)^K times the trigonometric polynomial at t.
    const std::vector<Rational> u = {R(1, 2), R(1, 3), R(-1, 5), R(2, 7), R(0), R(-1, 9), R(1, 11)};
    for (int K : {3, 4}) {
        const std::vector<Rational> c = trig_to_rational(u, K);
        REQUIRE(c.size() == std::size_t(2 * K + 1));
        for (long sp : {-7L, -1L, 0L, 2L, 5L}) {
            const Rational s = R(sp, 3), den = R(1) + s * s;
            const Rational cs = (R(1) - s * s) / den, sn = R(2) * s / den;
            Rational trig = u[0];
            for (int k = 1; k <= 3; ++k) {
                const auto [ck, sk] = harmonic(cs, sn, k);
                trig = trig + u[std::size_t(2 * k - 1)] * ck + u[std::size_t(2 * k)] * sk;
            }
            Rational scale(1), poly(0), sj(1);
            for (int k = 0; k < K; ++k)
                scale = scale * den;
            for (const Rational& cj : c) {
                poly = poly + cj * sj;
                sj = sj * s;
            }
            CHECK(poly == trig * scale);
        }
    }
    CHECK(trig_positive({R(1)}));
    CHECK(!trig_positive({R(0)}));
    CHECK(!trig_positive({R(-1)}));
    CHECK(trig_positive({R(1), R(0), R(0), R(-99, 100), R(0)}));
    CHECK(!trig_positive({R(1), R(0), R(0), R(-1), R(0)}));            // 1 - cos 2t: zero at t = 0
    CHECK(!trig_positive({R(1), R(0), R(0), R(1), R(0)}));             // zero at t = pi/2
    CHECK(!trig_positive({R(1), R(-1), R(0)}));                        // 1 - cos t: zero at t = 0
    CHECK(!trig_positive({R(1), R(1), R(0)}));                         // zero at t = pi only
    CHECK(!trig_positive({R(1), R(0), R(0), R(0), R(0), R(0), R(1)})); // 1 + sin 3t
    CHECK(trig_positive({R(1), R(0), R(0), R(0), R(0), R(0), R(999, 1000)}));
    CHECK(!trig_positive({R(1), R(0), R(0), R(0), R(0), R(0), R(1001, 1000)}));
}

TEST_CASE("implicitize: bisector polynomials vanish on bisector points", "[implicitize]") {
    // Circles c1 = (0, 0), r1 = 3/2 and c2 = (3, 0), r2 = 1/2: q = (3, 4) has |q - c1| = 5 and
    // |q - c2| = 4, so both distances are 7/2: on the Apollonius bisector.
    const Polynomial g1 = circle_offset(R(0), R(0), R(3, 2)),
                     g2 = circle_offset(R(3), R(0), R(1, 2));
    const Polynomial b = bisector_polynomial(g1, g2);
    CHECK(b.nvars() == 2);
    const Rational on[2] = {R(3), R(4)};
    CHECK(b.evaluate(on).sign() == 0);
    const Rational off[2] = {R(3), R(5)};
    CHECK(b.evaluate(off).sign() != 0);
    CHECK(b.degree(0) <= 4);
    // The same circles: the cones share a factor; refused, not a zero polynomial.
    CHECK_THROWS_AS(bisector_polynomial(g1, g1), EliminationError);

    // A circle against the explicit field f = |q - p|^2 (units as the scene defines them):
    // c = (0, 0), r = 1, p = (5, 0): at q = (3, 4), d_circle = 4 and f = 4 + 16 = 20: not equal;
    // at q = (0, 3) d = 2 and f = 25 + 9: no. Use f = (x - 5)^2 + y^2 - 16 instead: at q = (3, 4)
    // f = 4 = d_circle.
    const Polynomial f = Polynomial::parse("(x-5)^2 + y^2 - 16", 2);
    const Polynomial g = circle_offset(R(0), R(0), R(1));
    const Polynomial be = bisector_polynomial_explicit(g, f);
    CHECK(be.evaluate(on).sign() == 0);
    CHECK(be.evaluate(off).sign() != 0);

    // Ellipse against circle: a point of the ellipse's major axis at x = 1, distance 1 - a to
    // the ellipse (a = 3/10, b = 1/10, centred at 0) and to the circle (c = (2, 0), r = 3/10):
    // 2 - 1 - 3/10 = 7/10 = 1 - 3/10.
    const Polynomial ge = ellipse_offset(R(0), R(0), R(3, 10), R(1, 10), R(1), R(0));
    const Polynomial gc = circle_offset(R(2), R(0), R(3, 10));
    const Polynomial bec = bisector_polynomial(ge, gc);
    const Rational axis[2] = {R(1), R(0)};
    CHECK(bec.evaluate(axis).sign() == 0);
    const Rational beside[2] = {R(11, 10), R(0)};
    CHECK(bec.evaluate(beside).sign() != 0);
    CHECK(bec.degree(0) <= 16);
}

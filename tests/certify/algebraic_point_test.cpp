// certify/exact/algebraic_point: common zeros of two bivariate polynomials as exact algebraic
// points, against answers known in closed form.
// - (sqrt 2, sqrt 2) from two different pairs of equations: the same key; exact zero signs of
//   polynomials that vanish there, exact nonzero signs of ones that nearly do.
// - The box is closed and exact: a point on its side is found, one just outside is not.
// - A point that needs the y-route (two common zeros above its x, as mirror images have).
// - Several common zeros above each coordinate in both directions: nothing claimed, and the
//   search says it is incomplete.
#include "certify/exact/algebraic_point.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

using algvor::AlgebraicPoint;
using algvor::Polynomial;
using algvor::Rational;

namespace {

Polynomial P(const char* text) {
    return Polynomial::parse(text, 2);
}

std::array<Rational, 4> box(long x0, long x1, long y0, long y1) {
    return {Rational(x0), Rational(x1), Rational(y0), Rational(y1)};
}

} // namespace

TEST_CASE("sqrt 2 on the diagonal from two pairs of equations", "[certify][algebraic]") {
    bool c1 = false, c2 = false;
    const auto a = algvor::common_zeros(P("x^2 - 2"), P("y - x"), box(0, 2, 0, 2), c1);
    const auto b = algvor::common_zeros(P("x*y - 2"), P("x - y"), box(0, 2, 0, 2), c2);
    CHECK(c1);
    CHECK(c2);
    REQUIRE(a.size() == 1);
    REQUIRE(b.size() == 1);
    CHECK(a[0].key() == b[0].key());
    const AlgebraicPoint& p = a[0];
    CHECK(p.c[0].m.str() == "3  -2 0 1");
    CHECK(p.c[1].m.str() == "3  -2 0 1");
    CHECK(p.c[0].index == 1); // the larger real root of x^2 - 2
    CHECK(std::fabs(p.approx()[0] - std::sqrt(2.0)) <= 1e-15);
    CHECK(p.sign(P("x^2 + y^2 - 4")) == 0);
    CHECK(p.sign(P("x*y - 2")) == 0);
    CHECK(p.sign(P("x - y")) == 0);
    // 1.41421356237309504880... : a rational 1e-20 below and one 1e-20 above.
    CHECK(p.sign(P("x - 141421356237309504880/100000000000000000000")) == 1);
    CHECK(p.sign(P("y - 141421356237309504881/100000000000000000000")) == -1);
    CHECK(p.compare(0, Rational(141421356237309504L, 100000000000000000UL)) == 1);
    CHECK(p.compare(1, Rational(141421356237309505L, 100000000000000000UL)) == -1);
    // The other root of x^2 - 2 is outside the box; in the whole square both are found.
    bool c3 = false;
    const auto both = algvor::common_zeros(P("x^2 - 2"), P("y - x"), box(-2, 2, -2, 2), c3);
    REQUIRE(both.size() == 2);
    CHECK(both[0].key() != both[1].key());
}

TEST_CASE("the box is closed and exact", "[certify][algebraic]") {
    bool c = false;
    // (1, 1/3): on the box's side x = 1.
    const auto on = algvor::common_zeros(P("x - 1"), P("3*y - x"), box(0, 1, 0, 1), c);
    REQUIRE(on.size() == 1);
    CHECK(on[0].c[0].lo == Rational(1));
    CHECK(on[0].c[1].lo == Rational(1, 3));
    // (sqrt 2, 2 sqrt 2 - 2) with the box ending at 1.414213562373095048, just below sqrt 2.
    const std::array<Rational, 4> b = {Rational(0), Rational(1414213562373095048L, 1000000000000000000UL),
                                       Rational(0), Rational(2)};
    const auto off = algvor::common_zeros(P("x^2 - 2"), P("y - 2*x + 2"), b, c);
    CHECK(off.empty());
    CHECK(c);
}

TEST_CASE("a point that needs the y-route", "[certify][algebraic]") {
    // f = x^2 + (y - 1)^2 - 5, g = x^2 - y^3: mirror images (+-x*, y*) share y*, so above y*
    // the gcd in x is x^2 - y*^3 (degree 2), while above x* the gcd in y is linear: the
    // x-route settles the point. With x and y exchanged only the y-route does.
    bool c = false;
    const auto pts = algvor::common_zeros(P("x^2 + (y - 1)^2 - 5"), P("x^2 - y^3"), box(0, 3, -3, 3), c);
    CHECK(c);
    REQUIRE(pts.size() == 1);
    CHECK(pts[0].sign(P("x^2 + (y - 1)^2 - 5")) == 0);
    CHECK(pts[0].sign(P("x^2 - y^3")) == 0);
    // Exchanged coordinates: now only the y-route settles it, and the key is the exchanged one.
    const auto swapped =
        algvor::common_zeros(P("y^2 + (x - 1)^2 - 5"), P("y^2 - x^3"), box(-3, 3, 0, 3), c);
    CHECK(c);
    REQUIRE(swapped.size() == 1);
    CHECK(swapped[0].base == 1);
    CHECK(swapped[0].c[0].m.str() == pts[0].c[1].m.str());
    CHECK(swapped[0].c[1].m.str() == pts[0].c[0].m.str());
    CHECK(swapped[0].sign(P("y^2 - x^3")) == 0);
    CHECK(swapped[0].sign(P("y^2 - x^3 - 1/1000000000000")) == -1);
}

TEST_CASE("several zeros above each coordinate both ways: nothing claimed",
          "[certify][algebraic]") {
    // (+-1, +-sqrt 2): above x = 1 the gcd is y^2 - 2, above y = sqrt 2 it is x^2 - 1.
    bool c = true;
    const auto pts = algvor::common_zeros(P("x^2 + y^2 - 3"), P("y^2 - 2"), box(0, 2, 0, 2), c);
    CHECK(pts.empty());
    CHECK_FALSE(c);
}

// --- Review (adversarial) cases -------------------------------------------------------------

namespace {
std::array<Rational, 4> qbox(Rational x0, Rational x1, Rational y0, Rational y1) {
    return {x0, x1, y0, y1};
}
} // namespace

TEST_CASE("both polynomials free of the eliminated variable with a common factor",
          "[certify][algebraic]") {
    // f = x^2 - 2, g = (x^2 - 2)(x + 3): both vanish on the whole lines x = +-sqrt 2, so the
    // common zeros are not isolated: none can be claimed, and the search must not say it is
    // complete. (Res_y of two polynomials of y-degree 0 is 1, the empty Sylvester
    // determinant: it does not see the common factor.)
    bool c = true;
    const auto pts = algvor::common_zeros(P("x^2 - 2"), P("(x^2 - 2)*(x + 3)"), box(0, 2, 0, 2), c);
    CHECK(pts.empty());
    CHECK_FALSE(c);
    // The same with y: lines y = +-sqrt 2.
    c = true;
    const auto ypts = algvor::common_zeros(P("y^2 - 2"), P("(y^2 - 2)*(y - 5)"), box(0, 2, 0, 2), c);
    CHECK(ypts.empty());
    CHECK_FALSE(c);
    // Coprime and both free of y: no common zero at all, and that is complete.
    c = false;
    const auto none = algvor::common_zeros(P("x^2 - 2"), P("x - 1"), box(0, 2, 0, 2), c);
    CHECK(none.empty());
    CHECK(c);
}

TEST_CASE("a shared curve component: nothing claimed, incomplete", "[certify][algebraic]") {
    // f = (x - y)(x + y - 3), g = (x - y)(x^2 + y^2 - 1): the diagonal is common.
    bool c = true;
    const auto pts =
        algvor::common_zeros(P("(x - y)*(x + y - 3)"), P("(x - y)*(x^2 + y^2 - 1)"), box(-2, 2, -2, 2), c);
    CHECK(pts.empty());
    CHECK_FALSE(c);
}

TEST_CASE("tangential intersections: double roots of the resultant", "[certify][algebraic]") {
    // y = (x^2 - 2)^2 touches y = 0 at x = +-sqrt 2 (Res_y = (x^2 - 2)^2, a square).
    bool c = false;
    const auto pts = algvor::common_zeros(P("y - (x^2 - 2)^2"), P("y"), box(-2, 2, -1, 1), c);
    CHECK(c);
    REQUIRE(pts.size() == 2);
    for (const AlgebraicPoint& p : pts) {
        CHECK(p.c[0].m.str() == "3  -2 0 1");
        CHECK(p.c[1].m.degree() == 1);
        CHECK(p.c[1].lo == Rational(0));
        CHECK(std::fabs(std::fabs(p.approx()[0]) - std::sqrt(2.0)) <= 1e-15);
        CHECK(p.sign(P("y - (x^2 - 2)^2")) == 0);
        CHECK(p.sign(P("x^2 - 2")) == 0);
    }
    CHECK(pts[0].key() != pts[1].key());
    // The parabola y = (x - 1)^2 touches y = 0 at x = 1: a rational double root.
    c = false;
    const auto t = algvor::common_zeros(P("y - x^2 + 2*x - 1"), P("y"), box(0, 2, -1, 1), c);
    CHECK(c);
    REQUIRE(t.size() == 1);
    CHECK(t[0].c[0].lo == Rational(1));
    CHECK(t[0].c[0].hi == Rational(1));
    CHECK(t[0].c[1].lo == Rational(0));
}

TEST_CASE("both leading coefficients vanish above a root", "[certify][algebraic]") {
    // lc_y f = lc_y g = x^2 - 2: above x* = sqrt 2 both drop to degree 1 and share
    // y = x* (f = y - x, g = 2 y - 2 x there): the point (sqrt 2, sqrt 2) is found.
    bool c = false;
    const Polynomial f = P("(x^2 - 2)*y^2 + y - x"), g = P("(x^2 - 2)*y^3 + 2*y - 2*x");
    const auto pts = algvor::common_zeros(f, g, box(1, 2, 1, 2), c);
    bool found = false;
    for (const AlgebraicPoint& p : pts) {
        CHECK(p.sign(f) == 0);
        CHECK(p.sign(g) == 0);
        const auto a = p.approx();
        if (std::fabs(a[0] - std::sqrt(2.0)) <= 1e-14 && std::fabs(a[1] - std::sqrt(2.0)) <= 1e-14) {
            found = true;
            CHECK(p.sign(P("x - y")) == 0);
        }
    }
    CHECK(found);
    // And where, above x*, one of them vanishes identically: f = (x^2 - 2) y vanishes on the
    // lines x = +-sqrt 2 (and y = 0); g = y - 1 meets them in (+-sqrt 2, 1), isolated.
    c = false;
    const auto q = algvor::common_zeros(P("(x^2 - 2)*y"), P("y - 1"), box(-2, 2, -2, 2), c);
    CHECK(c);
    REQUIRE(q.size() == 2);
    for (const AlgebraicPoint& p : q) {
        CHECK(p.sign(P("x^2 - 2")) == 0);
        CHECK(p.c[1].lo == Rational(1));
    }
}

TEST_CASE("the key does not depend on the route: cubic fields, both ways", "[certify][algebraic]") {
    // alpha: the three real roots of t^3 - 3 t + 1 (about -1.879, 0.347, 1.532).
    // Route x: f = x^3 - 3x + 1, g = y - x^2 + 1: the points (alpha, alpha^2 - 1), base x.
    bool cx = false;
    const auto viax = algvor::common_zeros(P("x^3 - 3*x + 1"), P("y - x^2 + 1"), box(-5, 5, -5, 5), cx);
    CHECK(cx);
    REQUIRE(viax.size() == 3);
    // Route y: g = (y - x^2 + 1)(y - x - 5) has two zeros above each alpha (the gcd in y is
    // quadratic), so only the y-route settles the six points; (alpha, alpha^2 - 1) among them.
    bool cy = false;
    const auto viay = algvor::common_zeros(P("x^3 - 3*x + 1"), P("(y - x^2 + 1)*(y - x - 5)"),
                                           box(-10, 10, -10, 10), cy);
    CHECK(cy);
    REQUIRE(viay.size() == 6);
    std::set<std::string> ykeys;
    for (const AlgebraicPoint& p : viay) {
        CHECK(p.base == 1);
        ykeys.insert(p.key());
    }
    CHECK(ykeys.size() == 6);
    // Independent check of the indices: the x- and y-values of the three points of route x
    // in double, ranked; the minimal polynomials of x and of y are cubics with three real
    // roots each, so the index is the rank.
    std::vector<double> xs, ys;
    for (const AlgebraicPoint& p : viax) {
        xs.push_back(p.approx()[0]);
        ys.push_back(p.approx()[1]);
    }
    for (const AlgebraicPoint& p : viax) {
        CHECK(p.base == 0);
        CHECK(ykeys.count(p.key()) == 1);
        const double x = p.approx()[0], y = p.approx()[1];
        CHECK(std::fabs(y - (x * x - 1)) <= 1e-12);
        CHECK(p.c[0].index == int(std::count_if(xs.begin(), xs.end(), [&](double v) { return v < x; })));
        CHECK(p.c[1].index == int(std::count_if(ys.begin(), ys.end(), [&](double v) { return v < y; })));
        CHECK(p.c[1].m.degree() == 3);
    }
}

TEST_CASE("rational points through the algebraic route", "[certify][algebraic]") {
    // x^2 + y^2 = 2, x = y: (1, 1) and (-1, -1); lo == hi, exact comparisons.
    bool c = false;
    const auto pts = algvor::common_zeros(P("x^2 + y^2 - 2"), P("x - y"), box(-2, 2, -2, 2), c);
    CHECK(c);
    REQUIRE(pts.size() == 2);
    for (const AlgebraicPoint& p : pts) {
        CHECK(p.c[0].m.degree() == 1);
        CHECK(p.c[1].m.degree() == 1);
        CHECK(p.c[0].lo == p.c[0].hi);
        CHECK(p.c[0].lo == p.c[1].lo);
        CHECK(p.compare(0, p.c[0].lo) == 0);
        CHECK(p.sign(P("x*y - 1")) == 0);
    }
    // On the box's corner (1, 1): found, with the box [0, 1]^2 closed.
    c = false;
    const auto corner = algvor::common_zeros(P("x^2 + y^2 - 2"), P("x - y"), box(0, 1, 0, 1), c);
    CHECK(c);
    REQUIRE(corner.size() == 1);
    CHECK(corner[0].c[0].lo == Rational(1));
    // An irrational point on a box side: (1, sqrt 2) on x = 1 of [0, 1] x [0, 2]; (1, -sqrt 2)
    // is outside. The x-route sees y^2 - 2 above x = 1 (two zeros), the y-route settles it.
    c = false;
    const auto side = algvor::common_zeros(P("x - 1"), P("y^2 - 2*x"), box(0, 1, 0, 2), c);
    CHECK(c);
    REQUIRE(side.size() == 1);
    CHECK(side[0].c[0].lo == Rational(1));
    CHECK(side[0].compare(0, Rational(1)) == 0);
    CHECK(side[0].sign(P("y^2 - 2")) == 0);
    CHECK(side[0].compare(1, Rational(0)) == 1);
}

TEST_CASE("large coefficients and close roots", "[certify][algebraic]") {
    // x^2 = 2e40 + 1, y = x - 1e20: x* = sqrt(2e40 + 1), 1.414e20.
    bool c = false;
    const Rational e21 = Rational(1000000000000000000L) * Rational(1000);
    const auto pts = algvor::common_zeros(P("x^2 - 20000000000000000000000000000000000000001"),
                                          P("y - x + 100000000000000000000"),
                                          qbox(Rational(0), e21, Rational(0), e21), c);
    CHECK(c);
    REQUIRE(pts.size() == 1);
    CHECK(std::fabs(pts[0].approx()[0] / (std::sqrt(2.0) * 1e20) - 1) <= 1e-15);
    CHECK(pts[0].sign(P("x^2 - 20000000000000000000000000000000000000001")) == 0);
    CHECK(pts[0].sign(P("x^2 - 20000000000000000000000000000000000000000")) == 1);
    CHECK(pts[0].sign(P("x^2 - 20000000000000000000000000000000000000002")) == -1);
    // Two irrational roots 2e-20 apart around 1: (x - 1)^2 = 1e-40, i.e.
    // x^2 - 2x + 1 - 1e-40 (irreducible), y = x: both in [0, 2]^2, distinct keys, each one
    // on its side of 1.
    c = false;
    const auto close = algvor::common_zeros(
        P("x^2 - 2*x + 1 - 1/10000000000000000000000000000000000000000"), P("y - x"), box(0, 2, 0, 2), c);
    CHECK(c);
    REQUIRE(close.size() == 2);
    CHECK(close[0].key() != close[1].key());
    CHECK(close[0].compare(0, Rational(1)) * close[1].compare(0, Rational(1)) == -1);
    CHECK(close[0].compare(1, Rational(1)) * close[1].compare(1, Rational(1)) == -1);
}

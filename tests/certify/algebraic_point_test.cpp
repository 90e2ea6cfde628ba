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

#include <cmath>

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

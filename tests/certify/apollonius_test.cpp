// certify/exact/apollonius: exact points of equal distance to circles, against independent
// answers.
// - Random rational triples: every point returned lies, by AlgebraicPoint::sign (Arb on the
//   canonical description, not the Q(sqrt D) arithmetic that found it), on the hyperbolas
//   (L - delta^2)^2 - 4 delta^2 |q - c_b|^2 of its pairs, and its three distances agree in
//   long double; and the points common_zeros finds on two of those hyperbolas whose three
//   distances agree (the right branch) are exactly the ones returned, by canonical key.
// - Five circles of different radii tangent to one circle, at rational data: one point, of
//   all five, at the common centre; one radius changed by 2^-30: no point of four.
// - Four equal circles on a unit square: the rational centre, with its (irrational) distance.
// - circle_from_offset takes back (cx, cy, r) from the cone and refuses other polynomials.
#include "certify/exact/apollonius.hpp"

#include "certify/exact/implicitize.hpp"
#include "random_inputs.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using algvor::ApolloniusPoint;
using algvor::ExactCircle;
using algvor::Polynomial;
using algvor::Rational;

namespace {

using LD = long double;

Polynomial constant(const Rational& c) {
    return Polynomial(2, c);
}

// The hyperbola of circles a, b: with L = |q - c_a|^2 - |q - c_b|^2 and delta = r_a - r_b,
// d_a = d_b implies (L - delta^2)^2 = 4 delta^2 |q - c_b|^2 (both branches).
Polynomial hyperbola(const ExactCircle& a, const ExactCircle& b) {
    const Polynomial x = Polynomial::variable(2, 0), y = Polynomial::variable(2, 1);
    const Polynomial da = (x - constant(a.cx)).pow(2) + (y - constant(a.cy)).pow(2);
    const Polynomial db = (x - constant(b.cx)).pow(2) + (y - constant(b.cy)).pow(2);
    const Rational delta = a.r - b.r;
    const Polynomial L = da - db - constant(delta * delta);
    return L * L - constant(Rational(4) * delta * delta) * db;
}

LD dist(const ExactCircle& c, LD x, LD y) {
    return std::hypot(x - LD(c.cx.to_double_down()), y - LD(c.cy.to_double_down())) -
           LD(c.r.to_double_down());
}

std::string show(const std::vector<ExactCircle>& C) {
    std::ostringstream o;
    for (const ExactCircle& c : C)
        o << "(" << c.cx.str() << ", " << c.cy.str() << "; " << c.r.str() << ") ";
    return o.str();
}

Rational small_rational(std::mt19937_64& rng, int range, int den) {
    return Rational(long(algvor::test::uniform_int(rng, -range, range)),
                    (unsigned long)algvor::test::uniform_int(rng, 1, den));
}

const std::array<Rational, 4> big_box = {Rational(-64), Rational(64), Rational(-64), Rational(64)};

} // namespace

TEST_CASE("random triples: the points lie on the bisectors, and are all of them",
          "[certify][apollonius]") {
    auto rng = algvor::test::test_rng(4101);
    int points = 0, irrational = 0;
    for (int trial = 0; trial < 60; ++trial) {
        std::vector<ExactCircle> C;
        for (int k = 0; k < 3; ++k)
            C.push_back({small_rational(rng, 12, 4), small_rational(rng, 12, 4),
                         Rational(long(algvor::test::uniform_int(rng, 0, 6)), 4)});
        INFO("circles " << show(C));
        bool complete = false;
        const std::vector<ApolloniusPoint> got = algvor::apollonius_points(C, big_box, complete);
        std::set<std::string> keys;
        for (const ApolloniusPoint& p : got) {
            REQUIRE(p.equal == std::vector<int>{0, 1, 2});
            keys.insert(p.point.key());
            CHECK(p.point.sign(hyperbola(C[0], C[1])) == 0);
            CHECK(p.point.sign(hyperbola(C[0], C[2])) == 0);
            CHECK(p.point.sign(hyperbola(C[1], C[2])) == 0);
            const LD x = p.approx[0], y = p.approx[1];
            const LD d0 = dist(C[0], x, y);
            CHECK(std::fabs(dist(C[1], x, y) - d0) <= 1e-9L * (1 + std::fabs(d0)));
            CHECK(std::fabs(dist(C[2], x, y) - d0) <= 1e-9L * (1 + std::fabs(d0)));
            ++points;
            irrational += !p.rational;
        }
        // The independent search: common zeros of two hyperbolas, on the right branch.
        bool c2 = false;
        const auto zeros =
            algvor::common_zeros(hyperbola(C[0], C[1]), hyperbola(C[0], C[2]), big_box, c2);
        if (!c2 || !complete)
            continue; // a degenerate draw: nothing to compare against
        std::set<std::string> expected;
        for (const algvor::AlgebraicPoint& z : zeros) {
            const std::array<double, 2> q = z.approx();
            const LD d0 = dist(C[0], q[0], q[1]);
            if (std::fabs(dist(C[1], q[0], q[1]) - d0) <= 1e-9L * (1 + std::fabs(d0)) &&
                std::fabs(dist(C[2], q[0], q[1]) - d0) <= 1e-9L * (1 + std::fabs(d0)))
                expected.insert(z.key());
        }
        CHECK(keys == expected);
    }
    INFO(points << " points, " << irrational << " irrational");
    CHECK(points > 20);
    CHECK(irrational > 10);
}

namespace {
// Centres c_i = C + (R + r_i) u_i, u_i rational unit vectors: |C - c_i| - r_i = R for all i.
std::vector<ExactCircle> tangent_five(const Rational& change) {
    const Rational Cx(1, 3), Cy(1, 5), R(1);
    const Rational u[5][2] = {{Rational(3, 5), Rational(4, 5)},
                              {Rational(-4, 5), Rational(3, 5)},
                              {Rational(-3, 5), Rational(-4, 5)},
                              {Rational(5, 13), Rational(-12, 13)},
                              {Rational(1), Rational(0)}};
    const Rational r[5] = {Rational(1, 4), Rational(1, 2), Rational(1, 8), Rational(3, 8),
                           Rational(1, 3)};
    std::vector<ExactCircle> C;
    for (int i = 0; i < 5; ++i)
        C.push_back({Cx + (R + r[i]) * u[i][0], Cy + (R + r[i]) * u[i][1],
                     i == 2 ? r[i] + change : r[i]});
    return C;
}
} // namespace

TEST_CASE("five circles tangent to one circle: one point of five", "[certify][apollonius]") {
    bool complete = false;
    const std::array<Rational, 4> box = {Rational(0), Rational(1), Rational(0), Rational(1)};
    const auto pts = algvor::apollonius_points(tangent_five(Rational(0)), box, complete);
    int five = 0;
    for (const ApolloniusPoint& p : pts)
        if (p.equal.size() >= 4) {
            ++five;
            CHECK(p.equal == std::vector<int>{0, 1, 2, 3, 4});
            REQUIRE(p.rational);
            CHECK(p.x == Rational(1, 3));
            CHECK(p.y == Rational(1, 5));
        }
    CHECK(five == 1);
    // One radius 2^-30 larger: three-site points only (the former one splits up).
    const Rational tiny = Rational(1) / Rational(1L << 30);
    const auto moved = algvor::apollonius_points(tangent_five(tiny), box, complete);
    int three = 0;
    for (const ApolloniusPoint& p : moved) {
        CHECK(p.equal.size() == 3);
        three += p.equal.size() == 3;
    }
    CHECK(three >= 2);
}

TEST_CASE("four equal circles on a square: the centre, rational", "[certify][apollonius]") {
    const Rational r(1, 4);
    const std::vector<ExactCircle> C = {{Rational(0), Rational(0), r},
                                        {Rational(1), Rational(0), r},
                                        {Rational(0), Rational(1), r},
                                        {Rational(1), Rational(1), r}};
    bool complete = true;
    // The closed box: the centre on its corner is found; a box just beside it has nothing.
    const std::array<Rational, 4> corner = {Rational(1, 2), Rational(1), Rational(1, 2),
                                            Rational(1)};
    const auto pts = algvor::apollonius_points(C, corner, complete);
    REQUIRE(pts.size() == 1);
    CHECK(pts[0].rational);
    CHECK(pts[0].x == Rational(1, 2));
    CHECK(pts[0].y == Rational(1, 2));
    CHECK(pts[0].equal == std::vector<int>{0, 1, 2, 3});
    const Rational eps = Rational(1) / Rational(1L << 40);
    const std::array<Rational, 4> beside = {Rational(1, 2) + eps, Rational(1), Rational(1, 2),
                                            Rational(1)};
    CHECK(algvor::apollonius_points(C, beside, complete).empty());
}

TEST_CASE("circle_from_offset recovers the circle and refuses others", "[certify][apollonius]") {
    const Rational cx(-7, 3), cy(5, 8), r(3, 10);
    ExactCircle c;
    REQUIRE(algvor::circle_from_offset(algvor::circle_offset(cx, cy, r), c));
    CHECK(c.cx == cx);
    CHECK(c.cy == cy);
    CHECK(c.r == r);
    // Twice the cone (same zero set, not the form) and a cone of another opening: refused.
    const Polynomial g = algvor::circle_offset(cx, cy, r);
    CHECK_FALSE(algvor::circle_from_offset(g + g, c));
    const Polynomial z = Polynomial::variable(3, 2);
    CHECK_FALSE(algvor::circle_from_offset(g - z * z, c));
}

// The certification ladder (certify/ladder/ladder.hpp) on signs that double patches cannot
// decide, with the level that must decide each: the answers are known exactly by
// construction (the polynomials' Bernstein coefficients over the box are given below).
#include "certify/ladder/ladder.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace algvor;

namespace {

Box box2(double x0, double x1, double y0, double y1) {
    return Box{2, {x0, y0, 0}, {x1, y1, 0}};
}

} // namespace

TEST_CASE("a sign hidden by the double radius is decided on balls", "[certify][ladder]") {
    // (x - 1/2)^2 + (y - 1/2)^2 + 2^-60 over [1/2, 1] x [1/2, 1]: its Bernstein coefficients
    // are >= 2^-60, the smallest at the corner (1/2, 1/2); the double patch's radius (about
    // 2^-53 times the values) hides that sign, but every coefficient's midpoint is positive.
    const Polynomial p = Polynomial::parse("(x - 1/2)^2 + (y - 1/2)^2 + 1/1152921504606846976", 2);
    const Box b = box2(0.5, 1, 0.5, 1);
    const Patch d = from_power(p, b);
    CHECK(sign(d) == Sign::unknown);
    CHECK(precision_may_decide(d));
    LadderCounts counts;
    const Sign s = ladder_sign(p, b, -1, LadderOptions{}, counts);
    CHECK(s == Sign::positive);
    CHECK(counts.ball == 1);
    CHECK(counts.by_prec[0] == 1);
    CHECK(counts.exact == 0);
}

TEST_CASE("the ladder reports the double filter honestly", "[certify][ladder]") {
    Patch p(1, {2, 0, 0});
    p.c = {1e-20, 2e-20, 3e-20};
    p.rad = 1e-16;
    CHECK(sign(p) == Sign::unknown);
    CHECK(precision_may_decide(p));
    p.c = {1e-20, -2e-20, 3e-20};
    CHECK_FALSE(precision_may_decide(p)); // mixed midpoints: no precision helps
    p.c = {0, 2e-20, 3e-20};
    CHECK_FALSE(precision_may_decide(p));
    Patch q(1, {2, 0, 0});
    q.c = {0.5, 0.5 + 0x1p-52, 0.75};
    Patch r(1, {2, 0, 0});
    r.c = {0.25, 0.5, 0.5};
    CHECK(precision_may_decide_difference(q, r) == precision_may_decide(sub(q, r)));
    r.c = {0.25, 0.5 + 0x1p-52, 0.5};
    CHECK_FALSE(precision_may_decide_difference(q, r)); // an exactly zero difference
}

TEST_CASE("past the precision cap the exact level decides", "[certify][ladder]") {
    // x/3 - y/3 + 2^-1100 over [1, 2] x [0, 1]: Bernstein coefficients 1/3 + d, d, 2/3 + d,
    // 1/3 + d with d = 2^-1100. On balls the thirds carry radii near 2^-1025 > d at every
    // precision up to the 1024-bit cap, so only exact rationals see the sign of the corner
    // coefficient d.
    const std::string d = "1/" + [] {
        // 2^1100 in decimal, by repeated doubling of a decimal string.
        std::string s = "1";
        for (int k = 0; k < 1100; ++k) {
            int carry = 0;
            for (auto it = s.rbegin(); it != s.rend(); ++it) {
                const int v = (*it - '0') * 2 + carry;
                *it = char('0' + v % 10);
                carry = v / 10;
            }
            if (carry)
                s.insert(s.begin(), char('0' + carry));
        }
        return s;
    }();
    const Polynomial p = Polynomial::parse("1/3*x - 1/3*y + " + d, 2);
    const Box b = box2(1, 2, 0, 1);
    LadderCounts counts;
    CHECK(ladder_sign(p, b, -1, LadderOptions{}, counts) == Sign::positive);
    CHECK(counts.exact == 1);
    CHECK(counts.ball == 0);
    LadderOptions no_exact;
    no_exact.exact = false;
    LadderCounts c2;
    CHECK(ladder_sign(p, b, -1, no_exact, c2) == Sign::unknown);
    CHECK(c2.undecided == 1);
}

TEST_CASE("derivatives and genuinely mixed signs", "[certify][ladder]") {
    // d/dy of y^3/3 - y^2/2 + y/4 is (y - 1/2)^2 >= 0, zero at 1/2: over [0, 1] its Bernstein
    // coefficients are 1/4, -1/4, 1/4, mixed even exactly (undecided); over [0.5, 1] they are
    // 0, 0, 1/4 (not certainly positive either); over [0.625, 1], all positive.
    const Polynomial p = Polynomial::parse("1/3*y^3 - 1/2*y^2 + 1/4*y + x", 2);
    LadderCounts counts;
    CHECK(ladder_sign(p, box2(0, 1, 0, 1), 1, LadderOptions{}, counts) == Sign::unknown);
    CHECK(counts.undecided == 1);
    Interval g;
    CHECK(ladder_sign(p, box2(0, 1, 0.625, 1), 1, LadderOptions{}, counts, &g) == Sign::positive);
    CHECK(g.lo > 0);
    CHECK(g.lo <= 0.015625); // (5/8 - 1/2)^2, the minimum
    CHECK(g.hi >= 0.25);
    CHECK(ladder_sign(p, box2(0, 1, 0, 1), 0, LadderOptions{}, counts) == Sign::positive);
}

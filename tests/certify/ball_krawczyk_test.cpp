// The Krawczyk test on Arb balls (certify/ladder/ball_krawczyk.hpp) against answers known in
// closed form.
//
// The system: p = f_a - f_b with f_a = (x - 1/2)^2 + (y - 1/2)^2 + 1 and f_b = 1 + 2^-70
// (a circle of radius 2^-35 about c = (1/2, 1/2), as the bisector of two fields of value
// about 1), q = y - x. Its two roots c +- (t, t), t = 2^-35.5 = 16 sqrt 2 u with u = 2^-40
// (irrational: on no dyadic grid), are 2^-34 apart. Double patches of f_a and f_b carry radii
// of about 2^-53 (the fields' size), and |p| < 2^-73 on the boxes below: in doubles, F(m) is
// not even known to the sign. On balls, F comes from the exact polynomial.
#include "certify/ladder/ball_krawczyk.hpp"

#include "algebra/bernstein/patch.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace algvor;

namespace {

// 2^-k, exactly.
Rational inverse_pow2(int k) {
    Rational r(1);
    for (int i = 0; i < k; ++i)
        r = r * Rational(1, 2);
    return r;
}

const double u = 0x1p-40;

// The box c + [i0, i1] u x [j0, j1] u (exact doubles).
Box box_u(double i0, double i1, double j0, double j1) {
    return Box{2, {0.5 + i0 * u, 0.5 + j0 * u, 0}, {0.5 + i1 * u, 0.5 + j1 * u, 0}};
}

struct System {
    Polynomial fa = Polynomial::parse("(x - 1/2)^2 + (y - 1/2)^2 + 1", 2);
    Polynomial fb = Polynomial(2, Rational(1) + inverse_pow2(70));
    Polynomial p = fa - fb;
    Polynomial q = Polynomial::parse("y - x", 2);
};

// The root c + (t, t), t^2 = 2^-71: does [lo, hi] (on either axis, both above 1/2) contain
// its coordinate? Exact: compare squares of the offsets with 2^-71.
bool holds_root(double lo, double hi) {
    const Rational half(1, 2), t2 = inverse_pow2(71);
    const Rational a = Rational::from_double(lo) - half, b = Rational::from_double(hi) - half;
    return Rational(0) < a && a * a <= t2 && t2 <= b * b;
}

} // namespace

TEST_CASE("doubles cannot see this system's sign; its patches say so", "[certify][krawczyk]") {
    const System s;
    const Box b = box_u(22, 23, 22, 23); // holds c + (t, t): t / u = 16 sqrt 2 = 22.6...
    const Patch d = sub(from_power(s.fa, b), from_power(s.fb, b));
    CHECK(d.rad >= 0x1p-60);
    for (double c : d.c)
        CHECK(std::fabs(c) <= 0x1p-66); // the exact p is below 2^-73 here
}

TEST_CASE("one root, no root, two roots: unique, none, undecided", "[certify][krawczyk]") {
    const System s;
    SECTION("a box around one root, the other 2^-34 away") {
        LadderCounts counts;
        const Box b = box_u(22, 23, 22, 23);
        const BallKrawczyk r = ball_krawczyk(s.p, s.q, b, LadderOptions{}, counts);
        REQUIRE(r.result == BallKrawczyk::unique);
        CHECK(r.prec == 128);
        CHECK(counts.ball == 1);
        CHECK(counts.by_prec[0] == 1);
        CHECK(holds_root(r.lo[0], r.hi[0]));
        CHECK(holds_root(r.lo[1], r.hi[1]));
        CHECK(r.hi[0] - r.lo[0] <= 0x1p-52); // contracted to two ulps of 1/2 (double ends)
        CHECK(r.hi[1] - r.lo[1] <= 0x1p-52);
    }
    SECTION("64 bits are too few for it, 128 enough") {
        const Box b = box_u(22, 23, 22, 23);
        LadderCounts c64;
        CHECK(ball_krawczyk(s.p, s.q, b, LadderOptions{64, 64, true}, c64).result ==
              BallKrawczyk::undecided);
        CHECK(c64.undecided == 1);
        LadderCounts c;
        const BallKrawczyk r = ball_krawczyk(s.p, s.q, b, LadderOptions{64, 1024, true}, c);
        CHECK(r.result == BallKrawczyk::unique);
        CHECK(r.prec == 128);
        CHECK(c.by_prec[1] == 1);
    }
    SECTION("the other root's mirror box") {
        LadderCounts counts;
        const BallKrawczyk r =
            ball_krawczyk(s.p, s.q, box_u(-23, -22, -23, -22), LadderOptions{}, counts);
        REQUIRE(r.result == BallKrawczyk::unique);
        CHECK(r.lo[0] < 0.5 - 22.627 * u);
        CHECK(r.hi[0] > 0.5 - 22.628 * u);
    }
    SECTION("a box next to the root holding none") {
        // Offsets (dx, dy) in [22, 23] x [23, 24] (units u): q = y - x vanishes only at the
        // corner (23, 23), where p = (2 * 23^2 - 2^10) u^2 > 0: no common zero.
        LadderCounts counts;
        const BallKrawczyk r =
            ball_krawczyk(s.p, s.q, box_u(22, 23, 23, 24), LadderOptions{}, counts);
        CHECK(r.result == BallKrawczyk::none);
        CHECK(counts.ball == 1);
    }
    SECTION("a box holding both roots stays undecided") {
        LadderCounts counts;
        const BallKrawczyk r =
            ball_krawczyk(s.p, s.q, box_u(-32, 32, -32, 32), LadderOptions{}, counts);
        CHECK(r.result == BallKrawczyk::undecided);
        CHECK(counts.undecided == 1);
        CHECK(counts.ball == 0);
    }
    SECTION("a double root (tangency) stays undecided at every precision") {
        const Polynomial p = Polynomial::parse("(x - 1/2)^2 + (y - 1/2)^2", 2);
        LadderCounts counts;
        const BallKrawczyk r = ball_krawczyk(p, s.q, box_u(-1, 3, -2, 1), LadderOptions{}, counts);
        CHECK(r.result == BallKrawczyk::undecided);
        CHECK(counts.undecided == 1);
    }
}

TEST_CASE("on a grown box, the answer is about the inner one", "[certify][krawczyk]") {
    const System s;
    const Box big = box_u(20, 24, 20, 24); // holds c + (t, t) only
    LadderCounts counts;
    // The root's offset 22.627 u: inside [22, 23], outside [23, 24] and [21, 22.5].
    const Box in = box_u(22, 23, 22, 23);
    BallKrawczyk r = ball_krawczyk(s.p, s.q, big, LadderOptions{}, counts, &in);
    REQUIRE(r.result == BallKrawczyk::unique);
    CHECK(holds_root(r.lo[0], r.hi[0]));
    const Box right = box_u(23, 24, 21, 23);
    CHECK(ball_krawczyk(s.p, s.q, big, LadderOptions{}, counts, &right).result ==
          BallKrawczyk::none);
    const Box below = box_u(21, 22.5, 21, 22.5);
    CHECK(ball_krawczyk(s.p, s.q, big, LadderOptions{}, counts, &below).result ==
          BallKrawczyk::none);
    CHECK(counts.ball == 3);
    // The inner box's side x = the double nearest the root's x: the root is within half an
    // ulp of 1/2 (2^-54) of it, out of reach of doubles, not of 128 bits.
    const double side = 0.5 + 22.627416997969522 * u; // 2^-36 sqrt 2 rounded
    const Box near{2, {0.5 + 22 * u, 0.5 + 22 * u, 0}, {side, 0.5 + 23 * u, 0}};
    r = ball_krawczyk(s.p, s.q, big, LadderOptions{}, counts, &near);
    CHECK(r.result != BallKrawczyk::undecided);
    // Which side of the line x = side the root lies on, decided exactly.
    const Rational a = Rational::from_double(side) - Rational(1, 2);
    const Rational t2 = inverse_pow2(71);
    CHECK((r.result == BallKrawczyk::unique) == (t2 < a * a));
}

TEST_CASE("ball_krawczyk refuses bad arguments", "[certify][krawczyk]") {
    const System s;
    LadderCounts counts;
    const Box b = box_u(0, 1, 0, 1);
    const Polynomial p3 = Polynomial::parse("x + y", 3);
    CHECK_THROWS_AS(ball_krawczyk(p3, s.q, b, LadderOptions{}, counts), std::invalid_argument);
    const Box out = box_u(0, 2, 0, 1);
    CHECK_THROWS_AS(ball_krawczyk(s.p, s.q, b, LadderOptions{}, counts, &out),
                    std::invalid_argument);
    CHECK_THROWS_AS(ball_krawczyk(s.p, s.q, b, LadderOptions{1, 64, true}, counts),
                    std::invalid_argument);
}

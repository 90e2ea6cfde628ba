// The exact oracle checked on its own, against FLINT's polynomial arithmetic (not against
// the Bernstein kernels it shares with the ball code): converting then splitting equals
// converting on the sub-box; patch values equal Polynomial::evaluate; the derivative,
// elevation, sums and sides equal the conversions of the derived polynomials; the control
// grid bounds the values.
#include "certify/exact/rational_patch.hpp"

#include "random_inputs.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace algvor;
using namespace algvor::test;

namespace {

constexpr int trials[max_vars] = {120, 80, 20};

template <class F> void for_random_cases(std::uint64_t salt, bool dyadic, F&& f) {
    auto rng = test_rng(salt);
    for (int nvars = 1; nvars <= max_vars; ++nvars)
        for (int trial = 0; trial < trials[nvars - 1]; ++trial) {
            const Polynomial p = random_polynomial(rng, nvars, random_degrees(rng, nvars, 8));
            const Box box = dyadic ? random_dyadic_box(rng, nvars) : random_box(rng, nvars);
            INFO("trial " << trial << ", p = " << p.str() << " on " << str(box));
            f(p, box, rng);
        }
}

std::array<int, max_vars> degrees_of(const RationalPatch& e) {
    return e.deg;
}

/// u with coordinate `axis` replaced by v.
std::array<Rational, max_vars> with(std::array<Rational, max_vars> u, int axis, const Rational& v) {
    u[std::size_t(axis)] = v;
    return u;
}

std::array<Rational, max_vars> random_unit_point(std::mt19937_64& rng, int nvars) {
    std::array<Rational, max_vars> u;
    for (int a = 0; a < nvars; ++a)
        u[std::size_t(a)] = random_closed_unit(rng);
    return u;
}

} // namespace

TEST_CASE("exact patches take the values of the polynomial", "[certify][exact]") {
    for_random_cases(11, false, [](const Polynomial& p, const Box& box, std::mt19937_64& rng) {
        const RationalPatch e = exact_from_power(p, box);
        for (int a = 0; a < p.nvars(); ++a)
            CHECK(e.deg[std::size_t(a)] == p.degree(a));
        for (int k = 0; k < 4; ++k) {
            const auto x = random_point(rng, box);
            INFO("point " << str(x, p.nvars()));
            CHECK(exact_evaluate(e, box, x.data()) == p.evaluate(x.data()));
        }
        // The corner coefficients are the values at the corners.
        std::array<Rational, max_vars> lo;
        for (int a = 0; a < p.nvars(); ++a)
            lo[std::size_t(a)] = Rational::from_double(box.lo[std::size_t(a)]);
        CHECK(e.c[0] == p.evaluate(lo.data()));
    });
}

TEST_CASE("exact split then convert equals convert on the sub-box", "[certify][exact]") {
    for_random_cases(12, true, [](const Polynomial& p, const Box& box, std::mt19937_64& rng) {
        const RationalPatch e = exact_from_power(p, box);
        const int axis = uniform_int(rng, 0, p.nvars() - 1);
        // Midpoint, and a dyadic t = j / 2^k, so that the split point is an exact double.
        const int k = uniform_int(rng, 1, 6), j = uniform_int(rng, 1, (1 << k) - 1);
        const Rational t(long(j), (unsigned long)(1) << k);
        INFO("axis " << axis << ", t = " << t.str());
        const double a = box.lo[std::size_t(axis)], b = box.hi[std::size_t(axis)];
        for (const bool mid : {true, false}) {
            RationalPatch lo, hi;
            const Rational tt = mid ? Rational(1, 2) : t;
            if (mid)
                exact_split(e, axis, lo, hi);
            else
                exact_split(e, axis, t, lo, hi);
            const Rational cut = Rational::from_double(a) + tt * exact_width(box, axis);
            const double cut_d = a + tt.to_double_down() * (b - a);
            REQUIRE(Rational::from_double(cut_d) == cut); // dyadic box: the cut is a double
            Box blo = box, bhi = box;
            blo.hi[std::size_t(axis)] = cut_d;
            bhi.lo[std::size_t(axis)] = cut_d;
            CHECK(lo.c == exact_from_power(p, blo).c);
            CHECK(hi.c == exact_from_power(p, bhi).c);
        }
    });
}

TEST_CASE("exact split at a rational t reparametrises the patch", "[certify][exact]") {
    for_random_cases(13, false, [](const Polynomial& p, const Box& box, std::mt19937_64& rng) {
        const RationalPatch e = exact_from_power(p, box);
        const int axis = uniform_int(rng, 0, p.nvars() - 1);
        const Rational t = random_open_unit(rng);
        RationalPatch lo, hi;
        exact_split(e, axis, t, lo, hi);
        for (int k = 0; k < 3; ++k) {
            const auto u = random_unit_point(rng, p.nvars());
            const Rational& ua = u[std::size_t(axis)];
            INFO("axis " << axis << ", t = " << t.str() << ", u = " << str(u, p.nvars()));
            // lo(u) = e(.., t u, ..), hi(u) = e(.., t + (1 - t) u, ..).
            CHECK(exact_evaluate_unit(lo, u.data()) ==
                  exact_evaluate_unit(e, with(u, axis, t * ua).data()));
            CHECK(exact_evaluate_unit(hi, u.data()) ==
                  exact_evaluate_unit(e, with(u, axis, t + (Rational(1) - t) * ua).data()));
        }
    });
}

TEST_CASE("exact derivative, elevation and sums match the polynomial operations",
          "[certify][exact]") {
    for_random_cases(14, false, [](const Polynomial& p, const Box& box, std::mt19937_64& rng) {
        const int n = p.nvars();
        const RationalPatch e = exact_from_power(p, box);
        const int axis = uniform_int(rng, 0, n - 1);
        INFO("axis " << axis);

        Polynomial dp(n);
        fmpq_mpoly_derivative(dp.get(), p.get(), slong(axis), p.ctx());
        const RationalPatch de = exact_derivative(e, axis, exact_width(box, axis));
        CHECK(de.c == exact_from_power(dp, box, degrees_of(de)).c);

        std::array<int, max_vars> up{0, 0, 0};
        for (int a = 0; a < n; ++a)
            up[std::size_t(a)] = e.deg[std::size_t(a)] + uniform_int(rng, 0, 3);
        INFO("elevated to " << str(up, n));
        CHECK(exact_elevate(e, up).c == exact_from_power(p, box, up).c);

        const Polynomial q = random_polynomial(rng, n, random_degrees(rng, n, 8));
        INFO("q = " << q.str());
        const RationalPatch eq = exact_from_power(q, box);
        const RationalPatch sum = exact_add(e, eq), diff = exact_sub(e, eq);
        CHECK(sum.c == exact_from_power(p + q, box, sum.deg).c);
        CHECK(diff.c == exact_from_power(p - q, box, diff.deg).c);
    });
}

TEST_CASE("exact sides are the polynomial on the box's sides", "[certify][exact]") {
    for_random_cases(15, false, [](const Polynomial& p, const Box& box, std::mt19937_64& rng) {
        const int n = p.nvars();
        const RationalPatch e = exact_from_power(p, box);
        const int axis = uniform_int(rng, 0, n - 1), side = uniform_int(rng, 0, 1);
        const RationalPatch r = exact_restrict_to_side(e, axis, side);
        INFO("axis " << axis << ", side " << side);
        REQUIRE(r.nvars == (n > 1 ? n - 1 : 1));
        for (int k = 0; k < 3; ++k) {
            const auto x = random_point(rng, box);
            const double end = side ? box.hi[std::size_t(axis)] : box.lo[std::size_t(axis)];
            const auto xs = with(x, axis, Rational::from_double(end));
            // The side's parameters: those of x without the axis.
            std::array<Rational, max_vars> u;
            int m = 0;
            for (int a = 0; a < n; ++a) {
                if (a == axis)
                    continue;
                const Rational lo = Rational::from_double(box.lo[std::size_t(a)]);
                u[std::size_t(m++)] = (x[std::size_t(a)] - lo) / exact_width(box, a);
            }
            INFO("point " << str(xs, n));
            CHECK(exact_evaluate_unit(r, u.data()) == p.evaluate(xs.data()));
        }
    });
}

TEST_CASE("exact control grid bounds and signs", "[certify][exact]") {
    for_random_cases(16, false, [](const Polynomial& p, const Box& box, std::mt19937_64& rng) {
        const RationalPatch e = exact_from_power(p, box);
        const Rational lo = exact_min_coefficient(e), hi = exact_max_coefficient(e);
        for (int k = 0; k < 4; ++k) {
            const auto x = random_point(rng, box);
            const Rational v = p.evaluate(x.data());
            INFO("point " << str(x, p.nvars()) << ", value " << v.str());
            CHECK(lo <= v);
            CHECK(v <= hi);
        }
        const Sign s = exact_sign(e);
        if (s == Sign::positive)
            CHECK(Rational(0) < lo);
        if (s == Sign::negative)
            CHECK(hi < Rational(0));
    });
    const Box box{2, {-1, -1, 0}, {1, 1, 0}};
    auto sign_of = [&](const char* text) {
        return exact_sign(exact_from_power(Polynomial::parse(text, 2), box));
    };
    CHECK(sign_of("3 + x^2 + y^2") == Sign::positive);
    CHECK(sign_of("-2 - x*y") == Sign::negative);
    CHECK(sign_of("0") == Sign::zero);
    CHECK(sign_of("x*y") == Sign::unknown);
    // Non-negative, zero at the origin: its control grid has negative entries.
    CHECK(sign_of("x^2 + y^2") == Sign::unknown);
    // (x - 1/2)^2 + 1/100 is positive on [0, 1], but its degree-2 control grid there is
    // (26/100, -24/100, 26/100); after one split both halves' grids are positive.
    const Box unit{1, {0, 0, 0}, {1, 0, 0}};
    const RationalPatch near = exact_from_power(Polynomial::parse("(x - 1/2)^2 + 1/100", 1), unit);
    CHECK(exact_sign(near) == Sign::unknown);
    RationalPatch l, h;
    exact_split(near, 0, l, h);
    CHECK(exact_sign(l) == Sign::positive);
    CHECK(exact_sign(h) == Sign::positive);
}

TEST_CASE("exact patch operations reject invalid arguments", "[certify][exact]") {
    const Polynomial p = Polynomial::parse("x^2 + y", 2);
    const Box box{2, {0, 0, 0}, {1, 1, 0}};
    const RationalPatch e = exact_from_power(p, box);
    RationalPatch lo, hi;
    CHECK_THROWS_AS(exact_from_power(p, Box{1, {0, 0, 0}, {1, 0, 0}}), std::invalid_argument);
    CHECK_THROWS_AS(exact_from_power(Polynomial::parse("y", 2).pow(max_degree + 1), box),
                    std::invalid_argument);
    CHECK_THROWS_AS(exact_split(e, -1, lo, hi), std::invalid_argument);
    CHECK_THROWS_AS(exact_split(e, 0, Rational(0), lo, hi), std::invalid_argument);
    CHECK_THROWS_AS(exact_restrict_to_side(e, 1, -1), std::invalid_argument);
    CHECK_THROWS_AS(exact_derivative(e, 0, Rational(0)), std::invalid_argument);
    CHECK_THROWS_AS(exact_elevate(e, {2, 0, 0}), std::invalid_argument);
    CHECK_THROWS_AS(exact_width(box, 2), std::invalid_argument);
    const Rational outside[2] = {Rational(1, 2), Rational(3, 2)};
    CHECK_THROWS_AS(exact_evaluate(e, box, outside), std::invalid_argument);
    CHECK_THROWS_AS(exact_evaluate_unit(e, outside), std::invalid_argument);
}

// The generic Bernstein kernels (algebra/bernstein/kernel.hpp) run with RationalArith are
// the oracle of the double patch tests; here they are checked against what does not use
// them: Polynomial values (FLINT), the Bernstein basis summed from its definition, FLINT's
// derivative, and conversion over the sub-box. Every comparison is an exact equality.
#include "oracle.hpp"

#include "algebra/bernstein/kernel.hpp"

#include <catch2/catch.hpp>

using namespace algvor;
using namespace algvor::test;

namespace {

constexpr int cases = 150;

Rational random_open_unit_rational(Rng& rng) {
    const long q = uniform_int(rng, 2, 1000);
    return Rational(uniform_int(rng, 1, q - 1), (unsigned long)q);
}

} // namespace

TEST_CASE("binomial(n, k) is Pascal's triangle up to max_degree", "[kernel]") {
    std::vector<long> row{1};
    for (int n = 0; n <= max_degree; ++n) {
        for (int k = 0; k <= n; ++k)
            CHECK(kernel::binomial(n, k) == row[std::size_t(k)]);
        CHECK(kernel::binomial(n, -1) == 0);
        CHECK(kernel::binomial(n, n + 1) == 0);
        std::vector<long> next(row.size() + 1, 1);
        for (std::size_t k = 1; k < row.size(); ++k)
            next[k] = row[k - 1] + row[k];
        row = next;
    }
}

TEST_CASE("exact conversion: the Bernstein form has the polynomial's values", "[kernel][oracle]") {
    Rng rng = make_rng(0x4b01);
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        const Grid<Rational> b = exact_bernstein(power, eb);
        const Polynomial p = polynomial_from_dense(power);
        REQUIRE(same_shape(b, power.nvars, power.deg));
        for (int j = 0; j < 3; ++j) {
            std::array<Rational, max_vars> t;
            for (int a = 0; a < power.nvars; ++a)
                t[std::size_t(a)] = random_unit_rational(rng);
            const auto x = eb.point(t);
            const Rational want = p.evaluate(x.data());
            const Rational got = bernstein_value(b, t);
            std::string msg;
            if (!(got == want))
                msg = "Bernstein sum " + got.str() + " != value " + want.str() +
                      describe(power, box, i);
            CHECK(msg == "");
        }
    }
}

TEST_CASE("exact split equals the exact conversion on each half box", "[kernel][split]") {
    Rng rng = make_rng(0x4b02);
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        const Grid<Rational> b = exact_bernstein(power, eb);
        const int axis = int(uniform_int(rng, 0, power.nvars - 1));
        Grid<Rational> lo, hi;
        // Midpoint.
        kernel::split(RationalArith{}, b, axis, nullptr, nullptr, lo, hi);
        const Rational half(1, 2);
        std::string msg = equality_failure(lo, exact_bernstein(power, eb.part(axis, 0, half)));
        if (msg.empty())
            msg = equality_failure(hi, exact_bernstein(power, eb.part(axis, half, 1)));
        if (!msg.empty())
            msg += "\nmidpoint split, axis " + std::to_string(axis) + describe(power, box, i);
        CHECK(msg == "");
        // A random rational t.
        const Rational t = random_open_unit_rational(rng), s = Rational(1) - t;
        kernel::split(RationalArith{}, b, axis, &s, &t, lo, hi);
        msg = equality_failure(lo, exact_bernstein(power, eb.part(axis, 0, t)));
        if (msg.empty())
            msg = equality_failure(hi, exact_bernstein(power, eb.part(axis, t, 1)));
        if (!msg.empty())
            msg += "\nsplit at t = " + t.str() + ", axis " + std::to_string(axis) +
                   describe(power, box, i);
        CHECK(msg == "");
    }
}

TEST_CASE("exact derivative equals the conversion of FLINT's derivative", "[kernel][derivative]") {
    Rng rng = make_rng(0x4b03);
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        const Grid<Rational> b = exact_bernstein(power, eb);
        const int axis = int(uniform_int(rng, 0, power.nvars - 1));
        Grid<Rational> d;
        kernel::derivative(RationalArith{}, b, axis, d);
        // d/du = w d/dx: divide by the width to get the coefficients of d/dx.
        for (auto& v : d.c)
            v = v / eb.w[std::size_t(axis)];
        const Polynomial dp = derivative(polynomial_from_dense(power), axis);
        const Grid<Rational> want = exact_bernstein(dp.dense(d.deg), eb);
        std::string msg = equality_failure(d, want);
        if (!msg.empty())
            msg += "\naxis " + std::to_string(axis) + describe(power, box, i);
        CHECK(msg == "");
    }
}

TEST_CASE("exact elevation and addition equal the conversion at the higher degree",
          "[kernel][elevate]") {
    Rng rng = make_rng(0x4b04);
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        Grid<Rational> e = exact_bernstein(power, eb);
        auto deg = power.deg;
        for (int a = 0; a < power.nvars; ++a) {
            deg[std::size_t(a)] += int(uniform_int(rng, 0, 3));
            Grid<Rational> next;
            kernel::elevate(RationalArith{}, e, a, deg[std::size_t(a)], next);
            e = std::move(next);
        }
        std::string msg = equality_failure(e, exact_bernstein(pad(power, deg), eb));
        if (!msg.empty())
            msg += describe(power, box, i);
        CHECK(msg == "");
        // Addition of two grids of one shape is the conversion of the sum.
        Grid<Rational> other = power;
        for (auto& c : other.c)
            c = random_coefficient(rng);
        Grid<Rational> sum_power = power;
        for (std::size_t k = 0; k < sum_power.c.size(); ++k)
            sum_power.c[k] = power.c[k] - other.c[k];
        Grid<Rational> diff;
        kernel::add(RationalArith{}, exact_bernstein(power, eb), exact_bernstein(other, eb), true,
                    diff);
        msg = equality_failure(diff, exact_bernstein(sum_power, eb));
        if (!msg.empty())
            msg += describe(power, box, i);
        CHECK(msg == "");
    }
}

TEST_CASE("exact restriction to a side equals the conversion of the restricted polynomial",
          "[kernel][restrict]") {
    Rng rng = make_rng(0x4b05);
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        const Grid<Rational> b = exact_bernstein(power, eb);
        const int axis = int(uniform_int(rng, 0, power.nvars - 1));
        const int side = int(uniform_int(rng, 0, 1));
        const Grid<Rational> r = kernel::restrict_to_side(b, axis, side);
        const auto a = std::size_t(axis);
        const Rational at = side ? eb.lo[a] + eb.w[a] : eb.lo[a];
        const Grid<Rational> want =
            exact_bernstein(restrict_dense(power, axis, at), eb.without(axis));
        std::string msg = equality_failure(r, want);
        if (!msg.empty())
            msg += "\naxis " + std::to_string(axis) + " side " + std::to_string(side) +
                   describe(power, box, i);
        CHECK(msg == "");
    }
}

TEST_CASE("exact de Casteljau evaluation equals the polynomial's value", "[kernel][evaluate]") {
    Rng rng = make_rng(0x4b06);
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        const Grid<Rational> b = exact_bernstein(power, eb);
        const Polynomial p = polynomial_from_dense(power);
        std::array<Rational, max_vars> t, s;
        for (std::size_t a = 0; a < std::size_t(power.nvars); ++a) {
            t[a] = random_unit_rational(rng);
            s[a] = Rational(1) - t[a];
        }
        const Rational got = kernel::evaluate(RationalArith{}, b, s.data(), t.data());
        const auto x = eb.point(t);
        const Rational want = p.evaluate(x.data());
        std::string msg;
        if (!(got == want))
            msg = got.str() + " != " + want.str() + describe(power, box, i);
        CHECK(msg == "");
    }
}

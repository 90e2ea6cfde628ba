#include "certify/arb/ball_patch.hpp"

#include "algebra/bernstein/kernel.hpp"
#include "certify/detail/checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace algvor {

using detail::check_axis;
using detail::check_prec;

BallPatch ball_from_power(const Polynomial& p, const Box& box, slong prec,
                          std::array<int, max_vars> min_deg) {
    check_prec(prec, "ball_from_power");
    detail::check_box(box, p.nvars(), "ball_from_power");
    detail::check_power_degrees(p, min_deg, "ball_from_power");
    const BallArith ar{prec};
    const Grid<Rational> q = p.dense(min_deg);
    BallPatch power(q.nvars, q.deg);
    for (std::size_t k = 0; k < q.c.size(); ++k)
        arb_set_fmpq(power.c[k].get(), q.c[k].get(), prec);
    Ball lo[max_vars], w[max_vars];
    for (int a = 0; a < box.nvars; ++a) {
        lo[a] = Ball::from_double(box.lo[std::size_t(a)]);
        ar.sub(w[a], Ball::from_double(box.hi[std::size_t(a)]), lo[a]);
    }
    BallPatch out;
    kernel::power_to_bernstein(ar, power, lo, w, out);
    return out;
}

BallPatch ball_from_patch(const Patch& p) {
    if (!std::isfinite(p.rad) || p.rad < 0)
        detail::fail("ball_from_patch", "radius is not a finite non-negative number");
    BallPatch out(p.nvars, p.deg);
    for (std::size_t k = 0; k < p.c.size(); ++k) {
        if (!std::isfinite(p.c[k]))
            detail::fail("ball_from_patch", "non-finite coefficient");
        arb_set_d(out.c[k].get(), p.c[k]);
        mag_set_d(arb_radref(out.c[k].get()), p.rad); // rounds up
    }
    return out;
}

void ball_split(const BallPatch& p, int axis, slong prec, BallPatch& lo, BallPatch& hi) {
    check_prec(prec, "ball_split");
    check_axis(p.nvars, axis, "ball_split");
    kernel::split(BallArith{prec}, p, axis, nullptr, nullptr, lo, hi);
}

void ball_split(const BallPatch& p, int axis, const Rational& t, slong prec, BallPatch& lo,
                BallPatch& hi) {
    check_prec(prec, "ball_split");
    check_axis(p.nvars, axis, "ball_split");
    if (!(Rational(0) < t && t < Rational(1)))
        detail::fail("ball_split", "t must lie in (0, 1)");
    // t and s = 1 - t are formed exactly and each rounded once: the balls contain both.
    const Ball tb = Ball::from_rational(t, prec);
    const Ball sb = Ball::from_rational(Rational(1) - t, prec);
    kernel::split(BallArith{prec}, p, axis, &sb, &tb, lo, hi);
}

BallPatch ball_restrict_to_side(const BallPatch& p, int axis, int side) {
    check_axis(p.nvars, axis, "ball_restrict_to_side");
    detail::check_side(side, "ball_restrict_to_side");
    return kernel::restrict_to_side<Ball>(p, axis, side);
}

namespace {
/// The kernel's derivative in u_axis; the caller divides by the width.
BallPatch unit_derivative(const BallPatch& p, int axis, slong prec) {
    BallPatch r;
    kernel::derivative(BallArith{prec}, p, axis, r);
    return r;
}
} // namespace

BallPatch ball_derivative(const BallPatch& p, int axis, const Rational& width, slong prec) {
    check_prec(prec, "ball_derivative");
    check_axis(p.nvars, axis, "ball_derivative");
    if (!(Rational(0) < width))
        detail::fail("ball_derivative", "width must be positive");
    BallPatch r = unit_derivative(p, axis, prec);
    // Divide by width = num / den as a multiplication by den and a division by num: two
    // roundings of the coefficient, none of 1 / width.
    const fmpq* w = width.get();
    for (Ball& v : r.c) {
        arb_mul_fmpz(v.get(), v.get(), fmpq_denref(w), prec);
        arb_div_fmpz(v.get(), v.get(), fmpq_numref(w), prec);
    }
    return r;
}

BallPatch ball_derivative(const BallPatch& p, int axis, double width, slong prec) {
    check_prec(prec, "ball_derivative");
    check_axis(p.nvars, axis, "ball_derivative");
    if (!(width > 0) || !std::isfinite(width))
        detail::fail("ball_derivative", "width must be positive and finite");
    BallPatch r = unit_derivative(p, axis, prec);
    const Ball w = Ball::from_double(width); // exact
    for (Ball& v : r.c)
        arb_div(v.get(), v.get(), w.get(), prec);
    return r;
}

BallPatch ball_elevate(const BallPatch& p, std::array<int, max_vars> deg, slong prec) {
    check_prec(prec, "ball_elevate");
    detail::check_elevation(p, deg, "ball_elevate");
    BallPatch r = p;
    for (int a = 0; a < p.nvars; ++a) {
        if (deg[std::size_t(a)] == r.deg[std::size_t(a)])
            continue;
        BallPatch out;
        kernel::elevate(BallArith{prec}, r, a, deg[std::size_t(a)], out);
        r = std::move(out);
    }
    return r;
}

namespace {
BallPatch add_sub(const BallPatch& a, const BallPatch& b, slong prec, bool minus,
                  const char* what) {
    check_prec(prec, what);
    const auto d = detail::common_degrees(a, b, what);
    BallPatch r;
    if (a.deg == d && b.deg == d) {
        kernel::add(BallArith{prec}, a, b, minus, r);
    } else {
        const BallPatch ea = ball_elevate(a, d, prec), eb = ball_elevate(b, d, prec);
        kernel::add(BallArith{prec}, ea, eb, minus, r);
    }
    return r;
}
} // namespace

BallPatch ball_add(const BallPatch& a, const BallPatch& b, slong prec) {
    return add_sub(a, b, prec, false, "ball_add");
}
BallPatch ball_sub(const BallPatch& a, const BallPatch& b, slong prec) {
    return add_sub(a, b, prec, true, "ball_sub");
}

double ball_min_bound(const BallPatch& p) {
    double m = std::numeric_limits<double>::infinity();
    for (const Ball& v : p.c)
        m = std::min(m, v.to_interval().lo);
    return m;
}

double ball_max_bound(const BallPatch& p) {
    double m = -std::numeric_limits<double>::infinity();
    for (const Ball& v : p.c)
        m = std::max(m, v.to_interval().hi);
    return m;
}

Sign ball_sign(const BallPatch& p) {
    auto all = [&](auto pred) {
        return std::all_of(p.c.begin(), p.c.end(),
                           [&](const Ball& v) { return pred(v.get()) != 0; });
    };
    if (all([](arb_srcptr v) { return arb_is_positive(v); }))
        return Sign::positive;
    if (all([](arb_srcptr v) { return arb_is_negative(v); }))
        return Sign::negative;
    if (all([](arb_srcptr v) { return arb_is_zero(v); }))
        return Sign::zero;
    return Sign::unknown;
}

Ball ball_evaluate_unit(const BallPatch& p, const Rational* t, slong prec) {
    check_prec(prec, "ball_evaluate_unit");
    Ball tb[max_vars], sb[max_vars];
    for (int a = 0; a < p.nvars; ++a) {
        if (!(Rational(0) <= t[a] && t[a] <= Rational(1)))
            detail::fail("ball_evaluate_unit", "t outside [0, 1] on axis " + std::to_string(a));
        tb[a] = Ball::from_rational(t[a], prec);
        sb[a] = Ball::from_rational(Rational(1) - t[a], prec);
    }
    return kernel::evaluate(BallArith{prec}, p, sb, tb);
}

Ball ball_evaluate(const BallPatch& p, const Box& box, const Rational* point, slong prec) {
    check_prec(prec, "ball_evaluate");
    detail::check_box(box, p.nvars, "ball_evaluate");
    Rational t[max_vars];
    for (int a = 0; a < p.nvars; ++a) {
        const Rational lo = Rational::from_double(box.lo[std::size_t(a)]);
        const Rational hi = Rational::from_double(box.hi[std::size_t(a)]);
        if (!(lo <= point[a] && point[a] <= hi))
            detail::fail("ball_evaluate", "point outside the box on axis " + std::to_string(a));
        t[a] = lo == hi ? Rational(0) : (point[a] - lo) / (hi - lo);
    }
    return ball_evaluate_unit(p, t, prec);
}

} // namespace algvor

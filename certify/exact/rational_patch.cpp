#include "certify/exact/rational_patch.hpp"

#include "algebra/bernstein/kernel.hpp"
#include "certify/detail/checks.hpp"

#include <algorithm>

namespace algvor {

using detail::check_axis;

Rational exact_width(const Box& box, int axis) {
    check_axis(box.nvars, axis, "exact_width");
    return Rational::from_double(box.hi[std::size_t(axis)]) -
           Rational::from_double(box.lo[std::size_t(axis)]);
}

RationalPatch exact_from_power(const Polynomial& p, const Box& box,
                               std::array<int, max_vars> min_deg) {
    detail::check_box(box, p.nvars(), "exact_from_power");
    detail::check_power_degrees(p, min_deg, "exact_from_power");
    Rational lo[max_vars], w[max_vars];
    for (int a = 0; a < box.nvars; ++a) {
        lo[a] = Rational::from_double(box.lo[std::size_t(a)]);
        w[a] = exact_width(box, a);
    }
    RationalPatch out;
    kernel::power_to_bernstein(RationalArith{}, p.dense(min_deg), lo, w, out);
    return out;
}

void exact_split(const RationalPatch& p, int axis, RationalPatch& lo, RationalPatch& hi) {
    check_axis(p.nvars, axis, "exact_split");
    kernel::split(RationalArith{}, p, axis, nullptr, nullptr, lo, hi);
}

void exact_split(const RationalPatch& p, int axis, const Rational& t, RationalPatch& lo,
                 RationalPatch& hi) {
    check_axis(p.nvars, axis, "exact_split");
    if (!(Rational(0) < t && t < Rational(1)))
        detail::fail("exact_split", "t must lie in (0, 1)");
    const Rational s = Rational(1) - t;
    kernel::split(RationalArith{}, p, axis, &s, &t, lo, hi);
}

RationalPatch exact_restrict_to_side(const RationalPatch& p, int axis, int side) {
    check_axis(p.nvars, axis, "exact_restrict_to_side");
    detail::check_side(side, "exact_restrict_to_side");
    return kernel::restrict_to_side<Rational>(p, axis, side);
}

RationalPatch exact_derivative(const RationalPatch& p, int axis, const Rational& width) {
    check_axis(p.nvars, axis, "exact_derivative");
    if (!(Rational(0) < width))
        detail::fail("exact_derivative", "width must be positive");
    RationalPatch r;
    kernel::derivative(RationalArith{}, p, axis, r);
    for (Rational& v : r.c)
        fmpq_div(v.get(), v.get(), width.get());
    return r;
}

RationalPatch exact_elevate(const RationalPatch& p, std::array<int, max_vars> deg) {
    detail::check_elevation(p, deg, "exact_elevate");
    RationalPatch r = p;
    for (int a = 0; a < p.nvars; ++a) {
        if (deg[std::size_t(a)] == r.deg[std::size_t(a)])
            continue;
        RationalPatch out;
        kernel::elevate(RationalArith{}, r, a, deg[std::size_t(a)], out);
        r = std::move(out);
    }
    return r;
}

namespace {
RationalPatch add_sub(const RationalPatch& a, const RationalPatch& b, bool minus,
                      const char* what) {
    const auto d = detail::common_degrees(a, b, what);
    RationalPatch r;
    if (a.deg == d && b.deg == d) {
        kernel::add(RationalArith{}, a, b, minus, r);
    } else {
        kernel::add(RationalArith{}, exact_elevate(a, d), exact_elevate(b, d), minus, r);
    }
    return r;
}
} // namespace

RationalPatch exact_add(const RationalPatch& a, const RationalPatch& b) {
    return add_sub(a, b, false, "exact_add");
}
RationalPatch exact_sub(const RationalPatch& a, const RationalPatch& b) {
    return add_sub(a, b, true, "exact_sub");
}

Rational exact_min_coefficient(const RationalPatch& p) {
    return *std::min_element(p.c.begin(), p.c.end());
}

Rational exact_max_coefficient(const RationalPatch& p) {
    return *std::max_element(p.c.begin(), p.c.end());
}

Sign exact_sign(const RationalPatch& p) {
    auto all = [&](auto pred) { return std::all_of(p.c.begin(), p.c.end(), pred); };
    if (all([](const Rational& v) { return v.sign() > 0; }))
        return Sign::positive;
    if (all([](const Rational& v) { return v.sign() < 0; }))
        return Sign::negative;
    if (all([](const Rational& v) { return v.sign() == 0; }))
        return Sign::zero;
    return Sign::unknown;
}

Rational exact_evaluate_unit(const RationalPatch& p, const Rational* t) {
    Rational s[max_vars];
    for (int a = 0; a < p.nvars; ++a) {
        if (!(Rational(0) <= t[a] && t[a] <= Rational(1)))
            detail::fail("exact_evaluate_unit", "t outside [0, 1] on axis " + std::to_string(a));
        s[a] = Rational(1) - t[a];
    }
    return kernel::evaluate(RationalArith{}, p, s, t);
}

Rational exact_evaluate(const RationalPatch& p, const Box& box, const Rational* point) {
    detail::check_box(box, p.nvars, "exact_evaluate");
    Rational t[max_vars];
    for (int a = 0; a < p.nvars; ++a) {
        const Rational lo = Rational::from_double(box.lo[std::size_t(a)]);
        const Rational hi = Rational::from_double(box.hi[std::size_t(a)]);
        if (!(lo <= point[a] && point[a] <= hi))
            detail::fail("exact_evaluate", "point outside the box on axis " + std::to_string(a));
        t[a] = lo == hi ? Rational(0) : (point[a] - lo) / (hi - lo);
    }
    return exact_evaluate_unit(p, t);
}

} // namespace algvor

// Error analysis of the double operations. Notation: u = 2^-53, M = max |c_k| of the input,
// n the degree along the axis concerned. Inputs within rad of the exact coefficients give
// outputs within rad' of the exact outputs, because every operation is linear with weights
// whose absolute values sum to at most 1 (split, elevation) or that are bounded as stated.
#include "algebra/bernstein/patch.hpp"

#include "algebra/bernstein/kernel.hpp"
#include "algebra/exact/rational.hpp"
#include "algebra/numeric/interval_ops.hpp"
#include "algebra/numeric/rounding.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>


namespace algvor {

namespace {

/// Plain round-to-nearest doubles: the midpoint computation of a Patch.
struct DoubleArith {
    using num = double;
    void zero(num& r) const { r = 0; }
    void set(num& r, const num& a) const { r = a; }
    void set_si(num& r, long k) const { r = double(k); }
    void add(num& r, const num& a, const num& b) const { r = a + b; }
    void sub(num& r, const num& a, const num& b) const { r = a - b; }
    void mul(num& r, const num& a, const num& b) const { r = a * b; }
    void mul_si(num& r, const num& a, long k) const { r = a * double(k); }
    void div_si(num& r, const num& a, long k) const { r = a / double(k); }
    void half_sum(num& r, const num& a, const num& b) const { r = (a + b) * 0.5; }
    void combine(num& r, const num& a, const num& s, const num& b, const num& t) const {
        r = s * a + t * b;
    }
};

double max_abs(const GridStorage<double>& c) {
    double m = 0;
    for (double v : c)
        m = std::max(m, std::fabs(v));
    return m;
}

using patch_detail::growth;
using patch_detail::half_radius22;
using patch_detail::is_quadratic;
using patch_detail::split22;

Patch from_intervals(const Grid<Interval>& g) {
    Patch p(g.nvars, g.deg);
    double rad = 0;
    {
        UpwardRounding up_guard;
        for (std::size_t k = 0; k < g.c.size(); ++k) {
            const Interval& v = g.c[k];
            if (!std::isfinite(v.lo) || !std::isfinite(v.hi))
                throw std::overflow_error("Bernstein conversion overflowed the double range");
            const double m = 0.5 * v.lo + 0.5 * v.hi;
            p.c[k] = m;
            rad = std::max(rad, std::max(v.hi - m, m - v.lo)); // rounded up
        }
    }
    p.rad = rad;
    return p;
}

} // namespace

Patch from_power(const Grid<Interval>& power, const Box& box) {
    if (box.nvars != power.nvars)
        throw std::invalid_argument("from_power: box and polynomial differ in variables");
    Grid<Interval> bern;
    {
        UpwardRounding up_guard;
        Interval lo[max_vars], w[max_vars];
        for (int a = 0; a < box.nvars; ++a) {
            lo[a] = Interval::point(box.lo[std::size_t(a)]);
            w[a] = iops::sub(Interval::point(box.hi[std::size_t(a)]), lo[a]);
        }
        kernel::power_to_bernstein(iops::Arith{}, power, lo, w, bern);
    }
    return from_intervals(bern);
}

Patch from_power_on_line(const Grid<Interval>& power, int fixed_axis, double c, double lo,
                         double hi) {
    if (power.nvars != 2 || (fixed_axis != 0 && fixed_axis != 1))
        throw std::invalid_argument("from_power_on_line: a 2-variable polynomial is needed");
    const int free_axis = 1 - fixed_axis;
    const int nf = power.deg[std::size_t(free_axis)], nc = power.deg[std::size_t(fixed_axis)];
    Grid<Interval> g(1, {nf, 0, 0}), bern;
    UpwardRounding up_guard;
    const Interval cc = Interval::point(c);
    for (int j = 0; j <= nf; ++j) {
        Interval acc{0, 0};
        for (int i = nc; i >= 0; --i) {
            const Interval& a = fixed_axis == 0 ? power.at(i, j) : power.at(j, i);
            acc = iops::add(iops::mul(acc, cc), a);
        }
        g.c[std::size_t(j)] = acc;
    }
    const Interval l = Interval::point(lo), w = iops::sub(Interval::point(hi), l);
    if (nf == 2) {
        // power_to_bernstein unrolled for a quadratic (segments of the common fields): the
        // Taylor shift q(u) = g(l + w u) and b = (q0, q0 + q1/2, q0 + q1 + q2), with the
        // kernel's operations in the kernel's order (its products and sums with exact zeros
        // and its exact binomial weights 1/1 and 2/2 dropped), so the enclosure is the same.
        const Interval a0 = g.c[0], a1 = g.c[1], a2 = g.c[2];
        const Interval t = iops::add(iops::mul(a2, l), a1); // q0 after two Horner steps
        const Interval q2 = iops::mul(iops::mul(a2, w), w);
        const Interval q1 = iops::add(iops::mul(iops::mul(a2, w), l), iops::mul(t, w));
        const Interval q0 = iops::add(iops::mul(t, l), a0);
        bern.reshape(1, {2, 0, 0});
        bern.c[0] = q0;
        bern.c[1] = iops::add(q0, {-((-q1.lo) / 2.0), q1.hi / 2.0});
        bern.c[2] = iops::add(iops::add(q0, q1), q2);
    } else {
        kernel::power_to_bernstein(iops::Arith{}, g, &l, &w, bern);
    }
    return from_intervals(bern); // its guard nests in this one
}

const char* to_string(Sign s) {
    switch (s) {
    case Sign::negative:
        return "negative";
    case Sign::zero:
        return "zero";
    case Sign::positive:
        return "positive";
    case Sign::unknown:
        break;
    }
    return "unknown";
}

Patch from_power(const Grid<double>& power, const Box& box) {
    Grid<Interval> g(power.nvars, power.deg);
    for (std::size_t k = 0; k < g.c.size(); ++k) {
        if (!std::isfinite(power.c[k]))
            throw std::invalid_argument("from_power: non-finite coefficient");
        g.c[k] = Interval::point(power.c[k]);
    }
    return from_power(g, box);
}

Patch from_power(const Polynomial& p, const Box& box, std::array<int, max_vars> min_deg) {
    // The input is exact: convert exactly, then round. Interval arithmetic through the Taylor
    // shift can lose many digits (roots far from the origin: rad 1e7 where max |b| is 44);
    // the exact route leaves one rounding per coefficient.
    const Grid<Rational> q = p.dense(min_deg);
    if (box.nvars != q.nvars)
        throw std::invalid_argument("from_power: box and polynomial differ in variables");
    Rational lo[max_vars], w[max_vars];
    for (int a = 0; a < box.nvars; ++a) {
        lo[a] = Rational::from_double(box.lo[std::size_t(a)]);
        w[a] = Rational::from_double(box.hi[std::size_t(a)]) - lo[a];
    }
    Grid<Rational> bern;
    kernel::power_to_bernstein(RationalArith{}, q, lo, w, bern);
    Patch r(q.nvars, q.deg);
    double rad = 0;
    for (std::size_t k = 0; k < bern.c.size(); ++k) {
        const double c = bern.c[k].to_double_down();
        if (!std::isfinite(c) || !std::isfinite(bern.c[k].to_double_up()))
            throw std::overflow_error("Bernstein conversion overflowed the double range");
        r.c[k] = c;
        Rational err = bern.c[k] - Rational::from_double(c); // >= 0
        rad = std::max(rad, err.to_double_up());
    }
    r.rad = rad;
    return r;
}

void split(const Patch& p, int axis, Patch& lo, Patch& hi) {
    if (p.nvars == 2 && p.deg[0] == 2 && p.deg[1] == 2 && (axis == 0 || axis == 1)) {
        // The quadratic fields' patches (most of the subdivision's splits). (A pool's patches
        // are of that shape already: told from the degrees alone.)
        if (!is_quadratic(lo))
            lo.reshape(2, p.deg);
        if (!is_quadratic(hi))
            hi.reshape(2, p.deg);
        split22<true, true>(p.c.data(), axis, lo.c.data(), hi.c.data());
        lo.rad = hi.rad = half_radius22(p);
        return;
    }
    // Per level: fl((a + b) / 2) errs by at most u |result| + eta/2; the inherited radius is
    // carried unchanged.
    kernel::split(DoubleArith{}, p, axis, nullptr, nullptr, lo, hi);
    const double n = p.deg[std::size_t(axis)];
    const double e = up(up(n * unit_roundoff * max_abs(p.c)) * growth) + n * eta;
    lo.rad = hi.rad = up(p.rad + e);
}

void split(const Patch& p, int axis, double t, Patch& lo, Patch& hi) {
    if (!(t > 0 && t < 1))
        throw std::invalid_argument("split: t must lie in (0, 1)");
    // Per level: fl(fl(s a) + fl(t b)) with s = fl(1 - t) errs by at most 5 u M' + 2 eta,
    // M' the largest magnitude at that level (<= M (1 + 5u)^level).
    const double s = 1.0 - t;
    kernel::split(DoubleArith{}, p, axis, &s, &t, lo, hi);
    const double n = p.deg[std::size_t(axis)];
    const double e = up(up(5.0 * n * unit_roundoff * max_abs(p.c)) * growth) + 2 * n * eta;
    lo.rad = hi.rad = up(p.rad + e);
}

Patch constant_patch(const Interval& r, int nvars) {
    Patch p(nvars, {0, 0, 0});
    if (!(std::isfinite(r.lo) && std::isfinite(r.hi))) {
        p.c[0] = 0; // unbounded: a valid, useless enclosure
        p.rad = INFINITY;
        return p;
    }
    p.c[0] = r.mid();
    p.rad = up(std::max(r.hi - p.c[0], p.c[0] - r.lo));
    return p;
}

Patch restrict_to_side(const Patch& p, int axis, int side) {
    Patch r;
    restrict_to_side(p, axis, side, r);
    return r;
}

namespace {
// restrict_to_side's general case, out of line (its kernel's frame is not paid by the
// common case).
[[gnu::noinline]] void restrict_to_side_generic(const Patch& p, int axis, int side, Patch& out) {
    Grid<double> g = kernel::restrict_to_side<double>(p, axis, side);
    out.reshape(g.nvars, g.deg);
    out.c = std::move(g.c);
    out.rad = p.rad; // exact: a side's coefficients are a subset of the patch's
}
} // namespace

void restrict_to_side(const Patch& p, int axis, int side, Patch& out) {
    if (p.nvars == 2 && (axis == 0 || axis == 1)) {
        // The common case (a leaf's bisector on its sides), without the generic walk: the
        // line of coefficients with index 0 (or deg) along axis, in order.
        const int free = 1 - axis;
        const std::size_t n = std::size_t(p.deg[std::size_t(free)]);
        const std::size_t st = p.stride(free);
        const std::size_t off = side ? std::size_t(p.deg[std::size_t(axis)]) * p.stride(axis) : 0;
        out.reshape(1, {int(n), 0, 0});
        const double* in = p.c.data() + off; // (out is not p)
        double* o = out.c.data();
        for (std::size_t i = 0; i <= n; ++i)
            o[i] = in[i * st];
        out.rad = p.rad;
        return;
    }
    restrict_to_side_generic(p, axis, side, out);
}

Patch derivative(const Patch& p, int axis, double width) {
    if (!(width > 0) || !std::isfinite(width))
        throw std::invalid_argument("derivative: width must be positive");
    // c'_i = fl(fl(n fl(c_{i+1} - c_i)) fl(1/width)): four roundings, so the computed value is
    // within 4.01 u of (n/width)(c_{i+1} - c_i), and |c_{i+1} - c_i| <= 2M; the radius maps to
    // (n/width) 2 rad.
    Patch r;
    const double inv = 1.0 / width;
    if (p.nvars == 2 && (axis == 0 || axis == 1) && p.deg[std::size_t(axis)] > 0) {
        // The kernel's formula without its generic index walk, in the same operations:
        // fl(fl(fl(c_{i+1} - c_i) n) / width), the last as a product by fl(1/width).
        const int n = p.deg[std::size_t(axis)];
        auto d = p.deg;
        d[std::size_t(axis)] = n - 1;
        r.reshape(2, d);
        const double dn = double(n);
        const std::size_t si = p.stride(axis);
        std::size_t k = 0;
        for (int j = 0; j <= d[1]; ++j)
            for (int i = 0; i <= d[0]; ++i) {
                const std::size_t ib = p.index(i, j);
                double v = p.c[ib + si] - p.c[ib];
                v = v * dn;
                r.c[k++] = v * inv;
            }
    } else {
        kernel::derivative(DoubleArith{}, p, axis, r);
        for (double& v : r.c)
            v *= inv;
    }
    const double n = p.deg[std::size_t(axis)];
    const double f = up(n * up(inv)); // >= n / width
    r.rad =
        up(up(f * up(2 * p.rad)) + up(f * up(up(8.02 * unit_roundoff) * max_abs(p.c)))) + 4 * eta;
    if (n == 0)
        r.rad = 0; // derivative of a constant in that variable: exactly zero
    return r;
}

Patch elevate(const Patch& p, std::array<int, max_vars> deg) {
    // Per degree step: b' = fl(fl(fl(i b_{i-1}) + fl(j b_i)) / (n+1)) with i + j = n + 1: the
    // value is within 3.01 u M' + 2 eta of the convex combination.
    Patch r = p;
    double M = max_abs(p.c), e = 0;
    for (int a = 0; a < p.nvars; ++a) {
        const int target = deg[std::size_t(a)];
        if (target < r.deg[std::size_t(a)])
            throw std::invalid_argument("elevate: degree would drop");
        const int steps = target - r.deg[std::size_t(a)];
        if (steps == 0)
            continue;
        Grid<double> out;
        kernel::elevate(DoubleArith{}, r, a, target, out);
        r.reshape(out.nvars, out.deg);
        r.c = std::move(out.c);
        e = up(e + up(up(3.01 * steps * unit_roundoff * M) * growth) + 2 * steps * eta);
        M = up(M * growth);
    }
    r.rad = up(p.rad + e);
    return r;
}

namespace {
// a + b or a - b of equal shapes into out (the kernel's loop, without elevation copies; each
// coefficient read before the same one is written: out may be a or b).
[[gnu::always_inline]] inline void add_sub_equal(const Patch& a, const Patch& b, bool minus,
                                                 Patch& out) {
    out.reshape(a.nvars, a.deg);
    double M = 0;
    for (std::size_t k = 0; k < a.c.size(); ++k) {
        const double v = minus ? a.c[k] - b.c[k] : a.c[k] + b.c[k];
        out.c[k] = v;
        M = std::max(M, std::fabs(v));
    }
    out.rad = up(up(a.rad + b.rad) + up(unit_roundoff * M));
}

Patch add_sub(const Patch& a, const Patch& b, bool minus) {
    if (a.nvars != b.nvars)
        throw std::invalid_argument("add: patches differ in variables");
    if (a.deg == b.deg) { // the common case
        Patch r;
        add_sub_equal(a, b, minus, r);
        return r;
    }
    std::array<int, max_vars> d{0, 0, 0};
    for (int k = 0; k < a.nvars; ++k)
        d[std::size_t(k)] = std::max(a.deg[std::size_t(k)], b.deg[std::size_t(k)]);
    // Elevate only what needs it (no copies on the common path of equal degrees).
    Patch ea_store, eb_store;
    const Patch& ea = a.deg == d ? a : (ea_store = elevate(a, d));
    const Patch& eb = b.deg == d ? b : (eb_store = elevate(b, d));
    Patch r(a.nvars, d);
    kernel::add(DoubleArith{}, ea, eb, minus, r);
    r.rad = up(up(ea.rad + eb.rad) + up(unit_roundoff * max_abs(r.c)));
    return r;
}
} // namespace

Patch add(const Patch& a, const Patch& b) {
    return add_sub(a, b, false);
}
Patch sub(const Patch& a, const Patch& b) {
    return add_sub(a, b, true);
}
void sub(const Patch& a, const Patch& b, Patch& out) {
    if (a.nvars == b.nvars && a.same_degrees(b.deg))
        add_sub_equal(a, b, true, out);
    else
        out = add_sub(a, b, true);
}

namespace {
// One step outward from a round-to-nearest result r of m -/+ rad: |r - exact| <= u |r|, and
// subtracting |r| 2^-51 + eta (then rounding again) lands below the exact value. Cheaper than
// std::nextafter, which is a library call on the filter's hot path.
double step_down(double r) {
    return r - (std::fabs(r) * 0x1p-51 + eta);
}
double step_up(double r) {
    return r + (std::fabs(r) * 0x1p-51 + eta);
}
} // namespace

double min_bound(const Patch& p) {
    const double m = *std::min_element(p.c.begin(), p.c.end());
    if (p.rad == 0)
        return m;
    return step_down(m - p.rad);
}

double max_bound(const Patch& p) {
    const double m = *std::max_element(p.c.begin(), p.c.end());
    if (p.rad == 0)
        return m;
    return step_up(m + p.rad);
}

void bounds(const Patch& p, double& lo, double& hi) {
    const double* c = p.c.data();
    double mn = c[0], mx = c[0];
    // The same comparisons in the same order either way; a quadratic patch's nine (the
    // subdivision's filter bounds every field of most boxes) in a loop the compiler unrolls.
    auto take = [&](double v) {
        mn = v < mn ? v : mn;
        mx = v > mx ? v : mx;
    };
    if (p.c.size() == 9) {
#pragma GCC unroll 8
        for (std::size_t k = 1; k < 9; ++k)
            take(c[k]);
    } else {
        for (std::size_t k = 1; k < p.c.size(); ++k)
            take(c[k]);
    }
    if (p.rad == 0) {
        lo = mn;
        hi = mx;
        return;
    }
    lo = step_down(mn - p.rad);
    hi = step_up(mx + p.rad);
}

Sign sign_of_difference(const Patch& a, const Patch& b) {
    if (a.nvars != b.nvars || !a.same_degrees(b.deg))
        return sign(sub(a, b));
    // The coefficients of a - b are the differences, each rounded (error <= u |d|): bound
    // them without building the patch.
    double lo = INFINITY, hi = -INFINITY, M = 0;
    bool all_zero = true;
    for (std::size_t k = 0; k < a.c.size(); ++k) {
        const double d = a.c[k] - b.c[k];
        lo = std::min(lo, d);
        hi = std::max(hi, d);
        M = std::max(M, std::fabs(d));
        all_zero = all_zero && d == 0;
    }
    const double rad = up(up(a.rad + b.rad) + up(unit_roundoff * M));
    if (step_down(lo - rad) > 0)
        return Sign::positive;
    if (step_up(hi + rad) < 0)
        return Sign::negative;
    if (all_zero && a.rad == 0 && b.rad == 0)
        return Sign::zero;
    return Sign::unknown;
}

Sign sign(const Patch& p) {
    if (min_bound(p) > 0)
        return Sign::positive;
    if (max_bound(p) < 0)
        return Sign::negative;
    if (p.rad == 0 && std::all_of(p.c.begin(), p.c.end(), [](double v) { return v == 0; }))
        return Sign::zero;
    return Sign::unknown;
}

namespace {
Interval evaluate_intervals(const Patch& p, const Interval* t) {
    UpwardRounding up_guard;
    Interval s[max_vars];
    for (int a = 0; a < p.nvars; ++a)
        s[a] = iops::sub(Interval::point(1.0), t[a]);
    if (p.nvars == 1) {
        // One line: de Casteljau on the stack (segment envelopes evaluate these by the
        // thousand).
        const std::size_t n = std::size_t(p.deg[0]);
        kernel::LineScratch<Interval> w(n + 1);
        for (std::size_t i = 0; i <= n; ++i)
            w[i] = {-((-p.c[i]) + p.rad), p.c[i] + p.rad};
        const iops::Arith ar;
        for (std::size_t k = 1; k <= n; ++k)
            for (std::size_t i = 0; i + k <= n; ++i)
                ar.combine(w[i], w[i], s[0], w[i + 1], t[0]);
        return w[0];
    }
    Grid<Interval> g(p.nvars, p.deg);
    for (std::size_t k = 0; k < g.c.size(); ++k)
        g.c[k] = {-((-p.c[k]) + p.rad), p.c[k] + p.rad};
    return kernel::evaluate(iops::Arith{}, g, s, t);
}
} // namespace

Interval evaluate_unit(const Patch& p, const double* t) {
    Interval ti[max_vars];
    for (int a = 0; a < p.nvars; ++a) {
        if (!(t[a] >= 0 && t[a] <= 1))
            throw std::invalid_argument("evaluate_unit: t outside [0, 1]");
        ti[a] = Interval::point(t[a]);
    }
    return evaluate_intervals(p, ti);
}

Interval evaluate_range(const Patch& p, const Interval* t) {
    Interval ti[max_vars];
    for (int a = 0; a < p.nvars; ++a) {
        if (!(t[a].lo >= 0 && t[a].hi <= 1 && t[a].lo <= t[a].hi))
            throw std::invalid_argument("evaluate_range: parameters outside [0, 1]");
        ti[a] = t[a];
    }
    return evaluate_intervals(p, ti);
}

Interval evaluate(const Patch& p, const Box& box, const double* point) {
    Interval ti[max_vars];
    {
        UpwardRounding up_guard;
        for (int a = 0; a < p.nvars; ++a) {
            const double lo = box.lo[std::size_t(a)], hi = box.hi[std::size_t(a)];
            if (!(point[a] >= lo && point[a] <= hi))
                throw std::invalid_argument("evaluate: point outside the box");
            // t = (x - lo) / (hi - lo), enclosed; then clamped to [0, 1], where it belongs.
            const Interval num = iops::sub(Interval::point(point[a]), Interval::point(lo));
            const Interval den = iops::sub(Interval::point(hi), Interval::point(lo));
            Interval q{-((-num.lo) / den.hi), num.hi / den.lo};
            ti[a] = {std::max(0.0, q.lo), std::min(1.0, q.hi)};
        }
    }
    return evaluate_intervals(p, ti);
}

} // namespace algvor

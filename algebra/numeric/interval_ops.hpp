// Inline interval arithmetic for the algebra library's own hot loops.
//
// Contract
// - The same operations as interval.hpp's iadd, isub, imul, ... (which are defined with
//   these), for callers that hold an UpwardRounding guard: upper ends rounded up directly,
//   lower ends as -(-a op b) rounded up.
// - Only translation units compiled with -frounding-math may include this header (GCC then
//   defines __ROUNDING_MATH__): elsewhere the compiler could fold -(-a - b) into a + b, which
//   is exact only in round-to-nearest. Elsewhere code calls the out-of-line functions; a hot
//   file outside algebra/ may include it when its CMakeLists gives that file the same flags
//   (src/CMakeLists.txt: segments.cpp, leaf.cpp).
#pragma once

#include "algebra/numeric/interval.hpp"

#include <algorithm>
#include <cmath>

#ifndef __ROUNDING_MATH__
#error "interval_ops.hpp needs -frounding-math (algebra/ is built with it)"
#endif

namespace algvor::iops {

inline Interval add(const Interval& a, const Interval& b) {
    return {-((-a.lo) - b.lo), a.hi + b.hi};
}

inline Interval sub(const Interval& a, const Interval& b) {
    return {-(b.hi - a.lo), a.hi - b.lo};
}

inline Interval mul(const Interval& a, const Interval& b) {
    // hi = max of the four products rounded up; lo = -(max of the negated products rounded up).
    const double p1 = a.lo * b.lo, p2 = a.lo * b.hi, p3 = a.hi * b.lo, p4 = a.hi * b.hi;
    const double n1 = (-a.lo) * b.lo, n2 = (-a.lo) * b.hi, n3 = (-a.hi) * b.lo, n4 = (-a.hi) * b.hi;
    return {-std::max(std::max(n1, n2), std::max(n3, n4)),
            std::max(std::max(p1, p2), std::max(p3, p4))};
}

inline Interval neg(const Interval& a) {
    return {-a.hi, -a.lo};
}

/// a / b; the whole line when b contains 0.
inline Interval div(const Interval& a, const Interval& b) {
    if (b.contains_zero())
        return {-INFINITY, INFINITY};
    const double q[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi}; // rounded up
    const double r[4] = {(-a.lo) / b.lo, (-a.lo) / b.hi, (-a.hi) / b.lo,
                         (-a.hi) / b.hi}; // -(q) rounded up
    return {-std::max(std::max(r[0], r[1]), std::max(r[2], r[3])),
            std::max(std::max(q[0], q[1]), std::max(q[2], q[3]))};
}

/// a * b for b >= 0 (b.lo >= 0): two products per end instead of four.
inline Interval mul_nonneg(const Interval& a, const Interval& b) {
    const double hi = a.hi >= 0 ? a.hi * b.hi : a.hi * b.lo;
    const double nlo = a.lo >= 0 ? (-a.lo) * b.lo : (-a.lo) * b.hi;
    return {-nlo, hi};
}

/// a * x for an exact double x.
inline Interval mul_point(const Interval& a, double x) {
    if (x >= 0)
        return {-((-a.lo) * x), a.hi * x};
    return {-((-a.hi) * x), a.lo * x};
}

/// s a + t b with s, t >= 0 (the de Casteljau step of a convex combination).
inline Interval combine_nonneg(const Interval& a, const Interval& s, const Interval& b,
                               const Interval& t) {
    return add(mul_nonneg(a, s), mul_nonneg(b, t));
}

/// IntervalArith with the operations inlined (bernstein/kernel.hpp's policy interface).
struct Arith {
    using num = Interval;
    void zero(num& r) const { r = {0, 0}; }
    void set(num& r, const num& a) const { r = a; }
    void set_si(num& r, long k) const { r = Interval::point(double(k)); }
    void add(num& r, const num& a, const num& b) const { r = iops::add(a, b); }
    void sub(num& r, const num& a, const num& b) const { r = iops::sub(a, b); }
    void mul(num& r, const num& a, const num& b) const { r = iops::mul(a, b); }
    // k is exact as a double for |k| < 2^53, which every caller (binomials of degree <= 64)
    // meets.
    void mul_si(num& r, const num& a, long k) const { r = mul_point(a, double(k)); }
    void div_si(num& r, const num& a, long k) const {
        const double d = double(k);
        if (d > 0)
            r = {-((-a.lo) / d), a.hi / d};
        else
            r = {-((-a.hi) / d), a.lo / d};
    }
    void half_sum(num& r, const num& a, const num& b) const {
        const Interval s = iops::add(a, b);
        r = {-((-s.lo) * 0.5), s.hi * 0.5};
    }
    void combine(num& r, const num& a, const num& s, const num& b, const num& t) const {
        if (s.lo >= 0 && t.lo >= 0)
            r = combine_nonneg(a, s, b, t);
        else
            r = iops::add(iops::mul(s, a), iops::mul(t, b));
    }
};

} // namespace algvor::iops

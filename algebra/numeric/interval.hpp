// Closed intervals of doubles with outward rounding.
//
// Contract
// - An `Interval` [lo, hi] encloses one real number. Every operation returns an interval that
//   contains the exact result for every choice of the operands' members.
// - The arithmetic functions assume the caller holds an `UpwardRounding` guard (rounding.hpp):
//   upper ends are rounded up directly, lower ends as -(-a op b) rounded up. They are defined
//   out of line, in a translation unit compiled with -frounding-math, so callers compiled
//   without that flag are still correct.
// - `IntervalArith` is the arithmetic policy that runs the generic Bernstein kernels
//   (bernstein/kernel.hpp) over intervals.
#pragma once

#include <cmath>
#include <string>

namespace algvor {

struct Interval {
    double lo = 0;
    double hi = 0;

    static Interval point(double x) { return {x, x}; }
    bool contains(double x) const { return lo <= x && x <= hi; }
    bool contains_zero() const { return lo <= 0 && 0 <= hi; }
    double width_up() const; ///< upper bound of hi - lo (rounds up without a guard)
    double mid() const { return 0.5 * lo + 0.5 * hi; }
};

// All of these need an active UpwardRounding guard.
Interval iadd(const Interval& a, const Interval& b);
Interval isub(const Interval& a, const Interval& b);
Interval imul(const Interval& a, const Interval& b);
Interval imul_si(const Interval& a, long k);
Interval idiv_si(const Interval& a, long k); ///< k != 0
Interval ihull(const Interval& a, const Interval& b);
Interval ineg(const Interval& a);
/// a / b for b not containing zero (b.lo > 0 or b.hi < 0); otherwise [-inf, +inf].
Interval idiv(const Interval& a, const Interval& b);

/// Arithmetic policy over intervals (see bernstein/kernel.hpp for the policy interface).
struct IntervalArith {
    using num = Interval;
    void zero(num& r) const { r = {0, 0}; }
    void set(num& r, const num& a) const { r = a; }
    void set_si(num& r, long k) const;
    void add(num& r, const num& a, const num& b) const { r = iadd(a, b); }
    void sub(num& r, const num& a, const num& b) const { r = isub(a, b); }
    void mul(num& r, const num& a, const num& b) const { r = imul(a, b); }
    void mul_si(num& r, const num& a, long k) const { r = imul_si(a, k); }
    void div_si(num& r, const num& a, long k) const { r = idiv_si(a, k); }
    void half_sum(num& r, const num& a, const num& b) const;
    /// r = s a + t b (a convex combination when s = 1 - t).
    void combine(num& r, const num& a, const num& s, const num& b, const num& t) const;
};

} // namespace algvor

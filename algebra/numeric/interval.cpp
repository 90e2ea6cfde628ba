// Compiled with -frounding-math: the compiler may neither fold nor reorder these operations,
// which run under the caller's UpwardRounding guard.
#include "algebra/numeric/interval.hpp"

#include <algorithm>
#include <cmath>

namespace algvor {

double Interval::width_up() const {
    // Round-to-nearest difference, then bounded above (rounding.hpp's `up` argument).
    double w = hi - lo;
    return w * (1.0 + 0x1p-50) + 0x1p-1074;
}

Interval iadd(const Interval& a, const Interval& b) {
    return {-((-a.lo) - b.lo), a.hi + b.hi};
}

Interval isub(const Interval& a, const Interval& b) {
    return {-(b.hi - a.lo), a.hi - b.lo};
}

Interval imul(const Interval& a, const Interval& b) {
    // hi = max of the four products rounded up; lo = -(max of the negated products rounded up).
    const double p1 = a.lo * b.lo, p2 = a.lo * b.hi, p3 = a.hi * b.lo, p4 = a.hi * b.hi;
    const double n1 = (-a.lo) * b.lo, n2 = (-a.lo) * b.hi, n3 = (-a.hi) * b.lo, n4 = (-a.hi) * b.hi;
    return {-std::max(std::max(n1, n2), std::max(n3, n4)),
            std::max(std::max(p1, p2), std::max(p3, p4))};
}

Interval imul_si(const Interval& a, long k) {
    return imul(a, Interval::point(double(k)));
}

Interval idiv_si(const Interval& a, long k) {
    // k is exact as a double for |k| < 2^53, which every caller (binomials of degree <= 64) meets.
    const double d = double(k);
    if (d > 0)
        return {-((-a.lo) / d), a.hi / d};
    return {-((-a.hi) / d), a.lo / d};
}

Interval ihull(const Interval& a, const Interval& b) {
    return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}

Interval ineg(const Interval& a) {
    return {-a.hi, -a.lo};
}

Interval idiv(const Interval& a, const Interval& b) {
    if (b.contains_zero())
        return {-INFINITY, INFINITY};
    const double q[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi}; // rounded up
    const double r[4] = {(-a.lo) / b.lo, (-a.lo) / b.hi, (-a.hi) / b.lo,
                         (-a.hi) / b.hi}; // -(q) rounded up
    return {-std::max(std::max(r[0], r[1]), std::max(r[2], r[3])),
            std::max(std::max(q[0], q[1]), std::max(q[2], q[3]))};
}

void IntervalArith::set_si(num& r, long k) const {
    r = Interval::point(double(k));
}

void IntervalArith::half_sum(num& r, const num& a, const num& b) const {
    const Interval s = iadd(a, b);
    r = {-((-s.lo) * 0.5), s.hi * 0.5};
}

void IntervalArith::combine(num& r, const num& a, const num& s, const num& b, const num& t) const {
    r = iadd(imul(s, a), imul(t, b));
}

} // namespace algvor

// Compiled with -frounding-math: the compiler may neither fold nor reorder these operations,
// which run under the caller's UpwardRounding guard.
#include "algebra/numeric/interval.hpp"

#include "algebra/numeric/interval_ops.hpp"

#include <algorithm>
#include <cmath>

namespace algvor {

double Interval::width_up() const {
    // Round-to-nearest difference, then bounded above (rounding.hpp's `up` argument).
    double w = hi - lo;
    return w * (1.0 + 0x1p-50) + 0x1p-1074;
}

Interval iadd(const Interval& a, const Interval& b) {
    return iops::add(a, b);
}

Interval isub(const Interval& a, const Interval& b) {
    return iops::sub(a, b);
}

Interval imul(const Interval& a, const Interval& b) {
    return iops::mul(a, b);
}

Interval imul_si(const Interval& a, long k) {
    Interval r;
    iops::Arith{}.mul_si(r, a, k);
    return r;
}

Interval idiv_si(const Interval& a, long k) {
    Interval r;
    iops::Arith{}.div_si(r, a, k);
    return r;
}

Interval ihull(const Interval& a, const Interval& b) {
    return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}

Interval ineg(const Interval& a) {
    return iops::neg(a);
}

Interval idiv(const Interval& a, const Interval& b) {
    return iops::div(a, b);
}

void IntervalArith::set_si(num& r, long k) const {
    r = Interval::point(double(k));
}

void IntervalArith::half_sum(num& r, const num& a, const num& b) const {
    iops::Arith{}.half_sum(r, a, b);
}

void IntervalArith::combine(num& r, const num& a, const num& s, const num& b, const num& t) const {
    iops::Arith{}.combine(r, a, s, b, t);
}

} // namespace algvor

#include "certify/arb/ball.hpp"

#include <cmath>
#include <limits>
#include <ostream>
#include <stdexcept>

namespace algvor {

Ball Ball::from_double(double d) {
    if (!std::isfinite(d))
        throw std::invalid_argument("Ball::from_double: non-finite value");
    Ball b;
    arb_set_d(b.v_, d);
    return b;
}

Ball Ball::from_rational(const Rational& q, slong prec) {
    if (prec < 2)
        throw std::invalid_argument("Ball::from_rational: precision below 2 bits");
    Ball b;
    arb_set_fmpq(b.v_, q.get(), prec);
    return b;
}

Interval Ball::to_interval() const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (arf_is_nan(arb_midref(v_)))
        return {-inf, inf};
    arf_t end;
    arf_init(end);
    // The ends m -/+ r rounded outward to 53 bits, then to a double in the same direction
    // (arf_get_d also covers the double range's overflow and underflow outward).
    arb_get_lbound_arf(end, v_, 53);
    double lo = arf_get_d(end, ARF_RND_FLOOR);
    arb_get_ubound_arf(end, v_, 53);
    double hi = arf_get_d(end, ARF_RND_CEIL);
    arf_clear(end);
    if (std::isnan(lo))
        lo = -inf;
    if (std::isnan(hi))
        hi = inf;
    return {lo, hi};
}

bool Ball::contains(const Rational& q) const {
    return arb_contains_fmpq(v_, q.get()) != 0;
}

std::string Ball::str(slong digits) const {
    char* s = arb_get_str(v_, digits, 0);
    std::string out(s);
    flint_free(s);
    return out;
}

std::ostream& operator<<(std::ostream& os, const Ball& b) {
    return os << b.str();
}

void BallArith::combine(num& r, const num& a, const num& s, const num& b, const num& t) const {
    if (&r == &b || &r == &s || &r == &t) {
        Ball x;
        arb_mul(x.get(), s.get(), a.get(), prec);
        arb_addmul(x.get(), t.get(), b.get(), prec);
        arb_swap(r.get(), x.get());
        return;
    }
    // r may alias a (the kernels' de Casteljau step does): a is read before r is written, and
    // not read again.
    arb_mul(r.get(), s.get(), a.get(), prec);
    arb_addmul(r.get(), t.get(), b.get(), prec);
}

} // namespace algvor

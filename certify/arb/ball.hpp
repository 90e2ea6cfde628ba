// Arb balls as a C++ value type, and the ball arithmetic policy of the Bernstein kernels.
//
// Contract
// - A `Ball` owns one arb_t: a midpoint m (an arbitrary-precision binary float) and a radius
//   r >= 0, standing for the real interval [m - r, m + r]. Default-constructed it is the exact
//   zero; a copy is arb_set (exact), a move is a swap.
// - Conversions in are enclosures: `from_double` is exact; `from_rational` rounds q to `prec`
//   bits and puts the rounding error into the radius, so the ball always contains q.
//   `to_interval` rounds the ball's ends outward to doubles (floor of m - r, ceiling of
//   m + r): the interval contains the ball. A ball whose midpoint is NaN converts to
//   [-inf, +inf]; one whose ends leave the double range gets infinite or largest-finite ends
//   on the outside, never a shrunk interval.
// - `BallArith` runs the generic Bernstein kernels (algebra/bernstein/kernel.hpp) with Arb's
//   functions at `prec` bits: every result contains the exact result for every choice of
//   the operands' members (Arb's guarantee), so a chain of kernel steps encloses the exact
//   chain. Precision bounds the growth of radii, not correctness.
// - Nothing here decides: comparisons of balls ("certainly") are Arb's, and callers that need
//   a sign of a patch use certify/arb/ball_patch.hpp.
#pragma once

#include "algebra/exact/rational.hpp"
#include "algebra/numeric/interval.hpp"
#include "certify/arb_compat.hpp"

#include <iosfwd>
#include <string>

namespace algvor {

class Ball {
  public:
    Ball() { arb_init(v_); }
    Ball(const Ball& o) {
        arb_init(v_);
        arb_set(v_, o.v_);
    }
    Ball(Ball&& o) noexcept {
        arb_init(v_);
        arb_swap(v_, o.v_);
    }
    Ball& operator=(const Ball& o) {
        arb_set(v_, o.v_);
        return *this;
    }
    Ball& operator=(Ball&& o) noexcept {
        arb_swap(v_, o.v_);
        return *this;
    }
    ~Ball() { arb_clear(v_); }

    /// The exact ball {d}; d must be finite (std::invalid_argument otherwise).
    static Ball from_double(double d);
    /// A ball of midpoint q rounded to prec bits (prec >= 2) that contains q.
    static Ball from_rational(const Rational& q, slong prec);

    arb_ptr get() { return v_; }
    arb_srcptr get() const { return v_; }

    /// An interval of doubles that contains the ball (ends rounded outward).
    Interval to_interval() const;
    /// True when q lies in the ball (exact test).
    bool contains(const Rational& q) const;
    /// True when the radius is zero.
    bool is_exact() const { return arb_is_exact(v_); }
    /// Arb's decimal form "[m +/- r]" with `digits` significant digits of the midpoint.
    std::string str(slong digits = 20) const;

  private:
    arb_t v_;
};

std::ostream& operator<<(std::ostream& os, const Ball& b);

/// Ball arithmetic policy at `prec` bits (see algebra/bernstein/kernel.hpp for the interface).
/// Every operation may alias its result with any operand.
struct BallArith {
    using num = Ball;
    slong prec = 128;

    void zero(num& r) const { arb_zero(r.get()); }
    void set(num& r, const num& a) const { arb_set(r.get(), a.get()); }
    void set_si(num& r, long k) const { arb_set_si(r.get(), k); }
    void add(num& r, const num& a, const num& b) const { arb_add(r.get(), a.get(), b.get(), prec); }
    void sub(num& r, const num& a, const num& b) const { arb_sub(r.get(), a.get(), b.get(), prec); }
    void mul(num& r, const num& a, const num& b) const { arb_mul(r.get(), a.get(), b.get(), prec); }
    void mul_si(num& r, const num& a, long k) const { arb_mul_si(r.get(), a.get(), k, prec); }
    void div_si(num& r, const num& a, long k) const { arb_div_si(r.get(), a.get(), k, prec); }
    /// (a + b) / 2: one rounding in the sum, the halving is exact.
    void half_sum(num& r, const num& a, const num& b) const {
        arb_add(r.get(), a.get(), b.get(), prec);
        arb_mul_2exp_si(r.get(), r.get(), -1);
    }
    /// r = s a + t b.
    void combine(num& r, const num& a, const num& s, const num& b, const num& t) const;
};

} // namespace algvor

// Exact rationals (FLINT fmpq) as a C++ value type, and the exact arithmetic policy.
//
// Contract
// - `Rational` owns one fmpq_t: copyable, movable, always canonical (FLINT keeps fmpq
//   reduced). Construction from a double takes the double's exact binary value.
// - `RationalArith` runs the generic Bernstein kernels (bernstein/kernel.hpp) exactly.
#pragma once

#include <flint/fmpq.h>
#include <flint/fmpz.h>

#include <string>

namespace algvor {

class Rational {
  public:
    Rational() { fmpq_init(v_); }
    Rational(long n) {
        fmpq_init(v_);
        fmpq_set_si(v_, n, 1);
    }                                      // NOLINT: implicit from integers
    Rational(long p, unsigned long q);     ///< p / q, q != 0 (throws std::invalid_argument)
    static Rational from_double(double d); ///< exact; d must be finite
    /// Parses "p/q", an integer, or a decimal with optional exponent ("0.1", "-2.5e-3"),
    /// exactly. Returns false (leaving r unchanged) on malformed text.
    static bool parse(const std::string& text, Rational& r);

    Rational(const Rational& o) {
        fmpq_init(v_);
        fmpq_set(v_, o.v_);
    }
    Rational(Rational&& o) noexcept {
        fmpq_init(v_);
        fmpq_swap(v_, o.v_);
    }
    Rational& operator=(const Rational& o) {
        fmpq_set(v_, o.v_);
        return *this;
    }
    Rational& operator=(Rational&& o) noexcept {
        fmpq_swap(v_, o.v_);
        return *this;
    }
    ~Rational() { fmpq_clear(v_); }

    fmpq* get() { return v_; }
    const fmpq* get() const { return v_; }

    int sign() const { return fmpq_sgn(v_); }
    /// Nearest double below / above (the exact value lies in [down(), up()]).
    double to_double_down() const;
    double to_double_up() const;
    std::string str() const;

    friend bool operator==(const Rational& a, const Rational& b) { return fmpq_equal(a.v_, b.v_); }
    friend bool operator<(const Rational& a, const Rational& b) { return fmpq_cmp(a.v_, b.v_) < 0; }
    friend bool operator<=(const Rational& a, const Rational& b) {
        return fmpq_cmp(a.v_, b.v_) <= 0;
    }
    friend Rational operator+(const Rational& a, const Rational& b);
    friend Rational operator-(const Rational& a, const Rational& b);
    friend Rational operator*(const Rational& a, const Rational& b);
    friend Rational operator/(const Rational& a, const Rational& b); ///< b != 0

  private:
    fmpq_t v_;
};

/// Exact arithmetic policy over Rational.
struct RationalArith {
    using num = Rational;
    void zero(num& r) const { fmpq_zero(r.get()); }
    void set(num& r, const num& a) const { fmpq_set(r.get(), a.get()); }
    void set_si(num& r, long k) const { fmpq_set_si(r.get(), k, 1); }
    void add(num& r, const num& a, const num& b) const { fmpq_add(r.get(), a.get(), b.get()); }
    void sub(num& r, const num& a, const num& b) const { fmpq_sub(r.get(), a.get(), b.get()); }
    void mul(num& r, const num& a, const num& b) const { fmpq_mul(r.get(), a.get(), b.get()); }
    void mul_si(num& r, const num& a, long k) const { fmpq_mul_si(r.get(), a.get(), k); }
    void div_si(num& r, const num& a, long k) const;
    void half_sum(num& r, const num& a, const num& b) const;
    void combine(num& r, const num& a, const num& s, const num& b, const num& t) const;
};

} // namespace algvor

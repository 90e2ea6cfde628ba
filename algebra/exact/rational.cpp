#include "algebra/exact/rational.hpp"

#include <flint/fmpz.h>
#include <mpfr.h>

#include <bit>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace algvor {

Rational::Rational(long p, unsigned long q) {
    if (q == 0)
        throw std::invalid_argument("Rational: zero denominator");
    fmpq_init(v_);
    fmpq_set_si(v_, p, q);
}

Rational Rational::from_double(double d) {
    if (!std::isfinite(d))
        throw std::invalid_argument("Rational::from_double: non-finite value");
    // d = +-m 2^e read from its bits, m odd after the trailing zeros go into e: then m / 2^-e
    // (e < 0) or m 2^e / 1 is already canonical and no gcd is needed. (The former route,
    // frexp, fmpq_set_fmpz_frac and a shift of the fraction, cost about 320 instructions per
    // call: 13M on the lattice scene, whose exact leaves convert every segment end.)
    Rational r;
    const auto bits = std::bit_cast<std::uint64_t>(d);
    const int biased = int((bits >> 52) & 0x7ff);
    std::uint64_t m = bits & ((std::uint64_t(1) << 52) - 1);
    int e = -1074; // subnormal (or zero)
    if (biased != 0) {
        m |= std::uint64_t(1) << 52;
        e = biased - 1075;
    }
    if (m == 0)
        return r;
    const int tz = __builtin_ctzll(m);
    m >>= tz;
    e += tz;
    fmpz_set_si(fmpq_numref(r.v_), (bits >> 63) != 0 ? -slong(m) : slong(m));
    if (e >= 0)
        fmpz_mul_2exp(fmpq_numref(r.v_), fmpq_numref(r.v_), ulong(e));
    else
        fmpz_mul_2exp(fmpq_denref(r.v_), fmpq_denref(r.v_), ulong(-e));
    return r;
}

bool Rational::parse(const std::string& text, Rational& r) {
    // Forms: [sign] digits "/" digits  |  [sign] digits [. digits] [(e|E) [sign] digits].
    std::size_t i = 0, n = text.size();
    auto digits = [&](std::string& out) {
        const std::size_t s = i;
        while (i < n && std::isdigit(static_cast<unsigned char>(text[i])))
            out += text[i++];
        return i > s;
    };
    bool neg = false;
    if (i < n && (text[i] == '+' || text[i] == '-'))
        neg = text[i++] == '-';
    std::string ip, fp, ep;
    const bool has_int = digits(ip);
    fmpz_t num, den;
    fmpz_init(num);
    fmpz_init(den);
    bool ok = false;
    if (has_int && i < n && text[i] == '/') {
        ++i;
        std::string dp;
        if (digits(dp) && i == n) {
            fmpz_set_str(num, ip.c_str(), 10);
            fmpz_set_str(den, dp.c_str(), 10);
            ok = !fmpz_is_zero(den);
        }
    } else {
        bool has_frac = false;
        if (i < n && text[i] == '.') {
            ++i;
            has_frac = digits(fp);
        }
        long ex = 0;
        bool exp_ok = true;
        if ((has_int || has_frac) && i < n && (text[i] == 'e' || text[i] == 'E')) {
            ++i;
            bool eneg = false;
            if (i < n && (text[i] == '+' || text[i] == '-'))
                eneg = text[i++] == '-';
            exp_ok = digits(ep) && ep.size() <= 6; // |exponent| < 10^6 keeps numbers sane
            if (exp_ok)
                ex = (eneg ? -1 : 1) * std::stol(ep);
        }
        if ((has_int || has_frac) && exp_ok && i == n) {
            const std::string all = (ip.empty() ? "0" : ip) + fp;
            fmpz_set_str(num, all.c_str(), 10);
            ex -= long(fp.size());
            fmpz_one(den);
            fmpz_t p;
            fmpz_init(p);
            fmpz_set_ui(p, 10);
            if (ex >= 0) {
                fmpz_pow_ui(p, p, ulong(ex));
                fmpz_mul(num, num, p);
            } else {
                fmpz_pow_ui(den, p, ulong(-ex));
            }
            fmpz_clear(p);
            ok = true;
        }
    }
    if (ok) {
        if (neg)
            fmpz_neg(num, num);
        fmpq_set_fmpz_frac(r.v_, num, den);
    }
    fmpz_clear(num);
    fmpz_clear(den);
    return ok;
}

namespace {
// v correctly rounded to a double in the direction rnd (MPFR_RNDD or MPFR_RNDU): one MPFR
// conversion at 53 bits, then an exact (or outward) step to double. Dyadic values with a
// numerator of at most 53 bits (doubles, small integers: most inputs) are exact doubles and
// are taken directly. (The former route, mpq_get_d then an exact comparison and a step, cost
// about 2000 instructions per call and a tenth of the time of small point scenes.) Beyond
// the double range the result is the largest double or infinity, by the direction.
double rounded(const fmpq* v, mpfr_rnd_t rnd) {
    const fmpz num = *fmpq_numref(v), den = *fmpq_denref(v);
    if (!COEFF_IS_MPZ(num) && !COEFF_IS_MPZ(den) && (den & (den - 1)) == 0 &&
        num > -(slong(1) << 53) && num < (slong(1) << 53))
        return std::ldexp(double(num), -__builtin_ctzll((unsigned long long)den));
    mpq_t q;
    mpq_init(q);
    fmpq_get_mpq(q, v);
    mpfr_t x;
    mpfr_init2(x, 53);
    mpfr_set_q(x, q, rnd);
    const double d = mpfr_get_d(x, rnd);
    mpfr_clear(x);
    mpq_clear(q);
    return d;
}
} // namespace

double Rational::to_double_down() const {
    return rounded(v_, MPFR_RNDD);
}

double Rational::to_double_up() const {
    return rounded(v_, MPFR_RNDU);
}

std::string Rational::str() const {
    char* s = fmpq_get_str(nullptr, 10, v_);
    std::string out(s);
    flint_free(s);
    return out;
}

Rational operator+(const Rational& a, const Rational& b) {
    Rational r;
    fmpq_add(r.v_, a.v_, b.v_);
    return r;
}
Rational operator-(const Rational& a, const Rational& b) {
    Rational r;
    fmpq_sub(r.v_, a.v_, b.v_);
    return r;
}
Rational operator*(const Rational& a, const Rational& b) {
    Rational r;
    fmpq_mul(r.v_, a.v_, b.v_);
    return r;
}
Rational operator/(const Rational& a, const Rational& b) {
    Rational r;
    fmpq_div(r.v_, a.v_, b.v_);
    return r;
}

void RationalArith::div_si(num& r, const num& a, long k) const {
    fmpz_t z;
    fmpz_init_set_si(z, k);
    fmpq_div_fmpz(r.get(), a.get(), z);
    fmpz_clear(z);
}

void RationalArith::half_sum(num& r, const num& a, const num& b) const {
    fmpq_add(r.get(), a.get(), b.get());
    fmpq_div_2exp(r.get(), r.get(), 1);
}

void RationalArith::combine(num& r, const num& a, const num& s, const num& b, const num& t) const {
    Rational x, y;
    fmpq_mul(x.get(), s.get(), a.get());
    fmpq_mul(y.get(), t.get(), b.get());
    fmpq_add(r.get(), x.get(), y.get());
}

} // namespace algvor

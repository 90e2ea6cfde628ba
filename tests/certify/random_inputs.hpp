// Seeded random inputs for the certify tests: polynomials of mixed coefficient magnitudes,
// boxes with double corners, rational points and split parameters, and printing helpers so
// that a failing check shows every input.
//
// Every test case makes its own generator with `test_rng(salt)`: seeded from Catch2's
// --rng-seed (the harness passes a fixed one) and a per-case salt, so a case draws the same
// inputs whatever order the cases run in.
#pragma once

#include "algebra/bernstein/grid.hpp"
#include "algebra/exact/rational.hpp"
#include "algebra/poly/polynomial.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>

namespace algvor::test {

inline std::mt19937_64 test_rng(std::uint64_t salt) {
    return std::mt19937_64(std::uint64_t(Catch::rngSeed()) * 0x9E3779B97F4A7C15ULL + salt);
}

inline int uniform_int(std::mt19937_64& rng, int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(rng);
}

/// A coefficient of one of three kinds: p/q (|p| <= 1000, 1 <= q <= 64), a double in
/// [-1, 1] times 2^k (k in [-20, 20], exact binary value), or a small integer.
inline Rational random_coefficient(std::mt19937_64& rng) {
    switch (uniform_int(rng, 0, 2)) {
    case 0:
        return Rational(long(uniform_int(rng, -1000, 1000)),
                        (unsigned long)(uniform_int(rng, 1, 64)));
    case 1: {
        const double m = std::uniform_real_distribution<double>(-1, 1)(rng);
        return Rational::from_double(std::ldexp(m, uniform_int(rng, -20, 20)));
    }
    default:
        return Rational(long(uniform_int(rng, -9, 9)));
    }
}

/// Degrees of a random polynomial: each in [0, max_deg].
inline std::array<int, max_vars> random_degrees(std::mt19937_64& rng, int nvars, int max_deg) {
    std::array<int, max_vars> d{0, 0, 0};
    for (int a = 0; a < nvars; ++a)
        d[std::size_t(a)] = uniform_int(rng, 0, max_deg);
    return d;
}

/// A dense-ish random polynomial of the given degrees (each monomial present with
/// probability 3/4; the pure powers x_a^deg_a always, so the degrees are as asked).
inline Polynomial random_polynomial(std::mt19937_64& rng, int nvars,
                                    const std::array<int, max_vars>& deg) {
    Polynomial p(nvars);
    ulong exp[max_vars];
    for (int i2 = 0; i2 <= (nvars > 2 ? deg[2] : 0); ++i2)
        for (int i1 = 0; i1 <= (nvars > 1 ? deg[1] : 0); ++i1)
            for (int i0 = 0; i0 <= deg[0]; ++i0) {
                const bool pure = (i0 > 0 && i0 == deg[0] && i1 == 0 && i2 == 0) ||
                                  (i1 > 0 && i1 == deg[1] && i0 == 0 && i2 == 0) ||
                                  (i2 > 0 && i2 == deg[2] && i0 == 0 && i1 == 0);
                if (!pure && uniform_int(rng, 0, 3) == 0)
                    continue;
                Rational c = random_coefficient(rng);
                if (pure && c.sign() == 0)
                    c = Rational(1);
                exp[0] = ulong(i0);
                exp[1] = ulong(i1);
                exp[2] = ulong(i2);
                fmpq_mpoly_set_coeff_fmpq_ui(p.get(), c.get(), exp, p.ctx());
            }
    return p;
}

/// A box with double corners of full 53-bit mantissas: centre in [-10, 10], width in
/// (0, 4] times 2^k, k in [-8, 1].
inline Box random_box(std::mt19937_64& rng, int nvars) {
    Box b;
    b.nvars = nvars;
    std::uniform_real_distribution<double> u(0, 1);
    for (int a = 0; a < nvars; ++a) {
        const double c = 20 * u(rng) - 10;
        const double w = std::ldexp(0.01 + 3.99 * u(rng), uniform_int(rng, -8, 1));
        b.lo[std::size_t(a)] = c - w / 2;
        b.hi[std::size_t(a)] = c + w / 2;
        if (!(b.lo[std::size_t(a)] < b.hi[std::size_t(a)]))
            b.hi[std::size_t(a)] = b.lo[std::size_t(a)] + 1;
    }
    return b;
}

/// A box with dyadic corners m / 2^k (|m| < 2^12, k in [0, 12]): midpoints and dyadic split
/// points of it are again exact doubles.
inline Box random_dyadic_box(std::mt19937_64& rng, int nvars) {
    Box b;
    b.nvars = nvars;
    for (int a = 0; a < nvars; ++a) {
        const int k = uniform_int(rng, 0, 12);
        const int m = uniform_int(rng, -4096, 4095);
        const int w = uniform_int(rng, 1, 4096);
        b.lo[std::size_t(a)] = std::ldexp(double(m), -k);
        b.hi[std::size_t(a)] = std::ldexp(double(m + w), -k);
    }
    return b;
}

/// A rational in (0, 1): p/q with 2 <= q <= 1000 (mostly not dyadic).
inline Rational random_open_unit(std::mt19937_64& rng) {
    const int q = uniform_int(rng, 2, 1000);
    return Rational(long(uniform_int(rng, 1, q - 1)), (unsigned long)(q));
}

/// A rational in [0, 1], the ends included now and then.
inline Rational random_closed_unit(std::mt19937_64& rng) {
    const int k = uniform_int(rng, 0, 9);
    if (k == 0)
        return Rational(0);
    if (k == 1)
        return Rational(1);
    return random_open_unit(rng);
}

/// A rational point of the box: lo + t (hi - lo) with t random in [0, 1] on each axis.
inline std::array<Rational, max_vars> random_point(std::mt19937_64& rng, const Box& b) {
    std::array<Rational, max_vars> x;
    for (int a = 0; a < b.nvars; ++a) {
        const Rational lo = Rational::from_double(b.lo[std::size_t(a)]);
        const Rational hi = Rational::from_double(b.hi[std::size_t(a)]);
        x[std::size_t(a)] = lo + random_closed_unit(rng) * (hi - lo);
    }
    return x;
}

inline std::string str(const Box& b) {
    std::ostringstream os;
    os.precision(17);
    os << "box{";
    for (int a = 0; a < b.nvars; ++a)
        os << (a ? ", " : "") << "[" << b.lo[std::size_t(a)] << ", " << b.hi[std::size_t(a)] << "]";
    os << "}";
    return os.str();
}

inline std::string str(const std::array<int, max_vars>& d, int nvars) {
    std::string s = "(";
    for (int a = 0; a < nvars; ++a)
        s += (a ? ", " : "") + std::to_string(d[std::size_t(a)]);
    return s + ")";
}

inline std::string str(const std::array<Rational, max_vars>& x, int nvars) {
    std::string s = "(";
    for (int a = 0; a < nvars; ++a)
        s += (a ? ", " : "") + x[std::size_t(a)].str();
    return s + ")";
}

} // namespace algvor::test

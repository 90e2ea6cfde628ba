// Shared by the algebra tests: seeded random exact inputs, and the exact oracle they are
// checked against.
//
// - Random numbers come from a std::mt19937_64 seeded with Catch's --rng-seed and a per-test
//   salt, turned into integers and doubles by the helpers below (not by std::*_distribution,
//   whose output differs between standard libraries), so a seed names one run everywhere.
// - The oracle is exact: the generic Bernstein kernels run with RationalArith, box corners
//   and widths are Rationals, and containment is decided in fmpq. Nothing in here rounds.
// - Every check returns "" on success and otherwise a message; tests assert
//   `CHECK(msg == "")`, so Catch prints the message, and they append `describe(...)` of the
//   inputs (with the seed and the case number) before asserting.
#pragma once

#include "algebra/bernstein/grid.hpp"
#include "algebra/bernstein/kernel.hpp"
#include "algebra/bernstein/patch.hpp"
#include "algebra/exact/rational.hpp"
#include "algebra/poly/polynomial.hpp"

#include <catch2/catch.hpp>
#include <flint/fmpq.h>
#include <flint/fmpq_mpoly.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace algvor::test {

using Rng = std::mt19937_64;

/// The generator of one test case: Catch's seed (printed by Catch, fixed by ctest) mixed
/// with a salt, so that each test draws the same inputs whatever order the tests run in.
inline Rng make_rng(std::uint64_t salt) {
    return Rng(std::uint64_t(Catch::rngSeed()) * 0x9E3779B97F4A7C15ull ^ salt);
}

/// Uniform integer in [lo, hi].
inline long uniform_int(Rng& rng, long lo, long hi) {
    return lo + long(rng() % std::uint64_t(hi - lo + 1));
}
/// Uniform double in [0, 1) with 53 random bits.
inline double uniform01(Rng& rng) {
    return double(rng() >> 11) * 0x1p-53;
}
inline double uniform_real(Rng& rng, double lo, double hi) {
    return lo + (hi - lo) * uniform01(rng);
}
inline bool coin(Rng& rng, int percent) {
    return uniform_int(rng, 0, 99) < percent;
}

// ---- formatting ------------------------------------------------------------------------

/// A double as "%.17g (%a)": readable and exact.
inline std::string fmt(double d) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.17g (%a)", d, d);
    return buf;
}

inline std::string fmt(const Box& b) {
    std::string s = "box";
    for (int a = 0; a < b.nvars; ++a)
        s += " [" + fmt(b.lo[std::size_t(a)]) + ", " + fmt(b.hi[std::size_t(a)]) + "]";
    return s;
}

inline std::string fmt(const Patch& p) {
    std::string s = "patch nvars " + std::to_string(p.nvars) + " deg";
    for (int a = 0; a < p.nvars; ++a)
        s.append(" ").append(std::to_string(p.deg[std::size_t(a)]));
    s += " rad " + fmt(p.rad) + " c";
    for (double v : p.c)
        s.append(" ").append(fmt(v));
    return s;
}

/// Where a failure came from: the seed and case number reproduce it.
inline std::string case_header(int case_no) {
    return "\n[seed " + std::to_string(Catch::rngSeed()) + ", case " + std::to_string(case_no) +
           "]";
}

// ---- exact boxes -----------------------------------------------------------------------

/// A box with exact rational lower corners and widths (the half boxes of a split need not
/// have double corners).
struct ExactBox {
    int nvars = 1;
    std::array<Rational, max_vars> lo, w;

    ExactBox() = default;
    explicit ExactBox(const Box& b) : nvars(b.nvars) {
        for (std::size_t a = 0; a < std::size_t(b.nvars); ++a) {
            lo[a] = Rational::from_double(b.lo[a]);
            w[a] = Rational::from_double(b.hi[a]) - lo[a];
        }
    }
    /// The part [lo + t0 w, lo + t1 w] along axis.
    ExactBox part(int axis, const Rational& t0, const Rational& t1) const {
        ExactBox r = *this;
        const auto a = std::size_t(axis);
        r.lo[a] = lo[a] + t0 * w[a];
        r.w[a] = (t1 - t0) * w[a];
        return r;
    }
    /// The box in one variable fewer (axis removed); a 1-variable box stays as it is.
    ExactBox without(int axis) const {
        if (nvars == 1)
            return *this;
        ExactBox r;
        r.nvars = nvars - 1;
        int m = 0;
        for (int a = 0; a < nvars; ++a)
            if (a != axis) {
                r.lo[std::size_t(m)] = lo[std::size_t(a)];
                r.w[std::size_t(m)] = w[std::size_t(a)];
                ++m;
            }
        return r;
    }
    /// The point lo + t w (t per axis).
    std::array<Rational, max_vars> point(const std::array<Rational, max_vars>& t) const {
        std::array<Rational, max_vars> x;
        for (std::size_t a = 0; a < std::size_t(nvars); ++a)
            x[a] = lo[a] + t[a] * w[a];
        return x;
    }
};

// ---- the exact oracle ------------------------------------------------------------------

inline Grid<Rational> to_rational(const Grid<double>& g) {
    Grid<Rational> r(g.nvars, g.deg);
    for (std::size_t k = 0; k < g.c.size(); ++k)
        r.c[k] = Rational::from_double(g.c[k]);
    return r;
}

/// Exact Bernstein coefficients over `box` of the polynomial with monomial grid `power`.
inline Grid<Rational> exact_bernstein(const Grid<Rational>& power, const ExactBox& box) {
    Grid<Rational> out;
    kernel::power_to_bernstein(RationalArith{}, power, box.lo.data(), box.w.data(), out);
    return out;
}

/// The polynomial with the given dense monomial coefficients.
inline Polynomial polynomial_from_dense(const Grid<Rational>& g) {
    Polynomial p(g.nvars);
    for (int i2 = 0; i2 <= g.deg[2]; ++i2)
        for (int i1 = 0; i1 <= g.deg[1]; ++i1)
            for (int i0 = 0; i0 <= g.deg[0]; ++i0) {
                const ulong exp[max_vars] = {ulong(i0), ulong(i1), ulong(i2)};
                fmpq_mpoly_set_coeff_fmpq_ui(p.get(), g.at(i0, i1, i2).get(), exp, p.ctx());
            }
    return p;
}

/// The partial derivative d/dx_var, by FLINT.
inline Polynomial derivative(const Polynomial& p, int var) {
    Polynomial r(p.nvars());
    fmpq_mpoly_derivative(r.get(), p.get(), slong(var), p.ctx());
    return r;
}

/// The same monomial grid with zero coefficients added up to degrees deg (each >= g's).
inline Grid<Rational> pad(const Grid<Rational>& g, const std::array<int, max_vars>& deg) {
    Grid<Rational> r(g.nvars, deg);
    for (int i2 = 0; i2 <= g.deg[2]; ++i2)
        for (int i1 = 0; i1 <= g.deg[1]; ++i1)
            for (int i0 = 0; i0 <= g.deg[0]; ++i0)
                r.at(i0, i1, i2) = g.at(i0, i1, i2);
    return r;
}

inline std::string fmt(const Grid<Rational>& g) {
    std::string s = "grid nvars " + std::to_string(g.nvars) + " deg";
    for (int a = 0; a < g.nvars; ++a)
        s.append(" ").append(std::to_string(g.deg[std::size_t(a)]));
    s += ":";
    for (const Rational& v : g.c)
        s.append(" ").append(v.str());
    return s;
}

inline std::string shape_of(const Grid<Rational>& g) {
    std::string s = std::to_string(g.nvars) + " vars, deg";
    for (int a = 0; a < g.nvars; ++a)
        s.append(" ").append(std::to_string(g.deg[std::size_t(a)]));
    return s;
}
inline std::string shape_of(const Patch& g) {
    std::string s = std::to_string(g.nvars) + " vars, deg";
    for (int a = 0; a < g.nvars; ++a)
        s.append(" ").append(std::to_string(g.deg[std::size_t(a)]));
    return s;
}

inline bool same_shape(const Grid<Rational>& a, int nvars, const std::array<int, max_vars>& deg) {
    if (a.nvars != nvars)
        return false;
    for (int k = 0; k < nvars; ++k)
        if (a.deg[std::size_t(k)] != deg[std::size_t(k)])
            return false;
    return true;
}

/// |x - y| <= r, exactly.
inline bool within(const Rational& x, const Rational& y, const Rational& r) {
    const Rational d = x - y;
    return d <= r && Rational(0) - r <= d;
}

/// "" if every exact coefficient lies in p.c[k] +- p.rad (decided in fmpq), else a message
/// about the first one that does not.
inline std::string enclosure_failure(const Grid<Rational>& exact, const Patch& p) {
    if (!same_shape(exact, p.nvars, p.deg))
        return "shape: exact " + shape_of(exact) + ", patch " + shape_of(p);
    if (!std::isfinite(p.rad) || !(p.rad >= 0))
        return "radius not finite and >= 0: " + fmt(p.rad);
    const Rational rad = Rational::from_double(p.rad);
    for (std::size_t k = 0; k < p.c.size(); ++k) {
        if (!std::isfinite(p.c[k]))
            return "coefficient " + std::to_string(k) + " not finite";
        if (!within(exact.c[k], Rational::from_double(p.c[k]), rad))
            return "coefficient " + std::to_string(k) + ": exact " + exact.c[k].str() +
                   " not within " + fmt(p.rad) + " of " + fmt(p.c[k]);
    }
    return "";
}

/// "" if the two exact grids are equal, else the first difference.
inline std::string equality_failure(const Grid<Rational>& a, const Grid<Rational>& b) {
    if (!same_shape(a, b.nvars, b.deg))
        return "shape: " + shape_of(a) + " vs " + shape_of(b);
    for (std::size_t k = 0; k < a.c.size(); ++k)
        if (!(a.c[k] == b.c[k]))
            return "coefficient " + std::to_string(k) + ": " + a.c[k].str() + " != " + b.c[k].str();
    return "";
}

/// Monomial grid of the polynomial with axis `axis` set to v, in one variable fewer (a
/// 1-variable grid becomes the degree-0 grid of the value).
inline Grid<Rational> restrict_dense(const Grid<Rational>& g, int axis, const Rational& v) {
    std::array<int, max_vars> d{0, 0, 0};
    int m = 0;
    for (int a = 0; a < g.nvars; ++a)
        if (a != axis)
            d[std::size_t(m++)] = g.deg[std::size_t(a)];
    Grid<Rational> out(m > 0 ? m : 1, d);
    const int n = g.deg[std::size_t(axis)];
    std::vector<Rational> vpow(std::size_t(n) + 1);
    vpow[0] = Rational(1);
    for (int i = 1; i <= n; ++i)
        vpow[std::size_t(i)] = vpow[std::size_t(i - 1)] * v;
    for (int i2 = 0; i2 <= g.deg[2]; ++i2)
        for (int i1 = 0; i1 <= g.deg[1]; ++i1)
            for (int i0 = 0; i0 <= g.deg[0]; ++i0) {
                const std::array<int, max_vars> idx{i0, i1, i2};
                std::array<int, max_vars> o{0, 0, 0};
                int k = 0;
                for (int a = 0; a < g.nvars; ++a)
                    if (a != axis)
                        o[std::size_t(k++)] = idx[std::size_t(a)];
                Rational& r = out.at(o[0], o[1], o[2]);
                r = r + g.at(i0, i1, i2) * vpow[std::size_t(idx[std::size_t(axis)])];
            }
    return out;
}

/// Value of a Bernstein grid at unit parameters t, straight from the definition
/// sum_k b_k prod_a C(n_a, k_a) t_a^k_a (1 - t_a)^(n_a - k_a): no de Casteljau, no kernel.
inline Rational bernstein_value(const Grid<Rational>& b, const std::array<Rational, max_vars>& t) {
    // basis[a][k] = C(n_a, k) t_a^k (1 - t_a)^(n_a - k)
    std::array<std::vector<Rational>, max_vars> basis;
    for (int a = 0; a < max_vars; ++a) {
        const auto sa = std::size_t(a);
        const int n = a < b.nvars ? b.deg[sa] : 0;
        basis[sa].assign(std::size_t(n) + 1, Rational(1));
        if (a >= b.nvars)
            continue;
        const Rational s = Rational(1) - t[sa];
        for (int k = 0; k <= n; ++k) {
            Rational v(kernel::binomial(n, k));
            for (int i = 0; i < k; ++i)
                v = v * t[sa];
            for (int i = k; i < n; ++i)
                v = v * s;
            basis[sa][std::size_t(k)] = v;
        }
    }
    Rational sum;
    for (int i2 = 0; i2 <= b.deg[2]; ++i2)
        for (int i1 = 0; i1 <= b.deg[1]; ++i1)
            for (int i0 = 0; i0 <= b.deg[0]; ++i0)
                sum = sum + b.at(i0, i1, i2) * basis[0][std::size_t(i0)] *
                                basis[1][std::size_t(i1)] * basis[2][std::size_t(i2)];
    return sum;
}

// ---- random inputs ---------------------------------------------------------------------

/// m 2^k with m a random signed integer of 1..53 bits and k in [kmin, kmax]: an exact double.
inline double random_scaled_double(Rng& rng, int kmin = -30, int kmax = 30) {
    const int bits = int(uniform_int(rng, 1, 53));
    const std::uint64_t m = (rng() >> (64 - bits)) | (std::uint64_t(1) << (bits - 1));
    const double v = std::ldexp(double(m), int(uniform_int(rng, kmin, kmax)) - (bits - 1));
    return coin(rng, 50) ? -v : v;
}

/// A coefficient of mixed magnitude: zero (20%), a small p/q, a scaled double, or a small
/// integer. With doubles_only, p/q is replaced by its nearest double.
inline Rational random_coefficient(Rng& rng, bool doubles_only = false) {
    const long kind = uniform_int(rng, 0, 9);
    if (kind < 2)
        return Rational(0);
    if (kind < 5) {
        const Rational q(uniform_int(rng, -60, 60), (unsigned long)uniform_int(rng, 1, 12));
        return doubles_only ? Rational::from_double(q.to_double_down()) : q;
    }
    if (kind < 9)
        return Rational::from_double(random_scaled_double(rng));
    return Rational(uniform_int(rng, -3, 3));
}

struct RandomPolyOptions {
    int min_vars = 1, max_vars = 3;
    int max_deg = 8;
    bool doubles_only = false;
};

/// A random dense monomial grid (some leading coefficients may be zero).
inline Grid<Rational> random_power(Rng& rng, const RandomPolyOptions& o = {}) {
    const int n = int(uniform_int(rng, o.min_vars, o.max_vars));
    std::array<int, max_vars> d{0, 0, 0};
    for (int a = 0; a < n; ++a)
        d[std::size_t(a)] = int(uniform_int(rng, 0, o.max_deg));
    Grid<Rational> g(n, d);
    for (auto& c : g.c)
        c = random_coefficient(rng, o.doubles_only);
    return g;
}

inline Grid<double> to_double_grid(const Grid<Rational>& g) {
    Grid<double> r(g.nvars, g.deg);
    for (std::size_t k = 0; k < g.c.size(); ++k) {
        r.c[k] = g.c[k].to_double_down();
        REQUIRE(Rational::from_double(r.c[k]) == g.c[k]); // exact doubles only
    }
    return r;
}

/// One axis of a random box: dyadic, arbitrary, narrow (width ~1e-6), far from the origin,
/// far and narrow, or [0, 1] / [-1, 1].
inline void random_axis(Rng& rng, double& lo, double& hi, bool moderate = false) {
    static constexpr long moderate_kinds[3] = {0, 1, 5};
    const long kind = moderate ? moderate_kinds[uniform_int(rng, 0, 2)] : uniform_int(rng, 0, 5);
    switch (kind) {
    case 0:
        lo = std::ldexp(double(uniform_int(rng, -8, 8)), -int(uniform_int(rng, 0, 4)));
        hi = lo + std::ldexp(1.0, -int(uniform_int(rng, -2, 6)));
        break;
    case 1:
        lo = uniform_real(rng, -3, 3);
        hi = lo + uniform_real(rng, 0.001, 4);
        break;
    case 2:
        lo = uniform_real(rng, -3, 3);
        hi = lo + 1e-6 * uniform_real(rng, 0.5, 1.5);
        break;
    case 3:
        lo = (coin(rng, 50) ? -1 : 1) * uniform_real(rng, 1e3, 1e5);
        hi = lo + uniform_real(rng, 0.01, 10);
        break;
    case 4:
        lo = (coin(rng, 50) ? -1 : 1) * uniform_real(rng, 1e2, 1e4);
        hi = lo + 1e-6 * uniform_real(rng, 0.5, 1.5);
        break;
    default:
        lo = coin(rng, 50) ? 0.0 : -1.0;
        hi = 1.0;
        break;
    }
    if (!(hi > lo))
        hi = std::nextafter(lo, INFINITY);
}

inline Box random_box(Rng& rng, int nvars, bool moderate = false) {
    Box b;
    b.nvars = nvars;
    for (std::size_t a = 0; a < std::size_t(nvars); ++a)
        random_axis(rng, b.lo[a], b.hi[a], moderate);
    return b;
}

/// A random rational in [0, 1]: p/q with q up to 2^20, the ends included now and then.
inline Rational random_unit_rational(Rng& rng) {
    const long kind = uniform_int(rng, 0, 19);
    if (kind == 0)
        return Rational(0);
    if (kind == 1)
        return Rational(1);
    const unsigned long q = (unsigned long)uniform_int(rng, 1, 1 << 20);
    return Rational(uniform_int(rng, 0, long(q)), q);
}

/// A random double in [0, 1]: 53 random bits, a dyadic, or an end.
inline double random_unit_double(Rng& rng) {
    const long kind = uniform_int(rng, 0, 9);
    if (kind == 0)
        return 0.0;
    if (kind == 1)
        return 1.0;
    if (kind < 4)
        return std::ldexp(double(uniform_int(rng, 0, 64)), -6);
    return uniform01(rng);
}

inline std::string describe(const Grid<Rational>& power, const Box& box, int case_no) {
    return case_header(case_no) + "\npolynomial " + polynomial_from_dense(power).str() + "\n" +
           fmt(box);
}

} // namespace algvor::test

// Double-precision Bernstein patches with a rigorous radius: the workhorse of algvor.
//
// Contract
// - A `Patch` is a tensor Bernstein grid over the unit box [0,1]^nvars (1..3 variables, any
//   degrees up to max_degree per variable) of double coefficients c plus one radius rad >= 0:
//   the exact Bernstein coefficients of the exact polynomial it stands for, over the box it
//   was made for, lie in c[k] +- rad for every k. Which box that is, the caller keeps.
// - Every operation returns a patch for which that holds again: the midpoints are computed in
//   round-to-nearest, and rad grows by a bound of what the operation can have lost (a
//   first-order error analysis made rigorous by rounding.hpp's `up`). Conversion and point
//   evaluation run in interval arithmetic under an UpwardRounding guard; nothing here changes
//   the rounding mode outside such a guard.
// - Bounds and signs are certain: `sign` answers positive / negative only when the whole
//   enclosure is, zero only for a patch that is exactly zero, and unknown otherwise: the
//   caller then splits or escalates (certify/).
#pragma once

#include "algebra/bernstein/grid.hpp"
#include "algebra/numeric/interval.hpp"
#include "algebra/numeric/rounding.hpp"
#include "algebra/poly/polynomial.hpp"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace algvor {

enum class Sign { negative, zero, positive, unknown };

const char* to_string(Sign s);

struct Patch : Grid<double> {
    double rad = 0;

    // (User-provided, not defaulted: a value-initialised Patch, as std::vector::resize and
    // Patch{} make them, would otherwise be zeroed whole first, its coefficients' inline
    // buffer too, which nothing reads before writing: the subdivision's pool of patches grew
    // by memset, 0.7M instructions of random point n = 800 under callgrind.)
    Patch() noexcept {}
    Patch(int n, std::array<int, max_vars> d) : Grid<double>(n, d) {}
};

/// Bernstein enclosure over `box` of the polynomial with monomial coefficients `power`
/// (exact doubles; nvars must match the box).
Patch from_power(const Grid<double>& power, const Box& box);
/// Same for monomial coefficients known as enclosures (each exact coefficient in its interval).
Patch from_power(const Grid<Interval>& power, const Box& box);
/// The 1-variable enclosure over [lo, hi] of the restriction t -> f(c, t) (fixed_axis 0) or
/// t -> f(t, c) (fixed_axis 1) of the 2-variable polynomial f whose monomial coefficients
/// lie in `power`: Horner in the fixed variable, then the conversion above, all in interval
/// arithmetic under one guard (a field's patch on a side segment).
Patch from_power_on_line(const Grid<Interval>& power, int fixed_axis, double c, double lo,
                         double hi);
/// Same for an exact polynomial, converted exactly and then rounded (rad is the largest
/// rounding); degrees at least `min_deg` per variable.
Patch from_power(const Polynomial& p, const Box& box,
                 std::array<int, max_vars> min_deg = {0, 0, 0});

/// de Casteljau split at the midpoint of `axis`: lo over [0, 1/2], hi over [1/2, 1].
/// lo and hi keep their storage when already of the right shape (no allocation).
void split(const Patch& p, int axis, Patch& lo, Patch& hi);
/// Split at parameter t in (0, 1): lo over [0, t], hi over [t, 1] (t exact as given).
void split(const Patch& p, int axis, double t, Patch& lo, Patch& hi);

/// The degree-0 patch (in nvars variables) whose enclosure contains the interval r
/// (unbounded r: rad = +infinity).
Patch constant_patch(const Interval& r, int nvars);
/// The patch on the side u_axis = 0 (side 0) or u_axis = 1 (side 1), in one variable fewer
/// (a 1-variable patch restricted gives a 1-variable patch of degree 0: the end value).
Patch restrict_to_side(const Patch& p, int axis, int side);
/// The same into `out` (not p), which keeps its storage when already of that shape.
void restrict_to_side(const Patch& p, int axis, int side, Patch& out);

/// Partial derivative d/dx_axis, where the patch's box has the given width along axis. The
/// width must be the box's exact width (hi - lo is exact for the dyadic boxes of a
/// subdivision; for other boxes pass an exact value or use certify/'s exact derivative).
Patch derivative(const Patch& p, int axis, double width);

/// Degree elevation to degrees deg (each >= the patch's).
Patch elevate(const Patch& p, std::array<int, max_vars> deg);

/// a + b and a - b, elevating both to their common degrees first.
Patch add(const Patch& a, const Patch& b);
Patch sub(const Patch& a, const Patch& b);
/// sub(a, b) into `out`, which keeps its storage when already of that shape.
void sub(const Patch& a, const Patch& b, Patch& out);

/// Certain lower and upper bounds of the polynomial over the box (the control-grid bounds).
double min_bound(const Patch& p);
double max_bound(const Patch& p);
/// Both at once, in one pass (the same values as min_bound and max_bound).
void bounds(const Patch& p, double& lo, double& hi);
Sign sign(const Patch& p);
/// sign(sub(a, b)) without building the difference when the degrees agree.
Sign sign_of_difference(const Patch& a, const Patch& b);
/// The same for two 2-variable patches whose exact polynomials the caller knows to differ by
/// an affine function (two fields of one linear family): an affine function's range over the
/// box is the hull of its values at the four corners, which are the corner coefficients
/// (within each patch's radius), so the four corner differences decide. Certain as
/// sign_of_difference, and positive or negative wherever it is (its corners are among all the
/// coefficients, its rounding bound no larger), at a third of the cost. Patches in other than
/// 2 variables: sign_of_difference. (Inline, below: the pair tests of the subdivision and
/// the leaves call it millions of times.)
inline Sign sign_of_affine_difference(const Patch& a, const Patch& b);
/// What sign_of_affine_difference reads of a 2-variable patch: its corner coefficients
/// (its values at the corners (lo, lo), (hi, lo), (lo, hi), (hi, hi), within rad) and rad.
/// A box's fields are read once and their pairs compared many times (the subdivision's
/// dominance test).
struct Corners {
    double v[4];
    double rad;
};
[[gnu::always_inline]] inline Corners corners(const Patch& p) {
    const std::size_t r = std::size_t(p.deg[0]) + 1;
    const double* c = p.c.data();
    return {{c[0], c[r - 1], c[r * std::size_t(p.deg[1])], c[p.c.size() - 1]}, p.rad};
}
namespace patch_detail {

// (1 + 5u)^n - 1 <= 5.01 n u for n <= max_degree: the growth of M through n levels.
inline constexpr double growth = 1.0 + 1e-12;

// The largest |c_k| of a degree-(2, 2) patch's nine coefficients. SSE2: two at a time. M is a
// maximum: exact, in any order. MAXPD returns its second operand where either is a NaN, so
// the running maximum goes second and starts at 0: a NaN coefficient is skipped, as
// std::max(M, x) skips it in the scalar code, and never replaces the maximum of the
// coefficients before it.
[[gnu::always_inline]] inline double max_abs9(const double* in) {
#if defined(__SSE2__)
    const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffff));
    __m128d mv = _mm_setzero_pd();
    for (std::size_t k = 0; k < 8; k += 2)
        mv = _mm_max_pd(_mm_and_pd(_mm_loadu_pd(in + k), abs_mask), mv);
    mv = _mm_max_pd(_mm_and_pd(_mm_load_sd(in + 8), abs_mask), mv); // (upper lane 0)
    return std::max(_mm_cvtsd_f64(mv), _mm_cvtsd_f64(_mm_unpackhi_pd(mv, mv)));
#else
    double M = 0;
    for (std::size_t k = 0; k < 9; ++k)
        M = std::max(M, std::fabs(in[k]));
    return M;
#endif
}

// The radius of both halves of a degree-(2, 2) midpoint split: two levels, each
// fl((a + b) / 2) erring by at most u |result| + eta/2 (the halving of a subnormal); the
// inherited radius is carried unchanged (convex weights).
[[gnu::always_inline]] inline double half_radius22(const Patch& p) {
    const double e = up(up(2.0 * unit_roundoff * max_abs9(p.c.data())) * growth) + 2.0 * eta;
    return up(p.rad + e);
}

// The kernel's unrolled midpoint split of a degree-(2, 2) grid, the same operations, without
// its line walk: the coefficients of the lower half into l and of the upper half into h, each
// only where asked for (lo, hi). Per line (c0, c1, c2): l1 = (c0 + c1) / 2, m = (c1 + c2) / 2,
// l2 = (l1 + m) / 2; lo gets (c0, l1, l2), hi (l2, m, c2).
template <bool lo, bool hi>
[[gnu::always_inline]] inline void split22(const double* in, int axis, double* l, double* h) {
#if defined(__SSE2__)
    // The same operations, two at a time (each lane rounds as the scalar code does): the
    // lines along x are rows of three, (c0, c1) and (c1, c2) halved in one step; the lines
    // along y are columns, the first two of them side by side.
    const __m128d half = _mm_set1_pd(0.5);
    if (axis == 0) {
        for (std::size_t b = 0; b < 9; b += 3) {
            const __m128d c01 = _mm_loadu_pd(in + b), c12 = _mm_loadu_pd(in + b + 1);
            const __m128d lm = _mm_mul_pd(_mm_add_pd(c01, c12), half); // (l1, m)
            const __m128d l2 = _mm_mul_sd(_mm_add_sd(lm, _mm_unpackhi_pd(lm, lm)), half);
            if constexpr (lo) {
                _mm_storeu_pd(l + b, _mm_unpacklo_pd(c01, lm)); // (c0, l1)
                _mm_store_sd(l + b + 2, l2);
            }
            if constexpr (hi) {
                _mm_store_sd(h + b, l2);
                _mm_storeu_pd(h + b + 1, _mm_unpackhi_pd(lm, c12)); // (m, c2)
            }
        }
        return;
    }
    const __m128d c0 = _mm_loadu_pd(in), c1 = _mm_loadu_pd(in + 3), c2 = _mm_loadu_pd(in + 6);
    const __m128d l1 = _mm_mul_pd(_mm_add_pd(c0, c1), half),
                  m = _mm_mul_pd(_mm_add_pd(c1, c2), half),
                  l2 = _mm_mul_pd(_mm_add_pd(l1, m), half);
    const double d0 = in[2], d1 = in[5], d2 = in[8];
    const double e1 = (d0 + d1) * 0.5, em = (d1 + d2) * 0.5, e2 = (e1 + em) * 0.5;
    if constexpr (lo) {
        _mm_storeu_pd(l, c0);
        _mm_storeu_pd(l + 3, l1);
        _mm_storeu_pd(l + 6, l2);
        l[2] = d0;
        l[5] = e1;
        l[8] = e2;
    }
    if constexpr (hi) {
        _mm_storeu_pd(h, l2);
        _mm_storeu_pd(h + 3, m);
        _mm_storeu_pd(h + 6, c2);
        h[2] = e2;
        h[5] = em;
        h[8] = d2;
    }
#else
    const std::size_t st = axis == 0 ? 1 : 3, step = axis == 0 ? 3 : 1;
    for (std::size_t line = 0; line < 3; ++line) {
        const std::size_t b = line * step;
        const double c0 = in[b], c1 = in[b + st], c2 = in[b + 2 * st];
        const double l1 = (c0 + c1) * 0.5, m = (c1 + c2) * 0.5, l2 = (l1 + m) * 0.5;
        if constexpr (lo) {
            l[b] = c0;
            l[b + st] = l1;
            l[b + 2 * st] = l2;
        }
        if constexpr (hi) {
            h[b] = l2;
            h[b + st] = m;
            h[b + 2 * st] = c2;
        }
    }
#endif
}

[[gnu::always_inline]] inline bool is_quadratic(const Grid<double>& q) {
    return q.nvars == 2 && q.deg[0] == 2 && q.deg[1] == 2 && q.c.size() == 9;
}

} // namespace patch_detail

/// For a 2-variable patch of degrees (2, 2) and axis 0 or 1: corners(lo) and corners(hi) of
/// split(p, axis, lo, hi), the same values and radius, without the split (a box's children
/// are filtered on their corners; only the fields they keep are split, by split_half).
[[gnu::always_inline]] inline void split_corners(const Patch& p, int axis, Corners& lo,
                                                 Corners& hi) {
    const double* c = p.c.data();
    // The last value of a line's de Casteljau triangle, as split22 computes it.
    auto l2 = [](double c0, double c1, double c2) {
        return ((c0 + c1) * 0.5 + (c1 + c2) * 0.5) * 0.5;
    };
    const double rad = patch_detail::half_radius22(p);
    if (axis == 0) {
        const double b = l2(c[0], c[1], c[2]), t = l2(c[6], c[7], c[8]);
        lo = {{c[0], b, c[6], t}, rad};
        hi = {{b, c[2], t, c[8]}, rad};
    } else {
        const double l = l2(c[0], c[3], c[6]), r = l2(c[2], c[5], c[8]);
        lo = {{c[0], c[2], l, r}, rad};
        hi = {{l, r, c[6], c[8]}, rad};
    }
}

/// The same p and axis: the lower (side 0) or upper (side 1) half of split(p, axis, lo, hi),
/// its coefficients computed alike, its radius `rad` (split_corners' radius of that half).
/// `out` (not p) keeps its storage when already of that shape.
[[gnu::always_inline]] inline void split_half(const Patch& p, int axis, int side, double rad,
                                              Patch& out) {
    if (!patch_detail::is_quadratic(out))
        out.reshape(2, p.deg);
    if (side == 0)
        patch_detail::split22<true, false>(p.c.data(), axis, out.c.data(), nullptr);
    else
        patch_detail::split22<false, true>(p.c.data(), axis, nullptr, out.c.data());
    out.rad = rad;
}

/// sign_of_affine_difference(a, b) from corners(a) and corners(b) (2-variable patches).
[[gnu::always_inline]] inline Sign sign_of_affine_difference(const Corners& a, const Corners& b) {
    const double d0 = a.v[0] - b.v[0], d1 = a.v[1] - b.v[1], d2 = a.v[2] - b.v[2],
                 d3 = a.v[3] - b.v[3];
    const double lo = std::min(std::min(d0, d1), std::min(d2, d3));
    const double hi = std::max(std::max(d0, d1), std::max(d2, d3));
    if (!(lo > 0) && !(hi < 0)) { // undecided, zero, or not finite: the careful path
        // (The radii first: they are nonzero on every patch split from another, and the
        // compiler evaluates the whole condition without branches.)
        if (a.rad != 0 || b.rad != 0)
            return Sign::unknown;
        if (d0 == 0 && d1 == 0 && d2 == 0 && d3 == 0)
            return Sign::zero; // zero at the four corners, exactly: the affine function is 0
        return Sign::unknown;
    }
    if (!std::isfinite(d0 + d1 + d2 + d3))
        return Sign::unknown;
    // Each difference rounded (error <= u |d|, |d| <= M); the result a step outward.
    const double M = std::max(std::fabs(lo), std::fabs(hi));
    const double rad = up(up(a.rad + b.rad) + up(unit_roundoff * M));
    if (lo > 0) {
        const double t = lo - rad;
        return t - (std::fabs(t) * 0x1p-51 + eta) > 0 ? Sign::positive : Sign::unknown;
    }
    const double t = hi + rad;
    return t + (std::fabs(t) * 0x1p-51 + eta) < 0 ? Sign::negative : Sign::unknown;
}
inline Sign sign_of_affine_difference(const Patch& a, const Patch& b) {
    if (a.nvars != 2 || b.nvars != 2)
        return sign_of_difference(a, b);
    return sign_of_affine_difference(corners(a), corners(b));
}
inline bool certainly_positive(const Patch& p) {
    return sign(p) == Sign::positive;
}
inline bool certainly_negative(const Patch& p) {
    return sign(p) == Sign::negative;
}

/// Enclosure of the value at a point of the box (coordinates in the box's units).
Interval evaluate(const Patch& p, const Box& box, const double* point);
/// Enclosure of the value at unit-box parameters t (each in [0, 1], exact).
Interval evaluate_unit(const Patch& p, const double* t);
/// Enclosure of the range over a sub-box of parameters (each t[a] within [0, 1]): de Casteljau
/// in interval arithmetic, which overestimates by O(width).
Interval evaluate_range(const Patch& p, const Interval* t);

} // namespace algvor

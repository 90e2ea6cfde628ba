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

namespace algvor {

enum class Sign { negative, zero, positive, unknown };

const char* to_string(Sign s);

struct Patch : Grid<double> {
    double rad = 0;

    Patch() = default;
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
/// sign_of_affine_difference(a, b) from corners(a) and corners(b) (2-variable patches).
[[gnu::always_inline]] inline Sign sign_of_affine_difference(const Corners& a, const Corners& b) {
    const double d0 = a.v[0] - b.v[0], d1 = a.v[1] - b.v[1], d2 = a.v[2] - b.v[2],
                 d3 = a.v[3] - b.v[3];
    const double lo = std::min(std::min(d0, d1), std::min(d2, d3));
    const double hi = std::max(std::max(d0, d1), std::max(d2, d3));
    if (!(lo > 0) && !(hi < 0)) { // undecided, zero, or not finite: the careful path
        if (d0 == 0 && d1 == 0 && d2 == 0 && d3 == 0 && a.rad == 0 && b.rad == 0)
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

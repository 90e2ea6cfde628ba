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
#include "algebra/poly/polynomial.hpp"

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

/// Partial derivative d/dx_axis, where the patch's box has the given width along axis. The
/// width must be the box's exact width (hi - lo is exact for the dyadic boxes of a
/// subdivision; for other boxes pass an exact value or use certify/'s exact derivative).
Patch derivative(const Patch& p, int axis, double width);

/// Degree elevation to degrees deg (each >= the patch's).
Patch elevate(const Patch& p, std::array<int, max_vars> deg);

/// a + b and a - b, elevating both to their common degrees first.
Patch add(const Patch& a, const Patch& b);
Patch sub(const Patch& a, const Patch& b);

/// Certain lower and upper bounds of the polynomial over the box (the control-grid bounds).
double min_bound(const Patch& p);
double max_bound(const Patch& p);
/// Both at once, in one pass (the same values as min_bound and max_bound).
void bounds(const Patch& p, double& lo, double& hi);
Sign sign(const Patch& p);
/// sign(sub(a, b)) without building the difference when the degrees agree.
Sign sign_of_difference(const Patch& a, const Patch& b);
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

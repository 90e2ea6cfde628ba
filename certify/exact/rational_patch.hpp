// Bernstein patches over exact rationals: the last rung of the escalation ladder.
//
// Contract
// - A `RationalPatch` is a tensor Bernstein grid over the unit box [0,1]^nvars with exact
//   rational (FLINT fmpq) coefficients: the Bernstein coefficients of an exact polynomial over
//   the box the caller keeps. Every operation runs the generic kernels of
//   algebra/bernstein/kernel.hpp with `RationalArith`, so results are exact: no error bound,
//   only cost (coefficient sizes grow with degree and with the bit sizes of box corners and
//   split points). Box corners are doubles, taken at their exact binary values.
// - Signs are decided on the control grid: `exact_sign` answers positive (negative) when
//   every coefficient is > 0 (< 0), which proves the sign of the polynomial on the closed box;
//   zero when every coefficient is 0 (the zero polynomial); unknown otherwise. Unknown here is
//   final for this box: the control grid cannot decide, though the polynomial may still have
//   one sign (split, or use an algebraic argument such as a resultant).
// - Invalid arguments (an axis outside the patch, a side other than 0 or 1, t outside (0, 1),
//   a non-positive width, a degree that would drop or exceed max_degree, a point outside the box,
//   patches in different numbers of variables) throw std::invalid_argument.
// - Output grids of exact_split must be distinct objects from the input and from each other.
#pragma once

#include "algebra/bernstein/grid.hpp"
#include "algebra/bernstein/patch.hpp"
#include "algebra/exact/rational.hpp"
#include "algebra/poly/polynomial.hpp"

#include <array>

namespace algvor {

using RationalPatch = Grid<Rational>;

/// The exact width hi - lo of a box along axis.
Rational exact_width(const Box& box, int axis);

/// Exact Bernstein coefficients over `box` of the polynomial p; degrees at least `min_deg`
/// per variable.
RationalPatch exact_from_power(const Polynomial& p, const Box& box,
                               std::array<int, max_vars> min_deg = {0, 0, 0});

/// de Casteljau split at the midpoint of `axis`: lo over [0, 1/2], hi over [1/2, 1].
void exact_split(const RationalPatch& p, int axis, RationalPatch& lo, RationalPatch& hi);
/// Split at the parameter t in (0, 1): lo over [0, t], hi over [t, 1].
void exact_split(const RationalPatch& p, int axis, const Rational& t, RationalPatch& lo,
                 RationalPatch& hi);

/// The patch on the side u_axis = 0 (side 0) or u_axis = 1 (side 1), in one variable fewer
/// (a 1-variable patch gives a 1-variable patch of degree 0: the end value).
RationalPatch exact_restrict_to_side(const RationalPatch& p, int axis, int side);

/// Partial derivative d/dx_axis, where the patch's box has the given width (> 0) along axis
/// (see exact_width). Degree drops by one along axis (a degree-0 axis gives the zero patch of
/// degree 0).
RationalPatch exact_derivative(const RationalPatch& p, int axis, const Rational& width);

/// Degree elevation to degrees deg (each >= the patch's, <= max_degree).
RationalPatch exact_elevate(const RationalPatch& p, std::array<int, max_vars> deg);

/// a + b and a - b, elevating both to their common degrees first.
RationalPatch exact_add(const RationalPatch& a, const RationalPatch& b);
RationalPatch exact_sub(const RationalPatch& a, const RationalPatch& b);

/// Smallest and largest coefficient: the control-grid bounds of the polynomial over the box.
Rational exact_min_coefficient(const RationalPatch& p);
Rational exact_max_coefficient(const RationalPatch& p);
Sign exact_sign(const RationalPatch& p);

/// Value at a point of the box (nvars coordinates in the box's units; lo <= point <= hi; a
/// degenerate side, hi = lo, takes parameter 0).
Rational exact_evaluate(const RationalPatch& p, const Box& box, const Rational* point);
/// Value at unit-box parameters t (each in [0, 1]).
Rational exact_evaluate_unit(const RationalPatch& p, const Rational* t);

} // namespace algvor

// Bernstein patches over Arb balls: the second rung of the escalation ladder.
//
// Contract
// - A `BallPatch` is a tensor Bernstein grid over the unit box [0,1]^nvars whose coefficients
//   are Arb balls (1..3 variables, degrees up to max_degree per variable). It encloses a
//   polynomial when every exact Bernstein coefficient of that polynomial, over the box the
//   patch was made for, lies in the corresponding ball. Which box that is, the caller keeps
//   (as with algebra/bernstein/patch.hpp's double `Patch`, whose operations these mirror).
// - Every operation here takes an enclosing patch to an enclosing patch: it runs the generic
//   kernels of algebra/bernstein/kernel.hpp with `BallArith` at `prec` bits, and Arb's radius
//   tracking makes the result contain the exact result. No error analysis is needed here, and
//   none is done; `prec` only decides how tight the balls stay. Exact inputs (rational
//   coefficients, split parameters, evaluation points) each become one ball at `prec` bits
//   that contains them; box corners are taken exactly.
// - Bounds and signs are certain: `ball_min_bound` / `ball_max_bound` are doubles rounded
//   outward; `ball_sign` answers positive (negative) only when every coefficient ball lies
//   in (0, inf) (in (-inf, 0)), zero only when every coefficient is the exact ball 0, and
//   unknown otherwise. Unknown is an answer: the caller splits, raises `prec`, or goes on to
//   the exact rationals of certify/exact/rational_patch.hpp.
// - Invalid arguments (an axis outside the patch, a side other than 0 or 1, t outside (0, 1),
//   a non-positive width, a degree that would drop or exceed max_degree, a point outside the box,
//   prec < 2, patches in different numbers of variables) throw std::invalid_argument.
// - Output grids of ball_split must be distinct objects from the input and from each other.
#pragma once

#include "algebra/bernstein/grid.hpp"
#include "algebra/bernstein/patch.hpp"
#include "algebra/exact/rational.hpp"
#include "algebra/poly/polynomial.hpp"
#include "certify/arb/ball.hpp"

#include <array>

namespace algvor {

using BallPatch = Grid<Ball>;

/// Bernstein enclosure over `box` of the exact polynomial p, at prec bits; degrees at least
/// `min_deg` per variable. The box's corners are taken exactly (doubles).
BallPatch ball_from_power(const Polynomial& p, const Box& box, slong prec,
                          std::array<int, max_vars> min_deg = {0, 0, 0});

/// The ball patch of a double patch: coefficient k is the exact ball c[k] +- rad (the radius
/// rounded up to Arb's magnitude type). Encloses whatever the double patch encloses.
BallPatch ball_from_patch(const Patch& p);

/// de Casteljau split at the midpoint of `axis`: lo over [0, 1/2], hi over [1/2, 1].
void ball_split(const BallPatch& p, int axis, slong prec, BallPatch& lo, BallPatch& hi);
/// Split at the exact parameter t in (0, 1): lo over [0, t], hi over [t, 1].
void ball_split(const BallPatch& p, int axis, const Rational& t, slong prec, BallPatch& lo,
                BallPatch& hi);

/// The patch on the side u_axis = 0 (side 0) or u_axis = 1 (side 1), in one variable fewer
/// (a 1-variable patch gives a 1-variable patch of degree 0: the end value). Exact: a side's
/// coefficients are a subset of the patch's.
BallPatch ball_restrict_to_side(const BallPatch& p, int axis, int side);

/// Partial derivative d/dx_axis, where the patch's box has the given width (> 0) along axis:
/// the kernel's derivative in the unit parameter, divided by the width. Degree drops by one
/// along axis (a degree-0 axis gives the exact zero patch of degree 0). The width is taken
/// as exact: box.width(axis) is exact for the dyadic boxes of a subdivision, but hi - lo
/// rounds for general double corners; pass exact_width(box, axis) there
/// (certify/exact/rational_patch.hpp).
BallPatch ball_derivative(const BallPatch& p, int axis, const Rational& width, slong prec);
BallPatch ball_derivative(const BallPatch& p, int axis, double width, slong prec);

/// Degree elevation to degrees deg (each >= the patch's, <= max_degree).
BallPatch ball_elevate(const BallPatch& p, std::array<int, max_vars> deg, slong prec);

/// a + b and a - b, elevating both to their common degrees first.
BallPatch ball_add(const BallPatch& a, const BallPatch& b, slong prec);
BallPatch ball_sub(const BallPatch& a, const BallPatch& b, slong prec);

/// Certain lower and upper bounds of the polynomial over the box (the control-grid bounds of
/// the coefficient balls), as doubles rounded outward.
double ball_min_bound(const BallPatch& p);
double ball_max_bound(const BallPatch& p);
Sign ball_sign(const BallPatch& p);

/// Enclosure of the value at an exact point of the box (nvars coordinates in the box's
/// units; lo <= point <= hi). The unit parameters (x - lo) / (hi - lo) are formed exactly and
/// rounded to prec bits once (a degenerate side, hi = lo, takes parameter 0).
Ball ball_evaluate(const BallPatch& p, const Box& box, const Rational* point, slong prec);
/// Enclosure of the value at exact unit-box parameters t (each in [0, 1]).
Ball ball_evaluate_unit(const BallPatch& p, const Rational* t, slong prec);

} // namespace algvor

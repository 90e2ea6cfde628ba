// Exact Apollonius (additively weighted) vertices: points of the plane where three or more
// circle sites are at one common distance, decided exactly over Q(sqrt D).
//
// Contract
// - A circle site is c = (cx, cy), r >= 0 in Q, its distance d(q) = |q - c| - r (negative
//   inside). `circle_from_offset` recovers (cx, cy, r) from the site's exact
//   g = (x - cx)^2 + (y - cy)^2 - (z + r)^2 (certify/exact/implicitize.hpp circle_offset),
//   proved by comparing every coefficient of g with that form exactly; false for any other
//   polynomial.
// - q with d_i(q) = t for i in a triple satisfies |q - c_i|^2 = (t + r_i)^2 and t + r_i >= 0.
//   The pairwise differences are two equations linear in (x, y, t) over Q; where their 2 x 3
//   matrix has rank 2, two unknowns are affine in the third (the pivot is a 2 x 2 minor that is
//   nonzero exactly; the centres' orientation first, so that t is the free one), and one
//   quadric gives a quadratic in it: its roots are in Q(sqrt D), D its discriminant. Every
//   root is kept only where t + r_i >= 0 for the triple (else it is the other sheet of the
//   cones, no common distance). Equal radii are no special case: x, y come out constant.
//   A triple of rank < 2 (collinear centres with radii in affine proportion: parallel or
//   identical bisector lines, or a common curve) gives no isolated point and is skipped, as
//   is one whose quadratic vanishes identically (a curve of common distance): `complete` is
//   false then (the points of such sets are found from other triples, or not at all).
// - Every other circle j of the list is then compared exactly at the point, in Q(sqrt D):
//   equal when |q - c_j|^2 = (t + r_j)^2 and t + r_j >= 0; larger when t + r_j < 0 or
//   |q - c_j|^2 > (t + r_j)^2; smaller otherwise. Signs of a + b sqrt D are decided exactly
//   (the signs of a, b and of a^2 - b^2 D), so nothing is left undecided.
// - `apollonius_points(circles, box)` returns each point of the closed box (box = {x0, x1, y0,
//   y1}) where three or more of the circles are equal and none is smaller, once (the same
//   point found from several triples is merged by its canonical description), with the
//   indices (into `circles`) of the equal ones, ascending. `point` is the canonical exact
//   description of algebraic_point.hpp (a rational coordinate has a degree-1 m; an
//   irrational one the minimal polynomial t^2 - 2 a t + a^2 - b^2 D of a + b sqrt D, the root
//   index and a dyadic isolating interval certified by a sign change), so that keys agree
//   with those of every other exact vertex, and sign / compare work on it.
// - Cost: C(n, 3) triples, each a few dozen rational operations and then n comparisons; meant
//   for the fields of one leaf (n <= 8 or so).
#pragma once

#include "algebra/exact/rational.hpp"
#include "algebra/poly/polynomial.hpp"
#include "certify/exact/algebraic_point.hpp"

#include <array>
#include <vector>

namespace algvor {

struct ExactCircle {
    Rational cx, cy, r;
};

/// (cx, cy, r) of g = (x - cx)^2 + (y - cy)^2 - (z + r)^2 (3 variables), proved; false if g is
/// no such polynomial (or r < 0).
bool circle_from_offset(const Polynomial& g, ExactCircle& out);

struct ApolloniusPoint {
    AlgebraicPoint point;     ///< canonical description of (x, y)
    bool rational = false;    ///< both coordinates rational: x, y below are exact
    Rational x, y;            ///< when rational
    std::array<double, 2> approx{0, 0}; ///< doubles near the point (rational: rounded down)
    std::vector<int> equal;   ///< indices of the circles at the common distance, ascending
};

/// Points of the closed box where three or more circles are at their least common distance
/// (no circle of the list nearer). `complete` is false if some triple was skipped (rank < 2,
/// or a curve of solutions).
std::vector<ApolloniusPoint> apollonius_points(const std::vector<ExactCircle>& circles,
                                               const std::array<Rational, 4>& box,
                                               bool& complete);

/// Which of the circles equal at `ap` (ap.equal) have cells that reach the point: two of them
/// seen from the point in one direction (q - c_i, q - c_j positively parallel: their
/// gradients, unit vectors, coincide) are nested, the nearer centre's field >= the farther's
/// everywhere (d(a) = |a u + h| - a does not increase with a, Cauchy-Schwarz), so the nearer
/// one's cell is empty: it does not reach. The others' gradients are distinct points of the
/// unit circle, each outside the hull of the rest: their cells reach it (first order,
/// Gordan). `reaches[k]` for ap.equal[k]; false when a sign is undecided or the point is a
/// centre (q = c_i, t + r_i = 0: no gradient), nothing claimed then.
bool circles_reaching(const std::vector<ExactCircle>& circles, const ApolloniusPoint& ap,
                      std::vector<int>& reaches);

} // namespace algvor

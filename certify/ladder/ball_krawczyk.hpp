// The Krawczyk test for a three-site vertex of curved bisectors, redone on Arb balls.
//
// Contract
// - `ball_krawczyk(p, q, box, ...)` decides whether the system p = q = 0 of two exact
//   polynomials in x, y (for a vertex: p = f_a - f_b, q = f_a - f_c) has exactly one zero in
//   the closed box, none, or neither can be shown. At `first_prec` bits, then twice that, up to
//   `max_prec` (the ladder's cap, certify/ladder/ladder.hpp), it runs the Krawczyk operator
//   K(X) = m - Y F(m) + (I - Y J)(X - m) in ball arithmetic: F(m) at the box's midpoint from
//   p's and q's exact coefficients (each rounded once to the precision), the Jacobian J
//   enclosed over the whole box by the coefficient range of Bernstein patches of the partial
//   derivatives built at that precision from the exact polynomials, Y the inverse of J's
//   midpoint (any Y is valid; a good one contracts). K(X) missing X: no zero (every zero in X
//   lies in K(X)). K(X) inside the interior of X: exactly one zero, contracted by
//   X <- K(X) n X (the same J serves every sub-box) to a tight enclosure. Otherwise the next
//   precision, unless the image did not tighten from the previous one (its width is then the
//   Jacobian's spread over the box, which no precision changes: the caller splits).
//   There is no exact rung: the test is on sets, not on one sign.
// - With `inner` (a box inside `box`: the leaf, `box` its grown copy, as leaf.hpp retries a
//   vertex next to the boundary), the answer is about `inner`: unique when the unique zero of
//   `box` is proved inside inner's interior, none when `box` has no zero or its unique zero
//   lies outside the closed inner; comparisons with the corners are exact.
// - When unique, lo/hi enclose the zero (doubles rounded outward). `counts` gets one ball
//   decision (by_prec at the deciding level) for unique and none, one undecided otherwise.
// - Invalid arguments (p or q not in 2 variables, a box not in 2 variables or empty, inner
//   not inside box, first_prec < 2) throw std::invalid_argument.
#pragma once

#include "algebra/bernstein/grid.hpp"
#include "algebra/poly/polynomial.hpp"
#include "certify/ladder/ladder.hpp"

#include <array>

namespace algvor {

struct BallKrawczyk {
    enum Result { unique, none, undecided } result = undecided;
    std::array<double, 2> lo{0, 0}, hi{0, 0}; ///< the zero's enclosure, when unique
    long prec = 0;                            ///< the deciding precision (0: undecided)
};

BallKrawczyk ball_krawczyk(const Polynomial& p, const Polynomial& q, const Box& box,
                           const LadderOptions& options, LadderCounts& counts,
                           const Box* inner = nullptr);

} // namespace algvor

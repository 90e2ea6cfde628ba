// The certification ladder: one sign decision redone where double enclosures cannot make it.
//
// Contract
// - `ladder_sign` decides the sign over a box of an exact polynomial p, or of one of its
//   partial derivatives, on Bernstein patches built from p itself (not from the double
//   patch that failed): Arb balls at `first_prec` bits, then twice that, ..., up to `max_prec`
//   bits (the documented cap: 1024 by default), then exact rationals (box corners are doubles,
//   hence dyadic, and p is exact, so every Bernstein coefficient is an exact rational). The
//   first level at which every coefficient has one certain sign decides; `LadderCounts`
//   counts the decisions per level, and the calls that no level decided.
// - A sign found here is proved: positive (negative) means p (or its derivative) > 0 (< 0) on
//   the closed box. unknown means the control grid over this box has coefficients of both
//   signs even exactly: no precision can decide it here; the caller splits the box. A level
//   whose balls already show both signs (one coefficient certainly positive, another
//   certainly negative) ends the climb there: what is certain at one precision stays so.
// - `precision_may_decide` is the filter that keeps the ladder cheap: a double patch whose
//   coefficient midpoints all have one strict sign failed only by its radius, so a tighter
//   enclosure may decide; when midpoints of both signs occur, the exact control grid has
//   both signs too (up to the radius), and escalating is pointless.
// - Invalid arguments (a box whose number of variables is not p's, an axis outside p's
//   variables, first_prec < 2) throw std::invalid_argument (from the patch operations).
#pragma once

#include "algebra/bernstein/patch.hpp"
#include "algebra/poly/polynomial.hpp"

namespace algvor {

struct LadderOptions {
    long first_prec = 128;
    long max_prec = 1024; ///< the cap; after it, exact rationals
    bool exact = true;    ///< run the exact level after the balls
};

struct LadderCounts {
    long ball = 0;      ///< decisions taken on Arb balls (any precision up to the cap)
    long exact = 0;     ///< decisions taken in exact rationals
    long undecided = 0; ///< calls that no level decided
    long by_prec[8] = {0, 0, 0, 0, 0, 0, 0, 0}; ///< ball decisions at first_prec * 2^k bits
};

bool precision_may_decide(const Patch& p);
/// The same for the patch a - b, without forming it when a and b have equal degrees.
bool precision_may_decide_difference(const Patch& a, const Patch& b);

/// Sign of p (derivative_axis < 0) or of dp/dx_axis over the box; when decided and `bounds`
/// is given, *bounds encloses the values over the box (rounded outward; of the decided sign).
Sign ladder_sign(const Polynomial& p, const Box& box, int derivative_axis,
                 const LadderOptions& options, LadderCounts& counts, Interval* bounds = nullptr);

} // namespace algvor

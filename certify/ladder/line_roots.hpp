// The certification ladder for root isolation: the real roots of an exact polynomial along an
// axis-parallel line, where double patches could not isolate them (a cluster, a root at an
// end of the interval, a root hidden by the radius).
//
// Contract
// - `restrict_to_line(p, fixed_axis, c)` is the exact 1-variable polynomial u -> p(c, u)
//   (fixed_axis 0: the line x = c) or u -> p(u, c) (fixed_axis 1: the line y = c).
// - `ladder_roots(q, lo, hi, ...)` isolates the real roots of the 1-variable q in the open
//   interval (lo, hi) (doubles, lo < hi), in the unit parameter t = (u - lo) / (hi - lo):
//   Descartes' rule on Bernstein coefficients over Arb balls at `first_prec` bits, then
//   twice that, ..., up to `max_prec`; each root found is refined by exact bisection (exact
//   rational signs of q) to width 2^-44 or less. When `decided`, every root of q in (0, 1)
//   lies in exactly one of `roots`, each holds exactly one root, and that root is simple (q
//   changes sign in it) or is an exact zero of q at a dyadic split point (the enclosure is
//   that point, rounded outward; it may be of even multiplicity: the caller decides by the
//   signs around it); enclosures are doubles rounded outward, increasing. `zero_at_lo` /
//   `zero_at_hi` say that q vanishes exactly at an end (not listed in `roots`).
// - Not decided (within the cap, or when q is identically zero): a root of even multiplicity
//   strictly inside a piece, or roots closer than the depth limit (2^-64 of the interval) can
//   never show one sign variation; the caller keeps what doubles gave and says so.
// - Counts: a decided call adds one to `counts.ball` and to `by_prec` of the level that
//   decided; an undecided call to `counts.undecided`.
#pragma once

#include "algebra/poly/polynomial.hpp"
#include "certify/ladder/ladder.hpp"

#include <vector>

namespace algvor {

struct LineRoot {
    double lo = 0, hi = 0; ///< enclosure in the unit parameter of [lo, hi]
};

struct LineRoots {
    bool decided = false;
    std::vector<LineRoot> roots;
    bool zero_at_lo = false, zero_at_hi = false;
};

Polynomial restrict_to_line(const Polynomial& p, int fixed_axis, const Rational& c);

LineRoots ladder_roots(const Polynomial& q, double lo, double hi, const LadderOptions& options,
                       LadderCounts& counts);

} // namespace algvor

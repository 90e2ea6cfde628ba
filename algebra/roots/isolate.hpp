// Real root isolation of a univariate Bernstein patch: Descartes' rule of signs on the
// coefficients plus bisection, then refinement of each isolated root.
//
// Contract
// - Input: a 1-variable Patch over the unit interval (its box is the caller's to map back).
// - Output: intervals [lo, hi] of the unit parameter, sorted, pairwise disjoint, with exact
//   double (dyadic) end points. Every real root of every polynomial that the enclosure admits
//   lies in one of them; nothing is dropped:
//   * `isolated`: exactly one root, simple, certified by certain and opposite signs of the
//     enclosure at lo and hi (Descartes' rule with no sign variation but one), or lo == hi
//     for a root proved exact at an end of [0, 1] (zero end coefficient, rad == 0).
//     `refined` tells whether its width reached `width`: refinement bisects on certain signs
//     of the value enclosure and stops early, still isolated, where the sign is undecidable.
//   * `cluster`: roots that could not be separated down to `cluster_width` (a multiple root,
//     roots closer than the precision allows, or a root at an end that the enclosure cannot
//     pin down), or within the work limit `max_pieces` (a patch that vanishes within its
//     radius on a whole stretch). `max_roots` bounds the number of roots, with multiplicity,
//     that it holds.
// - The certify layer redoes undecided clusters with Arb balls or exactly.
#pragma once

#include "algebra/bernstein/patch.hpp"
#include "algebra/bernstein/small_vector.hpp"

#include <vector>

namespace algvor {

struct RootInterval {
    enum class Kind { isolated, cluster };
    double lo = 0;
    double hi = 0;
    Kind kind = Kind::isolated;
    int max_roots = 1;
    bool refined = false;
};

struct IsolateOptions {
    double width = 0x1p-40;         ///< target width of refined isolating intervals
    double cluster_width = 0x1p-30; ///< below this an unseparated interval is a cluster
    long max_pieces = 4096;         ///< work limit; what is still open then is a cluster
};

std::vector<RootInterval> isolate_roots(const Patch& p, const IsolateOptions& options = {});

/// The same roots, into a small buffer (cleared first): no heap block for the usual few roots
/// (the meshing isolates on every side of every leaf and every side segment).
using RootList = SmallVector<RootInterval, 4>;
void isolate_roots(const Patch& p, const IsolateOptions& options, RootList& out);

/// Descartes' bound on the number of roots in (0, 1) of a 1-variable patch, maximised over
/// the coefficients that the enclosure admits (a coefficient of unknown sign may take either).
int max_sign_variations(const Patch& p);

} // namespace algvor

// The subdivision phase (paper's Algorithms 1 and 2), with certification-driven refinement.
//
// Contract
// - Depth-first over a stack of boxes, each carrying the patches of its active fields in one
//   pooled array (no per-box allocation once the pool has grown). A box is filtered
//   (Algorithm 2: U = min_i maxcoef f_i|D, drop every f_i with mincoef >= U, the field that
//   attains U kept), then split at the midpoint of its longest side unless it stops:
//   at most 3 fields (and, with 2 or more, no side longer than max_box), or longest side <= eps.
// - `paper` = exactly that for the statistics. In both modes a stopped box with two or more
//   fields must also pass `analyze_leaf` (mesh/leaf.hpp); if it fails it is split further
//   (in paper mode below the paper's leaf, which the statistics keep counting as the leaf),
//   down to eps, where it becomes a `fallback` leaf. A box of two fields at eps whose
//   fallback star would pinch their cells (with `split_pinching_stars`: four certain
//   crossings of its sides, two_field_star_pinches in mesh/faces.hpp) or that is in
//   `force_split` (the meshing found its fallback star pinching a cell where those crossings
//   were not all certain: compute.cpp) is split on, and the boxes of two fields below it go
//   down to min_box, as boxes of three do. A box of four or more curved fields that would
//   become a fallback leaf at min_box is tried deeper (`vertex_min_box`). The
//   default mode also drops fields dominated by another (pairwise difference of certain
//   sign) when at most 4 remain.
// - The exact rung (when `linear` is given): a stopped box whose fields are of one family of
//   linear bisectors (mesh/degenerate.hpp) and that the double analysis cannot prove simple
//   becomes an `exact` leaf, meshed in rationals, at eps or at once when an exact test shows
//   why doubles cannot decide (a bisector on a side line, three bisectors meeting on the
//   boundary); boxes of such a family with four or more fields stop at eps (not min_box)
//   when their vertices, estimated in doubles, lie within 64 min_box of each other (a
//   degenerate vertex, decided exactly), and otherwise go on down to min_box like the other
//   families (two vertices closer than eps, which smaller boxes separate; at min_box exact).
//   Boxes in `force_exact` become exact leaves.
// - With `ladder`, in boxes of side <= eps (above, splitting is the cure), a pairwise
//   difference (dominance) or a bisector's derivative that doubles cannot sign because of the
//   radius alone is redone on balls and in rationals (certify/ladder/ladder.hpp); its counts
//   say how often each level decided.
// - Nearly coincident sites (with `separation`): a pairwise difference hidden by the radius
//   (every control coefficient within 64 radii of 0) is decided on the ladder at any box
//   size. Patch radii come from the root box (about 1e-16 of the fields' largest value there)
//   and never shrink under splitting, so two fields closer than that (two points 1e-14
//   apart, a double beside the rational it rounds) are decided by no box in doubles, and
//   splitting on filled their whole cell with eps-boxes until memory ran out. This acts only
//   on boxes that would otherwise be split (in paper mode only below the paper's leaves, so
//   its statistics stay the paper's); the ladder's counts say at which level it decided. A
//   box of one linear family where some bisector's gradient is hidden in doubles becomes an
//   exact leaf at once: the gradient is a constant and the radius of the derivative patches
//   grows as the box shrinks. Both cells are kept however close the sites are (only equal
//   fields are merged, scene.hpp): the bisector lies where it is, within eps, and a thin or
//   half-plane cell is the right answer. Point, power and Moebius scenes without such pairs
//   are unchanged. (l_8 scenes met the threshold near their flat bisectors, about 770
//   decisions for random lp8 n = 50, until l_p patches were taken in closed form on each
//   box, with radii of their own size: none now.)
// - Fields with `fresh_patches` (l_p, p > 2: fields/field.hpp) take each child's patch from
//   on_box_into instead of splitting the parent's.
// - Leaves come out in a deterministic order that depends only on the input.
#pragma once

#include "src/fields/field.hpp"
#include "src/mesh/degenerate.hpp"
#include "src/mesh/leaf.hpp"

#include <array>
#include <set>
#include <vector>

namespace algvor {

struct SubdivisionOptions {
    double eps = 0.001;
    double max_box = 0.05;
    bool paper = false;
    /// Boxes (xlo, xhi, ylo, yhi) that must not stop: the meshing found them inconsistent.
    const std::set<std::array<double, 4>>* force_split = nullptr;
    /// Smallest box side in the default mode: boxes not proved simple are split past eps
    /// down to this (issue: near-degenerate vertices); in paper mode eps is the limit.
    double min_box = 0;
    /// Default mode: a box of four or more fields not of one linear family that reaches
    /// min_box and would become a fallback leaf is tried on down to this size (0: never).
    /// Where that leaves no box of four or more fields (two vertices closer than min_box, a
    /// Voronoi edge that short, separated), its boxes replace it; otherwise (a true degenerate
    /// vertex, or fields tangent there, whose difference falls below the rounding as the
    /// square of the box) the fallback leaf of min_box stays, and the trial's boxes are
    /// counted in `boxes` only.
    double vertex_min_box = 0;
    /// The families of linear bisectors; nullptr: no exact rung (doubles and fallbacks only).
    const LinearForms* linear = nullptr;
    /// Boxes that must be exact leaves: a neighbour's exact meshing disagreed with them.
    const std::set<std::array<double, 4>>* force_exact = nullptr;
    /// The ball and exact rungs for signs (dominance, graph tests); nullptr: doubles only.
    const LeafLadder* ladder = nullptr;
    /// The ladder for differences hidden by the radius (nearly coincident sites), at any size;
    /// nullptr: such boxes split down to eps like the others.
    const LeafLadder* separation = nullptr;
    /// Default mode: a box of two fields at eps that fails the analysis and whose fallback
    /// star would pinch their cells (two_field_star_pinches, mesh/faces.hpp: four certain
    /// crossings of the sides), or whose star may hide an island cell inside
    /// (two_field_star_hides_cell), is split on down to min_box, as one in `force_split` is.
    bool split_pinching_stars = false;
    /// The meshing's tolerance (mesh_leaf's `tol`), or 0: a leaf keeps the derivative
    /// patches of a pair (LeafPair::derivatives) only where the meshing may read them at it
    /// (see subdivision.cpp); they were the largest part of the leaves' memory.
    double mesh_tol = 0;
};

struct SubdivisionResult {
    std::vector<LeafMesh> leaves;
    long boxes = 0;
    long leaf_count = 0; ///< leaves in the statistics' sense (paper mode: the paper's leaves)
    long graph_boxes = 0;
    long bisector_boxes = 0; ///< leaves where a difference of two active fields may vanish
    int max_depth = 0;
    long fallback_leaves = 0;
    long exact_leaves = 0; ///< leaves decided by the exact rung
};

SubdivisionResult subdivide(const FieldSet& fields, const Box& domain,
                            const SubdivisionOptions& options);

} // namespace algvor

// The diagram computation: scene in, certified diagram out.
//
// Contract
// - `compute_diagram` runs the subdivision (paper's Algorithms 1-2; `paper` = exactly as
//   published, min/max filter only), certified meshing of every leaf, and the reconstruction
//   of cells and of the Voronoi graph. It is a pure function of the scene and the options:
//   the same input gives the same Diagram, bit for bit, for any thread count.
// - Invariant under permuting the sites, bit for bit: the computation runs on the sites
//   sorted by an exact key (location, then the exact polynomial; for implicit sites their
//   type, g and defining numbers), identical sites by input index, and every output is
//   relabelled to input indices: permuting the sites permutes the cells and relabels the
//   edges and vertices, nothing else (polylines keep their direction). Identical sites: the
//   scene's owner (the lowest index, Scene::duplicates) gets the cell. Edges are listed by
//   sites, then first point; vertices by point, then sites.
// - eps and max_box: the options override the scene's.
// - It never throws for a valid scene, explicit or implicit sites (circle, ellipse, support,
//   implicit: tracked through enclosures, fields/implicit.hpp); degenerate places it cannot
//   prove become vertices with certificate `unresolved` (counted in stats), and no cell is lost.
// - Vertices found by exact leaves (mesh/degenerate.hpp) are merged over all leaves by their
//   exact coordinates: a vertex on a corner shared by several leaves comes out once, with the
//   sites of all of them, certificate `exact`.
#pragma once

#include "src/diagram/diagram.hpp"
#include "src/scene/scene.hpp"

#include <optional>

namespace algvor {

struct DiagramOptions {
    std::optional<double> eps;
    std::optional<double> max_box;
    bool paper = false;       ///< the paper's Algorithms 1-2 exactly (for Table 1)
    int threads = 1;          ///< accepted; the computation is single-threaded for now
    bool keep_leaves = false; ///< fill Diagram::leaves (for --svg-boxes)
    /// The certification ladder above doubles (the exact rung for linear bisectors); off:
    /// what doubles cannot decide becomes `unresolved` (for measuring what the ladder costs).
    bool escalate = true;
    /// The ball and exact rungs for signs (certify/ladder: dominance, graph tests in boxes of
    /// side <= eps). Off by default: measured on lp8 n = 50 and 100, point n = 800 and mixed
    /// n = 200, it gives the same leaves and vertices (and, since the side envelopes go to the
    /// ladder, no unmeshed leaf either way) for up to 40% more time (README).
    bool ladder_signs = false;
};

Diagram compute_diagram(const Scene& scene, const DiagramOptions& options);

} // namespace algvor

// The diagram as a picture (SVG), for reading it by eye.
//
// Contract
// - `to_svg` draws the domain (y axis up), scaled to `width` pixels plus a margin: cells
//   filled from a palette of 12 well-separated colours, coloured so that cells adjacent
//   through an edge of Diagram::edges get different colours whenever the palette allows
//   (greedy colouring in smallest-last order: at most 6 colours on a planar adjacency);
//   edges as thin dark polylines; vertices as small dots, red and larger when unresolved;
//   sites as small crosses at Site::location when they have one.
// - Implicit sites are drawn as their curves too, thin dark outlines without fill, under the
//   edges and clipped to the domain: a circle with r > 0 as a circle, an ellipse as its
//   rotated outline, a support curve as the closed polyline c + h(t) n(t) + h'(t) n'(t),
//   n(t) = (cos t, sin t), sampled about every 2 pixels; `implicit` sites have no curve drawn.
// - `boxes`: the subdivision's leaves (Diagram::leaves, kept with DiagramOptions::keep_leaves)
//   are overlaid as thin outlines coloured by their number of active fields: 1 grey, 2 blue,
//   3 green, 4 or more red (the paper's Figure 1).
// - The output depends only on its arguments (no clock, no randomness).
#pragma once

#include "src/diagram/diagram.hpp"
#include "src/scene/scene.hpp"

#include <string>

namespace algvor {

struct SvgOptions {
    bool boxes = false; ///< overlay Diagram::leaves by number of fields
    int width = 800;    ///< pixels across the domain (the margin comes on top)
};

std::string to_svg(const Diagram& d, const Scene& scene, const SvgOptions& options = {});

/// The palette index (0..11) of every cell of `d`, in the order of d.cells: the colouring
/// to_svg uses (exposed for tests).
std::vector<int> cell_colours(const Diagram& d);

} // namespace algvor

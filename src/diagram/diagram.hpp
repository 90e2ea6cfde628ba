// The result of a diagram computation: cells, the Voronoi graph, and statistics.
//
// Contract (FORMATS.md, "Diagram (output)")
// - `cells[i]` is the cell of site i, for every site, in site order: a union of polygons with
//   holes (possibly none: an empty cell, area 0). Rings are closed (first point == last),
//   outer rings counter-clockwise, holes clockwise. The cells tile the domain.
// - `edges`: maximal connected pieces of bisector between two cells, of positive length, as
//   polylines ending at vertices or on the domain's boundary; sites ascending (a < b).
// - `vertices`: points where three or more cells meet inside the domain, sites ascending, with
//   the certificate that proved them (see Certificate).
// - Every edge point lies within eps of the true bisector and every vertex within eps of the
//   true vertex (the stated precision).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace algvor {

using Point2 = std::array<double, 2>;

struct Ring {
    std::vector<Point2> pts; ///< closed: pts.front() == pts.back()
};

struct Polygon {
    Ring outer;              ///< counter-clockwise
    std::vector<Ring> holes; ///< clockwise, each inside outer
};

struct Cell {
    int site = 0;
    std::vector<Polygon> polygons; ///< empty for an empty cell
    double area = 0;
};

struct Edge {
    std::array<int, 2> sites{0, 0}; ///< ascending
    std::vector<Point2> pts;        ///< polyline, at least two points
};

/// Two site indices (non-negative) as one number in their lexicographic order: for sorting
/// and hashing edges (comparing the arrays themselves calls memcmp: 0.9% of random point
/// n = 10^4).
inline std::uint64_t pair_key(const std::array<int, 2>& sites) {
    return std::uint64_t(std::uint32_t(sites[0])) << 32 | std::uint32_t(sites[1]);
}

enum class Certificate { interval, ball, exact, unresolved };
const char* to_string(Certificate c);

struct Vertex {
    Point2 p{0, 0};
    std::vector<int> sites; ///< ascending, at least three
    Certificate certificate = Certificate::interval;
};

struct Stats {
    long boxes = 0;          ///< every box the subdivision made, the root included
    long leaves = 0;         ///< boxes not split further
    long graph_boxes = 0;    ///< leaves holding two or more fields (the paper's Table 1 "boxes")
    long bisector_boxes = 0; ///< leaves where some bisector of the active fields may pass
    int max_depth = 0;
    long escalations_ball = 0;  ///< signs decided on Arb balls (certify/ladder)
    long escalations_exact = 0; ///< signs decided in rationals, plus exact_leaves
    long exact_leaves = 0;      ///< leaves meshed exactly (linear bisectors, mesh/degenerate)
    long ladder_undecided = 0;  ///< signs that no rung decided (the box was split)
    long ladder_envelopes = 0;  ///< side segments whose envelope only the ladder certified
    long unresolved = 0;        ///< number of vertices with certificate unresolved
    /// Leaves that not even the fallback star could mesh (its trace found the boundary data
    /// inconsistent): their area is missing from the cells. A known defect, reported rather
    /// than hidden; cells' areas + unmeshed_area = the domain's area.
    long unmeshed_leaves = 0;
    double unmeshed_area = 0;
    double time_subdivision = 0, time_reconstruction = 0, time_total = 0; ///< seconds
};

/// A leaf of the subdivision, for drawing (`--svg-boxes`): its box and number of fields.
struct LeafBox {
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    int fields = 0;
};

struct Diagram {
    std::array<double, 4> domain{0, 0, 0, 0}; ///< xmin, xmax, ymin, ymax
    double eps = 0;
    double max_box = 0;
    std::vector<Cell> cells;
    std::vector<Edge> edges;
    std::vector<Vertex> vertices;
    Stats stats;
    std::vector<LeafBox> leaves; ///< filled only when DiagramOptions::keep_leaves is set
};

} // namespace algvor

// Reconstruction of the cells and of the Voronoi graph from the meshed leaves.
//
// Contract
// - `assemble_cells`: the cell of site i is the union of the leaf polygons labelled i.
//   Edges shared by two such polygons appear twice, in opposite directions, with identical
//   end points (segments.hpp guarantees the shared points), and cancel; what is left closes
//   into rings. Counter-clockwise rings are outer boundaries, clockwise ones holes, each
//   given to the smallest outer ring that contains it. Cells may be empty, disconnected, or
//   have holes.
// - `assemble_edges`: leaf arcs of one pair chain across leaves at shared transition points
//   into maximal polylines, which end at vertices or on the domain's boundary.
// - Both read the leaves' output as `MeshedLeaves`: what mesh_leaf gave each leaf, moved
//   into compact storage as soon as the leaf is done (its LeafOutput is scratch, reused), in
//   leaf order. One heap block per polygon and per arc, each with push_back's spare room,
//   and a LeafOutput per leaf were the largest part of the peak memory (random anisotropic
//   n = 10^4: about 120 of 410 MB at the end of the meshing).
#pragma once

#include "src/diagram/diagram.hpp"
#include "src/mesh/faces.hpp"

#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

namespace algvor {

/// Point sequences stored back to back in blocks of a fixed size (a run longer than a block
/// gets one of its own): no block moves as more are added, so nothing is held twice while
/// the store grows.
class PointRuns {
  public:
    struct Run {
        std::uint32_t block = 0, offset = 0, count = 0;
    };
    Run add(const std::vector<Point2>& pts);
    const Point2* data(Run r) const { return blocks_[r.block].data() + r.offset; }
    void clear() { blocks_.clear(); }

  private:
    // Blocks of 1 KiB, small enough to reuse the holes that the leaves' bisector data leave
    // in the heap as they are freed during the meshing (random anisotropic n = 10^4, peak
    // RSS: 1 MiB blocks 321 MB, 4 KiB 319, 2 KiB 320, 1 KiB 306, 512 B 311, 256 B 304 and
    // slower).
    static constexpr std::size_t block_points = std::size_t(1) << 6;
    std::vector<std::vector<Point2>> blocks_;
};

/// The output of all meshed leaves, in leaf order (deques: no reallocation of the records).
struct MeshedLeaves {
    struct Polygon {
        int site = 0;
        PointRuns::Run pts; ///< counter-clockwise, not closed
    };
    struct Arc {
        std::array<int, 2> sites{0, 0}; ///< ascending
        PointRuns::Run pts;
    };
    PointRuns polygon_points, arc_points;
    std::deque<Polygon> polygons;
    std::deque<Arc> arcs;
    std::vector<std::pair<std::size_t, Vertex>> vertices; ///< (leaf, the leaf's vertex)
    std::vector<ExactIncidence> incidences;
    long exact_searches = 0;

    /// Appends leaf `leaf`'s output (leaves are added in order); `o` is left empty.
    void add(std::size_t leaf, LeafOutput& o);
    void clear() { *this = MeshedLeaves{}; }
    void release_polygons() {
        polygons = std::deque<Polygon>(); // (not `= {}`: that keeps the storage)
        polygon_points.clear();
    }
    void release_arcs() {
        arcs = std::deque<Arc>();
        arc_points.clear();
    }
};

std::vector<Cell> assemble_cells(const MeshedLeaves& leaves, std::size_t sites);

std::vector<Edge> assemble_edges(const MeshedLeaves& leaves, const std::vector<Vertex>& vertices);

double ring_area(const Ring& r); ///< signed (positive for counter-clockwise)

} // namespace algvor

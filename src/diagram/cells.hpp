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
#pragma once

#include "src/diagram/diagram.hpp"
#include "src/mesh/faces.hpp"

#include <vector>

namespace algvor {

std::vector<Cell> assemble_cells(const std::vector<LeafOutput>& leaves, std::size_t sites);

std::vector<Edge> assemble_edges(const std::vector<LeafOutput>& leaves,
                                 const std::vector<Vertex>& vertices);

double ring_area(const Ring& r); ///< signed (positive for counter-clockwise)

} // namespace algvor

// Exact meshing of leaves whose bisectors are lines: the exact rung of the certification
// ladder for `point`, `power` and `moebius` fields of equal v (DESIGN.md, "four or more at
// size eps").
//
// Contract
// - `linear_forms` splits the fields into families: two fields are in one family when their
//   difference is affine (a x + b y + c, exactly, from Field::exact()). Within a family every
//   bisector is a line and every cell restricted to a box is convex: box n {l_i <= l_j for all
//   j}, with l_i the affine part of f_i. A field whose exact polynomial is not one in x, y
//   (an implicit field's g(x, y, z)) gets a family of its own.
// - `bisector_on_boundary` is the exact test that the double analysis cannot make: a bisector
//   of two of the fields lies on the line of one of the box's sides or passes through a
//   corner, or three of them meet in a point of the box's closed boundary (all happen on
//   dyadic input: grids, whose bisectors and vertices lie on the split lines of the midpoint
//   subdivision; lines of rational slope through dyadic corners at every scale).
// - `mesh_linear_leaf` meshes a leaf of one family exactly in rationals: each cell is the box
//   clipped by half-planes; every point where the set of minimal fields changes along a side,
//   every end of an elementary segment, every cell vertex is an exact point, and each
//   polygon carries every such point that lies on its edges (so that neighbours' edges cancel
//   exactly in the cell assembly). Points are rounded to doubles by one rule (round down), so
//   two exact leaves give the same doubles for a shared point. Along a segment shared with an
//   ordinary (double-level) leaf, the segment's certified envelope must have the same labels
//   as the exact cells; its transition doubles are then used, so that both leaves agree; if
//   not, the neighbour is listed in `want_exact` and false is returned (the caller makes the
//   neighbour exact and reruns).
// - Vertices are not decided per leaf: every exact point on the leaf's boundary (and every
//   interior point where three or more cells meet) is reported with the sites of the leaf's
//   cells (of positive area) that contain it; the caller merges the reports of all leaves by
//   exact coordinates, so a vertex on a corner shared by four leaves comes out once, with all
//   its sites. Any number of sites may meet in one point: the certificate is `exact`.
#pragma once

#include "algebra/exact/rational.hpp"
#include "src/fields/field.hpp"
#include "src/mesh/faces.hpp"

#include <array>
#include <vector>

namespace algvor {

struct LinearForms {
    std::vector<int> family; ///< per site: family id (>= 0)
    /// Site s's (c, a, b), the affine part c + a x + b y of its exact polynomial: read from
    /// its terms at the first call (only exact leaves and boxes of four or more fields of one
    /// family ask; the rationals of all sites cost 2.5M instructions, 1.6% of random point
    /// n = 800, where a few dozen are read).
    const std::array<Rational, 3>& l(int s) const;

  private:
    friend LinearForms linear_forms(const FieldSet& fields);
    const FieldSet* fields_ = nullptr;
    mutable std::vector<std::array<Rational, 3>> l_;
    mutable std::vector<unsigned char> known_; ///< per site: l_ holds its affine part
};

LinearForms linear_forms(const FieldSet& fields);

/// True when all the sites are of one family (their bisectors are lines).
bool one_family(const LinearForms& lf, const int* sites, std::size_t count);

bool bisector_on_boundary(const LinearForms& lf, const Box& box, const std::vector<int>& sites);

/// Meshes leaves[li] (marked exact, of one family) into `out` (polygons, arcs, incidences).
bool mesh_linear_leaf(const std::vector<LeafMesh>& leaves, int li, const SegmentMap& segments,
                      const LinearForms& lf, LeafOutput& out, std::vector<int>& want_exact);

/// The double filter in front of mesh_linear_leaf's exact test "q is strictly inside the
/// segment (u, v)" (here for its test, degenerate_filter_test).
namespace exact_filter {

/// A closed box of doubles around an exact point (x, y): [down, the next double] per
/// coordinate (down is the largest double <= the coordinate, so the next one is > it).
struct Enclosure {
    double x0, x1, y0, y1;
};
Enclosure enclose(const Rational& x, const Rational& y);

/// False only when no point of q's box is strictly inside a segment from a point of u's box
/// to a point of v's (a point strictly inside lies in the segment's bounding box).
bool may_be_between(const Enclosure& u, const Enclosure& v, const Enclosure& q);

} // namespace exact_filter

} // namespace algvor

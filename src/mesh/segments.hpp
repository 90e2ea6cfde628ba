// Elementary side segments and the lower envelope on each (DESIGN.md, kd-tree T-junctions).
//
// Contract
// - `build_segments` cuts every leaf side into elementary segments: the maximal pieces shared
//   by exactly one leaf on each side of the line (or lying on the domain's boundary, with one
//   leaf). Their end points are exact dyadic coordinates. Each leaf lists its segments per
//   side, in counter-clockwise traversal order.
// - `compute_envelope` finds, once per segment, the 1-D lower envelope of the fields active
//   in both leaves (the minimum on the segment belongs to both active sets): the pieces'
//   labels (site indices) and the transition points between them, with every root isolated
//   and every piece's argmin certain in double interval arithmetic. Both leaves read the same
//   doubles, so the cells' boundaries match exactly. When that cannot be certified the best
//   estimate is stored and `certified` is false. With `ladder` (explicit fields only) such a
//   segment is redone on the certification ladder first: each pair's exact difference on the
//   segment's line has its roots isolated on Arb balls at rising precision (clusters, roots
//   next to an end, roots hidden by the radius; certify/ladder/line_roots.hpp) and the argmin
//   between them is decided by exact values; `on_ladder` says it succeeded (the ladder's
//   counts say how often each precision decided a pair).
// - The per-segment and per-side lists are small vectors (most segments have no transition
//   and most sides one or two segments): a diagram has about 4.5 segments per leaf, and one
//   heap block per list was a large part of the time and of the memory per site.
#pragma once

#include "algebra/bernstein/small_vector.hpp"
#include "src/fields/difference.hpp"
#include "src/fields/field.hpp"
#include "src/mesh/leaf.hpp"

#include <algorithm>
#include <array>
#include <vector>

namespace algvor {

struct Segment {
    double c = 0;
    double lo = 0, hi = 0;       ///< range of the free coordinate
    int leaf_lo = -1;            ///< the leaf on the low side of the line (left / below), or -1
    int leaf_hi = -1;            ///< the leaf on the high side (right / above), or -1
    int fixed_axis = 0;          ///< 0: vertical segment x = c; 1: horizontal segment y = c
    bool certified = true;
    bool on_ladder = false; ///< certified by the ladder after the doubles failed
    /// A bisector along the segment (two fields tied on its whole line, proved:
    /// tied_on_line): tie[0] is minimal in the low leaf, tie[1] in the high one, and each
    /// leaf dropped the other as dominated off the side (leaf.cpp). `labels` and `pairs` are
    /// the low leaf's view; the high leaf reads tie[1] for tie[0] (tie_view). The pieces
    /// labelled tie[0] are the edge of the pair (tie_arcs); a cut of tie[0] and a third field
    /// c is a vertex of the three (their zero on the line: that of f_tie[0] - f_c, isolated;
    /// mesh_leaf reports it from the low leaf). Set only for a certified envelope; {-1, -1}
    /// otherwise.
    std::array<int, 2> tie{-1, -1};
    // (The small members above, before these: 120 bytes a segment, not 128.)
    SmallVector<double, 1> cuts; ///< transition coordinates, increasing
    SmallVector<std::array<int, 2>, 1> pairs; ///< sites meeting at each cut, ascending
    SmallVector<int, 2> labels;               ///< site of each piece: cuts.size() + 1
};

struct SegmentMap {
    std::vector<Segment> segments;
    /// sides[leaf][side]: segment indices along that side in counter-clockwise order.
    std::vector<std::array<SmallVector<int, 2>, 4>> sides;
};

SegmentMap build_segments(const std::vector<LeafMesh>& leaves);

void compute_envelope(Segment& s, const std::vector<LeafMesh>& leaves, const FieldSet& fields,
                      const LeafLadder* ladder = nullptr);

/// Swaps tie[0] and tie[1] in the labels of the tied segments on the sides of leaf `li` of
/// which it is the high leaf: before meshing it (its view) and again after (the low view).
void tie_view(SegmentMap& segments, int li);

/// The Voronoi edges along the tied segments of which leaf `li` is the low leaf (once per
/// segment: its pieces labelled tie[0]), appended to `arcs` (faces.hpp's ArcPolyline: sites ascending, two points).
template <class Arcs> void tie_arcs(const SegmentMap& segments, int li, Arcs& arcs) {
    for (const auto& side : segments.sides[std::size_t(li)])
        for (int si : side) {
            const Segment& s = segments.segments[std::size_t(si)];
            if (s.tie[0] < 0 || s.leaf_lo != li)
                continue;
            auto point = [&](double u) -> Point2 {
                return s.fixed_axis == 0 ? Point2{s.c, u} : Point2{u, s.c};
            };
            for (std::size_t k = 0; k < s.labels.size(); ++k)
                if (s.labels[k] == s.tie[0])
                    arcs.push_back(
                        {{std::min(s.tie[0], s.tie[1]), std::max(s.tie[0], s.tie[1])},
                         {point(k == 0 ? s.lo : s.cuts[k - 1]),
                          point(k + 1 == s.labels.size() ? s.hi : s.cuts[k])}});
        }
}

/// The Voronoi edges along the domain's boundary on the sides of leaf `li`: a segment with no
/// leaf beyond, whose certified envelope is one piece of site a, where the leaf dropped a
/// field b tied with a along its side (LeafMesh::side_tie) and a, b are proved tied on the
/// segment's whole line (tied_on_line: mirror images). Then b is least there too: a bisector
/// of positive length in the closed domain, whose other cell has no area in it. Appended to
/// `arcs` (faces.hpp's ArcPolyline: sites ascending, two points).
template <class Arcs>
void boundary_tie_arcs(const SegmentMap& segments, const std::vector<LeafMesh>& leaves,
                       const FieldSet& fields, int li, Arcs& arcs) {
    const std::array<int, 2> t = leaves[std::size_t(li)].side_tie;
    if (t[0] < 0)
        return;
    for (const auto& side : segments.sides[std::size_t(li)])
        for (int si : side) {
            const Segment& s = segments.segments[std::size_t(si)];
            if ((s.leaf_lo >= 0 && s.leaf_hi >= 0) || !s.certified || s.labels.size() != 1 ||
                (s.labels[0] != t[0] && s.labels[0] != t[1]))
                continue;
            if (!tied_on_line(*fields.fields[std::size_t(t[0])],
                              *fields.fields[std::size_t(t[1])], s.fixed_axis, s.c))
                continue;
            auto point = [&](double u) -> Point2 {
                return s.fixed_axis == 0 ? Point2{s.c, u} : Point2{u, s.c};
            };
            arcs.push_back(
                {{std::min(t[0], t[1]), std::max(t[0], t[1])}, {point(s.lo), point(s.hi)}});
        }
}

} // namespace algvor

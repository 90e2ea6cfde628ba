// Elementary side segments and the lower envelope on each (DESIGN.md, kd-tree T-junctions).
//
// Contract
// - `build_segments` cuts every leaf side into elementary segments: the maximal pieces shared
//   by exactly one leaf on each side of the line (or lying on the domain's boundary, with one
//   leaf). Their end points are exact dyadic coordinates. Each leaf lists its segments per
//   side, in counter-clockwise traversal order.
// - `compute_envelopes` finds, once per segment, the 1-D lower envelope of the fields active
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
// - Storage (SegmentStore, SideLists below): a diagram has about 2.5 segments per leaf, most
//   without a transition, and they are all alive with the leaves' bisector data before the
//   meshing, the peak of the memory: 40 bytes a segment, the cuts in pools beside them, and
//   the side lists as ranges of segment indices (8 numbers a leaf).
#pragma once

#include "algebra/bernstein/small_vector.hpp"
#include "src/fields/difference.hpp"
#include "src/fields/field.hpp"
#include "src/mesh/leaf.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace algvor {

struct SegmentMap;
SegmentMap build_segments(const std::vector<LeafMesh>& leaves);

/// One elementary segment, as the meshing reads it (made from SegmentStore's records).
struct Segment {
    double c = 0;
    double lo = 0, hi = 0;       ///< range of the free coordinate
    int leaf_lo = -1;            ///< the leaf on the low side of the line (left / below), or -1
    int leaf_hi = -1;            ///< the leaf on the high side (right / above), or -1
    int fixed_axis = 0;          ///< 0: vertical segment x = c; 1: horizontal segment y = c
    bool certified = true;
    bool on_ladder = false; ///< certified by the ladder after the doubles failed
    /// A bisector along the segment (two fields tied on all of it, proved:
    /// tied_on_segment): tie[0] is minimal in the low leaf, tie[1] in the high one, and each
    /// leaf dropped the other as dominated off the side (leaf.cpp). `labels` and `pairs` are
    /// the low leaf's view; the high leaf reads tie[1] for tie[0] (tie_view). The pieces
    /// labelled tie[0] are the edge of the pair (tie_arcs); a cut of tie[0] and a third field
    /// c is a vertex of the three (their zero on the line: that of f_tie[0] - f_c, isolated;
    /// mesh_leaf reports it from the low leaf). Set only for a certified envelope; {-1, -1}
    /// otherwise.
    std::array<int, 2> tie{-1, -1};
    /// A second such pair (tie_within, segments.cpp: its leaves keep both fields of each),
    /// least on other pieces of the segment, or {-1, -1}: two pairs mirrored about the line
    /// whose four fields meet at a cut, a vertex inside the segment (tie2[0] the low leaf's
    /// again). Read as tie is (tie_view, tie_arcs); set only with tie.
    std::array<int, 2> tie2{-1, -1};
    // (The small members above, before these: 120 bytes a segment, not 128.)
    SmallVector<double, 1> cuts; ///< transition coordinates, increasing
    SmallVector<std::array<int, 2>, 1> pairs; ///< sites meeting at each cut, ascending
    SmallVector<int, 2> labels;               ///< site of each piece: cuts.size() + 1
};

/// The segments, stored compactly: 16 bytes each (the two leaves, one label or an index of
/// the cuts, the axis and flags: the line and the ends are read from the leaves' boxes), the
/// cuts of the few segments that have any in pools beside them, ties in a map (rare). Read by
/// value: `sm.segments[i]` makes the Segment (the meshing reads a few per leaf); written back
/// with `set`. A Segment of 120 bytes each and its side lists were 96 of the 266 MB of heap at
/// the peak (random anisotropic n = 10^4, after build_segments, before the meshing; about 2.5
/// segments a leaf). The leaves must outlive the store and keep their boxes.
class SegmentStore {
  public:
    std::size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    Segment operator[](std::size_t i) const;
    /// operator[] into `s`, whose small vectors keep their room.
    void get(std::size_t i, Segment& s) const;
    SegmentStore() = default;
    explicit SegmentStore(const std::vector<LeafMesh>* leaves) : leaves_(leaves) {}
    /// Appends a segment between two leaves (-1: none, on the domain's boundary), certified
    /// and without an envelope: its line and ends are those that the leaves' boxes give (the
    /// side's line; the overlap of their sides, or the one leaf's).
    void push_back(int leaf_lo, int leaf_hi, int fixed_axis) { // inline: once per segment
        if (size_ % chunk == 0) [[unlikely]] {
            chunks_.emplace_back();
            chunks_.back().reserve(chunk);
        }
        chunks_.back().push_back(
            {leaf_lo, leaf_hi, -1, 0, std::uint8_t(fixed_axis), certified_bit});
        ++size_;
    }
    /// Stores the envelope of segment i (labels, cuts, pairs, tie, certified, on_ladder).
    void set(std::size_t i, const Segment& s);
    /// set() with a certified envelope of one piece labelled `site`, off the ladder and
    /// without a tie.
    void set_single(std::size_t i, int site);
    /// set() with a certified envelope of two pieces, labelled a then b, that meet at `cut`,
    /// off the ladder and without a tie.
    void set_cut(std::size_t i, int a, double cut, int b);
    /// Segment i's line, ends and envelope, read in place (the meshing reads every segment
    /// around each leaf: making the Segment was a third of the leaf boundary's cost). The
    /// pointers are valid until the next push_back or set.
    struct View {
        double c, lo, hi;
        int fixed_axis;
        std::size_t ncuts;
        const double* cuts;
        const std::array<int, 2>* pairs;
        const int* labels; ///< ncuts + 1 of them (an envelope not computed yet: one, -1)
    };
    View view(std::size_t i) const { // inline: the envelopes and the meshing read it
        const Rec& r = rec(i);
        const std::array<double, 3> g = geometry(r);
        View v{g[0], g[1], g[2], r.fixed_axis, 0, nullptr, nullptr, nullptr};
        read_envelope(r, v);
        return v;
    }
    /// What the meshing of a leaf reads of segment i on its side `side` (box: the leaf's):
    /// where the segment starts in the side's counter-clockwise direction (its lo on the
    /// bottom and right sides, hi on the top and left ones, as view() gives them: the leaf's
    /// own box and the one beyond, whose sides lie on the same line) and its envelope.
    /// Cheaper than view(): one box beyond read, the line and axis the side's own, and none
    /// for the side's first segment in that direction (`corner`): it starts at the side's
    /// start (the segments tile the side, so the leaf beyond there reaches past it, and the
    /// max or min of the two is the leaf's own bound, bit for bit).
    struct SideSegment {
        double start;
        std::size_t ncuts;
        const double* cuts;
        const std::array<int, 2>* pairs;
        const int* labels;
    };
    template <int side>
    [[gnu::always_inline]] SideSegment side_segment(std::size_t i, const Box& box,
                                                    bool corner) const {
        const Rec& r = rec(i);
        constexpr std::size_t free = side == bottom || side == top ? 0 : 1;
        constexpr bool forward = side == bottom || side == right;
        // The leaf beyond: the high one for the right and top sides, the low one else.
        const int beyond = side == right || side == top ? r.leaf_hi : r.leaf_lo;
        double start = forward ? box.lo[free] : box.hi[free];
        if (!corner && beyond >= 0) {
            const Box& b = (*leaves_)[std::size_t(beyond)].box;
            start = forward ? std::max(start, b.lo[free]) : std::min(start, b.hi[free]);
        }
        SideSegment v{start, 0, nullptr, nullptr, nullptr};
        read_envelope(r, v);
        return v;
    }
    // Without making the Segment:
    bool certified(std::size_t i) const { return (rec(i).flags & certified_bit) != 0; }
    /// How many segments are not certified, and how many the ladder certified (kept as
    /// they are set: most diagrams have none, and their callers skip the walk over all).
    std::size_t uncertified() const { return uncertified_; }
    std::size_t on_ladder_count() const { return on_ladder_; }
    bool on_ladder(std::size_t i) const { return (rec(i).flags & ladder_bit) != 0; }
    bool tied(std::size_t i) const { return (rec(i).flags & tie_bit) != 0; }
    /// Whether any segment is tied (most diagrams have none: the leaves skip their lookups).
    bool any_tied() const { return !ties_.empty(); }
    int leaf_lo(std::size_t i) const { return rec(i).leaf_lo; }
    int leaf_hi(std::size_t i) const { return rec(i).leaf_hi; }

  private:
    struct Rec {
        std::int32_t leaf_lo, leaf_hi;
        /// No cuts: the one label; else the index into first_ of the segment's pool entries.
        std::int32_t env;
        std::uint16_t ncuts;
        std::uint8_t fixed_axis, flags;
    };
    static constexpr std::uint8_t certified_bit = 1, ladder_bit = 2, tie_bit = 4;
    // Records in chunks of a fixed size: no reallocation (and no copy beside the old block)
    // as they are added.
    static constexpr std::size_t chunk_bits = 14, chunk = std::size_t(1) << chunk_bits;
    const Rec& rec(std::size_t i) const { return chunks_[i >> chunk_bits][i & (chunk - 1)]; }
    void set_flags(Rec& r, std::uint8_t flags) {
        uncertified_ += std::size_t((flags & certified_bit) == 0) - std::size_t((r.flags & certified_bit) == 0);
        on_ladder_ += std::size_t((flags & ladder_bit) != 0) - std::size_t((r.flags & ladder_bit) != 0);
        r.flags = flags;
    }
    /// The envelope of r into v's ncuts, cuts, pairs, labels (View, SideSegment).
    template <class V> void read_envelope(const Rec& r, V& v) const {
        static constexpr int none = -1;
        v.ncuts = r.ncuts;
        if (r.ncuts == 0) {
            v.cuts = nullptr;
            v.pairs = nullptr;
            v.labels = r.env >= 0 ? &r.env : &none; // the one label
            return;
        }
        const std::size_t m = std::size_t(r.env), f = first_[m];
        v.cuts = cuts_.data() + f;
        v.pairs = pairs_.data() + f;
        v.labels = labels_.data() + f + m;
    }
    Rec& rec(std::size_t i) { return chunks_[i >> chunk_bits][i & (chunk - 1)]; }
    void store_envelope(std::size_t i, const Segment& s);
    /// c, lo, hi from the leaves' boxes.
    std::array<double, 3> geometry(const Rec& r) const {
        const std::size_t fixed = r.fixed_axis, free = 1 - fixed;
        if (r.leaf_lo >= 0 && r.leaf_hi >= 0) {
            const Box &a = (*leaves_)[std::size_t(r.leaf_lo)].box,
                      &b = (*leaves_)[std::size_t(r.leaf_hi)].box;
            return {a.hi[fixed], std::max(a.lo[free], b.lo[free]),
                    std::min(a.hi[free], b.hi[free])};
        }
        const bool low = r.leaf_lo >= 0; // the leaf is below / left of the line
        const Box& a = (*leaves_)[std::size_t(low ? r.leaf_lo : r.leaf_hi)].box;
        return {low ? a.hi[fixed] : a.lo[fixed], a.lo[free], a.hi[free]};
    }

    const std::vector<LeafMesh>* leaves_ = nullptr;
    std::vector<std::vector<Rec>> chunks_;
    std::size_t size_ = 0;
    std::size_t uncertified_ = 0, on_ladder_ = 0; ///< segments so flagged
    /// Segments with cuts: m-th one's cuts and pairs from first_[m], labels from first_[m] + m.
    std::vector<std::uint32_t> first_;
    std::vector<double> cuts_;
    std::vector<std::array<int, 2>> pairs_;
    std::vector<int> labels_;
    std::unordered_map<std::uint32_t, std::array<int, 4>> ties_; ///< tie, then tie2
};

/// Per leaf and side (bottom, right, top, left) the segment indices along it, in
/// counter-clockwise order. build_segments makes the segments along one side of a leaf one
/// after another (they lie on one line, made by increasing lo there), so each side's are a
/// range of consecutive indices: 8 numbers a leaf (each side's first and end), read upwards
/// for the bottom and right sides, downwards for the top and left ones. (An array of the
/// indices beside 4 offsets a leaf took 2.5M of build_segments' 11.5M instructions on random
/// point n = 800, to count, fill and reverse.) `sides[leaf][side]` is a range of ints, and
/// `sides[leaf]` a range of its four sides.
class SideLists {
  public:
    struct Span {
        int first, count; ///< the indices first .. first + count - 1
        bool down;        ///< listed from the last down to the first (top and left sides)
        struct Iterator {
            int i, step;
            int operator*() const { return i; }
            Iterator& operator++() {
                i += step;
                return *this;
            }
            bool operator!=(const Iterator& o) const { return i != o.i; }
        };
        Iterator begin() const { return down ? Iterator{first + count - 1, -1} : Iterator{first, 1}; }
        Iterator end() const { return down ? Iterator{first - 1, -1} : Iterator{first + count, 1}; }
        std::size_t size() const { return std::size_t(count); }
        bool empty() const { return count == 0; }
        int operator[](std::size_t k) const { return down ? first + count - 1 - int(k) : first + int(k); }
    };
    struct Leaf {
        const std::uint32_t* range; ///< the leaf's 8 numbers: per side its first and end
        Span operator[](std::size_t side) const {
            return {int(range[2 * side]), int(range[2 * side + 1] - range[2 * side]),
                    side == top || side == left};
        }
        struct Iterator {
            const Leaf* l;
            std::size_t side;
            Span operator*() const { return (*l)[side]; }
            Iterator& operator++() {
                ++side;
                return *this;
            }
            bool operator!=(const Iterator& o) const { return side != o.side; }
        };
        Iterator begin() const { return {this, 0}; }
        Iterator end() const { return {this, 4}; }
        int first(std::size_t side) const { return int(range[2 * side]); }
        int end(std::size_t side) const { return int(range[2 * side + 1]); }
    };
    Leaf operator[](std::size_t leaf) const { return {range_.data() + 8 * leaf}; }
    std::size_t size() const { return range_.size() / 8; }

  private:
    friend SegmentMap build_segments(const std::vector<LeafMesh>& leaves);
    std::vector<std::uint32_t> range_; ///< 8 per leaf
};

struct SegmentMap {
    SegmentStore segments;
    /// sides[leaf][side]: segment indices along that side in counter-clockwise order.
    SideLists sides;
};

SegmentMap build_segments(const std::vector<LeafMesh>& leaves);

/// One side of a leaf, known when compiled (walk_sides).
template <int S> struct SideOf {
    static constexpr int side = S;
    static constexpr bool forward = S == bottom || S == right; ///< u increases along it
    static constexpr bool along_x = S == bottom || S == top;   ///< its points are (u, c)
    /// The side's line.
    static double line(const Box& box) {
        return S == bottom ? box.lo[1] : S == top ? box.hi[1] : S == right ? box.hi[0] : box.lo[0];
    }
    static Point2 point(double c, double u) { return along_x ? Point2{u, c} : Point2{c, u}; }
};

/// Calls f(SideOf<side>, c, si, const SegmentStore::SideSegment&) for the segments along the
/// sides of leaf li (box: its box) in counter-clockwise order (ascending indices on the
/// bottom and right sides, descending on the top and left ones; c the side's line), while f
/// returns true; returns whether it always did. (The side a constant in each of four copies
/// of the loop: with the side a variable, the meshing's walks cost more than view()'s.)
template <class F>
[[gnu::always_inline]] inline bool walk_sides(const SegmentMap& sm, std::size_t li, const Box& box,
                                              F&& f) {
    const SideLists::Leaf sides = sm.sides[li];
    auto run = [&](auto side) {
        using S = decltype(side);
        const int first = sides.first(std::size_t(S::side)), end = sides.end(std::size_t(S::side));
        const double c = S::line(box);
        // (The first segment walked, at the side's start, reads no box beyond: side_segment.)
        if constexpr (S::forward) {
            for (int si = first; si < end; ++si)
                if (!f(side, c, si,
                       sm.segments.template side_segment<S::side>(std::size_t(si), box,
                                                                  si == first)))
                    return false;
        } else {
            for (int si = end - 1; si >= first; --si)
                if (!f(side, c, si,
                       sm.segments.template side_segment<S::side>(std::size_t(si), box,
                                                                  si == end - 1)))
                    return false;
        }
        return true;
    };
    return run(SideOf<bottom>{}) && run(SideOf<right>{}) && run(SideOf<top>{}) &&
           run(SideOf<left>{});
}

/// The envelope of every segment (the contract above), stored in `segments`.
void compute_envelopes(SegmentMap& segments, const std::vector<LeafMesh>& leaves,
                       const FieldSet& fields, const LeafLadder* ladder = nullptr);

/// Swaps tie[0] and tie[1] in the labels of the tied segments on the sides of leaf `li` of
/// which it is the high leaf: before meshing it (its view) and again after (the low view).
void tie_view(SegmentMap& segments, int li);

/// The Voronoi edges along the tied segments of which leaf `li` is the low leaf (once per
/// segment: its pieces labelled tie[0]), appended to `arcs` (faces.hpp's ArcPolyline: sites ascending, two points).
template <class Arcs> void tie_arcs(const SegmentMap& segments, int li, Arcs& arcs) {
    if (!segments.segments.any_tied())
        return;
    for (const auto& side : segments.sides[std::size_t(li)])
        for (int si : side) {
            if (!segments.segments.tied(std::size_t(si)) ||
                segments.segments.leaf_lo(std::size_t(si)) != li)
                continue;
            const Segment s = segments.segments[std::size_t(si)];
            auto point = [&](double u) -> Point2 {
                return s.fixed_axis == 0 ? Point2{s.c, u} : Point2{u, s.c};
            };
            for (std::size_t k = 0; k < s.labels.size(); ++k)
                for (const std::array<int, 2>& t : {s.tie, s.tie2})
                    if (t[0] >= 0 && s.labels[k] == t[0])
                        arcs.push_back({{std::min(t[0], t[1]), std::max(t[0], t[1])},
                                        {point(k == 0 ? s.lo : s.cuts[k - 1]),
                                         point(k + 1 == s.labels.size() ? s.hi : s.cuts[k])}});
        }
}

/// The Voronoi edges along the domain's boundary on the sides of leaf `li`: a segment with no
/// leaf beyond, whose certified envelope is one piece of site a, where the leaf dropped a
/// field b tied with a along its side (LeafMesh::side_tie) and a, b are proved tied on the
/// segment (tied_on_segment: mirror images, or an implicit field and another kind's). Then b
/// is least there too: a bisector of positive length in the closed domain, whose other cell
/// has no area in it. Appended to
/// `arcs` (faces.hpp's ArcPolyline: sites ascending, two points).
template <class Arcs>
void boundary_tie_arcs(const SegmentMap& segments, const std::vector<LeafMesh>& leaves,
                       const FieldSet& fields, int li, Arcs& arcs) {
    const std::array<int, 2> t = leaves[std::size_t(li)].side_tie;
    if (t[0] < 0)
        return;
    for (const auto& side : segments.sides[std::size_t(li)])
        for (int si : side) {
            const Segment s = segments.segments[std::size_t(si)];
            if ((s.leaf_lo >= 0 && s.leaf_hi >= 0) || !s.certified || s.labels.size() != 1 ||
                (s.labels[0] != t[0] && s.labels[0] != t[1]))
                continue;
            if (!tied_on_segment(*fields.fields[std::size_t(t[0])],
                                 *fields.fields[std::size_t(t[1])], s.fixed_axis, s.c, s.lo,
                                 s.hi))
                continue;
            auto point = [&](double u) -> Point2 {
                return s.fixed_axis == 0 ? Point2{s.c, u} : Point2{u, s.c};
            };
            arcs.push_back(
                {{std::min(t[0], t[1]), std::max(t[0], t[1])}, {point(s.lo), point(s.hi)}});
        }
}

} // namespace algvor

// Meshing one leaf into labelled polygons and Voronoi arcs (DESIGN.md, "Reconstruction").
//
// Contract
// - Input: a leaf proved simple by analyze_leaf (or marked fallback), the segments along its
//   sides with their certified lower envelopes, and the fields.
// - The leaf's boundary is the counter-clockwise cycle of its corners, the ends of its
//   elementary segments (so that a big leaf's side is cut exactly where its small neighbours'
//   sides end) and the transition points of the envelopes; each piece between two of them
//   carries the site that is minimal there.
// - Each transition is matched to the leaf's certified zero of the same bisector on the same
//   side; the arcs whose ends are both transitions (or a transition and the vertex) are the
//   Voronoi edges. Their polylines are refined until each piece is within `tol` of the curve
//   (a graph y = g(x) with g' in an interval of width w deviates from its chord over
//   [x0, x1] by at most w (x1 - x0) / 2).
// - The faces are traced with the cell on the left: along the boundary, then along an arc,
//   and at the vertex along the next arc clockwise. Every region of a simple leaf touches the
//   boundary (graph bisectors have no loops), so this finds them all.
// - A fallback leaf (not proved simple at the size limit) is meshed as a star from its centre,
//   which keeps the tiling; its centre becomes an `unresolved` vertex when three or more
//   sites meet there, or when the star cuts a cell into two pieces or more (two sites in four
//   arcs or more: each cell pinched to the centre, unproved). Two explicit fields in four
//   transitions whose bisector b has a true node in the leaf, proved (b changes sign at
//   exactly four zeros of the sides, det Hess b < 0 on the leaf, and b = b_x = b_y = 0 at an
//   algebraic point of the open leaf: an X of the two cells, see bisector_node in faces.cpp),
//   are drawn from that node instead, and it is their vertex with certificate `exact`.
//   Without a critical point of b in the closed leaf (proved exactly), b = 0 there is two
//   disjoint arcs; a segment on which b has one certain sign, between the boundary pieces
//   that one pairing of the four side zeros puts in one region, proves that pairing, and the
//   arcs are drawn as chords between their transitions (no vertex; not when a chord would
//   run along a side). Where its boundary's label changes at a node that is no transition
//   (the envelopes of two sides disagree at their common corner: a bisector through the
//   corner), the star takes that node as a transition of the two sites; its arcs are ordered
//   around the centre as their nodes are along the boundary (an envelope's cuts next to a
//   four-fold tie on a side can come out of order by rounding). Unless its fields are explicit and four or more of them take, exactly
//   in Q, their least value at the simplest rational point of the closed leaf (the fraction
//   of least denominator in each coordinate range: where symmetric configurations and
//   rational inputs have their degenerate vertices): that point is then an exact vertex of
//   those sites, output as an incidence (merged over leaves by its exact coordinates, like
//   the exact leaves'), and the star is drawn from it when it lies inside the leaf. The
//   cells around it are that star: within the leaf's size of the curves, not traced.
//   Otherwise (four or more explicit fields) the exact rung searches the common zeros of
//   f_a - f_b and f_a - f_c in the closed leaf, for each triple of the leaf's fields, as
//   algebraic points (certify/exact/algebraic_point.hpp): a point where, decided exactly,
//   four or more of the leaf's fields are equal and every other field of the leaf is larger
//   is a degenerate vertex (the fields outside the leaf are dominated on it), output as an
//   incidence keyed by the point's canonical description. A fallback star near such a vertex
//   (the vertex in the leaf grown by its width on every side: incidence_near) whose sites
//   are among the vertex's is that vertex, drawn within the leaf's size: the merge drops its
//   unresolved junction.
//   Circle sites (all fields that may be least on the leaf are circles: its own and every
//   other whose range on the box reaches below theirs, so that a vertex on a split line is
//   seen with all its sites from the leaves on both sides) take the Apollonius rung instead
//   (certify/exact/apollonius.hpp): every point of the closed leaf where, decided exactly in
//   Q(sqrt D), four or more circles are at one least distance is an exact vertex, output as
//   an incidence keyed like the others. The star is drawn from the first, also when it lies
//   on the leaf's side (then the pieces of a tie along that side shrink to the vertex, and
//   an arc along the side gets the inside cell and its mirror image about the side line,
//   proved by ImplicitField::mirror_of); another_vertex_in_leaf lists the leaf's Apollonius
//   points of three or more exactly.
// - Exact leaves (LeafMesh::exact) are meshed by mesh_linear_leaf (degenerate.hpp), not here.
// - Returns false if the leaf's data are inconsistent (the caller splits it, or at the limit
//   meshes it as a fallback).
#pragma once

#include "algebra/exact/rational.hpp"
#include "certify/exact/algebraic_point.hpp"
#include "src/mesh/segments.hpp"

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace algvor {

struct LabelledPolygon {
    int site = 0;
    std::vector<Point2> pts; ///< counter-clockwise, not closed
};

struct ArcPolyline {
    std::array<int, 2> sites{0, 0}; ///< ascending
    std::vector<Point2> pts;        ///< at least two points
};

/// An exact point of an exact leaf (degenerate.hpp) with the sites of the leaf's cells that
/// contain it; `p` is the double the leaf used for it. A fallback leaf's degenerate vertex at
/// an irrational point carries it as `algebraic` (x, y unused).
struct ExactIncidence {
    ExactIncidence() = default;
    ExactIncidence(Rational x_, Rational y_, Point2 p_, std::vector<int> sites_)
        : x(std::move(x_)), y(std::move(y_)), p(p_), sites(std::move(sites_)) {}

    Rational x, y;
    Point2 p{0, 0};
    std::vector<int> sites; ///< ascending
    std::shared_ptr<const AlgebraicPoint> algebraic;
};

/// Equal for incidences of the same exact point (rational coordinates, or the algebraic key).
std::string incidence_key(const ExactIncidence& e);
/// Whether the incidence's point lies inside the open domain (xmin, xmax, ymin, ymax), exactly.
bool incidence_inside(const ExactIncidence& e, const std::array<double, 4>& domain);
/// Whether it lies in `box` grown by the box's width on every side (closed), exactly.
bool incidence_near(const ExactIncidence& e, const Box& box);
/// Whether the fallback leaf holds, found and proved, a vertex other than those keyed in
/// `keys`: for a triple of its (explicit) fields, a common zero of two of their bisectors in
/// the closed leaf (certify/exact/algebraic_point.hpp) where, decided exactly, no field of the
/// leaf is lower than the triple's. Searches that are incomplete or undecided give no such
/// evidence (mirror-symmetric grids: bisectors along the leaf's sides), so false is not a
/// proof of absence. The merge keeps a fallback star's junction next to a degenerate vertex
/// as `unresolved` when this is true (a true three-site vertex 1e-9 from a four-site one was
/// dropped without it).
bool another_vertex_in_leaf(const LeafMesh& leaf, const FieldSet& fs,
                            const std::vector<std::string>& keys);

/// A vector whose elements outlive clear(): the next leaf's polygons and arcs reuse their
/// point vectors' storage (one LeafOutput is scratch for all leaves, in turn): a fresh
/// vector per polygon and arc, and a fresh LeafOutput per leaf, made malloc and free about
/// 15% of all instructions on random point n = 10^4.
template <class T> class SlotVector {
  public:
    std::size_t size() const { return n_; }
    bool empty() const { return n_ == 0; }
    T* begin() { return v_.data(); }
    T* end() { return v_.data() + n_; }
    const T* begin() const { return v_.data(); }
    const T* end() const { return v_.data() + n_; }
    T& operator[](std::size_t i) { return v_[i]; }
    const T& operator[](std::size_t i) const { return v_[i]; }
    T& back() { return v_[n_ - 1]; }
    /// Empties the list; the elements stay, for reuse by add().
    void clear() { n_ = 0; }
    void pop_back() { --n_; }
    /// Keeps the first n elements (n <= size()).
    void truncate(std::size_t n) { n_ = n; }
    /// A new last element: a reused one (the caller sets every member) or a fresh one.
    /// (Inline, the growth out of line: the meshing adds 2-3 polygons and 1-3 arcs a leaf, and
    /// the call was 29 instructions each.)
    [[gnu::always_inline]] T& add() {
        if (n_ == v_.size()) [[unlikely]]
            grow();
        return v_[n_++];
    }
    /// Copy-assigned over a reused element: its vectors keep their storage.
    void push_back(const T& x) { add() = x; }

  private:
    [[gnu::noinline]] void grow() { v_.emplace_back(); }
    std::vector<T> v_;
    std::size_t n_ = 0;
};

struct LeafOutput {
    SlotVector<LabelledPolygon> polygons;
    SlotVector<ArcPolyline> arcs;
    std::optional<Vertex> vertex;
    std::vector<ExactIncidence> incidences; ///< exact leaves only; merged over all leaves
    int exact_searches = 0; ///< fallback leaves: exact vertex searches run (escalations.exact)
    /// Empty, with the storage kept.
    void clear() {
        polygons.clear();
        arcs.clear();
        vertex.reset();
        incidences.clear();
        exact_searches = 0;
    }
};

/// Whether a fallback star of the two fields a, b on `box` (patches pa, pb over it) would
/// pinch their cells: their bisector changes sign at four points or more of the box's open
/// sides, each an isolated simple zero (isolate_roots, or difference_roots for a pair with an
/// implicit field, at the leaf analysis' options). The side envelopes then make four
/// transitions or more around the leaf (the fields left on a side are the leaf's, dominated
/// ones never minimal), and the star joins them at its centre: mesh_leaf reports that
/// junction `unresolved`. False (not a proof of the contrary) when fewer such zeros are
/// certain: clusters, zeros at corners. The subdivision asks this of a two-field box at eps
/// before making it a fallback leaf, and splits it on instead (subdivision.hpp).
bool two_field_star_pinches(const Box& box, const Field& a, const Field& b, const Patch& pa,
                            const Patch& pb);

/// Whether a fallback star of two explicit fields (patches pa, pb over the box) may hide a
/// cell: their difference d has no certain sign on the box, and either neither partial
/// derivative of d has a certain sign (no graph: d may have an extremum inside, and a speck
/// of cell around it) or d has one certain sign on all four closed sides (the star would
/// give the whole box to one field). The star gives the box to the fields on its sides: an
/// anisotropic site with a cell of radius 2e-4 inside an l_10 site's (where that field is
/// nearly constant) was lost at eps 0.01; random mixed n = 200 seed 1 lost five specks of
/// radius 1e-5 to 2e-4 at the default eps, seed 7 eight. The subdivision splits such a box
/// at eps on down to min_box, as a pinching one (cells smaller than that are still lost).
bool two_field_star_hides_cell(const Patch& pa, const Patch& pb);

/// `exact_vertices`: whether fallback leaves try their exact rational vertex (the ladder's
/// exact rung; off with DiagramOptions::escalate). `fast_paths` false: every leaf is meshed
/// by the general path (boundary nodes, matching, trace), also those that the fast paths for
/// the common shapes (one polygon; one arc across; a vertex and its three arcs) make in one
/// walk of the sides, with the same output: for the tests that compare the two. `fast_path`,
/// where given, is set to the fast path that meshed the leaf (1 one polygon, 2 one arc, 3 a
/// vertex), or 0: for the tests, that the fast paths do take their shapes.
bool mesh_leaf(const LeafMesh& leaf, int leaf_index, const SegmentMap& segments,
               const FieldSet& fields, double tol, bool exact_vertices, LeafOutput& out,
               bool fast_paths = true, int* fast_path = nullptr);

} // namespace algvor

#include "src/mesh/faces.hpp"

#include "algebra/numeric/rounding.hpp"
#include "algebra/roots/isolate.hpp"
#include "certify/exact/apollonius.hpp"
#include "certify/exact/resultant.hpp"
#include "certify/ladder/ball_krawczyk.hpp"
#include "certify/ladder/ladder.hpp"
#include "certify/ladder/line_roots.hpp"
#include "src/fields/difference.hpp"
#include "src/fields/implicit.hpp"

#include <flint/fmpq.h>
#include <flint/fmpq_mpoly.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <set>

namespace algvor {

namespace {

// v resized to n points, which the caller writes: shrunk in place, grown by resize (whose call,
// out of line, cost 27-37 instructions where the leaf's reused vector only shrinks).
[[gnu::always_inline]] inline Point2* size_to(std::vector<Point2>& v, std::size_t n) {
    if (n <= v.size())
        v.erase(v.begin() + std::ptrdiff_t(n), v.end());
    else
        v.resize(n);
    return v.data();
}

struct Node {
    Point2 p;
    int side = 0;
    bool transition = false;
    std::array<int, 2> pair{0, 0}; ///< sites, ascending (transitions)
    double u = 0;                  ///< coordinate along the side's free axis
    int arc = -1;                  ///< index into the leaf's arcs (transitions)
};

struct Arc {
    int from = 0; ///< node index
    int to = 0;   ///< node index, or -1: the vertex
    std::array<int, 2> sites{0, 0};
    std::vector<Point2> pts; ///< from `from` to `to`
};

// A side segment's pieces in the side's counter-clockwise order (S, c: walk_sides'): the
// label of the first, and f(p, l, pair, u) for each cut (its point, the label of the piece
// after it, its pair of sites, its coordinate), while f returns true.
template <class S> int first_label(const SegmentStore::SideSegment& s) {
    return s.labels[S::forward ? 0 : s.ncuts];
}
template <class S, class F>
[[gnu::always_inline]] inline bool each_cut(double c, const SegmentStore::SideSegment& s, F&& f) {
    const std::size_t n = s.ncuts;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = S::forward ? k : n - 1 - k;
        if (!f(S::point(c, s.cuts[i]), S::forward ? s.labels[i + 1] : s.labels[i], s.pairs[i],
               s.cuts[i]))
            return false;
    }
    return true;
}

// The leaf boundary, counter-clockwise, with the label of each piece (node k to node k+1).
void boundary(const LeafMesh& leaf, int li, const SegmentMap& sm, std::vector<Node>& nodes,
              std::vector<int>& lab) {
    walk_sides(sm, std::size_t(li), leaf.box,
               [&](auto side, double c, int, const SegmentStore::SideSegment& s) {
                   using S = decltype(side);
                   nodes.push_back({S::point(c, s.start), S::side, false, {0, 0}, s.start, -1});
                   lab.push_back(first_label<S>(s));
                   return each_cut<S>(c, s, [&](Point2 p, int l, const std::array<int, 2>& pair,
                                                double u) {
                       nodes.push_back({p, S::side, true, pair, u, -1});
                       lab.push_back(l);
                       return true;
                   });
               });
}

// The one polygon of a leaf whose sides have no transition and whose pieces are all of one
// site: its boundary's nodes, as mesh_leaf would trace them (see there). False, with `out` as
// it was, otherwise.
bool one_polygon(const LeafMesh& leaf, int li, const SegmentMap& sm, LeafOutput& out) {
    LabelledPolygon& poly = out.polygons.add();
    // One point a segment (its start): the room made first, the points written in place
    // (push_back was out of line, 23 instructions a point).
    const SideLists::Leaf sides = sm.sides[std::size_t(li)];
    std::size_t count = 0;
    for (std::size_t side = 0; side < 4; ++side)
        count += std::size_t(sides.end(side) - sides.first(side));
    Point2* pt = size_to(poly.pts, count);
    int site = -2; // none yet (labels are sites or -1)
    const bool ok = walk_sides(sm, std::size_t(li), leaf.box,
                               [&](auto side, double c, int, const SegmentStore::SideSegment& s) {
                                   if (s.ncuts != 0 || (site != -2 && s.labels[0] != site))
                                       return false;
                                   site = s.labels[0];
                                   *pt++ = decltype(side)::point(c, s.start);
                                   return true;
                               });
    if (!ok || site == -2) { // (no sides: left to mesh_leaf)
        out.polygons.pop_back();
        return false;
    }
    poly.site = site;
    return true;
}

// A leaf's fields, zeros and pairs, read once per leaf: the matching's loops below call out
// of line, and reading the sizes through the leaf again in every step cost 0.5M instructions
// on random point n = 800.
struct LeafZeros {
    const int* fields;
    std::size_t n_fields;
    const LeafZero* zeros;
    std::size_t n_zeros;
    const LeafPair* pairs;
    explicit LeafZeros(const LeafMesh& leaf)
        : fields(leaf.fields.data()), n_fields(leaf.fields.size()), zeros(leaf.zeros.data()),
          n_zeros(leaf.zeros.size()), pairs(leaf.pairs.data()) {}

    // The zero of the pair of sites `pair` on `side` that a transition at u there matches
    // within the slack (the last such in the leaf's order of zeros), or -1; a < b get the
    // pair's indices into the leaf's fields, both -1 when one of the sites is not the leaf's.
    // (One rule for mesh_leaf's matching and one_arc's, which must agree.)
    [[gnu::always_inline]] int by_slack(int side, const std::array<int, 2>& pair, double u,
                                        double slack, int& a, int& b) const {
        a = -1, b = -1;
        for (std::size_t i = 0; i < n_fields; ++i) {
            if (fields[i] == pair[0])
                a = int(i);
            if (fields[i] == pair[1])
                b = int(i);
        }
        if (a < 0 || b < 0) {
            a = b = -1;
            return -1;
        }
        if (a > b)
            std::swap(a, b);
        int best = -1;
        for (std::size_t z = 0; z < n_zeros; ++z) {
            const LeafZero& lz = zeros[z];
            const LeafPair& lp = pairs[std::size_t(lz.pair)];
            if (lp.a != a || lp.b != b || lz.side != side)
                continue;
            if (u >= lz.u_lo - slack && u <= lz.u_hi + slack)
                best = int(z);
        }
        return best;
    }
};

// The leaf's zero of fields a < b (indices into leaf.fields) that transition n (on leaf li's
// side) crosses, by the pair's single crossing (LeafPair::single_crossing; the argument is at
// the matching in mesh_leaf), or -1: the pair not of a single crossing on that side's line,
// the leaf's zeros of the pair on the side not one, or a segment of the side that holds the
// cut not certified (its transitions need not be zeros of the pair). Out of line and cold:
// asked only where the slack fails (6 transitions at random point n = 10^5 seed 1).
[[gnu::cold, gnu::noinline]] int single_crossing_zero(const LeafMesh& leaf, int li,
                                                      const SegmentMap& sm, const Node& n, int a,
                                                      int b) {
    const int fa = n.side == bottom || n.side == top ? 1 : 0;
    int found = -1, count = 0;
    for (std::size_t z = 0; z < leaf.zeros.size(); ++z) {
        const LeafZero& lz = leaf.zeros[z];
        const LeafPair& lp = leaf.pairs[std::size_t(lz.pair)];
        if (lp.a != a || lp.b != b || lz.side != n.side)
            continue;
        if (!(lp.single_crossing >> fa & 1))
            return -1;
        found = int(z);
        ++count;
    }
    if (count != 1)
        return -1;
    // The segment the transition came from holds its cut: every one that does is certified.
    bool held = false;
    for (int si : sm.sides[std::size_t(li)][std::size_t(n.side)]) {
        const SegmentStore::View s = sm.segments.view(std::size_t(si));
        if (n.u >= s.lo && n.u <= s.hi) {
            if (!sm.segments.certified(std::size_t(si)))
                return -1;
            held = true;
        }
    }
    return held ? found : -1;
}

// A point of the bisector of sites a, b at graph coordinate g (axis), inside the leaf box.
// `width`: the relative width to which the point is refined (the polyline needs points
// within tol of the curve, far coarser; 2^-40 keeps explicit scenes' output as it was, and
// pairs tracked by enclosures take 2^-30: each of their values is a branch and bound).
bool bisector_point(const FieldSet& fs, int a, int b, int axis, double g, const Box& box,
                    double width, Point2& p) {
    const int other = 1 - axis;
    const double lo = box.lo[std::size_t(other)], hi = box.hi[std::size_t(other)];
    const auto roots = difference_roots(*fs.fields[std::size_t(a)], *fs.fields[std::size_t(b)],
                                        axis, g, lo, hi, IsolateOptions{width, 0x1p-34});
    if (roots.size() != 1 || roots[0].kind != RootInterval::Kind::isolated)
        return false;
    const double u = lo + 0.5 * (roots[0].lo + roots[0].hi) * (hi - lo);
    p = axis == 0 ? Point2{g, u} : Point2{u, g};
    return true;
}

// The partial derivatives of the bisector f_a - f_b over the leaf's box: the leaf's own (a
// curved bisector keeps them), or made on first use (only arcs whose slope enclosure over the
// whole box is too wide for the tolerance need them). The fields' patches are then made
// afresh on the box: any enclosure of the same polynomials serves. The leaf's are read in
// place: a copy of its shared_ptr per arc changed the reference count atomically twice, for
// straight bisectors, which never read them.
class BisectorDerivatives {
  public:
    BisectorDerivatives(const FieldSet& fs, int site_a, int site_b, const LeafPair& lp,
                        const Box& box)
        : fs_(fs), a_(site_a), b_(site_b), box_(box), d_(lp.derivatives.get()) {}
    BisectorDerivatives(const BisectorDerivatives&) = delete; // d_ may point into made_
    const std::array<Patch, 2>& get() {
        if (!d_) {
            const Patch diff = sub(fs_.fields[std::size_t(a_)]->on_box(box_),
                                   fs_.fields[std::size_t(b_)]->on_box(box_));
            made_ = std::array<Patch, 2>{derivative(diff, 0, box_.width(0)),
                                         derivative(diff, 1, box_.width(1))};
            d_ = &*made_;
        }
        return *d_;
    }

  private:
    const FieldSet& fs_;
    int a_, b_;
    const Box& box_;
    const std::array<Patch, 2>* d_;
    std::optional<std::array<Patch, 2>> made_;
};

// Enclosure of the slope g' of the bisector graph (over lp.axis) on the sub-box spanned by
// two of its points: the derivative patches evaluated over that parameter range, or for a
// pair tracked by enclosures the gradient of the difference over that sub-box.
Interval local_slope(const FieldSet& fs, int site_a, int site_b, const LeafPair& lp,
                     BisectorDerivatives& derivatives, const Box& box, Point2 p0, Point2 p1) {
    Interval t[2];
    for (int a = 0; a < 2; ++a) {
        const double w = box.width(a);
        const double lo = std::min(p0[std::size_t(a)], p1[std::size_t(a)]),
                     hi = std::max(p0[std::size_t(a)], p1[std::size_t(a)]);
        // Widen by a relative 1e-9 to cover rounding of the points and of the division.
        t[a] = {std::max(0.0, (lo - box.lo[std::size_t(a)]) / w - 1e-9),
                std::min(1.0, (hi - box.lo[std::size_t(a)]) / w + 1e-9)};
    }
    Interval gx, gy;
    if (lp.enclosures) {
        Box sub_box = box;
        for (int k = 0; k < 2; ++k) {
            const double lo = box.lo[std::size_t(k)], w = box.width(k);
            sub_box.lo[std::size_t(k)] = std::max(lo, lo + t[k].lo * w - 1e-9 * w);
            sub_box.hi[std::size_t(k)] = std::min(box.hi[std::size_t(k)], lo + t[k].hi * w + 1e-9 * w);
        }
        const BoxEnclosure e =
            enclose_difference(*fs.fields[std::size_t(site_a)], *fs.fields[std::size_t(site_b)],
                               sub_box);
        gx = e.gradient[0];
        gy = e.gradient[1];
    } else {
        const std::array<Patch, 2>& d = derivatives.get();
        gx = evaluate_range(d[0], t);
        gy = evaluate_range(d[1], t);
    }
    UpwardRounding g;
    return lp.axis == 0 ? ineg(idiv(gx, gy)) : ineg(idiv(gy, gx));
}

// Refines the arc from p0 to p1 (both on the curve) until each piece is within tol of it:
// either its slope enclosure S bounds the deviation from the chord by |S| (g1 - g0) / 2, or
// the piece is monotone (S of one sign), so it lies in the bounding box of its ends, whose
// smaller side bounds the deviation.
void refine(const FieldSet& fs, int a, int b, const LeafPair& lp, BisectorDerivatives& derivatives,
            const Box& box, double tol, Point2 p0, Point2 p1, int depth, std::vector<Point2>& out) {
    const int axis = lp.axis;
    const double g0 = p0[std::size_t(axis)], g1 = p1[std::size_t(axis)];
    const double span = std::fabs(g1 - g0);
    bool ok = span * lp.slope_width * 0.5 <= tol;
    if (!ok) {
        const Interval S = local_slope(fs, a, b, lp, derivatives, box, p0, p1);
        const double w = S.hi - S.lo;
        const bool monotone = S.lo > 0 || S.hi < 0;
        const double side = std::min(std::fabs(p1[0] - p0[0]), std::fabs(p1[1] - p0[1]));
        ok = span * w * 0.5 <= tol || (monotone && side <= tol);
    }
    Point2 pm;
    if (!ok && depth < 16 && bisector_point(fs, a, b, axis, 0.5 * (g0 + g1), box,
                                                lp.enclosures ? 0x1p-30 : 0x1p-40, pm)) {
        refine(fs, a, b, lp, derivatives, box, tol, p0, pm, depth + 1, out);
        refine(fs, a, b, lp, derivatives, box, tol, pm, p1, depth + 1, out);
        return;
    }
    out.push_back(p1);
}

// The polyline of the arc of sites a, b from p0 to p1 (both on the curve) into `pts`:
// refine's, without its call where its first test passes (the slope enclosure over the whole
// leaf bounds the chord's deviation; a straight bisector's is of rounding width): the chord.
[[gnu::always_inline]] inline void arc_points(const FieldSet& fs, int a, int b, const LeafPair& lp,
                                              const Box& box, double tol, Point2 p0, Point2 p1,
                                              std::vector<Point2>& pts) {
    const double span = std::fabs(p1[std::size_t(lp.axis)] - p0[std::size_t(lp.axis)]);
    if (span * lp.slope_width * 0.5 <= tol) {
        Point2* q = size_to(pts, 2);
        q[0] = p0;
        q[1] = p1;
        return;
    }
    BisectorDerivatives derivatives(fs, a, b, lp, box);
    pts.clear();
    pts.push_back(p0);
    refine(fs, a, b, lp, derivatives, box, tol, p0, p1, 0, pts);
    pts.back() = p1;
}

// A fallback leaf's candidate degenerate vertex: the simplest rational point of the closed
// box (in each coordinate the fraction of least denominator in [lo, hi]), which is where a
// symmetric configuration, or one built from rational inputs, has its vertex, then the box's
// four corners (dyadic: a vertex on the split lines, where the leaf analysis refuses the
// bisectors' zeros at the corner and the box goes down to the size limit). It is proved
// when, evaluated exactly, four or more of the leaf's fields take there the least value of
// all of them (fields outside the leaf's are dominated on the box, hence larger there) and
// their cells reach it (`reach`, below: a field tangent to another there is no site).
// Three least fields make a simple vertex when the Jacobian of (f_a - f_b, f_a - f_c) is
// nonzero there, exactly: the map is then a local diffeomorphism at the point, so each of
// the three cells reaches it and it is the only common zero nearby (`simple` set; an
// ordinary vertex, whose certificate compute.cpp takes as `ball`, FORMATS reserving `exact`
// for four or more sites). Explicit fields only: an implicit field's value is a root, not a
// polynomial value. `three`: whether three least fields are asked for too (after the
// searches for four, below: a leaf of four or more fields tries those first).
bool nonzero_jacobian(const Polynomial& d1, const Polynomial& d2, const Rational* q) {
    Polynomial p[2][2];
    const Polynomial* d[2] = {&d1, &d2};
    for (int i = 0; i < 2; ++i)
        for (int v = 0; v < 2; ++v)
            fmpq_mpoly_derivative(p[i][v].get(), d[i]->get(), v, d[i]->ctx());
    const Rational det = p[0][0].evaluate(q) * p[1][1].evaluate(q) -
                         p[0][1].evaluate(q) * p[1][0].evaluate(q);
    return det.sign() != 0;
}

// Which of the fields equal and least at q have cells that reach q, from their exact
// gradients there (first order): the cell of d is {f_d < f_e for all e} near q, which holds
// on an open cone of directions h when g_d lies outside the convex hull H of the other
// gradients (a line separates them: (g_e - g_d) . h > 0 for all e, Gordan), and on none when
// g_d lies inside H's interior (some e has (g_e - g_d) . h < 0 in every direction, uniformly).
// On H's boundary (g_d equal to another gradient: a field tangent to another at q; or on an
// edge of H) the first order does not tell: `reach` returns false, no claim (a field
// f_a + |q - c|^2 at c, whose cell is empty, was listed as a site of the exact vertex).
// The signs at the point come from `sgn` (-1, 0, 1; anything else: undecided, no claim):
// exact values at a rational point, or AlgebraicPoint::sign.
using PVec = std::array<Polynomial, 2>;

Polynomial orient(const PVec& a, const PVec& b, const PVec& c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

template <class SignAt>
bool reach(const std::vector<const Polynomial*>& F, const SignAt& sgn, std::vector<int>& out) {
    bool decided = true;
    auto sign = [&](const Polynomial& p) {
        const int s = sgn(p);
        if (s < -1 || s > 1)
            decided = false;
        return s;
    };
    auto same = [&](const PVec& a, const PVec& b) {
        return sign(a[0] - b[0]) == 0 && sign(a[1] - b[1]) == 0;
    };
    auto before = [&](const PVec& a, const PVec& b) { // lexicographic order at the point
        const int s = sign(a[0] - b[0]);
        return s < 0 || (s == 0 && sign(a[1] - b[1]) < 0);
    };
    // The convex hull of `p` at the point: vertices counter-clockwise, no three collinear
    // (Andrew's monotone chain; insertion sort, as a comparator must not fail midway).
    auto hull = [&](std::vector<PVec> p) {
        for (std::size_t i = 1; i < p.size(); ++i)
            for (std::size_t j = i; j > 0 && before(p[j], p[j - 1]); --j)
                std::swap(p[j], p[j - 1]);
        std::vector<PVec> u;
        for (PVec& x : p)
            if (u.empty() || !same(u.back(), x))
                u.push_back(std::move(x));
        if (u.size() < 3)
            return u;
        std::vector<PVec> h(2 * u.size());
        std::size_t k = 0;
        for (std::size_t i = 0; i < u.size(); ++i) {
            while (k >= 2 && sign(orient(h[k - 2], h[k - 1], u[i])) <= 0)
                --k;
            h[k++] = u[i];
        }
        for (std::size_t i = u.size() - 1, t = k + 1; i-- > 0;) {
            while (k >= t && sign(orient(h[k - 2], h[k - 1], u[i])) <= 0)
                --k;
            h[k++] = u[i];
        }
        h.resize(k - 1);
        return h;
    };
    std::vector<PVec> g(F.size());
    for (std::size_t i = 0; i < F.size(); ++i)
        for (int v = 0; v < 2; ++v)
            fmpq_mpoly_derivative(g[i][std::size_t(v)].get(), F[i]->get(), v, F[i]->ctx());
    out.assign(F.size(), 0);
    for (std::size_t d = 0; d < F.size() && decided; ++d) {
        std::vector<PVec> others;
        for (std::size_t e = 0; e < F.size(); ++e)
            if (e != d)
                others.push_back(g[e]);
        const std::vector<PVec> h = hull(std::move(others));
        if (!decided)
            break;
        if (h.size() >= 3) {
            int pos = 0, neg = 0;
            for (std::size_t i = 0; i < h.size(); ++i) {
                const int s = sign(orient(h[i], h[(i + 1) % h.size()], g[d]));
                pos += s == 1;
                neg += s == -1;
            }
            if (neg > 0)
                out[d] = 1; // outside H
            else if (pos == int(h.size()))
                out[d] = 0; // inside H's interior
            else
                return false; // on its boundary
        } else if (h.size() == 2) {
            // On the closed segment: collinear, and between its ends in both coordinates.
            auto between = [&](int c) {
                const int s0 = sign(g[d][std::size_t(c)] - h[0][std::size_t(c)]),
                          s1 = sign(g[d][std::size_t(c)] - h[1][std::size_t(c)]);
                return s0 * s1 <= 0;
            };
            if (sign(orient(h[0], h[1], g[d])) == 0 && between(0) && between(1))
                return false;
            out[d] = 1;
        } else {
            if (!h.empty() && same(h[0], g[d]))
                return false;
            out[d] = 1;
        }
    }
    return decided;
}

std::optional<ExactIncidence> exact_common_point(const LeafMesh& leaf, const FieldSet& fs,
                                                 bool three, bool& simple) {
    simple = false;
    if (leaf.fields.size() < (three ? 3u : 4u))
        return std::nullopt;
    for (int site : leaf.fields)
        if (fs.fields[std::size_t(site)]->exact().nvars() != 2)
            return std::nullopt;
    Rational lo[2], hi[2], simplest[2];
    for (int k = 0; k < 2; ++k) {
        lo[k] = Rational::from_double(leaf.box.lo[std::size_t(k)]);
        hi[k] = Rational::from_double(leaf.box.hi[std::size_t(k)]);
        fmpq_simplest_between(simplest[k].get(), lo[k].get(), hi[k].get());
    }
    const std::array<std::array<const Rational*, 2>, 5> candidates{{{&simplest[0], &simplest[1]},
                                                                     {&lo[0], &lo[1]},
                                                                     {&hi[0], &lo[1]},
                                                                     {&lo[0], &hi[1]},
                                                                     {&hi[0], &hi[1]}}};
    std::vector<Rational> v;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
        const Rational q[2] = {*candidates[c][0], *candidates[c][1]};
        if (c > 0 && q[0] == simplest[0] && q[1] == simplest[1])
            continue; // the simplest point was a corner
        v.clear();
        for (int site : leaf.fields)
            v.push_back(fs.fields[std::size_t(site)]->exact().evaluate(q));
        const Rational least = *std::min_element(v.begin(), v.end());
        std::vector<int> equal;
        std::vector<const Polynomial*> F;
        for (std::size_t i = 0; i < v.size(); ++i)
            if (v[i] == least) {
                equal.push_back(leaf.fields[i]);
                F.push_back(&fs.fields[std::size_t(leaf.fields[i])]->exact());
            }
        if (equal.size() < 3)
            continue;
        // Only the fields whose cells reach the point are its sites.
        std::vector<int> reaches;
        auto at_q = [&](const Polynomial& P) { return P.evaluate(q).sign(); };
        if (!reach(F, at_q, reaches))
            continue; // a tangency there: not proved here
        ExactIncidence e{q[0], q[1], {0, 0}, {}};
        for (std::size_t i = 0; i < equal.size(); ++i)
            if (reaches[i])
                e.sites.push_back(equal[i]);
        if (e.sites.size() < (three ? 3u : 4u))
            continue;
        if (e.sites.size() == 3) {
            const Polynomial& fa = fs.fields[std::size_t(e.sites[0])]->exact();
            if (!nonzero_jacobian(fa - fs.fields[std::size_t(e.sites[1])]->exact(),
                                  fa - fs.fields[std::size_t(e.sites[2])]->exact(), q))
                continue; // not proved simple here
            simple = true;
        }
        std::sort(e.sites.begin(), e.sites.end());
        // The double the star and the output use: exact for dyadic points (symmetric scenes
        // about dyadic centres, corners), else the one just below (within an ulp).
        e.p = {q[0].to_double_down(), q[1].to_double_down()};
        return e;
    }
    return std::nullopt;
}

// The exact polynomials of the leaf's fields and its closed box in rationals, for the
// algebraic searches below; false if a field is implicit (its g has z: no polynomial value).
bool exact_leaf_data(const LeafMesh& leaf, const FieldSet& fs, std::vector<Polynomial>& F,
                     std::array<Rational, 4>& closed) {
    for (int site : leaf.fields) {
        F.push_back(fs.fields[std::size_t(site)]->exact());
        if (F.back().nvars() != 2)
            return false;
    }
    for (int a = 0; a < 2; ++a) {
        closed[std::size_t(2 * a)] = Rational::from_double(leaf.box.lo[std::size_t(a)]);
        closed[std::size_t(2 * a + 1)] = Rational::from_double(leaf.box.hi[std::size_t(a)]);
    }
    return true;
}

// The common zeros of f_a - f_b and f_a - f_c in the closed leaf (common_zeros, with its
// `complete`); none, and not complete, when two of the fields are identical (a curve of
// ties, no isolated point) or the elimination gives up.
std::vector<AlgebraicPoint> triple_zeros(const std::vector<Polynomial>& F, std::size_t a,
                                         std::size_t b, std::size_t c,
                                         const std::array<Rational, 4>& closed, bool& complete) {
    complete = false;
    const Polynomial d1 = F[a] - F[b], d2 = F[a] - F[c];
    if (d1.is_zero() || d2.is_zero())
        return {};
    try {
        return common_zeros(d1, d2, closed, complete);
    } catch (const EliminationError&) {
        complete = false;
        return {};
    }
}

// The exact rung past the simplest rational point (see the header): the degenerate vertex
// of four or more of the leaf's explicit fields at an algebraic point of the closed leaf.
bool algebraic_common_point(const LeafMesh& leaf, const FieldSet& fs, ExactIncidence& out) {
    const std::size_t k = leaf.fields.size();
    if (k < 4 || k > 8) // C(8, 3) = 56 triples at most
        return false;
    std::vector<Polynomial> F;
    std::array<Rational, 4> closed;
    if (!exact_leaf_data(leaf, fs, F, closed))
        return false;
    // Four-sets of the leaf's fields (bit masks) that cannot meet in the leaf: a triple
    // of theirs was searched completely and gave no point of four or more equal fields.
    std::set<unsigned> excluded;
    auto needed = [&](unsigned triple) {
        for (std::size_t j = 0; j < k; ++j)
            if (!(triple >> j & 1u) && !excluded.count(triple | 1u << j))
                return true;
        return false;
    };
    for (std::size_t a = 0; a < k; ++a)
        for (std::size_t b = a + 1; b < k; ++b)
            for (std::size_t c = b + 1; c < k; ++c) {
                const unsigned triple = 1u << a | 1u << b | 1u << c;
                if (!needed(triple))
                    continue;
                bool complete = false;
                std::vector<AlgebraicPoint> pts = triple_zeros(F, a, b, c, closed, complete);
                bool four = false;
                for (AlgebraicPoint& p : pts) {
                    std::vector<int> equal;
                    bool least = true;
                    for (std::size_t j = 0; j < k; ++j) {
                        const int s = j == a ? 0 : p.sign(F[j] - F[a]);
                        if (s == 0)
                            equal.push_back(leaf.fields[j]);
                        else if (s != 1)
                            least = false;
                    }
                    if (equal.size() < 4)
                        continue;
                    four = true;
                    if (!least)
                        continue;
                    // Only the fields whose cells reach the point are its sites (above).
                    std::vector<const Polynomial*> G;
                    for (std::size_t j = 0; j < k; ++j)
                        if (std::find(equal.begin(), equal.end(), leaf.fields[j]) != equal.end())
                            G.push_back(&F[j]);
                    std::vector<int> reaches;
                    auto at_p = [&](const Polynomial& P) { return p.sign(P); };
                    if (!reach(G, at_p, reaches))
                        continue; // undecided at first order: no claim
                    std::vector<int> sites;
                    for (std::size_t j = 0, i = 0; j < k; ++j)
                        if (std::find(equal.begin(), equal.end(), leaf.fields[j]) != equal.end())
                            if (reaches[i++])
                                sites.push_back(leaf.fields[j]);
                    if (sites.size() < 4)
                        continue; // a simple vertex of three: not this search's
                    std::sort(sites.begin(), sites.end());
                    ExactIncidence e;
                    e.sites = std::move(sites);
                    const std::array<double, 2> q = p.approx();
                    e.p = {q[0], q[1]};
                    if (p.c[0].m.degree() == 1 && p.c[1].m.degree() == 1) {
                        e.x = p.c[0].lo; // a rational point: keyed as the exact leaves'
                        e.y = p.c[1].lo;
                    } else {
                        e.algebraic = std::make_shared<const AlgebraicPoint>(std::move(p));
                    }
                    out = std::move(e);
                    return true;
                }
                if (complete && !four)
                    for (std::size_t j = 0; j < k; ++j)
                        if (!(triple >> j & 1u))
                            excluded.insert(triple | 1u << j);
            }
    return false;
}

// The circles that can be least somewhere on the closed leaf, when they are all circle sites
// (each g proved to be the cone of its (cx, cy, r): certify/exact/apollonius.hpp), with their
// sites, and the closed box. These are the leaf's fields and every other participating
// field whose range on the box reaches below the least upper bound of the leaf's: the
// subdivision drops a field that is nowhere below another on the box, also one tied with it
// along a side, so that a vertex on a split line (grids) has its sites shared out between
// the leaves on either side; taken back here, each leaf finds all of them. The fields left
// out are larger than one of the leaf's at every point of the box. False if one of the
// fields kept is no circle.
bool circle_leaf_data(const LeafMesh& leaf, const FieldSet& fs, std::vector<ExactCircle>& C,
                      std::vector<int>& sites, std::array<Rational, 4>& closed) {
    auto circle = [&](int site, ExactCircle& c) {
        const auto* f = dynamic_cast<const ImplicitField*>(fs.fields[std::size_t(site)].get());
        return f && f->type() == SiteType::circle && circle_from_offset(f->exact(), c);
    };
    const Box& box = leaf.box;
    double least_hi = INFINITY;
    for (int site : leaf.fields) {
        const auto* f = dynamic_cast<const ImplicitField*>(fs.fields[std::size_t(site)].get());
        if (!f || f->type() != SiteType::circle)
            return false;
        least_hi = std::min(least_hi, f->range(box).hi);
    }
    sites.assign(leaf.fields.begin(), leaf.fields.end());
    for (int site : fs.participants)
        if (std::find(leaf.fields.begin(), leaf.fields.end(), site) == leaf.fields.end()) {
            const auto* f = dynamic_cast<const ImplicitField*>(fs.fields[std::size_t(site)].get());
            const double lo = f ? f->range(box).lo : min_bound(fs.fields[std::size_t(site)]->on_box(box));
            if (!(lo > least_hi))
                sites.push_back(site);
        }
    if (sites.size() > 16) // C(16, 3) = 560 triples at most
        return false;
    for (int site : sites) {
        ExactCircle c;
        if (!circle(site, c))
            return false;
        C.push_back(std::move(c));
    }
    for (int a = 0; a < 2; ++a) {
        closed[std::size_t(2 * a)] = Rational::from_double(box.lo[std::size_t(a)]);
        closed[std::size_t(2 * a + 1)] = Rational::from_double(box.hi[std::size_t(a)]);
    }
    return true;
}

// The incidence of an Apollonius point: the sites at the common distance, keyed as the other
// exact vertices (rational coordinates, or the canonical algebraic point).
ExactIncidence circle_incidence(const std::vector<int>& sites, ApolloniusPoint&& ap) {
    ExactIncidence e;
    for (int i : ap.equal)
        e.sites.push_back(sites[std::size_t(i)]);
    std::sort(e.sites.begin(), e.sites.end());
    e.p = {ap.approx[0], ap.approx[1]};
    if (ap.rational) {
        e.x = std::move(ap.x);
        e.y = std::move(ap.y);
    } else {
        e.algebraic = std::make_shared<const AlgebraicPoint>(std::move(ap.point));
    }
    return e;
}

// The exact rung for circle sites (Apollonius fields, see the header): every point of the
// closed leaf where, decided exactly in Q(sqrt D), four or more circles are at one common
// distance and none is nearer (over circle_leaf_data's circles: the others are larger there).
// Empty when a field that may be least on the leaf is not a circle.
// `searched`: whether the search ran (four or more circles); `sites`: the circles searched;
// `three`: whether it found a point of exactly three (another_vertex_in_leaf's answer, given
// the keys of the points returned).
std::vector<ExactIncidence> circle_common_points(const LeafMesh& leaf, const FieldSet& fs,
                                                 bool& searched, std::vector<int>& sites,
                                                 bool& three) {
    std::vector<ExactIncidence> out;
    std::vector<ExactCircle> C;
    std::array<Rational, 4> closed;
    searched = false;
    three = false;
    if (leaf.fields.size() < 2 || !circle_leaf_data(leaf, fs, C, sites, closed) || C.size() < 4)
        return out;
    searched = true;
    bool complete = false;
    for (ApolloniusPoint& ap : apollonius_points(C, closed, complete)) {
        // Only the circles whose cells reach the point are its sites (a circle nested in
        // another, seen from the point in one direction, is not); undecided: no claim.
        std::vector<int> reaches, equal;
        if (!circles_reaching(C, ap, reaches)) {
            three = true; // a point of three or more: the junction stays unresolved
            continue;
        }
        for (std::size_t i = 0; i < ap.equal.size(); ++i)
            if (reaches[i])
                equal.push_back(ap.equal[i]);
        ap.equal = std::move(equal);
        if (ap.equal.size() >= 4)
            out.push_back(circle_incidence(sites, std::move(ap)));
        else
            three = true;
    }
    return out;
}

// The key incidence_key gives the incidence made from this point (rational points are keyed
// by their coordinates, as the exact leaves' are).
std::string point_key(const AlgebraicPoint& p) {
    if (p.c[0].m.degree() == 1 && p.c[1].m.degree() == 1)
        return p.c[0].lo.str() + "," + p.c[1].lo.str();
    return "a:" + p.key();
}

// The order of the arcs at the vertex (trace's, and one_vertex's): by the angle of each arc's
// last piece there (dir[k], from the vertex), in (-pi, pi] as atan2 gives it, compared
// without atan2 (4500 calls, 0.64M instructions, on random point n = 800): the lower half
// plane (-pi, 0) first, then [0, pi], and within one half by the sign of the cross product;
// where that is 0 (opposite directions along the x axis, a piece of no length), by atan2.
struct ByAngle {
    const Point2* dir;
    // atan2(y, x) < 0: y < 0, or y = -0 and x < 0 (-pi).
    static bool lower(const Point2& d) {
        return d[1] < 0 || (d[1] == 0 && std::signbit(d[1]) && d[0] < 0);
    }
    bool operator()(int x, int y) const {
        const Point2 &a = dir[std::size_t(x)], &b = dir[std::size_t(y)];
        const bool la = lower(a), lb = lower(b);
        if (la != lb)
            return la;
        const double c = a[0] * b[1] - a[1] * b[0];
        if (c != 0)
            return c > 0;
        // Collinear (or a piece of no length): atan2 itself, as before.
        return std::atan2(a[1], a[0]) < std::atan2(b[1], b[0]);
    }
};

// Traces the faces with the cell on the left; false on inconsistency. `star`: every arc is a
// segment from its boundary node to the vertex, and the arcs are ordered around the vertex
// as their nodes are along the boundary (counter-clockwise: the same cyclic order as by
// angle, also where an envelope's cuts along a side came out of order by rounding).
bool trace(const std::vector<Node>& nodes, const std::vector<int>& lab,
           const SlotVector<Arc>& arcs, const std::optional<Point2>& v, bool star,
           LeafOutput& out) {
    const std::size_t N = nodes.size();
    // Without arcs (every transition has one) the boundary is one polygon when its labels
    // agree, and the walk below would fail otherwise: made without the walk's bookkeeping.
    // (Leaves of one field come here only as fallback leaves, or with their zeros hidden:
    // mesh_leaf makes the others by one_polygon before the nodes.)
    if (arcs.empty()) {
        if (N == 0)
            return true;
        for (std::size_t k = 1; k < N; ++k)
            if (lab[k] != lab[0])
                return false;
        LabelledPolygon& poly = out.polygons.add();
        poly.site = lab[0];
        poly.pts.resize(N);
        for (std::size_t k = 0; k < N; ++k)
            poly.pts[k] = nodes[k].p;
        return true;
    }
    // (Scratch kept from leaf to leaf, as mesh_leaf's.)
    thread_local std::vector<int> at_vertex; // arcs ending at the vertex, sorted by angle there
    thread_local std::vector<Point2> dir;
    thread_local std::vector<char> seen;
    at_vertex.clear();
    for (std::size_t k = 0; k < arcs.size(); ++k)
        if (arcs[k].to == -1)
            at_vertex.push_back(int(k));
    if (star)
        std::sort(at_vertex.begin(), at_vertex.end(), [&](int x, int y) {
            return arcs[std::size_t(x)].from < arcs[std::size_t(y)].from;
        });
    else if (!at_vertex.empty()) {
        dir.assign(arcs.size(), Point2{0, 0});
        if (v)
            for (int k : at_vertex) {
                const auto& pts = arcs[std::size_t(k)].pts;
                const Point2& q = pts[pts.size() - 2];
                dir[std::size_t(k)] = {q[0] - (*v)[0], q[1] - (*v)[1]};
            }
        std::sort(at_vertex.begin(), at_vertex.end(), ByAngle{dir.data()});
    }
    seen.assign(N, 0);
    // The scratch read through plain pointers: as thread_local vectors, their storage was
    // looked up again at every node.
    char* const is_seen = seen.data();
    const int* const label = lab.data();
    const Node* const node = nodes.data();
    for (std::size_t start = 0; start < N; ++start) {
        if (is_seen[start])
            continue;
        LabelledPolygon& poly = out.polygons.add(); // (dropped again on failure)
        poly.site = label[start];
        poly.pts.clear();
        std::size_t k = start;
        for (std::size_t guard = 0; guard < 4 * N + 8; ++guard) {
            if (is_seen[k]) {
                if (k != start) {
                    out.polygons.pop_back();
                    return false;
                }
                break;
            }
            if (label[k] != poly.site) {
                out.polygons.pop_back();
                return false;
            }
            is_seen[k] = 1;
            poly.pts.push_back(node[k].p);
            const std::size_t next = k + 1 == N ? 0 : k + 1;
            if (!node[next].transition) {
                k = next;
                continue;
            }
            // Into the leaf along the arc at the transition.
            const Arc& A = arcs[std::size_t(node[next].arc)];
            const bool forward = A.from == int(next);
            poly.pts.push_back(node[next].p);
            if (forward || A.to != -1) {
                const std::vector<Point2>& pts = A.pts;
                if (A.to == -1 || forward) {
                    for (std::size_t i = 1; i + 1 < pts.size(); ++i)
                        poly.pts.push_back(pts[i]);
                } else {
                    for (std::size_t i = pts.size() - 2; i >= 1; --i)
                        poly.pts.push_back(pts[i]);
                }
            }
            int end_node;
            if (A.to == -1) {
                if (!v) {
                    out.polygons.pop_back();
                    return false;
                }
                poly.pts.push_back(*v);
                // Next arc clockwise around the vertex from the one we came along.
                const auto it = std::find(at_vertex.begin(), at_vertex.end(), node[next].arc);
                const std::size_t pos = std::size_t(it - at_vertex.begin());
                const int B = at_vertex[(pos + at_vertex.size() - 1) % at_vertex.size()];
                const Arc& arcB = arcs[std::size_t(B)];
                // arcB.pts run from its node to the vertex: walk them backwards.
                for (std::size_t i = arcB.pts.size() - 2; i >= 1; --i)
                    poly.pts.push_back(arcB.pts[i]);
                end_node = arcB.from;
            } else {
                end_node = forward ? A.to : A.from;
            }
            k = std::size_t(end_node);
        }
    }
    return true;
}

} // namespace

std::string incidence_key(const ExactIncidence& e) {
    return e.algebraic ? "a:" + e.algebraic->key() : e.x.str() + "," + e.y.str();
}

namespace {
// Whether the incidence's point lies in [lo, hi] (closed) or (lo, hi) (open) in each axis.
bool incidence_in(const ExactIncidence& e, const std::array<Rational, 4>& b, bool closed) {
    for (int a = 0; a < 2; ++a) {
        const Rational &lo = b[std::size_t(2 * a)], &hi = b[std::size_t(2 * a + 1)];
        int s_lo, s_hi; // sign(coordinate - lo), sign(coordinate - hi)
        if (e.algebraic) {
            s_lo = e.algebraic->compare(a, lo);
            s_hi = e.algebraic->compare(a, hi);
            if (s_lo == 2 || s_hi == 2)
                return false;
        } else {
            const Rational& q = a == 0 ? e.x : e.y;
            s_lo = (q - lo).sign();
            s_hi = (q - hi).sign();
        }
        if (closed ? (s_lo < 0 || s_hi > 0) : (s_lo <= 0 || s_hi >= 0))
            return false;
    }
    return true;
}
} // namespace

bool incidence_inside(const ExactIncidence& e, const std::array<double, 4>& domain) {
    std::array<Rational, 4> b;
    for (std::size_t k = 0; k < 4; ++k)
        b[k] = Rational::from_double(domain[k]);
    return incidence_in(e, b, false);
}

bool another_vertex_in_leaf(const LeafMesh& leaf, const FieldSet& fs,
                            const std::vector<std::string>& keys) {
    const std::size_t k = leaf.fields.size();
    if (k < 3)
        return false;
    {
        // Circle sites: the leaf's Apollonius points (three or more circles equal, none
        // nearer), all of them, exactly.
        std::vector<ExactCircle> C;
        std::vector<int> sites;
        std::array<Rational, 4> closed;
        if (circle_leaf_data(leaf, fs, C, sites, closed)) {
            bool complete = false;
            for (ApolloniusPoint& ap : apollonius_points(C, closed, complete))
                if (std::find(keys.begin(), keys.end(),
                              incidence_key(circle_incidence(sites, std::move(ap)))) == keys.end())
                    return true;
            return false;
        }
    }
    if (k > 8)
        return false;
    std::vector<Polynomial> F;
    std::array<Rational, 4> closed;
    if (!exact_leaf_data(leaf, fs, F, closed))
        return false;
    for (std::size_t a = 0; a < k; ++a)
        for (std::size_t b = a + 1; b < k; ++b)
            for (std::size_t c = b + 1; c < k; ++c) {
                bool complete = false;
                std::vector<AlgebraicPoint> pts = triple_zeros(F, a, b, c, closed, complete);
                for (const AlgebraicPoint& p : pts) {
                    if (std::find(keys.begin(), keys.end(), point_key(p)) != keys.end())
                        continue;
                    bool least = true;
                    for (std::size_t j = 0; j < k && least; ++j)
                        if (j != a && j != b && j != c) {
                            const int sj = p.sign(F[j] - F[a]); // 2: undecided, no evidence
                            least = sj == 0 || sj == 1;
                        }
                    if (least)
                        return true;
                }
            }
    return false;
}

bool incidence_near(const ExactIncidence& e, const Box& box) {
    std::array<Rational, 4> b;
    for (int a = 0; a < 2; ++a) {
        const Rational lo = Rational::from_double(box.lo[std::size_t(a)]),
                       hi = Rational::from_double(box.hi[std::size_t(a)]);
        b[std::size_t(2 * a)] = lo - (hi - lo);
        b[std::size_t(2 * a + 1)] = hi + (hi - lo);
    }
    return incidence_in(e, b, true);
}

namespace {

// The zeros of the exact b on the closed boundary of the box, when all are proved to be
// sign changes of b along the side in its interior (ladder_roots on each side line, then
// exact signs between the roots' enclosures); -1 when not proved (a zero at a corner,
// one of even multiplicity, an undecided isolation).
int exact_side_crossings(const Polynomial& b, const Box& box) {
    LadderCounts counts; // (the node search counts as one exact escalation)
    int crossings = 0;
    for (int side = 0; side < 4; ++side) {
        const int fa = side == bottom || side == top ? 1 : 0, free = 1 - fa;
        const double c = side == right || side == top ? box.hi[std::size_t(fa)]
                                                      : box.lo[std::size_t(fa)];
        const double lo = box.lo[std::size_t(free)], hi = box.hi[std::size_t(free)];
        const Polynomial q = restrict_to_line(b, fa, Rational::from_double(c));
        const LineRoots r = ladder_roots(q, lo, hi, LadderOptions{}, counts);
        if (!r.decided || r.zero_at_lo || r.zero_at_hi)
            return -1;
        const Rational L = Rational::from_double(lo), W = Rational::from_double(hi) - L;
        auto sign_at = [&](double t) {
            const Rational u = L + Rational::from_double(t) * W;
            return q.evaluate(&u).sign();
        };
        // Every root lies in one enclosure: q has no zero between them, so its signs at the
        // ends and between consecutive enclosures are nonzero, and differ across a root of
        // odd multiplicity (an exact zero at a split point may be even).
        int before = sign_at(0);
        for (std::size_t k = 0; k < r.roots.size(); ++k) {
            const double t = k + 1 < r.roots.size() ? 0.5 * (r.roots[k].hi + r.roots[k + 1].lo)
                                                    : 1.0;
            const int after = sign_at(t);
            if (before == 0 || after == 0 || before == after)
                return -1;
            before = after;
            ++crossings;
        }
    }
    return crossings;
}

// A true node of the bisector of a two-field fallback leaf, proved: b = f_0 - f_1 changes
// sign at exactly four zeros of the leaf's sides, none at a corner (exact_side_crossings);
// det Hess b < 0 on the whole closed leaf (ladder_sign: balls, then exact); and a point p of
// the open leaf where b = b_x = b_y = 0 exactly (an algebraic point: common_zeros of two of
// b, b_x, b_y, the third's sign decided exactly). Then {b = 0} in the leaf is an X at p whose
// four branches end at the four side zeros: b has no extremum in the leaf (det < 0), so no
// region of one sign misses the boundary and the zero set has no loop; its singular points
// are nondegenerate saddles, each of four branches; a graph without cycles whose inner
// nodes have degree 4 and whose four ends are the side zeros has exactly one inner node
// (edges 2V + 2 = V + 3), which p is. The two cells meet there in an X, as the star from
// p draws them. Explicit fields only (an implicit field's value is no polynomial value).
std::optional<AlgebraicPoint> bisector_node(const LeafMesh& leaf, const FieldSet& fs,
                                            int& searches) {
    if (leaf.fields.size() != 2)
        return std::nullopt;
    const Field &fa = *fs.fields[std::size_t(leaf.fields[0])],
                &fb = *fs.fields[std::size_t(leaf.fields[1])];
    if (needs_enclosures(fa, fb) || fa.exact().nvars() != 2 || fb.exact().nvars() != 2)
        return std::nullopt;
    ++searches;
    const Polynomial b = fa.exact() - fb.exact();
    if (exact_side_crossings(b, leaf.box) != 4)
        return std::nullopt;
    auto d = [](const Polynomial& p, int var) {
        Polynomial r(2);
        fmpq_mpoly_derivative(r.get(), p.get(), var, p.ctx());
        return r;
    };
    const Polynomial bx = d(b, 0), by = d(b, 1);
    if (bx.is_zero() || by.is_zero())
        return std::nullopt;
    LadderCounts counts; // (the node search counts as one exact escalation)
    if (ladder_sign(d(bx, 0) * d(by, 1) - d(bx, 1) * d(bx, 1), leaf.box, -1, LadderOptions{},
                    counts) != Sign::negative)
        return std::nullopt;
    std::array<Rational, 4> closed;
    for (int a = 0; a < 2; ++a) {
        closed[std::size_t(2 * a)] = Rational::from_double(leaf.box.lo[std::size_t(a)]);
        closed[std::size_t(2 * a + 1)] = Rational::from_double(leaf.box.hi[std::size_t(a)]);
    }
    // (b_x, b_y) first; their elimination can leave the point out (a gcd of degree 2 in both
    // directions: the mirror-symmetric pair of degenerate_test), then b with either.
    const Polynomial* const pairs[3][3] = {{&bx, &by, &b}, {&b, &bx, &by}, {&b, &by, &bx}};
    for (const auto& pq : pairs) {
        bool complete = false;
        std::vector<AlgebraicPoint> pts;
        try {
            pts = common_zeros(*pq[0], *pq[1], closed, complete);
        } catch (const EliminationError&) {
            continue;
        }
        for (AlgebraicPoint& p : pts) {
            bool inside = true;
            for (int a = 0; a < 2 && inside; ++a)
                inside = p.compare(a, closed[std::size_t(2 * a)]) == 1 &&
                         p.compare(a, closed[std::size_t(2 * a + 1)]) == -1;
            if (inside && p.sign(*pq[2]) == 0)
                return std::move(p);
        }
    }
    return std::nullopt;
}

// The sign of the exact b on the closed segment from p to q when it is certain (no zero on
// it: ladder_roots of b restricted to it, and exact values at its ends); 0 otherwise.
int segment_sign(const Polynomial& b, Point2 p, Point2 q) {
    const Rational px = Rational::from_double(p[0]), py = Rational::from_double(p[1]);
    const Polynomial s = Polynomial::variable(1, 0);
    const Polynomial X = Polynomial(1, px) + Polynomial(1, Rational::from_double(q[0]) - px) * s,
                     Y = Polynomial(1, py) + Polynomial(1, Rational::from_double(q[1]) - py) * s;
    const Grid<Rational> a = b.dense();
    Polynomial r(1);
    for (int j = 0; j <= a.deg[1]; ++j)
        for (int i = 0; i <= a.deg[0]; ++i)
            if (a.at(i, j).sign() != 0)
                r = r + Polynomial(1, a.at(i, j)) * X.pow(unsigned(i)) * Y.pow(unsigned(j));
    const Rational zero(0), one(1);
    const int s0 = r.evaluate(&zero).sign(), s1 = r.evaluate(&one).sign();
    if (s0 == 0 || s0 != s1)
        return 0;
    LadderCounts counts;
    const LineRoots roots = ladder_roots(r, 0, 1, LadderOptions{}, counts);
    return roots.decided && roots.roots.empty() && !roots.zero_at_lo && !roots.zero_at_hi ? s0
                                                                                          : 0;
}

// Two disjoint arcs of b = f_0 - f_1 across a two-field fallback leaf, and which side zeros
// each joins, proved: b changes sign at exactly four zeros of the sides, T0..T3 in boundary
// order, none at a corner (exact_side_crossings); b has no critical point in the closed leaf
// (common_zeros of b_x, b_y: complete, none), so {b = 0} there is smooth and has no loop (a
// loop would bound an extremum): two arcs, joining T0 T1 and T2 T3 or T1 T2 and T3 T0 (arcs
// do not cross). b of one certain sign on a segment from the piece of boundary after T1 to
// the one after T3 (points m[1], m[3]) joins those two in one region: the first pairing
// (0); from m[0] to m[2]: the second (1). -1 when not proved.
int bisector_two_arcs(const LeafMesh& leaf, const FieldSet& fs, const std::array<Point2, 4>& m,
                      int& searches) {
    if (leaf.fields.size() != 2)
        return -1;
    const Field &fa = *fs.fields[std::size_t(leaf.fields[0])],
                &fb = *fs.fields[std::size_t(leaf.fields[1])];
    if (needs_enclosures(fa, fb) || fa.exact().nvars() != 2 || fb.exact().nvars() != 2)
        return -1;
    ++searches;
    const Polynomial b = fa.exact() - fb.exact();
    if (exact_side_crossings(b, leaf.box) != 4)
        return -1;
    Polynomial bx(2), by(2);
    fmpq_mpoly_derivative(bx.get(), b.get(), 0, b.ctx());
    fmpq_mpoly_derivative(by.get(), b.get(), 1, b.ctx());
    if (bx.is_zero() || by.is_zero())
        return -1;
    std::array<Rational, 4> closed;
    for (int a = 0; a < 2; ++a) {
        closed[std::size_t(2 * a)] = Rational::from_double(leaf.box.lo[std::size_t(a)]);
        closed[std::size_t(2 * a + 1)] = Rational::from_double(leaf.box.hi[std::size_t(a)]);
    }
    bool complete = false;
    try {
        if (!common_zeros(bx, by, closed, complete).empty() || !complete)
            return -1;
    } catch (const EliminationError&) {
        return -1;
    }
    if (segment_sign(b, m[1], m[3]) != 0)
        return 0;
    if (segment_sign(b, m[0], m[2]) != 0)
        return 1;
    return -1;
}

// The boundary walk of the fast paths below, for a leaf whose sides hold exactly K
// transitions t[0], ..., t[K - 1] (counter-clockwise), each matched by the slack with a zero of
// the leaf (as mesh_leaf matches them; one zero twice fails, as there): the nodes' points into
// `node` (one a segment, its start, and one a cut; room for one a segment and K more: n of
// them), the transitions' nodes and zeros, and the sites of the K polygons that trace starts
// at node 0 (no transition) and at t[0], ..., t[K - 2]. The labels are checked as trace
// checks them: polygon k's pieces carry site[k], those after t[K - 1] polygon 0's again.
// False on anything else.
template <int K> struct FastWalk {
    std::size_t n = 0;
    std::size_t t[K] = {};
    int zero[K] = {};
    int site[K] = {};
};
// Room for the nodes of leaf li's walk (scratch kept from leaf to leaf, as mesh_leaf's).
Point2* node_room(int li, const SegmentMap& sm, std::size_t cuts) {
    const SideLists::Leaf sides = sm.sides[std::size_t(li)];
    std::size_t room = cuts;
    for (std::size_t side = 0; side < 4; ++side)
        room += std::size_t(sides.end(side) - sides.first(side));
    thread_local std::vector<Point2> nodes;
    if (nodes.size() < room)
        nodes.resize(room);
    return nodes.data();
}
template <int K>
bool fast_walk(const LeafMesh& leaf, int li, const SegmentMap& sm, Point2* node, FastWalk<K>& w) {
    const Box& box = leaf.box;
    const double slack = 1e-9 * std::max(box.width(0), box.width(1));
    const LeafZeros zt(leaf);
    int phase = 0; // transitions so far
    int want = -1; // the label the next piece must have
    for (int& z : w.zero)
        z = -1;
    // A transition at node n (point p, coordinate u) of the pair of sites `pair`, the piece
    // after it labelled l.
    auto transition = [&](int side, Point2 p, int l, const std::array<int, 2>& pair, double u) {
        int a, b;
        const int z = phase < K ? zt.by_slack(side, pair, u, slack, a, b) : -1;
        if (z < 0)
            return false;
        for (int k = 0; k < phase; ++k)
            if (w.zero[k] == z)
                return false;
        w.t[phase] = w.n;
        w.zero[phase] = z;
        node[w.n++] = p;
        if (++phase < K) {
            w.site[phase] = want = l;
            return true;
        }
        want = w.site[0];
        return l == want;
    };
    const bool ok = walk_sides(sm, std::size_t(li), box, [&](auto side, double c, int,
                                                          const SegmentStore::SideSegment& s) {
        using S = decltype(side);
        const int l0 = first_label<S>(s);
        if (w.n == 0)
            w.site[0] = want = l0;
        else if (l0 != want)
            return false;
        node[w.n++] = S::point(c, s.start);
        return each_cut<S>(c, s, [&](Point2 p, int l, const std::array<int, 2>& pair, double u) {
            return transition(S::side, p, l, pair, u);
        });
    });
    return ok && phase == K;
}

// Points p[0], ..., p[n - 1], or backwards from p[n - 1].
struct Run {
    const Point2* p = nullptr;
    std::size_t n = 0;
    bool backwards = false;
};
// A polygon of a fast path: the nodes from b to e, runs r1 and r2, the nodes from `tail` to
// the last (n - 1), written in place (push_back was out of line, 23 instructions a point).
// (Inline in its five calls: the call, its two runs passed on the stack and the loop over
// them cost about 0.7M instructions, random point n = 800.)
[[gnu::always_inline]] inline void fast_polygon(LabelledPolygon& poly, int site,
                                                const Point2* node, std::size_t b, std::size_t e,
                                                Run r1, Run r2, std::size_t tail, std::size_t n) {
    poly.site = site;
    // (Plain loops: a few points each, where std::copy called memmove.)
    Point2* p = size_to(poly.pts, e + 1 - b + r1.n + r2.n + n - tail);
    for (std::size_t i = b; i <= e; ++i)
        *p++ = node[i];
    auto run = [&](const Run& r) {
        for (std::size_t i = 0; i < r.n; ++i)
            *p++ = r.p[r.backwards ? r.n - 1 - i : i];
    };
    run(r1);
    run(r2);
    for (std::size_t i = tail; i < n; ++i)
        *p++ = node[i];
}

// The two polygons and the arc of a leaf without a vertex whose sides hold exactly two
// transitions, matched by the slack (as in mesh_leaf) with the leaf's two zeros, which its one
// arc joins: as mesh_leaf makes them through the nodes and trace, here without them. Node 0
// (the start of the first segment) is no transition, so the walk from it gives polygon A:
// the nodes up to the first transition t0, the arc from t0 to the second t1, the nodes from
// t1 on; then polygon B from t0: the nodes up to t1 and the arc back. The labels are checked
// as trace checks them (fast_walk). The arc is refined as mesh_leaf refines it (same
// direction). False on anything else (the general path decides: it may also fail the leaf).
bool one_arc(const LeafMesh& leaf, int li, const SegmentMap& sm, const FieldSet& fs, double tol,
             LeafOutput& out) {
    const LeafArc& la = leaf.arcs[0];
    if (la.z1 < 0)
        return false;
    Point2* const node = node_room(li, sm, 2);
    FastWalk<2> w;
    if (!fast_walk(leaf, li, sm, node, w))
        return false;
    // The arc runs from the node of its zero z0 to that of z1.
    const std::size_t from = la.z0 == w.zero[0] ? 0 : la.z0 == w.zero[1] ? 1 : 2;
    if (from == 2 || la.z1 != w.zero[1 - from])
        return false;
    const LeafPair& lp = leaf.pairs[std::size_t(la.pair)];
    const int sa = leaf.fields[std::size_t(lp.a)], sb = leaf.fields[std::size_t(lp.b)];
    ArcPolyline& o = out.arcs.add();
    o.sites = {std::min(sa, sb), std::max(sa, sb)};
    arc_points(fs, sa, sb, lp, leaf.box, tol, node[w.t[from]], node[w.t[1 - from]], o.pts);
    // A runs along the arc's inner points from t0 to t1, B back from t1 to t0.
    const Run inner{o.pts.data() + 1, o.pts.size() - 2, from == 1};
    Run back = inner;
    back.backwards = from == 0;
    out.polygons.add();
    out.polygons.add();
    fast_polygon(out.polygons[0], w.site[0], node, 0, w.t[0], inner, {}, w.t[1], w.n);
    fast_polygon(out.polygons[1], w.site[1], node, w.t[0], w.t[1], back, {}, w.n, w.n);
    return true;
}

// The three polygons and three arcs of a leaf with a vertex whose sides hold exactly three
// transitions t0, t1, t2 (counter-clockwise), matched by the slack (as in mesh_leaf) with
// zeros of three of its half-arcs to the vertex (the visible ones; the others, hidden, end in
// no transition), whose order by angle there (ByAngle) is that of their transitions: as
// mesh_leaf makes them through the nodes and trace, here without them. trace's walk from
// node 0 (no transition) gives polygon 0: the nodes up to t0, t0's arc to the vertex, back
// along t2's (the next arc clockwise), the nodes from t2 on; then polygon 1 from t0: the
// nodes up to t1, t1's arc, back along t0's; polygon 2 likewise from t1. The labels are
// checked as trace checks them (fast_walk); the arcs are refined and listed in the leaf's
// order, as mesh_leaf does. False, with `out` emptied, on anything else (the general path
// decides: it may also fail the leaf).
bool one_vertex(const LeafMesh& leaf, int li, const SegmentMap& sm, const FieldSet& fs,
                double tol, LeafOutput& out) {
    Point2* const node = node_room(li, sm, 3);
    FastWalk<3> w;
    if (!fast_walk(leaf, li, sm, node, w))
        return false;
    // The visible arcs, in the leaf's order (mesh_leaf's arcs 0, 1, 2): transition k's is
    // arc rank[k]; visible[r] its index into leaf.arcs.
    int rank[3] = {-1, -1, -1};
    std::size_t visible[3] = {0, 0, 0}, from[3] = {0, 0, 0};
    std::size_t r = 0;
    auto transition_of = [&](int z) {
        return z == w.zero[0] ? 0 : z == w.zero[1] ? 1 : z == w.zero[2] ? 2 : -1;
    };
    for (std::size_t j = 0; j < leaf.arcs.size(); ++j) {
        const LeafArc& la = leaf.arcs[j];
        const int k = transition_of(la.z0);
        if (la.z1 >= 0) {
            if (k >= 0 || transition_of(la.z1) >= 0)
                return false; // an arc between transitions: not this shape
            continue;         // hidden
        }
        if (k < 0)
            continue; // the hidden half of a bisector through the vertex
        if (rank[k] >= 0)
            return false; // two arcs from one transition: not this shape
        rank[k] = int(r);
        visible[r] = j;
        from[r] = w.t[k];
        ++r;
    }
    if (r != 3)
        return false;
    // The arcs, from their transitions to the vertex, and the direction of each one's last
    // piece there.
    const Point2 v = leaf.vertex;
    Point2 dir[3];
    for (std::size_t q = 0; q < 3; ++q) {
        const LeafPair& lp = leaf.pairs[std::size_t(leaf.arcs[visible[q]].pair)];
        const int sa = leaf.fields[std::size_t(lp.a)], sb = leaf.fields[std::size_t(lp.b)];
        ArcPolyline& o = out.arcs.add();
        o.sites = {std::min(sa, sb), std::max(sa, sb)};
        arc_points(fs, sa, sb, lp, leaf.box, tol, node[from[q]], v, o.pts);
        const Point2& last = o.pts[o.pts.size() - 2];
        dir[q] = {last[0] - v[0], last[1] - v[1]};
    }
    int order[3] = {0, 1, 2};
    std::sort(order, order + 3, ByAngle{dir});
    const std::size_t at = order[0] == rank[0] ? 0 : order[1] == rank[0] ? 1 : 2;
    if (order[(at + 1) % 3] != rank[1] || order[(at + 2) % 3] != rank[2]) {
        out.clear();
        return false;
    }
    // Polygon k: the nodes from b to t[k], transition k's arc to the vertex, back along the
    // inner points of that of transition k - 1 (mod 3), and for polygon 0 the nodes from t2 on.
    out.polygons.add();
    out.polygons.add();
    out.polygons.add();
    for (std::size_t k = 0; k < 3; ++k) {
        const std::vector<Point2>& fwd = out.arcs[std::size_t(rank[k])].pts;
        const std::vector<Point2>& bwd = out.arcs[std::size_t(rank[(k + 2) % 3])].pts;
        fast_polygon(out.polygons[k], w.site[k], node, k == 0 ? 0 : w.t[k - 1], w.t[k],
                     {fwd.data() + 1, fwd.size() - 1, false},
                     {bwd.data() + 1, bwd.size() - 2, true}, k == 0 ? w.t[2] : w.n, w.n);
    }
    std::vector<int> sites(leaf.fields.begin(), leaf.fields.end());
    std::sort(sites.begin(), sites.end());
    out.vertex = Vertex{v, std::move(sites),
                        leaf.ball_vertex ? Certificate::ball : Certificate::interval};
    return true;
}

} // namespace

bool two_field_star_pinches(const Box& box, const Field& a, const Field& b, const Patch& pa,
                            const Patch& pb) {
    const IsolateOptions iso{0x1p-24, 0x1p-34}; // leaf.cpp's
    const bool enclosures = needs_enclosures(a, b);
    const Patch d = enclosures ? Patch{} : sub(pa, pb);
    RootList rs;
    int crossings = 0;
    for (int side = 0; side < 4; ++side) {
        const int fa = side == bottom || side == top ? 1 : 0, free = 1 - fa;
        const int end = side == right || side == top ? 1 : 0;
        if (enclosures) {
            const std::vector<RootInterval> r = difference_roots(
                a, b, fa, end ? box.hi[std::size_t(fa)] : box.lo[std::size_t(fa)],
                box.lo[std::size_t(free)], box.hi[std::size_t(free)], iso);
            rs.assign(r.data(), r.data() + r.size());
        } else {
            isolate_roots(restrict_to_side(d, fa, end), iso, rs);
        }
        for (const RootInterval& r : rs)
            crossings += r.kind == RootInterval::Kind::isolated && r.lo > 0 && r.hi < 1;
        if (crossings >= 4)
            return true;
    }
    return false;
}

bool two_field_star_hides_cell(const Patch& pa, const Patch& pb) {
    const Patch d = sub(pa, pb);
    if (sign(d) != Sign::unknown)
        return false; // one field below the other on the whole box: nothing hidden
    // Both partial derivatives with coefficients of both signs beyond the radius (not merely
    // hidden by it, as for nearly coincident sites, whose bisector would then be split to
    // min_box along its whole length): no graph, d may have an extremum inside, a speck of
    // cell around it.
    auto both_signs = [](const Patch& p) {
        const auto [lo, hi] = std::minmax_element(p.c.begin(), p.c.end());
        return *hi - p.rad > 0 && *lo + p.rad < 0;
    };
    if (both_signs(derivative(d, 0, 1.0)) && both_signs(derivative(d, 1, 1.0)))
        return true;
    Sign all = Sign::zero;
    for (int side = 0; side < 4; ++side) {
        const int fa = side == bottom || side == top ? 1 : 0;
        const Sign g = sign(restrict_to_side(d, fa, side == right || side == top ? 1 : 0));
        if ((g != Sign::positive && g != Sign::negative) || (all != Sign::zero && g != all))
            return false;
        all = g;
    }
    return true;
}

bool mesh_leaf(const LeafMesh& leaf, int li, const SegmentMap& sm, const FieldSet& fs, double tol,
               bool exact_vertices, LeafOutput& out, bool fast_paths, int* fast_path) {
    out.clear();
    if (fast_path)
        *fast_path = 0;
    // A leaf without zeros of bisectors on its sides (a third of the leaves of random point
    // scenes: one field) and without a vertex has no visible arc: a transition on its sides
    // would fail the matching below, and no arc can end there. It is its boundary, one
    // polygon when the pieces agree, made without the nodes, the matching and the walk.
    if (fast_paths && !leaf.fallback && !leaf.has_vertex && leaf.zeros.empty() &&
        one_polygon(leaf, li, sm, out)) {
        if (fast_path)
            *fast_path = 1;
        return true;
    }
    // A leaf with one arc across it between two transitions (a bisector crossing a leaf of two
    // fields: most of the others) likewise: its two polygons and the arc made in one pass.
    if (fast_paths && !leaf.fallback && !leaf.has_vertex && leaf.zeros.size() == 2 &&
        leaf.arcs.size() == 1 && !sm.segments.any_tied() && one_arc(leaf, li, sm, fs, tol, out)) {
        if (fast_path)
            *fast_path = 2;
        return true;
    }
    // A leaf with a vertex and its three half-arcs (three fields; most of the rest): its three
    // polygons and arcs likewise.
    if (fast_paths && !leaf.fallback && leaf.has_vertex && !sm.segments.any_tied() &&
        one_vertex(leaf, li, sm, fs, tol, out)) {
        if (fast_path)
            *fast_path = 3;
        return true;
    }
    // Scratch kept from leaf to leaf, storage and all (thread_local: no state between calls
    // but the capacity). With the reused LeafOutput (SlotVector, faces.hpp) mesh_leaf went
    // from 645M to 281M instructions on random point n = 10^4, most of it malloc and free.
    thread_local std::vector<Node> nodes;
    thread_local std::vector<int> lab;
    thread_local SlotVector<Arc> arcs;
    nodes.clear();
    lab.clear();
    arcs.clear();
    boundary(leaf, li, sm, nodes, lab);
    const Box& box = leaf.box;
    // A new arc of the leaf (its points reuse an earlier leaf's storage).
    auto add_arc = [&](int from, int to, std::array<int, 2> sites) -> Arc& {
        Arc& a = arcs.add();
        a.from = from;
        a.to = to;
        a.sites = sites;
        a.pts.clear();
        return a;
    };
    // An arc of the output.
    auto emit_arc = [&](std::array<int, 2> sites, const std::vector<Point2>& pts) {
        ArcPolyline& o = out.arcs.add();
        o.sites = sites;
        o.pts.assign(pts.begin(), pts.end());
    };
    std::optional<Point2> v;

    if (leaf.fallback) {
        // Star from the centre, or from the exact vertex where one is proved inside the leaf:
        // tiles the leaf whatever its boundary says.
        // A piece of site b between two transitions at one point, from a to b and back to a
        // (the run of nodes between them, a corner among them, all at that point): a bisector
        // that clips the leaf's corner closer than a double's rounding (spur2: an anisotropic
        // site's curve 1e-17 from the corner), whose two cuts, each on its own segment and
        // read by the leaf beyond it too, round to the corner itself. The sliver of b it
        // bounds has no area in doubles, and the star drew both transitions to its centre: a
        // zero-area polygon of b and a spur edge from the corner, on neither cell's boundary.
        // The run is drawn as one of a instead (no arc; the leaves beyond keep their
        // transitions at the point, where the edge now passes, as the segments say).
        for (std::size_t k = 0, n = nodes.size(); k < n; ++k) {
            if (!nodes[k].transition)
                continue;
            const int a = lab[(k + n - 1) % n], b = lab[k];
            for (std::size_t m = (k + 1) % n, steps = 1; steps < n; m = (m + 1) % n, ++steps) {
                if (!(nodes[m].p == nodes[k].p) || lab[(m + n - 1) % n] != b)
                    break;
                if (!nodes[m].transition)
                    continue;
                if (lab[m] == a && a != b) {
                    for (std::size_t j = k; j != m; j = (j + 1) % n)
                        lab[j] = a;
                    nodes[k].transition = nodes[m].transition = false;
                }
                break;
            }
        }
        bool simple = false;
        std::optional<ExactIncidence> ex =
            exact_vertices ? exact_common_point(leaf, fs, false, simple) : std::nullopt;
        if (exact_vertices && leaf.fields.size() >= 4)
            ++out.exact_searches;
        if (!ex && exact_vertices && leaf.fields.size() >= 4) {
            ExactIncidence a;
            if (algebraic_common_point(leaf, fs, a))
                ex = std::move(a);
        }
        // No degenerate vertex: a simple one of three fields at the simplest point or a corner.
        if (!ex && exact_vertices) {
            ex = exact_common_point(leaf, fs, true, simple);
            if (simple && leaf.fields.size() < 4)
                ++out.exact_searches; // (counted above for four or more)
        }
        // Circle sites: every Apollonius vertex of four or more proved in the closed leaf
        // (the star is drawn from the first); the others are incidences too.
        std::vector<ExactIncidence> more;
        std::vector<int> circle_sites;
        bool circle_three = false;
        const bool circle_search = !ex && exact_vertices && leaf.fields.size() >= 2;
        if (circle_search) {
            bool searched = false;
            more = circle_common_points(leaf, fs, searched, circle_sites, circle_three);
            if (searched && leaf.fields.size() < 4)
                ++out.exact_searches; // (counted above for four or more)
            if (!more.empty()) {
                ex = std::move(more.front());
                more.erase(more.begin());
            }
        }
        v = Point2{0.5 * (box.lo[0] + box.hi[0]), 0.5 * (box.lo[1] + box.hi[1])};
        if (ex && ex->p[0] > box.lo[0] && ex->p[0] < box.hi[0] &&
            ex->p[1] > box.lo[1] && ex->p[1] < box.hi[1])
            v = ex->p;
        // A circle vertex on the leaf's side (a split line through it: grids) is the star's
        // centre too. The leaf has then dropped a field tied with another along that side,
        // and its envelope there takes the lower index: a star from the leaf's centre would
        // join two cells that meet only at the vertex (diagonal neighbours of a grid) by an
        // edge of the leaf's size. From the vertex, the pieces of the tie shrink to nothing
        // (dropped below); the fan from a point of the closed box still tiles it.
        const bool on_side = circle_search && ex && !(v == ex->p) && ex->p[0] >= box.lo[0] &&
                             ex->p[0] <= box.hi[0] && ex->p[1] >= box.lo[1] &&
                             ex->p[1] <= box.hi[1];
        if (on_side)
            v = ex->p;
        // Where the labels change at a node that is no transition (the envelopes of two
        // sides disagree at their common corner: a bisector through the corner, a tie there),
        // the cell boundary passes through that node: the star takes it as a transition.
        for (std::size_t k = 0; k < nodes.size(); ++k) {
            const int before = lab[(k + nodes.size() - 1) % nodes.size()];
            if (!nodes[k].transition && before != lab[k]) {
                nodes[k].transition = true;
                nodes[k].pair = {std::min(before, lab[k]), std::max(before, lab[k])};
            }
        }
        // Two sites in four transitions (the star would pinch their cells): a true node of
        // their bisector in the leaf, proved exactly, is the star's centre and a vertex of
        // the two (certificate `exact`), not an unresolved junction. Not beside an exact
        // vertex, and only where the leaf's side envelopes are certified (the transitions
        // are the side zeros that the proof counts).
        std::optional<AlgebraicPoint> node;
        if (exact_vertices && !ex && leaf.fields.size() == 2) {
            int transitions = 0;
            for (const Node& n : nodes)
                transitions += n.transition;
            bool certified = true;
            for (const auto& side : sm.sides[std::size_t(li)])
                for (int si : side)
                    certified = certified && sm.segments.certified(std::size_t(si));
            if (transitions == 4 && certified) {
                node = bisector_node(leaf, fs, out.exact_searches);
                if (node) {
                    const std::array<double, 2> q = node->approx();
                    if (q[0] > box.lo[0] && q[0] < box.hi[0] && q[1] > box.lo[1] &&
                        q[1] < box.hi[1])
                        v = Point2{q[0], q[1]};
                    else
                        node.reset(); // its double outside the leaf: not drawn from it
                }
            }
        }
        // No node: two arcs across the leaf, proved, with the side zeros each joins, are drawn
        // as chords between their transitions (no vertex), not as a star pinched at its
        // centre. Chords between two transitions of one side are not drawn (no area).
        if (exact_vertices && !ex && !node && leaf.fields.size() == 2) {
            std::vector<std::size_t> T;
            for (std::size_t k = 0; k < nodes.size(); ++k)
                if (nodes[k].transition)
                    T.push_back(k);
            bool certified = true;
            for (const auto& side : sm.sides[std::size_t(li)])
                for (int si : side)
                    certified = certified && sm.segments.certified(std::size_t(si));
            const std::size_t N = nodes.size();
            if (T.size() == 4 && certified && lab[T[0]] == lab[T[2]] && lab[T[1]] == lab[T[3]] &&
                lab[T[0]] != lab[T[1]]) {
                // m[k]: the middle, by length, of the boundary piece from T[k] to T[k + 1].
                std::array<Point2, 4> m;
                for (std::size_t k = 0; k < 4; ++k) {
                    std::vector<std::size_t> path{T[k]};
                    for (std::size_t j = (T[k] + 1) % N; j != T[(k + 1) % 4]; j = (j + 1) % N)
                        path.push_back(j);
                    path.push_back(T[(k + 1) % 4]);
                    double total = 0;
                    for (std::size_t j = 0; j + 1 < path.size(); ++j)
                        total += std::hypot(nodes[path[j + 1]].p[0] - nodes[path[j]].p[0],
                                            nodes[path[j + 1]].p[1] - nodes[path[j]].p[1]);
                    double left = 0.5 * total;
                    m[k] = nodes[path.front()].p;
                    for (std::size_t j = 0; j + 1 < path.size(); ++j) {
                        const Point2 &a = nodes[path[j]].p, &c = nodes[path[j + 1]].p;
                        const double l = std::hypot(c[0] - a[0], c[1] - a[1]);
                        if (l >= left && l > 0) {
                            const double t = left / l;
                            m[k] = {a[0] + t * (c[0] - a[0]), a[1] + t * (c[1] - a[1])};
                            break;
                        }
                        left -= l;
                    }
                }
                const int pairing = bisector_two_arcs(leaf, fs, m, out.exact_searches);
                const std::size_t first = pairing == 0 ? 0 : 1;
                const std::array<std::size_t, 2> from{T[first], T[first + 2]},
                    to{T[first + 1], T[(first + 3) % 4]};
                if (pairing >= 0 && nodes[from[0]].side != nodes[to[0]].side &&
                    nodes[from[1]].side != nodes[to[1]].side) {
                    for (std::size_t c = 0; c < 2; ++c) {
                        nodes[from[c]].arc = nodes[to[c]].arc = int(arcs.size());
                        Arc& a = add_arc(int(from[c]), int(to[c]), nodes[from[c]].pair);
                        a.pts.push_back(nodes[from[c]].p);
                        a.pts.push_back(nodes[to[c]].p);
                    }
                    if (!trace(nodes, lab, arcs, std::nullopt, false, out))
                        return false;
                    for (const Arc& a : arcs)
                        emit_arc(a.sites, a.pts);
                    return true;
                }
            }
        }
        // Three explicit fields in exactly three transitions, one of each pair, around a
        // vertex proved unique in the closed leaf: the star from that vertex is the leaf's
        // topology, and the vertex an ordinary one (`ball`), not an unresolved junction.
        // (The leaf analysis refused the leaf for a bisector's zero at a corner: a linear
        // bisector of rational slope passes through corners at every scale.) Proof: each
        // bisector is a graph over an axis on the leaf (a partial derivative of certain
        // sign), so its zeros there are arcs with both ends on the boundary, no loops; the
        // three bisectors meet only at v (the zeros of any two are the zeros of all three),
        // where the Jacobian is regular (the Krawczyk test's), so on the arc of f_i = f_j
        // through v the third field is lower on exactly one side of v, and on any other arc
        // of f_i = f_j it is lower all along or nowhere. The half-arcs from v end at three
        // boundary points where the labels change; a visible arc not through v would add two
        // more. Three changes of the boundary's labels (certified envelopes) therefore leave
        // exactly the three half-arcs from v: the star.
        bool proved_vertex = false;
        if (exact_vertices && !ex && !node && leaf.fields.size() == 3) {
            std::vector<std::array<int, 2>> pairs;
            for (const Node& n : nodes)
                if (n.transition)
                    pairs.push_back(n.pair);
            std::sort(pairs.begin(), pairs.end());
            bool certified = true;
            for (const auto& side : sm.sides[std::size_t(li)])
                for (int si : side)
                    certified = certified && sm.segments.certified(std::size_t(si));
            std::array<int, 3> f{leaf.fields[0], leaf.fields[1], leaf.fields[2]};
            std::sort(f.begin(), f.end());
            const std::vector<std::array<int, 2>> want{{f[0], f[1]}, {f[0], f[2]}, {f[1], f[2]}};
            bool explicit_fields = true;
            for (int site : f) {
                const Field& g = *fs.fields[std::size_t(site)];
                explicit_fields = explicit_fields && g.polynomial_patches() && g.exact().nvars() == 2;
            }
            if (certified && pairs == want && explicit_fields) {
                std::array<Patch, 3> P;
                for (std::size_t k = 0; k < 3; ++k)
                    P[k] = fs.fields[std::size_t(f[k])]->on_box(box);
                bool graphs = true;
                for (std::size_t a = 0; a < 3 && graphs; ++a)
                    for (std::size_t b = a + 1; b < 3 && graphs; ++b) {
                        const Patch d = sub(P[a], P[b]);
                        bool one = false;
                        for (int axis = 0; axis < 2 && !one; ++axis) {
                            const Sign g = sign(derivative(d, axis, box.width(axis)));
                            one = g == Sign::positive || g == Sign::negative;
                        }
                        graphs = one;
                    }
                if (graphs) {
                    const Field &f0 = *fs.fields[std::size_t(f[0])],
                                &f1 = *fs.fields[std::size_t(f[1])],
                                &f2 = *fs.fields[std::size_t(f[2])];
                    LadderCounts counts;
                    const BallKrawczyk kb = ball_krawczyk(f0.exact() - f1.exact(),
                                                          f0.exact() - f2.exact(), box,
                                                          LadderOptions{}, counts);
                    if (kb.result == BallKrawczyk::unique) {
                        const Point2 q{0.5 * (kb.lo[0] + kb.hi[0]), 0.5 * (kb.lo[1] + kb.hi[1])};
                        if (q[0] > box.lo[0] && q[0] < box.hi[0] && q[1] > box.lo[1] &&
                            q[1] < box.hi[1]) {
                            v = q;
                            proved_vertex = true;
                        }
                    }
                }
            }
        }
        std::vector<int> sites;
        for (std::size_t k = 0; k < nodes.size(); ++k) {
            sites.push_back(lab[k]);
            if (!nodes[k].transition)
                continue;
            nodes[k].arc = int(arcs.size());
            Arc& a = add_arc(int(k), -1, nodes[k].pair);
            a.pts.push_back(nodes[k].p);
            a.pts.push_back(*v);
        }
        std::sort(sites.begin(), sites.end());
        sites.erase(std::unique(sites.begin(), sites.end()), sites.end());
        if (arcs.empty())
            v.reset();
        if (!trace(nodes, lab, arcs, v, true, out))
            return false;
        if (on_side) {
            // Repeated points out, and the polygons and arcs that are left without length.
            std::size_t kept = 0;
            for (LabelledPolygon& poly : out.polygons) {
                std::vector<Point2> pts;
                for (const Point2& q : poly.pts)
                    if (pts.empty() || !(pts.back() == q))
                        pts.push_back(q);
                while (pts.size() > 1 && pts.front() == pts.back())
                    pts.pop_back();
                double area2 = 0;
                for (std::size_t k = 0; k < pts.size(); ++k) {
                    const Point2 &a = pts[k], &b = pts[(k + 1) % pts.size()];
                    area2 += a[0] * b[1] - b[0] * a[1];
                }
                if (pts.size() >= 3 && area2 != 0) {
                    LabelledPolygon& q = out.polygons[kept++]; // (not after poly)
                    q.site = poly.site;
                    q.pts = std::move(pts);
                }
            }
            out.polygons.truncate(kept);
        }
        for (const Arc& a : arcs) {
            if (!on_side) {
                emit_arc(a.sites, a.pts);
                continue;
            }
            const Point2 n = a.pts.front();
            if (n == *v)
                continue; // no length
            // An arc along the side holding the vertex runs between the cell inside and the
            // one beyond the side, tied with it along the whole side line: the mirror image
            // of the inside circle about that line (proved exactly). The envelope's label of
            // the piece (the lower index of a tie) is not that one; the leaf beyond draws the
            // same arc, or its part, kept once by the edge assembly.
            int axis = -1;
            double c = 0;
            for (int a0 = 0; a0 < 2 && axis < 0; ++a0)
                for (const double side : {box.lo[std::size_t(a0)], box.hi[std::size_t(a0)]})
                    if (n[std::size_t(a0)] == side && (*v)[std::size_t(a0)] == side) {
                        axis = a0;
                        c = side;
                        break;
                    }
            if (axis < 0) {
                emit_arc(a.sites, a.pts);
                continue;
            }
            int inside = -1;
            for (const LabelledPolygon& poly : out.polygons)
                for (std::size_t k = 0; k < poly.pts.size() && inside < 0; ++k) {
                    const Point2 &p0 = poly.pts[k], &p1 = poly.pts[(k + 1) % poly.pts.size()];
                    if ((p0 == n && p1 == *v) || (p0 == *v && p1 == n))
                        inside = poly.site;
                }
            const auto* fi = inside < 0 ? nullptr
                                        : dynamic_cast<const ImplicitField*>(
                                              fs.fields[std::size_t(inside)].get());
            if (!fi)
                continue;
            for (int j : circle_sites) {
                const auto* fj = dynamic_cast<const ImplicitField*>(fs.fields[std::size_t(j)].get());
                if (j != inside && fj && fi->mirror_of(*fj, axis, c)) {
                    emit_arc({std::min(inside, j), std::max(inside, j)}, a.pts);
                    break;
                }
            }
        }
        // An exact vertex on the leaf's side at the cut where a segment's two tied pairs meet
        // (Segment::tie2: the tie arcs and both leaves' stars end at that cut) takes the cut's
        // double when its own is within a few units of the last place of it (an irrational
        // point's AlgebraicPoint::approx and the midpoint of the cut's root enclosure: one
        // ulp apart at l_4 rows over l_6 rows); both leaves along the segment read the same
        // cut, so the merge gets it from either. Not when the star is drawn from it.
        if (ex && sm.segments.any_tied() &&
            !(ex->p[0] > box.lo[0] && ex->p[0] < box.hi[0] && ex->p[1] > box.lo[1] &&
              ex->p[1] < box.hi[1]))
            for (const auto& side : sm.sides[std::size_t(li)])
                for (int si : side) {
                    if (!sm.segments.tied(std::size_t(si)))
                        continue;
                    const Segment s = sm.segments[std::size_t(si)];
                    if (s.tie2[0] < 0)
                        continue;
                    auto pair = [](int a, int b) {
                        return std::array<int, 2>{std::min(a, b), std::max(a, b)};
                    };
                    for (std::size_t k = 0; k < s.cuts.size(); ++k) {
                        if (s.pairs[k] != pair(s.tie[0], s.tie2[0]) &&
                            s.pairs[k] != pair(s.tie[1], s.tie2[1]))
                            continue;
                        const Point2 q = s.fixed_axis == 0 ? Point2{s.c, s.cuts[k]}
                                                           : Point2{s.cuts[k], s.c};
                        bool near = true;
                        for (int a = 0; a < 2; ++a)
                            near = near && std::fabs(q[std::size_t(a)] - ex->p[std::size_t(a)]) <=
                                               4 * 0x1p-52 *
                                                   std::max(1.0, std::fabs(ex->p[std::size_t(a)]));
                        if (near)
                            ex->p = q;
                    }
                }
        if (ex) // merged with the other leaves' by its exact point: one exact vertex
            out.incidences.push_back(*ex);
        for (ExactIncidence& e : more)
            out.incidences.push_back(std::move(e));
        // The star's junction is a vertex of its own, also beside the exact one when another
        // is found in the leaf (a three-site vertex next to it was lost silently). Two sites
        // whose cells the star cuts into two or more pieces each meet there in four or more
        // arcs: each cell pinched to the junction, a topology no more proved than three sites'
        // (a thin piece of cell across the leaf, whose true cell may be connected: the neck
        // of a horn) and reported as such.
        auto another = [&]() {
            if (circle_search) // the circle search has answered it already
                return circle_three;
            return another_vertex_in_leaf(leaf, fs, {incidence_key(*ex)});
        };
        bool pinched = false;
        for (std::size_t a = 0; a < out.polygons.size() && !pinched; ++a)
            for (std::size_t b = a + 1; b < out.polygons.size() && !pinched; ++b)
                pinched = out.polygons[a].site == out.polygons[b].site;
        if (node && pinched && sites.size() == 2 && v)
            out.vertex = Vertex{*v, sites, Certificate::exact};
        else if (proved_vertex && !pinched && sites.size() == 3 && v)
            out.vertex = Vertex{*v, sites, Certificate::ball};
        else if ((sites.size() >= 3 || pinched) && v && (!ex || another()))
            out.vertex = Vertex{*v, sites, Certificate::unresolved};
        // A cut between the two tied pairs of a segment of which this is the low leaf
        // (Segment::tie2, segments.cpp's tie_within: both leaves keep all four fields) is a
        // vertex of the four: on the line f_tie[0] = f_tie[1] and f_tie2[0] = f_tie2[1]
        // exactly, and the cut encloses the one zero of f_tie[0] - f_tie2[0] there (isolated,
        // certified envelope, every other field above). The tie arcs end there. Reported once,
        // from this leaf, unless the leaf has an exact vertex already (merged by its point)
        // or a vertex of its own.
        if (!out.vertex && !ex && sm.segments.any_tied())
            for (const auto& side : sm.sides[std::size_t(li)])
                for (int si : side) {
                    if (out.vertex || !sm.segments.tied(std::size_t(si)) ||
                        sm.segments.leaf_lo(std::size_t(si)) != li)
                        continue;
                    const Segment s = sm.segments[std::size_t(si)];
                    if (s.tie2[0] < 0)
                        continue;
                    const std::array<int, 2> meet{std::min(s.tie[0], s.tie2[0]),
                                                  std::max(s.tie[0], s.tie2[0])};
                    for (std::size_t k = 0; k < s.cuts.size() && !out.vertex; ++k)
                        if (s.pairs[k] == meet) {
                            std::vector<int> four{s.tie[0], s.tie[1], s.tie2[0], s.tie2[1]};
                            std::sort(four.begin(), four.end());
                            out.vertex = Vertex{s.fixed_axis == 0 ? Point2{s.c, s.cuts[k]}
                                                                  : Point2{s.cuts[k], s.c},
                                                std::move(four), Certificate::interval};
                        }
                }
        return true;
    }

    // Match every transition with the leaf's zero of that bisector on that side: the one
    // whose enclosure holds the cut, up to a slack (the cut is the midpoint of the segment's
    // own enclosure of the zero, which may reach past the leaf's tighter one). For a pair with
    // at most one zero on the side's line (LeafPair::single_crossing: a line whose
    // coefficient along the side excludes 0) and a certified envelope, the pair's one zero
    // on that side, wherever the cut lies: the envelope changes from one field of the pair
    // to the other at the cut, each certified least at a point of the segment before and
    // after it, so the difference changes sign between them and vanishes at a point of the
    // segment, a part of the closed side; the leaf's zeros of the pair on the side enclose
    // every zero on the closed side (analyze_leaf), and there is only one, so that point is
    // the leaf's zero. (With the slack, a cut outside the closed form's tight enclosure by
    // more than it failed the leaf: 028ac22.)
    thread_local std::vector<int> zero_node; // (scratch, as nodes)
    // (Grown only, and the first zeros.size() set inline: assign() was an out-of-line call
    // per leaf, 0.58M instructions on random point n = 800, most leaves with no zeros.)
    if (zero_node.size() < leaf.zeros.size())
        zero_node.resize(leaf.zeros.size());
    std::fill_n(zero_node.data(), leaf.zeros.size(), -1);
    const Node* const nd = nodes.data();
    const std::size_t n_nodes = nodes.size();
    const LeafZeros zt(leaf);
    const double slack = 1e-9 * std::max(box.width(0), box.width(1));
    for (std::size_t k = 0; k < n_nodes; ++k) {
        const Node& n = nd[k];
        if (!n.transition)
            continue;
        int a, b;
        int best = zt.by_slack(n.side, n.pair, n.u, slack, a, b);
        if (a < 0)
            return false;
        // Where the slack finds the zero and the pair has only one there, that is the same
        // one: the rule above is asked only where the slack fails.
        if (best < 0) [[unlikely]]
            best = single_crossing_zero(leaf, li, sm, n, a, b);
        if (best < 0 || zero_node[std::size_t(best)] >= 0)
            return false;
        zero_node[std::size_t(best)] = int(k);
    }
    if (leaf.has_vertex)
        v = leaf.vertex;
    int vertex_arcs = 0;
    for (const LeafArc& la : leaf.arcs) {
        const int n0 = zero_node[std::size_t(la.z0)];
        const int n1 = la.z1 >= 0 ? zero_node[std::size_t(la.z1)] : -1;
        const LeafPair& lp = leaf.pairs[std::size_t(la.pair)];
        const int sa = leaf.fields[std::size_t(lp.a)], sb = leaf.fields[std::size_t(lp.b)];
        if (la.z1 >= 0) {
            if ((n0 < 0) != (n1 < 0))
                return false; // half visible without a vertex between
            if (n0 < 0)
                continue; // hidden: a third field is lower all along
        } else if (n0 < 0) {
            continue; // the hidden half of a bisector through the vertex
        }
        Arc& arc = add_arc(n0, -1, {std::min(sa, sb), std::max(sa, sb)});
        if (la.z1 >= 0) {
            arc.from = n0;
            arc.to = n1;
            arc_points(fs, sa, sb, lp, box, tol, nodes[std::size_t(n0)].p,
                       nodes[std::size_t(n1)].p, arc.pts);
        } else {
            arc.from = n0;
            arc.to = -1;
            arc_points(fs, sa, sb, lp, box, tol, nodes[std::size_t(n0)].p, *v, arc.pts);
            ++vertex_arcs;
        }
        const int id = int(arcs.size()) - 1;
        nodes[std::size_t(arc.from)].arc = id;
        if (arc.to >= 0)
            nodes[std::size_t(arc.to)].arc = id;
    }
    for (const Node& n : nodes)
        if (n.transition && n.arc < 0)
            return false;
    if (leaf.has_vertex && vertex_arcs != 3)
        return false;
    if (!trace(nodes, lab, arcs, v, false, out))
        return false;
    // The arcs' points go to the output by a swap of the vectors (both kept as scratch, the
    // arc's refilled for a later leaf), not a copy.
    for (Arc& a : arcs) {
        ArcPolyline& o = out.arcs.add();
        o.sites = a.sites;
        o.pts.swap(a.pts);
    }
    if (leaf.has_vertex) {
        std::vector<int> sites(leaf.fields.begin(), leaf.fields.end());
        std::sort(sites.begin(), sites.end());
        out.vertex = Vertex{*v, std::move(sites),
                            leaf.ball_vertex ? Certificate::ball : Certificate::interval};
    }
    // A cut of a tied segment of which this is the low leaf (segments.hpp, Segment::tie: its
    // low view here) between tie[0] and a third field c is a vertex of tie[0], tie[1] and c:
    // on the line f_tie[0] = f_tie[1] exactly, and the cut encloses the one zero of
    // f_tie[0] - f_c there (isolated, certified envelope). Reported once, from this leaf; a
    // leaf holds one vertex, so a second one (or one besides the leaf's own) fails the leaf.
    // (Most diagrams have no tied segment: their leaves skip the walk over their sides, 0.9M
    // instructions on random point n = 800.)
    if (!sm.segments.any_tied())
        return true;
    for (const auto& side : sm.sides[std::size_t(li)])
        for (int si : side) {
            if (!sm.segments.tied(std::size_t(si)) || sm.segments.leaf_lo(std::size_t(si)) != li)
                continue;
            const Segment s = sm.segments[std::size_t(si)];
            for (std::size_t k = 0; k < s.cuts.size(); ++k) {
                const std::array<int, 2>& p = s.pairs[k];
                if (p[0] != s.tie[0] && p[1] != s.tie[0])
                    continue;
                if (s.tie2[0] >= 0 && (p[0] == s.tie2[0] || p[1] == s.tie2[0]))
                    continue; // four sites: the fallback leaves' exact vertex (tie_within)
                if (out.vertex)
                    return false;
                std::vector<int> sites{s.tie[0], s.tie[1], p[0] == s.tie[0] ? p[1] : p[0]};
                std::sort(sites.begin(), sites.end());
                const Point2 q = s.fixed_axis == 0 ? Point2{s.c, s.cuts[k]} : Point2{s.cuts[k], s.c};
                out.vertex = Vertex{q, sites, Certificate::interval};
            }
        }
    return true;
}

} // namespace algvor

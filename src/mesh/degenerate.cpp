#include "src/mesh/degenerate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

namespace algvor {

namespace exact_filter {

Enclosure enclose(const Rational& x, const Rational& y) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const double dx = x.to_double_down(), dy = y.to_double_down();
    return {dx, std::nextafter(dx, inf), dy, std::nextafter(dy, inf)};
}

bool may_be_between(const Enclosure& u, const Enclosure& v, const Enclosure& q) {
    return q.x1 >= std::min(u.x0, v.x0) && q.x0 <= std::max(u.x1, v.x1) &&
           q.y1 >= std::min(u.y0, v.y0) && q.y0 <= std::max(u.y1, v.y1);
}

} // namespace exact_filter

namespace {

using exact_filter::Enclosure;
using exact_filter::may_be_between;

struct QPoint {
    Rational x, y;
};
bool same(const QPoint& a, const QPoint& b) {
    return a.x == b.x && a.y == b.y;
}

// a x + b y + c, exactly.
struct Line {
    Rational a, b, c;
};
Rational eval(const Line& h, const QPoint& p) {
    Rational r, t; // in place: the operators' temporaries allocated and freed each value
    fmpq_mul(r.get(), h.a.get(), p.x.get());
    fmpq_mul(t.get(), h.b.get(), p.y.get());
    fmpq_add(r.get(), r.get(), t.get());
    fmpq_add(r.get(), r.get(), h.c.get());
    return r;
}
// l_i - l_j: <= 0 where site i is at most as far as site j.
Line bisector(const LinearForms& lf, int i, int j) {
    const auto &u = lf.l(i), &v = lf.l(j);
    return {u[1] - v[1], u[2] - v[2], u[0] - v[0]};
}

// Sutherland-Hodgman against {h <= 0} on a convex polygon (possibly a segment or a point),
// exactly; consecutive repeats removed.
std::vector<QPoint> clip(const std::vector<QPoint>& P, const Line& h) {
    std::vector<QPoint> out;
    const std::size_t n = P.size();
    std::vector<Rational> e(n); // h at each vertex, for the sign and for a crossing
    std::vector<int> s(n);
    for (std::size_t k = 0; k < n; ++k) {
        e[k] = eval(h, P[k]);
        s[k] = e[k].sign();
    }
    for (std::size_t k = 0; k < n; ++k) {
        const QPoint &u = P[k], &v = P[(k + 1) % n];
        const int su = s[k], sv = s[(k + 1) % n];
        if (su <= 0)
            out.push_back(u);
        if ((su < 0 && sv > 0) || (su > 0 && sv < 0)) {
            const Rational &hu = e[k], &hv = e[(k + 1) % n];
            const Rational t = hu / (hu - hv);
            // Along a side of the box (or any axis-parallel edge) one coordinate stays.
            out.push_back({u.x == v.x ? u.x : u.x + t * (v.x - u.x),
                           u.y == v.y ? u.y : u.y + t * (v.y - u.y)});
        }
    }
    std::vector<QPoint> r;
    for (QPoint& q : out)
        if (r.empty() || !same(r.back(), q))
            r.push_back(std::move(q));
    while (r.size() > 1 && same(r.front(), r.back()))
        r.pop_back();
    return r;
}

// P, a convex polygon in counter-clockwise order without consecutive repeats (clip's), has
// positive area. Its area is 0 exactly when all its vertices lie on the line of its first
// edge, and no vertex is to the right of it: the first vertex off that line decides, usually
// the third (the shoelace sum took 4 rational operations per vertex: a third of seed 2's
// exact leaves apart from clip).
bool has_area(const std::vector<QPoint>& P) {
    if (P.size() < 3)
        return false;
    const Rational dx = P[1].x - P[0].x, dy = P[1].y - P[0].y;
    for (std::size_t k = 2; k < P.size(); ++k) {
        const int o = (dx * (P[k].y - P[0].y) - dy * (P[k].x - P[0].x)).sign();
        if (o != 0)
            return o > 0;
    }
    return false;
}

// q strictly inside the segment (u, v).
bool strictly_between(const QPoint& u, const QPoint& v, const QPoint& q) {
    const Rational dx = v.x - u.x, dy = v.y - u.y, qx = q.x - u.x, qy = q.y - u.y;
    if (!(dx * qy - dy * qx == Rational(0)))
        return false;
    const Rational t = dx * qx + dy * qy;
    return t.sign() > 0 && t < dx * dx + dy * dy;
}

Enclosure enclose(const QPoint& p) {
    return exact_filter::enclose(p.x, p.y);
}

struct ExactBox {
    Rational x0, x1, y0, y1;
    explicit ExactBox(const Box& b)
        : x0(Rational::from_double(b.lo[0])), x1(Rational::from_double(b.hi[0])),
          y0(Rational::from_double(b.lo[1])), y1(Rational::from_double(b.hi[1])) {}
    // The side lines a point lies on (bit s: Side s).
    int sides(const QPoint& p) const {
        return (p.y == y0 ? 1 << bottom : 0) | (p.x == x1 ? 1 << right : 0) |
               (p.y == y1 ? 1 << top : 0) | (p.x == x0 ? 1 << left : 0);
    }
    bool contains(const QPoint& p) const {
        return x0 <= p.x && p.x <= x1 && y0 <= p.y && p.y <= y1;
    }
};

} // namespace

LinearForms linear_forms(const FieldSet& fs) {
    LinearForms lf;
    const std::size_t n = fs.fields.size();
    lf.fields_ = &fs;
    lf.family.assign(n, -1);
    lf.l_.resize(n);
    lf.known_.assign(n, 0);
    // make_fields numbered the families of its fields already, by the same key in the same
    // order (Field::affine): taken from there when every explicit field has one, the affine
    // parts read from the terms when asked for (random point n = 10^4: 135M -> 13M
    // instructions, and 13M -> 0 for the parts).
    const bool numbered = std::all_of(fs.fields.begin(), fs.fields.end(), [](const auto& f) {
        return f->exact().nvars() != 2 || f->affine().family >= 0;
    });
    std::map<std::string, int> ids;
    for (std::size_t s = 0; s < n; ++s) {
        const Polynomial& f = fs.fields[s]->exact();
        if (f.nvars() != 2) { // an implicit field's g(x, y, z): a family of its own
            lf.family[s] = -1 - int(s);
            lf.l_[s] = {Rational(0), Rational(0), Rational(0)};
            lf.known_[s] = 1;
            continue;
        }
        if (numbered) {
            lf.family[s] = fs.fields[s]->affine().family;
            continue;
        }
        const Grid<Rational> q = f.dense({1, 1, 0});
        const auto it = ids.emplace(linear_family_key(q), int(ids.size())).first;
        lf.family[s] = it->second;
        lf.l_[s] = {q.at(0, 0), q.at(1, 0), q.at(0, 1)};
        lf.known_[s] = 1;
    }
    return lf;
}

const std::array<Rational, 3>& LinearForms::l(int s) const {
    const std::size_t i = std::size_t(s);
    if (!known_[i]) {
        l_[i] = exact_affine_coefficients(fields_->fields[i]->exact());
        known_[i] = 1;
    }
    return l_[i];
}

bool one_family(const LinearForms& lf, const int* sites, std::size_t count) {
    for (std::size_t k = 1; k < count; ++k)
        if (lf.family[std::size_t(sites[k])] != lf.family[std::size_t(sites[0])])
            return false;
    return count > 0;
}

bool bisector_on_boundary(const LinearForms& lf, const Box& box, const std::vector<int>& f) {
    const ExactBox B(box);
    const Rational zero(0);
    for (std::size_t i = 0; i < f.size(); ++i)
        for (std::size_t j = i + 1; j < f.size(); ++j) {
            const Line h = bisector(lf, f[i], f[j]);
            // a x + c = 0 on x = x0 or x = x1 (b = 0), likewise for y.
            if (h.b == zero && h.a.sign() != 0 &&
                (h.a * B.x0 + h.c == zero || h.a * B.x1 + h.c == zero))
                return true;
            if (h.a == zero && h.b.sign() != 0 &&
                (h.b * B.y0 + h.c == zero || h.b * B.y1 + h.c == zero))
                return true;
            // Through a corner (a line of rational slope meets dyadic corners at every scale).
            for (const Rational* x : {&B.x0, &B.x1})
                for (const Rational* y : {&B.y0, &B.y1})
                    if (eval(h, {*x, *y}).sign() == 0)
                        return true;
            for (std::size_t k = j + 1; k < f.size(); ++k) {
                const Line g = bisector(lf, f[i], f[k]);
                const Rational det = h.a * g.b - h.b * g.a;
                if (det.sign() == 0)
                    continue;
                const QPoint p{(h.b * g.c - g.b * h.c) / det, (g.a * h.c - h.a * g.c) / det};
                if (B.contains(p) && B.sides(p) != 0)
                    return true;
            }
        }
    return false;
}

bool mesh_linear_leaf(const std::vector<LeafMesh>& leaves, int li, const SegmentMap& sm,
                      const LinearForms& lf, LeafOutput& out, std::vector<int>& want_exact) {
    out.clear();
    const LeafMesh& leaf = leaves[std::size_t(li)];
    const ExactBox B(leaf.box);
    const LeafFields& F = leaf.fields;
    const std::size_t nf = F.size();

    // The leaf's segments, side by side in counter-clockwise order, with their line and ends
    // in rationals (read once: three passes below ask for them).
    struct Piece {
        int side;
        Segment s;
        Rational c, lo, hi;
        QPoint at(const Rational& free) const {
            return s.fixed_axis == 0 ? QPoint{c, free} : QPoint{free, c};
        }
    };
    std::vector<Piece> pieces;
    for (int side = 0; side < 4; ++side)
        for (int si : sm.sides[std::size_t(li)][std::size_t(side)]) {
            Segment seg = sm.segments[std::size_t(si)];
            const double c = seg.c, lo = seg.lo, hi = seg.hi;
            pieces.push_back({side, std::move(seg), Rational::from_double(c),
                              Rational::from_double(lo), Rational::from_double(hi)});
        }

    // The cells: the box cut by the half-planes l_i <= l_j (possibly degenerate: a field that
    // is minimal only along a side or at a point keeps a segment or a point).
    const std::vector<QPoint> box_poly = {{B.x0, B.y0}, {B.x1, B.y0}, {B.x1, B.y1}, {B.x0, B.y1}};
    // H[i nf + j]: the bisector l_F[i] - l_F[j], made once per pair (l_j - l_i is its
    // negation, exactly).
    std::vector<Line> H(nf * nf);
    for (std::size_t i = 0; i < nf; ++i)
        for (std::size_t j = i + 1; j < nf; ++j) {
            Line& h = H[i * nf + j];
            h = bisector(lf, F[i], F[j]);
            Line& g = H[j * nf + i];
            fmpq_neg(g.a.get(), h.a.get());
            fmpq_neg(g.b.get(), h.b.get());
            fmpq_neg(g.c.get(), h.c.get());
        }
    std::vector<std::vector<QPoint>> C(nf);
    std::vector<bool> full(nf, false);
    for (std::size_t i = 0; i < nf; ++i) {
        C[i] = box_poly;
        for (std::size_t j = 0; j < nf && !C[i].empty(); ++j)
            if (j != i)
                C[i] = clip(C[i], H[i * nf + j]);
        full[i] = has_area(C[i]);
    }

    // All exact points: corners, ends of the elementary segments, every vertex of every cell
    // (the degenerate ones mark where the set of minimal fields changes along a side).
    std::vector<QPoint> G;
    auto index_of = [&](const QPoint& q) {
        for (std::size_t k = 0; k < G.size(); ++k)
            if (same(G[k], q))
                return int(k);
        G.push_back(q);
        return int(G.size() - 1);
    };
    for (const QPoint& q : box_poly)
        index_of(q);
    for (const Piece& p : pieces) {
        index_of(p.at(p.lo));
        index_of(p.at(p.hi));
    }
    for (std::size_t i = 0; i < nf; ++i)
        for (const QPoint& q : C[i])
            if (full[i] || B.sides(q) != 0)
                index_of(q);

    // Each cell's polygon with every exact point on its edges (the ends themselves are not
    // strictly inside: skipped). The exact test, about 8 rational operations of 100-bit
    // numbers, runs only where the enclosures allow a point on the edge (it ran for every
    // point and edge: 4M of the 6.5M instructions of random point n = 800 seed 2's two exact
    // leaves).
    std::vector<Enclosure> E(G.size());
    for (std::size_t g = 0; g < G.size(); ++g)
        E[g] = enclose(G[g]);
    std::vector<std::vector<int>> poly(nf);
    std::vector<int> ends;
    for (std::size_t i = 0; i < nf; ++i) {
        if (!full[i])
            continue;
        const std::size_t n = C[i].size();
        ends.clear();
        for (const QPoint& q : C[i])
            ends.push_back(index_of(q)); // in G already: full cells' vertices are
        if (G.size() != E.size()) // (E, the enclosures, is indexed as G)
            throw std::logic_error("mesh_linear_leaf: a full cell's vertex not among the points");
        for (std::size_t k = 0; k < n; ++k) {
            const QPoint &u = C[i][k], &v = C[i][(k + 1) % n];
            const int iu = ends[k], iv = ends[(k + 1) % n];
            poly[i].push_back(iu);
            std::vector<std::pair<Rational, int>> on;
            for (std::size_t g = 0; g < G.size(); ++g)
                if (int(g) != iu && int(g) != iv &&
                    may_be_between(E[std::size_t(iu)], E[std::size_t(iv)], E[g]) &&
                    strictly_between(u, v, G[g]))
                    on.push_back(
                        {(G[g].x - u.x) * (v.x - u.x) + (G[g].y - u.y) * (v.y - u.y), int(g)});
            std::sort(on.begin(), on.end(),
                      [](const auto& a, const auto& b) { return a.first < b.first; });
            for (const auto& e : on)
                poly[i].push_back(e.second);
        }
    }
    // Directed polygon edges -> cell.
    std::map<std::pair<int, int>, int> edge_cell;
    for (std::size_t i = 0; i < nf; ++i)
        for (std::size_t k = 0; k < poly[i].size(); ++k)
            edge_cell[{poly[i][k], poly[i][(k + 1) % poly[i].size()]}] = int(i);

    // Doubles: round down, except strictly inside a segment shared with an ordinary leaf,
    // where the segment's certified transitions are used (after checking the labels).
    std::vector<Point2> dbl(G.size());
    for (std::size_t g = 0; g < G.size(); ++g)
        dbl[g] = {E[g].x0, E[g].y0};
    bool consistent = true;
    for (const Piece& p : pieces) {
        const Segment& s = p.s;
        const int other = s.leaf_lo == li ? s.leaf_hi : s.leaf_lo;
        if (other < 0 || leaves[std::size_t(other)].exact)
            continue;
        // Exact points strictly inside the segment, increasing.
        const Rational &c = p.c, &lo = p.lo, &hi = p.hi;
        std::vector<std::pair<Rational, int>> in;
        for (std::size_t g = 0; g < G.size(); ++g) {
            const Rational& fixed = s.fixed_axis == 0 ? G[g].x : G[g].y;
            const Rational& free = s.fixed_axis == 0 ? G[g].y : G[g].x;
            if (fixed == c && lo < free && free < hi)
                in.push_back({free, int(g)});
        }
        std::sort(in.begin(), in.end(),
                  [](const auto& a, const auto& b) { return a.first < b.first; });
        std::vector<int> chain;
        chain.push_back(index_of(p.at(lo)));
        for (const auto& e : in)
            chain.push_back(e.second);
        chain.push_back(index_of(p.at(hi)));
        std::vector<int> labels;
        for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
            auto it = edge_cell.find({chain[k], chain[k + 1]});
            if (it == edge_cell.end())
                it = edge_cell.find({chain[k + 1], chain[k]});
            labels.push_back(it == edge_cell.end() ? -1 : F[std::size_t(it->second)]);
        }
        bool ok = s.certified && labels == s.labels && s.cuts.size() + 2 == chain.size();
        // What the doubles cannot certify (segments.cpp) but the exact cells settle, when
        // this side is one cell b: a field a of the family tied with b on the whole
        // segment (a bisector along it; the envelope's one label may be a), or a piece of
        // a that ends where the cells change exactly at an end of the segment (a, b equal
        // there; the envelope's cut, next to that end, goes into b's polygon so that both
        // leaves share it). Refusing made this leaf a fallback star of its own size, and
        // then its exact neighbours in turn: a saw-tooth of stars up to 2^-5 wide along a
        // bisector on a split line, cells wrong by half of that (pipeline.tied_line_test).
        bool insert_cut = false;
        if (!ok && !s.certified && labels.size() == 1 && labels[0] >= 0 && chain.size() == 2) {
            const int b = labels[0];
            auto tied_at = [&](int a, int g) {
                return a != b && lf.family[std::size_t(a)] == lf.family[std::size_t(b)] &&
                       eval(bisector(lf, a, b), G[std::size_t(g)]).sign() == 0;
            };
            if (s.cuts.empty() && s.labels.size() == 1)
                ok = tied_at(s.labels[0], chain.front()) && tied_at(s.labels[0], chain.back());
            else if (s.cuts.size() == 1 && s.labels.size() == 2 &&
                     ((s.labels[1] == b && tied_at(s.labels[0], chain.front())) ||
                      (s.labels[0] == b && tied_at(s.labels[1], chain.back()))))
                ok = insert_cut = true;
        }
        if (insert_cut) {
            auto it = edge_cell.find({chain[0], chain[1]});
            if (it == edge_cell.end())
                it = edge_cell.find({chain[1], chain[0]});
            std::vector<int>& pc = poly[std::size_t(it->second)];
            const int g = index_of(p.at(Rational::from_double(s.cuts[0])));
            if (std::size_t(g) == dbl.size())
                dbl.push_back(s.fixed_axis == 0 ? Point2{s.c, s.cuts[0]} : Point2{s.cuts[0], s.c});
            for (std::size_t k = 0; k < pc.size(); ++k) {
                const int p0 = pc[k], p1 = pc[(k + 1) % pc.size()];
                if ((p0 == chain[0] && p1 == chain[1]) || (p0 == chain[1] && p1 == chain[0])) {
                    pc.insert(pc.begin() + std::ptrdiff_t(k + 1), g);
                    break;
                }
            }
        }
        if (ok && !insert_cut)
            for (std::size_t k = 0; k < s.cuts.size(); ++k)
                dbl[std::size_t(chain[k + 1])] =
                    s.fixed_axis == 0 ? Point2{s.c, s.cuts[k]} : Point2{s.cuts[k], s.c};
        if (!ok) {
            consistent = false;
            want_exact.push_back(other);
        }
    }
    if (!consistent)
        return false;

    // Polygons.
    for (std::size_t i = 0; i < nf; ++i) {
        if (!full[i])
            continue;
        LabelledPolygon lp;
        lp.site = F[i];
        for (int g : poly[i])
            lp.pts.push_back(dbl[std::size_t(g)]);
        out.polygons.push_back(std::move(lp));
    }
    // Arcs: edges shared by two cells, once; and edges along a side where the cell beyond the
    // side is another field tied with this one on the whole piece (a bisector on a split
    // line), from the leaf below / left of the line, or from this leaf if the leaf beyond is
    // an ordinary one (it draws no such arc).
    auto on_one_side = [&](int a, int b) {
        return (B.sides(G[std::size_t(a)]) & B.sides(G[std::size_t(b)])) != 0;
    };
    for (std::size_t i = 0; i < nf; ++i)
        for (std::size_t k = 0; k < poly[i].size(); ++k) {
            const int a = poly[i][k], b = poly[i][(k + 1) % poly[i].size()];
            if (!on_one_side(a, b)) {
                const auto it = edge_cell.find({b, a});
                if (it == edge_cell.end())
                    return false; // cannot happen for exact cells that tile the box
                const int j = it->second;
                if (F[i] < F[std::size_t(j)])
                    out.arcs.push_back(
                        {{F[i], F[std::size_t(j)]}, {dbl[std::size_t(a)], dbl[std::size_t(b)]}});
                continue;
            }
            const int sides = B.sides(G[std::size_t(a)]) & B.sides(G[std::size_t(b)]);
            const int side = sides & (1 << bottom)  ? bottom
                             : sides & (1 << right) ? right
                             : sides & (1 << top)   ? top
                                                    : left;
            // The segment of this side holding the piece, and the leaf beyond it.
            int beyond = -1;
            QPoint mid{G[std::size_t(a)].x + G[std::size_t(b)].x,
                       G[std::size_t(a)].y + G[std::size_t(b)].y};
            fmpq_div_2exp(mid.x.get(), mid.x.get(), 1);
            fmpq_div_2exp(mid.y.get(), mid.y.get(), 1);
            for (const Piece& p : pieces) {
                if (p.side != side)
                    continue;
                const Rational& free = p.s.fixed_axis == 0 ? mid.y : mid.x;
                if (p.lo < free && free < p.hi)
                    beyond = p.s.leaf_lo == li ? p.s.leaf_hi : p.s.leaf_lo;
            }
            // On the domain's boundary the piece is drawn by this leaf, the only one: a
            // bisector along it (the field beyond, minimal only on the boundary line, has no
            // area in the domain) is a Voronoi edge of positive length in the closed domain.
            const bool draw =
                beyond < 0 || side == right || side == top || !leaves[std::size_t(beyond)].exact;
            if (!draw)
                continue;
            for (std::size_t j = 0; j < nf; ++j) {
                if (j == i || full[j])
                    continue;
                const Line& h = H[i * nf + j];
                if (eval(h, G[std::size_t(a)]).sign() == 0 &&
                    eval(h, G[std::size_t(b)]).sign() == 0) {
                    out.arcs.push_back({{std::min(F[i], F[j]), std::max(F[i], F[j])},
                                        {dbl[std::size_t(a)], dbl[std::size_t(b)]}});
                    break;
                }
            }
        }
    // Incidences: every point on the boundary, and interior points of three or more cells.
    std::vector<std::vector<int>> at(G.size());
    for (std::size_t i = 0; i < nf; ++i)
        for (int g : poly[i])
            at[std::size_t(g)].push_back(F[i]);
    for (std::size_t g = 0; g < G.size(); ++g) {
        auto& s = at[g];
        std::sort(s.begin(), s.end());
        s.erase(std::unique(s.begin(), s.end()), s.end());
        if (s.empty() || (B.sides(G[g]) == 0 && s.size() < 3))
            continue;
        out.incidences.push_back({G[g].x, G[g].y, dbl[g], s});
    }
    return true;
}

} // namespace algvor

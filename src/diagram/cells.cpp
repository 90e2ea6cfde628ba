#include "src/diagram/cells.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <tuple>

namespace algvor {

namespace {

std::uint64_t bits(double d) {
    std::uint64_t u;
    std::memcpy(&u, &d, sizeof u);
    return u << 1 ? u : 0; // -0 and +0 are one point (in integers: no branch on a comparison)
}

struct PointKey {
    std::uint64_t x, y;
    bool operator==(const PointKey& o) const { return x == o.x && y == o.y; }
};
PointKey key(Point2 p) {
    return {bits(p[0]), bits(p[1])};
}
Point2 point(const PointKey& k) {
    double x, y;
    std::memcpy(&x, &k.x, sizeof x);
    std::memcpy(&y, &k.y, sizeof y);
    return {x, y};
}

bool lt(const PointKey& a, const PointKey& b) {
    return a.x != b.x ? a.x < b.x : a.y < b.y;
}

// A point's key and `extra` folded by multiplications by odd constants (Fibonacci hashing),
// the top 64 - shift bits of the last product: they depend on all bits, while the
// coordinates' low bits are mostly 0 (dyadic boxes). With three rounds of a 64-bit mix
// (x ^= x >> 33; x *= c; x ^= x >> 33) per point and a std::unordered_map of the vertices,
// assemble_edges took 10.8M instructions of random point n = 800, with these 8.7M.
std::size_t point_hash(const PointKey& k, std::uint64_t extra, unsigned shift) {
    return std::size_t((((k.x * 0x9e3779b97f4a7c15ULL) ^ k.y) * 0xc2b2ae3d27d4eb4fULL ^ extra) *
                           0x165667b19e3779f9ULL >>
                       shift);
}

bool point_in_ring(Point2 p, const Ring& r) {
    bool in = false;
    for (std::size_t i = 0, j = r.pts.size() - 1; i < r.pts.size(); j = i++) {
        const Point2 &a = r.pts[i], &b = r.pts[j];
        if ((a[1] > p[1]) != (b[1] > p[1]) &&
            p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0])
            in = !in;
    }
    return in;
}

/// The signed area of r (ring_area) and the same about r's first point, in one pass over its
/// points. The second is the cells' `area`: the products of absolute coordinates cancel badly
/// far from the origin (60 points in [1, 1 + 1e-5]^2: the areas summed to the domain's within
/// 8e-8 only); the differences are exact there. (The rings' classification as outer or hole
/// keeps the first.) No fused multiply-adds: the project is compiled with -ffp-contract=off
/// (the top-level CMakeLists.txt), so that the areas, and so the holes and the output, do not depend on
/// the target.
std::pair<double, double> ring_areas(const Ring& r) {
    const Point2* const p = r.pts.data();
    const std::size_t n = r.pts.size();
    if (n == 0)
        return {0, 0};
    const double x0 = p[0][0], y0 = p[0][1];
    double s = 0, s1 = 0;
    for (std::size_t i = 0; i + 1 < n; ++i) {
        s += p[i][0] * p[i + 1][1] - p[i + 1][0] * p[i][1];
        s1 += (p[i][0] - x0) * (p[i + 1][1] - y0) - (p[i + 1][0] - x0) * (p[i][1] - y0);
    }
    return {0.5 * s, 0.5 * s1};
}

} // namespace

double ring_area(const Ring& r) {
    return ring_areas(r).first;
}

void PointRuns::new_block(std::size_t n) {
    const std::size_t cap = std::max(block_points, n);
    blocks_.push_back({std::unique_ptr<Point2[]>(new Point2[cap]), 0, std::uint32_t(cap)});
}

namespace {
// The edge's bits folded by multiplications by odd constants (Fibonacci hashing): the top bits
// of the last product depend on all bits, and the table takes its index from them (the
// coordinates' low bits are mostly 0: dyadic boxes). With four rounds of a 64-bit mix,
// SideEdges::add took 8.4M instructions of random point n = 800, with five products 6.0M.
// hi enters by the sum of its coordinates, unfolded (the last product mixes it into the top
// bits): a side edge is horizontal or vertical, so one site and lo have two such edges at
// most. (Three products, and room made once per polygon: MeshedLeaves::add 18.5M -> 17.3M.)
std::uint64_t slot_hash(int site, const std::uint64_t lo[2], const std::uint64_t hi[2]) {
    return ((lo[0] * 0x9e3779b97f4a7c15ULL ^ lo[1]) * 0xc2b2ae3d27d4eb4fULL ^ (hi[0] + hi[1]) ^
            std::uint32_t(site)) *
           0x165667b19e3779f9ULL;
}
} // namespace

namespace {
std::size_t slot_home(unsigned shift, int site, const std::uint64_t lo[2],
                      const std::uint64_t hi[2]) {
    return std::size_t(slot_hash(site, lo, hi) >> shift);
}
} // namespace

inline MeshedLeaves::SideEdges::Adder::Adder(SideEdges& t, std::size_t more) : t_(t) {
    t.reserve(more);
    slots_ = t.slots_.data();
    mask_ = t.mask_;
    count_ = t.count_;
    shift_ = t.shift_;
}

// (Inline in MeshedLeaves::add, its one caller: the call cost 10 instructions of 75.)
[[gnu::always_inline]] inline void
MeshedLeaves::SideEdges::Adder::add(int site, const std::uint64_t lo[2], const std::uint64_t hi[2],
                                    int dir) {
    Slot* const slots = slots_;
    const std::size_t mask = mask_;
    std::size_t i = slot_home(shift_, site, lo, hi);
    while (true) {
        Slot& s = slots[i];
        if (s.site < 0) {
            s = {{lo[0], lo[1]}, {hi[0], hi[1]}, site, dir};
            ++count_;
            return;
        }
        if (s.site == site && s.lo[0] == lo[0] && s.lo[1] == lo[1] && s.hi[0] == hi[0] &&
            s.hi[1] == hi[1])
            break;
        i = (i + 1) & mask;
    }
    if ((slots[i].net += dir) != 0)
        return;
    // Removal by backward shift: each entry after the hole that may fill it moves up.
    --count_;
    std::size_t hole = i;
    for (std::size_t j = (i + 1) & mask; slots[j].site >= 0; j = (j + 1) & mask) {
        const std::size_t h = slot_home(shift_, slots[j].site, slots[j].lo, slots[j].hi);
        // j may move to the hole when its home is not in (hole, j] cyclically.
        const bool stays = hole <= j ? (hole < h && h <= j) : (hole < h || h <= j);
        if (!stays) {
            slots[hole] = slots[j];
            hole = j;
        }
    }
    slots[hole].site = -1;
}

void MeshedLeaves::SideEdges::reserve(std::size_t more) {
    while (2 * (count_ + more) > mask_ + 1)
        grow();
}

[[gnu::noinline]] void MeshedLeaves::SideEdges::grow() {
    std::vector<Slot> old = std::move(slots_);
    const std::size_t size = std::max<std::size_t>(1024, 2 * old.size());
    slots_.assign(size, Slot{{0, 0}, {0, 0}, -1, 0});
    mask_ = size - 1;
    shift_ = 64 - unsigned(__builtin_ctzll(size));
    count_ = 0;
    for (const Slot& s : old)
        if (s.site >= 0) {
            std::size_t i = slot_home(shift_, s.site, s.lo, s.hi);
            while (slots_[i].site >= 0)
                i = (i + 1) & mask_;
            slots_[i] = s;
            ++count_;
        }
}

std::vector<MeshedLeaves::SideEdges::Slot> MeshedLeaves::SideEdges::take() {
    std::vector<Slot> left;
    for (const Slot& s : slots_)
        if (s.site >= 0)
            left.push_back(s);
    slots_ = std::vector<Slot>();
    count_ = 0;
    mask_ = std::size_t(-1); // (empty: the next reserve() grows it before any add)
    std::sort(left.begin(), left.end(), [](const Slot& x, const Slot& y) {
        return std::tie(x.site, x.lo[0], x.lo[1], x.hi[0], x.hi[1]) <
               std::tie(y.site, y.lo[0], y.lo[1], y.hi[0], y.hi[1]);
    });
    return left;
}

void MeshedLeaves::add(std::size_t leaf, const Box& box, LeafOutput& o) {
    // The side lines of the box inside the domain, x = lo, x = hi, y = lo, y = hi, by their
    // keys' bits; for a side on the domain's boundary a NaN's that no arithmetic makes, so
    // that no point is on it (comparisons of integers, without branches).
    const std::uint64_t none = ~std::uint64_t(0);
    const std::uint64_t x0 = box.lo[0] > domain[0] ? bits(box.lo[0]) : none,
                        x1 = box.hi[0] < domain[1] ? bits(box.hi[0]) : none,
                        y0 = box.lo[1] > domain[2] ? bits(box.lo[1]) : none,
                        y1 = box.hi[1] < domain[3] ? bits(box.hi[1]) : none;
    std::vector<std::uint32_t>& stored = stored_scratch_;
    std::size_t edges = 0; // room in `pending` for all the leaf's edges, made once
    for (const LabelledPolygon& p : o.polygons)
        edges += p.pts.size();
    SideEdges::Adder side(pending, edges);
    for (const LabelledPolygon& p : o.polygons) {
        const std::size_t n = p.pts.size();
        const Point2* const q = p.pts.data();
        // stored[0, m): the edges pts[k] -> pts[k + 1 mod n] that are stored, ascending (a
        // flag per edge and a second pass over all of them for the chains cost 1.6M
        // instructions, random point n = 800).
        if (stored.size() < n)
            stored.resize(n);
        std::uint32_t* const st = stored.data();
        std::size_t m = 0;
        // The edge's ends a -> b, each point's key made once.
        PointKey ka{};
        if (n > 0)
            ka = key(q[0]);
        const PointKey kfirst = ka;
        for (std::size_t k = 0; k < n; ++k) {
            const PointKey kb = k + 1 == n ? kfirst : key(q[k + 1]);
            const PointKey ea = ka;
            ka = kb;
            if (ea == kb) // no edge (assemble_cells skips it)
                continue;
            // Along an inner side line: both ends on one (per edge: the lines of each point
            // cost 0.8M instructions more, random point n = 800).
            if (!(((ea.x == kb.x) & ((ea.x == x0) | (ea.x == x1))) |
                  ((ea.y == kb.y) & ((ea.y == y0) | (ea.y == y1))))) {
                st[m++] = std::uint32_t(k);
                continue;
            }
            const bool forward = lt(ea, kb);
            const PointKey& lo = forward ? ea : kb;
            const PointKey& hi = forward ? kb : ea;
            const std::uint64_t l[2] = {lo.x, lo.y}, h[2] = {hi.x, hi.y};
            side.add(p.site, l, h, forward ? 1 : -1);
        }
        if (m == n) { // all edges stored
            polygons.push_back({p.site, polygon_points.add(p.pts), true});
            continue;
        }
        // The chains of consecutive stored edges, each as the points from its first edge's
        // start to its last edge's end, in the order of their first edges (none where every
        // edge went to `pending` or had no length: a one-field leaf inside the domain, a third
        // of the leaves of random point scenes). A run of edges up to n - 1 continues with the
        // one from edge 0, if any, into one chain, whose points wrap around the polygon's end.
        const bool wraps = m > 0 && st[m - 1] == n - 1 && st[0] == 0;
        std::size_t j = 0, e0 = 0; // e0: one past the last edge of the run from edge 0
        if (wraps) {
            while (j + 1 < m && st[j + 1] == st[j] + 1)
                ++j;
            e0 = st[j] + 1;
            ++j;
        }
        while (j < m) {
            const std::size_t b = st[j];
            while (j + 1 < m && st[j + 1] == st[j] + 1)
                ++j;
            const std::size_t e = std::size_t(st[j]) + 1; // one past the run's last edge
            ++j;
            // Edges b, ..., e - 1: points b, ..., e, the last one pts[0] where e = n (then
            // also edges 0, ..., e0 - 1: points 1, ..., e0).
            const PointRuns::Run r = e < n ? polygon_points.add(q + b, e - b + 1, nullptr, 0)
                                           : polygon_points.add(q + b, n - b, q, e0 + 1);
            polygons.push_back({p.site, r, false});
        }
    }
    for (const ArcPolyline& a : o.arcs)
        arcs.push_back({a.sites, arc_points.add(a.pts)});
    if (o.vertex)
        vertices.emplace_back(leaf, std::move(*o.vertex));
    for (ExactIncidence& e : o.incidences)
        incidences.push_back(std::move(e));
    exact_searches += o.exact_searches;
    o.clear();
}

void MeshedLeaves::finish() {
    for (const SideEdges::Slot& e : pending.take()) {
        const Point2 lo = point({e.lo[0], e.lo[1]}), hi = point({e.hi[0], e.hi[1]});
        const Point2 ab[2] = {e.net > 0 ? lo : hi, e.net > 0 ? hi : lo};
        for (int c = 0; c < std::abs(e.net); ++c)
            polygons.push_back({e.site, polygon_points.add(ab, 2, nullptr, 0), false});
    }
}

namespace {

/// An edge of a cell's polygons, start -> end.
struct DirectedEdge {
    PointKey a, b;
};

/// The tables of ring tracing, reused from site to site.
struct RingScratch {
    std::vector<std::uint32_t> slot; ///< open addressing: edge index + 1, or 0: empty
    std::vector<char> used;
    std::vector<std::uint32_t> order; ///< the cycles' edges, each cycle in turn
    struct Cycle {
        std::uint32_t begin, size, least; ///< in `order`; least: where its least start is
    };
    std::vector<Cycle> cycles;
    // general_rings only
    struct Undirected {
        PointKey lo, hi;
        int net;
    };
    std::vector<Undirected> und;
    std::vector<std::pair<PointKey, PointKey>> edges;
    struct Start {
        PointKey p;
        std::uint32_t b, e; ///< the range of p's out-edges in `edges`; e = 0: an empty slot
    };
    std::vector<Start> starts;
    Ring ring;
};

std::size_t table_size(std::size_t n) { // a power of two, at least 2n and 16
    std::size_t size = 16;
    while (size < 2 * n)
        size *= 2;
    return size;
}

/// The rings of the directed edges `in` of one site when every point starts one edge at most
/// and ends one at most, and every end starts one: the edges are then disjoint cycles, and
/// what general_rings makes of them is each cycle of three edges or more, from its least start
/// point (in the order of lt), the rings in the order of those points (general_rings takes a
/// ring from each edge in (start, end) order not yet on one; one out-edge per point is followed
/// without the angles; a cycle of two edges is one segment there and back, cancelled). Most
/// cells are such; sorting their edges cost half of assemble_cells (random point n = 800).
/// False otherwise (a cell touching itself at a point, edges that cancel, open chains):
/// `rings` is then to be made by general_rings.
bool cycle_rings(const DirectedEdge* in, std::size_t n_in, RingScratch& t, std::vector<Ring>& rings) {
    // (Through raw pointers in locals: the vectors' own pointers were reloaded after each store
    // of a flag, which may alias them.)
    const std::size_t n = n_in, size = table_size(n), mask = size - 1;
    const unsigned shift = 64 - unsigned(__builtin_ctzll(size));
    const DirectedEdge* const edge = in;
    t.slot.assign(size, 0);
    std::uint32_t* const slot = t.slot.data();
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t h = point_hash(edge[i].a, 0, shift);
        for (; slot[h] != 0; h = (h + 1) & mask)
            if (edge[slot[h] - 1].a == edge[i].a)
                return false; // two edges from one point
        slot[h] = std::uint32_t(i + 1);
    }
    auto from = [&](const PointKey& p) -> std::size_t { // the edge that starts at p, or n
        for (std::size_t h = point_hash(p, 0, shift);; h = (h + 1) & mask) {
            const std::uint32_t v = slot[h];
            if (v == 0)
                return n;
            if (edge[v - 1].a == p)
                return v - 1;
        }
    };
    t.used.assign(n, 0);
    char* const used = t.used.data();
    t.order.resize(n);
    std::uint32_t* const order = t.order.data();
    t.cycles.clear();
    std::uint32_t w = 0; // the edges in `order` so far
    for (std::size_t i = 0; i < n; ++i) {
        if (used[i])
            continue;
        const std::uint32_t begin = w;
        std::uint32_t least = w;
        PointKey least_key = edge[i].a;
        for (std::size_t e = i;;) {
            used[e] = 1;
            if (lt(edge[e].a, least_key))
                least = w, least_key = edge[e].a;
            order[w++] = std::uint32_t(e);
            // (Starts are unique here: the edge after e in `in` is the one from e's end if
            // it starts there, as along a chain of a leaf's polygon, found without the table.)
            const std::size_t next =
                e + 1 < n && edge[e + 1].a == edge[e].b ? e + 1 : from(edge[e].b);
            if (next == i)
                break;
            if (next == n || used[next])
                return false; // an open chain, or a point that ends two edges
            e = next;
        }
        if (w - begin >= 3)
            t.cycles.push_back({begin, w - begin, least});
    }
    std::sort(t.cycles.begin(), t.cycles.end(),
              [&](const RingScratch::Cycle& x, const RingScratch::Cycle& y) {
                  return lt(edge[order[x.least]].a, edge[order[y.least]].a);
              });
    for (const RingScratch::Cycle& c : t.cycles) {
        Ring r;
        r.pts.resize(c.size + 1);
        Point2* const p = r.pts.data();
        for (std::uint32_t k = 0; k < c.size; ++k) {
            std::uint32_t at = c.least + k;
            if (at >= c.begin + c.size)
                at -= c.size;
            p[k] = point(edge[order[at]].a);
        }
        p[c.size] = p[0];
        if (p[0] == p[c.size]) // (as general_rings: not for a NaN)
            rings.push_back(std::move(r));
    }
    return true;
}

/// The rings of the directed edges `in` of one site, in any configuration: opposite edges of
/// one segment cancelled, the rest traced.
void general_rings(const DirectedEdge* in, std::size_t n_in, RingScratch& t,
                   std::vector<Ring>& rings) {
    // Each segment, by its end points in key order, with its net count: +1 per edge lo -> hi,
    // -1 per hi -> lo. The segments are found by a table of their ends (sorting the edges by
    // them instead: random anisotropic n = 1000 took 25M more instructions, a sixth of
    // assemble_cells then); `edges`, sorted below, does not depend on their order.
    std::vector<RingScratch::Undirected>& und = t.und;
    std::vector<std::uint32_t>& und_slot = t.slot;
    const std::size_t und_size = table_size(n_in);
    const unsigned und_shift = 64 - unsigned(__builtin_ctzll(und_size));
    und.clear();
    und_slot.assign(und_size, 0);
    for (std::size_t i = 0; i < n_in; ++i) {
        const DirectedEdge& d = in[i];
        const bool forward = lt(d.a, d.b);
        const PointKey& lo = forward ? d.a : d.b;
        const PointKey& hi = forward ? d.b : d.a;
        std::size_t h = point_hash(lo, hi.x * 0xd6e8feb86659fd93ULL ^ hi.y, und_shift);
        while (und_slot[h] != 0 &&
               !(und[und_slot[h] - 1].lo == lo && und[und_slot[h] - 1].hi == hi))
            h = (h + 1) & (und_size - 1);
        if (und_slot[h] == 0) {
            und.push_back({lo, hi, 0});
            und_slot[h] = std::uint32_t(und.size());
        }
        und[und_slot[h] - 1].net += forward ? 1 : -1;
    }
    std::vector<std::pair<PointKey, PointKey>>& edges = t.edges;
    edges.clear();
    for (const RingScratch::Undirected& u : und)
        for (int c = 0; c < std::abs(u.net); ++c)
            edges.push_back(u.net > 0 ? std::pair{u.lo, u.hi} : std::pair{u.hi, u.lo});
    if (edges.empty())
        return;
    // Out-edges per start point, in a deterministic order: contiguous once sorted.
    std::sort(edges.begin(), edges.end(), [&](const auto& x, const auto& y) {
        if (!(x.first == y.first))
            return lt(x.first, y.first);
        return lt(x.second, y.second);
    });
    // Their ranges by start point, in an open-addressing table (a binary search at each
    // step of the rings instead: random anisotropic n = 1000 took 17M more instructions).
    std::vector<RingScratch::Start>& starts = t.starts;
    const std::size_t size = table_size(edges.size());
    const unsigned shift = 64 - unsigned(__builtin_ctzll(size));
    starts.assign(size, RingScratch::Start{{0, 0}, 0, 0});
    for (std::size_t b = 0; b < edges.size();) {
        std::size_t e = b + 1;
        while (e < edges.size() && edges[e].first == edges[b].first)
            ++e;
        std::size_t h = point_hash(edges[b].first, 0, shift);
        while (starts[h].e != 0)
            h = (h + 1) & (size - 1);
        starts[h] = {edges[b].first, std::uint32_t(b), std::uint32_t(e)};
        b = e;
    }
    auto out_edges = [&](const PointKey& p) {
        for (std::size_t h = point_hash(p, 0, shift);; h = (h + 1) & (size - 1)) {
            const RingScratch::Start& st = starts[h];
            if (st.e == 0 || st.p == p)
                return std::pair<std::size_t, std::size_t>{st.b, st.e};
        }
    };
    std::vector<char>& used = t.used;
    used.assign(edges.size(), 0);
    for (std::size_t e0 = 0; e0 < edges.size(); ++e0) {
        if (used[e0])
            continue;
        Ring& r = t.ring; // (scratch: the ring is copied out at its exact size)
        r.pts.clear();
        std::size_t e = e0;
        r.pts.push_back(point(edges[e].first));
        while (true) {
            used[e] = true;
            const PointKey to = edges[e].second;
            const Point2 pt = point(to);
            r.pts.push_back(pt);
            if (to == edges[e0].first)
                break;
            // Several ways on (a cell touching itself at a point): the first clockwise
            // from the way back, which keeps each ring simple. (One way on, the usual
            // case, is taken without the angles.)
            const auto [cb, ce] = out_edges(to);
            std::size_t unused = 0, only = edges.size();
            for (std::size_t cand = cb; cand < ce && unused < 2; ++cand)
                if (!used[cand])
                    ++unused, only = cand;
            if (unused == 1) {
                e = only;
                continue;
            }
            const Point2 from = point(edges[e].first);
            const double back = std::atan2(from[1] - pt[1], from[0] - pt[0]);
            std::size_t best = edges.size();
            double best_turn = 0;
            for (std::size_t cand = cb; cand < ce; ++cand) {
                if (used[cand])
                    continue;
                const Point2 q = point(edges[cand].second);
                double turn = back - std::atan2(q[1] - pt[1], q[0] - pt[0]);
                while (turn <= 0)
                    turn += 2 * M_PI;
                while (turn > 2 * M_PI)
                    turn -= 2 * M_PI;
                if (best == edges.size() || turn < best_turn)
                    best = cand, best_turn = turn;
            }
            if (best == edges.size())
                break; // open chain: inconsistent input, keep what closes
            e = best;
        }
        if (r.pts.size() >= 4 && r.pts.front() == r.pts.back())
            rings.push_back(r);
    }
}

} // namespace

std::vector<Cell> assemble_cells(const MeshedLeaves& leaves, std::size_t sites, AssemblyPath path) {
    // The polygons of each site (a counting sort by site), so that each cell is assembled
    // from its own edges: a few hundred, sorted, instead of one hash table over all edges of
    // the diagram (whose nodes were a tenth of the run time).
    std::vector<std::size_t> first(sites + 1, 0);
    std::vector<std::size_t> points(sites, 0); // each site's points: room for its edges
    leaves.polygons.for_each([&](const MeshedLeaves::Polygon& poly) {
        ++first[std::size_t(poly.site) + 1];
        points[std::size_t(poly.site)] += poly.pts.count;
    });
    for (std::size_t s = 0; s < sites; ++s)
        first[s + 1] += first[s];
    // The edges of one site at a time, written in place (push_back's checks of the room cost
    // 0.3M instructions, random point n = 800).
    std::unique_ptr<DirectedEdge[]> site_edges(
        new DirectedEdge[points.empty() ? 0 : *std::max_element(points.begin(), points.end())]);
    std::vector<const MeshedLeaves::Polygon*> by_site(first[sites]);
    {
        std::vector<std::size_t> next(first.begin(), first.end() - 1);
        leaves.polygons.for_each([&](const MeshedLeaves::Polygon& poly) {
            by_site[next[std::size_t(poly.site)]++] = &poly;
        });
    }
    RingScratch scratch;
    std::vector<Ring> rings, outers, holes;
    std::vector<double> outer_area, outer_area_about_first;
    std::vector<Cell> cells(sites);
    for (std::size_t s = 0; s < sites; ++s) {
        cells[s].site = int(s);
        // The directed edges of the site's polygons, those of no length left out.
        DirectedEdge* const edge = site_edges.get();
        std::size_t edges = 0;
        for (std::size_t k = first[s]; k < first[s + 1]; ++k) {
            const MeshedLeaves::Polygon& poly = *by_site[k];
            const Point2* pts = leaves.polygon_points.data(poly.pts);
            const std::size_t n = poly.pts.count;
            if (n < 2)
                continue; // no edge (an empty polygon of a leaf is stored whole)
            const PointKey kfirst = key(pts[0]);
            PointKey ka = kfirst;
            for (std::size_t i = 1; i < n; ++i) {
                const PointKey kb = key(pts[i]);
                if (!(ka == kb)) // (equal keys: one point, -0 and +0 too)
                    edge[edges++] = {ka, kb};
                ka = kb;
            }
            if (poly.closed && !(ka == kfirst))
                edge[edges++] = {ka, kfirst};
        }
        rings.clear();
        if (edges == 0)
            continue;
        if (path == AssemblyPath::general || !cycle_rings(edge, edges, scratch, rings)) {
            rings.clear();
            general_rings(edge, edges, scratch, rings);
        }
        // Outer rings and holes.
        outers.clear();
        holes.clear();
        outer_area.clear();
        outer_area_about_first.clear();
        for (Ring& r : rings) {
            const auto [a, a1] = ring_areas(r);
            if (a > 0) {
                outers.push_back(std::move(r));
                outer_area.push_back(a);
                outer_area_about_first.push_back(a1);
            } else {
                holes.push_back(std::move(r));
            }
        }
        std::vector<Polygon> polys(outers.size());
        for (std::size_t i = 0; i < outers.size(); ++i)
            polys[i].outer = std::move(outers[i]);
        for (Ring& h : holes) {
            // A test point just inside the hole's first edge on its right (the hole's outside,
            // which is the cell).
            const Point2 a = h.pts[0], b = h.pts[1];
            const Point2 m{0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])};
            std::size_t best = polys.size();
            double best_area = INFINITY;
            for (std::size_t i = 0; i < polys.size(); ++i) {
                const double A = outer_area[i]; // ring_areas(polys[i].outer).first
                if (A < best_area && point_in_ring(m, polys[i].outer))
                    best = i, best_area = A;
            }
            if (best < polys.size())
                polys[best].holes.push_back(std::move(h));
        }
        double area = 0;
        for (std::size_t i = 0; i < polys.size(); ++i) {
            area += outer_area_about_first[i]; // ring_areas(polys[i].outer).second
            for (const Ring& h : polys[i].holes)
                area += ring_areas(h).second;
        }
        cells[s].polygons = std::move(polys);
        cells[s].area = area;
    }
    return cells;
}

namespace {
// A stored arc's points, read like the vector they were.
struct PointSpan {
    const Point2* p;
    std::size_t n;
    std::size_t size() const { return n; }
    const Point2& operator[](std::size_t i) const { return p[i]; }
    const Point2& front() const { return p[0]; }
    const Point2& back() const { return p[n - 1]; }
    const Point2* begin() const { return p; }
    const Point2* end() const { return p + n; }
    std::reverse_iterator<const Point2*> rbegin() const {
        return std::reverse_iterator<const Point2*>(p + n);
    }
    std::reverse_iterator<const Point2*> rend() const {
        return std::reverse_iterator<const Point2*>(p);
    }
};
} // namespace

std::vector<Edge> assemble_edges(const MeshedLeaves& leaves, const std::vector<Vertex>& vertices,
                                 AssemblyPath path, const std::vector<int>* to_out,
                                 bool* in_output_order) {
    if (in_output_order)
        *in_output_order = false;
    // Each arc with its pair's key and its ends' keys, made once (made again at each use in
    // the hashing below, they and the accessors to the ends were a third of this function,
    // random point n = 800).
    struct A {
        std::uint64_t pair;
        PointKey end[2]; ///< of pts.front(), pts.back()
        std::array<int, 2> sites;
        PointSpan pts;
    };
    std::vector<A> arcs;
    arcs.reserve(leaves.arcs.size());
    leaves.arcs.for_each([&](const MeshedLeaves::Arc& a) {
        const PointSpan sp{leaves.arc_points.data(a.pts), a.pts.count};
        if (sp.size() >= 2 && sp.front() != sp.back())
            arcs.push_back({pair_key(a.sites), {key(sp.front()), key(sp.back())}, a.sites, sp});
    });
    // The same arc twice (a fallback star whose boundary holds one point as two nodes, both
    // taken as transitions) is one piece of bisector: kept once, so that the pieces meeting at
    // its ends still chain into one edge. Found by hashing (pair, size, the two ends in either
    // order: equal arcs have equal ones) in arc order, the first of equal arcs kept: what a
    // stable sort of them did (1.9% of random point n = 10^4).
    {
        auto forward = [](const A& a) { return a.pts.front() < a.pts.back(); };
        auto at = [&](const A& a, bool f, std::size_t k) {
            return f ? a.pts[k] : a.pts[a.pts.size() - 1 - k];
        };
        // Folded by multiplications as point_hash: the table takes the top bits.
        auto end_hash = [](const PointKey& k) {
            return (k.x * 0x9e3779b97f4a7c15ULL ^ k.y) * 0xc2b2ae3d27d4eb4fULL;
        };
        auto hash = [&](const A& a) {
            return ((end_hash(a.end[0]) + end_hash(a.end[1])) ^ a.pair * 0xd6e8feb86659fd93ULL ^
                    a.pts.size()) *
                   0x165667b19e3779f9ULL;
        };
        auto equal = [&](const A& x, const A& y) {
            if (x.pair != y.pair || x.pts.size() != y.pts.size())
                return false;
            const bool fx = forward(x), fy = forward(y);
            for (std::size_t k = 0; k < x.pts.size(); ++k)
                if (at(x, fx, k) != at(y, fy, k))
                    return false;
            return true;
        };
        std::size_t size = 16;
        while (size < 2 * arcs.size())
            size *= 2;
        const unsigned shift = 64 - unsigned(__builtin_ctzll(size));
        std::vector<std::uint32_t> slot(size, 0); // arc index + 1, or 0: empty
        std::size_t w = 0;
        for (std::size_t i = 0; i < arcs.size(); ++i) {
            std::size_t h = std::size_t(hash(arcs[i]) >> shift);
            bool twice = false;
            for (; slot[h] != 0; h = (h + 1) & (size - 1))
                if (equal(arcs[slot[h] - 1], arcs[i])) {
                    twice = true;
                    break;
                }
            if (twice)
                continue;
            // Kept: stored at its new place (the table's entries stay valid, w <= i; where no
            // arc went before it, that is its place: not copied onto itself).
            slot[h] = std::uint32_t(w + 1);
            if (w != i)
                arcs[w] = arcs[i];
            ++w;
        }
        arcs.resize(w);
    }
    // The vertices' points: a set by open addressing (std::unordered_map's lookups were a
    // sixth of this function). The empty slot holds a NaN's bits that no arithmetic makes.
    std::size_t vertex_size = 16;
    while (vertex_size < 2 * vertices.size())
        vertex_size *= 2;
    const unsigned vertex_shift = 64 - unsigned(__builtin_ctzll(vertex_size));
    const PointKey no_point{~std::uint64_t(0), ~std::uint64_t(0)};
    std::vector<PointKey> vertex_keys(vertex_size, no_point);
    // The slot of k: its own, or the empty one where it goes.
    auto vertex_slot = [&](const PointKey& k) -> PointKey& {
        for (std::size_t h = point_hash(k, 0, vertex_shift);; h = (h + 1) & (vertex_size - 1))
            if (vertex_keys[h] == no_point || vertex_keys[h] == k)
                return vertex_keys[h];
    };
    for (const Vertex& v : vertices)
        vertex_slot(key(v.p)) = key(v.p);
    auto is_vertex = [&](Point2 p) {
        const PointKey k = key(p);
        return vertex_slot(k) == k;
    };
    // End points per (pair, point): an open-addressing table (linear probing, at most two
    // thirds full) of the ends, each with the first two arcs that end there, in arc order, and
    // whether more do (a tree map of vectors cost a third of the assembly's time and two heap
    // blocks per end; a sorted array of them, searched by binary search, a sixth). A slot
    // names its end by the first arc there and which end of it: 8 bytes.
    struct End {
        std::uint32_t first = 0;  ///< 2 (first arc) + (1: its back end) + 1; 0: empty slot
        std::uint32_t second = 0; ///< the second arc + 1; 0: none; UINT32_MAX: three or more
    };
    // Room for the two ends of every arc at two thirds full; most ends are shared by two arcs,
    // so it is about a third full (random point n = 10^5: 4 slots an arc instead of 3 made
    // the table 67 MB, not 34 MB, at the run's peak; n = 800: the same instructions within 2K).
    std::size_t end_size = 16;
    while (end_size < 3 * arcs.size())
        end_size *= 2;
    const unsigned end_shift = 64 - unsigned(__builtin_ctzll(end_size));
    std::vector<End> ends(end_size);
    // The slot of the end p of an arc of `sites`: its own, or the empty one where it goes.
    auto end_slot = [&](std::uint64_t pair, const PointKey& k) -> End& {
        std::size_t h = point_hash(k, pair, end_shift);
        for (;; h = (h + 1) & (end_size - 1)) {
            End& e = ends[h];
            if (e.first == 0)
                return e;
            const A& a = arcs[(e.first - 1) >> 1];
            if (a.pair == pair && a.end[(e.first - 1) & 1] == k)
                return e;
        }
    };
    // end_of[2 i + back]: the slot of arc i's front (back = 0) or back end, kept for the chaining
    // below (found again there, those lookups were a tenth of this function).
    std::vector<std::uint32_t> end_of(2 * arcs.size());
    for (std::size_t i = 0; i < arcs.size(); ++i) {
        auto note = [&](std::uint32_t back) { // (one call per end: no loop over a list of them)
            End& e = end_slot(arcs[i].pair, arcs[i].end[back]);
            end_of[2 * i + back] = std::uint32_t(&e - ends.data());
            if (e.first == 0)
                e.first = std::uint32_t(2 * i + back + 1);
            else if (e.second == 0)
                e.second = std::uint32_t(i + 1);
            else
                e.second = UINT32_MAX;
        };
        note(0);
        note(1);
    }
    std::vector<char> used(arcs.size(), 0); // (std::vector<bool>'s bit access: 0.4M more)
    std::vector<Edge> out;
    // The unused arc of the same pair that continues at the end p of an arc, whose slot is
    // `slot`, if exactly one does and p is not a vertex (edges end at vertices).
    auto other_at = [&](std::uint32_t slot, Point2 p) -> long {
        const End& e = ends[slot];
        if (e.second == 0 || e.second == UINT32_MAX || is_vertex(p))
            return -1;
        const std::size_t v0 = (e.first - 1) >> 1, v1 = e.second - 1;
        if (!used[v0] && used[v1])
            return long(v0);
        if (!used[v1] && used[v0])
            return long(v1);
        return -1;
    };
    std::vector<std::pair<std::size_t, bool>> ahead, behind; // (arc, backward in the edge)
    for (std::size_t i0 = 0; i0 < arcs.size(); ++i0) {
        if (used[i0])
            continue;
        used[i0] = true;
        // Extend forward from the last point, then backward from the first: the arcs met
        // (and whether each is read backward) first, then the points, into a vector of the
        // exact size (growing it as the arcs came was most of the assembly's allocations).
        ahead.clear();
        behind.clear();
        std::size_t count = arcs[i0].pts.size();
        std::uint32_t slot = end_of[2 * i0 + 1];
        for (Point2 p = arcs[i0].pts.back();;) {
            const long j = other_at(slot, p);
            if (j < 0)
                break;
            used[std::size_t(j)] = true;
            const PointSpan& q = arcs[std::size_t(j)].pts;
            const bool reversed = !(q.front() == p);
            ahead.push_back({std::size_t(j), reversed});
            count += q.size() - 1;
            p = reversed ? q.front() : q.back();
            slot = end_of[2 * std::size_t(j) + !reversed];
        }
        slot = end_of[2 * i0];
        for (Point2 first = arcs[i0].pts.front();;) {
            const long j = other_at(slot, first);
            if (j < 0)
                break;
            used[std::size_t(j)] = true;
            const PointSpan& q = arcs[std::size_t(j)].pts;
            const bool reversed = !(q.back() == first);
            behind.push_back({std::size_t(j), reversed});
            count += q.size() - 1;
            first = reversed ? q.back() : q.front();
            slot = end_of[2 * std::size_t(j) + reversed];
        }
        // The points written in place (vector::insert of each piece, as its inlining fell,
        // cost up to 0.5M instructions more, random point n = 800).
        std::vector<Point2> pts(count);
        Point2* to = pts.data();
        auto forward = [&](const Point2* b, const Point2* e) {
            while (b != e)
                *to++ = *b++;
        };
        auto backward = [&](const Point2* b, const Point2* e) { // e - 1 down to b
            while (e != b)
                *to++ = *--e;
        };
        // The pieces behind, farthest first, each without its point nearer to i0.
        for (auto it = behind.rbegin(); it != behind.rend(); ++it) {
            const PointSpan& q = arcs[it->first].pts;
            if (it->second)
                backward(q.begin() + 1, q.end());
            else
                forward(q.begin(), q.end() - 1);
        }
        forward(arcs[i0].pts.begin(), arcs[i0].pts.end());
        for (const auto& [j, reversed] : ahead) {
            const PointSpan& q = arcs[j].pts;
            if (reversed)
                backward(q.begin(), q.end() - 1);
            else
                forward(q.begin() + 1, q.end());
        }
        out.push_back({arcs[i0].sites, std::move(pts)});
    }
    // Sorted by (pair, first point), as std::sort with that comparison did: records of those,
    // sorted, then the edges moved into their order (sorting the edges themselves, their pair
    // keys made again at each comparison and the vectors moved at each step: 0.13M
    // instructions more, random point n = 800). Where no two edges compare equivalent the
    // sorted order is the one order of them, whatever the sort: then a counting sort by the
    // pair's first site, the records made in their place, and a sort of each site's few
    // edges (std::sort's records: 0.9M instructions, random point n = 800; a counting pass by
    // each site of the pair instead: 32 bytes an edge of scratch more, for as many
    // instructions). Equivalent ones, or a NaN (no strict weak order), go to std::sort,
    // whose order of equivalent records is its own.
    // With `to_out` the counting sort takes the pairs as the output labels them: where no two
    // edges compare equivalent (the same pair, the same first point: under either labels,
    // which map pairs one to one), that order is the one that compute_diagram's stable sort
    // by the output's labels gives, whatever order it starts from, and that sort is skipped
    // (*in_output_order; 0.84M instructions, random point n = 800). Otherwise the edges are
    // sorted by std::sort by the labels they have, as without `to_out`, and that sort decides
    // the order of equivalent ones as before.
    struct Order {
        std::uint64_t key;
        Point2 front;
        std::size_t index;
    };
    auto less = [](const Order& a, const Order& b) {
        // (key, front) as std::tuple's: no NaN's are equal, none is less
        return a.key != b.key ? a.key < b.key
                              : a.front[0] < b.front[0] ||
                                    (a.front[0] == b.front[0] && a.front[1] < b.front[1]);
    };
    constexpr std::size_t insertion_sort_max = 16;
    const std::size_t m = out.size();
    std::vector<Order> order(m);
    // The pair that the counting sort reads: the output's (to_out), sites ascending.
    auto sort_sites = [&](const Edge& e) -> std::array<int, 2> {
        if (!to_out)
            return e.sites;
        const int a = (*to_out)[std::size_t(e.sites[0])], b = (*to_out)[std::size_t(e.sites[1])];
        return {std::min(a, b), std::max(a, b)};
    };
    std::size_t site_end = 0; // one past the greatest first site of an edge
    bool nan = false;
    for (const Edge& e : out) {
        const Point2& f = e.pts.front();
        site_end = std::max(site_end, std::size_t(std::uint32_t(sort_sites(e)[0])) + 1);
        nan |= std::isnan(f[0]) || std::isnan(f[1]);
    }
    bool sorted_once = path == AssemblyPath::fast && !nan && site_end <= 4 * m + 1024;
    if (sorted_once) {
        std::vector<std::uint32_t> next(site_end + 1, 0); // where the next edge of a site goes
        for (const Edge& e : out)
            ++next[std::size_t(std::uint32_t(sort_sites(e)[0])) + 1];
        for (std::size_t k = 1; k < next.size(); ++k)
            next[k] += next[k - 1];
        for (std::size_t i = 0; i < m; ++i) {
            const std::array<int, 2> ps = sort_sites(out[i]);
            order[next[std::size_t(std::uint32_t(ps[0]))]++] = {pair_key(ps), out[i].pts.front(),
                                                                i};
        }
        // Each site's edges, b to e: by insertion, or by std::sort above a few (insertion is
        // quadratic in their count: a site of many neighbours, a weighted one).
        for (std::size_t b = 0; b < m && sorted_once;) {
            const std::uint64_t site = order[b].key >> 32;
            std::size_t e = b + 1;
            while (e < m && order[e].key >> 32 == site)
                ++e;
            if (e - b <= insertion_sort_max) {
                for (std::size_t i = b + 1; i < e; ++i)
                    for (std::size_t j = i; j > b && less(order[j], order[j - 1]); --j)
                        std::swap(order[j], order[j - 1]);
            } else {
                std::sort(order.begin() + std::ptrdiff_t(b), order.begin() + std::ptrdiff_t(e),
                          less);
            }
            for (std::size_t i = b + 1; i < e; ++i)
                if (!less(order[i - 1], order[i]))
                    sorted_once = false; // equivalent to the one before
            b = e;
        }
    }
    if (!sorted_once) {
        for (std::size_t i = 0; i < m; ++i)
            order[i] = {pair_key(out[i].sites), out[i].pts.front(), i};
        std::sort(order.begin(), order.end(), less);
    } else if (in_output_order) {
        *in_output_order = to_out != nullptr;
    }
    // The edges moved into their order, the records gone first (beside the edges, both
    // vectors of them and the chaining's tables: 32 bytes an edge more at the peak, random
    // point n = 10^5; moving the edges in place, one cycle of the permutation at a time,
    // cost 28 instructions an edge).
    std::vector<std::uint32_t> index(m);
    for (std::size_t i = 0; i < m; ++i)
        index[i] = std::uint32_t(order[i].index);
    order = std::vector<Order>();
    std::vector<Edge> sorted(m);
    for (std::size_t i = 0; i < m; ++i)
        sorted[i] = std::move(out[index[i]]);
    return sorted;
}

} // namespace algvor

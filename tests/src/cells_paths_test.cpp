// assemble_cells and assemble_edges (src/diagram/cells.hpp) on their fast path and on the
// general one (AssemblyPath::general) give the same cells and edges, bit for bit: each
// cell's rings by cycle_rings or general_rings, the edges' order by the counting sort or
// std::sort. The leaves' output is made from real diagrams, cut the way leaves cut it
// (polygons into chains, bisectors into arcs, in any order, some arcs twice), and from hard
// cases: a pair or a site with many edges, edges that compare equivalent, rings that touch,
// segments there and back.
#include "src/diagram/cells.hpp"
#include "src/diagram/compute.hpp"
#include "src/scene/random.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

using namespace algvor;

namespace {

bool same(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

bool same(const std::vector<Point2>& a, const std::vector<Point2>& b) {
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!same(a[i][0], b[i][0]) || !same(a[i][1], b[i][1]))
            return false;
    return true;
}

bool same(const Cell& a, const Cell& b) {
    if (a.site != b.site || !same(a.area, b.area) || a.polygons.size() != b.polygons.size())
        return false;
    for (std::size_t i = 0; i < a.polygons.size(); ++i) {
        const Polygon &p = a.polygons[i], &q = b.polygons[i];
        if (!same(p.outer.pts, q.outer.pts) || p.holes.size() != q.holes.size())
            return false;
        for (std::size_t h = 0; h < p.holes.size(); ++h)
            if (!same(p.holes[h].pts, q.holes[h].pts))
                return false;
    }
    return true;
}

/// The leaves' output, gathered before it goes into a MeshedLeaves in a shuffled order.
struct Pieces {
    struct Chain {
        int site;
        std::vector<Point2> pts;
        bool closed;
    };
    std::vector<Chain> polygons;
    std::vector<ArcPolyline> arcs;

    MeshedLeaves store(std::mt19937_64& rng) {
        std::shuffle(polygons.begin(), polygons.end(), rng);
        std::shuffle(arcs.begin(), arcs.end(), rng);
        MeshedLeaves m;
        for (const Chain& c : polygons)
            m.polygons.push_back({c.site, m.polygon_points.add(c.pts), c.closed});
        for (const ArcPolyline& a : arcs)
            m.arcs.push_back({a.sites, m.arc_points.add(a.pts)});
        return m;
    }
};

std::size_t draw(std::mt19937_64& rng, std::size_t n) { // uniform in [0, n)
    return std::size_t(rng() % n);
}

/// A ring's points (without the closing one) as the leaves give them: the whole ring from
/// some point, or chains of it from cut to cut.
void add_ring(Pieces& out, int site, const Ring& r, std::mt19937_64& rng) {
    std::vector<Point2> pts(r.pts.begin(), r.pts.end() - 1);
    if (pts.size() < 3)
        return;
    std::rotate(pts.begin(), pts.begin() + std::ptrdiff_t(draw(rng, pts.size())), pts.end());
    if (rng() % 3 == 0) {
        out.polygons.push_back({site, pts, true});
        return;
    }
    pts.push_back(pts[0]);
    for (std::size_t b = 0; b + 1 < pts.size();) {
        const std::size_t e = std::min(pts.size() - 1, b + 1 + draw(rng, 4));
        out.polygons.push_back(
            {site, {pts.begin() + std::ptrdiff_t(b), pts.begin() + std::ptrdiff_t(e) + 1}, false});
        b = e;
    }
}

/// An edge's polyline as arcs: cut at some of its points, each piece maybe reversed, some
/// given twice (a fallback star's arc met as two transitions).
void add_edge(Pieces& out, const Edge& e, std::mt19937_64& rng) {
    for (std::size_t b = 0; b + 1 < e.pts.size();) {
        const std::size_t end = std::min(e.pts.size() - 1, b + 1 + draw(rng, 3));
        ArcPolyline a;
        a.sites = e.sites;
        a.pts.assign(e.pts.begin() + std::ptrdiff_t(b), e.pts.begin() + std::ptrdiff_t(end) + 1);
        if (rng() % 2)
            std::reverse(a.pts.begin(), a.pts.end());
        out.arcs.push_back(a);
        if (rng() % 10 == 0)
            out.arcs.push_back(a);
        b = end;
    }
}

void check_paths(const MeshedLeaves& m, std::size_t sites, const std::vector<Vertex>& vertices) {
    const std::vector<Cell> fast = assemble_cells(m, sites, AssemblyPath::fast);
    const std::vector<Cell> general = assemble_cells(m, sites, AssemblyPath::general);
    REQUIRE(fast.size() == general.size());
    for (std::size_t s = 0; s < fast.size(); ++s) {
        INFO("site " << s);
        CHECK(same(fast[s], general[s]));
    }
    const std::vector<Edge> ef = assemble_edges(m, vertices, AssemblyPath::fast);
    const std::vector<Edge> eg = assemble_edges(m, vertices, AssemblyPath::general);
    REQUIRE(ef.size() == eg.size());
    for (std::size_t i = 0; i < ef.size(); ++i) {
        INFO("edge " << i << " of sites " << ef[i].sites[0] << ", " << ef[i].sites[1]);
        CHECK(ef[i].sites == eg[i].sites);
        CHECK(same(ef[i].pts, eg[i].pts));
    }
}

Point2 uniform_point(std::mt19937_64& rng) { // on a grid of [-2, 2]^2, dyadic as leaves' are
    return {double(std::int64_t(draw(rng, 4096)) - 2048) / 1024,
            double(std::int64_t(draw(rng, 4096)) - 2048) / 1024};
}

} // namespace

TEST_CASE("the fast and general paths give the same cells and edges on random diagrams",
          "[cells]") {
    struct Case {
        const char* type;
        long n;
    };
    for (const Case c : {Case{"point", 120}, Case{"power", 60}, Case{"anisotropic", 40},
                         Case{"mixed", 30}, Case{"moebius", 30}, Case{"circle", 12}})
        for (std::uint64_t seed : {1u, 2u}) {
            INFO(c.type << " n = " << c.n << " seed " << seed);
            const Scene scene = parse_scene(random_scene_json(c.type, c.n, seed, {-2, 2, -2, 2}));
            const Diagram d = compute_diagram(scene, DiagramOptions{});
            std::mt19937_64 rng(seed);
            Pieces p;
            for (const Cell& cell : d.cells)
                for (const Polygon& poly : cell.polygons) {
                    add_ring(p, cell.site, poly.outer, rng);
                    for (const Ring& h : poly.holes)
                        add_ring(p, cell.site, h, rng);
                }
            for (const Edge& e : d.edges)
                add_edge(p, e, rng);
            // Segments there and back inside some cells (a cycle of two edges: no ring).
            for (int k = 0; k < 5; ++k) {
                const int site = int(draw(rng, d.cells.size()));
                const Point2 a = uniform_point(rng), b = uniform_point(rng);
                p.polygons.push_back({site, {a, b}, false});
                p.polygons.push_back({site, {b, a}, false});
            }
            const MeshedLeaves m = p.store(rng);
            check_paths(m, d.cells.size(), d.vertices);
        }
}

TEST_CASE("the fast and general paths agree on many edges of one pair or one site, and on "
          "equivalent edges",
          "[cells]") {
    std::mt19937_64 rng(20261225);
    Pieces p;
    // Pair (0, 1): 40 short arcs apart (40 edges of one pair: the fast path sorts site 0's
    // edges by std::sort); some share their first point's x.
    for (int k = 0; k < 40; ++k) {
        const double x = double(k % 7) / 8, y = double(k) / 16;
        p.arcs.push_back({{0, 1}, {{x, y}, {x + 1.0 / 64, y + 1.0 / 128}}});
    }
    // Site 2 with pairs (2, 3), ..., (2, 12): a few edges each, fewer than 17 for the site.
    for (int s = 3; s <= 12; ++s)
        for (int k = 0; k < 1 + s % 3; ++k) {
            const Point2 a = uniform_point(rng);
            p.arcs.push_back({{2, s}, {a, {a[0] + 1.0 / 256, a[1]}}});
        }
    // Pair (13, 14): three arcs from one point that is not a vertex (three ends there: none
    // chained), so three edges with the same pair and first point: equivalent.
    for (int k = 0; k < 3; ++k)
        p.arcs.push_back({{13, 14}, {{0.5, 0.5}, {0.5 + k / 8.0, 0.75}}});
    // Cells: site 0 a square with a square hole, site 1 two squares touching at a corner,
    // site 2 two disjoint triangles given backwards, site 3 a segment there and back alone.
    auto square = [](double x, double y, double s) {
        return std::vector<Point2>{{x, y}, {x + s, y}, {x + s, y + s}, {x, y + s}};
    };
    p.polygons.push_back({0, square(-1, -1, 1), true});
    {
        std::vector<Point2> hole = square(-0.75, -0.75, 0.25);
        std::reverse(hole.begin(), hole.end());
        p.polygons.push_back({0, hole, true});
    }
    p.polygons.push_back({1, square(0, 0, 0.5), true});
    p.polygons.push_back({1, square(0.5, 0.5, 0.5), true});
    p.polygons.push_back({2, {{1, 1}, {1, 1.5}, {1.5, 1}}, true});
    p.polygons.push_back({2, {{-1, 1}, {-1, 1.5}, {-0.5, 1}}, true});
    p.polygons.push_back({3, {{0.25, -0.5}, {0.5, -0.5}}, false});
    p.polygons.push_back({3, {{0.5, -0.5}, {0.25, -0.5}}, false});
    for (int round = 0; round < 4; ++round) { // several orders of the same input
        INFO("round " << round);
        const MeshedLeaves m = p.store(rng);
        check_paths(m, 15, {});
    }
}

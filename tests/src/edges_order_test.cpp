// assemble_edges (src/diagram/cells.hpp) with the output's labels (`to_out`): where it says the
// edges are in the output's order (in_output_order), they are, bit for bit, what the edges
// sorted by their own labels, relabelled and stable-sorted by the output's (as
// compute_diagram does without it) are; where it does not say so, that sort gives the same
// edges as before. Real diagrams (cut into leaf arcs as the leaves cut them, in shuffled
// orders) under random permutations of the sites, and edges that compare equivalent.
#include "src/diagram/cells.hpp"
#include "src/diagram/compute.hpp"
#include "src/scene/random.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

using namespace algvor;

namespace {

bool same(const std::vector<Point2>& a, const std::vector<Point2>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Point2)) == 0);
}

MeshedLeaves store(std::vector<ArcPolyline> arcs, std::mt19937_64& rng) {
    std::shuffle(arcs.begin(), arcs.end(), rng);
    MeshedLeaves m;
    for (const ArcPolyline& a : arcs)
        m.arcs.push_back({a.sites, m.arc_points.add(a.pts)});
    return m;
}

/// An edge's polyline as arcs, cut at some of its points, each piece maybe reversed.
void add_edge(std::vector<ArcPolyline>& out, const Edge& e, std::mt19937_64& rng) {
    for (std::size_t b = 0; b + 1 < e.pts.size();) {
        const std::size_t end = std::min(e.pts.size() - 1, b + 1 + std::size_t(rng() % 3));
        ArcPolyline a;
        a.sites = e.sites;
        a.pts.assign(e.pts.begin() + std::ptrdiff_t(b), e.pts.begin() + std::ptrdiff_t(end) + 1);
        if (rng() % 2)
            std::reverse(a.pts.begin(), a.pts.end());
        out.push_back(a);
        b = end;
    }
}

/// compute_diagram's relabelling of the edges and, unless they are in order, its sort.
void relabel_and_sort(std::vector<Edge>& edges, const std::vector<int>& to_out, bool sort) {
    for (Edge& e : edges) {
        e.sites = {to_out[std::size_t(e.sites[0])], to_out[std::size_t(e.sites[1])]};
        if (e.sites[0] > e.sites[1])
            std::swap(e.sites[0], e.sites[1]);
    }
    if (sort)
        std::stable_sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
            const std::uint64_t ka = pair_key(a.sites), kb = pair_key(b.sites);
            if (ka != kb)
                return ka < kb;
            return a.pts.front() < b.pts.front();
        });
}

/// Both ways on m under to_out; returns in_output_order.
bool check_orders(const MeshedLeaves& m, const std::vector<Vertex>& vertices,
                  const std::vector<int>& to_out) {
    bool in_order = true;
    std::vector<Edge> a = assemble_edges(m, vertices, AssemblyPath::fast, &to_out, &in_order);
    relabel_and_sort(a, to_out, !in_order);
    bool unused = true;
    std::vector<Edge> b = assemble_edges(m, vertices, AssemblyPath::fast, nullptr, &unused);
    CHECK_FALSE(unused); // (without to_out, never)
    relabel_and_sort(b, to_out, true);
    REQUIRE(a.size() == b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        INFO("edge " << i << " of sites " << b[i].sites[0] << ", " << b[i].sites[1]);
        CHECK(a[i].sites == b[i].sites);
        CHECK(same(a[i].pts, b[i].pts));
    }
    return in_order;
}

std::vector<int> permutation(std::size_t n, std::mt19937_64& rng) {
    std::vector<int> p(n);
    std::iota(p.begin(), p.end(), 0);
    std::shuffle(p.begin(), p.end(), rng);
    return p;
}

} // namespace

TEST_CASE("edges sorted by the output's labels are those sorted again after relabelling",
          "[cells]") {
    for (const char* type : {"point", "power", "anisotropic", "mixed"})
        for (std::uint64_t seed : {1u, 2u}) {
            INFO(type << " seed " << seed);
            const Scene scene = parse_scene(random_scene_json(type, 60, seed, {-2, 2, -2, 2}));
            const Diagram d = compute_diagram(scene, DiagramOptions{});
            std::mt19937_64 rng(seed);
            std::vector<ArcPolyline> arcs;
            for (const Edge& e : d.edges)
                add_edge(arcs, e, rng);
            for (int round = 0; round < 3; ++round) {
                const MeshedLeaves m = store(arcs, rng);
                // No two edges of a real diagram here are equivalent: the output's order.
                CHECK(check_orders(m, d.vertices, permutation(d.cells.size(), rng)));
            }
        }
}

TEST_CASE("equivalent edges keep the order that sorting by their own labels gives them",
          "[cells]") {
    std::mt19937_64 rng(20261225);
    std::vector<ArcPolyline> arcs;
    for (int s = 1; s < 12; ++s) // pairs (0, s) and (s, s + 1), apart
        for (int k = 0; k < 3; ++k) {
            const Point2 a{double(s) / 4, double(k) / 4 - double(s) / 64};
            arcs.push_back({{0, s}, {a, {a[0] + 1.0 / 64, a[1] + 1.0 / 128}}});
            arcs.push_back({{s, s + 1}, {{a[0], a[1] + 1.0 / 32}, {a[0], a[1] + 3.0 / 64}}});
        }
    // Pair (5, 9): three arcs from one point that is not a vertex (three ends there: none
    // chained), so three edges with the same pair and first point.
    for (int k = 0; k < 3; ++k)
        arcs.push_back({{5, 9}, {{-0.5, -0.5}, {-0.5 + k / 8.0, -0.25}}});
    for (int round = 0; round < 4; ++round) {
        INFO("round " << round);
        CHECK_FALSE(check_orders(store(arcs, rng), {}, permutation(13, rng)));
    }
    // One of the three left: no two equivalent, the output's order.
    arcs.resize(arcs.size() - 2);
    for (int round = 0; round < 4; ++round) {
        INFO("round " << round << ", one arc of (5, 9)");
        CHECK(check_orders(store(arcs, rng), {}, permutation(13, rng)));
    }
}

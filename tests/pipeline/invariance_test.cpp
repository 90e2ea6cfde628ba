// Invariants of the computation: permuting the sites permutes the cells and the edges;
// computing a scene twice gives the same Diagram bit for bit (and byte-identical GeoJSON
// apart from the timings); identical sites give their cell to the lower index.
#include "pipeline_support.hpp"

#if ALGVOR_TEST_GEOJSON
#include "src/io/geojson.hpp"
#endif

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace pipeline;
using algvor::Edge;
using algvor::Vertex;

namespace {

// The scene's JSON with its sites in the order perm (new site k = old site perm[k]), one site
// a line as random_scene_json writes them.
std::string permuted_scene(const std::string& json, const std::vector<int>& perm) {
    std::vector<std::string> lines;
    std::istringstream in(json);
    std::string line, head, tail;
    bool in_sites = false;
    while (std::getline(in, line)) {
        if (!in_sites) {
            head += line + "\n";
            if (line.find("\"sites\"") != std::string::npos)
                in_sites = true;
            continue;
        }
        if (line.find("\"type\"") == std::string::npos) {
            tail += line + "\n";
            continue;
        }
        if (!line.empty() && line.back() == ',')
            line.pop_back();
        lines.push_back(line);
    }
    std::string out = head;
    for (std::size_t k = 0; k < perm.size(); ++k)
        out += lines[std::size_t(perm[k])] + (k + 1 < perm.size() ? ",\n" : "\n");
    return out + tail;
}

// The text before the first site, and the sites, one a line as random_scene_json writes
// them (without their commas).
std::pair<std::string, std::vector<std::string>> split_sites(const std::string& json) {
    std::string head;
    std::vector<std::string> lines;
    std::istringstream in(json);
    std::string line;
    while (std::getline(in, line))
        if (line.find("\"type\"") != std::string::npos) {
            if (line.back() == ',')
                line.pop_back();
            lines.push_back(line);
        } else if (lines.empty()) {
            head += line + "\n";
        }
    return {head, lines};
}

std::vector<Point2> sorted_points(const Cell& c) {
    std::vector<Point2> pts;
    for (const Polygon& p : c.polygons) {
        // Leave out the closing point: where a ring starts is not part of its shape.
        pts.insert(pts.end(), p.outer.pts.begin(), p.outer.pts.end() - 1);
        for (const Ring& h : p.holes)
            pts.insert(pts.end(), h.pts.begin(), h.pts.end() - 1);
    }
    std::sort(pts.begin(), pts.end());
    return pts;
}

// Edges as (sites, sorted points), sorted: a canonical multiset.
using EdgeKey = std::pair<std::array<int, 2>, std::vector<Point2>>;
std::vector<EdgeKey> edge_keys(const Diagram& d, const std::vector<int>& to_old) {
    std::vector<EdgeKey> keys;
    for (const Edge& e : d.edges) {
        std::array<int, 2> s{to_old[std::size_t(e.sites[0])], to_old[std::size_t(e.sites[1])]};
        if (s[0] > s[1])
            std::swap(s[0], s[1]);
        std::vector<Point2> pts = e.pts;
        std::sort(pts.begin(), pts.end());
        keys.emplace_back(s, std::move(pts));
    }
    std::sort(keys.begin(), keys.end());
    return keys;
}

using VertexKey = std::pair<Point2, std::vector<int>>;
std::vector<VertexKey> vertex_keys(const Diagram& d, const std::vector<int>& to_old) {
    std::vector<VertexKey> keys;
    for (const Vertex& v : d.vertices) {
        std::vector<int> s;
        for (int i : v.sites)
            s.push_back(to_old[std::size_t(i)]);
        std::sort(s.begin(), s.end());
        keys.emplace_back(v.p, std::move(s));
    }
    std::sort(keys.begin(), keys.end());
    return keys;
}

// Hausdorff-type distance of two sorted point sets: the largest distance from a point of
// one to the nearest point of the other (brute force; the sets are a cell's vertices).
double point_set_distance(const std::vector<Point2>& a, const std::vector<Point2>& b) {
    auto one_way = [](const std::vector<Point2>& x, const std::vector<Point2>& y) {
        double worst = 0;
        for (const Point2& p : x) {
            double best = INFINITY;
            for (const Point2& q : y)
                best = std::min(best, std::hypot(p[0] - q[0], p[1] - q[1]));
            worst = std::max(worst, best);
        }
        return worst;
    };
    if (a.empty() || b.empty())
        return a.empty() && b.empty() ? 0 : INFINITY;
    return std::max(one_way(a, b), one_way(b, a));
}

// Bit-for-bit comparison of two diagrams, timings left out. Returns the first difference.
std::string diagram_difference(const Diagram& a, const Diagram& b) {
    auto pt_same = [](Point2 p, Point2 q) {
        return same_bits(p[0], q[0]) && same_bits(p[1], q[1]);
    };
    auto ring_same = [&](const Ring& r, const Ring& s) {
        if (r.pts.size() != s.pts.size())
            return false;
        for (std::size_t k = 0; k < r.pts.size(); ++k)
            if (!pt_same(r.pts[k], s.pts[k]))
                return false;
        return true;
    };
    for (int k = 0; k < 4; ++k)
        if (!same_bits(a.domain[std::size_t(k)], b.domain[std::size_t(k)]))
            return "domain";
    if (!same_bits(a.eps, b.eps) || !same_bits(a.max_box, b.max_box))
        return "eps or max_box";
    if (a.cells.size() != b.cells.size())
        return "number of cells";
    for (std::size_t i = 0; i < a.cells.size(); ++i) {
        const Cell &x = a.cells[i], &y = b.cells[i];
        const std::string at = "cell " + std::to_string(i);
        if (x.site != y.site || !same_bits(x.area, y.area) ||
            x.polygons.size() != y.polygons.size())
            return at;
        for (std::size_t k = 0; k < x.polygons.size(); ++k) {
            if (!ring_same(x.polygons[k].outer, y.polygons[k].outer))
                return at + " outer ring";
            if (x.polygons[k].holes.size() != y.polygons[k].holes.size())
                return at + " holes";
            for (std::size_t h = 0; h < x.polygons[k].holes.size(); ++h)
                if (!ring_same(x.polygons[k].holes[h], y.polygons[k].holes[h]))
                    return at + " hole";
        }
    }
    if (a.edges.size() != b.edges.size())
        return "number of edges";
    for (std::size_t i = 0; i < a.edges.size(); ++i) {
        if (a.edges[i].sites != b.edges[i].sites)
            return "edge " + std::to_string(i) + " sites";
        if (!ring_same(Ring{a.edges[i].pts}, Ring{b.edges[i].pts}))
            return "edge " + std::to_string(i);
    }
    if (a.vertices.size() != b.vertices.size())
        return "number of vertices";
    for (std::size_t i = 0; i < a.vertices.size(); ++i)
        if (!pt_same(a.vertices[i].p, b.vertices[i].p) ||
            a.vertices[i].sites != b.vertices[i].sites ||
            a.vertices[i].certificate != b.vertices[i].certificate)
            return "vertex " + std::to_string(i);
    const algvor::Stats &s = a.stats, &t = b.stats;
    if (s.boxes != t.boxes || s.leaves != t.leaves || s.graph_boxes != t.graph_boxes ||
        s.max_depth != t.max_depth || s.escalations_ball != t.escalations_ball ||
        s.escalations_exact != t.escalations_exact || s.unresolved != t.unresolved)
        return "stats";
    return "";
}

struct PermutedRuns {
    std::string scene;
    std::vector<int> perm; ///< new site k = old site perm[k]
    Diagram d0, d1;        ///< original and permuted
};

// A random permutation (shuffled with seed + 17), or the reversal.
PermutedRuns permuted_runs(const char* type, long n, std::uint64_t seed, bool reverse = false) {
    PermutedRuns r;
    std::ostringstream name;
    name << "random_scene_json(\"" << type << "\", " << n << ", " << seed << ", {-2, 2, -2, 2})"
         << (reverse ? " reversed" : "");
    r.scene = name.str();
    const std::string json = algvor::random_scene_json(type, n, seed, {-2, 2, -2, 2});
    r.perm.resize(static_cast<std::size_t>(n));
    std::iota(r.perm.begin(), r.perm.end(), 0);
    std::mt19937_64 rng(seed + 17);
    if (reverse)
        std::reverse(r.perm.begin(), r.perm.end());
    else
        std::shuffle(r.perm.begin(), r.perm.end(), rng);
    const Scene s0 = algvor::parse_scene(json);
    const Scene s1 = algvor::parse_scene(permuted_scene(json, r.perm));
    REQUIRE(s1.sites.size() == s0.sites.size());
    for (std::size_t k = 0; k < r.perm.size(); ++k)
        REQUIRE(s1.sites[k].field == s0.sites[std::size_t(r.perm[k])].field);
    r.d0 = algvor::compute_diagram(s0, {});
    r.d1 = algvor::compute_diagram(s1, {});
    return r;
}

// The diagram d with site k renamed to_old[k] (a permutation), listed as compute.hpp says
// a diagram is: cells in site order, sites ascending within edges and vertices, edges by
// sites then first point, vertices by point then sites (ties in d's order).
Diagram relabelled(Diagram d, const std::vector<int>& to_old) {
    std::vector<Cell> cells(d.cells.size());
    for (std::size_t k = 0; k < d.cells.size(); ++k) {
        const std::size_t i = std::size_t(to_old[k]);
        cells[i] = d.cells[k];
        cells[i].site = int(i);
    }
    d.cells = cells;
    for (Edge& e : d.edges) {
        e.sites = {to_old[std::size_t(e.sites[0])], to_old[std::size_t(e.sites[1])]};
        std::sort(e.sites.begin(), e.sites.end());
    }
    for (Vertex& v : d.vertices) {
        for (int& i : v.sites)
            i = to_old[std::size_t(i)];
        std::sort(v.sites.begin(), v.sites.end());
    }
    std::stable_sort(d.edges.begin(), d.edges.end(), [](const Edge& a, const Edge& b) {
        return a.sites != b.sites ? a.sites < b.sites : a.pts.front() < b.pts.front();
    });
    std::stable_sort(d.vertices.begin(), d.vertices.end(), [](const Vertex& a, const Vertex& b) {
        return a.p != b.p ? a.p < b.p : a.sites < b.sites;
    });
    return d;
}

#if ALGVOR_TEST_GEOJSON
// The GeoJSON text up to the timings (its last numbers).
std::string geojson_without_times(const Diagram& d) {
    const std::string t = algvor::to_geojson(d);
    const std::size_t at = t.rfind("\"time_s\"");
    REQUIRE(at != std::string::npos);
    return t.substr(0, at);
}
#endif

std::vector<std::array<Point2, 2>> boundary_segments(const Cell& c) {
    std::vector<std::array<Point2, 2>> segs;
    auto ring = [&](const Ring& r) {
        for (std::size_t k = 0; k + 1 < r.pts.size(); ++k)
            segs.push_back({r.pts[k], r.pts[k + 1]});
    };
    for (const Polygon& p : c.polygons) {
        ring(p.outer);
        for (const Ring& h : p.holes)
            ring(h);
    }
    return segs;
}

// Largest distance from a boundary vertex of one cell to the boundary of the other, both ways.
double boundary_distance(const Cell& a, const Cell& b) {
    const auto sa = boundary_segments(a), sb = boundary_segments(b);
    if (sa.empty() || sb.empty())
        return sa.empty() && sb.empty() ? 0 : INFINITY;
    auto one_way = [](const std::vector<std::array<Point2, 2>>& x,
                      const std::vector<std::array<Point2, 2>>& y) {
        double worst = 0;
        for (const auto& s : x) {
            double best = INFINITY;
            for (const auto& t : y)
                best = std::min(best, segment_distance(s[0], t[0], t[1]));
            worst = std::max(worst, best);
        }
        return worst;
    };
    return std::max(one_way(sa, sb), one_way(sb, sa));
}

double perimeter(const Cell& c) {
    double l = 0;
    for (const auto& s : boundary_segments(c))
        l += std::hypot(s[1][0] - s[0][0], s[1][1] - s[0][1]);
    return l;
}

std::set<std::array<int, 2>> adjacent_pairs(const Diagram& d, const std::vector<int>& to_old) {
    std::set<std::array<int, 2>> out;
    for (const Edge& e : d.edges) {
        std::array<int, 2> s{to_old[std::size_t(e.sites[0])], to_old[std::size_t(e.sites[1])]};
        if (s[0] > s[1])
            std::swap(s[0], s[1]);
        out.insert(s);
    }
    return out;
}

std::vector<int> identity_map(std::size_t n) {
    std::vector<int> id(n);
    std::iota(id.begin(), id.end(), 0);
    return id;
}

} // namespace

TEST_CASE("permuting the sites permutes the topology, and the cells within the precision",
          "[pipeline][invariance]") {
    for (const char* type : {"point", "anisotropic", "moebius", "mixed"}) {
        DYNAMIC_SECTION(type) {
            const PermutedRuns r =
                permuted_runs(type, 40, test_seed(std::hash<std::string>{}(type)));
            INFO("scene: " << r.scene);
            const Diagram &d0 = r.d0, &d1 = r.d1;
            const auto id = identity_map(r.perm.size());
            // The certified topology does not depend on the order.
            CHECK(adjacent_pairs(d1, r.perm) == adjacent_pairs(d0, id));
            std::vector<VertexKey> v0 = vertex_keys(d0, id), v1 = vertex_keys(d1, r.perm);
            REQUIRE(v0.size() == v1.size());
            std::multiset<std::vector<int>> sites0, sites1;
            for (std::size_t k = 0; k < v0.size(); ++k) {
                sites0.insert(v0[k].second);
                sites1.insert(v1[k].second);
            }
            CHECK(sites0 == sites1);
            // Geometry: each cell's boundary within 2 eps of the other's (both are within eps of
            // the true one), areas within 2 eps times the perimeter.
            for (std::size_t k = 0; k < r.perm.size(); ++k) {
                const Cell& c1 = d1.cells[k];
                const Cell& c0 = d0.cells[std::size_t(r.perm[k])];
                INFO("new site " << k << " = old site " << r.perm[k]);
                CHECK(c1.polygons.size() == c0.polygons.size());
                CHECK(boundary_distance(c0, c1) <= 2 * d0.eps);
                CHECK(std::fabs(c1.area - c0.area) <= 2 * d0.eps * perimeter(c0) + 1e-12);
            }
        }
    }
}

namespace {

// The strong form: the permuted scene's diagram, relabelled, is the original's bit for bit
// (cells, edges, vertices, statistics; the GeoJSON byte for byte apart from the timings).
// It failed before compute_diagram computed in a canonical order of the sites: Voronoi
// vertices moved by an ulp with the order of their sites, and the subdivision itself
// depended on it (random_scene_json("moebius", 40, 2857242014938681421, {-2, 2, -2, 2})
// reversed: 4041 boxes against 4033). The weak checks of the test above come first, as
// messages that say more than a bit difference.
void check_strong_invariance(const PermutedRuns& r) {
    INFO("scene: " << r.scene);
    const auto id = identity_map(r.perm.size());
    int exact_mismatch = 0, area_mismatch = 0;
    double worst = 0, worst_area = 0;
    for (std::size_t k = 0; k < r.perm.size(); ++k) {
        const Cell& c1 = r.d1.cells[k];
        const Cell& c0 = r.d0.cells[std::size_t(r.perm[k])];
        const auto p0 = sorted_points(c0), p1 = sorted_points(c1);
        if (p0 != p1) {
            ++exact_mismatch;
            worst = std::max(worst, point_set_distance(p0, p1));
        }
        if (!same_bits(c1.area, c0.area))
            ++area_mismatch;
        worst_area = std::max(worst_area, std::fabs(c1.area - c0.area));
    }
    INFO(exact_mismatch << " cells differ as point sets (largest distance " << worst << "), "
                        << area_mismatch << " in area (largest " << worst_area << "); boxes "
                        << r.d0.stats.boxes << " and " << r.d1.stats.boxes);
    CHECK(exact_mismatch == 0);
    CHECK(area_mismatch == 0);
    CHECK((edge_keys(r.d1, r.perm) == edge_keys(r.d0, id)));
    CHECK((vertex_keys(r.d1, r.perm) == vertex_keys(r.d0, id)));
    const Diagram back = relabelled(r.d1, r.perm);
    CHECK(diagram_difference(back, r.d0) == "");
#if ALGVOR_TEST_GEOJSON
    CHECK(geojson_without_times(back) == geojson_without_times(r.d0));
#endif
}

} // namespace

TEST_CASE("permuting the sites permutes the cells bit for bit", "[pipeline][invariance]") {
    for (const char* type : {"point", "anisotropic", "moebius", "mixed"}) {
        DYNAMIC_SECTION(type) {
            check_strong_invariance(
                permuted_runs(type, 40, test_seed(std::hash<std::string>{}(type))));
        }
    }
}

TEST_CASE("permuting the sites permutes the cells bit for bit: more types and seeds",
          "[pipeline][invariance]") {
    for (const char* type : {"lp4", "power", "circle", "point", "mixed"}) {
        DYNAMIC_SECTION(type) {
            check_strong_invariance(
                permuted_runs(type, 40, test_seed(std::hash<std::string>{}(type) + 2)));
        }
    }
    SECTION("ellipse") { // 3 sites: each diagram takes a few seconds
        check_strong_invariance(
            permuted_runs("ellipse", 3, test_seed(std::hash<std::string>{}("ellipse") + 2)));
    }
    SECTION("the reversed moebius scene that showed the defect") {
        check_strong_invariance(permuted_runs("moebius", 40, 2857242014938681421ULL, true));
    }
}

TEST_CASE("the same scene twice gives the same diagram bit for bit", "[pipeline][invariance]") {
    for (const char* type : {"point", "lp4", "power", "mixed"}) {
        DYNAMIC_SECTION(type) {
            const std::uint64_t seed = test_seed(std::hash<std::string>{}(type) + 1);
            INFO("scene: random_scene_json(\"" << type << "\", 60, " << seed
                                               << ", {-2, 2, -2, 2})");
            const Scene s =
                algvor::parse_scene(algvor::random_scene_json(type, 60, seed, {-2, 2, -2, 2}));
            for (bool paper : {false, true}) {
                INFO("paper " << paper);
                algvor::DiagramOptions o;
                o.paper = paper;
                const Diagram a = algvor::compute_diagram(s, o);
                const Diagram b = algvor::compute_diagram(s, o);
                CHECK(diagram_difference(a, b) == "");
                o.threads = 2; // accepted, and must not change anything
                const Diagram c = algvor::compute_diagram(s, o);
                CHECK(diagram_difference(a, c) == "");
#if ALGVOR_TEST_GEOJSON
                // Byte-identical apart from the three values of time_s (the text's last numbers).
                auto without_times = [](std::string t) {
                    const std::size_t at = t.rfind("\"time_s\"");
                    REQUIRE(at != std::string::npos);
                    return t.substr(0, at);
                };
                CHECK(without_times(algvor::to_geojson(a)) == without_times(algvor::to_geojson(b)));
                CHECK(without_times(algvor::to_geojson(a)) == without_times(algvor::to_geojson(c)));
#endif
            }
        }
    }
}

TEST_CASE("identical sites: the lower index owns the cell", "[pipeline][invariance][duplicates]") {
    const std::uint64_t seed = test_seed(99);
    INFO("scene: random_scene_json(\"mixed\", 16, " << seed << ", {-2, 2, -2, 2}) + duplicates");
    std::string json = algvor::random_scene_json("mixed", 16, seed, {-2, 2, -2, 2});
    // Copy sites 3 and 9 to the end (sites 16 and 17), and site 16 again (18), and one site
    // written differently but with the same exact field (19 = 0 as a polynomial).
    const std::vector<std::string> lines = split_sites(json).second;
    const Scene base = algvor::parse_scene(json);
    REQUIRE(base.duplicates.empty());
    json.erase(json.rfind(']'));
    json += ",\n" + lines[3] + ",\n" + lines[9] + ",\n" + lines[3] + ",\n" +
            R"({"type": "polynomial", "f": ")" + base.sites[1].field.str() + "\"}\n ]}";
    INFO(json);
    const Scene s = algvor::parse_scene(json);
    REQUIRE(s.sites.size() == 20);
    const std::set<std::pair<int, int>> dups(s.duplicates.begin(), s.duplicates.end());
    CHECK(dups == std::set<std::pair<int, int>>{{16, 3}, {17, 9}, {18, 3}, {19, 1}});
    const Diagram d = algvor::compute_diagram(s, {});
    check_diagram_against_fields(s, d, 20000, seed + 5);
    for (int k : {16, 17, 18, 19}) {
        INFO("duplicate site " << k);
        CHECK(d.cells[std::size_t(k)].polygons.empty());
        CHECK(d.cells[std::size_t(k)].area == 0);
    }
    for (const Edge& e : d.edges)
        for (int i : e.sites)
            CHECK(i < 16);
    for (const Vertex& v : d.vertices)
        for (int i : v.sites)
            CHECK(i < 16);
    // The owners keep the cells they have without their copies.
    const Diagram d0 = algvor::compute_diagram(base, {});
    for (std::size_t k = 0; k < 16; ++k) {
        INFO("site " << k);
        CHECK(std::fabs(d.cells[k].area - d0.cells[k].area) <= 1e-12);
    }
    std::vector<int> identity(20);
    std::iota(identity.begin(), identity.end(), 0);
    CHECK((edge_keys(d, identity) == edge_keys(d0, identity)));
}

TEST_CASE("a scene of two identical sites", "[pipeline][invariance][duplicates]") {
    const Scene s = algvor::parse_scene(R"({"domain": [-1, 1, -1, 1], "sites": [
        {"type": "point", "p": [0.25, 0.5]},
        {"type": "point", "p": [0.25, 0.5]}]})");
    const Diagram d = algvor::compute_diagram(s, {});
    REQUIRE(d.cells.size() == 2);
    CHECK(d.cells[0].area == Approx(4.0).epsilon(1e-12));
    CHECK(d.cells[0].polygons.size() == 1);
    CHECK(d.cells[1].polygons.empty());
    CHECK(d.edges.empty());
    CHECK(d.vertices.empty());
}

TEST_CASE("identical sites permuted: the lowest index still owns the cell, nothing else moves",
          "[pipeline][invariance][duplicates]") {
    const std::uint64_t seed = test_seed(98);
    INFO("scene: random_scene_json(\"mixed\", 16, " << seed << ", {-2, 2, -2, 2}) + copies");
    const std::string json = algvor::random_scene_json("mixed", 16, seed, {-2, 2, -2, 2});
    auto [head, lines] = split_sites(json);
    REQUIRE(lines.size() == 16);
    const Scene base = algvor::parse_scene(json);
    // Sites 16, 17, 18 copy 3, 9, 3; 19 is site 1 written as a polynomial.
    lines.push_back(lines[3]);
    lines.push_back(lines[9]);
    lines.push_back(lines[3]);
    lines.push_back(R"({"type": "polynomial", "f": ")" + base.sites[1].field.str() + "\"}");
    const std::vector<std::vector<int>> groups{{1, 19}, {3, 16, 18}, {9, 17}};
    auto scene_of = [&](const std::vector<int>& perm) { // new site k = old site perm[k]
        std::string t = head;
        for (std::size_t k = 0; k < perm.size(); ++k)
            t += lines[std::size_t(perm[k])] + (k + 1 < perm.size() ? ",\n" : "\n ]}\n");
        return algvor::parse_scene(t);
    };
    const std::vector<int> id = identity_map(20);
    const Scene s0 = scene_of(id);
    const Diagram d0 = algvor::compute_diagram(s0, {});
    std::vector<std::vector<int>> perms{std::vector<int>(id.rbegin(), id.rend())};
    for (int t = 0; t < 2; ++t) {
        perms.push_back(id);
        std::mt19937_64 rng(seed + std::uint64_t(t));
        std::shuffle(perms.back().begin(), perms.back().end(), rng);
    }
    for (const std::vector<int>& perm : perms) {
        std::ostringstream p;
        for (int i : perm)
            p << i << " ";
        INFO("new site k = old site perm[k], perm = " << p.str());
        const Scene s1 = scene_of(perm);
        std::vector<int> at(20); // old site -> new site
        for (int k = 0; k < 20; ++k)
            at[std::size_t(perm[std::size_t(k)])] = k;
        // Independent of the pipeline: in each group the lowest new index owns the cell, and
        // the others are its duplicates; the owner's cell is the one the lowest old index had.
        std::set<std::pair<int, int>> want;
        std::vector<int> to_old = perm;
        for (const std::vector<int>& g : groups) {
            std::vector<int> news;
            for (int i : g)
                news.push_back(at[std::size_t(i)]);
            std::sort(news.begin(), news.end());
            for (std::size_t j = 1; j < news.size(); ++j)
                want.insert({news[j], news[0]});
            to_old[std::size_t(news[0])] = g[0];
            for (std::size_t j = 1; j < news.size(); ++j)
                to_old[std::size_t(news[j])] = g[j];
        }
        CHECK(std::set<std::pair<int, int>>(s1.duplicates.begin(), s1.duplicates.end()) == want);
        const Diagram d1 = algvor::compute_diagram(s1, {});
        for (const auto& [dup, owner] : want) {
            INFO("duplicate " << dup << " of " << owner);
            CHECK(d1.cells[std::size_t(dup)].polygons.empty());
            CHECK(d1.cells[std::size_t(owner)].area ==
                  d0.cells[std::size_t(to_old[std::size_t(owner)])].area);
        }
        const Diagram back = relabelled(d1, to_old);
        CHECK(diagram_difference(back, d0) == "");
#if ALGVOR_TEST_GEOJSON
        CHECK(geojson_without_times(back) == geojson_without_times(d0));
#endif
    }
}

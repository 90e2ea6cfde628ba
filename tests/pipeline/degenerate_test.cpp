// Degenerate and near-degenerate diagrams against exact answers (the certification ladder's
// exact rung for linear bisectors, src/mesh/degenerate.hpp).
//
// - Grids of `point` sites (every unit square's four corners cocircular; bisectors and
//   vertices on the split lines of the midpoint subdivision) against CGAL's exact Delaunay
//   triangulation, with the Voronoi vertices that coincide exactly (equal EPECK
//   circumcentres) merged into one vertex with the union of their sites: the same vertex
//   site sets, the same edges (dual segments of positive clipped length), every vertex within
//   eps, every cell's area exact, the cells tiling the domain, sampled against the exact
//   argmin of the fields.
// - The same grid perturbed by multiples of 2^-30 and 2^-40 (exact doubles): only three-site
//   vertices, certificates interval or ball, CGAL's topology.
// - Twelve integer points on the circle of radius 25: one vertex with all twelve sites.
// - Exact rational sites ("10/3") that are degenerate only exactly (point, power,
//   anisotropic sites of one M, Moebius sites of one v: four fields meeting at the
//   non-dyadic point (1/3, 1/7)).
// - Four l_4 sites symmetric about a rational point (curved bisectors): one exact vertex of
//   four, proved at the point of least denominators of a fallback leaf (mesh/faces.hpp);
//   moved by 2^-30, none.
// - Curved bisectors meeting at an irrational point (mirror-symmetric pairs of l_4,
//   anisotropic sites of different M, polynomial fields; and one symmetric about x = 0, whose
//   point only the y-route settles): one exact vertex of four at the root of the univariate
//   equation written out by hand below, no unresolved vertex; moved by 2^-30, no exact one.
//   Polynomial fields meeting at (+-sqrt 2, 0) on a split line: each vertex once.
// - l_6 and l_8 mirror pairs (exact vertex at the root computed in rationals), the l_8 one
//   moved by 2^-30 (no exact vertex, in seconds), and an x <-> -x mirror whose point lies
//   on the split line x = 0 (one vertex from the leaves on both sides).
// - On random scenes most decisions stay at the double level.
#include "pipeline_support.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace pipeline;

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, Tds>;

struct MergedOracle {
    std::map<std::vector<int>, Point2> vertices; ///< site set of each distinct vertex inside
    std::set<std::array<int, 2>> edges;          ///< pairs whose clipped dual has length > 0
};

MergedOracle oracle(const std::vector<Point2>& pts, const std::array<double, 4>& dom) {
    std::vector<std::pair<K::Point_2, int>> in;
    for (std::size_t i = 0; i < pts.size(); ++i)
        in.emplace_back(K::Point_2(pts[i][0], pts[i][1]), int(i));
    const Delaunay dt(in.begin(), in.end());
    REQUIRE(dt.number_of_vertices() == pts.size());
    MergedOracle o;
    std::map<K::Point_2, std::set<int>> at;
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
        const K::Point_2 c = dt.dual(f);
        if (!(c.x() > dom[0] && c.x() < dom[1] && c.y() > dom[2] && c.y() < dom[3]))
            continue;
        for (int k = 0; k < 3; ++k)
            at[c].insert(f->vertex(k)->info());
    }
    for (const auto& [c, s] : at)
        o.vertices[std::vector<int>(s.begin(), s.end())] = {CGAL::to_double(c.x()),
                                                            CGAL::to_double(c.y())};
    const K::Iso_rectangle_2 box(K::Point_2(dom[0], dom[2]), K::Point_2(dom[1], dom[3]));
    for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
        const int a = e->first->vertex(Delaunay::cw(e->second))->info();
        const int b = e->first->vertex(Delaunay::ccw(e->second))->info();
        const CGAL::Object dual = dt.dual(*e);
        K::Segment_2 seg;
        K::Ray_2 ray;
        K::Line_2 line;
        bool positive = false;
        auto take = [&](const auto& r) {
            if (!r)
                return;
            if (const K::Segment_2* s = boost::get<K::Segment_2>(&*r))
                positive = s->source() != s->target();
        };
        if (CGAL::assign(seg, dual)) {
            // The dual of a diagonal of four cocircular points is a point: no edge (and
            // CGAL's segment-box intersection divides by its zero length).
            if (seg.source() != seg.target())
                take(CGAL::intersection(seg, box));
        } else if (CGAL::assign(ray, dual))
            take(CGAL::intersection(ray, box));
        else if (CGAL::assign(line, dual))
            take(CGAL::intersection(line, box));
        if (positive)
            o.edges.insert({std::min(a, b), std::max(a, b)});
    }
    return o;
}

std::string point_scene(const std::vector<Point2>& pts, const std::array<double, 4>& dom,
                        double eps, double max_box) {
    std::ostringstream j;
    j.precision(17);
    j << "{\"domain\": [" << dom[0] << ", " << dom[1] << ", " << dom[2] << ", " << dom[3]
      << "], \"eps\": " << eps << ", \"max_box\": " << max_box << ", \"sites\": [";
    for (std::size_t i = 0; i < pts.size(); ++i)
        j << (i ? ", " : "") << "{\"type\": \"point\", \"p\": [" << pts[i][0] << ", " << pts[i][1]
          << "]}";
    j << "]}";
    return j.str();
}

// The differences between the diagram and the oracle (empty if none): vertex site sets,
// vertices within eps of CGAL's, edges (adjacent pairs).
std::string cgal_differences(const MergedOracle& o, const Diagram& d) {
    std::ostringstream bad;
    bad.precision(17);
    std::set<std::vector<int>> seen;
    for (const algvor::Vertex& v : d.vertices) {
        if (!seen.insert(v.sites).second)
            bad << " a second vertex of the same sites at (" << v.p[0] << ", " << v.p[1] << ");";
        const auto it = o.vertices.find(v.sites);
        if (it == o.vertices.end()) {
            bad << " vertex (" << v.p[0] << ", " << v.p[1] << ") of " << v.sites.size()
                << " sites is no CGAL vertex;";
            continue;
        }
        if (std::hypot(v.p[0] - it->second[0], v.p[1] - it->second[1]) > d.eps)
            bad << " vertex off CGAL's by more than eps;";
    }
    for (const auto& [sites, p] : o.vertices)
        if (!seen.count(sites))
            bad << " CGAL vertex (" << p[0] << ", " << p[1] << ") of " << sites.size()
                << " sites missing;";
    std::set<std::array<int, 2>> ours;
    for (const algvor::Edge& e : d.edges)
        ours.insert(e.sites);
    for (const auto& e : o.edges)
        if (!ours.count(e))
            bad << " CGAL edge " << e[0] << "-" << e[1] << " missing;";
    for (const auto& e : ours)
        if (!o.edges.count(e))
            bad << " edge " << e[0] << "-" << e[1] << " is no CGAL edge;";
    return bad.str();
}

// The whole comparison; returns the diagram for further checks.
Diagram check_against_cgal(const std::vector<Point2>& pts, const std::array<double, 4>& dom,
                           double eps, double max_box) {
    const Scene s = algvor::parse_scene(point_scene(pts, dom, eps, max_box));
    const Diagram d = algvor::compute_diagram(s, {});
    const MergedOracle o = oracle(pts, dom);
    INFO("leaves " << d.stats.leaves << ", exact leaves " << d.stats.exact_leaves << ", unresolved "
                   << d.stats.unresolved);
    CHECK(d.stats.unresolved == 0);
    const std::string bad = cgal_differences(o, d);
    INFO("CGAL: " << o.vertices.size() << " vertices, " << o.edges.size() << " edges; ours "
                  << d.vertices.size() << ", " << d.edges.size() << "\n"
                  << bad);
    CHECK(bad.empty());
    CHECK(d.vertices.size() == o.vertices.size());
    check_diagram_against_fields(s, d, 4000, test_seed(77));
    return d;
}

std::vector<Point2> grid(int n, double perturbation) {
    std::vector<Point2> pts;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) // small integer multiples of the perturbation, mixed signs
            pts.push_back({i + perturbation * ((i * 7 + j * 3) % 5 - 2),
                           j + perturbation * ((i * 3 + j * 5) % 7 - 3)});
    return pts;
}

} // namespace

TEST_CASE("a 10 x 10 grid: 81 exact vertices of four sites", "[pipeline][cgal][degenerate]") {
    const Diagram d = check_against_cgal(grid(10, 0), {-0.5, 9.5, -0.5, 9.5}, 0.001, 0.5);
    CHECK(d.vertices.size() == 81);
    for (const algvor::Vertex& v : d.vertices) {
        CHECK(v.sites.size() == 4);
        CHECK(v.certificate == algvor::Certificate::exact);
        // Half-integers are doubles: the exact vertex is exactly there.
        CHECK(v.p[0] - std::floor(v.p[0]) == 0.5);
        CHECK(v.p[1] - std::floor(v.p[1]) == 0.5);
    }
    for (const Cell& c : d.cells) // every cell is a unit square of the domain
        CHECK(std::fabs(c.area - 1) <= 1e-12);
}

TEST_CASE("a grid in a domain whose split lines miss its vertices",
          "[pipeline][cgal][degenerate]") {
    const Diagram d = check_against_cgal(grid(6, 0), {-0.7, 5.3, -0.3, 5.6}, 0.001, 0.25);
    for (const algvor::Vertex& v : d.vertices) {
        CHECK(v.sites.size() == 4);
        CHECK(v.certificate == algvor::Certificate::exact);
    }
}

TEST_CASE("the grid perturbed by 2^-30 and 2^-40: three-site vertices",
          "[pipeline][cgal][degenerate]") {
    for (const double delta : {0x1p-30, 0x1p-40}) {
        INFO("perturbation " << delta);
        const Diagram d = check_against_cgal(grid(10, delta), {-0.5, 9.5, -0.5, 9.5}, 0.001, 0.5);
        for (const algvor::Vertex& v : d.vertices) {
            CHECK(v.sites.size() == 3);
            // Ordinary vertices: proved in doubles or on balls (FORMATS reserves `exact` for
            // four or more sites), also those that exact leaves had to separate.
            CHECK((v.certificate == algvor::Certificate::interval ||
                   v.certificate == algvor::Certificate::ball));
        }
    }
}

TEST_CASE("twelve integer points on one circle: one vertex of twelve",
          "[pipeline][cgal][degenerate]") {
    const std::vector<Point2> pts = {{7, 24},    {-7, 24},  {24, 7}, {24, -7}, {15, 20}, {-20, 15},
                                     {-15, -20}, {20, -15}, {0, 25}, {0, -25}, {-25, 0}, {-7, -24}};
    // The centre on both split lines of a symmetric domain, and inside a box of another.
    for (const std::array<double, 4> dom : {std::array<double, 4>{-30, 30, -30, 30},
                                            std::array<double, 4>{-31.3, 29.1, -28.7, 30.9}}) {
        const Diagram d = check_against_cgal(pts, dom, 0.01, 2);
        REQUIRE(d.vertices.size() == 1);
        CHECK(d.vertices[0].sites.size() == 12);
        CHECK(d.vertices[0].certificate == algvor::Certificate::exact);
        CHECK(d.vertices[0].p == Point2{0, 0});
    }
}

TEST_CASE("exact rational sites degenerate only exactly: point, power, anisotropic, Moebius",
          "[pipeline][degenerate]") {
    // Around c = (1/3, 1/7): four points at distance 5 (cocircular), and four power sites
    // whose power at c is 0 (w = distance to c), with rational coordinates that no double
    // holds. Rounded to doubles they would not be degenerate.
    const std::string points =
        R"({"domain": [-7, 7, -6, 8], "eps": 0.001, "max_box": 0.5, "sites": [
        {"type": "point", "p": ["10/3", "29/7"]}, {"type": "point", "p": ["13/3", "-20/7"]},
        {"type": "point", "p": ["-8/3", "-27/7"]}, {"type": "point", "p": ["-14/3", "1/7"]}]})";
    const std::string power =
        R"({"domain": [-7, 7, -6, 14], "eps": 0.001, "max_box": 0.5, "sites": [
        {"type": "power", "p": ["10/3", "29/7"], "w": 5},
        {"type": "power", "p": ["16/3", "85/7"], "w": 13},
        {"type": "power", "p": ["-11/3", "22/7"], "w": 5},
        {"type": "power", "p": ["1/3", "-13/7"], "w": 2}]})";
    // Anisotropic sites of one M (their bisectors are lines too) at M-distance 2 from c, and
    // Moebius sites of one v (v |q - p|^2 - w, w = v |c - p|^2: all 0 at c).
    const std::string anisotropic =
        R"({"domain": [-7, 7, -6, 14], "eps": 0.001, "max_box": 0.5, "sites": [
        {"type": "anisotropic", "p": ["4/3", "1/7"], "M": [[2, 1], [1, 2]]},
        {"type": "anisotropic", "p": ["-2/3", "1/7"], "M": [[2, 1], [1, 2]]},
        {"type": "anisotropic", "p": ["1/3", "8/7"], "M": [[2, 1], [1, 2]]},
        {"type": "anisotropic", "p": ["1/3", "-6/7"], "M": [[2, 1], [1, 2]]}]})";
    const std::string moebius =
        R"({"domain": [-7, 7, -6, 14], "eps": 0.001, "max_box": 0.5, "sites": [
        {"type": "moebius", "p": ["10/3", "29/7"], "v": 2, "w": 50},
        {"type": "moebius", "p": ["16/3", "85/7"], "v": 2, "w": 338},
        {"type": "moebius", "p": ["-11/3", "22/7"], "v": 2, "w": 50},
        {"type": "moebius", "p": ["1/3", "-13/7"], "v": 2, "w": 8}]})";
    for (const std::string& json : {points, power, anisotropic, moebius}) {
        INFO(json);
        const Scene s = algvor::parse_scene(json);
        const Diagram d = algvor::compute_diagram(s, {});
        REQUIRE(d.vertices.size() == 1);
        const algvor::Vertex& v = d.vertices[0];
        CHECK(v.sites == std::vector<int>{0, 1, 2, 3});
        CHECK(v.certificate == algvor::Certificate::exact);
        CHECK(std::fabs(v.p[0] - 1.0 / 3) <= 1e-15);
        CHECK(std::fabs(v.p[1] - 1.0 / 7) <= 1e-15);
        CHECK(d.stats.unresolved == 0);
        check_diagram_against_fields(s, d, 4000, test_seed(78));
    }
}

TEST_CASE("curved bisectors: four l_4 sites symmetric about a rational point",
          "[pipeline][degenerate]") {
    // l_4 sites at c + (+-1, +-1): all four fields equal 2 at c, a vertex of four curved
    // bisectors. c = 0 inside one leaf, c = 0 on the domain's split lines, and c = (1/3, 1/7)
    // from rational strings that no double holds.
    auto scene = [](const char* domain, const char* xs[2], const char* ys[2]) {
        std::string j = std::string(R"({"domain": )") + domain +
                        R"(, "eps": 0.001, "max_box": 0.05, "sites": [)";
        const int order[4][2] = {{1, 1}, {0, 1}, {0, 0}, {1, 0}};
        for (int k = 0; k < 4; ++k)
            j += std::string(k ? ", " : "") + R"({"type": "lp", "exponent": 4, "p": [)" +
                 xs[order[k][0]] + ", " + ys[order[k][1]] + "]}";
        return j + "]}";
    };
    const char* x0[2] = {"-1", "1"};
    const char* xr[2] = {R"("-2/3")", R"("4/3")"};
    const char* yr[2] = {R"("-6/7")", R"("8/7")"};
    struct Case {
        std::string json;
        double cx, cy;
    };
    const Case cases[] = {{scene("[-2.1, 1.9, -1.7, 2.3]", x0, x0), 0, 0},
                          {scene("[-2, 2, -2, 2]", x0, x0), 0, 0},
                          {scene("[-2, 2.5, -2, 2.3]", xr, yr), 1.0 / 3, 1.0 / 7}};
    for (const Case& c : cases) {
        INFO(c.json);
        const Scene s = algvor::parse_scene(c.json);
        const Diagram d = algvor::compute_diagram(s, {});
        REQUIRE(d.vertices.size() == 1);
        const algvor::Vertex& v = d.vertices[0];
        CHECK(v.sites == std::vector<int>{0, 1, 2, 3});
        CHECK(v.certificate == algvor::Certificate::exact);
        CHECK(std::fabs(v.p[0] - c.cx) <= 1e-15);
        CHECK(std::fabs(v.p[1] - c.cy) <= 1e-15);
        CHECK(d.stats.unresolved == 0);
        check_diagram_against_fields(s, d, 4000, test_seed(79));
    }
    // Moved by 2^-30, the configuration is no longer degenerate: no exact vertex claimed.
    const char* xp[2] = {"-1", "1.000000000931322574615478515625"};
    const Scene s = algvor::parse_scene(scene("[-2.1, 1.9, -1.7, 2.3]", xp, x0));
    const Diagram d = algvor::compute_diagram(s, {});
    for (const algvor::Vertex& v : d.vertices)
        CHECK(v.certificate != algvor::Certificate::exact);
}

TEST_CASE("curved bisectors meeting at an irrational point", "[pipeline][degenerate]") {
    // Sites in pairs mirrored by x <-> y (or x <-> -x), so that two of the bisectors contain
    // the mirror line; on it the four fields are equal where one univariate polynomial q
    // vanishes (expanded by hand; irreducible: no rational root, and the quadratic's
    // discriminant 552 is not a square). The domain puts no split line through the point, nor
    // the mirror line along box diagonals.
    const std::string head = R"({"domain": [-2.1, 1.9, -1.7, 2.3], "eps": 0.001, "max_box": 0.05, "sites": [)";
    struct Case {
        std::string sites;
        std::vector<double> q; ///< q(t), highest degree first
        double lo, hi;         ///< its only root in [lo, hi]
        bool diagonal;         ///< the point is (t, t); else (0, t)
        const char* domain;
        /// A node of the bisector of sites 0 and 1 on the diagonal (two of its branches cross
        /// where n(t) = 0, highest degree first; empty: none): cells 0 and 1 meet there in an
        /// X, proved exactly in the leaf that holds it (faces.cpp: one `exact` vertex of the
        /// two sites); a neighbouring leaf at the size limit that both branches cross (no
        /// node in it) has its two arcs proved too: nothing is `unresolved`.
        std::vector<double> node = {};
        double node_lo = 0, node_hi = 0;
    };
    const Case cases[] = {
        // l_4, a = (1, 0), a' = (0, 1), b = (-1, -3), b' = (-3, -1): on the diagonal
        // (t-1)^4 + t^4 = (t+1)^4 + (t+3)^4, i.e. 20 t^3 + 54 t^2 + 116 t + 81 = 0.
        {R"({"type": "lp", "p": [1, 0], "exponent": 4}, {"type": "lp", "p": [0, 1], "exponent": 4},
            {"type": "lp", "p": [-1, -3], "exponent": 4}, {"type": "lp", "p": [-3, -1], "exponent": 4})",
         {20, 54, 116, 81}, -1, -0.9, true, nullptr},
        // anisotropic: 2 (t-1)^2 + t^2 = (t+1)^2 + (t+1)(t+3) + 3 (t+3)^2: 2 t^2 + 28 t + 29.
        {R"({"type": "anisotropic", "p": [1, 0], "M": [[2, 0], [0, 1]]},
            {"type": "anisotropic", "p": [0, 1], "M": [[1, 0], [0, 2]]},
            {"type": "anisotropic", "p": [-1, -3], "M": [[1, 0.5], [0.5, 3]]},
            {"type": "anisotropic", "p": [-3, -1], "M": [[3, 0.5], [0.5, 1]]})",
         {2, 28, 29}, -1.2, -1.1, true, nullptr},
        // polynomial: (t-1)^2 + 2 t^4 = (t+1)^4 + (t+3)^2: t^4 - 4 t^3 - 6 t^2 - 12 t - 9.
        // f_0 - f_1 = (x - y) ((x + y - 2) - 2 (x + y) (x^2 + y^2)): its second branch crosses
        // the diagonal where 8 t^3 - 2 t + 2 = 0 (t = -0.7607), and sites 0, 1 are least there.
        {R"({"type": "polynomial", "f": "(x-1)^2 + 2*y^4"}, {"type": "polynomial", "f": "2*x^4 + (y-1)^2"},
            {"type": "polynomial", "f": "(x+1)^4 + (y+3)^2"}, {"type": "polynomial", "f": "(x+3)^2 + (y+1)^4"})",
         {1, -4, -6, -12, -9}, -1, -0.5, true, nullptr, {8, 0, -2, 2}, -0.8, -0.7},
        // l_4 mirrored by x <-> -x: at (0, t), 1 + t^4 = 16 + (t+2)^4: 8 t^3 + 24 t^2 + 32 t + 31.
        {R"({"type": "lp", "p": [1, 0], "exponent": 4}, {"type": "lp", "p": [-1, 0], "exponent": 4},
            {"type": "lp", "p": [2, -2], "exponent": 4}, {"type": "lp", "p": [-2, -2], "exponent": 4})",
         {8, 24, 32, 31}, -2, -1.9, false, "[-2.3, 2.7, -3, 2]"},
    };
    // The first again in a domain that puts the mirror line through the corners of the boxes
    // (and along their diagonals): the fallback stars meet the envelopes' ties at corners.
    std::vector<Case> all(std::begin(cases), std::end(cases));
    all.push_back(all[0]);
    all.back().domain = "[-2, 2, -2, 2]";
    for (const Case& c : all) {
        std::string json = head + c.sites + "]}";
        if (c.domain)
            json = std::string(R"({"domain": )") + c.domain +
                   R"(, "eps": 0.001, "max_box": 0.05, "sites": [)" + c.sites + "]}";
        INFO(json);
        // The roots by bisection in long double.
        auto root = [](const std::vector<double>& poly, long double lo, long double hi) {
            auto q = [&](long double t) {
                long double v = 0;
                for (double k : poly)
                    v = v * t + k;
                return v;
            };
            REQUIRE(q(lo) * q(hi) < 0);
            for (int i = 0; i < 100; ++i) {
                const long double mid = 0.5L * (lo + hi);
                (q(lo) < 0) == (q(mid) < 0) ? lo = mid : hi = mid;
            }
            return double(lo);
        };
        const double t = root(c.q, c.lo, c.hi);
        const Point2 at = c.diagonal ? Point2{t, t} : Point2{0, t};
        const Scene s = algvor::parse_scene(json);
        const Diagram d = algvor::compute_diagram(s, {});
        int exact = 0;
        for (const algvor::Vertex& v : d.vertices) {
            if (v.sites.size() < 4)
                continue; // the polynomial fields also meet three by three elsewhere
            ++exact;
            CHECK(v.sites == std::vector<int>{0, 1, 2, 3});
            CHECK(v.certificate == algvor::Certificate::exact);
            CHECK(std::fabs(v.p[0] - at[0]) <= 1e-14);
            CHECK(std::fabs(v.p[1] - at[1]) <= 1e-14);
        }
        CHECK(exact == 1);
        // Nothing unresolved.
        long unresolved = 0;
        const double tn = c.node.empty() ? 0 : root(c.node, c.node_lo, c.node_hi);
        for (const algvor::Vertex& v : d.vertices)
            unresolved += v.certificate == algvor::Certificate::unresolved;
        CHECK(unresolved == 0);
        if (!c.node.empty()) {
            int nodes = 0;
            for (const algvor::Vertex& v : d.vertices)
                if (v.sites == std::vector<int>{0, 1} &&
                    v.certificate == algvor::Certificate::exact) {
                    ++nodes;
                    CHECK(std::fabs(v.p[0] - tn) <= 1e-12);
                    CHECK(std::fabs(v.p[1] - tn) <= 1e-12);
                }
            CHECK(nodes == 1);
        }
        CHECK(d.stats.unmeshed_leaves == 0);
        CHECK(d.stats.escalations_exact >= 1);
        check_diagram_against_fields(s, d, 4000, test_seed(80));
    }
    {
        // f_i = (x - 1.4)^2 + y^2 + k_i (x^2 - 2) + l_i y: all four equal at (+-sqrt 2, 0), on
        // the split line y = 0 of the domain, between two leaves, whose envelopes along it
        // meet the four-fold tie. Each vertex comes out once, from both leaves' proofs.
        const Scene s = algvor::parse_scene(
            R"({"domain": [-2.1, 1.9, -2, 2], "eps": 0.001, "max_box": 0.05, "sites": [
            {"type": "polynomial", "f": "(x-1.4)^2 + y^2 + 0.1*(x^2-2) + 0.3*y"},
            {"type": "polynomial", "f": "(x-1.4)^2 + y^2 - 0.1*(x^2-2) + 0.2*y"},
            {"type": "polynomial", "f": "(x-1.4)^2 + y^2 + 0.2*(x^2-2) - 0.3*y"},
            {"type": "polynomial", "f": "(x-1.4)^2 + y^2 - 0.2*(x^2-2) - 0.2*y"}]})");
        const Diagram d = algvor::compute_diagram(s, {});
        REQUIRE(d.vertices.size() == 2);
        for (int k = 0; k < 2; ++k) {
            const algvor::Vertex& v = d.vertices[std::size_t(k)];
            CHECK(v.sites == std::vector<int>{0, 1, 2, 3});
            CHECK(v.certificate == algvor::Certificate::exact);
            CHECK(std::fabs(v.p[0] - (k ? 1 : -1) * std::sqrt(2.0)) <= 1e-15);
            CHECK(v.p[1] == 0);
        }
        CHECK(d.stats.unresolved == 0);
        CHECK(d.stats.unmeshed_leaves == 0);
        check_diagram_against_fields(s, d, 4000, test_seed(82));
    }
    // b moved by 2^-30: the four no longer meet; no exact vertex is claimed. (The two
    // three-site vertices, about 1e-9 apart, share one fallback leaf of eps / 4096: one
    // unresolved vertex of the four sites.)
    const Scene s = algvor::parse_scene(
        head + R"({"type": "lp", "p": [1, 0], "exponent": 4}, {"type": "lp", "p": [0, 1], "exponent": 4},
            {"type": "lp", "p": ["-1.000000000931322574615478515625", -3], "exponent": 4},
            {"type": "lp", "p": [-3, -1], "exponent": 4}]})");
    const Diagram d = algvor::compute_diagram(s, {});
    for (const algvor::Vertex& v : d.vertices)
        CHECK(v.certificate != algvor::Certificate::exact);
    check_diagram_against_fields(s, d, 4000, test_seed(81));
}

TEST_CASE("curved degenerate vertices: l_6 and l_8 mirror pairs, a split line through the point",
          "[pipeline][degenerate]") {
    // Review cases. On the diagonal, (t-1)^e + t^e = (t+1)^e + (t+3)^e: one exact vertex of
    // four at its root in [-1, -0.9] (e = 6, 8; by bisection in exact rationals below).
    auto root = [](int e) {
        auto q = [e](const Rational& t) {
            auto pw = [e](const Rational& b) {
                Rational r(1);
                for (int k = 0; k < e; ++k)
                    r = r * b;
                return r;
            };
            return pw(t - Rational(1)) + pw(t) - pw(t + Rational(1)) - pw(t + Rational(3));
        };
        Rational lo(-1), hi(-9, 10);
        REQUIRE(q(lo).sign() * q(hi).sign() < 0);
        for (int i = 0; i < 70; ++i) {
            const Rational mid = (lo + hi) * Rational(1, 2);
            (q(lo).sign() == q(mid).sign() ? lo : hi) = mid;
        }
        return lo.to_double_down();
    };
    auto scene = [](int e, const char* a0) {
        const std::string ex = std::to_string(e);
        return algvor::parse_scene(
            std::string(R"({"domain": [-2.1, 1.9, -1.7, 2.3], "eps": 0.001, "max_box": 0.05, "sites": [)") +
            R"({"type": "lp", "p": [)" + a0 + R"(, 0], "exponent": )" + ex + "}, " +
            R"({"type": "lp", "p": [0, 1], "exponent": )" + ex + "}, " +
            R"({"type": "lp", "p": [-1, -3], "exponent": )" + ex + "}, " +
            R"({"type": "lp", "p": [-3, -1], "exponent": )" + ex + "}]}");
    };
    for (int e : {6, 8}) {
        INFO("exponent " << e);
        const Scene s = scene(e, "1");
        const Diagram d = algvor::compute_diagram(s, {});
        const double t = root(e);
        REQUIRE(d.vertices.size() == 1);
        CHECK(d.vertices[0].sites == std::vector<int>{0, 1, 2, 3});
        CHECK(d.vertices[0].certificate == algvor::Certificate::exact);
        CHECK(std::fabs(d.vertices[0].p[0] - t) <= 1e-14);
        CHECK(std::fabs(d.vertices[0].p[1] - t) <= 1e-14);
        CHECK(d.stats.unresolved == 0);
        check_diagram_against_fields(s, d, 2000, test_seed(83));
    }
    {
        // l_8 with a site moved by 2^-30: no degenerate vertex. The resultants' factors have
        // degree about 49 and huge coefficients; Euclid over such a field took over 10 minutes
        // in one fallback leaf before the search capped the field's degree (algebraic_point).
        const Scene s = scene(8, R"("1.000000000931322574615478515625")");
        const Diagram d = algvor::compute_diagram(s, {});
        for (const algvor::Vertex& v : d.vertices)
            CHECK(v.certificate != algvor::Certificate::exact);
        CHECK(d.stats.time_total <= 120); // 3 s measured; was > 600 s
        check_diagram_against_fields(s, d, 2000, test_seed(84));
    }
    {
        // l_4 mirrored by x <-> -x in a domain whose split line x = 0 contains the point
        // (0, t), 8 t^3 + 24 t^2 + 32 t + 31 = 0: the leaves on both sides prove it, one vertex.
        const Scene s = algvor::parse_scene(
            R"({"domain": [-2, 2, -3, 1], "eps": 0.001, "max_box": 0.05, "sites": [
            {"type": "lp", "p": [1, 0], "exponent": 4}, {"type": "lp", "p": [-1, 0], "exponent": 4},
            {"type": "lp", "p": [2, -2], "exponent": 4}, {"type": "lp", "p": [-2, -2], "exponent": 4}]})");
        const Diagram d = algvor::compute_diagram(s, {});
        REQUIRE(d.vertices.size() == 1);
        CHECK(d.vertices[0].sites == std::vector<int>{0, 1, 2, 3});
        CHECK(d.vertices[0].certificate == algvor::Certificate::exact);
        CHECK(d.vertices[0].p[0] == 0);
        CHECK(std::fabs(d.vertices[0].p[1] - -1.9679897057028197) <= 1e-14);
        CHECK(d.stats.unresolved == 0);
        check_diagram_against_fields(s, d, 2000, test_seed(85));
    }
}

TEST_CASE("without the exact rung the grid stays unresolved", "[pipeline][degenerate]") {
    const Scene s = algvor::parse_scene(point_scene(grid(4, 0), {-0.5, 3.5, -0.5, 3.5}, 0.01, 0.5));
    algvor::DiagramOptions off;
    off.escalate = false;
    const Diagram d0 = algvor::compute_diagram(s, off), d1 = algvor::compute_diagram(s, {});
    CHECK(d0.stats.exact_leaves == 0);
    CHECK(d0.stats.escalations_ball + d0.stats.escalations_exact == 0);
    CHECK(d0.stats.unresolved > 0);
    CHECK(d1.stats.unresolved == 0);
    CHECK(d1.vertices.size() == 9);
    check_diagram_against_fields(s, d0, 2000, test_seed(79)); // no cell lost either way
}

TEST_CASE("on random scenes most decisions stay at the double level", "[pipeline][degenerate]") {
    for (const char* type : {"point", "power"}) {
        INFO(type);
        const Scene s = algvor::parse_scene(
            algvor::random_scene_json(type, 400, test_seed(400), {-2, 2, -2, 2}));
        const Diagram d = algvor::compute_diagram(s, {});
        long interval = 0;
        for (const algvor::Vertex& v : d.vertices)
            interval += v.certificate == algvor::Certificate::interval;
        INFO("leaves " << d.stats.leaves << ", exact leaves " << d.stats.exact_leaves
                       << "; vertices " << d.vertices.size() << ", interval " << interval);
        CHECK(d.stats.exact_leaves * 100 <= d.stats.leaves);
        CHECK(interval * 100 >= long(d.vertices.size()) * 95);
        CHECK(d.stats.unresolved == 0);
    }
}

// Four polynomial fields tie at (+-sqrt 2, 0), and three of them meet again at (+-sqrt 2,
// 1e-9), a true three-site vertex where the fourth is larger by about 0.5e-18 (the review's
// scene). The fallback leaf draws its star from the degenerate vertex; the second vertex was
// dropped without a trace. Now a leaf where the search finds another point of three least
// fields keeps its junction, `unresolved`, beside the exact vertex.
TEST_CASE("a vertex next to a degenerate one is flagged, not lost", "[pipeline][degenerate]") {
    const Scene s = algvor::parse_scene(R"~({"domain": [-2.1, 1.9, -2, 2], "sites": [
        {"type": "polynomial", "f": "(x-1.4)^2 + y^2 + 0.1*(x^2-2) + 0.3*(y^2 - 1e-9*y)"},
        {"type": "polynomial", "f": "(x-1.4)^2 + y^2 - 0.1*(x^2-2) + 0.2*(y^2 - 1e-9*y)"},
        {"type": "polynomial", "f": "(x-1.4)^2 + y^2 + 0.2*(x^2-2) - 0.3*(y^2 - 1e-9*y)"},
        {"type": "polynomial",
         "f": "(x-1.4)^2 + y^2 - 0.2*(x^2-2) - 0.2*(y^2 - 1e-9*y) + 0.5*1e-9*y"}]})~");
    const Diagram d = algvor::compute_diagram(s, {});
    int exact = 0, unresolved_near[2] = {0, 0};
    for (const algvor::Vertex& v : d.vertices) {
        if (v.certificate == algvor::Certificate::exact) {
            ++exact;
            CHECK(v.sites.size() == 4);
            CHECK(std::fabs(std::fabs(v.p[0]) - std::sqrt(2.0)) < 1e-9);
        }
        if (v.certificate == algvor::Certificate::unresolved && std::fabs(v.p[1]) < 1e-4 &&
            std::fabs(std::fabs(v.p[0]) - std::sqrt(2.0)) < 1e-4)
            ++unresolved_near[v.p[0] > 0];
    }
    CHECK(exact == 2);
    CHECK(unresolved_near[0] >= 1);
    CHECK(unresolved_near[1] >= 1);
    check_diagram_against_fields(s, d, 20000, 131);
}

// ---------------------------------------------------------------------------------------
// Circle sites (Apollonius fields, implicit): the exact rung of certify/exact/apollonius.hpp
// in fallback leaves (mesh/faces.hpp).
// - A 10 x 10 grid of equal circles at integer centres: the diagram is the point diagram of
//   the centres, so CGAL's exact Delaunay triangulation with coincident circumcentres merged
//   (as above) is the answer: 81 vertices of four sites, all `exact`, the same edges.
// - Five circles of different radii tangent to one circle at rational data: one exact
//   vertex of all five at the common centre; one radius changed by 2^-30: no exact vertex.
// - Each diagram sampled against the circles' distances computed here (long double; a point
//   whose least distance is below the second by more than 4 eps is farther than 2 eps from
//   every bisector of its site, a difference of distances being 2-Lipschitz: it must lie in
//   that cell and no other), its cells structurally sound and tiling the domain.
namespace {

std::string circle_scene(const std::vector<std::array<std::string, 3>>& circles,
                         const std::array<double, 4>& dom) {
    std::ostringstream j;
    j.precision(17);
    j << "{\"domain\": [" << dom[0] << ", " << dom[1] << ", " << dom[2] << ", " << dom[3]
      << "], \"sites\": [";
    for (std::size_t i = 0; i < circles.size(); ++i)
        j << (i ? ", " : "") << "{\"type\": \"circle\", \"c\": [\"" << circles[i][0] << "\", \""
          << circles[i][1] << "\"], \"r\": \"" << circles[i][2] << "\"}";
    j << "]}";
    return j.str();
}

// The shared circle-scene checks (pipeline_support.hpp), with each site's circle read from
// the scene.
void check_circles(const Scene& s, const Diagram& d, long samples, std::uint64_t seed) {
    std::vector<pipeline::Circle> c;
    for (const algvor::Site& site : s.sites)
        c.push_back({site.implicit->cx.to_double_down(), site.implicit->cy.to_double_down(),
                     site.implicit->r.to_double_down()});
    pipeline::check_circles(s, d, c, int(samples), seed);
}

std::vector<std::array<std::string, 3>> circle_grid(int n, const std::string& r) {
    std::vector<std::array<std::string, 3>> out;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            out.push_back({std::to_string(i), std::to_string(j), r});
    return out;
}

// Centres C + (R + r_i) u_i, u_i rational unit vectors, C = (1/3, 1/5), R = 1: each circle is
// tangent to the circle (C, R), so |C - c_i| - r_i = R for all five. `moved`: radius 2 is
// that plus 2^-30.
std::vector<std::array<std::string, 3>> tangent_five(bool moved) {
    const char* c[5][2] = {{"13/12", "6/5"},
                           {"-13/15", "11/10"},
                           {"-41/120", "-7/10"},
                           {"269/312", "-139/130"},
                           {"5/3", "1/5"}};
    const char* r[5] = {"1/4", "1/2", moved ? "134217729/1073741824" : "1/8", "3/8", "1/3"};
    std::vector<std::array<std::string, 3>> out;
    for (int i = 0; i < 5; ++i)
        out.push_back({c[i][0], c[i][1], r[i]});
    return out;
}

} // namespace

TEST_CASE("a 10 x 10 grid of equal circles: 81 exact vertices of four sites, CGAL's topology",
          "[pipeline][cgal][degenerate][circle]") {
    // Split lines through a row and a column of vertices (x, y = 4.5), and a domain whose
    // split lines miss them all.
    const std::array<double, 4> doms[2] = {{-0.5, 9.5, -0.5, 9.5}, {-0.7, 9.6, -0.6, 9.7}};
    const char* radii[2] = {"1/4", "0.3"};
    for (int k = 0; k < 2; ++k) {
        INFO("domain " << k << ", radius " << radii[k]);
        const Scene s = algvor::parse_scene(circle_scene(circle_grid(10, radii[k]), doms[k]));
        const Diagram d = algvor::compute_diagram(s, {});
        std::vector<Point2> centres;
        for (int i = 0; i < 10; ++i)
            for (int j = 0; j < 10; ++j)
                centres.push_back({double(i), double(j)});
        const MergedOracle o = oracle(centres, doms[k]);
        CHECK(o.vertices.size() == 81);
        CHECK(d.stats.unresolved == 0);
        CHECK(d.vertices.size() == 81);
        std::ostringstream not_exact;
        for (const algvor::Vertex& v : d.vertices)
            if (v.certificate != algvor::Certificate::exact || v.sites.size() != 4)
                not_exact << " vertex (" << v.p[0] << ", " << v.p[1] << ") of " << v.sites.size()
                          << " sites, " << algvor::to_string(v.certificate) << ";";
        INFO(not_exact.str());
        CHECK(not_exact.str().empty());
        const std::string bad = cgal_differences(o, d);
        INFO(bad);
        CHECK(bad.empty());
        check_circles(s, d, 20000, test_seed(140 + std::uint64_t(k)));
    }
}

TEST_CASE("five circles tangent to one circle: one exact vertex of five; moved, none",
          "[pipeline][degenerate][circle]") {
    const std::array<double, 4> dom = {-3, 3.5, -3, 3.5};
    const Scene s = algvor::parse_scene(circle_scene(tangent_five(false), dom));
    const Diagram d = algvor::compute_diagram(s, {});
    REQUIRE(d.vertices.size() == 1);
    CHECK(d.vertices[0].certificate == algvor::Certificate::exact);
    CHECK(d.vertices[0].sites == std::vector<int>{0, 1, 2, 3, 4});
    CHECK(std::fabs(d.vertices[0].p[0] - 1.0 / 3) <= 1e-15);
    CHECK(std::fabs(d.vertices[0].p[1] - 0.2) <= 1e-15);
    CHECK(d.stats.unresolved == 0);
    check_circles(s, d, 20000, test_seed(150));

    const Scene m = algvor::parse_scene(circle_scene(tangent_five(true), dom));
    const Diagram dm = algvor::compute_diagram(m, {});
    CHECK(!dm.vertices.empty());
    for (const algvor::Vertex& v : dm.vertices) {
        INFO("vertex (" << v.p[0] << ", " << v.p[1] << ") of " << v.sites.size() << " sites, "
                        << algvor::to_string(v.certificate));
        CHECK(v.certificate != algvor::Certificate::exact);
        CHECK((v.sites.size() == 3 || v.certificate == algvor::Certificate::unresolved));
        CHECK(std::hypot(v.p[0] - 1.0 / 3, v.p[1] - 0.2) <= 1e-3);
    }
    check_circles(m, dm, 20000, test_seed(151));
}

TEST_CASE("random circle scenes run no exact search", "[pipeline][degenerate][circle]") {
    const Scene s =
        algvor::parse_scene(algvor::random_scene_json("circle", 200, test_seed(160), {-2, 2, -2, 2}));
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves << ", escalations exact " << d.stats.escalations_exact);
    CHECK(d.stats.escalations_exact * 100 <= d.stats.leaves);
    CHECK(d.stats.unresolved == 0);
}

TEST_CASE("a circle grid perturbed by 2^-30: no exact vertex", "[pipeline][degenerate][circle]") {
    // The centres of grid() moved by small multiples of 2^-30 (exact dyadics); radius 1/4.
    std::vector<std::array<std::string, 3>> circles;
    for (const Point2& p : grid(5, 0x1p-30))
        circles.push_back(
            {Rational::from_double(p[0]).str(), Rational::from_double(p[1]).str(), "1/4"});
    const Scene s = algvor::parse_scene(circle_scene(circles, {-0.5, 4.5, -0.5, 4.5}));
    const Diagram d = algvor::compute_diagram(s, {});
    CHECK(!d.vertices.empty());
    for (const algvor::Vertex& v : d.vertices) {
        INFO("vertex (" << v.p[0] << ", " << v.p[1] << ") of " << v.sites.size() << " sites, "
                        << algvor::to_string(v.certificate));
        CHECK(v.certificate != algvor::Certificate::exact);
        CHECK((v.sites.size() == 3 || v.certificate == algvor::Certificate::unresolved));
    }
    check_circles(s, d, 20000, test_seed(170));
}

// The pipeline against CGAL as an exact, independent oracle (CGAL is used only here and in
// experiments/, never by the library).
//
// - Random `point` scenes against CGAL's Delaunay triangulation, random `power` scenes
//   against its regular triangulation (power distance |q - p|^2 - w^2 = weight w^2), all with
//   Exact_predicates_exact_constructions_kernel. A Delaunay (regular) edge counts when its
//   dual Voronoi edge, clipped to the domain with CGAL's exact intersection with an
//   Iso_rectangle_2, is a segment of positive length; the set of those site pairs must equal
//   the set of Diagram::edges[].sites.
// - Every vertex of ours with three sites must be the circumcentre (power centre) of the
//   triangle of those three sites within eps, and the number of our vertices must equal the
//   number of CGAL's Voronoi vertices strictly inside the domain.
// - Sites hidden in the regular triangulation must get empty cells, and every cell's area
//   must be within eps times its perimeter of the exact clipped cell's (half-planes of the
//   triangulation neighbours, clipped in doubles: far more precise than eps).
#include "pipeline_support.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Regular_triangulation_face_base_2.h>
#include <CGAL/Regular_triangulation_vertex_base_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace pipeline;

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using DVb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using DTds = CGAL::Triangulation_data_structure_2<DVb>;
using Delaunay = CGAL::Delaunay_triangulation_2<K, DTds>;
using RVb =
    CGAL::Triangulation_vertex_base_with_info_2<int, K,
                                                CGAL::Regular_triangulation_vertex_base_2<K>>;
using RFb = CGAL::Regular_triangulation_face_base_2<K>;
using RTds = CGAL::Triangulation_data_structure_2<RVb, RFb>;
using Regular = CGAL::Regular_triangulation_2<K, RTds>;

using Pair = std::array<int, 2>;
using Triple = std::array<int, 3>;

struct Oracle {
    std::map<Pair, double> edges;             ///< adjacent pairs -> clipped length (> 0)
    std::map<Triple, Point2> vertices;        ///< Voronoi vertices strictly inside the domain
    std::vector<std::vector<int>> neighbours; ///< per site (empty for hidden sites)
    std::vector<bool> hidden;
};

template <class T, class FacePoint>
Oracle oracle_of(const T& t, std::size_t nsites, const std::array<double, 4>& dom,
                 FacePoint centre) {
    Oracle o;
    o.neighbours.resize(nsites);
    o.hidden.assign(nsites, true);
    for (auto v = t.finite_vertices_begin(); v != t.finite_vertices_end(); ++v)
        o.hidden[std::size_t(v->info())] = false;
    const K::Iso_rectangle_2 box(K::Point_2(dom[0], dom[2]), K::Point_2(dom[1], dom[3]));
    for (auto e = t.finite_edges_begin(); e != t.finite_edges_end(); ++e) {
        const int a = e->first->vertex(T::cw(e->second))->info();
        const int b = e->first->vertex(T::ccw(e->second))->info();
        o.neighbours[std::size_t(a)].push_back(b);
        o.neighbours[std::size_t(b)].push_back(a);
        const CGAL::Object dual = t.dual(*e);
        K::Segment_2 seg;
        K::Ray_2 ray;
        K::Line_2 line;
        std::optional<K::Segment_2> clipped;
        auto take = [&](const auto& r) {
            if (!r)
                return;
            if (const K::Segment_2* s = boost::get<K::Segment_2>(&*r))
                clipped = *s;
        };
        if (CGAL::assign(seg, dual)) {
            if (seg.is_degenerate())
                continue; // cocircular sites: two faces with one centre (CGAL divides by 0)
            take(CGAL::intersection(seg, box));
        }
        else if (CGAL::assign(ray, dual))
            take(CGAL::intersection(ray, box));
        else if (CGAL::assign(line, dual))
            take(CGAL::intersection(line, box));
        if (!clipped || clipped->source() == clipped->target())
            continue; // empty or a point
        o.edges[{std::min(a, b), std::max(a, b)}] =
            std::sqrt(CGAL::to_double(clipped->squared_length()));
    }
    for (auto f = t.finite_faces_begin(); f != t.finite_faces_end(); ++f) {
        const K::Point_2 c = centre(t, f);
        if (!(c.x() > dom[0] && c.x() < dom[1] && c.y() > dom[2] && c.y() < dom[3]))
            continue;
        Triple s{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
        std::sort(s.begin(), s.end());
        o.vertices[s] = {CGAL::to_double(c.x()), CGAL::to_double(c.y())};
    }
    return o;
}

// The cell of site i: the domain cut by the half-planes of its triangulation neighbours,
// f_i <= f_j <=> 2 q.(p_j - p_i) <= |p_j|^2 - |p_i|^2 - W_j + W_i (W the squared weight).
double clipped_cell_area(const std::vector<Point2>& p, const std::vector<double>& W,
                         const std::vector<int>& nb, int i, const std::array<double, 4>& dom) {
    std::vector<Point2> poly = {
        {dom[0], dom[2]}, {dom[1], dom[2]}, {dom[1], dom[3]}, {dom[0], dom[3]}};
    const Point2 pi = p[std::size_t(i)];
    for (int j : nb) {
        const Point2 pj = p[std::size_t(j)];
        const double ax = 2 * (pj[0] - pi[0]), ay = 2 * (pj[1] - pi[1]);
        const double c = pj[0] * pj[0] + pj[1] * pj[1] - pi[0] * pi[0] - pi[1] * pi[1] -
                         W[std::size_t(j)] + W[std::size_t(i)];
        std::vector<Point2> out;
        for (std::size_t k = 0; k < poly.size(); ++k) {
            const Point2 u = poly[k], v = poly[(k + 1) % poly.size()];
            const double su = ax * u[0] + ay * u[1] - c, sv = ax * v[0] + ay * v[1] - c;
            if (su <= 0)
                out.push_back(u);
            if ((su < 0 && sv > 0) || (su > 0 && sv < 0)) {
                const double t = su / (su - sv);
                out.push_back({u[0] + t * (v[0] - u[0]), u[1] + t * (v[1] - u[1])});
            }
        }
        poly = std::move(out);
        if (poly.empty())
            return 0;
    }
    double a = 0;
    for (std::size_t k = 0; k < poly.size(); ++k) {
        const Point2 u = poly[k], v = poly[(k + 1) % poly.size()];
        a += u[0] * v[1] - v[0] * u[1];
    }
    return 0.5 * a;
}

double cell_perimeter(const Cell& c) {
    double l = 0;
    auto ring = [&](const Ring& r) {
        for (std::size_t k = 0; k + 1 < r.pts.size(); ++k)
            l += std::hypot(r.pts[k + 1][0] - r.pts[k][0], r.pts[k + 1][1] - r.pts[k][1]);
    };
    for (const Polygon& p : c.polygons) {
        ring(p.outer);
        for (const Ring& h : p.holes)
            ring(h);
    }
    return l;
}

void compare(const Scene& s, const Diagram& d, const Oracle& o, const std::vector<double>& W) {
    const std::size_t n = s.sites.size();
    std::vector<Point2> p(n);
    for (std::size_t i = 0; i < n; ++i)
        p[i] = *s.sites[i].location;

    // Our vertices of four or more sites (certificate exact or unresolved): the contract lets
    // an unresolved one stand for several true vertices closer together than the limits can
    // separate, and for the tiny edges between them. Those are allowed here, and counted.
    struct Cluster {
        Point2 p;
        std::set<int> sites;
        int absorbed = 0;
    };
    std::vector<Cluster> clusters;
    for (const algvor::Vertex& v : d.vertices)
        if (v.sites.size() > 3)
            clusters.push_back({v.p, std::set<int>(v.sites.begin(), v.sites.end())});
    auto in_cluster = [&](std::initializer_list<int> sites, Point2 q, double reach) -> Cluster* {
        for (Cluster& c : clusters) {
            bool all = true;
            for (int i : sites)
                all = all && c.sites.count(i);
            if (all && std::hypot(q[0] - c.p[0], q[1] - c.p[1]) <= reach)
                return &c;
        }
        return nullptr;
    };

    // Edges.
    std::map<Pair, double> ours;
    for (const algvor::Edge& e : d.edges) {
        double len = 0;
        for (std::size_t k = 0; k + 1 < e.pts.size(); ++k)
            len += std::hypot(e.pts[k + 1][0] - e.pts[k][0], e.pts[k + 1][1] - e.pts[k][1]);
        ours[e.sites] += len;
    }
    std::ostringstream missing, extra, allowed;
    missing.precision(6);
    extra.precision(6);
    allowed.precision(6);
    long n_missing = 0, n_extra = 0, n_allowed = 0;
    for (const auto& [pair, len] : o.edges) {
        if (ours.count(pair))
            continue;
        bool explained = false;
        if (len <= 2 * d.eps)
            for (const Cluster& c : clusters)
                explained = explained || (c.sites.count(pair[0]) && c.sites.count(pair[1]));
        (explained ? n_allowed : n_missing) += 1;
        (explained ? allowed : missing)
            << " (" << pair[0] << "," << pair[1] << "; CGAL length " << len << ")";
    }
    for (const auto& [pair, len] : ours)
        if (!o.edges.count(pair)) {
            ++n_extra;
            extra << " (" << pair[0] << "," << pair[1] << "; our length " << len << ")";
        }
    INFO("CGAL edges " << o.edges.size() << ", ours " << ours.size() << "\n  in CGAL only ("
                       << n_missing << "):" << missing.str() << "\n  in ours only (" << n_extra
                       << "):" << extra.str());
    CHECK(n_missing == 0);
    CHECK(n_extra == 0);
    if (n_allowed > 0)
        WARN(n_allowed << " CGAL edge(s) shorter than 2 eps inside an unresolved vertex of ours:"
                       << allowed.str());

    // Vertices.
    long unmatched = 0, far = 0, absorbed = 0, lost = 0;
    double worst = 0;
    std::ostringstream bad;
    bad.precision(17);
    std::set<Triple> matched;
    for (const algvor::Vertex& v : d.vertices) {
        if (v.sites.size() != 3)
            continue;
        const auto it = o.vertices.find({v.sites[0], v.sites[1], v.sites[2]});
        if (it == o.vertices.end()) {
            ++unmatched;
            bad << " (" << v.sites[0] << "," << v.sites[1] << "," << v.sites[2] << ") at ("
                << v.p[0] << ", " << v.p[1] << ") not a CGAL vertex;";
            continue;
        }
        matched.insert(it->first);
        const double dist = std::hypot(v.p[0] - it->second[0], v.p[1] - it->second[1]);
        worst = std::max(worst, dist);
        if (dist > d.eps) {
            ++far;
            bad << " (" << v.sites[0] << "," << v.sites[1] << "," << v.sites[2] << ") off by "
                << dist << ";";
        }
    }
    for (const auto& [t, q] : o.vertices) {
        if (matched.count(t))
            continue;
        if (Cluster* c = in_cluster({t[0], t[1], t[2]}, q, 2 * d.eps)) {
            ++c->absorbed;
            ++absorbed;
        } else {
            ++lost;
            bad << " CGAL vertex (" << t[0] << "," << t[1] << "," << t[2] << ") at (" << q[0]
                << ", " << q[1] << ") missing;";
        }
    }
    // Three sites have one circumcentre (power centre): a triple twice is one vertex reported
    // twice.
    std::map<std::vector<int>, int> seen;
    long repeated = 0;
    for (const algvor::Vertex& v : d.vertices)
        if (++seen[v.sites] == 2) {
            ++repeated;
            bad << " sites";
            for (int i : v.sites)
                bad << " " << i;
            bad << " have more than one vertex:";
            for (const algvor::Vertex& w : d.vertices)
                if (w.sites == v.sites)
                    bad << " (" << w.p[0] << ", " << w.p[1] << ") "
                        << algvor::to_string(w.certificate) << ";";
        }
    long empty_clusters = 0;
    for (const Cluster& c : clusters)
        empty_clusters += c.absorbed == 0;
    INFO("CGAL vertices in the domain " << o.vertices.size() << ", ours " << d.vertices.size()
                                        << " (of four or more sites: " << clusters.size()
                                        << "), largest distance " << worst << "\n " << bad.str());
    CHECK(unmatched == 0);
    CHECK(far == 0);
    CHECK(lost == 0);
    CHECK(repeated == 0);
    CHECK(empty_clusters == 0);
    CHECK(long(d.vertices.size() - clusters.size()) + absorbed == long(o.vertices.size()));
    if (!clusters.empty())
        WARN(clusters.size() << " vertex(es) of four or more sites stand for " << absorbed
                             << " CGAL vertices");

    // Cells: hidden sites empty, areas against the exact clipped cells.
    long hidden_nonempty = 0, area_off = 0;
    std::ostringstream cells;
    cells.precision(12);
    for (std::size_t i = 0; i < n; ++i) {
        const Cell& c = d.cells[i];
        if (o.hidden[i]) {
            if (!c.polygons.empty() || c.area != 0) {
                ++hidden_nonempty;
                cells << " hidden site " << i << " has area " << c.area << ";";
            }
            continue;
        }
        const double exact = clipped_cell_area(p, W, o.neighbours[i], int(i), s.domain);
        if (std::fabs(c.area - exact) > d.eps * cell_perimeter(c) + 1e-12) {
            ++area_off;
            cells << " cell " << i << " area " << c.area << ", exact " << exact << ";";
        }
    }
    INFO(cells.str());
    CHECK(hidden_nonempty == 0);
    CHECK(area_off == 0);
    CHECK(std::fabs(total_area(d) - domain_area(s.domain)) <= 1e-9 * domain_area(s.domain));
}

void run_point_scene(const Scene& s) {
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("unresolved vertices " << d.stats.unresolved);
    std::vector<std::pair<K::Point_2, int>> pts;
    for (std::size_t i = 0; i < s.sites.size(); ++i)
        pts.emplace_back(K::Point_2((*s.sites[i].location)[0], (*s.sites[i].location)[1]), int(i));
    Delaunay dt(pts.begin(), pts.end());
    REQUIRE(dt.number_of_vertices() == s.sites.size());
    const Oracle o =
        oracle_of(dt, s.sites.size(), s.domain,
                  [](const Delaunay& t, Delaunay::Face_handle f) { return t.dual(f); });
    compare(s, d, o, std::vector<double>(s.sites.size(), 0.0));
}

void run_point(long n, std::uint64_t seed) {
    INFO("scene: random_scene_json(\"point\", " << n << ", " << seed << ", {-2, 2, -2, 2})");
    run_point_scene(
        algvor::parse_scene(algvor::random_scene_json("point", n, seed, {-2, 2, -2, 2})));
}

void run_power_json(const std::string& json) {
    const Scene s = algvor::parse_scene(json);
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("unresolved vertices " << d.stats.unresolved);
    // The weights w are in the JSON only: read them back from each site's line.
    std::vector<double> w;
    {
        std::istringstream in(json);
        std::string line;
        while (std::getline(in, line)) {
            const std::size_t at = line.find("\"w\": ");
            if (at != std::string::npos)
                w.push_back(std::stod(line.substr(at + 5)));
        }
    }
    REQUIRE(w.size() == s.sites.size());
    std::vector<std::pair<K::Weighted_point_2, int>> pts;
    std::vector<double> W(s.sites.size());
    for (std::size_t i = 0; i < s.sites.size(); ++i) {
        const K::FT wi(w[i]);
        pts.emplace_back(
            K::Weighted_point_2(K::Point_2((*s.sites[i].location)[0], (*s.sites[i].location)[1]),
                                wi * wi),
            int(i));
        W[i] = w[i] * w[i];
    }
    Regular rt(pts.begin(), pts.end());
    const Oracle o = oracle_of(rt, s.sites.size(), s.domain,
                               [](const Regular& t, Regular::Face_handle f) { return t.dual(f); });
    long hidden = 0;
    for (bool h : o.hidden)
        hidden += h;
    INFO("hidden sites " << hidden);
    compare(s, d, o, W);
}

void run_power(long n, std::uint64_t seed) {
    INFO("scene: random_scene_json(\"power\", " << n << ", " << seed << ", {-2, 2, -2, 2})");
    run_power_json(algvor::random_scene_json("power", n, seed, {-2, 2, -2, 2}));
}

} // namespace

TEST_CASE("point scenes against CGAL's exact Delaunay triangulation", "[pipeline][cgal][point]") {
    SECTION("n = 50") {
        for (std::uint64_t k = 0; k < 4; ++k)
            run_point(50, test_seed(50 + k));
    }
    SECTION("n = 200") {
        for (std::uint64_t k = 0; k < 3; ++k)
            run_point(200, test_seed(200 + k));
    }
    SECTION("n = 1000") {
        for (std::uint64_t k = 0; k < 2; ++k)
            run_point(1000, test_seed(1000 + k));
    }
    SECTION("n = 2000") {
        run_point(2000, test_seed(2000));
    }
}

TEST_CASE("power scenes against CGAL's exact regular triangulation", "[pipeline][cgal][power]") {
    SECTION("n = 50") {
        for (std::uint64_t k = 0; k < 4; ++k)
            run_power(50, test_seed(150 + k));
    }
    SECTION("n = 200") {
        for (std::uint64_t k = 0; k < 3; ++k)
            run_power(200, test_seed(300 + k));
    }
    SECTION("n = 1000") {
        for (std::uint64_t k = 0; k < 2; ++k)
            run_power(1000, test_seed(1100 + k));
    }
}

// Found by this suite with other --rng-seed values (about 3 runs in 60 failed before the
// exact rung of the ladder, src/mesh/degenerate.hpp, decided such places): vertices of
// three sites reported twice, or reported where CGAL has none, next to a vertex that the
// pipeline could not certify (`unresolved`, stats.unresolved > 0). Kept as regressions.
//  - --rng-seed 101: random_scene_json("point", 2000, 2721812927302036256): the vertex of
//    sites 321, 1876, 1966 comes out twice, certified (interval) at (-0.99858860482367406,
//    -1.5072835082002145) and as a three-site `unresolved` vertex at (-0.99858665466308594,
//    -1.5072841644287109), 2.1e-6 away: 3838 vertices for CGAL's 3837.
//  - --rng-seed 160: random_scene_json("point", 1000, 6868541282411989461): sites 118, 354,
//    971 get two `unresolved` vertices, (1.1778583526611328, 1.8744716644287109) and
//    (1.1778583526611328, 1.8744754791259766), 3.8e-6 apart.
//  - --rng-seed 140: random_scene_json("point", 200, 13460646608335127660): next to a
//    four-site vertex that rightly stands for two CGAL vertices 9.8e-9 apart (edge 119-177),
//    an extra three-site vertex (59, 119, 166) at (-1.1328525543212891, 1.5022563934326172)
//    that is no Voronoi vertex.
TEST_CASE("point scenes with a vertex reported twice or spuriously",
          "[pipeline][cgal][point]") {
    SECTION("n = 2000, seed 2721812927302036256") {
        run_point(2000, 2721812927302036256ULL);
    }
    SECTION("n = 1000, seed 6868541282411989461") {
        run_point(1000, 6868541282411989461ULL);
    }
    SECTION("n = 200, seed 13460646608335127660") {
        run_point(200, 13460646608335127660ULL);
    }
}

// A bisector lying on the domain's boundary: the bisector of a site inside and its mirror
// image outside, or of two power sites outside whose radical axis is a side's line. CGAL's
// Voronoi edge, clipped to the closed domain, is a segment of positive length along the
// side (the outside cell has no area in the domain, and an empty MultiPolygon); FORMATS.md's
// edge is "a maximal connected piece of bisector between two cells, of positive length,
// ending at vertices or at the domain's boundary", so it is one. Until the exact leaves drew
// the arcs on the domain's boundary (src/mesh/degenerate.cpp), every such edge was missing:
// 36 of CGAL's 180 in the grid, where each side's line is the bisector of a column or a row
// of sites outside and the next one inside.
namespace {

std::string point_scene(const std::string& domain, const std::vector<std::string>& xy) {
    std::ostringstream j;
    j << "{\"domain\": " << domain << ", \"sites\": [";
    for (std::size_t k = 0; k < xy.size(); ++k)
        j << (k ? ", " : "") << "{\"type\": \"point\", \"p\": " << xy[k] << "}";
    j << "]}";
    return j.str();
}

} // namespace

TEST_CASE("point and power bisectors along the domain's boundary against CGAL",
          "[pipeline][cgal][boundary]") {
    SECTION("integer grid 0..10 in [0.5, 9.5]^2: the sides are bisectors of the outer rows") {
        std::vector<std::string> xy;
        for (int i = 0; i <= 10; ++i)
            for (int j = 0; j <= 10; ++j)
                xy.push_back((std::ostringstream() << "[" << i << ", " << j << "]").str());
        const std::string json = point_scene("[0.5, 9.5, 0.5, 9.5]", xy);
        INFO(json);
        run_point_scene(algvor::parse_scene(json));
    }
    SECTION("mirror images about x = 0 and x = 1 in the unit square") {
        const std::string json = point_scene(
            "[0, 1, 0, 1]", {"[0.3, 0.2]", "[-0.3, 0.2]", "[0.6, 0.8]", "[0.6, -0.8]",
                             "[1.5, 0.5]", "[0.5, 0.5]"});
        INFO(json);
        run_point_scene(algvor::parse_scene(json));
    }
    SECTION("equal circles on the integer grid 0..6 in [0.5, 5.5]^2 (implicit fields)") {
        // |q - c| - r with one r: the same diagram as the centres' (run_point_scene takes
        // the locations), each side the bisector of a row of circles outside and one inside
        // (mirror images, tied_on_line). Until boundary_tie_arcs (segments.hpp) the 20 edges
        // along the sides were missing: 40 of CGAL's 60.
        std::ostringstream j;
        j << "{\"domain\": [0.5, 5.5, 0.5, 5.5], \"sites\": [";
        for (int x = 0; x <= 6; ++x)
            for (int y = 0; y <= 6; ++y)
                j << (x + y ? ", " : "") << "{\"type\": \"circle\", \"c\": [" << x << ", " << y
                  << "], \"r\": 0.25}";
        j << "]}";
        INFO(j.str());
        run_point_scene(algvor::parse_scene(j.str()));
    }
    SECTION("two power sites outside with their radical axis on x = 0") {
        // f0 - f1 = (x + 1/2)^2 - 1/4 - (x + 1)^2 + 1 = -x: zero on x = 0, f0 below inside.
        const std::string json =
            "{\"domain\": [0, 1, 0, 1], \"sites\": [\n" // one site a line: run_power_json reads w
            "{\"type\": \"power\", \"p\": [-0.5, 0.5], \"w\": 0.5},\n"
            "{\"type\": \"power\", \"p\": [-1, 0.5], \"w\": 1},\n"
            "{\"type\": \"power\", \"p\": [0.5, 0.5], \"w\": 0.1}]}";
        INFO(json);
        run_power_json(json);
    }
}

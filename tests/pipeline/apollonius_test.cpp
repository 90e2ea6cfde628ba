// Circle scenes (the Apollonius, additively weighted diagram: distance |q - c| - r) against
// CGAL's Apollonius_graph_2 with exact filtered predicates (CGAL is a test oracle only).
//
// Which of CGAL's edges meet the domain: the Apollonius graph gives the adjacent pairs of the
// whole plane, and each Voronoi edge is an arc of the bisector branch of its two sites between
// the centres of two Apollonius circles (CGAL's duals of the incident faces; an infinite face
// leaves one end open). Clipping such arcs to the box exactly is not offered by CGAL, so this
// test decides it by sampling, and says so: a pair counts when some point of its arc (the
// parametrization q(theta) = c_i + rho(theta) u(theta) of the branch, see bisector_point)
// lies in the open domain with the two sites the two least distances, the third least larger
// by more than 1e-12 (distances of all sites, in long double). The points tried: 2001 values of
// theta over the arc, where rho keeps them within reach of the domain, and the directions of
// the midpoints of our own edge's polyline for that pair, put back on the true bisector (a
// hint: each point is judged by the true distances only, so a spurious edge of ours finds no
// witness). A Voronoi edge of CGAL's that our diagram misses and that is shorter than the
// sampling step can still be missed here: the failure message names the pair and its arc.
//
// Property: the set of site pairs of our diagram's edges equals that set, except (as in
// cgal_test.cpp) CGAL edges all of whose witness points lie within 2 eps of an `unresolved`
// vertex of ours holding both sites (warned about); hidden sites (a circle inside another:
// CGAL does not keep it) have empty cells in ours.
#include "pipeline_support.hpp"

#include <CGAL/Apollonius_graph_2.h>
#include <CGAL/Apollonius_graph_filtered_traits_2.h>
#include <CGAL/Simple_cartesian.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace pipeline;

namespace {

using CK = CGAL::Simple_cartesian<double>;
using Traits = CGAL::Apollonius_graph_filtered_traits_2<CK>;
using AG = CGAL::Apollonius_graph_2<Traits>;
using Pair = std::array<int, 2>;
using LD = long double;

struct Circle {
    LD x, y, r;
};

std::vector<Circle> circles_of(const Scene& s) {
    std::vector<Circle> c;
    for (const algvor::Site& site : s.sites)
        c.push_back({site.implicit->cx.to_double_down(), site.implicit->cy.to_double_down(),
                     site.implicit->r.to_double_down()});
    return c;
}

/// The point of the bisector branch of (i, j) (|q - ci| - ri = |q - cj| - rj) in the direction
/// at angle theta from cj - ci, seen from ci: |q - cj| = rho - delta with delta = ri - rj gives
/// rho = (|D|^2 - delta^2) / (2 (|D| cos theta - delta)), defined for |D| cos theta > delta.
bool bisector_point(const Circle& a, const Circle& b, LD theta, LD& x, LD& y) {
    const LD dx = b.x - a.x, dy = b.y - a.y, D = std::hypot(dx, dy), delta = a.r - b.r;
    const LD den = 2 * (D * std::cos(theta) - delta);
    if (!(den > 0))
        return false;
    const LD rho = (D * D - delta * delta) / den;
    const LD base = std::atan2(dy, dx);
    x = a.x + rho * std::cos(base + theta);
    y = a.y + rho * std::sin(base + theta);
    return true;
}

/// The angle theta of the point p of the branch (as in bisector_point).
LD angle_of(const Circle& a, const Circle& b, LD px, LD py) {
    const LD base = std::atan2(b.y - a.y, b.x - a.x);
    LD t = std::atan2(py - a.y, px - a.x) - base;
    const LD pi = 3.14159265358979323846264338327950288L;
    while (t > pi)
        t -= 2 * pi;
    while (t < -pi)
        t += 2 * pi;
    return t;
}

struct Apollonius {
    std::set<Pair> pairs;             ///< CGAL's adjacent pairs whose edge meets the domain
    std::set<Pair> outside;           ///< CGAL's adjacent pairs whose sampled arc missed it
    std::vector<bool> hidden;         ///< sites CGAL does not keep
    std::map<Pair, std::string> arcs; ///< for messages: the sampled arc of each pair
    /// For the pairs that our diagram does not have: every witness point found (all samples
    /// tried), to tell a tiny edge inside one of our unresolved clusters from a missed edge.
    std::map<Pair, std::vector<Point2>> witnesses;
};

Apollonius apollonius_of(const Scene& s, const std::map<Pair, std::vector<Point2>>& hints) {
    const std::vector<Circle> c = circles_of(s);
    const std::size_t n = c.size();
    AG ag;
    std::map<std::array<double, 3>, int> index;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = double(c[i].x), y = double(c[i].y), r = double(c[i].r);
        index.emplace(std::array<double, 3>{x, y, r}, int(i)); // equal circles: the lower index
        ag.insert(AG::Site_2(CK::Point_2(x, y), r));
    }
    Apollonius o;
    o.hidden.assign(n, true);
    auto site_index = [&](AG::Vertex_handle v) {
        const AG::Site_2& st = v->site();
        return index.at({st.point().x(), st.point().y(), st.weight()});
    };
    for (auto v = ag.finite_vertices_begin(); v != ag.finite_vertices_end(); ++v)
        o.hidden[std::size_t(site_index(v))] = false;
    const auto& dom = s.domain;
    for (auto e = ag.finite_edges_begin(); e != ag.finite_edges_end(); ++e) {
        const AG::Face_handle f = e->first;
        const int k = e->second;
        const int i = site_index(f->vertex((k + 1) % 3)), j = site_index(f->vertex((k + 2) % 3));
        const Pair p{std::min(i, j), std::max(i, j)};
        const Circle& a = c[std::size_t(p[0])];
        const Circle& b = c[std::size_t(p[1])];
        // the arc's ends: the Apollonius circles' centres of the two faces, or the branch's end
        const LD D = std::hypot(b.x - a.x, b.y - a.y);
        const LD tmax = std::acos(std::clamp((a.r - b.r) / D, LD(-1), LD(1)));
        std::vector<LD> ends;
        for (const AG::Face_handle g : {f, f->neighbor(k)})
            if (!ag.is_infinite(g)) {
                AG::Site_2 ac; // the Apollonius circle: centre and radius
                if (CGAL::assign(ac, ag.dual(g)))
                    ends.push_back(angle_of(a, b, ac.point().x(), ac.point().y()));
            }
        LD lo = -tmax, hi = tmax; // an infinite face on each side: the whole branch
        if (ends.size() == 2)
            lo = std::min(ends[0], ends[1]), hi = std::max(ends[0], ends[1]);
        else if (ends.size() == 1) {
            // which side is open is not needed: both half-branches are sampled (a superset)
            lo = -tmax, hi = tmax;
        }
        std::ostringstream arc;
        arc << "theta in [" << double(lo) << ", " << double(hi) << "] of " << ends.size()
            << " finite ends";
        o.arcs[p] = arc.str();
        // Points farther from c_i than every corner of the domain are outside it: theta is
        // sampled only where rho(theta) (increasing in |theta|) stays below that.
        LD rho_max = 0;
        for (double cx : {dom[0], dom[1]})
            for (double cy : {dom[2], dom[3]})
                rho_max = std::max(rho_max, std::hypot(cx - a.x, cy - a.y));
        const LD cos_lim =
            (a.r - b.r) / D + (D * D - (a.r - b.r) * (a.r - b.r)) / (2 * D * rho_max);
        const LD tlim = cos_lim >= 1 ? LD(0) : std::acos(std::max(cos_lim, LD(-1)));
        std::vector<LD> thetas;
        const LD l = std::max(lo, -tlim), h = std::min(hi, tlim);
        const int samples = 2000;
        for (int m = 0; m <= samples && l <= h; ++m)
            thetas.push_back(l + (h - l) * m / samples);
        // and the directions of our own edge's points for this pair, put back on the true
        // bisector: a hint only, every point is judged by the true distances below
        if (const auto it = hints.find(p); it != hints.end())
            for (const Point2& q : it->second)
                thetas.push_back(angle_of(a, b, q[0], q[1]));
        const bool ours_has = hints.count(p) > 0;
        bool meets = false;
        for (std::size_t m = 0; m < thetas.size() && !(meets && ours_has); ++m) {
            // keep off the branch's asymptotic ends (points at infinity)
            const LD theta = std::clamp(thetas[m], -tmax * (1 - 1e-9L), tmax * (1 - 1e-9L));
            LD x, y;
            if (!bisector_point(a, b, theta, x, y))
                continue;
            if (!(x > dom[0] && x < dom[1] && y > dom[2] && y < dom[3]))
                continue;
            const LD dij = std::hypot(x - a.x, y - a.y) - a.r;
            LD third = INFINITY;
            for (std::size_t q = 0; q < n; ++q)
                if (int(q) != p[0] && int(q) != p[1] && !o.hidden[q])
                    third = std::min(third, std::hypot(x - c[q].x, y - c[q].y) - c[q].r);
            if (third > dij + 1e-12L) {
                meets = true;
                if (!ours_has)
                    o.witnesses[p].push_back({double(x), double(y)});
            }
        }
        (meets ? o.pairs : o.outside).insert(p);
    }
    return o;
}

void run_circles(const Scene& s, const std::string& what) {
    INFO("scene: " << what);
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("unresolved vertices " << d.stats.unresolved);
    std::set<Pair> ours;
    std::map<Pair, std::vector<Point2>> hints;
    for (const algvor::Edge& e : d.edges) {
        ours.insert(e.sites);
        auto& h = hints[e.sites];
        for (std::size_t k = 0; k + 1 < e.pts.size(); ++k) // midpoints of the polyline
            h.push_back(
                {0.5 * (e.pts[k][0] + e.pts[k + 1][0]), 0.5 * (e.pts[k][1] + e.pts[k + 1][1])});
    }
    const Apollonius o = apollonius_of(s, hints);
    // As in cgal_test.cpp: an `unresolved` vertex of ours (four or more sites) may stand for
    // true vertices closer together than eps and the tiny edges between them. A pair of CGAL's
    // that we lack is allowed when every witness point of its edge lies within 2 eps of such a
    // vertex of ours holding both sites (counted, and warned about).
    auto absorbed = [&](const Pair& p) {
        const auto it = o.witnesses.find(p);
        if (it == o.witnesses.end())
            return false;
        for (const algvor::Vertex& v : d.vertices) {
            if (v.sites.size() < 4 || std::count(v.sites.begin(), v.sites.end(), p[0]) == 0 ||
                std::count(v.sites.begin(), v.sites.end(), p[1]) == 0)
                continue;
            bool near = true;
            for (const Point2& w : it->second)
                near = near && std::hypot(w[0] - v.p[0], w[1] - v.p[1]) <= 2 * d.eps;
            if (near)
                return true;
        }
        return false;
    };
    std::ostringstream diff, allowed;
    std::set<Pair> expected = o.pairs;
    for (const Pair& p : o.pairs)
        if (!ours.count(p) && absorbed(p)) {
            expected.erase(p);
            allowed << " (" << p[0] << ", " << p[1] << ")";
        }
    for (const Pair& p : ours)
        if (!o.pairs.count(p))
            diff << " ours only (" << p[0] << ", " << p[1] << ")"
                 << (o.outside.count(p)
                         ? " [CGAL: adjacent, arc sampled outside: " + o.arcs.at(p) + "]"
                         : " [not adjacent in CGAL]");
    for (const Pair& p : expected)
        if (!ours.count(p))
            diff << " CGAL only (" << p[0] << ", " << p[1] << ")";
    INFO("pairs: ours " << ours.size() << ", CGAL's in the domain " << o.pairs.size()
                        << "; differences:" << diff.str());
    CHECK(ours == expected);
    if (expected.size() != o.pairs.size())
        WARN(o.pairs.size() - expected.size()
             << " CGAL edge(s) within 2 eps of an unresolved vertex of ours:" << allowed.str());
    for (std::size_t i = 0; i < s.sites.size(); ++i)
        if (o.hidden[i]) {
            INFO("site " << i << " is hidden in CGAL's graph");
            CHECK(cell_area(d.cells[i]) == 0);
        }
}

void run_random(long n, std::uint64_t seed) {
    run_circles(algvor::parse_scene(algvor::random_scene_json("circle", n, seed, {-2, 2, -2, 2})),
                "random_scene_json(\"circle\", " + std::to_string(n) + ", " + std::to_string(seed) +
                    ", {-2, 2, -2, 2})");
}

} // namespace

TEST_CASE("circle scenes against CGAL's Apollonius graph", "[pipeline][cgal][circle]") {
    SECTION("n = 20") {
        for (std::uint64_t k = 0; k < 3; ++k)
            run_random(20, test_seed(20 + k));
    }
    SECTION("n = 100") {
        for (std::uint64_t k = 0; k < 2; ++k)
            run_random(100, test_seed(100 + k));
    }
    SECTION("n = 500") {
        run_random(500, test_seed(500));
    }
    SECTION("nested and hidden circles") {
        // two circles inside a large one (hidden: empty cells), two overlapping ones (both
        // keep cells), a radius-0 circle inside one of those (hidden), two apart
        run_circles(algvor::parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [
            {"type": "circle", "c": [0, 0], "r": 0.8},
            {"type": "circle", "c": [0.2, 0.1], "r": 0.3},
            {"type": "circle", "c": [-0.4, 0], "r": 0.3},
            {"type": "circle", "c": [1.2, 1.1], "r": 0.4},
            {"type": "circle", "c": [1.5, 1.4], "r": 0.3},
            {"type": "circle", "c": [1.1, 1.0], "r": 0},
            {"type": "circle", "c": [-1.2, -1.4], "r": 0.2},
            {"type": "circle", "c": [1.4, -1.3], "r": 0.1}]})"),
                    "nested and hidden circles");
    }
}

// Four circles of different radii tangent to one circle (centre (1/4, -1/8), radius 1/2) along
// the axes, all data dyadic (CGAL reads them exactly), and two more circles: the four meet
// in one exact vertex (certify/exact/apollonius.hpp), on split lines of the subdivision; the
// adjacent pairs are CGAL's (its diagonal pair of the four has an edge of length 0).
TEST_CASE("four circles tangent to one circle: one exact vertex, CGAL's pairs",
          "[pipeline][cgal][circle][degenerate]") {
    const Scene s = algvor::parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "circle", "c": [0.875, -0.125], "r": 0.125},
        {"type": "circle", "c": [0.25, 0.625], "r": 0.25},
        {"type": "circle", "c": [-0.625, -0.125], "r": 0.375},
        {"type": "circle", "c": [0.25, -0.6875], "r": 0.0625},
        {"type": "circle", "c": [1.5, 1.5], "r": 0.2},
        {"type": "circle", "c": [-1.5, 1.25], "r": 0.1}]})");
    run_circles(s, "four circles tangent to one circle");
    const Diagram d = algvor::compute_diagram(s, {});
    int exact = 0;
    for (const algvor::Vertex& v : d.vertices)
        if (v.certificate == algvor::Certificate::exact) {
            ++exact;
            CHECK(v.sites == std::vector<int>{0, 1, 2, 3});
            CHECK(v.p == Point2{0.25, -0.125});
        }
    CHECK(exact == 1);
    CHECK(d.stats.unresolved == 0);
}

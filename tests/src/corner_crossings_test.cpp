// Bisectors through box corners, or within rounding of one (review 2026-12-25, D4 and D5):
// the cells' rings of these scenes have no zero-width spike (a ring that runs out along a box
// side and straight back) and no repeated point, and every edge ends at a vertex of its two
// sites or on the domain's boundary.
// - min_backtrack, dy2, dy3, dy8, dpt_aniso3 (coordinates multiples of 1/8): a point pair's
//   bisector through dyadic corners at every scale. The envelope of a side segment ending at
//   such a corner kept the pair's root there as a cluster, uncertified, with a cut 9e-13 from
//   the corner; the exact leaf beside it read its corner exactly and the fallback star beyond
//   read the cut: 39 spikes in cell 0 of min_backtrack, edge [0, 2] in 38 pieces.
// - spur2: an anisotropic site's curve 1e-17 from the corner (-0.5, -0.5), whose two cuts
//   round to the corner: the star there drew a spur edge from the corner to its centre.
// - lp4_sym4: l_4 sites at (+-1, 0), (0, +-1), a pair of them tied along each axis: the
//   segments along the axes put a cut at their middle (the tied pair's cluster over the whole
//   segment), and the edges ended there, 1.2e-7 from the exact vertex at the origin.
#include "src/diagram/compute.hpp"
#include "src/scene/scene.hpp"
#include "tests/src/edge_ends.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

using namespace algvor;

namespace {

struct Named {
    const char* name;
    const char* json;
};

const Named scenes[] = {
    {"min_backtrack",
     R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "point", "p": [-0.875, 0.125]}, {"type": "moebius", "p": [-1.5, 1.375], "v": 0.5, "w": 0.125}, {"type": "point", "p": [-1.5, 0.75]}]})"},
    {"spur2",
     R"({"domain":[-2,2,-2,2],"sites":[{"type":"anisotropic","p":[-2,2],"M":[[2,0.3],[0.3,1]]},{"type":"point","p":[2,-2]}]})"},
    {"lp4_sym4",
     R"({"domain":[-2,2,-2,2],"sites":[{"type":"lp","p":[1,0],"exponent":4},{"type":"lp","p":[0,1],"exponent":4},{"type":"lp","p":[-1,0],"exponent":4},{"type":"lp","p":[0,-1],"exponent":4}]})"},
    {"dy2",
     R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "point", "p": [1.875, 1.5]}, {"type": "anisotropic", "p": [-1.75, -1.625], "M": [[1, 0.25], [0.25, 1]]}, {"type": "lp", "p": [1.0, 1.25], "exponent": 4}, {"type": "moebius", "p": [0.75, 1.5], "v": 1, "w": 0.125}, {"type": "power", "p": [0.5, -1.125], "w": 0.5}, {"type": "point", "p": [-1.75, 0.375]}, {"type": "anisotropic", "p": [0.75, -1.25], "M": [[2, -0.25], [-0.25, 2]]}, {"type": "lp", "p": [1.25, 1.0], "exponent": 4}, {"type": "moebius", "p": [1.5, 0.125], "v": 1, "w": -0.125}, {"type": "power", "p": [1.75, -0.125], "w": 0.5}, {"type": "point", "p": [-0.875, 1.625]}, {"type": "anisotropic", "p": [-1.75, 1.5], "M": [[1, 0.25], [0.25, 2]]}, {"type": "lp", "p": [1.75, -0.625], "exponent": 4}, {"type": "moebius", "p": [1.75, -0.375], "v": 1, "w": -0.125}, {"type": "power", "p": [-1.25, 0.25], "w": 0}, {"type": "point", "p": [-1.0, -1.0]}]})"},
    {"dy3",
     R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "point", "p": [-1.0, 0.375]}, {"type": "anisotropic", "p": [0.25, -1.375], "M": [[2, -0.25], [-0.25, 2]]}, {"type": "lp", "p": [0.625, 0.375], "exponent": 4}, {"type": "moebius", "p": [-1.625, 0.5], "v": 0.5, "w": 0.125}, {"type": "power", "p": [-0.875, 0.25], "w": 0}, {"type": "point", "p": [-1.125, 0.875]}, {"type": "anisotropic", "p": [0.0, 0.25], "M": [[0.5, 0.25], [0.25, 2]]}, {"type": "lp", "p": [0.625, 1.5], "exponent": 4}, {"type": "moebius", "p": [-1.375, -1.0], "v": 2, "w": 0}, {"type": "power", "p": [1.5, 1.75], "w": 0.5}, {"type": "point", "p": [-0.375, 1.0]}, {"type": "anisotropic", "p": [-1.875, 0.75], "M": [[1, 0], [0, 0.5]]}, {"type": "lp", "p": [-1.75, -0.75], "exponent": 4}, {"type": "moebius", "p": [1.125, -1.875], "v": 1, "w": 0.125}, {"type": "power", "p": [0.5, 1.0], "w": 0.25}, {"type": "point", "p": [0.875, 1.25]}]})"},
    {"dy8",
     R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "point", "p": [-1.0, -0.5]}, {"type": "anisotropic", "p": [1.875, -0.375], "M": [[1, 0], [0, 0.5]]}, {"type": "lp", "p": [-1.75, -1.625], "exponent": 4}, {"type": "moebius", "p": [-1.375, -1.0], "v": 2, "w": 0}, {"type": "power", "p": [-0.375, 0.625], "w": 0}, {"type": "point", "p": [-0.125, 0.0]}, {"type": "anisotropic", "p": [-0.125, -0.375], "M": [[2, -0.25], [-0.25, 1]]}, {"type": "lp", "p": [1.625, 1.375], "exponent": 4}, {"type": "moebius", "p": [-0.375, -1.625], "v": 1, "w": 0}, {"type": "power", "p": [1.125, -1.875], "w": 0.5}, {"type": "point", "p": [-0.875, 0.125]}, {"type": "anisotropic", "p": [-0.25, 0.0], "M": [[2, -0.25], [-0.25, 1]]}, {"type": "lp", "p": [0.75, -0.875], "exponent": 4}, {"type": "moebius", "p": [-1.5, 1.375], "v": 0.5, "w": 0.125}, {"type": "power", "p": [0.5, 1.375], "w": 0.25}, {"type": "point", "p": [-1.5, 0.75]}]})"},
    {"dpt_aniso3",
     R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "point", "p": [-1.0, 0.375]}, {"type": "anisotropic", "p": [0.25, -1.375], "M": [[2, -0.25], [-0.25, 2]]}, {"type": "point", "p": [0.625, 0.375]}, {"type": "anisotropic", "p": [-1.625, 0.5], "M": [[1, 0.25], [0.25, 2]]}, {"type": "point", "p": [0.25, -1.0]}, {"type": "anisotropic", "p": [-1.125, 0.875], "M": [[2, -0.25], [-0.25, 0.5]]}, {"type": "point", "p": [0.0, -0.375]}, {"type": "anisotropic", "p": [0.625, 1.5], "M": [[1, 0], [0, 0.5]]}, {"type": "point", "p": [-1.375, 1.5]}, {"type": "anisotropic", "p": [1.75, 0.125], "M": [[2, -0.25], [-0.25, 1]]}, {"type": "point", "p": [0.75, 1.125]}, {"type": "anisotropic", "p": [-1.625, -1.25], "M": [[0.5, 0], [0, 2]]}]})"},
};

// Problems of one ring (closed: front == back): a repeated consecutive point, or a point where
// the ring turns straight back along itself (b - a and c - b parallel, within 1e-12 of their
// lengths' product, and opposite).
void ring_problems(const Ring& r, int cell, std::vector<std::string>& out) {
    const std::size_t n = r.pts.size() - 1; // distinct points, cyclic
    for (std::size_t k = 0; k < n; ++k) {
        const Point2 &a = r.pts[k], &b = r.pts[(k + 1) % n], &c = r.pts[(k + 2) % n];
        std::ostringstream o;
        o.precision(17);
        if (a == b) {
            o << "cell " << cell << ": repeated point (" << a[0] << ", " << a[1] << ")";
            out.push_back(o.str());
            continue;
        }
        const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - b[0], vy = c[1] - b[1];
        const double cross = ux * vy - uy * vx, dot = ux * vx + uy * vy;
        if (std::fabs(cross) <= 1e-12 * std::hypot(ux, uy) * std::hypot(vx, vy) && dot < 0) {
            o << "cell " << cell << ": ring turns back at (" << b[0] << ", " << b[1] << ")";
            out.push_back(o.str());
        }
    }
}

} // namespace

TEST_CASE("bisectors through box corners: rings without spikes, edges end at vertices",
          "[corner_crossings]") {
    for (const Named& sc : scenes) {
        INFO(sc.name);
        const Scene scene = parse_scene(sc.json);
        const Diagram d = compute_diagram(scene, DiagramOptions{});
        std::vector<std::string> problems;
        for (const Cell& c : d.cells)
            for (const Polygon& p : c.polygons) {
                ring_problems(p.outer, c.site, problems);
                for (const Ring& h : p.holes)
                    ring_problems(h, c.site, problems);
            }
        const auto& D = d.domain;
        const double L = std::max(D[1] - D[0], D[3] - D[2]), tol = 1e-12 * L;
        for (const Edge& e : d.edges) {
            if (e.pts.size() > 2 && e.pts.front() == e.pts.back())
                continue; // a closed edge
            for (const Point2& q : {e.pts.front(), e.pts.back()}) {
                if (!test::edge_end_ok(d, e, q, tol)) {
                    std::ostringstream o;
                    o.precision(17);
                    o << "edge [" << e.sites[0] << ", " << e.sites[1] << "] ends at (" << q[0]
                      << ", " << q[1] << "): no vertex of its sites, not on the boundary";
                    problems.push_back(o.str());
                }
            }
        }
        std::string first;
        for (std::size_t k = 0; k < problems.size() && k < 5; ++k)
            first += problems[k] + "\n";
        INFO(problems.size() << " problems, the first:\n" << first);
        CHECK(problems.empty());
    }
}

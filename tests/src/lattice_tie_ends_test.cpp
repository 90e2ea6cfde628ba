// Curved fields on a lattice whose bisectors are split lines (l_4 and l_6 sites on
// (+-0.5, +-1.5)^2 and the like, review 2026-12-25: lattice4; anisotropic rows of
// alternating diagonal M, mirrored along the rows only): four sites meet at each
// crossing of two bisector lines, a vertex that the exact rung proves (certificate `exact`).
// The leaves around it keep both fields of each pair tied along their sides (two such pairs
// per side: leaf.cpp drops none of them), so the envelope of the segment between two of them
// was uncertified, with a cut at its middle between labels sampled next to its ends, and the
// fallback stars around the vertex drew their edges to that cut and to their centres: a
// staircase 2^-23 around the vertex (lattice4: 36 edge ends at no vertex). Now the segment
// takes the tie of its least pair (segments.cpp, tie_within).
// Checked here on the diagram: every edge ends at a vertex holding both its sites or on the
// domain's boundary; every vertex is exact, at a crossing of the lines, with the four sites
// around it; an edge between two sites mirrored about a line lies on that line, every point
// (no staircase, no spur); each of the four cells around a vertex has it on its outer ring.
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

struct LatticeScene {
    const char* name;
    std::vector<double> xs, ys; ///< the sites' coordinates (the lattice xs x ys)
    /// The site's members besides "p", by its row (y index) modulo their number.
    std::vector<std::string> rows;
    int replaced = -1;         ///< this site a point instead (the lattice otherwise)
    std::vector<double> lines; ///< the bisector lines, x = c and y = c
    /// The lines y = c when they are others (the vertices on them, inside segments along
    /// the split lines x = c: certified by those segments' envelopes, `interval`).
    std::vector<double> ylines = {};
    Certificate certificate = Certificate::exact;
    /// The rows' sites of different kinds, tied along the rows only: no lines y = c, the
    /// vertices at irrational points of the lines x = c (not checked as crossings; the
    /// edges end at them exactly: the vertex takes the cut's double, an ulp from its own).
    bool curved_rows = false;
};

std::string scene_json(const LatticeScene& l) {
    std::ostringstream o;
    o.precision(17);
    o << R"({"domain": [-2, 2, -2, 2], "sites": [)";
    int k = 0;
    for (double x : l.xs)
        for (std::size_t j = 0; j < l.ys.size(); ++j) {
            o << (k ? ", " : "") << "{"
              << (k == l.replaced ? std::string(R"("type": "point")") : l.rows[j % l.rows.size()])
              << R"(, "p": [)" << x << ", " << l.ys[j] << "]}";
            ++k;
        }
    o << "]}";
    return o.str();
}

bool on_ring(const Ring& r, const Point2& q) {
    return std::find(r.pts.begin(), r.pts.end(), q) != r.pts.end();
}

} // namespace

TEST_CASE("curved fields on a lattice of split lines: edges end at the exact vertices",
          "[lattice_tie_ends]") {
    const std::string l4 = R"("type": "lp", "exponent": 4)", l6 = R"("type": "lp", "exponent": 6)";
    const std::vector<double> q4 = {-1.5, -0.5, 0.5, 1.5}, q2 = {-0.5, 0.5};
    const std::vector<LatticeScene> scenes = {
        {"lattice4", q4, q4, {l4}, -1, {-1, 0, 1}},
        {"l_4 2 x 2", q2, q2, {l4}, -1, {0}},
        {"l_4 3 x 3", {-1, 0, 1}, {-1, 0, 1}, {l4}, -1, {-0.5, 0.5}},
        {"l_6 4 x 4", q4, q4, {l6}, -1, {-1, 0, 1}},
        // A point for the l_4 site at (-0.5, -0.5): the lattice's other vertices stay.
        {"lattice4, one point", q4, q4, {l4}, 5, {-1, 0, 1}},
        // Rows of alternating M: mirrored along the rows only; across y = -1, 0, 1 the
        // bisectors are curves through the vertices, and the tie across the line of one
        // row's pair (the leaves dropped its far fields) is above the other row's: the
        // segment took neither, and its one label was the low leaf's for both (27 ends).
        {"anisotropic rows",
         q4,
         q4,
         {R"("type": "anisotropic", "M": [[2, 0], [0, 1]])",
          R"("type": "anisotropic", "M": [[1, 0], [0, 2]])"},
         -1,
         {-1, 0, 1}},
        // Rows at y = -1.2, -0.2, 0.8: the lines y = -0.7, 0.3 are no split lines, and the
        // vertices lie inside the segments along x = -1, 0, 1, where two tied pairs meet
        // (Segment::tie2); before, 6 unresolved vertices, the edges along x = c ending at
        // the stars' centres (a6fd7f7's segments made that 24 dangling ends, no vertex).
        {"l_4 rows off the split lines",
         q4,
         {-1.2, -0.2, 0.8},
         {l4},
         -1,
         {-1, 0, 1},
         {-0.7, 0.3},
         Certificate::interval},
        // l_4 rows over l_6 rows: across x = c two pairs tied, both dropped by the leaves
        // beyond (each leaf of two fields), so that the segment had no common field and an
        // uncertified label (the low leaf's first): the leaves failed, their stars cut the
        // cells into 46 pieces for 16 sites (72 dangling ends; tie_across takes two pairs).
        {"l_4 over l_6 rows",
         q4,
         q4,
         {R"("type": "lp", "exponent": 6)", R"("type": "lp", "exponent": 4)"},
         -1,
         {-1, 0, 1},
         {},
         Certificate::exact,
         true},
    };
    for (const LatticeScene& sc : scenes) {
        INFO(sc.name);
        const Scene scene = parse_scene(scene_json(sc));
        const Diagram d = compute_diagram(scene, DiagramOptions{});
        const std::vector<double>& ylines = sc.ylines.empty() ? sc.lines : sc.ylines;
        auto is_line = [&](double c) {
            return std::find(sc.lines.begin(), sc.lines.end(), c) != sc.lines.end();
        };
        auto is_yline = [&](double c) {
            return !sc.curved_rows && std::find(ylines.begin(), ylines.end(), c) != ylines.end();
        };
        for (const Cell& c : d.cells) {
            INFO("cell " << c.site);
            CHECK(c.polygons.size() == 1);
        }
        int crossings = 0;
        for (const Vertex& v : d.vertices) {
            INFO("vertex (" << v.p[0] << ", " << v.p[1] << ")");
            CHECK(v.certificate != Certificate::unresolved);
            if (!(is_line(v.p[0]) && is_yline(v.p[1])))
                continue;
            ++crossings;
            // The replaced site's point field is not mirrored: its crossings are others'.
            const int idx_x =
                          int(std::lower_bound(sc.xs.begin(), sc.xs.end(), v.p[0]) - sc.xs.begin()),
                      idx_y =
                          int(std::lower_bound(sc.ys.begin(), sc.ys.end(), v.p[1]) - sc.ys.begin());
            std::vector<int> around;
            for (int i : {idx_x - 1, idx_x})
                for (int j : {idx_y - 1, idx_y})
                    around.push_back(i * int(sc.ys.size()) + j);
            std::sort(around.begin(), around.end());
            if (std::count(around.begin(), around.end(), sc.replaced) != 0)
                continue;
            CHECK(v.sites == around);
            CHECK(v.certificate == sc.certificate);
            for (int s : around) {
                const Cell& c = d.cells[std::size_t(s)];
                INFO("cell " << s);
                const bool through =
                    std::any_of(c.polygons.begin(), c.polygons.end(),
                                [&](const Polygon& p) { return on_ring(p.outer, v.p); });
                CHECK(through);
            }
        }
        CHECK(crossings >= (sc.curved_rows ? 0 : int(sc.lines.size() * ylines.size())) -
                               (sc.replaced >= 0 ? 1 : 0));
        for (const Edge& e : d.edges) {
            if (e.pts.size() > 2 && e.pts.front() == e.pts.back())
                continue; // a closed edge
            INFO("edge [" << e.sites[0] << ", " << e.sites[1] << "]");
            for (const Point2& q : {e.pts.front(), e.pts.back()}) {
                INFO("ends at (" << q[0] << ", " << q[1] << ")");
                CHECK(test::edge_end_ok(d, e, q));
            }
            // Two lattice sites of one row or column (neither the replaced one): mirror
            // images about the line between them, which the whole edge lies on.
            const int a = e.sites[0], b = e.sites[1], n = int(sc.ys.size());
            if (a == sc.replaced || b == sc.replaced)
                continue;
            const int ia = a / n, ja = a % n, ib = b / n, jb = b % n;
            int axis = -1;
            double c = 0;
            const std::size_t nr = sc.rows.size();
            if (ia == ib && jb == ja + 1 && sc.ylines.empty() &&
                sc.rows[std::size_t(ja) % nr] == sc.rows[std::size_t(jb) % nr])
                axis = 1, c = 0.5 * (sc.ys[std::size_t(ja)] + sc.ys[std::size_t(jb)]);
            else if (ja == jb && ib == ia + 1)
                axis = 0, c = 0.5 * (sc.xs[std::size_t(ia)] + sc.xs[std::size_t(ib)]);
            if (axis < 0)
                continue;
            for (const Point2& q : e.pts) {
                INFO("point (" << q[0] << ", " << q[1] << ")");
                CHECK(q[std::size_t(axis)] == c);
            }
        }
    }
}

// Two sites of one linear family (points, Moebius sites of equal v) whose straight bisector
// lies on a split line, beside a curved field (review 2026-12-25, dmoeb1): the leaves along
// the line have the pair's affine difference zero on a whole side. The leaf told such a pair
// apart off the side only for curved bisectors, leaving straight ones to the leaves of one
// linear family (degenerate.cpp); with a field of another family in the leaf nobody did, the
// side's root isolation failed down to eps and the three sites' vertex came out `unresolved`
// (stacked copies 2.4e-7 apart in dmoeb1, its edges ending 3.8e-7 from them), or proved with
// edges ending beside it.
// Checked here, independently of the meshing: no vertex is unresolved; the vertex of the
// three sites lies exactly on the tie line (x = 0 for the symmetric points, x = 11/16 for
// dmoeb1's Moebius pair 10, 11: f_10 - f_11 = x/4 - 11/64), where the three exact fields
// agree to rounding; every edge ends at a vertex of its two sites or on the boundary.
#include "src/diagram/compute.hpp"
#include "src/scene/scene.hpp"
#include "tests/src/edge_ends.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace algvor;

namespace {

struct TieScene {
    const char* name;
    std::string json;
    std::vector<int> sites; ///< the vertex on the tie line
    double x;               ///< the tie line
};

std::string symmetric_points_and(const std::string& third) {
    return R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "point", "p": [-0.5, 0.25]},)"
           R"( {"type": "point", "p": [0.5, 0.25]}, )" +
           third + "]}";
}

double value(const Site& s, Point2 q) {
    const Rational pt[2] = {Rational::from_double(q[0]), Rational::from_double(q[1])};
    return s.field.evaluate(pt).to_double_down();
}

} // namespace

TEST_CASE("a straight bisector on a split line beside a curved field: its vertex is proved",
          "[affine_side_tie]") {
    const std::vector<TieScene> scenes = {
        {"points and l_4",
         symmetric_points_and(R"({"type": "lp", "p": [0, 1], "exponent": 4})"),
         {0, 1, 2},
         0},
        {"points and Moebius",
         symmetric_points_and(R"({"type": "moebius", "p": [0.3, 1], "v": 2, "w": 0.1})"),
         {0, 1, 2},
         0},
        {"points and anisotropic",
         symmetric_points_and(
             R"({"type": "anisotropic", "p": [0.2, 1.1], "M": [[2, 0.3], [0.3, 1]]})"),
         {0, 1, 2},
         0},
        // The vertex on a segment's inside, not at a corner: before, the edges ended 1.4e-7
        // from it (0 unresolved, three dangling ends).
        {"anisotropic on the line",
         R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "anisotropic", "p": [0, 1.5], "M": [[2, 0], [0, 1]]}, {"type": "point", "p": [0, 2.5]}, {"type": "point", "p": [-1, -1]}, {"type": "point", "p": [1, -1]}]})",
         {0, 2, 3},
         0},
        {"dmoeb1",
         R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "moebius", "p": [-1.375, 0.375], "v": 0.5, "w": 0.125}, {"type": "moebius", "p": [-1.5, 0.0], "v": 1, "w": 0.125}, {"type": "moebius", "p": [0.625, -0.375], "v": 0.5, "w": 0}, {"type": "moebius", "p": [0.0, -1.875], "v": 1, "w": 0.125}, {"type": "moebius", "p": [0.5, 1.125], "v": 0.5, "w": -0.125}, {"type": "moebius", "p": [-0.125, -0.875], "v": 2, "w": 0}, {"type": "moebius", "p": [0.375, 1.875], "v": 0.5, "w": 0.125}, {"type": "moebius", "p": [-1.875, -1.875], "v": 0.5, "w": -0.125}, {"type": "moebius", "p": [0.25, -1.875], "v": 1, "w": -0.125}, {"type": "moebius", "p": [-1.125, -0.25], "v": 2, "w": 0}, {"type": "moebius", "p": [0.125, -1.0], "v": 1, "w": 0.125}, {"type": "moebius", "p": [0.25, -1.0], "v": 1, "w": 0}]})",
         {2, 10, 11},
         0.6875},
    };
    for (const TieScene& sc : scenes) {
        INFO(sc.name);
        const Scene scene = parse_scene(sc.json);
        const Diagram d = compute_diagram(scene, DiagramOptions{});
        int on_line = 0;
        for (const Vertex& v : d.vertices) {
            INFO("vertex (" << v.p[0] << ", " << v.p[1] << ")");
            CHECK(v.certificate != Certificate::unresolved);
            if (v.sites != sc.sites)
                continue;
            ++on_line;
            CHECK(v.p[0] == sc.x);
            const double f0 = value(scene.sites[std::size_t(sc.sites[0])], v.p);
            for (int s : sc.sites)
                CHECK(std::fabs(value(scene.sites[std::size_t(s)], v.p) - f0) <= 1e-12);
        }
        CHECK(on_line == 1);
        for (const Edge& e : d.edges) {
            if (e.pts.size() > 2 && e.pts.front() == e.pts.back())
                continue; // a closed edge
            for (const Point2& q : {e.pts.front(), e.pts.back()}) {
                INFO("edge [" << e.sites[0] << ", " << e.sites[1] << "] ends at (" << q[0] << ", "
                              << q[1] << ")");
                CHECK(test::edge_end_ok(d, e, q));
            }
        }
    }
}

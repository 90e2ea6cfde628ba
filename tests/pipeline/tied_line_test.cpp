// Two points mirror images about the split line y = 0 of [-2, 2]^2 (their bisector lies on
// it) beside a curved field at the origin whose cell meets that line: the vertices of the
// three lie on the line. Next to them the leaves of the two points (one family of linear
// bisectors: exact leaves) share sides with leaves of the curved field whose envelopes change
// cell exactly at a segment's end, which the doubles cannot certify; the exact leaf could not
// be meshed against them, became a fallback star of its own size, and so did its exact
// neighbours along the line in turn: a saw-tooth of stars up to 2^-5 wide, the cell of the
// lower point reaching 2^-6 above the line (verify: 7 of 20000 samples wrong). Now the exact
// leaf accepts what its exact cells settle there (a tie along the segment, a change of cell
// at its end: src/mesh/degenerate.cpp). Checked against the exact fields: f1 - f2 = -2.4 y
// exactly, so no point of the lower point's cell lies above the line by more than eps (the
// stated precision), nor of the upper's below it; samples in the exact argmin's cell.
#include "pipeline_support.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <string>

using namespace pipeline;

namespace {

void check_tied_line(const std::string& curved) {
    const std::string json = R"({"domain": [-2, 2, -2, 2], "sites": [)" + curved +
                             R"(, {"type": "point", "p": [0, 0.6]}, {"type": "point", "p": [0, -0.6]}]})";
    INFO(json);
    const Scene s = algvor::parse_scene(json);
    const Diagram d = algvor::compute_diagram(s, {});
    // The exact answer on the line's two sides, from the polynomials: f1 - f2 = -2.4 y.
    const Rational above[2] = {Rational(-1), Rational(1, 1000)};
    REQUIRE(s.sites[1].field.evaluate(above) < s.sites[2].field.evaluate(above));
    double lower_top = -1e300, upper_bottom = 1e300;
    for (const Polygon& p : d.cells[2].polygons)
        for (const Point2& q : p.outer.pts)
            lower_top = std::max(lower_top, q[1]);
    for (const Polygon& p : d.cells[1].polygons)
        for (const Point2& q : p.outer.pts)
            upper_bottom = std::min(upper_bottom, q[1]);
    INFO("cell 2 reaches y = " << lower_top << ", cell 1 y = " << upper_bottom << ", eps "
                               << d.eps);
    CHECK(lower_top <= d.eps);
    CHECK(upper_bottom >= -d.eps);
    check_diagram_against_fields(s, d, 20000, test_seed(61));
}

} // namespace

TEST_CASE("a bisector of two points on a split line, with a curved field's vertices on it",
          "[pipeline][tie]") {
    SECTION("anisotropic at the origin") {
        check_tied_line(R"({"type": "anisotropic", "p": [0, 0], "M": [[4, 0], [0, 0.25]]})");
    }
    SECTION("l_4 at the origin") {
        check_tied_line(R"({"type": "lp", "p": [0, 0], "exponent": 4})");
    }
}

// The curved site moved to (0.3, 0): its bisector with each point is a degenerate conic, a
// pair of lines (with the lower point 3 x^2 - 2.4 x - 0.75 y^2 - 1.2 y = 3 (x - 0.4)^2 -
// 0.75 (y + 0.8)^2, through (0, 0) and (0.8, 0): y = -2 x and y = 2 x - 1.6). y = -2 x runs
// through opposite corners of boxes w x 2w at every scale; each side segment met there gave
// a root enclosure touching its end, a cut 1e-12 inside labelled the piece by the wrong
// field, the leaves' stars pinched and the boxes split on to min_box along the whole line:
// at eps 0.1, 225897 leaves and 15108 `unresolved` two-site junctions along the lines; at the
// default eps past 100 s and 2.4 GB. Now a root at a segment's end where the exact
// difference vanishes (and is monotone on the enclosure) is that end (src/mesh/segments.cpp).
// What may stay unresolved are the true special points only: the three sites' vertices
// (0, 0), (0.8, 0) on the tied line, and the lines' crossings (0.4, +-0.8), nodes of the
// bisectors (two cells meeting in an X).
TEST_CASE("a degenerate conic bisector through box corners at every scale", "[pipeline][tie]") {
    const std::string json =
        R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "anisotropic", "p": ["3/10", 0],
            "M": [[4, 0], [0, "1/4"]]}, {"type": "point", "p": [0, "3/5"]},
            {"type": "point", "p": [0, "-3/5"]}]})";
    const Scene s = algvor::parse_scene(json);
    // The special points, from the fields (exact rationals: the line pair is exact): each
    // on the bisector of the curved site and the lower point.
    for (const auto& q : {std::array<int, 2>{0, 0}, {4, -8}, {8, 0}}) {
        const Rational at[2] = {Rational(q[0], 10), Rational(q[1], 10)};
        REQUIRE(s.sites[0].field.evaluate(at) == s.sites[2].field.evaluate(at));
    }
    algvor::DiagramOptions opt;
    opt.eps = 0.1;
    const Diagram d = algvor::compute_diagram(s, opt);
    INFO("leaves " << d.stats.leaves << ", unresolved " << d.stats.unresolved);
    CHECK(d.stats.leaves < 150000); // 225897 before, 82692 after
    const Point2 special[4] = {{0, 0}, {0.8, 0}, {0.4, 0.8}, {0.4, -0.8}};
    for (const auto& v : d.vertices) {
        if (v.certificate != algvor::Certificate::unresolved)
            continue;
        double nearest = 1e300;
        for (const Point2& p : special)
            nearest = std::min(nearest, std::hypot(v.p[0] - p[0], v.p[1] - p[1]));
        INFO("unresolved at (" << v.p[0] << ", " << v.p[1] << ")");
        CHECK(nearest <= d.eps);
    }
    check_diagram_against_fields(s, d, 20000, test_seed(62));
}

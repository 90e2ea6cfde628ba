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

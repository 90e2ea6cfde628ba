// An implicit field and a field of another kind (explicit, or implicit with another g) tied
// on a split line: tied_on_segment (src/fields/difference.hpp) proves the tie, and the boxes
// along the line drop the dominated field as for two explicit fields. Before it, the review's
// impl_lin.json ((x+1)^2 + (y-1)^2 - z against the point (1, 1): bisector x = 0) and
// impl_cone_vs_circle.json (the cone of (-1, 1) against the circle of radius 0 at (1, 1))
// did not end (still running at 120 s, time in difference_roots <- two_field_star_pinches:
// every side on x = 0 bisected to the work limit, D zero throughout); now 0.03 s each.
// Registered with a TIMEOUT of 120 s (tests/pipeline/CMakeLists.txt): the hang fails it.
#include "pipeline_support.hpp"
#include "src/fields/difference.hpp"
#include "src/fields/field.hpp"
#include "src/io/verify.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

namespace {

const char* const lin =
    R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "implicit", "g": "(x+1)^2+(y-1)^2 - z"},
        {"type": "point", "p": [1, 1]}]})";
const char* const cone =
    R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "implicit", "g": "(x+1)^2+(y-1)^2 - z^2"},
        {"type": "circle", "c": [1, 1], "r": 0}]})";

// The diagram of the two sites: two cells of area 8 with the edge on x = 0, no vertex, few
// leaves (the polynomial (x+1)^2 + (y-1)^2 against the point: 511 leaves).
void check_halves(const char* text) {
    const algvor::Scene s = algvor::parse_scene(text);
    const algvor::Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves);
    CHECK(d.stats.leaves <= 2000);
    REQUIRE(d.cells.size() == 2);
    CHECK(std::fabs(d.cells[0].area - 8) < 1e-9);
    CHECK(std::fabs(d.cells[1].area - 8) < 1e-9);
    CHECK(d.vertices.empty());
    bool on_line = !d.edges.empty();
    for (const algvor::Edge& e : d.edges) {
        CHECK(e.sites == std::array<int, 2>{0, 1});
        for (const algvor::Point2& p : e.pts)
            on_line = on_line && p[0] == 0;
    }
    CHECK(on_line);
    const algvor::VerifyReport r = algvor::verify_diagram(s, d, 20000, pipeline::test_seed(77));
    INFO("verify: " << algvor::summary(r));
    CHECK(r.wrong == 0);
}

} // namespace

TEST_CASE("implicit against a point, tied on the split line x = 0", "[pipeline][implicit]") {
    check_halves(lin);
}

TEST_CASE("implicit cone against a circle of radius 0, tied on x = 0", "[pipeline][implicit]") {
    check_halves(cone);
}

TEST_CASE("tied_on_segment: proved on the bisector, not off it", "[pipeline][implicit]") {
    for (const char* text : {lin, cone}) {
        const algvor::Scene s = algvor::parse_scene(text);
        const algvor::FieldSet fs = algvor::make_fields(s, false);
        const algvor::Field &a = *fs.fields[0], &b = *fs.fields[1];
        // (Segments of boxes: on [-2, 2] the implicit range is not bounded, no proof.)
        CHECK(algvor::tied_on_segment(a, b, 0, 0.0, -1, 1));
        CHECK(algvor::tied_on_segment(b, a, 0, 0.0, 0.25, 0.5));
        CHECK_FALSE(algvor::tied_on_segment(a, b, 0, 0.5, -1, 1));
        CHECK_FALSE(algvor::tied_on_segment(a, b, 1, 0.0, -1, 1));
    }
    // The point moved off the mirror image: no tie anywhere on x = 0.
    const algvor::Scene s = algvor::parse_scene(
        R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "implicit", "g": "(x+1)^2+(y-1)^2 - z"},
            {"type": "point", "p": [0.9, 1.3]}]})");
    const algvor::FieldSet fs = algvor::make_fields(s, false);
    CHECK_FALSE(algvor::tied_on_segment(*fs.fields[0], *fs.fields[1], 0, 0.0, -1, 1));
}

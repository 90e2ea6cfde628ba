// A field that touches another along a curve: f_a - f_b = c g^2 with c > 0 (an anisotropic
// site whose M - I has rank one, at a point's location; polynomials x^2 + y^2 + (x - y)^2 or
// + (x^2 + y^2 - 1)^2 beside x^2 + y^2). f_a >= f_b everywhere, equal on g = 0 only, so the
// cell of a has no area: it is empty (FORMATS.md), and no edge or vertex names it. No box
// can sign f_a - f_b where the curve crosses it, so before the subdivision asked for this
// exactly (subdivision.cpp, touches_from_above), the boxes along the curve split down to
// the smallest size: through the CLI, on [-2, 2]^2 with the default eps, the anisotropic
// scene below ran past 60 s and 700 MB, the polynomial ones past 5 min and 2.5 GB (found by
// the issue-3 acceptance sweep); on the small domain here with eps 0.05, 321134 leaves and
// 13 s. Axis-parallel lines (M = diag(2, 1)) were already fine. Now 84 leaves.
#include "pipeline_support.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace pipeline;

namespace {

void check_touching(const std::string& json, int empty_site, long max_leaves) {
    INFO(json);
    const Scene s = algvor::parse_scene(json);
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves);
    CHECK(d.stats.leaves <= max_leaves);
    const Cell& c = d.cells[std::size_t(empty_site)];
    CHECK(c.polygons.empty());
    CHECK(c.area == 0);
    for (const algvor::Edge& e : d.edges)
        CHECK((e.sites[0] != empty_site && e.sites[1] != empty_site));
    for (const algvor::Vertex& v : d.vertices)
        for (int i : v.sites)
            CHECK(i != empty_site);
    check_diagram_against_fields(s, d, 4000, test_seed(77));
}

} // namespace

TEST_CASE("a field touching another along a line has an empty cell", "[pipeline][touching]") {
    SECTION("anisotropic M = [[2, -1], [-1, 2]] at a point's location, and a point") {
        check_touching(
            R"({"domain": [-0.25, 0.25, -0.25, 0.25], "eps": 0.05, "max_box": 0.1, "sites": [)"
            R"({"type": "point", "p": [0.01, 0.02]},)"
            R"({"type": "anisotropic", "p": [0.01, 0.02], "M": [[2, -1], [-1, 2]]},)"
            R"({"type": "point", "p": [0.2, -0.2]}]})",
            1, 2000);
    }
    SECTION("polynomials x^2 + y^2 and x^2 + y^2 + (x - y)^2, the line through the corners") {
        check_touching(
            R"({"domain": [-0.25, 0.25, -0.25, 0.25], "eps": 0.05, "max_box": 0.1, "sites": [)"
            R"({"type": "polynomial", "f": "x^2 + y^2 + (x - y)^2"},)"
            R"({"type": "polynomial", "f": "x^2 + y^2"},)"
            R"({"type": "point", "p": [0.2, -0.2]}]})",
            0, 2000);
    }
}

TEST_CASE("a field touching another along a circle has an empty cell", "[pipeline][touching]") {
    check_touching(
        R"({"domain": [-2, 2, -2, 2], "eps": 0.05, "max_box": 0.5, "sites": [)"
        R"({"type": "polynomial", "f": "x^2 + y^2"},)"
        R"({"type": "polynomial", "f": "x^2 + y^2 + (x^2 + y^2 - 1)^2"},)"
        R"({"type": "point", "p": [1.8, 1.8]}]})",
        1, 5000);
}

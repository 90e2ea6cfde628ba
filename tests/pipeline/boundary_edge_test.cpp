// Bisectors that lie on the domain's boundary, for fields whose bisectors are lines but which
// CGAL cannot take: anisotropic sites of one M, Moebius sites of one v, polynomial fields
// with the same non-linear part. Site 0 lies inside the unit square, site 1 is its mirror
// image about the side x = 0, site 2 is further right. FORMATS.md: the Voronoi edge of sites
// 0 and 1 is the piece of their bisector, x = 0, where they are least: here the whole left
// side, an edge of length 1 (cell 1 has no area in the domain, so it is empty). Checked
// against the exact fields (Polynomial::evaluate in Q), not the pipeline: every point of the
// reported edge is on the bisector (f0 = f1 exactly) and on x = 0, and at 65 points of the side
// sites 0 and 1 are least. Before the exact leaves drew arcs on the domain's boundary
// (src/mesh/degenerate.cpp) the edge was missing in all three scenes.
#include "pipeline_support.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace pipeline;

namespace {

void check_left_side_edge(const std::string& json) {
    INFO(json);
    const Scene s = algvor::parse_scene(json);
    const Diagram d = algvor::compute_diagram(s, {});
    const algvor::Polynomial &f0 = s.sites[0].field, &f1 = s.sites[1].field,
                             &f2 = s.sites[2].field;
    // The independent answer: sites 0 and 1 are least along the whole side x = 0.
    for (int k = 0; k <= 64; ++k) {
        const Rational q[2] = {Rational(0), Rational(k, 64)};
        const Rational v0 = f0.evaluate(q);
        REQUIRE(v0 == f1.evaluate(q));
        REQUIRE(v0 < f2.evaluate(q));
    }
    double length = 0;
    int pieces = 0;
    for (const algvor::Edge& e : d.edges) {
        if (e.sites != std::array<int, 2>{0, 1})
            continue;
        ++pieces;
        for (std::size_t k = 0; k < e.pts.size(); ++k) {
            const Rational q[2] = {Rational::from_double(e.pts[k][0]),
                                   Rational::from_double(e.pts[k][1])};
            CHECK(e.pts[k][0] == 0.0);
            CHECK(f0.evaluate(q) == f1.evaluate(q));
            if (k > 0)
                length += std::hypot(e.pts[k][0] - e.pts[k - 1][0], e.pts[k][1] - e.pts[k - 1][1]);
        }
    }
    CHECK(pieces == 1);
    CHECK(std::fabs(length - 1.0) <= 1e-12);
    CHECK(d.cells[1].polygons.empty());
    CHECK(d.cells[1].area == 0);
    CHECK(std::fabs(total_area(d) - 1.0) <= 1e-12);
    CHECK(structure_problems(d, s.sites.size()).empty());
}

} // namespace

TEST_CASE("a bisector of linear fields along the domain's boundary is an edge",
          "[pipeline][boundary]") {
    SECTION("anisotropic sites of one diagonal M") {
        check_left_side_edge(
            R"({"domain": [0, 1, 0, 1], "sites": [
                {"type": "anisotropic", "p": [0.25, 0.5], "M": [[2, 0], [0, 0.5]]},
                {"type": "anisotropic", "p": [-0.25, 0.5], "M": [[2, 0], [0, 0.5]]},
                {"type": "anisotropic", "p": [0.75, 0.5], "M": [[1, 0.25], [0.25, 1]]}]})");
    }
    SECTION("Moebius sites of one v") {
        check_left_side_edge(R"({"domain": [0, 1, 0, 1], "sites": [
                {"type": "moebius", "p": [0.25, 0.5], "v": 1.5, "w": 0.1},
                {"type": "moebius", "p": [-0.25, 0.5], "v": 1.5, "w": 0.1},
                {"type": "moebius", "p": [0.75, 0.5], "v": 1, "w": 0}]})");
    }
    SECTION("polynomial fields with one quartic part") {
        check_left_side_edge(R"({"domain": [0, 1, 0, 1], "sites": [
                {"type": "polynomial", "f": "(x-1/4)^2 + (y-1/2)^4"},
                {"type": "polynomial", "f": "(x+1/4)^2 + (y-1/2)^4"},
                {"type": "point", "p": [0.75, 0.5]}]})");
    }
}

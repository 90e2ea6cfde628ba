// Implicit sites whose bisector lies on a split line of the subdivision or runs through its
// dyadic corners (mirror-symmetric placements): the diagram must tile the domain, put every
// sample farther than 2 eps from its cell's boundary in the cell of the nearest circle (by
// the closed form |q - c| - r in long double, independent of src/fields), and, for a bisector
// on a split line, stay as small as a generic placement (before the tie was detected:
// 16388 leaves and 52 s for the first scene; the same pair shifted off the line: 461).
#include "pipeline_support.hpp"
#include "src/io/verify.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace pipeline;

namespace {

// The shared closed-form check (pipeline_support.hpp), and the independent verifier agrees
// (src/io/verify.hpp).
void check_circles(const Scene& s, const Diagram& d, const std::vector<Circle>& c,
                   int samples = 20000) {
    pipeline::check_circles(s, d, c, samples, test_seed(900));
    const algvor::VerifyReport r = algvor::verify_diagram(s, d, samples, test_seed(901));
    INFO("verify: " << algvor::summary(r));
    CHECK(r.wrong == 0);
}

// Whether some edge of sites {a, b} has all its points on the line x = c.
bool edge_on_vertical(const Diagram& d, int a, int b, double c) {
    for (const algvor::Edge& e : d.edges) {
        if (e.sites != std::array<int, 2>{a, b})
            continue;
        bool on = true;
        for (const Point2& p : e.pts)
            on = on && p[0] == c;
        if (on)
            return true;
    }
    return false;
}

} // namespace

TEST_CASE("a bisector of two circles on the first split line", "[pipeline][implicit]") {
    const Scene s = algvor::parse_scene(
        R"({"domain": [-1, 2, -1, 2], "sites": [{"type": "circle", "c": [0, 0], "r": 0.1},
            {"type": "circle", "c": [1, 0], "r": 0.1}]})");
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves);
    CHECK(d.stats.leaves <= 2000);
    CHECK(edge_on_vertical(d, 0, 1, 0.5));
    CHECK(d.cells[0].polygons.size() == 1);
    CHECK(d.cells[1].polygons.size() == 1);
    check_circles(s, d, {{0, 0, 0.1L}, {1, 0, 0.1L}});
}

TEST_CASE("a 3 x 3 grid of equal circles: bisectors on split lines", "[pipeline][implicit]") {
    std::string sites;
    std::vector<Circle> c;
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            sites += (sites.empty() ? "" : ", ") + std::string(R"({"type": "circle", "c": [)") +
                     std::to_string(i) + ", " + std::to_string(j) + R"(], "r": 0.1})";
            c.push_back({(long double)i, (long double)j, 0.1L});
        }
    const Scene s =
        algvor::parse_scene(R"({"domain": [-1, 3, -1, 3], "sites": [)" + sites + "]}");
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves);
    // Generic placements of nine circles take about 2000 leaves; the four vertices where four
    // circles meet are refined to the size limit (no exact rung for implicit fields).
    CHECK(d.stats.leaves <= 6000);
    for (const algvor::Cell& cell : d.cells)
        CHECK(cell.polygons.size() == 1);
    check_circles(s, d, c);
}

TEST_CASE("a bisector of two circles through dyadic corners (the diagonal)",
          "[pipeline][implicit]") {
    // Not bounded in leaves yet: the leaves along the diagonal have zeros at their corners,
    // which the leaf analysis cannot take, so they go to fallback stars at eps.
    const Scene s = algvor::parse_scene(
        R"({"domain": [-1, 1, -1, 1], "sites": [{"type": "circle", "c": [0.5, 0.5], "r": 0.1},
            {"type": "circle", "c": [-0.5, -0.5], "r": 0.1}]})");
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves);
    // Fewer samples: the cells' boundaries have a point per leaf side along the diagonal.
    check_circles(s, d, {{0.5L, 0.5L, 0.1L}, {-0.5L, -0.5L, 0.1L}}, 4000);
}

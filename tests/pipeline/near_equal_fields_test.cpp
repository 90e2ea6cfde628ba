// Two explicit fields that differ by far less than their rounding (review 2026-12-25, r3):
// f_1 - f_0 = c (x - 1)(y - b) with c = 1e-12, or 2.2e-17 for an anisotropic site against the
// polynomial written the same way but for one decimal ("0.6" exactly against 2 * 0.3 as a
// double). Their patches' difference is noise everywhere; every box went down to min_box
// (73 s and 213070 `unresolved` two-site vertices for the anisotropic pair, 75498 for b =
// -0.3, 151016 edges). Checked against the closed form: no vertex is `unresolved`, every edge
// point lies within eps of the lines x = 1 or y = b, each cell's area is the exact one within
// the edges' tolerance, and samples away from the lines lie in the cell of the lesser field.
#include "pipeline_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace pipeline;

namespace {

struct NearEqual {
    const char* name;
    const char* json;
    double b;    ///< the bisector is the lines x = 1 and y = b
    int smaller; ///< the site whose field is less where (x - 1)(y - b) > 0
};

} // namespace

TEST_CASE("nearly equal fields: the bisector's two lines, no unresolved vertex", "[near_equal]") {
    const NearEqual scenes[] = {
        {"1e-12 (x - 1)(y - 1)",
         R"js({"domain": [-2, 2, -2, 2], "sites": [{"type": "polynomial", "f": "x^2+y^2"},
             {"type": "polynomial", "f": "x^2+y^2+1/1000000000000*(x-1)*(y-1)"}]})js",
         1, 0},
        {"1e-12 (x - 1)(y + 0.3)",
         R"js({"domain": [-2, 2, -2, 2], "sites": [{"type": "polynomial", "f": "x^2+y^2"},
             {"type": "polynomial", "f": "x^2+y^2+1/1000000000000*(x-1)*(y+0.3)"}]})js",
         -0.3, 0},
        // f_0 - f_1 = (2 * double(0.3) - 3/5)(x - 1)(y - 1), the factor -2.2e-17: f_0 is less
        // where (x - 1)(y - 1) > 0.
        {"anisotropic against its polynomial",
         R"js({"domain": [-2, 2, -2, 2], "sites": [{"type": "anisotropic", "p": [1, 1],
             "M": [[2, 0.3], [0.3, 0.5]]},
             {"type": "polynomial", "f": "2*(x-1)^2+0.6*(x-1)*(y-1)+0.5*(y-1)^2"}]})js",
         1, 0},
    };
    for (const NearEqual& sc : scenes) {
        INFO(sc.name);
        const Scene s = algvor::parse_scene(sc.json);
        const Diagram d = algvor::compute_diagram(s, {});
        const double eps = d.eps;
        CHECK(d.stats.unresolved == 0);
        CHECK(std::count_if(d.vertices.begin(), d.vertices.end(), [](const algvor::Vertex& v) {
                  return v.certificate == algvor::Certificate::unresolved;
              }) == 0);
        double worst = 0;
        for (const algvor::Edge& e : d.edges)
            for (const algvor::Point2& q : e.pts)
                worst = std::max(worst, std::min(std::fabs(q[0] - 1), std::fabs(q[1] - sc.b)));
        INFO("farthest edge point from the lines: " << worst);
        CHECK(worst <= eps);
        // (x - 1)(y - b) > 0 on [-2, 1] x [-2, b] and [1, 2] x [b, 2].
        const double exact = 3 * (sc.b + 2) + 1 * (2 - sc.b);
        // The edges' tolerance along the lines' length in the domain (8): a bound, not a fit.
        for (const algvor::Cell& c : d.cells) {
            const double want = c.site == sc.smaller ? exact : 16 - exact;
            INFO("cell " << c.site << " area " << c.area << ", exact " << want);
            CHECK(std::fabs(c.area - want) <= 8 * eps);
        }
        check_diagram_against_fields(s, d, 20000, test_seed(901));
    }
}

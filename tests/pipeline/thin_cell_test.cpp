// A thin cell across a fallback leaf: QA's random circle scene n = 300 seed 4, where circle
// 242 sticks out of circle 13 by 9.5e-5 (|c13 - c242| - (r13 - r242)), so that its
// Apollonius cell is the inside of a thin hyperbola branch, a horn about 4e-4 wide where it
// crosses a leaf of side 2^-10 diagonally. That leaf held two fields, was not a graph of
// either axis (the horn's two sides), stopped at eps as a fallback star, and the star
// joined the horn's two pieces and the two pieces of circle 13's cell at the leaf's centre:
// cell 242 came out as two polygons touching at a point, with no vertex or statistic saying
// so, and verify passed (the pinch is thinner than what its samples hit).
//
// Independent answers: the distance |q - c| - r in long double (not src/fields), the horn's
// axis (the ray from c242 away from c13, on which d242 - d13 is the constant
// r13 - r242 - |c13 - c242| = -9.5e-5) and the leaf corner where the star pinched it.
#include "pipeline_support.hpp"
#include "src/io/verify.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace pipeline;

namespace {

// The shared closed-form check (pipeline_support.hpp), and the verifier agrees. `judged`: the
// fraction of samples farther than 2 eps from the boundaries (the horn's domain is 1/16 wide).
void check_tiling(const Scene& s, const Diagram& d, const std::vector<Circle>& c, int samples,
                  double judged) {
    check_circles(s, d, c, samples, test_seed(1300), judged);
    const algvor::VerifyReport r = algvor::verify_diagram(s, d, samples, test_seed(1301));
    INFO("verify: " << algvor::summary(r));
    CHECK(r.wrong == 0);
}

// Circle 13 and circle 242 of QA's scene: the doubles of the scene's JSON numbers.
const Circle big{(long double)-1.1195529392396266, (long double)-1.4958024806673156,
                 (long double)0.043382416134526855};
const Circle horn{(long double)-1.0969839387830151, (long double)-1.5087793409942067,
                  (long double)0.017443529552614745};

// The corner of the leaf of side 2^-10 where the star pinched the horn.
const Point2 neck{-1.09619140625, -1.50927734375};

// The horn's true cell is connected: on its axis from c242 outwards (through the neck's
// leaf) circle 242 is nearer than circle 13 by 9.5e-5, and at the neck point by 9.4e-5,
// far above the long double rounding (about 1e-19 here).
void check_horn_axis() {
    const long double dx = horn.x - big.x, dy = horn.y - big.y, l = std::hypot(dx, dy);
    for (int k = 0; k <= 100; ++k) {
        const long double t = 0.003L * k / 100; // past the neck's leaf (1.3e-3 from c242)
        const Point2 q{double(horn.x + t * dx / l), double(horn.y + t * dy / l)};
        INFO("axis point " << q[0] << ", " << q[1]);
        CHECK(horn.distance(q) - big.distance(q) < -9e-5L);
    }
    INFO("neck point");
    CHECK(horn.distance(neck) - big.distance(neck) < -9e-5L);
}

} // namespace

TEST_CASE("a horn-shaped Apollonius cell across a fallback leaf stays one polygon",
          "[pipeline][implicit]") {
    check_horn_axis();
    // The two circles on the part of QA's domain around the horn's tip, with its eps and
    // max_box (the same dyadic split lines: the domain's corners are multiples of 2^-4).
    const std::string json = R"({"domain": [-1.125, -1.0625, -1.53125, -1.46875],
        "eps": 0.001, "max_box": 0.05, "sites": [
        {"type": "circle", "c": [-1.1195529392396266, -1.4958024806673156],
         "r": 0.043382416134526855},
        {"type": "circle", "c": [-1.0969839387830151, -1.5087793409942067],
         "r": 0.017443529552614745}]})";
    const Scene s = algvor::parse_scene(json);
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves << ", unresolved " << d.stats.unresolved);
    // One polygon each, no hole, and no vertex: two circles have none.
    REQUIRE(d.cells.size() == 2);
    CHECK(d.cells[0].polygons.size() == 1);
    CHECK(d.cells[1].polygons.size() == 1);
    for (const algvor::Cell& c : d.cells)
        for (const Polygon& p : c.polygons)
            CHECK(p.holes.empty());
    CHECK(d.vertices.empty());
    check_tiling(s, d, {big, horn}, 20000, 0.9);
}

TEST_CASE("QA's random circle scene n = 300 seed 4: cell 242 is one polygon",
          "[pipeline][implicit]") {
    const std::string json = algvor::random_scene_json("circle", 300, 4, {-2, 2, -2, 2});
    const Scene s = algvor::parse_scene(json);
    REQUIRE(s.sites.size() == 300);
    std::vector<Circle> c;
    for (const algvor::Site& site : s.sites) {
        REQUIRE(site.type == algvor::SiteType::circle);
        const algvor::ImplicitSite& is = *site.implicit;
        // Each is the double of the scene's text, exactly (FORMATS.md): no rounding here.
        c.push_back({(long double)is.cx.to_double_down(), (long double)is.cy.to_double_down(),
                     (long double)is.r.to_double_down()});
    }
    // The scene is QA's: circles 13 and 242 are the two above.
    REQUIRE((c[13].x == big.x && c[13].y == big.y && c[13].r == big.r));
    REQUIRE((c[242].x == horn.x && c[242].y == horn.y && c[242].r == horn.r));
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves << ", unresolved " << d.stats.unresolved);
    CHECK(d.cells[242].polygons.size() == 1);
    check_tiling(s, d, c, 20000, 0.95);
}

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
#include "src/fields/field.hpp"
#include "src/io/verify.hpp"
#include "src/mesh/faces.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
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

// Sign changes of D around the boundary of [x0, x1] x [y0, y1], sampled (counter-clockwise,
// `n` steps per side, exact zeros skipped): a lower bound on the true count wherever no two
// crossings fall between neighbouring samples.
int sampled_sign_changes(const std::function<long double(long double, long double)>& D,
                         long double x0, long double x1, long double y0, long double y1,
                         int n = 1000) {
    const long double cx[4] = {x0, x1, x1, x0}, cy[4] = {y0, y0, y1, y1};
    int changes = 0, first = 0, last = 0;
    for (int side = 0; side < 4; ++side)
        for (int k = 0; k < n; ++k) {
            const long double t = (long double)k / n;
            const long double x = cx[side] + t * (cx[(side + 1) % 4] - cx[side]),
                              y = cy[side] + t * (cy[(side + 1) % 4] - cy[side]);
            const long double v = D(x, y);
            const int sv = v > 0 ? 1 : v < 0 ? -1 : 0;
            if (sv == 0)
                continue;
            if (first == 0)
                first = sv;
            else if (sv != last)
                ++changes;
            last = sv;
        }
    return changes + (first != 0 && last != first);
}

// two_field_star_pinches of the scene's two fields on box b; where it says so, the sampled
// difference D must change sign at least four times around b (checked).
bool said_to_pinch(const algvor::FieldSet& fs, const algvor::Box& b,
                   const std::function<long double(long double, long double)>& D) {
    const bool p = algvor::two_field_star_pinches(b, *fs.fields[0], *fs.fields[1],
                                                  fs.fields[0]->on_box(b), fs.fields[1]->on_box(b));
    if (p) {
        INFO("box " << b.lo[0] << " " << b.lo[1]);
        CHECK(sampled_sign_changes(D, b.lo[0], b.hi[0], b.lo[1], b.hi[1]) >= 4);
    }
    return p;
}

} // namespace

// The subdivision splits a two-field box at eps whose fallback star would pinch (faces.hpp:
// two_field_star_pinches) instead of making it a fallback leaf. What it says is checked
// against the signs of the closed-form difference sampled around each box: where it says
// four crossings or more, there are; and it says so on the horn's neck leaf (implicit
// fields: enclosures) and on the leaf of a true node of a polynomial bisector (patches).
TEST_CASE("two_field_star_pinches: four certain side crossings, against sampled signs",
          "[pipeline][implicit]") {
    {
        const std::string json = R"({"domain": [-1.125, -1.0625, -1.53125, -1.46875],
            "eps": 0.001, "max_box": 0.05, "sites": [
            {"type": "circle", "c": [-1.1195529392396266, -1.4958024806673156],
             "r": 0.043382416134526855},
            {"type": "circle", "c": [-1.0969839387830151, -1.5087793409942067],
             "r": 0.017443529552614745}]})";
        const Scene s = algvor::parse_scene(json);
        const algvor::FieldSet fs = algvor::make_fields(s, false);
        auto D = [](long double x, long double y) -> long double {
            return (std::hypot(x - horn.x, y - horn.y) - horn.r) -
                   (std::hypot(x - big.x, y - big.y) - big.r);
        };
        // The 2^-10 leaves of the domain (64 x 64), as the subdivision cuts it.
        const double h = 0x1p-10;
        int said = 0;
        bool neck_said = false;
        for (int i = 0; i < 64; ++i)
            for (int j = 0; j < 64; ++j) {
                const algvor::Box b{2, {-1.125 + i * h, -1.53125 + j * h, 0},
                                    {-1.125 + (i + 1) * h, -1.53125 + (j + 1) * h, 0}};
                if (!said_to_pinch(fs, b, D))
                    continue;
                ++said;
                neck_said = neck_said || (b.lo[0] < neck[0] && neck[0] < b.hi[0] &&
                                          b.lo[1] < neck[1] && neck[1] < b.hi[1]);
            }
        INFO("boxes said to pinch: " << said);
        CHECK(neck_said);
    }
    {
        // degenerate_test's polynomial pair: f_0 - f_1 = (x - y) ((x + y - 2) - 2 (x + y)
        // (x^2 + y^2)), whose two branches cross on the diagonal at t = -0.7607 (8 t^3 -
        // 2 t + 2 = 0): an X. Boxes of side 2^-10 around it, off the diagonal's corners.
        const std::string json = R"({"domain": [-2, 2, -2, 2], "sites": [
            {"type": "polynomial", "f": "(x-1)^2 + 2*y^4"},
            {"type": "polynomial", "f": "2*x^4 + (y-1)^2"}]})";
        const Scene s = algvor::parse_scene(json);
        const algvor::FieldSet fs = algvor::make_fields(s, false);
        auto D = [](long double x, long double y) -> long double {
            return ((x - 1) * (x - 1) + 2 * y * y * y * y) - (2 * x * x * x * x + (y - 1) * (y - 1));
        };
        long double lo = -0.8L, hi = -0.7L; // the node, by bisection in long double
        auto n = [](long double t) { return 8 * t * t * t - 2 * t + 2; };
        for (int k = 0; k < 100; ++k) {
            const long double m = 0.5L * (lo + hi);
            (n(lo) < 0) == (n(m) < 0) ? lo = m : hi = m;
        }
        const double t = double(lo), h = 0x1p-10;
        int said = 0;
        bool node_said = false;
        for (int i = -4; i <= 4; ++i)
            for (int j = -4; j <= 4; ++j) {
                // Shifted by a third of a box in x: the diagonal crosses open sides.
                const double x0 = t + (i - 0.5 + 1.0 / 3) * h, y0 = t + (j - 0.5) * h;
                const algvor::Box b{2, {x0, y0, 0}, {x0 + h, y0 + h, 0}};
                if (!said_to_pinch(fs, b, D))
                    continue;
                ++said;
                node_said = node_said || (i == 0 && j == 0);
            }
        INFO("boxes said to pinch: " << said);
        CHECK(node_said);
    }
}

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

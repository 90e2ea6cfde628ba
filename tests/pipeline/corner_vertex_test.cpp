// A simple vertex of three curved fields exactly on a corner of the subdivision: the centre
// of [-2, 2]^2 (on both split lines at every level) or the dyadic point (1/2, 1/4). The leaf
// analysis refuses bisector zeros at a box's corner, so every box around such a vertex is
// split to the size limit and ends as a fallback star, whose junction was reported
// `unresolved` (the same sites moved off the split lines: one `interval` vertex). Now a
// fallback leaf whose corner (or simplest rational point) has three fields exactly equal and
// least, with a nonzero Jacobian of their two bisectors there, reports that point as the
// three sites' vertex (certificate `ball`: FORMATS reserves `exact` for four or more).
//
// Independent answer: the sites are placed at offsets from c whose distances are equal by
// construction (l_4 offsets (1, 0), (0, 1), (-1, 0): all 1; (1, 1), (-1, 1), (1, -1): all 2;
// a point at (1, 0), an l_4 site at (0, 1), an anisotropic site diag(1, 2) at (-1, 0): all
// 1), checked below from the closed forms (not src/fields); the true vertex is c, exactly a
// double; the cells are sampled against the exact argmin of the fields.
#include "pipeline_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

using namespace pipeline;

namespace {

struct Site {
    std::string type; // "lp4", "point", "aniso12" (M = diag(1, 2)), "aniso21" (diag(2, 1))
    double dx, dy;    // offset from the centre c
};

// The field's value at c, from its closed form (offset o = c - p = -(dx, dy)).
double value_at_centre(const Site& s) {
    const double x = -s.dx, y = -s.dy;
    if (s.type == "lp4")
        return x * x * x * x + y * y * y * y;
    if (s.type == "point")
        return x * x + y * y;
    if (s.type == "aniso12")
        return x * x + 2 * y * y;
    return 2 * x * x + y * y; // aniso21
}

std::string site_json(const Site& s, double cx, double cy) {
    char p[96];
    std::snprintf(p, sizeof p, "[%.17g, %.17g]", cx + s.dx, cy + s.dy);
    if (s.type == "lp4")
        return std::string(R"({"type": "lp", "exponent": 4, "p": )") + p + "}";
    if (s.type == "point")
        return std::string(R"({"type": "point", "p": )") + p + "}";
    return std::string(R"({"type": "anisotropic", "p": )") + p + R"(, "M": )" +
           (s.type == "aniso12" ? "[[1, 0], [0, 2]]" : "[[2, 0], [0, 1]]") + "}";
}

void check_corner_vertex(const std::vector<Site>& sites, double cx, double cy,
                         const char* domain) {
    // The construction: all three fields equal at c.
    for (const Site& s : sites)
        REQUIRE(value_at_centre(s) == value_at_centre(sites[0]));
    std::string json = std::string(R"({"domain": )") + domain + R"(, "sites": [)";
    for (std::size_t i = 0; i < sites.size(); ++i)
        json += (i ? ", " : "") + site_json(sites[i], cx, cy);
    json += "]}";
    INFO(json);
    const Scene s = algvor::parse_scene(json);
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves << ", unresolved " << d.stats.unresolved);
    REQUIRE(d.vertices.size() == 1);
    const algvor::Vertex& v = d.vertices[0];
    CHECK(v.sites == std::vector<int>{0, 1, 2});
    CHECK(v.certificate != algvor::Certificate::unresolved);
    CHECK(v.certificate != algvor::Certificate::exact); // three sites: an ordinary vertex
    // On a corner the vertex is that exact point; inside a leaf, within its enclosure.
    CHECK(std::fabs(v.p[0] - cx) <= 1e-12);
    CHECK(std::fabs(v.p[1] - cy) <= 1e-12);
    CHECK(d.stats.unresolved == 0);
    check_diagram_against_fields(s, d, 20000, test_seed(91));
}

const std::vector<Site> lp4_general{{"lp4", 1, 0}, {"lp4", 0, 1}, {"lp4", -1, 0}};
const std::vector<Site> lp4_diagonal{{"lp4", 1, 1}, {"lp4", -1, 1}, {"lp4", 1, -1}};
const std::vector<Site> mixed{{"point", 1, 0}, {"lp4", 0, 1}, {"aniso12", -1, 0}};
// The mixed triple rotated by 90 degrees about c: (x, y) -> (-y, x), M = diag(2, 1).
const std::vector<Site> mixed_rotated{{"point", 0, 1}, {"lp4", -1, 0}, {"aniso21", 0, -1}};

} // namespace

TEST_CASE("a three-site vertex of curved fields at the domain's centre",
          "[pipeline][degenerate][corner]") {
    SECTION("l_4, general") { check_corner_vertex(lp4_general, 0, 0, "[-2, 2, -2, 2]"); }
    SECTION("l_4, diagonal") { check_corner_vertex(lp4_diagonal, 0, 0, "[-2, 2, -2, 2]"); }
    SECTION("point, l_4, anisotropic") { check_corner_vertex(mixed, 0, 0, "[-2, 2, -2, 2]"); }
    SECTION("the same rotated by 90 degrees") {
        check_corner_vertex(mixed_rotated, 0, 0, "[-2, 2, -2, 2]");
    }
}

TEST_CASE("a three-site vertex of curved fields at a dyadic point off the centre",
          "[pipeline][degenerate][corner]") {
    SECTION("l_4, general") { check_corner_vertex(lp4_general, 0.5, 0.25, "[-2, 2, -2, 2]"); }
    SECTION("l_4, diagonal, translated domain") {
        check_corner_vertex(lp4_diagonal, 0.5, 0.25, "[-1.5, 2.5, -1.75, 2.25]");
    }
    SECTION("point, l_4, anisotropic") {
        check_corner_vertex(mixed, 0.5, 0.25, "[-2, 2, -2, 2]");
    }
}

TEST_CASE("the same vertex inside a leaf (control)", "[pipeline][degenerate][corner]") {
    check_corner_vertex(lp4_general, 0, 0, "[-2.1, 1.9, -1.7, 2.3]");
    check_corner_vertex(mixed, 0, 0, "[-2.1, 1.9, -1.7, 2.3]");
}

// A fourth field equal to the least at the point but tangent to one of them there: f_3 =
// f_0 + |q - c|^2 >= f_0 everywhere (equal at c only), so its cell is empty and it is no site
// of the vertex at c, though four fields are equal and least there. It was listed as one,
// certificate `exact` (four equal fields at the simplest rational point, and at the
// algebraic search's point). Now only fields whose cells reach the point are its sites
// (exact gradients there, faces.cpp); the tangency leaves it undecided: no exact claim.
TEST_CASE("a field tangent to the least at a degenerate point is no site of it",
          "[pipeline][degenerate][corner]") {
    struct Case {
        const char* json;
    };
    const Case cases[] = {
        // l_4 sites at (1, 0), (0, 1), (-1, 0): all 1 at 0; f_3 = f_0 + x^2 + y^2.
        {R"~({"domain": [-2.1, 1.9, -1.7, 2.3], "sites": [
            {"type": "lp", "exponent": 4, "p": [1, 0]}, {"type": "lp", "exponent": 4, "p": [0, 1]},
            {"type": "lp", "exponent": 4, "p": [-1, 0]},
            {"type": "polynomial", "f": "(x-1)^4 + y^4 + x^2 + y^2"}]})~"},
        {R"~({"domain": [-2, 2, -2, 2], "sites": [
            {"type": "lp", "exponent": 4, "p": [1, 0]}, {"type": "lp", "exponent": 4, "p": [0, 1]},
            {"type": "lp", "exponent": 4, "p": [-1, 0]},
            {"type": "polynomial", "f": "(x-1)^4 + y^4 + x^2 + y^2"}]})~"},
        // Points at distance 5 from 0; f_3 = f_0 + 0.01 |q|^2.
        {R"~({"domain": [-6.3, 5.7, -5.1, 6.9], "sites": [
            {"type": "point", "p": [3, 4]}, {"type": "point", "p": [-3, 4]},
            {"type": "point", "p": [0, -5]},
            {"type": "polynomial", "f": "(x-3)^2 + (y-4)^2 + 0.01*(x^2 + y^2)"}]})~"},
    };
    for (const Case& c : cases) {
        INFO(c.json);
        const Scene s = algvor::parse_scene(c.json);
        const Diagram d = algvor::compute_diagram(s, {});
        CHECK(d.cells[3].area == 0);
        for (const algvor::Vertex& v : d.vertices) {
            INFO("vertex (" << v.p[0] << ", " << v.p[1] << "), " << v.sites.size() << " sites");
            CHECK(std::find(v.sites.begin(), v.sites.end(), 3) == v.sites.end());
            CHECK(v.certificate != algvor::Certificate::exact);
            // The true vertex is 0, of sites 0, 1, 2.
            CHECK(std::hypot(v.p[0], v.p[1]) <= d.eps);
            CHECK(v.sites == std::vector<int>{0, 1, 2});
        }
        check_diagram_against_fields(s, d, 20000, test_seed(92));
    }
}

// The same with circle sites (the Apollonius rung): points at (1, 0), (0, 1), (-1, 0) and the
// circle of centre (2, 0) and radius 1, all at distance 1 from 0. The circle passes through
// (1, 0) and is seen from 0 in that point's direction: |q - (2, 0)| - 1 <= |q - (1, 0)|
// everywhere (triangle inequality), so site 0's cell is empty; it was listed as a site of an
// `exact` vertex of four. Now no exact claim lists it.
TEST_CASE("a circle nested in another at an Apollonius point is no site of it",
          "[pipeline][degenerate][corner][circle]") {
    for (const char* domain : {"[-2.1, 1.9, -1.7, 2.3]", "[-2, 2, -2, 2]"}) {
        // eps 0.01: the tie of the nested pair along y = 0 makes thin boxes (60 s at 0.001).
        const std::string json = std::string(R"({"domain": )") + domain + R"(, "eps": 0.01, "sites": [
            {"type": "circle", "c": [1, 0], "r": 0}, {"type": "circle", "c": [0, 1], "r": 0},
            {"type": "circle", "c": [-1, 0], "r": 0}, {"type": "circle", "c": [2, 0], "r": 1}]})";
        INFO(json);
        const Scene s = algvor::parse_scene(json);
        const Diagram d = algvor::compute_diagram(s, {});
        CHECK(d.cells[0].area <= d.eps); // empty, up to a sliver along the tie y = 0
        for (const algvor::Vertex& v : d.vertices) {
            INFO("vertex (" << v.p[0] << ", " << v.p[1] << "), " << v.sites.size() << " sites");
            CHECK(std::hypot(v.p[0], v.p[1]) <= d.eps);
            if (v.certificate == algvor::Certificate::exact)
                CHECK(std::find(v.sites.begin(), v.sites.end(), 0) == v.sites.end());
        }
    }
}

// Cells that are not discs: Moebius and anisotropic scenes built so that cells have holes or
// come in several pieces, whose shapes are known in closed form. Each must come out as that
// many polygons with that many holes, the areas must sum to the domain, samples must agree
// with the exact argmin, and where the bisector is a circle its polygon must follow it
// within eps.
#include "pipeline_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>
#include <string>

using namespace pipeline;

namespace {

struct Shape {
    std::size_t polygons = 0;
    std::size_t holes = 0;
};

Shape shape(const Cell& c) {
    Shape s{c.polygons.size(), 0};
    for (const Polygon& p : c.polygons)
        s.holes += p.holes.size();
    return s;
}

struct Run {
    Scene scene;
    Diagram diagram;
};

Run run(const std::string& json) {
    Run r{algvor::parse_scene(json), {}};
    r.diagram = algvor::compute_diagram(r.scene, {});
    return r;
}

// Largest deviation of the ring's vertices from the circle |q - c| = rad.
double circle_deviation(const Ring& ring, Point2 c, double rad) {
    double dev = 0;
    for (const Point2& q : ring.pts)
        dev = std::max(dev, std::fabs(std::hypot(q[0] - c[0], q[1] - c[1]) - rad));
    return dev;
}

constexpr double pi = 3.14159265358979323846;

} // namespace

TEST_CASE("Moebius: a site of large v inside the cell of a site of small v makes a hole",
          "[pipeline][topology][moebius]") {
    // f_A = |q|^2, f_B = 4 |q - (0.3, 0)|^2: f_B < f_A inside the Apollonius circle of
    // centre (0.4, 0) and radius 0.2. B's cell is that disc; A's cell is the rest, with a hole.
    const Run r = run(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "moebius", "p": [0, 0], "v": 1, "w": 0},
        {"type": "moebius", "p": [0.3, 0], "v": 4, "w": 0}]})");
    const Diagram& d = r.diagram;
    check_diagram_against_fields(r.scene, d, 20000, test_seed(1));
    REQUIRE(d.cells.size() == 2);
    CHECK(shape(d.cells[0]).polygons == 1);
    CHECK(shape(d.cells[0]).holes == 1);
    CHECK(shape(d.cells[1]).polygons == 1);
    CHECK(shape(d.cells[1]).holes == 0);
    const Point2 c{0.4, 0};
    const double rad = 0.2;
    INFO("area of the disc cell " << d.cells[1].area << ", pi r^2 " << pi * rad * rad);
    CHECK(std::fabs(d.cells[1].area - pi * rad * rad) <= 2 * pi * rad * d.eps);
    if (shape(d.cells[1]).polygons == 1) {
        CHECK(circle_deviation(d.cells[1].polygons[0].outer, c, rad) <= d.eps);
    }
    if (shape(d.cells[0]).holes == 1) {
        CHECK(circle_deviation(d.cells[0].polygons[0].holes[0], c, rad) <= d.eps);
    }
    // The graph: one closed edge between the two sites, no vertex.
    CHECK(d.vertices.empty());
    for (const algvor::Edge& e : d.edges)
        CHECK(e.sites == std::array<int, 2>{0, 1});
    CHECK(!d.edges.empty());
}

TEST_CASE("Moebius: three holes in one cell", "[pipeline][topology][moebius]") {
    // Each B_k (v = 4, at b_k) owns the disc of centre 4 b_k / 3 and radius 2 |b_k| / 3 against
    // A = |q|^2; the three discs are pairwise disjoint, so each B_k's cell is its disc.
    const Run r = run(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "moebius", "p": [0, 0], "v": 1, "w": 0},
        {"type": "moebius", "p": [0.6, 0.6], "v": 4, "w": 0},
        {"type": "moebius", "p": [-0.6, 0.3], "v": 4, "w": 0},
        {"type": "moebius", "p": [0.3, -0.9], "v": 4, "w": 0}]})");
    const Diagram& d = r.diagram;
    check_diagram_against_fields(r.scene, d, 20000, test_seed(2));
    REQUIRE(d.cells.size() == 4);
    CHECK(shape(d.cells[0]).polygons == 1);
    CHECK(shape(d.cells[0]).holes == 3);
    for (std::size_t k = 1; k < 4; ++k) {
        INFO("cell " << k);
        CHECK(shape(d.cells[k]).polygons == 1);
        CHECK(shape(d.cells[k]).holes == 0);
        const Point2 b = *r.scene.sites[k].location;
        const Point2 c{4 * b[0] / 3, 4 * b[1] / 3};
        const double rad = 2 * std::hypot(b[0], b[1]) / 3;
        CHECK(std::fabs(d.cells[k].area - pi * rad * rad) <= 2 * pi * rad * d.eps);
        if (shape(d.cells[k]).polygons == 1)
            CHECK(circle_deviation(d.cells[k].polygons[0].outer, c, rad) <= d.eps);
    }
    CHECK(d.vertices.empty());
}

TEST_CASE("Moebius: a disc across the domain cuts a cell in two, one piece with a hole",
          "[pipeline][topology][moebius]") {
    // A = |q|^2; B = 4 |q|^2 - 6.75 < A inside |q| < 1.5, which spans the whole height of the
    // domain [-4, 4] x [-1, 1]: A's cell falls into a left and a right piece. C = 100 |q - c|^2
    // with c = (2.97, 0) owns the disc of centre 100 c / 99 = (3, 0) and radius
    // 10 |c| / 99 = 0.3, inside A's right piece: a hole there.
    const Run r = run(R"({"domain": [-4, 4, -1, 1], "sites": [
        {"type": "moebius", "p": [0, 0], "v": 1, "w": 0},
        {"type": "moebius", "p": [0, 0], "v": 4, "w": 6.75},
        {"type": "moebius", "p": [2.97, 0], "v": 100, "w": 0}]})");
    const Diagram& d = r.diagram;
    check_diagram_against_fields(r.scene, d, 20000, test_seed(3));
    REQUIRE(d.cells.size() == 3);
    CHECK(shape(d.cells[0]).polygons == 2);
    CHECK(shape(d.cells[0]).holes == 1);
    CHECK(shape(d.cells[1]).polygons == 1);
    CHECK(shape(d.cells[1]).holes == 0);
    CHECK(shape(d.cells[2]).polygons == 1);
    CHECK(shape(d.cells[2]).holes == 0);
    // B's cell: the disc of radius 1.5 cut by y = +-1.
    const double R = 1.5, h = 1, half = std::sqrt(R * R - h * h);
    const double lens = 2 * (R * R * std::asin(h / R) + h * half); // area of |q| < R, |y| < 1
    CHECK(std::fabs(d.cells[1].area - lens) <= 4 * pi * R * d.eps);
    const double rc = 10 * 2.97 / 99;
    CHECK(std::fabs(d.cells[2].area - pi * rc * rc) <= 2 * pi * rc * d.eps);
    // Two edges A|B (left and right arcs), one A|C; no vertex inside the domain.
    int ab = 0, ac = 0;
    for (const algvor::Edge& e : d.edges) {
        ab += e.sites == std::array<int, 2>{0, 1};
        ac += e.sites == std::array<int, 2>{0, 2};
    }
    CHECK(ab == 2);
    CHECK(ac == 1);
    CHECK(d.vertices.empty());
}

TEST_CASE("anisotropic: crossed metrics make a hyperbolic bisector and a cell in two pieces",
          "[pipeline][topology][anisotropic]") {
    // f_A - f_B = 8 ((y + 0.0125)^2 - (x - 0.225)^2) + 0.03375: a hyperbola opening left and
    // right; A owns the two regions beyond its branches, B the hourglass between them.
    const Run r = run(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "anisotropic", "p": [0, 0], "M": [[1, 0], [0, 9]]},
        {"type": "anisotropic", "p": [0.2, 0.1], "M": [[9, 0], [0, 1]]}]})");
    const Diagram& d = r.diagram;
    check_diagram_against_fields(r.scene, d, 20000, test_seed(4));
    REQUIRE(d.cells.size() == 2);
    CHECK(shape(d.cells[0]).polygons == 2);
    CHECK(shape(d.cells[0]).holes == 0);
    CHECK(shape(d.cells[1]).polygons == 1);
    CHECK(shape(d.cells[1]).holes == 0);
    CHECK(d.edges.size() == 2); // the two branches
    CHECK(d.vertices.empty());
}

TEST_CASE("anisotropic: a very elongated metric owns two wedges",
          "[pipeline][topology][anisotropic]") {
    // f_B = 25 x^2 + 0.04 (y - 0.05)^2 < f_A = x^2 + y^2 where 24 x^2 < 0.96 y^2 + 0.004 y -
    // 0.0001: two thin wedges along the y axis, above and below A's middle region.
    const Run r = run(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "anisotropic", "p": [0, 0], "M": [[1, 0], [0, 1]]},
        {"type": "anisotropic", "p": [0, 0.05], "M": [[25, 0], [0, 0.04]]}]})");
    const Diagram& d = r.diagram;
    check_diagram_against_fields(r.scene, d, 20000, test_seed(5));
    REQUIRE(d.cells.size() == 2);
    CHECK(shape(d.cells[0]).polygons == 1);
    CHECK(shape(d.cells[1]).polygons == 2);
    CHECK(shape(d.cells[1]).holes == 0);
}

TEST_CASE("anisotropic and Moebius sites among random point sites", "[pipeline][topology]") {
    // Twelve random point sites, plus sites whose cells are known to have holes or pieces:
    // the checks are the generic ones (tiling, samples), and the hole counts at least those
    // of the construction.
    const std::uint64_t seed = test_seed(6);
    INFO("point sites: random_scene_json(\"point\", 12, " << seed << ", {-2, 2, -2, 2})");
    std::string json = algvor::random_scene_json("point", 12, seed, {-2, 2, -2, 2});
    json.erase(json.rfind(']'));
    // A tight Moebius site (v = 16) next to each of three points: each takes a small disc
    // out of whatever cell surrounds it.
    json += R"(,
  {"type": "moebius", "p": [0.51, 0.5], "v": 16, "w": 0},
  {"type": "moebius", "p": [-1.2, 1.01], "v": 16, "w": 0},
  {"type": "moebius", "p": [1.3, -1.29], "v": 16, "w": 0},
  {"type": "point", "p": [0.5, 0.5]},
  {"type": "point", "p": [-1.2, 1.0]},
  {"type": "point", "p": [1.3, -1.3]}
 ]})";
    const Run r = run(json);
    const Diagram& d = r.diagram;
    check_diagram_against_fields(r.scene, d, 20000, test_seed(7));
    // Moebius site at b (v = 16) against the point site at a: the disc of centre
    // (16 b - a) / 15 and radius 4 |b - a| / 15 (= 0.00267), which no other site reaches.
    for (std::size_t k = 12; k < 15; ++k) {
        INFO("Moebius cell " << k);
        CHECK(shape(d.cells[k]).polygons == 1);
        CHECK(shape(d.cells[k]).holes == 0);
        const double rad = 4 * 0.01 / 15;
        CHECK(std::fabs(d.cells[k].area - pi * rad * rad) <= 2 * pi * rad * d.eps);
        CHECK(shape(d.cells[k + 3]).holes == 1);
    }
}

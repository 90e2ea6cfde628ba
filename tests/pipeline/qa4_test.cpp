// Scenes of the fourth QA sweep (helper defects, 2026-12-22; /work/notes/qa4 of that session)
// that found defects, each checked against the exact fields (pipeline_support.hpp, not
// src/fields) and by what the defect broke.
//
// - Curved fields that share their largest terms: l_p sites on a line y = 0 have
//   (x - a_i)^e + y^e, whose differences are functions of x alone (bisectors: the vertical
//   lines between the sites), but away from the line the common y^e spans far more over a box
//   than the sites' differences, so the min/max filter keeps them all. With five or more
//   (the pairwise test took four at most, or one linear family) the boxes went on down to
//   min_box over the whole domain: 5 l_4 sites 0.1 apart ran past 60 s and gigabytes.
// - A cell that is an island inside one leaf (also in random mixed scenes, below): an
//   anisotropic site with M = 150 I at c = (0.3, 0.01) beside an l_10 site at 0, whose field is nearly constant (5.9e-6) there,
//   owns a disc of radius about 2e-4. At eps 0.01 the leaf that holds it was a two-field box
//   at eps that failed the analysis (the difference's sign is uncertain, no zero on its
//   sides): a fallback star, every side labelled with the l_10 site, and the cell was lost
//   (area 0, no `unresolved` vertex; QA's eps 0.1 scene lost one too and verify found a wrong
//   sample). Such a box now goes on down to min_box like a pinching one.
// - Two explicit fields tied at one point only, on a corner of the subdivision: x^2 + y^2 and
//   x^4 + y^4 at the origin (the third sweep's scene). Their difference on each side segment
//   from the origin has a root of order 2 at that end, which the side envelope kept as a cut
//   1.8e-11 from the corner (no monotone piece there); the four leaves' stars then gave cell
//   0 a square island of side 2^-10 about the origin, where x^4 + y^4 is smaller.
// - Known defect (b): (x^2 + y^2 - 1)^2 with points (0, 1/4), (1, 1), (-1, 1) had its three
//   true vertices `unresolved`: the bisector of two points, y = 4x/3 + 31/24, passes through
//   a dyadic corner in every third column of boxes at every scale, which the leaf analysis
//   refuses, so the boxes about each vertex went to min_box and ended as fallback stars. A
//   fallback leaf of three explicit fields with exactly three transitions, one of each pair,
//   graphs of all three bisectors and a unique common zero in the closed leaf (Krawczyk on
//   balls) is now that vertex (`ball`), its star drawn from it (faces.cpp). The vertex on
//   x = 0 (the bisector of (1, 1) and (-1, 1) lies on the split line) stayed `unresolved`
//   until the leaves told such a straight tied pair apart off the side (affine_side_tie_test).
#include "pipeline_support.hpp"
#include "src/fields/field.hpp"
#include "src/io/verify.hpp"
#include "src/mesh/degenerate.hpp"
#include "src/subdivision/subdivision.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdio>
#include <string>

using namespace pipeline;

namespace {

// n l_p sites of exponent e at (x0 + k dx, 0).
std::string collinear_lp(int n, int e, double x0, double dx, const char* domain) {
    std::string json = std::string(R"({"domain": )") + domain + R"(, "sites": [)";
    for (int k = 0; k < n; ++k) {
        char s[128];
        std::snprintf(s, sizeof s, R"(%s{"type": "lp", "exponent": %d, "p": [%.17g, 0]})",
                      k ? ", " : "", e, x0 + k * dx);
        json += s;
    }
    return json + "]}";
}

} // namespace

TEST_CASE("collinear curved sites: the subdivision drops the dominated fields", "[qa4]") {
    // Far from the line (y in [1, 1.2]), between the sites. Independent answer: on this box
    // the cells are the strips between x = -1.35 and -1.25 (the midpoints, where
    // (x - a)^4 = (x - b)^4), so no leaf needs more than two fields.
    for (int e : {4, 6}) {
        const Scene s = algvor::parse_scene(collinear_lp(5, e, -1.5, 0.1, "[-1.4, -1.2, 1, 1.2]"));
        const algvor::FieldSet fs = algvor::make_fields(s, false);
        algvor::SubdivisionOptions so;
        so.eps = 0.01;
        so.max_box = 0.05;
        so.min_box = so.eps / 16; // (the diagram's is eps / 4096: the test would not end)
        const algvor::Box box{2, {-1.4, 1, 0}, {-1.2, 1.2, 0}};
        const algvor::SubdivisionResult r = algvor::subdivide(fs, box, so);
        std::size_t most = 0;
        for (const algvor::LeafMesh& l : r.leaves)
            most = std::max(most, l.fields.size());
        INFO("exponent " << e << ": " << r.leaf_count << " leaves, at most " << most
                         << " fields in a leaf");
        CHECK(most <= 2);
        CHECK(r.leaf_count < 1000); // before: 5 fields on every box down to min_box
    }
}

TEST_CASE("collinear curved sites: the whole diagram", "[qa4]") {
    struct Case {
        int n, e;
        double x0, dx;
    };
    for (const Case& c : {Case{5, 4, -1.5, 0.1}, Case{5, 8, -1.5, 0.1}, Case{12, 6, -1.5, 0.1}}) {
        const Scene s = algvor::parse_scene(collinear_lp(c.n, c.e, c.x0, c.dx, "[-2, 2, -2, 2]"));
        const Diagram d = algvor::compute_diagram(s, {});
        INFO(c.n << " l_" << c.e << " sites: " << d.stats.leaves << " leaves");
        CHECK(d.stats.leaves < 100000);
        CHECK(d.stats.unresolved == 0);
        CHECK(d.vertices.empty()); // strips: no three cells meet
        // Every site's strip reaches across the domain: one edge with each neighbour.
        CHECK(d.edges.size() == std::size_t(c.n - 1));
        check_diagram_against_fields(s, d, 20000, test_seed(401));
        const algvor::VerifyReport v = algvor::verify_diagram(s, d, 20000, test_seed(402));
        INFO("verify: " << algvor::summary(v));
        CHECK(v.wrong == 0);
    }
}

TEST_CASE("a cell that is an island inside a leaf at eps is not lost", "[qa4]") {
    const char* json = R"({"domain": [-2, 2, -2, 2], "eps": 0.01, "sites": [
        {"type": "lp", "p": [0, 0], "exponent": 10},
        {"type": "anisotropic", "p": [0.3, 0.01], "M": [[150, 0], [0, 150]]},
        {"type": "point", "p": [1.5, 1.5]}, {"type": "power", "p": [-0.4, 0.2], "w": 0}]})";
    const Scene s = algvor::parse_scene(json);
    const Diagram d = algvor::compute_diagram(s, {});
    // Independent answer: the island {150 |q - c|^2 < x^10 + y^10}, with x^10 + y^10 within
    // 1% of 0.3^10 on it (|q - c| < 2.1e-4), is a disc of r^2 = 0.3^10 / 150 within 1%.
    const double r2 = std::pow(0.3, 10) / 150, area = M_PI * r2;
    INFO("cell 1: area " << d.cells[1].area << ", " << d.cells[1].polygons.size()
                         << " polygons; the disc's " << area);
    REQUIRE(d.cells[1].polygons.size() == 1);
    CHECK(d.cells[1].area > 0.25 * area); // chords within tol of the circle: inside it
    CHECK(d.cells[1].area < 1.01 * area);
    CHECK(in_polygon(d.cells[1].polygons[0], {0.3, 0.01}));
    CHECK(d.stats.unresolved == 0);
    check_diagram_against_fields(s, d, 20000, test_seed(403));
}

TEST_CASE("random mixed scenes: no site's speck of a cell is lost", "[qa4]") {
    // `algvor random --type mixed --n 200 --seed 1` (and 7): sites in the flat middle of an
    // l_4 or l_6 site's field own specks of radius 1e-5 to 2e-4 about their centres (at its
    // centre a site's field is its least value, the l_p field there only 6e-11 to 2e-8
    // above). Seed 1 lost five of them (sites 4, 12, 64, 84, 117), seed 7 eight, silently:
    // two-field boxes at eps that failed the analysis became fallback stars, which give the
    // box to the fields on its sides. Such a box whose bisector is a graph of neither axis (an
    // extremum of the difference, a speck around it, may lie inside) now goes on down to
    // min_box. Independent answer: every site with a location in the domain at which its
    // field is below every other field there (exact, the scene's polynomials) has a cell
    // holding that point; the samples check the rest.
    for (std::uint64_t seed : {1, 7}) {
        const Scene s =
            algvor::parse_scene(algvor::random_scene_json("mixed", 200, seed, {-2, 2, -2, 2}));
        const Diagram d = algvor::compute_diagram(s, {});
        int owners = 0;
        for (std::size_t site = 0; site < s.sites.size(); ++site) {
            if (!s.sites[site].location || s.sites[site].field.nvars() != 2)
                continue;
            const std::array<double, 2> c = *s.sites[site].location;
            if (!(c[0] > -2 && c[0] < 2 && c[1] > -2 && c[1] < 2))
                continue;
            const Rational q[2] = {Rational::from_double(c[0]), Rational::from_double(c[1])};
            const Rational own = s.sites[site].field.evaluate(q);
            bool least = true;
            for (std::size_t j = 0; j < s.sites.size() && least; ++j)
                least = j == site || own < s.sites[j].field.evaluate(q);
            if (!least)
                continue;
            ++owners;
            const algvor::Cell& cell = d.cells[site];
            bool in = false;
            for (const Polygon& p : cell.polygons)
                in = in || in_polygon(p, {c[0], c[1]});
            INFO("seed " << seed << ", site " << site << ": area " << cell.area);
            CHECK(in);
        }
        INFO("seed " << seed);
        CHECK(owners > 150);
        CHECK(d.stats.unresolved == 0);
        check_diagram_against_fields(s, d, 20000, test_seed(404 + seed));
    }
}

TEST_CASE("fields tied at one corner point only: no island", "[qa4]") {
    const Scene s = algvor::parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "polynomial", "f": "x^2 + y^2"}, {"type": "polynomial", "f": "x^4 + y^4"}]})");
    const Diagram d = algvor::compute_diagram(s, {});
    // Independent answer: x^4 + y^4 - x^2 - y^2 = x^2 (x^2 - 1) + y^2 (y^2 - 1) < 0 for
    // 0 < |x|, |y| < 1 but at the origin: cell 1 holds the origin's neighbourhood, cell 0 is
    // the outside of the curve, one polygon with one hole (the curve) and no island.
    INFO("cell 0: " << d.cells[0].polygons.size() << " polygons, cell 1: "
                    << d.cells[1].polygons.size());
    REQUIRE(d.cells[0].polygons.size() == 1);
    REQUIRE(d.cells[1].polygons.size() == 1);
    CHECK(d.cells[0].polygons[0].holes.size() == 1);
    for (const Point2 q : {Point2{1e-4, 1e-4}, Point2{-3e-4, 2e-4}, Point2{4e-4, -1e-4}}) {
        CHECK(in_polygon(d.cells[1].polygons[0], q));
        CHECK(!in_polygon(d.cells[0].polygons[0], q));
    }
    CHECK(d.vertices.empty());
    CHECK(d.edges.size() == 1);
    check_diagram_against_fields(s, d, 20000, test_seed(405));
}

TEST_CASE("a linear bisector through corners beside a curved field: vertices proved", "[qa4]") {
    const Scene s = algvor::parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "polynomial", "f": "(x^2 + y^2 - 1)^2"}, {"type": "point", "p": [0, 0.25]},
        {"type": "point", "p": [1, 1]}, {"type": "point", "p": [-1, 1]}]})");
    const Diagram d = algvor::compute_diagram(s, {});
    INFO(d.vertices.size() << " vertices, " << d.stats.unresolved << " unresolved");
    REQUIRE(d.vertices.size() == 3);
    int proved = 0;
    for (const algvor::Vertex& v : d.vertices) {
        if (v.sites == std::vector<int>{0, 2, 3}) {
            // On x = 0, a split line along which the points' bisector runs: proved since the
            // leaves there tell the points apart off the tied side (affine_side_tie_test), on
            // the line exactly, where (y^2 - 1)^2 = 1 + (y - 1)^2.
            const long double y = v.p[1];
            CHECK(v.p[0] == 0);
            CHECK(v.certificate != algvor::Certificate::unresolved);
            CHECK(std::fabs(double((y * y - 1) * (y * y - 1) - (1 + (y - 1) * (y - 1)))) < 1e-13);
            continue;
        }
        // Independent answer: the vertex of sites 0, 1, 3 (0, 1, 2: its mirror image about
        // x = 0) lies on the points' bisector y = 4x/3 + 31/24 (y = -4x/3 + 31/24), where
        // (x^2 + y^2 - 1)^2 = x^2 + (y - 1/4)^2; the reported point must satisfy both within
        // a few ulps (long double, from the closed forms).
        const long double x = v.p[0], y = v.p[1], sx = v.sites == std::vector<int>{0, 1, 3} ? 1 : -1;
        INFO("vertex " << x << ", " << y << ", certificate " << int(v.certificate));
        CHECK((v.sites == std::vector<int>{0, 1, 3} || v.sites == std::vector<int>{0, 1, 2}));
        // Proved on balls in a fallback leaf (9bcdf13) while the leaves' zeros of the points'
        // bisector came from root isolation; with their closed form (tighter enclosures) a
        // leaf about each vertex is analyzed in doubles and the Krawczyk test proves it there.
        CHECK((v.certificate == algvor::Certificate::ball ||
               v.certificate == algvor::Certificate::interval));
        CHECK(std::fabs(double(y - (sx * 4 * x / 3 + 31.0L / 24))) < 1e-14);
        const long double r = x * x + y * y - 1;
        CHECK(std::fabs(double(r * r - (x * x + (y - 0.25L) * (y - 0.25L)))) < 1e-13);
        ++proved;
    }
    CHECK(proved == 2);
    CHECK(d.stats.unresolved == 0);
    check_diagram_against_fields(s, d, 20000, test_seed(406));
}

TEST_CASE("a box left of one linear family by the pairwise test is decided as one", "[qa4]") {
    // Four points on a square and an l_4 site: the bisector of the two left points is y = 0,
    // a split line. Boxes along it hold both points and the l_4 site; where the pairwise test
    // drops the l_4 site (its min/max bounds did not), the two points left are one linear
    // family, and a box of them at eps that the double analysis cannot mesh goes to the exact
    // rung, never to the uncertified fallback. (The family's flag was once taken before that
    // drop: 8 such fallback leaves here, review of 1296284.)
    const Scene s = algvor::parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "point", "p": [-1.0, -1.0]}, {"type": "point", "p": [-1.0, 1.0]},
        {"type": "point", "p": [1.0, -1.0]}, {"type": "point", "p": [1.0, 1.0]},
        {"type": "lp", "p": [-1.4333, -0.1945], "exponent": 4}]})");
    const algvor::FieldSet fs = algvor::make_fields(s, true);
    const algvor::LinearForms lf = algvor::linear_forms(fs);
    algvor::SubdivisionOptions so;
    so.eps = 0.001;
    so.max_box = 0.05;
    so.min_box = so.eps / 4096;
    so.linear = &lf;
    const algvor::Box box{2, {-2, -2, 0}, {2, 2, 0}};
    const algvor::SubdivisionResult r = algvor::subdivide(fs, box, so);
    int family_fallbacks = 0, exact = 0;
    for (const algvor::LeafMesh& l : r.leaves) {
        const bool points_only =
            l.fields.size() > 1 &&
            std::all_of(l.fields.begin(), l.fields.end(), [](int f) { return f < 4; });
        family_fallbacks += l.fallback && points_only;
        exact += l.exact;
    }
    INFO(r.leaf_count << " leaves, " << exact << " exact");
    CHECK(family_fallbacks == 0);
    CHECK(exact > 0); // the vertex of the four points, at least
}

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
#include "pipeline_support.hpp"
#include "src/fields/field.hpp"
#include "src/io/verify.hpp"
#include "src/subdivision/subdivision.hpp"

#include <catch2/catch.hpp>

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

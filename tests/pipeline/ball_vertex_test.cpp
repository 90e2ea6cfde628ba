// Near-degenerate vertices that the leaf analysis decides at the last box size, beyond what
// doubles on the leaf's box can (mesh/leaf.cpp).
//
// - A three-site vertex of curved bisectors that doubles cannot place on one side of a split
//   line, proved on Arb balls (certify/ladder/ball_krawczyk.hpp). Three anisotropic sites
//   p_i = v + d_i with M_i scaled so that d_i^T M_i d_i = 1: all three fields equal 1 at v
//   exactly (checked below in rationals), v = (1 + delta, 3/10) with delta = +-2^-50,
//   +2^-51: within 4-8 ulps of the split line x = 1 of the domain [-2, 2]^2. The double
//   Krawczyk test, also on the grown box, cannot tell which leaf holds v (both leaves'
//   fallback stars made one or two `unresolved` vertices before); on balls it can: one
//   vertex, certificate `ball`, at v, and the diagram checked against the exact fields.
// - A fourth field above the lower envelope of three in the leaf of their vertex, though
//   below each of them somewhere in it (eight sites of the random anisotropic scene of 10^5
//   sites, seed 1, around its unresolved vertex at (-1.91804, -1.22285)): dropped by the
//   sub-box dominance test, the vertex is an ordinary one.
#include "pipeline_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>

using namespace pipeline;

namespace {

// The scene for v = (1 + delta, 3/10), delta = sign * 2^-k; its denominators are powers of
// two (x) and the M_i's normalisations 49/40, 103/80, 183/160.
std::string scene(int k, int sign) {
    const long long D = 1LL << k;
    // v_x + q / 4 as "p/D" (q / 4: the x offset of a site).
    auto x = [&](long long q) { return (4 + q) * (D / 4) + sign; };
    std::ostringstream j;
    j << R"({"domain": [-2, 2, -2, 2], "eps": 0.001, "max_box": 0.05, "sites": [)"
      << R"({"type": "anisotropic", "p": [")" << x(4) << "/" << D
      << R"(", "11/20"], "M": [["40/49", "8/49"], ["8/49", "80/49"]]}, )"
      << R"({"type": "anisotropic", "p": [")" << x(-2) << "/" << D
      << R"(", "21/20"], "M": [["160/103", "-24/103"], ["-24/103", "80/103"]]}, )"
      << R"({"type": "anisotropic", "p": [")" << x(-1) << "/" << D
      << R"(", "-7/10"], "M": [["80/61", "16/183"], ["16/183", "160/183"]]}]})";
    return j.str();
}

} // namespace

TEST_CASE("a vertex 2^-50 from a split line is proved on balls", "[pipeline][ball]") {
    struct Case {
        int k, sign;
    };
    for (const Case c : {Case{50, 1}, Case{50, -1}, Case{51, 1}}) {
        const std::string json = scene(c.k, c.sign);
        INFO(json);
        const Scene s = algvor::parse_scene(json);
        // The construction: the three fields are equal at v (exactly 1).
        const Rational v[2] = {Rational(1) + Rational(c.sign, 1UL << c.k), Rational(3, 10)};
        for (const auto& site : s.sites)
            REQUIRE(site.field.evaluate(v) == Rational(1));
        const Diagram d = algvor::compute_diagram(s, {});
        REQUIRE(d.vertices.size() == 1);
        const algvor::Vertex& w = d.vertices[0];
        CHECK(w.sites == std::vector<int>{0, 1, 2});
        CHECK(w.certificate == algvor::Certificate::ball);
        CHECK(std::fabs(w.p[0] - (1 + c.sign * std::ldexp(1.0, -c.k))) <= 0x1p-51);
        CHECK(std::fabs(w.p[1] - 0.3) <= 1e-15);
        CHECK(d.stats.unresolved == 0);
        CHECK(d.stats.escalations_ball >= 1);
        check_diagram_against_fields(s, d, 20000, test_seed(90));
    }
}

TEST_CASE("a field above the envelope of three, not above any one of them, is dropped",
          "[pipeline][degenerate]") {
    const Scene s = algvor::parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "anisotropic", "p": [-1.906500319408007, -1.2415896601882332],
         "M": [[1.7179702741814273, 0.6804391087980967], [0.6804391087980967, 0.6568821025797942]]},
        {"type": "anisotropic", "p": [-1.907203972393435, -1.2251976476728017],
         "M": [[3.0961643594200092, 0.005472414934659862], [0.005472414934659862, 3.1015319438858944]]},
        {"type": "anisotropic", "p": [-1.9147318284725565, -1.2410287904573107],
         "M": [[1.6754685124597914, -0.07618087139307236], [-0.07618087139307236, 1.4544954501612941]]},
        {"type": "anisotropic", "p": [-1.9052984022682207, -1.2337511543829303],
         "M": [[0.5114312147634614, -0.407226260793757], [-0.407226260793757, 1.0682747006910176]]},
        {"type": "anisotropic", "p": [-1.9084606030203646, -1.2322506186514408],
         "M": [[2.075999648812995, 0.3217870617815323], [0.3217870617815323, 0.369352662372619]]},
        {"type": "anisotropic", "p": [-1.9294008311019897, -1.2165559913544253],
         "M": [[0.8925269346176516, 0.1922013578705002], [0.1922013578705002, 1.9597420551442086]]},
        {"type": "anisotropic", "p": [-1.9351058651433362, -1.2266911278614137],
         "M": [[1.3084973276751979, 0.28254398980834605], [0.28254398980834605, 0.4293503957211184]]},
        {"type": "anisotropic", "p": [-1.932047569776473, -1.221320161567454],
         "M": [[0.741076783705088, -0.37445273827428327], [-0.37445273827428327, 1.645200411669498]]}]})");
    const Diagram d = algvor::compute_diagram(s, {});
    CHECK(d.stats.unresolved == 0);
    // The two true vertices there, 3e-6 apart (Newton at 50 digits on the exact fields; site 5
    // exceeds the least of 0, 4, 7 by 1.7e-8 at the first, site 0 those of 4, 5, 7 by 4e-8 at
    // the second).
    struct Expected {
        std::vector<int> sites;
        Point2 p;
    };
    const Expected expected[] = {{{0, 4, 7}, {-1.9180407071058822, -1.2228451512835354}},
                                 {{4, 5, 7}, {-1.9180398632885223, -1.2228422694963128}}};
    for (const Expected& e : expected) {
        int found = 0;
        for (const algvor::Vertex& v : d.vertices)
            if (v.sites == e.sites && std::hypot(v.p[0] - e.p[0], v.p[1] - e.p[1]) <= 1e-12) {
                ++found;
                CHECK(v.certificate == algvor::Certificate::interval);
            }
        CHECK(found == 1);
    }
    check_diagram_against_fields(s, d, 20000, test_seed(91));
}

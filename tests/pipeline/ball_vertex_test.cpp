// A three-site vertex of curved bisectors that doubles cannot place on one side of a split
// line, proved on Arb balls (certify/ladder/ball_krawczyk.hpp via mesh/leaf.cpp).
//
// Three anisotropic sites p_i = v + d_i with M_i scaled so that d_i^T M_i d_i = 1: all three
// fields equal 1 at v exactly (checked below in rationals), v = (1 + delta, 3/10) with
// delta = +-2^-50, +2^-51: within 4-8 ulps of the split line x = 1 of the domain
// [-2, 2]^2. The double Krawczyk test, also on the grown box, cannot tell which leaf holds v
// (both leaves' fallback stars made one or two `unresolved` vertices before); on balls it can:
// one vertex, certificate `ball`, at v, and the diagram checked against the exact fields.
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

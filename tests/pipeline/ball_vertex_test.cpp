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
// - Two bisectors that cross twice at an angle of 0.086 degrees (two true vertices of one
//   triple 3.6e-5 apart; 22 sites of the same scene around (-0.68020, -1.29473)): one lies
//   3e-10 outside a leaf, whose test on the box and on the grown box fails by the Jacobian's
//   spread (no precision helps); on sub-boxes it is shown outside. Before, two `unresolved`.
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

TEST_CASE("a vertex of nearly tangent bisectors next to a leaf is excluded on sub-boxes",
          "[pipeline][degenerate]") {
    const Scene s = algvor::parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [
        {"type": "anisotropic", "p": [-0.6841119735241641, -1.276162361005969],
         "M": [[2.5371666793176635, 0.9765267544731044], [0.9765267544731044, 2.777161365133886]]},
        {"type": "anisotropic", "p": [-0.6814214100366662, -1.269195383178376],
         "M": [[1.731320580001086, 1.354022689575374], [1.354022689575374, 1.8593973106552253]]},
        {"type": "anisotropic", "p": [-0.6665593030275581, -1.2997827618756985],
         "M": [[1.4875861575648337, 0.38599954548399246], [0.38599954548399246, 1.0440474906137627]]},
        {"type": "anisotropic", "p": [-0.6921349234405367, -1.285321289672091],
         "M": [[1.9426013074356019, 0.056552259506107726], [0.056552259506107726, 1.8180158821274572]]},
        {"type": "anisotropic", "p": [-0.6953466658970675, -1.2722288894350449],
         "M": [[1.3216604087672261, 0.31927411774864767], [0.31927411774864767, 0.9311520435144847]]},
        {"type": "anisotropic", "p": [-0.672282996704598, -1.2657236377795273],
         "M": [[1.7201722261823442, -0.027599408501278525], [-0.027599408501278525, 0.4038180122117891]]},
        {"type": "anisotropic", "p": [-0.6786586813676623, -1.321678246033453],
         "M": [[3.3065207396418566, -1.1681105871003212], [-1.1681105871003212, 1.8102991700775823]]},
        {"type": "anisotropic", "p": [-0.7053411969792402, -1.3062940487740442],
         "M": [[1.9909472993700241, -1.0062062966287277], [-1.0062062966287277, 3.3792410546893996]]},
        {"type": "anisotropic", "p": [-0.7089098391736113, -1.3212142859838627],
         "M": [[0.8596779890691225, 0.7260804524674235], [0.7260804524674235, 1.293375896315372]]},
        {"type": "anisotropic", "p": [-0.687164378079725, -1.3178678115209381],
         "M": [[0.4427396311578782, 0.2973173428408306], [0.2973173428408306, 0.8718168598147057]]},
        {"type": "anisotropic", "p": [-0.6609195207294638, -1.2853742320303851],
         "M": [[0.6280882181240351, -0.055834357155129126], [-0.055834357155129126, 0.4219011114458113]]},
        {"type": "anisotropic", "p": [-0.6886807814880087, -1.267090851227994],
         "M": [[0.2582757766099599, 0.0175636728689766], [0.0175636728689766, 0.314149580541758]]},
        {"type": "anisotropic", "p": [-0.7004108158951157, -1.270832174359637],
         "M": [[0.4886204233628032, 0.4294450188995957], [0.4294450188995957, 1.9931362383557558]]},
        {"type": "anisotropic", "p": [-0.69029093893956, -1.2738103722041991],
         "M": [[0.6352538512499926, 0.20690630955552036], [0.20690630955552036, 1.4012768571144536]]},
        {"type": "anisotropic", "p": [-0.7023910694144413, -1.3134611783111185],
         "M": [[1.335102644012295, 0.13226521429610827], [0.13226521429610827, 3.5374730559512515]]},
        {"type": "anisotropic", "p": [-0.6635686732529704, -1.3172123772481266],
         "M": [[0.4424001126390404, -0.1488800790722238], [-0.1488800790722238, 0.5357404348629314]]},
        {"type": "anisotropic", "p": [-0.6781811498302153, -1.3133599909187237],
         "M": [[1.3041319513957539, -0.011090108969849593], [-0.011090108969849593, 1.2464529642957067]]},
        {"type": "anisotropic", "p": [-0.6978470180780603, -1.3168508767599407],
         "M": [[3.6568946834206715, -0.2230166565927307], [-0.2230166565927307, 1.12069322608432]]},
        {"type": "anisotropic", "p": [-0.7003387013795765, -1.3185617813410624],
         "M": [[0.2835541617529769, 0.033678806535537106], [0.033678806535537106, 0.39803873558230984]]},
        {"type": "anisotropic", "p": [-0.6589143587559998, -1.2959650490008405],
         "M": [[0.6097990881444952, 0.4068102735698949], [0.4068102735698949, 0.7563333813292946]]},
        {"type": "anisotropic", "p": [-0.7078124732485533, -1.2844491840467525],
         "M": [[0.633352960208774, -0.05149722034332945], [-0.05149722034332945, 0.5681171712929678]]},
        {"type": "anisotropic", "p": [-0.6842652006967151, -1.3055906123482308],
         "M": [[3.092531863447732, -8.341831838031727e-05], [-8.341831838031727e-05, 2.3786277421475788]]}]})");
    const Diagram d = algvor::compute_diagram(s, {});
    CHECK(d.stats.unresolved == 0);
    // Newton at 40 digits on the exact fields; no other site is lower at either point.
    const Point2 expected[] = {{-0.68020981120296668, -1.2947478525887807},
                               {-0.68019581425422772, -1.2947149974553251}};
    for (const Point2& e : expected) {
        int found = 0;
        for (const algvor::Vertex& v : d.vertices)
            found += v.sites == std::vector<int>{2, 10, 11} &&
                     v.certificate == algvor::Certificate::interval &&
                     std::hypot(v.p[0] - e[0], v.p[1] - e[1]) <= 1e-10;
        CHECK(found == 1);
    }
    check_diagram_against_fields(s, d, 20000, test_seed(92));
}

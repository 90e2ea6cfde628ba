// The late review's scenes that ran for minutes or without end
// (/work/notes/review-repro-1225/late: dbl.json, gz0.json, off2.json), each now computed and
// checked (verify: 0 wrong of 20000 samples). Registered with a TIMEOUT of 120 s
// (tests/pipeline/CMakeLists.txt): a hang fails it, and each case also checks the step that
// was missing before, directly.
// - dbl: implicit (z - S/2)(z - S), S = (x+1)^2 + (y-1)^2, against the point (1, 1). g(q, 0)
//   and the leading coefficient have one sign, so no root was proved by the signs at 0 and B:
//   ImplicitField::range's upper end was +infinity on every box, the gradient unbounded, and
//   difference_roots bisected every side the bisector crossed to its work limit (> 60 s).
//   Now the envelope M_g's first root bounds it (7 s).
// - gz0: implicit z^2 - x^2 (|x|) against the polynomial x^2, tied on x = 0 where g = z^2
//   has a double root: tied_on_segment failed (g_z = 0 there), so every box side on x = 0 was
//   bisected to the work limit (minutes). Now the square-free part of g on the line proves
//   one distinct root (6.4 s), and a zero at a side's end on that line too (0.4 s).
// - off2: five points about 1e-6 apart near y = 1e6 on [0, 1e-5] x [1e6 - 2, 1e6 + 2]: the
//   fields' values, about 1e12, are rounded to about 1e-4 where their differences vary by
//   about 1e-11 across a box: no double decision, the ladder's exact rungs everywhere (> 60 s).
//   `algvor diagram` now computes in coordinates relative to the domain (domain_origin,
//   translated_scene: exact), 0.03 s.
#include "pipeline_support.hpp"
#include "src/fields/difference.hpp"
#include "src/fields/field.hpp"
#include "src/fields/implicit.hpp"
#include "src/io/verify.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

const char* const dbl =
    R"J({"domain": [-2, 2, -2, 2], "sites": [{"type": "implicit",
        "g": "(z - 0.5*((x+1)^2+(y-1)^2))*(z - ((x+1)^2+(y-1)^2))"},
        {"type": "point", "p": [1, 1]}]})J";
const char* const gz0 =
    R"J({"domain": [-2, 2, -2, 2], "sites": [{"type": "implicit", "g": "z^2 - x^2"},
        {"type": "polynomial", "f": "x^2"}]})J";
const char* const off2 =
    R"J({"domain": [0.0, 1e-05, 999998.0, 1000002.0], "sites": [
        {"type": "point", "p": [1.3e-06, 1000000.3]},
        {"type": "point", "p": [3.1e-06, 999999.9999993]},
        {"type": "point", "p": [5.2e-06, 1000000.0000011]},
        {"type": "point", "p": [7.7e-06, 999999.9999986]},
        {"type": "point", "p": [9e-06, 1000000.0000002]}]})J";

void check_verified(const algvor::Scene& s, const algvor::Diagram& d, std::uint64_t salt) {
    const algvor::VerifyReport r = algvor::verify_diagram(s, d, 20000, pipeline::test_seed(salt));
    INFO("verify: " << algvor::summary(r));
    CHECK(r.wrong == 0);
}

} // namespace

TEST_CASE("dbl: two root branches of an implicit site, against a point", "[pipeline][implicit]") {
    const algvor::Scene s = algvor::parse_scene(dbl);
    const algvor::FieldSet fs = algvor::make_fields(s, false);
    const auto& g = dynamic_cast<const algvor::ImplicitField&>(*fs.fields[0]);
    // A box away from the site (-1, 1), of side 2^-8: S in [2.125, 2.138] there, d = S/2 in
    // [1.0625, 1.0691]: the range is bounded above (it was [.., +inf]) and the gradient finite.
    const algvor::Box box{2, {0.25, 1.75, 0}, {0.25390625, 1.75390625, 0}};
    const algvor::Interval r = g.range(box);
    INFO("range [" << r.lo << ", " << r.hi << "]");
    CHECK(std::isfinite(r.hi));
    CHECK(r.lo <= 1.0625);
    CHECK(r.hi >= 1.0691);
    CHECK(r.hi < 2.125);
    const std::array<algvor::Interval, 2> grad = g.gradient(box);
    CHECK((std::isfinite(grad[0].lo) && std::isfinite(grad[0].hi)));
    // The site's box: no bound (both roots meet at 0 there), which is valid.
    const algvor::Box at_site{2, {-1.0625, 0.9375, 0}, {-0.9375, 1.0625, 0}};
    CHECK(g.range(at_site).lo <= 0);

    const algvor::Diagram d = algvor::compute_diagram(s, {});
    REQUIRE(d.cells.size() == 2);
    CHECK(d.stats.unresolved == 0);
    check_verified(s, d, 91);
}

TEST_CASE("gz0: an implicit site with a double root on its tie line", "[pipeline][implicit]") {
    const algvor::Scene s = algvor::parse_scene(gz0);
    const algvor::FieldSet fs = algvor::make_fields(s, false);
    const algvor::Field &a = *fs.fields[0], &b = *fs.fields[1];
    const auto& g = dynamic_cast<const algvor::ImplicitField&>(a);
    // On x = 0 both fields are 0 (g = z^2 there): tied, though g_z vanishes at the root.
    CHECK(algvor::tied_on_segment(a, b, 0, 0.0, 1.9990234375, 2));
    CHECK(algvor::tied_on_segment(b, a, 0, 0.0, -2, 2));
    CHECK(g.one_distinct_root_on_line(0, 0.0, -2, 2, algvor::Interval{-1, 1}));
    // Not tied off the line, nor on y = 0 (|x| against x^2 differ there).
    CHECK_FALSE(algvor::tied_on_segment(a, b, 0, 0.5, -1, 1));
    CHECK_FALSE(algvor::tied_on_segment(a, b, 1, 0.0, 0.25, 0.5));
    // Two distinct roots in the window: not one (g = z^2 - 1/4 on x = 1/2, roots +-1/2).
    CHECK_FALSE(g.one_distinct_root_on_line(0, 0.5, -1, 1, algvor::Interval{-1, 1}));

    const algvor::Diagram d = algvor::compute_diagram(s, {});
    REQUIRE(d.cells.size() == 2);
    // x^2 < |x| for 0 < |x| < 1: the polynomial owns the band |x| < 1 (area 8), the implicit
    // site the rest (8); x = 0 is a touching, not an edge: the edges are x = -1 and x = 1.
    CHECK(std::fabs(d.cells[0].area - 8) < 1e-9);
    CHECK(std::fabs(d.cells[1].area - 8) < 1e-9);
    for (const algvor::Edge& e : d.edges)
        for (const algvor::Point2& p : e.pts)
            CHECK(std::fabs(std::fabs(p[0]) - 1) < 1e-9);
    check_verified(s, d, 92);
}

TEST_CASE("gz0 with a third site: a zero at a side's end on the tie line", "[pipeline][implicit]") {
    // The sides y = c that leave the tie line x = 0 have D = 0 at that end; it is proved there
    // (tied_on_segment at that point of x = 0) and reported as one cluster at once, instead of
    // 34 implicit enclosures bisecting down to the cluster width on each side of the two
    // columns of eps-sized boxes along x = 0. With a point added (below) that took more than
    // 60 s; gz0 itself 6.4 s -> 0.4 s.
    const algvor::Scene s0 = algvor::parse_scene(gz0);
    const algvor::FieldSet fs = algvor::make_fields(s0, false);
    const std::vector<algvor::RootInterval> r = algvor::difference_roots(
        *fs.fields[0], *fs.fields[1], 1, 1.9990234375, 0, 0.0009765625, {});
    REQUIRE(r.size() == 1);
    CHECK(r[0].kind == algvor::RootInterval::Kind::cluster);
    CHECK(r[0].lo == 0);
    CHECK(r[0].hi == 1);

    const algvor::Scene s = algvor::parse_scene(
        R"J({"domain": [-2, 2, -2, 2], "sites": [{"type": "implicit", "g": "z^2 - x^2"},
            {"type": "polynomial", "f": "x^2"}, {"type": "point", "p": [1.5, 1.5]}]})J");
    const algvor::Diagram d = algvor::compute_diagram(s, {});
    REQUIRE(d.cells.size() == 3);
    check_verified(s, d, 94);
}

TEST_CASE("off2: sites 1e-6 apart far from 0, computed relative to the domain",
          "[pipeline][scene]") {
    const algvor::Scene s = algvor::parse_scene(off2);
    const std::array<double, 2> o = algvor::domain_origin(s.domain);
    CHECK(o[0] == 0);
    CHECK(o[1] == 999998.0);
    const algvor::Scene t = algvor::translated_scene(s, o);
    CHECK(t.domain == std::array<double, 4>{0, 1e-05, 0, 4});
    // The translated fields are the original ones moved exactly: f'(q) = f(q + o).
    for (std::size_t i = 0; i < s.sites.size(); ++i) {
        const algvor::Rational q[2] = {algvor::Rational::from_double(3e-6),
                                       algvor::Rational::from_double(2.0000001)};
        const algvor::Rational qo[2] = {q[0], q[1] + algvor::Rational::from_double(o[1])};
        CHECK(t.sites[i].field.evaluate(q) == s.sites[i].field.evaluate(qo));
    }
    const algvor::Diagram d = algvor::compute_diagram(t, {});
    CHECK(d.stats.unresolved == 0);
    check_verified(t, d, 93);
    // Domains that hold 0 or lie near it do not move.
    for (const std::array<double, 4>& dom :
         {std::array<double, 4>{-2, 2, -2, 2}, {0, 1, 0, 1}, {1, 3, -3, -1}, {-1e6, 1e6, 5, 11}})
        CHECK(algvor::domain_origin(dom) == std::array<double, 2>{0, 0});
    CHECK(algvor::domain_origin({1, 2, -2, -1}) == std::array<double, 2>{1, -1});
}

#ifdef ALGVOR_EXE
// The command line: off2.json computed (exit 0), in the scene's coordinates, and verified.
TEST_CASE("off2 through algvor diagram and verify", "[pipeline][scene]") {
    const std::string dir = std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp");
    const std::string scene = dir + "/algvor_late_hang_off2.json";
    const std::string out = dir + "/algvor_late_hang_off2.geojson";
    {
        std::ofstream f(scene);
        f << off2;
    }
    const std::string exe = ALGVOR_EXE;
    REQUIRE(std::system((exe + " diagram " + scene + " -o " + out + " --quiet").c_str()) == 0);
    std::ifstream g(out);
    std::stringstream text;
    text << g.rdbuf();
    // The domain reported is the scene's, not the translated one.
    CHECK(text.str().find("\"domain\": [0, 1e-05, 999998, 1000002]") != std::string::npos);
    const std::string report = out + ".verify";
    REQUIRE(std::system(
                (exe + " verify " + scene + " " + out + " --samples 20000 > " + report).c_str()) ==
            0);
    std::ifstream v(report);
    std::string line;
    std::getline(v, line);
    INFO(line);
    CHECK(line.rfind("wrong 0,", 0) == 0);
    std::remove(scene.c_str());
    std::remove(out.c_str());
    std::remove(report.c_str());
}
#endif

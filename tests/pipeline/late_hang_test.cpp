// The late review's scenes that ran for minutes or without end
// (/work/notes/review-repro-1225/late), each now computed and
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
//   one distinct root (8 s).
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

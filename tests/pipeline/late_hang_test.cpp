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

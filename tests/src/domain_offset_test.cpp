// check_domain_offset (src/scene/scene.hpp): a domain far narrower than its distance from 0 is
// refused up front (SceneError naming the domain), not run out of memory: the review's five
// points on [1, 1.000001]^2 (tiny_min.json) ran until std::bad_alloc in subdivide_from (17 s
// under ulimit -v 3000000), the same points on [0, 1e-6]^2 take 0.08 s. Ordinary domains,
// and the narrow ones measured to work, pass.
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <string>

namespace {

std::string scene_on(const std::string& domain) {
    return R"({"domain": )" + domain + R"(, "sites": [{"type": "point", "p": [1.0000006, 1.0000001]},
        {"type": "point", "p": [1.0000005, 1.0000003]}, {"type": "point", "p": [1.0000004, 1.0000002]}]})";
}

} // namespace

TEST_CASE("a domain narrower than 2^-18 of its offset is refused", "[scene]") {
    const algvor::Scene s = algvor::parse_scene(scene_on("[1, 1.000001, 1, 1.000001]"));
    try {
        algvor::check_double_range(s);
        FAIL("not refused");
    } catch (const algvor::SceneError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.rfind("domain: its x range [1, 1.000001] is too narrow", 0) == 0);
    }
    // Either axis; and the threshold itself.
    CHECK_THROWS_AS(algvor::check_domain_offset({-2, 2, 1e6, 1e6 + 1e-3}), algvor::SceneError);
    // (2^-18 of the largest |x|: [1, 1 + 2^-18] itself is just below it.)
    CHECK_THROWS_AS(algvor::check_domain_offset({1, 1 + 0x1p-18, -2, 2}), algvor::SceneError);
    CHECK_NOTHROW(algvor::check_domain_offset({1, 1 + 0x1p-17, -2, 2}));
}

TEST_CASE("ordinary domains are not refused", "[scene]") {
    for (const std::array<double, 4>& d :
         {std::array<double, 4>{-2, 2, -2, 2}, {1000, 1004, 1000, 1004}, {-1e6, 1e6, -1e6, 1e6},
          {1, 1.00001, 1, 1.00001}, {0, 1e-6, 0, 1e-6}, {-1e-150, 1e-150, -1e-150, 1e-150},
          {-1e150, 1e150, -1e150, 1e150}, {1e6, 1e6 + 4, -1, 1}})
        CHECK_NOTHROW(algvor::check_domain_offset(d));
    const algvor::Scene s = algvor::parse_scene(scene_on("[0, 2, 0, 2]"));
    CHECK_NOTHROW(algvor::check_double_range(s));
}

// Diagrams of ellipses and support-function curves checked by the sampling verifier, whose
// oracle computes the distances from the curves' parametrizations (src/io/verify.hpp), not
// from src/fields: random scenes of a few non-overlapping curves (each inside its bounding
// circle, the circles 0.05 apart) must have no wrong sample among 20000, and their cells must
// tile the domain (areas summing to the domain's within 1e-9 of it).
#include "pipeline_support.hpp"
#include "src/io/verify.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace pipeline;

namespace {

/// A random scene of n curves in [-2, 2]^2: ellipses (a in [0.15, 0.35], b / a in [0.3, 1],
/// any angle), support curves (f0 in [0.2, 0.35], harmonics 2 and 3 small enough that
/// h + h'' >= f0 - 3 (|f3| + |f4|) - 8 (|f5| + |f6|) > 0), or both alternately.
std::string curves_json(int n, const std::string& kind, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    auto U = [&](double lo, double hi) { return lo + (hi - lo) * double(rng() >> 11) * 0x1.0p-53; };
    struct Placed {
        double x, y, R;
    };
    std::vector<Placed> placed;
    std::string sites;
    char buf[512];
    for (int i = 0; i < n; ++i) {
        const bool ellipse = kind == "ellipse" || (kind == "mixed" && i % 2 == 0);
        double R = 0;
        std::string body;
        if (ellipse) {
            const double a = U(0.15, 0.35), b = a * U(0.3, 1.0), angle = U(0, 3.14159);
            std::snprintf(buf, sizeof buf, R"("a": %.17g, "b": %.17g, "angle": %.17g)", a, b,
                          angle);
            R = a;
        } else {
            const double f0 = U(0.2, 0.35), f3 = U(-0.02, 0.02), f4 = U(-0.02, 0.02);
            const double f5 = U(-0.005, 0.005), f6 = U(-0.005, 0.005);
            std::snprintf(buf, sizeof buf,
                          R"("fourier": [%.17g, 0, 0, %.17g, %.17g, %.17g, %.17g])", f0, f3, f4, f5,
                          f6);
            R = f0 + std::fabs(f3) + std::fabs(f4) + std::fabs(f5) + std::fabs(f6);
        }
        body = buf;
        for (int attempt = 0;; ++attempt) {
            REQUIRE(attempt < 10000);
            const double x = U(-1.7, 1.7), y = U(-1.7, 1.7);
            bool apart = true;
            for (const Placed& p : placed)
                apart = apart && std::hypot(x - p.x, y - p.y) > p.R + R + 0.05;
            if (!apart)
                continue;
            placed.push_back({x, y, R});
            std::snprintf(buf, sizeof buf, R"({"type": "%s", "c": [%.17g, %.17g], )",
                          ellipse ? "ellipse" : "support", x, y);
            sites += (i ? ",\n" : "") + std::string(buf) + body + "}";
            break;
        }
    }
    return R"({"domain": [-2, 2, -2, 2], "sites": [)" + sites + "]}";
}

void run(int n, const std::string& kind, std::uint64_t seed) {
    const std::string json = curves_json(n, kind, seed);
    INFO("scene:\n" << json);
    const Scene s = algvor::parse_scene(json);
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("unresolved vertices " << d.stats.unresolved << ", leaves " << d.stats.leaves);
    const algvor::VerifyReport r = algvor::verify_diagram(s, d, 20000, seed);
    INFO("verify: " << algvor::summary(r));
    CHECK(r.wrong == 0);
    CHECK(r.counted >= 19000);
    double area = 0;
    for (const algvor::Cell& c : d.cells)
        area += cell_area(c);
    CHECK(std::fabs(area - domain_area(s.domain)) <= 1e-9 * domain_area(s.domain));
}

} // namespace

TEST_CASE("ellipse and support-curve diagrams pass the verifier and tile the domain",
          "[pipeline][implicit]") {
    // three sites each: the meshing of ellipses takes 5 to 20 s per scene on 2 loaded cores
    SECTION("ellipses") {
        run(3, "ellipse", test_seed(700));
    }
    SECTION("support curves") {
        run(3, "support", test_seed(710));
    }
    SECTION("both") {
        run(3, "mixed", test_seed(720));
    }
}

// Nearly coincident sites: two sites whose fields differ by less than the radius of their
// double patches (points 1e-14 apart; the JSON number 0.1 beside the exact string "0.1",
// 5.5e-18 apart). Before the separation rung of the subdivision (subdivision.hpp) the whole
// cell of such a pair was split down to eps: a random point scene of 20 sites plus a twin
// 1e-14 away took 713846 leaves, 23 s and 1.1 GB, the "0.1" twin 937860 leaves and 1.5 GB,
// and scenes with larger cells ran out of memory (std::bad_alloc); l_4 and anisotropic twins
// beside 20 sites did so under a 2.5 GB limit after 40-50 s (all measured through the CLI,
// README "Known defects"). Both cells are legitimate: the bisector of two points is the
// perpendicular line through their midpoint, wherever they are, and the diagram must show it
// within eps. Checked here against the exact fields (pipeline_support.hpp), by the verifier,
// and for vertical bisectors by the position of the twins' edge.
#include "pipeline_support.hpp"

#include "src/io/verify.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>
#include <tuple>

using namespace pipeline;

namespace {

constexpr std::array<double, 4> square{-2, 2, -2, 2};

// The random scene's text with `extra` (a comma-separated list of site objects) appended.
std::string with_sites(const std::string& type, long n, std::uint64_t seed,
                       const std::string& extra) {
    std::string text = algvor::random_scene_json(type, n, seed, square);
    const std::size_t close = text.rfind(']'); // the end of "sites"
    REQUIRE(close != std::string::npos);
    text.insert(close, ", " + extra);
    return text;
}

std::string number(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

std::string point_site(const std::string& x, const std::string& y) {
    return "{\"type\": \"point\", \"p\": [" + x + ", " + y + "]}";
}

// Leaves of the same scene with only the first twin: the twin adds one bisector, which
// crosses at most a few hundred leaves of side max_box/2 or more, plus refinement around its
// vertices; twice the leaves of the scene without it is a generous bound (the fault gave
// 250 to 330 times as many).
long leaves_without_twin(const std::string& type, long n, std::uint64_t seed,
                         const std::string& first) {
    const Scene s = algvor::parse_scene(with_sites(type, n, seed, first));
    return algvor::compute_diagram(s, {}).stats.leaves;
}

struct Twins {
    const char* what;
    std::string a, b;  ///< the two sites
    double bisector_x; ///< the x of a vertical bisector, or NaN
};

} // namespace

TEST_CASE("nearly coincident points: both cells, split by their bisector, in bounded work",
          "[pipeline][coincident]") {
    const double x0 = 0.3, y0 = -0.7;
    const std::vector<Twins> cases = {
        // 0.1 (the double, 0.1000000000000000055511...) beside the rational 1/10: the
        // bisector is the vertical line half way, x = 0.1 + 2.8e-18.
        {"0.1 and \"0.1\"", point_site("0.1", "0.2"), point_site("\"0.1\"", "0.2"), 0.1},
        {"1e-14 apart along x", point_site(number(x0), number(y0)),
         point_site(number(x0 + 1e-14), number(y0)), x0},
        {"1e-14 apart, tilted", point_site(number(x0), number(y0)),
         point_site(number(x0 + 1e-14), number(y0 + 3e-15)), NAN},
        {"1e-12 apart", point_site(number(x0), number(y0)),
         point_site(number(x0 + 1e-12), number(y0 - 1e-12)), NAN},
    };
    const long n = 20;
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const Twins& c = cases[k];
        const std::uint64_t seed = 3 + k;
        DYNAMIC_SECTION(c.what) {
            INFO("scene: random point n = " << n << ", seed " << seed << ", plus " << c.a << ", "
                                            << c.b);
            const Scene s = algvor::parse_scene(with_sites("point", n, seed, c.a + ", " + c.b));
            REQUIRE(s.duplicates.empty()); // distinct fields: not merged as identical
            const Diagram d = algvor::compute_diagram(s, {});
            const long base = leaves_without_twin("point", n, seed, c.a);
            INFO("leaves " << d.stats.leaves << " (without the twin " << base << "), depth "
                           << d.stats.max_depth << ", ball " << d.stats.escalations_ball
                           << ", exact " << d.stats.escalations_exact);
            CHECK(d.stats.leaves <= 2 * base);
            CHECK(d.stats.unmeshed_leaves == 0);
            check_diagram_against_fields(s, d, 20000, seed ^ 0x7777);
            const algvor::VerifyReport v = algvor::verify_diagram(s, d, 20000, seed + 1);
            INFO("verify_diagram: " << algvor::summary(v));
            CHECK(v.wrong == 0);
            // Both twins keep a cell of positive area and share an edge.
            const int ta = int(n), tb = int(n) + 1;
            CHECK(d.cells[std::size_t(ta)].area > 0);
            CHECK(d.cells[std::size_t(tb)].area > 0);
            const algvor::Edge* shared = nullptr;
            for (const algvor::Edge& e : d.edges)
                if (e.sites[0] == ta && e.sites[1] == tb)
                    shared = &e;
            REQUIRE(shared != nullptr);
            if (!std::isnan(c.bisector_x))
                for (const algvor::Edge& e : d.edges)
                    if (e.sites[0] == ta && e.sites[1] == tb)
                        for (const Point2& p : e.pts) {
                            INFO("edge point (" << p[0] << ", " << p[1] << ")");
                            CHECK(std::fabs(p[0] - c.bisector_x) <= d.eps);
                        }
        }
    }
}

// Twins of other fields: two l_4 sites (their bisector is a curve through them) and two
// anisotropic sites of one M (a line, but the fields around are of other families, so the
// boxes where it meets other bisectors stay in doubles). The work is bounded, and every
// sample that the diagram puts in one cell, away from its boundary, is in the right one.
namespace {
const std::string lp4_a = "{\"type\": \"lp\", \"exponent\": 4, \"p\": [0.1, 0.2]}",
                  lp4_b = "{\"type\": \"lp\", \"exponent\": 4, \"p\": [\"0.1\", 0.2]}",
                  M = "\"M\": [[1.5, 0.25], [0.25, 0.75]]",
                  ani_a = "{\"type\": \"anisotropic\", " + M + ", \"p\": [0.1, 0.2]}",
                  ani_b = "{\"type\": \"anisotropic\", " + M + ", \"p\": [\"0.1\", 0.2]}";
} // namespace

TEST_CASE("nearly coincident l_4 and anisotropic sites: bounded work, no wrong sample",
          "[pipeline][coincident]") {
    for (const auto& [type, a, b] :
         {std::tuple{"lp4", lp4_a, lp4_b}, std::tuple{"anisotropic", ani_a, ani_b}}) {
        DYNAMIC_SECTION(type) {
            const Scene s = algvor::parse_scene(with_sites(type, 20, 3, a + ", " + b));
            const Diagram d = algvor::compute_diagram(s, {});
            const long base = leaves_without_twin(type, 20, 3, a);
            INFO("leaves " << d.stats.leaves << " (without the twin " << base << "), unmeshed "
                           << d.stats.unmeshed_leaves << ", area " << d.stats.unmeshed_area);
            CHECK(d.stats.leaves <= 2 * base);
            const SampleReport r = sample_check(s, d, 20000, 5);
            INFO("samples: not in one cell " << r.not_in_one_cell << ", wrong " << r.wrong << "\n"
                                             << r.first_failures);
            CHECK(r.wrong == 0);
        }
    }
}

// Along the bisector of the l_4 twins the doubles certify neither the graph test (leaf.cpp)
// nor the side envelopes; before the envelopes went to the ladder (segments.hpp) the fallback
// star had no data to trace there: 1110 eps-leaves (1.0e-3 of the area) stayed unmeshed, and
// the anisotropic twins left 4 leaves below eps unmeshed and 1.6e-9 of area uncounted. Now
// every leaf is meshed and the cells tile the domain.
TEST_CASE("nearly coincident l_4 and anisotropic sites: every leaf meshed, the cells tile",
          "[pipeline][coincident]") {
    for (const auto& [type, a, b] :
         {std::tuple{"lp4", lp4_a, lp4_b}, std::tuple{"anisotropic", ani_a, ani_b}}) {
        DYNAMIC_SECTION(type) {
            const Scene s = algvor::parse_scene(with_sites(type, 20, 3, a + ", " + b));
            const Diagram d = algvor::compute_diagram(s, {});
            INFO("unmeshed " << d.stats.unmeshed_leaves << ", envelopes on the ladder "
                             << d.stats.ladder_envelopes);
            CHECK(d.stats.unmeshed_leaves == 0);
            check_diagram_against_fields(s, d, 20000, 99);
            const algvor::VerifyReport v = algvor::verify_diagram(s, d, 20000, 98);
            INFO("verify_diagram: " << algvor::summary(v));
            CHECK(v.wrong == 0);
        }
    }
}

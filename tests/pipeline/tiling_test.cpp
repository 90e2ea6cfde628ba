// Whole diagrams of random scenes of every field type, checked against the exact fields:
// the cells tile the domain (areas and point location) and every sample farther than 2 eps
// from its cell's boundary lies in the cell of the exact argmin. The verifier of src/io is
// run as well, as a second opinion; the checks here do not depend on it.
#include "pipeline_support.hpp"

#include "src/io/verify.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

using namespace pipeline;

namespace {

struct Case {
    const char* type;
    long n;
    std::array<double, 4> domain;
};

void run_case(const Case& c, std::uint64_t seed) {
    INFO("scene: random_scene_json(\"" << c.type << "\", " << c.n << ", " << seed << ", {"
                                       << c.domain[0] << ", " << c.domain[1] << ", " << c.domain[2]
                                       << ", " << c.domain[3] << "})");
    const Scene s = algvor::parse_scene(algvor::random_scene_json(c.type, c.n, seed, c.domain));
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves << ", unresolved vertices " << d.stats.unresolved);
    check_diagram_against_fields(s, d, 20000, seed ^ 0x5A5A5A5AULL);
    // One norm for all sites (point, power: convex cells; lp: star-shaped about a site inside
    // the domain): every cell is one polygon without holes, or empty.
    const std::string t = c.type;
    if (t == "point" || t == "power" || t == "lp4" || t == "lp8")
        for (const algvor::Cell& cell : d.cells) {
            INFO("cell " << cell.site << ": " << cell.polygons.size() << " polygons, area "
                         << cell.area);
            CHECK(cell.polygons.size() <= 1);
            for (const Polygon& p : cell.polygons)
                CHECK(p.holes.empty());
        }
    const algvor::VerifyReport v = algvor::verify_diagram(s, d, 20000, seed + 1);
    INFO("verify_diagram: " << algvor::summary(v));
    CHECK(v.wrong == 0);
}

constexpr std::array<double, 4> square{-2, 2, -2, 2};
constexpr std::array<double, 4> strip{0, 3, -1, 0.5};

} // namespace

TEST_CASE("random scenes of every field type tile the domain and agree with the exact argmin",
          "[pipeline][tiling]") {
    // n and domains per type chosen so the whole file runs in well under a minute. lp8 has
    // its own test case below.
    const std::vector<Case> cases = {
        {"point", 20, square},       {"point", 50, square},        {"point", 100, square},
        {"point", 60, strip},        {"lp4", 20, square},          {"lp4", 50, square},
        {"lp4", 100, square},        {"lp4", 40, strip},           {"anisotropic", 20, square},
        {"anisotropic", 50, square}, {"anisotropic", 100, square}, {"anisotropic", 40, strip},
        {"power", 20, square},       {"power", 50, square},        {"power", 100, square},
        {"power", 60, strip},        {"moebius", 20, square},      {"moebius", 50, square},
        {"moebius", 100, square},    {"moebius", 60, strip},       {"mixed", 20, square},
        {"mixed", 50, square},       {"mixed", 100, square},       {"mixed", 40, strip},
    };
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        DYNAMIC_SECTION(c.type << " n=" << c.n << " case " << k) {
            run_case(c, test_seed(1000 + k));
        }
    }
}

// lp8 (bisectors of degree 7) failed these checks until the l_p patches were taken in
// closed form on every box (fields/field.hpp; before, their radius came from the root box):
//   - random_scene_json("lp8", 20, 15470894517084673636, {-2, 2, -2, 2}): the cells' areas
//     summed to 16 - 9.59e-7: the leaf [-0.509765625, -0.5087890625] x [-1.16015625,
//     -1.1591796875] (side 2^-10, fields of sites 10 and 19) was in no cell (area 2^-20).
//   - random_scene_json("lp8", 50, 1, {-2, 2, -2, 2}): cells 11 and 26 had a second
//     polygon, of area 7.7e-13 and 3.2e-12 (L8 cells are star-shaped: one polygon each).
// They pass now (and the random case for --rng-seed 1 to 6); n = 400 is in lp8_test.cpp.
// random_scene_json("lp8", 30, 2060719738337298211, {0, 3, -1, 0.5}) (at 5479e60: 300 s,
// 1.1e-3 of the area lost, wrong samples) now takes 1 s: 2476 leaves, 0 unresolved, verify
// 0 wrong of 20000 (algvor random ... --domain 0 3 -1 0.5, then diagram and verify).
TEST_CASE("lp8 scenes tile the domain and agree with the exact argmin",
          "[pipeline][tiling][lp8]") {
    SECTION("fixed: n=20, seed 15470894517084673636") {
        run_case({"lp8", 20, square}, 15470894517084673636ULL);
    }
    SECTION("fixed: n=50, seed 1") {
        run_case({"lp8", 50, square}, 1);
    }
    SECTION("random: n=20") {
        run_case({"lp8", 20, square}, test_seed(3000));
    }
}

namespace {

// A random positive polynomial site, written with short exact decimals.
std::string random_polynomial_site(std::mt19937_64& rng) {
    auto u = [&](double lo, double hi) { return lo + (hi - lo) * double(rng() >> 11) * 0x1p-53; };
    auto dec = [](double v) {
        char b[32];
        std::snprintf(b, sizeof b, "%.3f", v);
        return std::string(b);
    };
    // "x - 0.5" or "x + 0.5": the format has no unary minus after a binary one.
    auto shifted = [&](const char* var, double c) {
        return std::string("(") + var + (c < 0 ? " + " : " - ") + dec(std::fabs(c)) + ")";
    };
    const std::string X = shifted("x", u(-1.9, 1.9)), Y = shifted("y", u(-1.9, 1.9));
    const double a = u(0.5, 2), b = u(0.5, 2);
    const double e = u(-1, 1) * std::sqrt(a * b); // |e| < 2 sqrt(ab): a positive quadratic form
    std::string f = dec(a) + "*" + X + "^2 + " + dec(b) + "*" + Y + "^2 " + (e < 0 ? "- " : "+ ") +
                    dec(std::fabs(e)) + "*" + X + "*" + Y;
    switch (rng() % 3) {
    case 0:
        f += " + " + dec(u(0, 1)) + "*" + X + "^4";
        break;
    case 1:
        f += " + " + dec(u(0, 1)) + "*" + Y + "^4 - " + dec(u(0, 0.2));
        break;
    default:
        f += " + " + dec(u(0, 0.5)) + "*" + X + "^2*" + Y + "^2";
        break;
    }
    return "{\"type\": \"polynomial\", \"f\": \"" + f + "\"}";
}

} // namespace

TEST_CASE("scenes of polynomial sites given as text", "[pipeline][tiling][polynomial]") {
    for (int k = 0; k < 2; ++k) {
        const std::uint64_t seed = test_seed(2000 + std::uint64_t(k));
        std::mt19937_64 rng(seed);
        const int n = k == 0 ? 15 : 40;
        std::string json = "{\"domain\": [-2, 2, -2, 2], \"sites\": [\n";
        for (int i = 0; i < n; ++i)
            json += (i ? ",\n" : "") + random_polynomial_site(rng);
        json += "]}";
        DYNAMIC_SECTION("polynomial n=" << n) {
            INFO("seed " << seed << ", scene:\n" << json);
            const Scene s = algvor::parse_scene(json);
            const Diagram d = algvor::compute_diagram(s, {});
            check_diagram_against_fields(s, d, 20000, seed ^ 0x77ULL);
            const algvor::VerifyReport v = algvor::verify_diagram(s, d, 20000, seed + 1);
            INFO("verify_diagram: " << algvor::summary(v));
            CHECK(v.wrong == 0);
        }
    }
}

// A leaf that not even the fallback star can mesh leaves a hole in the tiling (the l_8 defect
// above). That must be reported, never silent: the cells plus the reported unmeshed area make
// up the domain. random_scene_json("mixed", 200, 7, square) had two such leaves at cd5e3ab
// (2^-19 of area, between two l_6 sites whose side envelopes doubles could not certify; a
// crossing 1e-5 from a segment's end was missing). Since the envelopes go to the ladder
// (segments.hpp) it has none: every leaf is meshed, and the cells alone tile the domain.
// Since l_p patches are taken in closed form (fields/field.hpp) the doubles certify those
// envelopes themselves (no envelope goes to the ladder here any more; the ladder's own
// cases are in coincident_test.cpp).
TEST_CASE("leaves the fallback cannot mesh are counted with their area",
          "[pipeline][tiling][unmeshed]") {
    const Scene s = algvor::parse_scene(algvor::random_scene_json("mixed", 200, 7, square));
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("unmeshed leaves " << d.stats.unmeshed_leaves << ", area " << d.stats.unmeshed_area
                            << ", envelopes on the ladder " << d.stats.ladder_envelopes);
    CHECK(d.stats.unmeshed_leaves == 0);
    CHECK(d.stats.unmeshed_area == 0);
    check_diagram_against_fields(s, d, 20000, 77);
    const algvor::VerifyReport v = algvor::verify_diagram(s, d, 20000, 78);
    INFO("verify_diagram: " << algvor::summary(v));
    CHECK(v.wrong == 0);
}

// random_scene_json("lp8", 100, 1, square) took 95707 leaves and 15 s and lost 476 leaves
// (1.1e-4 of the area) before the side envelopes went to the ladder; now 13890 leaves and
// about 2.5 s. Every leaf meshed, the cells tile, every sample away from a boundary is in
// its exact argmin's cell (the cells' extra polygons of the lp8 case above aside).
TEST_CASE("lp8 n = 100: every leaf meshed", "[pipeline][tiling][lp8][unmeshed]") {
    const Scene s = algvor::parse_scene(algvor::random_scene_json("lp8", 100, 1, square));
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves << ", unmeshed " << d.stats.unmeshed_leaves
                   << ", envelopes on the ladder " << d.stats.ladder_envelopes);
    CHECK(d.stats.unmeshed_leaves == 0);
    check_diagram_against_fields(s, d, 20000, 101);
}

// A vertex exactly at a dyadic corner, (0, 1), of two point sites and an l_4 site (all three
// fields equal 1 there; found by QA). Two exact leaves of the point pair asked for an exact
// neighbour that had been asked for already, were skipped for a rerun that the loop never made
// (nothing new was asked), and left a hole of 7.3e-11 with no unmeshed leaf reported.
TEST_CASE("a leaf waiting for an exact neighbour is never left out of the cells",
          "[pipeline][tiling][unmeshed]") {
    const Scene s = algvor::parse_scene(
        R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "point", "p": [1, 1]},
            {"type": "lp", "p": [-1, 1], "exponent": 4}, {"type": "point", "p": [0, 0]}]})");
    const Diagram d = algvor::compute_diagram(s, {});
    CHECK(d.stats.unmeshed_leaves == 0);
    CHECK(std::fabs(total_area(d) - 16) <= 1e-12);
    check_diagram_against_fields(s, d, 20000, 91);
}

TEST_CASE("tiling: cell areas are precise on a small domain far from the origin",
          "[tiling][area]") {
    // QA (2026-12-18, third sweep): 60 points in [1, 1 + 1e-5]^2. The rings tile the domain
    // exactly (their exact shoelace areas sum to its area), but the `area` of the cells, a
    // shoelace of absolute coordinates in doubles, summed to the domain's within 8.3e-8 only.
    // Independent answer: each ring's shoelace in exact rationals from the output's doubles.
    const std::array<double, 4> dom{1, 1.00001, 1, 1.00001};
    const Scene s = algvor::parse_scene(algvor::random_scene_json("point", 60, 5, dom));
    const Diagram d = algvor::compute_diagram(s, {});
    using algvor::Rational;
    const auto exact_ring = [](const Ring& r) {
        Rational a(0);
        for (std::size_t i = 0; i + 1 < r.pts.size(); ++i)
            a = a + Rational::from_double(r.pts[i][0]) * Rational::from_double(r.pts[i + 1][1]) -
                Rational::from_double(r.pts[i + 1][0]) * Rational::from_double(r.pts[i][1]);
        return a * Rational(1, 2);
    };
    const Rational exact_domain = (Rational::from_double(dom[1]) - Rational::from_double(dom[0])) *
                                  (Rational::from_double(dom[3]) - Rational::from_double(dom[2]));
    const double domain = exact_domain.to_double_down();
    Rational exact_total(0);
    double total = 0;
    for (const algvor::Cell& c : d.cells) {
        Rational a(0);
        for (const algvor::Polygon& p : c.polygons) {
            a = a + exact_ring(p.outer);
            for (const Ring& h : p.holes)
                a = a + exact_ring(h);
        }
        INFO("cell " << c.site);
        CHECK(std::fabs(c.area - a.to_double_down()) <= 1e-12 * domain);
        exact_total = exact_total + a;
        total += c.area;
    }
    CHECK(std::fabs((exact_total - exact_domain).to_double_down()) <= 1e-14 * domain);
    CHECK(std::fabs(total - domain) <= 1e-12 * domain);
}

TEST_CASE("tiling: thin parallel cells of points on a line are not split to min_box",
          "[tiling][linear]") {
    // QA (2026-12-18, third sweep): points 0.02 apart on the line y = -1 have strips 20 eps
    // wide for cells; far from the line, the min/max bounds of several neighbours overlap on
    // boxes of eps, and boxes of five or more fields of the family went on to min_box: five
    // such points took 951011 leaves (800 MB), ten 3.1 million (2.6 GB), fifty ran past 300 s
    // and 16 GB. Independent answer: the strips, bounded by x = the midpoints, of area 4 * width.
    for (const int n : {5, 10}) {
        INFO(n << " points");
        const double x0 = -0.1;
        std::string sites;
        std::vector<double> x;
        for (int i = 0; i < n; ++i) {
            x.push_back(x0 + 0.02 * i);
            char buf[96];
            std::snprintf(buf, sizeof buf, "%s{\"type\": \"point\", \"p\": [%.17g, -1]}",
                          i ? ", " : "", x.back());
            sites += buf;
        }
        const Scene s =
            algvor::parse_scene(R"({"domain": [-2, 2, -2, 2], "sites": [)" + sites + "]}");
        const Diagram d = algvor::compute_diagram(s, {});
        CHECK(d.stats.leaves < 20000);
        CHECK(d.vertices.empty());
        REQUIRE(d.edges.size() == std::size_t(n - 1));
        for (const algvor::Edge& e : d.edges) {
            REQUIRE(e.sites[1] == e.sites[0] + 1);
            const double mid = (x[std::size_t(e.sites[0])] + x[std::size_t(e.sites[1])]) / 2;
            double ylo = INFINITY, yhi = -INFINITY;
            for (const Point2& p : e.pts) {
                CHECK(std::fabs(p[0] - mid) <= d.eps);
                ylo = std::min(ylo, p[1]);
                yhi = std::max(yhi, p[1]);
            }
            CHECK(ylo == -2);
            CHECK(yhi == 2);
        }
        for (int i = 0; i < n; ++i) {
            const double lo = i == 0 ? -2 : (x[std::size_t(i - 1)] + x[std::size_t(i)]) / 2;
            const double hi = i == n - 1 ? 2 : (x[std::size_t(i)] + x[std::size_t(i + 1)]) / 2;
            INFO("cell " << i);
            CHECK(d.cells[std::size_t(i)].area == Approx(4 * (hi - lo)).epsilon(1e-9));
        }
    }
}

TEST_CASE("a domain 2^-662 wide: its diagram is the scaled one", "[pipeline][tiling]") {
    // 300 anisotropic sites M = 2^996 I in [-2^-663, 2^-663]^2 (about 1e-200; the review of
    // 7b32ab5): the domain's area underflows to 0, and so did the leaves', whose ratio sized
    // the vector of leaves: NaN, and `vector::reserve` threw on a valid scene. Independent
    // answer: scaled by 2^663 exactly (the sites, the domain), the fields are 2^-330 times
    // Euclidean ones, so the Voronoi edges join the same pairs of sites as those of the point
    // sites at the scaled positions in [-1, 1]^2.
    std::mt19937_64 rng(test_seed(77));
    std::uniform_real_distribution<double> u(-1, 1);
    char domain[120];
    std::snprintf(domain, sizeof domain, "[%.17g, %.17g, %.17g, %.17g]", -0x1p-663, 0x1p-663,
                  -0x1p-663, 0x1p-663);
    std::string tiny = std::string(R"({"domain": )") + domain + R"(, "sites": [)";
    std::string unit = R"({"domain": [-1, 1, -1, 1], "sites": [)";
    for (int k = 0; k < 300; ++k) {
        const double x = u(rng), y = u(rng);
        char site[200];
        std::snprintf(site, sizeof site,
                      R"(%s{"type": "anisotropic", "p": [%.17g, %.17g], "M": [[%.17g, 0], [0, %.17g]]})",
                      k ? ", " : "", std::ldexp(x, -663), std::ldexp(y, -663), 0x1p996, 0x1p996);
        tiny += site;
        std::snprintf(site, sizeof site, R"(%s{"type": "point", "p": [%.17g, %.17g]})",
                      k ? ", " : "", x, y);
        unit += site;
    }
    tiny += "]}";
    unit += "]}";
    auto pairs = [](const Diagram& d) {
        std::vector<std::array<int, 2>> p;
        for (const algvor::Edge& e : d.edges)
            p.push_back(e.sites);
        std::sort(p.begin(), p.end());
        p.erase(std::unique(p.begin(), p.end()), p.end());
        return p;
    };
    const Diagram d = algvor::compute_diagram(algvor::parse_scene(tiny), {});
    const Diagram e = algvor::compute_diagram(algvor::parse_scene(unit), {});
    INFO("leaves " << d.stats.leaves << " and " << e.stats.leaves);
    CHECK(d.stats.leaves > 1024); // past the first 1024, where the room is predicted
    CHECK(d.stats.unresolved == 0);
    CHECK(pairs(d) == pairs(e));
}

// Curved explicit fields whose bisector lies exactly on a split line of the subdivision
// (x = 0 or y = 0 of [-2, 2]^2) or on a side of the domain: l_4 sites mirror images about
// the line. The leaves along the line could not isolate the zeros of a difference that
// vanishes on their whole side, went down to eps and were meshed as fallback stars: a
// zig-zag edge of 8193 points, a vertex of the two and a third site on the line
// `unresolved`, saw-tooth slivers of the outside cells along the domain's sides. Now the
// tie is proved exactly (the fields' polynomials restricted to the line are equal), each leaf
// drops the larger field off its tied side, and the cut of the tied segment's envelope is the
// vertex (src/mesh/leaf.cpp, segments.*, faces.cpp). Checked against independent answers:
// closed-form l_4 values in long double for the vertex, the exact fields for samples.
#include "pipeline_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace pipeline;

namespace {

// The edges of the pair (a, b), a < b.
std::vector<const algvor::Edge*> edges_of(const Diagram& d, int a, int b) {
    std::vector<const algvor::Edge*> r;
    for (const algvor::Edge& e : d.edges)
        if (e.sites[0] == a && e.sites[1] == b)
            r.push_back(&e);
    return r;
}

// The zero in [lo, hi] of g, by bisection in long double (g changes sign on [lo, hi]).
template <class G> long double bisect(const G& g, long double lo, long double hi) {
    const bool neg_lo = g(lo) < 0;
    for (int it = 0; it < 200; ++it) {
        const long double m = 0.5L * (lo + hi);
        ((g(m) < 0) == neg_lo ? lo : hi) = m;
    }
    return 0.5L * (lo + hi);
}

} // namespace

TEST_CASE("two l_4 sites mirrored about the split line x = 0", "[pipeline][tie]") {
    const Scene s = algvor::parse_scene(
        R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "lp", "p": [-1, 0], "exponent": 4},)"
        R"( {"type": "lp", "p": [1, 0], "exponent": 4}]})");
    algvor::DiagramOptions opt;
    opt.keep_leaves = true;
    const Diagram d = algvor::compute_diagram(s, opt);
    // No box along the line below the max_box grid (2^-5 on [-2, 2]^2): before, every box
    // along x = 0 went down to eps.
    double smallest = 1e300;
    for (const algvor::LeafBox& l : d.leaves)
        smallest = std::min(smallest, std::min(l.x1 - l.x0, l.y1 - l.y0));
    INFO("leaves " << d.stats.leaves << ", smallest side " << smallest);
    CHECK(smallest >= 0x1p-5);
    CHECK(d.stats.leaves <= 1024);
    // One edge, on x = 0 exactly, from the bottom of the domain to its top.
    const auto e = edges_of(d, 0, 1);
    REQUIRE(e.size() == 1);
    for (const Point2& q : e[0]->pts)
        CHECK(q[0] == 0);
    const double y0 = std::min(e[0]->pts.front()[1], e[0]->pts.back()[1]),
                 y1 = std::max(e[0]->pts.front()[1], e[0]->pts.back()[1]);
    CHECK(y0 == -2);
    CHECK(y1 == 2);
    CHECK(d.vertices.empty());
    // Each cell is a half of the domain (the exact bisector is x = 0: (x+1)^4 - (x-1)^4 =
    // 8x^3 + 8x).
    CHECK(std::fabs(d.cells[0].area - 8) <= 1e-12);
    CHECK(std::fabs(d.cells[1].area - 8) <= 1e-12);
    check_diagram_against_fields(s, d, 20000, test_seed(71));
}

TEST_CASE("a vertex of a third l_4 site on the tied line", "[pipeline][tie]") {
    struct Case {
        const char* json;
        int axis;               // the tied line: x = 0 (axis 0) or y = 0 (axis 1)
        long double a[2], b[2]; // the tied pair's sites (l_4), and the third site c
        long double c[2];
        int p; // the third site's exponent
    };
    const Case cases[] = {
        {R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "lp", "p": [-1, 0.5], "exponent": 4},)"
         R"( {"type": "lp", "p": [1, 0.5], "exponent": 4}, {"type": "lp", "p": [0.3, -1], "exponent": 4}]})",
         0, {-1, 0.5L}, {1, 0.5L}, {0.3L, -1}, 4},
        {R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "lp", "p": [0.5, 0.3], "exponent": 4},)"
         R"( {"type": "lp", "p": [-0.5, 0.3], "exponent": 4}, {"type": "lp", "p": [0.2, -1], "exponent": 4}]})",
         0, {0.5L, 0.3L}, {-0.5L, 0.3L}, {0.2L, -1}, 4},
        {R"({"domain": [-2, 2, -2, 2], "sites": [{"type": "lp", "p": [-0.7, 0.5], "exponent": 4},)"
         R"( {"type": "lp", "p": [-0.7, -0.5], "exponent": 4}, {"type": "lp", "p": [1, 0.2], "exponent": 6}]})",
         1, {-0.7L, 0.5L}, {-0.7L, -0.5L}, {1, 0.2L}, 6},
    };
    for (const Case& k : cases) {
        INFO(k.json);
        const Scene s = algvor::parse_scene(k.json);
        const Diagram d = algvor::compute_diagram(s, {});
        // The vertex, independently: on the line (free coordinate t) f_a = f_c, closed forms
        // of l_p in long double (the scenes' decimals as long doubles: within 1e-16 of the
        // doubles the fields take, far below eps).
        auto on_line = [&](long double t) {
            return k.axis == 0 ? std::array<long double, 2>{0, t} : std::array<long double, 2>{t, 0};
        };
        auto lp = [](const long double* site, std::array<long double, 2> q, int e) {
            return std::pow(q[0] - site[0], (long double)e) + std::pow(q[1] - site[1], (long double)e);
        };
        // The tie: f_a = f_b on the whole line (mirror images about it).
        for (long double t : {-1.5L, -0.2L, 0.7L})
            REQUIRE(std::fabs(lp(k.a, on_line(t), 4) - lp(k.b, on_line(t), 4)) <= 1e-15L);
        auto g = [&](long double t) { return lp(k.a, on_line(t), 4) - lp(k.c, on_line(t), k.p); };
        // One sign change of g on the line within the domain, bracketed by a scan.
        long double lo = -2, hi = 2;
        int changes = 0;
        for (int i = 0; i < 4000; ++i) {
            const long double t0 = -2 + i * 0.001L, t1 = t0 + 0.001L;
            if ((g(t0) < 0) != (g(t1) < 0))
                lo = t0, hi = t1, ++changes;
        }
        REQUIRE(changes == 1);
        const long double t = bisect(g, lo, hi);
        const Point2 truth = k.axis == 0 ? Point2{0, double(t)} : Point2{double(t), 0};
        INFO("true vertex (" << truth[0] << ", " << truth[1] << "), eps " << d.eps);
        CHECK(d.stats.unresolved == 0);
        REQUIRE(d.vertices.size() == 1);
        const algvor::Vertex& v = d.vertices[0];
        CHECK(v.sites == std::vector<int>{0, 1, 2});
        CHECK(v.certificate != algvor::Certificate::unresolved);
        CHECK(std::hypot(v.p[0] - truth[0], v.p[1] - truth[1]) <= d.eps);
        // The edge of the tied pair: one piece of the line, from the vertex to the boundary.
        const auto e = edges_of(d, 0, 1);
        REQUIRE(e.size() == 1);
        for (const Point2& q : e[0]->pts)
            CHECK(q[std::size_t(k.axis)] == 0);
        CHECK((e[0]->pts.front() == v.p || e[0]->pts.back() == v.p));
        check_diagram_against_fields(s, d, 20000, test_seed(72));
    }
}

TEST_CASE("an l_4 grid whose outer rows are mirror images about the domain's sides",
          "[pipeline][tie][boundary]") {
    std::string json = R"({"domain": [0.5, 3.5, 0.5, 3.5], "sites": [)";
    for (int i = 0; i <= 4; ++i)
        for (int j = 0; j <= 4; ++j)
            json += std::string(i + j ? ", " : "") + R"({"type": "lp", "p": [)" +
                    std::to_string(i) + ", " + std::to_string(j) + R"(], "exponent": 4})";
    json += "]}";
    const Scene s = algvor::parse_scene(json);
    const Diagram d = algvor::compute_diagram(s, {});
    // Site (i, j) is index 5 i + j. The inner 3 x 3 sites own the unit squares around them
    // (l_4 of a unit grid: the bisectors of neighbours are the mid lines); the outer ones are
    // least only on the domain's boundary: no area (before: slivers of 1.8e-4 in up to 9
    // polygons along the sides).
    for (int i = 0; i <= 4; ++i)
        for (int j = 0; j <= 4; ++j) {
            const algvor::Cell& c = d.cells[std::size_t(5 * i + j)];
            const bool inner = i >= 1 && i <= 3 && j >= 1 && j <= 3;
            INFO("site (" << i << ", " << j << "): area " << c.area << ", polygons "
                          << c.polygons.size());
            if (inner) {
                CHECK(std::fabs(c.area - 1) <= 1e-12);
                CHECK(c.polygons.size() == 1);
            } else {
                CHECK(c.area <= 1e-12);
            }
        }
    // Every edge of an inner and an outer site lies within eps of the side between them (the
    // stated precision; the tie is drawn on the line, but for the stars at the four-fold
    // points of the boundary, (3.5, 2.5) and the like: a leaf there holds two tied pairs and
    // leaves them to the fallback star as before, so 4 pairs still come in 3 pieces, which is
    // not checked here).
    for (const algvor::Edge& e : d.edges) {
        const int i0 = e.sites[0] / 5, j0 = e.sites[0] % 5, i1 = e.sites[1] / 5, j1 = e.sites[1] % 5;
        const bool outer0 = i0 == 0 || i0 == 4 || j0 == 0 || j0 == 4,
                   outer1 = i1 == 0 || i1 == 4 || j1 == 0 || j1 == 4;
        if (outer0 == outer1)
            continue;
        // An inner and an outer site: their bisector is the side between them.
        const int axis = i0 == i1 ? 1 : 0;
        const double c = 0.5 * ((axis == 0 ? i0 + i1 : j0 + j1));
        INFO("edge of " << e.sites[0] << ", " << e.sites[1]);
        for (const Point2& q : e.pts)
            CHECK(std::fabs(q[std::size_t(axis)] - c) <= d.eps);
    }
    check_diagram_against_fields(s, d, 20000, test_seed(73));
}

// Voronoi edges shorter than min_box (eps/4096) between two true vertices of curved fields.
//
// Seven anisotropic sites of random anisotropic n = 10^5 seed 1 (the ones within 0.01 of
// (0.1693, -1.4811), on the same domain [-2, 2]^2, so the subdivision's boxes and patches
// about that place are the full scene's): sites 0, 3, 4, 6 have three true vertices, the
// closest two 2.6e-7 apart (min_box is 2.4e-7). With boxes of three or more fields stopping
// at min_box, one leaf held the two and the diagram reported an extra `unresolved` vertex of
// four sites beside them (2 in the n = 10^5 scene, 136 in 10^6); such boxes now go on to
// vertex_min_box.
//
// Independent answer: the vertices by Newton's method in long double on the quadratic forms
// written here, kept where no other site's field is below (a true vertex of the diagram).
#include "pipeline_support.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace pipeline;

namespace {

const double sites[7][5] = { // p, then M's a, b, c: [[a, b], [b, c]]
    {0.16475580347831498, -1.4761710352567152, 3.040978587034484, 1.0245721952163112, 1.582729251049873},
    {0.17011221806565446, -1.4900624708159529, 1.4907184940561322, 0.15071148441398594, 1.7131888985921153},
    {0.16332386328365933, -1.4801806502624095, 2.166958514528275, 0.4287080155902895, 0.9118618414416384},
    {0.15931716643896676, -1.4865140837265547, 0.9001159171249691, -1.2015606049484864, 3.22352273928983},
    {0.1681283377281182, -1.487503679662951, 1.3132224840399154, -0.0772707550428326, 1.3014006893660552},
    {0.16077918481336662, -1.4776215243231494, 2.590474821206402, -0.17482701332517928, 1.0436190428763987},
    {0.17371815888626285, -1.4796649514502986, 2.5204942841312388, -0.0005817904875448571, 2.5175572323894},
};

std::string scene_json() {
    std::string json = R"({"domain": [-2, 2, -2, 2], "sites": [)";
    for (int i = 0; i < 7; ++i) {
        const double* t = sites[i];
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      R"(%s{"type": "anisotropic", "p": [%.17g, %.17g], "M": [[%.17g, %.17g], [%.17g, %.17g]]})",
                      i ? ", " : "", t[0], t[1], t[2], t[3], t[3], t[4]);
        json += buf;
    }
    return json + "]}";
}

using LD = long double;
struct Quadric {
    LD px, py, a, b, c; // (q - p)^T [[a, b], [b, c]] (q - p)
    LD f(LD x, LD y) const {
        const LD u = x - px, v = y - py;
        return a * u * u + 2 * b * u * v + c * v * v;
    }
    std::array<LD, 2> grad(LD x, LD y) const {
        const LD u = x - px, v = y - py;
        return {2 * (a * u + b * v), 2 * (b * u + c * v)};
    }
};

} // namespace

TEST_CASE("two true vertices 7e-8 apart are two vertices, not one unresolved", "[short_edge]") {
    const Scene s = algvor::parse_scene(scene_json());
    std::vector<Quadric> q;
    for (const double* t : sites)
        q.push_back({t[0], t[1], t[2], t[3], t[4]});
    // The true vertices among sites 0, 3, 4, 6 near (0.1692747, -1.4810584).
    struct TrueVertex {
        std::array<int, 3> sites;
        LD x, y;
    };
    std::vector<TrueVertex> truth;
    const int four[4] = {0, 3, 4, 6};
    for (int skip = 0; skip < 4; ++skip) {
        std::array<int, 3> t{};
        for (int k = 0, m = 0; k < 4; ++k)
            if (k != skip)
                t[std::size_t(m++)] = four[k];
        LD x = 0.1692747L, y = -1.4810584L;
        for (int it = 0; it < 60; ++it) {
            const Quadric &i = q[std::size_t(t[0])], &j = q[std::size_t(t[1])],
                          &k = q[std::size_t(t[2])];
            const LD f1 = i.f(x, y) - j.f(x, y), f2 = i.f(x, y) - k.f(x, y);
            const auto gi = i.grad(x, y), gj = j.grad(x, y), gk = k.grad(x, y);
            const LD a = gi[0] - gj[0], b = gi[1] - gj[1], c = gi[0] - gk[0], e = gi[1] - gk[1];
            const LD det = a * e - b * c;
            x -= (f1 * e - b * f2) / det;
            y -= (a * f2 - f1 * c) / det;
        }
        const LD v = q[std::size_t(t[0])].f(x, y);
        bool lowest = true;
        for (std::size_t m = 0; m < q.size(); ++m)
            if (m != std::size_t(t[0]) && m != std::size_t(t[1]) && m != std::size_t(t[2]) &&
                q[m].f(x, y) < v)
                lowest = false;
        if (lowest)
            truth.push_back({t, x, y});
    }
    REQUIRE(truth.size() == 3); // the scene is what this test is about
    LD closest = INFINITY;
    for (std::size_t a = 0; a < truth.size(); ++a)
        for (std::size_t b = a + 1; b < truth.size(); ++b)
            closest = std::min(closest, std::hypot(truth[a].x - truth[b].x, truth[a].y - truth[b].y));
    INFO("closest two true vertices " << double(closest) << " apart");
    REQUIRE(closest < 2 * 0.001 / 4096); // within two min_box of each other

    const Diagram d = algvor::compute_diagram(s, {});
    CHECK(d.stats.unresolved == 0);
    for (const TrueVertex& t : truth) {
        int found = 0;
        for (const algvor::Vertex& v : d.vertices)
            if (v.sites == std::vector<int>(t.sites.begin(), t.sites.end()) &&
                std::hypot(LD(v.p[0]) - t.x, LD(v.p[1]) - t.y) < 1e-8)
                ++found;
        INFO("vertex of sites " << t.sites[0] << ", " << t.sites[1] << ", " << t.sites[2]
                                << " at (" << double(t.x) << ", " << double(t.y) << ")");
        CHECK(found == 1);
    }
    for (const algvor::Vertex& v : d.vertices)
        CHECK(v.sites.size() == 3);
    check_diagram_against_fields(s, d, 20000, test_seed(501));
}

// The leaves of two or three point sites that the subdivision proves by the closed form
// (linear_leaf, src/mesh/leaf.hpp) from its pairwise test's signs, without splitting the
// leaves' patches (src/subdivision/subdivision.cpp), must be the leaves that analyze_leaf
// makes from those patches. Each leaf's patches are rebuilt here by the subdivision's splits
// from the domain (at the midpoint of the longer side, x on a tie), the leaf analysed afresh
// and compared, every number exactly.
#include "src/fields/field.hpp"
#include "src/mesh/degenerate.hpp"
#include "src/mesh/leaf.hpp"
#include "src/scene/scene.hpp"
#include "src/subdivision/subdivision.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace algvor;

namespace {

// n random point sites on [-1, 1]^2 (a fixed seed).
Scene random_points(std::uint64_t seed, int n) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    std::ostringstream s;
    s.precision(17);
    s << R"({"domain": [-1, 1, -1, 1], "sites": [)";
    for (int i = 0; i < n; ++i)
        s << (i ? ", " : "") << R"({"type": "point", "p": [)" << u(rng) << ", " << u(rng) << "]}";
    s << "]}";
    return parse_scene(s.str());
}

// The patch of `f` over `leaf` as the subdivision makes it: split from the domain's down the
// boxes that hold `leaf`.
Patch patch_by_splits(const Field& f, const Box& domain, const Box& leaf) {
    Patch p = f.on_box(domain), lo, hi;
    Box b = domain;
    while (b.lo[0] != leaf.lo[0] || b.hi[0] != leaf.hi[0] || b.lo[1] != leaf.lo[1] ||
           b.hi[1] != leaf.hi[1]) {
        const std::size_t axis = b.width(0) >= b.width(1) ? 0 : 1;
        const double mid = 0.5 * (b.lo[axis] + b.hi[axis]);
        split(p, int(axis), lo, hi);
        if (leaf.lo[axis] >= mid) {
            p = hi;
            b.lo[axis] = mid;
        } else {
            p = lo;
            b.hi[axis] = mid;
        }
    }
    return p;
}

void check_same(const LeafMesh& a, const LeafMesh& b) {
    CHECK(std::vector<int>(a.fields.begin(), a.fields.end()) ==
          std::vector<int>(b.fields.begin(), b.fields.end()));
    REQUIRE(a.pairs.size() == b.pairs.size());
    for (std::size_t i = 0; i < a.pairs.size(); ++i) {
        CHECK(a.pairs[i].a == b.pairs[i].a);
        CHECK(a.pairs[i].b == b.pairs[i].b);
        CHECK(a.pairs[i].axis == b.pairs[i].axis);
        CHECK(a.pairs[i].enclosures == b.pairs[i].enclosures);
        CHECK(a.pairs[i].single_crossing == b.pairs[i].single_crossing);
        CHECK(a.pairs[i].slope_width == b.pairs[i].slope_width);
        CHECK(!a.pairs[i].derivatives == !b.pairs[i].derivatives);
    }
    REQUIRE(a.zeros.size() == b.zeros.size());
    for (std::size_t i = 0; i < a.zeros.size(); ++i) {
        CHECK(a.zeros[i].pair == b.zeros[i].pair);
        CHECK(a.zeros[i].side == b.zeros[i].side);
        CHECK(a.zeros[i].u_lo == b.zeros[i].u_lo);
        CHECK(a.zeros[i].u_hi == b.zeros[i].u_hi);
    }
    REQUIRE(a.arcs.size() == b.arcs.size());
    for (std::size_t i = 0; i < a.arcs.size(); ++i) {
        CHECK(a.arcs[i].pair == b.arcs[i].pair);
        CHECK(a.arcs[i].z0 == b.arcs[i].z0);
        CHECK(a.arcs[i].z1 == b.arcs[i].z1);
    }
    CHECK(a.has_vertex == b.has_vertex);
    CHECK(a.vertex[0] == b.vertex[0]);
    CHECK(a.vertex[1] == b.vertex[1]);
}

} // namespace

TEST_CASE("a leaf proved from the pairwise test's signs is analyze_leaf's", "[subdivision]") {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
        INFO("seed " << seed);
        const Scene scene = random_points(seed, 60);
        const FieldSet fs = make_fields(scene, false);
        const LinearForms lf = linear_forms(fs);
        const Box domain{2, {-1, -1, 0}, {1, 1, 0}};
        SubdivisionOptions so; // the default mode's, with the linear families
        so.eps = 1e-3;
        so.max_box = 0.05;
        so.min_box = so.eps / 4096;
        so.linear = &lf;
        const SubdivisionResult res = subdivide(fs, domain, so);
        std::size_t compared = 0, with_vertex = 0;
        for (const LeafMesh& leaf : res.leaves) {
            if (leaf.fields.size() < 2 || leaf.fallback || leaf.exact)
                continue;
            const std::vector<int> fields(leaf.fields.begin(), leaf.fields.end());
            std::vector<Patch> patches;
            for (int id : fields)
                patches.push_back(patch_by_splits(*fs.fields[std::size_t(id)], domain, leaf.box));
            std::vector<const Patch*> ptr;
            for (const Patch& p : patches)
                ptr.push_back(&p);
            LeafMesh again;
            INFO("leaf [" << leaf.box.lo[0] << ", " << leaf.box.hi[0] << "] x ["
                          << leaf.box.lo[1] << ", " << leaf.box.hi[1] << "]");
            REQUIRE(analyze_leaf(leaf.box, fields, ptr, fs, again));
            check_same(leaf, again);
            ++compared;
            with_vertex += leaf.has_vertex;
        }
        // (Most leaves of a point scene: with and without a vertex.)
        CHECK(compared > 300);
        CHECK(with_vertex > 50);
    }
}

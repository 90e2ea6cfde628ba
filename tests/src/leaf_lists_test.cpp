// A leaf's three lists in one block (SharedBlock, src/mesh/leaf.hpp): each list reads its own
// part, grows into a block of its own, and the block is freed once, with its size, when the
// last list holding a share lets go, in any order. The allocations are counted by replacing
// the global operator new and delete in this executable (tests/src/allocation_count.hpp).
#include "src/fields/field.hpp"
#include "src/mesh/leaf.hpp"
#include "src/scene/scene.hpp"

#include "tests/src/allocation_count.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <memory>
#include <new>
#include <utility>
#include <vector>

using namespace algvor;

using namespace allocation_count;

namespace {

LeafPair pair_with(const std::shared_ptr<const std::array<Patch, 2>>& d, int a) {
    LeafPair lp;
    lp.a = a;
    lp.b = a + 1;
    lp.derivatives = d;
    return lp;
}

// A leaf's lists in one block: one pair (holding `d`), two zeros, one arc.
void fill(LeafMesh& m, const std::shared_ptr<const std::array<Patch, 2>>& d) {
    LeafPair pairs[1] = {pair_with(d, 0)};
    LeafZero zeros[2] = {{0, bottom, 0.25, 0.375}, {0, top, 0.5, 0.625}};
    LeafArc arcs[1] = {{0, 0, 1}};
    SharedBlock<LeafPair, LeafZero, LeafArc>::fill(m.pairs, pairs, 1, m.zeros, zeros, 2, m.arcs,
                                                   arcs, 1);
}

} // namespace

TEST_CASE("a leaf's lists in one block: one allocation, freed once by the last list",
          "[leaf]") {
    const auto d = std::make_shared<const std::array<Patch, 2>>();
    // Every order of letting go: 0 pairs, 1 zeros, 2 arcs.
    const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& order : orders) {
        Track t;
        {
            LeafMesh m;
            fill(m, d);
            REQUIRE(n_news == 1);
            REQUIRE(n_live == 1);
            REQUIRE(d.use_count() == 2);
            CHECK(m.pairs.size() == 1);
            CHECK(m.pairs[0].b == 1);
            CHECK(m.zeros.size() == 2);
            CHECK(m.zeros[1].u_hi == 0.625);
            CHECK(m.arcs.size() == 1);
            CHECK(m.arcs[0].z1 == 1);
            // No spare room in a share.
            CHECK(m.pairs.capacity() == 1);
            CHECK(m.zeros.capacity() == 2);
            int live_before[3];
            for (int s = 0; s < 3; ++s) {
                live_before[s] = n_live;
                if (order[s] == 0)
                    [[maybe_unused]] const auto gone = std::move(m.pairs);
                else if (order[s] == 1)
                    [[maybe_unused]] const auto gone = std::move(m.zeros);
                else
                    [[maybe_unused]] const auto gone = std::move(m.arcs);
            }
            const int live_after = n_live;
            CHECK(live_before[0] == 1); // until the last one lets go
            CHECK(live_before[1] == 1);
            CHECK(live_before[2] == 1);
            CHECK(live_after == 0);
            CHECK(d.use_count() == 1); // the pair destroyed
        }
        CHECK(n_live == 0);
        CHECK(bad_frees == 0);
    }
}

TEST_CASE("cleared lists let go of their shares", "[leaf]") {
    const auto d = std::make_shared<const std::array<Patch, 2>>();
    Track t;
    {
        LeafMesh m;
        fill(m, d);
        m.pairs.clear();
        CHECK(m.pairs.capacity() == 0);
        CHECK(d.use_count() == 1);
        m.zeros.clear();
        CHECK(n_live == 1); // the arcs still hold a share
        CHECK(m.arcs[0].z1 == 1);
        m.arcs.clear();
        CHECK(n_live == 0); // freed with the last share, not with the leaf
        m.arcs.push_back({0, 1, 2});
        CHECK(n_live == 1);
    }
    CHECK(n_live == 0);
    CHECK(bad_frees == 0);
}

TEST_CASE("a list sharing a block grows into its own, the others still read theirs",
          "[leaf]") {
    const auto d = std::make_shared<const std::array<Patch, 2>>();
    Track t;
    {
        LeafMesh m;
        fill(m, d);
        m.zeros.push_back({0, left, 0.125, 0.25}); // copied out: a block of its own
        CHECK(n_live == 2);
        REQUIRE(m.zeros.size() == 3);
        CHECK(m.zeros[0].u_lo == 0.25);
        CHECK(m.zeros[2].side == left);
        CHECK(m.pairs[0].derivatives == d);
        CHECK(m.arcs[0].z0 == 0);
        m.pairs.emplace_back() = pair_with(d, 1);
        CHECK(m.pairs.size() == 2);
        CHECK(m.pairs[0].a == 0);
        CHECK(m.pairs[1].a == 1);
        CHECK(n_live == 3); // the shared block: the arcs still hold a share
        CHECK(d.use_count() == 3);
        m.arcs.clear();
        m.arcs.push_back({0, 1, 2});
        CHECK(n_live == 3); // arcs' own block; the shared one freed
        CHECK(m.arcs[0].z1 == 2);

        // A copy owns its blocks; moves carry the shares.
        LeafMesh a;
        fill(a, d);
        LeafMesh b = a;
        CHECK(b.zeros.size() == 2);
        CHECK(b.zeros[1].u_lo == 0.5);
        LeafMesh c = std::move(a);
        CHECK(a.pairs.empty());
        CHECK(c.arcs[0].z1 == 1);
        c = LeafMesh{}; // all three shares let go
        b = m;          // assigned over copies
        CHECK(b.zeros.size() == 3);
    }
    CHECK(n_live == 0);
    CHECK(bad_frees == 0);
    CHECK(d.use_count() == 1);
}

TEST_CASE("a linear leaf's lists are made in one block", "[leaf]") {
    // Two points whose bisector, 0.6 x + 0.18 y = 0.1941, crosses the bottom and top sides of
    // [0, 1/2]^2.
    const Scene scene =
        parse_scene(R"({"domain": [0, 0.5, 0, 0.5], "sites": [)"
                    R"({"type": "point", "p": [0.1, 0.2]}, {"type": "point", "p": [0.4, 0.29]}]})");
    const FieldSet fs = make_fields(scene, true);
    Box box;
    box.lo = {0, 0, 0};
    box.hi = {0.5, 0.5, 0};
    const std::vector<int> fields = {0, 1};
    std::vector<Patch> patches;
    for (int f : fields)
        patches.push_back(fs.fields[std::size_t(f)]->on_box(box));
    const std::vector<const Patch*> pp = {&patches[0], &patches[1]};
    LeafMesh m;
    {
        Track t;
        REQUIRE(analyze_leaf(box, fields, pp, fs, m));
        CHECK(n_news == 1); // one block for the pairs, zeros and arcs (the fields in place)
    }
    REQUIRE(m.pairs.size() == 1);
    REQUIRE(m.zeros.size() == 2);
    REQUIRE(m.arcs.size() == 1);
    CHECK(m.zeros[0].side + m.zeros[1].side == bottom + top);
    CHECK(m.zeros[0].side != m.zeros[1].side);
    CHECK(m.pairs.capacity() == 1); // a share: no spare room
}

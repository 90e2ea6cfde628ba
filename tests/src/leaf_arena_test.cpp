// Leaves' blocks carved from the chunks of a LeafArena (src/mesh/leaf.hpp): one allocation a
// chunk, not one a leaf; each leaf reads its own lists; a chunk is freed, with its size, when
// the last block carved from it lets go, in any order, before or after the arena itself goes.
// The allocations are counted by replacing the global operator new and delete in this
// executable (tests/src/allocation_count.hpp; tracked only inside a Track scope).
#include "src/mesh/leaf.hpp"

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

// Leaf k's lists: one pair (a = k), `nz` zeros (u_lo = k + z), one arc (z1 = k), from `arena`.
void fill(LeafMesh& m, int k, std::size_t nz, LeafArena* arena) {
    LeafPair pairs[1];
    pairs[0].a = k;
    pairs[0].b = k + 1;
    LeafZero zeros[400]; // (not a vector: its allocation would be counted)
    for (std::size_t z = 0; z < nz; ++z)
        zeros[z] = {0, bottom, double(k) + double(z), double(k) + double(z) + 0.5};
    LeafArc arcs[1] = {{0, 0, k}};
    SharedBlock<LeafPair, LeafZero, LeafArc>::fill(m.pairs, pairs, 1, m.zeros, zeros, nz,
                                                   m.arcs, arcs, 1, arena);
}

bool reads_its_own(const LeafMesh& m, int k, std::size_t nz) {
    if (m.pairs.size() != 1 || m.pairs[0].a != k || m.pairs[0].b != k + 1)
        return false;
    if (m.zeros.size() != nz || m.arcs.size() != 1 || m.arcs[0].z1 != k)
        return false;
    for (std::size_t z = 0; z < nz; ++z)
        if (m.zeros[z].u_lo != double(k) + double(z) || m.zeros[z].u_hi != m.zeros[z].u_lo + 0.5)
            return false;
    return true;
}

} // namespace

TEST_CASE("leaves' blocks from an arena: one allocation a chunk, freed by the last block",
          "[leaf]") {
    // 600 leaves of 8 + 40 + 48 + 16 bytes: several 32 KiB chunks. Let go forwards, backwards,
    // and every other one first; the arena before or after the leaves.
    constexpr int n = 600;
    for (int order = 0; order < 3; ++order)
        for (bool arena_first : {true, false}) {
            Track t;
            {
                std::vector<LeafMesh> leaves(n);
                const int news_before = n_news;
                auto arena = std::make_unique<LeafArena>();
                for (int k = 0; k < n; ++k)
                    fill(leaves[std::size_t(k)], k, 2, arena.get());
                const int chunks = n_news - news_before - 1; // (the arena itself: one)
                CHECK(chunks >= 2);
                CHECK(chunks <= 4);
                for (int k = 0; k < n; ++k)
                    REQUIRE(reads_its_own(leaves[std::size_t(k)], k, 2));
                if (arena_first)
                    arena.reset();
                const int live_full = n_live;
                auto let_go = [&](int k) {
                    LeafMesh& m = leaves[std::size_t(k)];
                    [[maybe_unused]] const auto p = std::move(m.pairs);
                    m.zeros.clear();
                    [[maybe_unused]] const auto a = std::move(m.arcs);
                };
                if (order == 0)
                    for (int k = 0; k < n; ++k)
                        let_go(k);
                else if (order == 1)
                    for (int k = n - 1; k >= 0; --k)
                        let_go(k);
                else {
                    for (int k = 0; k < n; k += 2)
                        let_go(k);
                    CHECK(n_live == live_full); // each chunk holds an odd leaf still
                    for (int k = 1; k < n; k += 2) {
                        REQUIRE(reads_its_own(leaves[std::size_t(k)], k, 2));
                        let_go(k);
                    }
                }
                // The vector of leaves; and the arena and its last chunk, while it lives.
                CHECK(n_live == (arena_first ? 1 : 3));
                arena.reset();
                CHECK(n_live == 1);
            }
            CHECK(n_live == 0);
            CHECK(bad_frees == 0);
        }
}

TEST_CASE("an arena's block too large for a chunk is one of its own", "[leaf]") {
    Track t;
    {
        LeafArena arena;
        LeafMesh small, large;
        fill(small, 1, 2, &arena);
        CHECK(n_live == 1); // the chunk
        fill(large, 2, 400, &arena); // 400 zeros: 9.6 kB, beyond an eighth of a chunk
        CHECK(n_live == 2);
        CHECK(reads_its_own(large, 2, 400));
        CHECK(reads_its_own(small, 1, 2));
        large = LeafMesh{};
        CHECK(n_live == 1);
        // A copy of a leaf of the arena owns its blocks; moves carry the shares.
        LeafMesh copy = small;
        CHECK(n_live == 4);
        LeafMesh moved = std::move(small);
        CHECK(reads_its_own(moved, 1, 2));
        CHECK(reads_its_own(copy, 1, 2));
        moved = LeafMesh{};
        CHECK(n_live == 4); // the chunk: the arena's hold
    }
    CHECK(n_live == 0);
    CHECK(bad_frees == 0);
}

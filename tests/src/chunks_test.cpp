// MeshedLeaves' record store (Chunks, src/diagram/cells.hpp): records appended in fixed
// chunks, read in order; a moved-from store is empty and usable (it was not: its write
// position still pointed into the chunks it had given away: a push_back there wrote into the
// other store's memory, or freed memory once that one was gone).
#include "src/diagram/cells.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace algvor;

namespace {

std::vector<int> contents(const Chunks<int>& c) {
    std::vector<int> v;
    c.for_each([&](int x) { v.push_back(x); });
    return v;
}

} // namespace

TEST_CASE("Chunks keeps its records in order across chunks", "[cells]") {
    Chunks<int> c;
    std::vector<int> want;
    for (int i = 0; i < 1000; ++i) { // several chunks of 256
        c.push_back(i);
        want.push_back(i);
    }
    CHECK(c.size() == 1000);
    CHECK(contents(c) == want);
}

TEST_CASE("a moved-from Chunks is empty and takes new records of its own", "[cells]") {
    Chunks<int> a;
    for (int i = 0; i < 300; ++i)
        a.push_back(i);
    Chunks<int> b = std::move(a);
    CHECK(a.size() == 0);
    a.push_back(-1);
    CHECK(a.size() == 1);
    CHECK(contents(a) == std::vector<int>{-1});
    REQUIRE(b.size() == 300);
    b.push_back(300); // in the chunk a had been writing to
    const std::vector<int> vb = contents(b);
    CHECK(vb.back() == 300);
    CHECK(vb[299] == 299);

    Chunks<int> c;
    c.push_back(7);
    c = std::move(b);
    CHECK(b.size() == 0);
    b.push_back(5);
    CHECK(contents(b) == std::vector<int>{5});
    CHECK(c.size() == 301);
    CHECK(contents(c)[256] == 256);
}

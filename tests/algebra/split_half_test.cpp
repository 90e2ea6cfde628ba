// split_corners and split_half (algebra/bernstein/patch.hpp): the subdivision filters a box's
// children on corners computed from the parent's patch and splits only the fields they keep,
// so both must give exactly what split(p, axis, lo, hi) gives (the same doubles, the same
// radius), or the subdivision's decisions would change.
#include "oracle.hpp"

#include "algebra/bernstein/patch.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace algvor;
using namespace algvor::test;

namespace {

// A random degree-(2, 2) patch: coefficients of mixed signs and magnitudes (some equal, some
// zero, some subnormal), a radius 0 or not.
Patch random_quadratic(Rng& rng) {
    Patch p(2, {2, 2, 0});
    const int scale = int(uniform_int(rng, -40, 40));
    for (double& c : p.c) {
        switch (uniform_int(rng, 0, 5)) {
        case 0:
            c = 0;
            break;
        case 1:
            c = std::ldexp(double(uniform_int(rng, -3, 3)), -1070); // subnormal or zero
            break;
        case 2:
            c = p.c[0];
            break;
        default:
            c = random_scaled_double(rng, scale - 20, scale + 20);
        }
    }
    p.rad = coin(rng, 30) ? 0.0 : random_scaled_double(rng, scale - 60, scale - 40);
    if (p.rad < 0)
        p.rad = -p.rad;
    return p;
}

bool same(const Corners& a, const Corners& b) {
    for (int q = 0; q < 4; ++q)
        if (!(a.v[q] == b.v[q]))
            return false;
    return a.rad == b.rad;
}

bool same(const Patch& a, const Patch& b) {
    return a.nvars == b.nvars && a.same_degrees(b.deg) && a.c == b.c && a.rad == b.rad;
}

} // namespace

TEST_CASE("split_corners and split_half give split's halves, exactly", "[patch][split]") {
    Rng rng = make_rng(0x5c0);
    for (int n = 0; n < 20000; ++n) {
        const Patch p = random_quadratic(rng);
        for (int axis : {0, 1}) {
            Patch lo, hi;
            split(p, axis, lo, hi);
            Corners cl{}, ch{};
            split_corners(p, axis, cl, ch);
            INFO("case " + std::to_string(n) + ", axis " + std::to_string(axis));
            REQUIRE(same(cl, corners(lo)));
            REQUIRE(same(ch, corners(hi)));
            // Into outputs of the right shape already (overwritten), fresh, or of another
            // shape (reshaped).
            Patch l2 = lo, h2(1, {4, 0, 0});
            if (coin(rng, 50))
                l2 = Patch();
            for (double& c : l2.c)
                c = -1;
            split_half(p, axis, 0, cl.rad, l2);
            split_half(p, axis, 1, ch.rad, h2);
            REQUIRE(same(l2, lo));
            REQUIRE(same(h2, hi));
        }
    }
}

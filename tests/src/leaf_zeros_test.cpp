// The zeros of a linear bisector on a leaf's sides (analyze_leaf, src/mesh/leaf.cpp) and
// their matching with the side segments' transitions (mesh_leaf, src/mesh/faces.cpp).
//
// Two point sites: their difference is exactly affine, its zero on each side of the box in
// closed form, enclosed to rounding (the root isolation's were 2^-24 of the side), and the
// pair crosses every line of either axis once (LeafPair::single_crossing). The meshing then
// takes the pair's one zero on a side for a certified transition there wherever the cut lies:
// at random point n = 10^5 seed 1 six cuts (midpoints of the segments' wider enclosures) lay
// off the leaf's tight zero by more than the slack of 1e-9 of the box, up to 9e-14 on boxes of
// 3e-5 (028ac22 had reverted an earlier closed form for that).
#include "algebra/numeric/rounding.hpp"
#include "src/fields/field.hpp"
#include "src/mesh/faces.hpp"
#include "src/mesh/leaf.hpp"
#include "src/mesh/segments.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <vector>

using namespace algvor;

namespace {

struct OneLeaf {
    FieldSet fs;
    Box box;
    std::vector<LeafMesh> leaves;
};

// The box [0, 1/2] x [0, 1/2] and two points whose bisector, 0.6 x + 0.18 y = 0.1941, crosses
// its bottom and top sides.
OneLeaf one_leaf() {
    const Scene scene =
        parse_scene(R"({"domain": [0, 0.5, 0, 0.5], "sites": [)"
                    R"({"type": "point", "p": [0.1, 0.2]}, {"type": "point", "p": [0.4, 0.29]}]})");
    OneLeaf o{make_fields(scene, true), Box{}, {}};
    o.box.lo = {0, 0, 0};
    o.box.hi = {0.5, 0.5, 0};
    const std::vector<int> fields{0, 1};
    const Patch p0 = o.fs.fields[0]->on_box(o.box), p1 = o.fs.fields[1]->on_box(o.box);
    const std::vector<const Patch*> patches{&p0, &p1};
    LeafMesh leaf;
    REQUIRE(analyze_leaf(o.box, fields, patches, o.fs, leaf));
    o.leaves.push_back(std::move(leaf));
    return o;
}

} // namespace

TEST_CASE("a linear pair's zeros on the sides are its closed form's", "[leaf]") {
    const OneLeaf o = one_leaf();
    const LeafMesh& leaf = o.leaves[0];
    REQUIRE(leaf.pairs.size() == 1);
    CHECK(leaf.pairs[0].single_crossing == 3);
    REQUIRE(leaf.zeros.size() == 2);
    REQUIRE(leaf.arcs.size() == 1);
    // The bisector: 0.6 x + 0.18 y = 0.4^2 + 0.29^2 - 0.1^2 - 0.2^2 = 0.1941.
    const AffinePart &A = o.fs.fields[0]->affine(), &B = o.fs.fields[1]->affine();
    for (const LeafZero& z : leaf.zeros) {
        REQUIRE((z.side == bottom || z.side == top));
        const double y = z.side == top ? 0.5 : 0.0;
        const double x = (0.1941 - 0.18 * y) / 0.6;
        CHECK(z.u_lo <= x + 1e-15);
        CHECK(z.u_hi >= x - 1e-15);
        // Exactly the closed form's enclosure -(db y + dc) / da (the isolation's, about
        // 6e-16 wide here, differs; it may be as wide as its target, 2^-24 of the side).
        Interval t;
        {
            UpwardRounding guard;
            const Interval da = isub(A.a, B.a), db = isub(A.b, B.b), dc = isub(A.c, B.c);
            t = ineg(idiv(iadd(imul(db, Interval::point(y)), dc), da));
        }
        CHECK(z.u_lo == t.lo);
        CHECK(z.u_hi == t.hi);
    }
}

TEST_CASE("a transition of a single-crossing pair matches its one zero on the side", "[leaf]") {
    OneLeaf o = one_leaf();
    SegmentMap sm = build_segments(o.leaves);
    compute_envelopes(sm, o.leaves, o.fs);
    LeafOutput out;
    REQUIRE(mesh_leaf(o.leaves[0], 0, sm, o.fs, 1e-4, false, out));
    REQUIRE(out.arcs.size() == 1);
    // Each zero moved off its true place by 1e-7 of the box (the slack is 1e-9 of it), as
    // the segments' cuts lay off the leaf's tight zeros at n = 10^5 (here the other way
    // round): the pair's one zero on each side is still the transition's.
    for (LeafZero& z : o.leaves[0].zeros) {
        z.u_lo += 5e-8;
        z.u_hi += 5e-8;
    }
    REQUIRE(mesh_leaf(o.leaves[0], 0, sm, o.fs, 1e-4, false, out));
    REQUIRE(out.arcs.size() == 1);
    CHECK(out.arcs[0].sites == std::array<int, 2>{0, 1});
    // A pair that may cross a side's line more than once (its flag cleared) keeps the slack:
    // the moved zeros then match no transition, and the leaf fails.
    o.leaves[0].pairs[0].single_crossing = 0;
    CHECK_FALSE(mesh_leaf(o.leaves[0], 0, sm, o.fs, 1e-4, false, out));
}

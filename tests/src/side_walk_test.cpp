// walk_sides (src/mesh/segments.hpp) gives each segment's start as view() gives its ends, from
// the boxes of both leaves (its lo on the bottom and right sides, its hi on the top and left
// ones), bit for bit, on every side of every leaf of random scenes' subdivisions: also the
// first segment of each side, whose start side_segment takes from the leaf's own box alone
// (the segments tile the side). And each side's segments tile it: from corner to corner, each
// one starting where the one before it ends.
#include "src/fields/field.hpp"
#include "src/mesh/degenerate.hpp"
#include "src/mesh/segments.hpp"
#include "src/scene/random.hpp"
#include "src/scene/scene.hpp"
#include "src/subdivision/subdivision.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

using namespace algvor;

namespace {

bool same(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// The number of segments whose start was checked.
long check_walks(const std::string& type, long n, std::uint64_t seed) {
    const Scene scene = parse_scene(random_scene_json(type, n, seed, {-2, 2, -2, 2}));
    const FieldSet fs = make_fields(scene, false);
    const LinearForms lf = linear_forms(fs);
    SubdivisionOptions so;
    so.eps = scene.eps;
    so.max_box = scene.max_box;
    so.min_box = scene.eps / 4096;
    so.vertex_min_box = scene.eps / 1048576;
    so.split_pinching_stars = true;
    so.mesh_tol = 0.5 * scene.eps;
    so.linear = &lf;
    const Box domain{2, {-2, -2, 0}, {2, 2, 0}};
    const SubdivisionResult sub = subdivide(fs, domain, so);
    const SegmentMap sm = build_segments(sub.leaves);
    long checked = 0;
    for (std::size_t li = 0; li < sub.leaves.size(); ++li) {
        const Box& box = sub.leaves[li].box;
        int last_side = -1;
        double end = 0; // where the segment before ends, along the side
        bool ok = true;
        walk_sides(sm, li, box, [&](auto side, double, int si, const SegmentStore::SideSegment& s) {
            using S = decltype(side);
            const SegmentStore::View v = sm.segments.view(std::size_t(si));
            const double want = S::forward ? v.lo : v.hi;
            const double corner =
                S::forward ? box.lo[S::along_x ? 0 : 1] : box.hi[S::along_x ? 0 : 1];
            INFO(type << " seed " << seed << " leaf " << li << " side " << S::side << " segment "
                      << si);
            CHECK(same(s.start, want));
            CHECK(same(s.start, S::side != last_side ? corner : end));
            ok = ok && same(s.start, want);
            last_side = S::side;
            end = S::forward ? v.hi : v.lo;
            ++checked;
            return true;
        });
        REQUIRE(ok);
    }
    return checked;
}

} // namespace

TEST_CASE("walk_sides' segment starts are the segments' ends from both leaves' boxes",
          "[segments]") {
    for (std::uint64_t seed : {1u, 2u}) {
        CHECK(check_walks("point", 200, seed) > 1000);
        CHECK(check_walks("anisotropic", 40, seed) > 1000);
    }
}

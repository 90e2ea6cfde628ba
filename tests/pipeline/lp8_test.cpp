// l_8 scenes at Table 1 sizes in the default mode. random_scene_json("lp8", 400, 1, square)
// ran out of memory (8 GB) until the l_p patches were taken in closed form on each box
// (src/fields/field.hpp): split from the root box, their radius (about 1e-11, from values up
// to 4^8 there) hid the differences of fields worth about 1e-8 between neighbouring sites,
// so boxes around vertices split to eps / 256 without deciding anything. Now it is about
// 16500 leaves and 3 s. Checked against the exact fields (pipeline_support.hpp: the cells
// tile the domain, samples away from boundaries lie in their exact argmin's cell), by the
// verifier of src/io, and for the shape of l_8 cells (star-shaped about their site: one
// polygon each, no hole). No vertex is left unresolved and every leaf is meshed.
#include "pipeline_support.hpp"

#include "src/io/verify.hpp"

#include <catch2/catch.hpp>

using namespace pipeline;

TEST_CASE("lp8 n = 400 seed 1 in the default mode", "[pipeline][lp8]") {
    const Scene s =
        algvor::parse_scene(algvor::random_scene_json("lp8", 400, 1, {-2, 2, -2, 2}));
    const Diagram d = algvor::compute_diagram(s, {});
    INFO("leaves " << d.stats.leaves << ", vertices " << d.vertices.size() << ", unresolved "
                   << d.stats.unresolved << ", unmeshed " << d.stats.unmeshed_leaves);
    CHECK(d.stats.unmeshed_leaves == 0);
    CHECK(d.stats.unresolved == 0);
    check_diagram_against_fields(s, d, 20000, 400);
    for (const algvor::Cell& cell : d.cells) {
        INFO("cell " << cell.site << ": " << cell.polygons.size() << " polygons");
        CHECK(cell.polygons.size() == 1); // every site lies inside the domain: a nonempty cell
        for (const Polygon& p : cell.polygons)
            CHECK(p.holes.empty());
    }
    const algvor::VerifyReport v = algvor::verify_diagram(s, d, 20000, 401);
    INFO("verify_diagram: " << algvor::summary(v));
    CHECK(v.wrong == 0);
}

// mesh_leaf's fast paths (one_polygon, one_arc, one_vertex in src/mesh/faces.cpp: a leaf of
// one common shape meshed in one walk of its sides) against its general path (boundary nodes,
// matching, trace), which mesh_leaf takes for every leaf with `fast_paths` false: on every
// leaf of random scenes of point, power and anisotropic sites, both give the same answer and,
// where they mesh the leaf, the same polygons, arcs and vertex, point for point (the output
// must not depend on the path: the diagram's bytes are compared against a reference).
#include "src/fields/field.hpp"
#include "src/mesh/degenerate.hpp"
#include "src/mesh/faces.hpp"
#include "src/mesh/segments.hpp"
#include "src/scene/random.hpp"
#include "src/scene/scene.hpp"
#include "src/subdivision/subdivision.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace algvor;

namespace {

bool same(const LeafOutput& a, const LeafOutput& b) {
    if (a.polygons.size() != b.polygons.size() || a.arcs.size() != b.arcs.size() ||
        a.vertex.has_value() != b.vertex.has_value() ||
        a.incidences.size() != b.incidences.size() || a.exact_searches != b.exact_searches)
        return false;
    for (std::size_t k = 0; k < a.polygons.size(); ++k)
        if (a.polygons[k].site != b.polygons[k].site || a.polygons[k].pts != b.polygons[k].pts)
            return false;
    for (std::size_t k = 0; k < a.arcs.size(); ++k)
        if (a.arcs[k].sites != b.arcs[k].sites || a.arcs[k].pts != b.arcs[k].pts)
            return false;
    return !a.vertex || (a.vertex->p == b.vertex->p && a.vertex->sites == b.vertex->sites &&
                         a.vertex->certificate == b.vertex->certificate);
}

struct Counts {
    long leaves = 0, one_field = 0, one_arc = 0, vertex = 0;
};

// Every leaf of the scene's subdivision (the diagram's options, as compute.cpp sets them)
// meshed both ways; exact leaves are meshed elsewhere (degenerate.hpp).
Counts compare_paths(const std::string& type, long n, std::uint64_t seed) {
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
    SegmentMap sm = build_segments(sub.leaves);
    compute_envelopes(sm, sub.leaves, fs);
    Counts c;
    LeafOutput fast, general;
    for (std::size_t i = 0; i < sub.leaves.size(); ++i) {
        const LeafMesh& leaf = sub.leaves[i];
        if (leaf.exact || leaf.fallback)
            continue;
        int via = -1;
        const bool a = mesh_leaf(leaf, int(i), sm, fs, so.mesh_tol, true, fast, true, &via);
        const bool b = mesh_leaf(leaf, int(i), sm, fs, so.mesh_tol, true, general, false);
        INFO(type << " n = " << n << " seed " << seed << " leaf " << i << " fields "
                  << leaf.fields.size() << " zeros " << leaf.zeros.size() << " arcs "
                  << leaf.arcs.size() << " vertex " << leaf.has_vertex);
        REQUIRE(a == b);
        REQUIRE(same(fast, general));
        ++c.leaves;
        // (by the fast path that took the leaf: a fast path that always declined would pass
        // the comparison)
        c.one_field += via == 1;
        c.one_arc += via == 2;
        c.vertex += via == 3;
    }
    return c;
}

} // namespace

TEST_CASE("mesh_leaf's fast paths give the general path's output", "[mesh]") {
    for (const std::string type : {"point", "power", "anisotropic"})
        for (std::uint64_t seed : {1, 2}) {
            const Counts c = compare_paths(type, type == "anisotropic" ? 100 : 800, seed);
            INFO(type << " seed " << seed);
            // Each fast path meshes its shape (the comparison is not empty).
            CHECK(c.one_field > 100);
            CHECK(c.one_arc > 100);
            CHECK(c.vertex > 50);
        }
}

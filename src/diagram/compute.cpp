// The pipeline: fields -> subdivision -> segments and envelopes -> leaf meshing -> cells and
// graph. A leaf whose meshing finds its data inconsistent (a transition it cannot match, an
// envelope that could not be certified) is split, and the pipeline reruns; at the size limit
// it is meshed as a fallback star instead. Reruns are rare on generic input.
#include "src/diagram/compute.hpp"

#include "src/diagram/cells.hpp"
#include "src/mesh/faces.hpp"
#include "src/subdivision/subdivision.hpp"

#include <algorithm>
#include <chrono>
#include <set>

namespace algvor {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
} // namespace

Diagram compute_diagram(const Scene& scene, const DiagramOptions& opt) {
    // Implicit fields evaluate (src/fields/implicit.hpp) but the meshing below forms bisectors
    // from explicit patches only: refuse rather than return something unproved.
    for (std::size_t i = 0; i < scene.sites.size(); ++i)
        if (is_implicit(scene.sites[i].type))
            throw SceneError("sites[" + std::to_string(i) +
                             "]: the diagram of scenes with "
                             "implicit sites (here " +
                             to_string(scene.sites[i].type) +
                             ") is not supported yet: their bisectors are not meshed");
    const auto t0 = std::chrono::steady_clock::now();
    Diagram d;
    d.domain = scene.domain;
    d.eps = opt.eps.value_or(scene.eps);
    d.max_box = opt.max_box.value_or(scene.max_box);
    const Box domain{
        2, {scene.domain[0], scene.domain[2], 0}, {scene.domain[1], scene.domain[3], 0}};
    // No shared part is subtracted: it would leave linear fields, whose min/max bounds
    // filter far worse than those of squared distances (measured: 100x more boxes at n = 800).
    const FieldSet fs = make_fields(scene, false);

    SubdivisionOptions so;
    so.eps = d.eps;
    so.max_box = d.max_box;
    so.paper = opt.paper;
    so.min_box = d.eps / 256;
    std::set<std::array<double, 4>> force;
    so.force_split = &force;

    SubdivisionResult sub;
    SegmentMap sm;
    std::vector<LeafOutput> out;
    double t_sub = 0;
    for (int round = 0;; ++round) {
        const auto ts = std::chrono::steady_clock::now();
        sub = subdivide(fs, domain, so);
        t_sub += seconds_since(ts);
        sm = build_segments(sub.leaves);
        for (Segment& s : sm.segments)
            compute_envelope(s, sub.leaves, fs);
        // The same limits as the subdivision's: leaves around a vertex (three or more fields)
        // may be split down to min_box, leaves with two fields down to eps.
        const std::size_t before = force.size();
        auto big = [&](const LeafMesh& l) {
            const double limit = opt.paper || l.fields.size() <= 2 ? d.eps : so.min_box;
            return std::max(l.box.width(0), l.box.width(1)) > limit;
        };
        auto key = [](const LeafMesh& l) {
            return std::array<double, 4>{l.box.lo[0], l.box.hi[0], l.box.lo[1], l.box.hi[1]};
        };
        // Envelopes that could not be certified: split their leaves while they are big.
        for (const Segment& s : sm.segments) {
            if (s.certified)
                continue;
            for (int li : {s.leaf_lo, s.leaf_hi})
                if (li >= 0 && big(sub.leaves[std::size_t(li)]) &&
                    sub.leaves[std::size_t(li)].fields.size() > 1)
                    force.insert(key(sub.leaves[std::size_t(li)]));
        }
        out.assign(sub.leaves.size(), LeafOutput{});
        for (std::size_t i = 0; i < sub.leaves.size(); ++i) {
            LeafMesh& leaf = sub.leaves[i];
            if (mesh_leaf(leaf, int(i), sm, fs, 0.5 * d.eps, out[i]))
                continue;
            if (big(leaf) && round < 8) {
                force.insert(key(leaf));
            } else {
                leaf.fallback = true;
                ++sub.fallback_leaves;
                mesh_leaf(leaf, int(i), sm, fs, 0.5 * d.eps, out[i]);
            }
        }
        if (force.size() == before || round >= 8)
            break;
    }
    const auto tr = std::chrono::steady_clock::now();
    for (const LeafOutput& lo : out)
        if (lo.vertex)
            d.vertices.push_back(*lo.vertex);
    std::sort(d.vertices.begin(), d.vertices.end(),
              [](const Vertex& a, const Vertex& b) { return a.p < b.p; });
    d.cells = assemble_cells(out, scene.sites.size());
    d.edges = assemble_edges(out, d.vertices);
    d.stats.boxes = sub.boxes;
    d.stats.leaves = sub.leaf_count;
    d.stats.graph_boxes = sub.graph_boxes;
    d.stats.bisector_boxes = sub.bisector_boxes;
    d.stats.max_depth = sub.max_depth;
    for (const Vertex& v : d.vertices)
        d.stats.unresolved += v.certificate == Certificate::unresolved;
    if (opt.keep_leaves)
        for (const LeafMesh& l : sub.leaves)
            d.leaves.push_back(
                {l.box.lo[0], l.box.hi[0], l.box.lo[1], l.box.hi[1], int(l.fields.size())});
    d.stats.time_subdivision = t_sub;
    d.stats.time_reconstruction = seconds_since(tr);
    d.stats.time_total = seconds_since(t0);
    return d;
}

} // namespace algvor

// The pipeline: fields -> subdivision -> segments and envelopes -> leaf meshing -> cells and
// graph. A leaf whose meshing finds its data inconsistent (a transition it cannot match, an
// envelope that could not be certified) is split, and the pipeline reruns; at the size limit
// it is meshed as a fallback star instead. Reruns are rare on generic input.
#include "src/diagram/compute.hpp"

#include "src/diagram/cells.hpp"
#include "certify/ladder/ball_vertex.hpp"
#include "src/mesh/degenerate.hpp"
#include "src/mesh/faces.hpp"
#include "src/subdivision/subdivision.hpp"

#include <flint/fmpq_mpoly.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace algvor {

namespace {
// The heap's free pages back to the system (glibc's malloc_trim: whole pages inside free
// chunks, not only at the top). The meshing frees each leaf's bisector data as it goes, in
// the order they were made, while its output is smaller and partly goes elsewhere (blocks
// that the holes do not fit): without this the resident set grew through the meshing
// (random anisotropic n = 10^5: 1.49 -> 1.54 GB) although the memory in use fell by 245 MB.
// A program on jemalloc (algvor's executables: src/cli/allocator.cpp) does not need it:
// jemalloc reuses the holes itself (the same scene peaked at 1.50 GB there, on huge pages),
// and glibc's trim then finds nothing to do.
void release_free_pages() {
#ifdef __GLIBC__
    malloc_trim(0);
#endif
}

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// An exact incidence of four or more sites is a degenerate vertex: `exact`. One of three
// sites (exact leaves find those too, where doubles could not separate nearby vertices) is
// an ordinary vertex, whose certificate FORMATS.md takes from interval or ball arithmetic:
// its two bisectors with the first site are lines (one linear family), and their unique
// intersection is proved on Arb balls (certify/ladder/ball_vertex.hpp; *on_balls set).
// Three sites of curved bisectors come from fallback leaves only, proved simple there in
// exact rationals (faces.cpp, exact_common_point: a nonzero Jacobian), a proof stronger than
// the balls': `ball` too, the certificate of a three-site vertex above the double level.
Certificate incidence_certificate(const FieldSet& fs, const std::vector<int>& sites,
                                  bool* on_balls) {
    *on_balls = false;
    if (sites.size() >= 4)
        return Certificate::exact;
    std::array<Rational, 3> line[2];
    for (int k = 0; k < 2; ++k) {
        const Polynomial b = fs.fields[std::size_t(sites[0])]->exact() -
                             fs.fields[std::size_t(sites[std::size_t(k) + 1])]->exact();
        if (b.nvars() != 2)
            return Certificate::exact;
        const Grid<Rational> q = b.dense({1, 1, 0});
        for (int j = 0; j <= q.deg[1]; ++j)
            for (int i = 0; i <= q.deg[0]; ++i)
                if (i + j >= 2 && q.at(i, j).sign() != 0)
                    return Certificate::ball; // not a line: proved simple exactly (above)
        line[k] = {q.at(1, 0), q.at(0, 1), q.at(0, 0)};
    }
    *on_balls = ball_line_intersection(line[0], line[1]).has_value();
    return *on_balls ? Certificate::ball : Certificate::exact;
}
// The diagram of the scene's sites in canonical order (compute_diagram below): `sites`, and
// `duplicates` over their positions; its site indices are those of that order. The fields
// read the sites' polynomials in place (the scene outlives them): no copy of the scene is
// made (its canonical copy, alive through make_fields, cost random point n = 10^4 34M
// instructions, make_fields' own copies of the polynomials 38M more).
// `to_out`: the output's label of each site (compute_diagram relabels the diagram); the edges
// come sorted by the pairs as it labels them where *edges_in_output_order says so
// (assemble_edges), else by the sites' own labels.
Diagram compute_in_order(const Scene& scene, const std::vector<const Site*>& sites,
                         const std::vector<std::pair<int, int>>& duplicates,
                         const DiagramOptions& opt, const std::vector<int>& to_out,
                         bool* edges_in_output_order) {
    Diagram d;
    d.domain = scene.domain;
    d.eps = opt.eps.value_or(scene.eps);
    d.max_box = opt.max_box.value_or(scene.max_box);
    const Box domain{
        2, {scene.domain[0], scene.domain[2], 0}, {scene.domain[1], scene.domain[3], 0}};
    // No shared part is subtracted: it would leave linear fields, whose min/max bounds
    // filter far worse than those of squared distances (measured: 100x more boxes at n = 800).
    const FieldSet fs = make_fields_borrowing(sites, duplicates);
    const std::size_t site_count = sites.size();

    SubdivisionOptions so;
    so.eps = d.eps;
    so.max_box = d.max_box;
    so.paper = opt.paper;
    // The limit past eps for boxes around vertices: eps/4096 (was eps/256, where two true
    // vertices 3e-7 to 5e-6 apart shared a leaf: random anisotropic n = 10^5 seed 1 left 45
    // `unresolved`, 2 at eps/4096, measured before the sub-box vertex test of 604cdc9; 10^4:
    // 1 -> 0, 4 more leaves). Inseparable places (a true degenerate vertex, vertices 1e-9
    // apart) cost 8 more levels of depth each, a few leaves.
    so.min_box = d.eps / 4096;
    // A box of four or more curved fields that would be a fallback leaf at min_box is tried
    // on down to eps/2^20 (1e-9 at eps 1e-3), and kept split where that separates them: two
    // true vertices 2.6e-7 apart (a Voronoi edge that short) shared one and were reported as
    // one vertex of four sites. Their number grows as n^2 (the chance of an edge shorter
    // than d is about n d^2 per site): random anisotropic n = 10^5 seed 1 had 2, 10^6 had
    // 136. Not for all vertex boxes: at this limit they broke vertices that min_box proves
    // (a field tangent to another at the vertex, whose difference at 1e-9 falls below the
    // rounding: corner_vertex_test), and boxes of two fields at it took random mixed
    // n = 1000 three times as long.
    so.vertex_min_box = d.eps / 1048576;
    // Two-field leaves at eps whose fallback star would pinch are split on in the
    // subdivision (a rerun of all of it cost random anisotropic n = 10^4 twice the time).
    so.split_pinching_stars = !opt.paper;
    so.mesh_tol = 0.5 * d.eps; // mesh_leaf's, below
    std::set<std::array<double, 4>> force, force_exact;
    so.force_split = &force;
    LinearForms lf;
    LadderCounts counts;
    LeafLadder ladder;
    ladder.fields = &fs;
    ladder.counts = &counts;
    // Side envelopes that doubles cannot certify go to the ladder (explicit fields).
    LadderCounts envelope_counts;
    LeafLadder envelope_ladder = ladder;
    envelope_ladder.counts = &envelope_counts;
    if (opt.escalate) {
        lf = linear_forms(fs);
        so.linear = &lf;
        so.force_exact = &force_exact;
        so.separation = &ladder;
        if (opt.ladder_signs)
            so.ladder = &ladder;
    }

    // Fallback leaves of four or more fields search an exact degenerate vertex (a rational
    // point, then algebraic points by resultants: faces.hpp). Not in --paper mode: it stops at
    // eps by definition, so nearly every vertex of a curved scene ends in such leaves, and the
    // searches (resultants of degree up to 49 for l_8) took lp8 n = 100 from 1.1 s past 240 s;
    // the paper reports those as one vertex of high valency, as --paper does (unresolved).
    const bool exact_vertices = opt.escalate && !opt.paper;
    SubdivisionResult sub;
    SegmentMap sm;
    MeshedLeaves out; // the leaves' output, compacted leaf by leaf (cells.hpp)
    out.domain = scene.domain;
    LeafOutput scratch; // one leaf's, before it goes into `out`
    std::vector<bool> unmeshed; // per leaf: the fallback star failed too
    std::map<std::size_t, LeafFields> kept_fields; // of leaves with unresolved vertices
    std::vector<std::size_t> field_count;                // per leaf, for keep_leaves
    double t_sub = 0;
    for (int round = 0;; ++round) {
        // A rerun's subdivision is made after the last round's data are gone (assigned over
        // them, they were all alive beside it: random point n = 10^5, which reruns once, peaked
        // there).
        sub = SubdivisionResult{};
        sm = SegmentMap{};
        out.clear();
        const auto ts = std::chrono::steady_clock::now();
        sub = subdivide(fs, domain, so);
        t_sub += seconds_since(ts);
        sm = build_segments(sub.leaves);
        compute_envelopes(sm, sub.leaves, fs, opt.escalate ? &envelope_ladder : nullptr);
        // The same limits as the subdivision's: leaves around a vertex (three or more fields)
        // may be split down to min_box, leaves with two fields down to eps.
        const std::size_t before = force.size() + force_exact.size();
        auto big = [&](const LeafMesh& l) {
            const double limit = opt.paper || l.fields.size() <= 2 ? d.eps : so.min_box;
            return std::max(l.box.width(0), l.box.width(1)) > limit;
        };
        auto key = [](const LeafMesh& l) {
            return std::array<double, 4>{l.box.lo[0], l.box.hi[0], l.box.lo[1], l.box.hi[1]};
        };
        // A leaf of one family of linear bisectors can go to the exact rung. (Decided for all
        // leaves before the meshing: a meshed leaf's fields are freed, below, and an exact
        // leaf asks this of its neighbours.)
        auto linear_fields = [&](const LeafMesh& l) {
            return so.linear && l.fields.size() > 1 &&
                   one_family(lf, l.fields.data(), l.fields.size());
        };
        std::vector<char> is_linear(sub.leaves.size());
        for (std::size_t i = 0; i < sub.leaves.size(); ++i)
            is_linear[i] = linear_fields(sub.leaves[i]);
        auto linear = [&](std::size_t i) { return is_linear[i] != 0; };
        // Envelopes that could not be certified: split their leaves while they are big; next
        // to an exact leaf (whose degenerate data the doubles cannot certify) go exact.
        // (Most diagrams have none: the walk over all segments skipped.)
        const std::size_t to_check = sm.segments.uncertified() != 0 ? sm.segments.size() : 0;
        for (std::size_t si = 0; si < to_check; ++si) {
            if (sm.segments.certified(si))
                continue;
            const Segment s = sm.segments[si];
            const bool by_exact = (s.leaf_lo >= 0 && sub.leaves[std::size_t(s.leaf_lo)].exact) ||
                                  (s.leaf_hi >= 0 && sub.leaves[std::size_t(s.leaf_hi)].exact);
            for (int li : {s.leaf_lo, s.leaf_hi}) {
                if (li < 0)
                    continue;
                const LeafMesh& l = sub.leaves[std::size_t(li)];
                if (l.exact || l.fields.size() <= 1)
                    continue;
                if (by_exact && linear(std::size_t(li)))
                    force_exact.insert(key(l));
                else if (big(l))
                    force.insert(key(l));
            }
        }
        out.clear();
        unmeshed.assign(sub.leaves.size(), false);
        std::vector<int> want_exact;
        // A leaf reads the segments tied along its sides in its own view (segments.hpp), and
        // the low leaf of each draws that edge.
        // (The ties asked for only where there may be one: most diagrams have no tied
        // segment and most leaves no side tie, and the calls for every leaf cost 0.9M
        // instructions on random point n = 800.)
        auto mesh = [&](const LeafMesh& leaf, std::size_t i) {
            const bool tied = sm.segments.any_tied();
            if (tied)
                tie_view(sm, int(i));
            const bool ok = mesh_leaf(leaf, int(i), sm, fs, so.mesh_tol, exact_vertices, scratch);
            if (tied)
                tie_view(sm, int(i));
            if (ok && tied)
                tie_arcs(sm, int(i), scratch.arcs);
            if (ok && leaf.side_tie[0] >= 0)
                boundary_tie_arcs(sm, sub.leaves, fs, int(i), scratch.arcs);
            return ok;
        };
        // One leaf, its output left in `scratch`.
        auto mesh_one = [&](std::size_t i) {
            LeafMesh& leaf = sub.leaves[i];
            if (leaf.exact) {
                want_exact.clear();
                if (mesh_linear_leaf(sub.leaves, int(i), sm, lf, scratch, want_exact))
                    return;
                // Only a neighbour not yet asked for makes a rerun worth it: one asked for
                // already (or exact already) would leave this leaf skipped, and the rerun
                // loop ends when nothing new is asked, so its area went missing silently.
                bool asked = false;
                for (int w : want_exact)
                    if (linear(std::size_t(w)) && round < 8 &&
                        force_exact.insert(key(sub.leaves[std::size_t(w)])).second)
                        asked = true;
                if (asked)
                    return; // rerun with the neighbour exact
                leaf.exact = false;
            } else if (mesh(leaf, i)) {
                // A fallback star of two fields that pinches their cells (faces.cpp: its
                // junction unresolved; a horn's neck across the leaf) is split past eps, down
                // to min_box as a leaf of three fields is (subdivision.cpp); at the limit the
                // junction stays, reported. The subdivision splits such leaves itself where it
                // sees four certain crossings of the sides (split_pinching_stars: no rerun);
                // this asks a rerun for the others (crossings at corners, clusters), none on
                // the scenes measured.
                if (leaf.fallback && leaf.fields.size() == 2 && !opt.paper && !linear(i) &&
                    scratch.vertex && scratch.vertex->certificate == Certificate::unresolved &&
                    std::max(leaf.box.width(0), leaf.box.width(1)) > so.min_box && round < 8)
                    force.insert(key(leaf));
                return;
            }
            if (big(leaf) && round < 8 && !linear(i)) {
                force.insert(key(leaf));
            } else if (linear(i) && round < 8 && !force_exact.count(key(leaf))) {
                force_exact.insert(key(leaf));
            } else {
                leaf.fallback = true;
                leaf.exact = false;
                ++sub.fallback_leaves;
                if (!mesh(leaf, i)) {
                    scratch.clear(); // nothing half-traced goes into the cells
                    unmeshed[i] = true;
                }
            }
        };
        kept_fields.clear();
        field_count.assign(opt.keep_leaves ? sub.leaves.size() : 0, 0);
        for (std::size_t i = 0; i < sub.leaves.size(); ++i) {
            mesh_one(i);
            const bool vertex_leaf =
                scratch.vertex && scratch.vertex->certificate == Certificate::unresolved;
            out.add(i, sub.leaves[i].box, scratch);
            // Its bisector data had no other reader (the neighbours' meshing reads a leaf's
            // box, exact and side_tie; a rerun subdivides afresh): freed at once, so
            // that they and the output do not peak together.
            // (Moved out and destroyed where they hold a block: assigning an empty list also
            // called the allocator for the empty temporary, and for lists that never held a
            // block, 0.4M instructions on random point n = 800.)
            LeafMesh& leaf = sub.leaves[i];
            auto drop = [](auto& list) {
                if (list.capacity() != 0)
                    [[maybe_unused]] const auto gone = std::move(list);
            };
            drop(leaf.pairs);
            drop(leaf.zeros);
            drop(leaf.arcs);
            // Its fields too, which no later leaf reads (the envelopes are made, `linear` is
            // decided above): when a leaf's fields had a small block each (a std::vector,
            // before LeafFields held up to three in place; a leaf of more still has one), those
            // blocks, alive between the freed bisector data of the leaves made around them in
            // the subdivision, kept those holes from joining, and the output, cells and edges went to fresh memory beside them
            // (random anisotropic n = 10^4: 100 MB in use at the end, 250 MB resident). Kept
            // only where an unresolved vertex may need them (another_vertex_in_leaf, below),
            // and their count for --svg-boxes.
            if (opt.keep_leaves)
                field_count[i] = leaf.fields.size();
            if (vertex_leaf)
                kept_fields.emplace(i, std::move(leaf.fields));
            leaf.fields.clear();
            if ((i + 1) % (std::size_t(1) << 18) == 0)
                release_free_pages();
        }
        if (force.size() + force_exact.size() == before || round >= 8)
            break;
    }
    out.finish();
    const auto tr = std::chrono::steady_clock::now();
    // What only the meshing needed goes before the assembly: the side segments (the leaves'
    // bisector data and fields went leaf by leaf; their boxes stay, for the statistics).
    d.stats.ladder_envelopes = long(sm.segments.on_ladder_count());
    sm = SegmentMap{};
    // Exact incidences of all exact leaves, merged by exact point: three or more sites meet
    // there (inside the domain) make one vertex.
    long ball_vertices = 0; // three-site ones proved on balls (counted in escalations.ball)
    {
        struct Merged {
            Point2 p;
            std::vector<int> sites;
            bool inside;
            const ExactIncidence* first; // one of the incidences merged here
        };
        // Keyed by the exact point: rational coordinates, or an algebraic point's canonical
        // description (faces.hpp).
        std::map<std::string, Merged> at;
        for (const ExactIncidence& e : out.incidences) {
            auto [it, fresh] = at.try_emplace(incidence_key(e));
            if (fresh)
                it->second = {e.p, {}, incidence_inside(e, scene.domain), &e};
            it->second.sites.insert(it->second.sites.end(), e.sites.begin(), e.sites.end());
        }
        std::vector<const Merged*> degenerate; // exact vertices of four or more sites
        std::vector<std::string> degenerate_keys; // the keys of all exact vertices reported
        for (auto& [k, m] : at) {
            std::sort(m.sites.begin(), m.sites.end());
            m.sites.erase(std::unique(m.sites.begin(), m.sites.end()), m.sites.end());
            if (m.inside && m.sites.size() >= 3) {
                bool on_balls = false;
                const Certificate c = incidence_certificate(fs, m.sites, &on_balls);
                ball_vertices += on_balls;
                d.vertices.push_back({m.p, m.sites, c});
                degenerate_keys.push_back(k);
                if (m.sites.size() >= 4)
                    degenerate.push_back(&m);
            }
        }
        // A fallback star's junction near a degenerate vertex, of sites among the vertex's,
        // is that vertex drawn within the leaf's size (faces.hpp): not a vertex of its own,
        // unless another vertex is found in the leaf (another_vertex_in_leaf; searched last,
        // as the costliest test).
        // (Moved into the diagram, not copied: a copy's sites were a heap block a vertex.)
        for (auto& [i, vertex] : out.vertices) {
            Vertex* v = &vertex;
            const Box& b = sub.leaves[i].box;
            const double reach = 2 * std::max(b.width(0), b.width(1));
            const bool absorbed =
                v->certificate == Certificate::unresolved &&
                std::any_of(degenerate.begin(), degenerate.end(), [&](const Merged* m) {
                    return std::fabs(m->p[0] - v->p[0]) <= reach &&
                           std::fabs(m->p[1] - v->p[1]) <= reach &&
                           std::includes(m->sites.begin(), m->sites.end(), v->sites.begin(),
                                         v->sites.end()) &&
                           incidence_near(*m->first, b);
                }) &&
                [&] {
                    LeafMesh& l = sub.leaves[i]; // its fields back for the search (freed above)
                    l.fields = kept_fields.at(i);
                    const bool another = another_vertex_in_leaf(l, fs, degenerate_keys);
                    l.fields.clear();
                    return another;
                }() == false;
            if (!absorbed)
                d.vertices.push_back(std::move(*v));
        }
    }
    std::sort(d.vertices.begin(), d.vertices.end(),
              [](const Vertex& a, const Vertex& b) { return a.p < b.p; });
    d.stats.boxes = sub.boxes;
    d.stats.leaves = sub.leaf_count;
    d.stats.graph_boxes = sub.graph_boxes;
    d.stats.bisector_boxes = sub.bisector_boxes;
    d.stats.max_depth = sub.max_depth;
    // Decisions per rung (over all reruns of the subdivision): signs on balls and in
    // rationals, and the exact leaves of the final subdivision.
    d.stats.escalations_ball = counts.ball;
    d.stats.escalations_exact = counts.exact;
    for (const LeafMesh& l : sub.leaves)
        d.stats.exact_leaves += l.exact;
    d.stats.escalations_exact += d.stats.exact_leaves;
    d.stats.escalations_exact += out.exact_searches; // fallback leaves' exact vertex searches
    d.stats.ladder_undecided = counts.undecided;
    // Root isolations on balls for side envelopes (over all reruns), and the segments of the
    // final subdivision that they certified.
    d.stats.escalations_ball += envelope_counts.ball + ball_vertices;
    d.stats.ladder_undecided += envelope_counts.undecided;
    for (const Vertex& v : d.vertices)
        d.stats.unresolved += v.certificate == Certificate::unresolved;
    for (std::size_t i = 0; i < unmeshed.size(); ++i)
        if (unmeshed[i]) {
            const Box& b = sub.leaves[i].box;
            ++d.stats.unmeshed_leaves;
            d.stats.unmeshed_area += b.width(0) * b.width(1);
        }
    if (opt.keep_leaves)
        for (std::size_t i = 0; i < sub.leaves.size(); ++i) {
            const Box& b = sub.leaves[i].box;
            d.leaves.push_back({b.lo[0], b.hi[0], b.lo[1], b.hi[1], int(field_count[i])});
        }
    // The leaves go before the assembly (random anisotropic n = 10^5: 375 MB, beside the
    // assembly's own arrays and the cells: the peak of the memory was there).
    sub = SubdivisionResult{};
    unmeshed = std::vector<bool>();
    kept_fields.clear();
    field_count = std::vector<std::size_t>();
    d.cells = assemble_cells(out, site_count);
    out.release_polygons(); // in the cells now
    d.edges = assemble_edges(out, d.vertices, AssemblyPath::fast, &to_out, edges_in_output_order);
    out.release_arcs();
    d.stats.time_subdivision = t_sub;
    d.stats.time_reconstruction = seconds_since(tr);
    return d;
}
// The exact order of two sites that compute_diagram computes in: sites with a location
// first, by location (x, then y, as doubles), then explicit fields before implicit ones,
// implicit ones by type, then the exact polynomial (f, or g for implicit sites) in FLINT's
// fixed total order of canonical fmpq_mpoly, then for implicit sites the numbers they are
// made of (an ellipse with a = b has the same g at every angle). Returns -1, 0 or 1; 0 for
// sites whose computations are the same (an explicit field reads only f). The location
// comes first because the subdivision's work depends a little on the order of the fields
// (which of several dominated fields goes first): in location order it is about what a
// random order gives, while FLINT's order, which groups the sites by type, made up to 4%
// more boxes (random mixed n = 200).
int compare_sites(const Site& x, const Site& y) {
    if (x.location.has_value() != y.location.has_value())
        return x.location ? -1 : 1;
    if (x.location && *x.location != *y.location)
        return *x.location < *y.location ? -1 : 1;
    const bool ix = is_implicit(x.type), iy = is_implicit(y.type);
    if (ix != iy)
        return ix ? 1 : -1;
    if (ix && x.type != y.type)
        return x.type < y.type ? -1 : 1;
    const Polynomial& p = ix ? x.implicit->g : x.field;
    const Polynomial& q = iy ? y.implicit->g : y.field;
    if (p.nvars() != q.nvars())
        return p.nvars() < q.nvars() ? -1 : 1;
    if (const int c = fmpq_mpoly_cmp(p.get(), q.get(), p.ctx()); c != 0)
        return c < 0 ? -1 : 1;
    if (!ix)
        return 0;
    const ImplicitSite &a = *x.implicit, &b = *y.implicit;
    auto cmp = [](const Rational& u, const Rational& v) { return u < v ? -1 : v < u ? 1 : 0; };
    const Rational* const numbers[][2] = {{&a.cx, &b.cx}, {&a.cy, &b.cy}, {&a.r, &b.r},
                                          {&a.a, &b.a},   {&a.b, &b.b},   {&a.rc, &b.rc},
                                          {&a.rs, &b.rs}};
    for (const auto& uv : numbers)
        if (const int c = cmp(*uv[0], *uv[1]); c != 0)
            return c;
    if (a.fourier.size() != b.fourier.size())
        return a.fourier.size() < b.fourier.size() ? -1 : 1;
    for (std::size_t k = 0; k < a.fourier.size(); ++k)
        if (const int c = cmp(a.fourier[k], b.fourier[k]); c != 0)
            return c;
    return 0;
}

// The computation in canonical order: the scene's sites sorted by compare_sites (ties by
// input index), and the output index of each canonical position.
struct CanonicalScene {
    std::vector<const Site*> sites; ///< the scene's sites in canonical order
    std::vector<std::pair<int, int>> duplicates; ///< the scene's, in canonical indices
    std::vector<int> to_out; ///< canonical index -> input index (a permutation)
};

CanonicalScene canonical_scene(const Scene& in) {
    const std::size_t n = in.sites.size();
    CanonicalScene c;
    std::vector<int> order(n);
    for (std::size_t i = 0; i < n; ++i)
        order[i] = int(i);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
        const int k = compare_sites(in.sites[std::size_t(a)], in.sites[std::size_t(b)]);
        return k != 0 ? k < 0 : a < b;
    });
    std::vector<int> at(n); // input index -> canonical index
    for (std::size_t k = 0; k < n; ++k)
        at[std::size_t(order[k])] = int(k);
    c.to_out = order;
    // A group of identical sites (an owner and its duplicates, Scene::duplicates) is computed
    // with its first canonical position as the owner, whichever input site is there (their
    // fields are the same), and that position's cell goes to the scene's owner: the lowest
    // input index (FORMATS.md). The other positions, empty cells, take the other members.
    std::map<int, std::vector<int>> groups; // input owner -> its duplicates' input indices
    for (const auto& [dup, owner] : in.duplicates)
        groups[owner].push_back(dup);
    for (auto& [owner, dups] : groups) {
        std::vector<int> pos{at[std::size_t(owner)]};
        for (int m : dups)
            pos.push_back(at[std::size_t(m)]);
        std::sort(pos.begin(), pos.end());
        std::sort(dups.begin(), dups.end());
        c.to_out[std::size_t(pos[0])] = owner;
        for (std::size_t j = 1; j < pos.size(); ++j) {
            c.to_out[std::size_t(pos[j])] = dups[j - 1];
            c.duplicates.emplace_back(pos[j], pos[0]);
        }
    }
    std::sort(c.duplicates.begin(), c.duplicates.end());
    c.sites.reserve(n);
    for (int i : order)
        c.sites.push_back(&in.sites[std::size_t(i)]);
    return c;
}

// Site indices of a diagram computed in canonical order, back to the input's; the edges
// and vertices sorted again by their new sites (sites ascending within each).
void relabel(Diagram& d, const std::vector<int>& to_out) {
    std::vector<Cell> cells(d.cells.size());
    for (std::size_t k = 0; k < d.cells.size(); ++k) {
        const std::size_t i = std::size_t(to_out[k]);
        cells[i] = std::move(d.cells[k]);
        cells[i].site = int(i);
    }
    d.cells = std::move(cells);
    for (Edge& e : d.edges) {
        // The polyline keeps its direction: which end comes first does not depend on labels.
        e.sites = {to_out[std::size_t(e.sites[0])], to_out[std::size_t(e.sites[1])]};
        if (e.sites[0] > e.sites[1])
            std::swap(e.sites[0], e.sites[1]);
    }
    for (Vertex& v : d.vertices) {
        for (int& i : v.sites)
            i = to_out[std::size_t(i)];
        std::sort(v.sites.begin(), v.sites.end());
    }
}

} // namespace

// The computation runs on the sites in canonical order (canonical_scene), so that it is one
// and the same for every order of the input, bit for bit; only the labels are the input's.
Diagram compute_diagram(const Scene& scene, const DiagramOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    CanonicalScene c = canonical_scene(scene);
    bool edges_in_output_order = false;
    Diagram d = compute_in_order(scene, c.sites, c.duplicates, opt, c.to_out,
                                 &edges_in_output_order);
    relabel(d, c.to_out);
    // Listed in an order of the output alone: edges by sites, then first point; vertices by
    // point, then sites; ties keep the canonical computation's order. (The edges are in it
    // already where no two are equivalent: assemble_edges sorted them by the output's labels.)
    if (!edges_in_output_order)
        std::stable_sort(d.edges.begin(), d.edges.end(), [](const Edge& a, const Edge& b) {
            const std::uint64_t ka = pair_key(a.sites), kb = pair_key(b.sites);
            if (ka != kb)
                return ka < kb;
            return a.pts.front() < b.pts.front();
        });
    // (The vertices come sorted by point from compute_in_order; where no two share a point
    // they are in this order already, and a stable sort of a sorted list leaves it as it is,
    // where the order is a strict weak one (no NaN): its merges of the vertices were 0.4M
    // instructions, random point n = 800.)
    auto vertex_less = [](const Vertex& a, const Vertex& b) {
        if (a.p != b.p)
            return a.p < b.p;
        return a.sites < b.sites;
    };
    bool vertices_sorted = true;
    for (std::size_t i = 0; i < d.vertices.size() && vertices_sorted; ++i)
        vertices_sorted = !std::isnan(d.vertices[i].p[0]) && !std::isnan(d.vertices[i].p[1]) &&
                          (i == 0 || !vertex_less(d.vertices[i], d.vertices[i - 1]));
    if (!vertices_sorted)
        std::stable_sort(d.vertices.begin(), d.vertices.end(), vertex_less);
    d.stats.time_total = seconds_since(t0);
    return d;
}

} // namespace algvor

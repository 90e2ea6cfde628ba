// analyze_leaf's closed form for one linear family against its general path (src/mesh/leaf.cpp,
// leaf_paths): where the closed form answers, proved or split, the general path must answer
// the same, and a proved leaf must be the same leaf, member for member (its fields, pairs,
// zeros, arcs, vertex, flags): the closed form takes the general path's decisions from the
// same numbers. Nothing else compares the two, and the diagrams take nearly every leaf of a
// point scene from the closed form.
//
// The boxes: quadtrees over random point and power scenes down to 1/64 of the domain, each
// box with the fields that the min/max filter leaves (a child starts from its parent's) and,
// from those, the two and the three of least lower bound (often one of them is dominated).
// Two quadtrees per scene: on the domain (the subdivision's boxes) and on a shifted square.
// Then boxes about the vertices found, which bring the closed form's `split` answers.
#include "algebra/bernstein/patch.hpp"
#include "src/fields/field.hpp"
#include "src/mesh/leaf.hpp"
#include "src/scene/random.hpp"
#include "src/scene/scene.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace algvor;

namespace {

// The first difference between two leaves, or "".
std::string difference(const LeafMesh& a, const LeafMesh& b) {
    if (!std::equal(a.fields.begin(), a.fields.end(), b.fields.begin(), b.fields.end()))
        return "fields";
    if (a.pairs.size() != b.pairs.size())
        return "pair count";
    for (std::size_t i = 0; i < a.pairs.size(); ++i) {
        const LeafPair &p = a.pairs[i], &q = b.pairs[i];
        if (p.a != q.a || p.b != q.b || p.axis != q.axis || p.enclosures != q.enclosures ||
            p.single_crossing != q.single_crossing || p.slope_width != q.slope_width ||
            bool(p.derivatives) != bool(q.derivatives))
            return "pair " + std::to_string(i);
    }
    if (a.zeros.size() != b.zeros.size())
        return "zero count";
    for (std::size_t i = 0; i < a.zeros.size(); ++i) {
        const LeafZero &z = a.zeros[i], &w = b.zeros[i];
        if (z.pair != w.pair || z.side != w.side || z.u_lo != w.u_lo || z.u_hi != w.u_hi)
            return "zero " + std::to_string(i);
    }
    if (a.arcs.size() != b.arcs.size())
        return "arc count";
    for (std::size_t i = 0; i < a.arcs.size(); ++i) {
        const LeafArc &r = a.arcs[i], &s = b.arcs[i];
        if (r.pair != s.pair || r.z0 != s.z0 || r.z1 != s.z1)
            return "arc " + std::to_string(i);
    }
    if (a.has_vertex != b.has_vertex || a.vertex != b.vertex)
        return "vertex";
    if (a.fallback != b.fallback || a.exact != b.exact || a.ball_vertex != b.ball_vertex ||
        a.side_tie != b.side_tie)
        return "flags";
    return "";
}

struct Tally {
    long proved = 0, split = 0, general = 0, vertices = 0, dropped = 0, failed = 0;
    std::vector<std::string> failures; // the first ten
    // The three sites and the vertex of leaves proved with one (boxes about it: below).
    std::vector<std::pair<std::vector<int>, Point2>> vertices_found;
};

// Both paths on `box` with `fields` (ascending sites), as analyze_leaf runs them: without a
// ladder, with one (a sign undecided in doubles is then the general path's), and with the
// grown vertex test (which analyze_leaf passes to the general path only).
void compare(const FieldSet& fs, const Box& box, std::vector<int> fields, const LeafLadder& L,
             Tally& t) {
    std::sort(fields.begin(), fields.end());
    std::vector<Patch> patches;
    for (int f : fields)
        patches.push_back(fs.fields[std::size_t(f)]->on_box(box));
    std::vector<const Patch*> pp;
    for (const Patch& p : patches)
        pp.push_back(&p);
    struct Run {
        bool ladder, grown;
    };
    for (const Run run : {Run{false, false}, Run{true, false}, Run{false, true}}) {
        LeafMesh lin, gen;
        const leaf_paths::LinearLeaf r = leaf_paths::linear(box, fields, pp, fs, lin, run.ladder);
        if (r == leaf_paths::LinearLeaf::general) {
            ++t.general;
            continue;
        }
        const bool proved = r == leaf_paths::LinearLeaf::proved;
        const bool g = leaf_paths::general(box, fields, pp, fs, gen, run.ladder ? &L : nullptr,
                                           run.grown, nullptr);
        ++(proved ? t.proved : t.split);
        std::string what = g != proved ? std::string(proved ? "general split" : "general proved")
                           : proved    ? difference(lin, gen)
                                       : "";
        if (proved) {
            if (lin.has_vertex && !run.ladder && !run.grown)
                t.vertices_found.push_back({fields, lin.vertex});
            t.vertices += lin.has_vertex;
            t.dropped += lin.fields.size() < fields.size();
        }
        t.failed += !what.empty();
        if (!what.empty() && t.failures.size() < 10) {
            std::ostringstream o;
            o.precision(17);
            o << what << " on [" << box.lo[0] << ", " << box.hi[0] << "] x [" << box.lo[1] << ", "
              << box.hi[1] << "], sites";
            for (int f : fields)
                o << ' ' << f;
            o << (run.ladder ? ", ladder" : "") << (run.grown ? ", grown vertex test" : "");
            t.failures.push_back(o.str());
        }
    }
}

// The quadtree below `box` (fields: the candidates of its parent), to `levels` more levels.
void descend(const FieldSet& fs, const Box& box, const std::vector<int>& parent, int levels,
             const LeafLadder& L, Tally& t) {
    std::vector<std::pair<double, int>> lo; // (lower bound, site)
    double least_hi = INFINITY;
    for (int f : parent) {
        const Patch p = fs.fields[std::size_t(f)]->on_box(box);
        lo.push_back({min_bound(p), f});
        least_hi = std::min(least_hi, max_bound(p));
    }
    std::vector<int> left; // the min/max filter's
    for (const auto& [l, f] : lo)
        if (l <= least_hi)
            left.push_back(f);
    if (left.size() < 2)
        return;
    std::sort(lo.begin(), lo.end());
    for (std::size_t k : {std::size_t(2), std::size_t(3)})
        if (lo.size() >= k) {
            std::vector<int> fields;
            for (std::size_t i = 0; i < k; ++i)
                fields.push_back(lo[i].second);
            compare(fs, box, fields, L, t);
        }
    if (levels == 0)
        return;
    const double mx = 0.5 * (box.lo[0] + box.hi[0]), my = 0.5 * (box.lo[1] + box.hi[1]);
    for (int q = 0; q < 4; ++q) {
        Box c = box;
        (q & 1 ? c.lo[0] : c.hi[0]) = mx;
        (q & 2 ? c.lo[1] : c.hi[1]) = my;
        descend(fs, c, left, levels - 1, L, t);
    }
}

Tally run_scene(const std::string& type, long n, std::uint64_t seed) {
    const Scene scene = parse_scene(random_scene_json(type, n, seed, {-2, 2, -2, 2}));
    const FieldSet fs = make_fields(scene, true);
    LadderCounts counts;
    LeafLadder L;
    L.fields = &fs;
    L.counts = &counts;
    std::vector<int> all;
    for (std::size_t i = 0; i < fs.fields.size(); ++i)
        all.push_back(int(i));
    Tally t;
    for (const std::array<double, 4> d :
         {std::array<double, 4>{-2, 2, -2, 2},
          std::array<double, 4>{-2.0137, 1.9911, -1.9873, 2.0175}}) {
        Box box;
        box.lo = {d[0], d[2], 0};
        box.hi = {d[1], d[3], 0};
        descend(fs, box, all, 6, L, t);
    }
    // Boxes about every fourth vertex found, at three sizes, with the vertex on a corner or
    // in the middle of a side, or inside by 2^-36 to 2^-50 of the size: where the closed form
    // leaves the zeros or the vertex to the general path (on the corner or the side) or
    // cannot tell the vertex from an arc's end (`split`: nearly all of its splits).
    // at[q]: the box's lower left corner minus the vertex, in sizes (corners, then sides).
    const double at[8][2] = {{0, 0},    {-1, 0},    {0, -1},    {-1, -1},
                             {-0.5, 0}, {-1, -0.5}, {-0.5, -1}, {0, -0.5}};
    const auto found = t.vertices_found; // (compare adds to it)
    for (std::size_t v = 0; v < found.size(); v += 4) {
        const auto& [fields, p] = found[v];
        for (const double h : {0x1p-4, 0x1p-8, 0x1p-12})
            for (const auto& a : at)
                for (const double d : {0.0, 0x1p-36, 0x1p-42, 0x1p-46, 0x1p-50}) {
                    // The vertex d h inside from a side that it lies on.
                    auto in = [&](double s) { return s == 0 ? -d : s == -1 ? d : 0; };
                    Box box;
                    box.lo = {p[0] + (a[0] + in(a[0])) * h, p[1] + (a[1] + in(a[1])) * h, 0};
                    box.hi = {box.lo[0] + h, box.lo[1] + h, 0};
                    compare(fs, box, fields, L, t);
                }
    }
    return t;
}

} // namespace

TEST_CASE("the closed form of a linear leaf decides as the general path does", "[leaf]") {
    for (const auto& [type, seed] :
         {std::pair<const char*, std::uint64_t>{"point", 1}, {"point", 2}, {"power", 1}}) {
        const Tally t = run_scene(type, 60, seed);
        INFO(type << " seed " << seed << ": " << t.proved << " proved (" << t.vertices
                  << " with a vertex, " << t.dropped << " with a field dropped), " << t.split
                  << " split, " << t.general << " left to the general path; " << t.failed
                  << " differ");
        for (const std::string& f : t.failures)
            UNSCOPED_INFO(f);
        CHECK(t.failed == 0);
        // The closed form is what is tested: it answered on most boxes, both ways.
        CHECK(t.proved > 1000);
        CHECK(t.vertices > 50);
        CHECK(t.dropped > 100);
        CHECK(t.split > 100);
    }
}

// The leaves of two or three point sites that the subdivision proves by the closed form
// (linear_leaf, src/mesh/leaf.hpp) from its pairwise test's signs, without splitting the
// leaves' patches (src/subdivision/subdivision.cpp), must be the leaves that analyze_leaf
// makes from those patches (through the same closed form, from the patches' corners), and
// the leaves that the general path makes (leaf_paths::general: the signs, zeros and vertex by
// its own code, from patch differences, root isolation and the Krawczyk test; the helpers
// that order zeros, split arcs at the vertex and drop dominated fields are shared, which the
// drop check below does not use). Each leaf's patches are rebuilt here by the
// subdivision's splits from the domain (at the midpoint of the longer side, x on a tie), the
// leaf analysed afresh and compared, every number exactly.
//
// That comparison starts from the leaf's fields, after the subdivision dropped the dominated
// ones: a wrong drop (the field below dropped instead of the one above, by the pairwise
// test's signs or by the ladder) would pass it. So every leaf's drop is checked on its own,
// against the sites in exact rationals: each site that the leaf does not keep must be at or
// above a site that it keeps on the whole box (for point sites f_d - f_s is affine: at its
// four corners), the leaf's box then lying in the union of its kept sites' cells.
//
// Three kinds of scene (each case counts its kind of leaf and checks that it occurs):
// - random points, eps 1e-3 and max_box 0.05: the closed form proves most leaves, with and
//   without a vertex;
// - "ladder": the sign ladder given (DiagramOptions::ladder_signs) and eps = max_box, so that every
//   leaf is at eps: the pairwise test asks the ladder where doubles leave a pair open, and
//   linear_leaf is called with `ladder` (any open pair: the general path's, with the ladder).
//   The sites are triples about vertices placed on the corners of the boxes (dyadic), so that
//   bisectors pass within rounding of box corners, outside the box: pairs that only the
//   ladder can sign, whose drops this test counts;
// - "split": no ladder, eps = max_box, triples about vertices just off horizontal box sides
//   (dyadic y, any x): a vertex so near a side that the closed form cannot tell it from an
//   arc's end (linear_leaf answers `split`); at eps such a box becomes an exact leaf, and the
//   test checks there that analyze_leaf and the general path cannot prove it either.
#include "algebra/exact/rational.hpp"
#include "src/fields/field.hpp"
#include "src/mesh/degenerate.hpp"
#include "src/mesh/leaf.hpp"
#include "src/scene/scene.hpp"
#include "src/subdivision/subdivision.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace algvor;

namespace {

using Sites = std::vector<std::array<double, 2>>;

Scene points_scene(const Sites& sites) {
    std::ostringstream s;
    s.precision(17);
    s << R"({"domain": [-1, 1, -1, 1], "sites": [)";
    for (std::size_t i = 0; i < sites.size(); ++i)
        s << (i ? ", " : "") << R"({"type": "point", "p": [)" << sites[i][0] << ", " << sites[i][1]
          << "]}";
    s << "]}";
    return parse_scene(s.str());
}

// n random point sites on [-1, 1]^2 (a fixed seed).
Sites random_points(std::uint64_t seed, int n) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    Sites s;
    for (int i = 0; i < n; ++i) {
        const double x = u(rng);
        s.push_back({x, u(rng)});
    }
    return s;
}

// Three sites on a circle of radius 0.04 to 0.07 about each of 64 vertices v, at angles
// about a third of a turn apart (turned at random), v near the points of a grid of spacing
// 1/4 in [-7/8, 7/8]^2 (the other triples lie mostly outside the circle: most v are Voronoi
// vertices). With `on_corner`, v is a grid point, a corner of the subdivision's boxes of side
// 1/16, moved off it by 0 to 3 ulps in x and in y (then the sites rounded to doubles: v
// within rounding of the corner). Otherwise v's y is a grid line, moved off it by 2^-36 to
// 2^-50 of the box side 1/16 (as leaf_paths_test's boxes about vertices), either way, and
// its x anywhere within 1/16 of the grid point: a vertex near a horizontal side, where the
// bisectors whose graph axis is x end, whose ends the closed form may not tell from the vertex
// (bisectors are graphs over x wherever their y coefficient is signed: nearly all; near a vertical
// side the closed form's test reads the side's x, exact, and splits none).
Sites triples(std::uint64_t seed, bool on_corner) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    Sites s;
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) {
            double vx = -0.875 + 0.25 * i, vy = -0.875 + 0.25 * j;
            if (on_corner) {
                for (int k = int(4 * u(rng)); k > 0; --k)
                    vx = std::nextafter(vx, 2.0);
                for (int k = int(4 * u(rng)); k > 0; --k)
                    vy = std::nextafter(vy, 2.0);
            } else {
                vy += std::ldexp(u(rng) < 0.5 ? 1.0 : -1.0, -4 - 36 - int(15 * u(rng)));
                vx += 0.0625 * (u(rng) - 0.5) + 0.03125 * (u(rng) < 0.5 ? 1 : -1);
            }
            const double r = 0.04 + 0.03 * u(rng), t = 2 * pi * u(rng);
            for (int k = 0; k < 3; ++k) {
                const double a = t + 2 * pi * k / 3 + 0.3 * (u(rng) - 0.5);
                s.push_back({vx + r * std::cos(a), vy + r * std::sin(a)});
            }
        }
    return s;
}

// The patch of `f` over `leaf` as the subdivision makes it: split from the domain's down the
// boxes that hold `leaf`.
Patch patch_by_splits(const Field& f, const Box& domain, const Box& leaf) {
    Patch p = f.on_box(domain), lo, hi;
    Box b = domain;
    while (b.lo[0] != leaf.lo[0] || b.hi[0] != leaf.hi[0] || b.lo[1] != leaf.lo[1] ||
           b.hi[1] != leaf.hi[1]) {
        const std::size_t axis = b.width(0) >= b.width(1) ? 0 : 1;
        const double mid = 0.5 * (b.lo[axis] + b.hi[axis]);
        split(p, int(axis), lo, hi);
        if (leaf.lo[axis] >= mid) {
            p = hi;
            b.lo[axis] = mid;
        } else {
            p = lo;
            b.hi[axis] = mid;
        }
    }
    return p;
}

void check_same(const LeafMesh& a, const LeafMesh& b) {
    CHECK(std::vector<int>(a.fields.begin(), a.fields.end()) ==
          std::vector<int>(b.fields.begin(), b.fields.end()));
    REQUIRE(a.pairs.size() == b.pairs.size());
    for (std::size_t i = 0; i < a.pairs.size(); ++i) {
        CHECK(a.pairs[i].a == b.pairs[i].a);
        CHECK(a.pairs[i].b == b.pairs[i].b);
        CHECK(a.pairs[i].axis == b.pairs[i].axis);
        CHECK(a.pairs[i].enclosures == b.pairs[i].enclosures);
        CHECK(a.pairs[i].single_crossing == b.pairs[i].single_crossing);
        CHECK(a.pairs[i].slope_width == b.pairs[i].slope_width);
        CHECK(!a.pairs[i].derivatives == !b.pairs[i].derivatives);
    }
    REQUIRE(a.zeros.size() == b.zeros.size());
    for (std::size_t i = 0; i < a.zeros.size(); ++i) {
        CHECK(a.zeros[i].pair == b.zeros[i].pair);
        CHECK(a.zeros[i].side == b.zeros[i].side);
        CHECK(a.zeros[i].u_lo == b.zeros[i].u_lo);
        CHECK(a.zeros[i].u_hi == b.zeros[i].u_hi);
    }
    REQUIRE(a.arcs.size() == b.arcs.size());
    for (std::size_t i = 0; i < a.arcs.size(); ++i) {
        CHECK(a.arcs[i].pair == b.arcs[i].pair);
        CHECK(a.arcs[i].z0 == b.arcs[i].z0);
        CHECK(a.arcs[i].z1 == b.arcs[i].z1);
    }
    CHECK(a.has_vertex == b.has_vertex);
    CHECK(a.vertex[0] == b.vertex[0]);
    CHECK(a.vertex[1] == b.vertex[1]);
    CHECK(a.ball_vertex == b.ball_vertex);
    CHECK(a.side_tie == b.side_tie);
}

// The sites in exact rationals, and f_d - f_s = |q - p_d|^2 - |q - p_s|^2 at a point q (dyadic
// box corners: exact), without the Field objects that the subdivision reads.
struct ExactSites {
    std::vector<std::array<Rational, 2>> p;
    std::vector<Rational> norm2; // |p|^2
    explicit ExactSites(const Sites& s) {
        for (const auto& q : s) {
            const Rational x = Rational::from_double(q[0]), y = Rational::from_double(q[1]);
            p.push_back({x, y});
            norm2.push_back(x * x + y * y);
        }
    }
    // Sign of f_d - f_s at (x, y) = 2 q.(p_s - p_d) + |p_d|^2 - |p_s|^2.
    int sign(std::size_t d, std::size_t s, const Rational& x, const Rational& y) const {
        const Rational two(2);
        return (two * (x * (p[s][0] - p[d][0]) + y * (p[s][1] - p[d][1])) + norm2[d] - norm2[s])
            .sign();
    }
};

struct Tally {
    long compared = 0, with_vertex = 0; // leaves proved by the closed form, compared
    long single = 0;                    // leaves of one field (their drop checked)
    long dropped = 0;                   // sites checked to be dominated on a leaf
    long near_tie_drops = 0;            // ... whose dominance doubles cannot see (below)
    long ladder_general = 0;            // leaves at eps that linear_leaf left to the ladder
    long split = 0;                     // exact leaves where linear_leaf answers `split`
    long exact = 0, fallback = 0;
};

// Every site that `leaf` does not keep is at or above one that it keeps on the whole box,
// exactly (for affine differences: at the four corners). Counts, besides, the drops where
// every such kept site's difference comes within 2^-40 of 0 at a corner in doubles (a
// magnitude well below which the patches' rounding radii lie: f is at most 8 on [-1, 1]^2):
// near ties, which the pairwise test's corners cannot sign.
void check_drop(const LeafMesh& leaf, const Sites& sites, const ExactSites& ex, Tally& t) {
    const Box& b = leaf.box;
    const Rational cx[2] = {Rational::from_double(b.lo[0]), Rational::from_double(b.hi[0])};
    const Rational cy[2] = {Rational::from_double(b.lo[1]), Rational::from_double(b.hi[1])};
    std::vector<bool> kept(sites.size(), false);
    for (int f : leaf.fields)
        kept[std::size_t(f)] = true;
    for (std::size_t d = 0; d < sites.size(); ++d) {
        if (kept[d])
            continue;
        // Each kept site s: f_d - f_s >= 0 at the four corners. In doubles first, v with the
        // sum S of its four squares: its rounding error is below 7u S (u = 2^-53; each square
        // within 3u, three additions), so v > 1e-14 S is certainly positive; otherwise the
        // sign in rationals.
        bool dominated = false;
        double margin = -INFINITY; // the largest least corner value of the s that dominate
        for (int f : leaf.fields) {
            const std::size_t s = std::size_t(f);
            bool all = true;
            double least = INFINITY;
            for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 2; ++j) {
                    const double x = i ? b.hi[0] : b.lo[0], y = j ? b.hi[1] : b.lo[1];
                    const double a0 = x - sites[d][0], a1 = y - sites[d][1], b0 = x - sites[s][0],
                                 b1 = y - sites[s][1];
                    const double v = a0 * a0 + a1 * a1 - b0 * b0 - b1 * b1;
                    const double S = a0 * a0 + a1 * a1 + b0 * b0 + b1 * b1;
                    least = std::min(least, v);
                    if (all && !(v > 1e-14 * S))
                        all = ex.sign(d, s, cx[i], cy[j]) >= 0;
                }
            if (all) {
                dominated = true;
                margin = std::max(margin, least);
            }
        }
        if (!dominated) {
            INFO("leaf [" << b.lo[0] << ", " << b.hi[0] << "] x [" << b.lo[1] << ", " << b.hi[1]
                          << "] dropped site " << d << ", below every site it keeps somewhere");
            CHECK(dominated);
            continue;
        }
        ++t.dropped;
        t.near_tie_drops += margin < 0x1p-40;
    }
}

struct Run {
    double eps = 1e-3, max_box = 0.05;
    bool ladder = false;
};

Tally run_scene(const Sites& sites, const Run& run) {
    const Scene scene = points_scene(sites);
    const ExactSites ex(sites);
    const FieldSet fs = make_fields(scene, false);
    REQUIRE(fs.fields.size() == sites.size());
    const LinearForms lf = linear_forms(fs);
    const Box domain{2, {-1, -1, 0}, {1, 1, 0}};
    // The command line's options (compute.cpp), the ladders with counts of their own.
    LadderCounts sign_counts, separation_counts, again_counts;
    LeafLadder sign_ladder, separation, again_ladder;
    sign_ladder.fields = separation.fields = again_ladder.fields = &fs;
    sign_ladder.counts = &sign_counts;
    separation.counts = &separation_counts;
    again_ladder.counts = &again_counts;
    SubdivisionOptions so;
    so.eps = run.eps;
    so.max_box = run.max_box;
    so.min_box = so.eps / 4096;
    so.linear = &lf;
    so.separation = &separation;
    if (run.ladder)
        so.ladder = &sign_ladder;
    const SubdivisionResult res = subdivide(fs, domain, so);
    Tally t;
    for (const LeafMesh& leaf : res.leaves) {
        INFO("leaf [" << leaf.box.lo[0] << ", " << leaf.box.hi[0] << "] x [" << leaf.box.lo[1]
                      << ", " << leaf.box.hi[1] << "], " << leaf.fields.size() << " fields"
                      << (leaf.exact ? ", exact" : "") << (leaf.fallback ? ", fallback" : ""));
        check_drop(leaf, sites, ex, t);
        t.exact += leaf.exact;
        t.fallback += leaf.fallback;
        if (leaf.fields.size() < 2) {
            ++t.single;
            continue;
        }
        if (leaf.fallback || (leaf.exact && leaf.fields.size() > 3))
            continue;
        const std::vector<int> fields(leaf.fields.begin(), leaf.fields.end());
        std::vector<Patch> patches;
        for (int id : fields)
            patches.push_back(patch_by_splits(*fs.fields[std::size_t(id)], domain, leaf.box));
        std::vector<const Patch*> ptr;
        for (const Patch& p : patches)
            ptr.push_back(&p);
        // analyze_leaf's arguments as the subdivision passes them for a linear family.
        const bool at_eps = std::max(leaf.box.width(0), leaf.box.width(1)) <= so.eps;
        const LeafLadder* ladder = at_eps && so.ladder ? &again_ladder : nullptr;
        LeafMesh closed, again, general;
        const leaf_paths::LinearLeaf lin =
            leaf_paths::linear(leaf.box, fields, ptr, fs, closed, ladder != nullptr);
        if (leaf.exact) {
            // The analysis failed on it (or the closed form split it): both paths fail.
            CHECK(lin != leaf_paths::LinearLeaf::proved);
            CHECK_FALSE(analyze_leaf(leaf.box, fields, ptr, fs, again, ladder));
            CHECK_FALSE(
                leaf_paths::general(leaf.box, fields, ptr, fs, general, ladder, false, nullptr));
            t.split += lin == leaf_paths::LinearLeaf::split;
            continue;
        }
        REQUIRE(analyze_leaf(leaf.box, fields, ptr, fs, again, ladder));
        check_same(leaf, again);
        if (lin == leaf_paths::LinearLeaf::general) {
            // The general path made it; with the ladder, because a pair's sign is open.
            t.ladder_general += ladder != nullptr;
            continue;
        }
        REQUIRE(lin == leaf_paths::LinearLeaf::proved);
        REQUIRE(leaf_paths::general(leaf.box, fields, ptr, fs, general, ladder, false, nullptr));
        check_same(leaf, general);
        ++t.compared;
        t.with_vertex += leaf.has_vertex;
    }
    UNSCOPED_INFO(res.leaves.size()
                  << " leaves: " << t.compared << " proved by the closed form and compared ("
                  << t.with_vertex << " with a vertex), " << t.single << " of one field, "
                  << t.exact << " exact (" << t.split << " split by the closed form), "
                  << t.fallback << " fallback; " << t.ladder_general
                  << " left to the ladder by linear_leaf; " << t.dropped << " drops checked, "
                  << t.near_tie_drops << " near ties; sign ladder " << sign_counts.ball << " ball, "
                  << sign_counts.exact << " exact decisions");
    if (run.ladder)
        CHECK(sign_counts.ball + sign_counts.exact > 0);
    return t;
}

} // namespace

TEST_CASE("a leaf proved from the pairwise test's signs is analyze_leaf's", "[subdivision]") {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
        INFO("seed " << seed);
        const Tally t = run_scene(random_points(seed, 60), Run{});
        // (Most leaves of a point scene: with and without a vertex.)
        CHECK(t.compared > 300);
        CHECK(t.with_vertex > 50);
        CHECK(t.single > 300);
        CHECK(t.dropped > 10000);
    }
}

TEST_CASE("with the sign ladder at eps, the drops and the leaves are still right",
          "[subdivision]") {
    for (const std::uint64_t seed : {1u, 2u}) {
        INFO("seed " << seed);
        const Tally t = run_scene(triples(seed, true), Run{0.0625, 0.0625, true});
        CHECK(t.ladder_general > 50);
        CHECK(t.near_tie_drops > 10);
        CHECK(t.single > 150);
    }
}

TEST_CASE("a leaf that the closed form splits is one that no path proves", "[subdivision]") {
    for (const std::uint64_t seed : {1u, 2u}) {
        INFO("seed " << seed);
        const Tally t = run_scene(triples(seed, false), Run{0.0625, 0.0625, false});
        CHECK(t.split > 5);
        CHECK(t.compared > 300);
    }
}

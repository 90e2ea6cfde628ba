#include "src/subdivision/subdivision.hpp"

#include "src/fields/difference.hpp"
#include "src/mesh/faces.hpp"

#include <flint/fmpq.h>
#include <flint/fmpq_mpoly.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#endif

namespace algvor {

namespace {

using leaf_paths::LinearLeaf;

struct Item {
    Box box;
    int depth = 0;
    std::size_t first = 0; ///< the item's patches are pool[first, first + count)
    std::size_t count = 0;
    bool below_paper_leaf = false; ///< paper mode: refinement inside a paper leaf
    bool separated = false;        ///< the box's hidden differences went to the ladder already
    bool deep = false; ///< in a two-field box forced past eps: boxes of two go on to min_box
    /// Consecutive boxes of max_box or less down to this one on which the min/max filter
    /// left five or more fields (see the pairwise test for curved fields below).
    int stalled = 0;
    /// The box's fields are of one linear family (its parent's were: these are some of them).
    bool family = false;
    /// -1: the box's patches are in pool[first, first + count). Otherwise they are not split
    /// yet: they are the lower (or, with `upper`, the upper) halves along this axis of the
    /// parent's pool[from, from + count), their corners in cpool[first, first + count).
    int split_axis = -1;
    bool upper = false;
    std::size_t from = 0;
};

// How far below the radius a difference must stay, on every control coefficient, to count as
// hidden by it (a choice: only the cost depends on it, the ladder proves what it decides).
// Differences of sites at distance d span about 2 d w on a box of side w, against a radius
// of about 1e-16 of the fields' largest value (16 for points on [-2, 2]^2): at eps = 1e-3
// only pairs closer than about 1e-10 meet it. (l_8 fields, values to 4^8 on the root box,
// met it near their flat bisectors until their patches were taken in closed form per box.)
constexpr double hidden_factor = 64;

// Whether the difference a - b is hidden by the radius: every control coefficient within
// hidden_factor radii of 0. The radius of a patch comes from the root box and grows with
// every split; it never shrinks with the box. So when two fields differ by less than their
// radius (nearly coincident sites: two points 1e-14 apart, a double beside the rational it
// rounds) no box, however small, decides the sign in doubles, and splitting on would fill
// the whole cell with eps-boxes; such a difference goes to the ladder at any size.
bool hidden_by_radius(const Patch& a, const Patch& b) {
    // First the corner coefficients (the values at the corners, whatever the degrees): most
    // pairs fail here, before any elevation.
    const double corner_bound = hidden_factor * (a.rad + b.rad);
    for (int cx : {0, 1})
        for (int cy : {0, 1})
            if (!(std::fabs(a.at(cx * a.deg[0], cy * a.deg[1]) -
                            b.at(cx * b.deg[0], cy * b.deg[1])) <= corner_bound))
                return false;
    if (a.nvars != b.nvars || !a.same_degrees(b.deg)) {
        const Patch d = sub(a, b);
        for (double c : d.c)
            if (!(std::fabs(c) <= hidden_factor * d.rad))
                return false;
        return d.rad > 0;
    }
    const double bound = hidden_factor * (a.rad + b.rad);
    for (std::size_t k = 0; k < a.c.size(); ++k)
        if (!(std::fabs(a.c[k] - b.c[k]) <= bound))
            return false;
    return bound > 0;
}

// hidden_by_radius's first test on the corners (the same values for 2-variable patches): each
// corner difference within hidden_factor radii. (The pairwise test of four or fewer fields and
// separate both ask it: the same expression, so the same answer.)
[[gnu::always_inline]] inline bool corners_within(const Corners& a, const Corners& b) {
    const double bound = hidden_factor * (a.rad + b.rad);
    return std::fabs(a.v[0] - b.v[0]) <= bound && std::fabs(a.v[1] - b.v[1]) <= bound &&
           std::fabs(a.v[2] - b.v[2]) <= bound && std::fabs(a.v[3] - b.v[3]) <= bound;
}

// Whether some pair of these fields of one linear family has a bisector whose gradient the
// doubles cannot sign on either axis. Its gradient is a constant, and the radius of the
// derivative patches grows as 1/width under splitting: no sub-box will do better, so the box
// goes to the exact rung at once instead of being split along the whole bisector.
bool linear_gradient_hidden(const Box& box, const std::vector<const Patch*>& p) {
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const Patch d = sub(*p[i], *p[j]);
            if (sign(d) != Sign::unknown)
                continue;
            const Sign gx = sign(derivative(d, 0, box.width(0))),
                       gy = sign(derivative(d, 1, box.width(1)));
            if (gx == Sign::unknown && gy == Sign::unknown)
                return true;
        }
    return false;
}

// How far apart the vertices of these fields of one linear family lie, estimated in doubles:
// the largest distance (in either coordinate) between the points where the bisectors of
// three of them meet (circumcentres, for point sites). It decides only where a box goes
// (split on, or to the exact rung), never what is proved. Infinite when three of them have
// parallel bisectors or when there are more than six fields (points on one circle: the
// triples would be many, and splitting does not separate them).
double vertex_spread(const LinearForms& lf, const int* f, std::size_t count) {
    if (count > 6)
        return INFINITY;
    std::array<std::array<double, 3>, 6> l; // (c, a, b) of each affine part
    for (std::size_t i = 0; i < count; ++i)
        for (std::size_t k = 0; k < 3; ++k)
            l[i][k] = lf.l(f[i])[k].to_double_down();
    std::array<std::array<double, 2>, 20> p;
    std::size_t n = 0;
    for (std::size_t i = 0; i < count; ++i)
        for (std::size_t j = i + 1; j < count; ++j)
            for (std::size_t k = j + 1; k < count; ++k) {
                // l_i = l_j and l_i = l_k: a1 x + b1 y = c1, a2 x + b2 y = c2.
                const double a1 = l[i][1] - l[j][1], b1 = l[i][2] - l[j][2], c1 = l[j][0] - l[i][0];
                const double a2 = l[i][1] - l[k][1], b2 = l[i][2] - l[k][2], c2 = l[k][0] - l[i][0];
                const double det = a1 * b2 - b1 * a2;
                if (det == 0)
                    return INFINITY;
                p[n++] = {(c1 * b2 - b1 * c2) / det, (a1 * c2 - c1 * a2) / det};
            }
    double spread = 0;
    for (std::size_t s = 0; s < n; ++s)
        for (std::size_t t = s + 1; t < n; ++t)
            spread = std::max({spread, std::fabs(p[s][0] - p[t][0]), std::fabs(p[s][1] - p[t][1])});
    return spread;
}

// A leaf's derivative patches of a bisector are read only by the meshing's refinement of an
// arc (faces.cpp, refine), and not at all when the arc between any two of its points passes
// the first test there, span * slope_width * 0.5 <= tol without them: the span of the arc's
// ends along the graph axis is at most that of the box and the vertex (rounding is
// monotone), and each refinement step only shortens it. Those are dropped (random
// anisotropic n = 10^4: 44% of them, 28 MB at the peak); the output is the same.
void drop_unread_derivatives(LeafMesh& mesh, double tol) {
    for (LeafPair& lp : mesh.pairs) {
        if (!lp.derivatives)
            continue;
        const std::size_t a = std::size_t(lp.axis);
        double lo = mesh.box.lo[a], hi = mesh.box.hi[a];
        if (mesh.has_vertex) {
            lo = std::min(lo, mesh.vertex[a]);
            hi = std::max(hi, mesh.vertex[a]);
        }
        if ((hi - lo) * lp.slope_width * 0.5 <= tol)
            lp.derivatives.reset();
    }
}

// Whether the field of corners a lies above that of corners b on the whole box, the two of
// one linear family: sign_of_affine_difference(a, b) positive. Below at some corner (where the
// difference rounds to 0 or less, the same answer) it is not: most pairs end there, before
// the rounding bound.
[[gnu::always_inline]] inline bool above_on_box(const Corners& a, const Corners& b) {
    if (!(a.v[0] > b.v[0] && a.v[1] > b.v[1] && a.v[2] > b.v[2] && a.v[3] > b.v[3]))
        return false;
    return sign_of_affine_difference(a, b) == Sign::positive;
}


// The corners of up to 64 fields of a box by corner (column q: every field's value at corner q),
// so that one field's corners are compared with all of them, two or four at a time.
struct CornerColumns {
    static constexpr std::size_t max_fields = 64;
    // Padded to a multiple of four with NaN, which no comparison passes.
    alignas(32) double v[4][max_fields];
    std::size_t n = 0; // the padded length

    CornerColumns(const Corners* c, std::size_t count) : n((count + 3) & ~std::size_t(3)) {
        for (std::size_t k = 0; k < count; ++k)
            for (std::size_t q = 0; q < 4; ++q)
                v[q][k] = c[k].v[q];
        for (std::size_t k = count; k < n; ++k)
            for (std::size_t q = 0; q < 4; ++q)
                v[q][k] = std::numeric_limits<double>::quiet_NaN();
    }
    // Bit j set where field j's value is below a's at each of the four corners (b.v[q] <
    // a.v[q] for every q: the corner comparisons of above_on_box(a, b), false on NaN alike).
    [[gnu::always_inline]] std::uint64_t below_all_corners(const Corners& a) const {
        std::uint64_t bits = 0;
#if defined(__SSE2__)
        const __m128d a0 = _mm_set1_pd(a.v[0]), a1 = _mm_set1_pd(a.v[1]), a2 = _mm_set1_pd(a.v[2]),
                      a3 = _mm_set1_pd(a.v[3]);
        for (std::size_t j = 0; j < n; j += 2) {
            const __m128d m = _mm_and_pd(
                _mm_and_pd(_mm_cmplt_pd(_mm_load_pd(&v[0][j]), a0),
                           _mm_cmplt_pd(_mm_load_pd(&v[1][j]), a1)),
                _mm_and_pd(_mm_cmplt_pd(_mm_load_pd(&v[2][j]), a2),
                           _mm_cmplt_pd(_mm_load_pd(&v[3][j]), a3)));
            bits |= std::uint64_t(_mm_movemask_pd(m)) << j;
        }
#else
        for (std::size_t j = 0; j < n; ++j)
            if (a.v[0] > v[0][j] && a.v[1] > v[1][j] && a.v[2] > v[2][j] && a.v[3] > v[3][j])
                bits |= std::uint64_t(1) << j;
#endif
        return bits;
    }
};

#if defined(__GNUC__) && defined(__x86_64__)
#define ALGVOR_CORNER_ROWS_AVX2 1
// below_all_corners(c[i]) into rows[i] for each i < count not marked in `skip`, four fields
// at a time (AVX2: the same comparisons, _CMP_LT_OS being SSE2's cmpltpd, so the same bits).
// Asked only where the processor has AVX2 (subdivide_from); random point n = 800: the
// pairwise test's comparisons were about 3.6M instructions two at a time.
[[gnu::target("avx2")]] void below_all_corners_avx2(const CornerColumns& cols, const Corners* c,
                                                    std::size_t count, const unsigned char* skip,
                                                    std::uint64_t* rows) {
    const std::size_t n = cols.n;
    for (std::size_t i = 0; i < count; ++i) {
        if (skip[i])
            continue;
        const __m256d a0 = _mm256_set1_pd(c[i].v[0]), a1 = _mm256_set1_pd(c[i].v[1]),
                      a2 = _mm256_set1_pd(c[i].v[2]), a3 = _mm256_set1_pd(c[i].v[3]);
        std::uint64_t bits = 0;
        for (std::size_t j = 0; j < n; j += 4) {
            const __m256d m = _mm256_and_pd(
                _mm256_and_pd(_mm256_cmp_pd(_mm256_load_pd(&cols.v[0][j]), a0, _CMP_LT_OS),
                              _mm256_cmp_pd(_mm256_load_pd(&cols.v[1][j]), a1, _CMP_LT_OS)),
                _mm256_and_pd(_mm256_cmp_pd(_mm256_load_pd(&cols.v[2][j]), a2, _CMP_LT_OS),
                              _mm256_cmp_pd(_mm256_load_pd(&cols.v[3][j]), a3, _CMP_LT_OS)));
            bits |= std::uint64_t(unsigned(_mm256_movemask_pd(m))) << j;
        }
        rows[i] = bits;
    }
}
#endif

// The signs sgn[a][b] (a < b, by their positions among the fields left) of the pairs of fields
// that the pairwise test by corners leaves, from its open pairs (open[i] has bit j where the
// sign of f_i - f_j is unknown) and the fields it dropped (bits of `dropped`) of `count`: a
// pair of certain sign has dropped one of its fields there, so the pairs left are open or
// exactly zero.
void signs_left(const std::array<unsigned, 4>& open, unsigned dropped, std::size_t count,
                Sign (*sgn)[3]) {
    std::array<std::size_t, 4> kept{};
    std::size_t left = 0;
    for (std::size_t i = 0; i < count; ++i)
        if (!(dropped & (1u << i)))
            kept[left++] = i;
    for (std::size_t a = 0; a < left; ++a)
        for (std::size_t b = a + 1; b < left; ++b)
            sgn[a][b] = (open[kept[a]] >> kept[b]) & 1u ? Sign::unknown : Sign::zero;
}

// Room for one more leaf. The vector of leaves moves and destroys them one by one as it grows
// (a LeafMesh is not copied as bytes): doubled from one, it moved 16383 of them on the way to
// the 13609 of random point n = 800 seed 1, 1.3M instructions. From 1024 leaves on it grows
// instead to what the leaves so far predict for the whole domain, a quarter more, from the
// fraction of the domain that they cover (`covered`; 1024 leaves in, eight scenes of
// points, anisotropic, mixed sites, points on a circle and a lattice were predicted within
// 22% of their count): at least twice its size, and at most eight times or 32768 leaves
// (5 MB), whichever is more (a scene denser where the subdivision starts is given too much
// room, by that much at most). The fraction, not the areas: those underflow to 0 or overflow
// to inf on domains such as [-2e-200, 2e-200]^2, and 0/0 made the room NaN (a valid scene
// ended in `vector::reserve`); a fraction that underflows only gives the most room.
void room_for_a_leaf(std::vector<LeafMesh>& leaves, double covered) {
    const std::size_t n = leaves.size();
    if (n < leaves.capacity())
        return;
    if (n < 1024) {
        leaves.reserve(n == 0 ? 1 : 2 * n);
        return;
    }
    const double least = 2.0 * double(n), most = std::max(8.0 * double(n), 32768.0);
    const double predicted = 1.25 * double(n) / covered; // inf where covered is 0
    leaves.reserve(std::size_t(predicted >= least ? std::min(predicted, most) : least));
}

// The subdivision of `domain` with the fields `roots` (the participants, or a trial box's
// fields) active on it.
SubdivisionResult subdivide_from(const FieldSet& fs, const Box& domain,
                                 const SubdivisionOptions& opt, const std::vector<int>& roots);

// The trial of vertex_min_box (subdivision.hpp) on `box` at `depth`, with its fields: its
// leaves and statistics go into `res` when no leaf of four or more fields is left (true);
// otherwise only its boxes are counted (false).
bool separated_deeper(const FieldSet& fs, const Box& box, int depth,
                      const SubdivisionOptions& opt, const std::vector<int>& fields,
                      SubdivisionResult& res) {
    SubdivisionOptions deeper = opt;
    deeper.min_box = opt.vertex_min_box;
    deeper.vertex_min_box = 0;
    SubdivisionResult r = subdivide_from(fs, box, deeper, fields);
    res.boxes += r.boxes - 1; // (the box itself is counted)
    for (const LeafMesh& l : r.leaves)
        if (l.fields.size() >= 4)
            return false;
    for (LeafMesh& l : r.leaves)
        res.leaves.push_back(std::move(l));
    res.leaf_count += r.leaf_count;
    res.graph_boxes += r.graph_boxes;
    res.bisector_boxes += r.bisector_boxes;
    res.fallback_leaves += r.fallback_leaves;
    res.exact_leaves += r.exact_leaves;
    res.max_depth = std::max(res.max_depth, depth + r.max_depth);
    return true;
}

SubdivisionResult subdivide_from(const FieldSet& fs, const Box& domain,
                                 const SubdivisionOptions& opt, const std::vector<int>& roots) {
    SubdivisionResult res;
    std::vector<Patch> pool;
    std::vector<int> ids;
    const std::size_t n = roots.size();
    // The slots in use along the stack reach about 6.5 n (random point n = 800 and 10^4: 5221
    // and 64550; anisotropic n = 1000: 7860): with room for 8 n from the start the pool is
    // not moved as it grows (a Patch at a time: about 0.6M instructions at n = 800), in less
    // room than it grew to by doubling (about 11 n there).
    pool.reserve(8 * n);
    ids.reserve(8 * n);
    pool.resize(n);
    ids.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        ids[k] = roots[k];
        pool[k] = fs.fields[std::size_t(ids[k])]->on_box(domain);
    }
    // Per field, asked once (virtual calls and two indirections, on every split and every
    // pair test): whether its patches are polynomial (not constant enclosures), whether a
    // child's patch is split from its parent's (polynomial, not fresh_patches), its linear
    // family (Field::affine).
    std::vector<unsigned char> polynomial(fs.fields.size()), split_patch(fs.fields.size());
    std::vector<int> family(fs.fields.size());
    for (std::size_t k = 0; k < fs.fields.size(); ++k) {
        polynomial[k] = fs.fields[k]->polynomial_patches();
        split_patch[k] = polynomial[k] && !fs.fields[k]->fresh_patches();
        family[k] = fs.fields[k]->affine().family;
    }
    // Per field of the box: whether its patches are split into halves of degrees (2, 2) in two
    // variables (split_corners and split_half take them: points, power sites). Splitting keeps
    // the degrees, so the root's patch tells.
    std::vector<unsigned char> quadratic(fs.fields.size());
    for (std::size_t k = 0; k < n; ++k) {
        const Patch& p = pool[k];
        quadratic[std::size_t(ids[k])] = split_patch[std::size_t(ids[k])] && p.nvars == 2 &&
                                         p.deg[0] == 2 && p.deg[1] == 2 && p.c.size() == 9;
    }
#if defined(ALGVOR_CORNER_ROWS_AVX2)
    const bool avx2 = __builtin_cpu_supports("avx2");
#endif
    // The options read on every box, as locals (through `opt` they were loaded again at each
    // use: the stores into the pools may alias them, for all the compiler knows).
    const bool o_paper = opt.paper;
    const double o_eps = opt.eps, o_max_box = opt.max_box, o_min_box = opt.min_box;
    // Whether any box is forced to split or to the exact rung (asked once: the sets do not
    // change during a subdivision, and most are empty).
    const bool any_forced_split = opt.force_split && !opt.force_split->empty(),
               any_forced_exact = opt.force_exact && !opt.force_exact->empty();
    std::vector<Item> stack;
    stack.push_back({domain, 0, 0, n, false});
    res.boxes = 1;
    // The fraction of the domain that the leaves so far cover (room_for_a_leaf).
    double covered = 0;
    const double dw0 = domain.width(0), dw1 = domain.width(1);
    const auto fraction = [&](const Box& b) { return b.width(0) / dw0 * (b.width(1) / dw1); };
    // f_a - f_b > 0 on the box: in doubles, then, at eps and below (above, splitting is the
    // cheaper cure: measured, the ladder on every box doubled the time of l_8 scenes) and where
    // only the radius stops them, on the ladder.
    // The double signs of one box's differences, by position in the box's patches (the sign
    // of b - a is the opposite of that of a - b: the same roundings, mirrored), so that each
    // pair is computed once.
    constexpr unsigned char not_yet = 255; // a pair whose sign is not computed yet
    std::array<unsigned char, 16> known{};
    std::size_t known_first = 0, known_count = 0;
    bool known_valid = false; // `known` holds this box's signs at its current positions
    // The double sign of f_a - f_b from their patches: for two fields of one linear family
    // (Field::affine) an affine function, decided by the four corners
    // (sign_of_affine_difference: the same answers or better, a third of the cost).
    auto pair_sign = [&](std::size_t a, std::size_t b) {
        const int fam = family[std::size_t(ids[a])];
        if (fam >= 0 && fam == family[std::size_t(ids[b])])
            return sign_of_affine_difference(pool[a], pool[b]);
        return sign_of_difference(pool[a], pool[b]);
    };
    // Where the doubles leave f_a - f_b undecided on a box of eps or less: the ladder.
    auto ladder_dominated = [&](const Box& box, std::size_t a, std::size_t b) {
        if (!precision_may_decide_difference(pool[a], pool[b]))
            return false;
        const Field &fa = *fs.fields[std::size_t(ids[a])], &fb = *fs.fields[std::size_t(ids[b])];
        return ladder_sign(fa.exact() - fb.exact(), box, -1, opt.ladder->options,
                           *opt.ladder->counts) == Sign::positive;
    };
    // f_a - f_b = c g^2 with c > 0, exactly (FLINT's square root of the difference divided
    // by its leading coefficient): f_a >= f_b everywhere, equal only on the zero curve of g, so
    // the cell of f_a has no area and f_a is dropped wherever the signs leave the pair open.
    // No box can prove it (f_a - f_b is 0 on g = 0, the box's patch mixed in sign wherever the
    // curve crosses it), and the boxes along that curve split down to the smallest size
    // instead: an anisotropic site with M - I of rank one at a point's location (its bisector
    // the line of the rank one part, when not parallel to an axis) ran out of memory. Asked
    // only at eps and below, once per pair.
    std::map<std::pair<int, int>, bool> touching; // by the pair's ids
    auto touches_from_above = [&](std::size_t a, std::size_t b) {
        const int ia = ids[a], ib = ids[b];
        const auto known_pair = touching.find({ia, ib});
        if (known_pair != touching.end())
            return known_pair->second;
        bool yes = false;
        Polynomial d = fs.fields[std::size_t(ia)]->exact() - fs.fields[std::size_t(ib)]->exact();
        if (!d.is_zero() && fmpq_mpoly_total_degree_si(d.get(), d.ctx()) >= 2) {
            fmpq_t lc;
            fmpq_init(lc);
            fmpq_mpoly_get_term_coeff_fmpq(lc, d.get(), 0, d.ctx());
            if (fmpq_sgn(lc) > 0) {
                fmpq_mpoly_scalar_div_fmpq(d.get(), d.get(), lc, d.ctx());
                Polynomial g(d.nvars());
                yes = fmpq_mpoly_sqrt(g.get(), d.get(), d.ctx()) != 0;
            }
            fmpq_clear(lc);
        }
        touching.emplace(std::make_pair(ia, ib), yes);
        return yes;
    };
    auto dominated = [&](const Box& box, std::size_t a, std::size_t b, DifferencesOnBox& dob) {
        // needs_enclosures: constant patches, where the mean-value form is much tighter.
        if (!polynomial[std::size_t(ids[a])] || !polynomial[std::size_t(ids[b])])
            return dob(ids[a], ids[b]).range.lo > 0;
        const std::size_t ka = a - known_first, kb = b - known_first;
        unsigned char& memo = known[ka * known_count + kb];
        if (memo == not_yet) {
            const Sign d = pair_sign(a, b);
            memo = static_cast<unsigned char>(d);
            known[kb * known_count + ka] = static_cast<unsigned char>(
                d == Sign::positive ? Sign::negative : d == Sign::negative ? Sign::positive : d);
        }
        const Sign s = static_cast<Sign>(memo);
        if (s != Sign::unknown || std::max(box.width(0), box.width(1)) > opt.eps)
            return s == Sign::positive;
        return (opt.ladder && ladder_dominated(box, a, b)) || touches_from_above(a, b);
    };
    // Moves the patch of pool[k] down to the survivors' slot w < k. The slots past the
    // survivors are dead (the children go above `top`): a small patch is copied down (a
    // swap moved three), a large one swapped (its storage stays in the pool).
    auto move_patch = [&](std::size_t w, std::size_t k) {
        if (pool[k].c.size() <= 9)
            pool[w] = pool[k];
        else
            std::swap(pool[w], pool[k]);
    };
    auto move_down = [&](std::size_t w, std::size_t k) {
        move_patch(w, k);
        ids[w] = ids[k];
    };
    // Drops the fields marked dead (dead[i] for pool[first + i]) from pool[first, first +
    // count), keeping the order of the others; returns how many are left.
    auto compact = [&](std::size_t first, std::size_t count, const unsigned char* dead) {
        std::size_t w = first;
        for (std::size_t i = 0; i < count; ++i) {
            if (dead[i])
                continue;
            if (w != first + i)
                move_down(w, first + i);
            ++w;
        }
        return w - first;
    };
    // Nearly coincident sites: a box about to be split where some pair's difference is hidden
    // by the radius (splitting cannot reveal it) has those pairs decided on the ladder, at any
    // size; the fields found dominated are dropped in place. Returns the new count.
    // `c`: the fields' corners (cpool, below), or nullptr; where given, hidden_by_radius's
    // first test (a corner difference beyond the bound: not hidden) is made on them for
    // 2-variable patches (the same values), without the patches' index arithmetic.
    // `near`, where given: by position, the pairs (bit j of near[i], i < j) that pass that
    // first test on `c` (the pairwise test of four or fewer fields found them), the others
    // skipped without it.
    auto separate = [&](const Item& it, std::size_t count, const Corners* c,
                        const unsigned* near) {
        std::array<unsigned char, 4> dead{}; // (count <= 4)
        bool any = false;
        for (std::size_t i = 0; i < count; ++i)
            for (std::size_t j = i + 1; j < count; ++j) {
                const std::size_t a = it.first + i, b = it.first + j;
                if (dead[i] || dead[j])
                    continue;
                if (near) {
                    if (!((near[i] >> j) & 1u))
                        continue;
                } else if (c && pool[a].nvars == 2 && pool[b].nvars == 2 &&
                           !corners_within(c[i], c[j])) {
                    continue;
                }
                if (!hidden_by_radius(pool[a], pool[b]))
                    continue;
                const Polynomial &fa = fs.fields[std::size_t(ids[a])]->exact(),
                                 &fb = fs.fields[std::size_t(ids[b])]->exact();
                if (fa.nvars() != 2 || fb.nvars() != 2)
                    continue;
                const Sign s = ladder_sign(fa - fb, it.box, -1, opt.separation->options,
                                           *opt.separation->counts);
                if (s == Sign::positive)
                    dead[i] = any = true;
                else if (s == Sign::negative)
                    dead[j] = any = true;
            }
        return any ? compact(it.first, count, dead.data()) : count;
    };
    std::vector<const Patch*> leaf_patches;
    std::vector<int> leaf_fields;
    std::vector<double> mins; // the filter's least bounds, per field of the box
    // The corners of the patches, by pool slot, where a box's filters read only those (one
    // linear family, default mode): for the children of such a box, computed from the parent's
    // patches (split_corners) before the filters, which then drop fields without their patches
    // being split (on random point n = 800, 29% of the children's fields, and the patch of
    // each leaf of one field); the fields left are split (split_half) after them.
    std::vector<Corners> cpool(n);
    cpool.reserve(8 * n);
    std::vector<std::size_t> src; // per field of such a box: the pool slot of its patch (or of
                                  // the parent's patch it is a half of)
    std::vector<unsigned char> marks; // per field of a box: dropped
    std::vector<unsigned char> is_ref; // by position in the box: a reference (all 0 between boxes)
    // A stopped box's leaf, made afresh where it stops (analyze_leaf makes its own) and moved
    // into res.leaves: one LeafMesh for all boxes, not one made and destroyed per box.
    LeafMesh mesh;
    // The blocks of the leaves' lists that linear_leaf makes, carved from chunks (LeafArena).
    LeafArena arena;

    // The box being filtered and what the lambdas below read of it (they are made once, not
    // for every box: their closures were built anew on each).
    Item it;
    std::size_t count = 0; // its fields left
    // The box filtered on its corners: cpool[it.first + i] holds the corners of field i,
    // whose patch is pool[src[i]] (pending: the parent's patch that it is a half of), and
    // the fields dropped are compacted out of cpool, src and ids only; materialize() puts
    // the patches of the fields left in pool[it.first, it.first + count) before anything
    // reads them there.
    bool pending = false, corner_box = false;
    // src[k] for k < src_explicit is src_from + k, not stored (a box's fields before the
    // first one dropped: the parent's slots in order, or the box's own); src_at reads it.
    std::size_t src_from = 0, src_explicit = 0;
    auto src_at = [&](std::size_t k) { return k < src_explicit ? src_from + k : src[k]; };
    // Whether the box's fields are of one linear family (family_of_left, below).
    bool in_family = false;
    std::size_t family_asked = 0; // the count it was asked at (the fields only decrease)
    auto use_corners = [&]() {
        if (corner_box)
            return;
        corner_box = true;
        for (std::size_t k = 0; k < count; ++k)
            cpool[it.first + k] = corners(pool[it.first + k]);
        src_from = it.first;
        src_explicit = count;
    };
    auto materialize = [&]() {
        if (!corner_box)
            return;
        const std::size_t f = it.first;
        if (pending) {
            // (Local pointers: the stores into the patches would otherwise reload them.)
            const int axis = it.split_axis, side = it.upper ? 1 : 0;
            Patch* const P = pool.data();
            const Corners* const C = cpool.data() + f;
            const std::size_t* const S = src.data();
            const std::size_t n_left = count, n_same = std::min(src_explicit, n_left),
                              from = src_from;
            // One loop per axis and side (the kernel's branches on them out of the loop), in
            // two parts: the fields whose slots are implicit, then the others.
            auto halves = [&]<int A, int Side>() {
                for (std::size_t k = 0; k < n_same; ++k)
                    split_half(P[from + k], A, Side, C[k].rad, P[f + k]);
                for (std::size_t k = n_same; k < n_left; ++k)
                    split_half(P[S[k]], A, Side, C[k].rad, P[f + k]);
            };
            if (axis == 0)
                side ? halves.template operator()<0, 1>() : halves.template operator()<0, 0>();
            else
                side ? halves.template operator()<1, 1>() : halves.template operator()<1, 0>();
            pending = false;
            src_from = f;
            src_explicit = count;
            return;
        }
        for (std::size_t k = 0; k < count; ++k)
            if (src_at(k) != f + k)
                move_patch(f + k, src_at(k));
        src_from = f;
        src_explicit = count;
    };
    // Drops the fields marked (dead[i] for field i), keeping the order of the others.
    auto drop = [&](const unsigned char* dead) {
        if (!corner_box) {
            count = compact(it.first, count, dead);
            return;
        }
        std::size_t w = 0;
        std::size_t first_moved = count; // the first slot written (src explicit from there)
        for (std::size_t k = 0; k < count; ++k) {
            if (dead[k])
                continue;
            if (w != k) {
                if (first_moved == count)
                    first_moved = w;
                cpool[it.first + w] = cpool[it.first + k];
                src[w] = src_at(k);
                ids[it.first + w] = ids[it.first + k];
            }
            ++w;
        }
        src_explicit = std::min(src_explicit, first_moved);
        count = w;
    };
    // drop() for fields marked by bits (count <= 64), the same moves from the first one dropped
    // on (the fields before it stay where they are). (drop's loop again, not shared with it: one
    // generic body for both, called with a predicate, cost 0.26M instructions on random point
    // n = 800, about half of what this saves.)
    auto drop_bits = [&](std::uint64_t dead) {
        if (dead == 0)
            return;
        if (!corner_box) {
            std::array<unsigned char, 64> d;
            for (std::size_t k = 0; k < count; ++k)
                d[k] = (dead >> k) & 1u;
            count = compact(it.first, count, d.data());
            return;
        }
        std::size_t w = std::size_t(__builtin_ctzll(dead));
        std::size_t first_moved = count; // the first slot written (src explicit from there)
        for (std::size_t k = w + 1; k < count; ++k) {
            if ((dead >> k) & 1u)
                continue;
            if (first_moved == count)
                first_moved = w;
            cpool[it.first + w] = cpool[it.first + k];
            src[w] = src_at(k);
            ids[it.first + w] = ids[it.first + k];
            ++w;
        }
        src_explicit = std::min(src_explicit, first_moved);
        count = w;
    };
    auto family_of_left = [&](std::size_t left) {
        if (!in_family && opt.linear && left > 0 && left != family_asked) {
            family_asked = left;
            in_family = one_family(*opt.linear, &ids[it.first], left);
        }
        return in_family;
    };

    while (!stack.empty()) {
        it = stack.back();
        stack.pop_back();
        const std::size_t top = it.first + it.count; // everything above is finished work
        res.max_depth = std::max(res.max_depth, it.depth);
        const double w0 = it.box.width(0), w1 = it.box.width(1), size = std::max(w0, w1);

        // Algorithm 2: the min/max filter, compacting the survivors in place.
        count = it.count;
        pending = it.split_axis >= 0;
        corner_box = pending;
        if (src.size() < count)
            src.resize(count);
        src_from = it.from; // (pending: the parent's slots, in order)
        src_explicit = pending ? count : 0;
        known_valid = false;
        // The pairs that may be hidden by the radius (separate), where the pairwise test by
        // corners found them.
        std::array<unsigned, 4> near{};
        bool near_known = false;
        // Whether some pair of the fields left may cross (its sign unknown), where the
        // pairwise test of four or fewer fields by their corners found it (for the
        // statistics), or -1.
        int crossed_known = -1;
        // crossed_known 2: not computed yet, from the pairwise test's open pairs and drops,
        // which also give the signs of the pairs left (signs_left).
        std::array<unsigned, 4> crossed_open{};
        unsigned crossed_dropped = 0;
        std::size_t crossed_count = 0;
        // Default mode, more than 16 fields of one linear family (points, power sites: the
        // boxes near the root): instead of the min/max bounds, each field is dropped where
        // one of a few references is below it on the whole box, the affine difference signed
        // at the corners (sign_of_affine_difference, as in the pairwise test below). The
        // references are the fields least at nine points of the box, its centre, its corners
        // and the midpoints of its sides, told from the corner coefficients: within a family
        // the fields differ by affine functions, so the least at a side's midpoint or at the
        // centre is the least sum of the corners there. (A choice: it decides only which
        // pairs are tried; the corner test proves each drop, and the references stay.) Their
        // cells cross the box's boundary, between it and the sites beyond, which the min/max
        // bounds keep over about three times the area of the true cells (for a box far
        // inside one cell no better than the bounds, either). Random point n = 10^4 seed 1:
        // 1.64M -> 1.08M fields over all boxes, 4814M -> 4674M instructions, with the same
        // boxes and leaves: a field above another on a box is above it on every box inside,
        // where the pairwise tests drop it once 64 or fewer are left. (Measured: the bounds
        // as well cost more than they drop; more points, or references from 8 fields on,
        // gain nothing.)
        // Whether the box's fields are of one linear family: so if its parent's were (these
        // are some of them), else asked of the fields left, again only after a filter below
        // dropped some (a mixed box may leave one family: the pairwise test drops an l_4 site
        // beside two points).
        in_family = it.family;
        family_asked = 0;
        const bool family_box = family_of_left(count);
        const bool by_references = !o_paper && family_box && count > 16;
        if (by_references) {
            constexpr std::size_t points = 9;
            std::array<double, points> least;
            least.fill(INFINITY);
            std::array<std::size_t, points> least_at{};
            use_corners();
            const Corners* cv = &cpool[it.first];
            for (std::size_t k = 0; k < count; ++k) {
                const Corners c = cv[k];
                // c.v: the values at (lo, lo), (hi, lo), (lo, hi), (hi, hi).
                const std::array<double, points> at = {
                    (c.v[0] + c.v[1]) + (c.v[2] + c.v[3]),
                    c.v[0],
                    c.v[1],
                    c.v[2],
                    c.v[3],
                    c.v[0] + c.v[1],
                    c.v[1] + c.v[3],
                    c.v[2] + c.v[3],
                    c.v[0] + c.v[2]};
                for (std::size_t q = 0; q < points; ++q)
                    if (at[q] < least[q])
                        least[q] = at[q], least_at[q] = k;
            }
            std::array<std::size_t, points> refs{};
            std::size_t nrefs = 0;
            for (std::size_t q = 0; q < points; ++q)
                if (std::find(refs.begin(), refs.begin() + long(nrefs), least_at[q]) ==
                    refs.begin() + long(nrefs))
                    refs[nrefs++] = least_at[q];
            if (is_ref.size() < count)
                is_ref.resize(count);
            for (std::size_t r = 0; r < nrefs; ++r)
                is_ref[refs[r]] = 1;
            auto above_a_reference = [&](std::size_t i) {
                if (is_ref[i])
                    return false;
                for (std::size_t r = 0; r < nrefs; ++r)
                    if (above_on_box(cv[i], cv[refs[r]]))
                        return true;
                return false;
            };
            marks.resize(count);
            for (std::size_t k = 0; k < count; ++k)
                marks[k] = above_a_reference(k);
            for (std::size_t r = 0; r < nrefs; ++r)
                is_ref[refs[r]] = 0;
            drop(marks.data());
        } else if (count > 1 && !(family_box && !o_paper)) {
            // Default mode, one linear family: no bounds. The pairwise corner tests below
            // (more than four fields, then four or fewer) drop every field that they drop: a
            // field whose least coefficient is at least the least upper bound U is above that
            // bound's field at every corner, by more than both radii, which
            // sign_of_affine_difference proves (but within a rounding of U).
            // Both bounds in one pass; the least ones kept for the second loop.
            if (mins.size() < it.count)
                mins.resize(it.count);
            double U = INFINITY;
            std::size_t best = it.first;
            for (std::size_t k = it.first; k < top; ++k) {
                double lo, hi;
                bounds(pool[k], lo, hi);
                mins[k - it.first] = lo;
                if (hi < U)
                    U = hi, best = k;
            }
            std::size_t w = it.first;
            for (std::size_t k = it.first; k < top; ++k) {
                if (k != best && mins[k - it.first] >= U)
                    continue;
                if (w != k)
                    move_down(w, k);
                ++w;
            }
            count = w - it.first;
        }
        // Default mode, one linear family with more than four fields left: drop those that
        // another dominates on the whole box (a linear difference, signed in doubles), as
        // below without the memo. Thin parallel cells need it: five points on a line 0.02
        // apart left five fields on boxes of eps far from the line (their min/max bounds
        // overlap) and those went on to min_box: 951011 leaves (50 such points: past 300 s
        // and 16 GB).
        // The same for explicit fields of any kind on boxes of max_box or less that still
        // have five or more fields three levels down from max_box: fields that share their
        // largest terms (l_p sites on a line, whose bisectors are the lines between them)
        // overlap in their min/max bounds on every box far from the line, and went on down to
        // min_box there: 5 l_4 sites 0.1 apart on y = 0 ran past 60 s and gigabytes. Beyond 64
        // fields, first against the one of least upper bound only. (Not from max_box on:
        // random curved scenes have a few boxes of five there, which then kept more of their
        // subdivision.)
        const int stalled =
            count > 4 && size <= o_max_box
                ? it.stalled + 1
                : 0;
        const bool curved_many =
            !o_paper && stalled >= 3 &&
            std::all_of(&ids[it.first], &ids[it.first] + count, [&](int id) {
                return polynomial[std::size_t(id)] != 0;
            });
        if (curved_many && count > 64) {
            materialize();
            std::size_t best = it.first;
            double U = INFINITY;
            for (std::size_t k = it.first; k < it.first + count; ++k) {
                double lo, hi;
                bounds(pool[k], lo, hi);
                if (hi < U)
                    U = hi, best = k;
            }
            marks.resize(count);
            for (std::size_t i = 0; i < count; ++i)
                marks[i] = it.first + i != best &&
                           sign_of_difference(pool[it.first + i], pool[best]) == Sign::positive;
            drop(marks.data());
        }
        const bool family_left = family_of_left(count);
        const bool linear_many = !o_paper && count > 4 && count <= 64 && family_left;
        if ((curved_many && count > 4 && count <= 64) || linear_many) {
            // Drops each field that another is below on the whole box (above(i, j): f_i > f_j),
            // except those that `undominated` shows above none.
            auto drop_dominated = [&](unsigned char* dead, auto above, auto undominated) {
                for (std::size_t i = 0; i < count; ++i) {
                    if (undominated(i))
                        continue;
                    for (std::size_t j = 0; j < count && !dead[i]; ++j)
                        if (i != j && !dead[j] && above(i, j))
                            dead[i] = true;
                }
            };
            if (linear_many) {
                // Affine differences: each field's corners read once (sign_of_affine_difference).
                use_corners();
                const Corners* cv = &cpool[it.first];
                std::array<double, 4> least;
                least.fill(INFINITY);
                for (std::size_t i = 0; i < count; ++i) {
                    for (std::size_t q = 0; q < 4; ++q)
                        least[q] = cv[i].v[q] < least[q] ? cv[i].v[q] : least[q];
                }
                // A field whose value at some corner no other field's is below is above none
                // of them there (above_on_box compares the corners first): its tests are
                // skipped, with the same outcome. (Which fields a dropped one is tested
                // against does not depend on the order: those after it, and those before it
                // that stay.)
                auto least_at_a_corner = [&](std::size_t i) {
                    const double* v = cv[i].v;
                    return v[0] <= least[0] || v[1] <= least[1] || v[2] <= least[2] ||
                           v[3] <= least[3];
                };
                // drop_dominated with above_on_box, its corner comparisons made for all j at
                // once on the corners laid out by corner (below_all_corners): the same j
                // tested in the same order by sign_of_affine_difference, so the same drops.
                const CornerColumns cols(cv, count);
                // Each field's row of comparisons (they do not depend on the drops), with AVX2
                // all at once, four at a time.
                std::array<unsigned char, CornerColumns::max_fields> skip;
                for (std::size_t i = 0; i < count; ++i)
                    skip[i] = least_at_a_corner(i);
                std::array<std::uint64_t, CornerColumns::max_fields> rows;
#if defined(ALGVOR_CORNER_ROWS_AVX2)
                if (avx2)
                    below_all_corners_avx2(cols, cv, count, skip.data(), rows.data());
                else
#endif
                    for (std::size_t i = 0; i < count; ++i)
                        if (!skip[i])
                            rows[i] = cols.below_all_corners(cv[i]);
                std::uint64_t dead_bits = 0; // dead, as bits (count <= 64)
                for (std::size_t i = 0; i < count; ++i) {
                    if (skip[i])
                        continue;
                    // j > i are not dead yet; j = i fails the strict comparisons.
                    std::uint64_t cand = rows[i] & ~dead_bits;
                    for (; cand; cand &= cand - 1) {
                        const std::size_t j = std::size_t(__builtin_ctzll(cand));
                        if (sign_of_affine_difference(cv[i], cv[j]) == Sign::positive) {
                            dead_bits |= std::uint64_t(1) << i;
                            break;
                        }
                    }
                }
                drop_bits(dead_bits);
            } else {
                materialize();
                marks.assign(count, 0);
                drop_dominated(
                    marks.data(),
                    [&](std::size_t i, std::size_t j) {
                        return sign_of_difference(pool[it.first + i], pool[it.first + j]) ==
                               Sign::positive;
                    },
                    [](std::size_t) { return false; });
                drop(marks.data());
            }
        }
        // Default mode: drop dominated fields when few remain.
        if (!o_paper && count > 1 && count <= 4) {
            std::array<unsigned char, 4> dead{};
            // Fields of one family (Field::affine, as pair_sign asks) with 2-variable
            // polynomial patches (points, power sites): the same tests in the same order, each
            // pair's sign_of_affine_difference (pair_sign) from the corners read once per field.
            const int fam = family[std::size_t(ids[it.first])];
            bool by_corners = fam >= 0;
            // (The fields of a box made of halves are quadratic polynomials.)
            for (std::size_t i = 0; i < count && by_corners; ++i) {
                const std::size_t id = std::size_t(ids[it.first + i]);
                by_corners = family[id] == fam &&
                             (it.split_axis >= 0 ||
                              (pool[corner_box ? src_at(i) : it.first + i].nvars == 2 &&
                               polynomial[id]));
            }
            if (by_corners)
                use_corners();
            else
                materialize();
            const Corners* c4 = &cpool[it.first];
            if (by_corners) {
                const bool ladder_here =
                    opt.ladder && size <= o_eps;
                if (ladder_here)
                    materialize();
                // Every pair's sign at once, as bit masks by position: above[i] has bit j where
                // f_i - f_j is positive, open[i] where its sign is unknown (the loop below reads
                // some of them; the statistics read the survivors' pairs, which they would
                // compute alike).
                std::array<unsigned, 4> above{}, open{};
                // With `separation`: near[i] has bit j > i where the pair passes separate's
                // first test (each corner difference within hidden_factor radii), asked only
                // of the pairs of no certain sign: the fields left have no other pairs (a
                // field above another is dropped, or the other is, below).
                std::array<unsigned, 4> near_at{};
                const bool want_near = opt.separation != nullptr;
                unsigned dropped = 0;
                if (count == 2 && !ladder_here) {
                    // (Most boxes here: the loops below on their one pair, written out.)
                    const Sign d = sign_of_affine_difference(c4[0], c4[1]);
                    if (d == Sign::positive) {
                        above[0] = 2u, dropped = 1u;
                    } else if (d == Sign::negative) {
                        above[1] = 1u, dropped = 2u;
                    } else {
                        if (d == Sign::unknown)
                            open[0] = 2u, open[1] = 1u;
                        if (want_near && corners_within(c4[0], c4[1]))
                            near_at[0] = 2u;
                    }
                }
                for (std::size_t i = 0; i < count && !(count == 2 && !ladder_here); ++i)
                    for (std::size_t j = i + 1; j < count; ++j) {
                        const Sign d = sign_of_affine_difference(c4[i], c4[j]);
                        if (d == Sign::positive) {
                            above[i] |= 1u << j;
                        } else if (d == Sign::negative) {
                            above[j] |= 1u << i;
                        } else {
                            if (d == Sign::unknown)
                                open[i] |= 1u << j, open[j] |= 1u << i;
                            if (want_near && corners_within(c4[i], c4[j]))
                                near_at[i] |= 1u << j;
                        }
                    }
                // Field i is dropped where it is above a field not dropped before it (those
                // after it are not dropped yet); with the ladder, the pairs in that order, an
                // open one asked of the ladder until one drops it.
                if (!ladder_here && count > 2)
                    for (std::size_t i = 0; i < count; ++i)
                        dropped |= unsigned((above[i] & ~dropped) != 0) << i;
                for (std::size_t i = 0; i < count && ladder_here; ++i) {
                    for (std::size_t j = 0; j < count; ++j) {
                        const unsigned bit = 1u << j;
                        if (i == j || (dropped & bit))
                            continue;
                        if ((above[i] & bit) ||
                            ((open[i] & bit) &&
                             ladder_dominated(it.box, it.first + i, it.first + j))) {
                            dropped |= 1u << i;
                            break;
                        }
                    }
                }
                // (crossed_known from these when the statistics ask: leaves only.)
                crossed_known = 2;
                crossed_open = open;
                crossed_dropped = dropped;
                crossed_count = count;
                if (want_near) {
                    // near_at moved to the survivors' positions (drop keeps their order).
                    near = near_at;
                    if (dropped) {
                        std::array<std::size_t, 4> kept{};
                        std::size_t left = 0;
                        for (std::size_t i = 0; i < count; ++i)
                            if (!(dropped & (1u << i)))
                                kept[left++] = i;
                        for (std::size_t a = 0; a < left; ++a) {
                            unsigned bits = 0;
                            for (std::size_t b = a + 1; b < left; ++b)
                                bits |= ((near_at[kept[a]] >> kept[b]) & 1u) << b;
                            near[a] = bits;
                        }
                    }
                    near_known = true;
                }
                drop_bits(dropped);
            } else {
                DifferencesOnBox dob(fs, it.box);
                known.fill(not_yet);
                known_first = it.first;
                known_count = count;
                for (std::size_t i = 0; i < count; ++i)
                    for (std::size_t j = 0; j < count && !dead[i]; ++j)
                        if (i != j && !dead[j] &&
                            dominated(it.box, it.first + i, it.first + j, dob))
                            dead[i] = true;
                // The signs known, moved to the survivors' positions (the statistics below
                // read them).
                std::array<std::size_t, 4> kept{};
                std::size_t left = 0;
                for (std::size_t i = 0; i < count; ++i)
                    if (!dead[i])
                        kept[left++] = i;
                if (left < count) {
                    std::array<unsigned char, 16> moved;
                    moved.fill(not_yet);
                    for (std::size_t i = 0; i < left; ++i)
                        for (std::size_t j = 0; j < left; ++j)
                            moved[i * left + j] = known[kept[i] * count + kept[j]];
                    known = moved;
                    known_count = left;
                    drop(dead.data());
                }
                known_valid = true;
            }
        }

        // The paper stops at eps; the default mode keeps splitting boxes it cannot prove
        // simple down to min_box.
        // Boxes with three or more fields (around a vertex: local) go on down to min_box in
        // the default mode; boxes with two that fail the analysis stop at eps (a bisector
        // along a split line would otherwise be refined along its whole length).
        // A family of linear bisectors is decided exactly at eps instead, unless four or more
        // fields are left whose vertices lie apart by more than 64 min_box: two vertices
        // closer than eps (a Voronoi edge shorter than the box), which boxes down to min_box
        // separate in doubles at a fraction of the exact rung's cost (random point n = 10^4
        // seed 1: 527 such exact leaves at eps, 22% of the instructions). Vertices closer than
        // that (cocircular points, a grid perturbed by 1e-9) are not separated, or only by
        // many levels (+57% of the time of such a 60 x 60 grid): decided exactly at eps.
        const bool family_final = family_of_left(count);
        const bool linear = family_final && count > 1;
        const bool forced =
            any_forced_split &&
            opt.force_split->count({it.box.lo[0], it.box.hi[0], it.box.lo[1], it.box.hi[1]}) > 0;
        // A box of two fields at eps that the meshing forces on (its fallback star pinched a
        // cell: compute.cpp), and every box below it, goes on down to min_box like a box of
        // three: the piece of cell that crosses it is thinner than the box, not on a line.
        const bool deep = !o_paper && !linear &&
                          (it.deep || (forced && count <= 2 && size <= o_eps));
        const bool linear_at_eps =
            linear && (count <= 3 || (size <= o_eps &&
                                      vertex_spread(*opt.linear, &ids[it.first], count) <=
                                          64 * o_min_box));
        const double limit = o_paper || (count <= 2 && !deep) || linear_at_eps
                                 ? o_eps
                                 : std::min(o_eps, o_min_box > 0 ? o_min_box : o_eps);
        const bool at_eps = size <= limit;
        bool stop = count == 1 || size <= o_eps || (count <= 3 && size <= o_max_box);
        if (!o_paper && count > 3 && !at_eps)
            stop = false;
        if (forced && !at_eps)
            stop = false;
        const bool exact_forced =
            linear && any_forced_exact &&
            opt.force_exact->count({it.box.lo[0], it.box.hi[0], it.box.lo[1], it.box.hi[1]}) > 0;
        if (exact_forced)
            stop = true;
        // Two or three fields left by the pairwise test by corners: its signs are those that
        // analyze_leaf's closed form would compute again (sign_of_affine_difference of the same
        // corners), given to it (linear_leaf), which reads nothing else of the patches; only
        // where it does not prove the leaf are they split (materialize) and, where it leaves
        // the leaf to the general path, analyze_leaf asked. (Random point n = 800 seed 1: all
        // its 8712 leaves of two or three fields proved so, their patches never split.)
        if (stop && count >= 2)
            leaf_fields.assign(ids.begin() + long(it.first), ids.begin() + long(it.first + count));
        LinearLeaf closed = LinearLeaf::general;
        if (stop && count >= 2 && count <= 3 && crossed_known == 2 && !exact_forced) {
            Sign sgn[3][3];
            signs_left(crossed_open, crossed_dropped, crossed_count, sgn);
            closed = linear_leaf(it.box, leaf_fields, sgn, fs, mesh, size <= o_eps && opt.ladder,
                                 &arena);
        }
        // The patches of the fields left, read from here on (a leaf of one field reads none,
        // nor one that the closed form proved).
        if (!(stop && (count == 1 || closed == LinearLeaf::proved)))
            materialize();
        const bool paper_leaf_here = o_paper && !it.below_paper_leaf && stop;
        bool is_leaf = false;
        // A two-field box at eps whose fallback star would pinch its cells (faces.hpp) goes
        // on down to min_box, as a forced one does, instead of becoming a fallback leaf.
        const bool pinch_check =
            opt.split_pinching_stars && !o_paper && !linear && !deep && o_min_box > 0;
        bool pinched = false;
        bool single = false; // a leaf of one field: made in place in res.leaves, below
        if (stop) {
            if (count == 1) {
                single = true;
                is_leaf = true;
            } else if (closed == LinearLeaf::proved) {
                is_leaf = true; // (with no derivative patches to drop: the closed form keeps none)
            } else {
                leaf_patches.resize(count);
                for (std::size_t k = 0; k < count; ++k)
                    leaf_patches[k] = &pool[it.first + k];
                // At eps and below, a three-field vertex next to the boundary is retried on
                // the grown box (leaf.hpp); not for a linear family (its exact rung decides).
                // At the last size, before the fallback, one that doubles leave undecided is
                // redone on Arb balls (the separation ladder's counts: escalations.ball), and
                // a fourth field above the others' envelope is dropped; neither for a linear
                // family, whose exact rung decides both (the envelope test cost 24% of point
                // n = 10^4's instructions).
                if (exact_forced)
                    mesh = LeafMesh{}; // (not analysed: the exact rung below takes all fields)
                if (closed == LinearLeaf::general && !exact_forced &&
                    analyze_leaf(it.box, leaf_fields, leaf_patches, fs, mesh,
                                 size <= o_eps ? opt.ladder : nullptr,
                                 !o_paper && size <= o_eps && !linear,
                                 !o_paper && at_eps && !linear ? opt.separation : nullptr)) {
                    is_leaf = true;
                    if (opt.mesh_tol > 0)
                        drop_unread_derivatives(mesh, opt.mesh_tol);
                } else if (linear && (at_eps || exact_forced ||
                                      bisector_on_boundary(*opt.linear, it.box, leaf_fields) ||
                                      linear_gradient_hidden(it.box, leaf_patches))) {
                    // The exact rung: the fields left by the analysis (dominated ones dropped
                    // in doubles, which is certain), or all of them.
                    LeafFields f = mesh.fields.empty() ? leaf_fields : mesh.fields;
                    mesh = LeafMesh{};
                    mesh.box = it.box;
                    mesh.fields = std::move(f);
                    mesh.exact = true;
                    ++res.exact_leaves;
                    is_leaf = true;
                } else if (at_eps && pinch_check && count == 2 && size > o_min_box &&
                           (two_field_star_pinches(it.box, *fs.fields[std::size_t(ids[it.first])],
                                                   *fs.fields[std::size_t(ids[it.first + 1])],
                                                   pool[it.first], pool[it.first + 1]) ||
                            (polynomial[std::size_t(ids[it.first])] &&
                             polynomial[std::size_t(ids[it.first + 1])] &&
                             two_field_star_hides_cell(pool[it.first], pool[it.first + 1])))) {
                    pinched = true; // split on, as if forced (below: `deep`); or an island
                                    // cell may hide in the box (two_field_star_hides_cell)
                } else if (at_eps && !o_paper && !linear && count >= 4 &&
                           opt.vertex_min_box > 0 && size > opt.vertex_min_box &&
                           separated_deeper(fs, it.box, it.depth, opt, leaf_fields, res)) {
                    covered += fraction(it.box);
                    continue; // its boxes are leaves already
                } else if (at_eps) {
                    mesh = LeafMesh{};
                    mesh.box = it.box;
                    mesh.fields = leaf_fields;
                    mesh.fallback = true;
                    ++res.fallback_leaves;
                    is_leaf = true;
                }
            }
        }
        // (In paper mode only below the paper's leaves, which its statistics count as they are.)
        if (!is_leaf && opt.separation && count > 1 && count <= 4 && !it.separated &&
            (!o_paper || it.below_paper_leaf)) {
            // (near_known: no pair passes separate's first test, nothing to do.)
            const bool none_near =
                near_known && (near[0] | near[1] | near[2] | near[3]) == 0;
            const std::size_t left =
                none_near ? count
                          : separate(it, count, corner_box ? &cpool[it.first] : nullptr,
                                     near_known ? near.data() : nullptr);
            if (left < count) { // the same box again, with fewer fields
                Item again = it;
                again.count = left;
                again.separated = true;
                again.split_axis = -1; // (its patches are in place)
                stack.push_back(again);
                continue;
            }
        }
        // Statistics: the paper's leaves in paper mode (boxes below them are its meshing's
        // refinement), the actual leaves otherwise, with the fields left after the analysis.
        if (paper_leaf_here || (!o_paper && is_leaf)) {
            ++res.leaf_count;
            if ((o_paper || single ? count : mesh.fields.size()) >= 2)
                ++res.graph_boxes;
            // Bisector boxes: some difference of two active fields may vanish in the box (the
            // boxes that the paper's Algorithm 3 meshes; its Table 1 may count these).
            if (crossed_known == 2) {
                crossed_known = 0;
                for (std::size_t i = 0; i < crossed_count; ++i)
                    if (!(crossed_dropped & (1u << i)) && (crossed_open[i] & ~crossed_dropped))
                        crossed_known = 1;
            }
            bool crossed = crossed_known == 1;
            const bool memo = known_valid && known_count == count;
            for (std::size_t i = 0; i < count && !crossed && crossed_known < 0; ++i)
                for (std::size_t j = i + 1; j < count && !crossed; ++j) {
                    const unsigned char k = memo ? known[i * count + j] : not_yet;
                    crossed = (k == not_yet ? pair_sign(it.first + i, it.first + j)
                                            : static_cast<Sign>(k)) == Sign::unknown;
                }
            if (crossed)
                ++res.bisector_boxes;
        }
        if (is_leaf) {
            room_for_a_leaf(res.leaves, covered);
            covered += fraction(it.box);
            if (single) {
                LeafMesh& one = res.leaves.emplace_back();
                one.box = it.box;
                one.fields.assign(1, ids[it.first]);
            } else {
                res.leaves.push_back(std::move(mesh));
            }
            continue;
        }

        // Split at the midpoint of the longest side; hi is processed first so that lo's
        // patches below it stay intact until lo is popped.
        const int axis = w0 >= w1 ? 0 : 1;
        const double mid = 0.5 * (it.box.lo[std::size_t(axis)] + it.box.hi[std::size_t(axis)]);
        // The children made in place on the stack (lo below hi).
        stack.push_back(it);
        stack.push_back(it);
        Item& lo = stack[stack.size() - 2];
        Item& hi = stack.back();
        lo.separated = hi.separated = false;
        lo.box.hi[std::size_t(axis)] = mid;
        hi.box.lo[std::size_t(axis)] = mid;
        lo.depth = hi.depth = it.depth + 1;
        lo.count = hi.count = count;
        lo.first = top;
        hi.first = top + count;
        lo.below_paper_leaf = hi.below_paper_leaf = it.below_paper_leaf || paper_leaf_here;
        lo.deep = hi.deep = deep || pinched;
        lo.stalled = hi.stalled = stalled;
        lo.family = hi.family = family_final;
        if (pool.size() < top + 2 * count) {
            pool.resize(top + 2 * count);
            ids.resize(top + 2 * count);
            cpool.resize(top + 2 * count);
        }
        // Children filtered on their corners (default mode, one linear family): only their
        // corners now, the halves of the fields that they keep when they are taken. (The
        // fields of a box made so are quadratic: some of its parent's.)
        bool halves = !o_paper && family_final;
        for (std::size_t k = 0; k < count && halves && it.split_axis < 0; ++k)
            halves = quadratic[std::size_t(ids[it.first + k])] != 0;
        lo.split_axis = hi.split_axis = halves ? axis : -1;
        lo.from = hi.from = it.first;
        lo.upper = false;
        hi.upper = true;
        if (halves) {
            // One loop per axis (split_corners' branch on it out of the loop).
            const Patch* const P = pool.data() + it.first;
            Corners* const L = cpool.data() + lo.first;
            Corners* const H = cpool.data() + hi.first;
            int* const I = ids.data();
            const std::size_t f = it.first, fl = lo.first, fh = hi.first;
            auto corners_of_halves = [&]<int A>() {
                for (std::size_t k = 0; k < count; ++k) {
                    split_corners(P[k], A, L[k], H[k]);
                    I[fl + k] = I[fh + k] = I[f + k];
                }
            };
            if (axis == 0)
                corners_of_halves.template operator()<0>();
            else
                corners_of_halves.template operator()<1>();
        }
        for (std::size_t k = 0; k < count && !halves; ++k) {
            const Field& f = *fs.fields[std::size_t(ids[it.first + k])];
            if (split_patch[std::size_t(ids[it.first + k])]) {
                split(pool[it.first + k], axis, pool[lo.first + k], pool[hi.first + k]);
            } else { // a constant enclosure does not narrow by splitting, and a fresh patch
                     // (l_p: closed form) is as cheap and its radius the box's own: recompute
                f.on_box_into(lo.box, pool[lo.first + k]);
                f.on_box_into(hi.box, pool[hi.first + k]);
            }
            ids[lo.first + k] = ids[hi.first + k] = ids[it.first + k];
        }
        if (!(o_paper && lo.below_paper_leaf))
            res.boxes += 2;
    }
    return res;
}
} // namespace

SubdivisionResult subdivide(const FieldSet& fs, const Box& domain, const SubdivisionOptions& opt) {
    return subdivide_from(fs, domain, opt, fs.participants);
}

} // namespace algvor

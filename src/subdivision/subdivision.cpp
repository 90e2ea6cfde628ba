#include "src/subdivision/subdivision.hpp"

#include <algorithm>

namespace algvor {

namespace {

struct Item {
    Box box;
    int depth = 0;
    std::size_t first = 0; ///< the item's patches are pool[first, first + count)
    std::size_t count = 0;
    bool below_paper_leaf = false; ///< paper mode: refinement inside a paper leaf
};

} // namespace

SubdivisionResult subdivide(const FieldSet& fs, const Box& domain, const SubdivisionOptions& opt) {
    SubdivisionResult res;
    std::vector<Patch> pool;
    std::vector<int> ids;
    const std::size_t n = fs.participants.size();
    pool.resize(n);
    ids.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        ids[k] = fs.participants[k];
        pool[k] = fs.fields[std::size_t(ids[k])]->on_box(domain);
    }
    std::vector<Item> stack;
    stack.push_back({domain, 0, 0, n, false});
    res.boxes = 1;
    // f_a - f_b > 0 on the box: in doubles, then, at eps and below (above, splitting is the
    // cheaper cure: measured, the ladder on every box doubled the time of l_8 scenes) and where
    // only the radius stops them, on the ladder.
    auto dominated = [&](const Box& box, std::size_t a, std::size_t b) {
        const Sign s = sign_of_difference(pool[a], pool[b]);
        if (s != Sign::unknown || !opt.ladder || std::max(box.width(0), box.width(1)) > opt.eps)
            return s == Sign::positive;
        const Polynomial &fa = fs.fields[std::size_t(ids[a])]->exact(),
                         &fb = fs.fields[std::size_t(ids[b])]->exact();
        if (fa.nvars() != 2 || fb.nvars() != 2 ||
            !precision_may_decide_difference(pool[a], pool[b]))
            return false; // implicit fields have no polynomial in x, y to recompute from
        return ladder_sign(fa - fb, box, -1, opt.ladder->options, *opt.ladder->counts) ==
               Sign::positive;
    };
    std::vector<const Patch*> leaf_patches;
    std::vector<int> leaf_fields;

    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        const std::size_t top = it.first + it.count; // everything above is finished work
        res.max_depth = std::max(res.max_depth, it.depth);

        // Algorithm 2: the min/max filter, compacting the survivors in place.
        std::size_t count = it.count;
        if (count > 1) {
            double U = INFINITY;
            std::size_t best = it.first;
            for (std::size_t k = it.first; k < top; ++k) {
                const double m = max_bound(pool[k]);
                if (m < U)
                    U = m, best = k;
            }
            std::size_t w = it.first;
            for (std::size_t k = it.first; k < top; ++k) {
                if (k != best && min_bound(pool[k]) >= U)
                    continue;
                if (w != k) {
                    std::swap(pool[w], pool[k]);
                    ids[w] = ids[k];
                }
                ++w;
            }
            count = w - it.first;
        }
        // Default mode: drop dominated fields when few remain.
        if (!opt.paper && count > 1 && count <= 4) {
            std::vector<bool> dead(count, false);
            for (std::size_t i = 0; i < count; ++i)
                for (std::size_t j = 0; j < count && !dead[i]; ++j)
                    if (i != j && !dead[j] && dominated(it.box, it.first + i, it.first + j))
                        dead[i] = true;
            std::size_t w = it.first;
            for (std::size_t i = 0; i < count; ++i) {
                if (dead[i])
                    continue;
                if (w != it.first + i) {
                    std::swap(pool[w], pool[it.first + i]);
                    ids[w] = ids[it.first + i];
                }
                ++w;
            }
            count = w - it.first;
        }

        const double size = std::max(it.box.width(0), it.box.width(1));
        // The paper stops at eps; the default mode keeps splitting boxes it cannot prove
        // simple down to min_box.
        // Boxes with three or more fields (around a vertex: local) go on down to min_box in
        // the default mode; boxes with two that fail the analysis stop at eps (a bisector
        // along a split line would otherwise be refined along its whole length).
        // A family of linear bisectors is decided exactly at eps instead.
        const bool linear =
            opt.linear && count > 1 && one_family(*opt.linear, &ids[it.first], count);
        const double limit = opt.paper || count <= 2 || linear
                                 ? opt.eps
                                 : std::min(opt.eps, opt.min_box > 0 ? opt.min_box : opt.eps);
        const bool at_eps = size <= limit;
        const bool forced =
            opt.force_split &&
            opt.force_split->count({it.box.lo[0], it.box.hi[0], it.box.lo[1], it.box.hi[1]}) > 0;
        bool stop = count == 1 || size <= opt.eps || (count <= 3 && size <= opt.max_box);
        if (!opt.paper && count > 3 && !at_eps)
            stop = false;
        if (forced && !at_eps)
            stop = false;
        const bool exact_forced =
            linear && opt.force_exact &&
            opt.force_exact->count({it.box.lo[0], it.box.hi[0], it.box.lo[1], it.box.hi[1]}) > 0;
        if (exact_forced)
            stop = true;
        const bool paper_leaf_here = opt.paper && !it.below_paper_leaf && stop;
        bool is_leaf = false;
        LeafMesh mesh;
        if (stop) {
            leaf_fields.assign(ids.begin() + long(it.first), ids.begin() + long(it.first + count));
            if (count == 1) {
                mesh.box = it.box;
                mesh.fields = leaf_fields;
                is_leaf = true;
            } else {
                leaf_patches.clear();
                for (std::size_t k = 0; k < count; ++k)
                    leaf_patches.push_back(&pool[it.first + k]);
                if (!exact_forced && analyze_leaf(it.box, leaf_fields, leaf_patches, mesh,
                                                  size <= opt.eps ? opt.ladder : nullptr)) {
                    is_leaf = true;
                } else if (linear && (at_eps || exact_forced ||
                                      bisector_on_boundary(*opt.linear, it.box, leaf_fields))) {
                    // The exact rung: the fields left by the analysis (dominated ones dropped
                    // in doubles, which is certain), or all of them.
                    std::vector<int> f = mesh.fields.empty() ? leaf_fields : mesh.fields;
                    mesh = LeafMesh{};
                    mesh.box = it.box;
                    mesh.fields = std::move(f);
                    mesh.exact = true;
                    ++res.exact_leaves;
                    is_leaf = true;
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
        // Statistics: the paper's leaves in paper mode (boxes below them are its meshing's
        // refinement), the actual leaves otherwise, with the fields left after the analysis.
        if (paper_leaf_here || (!opt.paper && is_leaf)) {
            ++res.leaf_count;
            if ((opt.paper ? count : mesh.fields.size()) >= 2)
                ++res.graph_boxes;
            // Bisector boxes: some difference of two active fields may vanish in the box (the
            // boxes that the paper's Algorithm 3 meshes; its Table 1 may count these).
            bool crossed = false;
            for (std::size_t i = 0; i < count && !crossed; ++i)
                for (std::size_t j = i + 1; j < count && !crossed; ++j)
                    crossed =
                        sign_of_difference(pool[it.first + i], pool[it.first + j]) == Sign::unknown;
            if (crossed)
                ++res.bisector_boxes;
        }
        if (is_leaf) {
            res.leaves.push_back(std::move(mesh));
            continue;
        }

        // Split at the midpoint of the longest side; hi is processed first so that lo's
        // patches below it stay intact until lo is popped.
        const int axis = it.box.width(0) >= it.box.width(1) ? 0 : 1;
        const double mid = 0.5 * (it.box.lo[std::size_t(axis)] + it.box.hi[std::size_t(axis)]);
        Item lo = it, hi = it;
        lo.box.hi[std::size_t(axis)] = mid;
        hi.box.lo[std::size_t(axis)] = mid;
        lo.depth = hi.depth = it.depth + 1;
        lo.count = hi.count = count;
        lo.first = top;
        hi.first = top + count;
        lo.below_paper_leaf = hi.below_paper_leaf = it.below_paper_leaf || paper_leaf_here;
        if (pool.size() < top + 2 * count) {
            pool.resize(top + 2 * count);
            ids.resize(top + 2 * count);
        }
        for (std::size_t k = 0; k < count; ++k) {
            split(pool[it.first + k], axis, pool[lo.first + k], pool[hi.first + k]);
            ids[lo.first + k] = ids[hi.first + k] = ids[it.first + k];
        }
        if (!(opt.paper && lo.below_paper_leaf))
            res.boxes += 2;
        stack.push_back(lo);
        stack.push_back(hi);
    }
    return res;
}

} // namespace algvor

#include "src/mesh/segments.hpp"

#include "src/fields/difference.hpp"

#include "algebra/numeric/rounding.hpp"
#include "algebra/numeric/interval_ops.hpp"
#include "algebra/roots/isolate.hpp"
#include "certify/ladder/line_roots.hpp"

#include <flint/fmpq_mpoly.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <map>
#include <stdexcept>
#include <utility>

namespace algvor {

namespace {

// The sides of the leaves on the lines of one axis, grouped by line (group_sides).
struct LineGroups {
    /// Per group (line) its first record and, after the last group, the end; the group's
    /// records are its low sides (leaves below or left of the line), then its high sides.
    std::vector<std::uint32_t> first;
    std::vector<std::uint32_t> lows; ///< per group the number of its low sides
    std::vector<std::uint32_t> leaf; ///< the records: leaf indices
};

// The line x = c (axis 0) or y = c as a key: the double's bits, -0 as +0 (one line).
std::uint64_t line_key(double c) {
    std::uint64_t u;
    std::memcpy(&u, &c, sizeof u);
    return u << 1 == 0 ? 0 : u;
}

// The leaves' sides on the lines of axis `fixed`: the right (top) side of each leaf, its low
// side there, on the line of box.hi[fixed], the left (bottom) one on box.lo[fixed]. Grouped
// by line in a hash table of the lines (a few hundred on random point n = 800, against 27218
// sides), then placed by a counting sort in this order: the low sides first, then the high
// sides, each in the reverse of the leaves' order, which on each line is the order by lo
// along it but for a few runs (build_segments sorts those): two leaves on one side of a line
// are told apart by a split in the other axis, and the depth-first subdivision pops the high
// child first (subdivision.cpp pushes the low one first). The groups come in the order their
// lines are first met, which does not matter: only the order along each line does. (A stable
// radix sort of the 16-byte records by the lines' bits, 3 passes of 11-bit digits, took 4.0M
// of build_segments' 11.5M instructions on random point n = 800; before it a comparison sort
// 12M.)
void group_sides(const std::vector<LeafMesh>& leaves, std::size_t fixed, LineGroups& out,
                 std::vector<std::uint32_t>& gid) {
    const std::size_t n = leaves.size();
    out.first.clear();
    out.lows.clear();
    // Open addressing, linear probing; at most half full.
    std::size_t bits = 10;
    std::vector<std::uint64_t> keys(std::size_t(1) << bits);
    std::vector<std::int32_t> slot(std::size_t(1) << bits, -1);
    std::vector<std::uint64_t> group_key;
    std::vector<std::uint32_t>& count = out.first; // per group its records, then its first
    auto place = [&](std::uint64_t k, std::int32_t g) {
        std::size_t h = std::size_t((k * 0x9E3779B97F4A7C15ull) >> (64 - bits));
        const std::size_t mask = (std::size_t(1) << bits) - 1;
        while (slot[h] >= 0)
            h = (h + 1) & mask;
        keys[h] = k;
        slot[h] = g;
    };
    auto group = [&](std::uint64_t k) -> std::uint32_t {
        const std::size_t mask = (std::size_t(1) << bits) - 1;
        std::size_t h = std::size_t((k * 0x9E3779B97F4A7C15ull) >> (64 - bits));
        for (;; h = (h + 1) & mask) {
            const std::int32_t g = slot[h];
            if (g < 0)
                break;
            if (keys[h] == k)
                return std::uint32_t(g);
        }
        // A new line.
        const std::size_t g = group_key.size();
        if (g >= std::size_t(INT32_MAX))
            throw std::length_error("build_segments: too many lines");
        group_key.push_back(k);
        count.push_back(0);
        out.lows.push_back(0);
        if (2 * group_key.size() > slot.size()) { // grow, and place all again
            ++bits;
            keys.assign(std::size_t(1) << bits, 0);
            slot.assign(std::size_t(1) << bits, -1);
            for (std::size_t j = 0; j < group_key.size(); ++j)
                place(group_key[j], std::int32_t(j));
        } else {
            keys[h] = k;
            slot[h] = std::int32_t(g);
        }
        return std::uint32_t(g);
    };
    // Record p < n: the low side of leaf n - 1 - p; p >= n: the high side of leaf 2n - 1 - p.
    gid.resize(2 * n);
    std::uint64_t last_key = 0;
    std::uint32_t last = UINT32_MAX; // the group of last_key (consecutive leaves share lines)
    for (std::size_t p = 0; p < 2 * n; ++p) {
        const Box& b = leaves[p < n ? n - 1 - p : 2 * n - 1 - p].box;
        const std::uint64_t k = line_key(p < n ? b.hi[fixed] : b.lo[fixed]);
        if (k != last_key || last == UINT32_MAX) {
            last_key = k;
            last = group(k);
        }
        gid[p] = last;
        ++count[last];
        out.lows[last] += p < n;
    }
    // Counts to first records (and the end after the last group).
    std::uint32_t sum = 0;
    for (std::uint32_t& c : count)
        sum += std::exchange(c, sum);
    count.push_back(sum);
    out.leaf.resize(2 * n);
    {
        std::vector<std::uint32_t> next(count.begin(), count.end() - 1);
        for (std::size_t p = 0; p < 2 * n; ++p)
            out.leaf[next[gid[p]]++] = std::uint32_t(p < n ? n - 1 - p : 2 * n - 1 - p);
    }
}

} // namespace

Segment SegmentStore::operator[](std::size_t i) const {
    Segment s;
    get(i, s);
    return s;
}

void SegmentStore::get(std::size_t i, Segment& s) const {
    const Rec& r = rec(i);
    const std::array<double, 3> g = geometry(r);
    s.c = g[0];
    s.lo = g[1];
    s.hi = g[2];
    s.leaf_lo = r.leaf_lo;
    s.leaf_hi = r.leaf_hi;
    s.fixed_axis = r.fixed_axis;
    s.certified = (r.flags & certified_bit) != 0;
    s.on_ladder = (r.flags & ladder_bit) != 0;
    if (r.flags & tie_bit) {
        const std::array<int, 4>& t = ties_.at(std::uint32_t(i));
        s.tie = {t[0], t[1]};
        s.tie2 = {t[2], t[3]};
    } else {
        s.tie = s.tie2 = {-1, -1};
    }
    if (r.ncuts == 0) {
        s.cuts.clear();
        s.pairs.clear();
        s.labels.clear();
        if (r.env >= 0)
            s.labels.push_back(r.env);
        return;
    }
    const std::size_t m = std::size_t(r.env), f = first_[m], n = r.ncuts;
    s.cuts.assign(cuts_.data() + f, cuts_.data() + f + n);
    s.pairs.assign(pairs_.data() + f, pairs_.data() + f + n);
    s.labels.assign(labels_.data() + f + m, labels_.data() + f + m + n + 1);
}

void SegmentStore::set(std::size_t i, const Segment& s) {
    store_envelope(i, s);
}

void SegmentStore::set_single(std::size_t i, int site) {
    Rec& r = rec(i);
    if (r.flags != certified_bit) [[unlikely]] // (as push_back made it: most segments)
        set_flags(r, certified_bit);
    if (!ties_.empty())
        ties_.erase(std::uint32_t(i));
    r.ncuts = 0;
    r.env = site;
}

void SegmentStore::set_cut(std::size_t i, int a, double cut, int b) {
    Rec& r = rec(i);
    if (r.flags != certified_bit) [[unlikely]] // (as push_back made it: most segments)
        set_flags(r, certified_bit);
    if (!ties_.empty())
        ties_.erase(std::uint32_t(i));
    const std::array<int, 2> pair{std::min(a, b), std::max(a, b)};
    if (r.ncuts == 1) { // in place
        const std::size_t m = std::size_t(r.env), f = first_[m];
        cuts_[f] = cut;
        pairs_[f] = pair;
        labels_[f + m] = a;
        labels_[f + m + 1] = b;
        return;
    }
    const std::size_t m = first_.size();
    if (m > std::size_t(INT32_MAX) || cuts_.size() + 1 > UINT32_MAX)
        throw std::length_error("SegmentStore: too many cuts");
    first_.push_back(std::uint32_t(cuts_.size()));
    cuts_.push_back(cut);
    pairs_.push_back(pair);
    labels_.push_back(a);
    labels_.push_back(b);
    r.ncuts = 1;
    r.env = std::int32_t(m);
}

void SegmentStore::store_envelope(std::size_t i, const Segment& s) {
    Rec& r = rec(i);
    const std::size_t n = s.cuts.size();
    if (s.pairs.size() != n || (s.labels.size() != n + 1 && !(n == 0 && s.labels.empty())))
        throw std::logic_error("SegmentStore: labels, cuts and pairs do not match");
    if (n > UINT16_MAX)
        throw std::length_error("SegmentStore: too many cuts on a segment");
    set_flags(r, std::uint8_t((s.certified ? certified_bit : 0) | (s.on_ladder ? ladder_bit : 0) |
                              (s.tie[0] >= 0 ? tie_bit : 0)));
    if (s.tie[0] >= 0)
        ties_[std::uint32_t(i)] = {s.tie[0], s.tie[1], s.tie2[0], s.tie2[1]};
    else if (!ties_.empty())
        ties_.erase(std::uint32_t(i));
    if (n == 0) {
        r.ncuts = 0;
        r.env = s.labels.empty() ? -1 : s.labels[0];
        return;
    }
    std::size_t m;
    if (r.ncuts == n) { // the same shape again (tie_view): in place
        m = std::size_t(r.env);
        const std::size_t f = first_[m];
        std::copy(s.cuts.begin(), s.cuts.end(), cuts_.begin() + long(f));
        std::copy(s.pairs.begin(), s.pairs.end(), pairs_.begin() + long(f));
        std::copy(s.labels.begin(), s.labels.end(), labels_.begin() + long(f + m));
    } else {
        m = first_.size();
        if (m > std::size_t(INT32_MAX) || cuts_.size() + n > UINT32_MAX)
            throw std::length_error("SegmentStore: too many cuts");
        first_.push_back(std::uint32_t(cuts_.size()));
        cuts_.insert(cuts_.end(), s.cuts.begin(), s.cuts.end());
        pairs_.insert(pairs_.end(), s.pairs.begin(), s.pairs.end());
        labels_.insert(labels_.end(), s.labels.begin(), s.labels.end());
    }
    r.ncuts = std::uint16_t(n);
    r.env = std::int32_t(m);
}

SegmentMap build_segments(const std::vector<LeafMesh>& leaves) {
    SegmentMap out;
    out.segments = SegmentStore(&leaves);
    LineGroups groups;
    std::vector<std::uint32_t> gid; // group_sides' scratch
    std::vector<std::uint32_t>& range = out.sides.range_;
    range.assign(8 * leaves.size(), 0); // every side empty
    for (int axis = 0; axis < 2; ++axis) {
        // Sides on the lines x = c (axis 0: the leaves' left and right sides) or y = c.
        const std::size_t fixed = std::size_t(axis), free = std::size_t(1 - axis);
        group_sides(leaves, fixed, groups, gid);
        std::vector<std::uint32_t>& rec = groups.leaf;
        // The ends of a side along its line: the leaf box's bounds in the free axis.
        auto hi_of = [&](std::uint32_t li) { return leaves[li].box.hi[free]; };
        auto lo_of = [&](std::uint32_t li) { return leaves[li].box.lo[free]; };
        // (The segment's c, lo and hi are those that its leaves' boxes give: SegmentStore.)
        // Each new segment extends the ranges of its leaves' sides (SideLists): the sides of
        // the low leaf on a segment's line are its right (axis 0) or top (axis 1) side; of the
        // high leaf, its left or bottom side.
        const std::size_t low_side = axis == 0 ? right : top, high_side = axis == 0 ? left : bottom;
        auto extend = [&](int leaf, std::size_t side, std::uint32_t id) {
            std::uint32_t* r = range.data() + 8 * std::size_t(leaf) + 2 * side;
            if (r[1] != id) // the side's first segment
                r[0] = id;
            r[1] = id + 1;
        };
        auto emit = [&](int low_leaf, int high_leaf) {
            const std::size_t id = out.segments.size();
            if (id >= std::size_t(INT32_MAX))
                throw std::length_error("build_segments: too many segments");
            out.segments.push_back(low_leaf, high_leaf, axis);
            if (low_leaf >= 0)
                extend(low_leaf, low_side, std::uint32_t(id));
            if (high_leaf >= 0)
                extend(high_leaf, high_side, std::uint32_t(id));
        };
        for (std::size_t line = 0; line + 1 < groups.first.size(); ++line) {
            const std::size_t g = groups.first[line], e = groups.first[line + 1],
                              m = g + groups.lows[line];
            // Each side's run by lo: a run that is not sorted (group_sides) is sorted.
            auto by_lo = [&](std::uint32_t a, std::uint32_t b) {
                return leaves[a].box.lo[free] < leaves[b].box.lo[free];
            };
            for (const auto& [from, to] : {std::pair{g, m}, std::pair{m, e}})
                if (!std::is_sorted(rec.begin() + long(from), rec.begin() + long(to), by_lo))
                    std::sort(rec.begin() + long(from), rec.begin() + long(to), by_lo);
            // [g, m): leaves below/left of the line; [m, e): above/right, each sorted by lo and
            // pairwise disjoint. Inside the domain both cover the same stretch of the line (a
            // point just left of it and one just right lie in leaves that end and start there);
            // on the domain's boundary only one list is there.
            if (m == g || m == e) {
                for (std::size_t k = g; k < e; ++k)
                    emit(m == e ? int(rec[k]) : -1, m == e ? -1 : int(rec[k]));
            } else {
                std::size_t a = g, b = m;
                while (a < m && b < e) {
                    const double ha = hi_of(rec[a]), hb = hi_of(rec[b]);
                    const double lo = std::max(lo_of(rec[a]), lo_of(rec[b])), hi = std::min(ha, hb);
                    if (lo < hi)
                        emit(int(rec[a]), int(rec[b]));
                    if (ha < hb)
                        ++a;
                    else if (hb < ha)
                        ++b;
                    else
                        ++a, ++b;
                }
            }
        }
    }
    return out;
}

namespace {

using Sites = SmallVector<int, 8>;

Sites sorted(const LeafFields& a) {
    Sites r;
    r.assign(a.data(), a.data() + a.size());
    std::sort(r.begin(), r.end());
    return r;
}

Sites intersect_sorted(const LeafFields& a, const LeafFields& b) {
    Sites r;
    if (a.size() * b.size() <= 64) { // the usual few fields: no sorting of both lists
        for (int x : a)
            if (std::find(b.begin(), b.end(), x) != b.end()) {
                r.push_back(x); // into its place (std::sort's setup cost more for these few)
                for (std::size_t i = r.size() - 1; i > 0 && r[i - 1] > r[i]; --i)
                    std::swap(r[i - 1], r[i]);
            }
        return r;
    }
    const Sites sa = sorted(a), sb = sorted(b);
    std::set_intersection(sa.begin(), sa.end(), sb.begin(), sb.end(), std::back_inserter(r));
    return r;
}

struct Root {
    double lo, hi; // unit parameter
    int a, b;      // indices into the field list
    bool cluster;
};

// The envelope again where the doubles could not certify it, for explicit fields: each pair's
// exact difference on the segment's line, its roots isolated on balls at rising precision
// (certify/ladder/line_roots.hpp), the argmin between consecutive roots by exact values at a
// rational point. On success fills `roots` and `gap_label` (as the double pass does) and
// returns true; otherwise (an implicit field, a bisector along the line, a root of even
// multiplicity, roots of two pairs that the enclosures do not separate, a tie, a change of
// cell exactly at an end) leaves them.
bool envelope_on_ladder(const Segment& s, const Sites& f, const FieldSet& fs,
                        const LeafLadder& ladder, SmallVector<Root, 8>& roots,
                        SmallVector<std::size_t, 8>& gap_label) {
    const Rational c = Rational::from_double(s.c);
    std::vector<Polynomial> line;
    line.reserve(f.size());
    for (int site : f) {
        const Polynomial& p = fs.fields[std::size_t(site)]->exact();
        if (p.nvars() != 2)
            return false;
        line.push_back(restrict_to_line(p, s.fixed_axis, c));
    }
    SmallVector<Root, 8> r;
    for (std::size_t i = 0; i < f.size(); ++i)
        for (std::size_t j = i + 1; j < f.size(); ++j) {
            const Polynomial q = line[i] - line[j];
            if (q.is_zero())
                return false;
            const LineRoots lr = ladder_roots(q, s.lo, s.hi, ladder.options, *ladder.counts);
            if (!lr.decided)
                return false;
            for (const LineRoot& e : lr.roots)
                r.push_back({e.lo, e.hi, int(i), int(j), false});
        }
    std::sort(r.begin(), r.end(), [](const Root& x, const Root& y) { return x.lo < y.lo; });
    for (std::size_t k = 1; k < r.size(); ++k)
        if (!(r[k - 1].hi < r[k].lo))
            return false;
    // The argmin at u, or -1 for a tie between minimal fields.
    auto argmin_at = [&](const Rational& u) {
        std::size_t best = 0;
        bool tie = false;
        Rational vbest = line[0].evaluate(&u);
        for (std::size_t i = 1; i < f.size(); ++i) {
            const Rational v = line[i].evaluate(&u);
            if (v < vbest)
                best = i, vbest = v, tie = false;
            else if (v == vbest)
                tie = true;
        }
        return tie ? -1 : long(best);
    };
    // Two minimal fields at an end: the cells change exactly at the segment's end (a corner
    // of a leaf), which no cut can say: left to the caller, as the doubles leave it.
    const Rational lo = Rational::from_double(s.lo), hi = Rational::from_double(s.hi),
                   len = hi - lo;
    if (argmin_at(lo) < 0 || argmin_at(hi) < 0)
        return false;
    SmallVector<std::size_t, 8> labels;
    for (std::size_t g = 0; g <= r.size(); ++g) {
        const double a = g == 0 ? 0.0 : r[g - 1].hi, b = g == r.size() ? 1.0 : r[g].lo;
        const long best = argmin_at(lo + (Rational::from_double(a) + Rational::from_double(b)) /
                                             Rational(2) * len);
        if (best < 0)
            return false;
        labels.push_back(std::size_t(best));
    }
    roots = r;
    gap_label = labels;
    return true;
}

} // namespace

namespace {

// `polynomial` below: per site, Field::polynomial_patches (made once for all segments: the
// virtual calls for every field of both leaves of each segment took 1.3M of the 343M
// instructions of random point n = 800).
void envelope_of(Segment& s, const Sites& f, const std::vector<LeafMesh>& leaves,
                 const FieldSet& fs, const std::vector<char>& polynomial,
                 const LeafLadder* ladder);

// Per leaf, whether a segment on its sides may have a tie across it (tie_across is {-1, -1}
// where neither of its leaves may): a field of the leaf is implicit, or the leaf told a pair
// apart off a tied side (LeafMesh::side_tie: explicit fields, whose leaves drop the larger
// field there too). Most leaves are neither, and their segments are done before any sorting
// (made once per leaf: per segment, the loops over both leaves' fields took 1.7M of the 249M
// instructions of random point n = 800).
std::vector<char> tie_candidates(const std::vector<LeafMesh>& leaves,
                                 const std::vector<char>& polynomial) {
    std::vector<char> may(leaves.size());
    for (std::size_t li = 0; li < leaves.size(); ++li) {
        bool candidate = leaves[li].side_tie[0] >= 0;
        for (const int site : leaves[li].fields)
            candidate = candidate || !polynomial[std::size_t(site)];
        may[li] = candidate;
    }
    return may;
}

bool tie_candidate(int leaf_lo, int leaf_hi, const std::vector<char>& may_tie) {
    return leaf_lo >= 0 && leaf_hi >= 0 &&
           (may_tie[std::size_t(leaf_lo)] || may_tie[std::size_t(leaf_hi)]);
}

// A tie across the segment: the low leaf has exactly one field a that the high one has not,
// the high leaf one field b that the low one has not, and a, b are tied on the whole line
// (tied_on_line). Returns {a, b} or {-1, -1}. With `second`: also two such fields a, a' on
// the low side and b, b' on the high one, each a tied with one b (two pairs mirrored about
// the line, each leaf's pair dropped off the side beyond: l_4 rows over l_6 rows, their
// vertex on the line), the other pair into `second`; else it is left {-1, -1}.
std::array<int, 2> tie_across(const Segment& s, const std::vector<LeafMesh>& leaves,
                              const FieldSet& fs, const std::vector<char>& may_tie,
                              std::array<int, 2>* second = nullptr) {
    if (!tie_candidate(s.leaf_lo, s.leaf_hi, may_tie))
        return {-1, -1};
    const Sites L = sorted(leaves[std::size_t(s.leaf_lo)].fields),
                R = sorted(leaves[std::size_t(s.leaf_hi)].fields);
    Sites only_l, only_r;
    std::set_difference(L.begin(), L.end(), R.begin(), R.end(), std::back_inserter(only_l));
    std::set_difference(R.begin(), R.end(), L.begin(), L.end(), std::back_inserter(only_r));
    auto tied = [&](int x, int y) {
        const Field &a = *fs.fields[std::size_t(x)], &b = *fs.fields[std::size_t(y)];
        const double u = 0.5 * (s.lo + s.hi);
        const Interval v =
            s.fixed_axis == 0 ? difference_value(a, b, s.c, u) : difference_value(a, b, u, s.c);
        return !(v.lo > 0 || v.hi < 0) && tied_on_segment(a, b, s.fixed_axis, s.c, s.lo, s.hi);
    };
    if (second && only_l.size() == 2 && only_r.size() == 2) {
        for (int k = 0; k < 2; ++k)
            if (tied(only_l[0], only_r[std::size_t(k)]) &&
                tied(only_l[1], only_r[std::size_t(1 - k)])) {
                *second = {only_l[1], only_r[std::size_t(1 - k)]};
                return {only_l[0], only_r[std::size_t(k)]};
            }
        return {-1, -1};
    }
    if (only_l.size() != 1 || only_r.size() != 1 || !tied(only_l[0], only_r[0]))
        return {-1, -1};
    return {only_l[0], only_r[0]};
}

} // namespace

void tie_view(SegmentMap& sm, int li) {
    if (!sm.segments.any_tied())
        return;
    for (const auto& side : sm.sides[std::size_t(li)])
        for (int si : side) {
            if (!sm.segments.tied(std::size_t(si)) || sm.segments.leaf_hi(std::size_t(si)) != li)
                continue;
            Segment s = sm.segments[std::size_t(si)];
            auto swap = [&](int l) {
                for (const std::array<int, 2>& t : {s.tie, s.tie2})
                    if (t[0] >= 0 && (l == t[0] || l == t[1]))
                        return l == t[0] ? t[1] : t[0];
                return l;
            };
            for (int& l : s.labels)
                l = swap(l);
            for (std::array<int, 2>& p : s.pairs) {
                p = {swap(p[0]), swap(p[1])};
                if (p[0] > p[1])
                    std::swap(p[0], p[1]);
            }
            sm.segments.set(std::size_t(si), s);
        }
}

namespace {

// The fields active in both leaves of a segment (in its one leaf on the domain's boundary),
// ascending.
Sites common_fields(int leaf_lo, int leaf_hi, const std::vector<LeafMesh>& leaves) {
    return leaf_lo >= 0 && leaf_hi >= 0
               ? intersect_sorted(leaves[std::size_t(leaf_lo)].fields,
                                  leaves[std::size_t(leaf_hi)].fields)
               : sorted(leaves[std::size_t(leaf_lo >= 0 ? leaf_lo : leaf_hi)].fields);
}

// The sign of the partial derivative across the line (fixed_axis) of D = f_a - f_b over the
// whole box, when certain (1 or -1); 0 otherwise. From the difference's patch for fields
// with polynomial patches, else from its enclosure (fields/difference.hpp).
int across_sign(const Field& a, const Field& b, bool patches, int fixed_axis, const Box& box) {
    double lo = 0, hi = 0;
    if (patches) {
        bounds(derivative(sub(a.on_box(box), b.on_box(box)), fixed_axis, box.width(fixed_axis)), lo,
               hi);
    } else {
        const Interval g = enclose_difference(a, b, box).gradient[std::size_t(fixed_axis)];
        lo = g.lo;
        hi = g.hi;
    }
    return lo > 0 ? 1 : hi < 0 ? -1 : 0;
}

// A tie along the segment that tie_across does not see: both leaves keep both fields of a
// pair a, b tied on the whole segment (tied_on_segment), as leaves do with two such pairs
// or more (leaf.cpp leaves them all undropped: mirror images about two split lines, l_4
// sites on a lattice, four of them equal at the lines' crossing, a corner of the leaves).
// Their envelope could not be certified, the tied pair being least: its cluster left the
// segment uncertified with a cut at its middle between labels sampled next to the ends
// (one of them a field that is least at the end only), and the fallback stars around the
// vertex drew their edges to that cut and to their centres, 2^-23 beside the exact vertex at
// the corner (lattice4: 36 edge ends off the vertices). Here the pair's D changes sign
// across the line, proved: its derivative across the line has one certain sign over both
// leaves' boxes, so D is of one sign in each leaf off the line (of opposite signs), 0 on it
// (D(x) = the integral of that derivative from the line). The field lower in the low leaf is
// tie[0], the other tie[1], and the envelope of the common fields without tie[1] (equal to
// tie[0] on the line), certified with one piece of tie[0] (explicit pairs: also with cuts of
// tie[0] and third fields, as compute_envelope keeps them), is the segment's, tied as
// tie_across's (Segment::tie). Not where a leaf is exact or its fields are all of one linear
// family (the exact rung meshes those ties: degenerate.cpp). Otherwise `s` is left as it is.
[[gnu::cold, gnu::noinline]] void
tie_within(Segment& s, const Sites& f, const std::vector<LeafMesh>& leaves, const FieldSet& fs,
           const std::vector<char>& polynomial, const LeafLadder* ladder) {
    if (s.leaf_lo < 0 || s.leaf_hi < 0 || f.size() < 2)
        return;
    const LeafMesh &low = leaves[std::size_t(s.leaf_lo)], &high = leaves[std::size_t(s.leaf_hi)];
    if (low.exact || high.exact)
        return;
    // (A leaf of one linear family goes to the exact rung: compute.cpp, `linear`. The common
    // fields may be of one family where the leaves' are not: anisotropic sites of one M in a
    // row, mirrored about x = c, beside rows of another M: taken here.)
    auto one_family = [&](const LeafMesh& l) {
        const int family = fs.fields[std::size_t(l.fields[0])]->affine().family;
        for (int site : l.fields)
            if (family < 0 || fs.fields[std::size_t(site)]->affine().family != family)
                return false;
        return true;
    };
    if (one_family(low) || one_family(high))
        return;
    // The pairs tied on the segment whose D changes sign across it, each as {the field lower
    // in the low leaf, the other}.
    SmallVector<std::array<int, 2>, 4> pairs;
    bool implicit = false;
    for (std::size_t i = 0; i < f.size(); ++i)
        for (std::size_t j = i + 1; j < f.size(); ++j) {
            const Field &a = *fs.fields[std::size_t(f[i])], &b = *fs.fields[std::size_t(f[j])];
            const bool patches = polynomial[std::size_t(f[i])] && polynomial[std::size_t(f[j])];
            const double u = 0.5 * (s.lo + s.hi);
            const Interval v = s.fixed_axis == 0 ? difference_value(a, b, s.c, u)
                                                 : difference_value(a, b, u, s.c);
            if (v.lo > 0 || v.hi < 0 || !tied_on_segment(a, b, s.fixed_axis, s.c, s.lo, s.hi))
                continue;
            const int g = across_sign(a, b, patches, s.fixed_axis, low.box);
            if (g == 0 || across_sign(a, b, patches, s.fixed_axis, high.box) != g)
                continue;
            // In the low leaf D = -(the integral up to the line) has the sign -g.
            pairs.push_back(g > 0 ? std::array<int, 2>{f[i], f[j]}
                                  : std::array<int, 2>{f[j], f[i]});
            implicit = implicit || !patches;
        }
    if (pairs.empty())
        return;
    // A field in two pairs (three fields equal on the whole line): not this case.
    for (std::size_t p = 0; p < pairs.size(); ++p)
        for (std::size_t q = p + 1; q < pairs.size(); ++q)
            for (int x : pairs[p])
                if (x == pairs[q][0] || x == pairs[q][1])
                    return;
    // The envelope without the higher field of each pair (equal to its partner on the line).
    Sites rest;
    for (int site : f)
        if (std::none_of(pairs.begin(), pairs.end(),
                         [&](const std::array<int, 2>& p) { return p[1] == site; }))
            rest.push_back(site);
    Segment t;
    t.c = s.c;
    t.lo = s.lo;
    t.hi = s.hi;
    t.leaf_lo = s.leaf_lo;
    t.leaf_hi = s.leaf_hi;
    t.fixed_axis = s.fixed_axis;
    envelope_of(t, rest, leaves, fs, polynomial, ladder);
    if (!t.certified)
        return;
    // The pairs whose lower field labels a piece: one, or two that meet at a cut (each
    // piece of a field of no pair stays one view for both leaves).
    std::array<int, 2> used[2] = {{-1, -1}, {-1, -1}};
    int n_used = 0;
    for (int l : t.labels)
        for (const std::array<int, 2>& p : pairs)
            if (p[0] == l && !(n_used > 0 && used[0] == p) && !(n_used > 1 && used[1] == p)) {
                if (n_used == 2)
                    return;
                used[n_used++] = p;
            }
    if (n_used == 0)
        return;
    if (t.labels.size() != 1 && implicit)
        return; // implicit pairs' vertices on the line: their leaves' Apollonius rung
    s.certified = true;
    s.on_ladder = t.on_ladder;
    s.cuts = t.cuts;
    s.pairs = t.pairs;
    s.labels = t.labels;
    s.tie = used[0];
    s.tie2 = used[1];
}

// compute_envelope's end for two pairs across (tie_across's `second`): tied as those whose
// low fields label pieces of the envelope `s` (one, or both meeting at a cut: their vertex,
// as tie_within's tie2), where certified; explicit pairs only with cuts. (Cold: the usual
// segment has no tie, and inlined this cost 0.19M instructions on random point n = 800.)
[[gnu::cold, gnu::noinline]] void tie_two_across(Segment& s, const std::array<int, 2>& tie,
                                                 const std::array<int, 2>& second,
                                                 const std::vector<char>& polynomial) {
    auto labels = [&](const std::array<int, 2>& p) {
        return std::find(s.labels.begin(), s.labels.end(), p[0]) != s.labels.end();
    };
    std::array<int, 2> used[2] = {{-1, -1}, {-1, -1}};
    int n = 0;
    for (const std::array<int, 2>& p : {tie, second})
        if (labels(p))
            used[n++] = p;
    bool explicit_pairs = true;
    for (int site : {tie[0], tie[1], second[0], second[1]})
        explicit_pairs = explicit_pairs && polynomial[std::size_t(site)] != 0;
    if (n == 0)
        return; // a common field lower on the whole segment: one view for both
    if (s.certified && (s.labels.size() == 1 || explicit_pairs)) {
        s.tie = used[0];
        s.tie2 = used[1];
    } else {
        s.certified = false;
    }
}

// `f`: common_fields of the segment's leaves.
void compute_envelope(Segment& s, Sites f, const std::vector<LeafMesh>& leaves, const FieldSet& fs,
                      const std::vector<char>& polynomial, const std::vector<char>& may_tie,
                      const LeafLadder* ladder) {
    s.tie = s.tie2 = {-1, -1};
    std::array<int, 2> second{-1, -1};
    const std::array<int, 2> tie = tie_across(s, leaves, fs, may_tie, &second);
    if (tie[0] >= 0) { // the envelope of the common fields and a (equal to b on the line)
        f.push_back(tie[0]);
        if (second[0] >= 0)
            f.push_back(second[0]);
        std::sort(f.begin(), f.end());
    }
    envelope_of(s, f, leaves, fs, polynomial, ladder);
    if (second[0] >= 0) {
        tie_two_across(s, tie, second, polynomial);
        return;
    }
    if (tie[0] < 0 && !s.certified) {
        tie_within(s, f, leaves, fs, polynomial, ladder);
        return;
    }
    if (tie[0] < 0 || std::find(s.labels.begin(), s.labels.end(), tie[0]) == s.labels.end())
        return; // no tie, or a common field lower on the whole segment: one view for both
    // With cuts: vertices of a, b and a third field on the line (mesh_leaf reports them),
    // for explicit pairs; implicit ones are left to their leaves' Apollonius rung.
    const bool explicit_pair =
        polynomial[std::size_t(tie[0])] != 0 && polynomial[std::size_t(tie[1])] != 0;
    if (s.certified && (s.labels.size() == 1 || explicit_pair))
        s.tie = tie;
    else
        s.certified = false; // a vertex of a, b and a third field on the line: not here
}

} // namespace

namespace {

// envelope_closed_form for two fields (the usual segment of a point scene: two fields whose
// bisector is a line through the leaves), on the segment's line c and ends lo, hi along the
// free axis: the same operations in the same order, so the same bits, without the bookkeeping
// of k fields (the pair arrays, the lists of roots and labels, the Segment; 734 instructions a
// segment on random point n = 800). On success `first` (0 or 1: fi or fj) is least on the
// segment's start, and where `cut` the other one after the cut at `at`.
struct PairEnvelope {
    int first = 0;
    bool cut = false;
    double at = 0;
};

bool pair_closed_form(const AffinePart& fi, const AffinePart& fj, int fixed_axis, double c,
                      double lo, double hi, PairEnvelope& out) {
    const double x0 = fixed_axis == 0 ? c : lo, y0 = fixed_axis == 0 ? lo : c;
    const double len = hi - lo; // exact: dyadic box sides
    bool root = false;
    double root_lo = 0, root_hi = 0;
    int label[2] = {0, 0}; // of the gaps before and after the root
    {
        UpwardRounding guard;
        const Interval X = Interval::point(x0), Y = Interval::point(y0),
                       L = Interval::point(len);
        const Interval da = iops::sub(fi.a, fj.a), db = iops::sub(fi.b, fj.b),
                       dc = iops::sub(fi.c, fj.c);
        const Interval p = iops::add(iops::add(iops::mul(da, X), iops::mul(db, Y)), dc);
        const Interval sl = iops::mul(fixed_axis == 0 ? db : da, L);
        if (sl.lo > 0 || sl.hi < 0) {
            const Interval u = iops::neg(iops::div(p, sl));
            if (!(u.hi < 0 || u.lo > 1)) {
                if (!(u.lo > 0 && u.hi < 1) || !(u.width_up() <= 0x1p-33))
                    return false;
                root = true;
                root_lo = u.lo;
                root_hi = u.hi;
            }
        } else {
            const Interval end = iops::add(p, sl);
            if (!((p.lo > 0 && end.lo > 0) || (p.hi < 0 && end.hi < 0)))
                return false;
        }
        for (int g = 0; g <= int(root); ++g) {
            const double a = g == 0 ? 0.0 : root_hi, b = g == int(root) ? 1.0 : root_lo;
            const Interval u = Interval::point(0.5 * a + 0.5 * b);
            const Interval d = iops::add(p, iops::mul(sl, u)); // f_i - f_j at u
            // The least field by the midpoint, then certain: envelope_closed_form's test.
            const int best = iops::neg(d).mid() < 0 ? 1 : 0;
            if (!((best == 0 ? d : iops::neg(d)).hi < 0))
                return false;
            label[g] = best;
        }
    }
    out.first = label[0];
    out.cut = root && label[0] != label[1];
    if (out.cut)
        out.at = lo + 0.5 * (root_lo + root_hi) * len;
    return true;
}

// common_fields when there are one or two: in f, ascending, and their count; 0 for none, 3
// for more (what common_fields lists is then left to it).
int common_few(const LeafFields& a, const LeafFields& b, int f[2]) {
    int k = 0;
    const int *const b0 = b.data(), *const b1 = b0 + b.size();
    for (const int x : a)
        for (const int* y = b0; y != b1; ++y) // (std::find's unrolled loop: slower for these few)
            if (*y == x) {
                if (k == 2)
                    return 3;
                f[k++] = x;
                break;
            }
    if (k == 2 && f[0] > f[1])
        std::swap(f[0], f[1]);
    return k;
}

int sorted_few(const LeafFields& a, int f[2]) {
    if (a.empty() || a.size() > 2)
        return a.empty() ? 0 : 3;
    f[0] = a[0];
    if (a.size() == 1)
        return 1;
    f[0] = std::min(a[0], a[1]);
    f[1] = std::max(a[0], a[1]);
    return 2;
}

} // namespace

void compute_envelopes(SegmentMap& sm, const std::vector<LeafMesh>& leaves, const FieldSet& fs,
                       const LeafLadder* ladder) {
    std::vector<char> polynomial(fs.fields.size());
    // Per site its linear family (Field::affine), -1 for none or without polynomial patches
    // (envelope_of takes the closed form for those only), for the test of each segment.
    std::vector<int> family(fs.fields.size());
    for (std::size_t i = 0; i < fs.fields.size(); ++i) {
        polynomial[i] = fs.fields[i]->polynomial_patches();
        family[i] = polynomial[i] ? fs.fields[i]->affine().family : -1;
    }
    const std::vector<char> may_tie = tie_candidates(leaves, polynomial);
    Segment s; // one for all segments: its small vectors keep their room
    for (std::size_t i = 0; i < sm.segments.size(); ++i) {
        const int lo = sm.segments.leaf_lo(i), hi = sm.segments.leaf_hi(i);
        // One or two common fields and no tie across (most segments): their envelope stored
        // without making the Segment, nor the common fields' list (common_fields: a third of
        // this function's 10.5M instructions on random point n = 800, most of it for these).
        int few[2];
        const int k = lo >= 0 && hi >= 0 ? common_few(leaves[std::size_t(lo)].fields,
                                                      leaves[std::size_t(hi)].fields, few)
                                         : sorted_few(leaves[std::size_t(lo >= 0 ? lo : hi)].fields,
                                                      few);
        if ((k == 1 || k == 2) && !tie_candidate(lo, hi, may_tie)) {
            // One field: its one certified piece, what envelope_of and compute_envelope give.
            if (k == 1) {
                sm.segments.set_single(i, few[0]);
                continue;
            }
            // Two fields of one linear family, whose closed form is clean: what envelope_of
            // gives (compute_envelope adds nothing without a tie).
            PairEnvelope e;
            if (family[std::size_t(few[0])] >= 0 &&
                family[std::size_t(few[0])] == family[std::size_t(few[1])]) {
                const SegmentStore::View v = sm.segments.view(i);
                if (pair_closed_form(fs.fields[std::size_t(few[0])]->affine(),
                                     fs.fields[std::size_t(few[1])]->affine(), v.fixed_axis, v.c,
                                     v.lo, v.hi, e)) {
                    if (e.cut)
                        sm.segments.set_cut(i, few[e.first], e.at, few[1 - e.first]);
                    else
                        sm.segments.set_single(i, few[e.first]);
                    continue;
                }
            }
        }
        Sites f = common_fields(lo, hi, leaves);
        sm.segments.get(i, s);
        compute_envelope(s, std::move(f), leaves, fs, polynomial, may_tie, ladder);
        sm.segments.set(i, s);
    }
}

namespace {

// The envelope in closed form for fields of one linear family (Field::affine): f_i - f_j is
// exactly the affine function with coefficients in the enclosed differences of a, b, c, so
// on the segment, in the unit parameter u (the point lo + u (hi - lo) of the free axis), it
// is d(u) = P + S u, P its value at the segment's start and S the free axis' coefficient
// times the length, both enclosed in interval arithmetic; its one root, when S excludes 0,
// lies in -P / S. Filled in `s` (as envelope_of does, certified) only where that is clean:
// every pair with a root enclosure inside (0, 1) and narrow (2^-33 of the segment) or with
// no root on [0, 1], the roots of different pairs disjoint, the least field certain
// between them (by the differences' signs) and changing only at its own pair's roots.
// Anything else (a root at or near an end, a bisector along the line, a tie) returns false,
// and the root isolation below decides as before. The labels are then those that it would
// certify; the cuts (midpoints of the enclosures) may differ from its in the last bits.
bool envelope_closed_form(Segment& s, const Sites& f, const FieldSet& fs) {
    const std::size_t k = f.size();
    if (k > 6)
        return false;
    const int family = fs.fields[std::size_t(f[0])]->affine().family;
    if (family < 0)
        return false;
    for (int site : f)
        if (fs.fields[std::size_t(site)]->affine().family != family)
            return false;
    const double x0 = s.fixed_axis == 0 ? s.c : s.lo, y0 = s.fixed_axis == 0 ? s.lo : s.c;
    const double len = s.hi - s.lo; // exact: dyadic box sides
    // d_ij for i < j at pair index i k + j (k <= 6): uninitialized, each set before use (an
    // Interval[6][6] pair zeroed was a tenth of this function's cost). (D below too.)
    union Pairs {
        Pairs() {}
        Interval v[36];
    } P, S;
    SmallVector<Root, 8> roots;
    SmallVector<std::size_t, 8> gap_label;
    {
        UpwardRounding guard;
        const Interval X = Interval::point(x0), Y = Interval::point(y0),
                       L = Interval::point(len);
        for (std::size_t i = 0; i < k; ++i)
            for (std::size_t j = i + 1; j < k; ++j) {
                const AffinePart &fi = fs.fields[std::size_t(f[i])]->affine(),
                                 &fj = fs.fields[std::size_t(f[j])]->affine();
                const Interval da = iops::sub(fi.a, fj.a), db = iops::sub(fi.b, fj.b),
                               dc = iops::sub(fi.c, fj.c);
                const Interval p = iops::add(iops::add(iops::mul(da, X), iops::mul(db, Y)), dc);
                const Interval sl = iops::mul(s.fixed_axis == 0 ? db : da, L);
                P.v[i * k + j] = p;
                S.v[i * k + j] = sl;
                if (sl.lo > 0 || sl.hi < 0) {
                    const Interval u = iops::neg(iops::div(p, sl));
                    if (u.hi < 0 || u.lo > 1)
                        continue; // the one root is off the segment
                    // Narrow enough that its midpoint, the cut, is within the slack by which
                    // the leaves match cuts with their own zeros (1e-9 of their size:
                    // faces.cpp); the isolation's wider ones are left to it.
                    if (!(u.lo > 0 && u.hi < 1) || !(u.width_up() <= 0x1p-33))
                        return false;
                    roots.push_back({u.lo, u.hi, int(i), int(j), false});
                } else {
                    const Interval end = iops::add(p, sl); // d(1); d is monotone or constant
                    if (!((p.lo > 0 && end.lo > 0) || (p.hi < 0 && end.hi < 0)))
                        return false;
                }
            }
        std::sort(roots.begin(), roots.end(),
                  [](const Root& x, const Root& y) { return x.lo < y.lo; });
        for (std::size_t r = 1; r < roots.size(); ++r)
            if (!(roots[r - 1].hi < roots[r].lo))
                return false;
        // d_ij(u) for any i != j, each pair's made once per gap (the search for the least
        // field and the test of its certainty below read most pairs twice).
        Pairs D;
        std::uint64_t made = 0; // bit ij: D.v[ij] is d_ij at this gap's u
        auto diff_at = [&](std::size_t i, std::size_t j, const Interval& u) {
            const std::size_t ij = std::min(i, j) * k + std::max(i, j);
            if (!(made >> ij & 1)) {
                D.v[ij] = iops::add(P.v[ij], iops::mul(S.v[ij], u));
                made |= std::uint64_t(1) << ij;
            }
            const Interval& v = D.v[ij];
            return i < j ? v : iops::neg(v);
        };
        for (std::size_t g = 0; g <= roots.size(); ++g) {
            const double a = g == 0 ? 0.0 : roots[g - 1].hi,
                         b = g == roots.size() ? 1.0 : roots[g].lo;
            const Interval u = Interval::point(0.5 * a + 0.5 * b); // any point between
            made = 0;
            std::size_t best = 0;
            for (std::size_t i = 1; i < k; ++i)
                if (diff_at(i, best, u).mid() < 0)
                    best = i;
            for (std::size_t i = 0; i < k; ++i)
                if (i != best && !(diff_at(best, i, u).hi < 0))
                    return false;
            gap_label.push_back(best);
        }
    }
    for (std::size_t r = 0; r < roots.size(); ++r) {
        const std::size_t A = gap_label[r], B = gap_label[r + 1];
        if (A != B && !((std::size_t(roots[r].a) == A && std::size_t(roots[r].b) == B) ||
                        (std::size_t(roots[r].a) == B && std::size_t(roots[r].b) == A)))
            return false; // the label changes at a root of another pair
    }
    s.labels.push_back(f[gap_label[0]]);
    for (std::size_t r = 0; r < roots.size(); ++r) {
        const std::size_t A = gap_label[r], B = gap_label[r + 1];
        if (A == B)
            continue; // a hidden crossing: a third field is lower there
        s.cuts.push_back(s.lo + 0.5 * (roots[r].lo + roots[r].hi) * len);
        s.pairs.push_back({std::min(f[A], f[B]), std::max(f[A], f[B])});
        s.labels.push_back(f[B]);
    }
    return true;
}

void envelope_of(Segment& s, const Sites& f, const std::vector<LeafMesh>& leaves,
                 const FieldSet& fs, const std::vector<char>& polynomial,
                 const LeafLadder* ladder) {
    s.cuts.clear();
    s.pairs.clear();
    s.labels.clear();
    s.certified = true;
    s.on_ladder = false;
    if (f.empty()) { // cannot happen for a sound filter; keep the tiling with the low leaf's field
        s.labels.push_back(
            leaves[std::size_t(s.leaf_lo >= 0 ? s.leaf_lo : s.leaf_hi)].fields.front());
        s.certified = false;
        return;
    }
    if (f.size() == 1) {
        s.labels.push_back(f[0]);
        return;
    }
    // With an implicit field the differences are tracked through value and gradient
    // enclosures (fields/difference.hpp); otherwise through the fields' patches on the
    // segment, on the stack for the usual two to four fields.
    bool patches = true;
    for (int site : f)
        patches = patches && polynomial[std::size_t(site)];
    if (patches && envelope_closed_form(s, f, fs))
        return;
    // Twice at most: without the pairs tied on the whole line, then with them where that
    // is not certified (below).
    for (const bool skip_tied : {true, false}) {
        Patch p_small[4];
        std::vector<Patch> p_big(patches && f.size() > 4 ? f.size() : 0);
        Patch* p = f.size() > 4 ? p_big.data() : p_small;
        if (patches)
            for (std::size_t i = 0; i < f.size(); ++i)
                p[i] = fs.fields[std::size_t(f[i])]->on_segment(s.fixed_axis, s.c, s.lo, s.hi);
        SmallVector<Root, 8> roots;
        RootList rs;
        const IsolateOptions iso{0x1p-42, 0x1p-34};
        bool skipped_tied = false; // a pair tied on the whole line was left out (below)
        // A curved bisector through an end of the segment (a leaf's corner: a degenerate conic's
        // line through dyadic corners at every scale) gives a root enclosure touching that end,
        // which no cut inside the segment describes: a cut there labels a piece of width ~1e-12
        // by the wrong field, the leaf's star pinches, and boxes split on to min_box along the
        // whole curve. Where the exact difference vanishes at the end, an isolated root touching
        // it is that end itself: the cells change exactly there (the star takes the corner as a
        // transition), and the segment's labels stand. Linear pairs take the same test: left
        // uncertified, an exact leaf beside the segment drew its side without the cut that its
        // neighbour, a fallback star, drew (zero-width spikes in the cells: review D4).
        auto root_is_end = [&](std::size_t i, std::size_t j, double t) {
            const Field &a = *fs.fields[std::size_t(f[i])], &b = *fs.fields[std::size_t(f[j])];
            const Rational c = Rational::from_double(s.c),
                           u = Rational::from_double(t == 0 ? s.lo : s.hi);
            const Rational at[2] = {s.fixed_axis == 0 ? c : u, s.fixed_axis == 0 ? u : c};
            return a.exact().evaluate(at) == b.exact().evaluate(at);
        };
        for (std::size_t i = 0; i < f.size(); ++i)
            for (std::size_t j = i + 1; j < f.size(); ++j) {
                if (patches) {
                    const Patch d = sub(p[i], p[j]);
                    if (sign(d) == Sign::positive || sign(d) == Sign::negative)
                        continue;
                    // A pair tied on the segment's whole line (mirror images about it: l_4 sites
                    // about an axis, lp4_sym4) has no root on it, and neither is lower than the
                    // other: the isolation of the zero difference gave one cluster over the whole
                    // segment, which left it uncertified and put a cut at its middle (between the
                    // labels sampled next to the ends), and the fallback stars around a vertex at
                    // the segment's end drew their edges to that cut, 1e-7 from the vertex. The
                    // envelope's labels are decided by the other pairs' roots and the samples
                    // where the tied pair is least, the sample is not certain, and the envelope is
                    // then made again as before, with the pair's cluster: the stars of a grid of
                    // l_4 sites read those labels, and one of a tied pair labels a whole side).
                    bool flat = skip_tied;
                    for (const double x : d.c)
                        flat = flat && std::fabs(x) <= d.rad;
                    if (flat && tied_on_line(*fs.fields[std::size_t(f[i])],
                                             *fs.fields[std::size_t(f[j])], s.fixed_axis, s.c)) {
                        skipped_tied = true;
                        continue;
                    }
                    isolate_roots(d, iso, rs);
                    // The enclosure holds no root but the end where the difference is monotone
                    // on it (the isolation calls a root at an end a cluster: no sign change
                    // certifies it there).
                    auto only_the_end = [&](const RootInterval& r) {
                        if (!(r.lo == 0 || r.hi == 1) || (r.lo == 0 && r.hi == 1))
                            return false;
                        const double t = r.lo == 0 ? 0.0 : 1.0;
                        if (!root_is_end(i, j, t))
                            return false;
                        Patch lo, hi;
                        split(derivative(d, 0, s.hi - s.lo), 0, t == 0 ? r.hi : r.lo, lo, hi);
                        const Sign g = sign(t == 0 ? lo : hi);
                        if (g == Sign::positive || g == Sign::negative)
                            return true;
                        // Or a root of order m >= 2 at the end (x^4 + y^4 against x^2 + y^2,
                        // tied at the origin only: its cut 1.8e-11 from the corner gave the other
                        // field a speck there, which the leaves' stars made an island of side
                        // 2^-10): the exact difference's derivatives along the segment vanish at
                        // the end up to order m - 1 and the m-th has one certain sign on the
                        // enclosure, so by Taylor's theorem d != 0 there but at the end.
                        const Field &fi = *fs.fields[std::size_t(f[i])],
                                    &fj = *fs.fields[std::size_t(f[j])];
                        Polynomial D = fi.exact() - fj.exact();
                        const Rational c = Rational::from_double(s.c),
                                       u = Rational::from_double(t == 0 ? s.lo : s.hi);
                        const Rational at[2] = {s.fixed_axis == 0 ? c : u,
                                                s.fixed_axis == 0 ? u : c};
                        Patch dm = derivative(d, 0, s.hi - s.lo);
                        for (int m = 2; m <= 8 && dm.c.size() > 1; ++m) {
                            fmpq_mpoly_derivative(D.get(), D.get(), 1 - s.fixed_axis, D.ctx());
                            if (!(D.evaluate(at) == Rational{}))
                                return false; // the root's order is m - 1, whose test failed
                            dm = derivative(dm, 0, s.hi - s.lo);
                            split(dm, 0, t == 0 ? r.hi : r.lo, lo, hi);
                            const Sign gm = sign(t == 0 ? lo : hi);
                            if (gm == Sign::positive || gm == Sign::negative)
                                return true;
                        }
                        return false;
                    };
                    std::size_t kept = 0;
                    for (const RootInterval& r : rs)
                        if (!only_the_end(r))
                            rs[kept++] = r;
                    rs.resize(kept);
                } else {
                    const std::vector<RootInterval> r = difference_roots(
                        *fs.fields[std::size_t(f[i])], *fs.fields[std::size_t(f[j])], s.fixed_axis,
                        s.c, s.lo, s.hi, iso);
                    rs.assign(r.data(), r.data() + r.size());
                }
                for (const RootInterval& r : rs)
                    roots.push_back(
                        {r.lo, r.hi, int(i), int(j),
                         r.kind == RootInterval::Kind::cluster || r.lo == 0 || r.hi == 1});
            }
        std::sort(roots.begin(), roots.end(),
                  [](const Root& x, const Root& y) { return x.lo < y.lo; });
        for (std::size_t k = 0; k < roots.size(); ++k) {
            if (roots[k].cluster)
                s.certified = false;
            if (k > 0 && !(roots[k - 1].hi < roots[k].lo))
                s.certified = false;
        }
        // The argmin at sample points between consecutive roots (and at the ends).
        SmallVector<Interval, 8> v(f.size());
        auto argmin_at = [&](double t, bool& sure) {
            std::size_t best = 0;
            for (std::size_t i = 0; i < f.size(); ++i) {
                if (patches) {
                    v[i] = evaluate_unit(p[i], &t);
                } else {
                    const double u = s.lo + t * (s.hi - s.lo);
                    v[i] = s.fixed_axis == 0 ? fs.fields[std::size_t(f[i])]->value(s.c, u)
                                             : fs.fields[std::size_t(f[i])]->value(u, s.c);
                }
                if (v[i].mid() < v[best].mid())
                    best = i;
            }
            sure = true;
            for (std::size_t i = 0; i < f.size(); ++i)
                if (i != best && !(v[best].hi < v[i].lo))
                    sure = false;
            return best;
        };
        SmallVector<double, 8> bounds{0.0};
        for (const Root& r : roots)
            bounds.push_back(0.5 * (r.lo + r.hi));
        bounds.push_back(1.0);
        SmallVector<std::size_t, 8> gap_label;
        for (std::size_t g = 0; g + 1 < bounds.size(); ++g) {
            // Sample between the enclosures (not their midpoints), to stay off the roots.
            const double a = g == 0 ? 0.0 : roots[g - 1].hi,
                         b = g + 1 == bounds.size() - 1 ? 1.0 : roots[g].lo;
            double t = 0.5 * (a + b);
            if (!(t >= 0 && t <= 1))
                t = 0.5 * (bounds[g] + bounds[g + 1]);
            bool sure = false;
            gap_label.push_back(argmin_at(t, sure));
            if (!sure)
                s.certified = false;
        }
        // (Not with a tied pair left out: the ladder refuses a difference that vanishes on the
        // line, and the envelope is made again with the pair below.)
        if (!s.certified && ladder && !skipped_tied &&
            envelope_on_ladder(s, f, fs, *ladder, roots, gap_label)) {
            s.certified = true; // the label checks below still apply
            s.on_ladder = true;
        }
        s.labels.push_back(f[gap_label[0]]);
        const double len = s.hi - s.lo;
        for (std::size_t k = 0; k < roots.size(); ++k) {
            const std::size_t A = gap_label[k], B = gap_label[k + 1];
            if (A == B)
                continue; // a hidden crossing: a third field is lower there
            const Root& r = roots[k];
            if (!((std::size_t(r.a) == A && std::size_t(r.b) == B) ||
                  (std::size_t(r.a) == B && std::size_t(r.b) == A)))
                s.certified = false; // the label changes at a root of another pair
            s.cuts.push_back(s.lo + 0.5 * (r.lo + r.hi) * len);
            s.pairs.push_back({std::min(f[A], f[B]), std::max(f[A], f[B])});
            s.labels.push_back(f[B]);
        }
        if (!skipped_tied || s.certified)
            break; // (else not certified without the tied pair: made again as before)
        s.cuts.clear();
        s.pairs.clear();
        s.labels.clear();
        s.certified = true;
        s.on_ladder = false;
    }
}

} // namespace

} // namespace algvor

#include "algebra/roots/isolate.hpp"

#include "algebra/bernstein/kernel.hpp"
#include "algebra/numeric/interval_ops.hpp"
#include "algebra/numeric/rounding.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>

namespace algvor {

namespace {

// -1, +1, or 0 for a coefficient whose sign the enclosure leaves open.
// The comparisons are exact: c - rad > 0 if and only if c > rad (no rounding to bound).
int coef_sign(double c, double rad) {
    if (c > rad)
        return 1;
    if (-c > rad)
        return -1;
    return 0;
}

// Largest number of sign variations over sign choices for the undecided coefficients in
// c[first .. last]: a dynamic programme over the last sign taken.
int max_variations(const GridStorage<double>& c, double rad, std::size_t first, std::size_t last) {
    const int neg_inf = -1000000;
    int best_pos = neg_inf, best_neg = neg_inf; // best count ending with + / with -
    bool started = false;
    for (std::size_t k = first; k <= last; ++k) {
        const int s = coef_sign(c[k], rad);
        // An exactly-zero coefficient (rad == 0, c == 0) does not count in Descartes' rule.
        if (s == 0 && rad == 0)
            continue;
        int np = neg_inf, nn = neg_inf;
        if (s >= 0)
            np = started ? std::max(best_pos, best_neg + 1) : 0;
        if (s <= 0)
            nn = started ? std::max(best_neg, best_pos + 1) : 0;
        best_pos = np;
        best_neg = nn;
        started = true;
    }
    return started ? std::max(best_pos, best_neg) : 0;
}

struct Piece {
    double a, b;      // exact dyadic end points in [0, 1]
    int bits;         // a and b are multiples of 2^-bits
    std::size_t slot; // the patch over [a, b]: pool[slot], or the input for the root piece
};
constexpr std::size_t input_slot = std::size_t(-1);

// Enclosure of a 1-variable patch's value at the unit parameter x: de Casteljau in interval
// arithmetic on the stack (this runs in every refinement step). Under an UpwardRounding guard
// of the caller's (refine's steps hold one: a nested guard still reads both control words).
Interval value_at_upward(const Patch& p, double x) {
    const std::size_t n = std::size_t(p.deg[0]);
    if (n == 2) { // the quadratic fields' sides: the loop below, unrolled
        Interval w0{-((-p.c[0]) + p.rad), p.c[0] + p.rad},
            w1{-((-p.c[1]) + p.rad), p.c[1] + p.rad}, w2{-((-p.c[2]) + p.rad), p.c[2] + p.rad};
        const Interval t = Interval::point(x), s = iops::sub(Interval::point(1.0), t);
        if (s.lo == s.hi && s.lo != 0) {
            // 1 - x exact (the usual case), s and t points: mul_nonneg's products without
            // its sign tests (both of its choices are the same product then).
            auto step = [&](const Interval& a, const Interval& b) {
                return iops::add(Interval{-((-a.lo) * s.lo), a.hi * s.hi},
                                 Interval{-((-b.lo) * t.lo), b.hi * t.hi});
            };
            w0 = step(w0, w1);
            w1 = step(w1, w2);
            return step(w0, w1);
        }
        w0 = iops::combine_nonneg(w0, s, w1, t);
        w1 = iops::combine_nonneg(w1, s, w2, t);
        return iops::combine_nonneg(w0, s, w1, t);
    }
    kernel::LineScratch<Interval> w(n + 1);
    for (std::size_t i = 0; i <= n; ++i)
        w[i] = {-((-p.c[i]) + p.rad), p.c[i] + p.rad};
    const Interval t = Interval::point(x), s = iops::sub(Interval::point(1.0), t);
    for (std::size_t k = 1; k <= n; ++k)
        for (std::size_t i = 0; i + k <= n; ++i)
            w[i] = iops::combine_nonneg(w[i], s, w[i + 1], t);
    return w[0];
}

// Sign of the original patch at the unit parameter x, or 0 if undecided; under a guard of the
// caller's, or (value_sign) its own.
int value_sign_upward(const Patch& p, double x) {
    const Interval v = value_at_upward(p, x);
    if (v.lo > 0)
        return 1;
    if (v.hi < 0)
        return -1;
    return 0;
}
int value_sign(const Patch& p, double x) {
    UpwardRounding guard;
    return value_sign_upward(p, x);
}

// Refines an isolating interval [a, b] of p (signs sa at a, -sa at b, both certain) whose
// patch over [a, b] is q. Interval Newton with the derivative enclosed over [a, b] from q's
// coefficients: N = m - f(m) / f'([a, b]) contains the root and contracts fast (in one step
// for a linear f); bisection takes over where Newton stalls. Every accepted interval has
// certain, opposite signs at its ends, so the result stays certified.
RootInterval refine(const Patch& p, const Patch& q, double a, double b, int sa,
                    const IsolateOptions& o) {
    const std::size_t n = std::size_t(q.deg[0]);
    Interval D{0, 0};
    {
        // q'(s) coefficients n (q_{i+1} - q_i), each within 2 n rad; f'(t) = q'(s) / (b - a).
        UpwardRounding guard;
        double lo = INFINITY, hi = -INFINITY;
        for (std::size_t i = 0; i < n; ++i) {
            const Interval d = iops::mul_point(
                iops::sub(Interval{q.c[i + 1] - 0.0, q.c[i + 1]}, Interval{q.c[i], q.c[i]}),
                double(n));
            lo = std::min(lo, d.lo);
            hi = std::max(hi, d.hi);
        }
        const Interval spread = iops::mul_point(Interval::point(q.rad), double(2 * n));
        D = idiv(iops::add(Interval{lo, hi}, Interval{-spread.hi, spread.hi}),
                 iops::sub(Interval::point(b), Interval::point(a)));
    }
    const bool newton = n > 0 && !D.contains_zero();
    for (int iter = 0; iter < 200 && b - a > o.width; ++iter) {
        double na = a, nb = b;
        if (newton) {
            // Two rounding-mode switches per step, not four (each costs about 35 ns, more
            // than the step's arithmetic): the value at m with the Newton step, then both end
            // signs, each under one guard (read by value_at_upward, value_sign_upward); what
            // is computed in round-to-nearest stays outside them, so the results are the same.
            const double m = 0.5 * a + 0.5 * b;
            Interval N;
            {
                UpwardRounding guard;
                const Interval F = value_at_upward(p, m);
                N = iops::sub(Interval::point(m), idiv(F, D));
            }
            na = std::max(a, N.lo);
            nb = std::min(b, N.hi);
            // Newton's interval holds the root; keep it only if its ends certify that.
            bool keep = na < nb && !(nb - na > 0.5 * (b - a));
            if (keep) {
                UpwardRounding guard;
                keep = value_sign_upward(p, na) == sa && value_sign_upward(p, nb) == -sa;
            }
            if (!keep)
                na = a, nb = b;
        }
        if (na == a && nb == b) {
            const double m = 0.5 * a + 0.5 * b;
            if (!(m > a && m < b))
                break;
            const int sm = value_sign(p, m);
            if (sm == 0)
                break;
            (sm == sa ? na : nb) = m;
        }
        a = na;
        b = nb;
    }
    return {a, b, RootInterval::Kind::isolated, 1, b - a <= o.width};
}

} // namespace

int max_sign_variations(const Patch& p) {
    if (p.nvars != 1)
        throw std::invalid_argument("max_sign_variations: a 1-variable patch is needed");
    return max_variations(p.c, p.rad, 0, p.c.size() - 1);
}

std::vector<RootInterval> isolate_roots(const Patch& p, const IsolateOptions& o) {
    RootList r;
    isolate_roots(p, o, r);
    return std::vector<RootInterval>(r.begin(), r.end());
}

void isolate_roots(const Patch& p, const IsolateOptions& o, RootList& out) {
    if (p.nvars != 1)
        throw std::invalid_argument("isolate_roots: a 1-variable patch is needed");
    out.clear();
    const std::size_t n = std::size_t(p.deg[0]);
    if (p.rad == 0 && std::all_of(p.c.begin(), p.c.end(), [](double v) { return v == 0; })) {
        out.push_back(
            {0, 1, RootInterval::Kind::cluster, int(n) + 1, false}); // the zero polynomial
        return;
    }
    {
        // Every coefficient of one certain sign (most sides of most leaves): no root, which
        // is what the search below finds too (no end root, no sign variation), only sooner.
        // Every coefficient of certain sign and one sign change (a bisector crossing the
        // side): the search below takes the whole interval as its first piece and refines it
        // at once (no end root: no coefficient is zero; one variation, all certain), so the
        // same call is made here, without the search's pool and stack.
        const int s0 = coef_sign(p.c[0], p.rad);
        bool all_certain = s0 != 0;
        int changes = 0, last = s0;
        for (std::size_t k = 1; all_certain && k <= n; ++k) {
            const int sk = coef_sign(p.c[k], p.rad);
            all_certain = sk != 0;
            changes += sk != last;
            last = sk;
        }
        if (all_certain && changes == 0)
            return;
        if (all_certain && changes == 1 && o.max_pieces >= 1) {
            out.push_back(refine(p, p, 0.0, 1.0, s0, o));
            return;
        }
    }
    if (n == 0) {
        // A constant: no root if its sign is certain, else the enclosure admits zero.
        if (coef_sign(p.c[0], p.rad) == 0)
            out.push_back({0, 1, RootInterval::Kind::cluster, 0, false});
        return;
    }
    // Exact roots at the ends, when rad == 0: f has a root of multiplicity m0 at 0 if its
    // first m0 coefficients are exactly zero (f = t^m0 g), likewise m1 at 1. A simple one is
    // an isolated point interval, a multiple one a cluster.
    std::size_t m0 = 0, m1 = 0;
    if (p.rad == 0) {
        while (m0 < n && p.c[m0] == 0)
            ++m0;
        while (m1 < n - m0 && p.c[n - m1] == 0)
            ++m1;
    }
    const bool root0 = m0 > 0, root1 = m1 > 0;
    auto end_root = [](double t, std::size_t m) {
        return RootInterval{t, t,
                            m == 1 ? RootInterval::Kind::isolated : RootInterval::Kind::cluster,
                            int(m), m == 1};
    };
    if (root0)
        out.push_back(end_root(0, m0));

    // Pieces' patches live in a pool, recycled through a free list: the first slots on the
    // stack, more (rare) in a vector. It grows only when a piece is split (most calls of the
    // meshing isolate at once), and growing the vector moves its patches: they are addressed
    // by slot, and no reference is held across `take`.
    // The stack slots are constructed on first use (most calls split nothing).
    constexpr std::size_t local_slots = 6;
    struct LocalPool {
        alignas(Patch) unsigned char raw[local_slots * sizeof(Patch)];
        std::size_t made = 0;
        Patch* at(std::size_t k) { return std::launder(reinterpret_cast<Patch*>(raw)) + k; }
        ~LocalPool() {
            for (std::size_t k = 0; k < made; ++k)
                at(k)->~Patch();
        }
    } local_pool;
    std::vector<Patch> far_pool;
    std::size_t slots = 0;
    auto pool = [&](std::size_t slot) -> Patch& {
        return slot < local_slots ? *local_pool.at(slot) : far_pool[slot - local_slots];
    };
    SmallVector<std::size_t, 16> free_slots;
    auto take = [&]() {
        if (free_slots.empty()) {
            if (slots < local_slots) {
                new (local_pool.at(slots)) Patch();
                local_pool.made = slots + 1;
            } else {
                far_pool.emplace_back();
            }
            return slots++;
        }
        const std::size_t s = free_slots.back();
        free_slots.pop_back();
        return s;
    };
    SmallVector<Piece, 16> stack;
    stack.push_back({0.0, 1.0, 0, input_slot});
    // A patch that is zero within its radius on a long stretch (an identically vanishing
    // difference, say) would be cut down to cluster_width everywhere: past max_pieces the
    // pieces still open are reported as clusters.
    long processed = 0;
    while (!stack.empty()) {
        if (++processed > o.max_pieces) {
            for (const Piece& rest : stack)
                out.push_back({rest.a, rest.b, RootInterval::Kind::cluster, int(n), false});
            break;
        }
        const Piece piece = stack.back();
        stack.pop_back();
        const Patch& q = piece.slot == input_slot ? p : pool(piece.slot);
        struct Release {
            SmallVector<std::size_t, 16>& free_slots;
            std::size_t slot;
            ~Release() {
                if (slot != input_slot)
                    free_slots.push_back(slot);
            }
        } release{free_slots, piece.slot};
        // A proved root of f at an end of [0, 1] means f = t g (or (1 - t) g) there: the end
        // coefficient is exactly zero in every sub-piece that touches that end, and the other
        // coefficients are positive multiples of g's, so Descartes' rule runs on those.
        const bool at0 = piece.a == 0 && root0, at1 = piece.b == 1 && root1;
        const std::size_t first = at0 ? m0 : 0;
        const std::size_t last = at1 ? n - m1 : n;
        if (first > last)
            continue;
        const int v = max_variations(q.c, q.rad, first, last);
        if (v == 0)
            continue;
        bool all_certain = true, none_certain = true;
        for (std::size_t k = first; k <= last; ++k) {
            const bool certain = coef_sign(q.c[k], q.rad) != 0;
            all_certain = all_certain && certain;
            none_certain = none_certain && !certain;
        }
        if (all_certain && v == 1) {
            RootInterval r = refine(p, q, piece.a, piece.b, coef_sign(q.c[first], q.rad), o);
            // Still touching a proved end root: the two could not be told apart. One cluster
            // then holds both (the end's point entry is dropped when merging below).
            if ((at0 && r.lo == 0) || (at1 && r.hi == 1))
                r = {r.lo, r.hi, RootInterval::Kind::cluster, int(at0 ? m0 : m1) + 1, false};
            out.push_back(r);
            continue;
        }
        if (none_certain) {
            // The enclosure decides no coefficient here: no sub-piece can decide more, so the
            // piece is a cluster now (and the work limit stays for the pieces that can).
            out.push_back({piece.a, piece.b, RootInterval::Kind::cluster, v, false});
            continue;
        }
        if (piece.b - piece.a <= o.cluster_width || piece.bits >= 52) {
            out.push_back({piece.a, piece.b, RootInterval::Kind::cluster, v, false});
            continue;
        }
        const double m = 0.5 * (piece.a + piece.b);
        const std::size_t lo = take(), hi = take(); // may move the pool: q is read again
        split(piece.slot == input_slot ? p : pool(piece.slot), 0, pool(lo), pool(hi));
        stack.push_back({m, piece.b, piece.bits + 1, hi});
        stack.push_back({piece.a, m, piece.bits + 1, lo});
    }
    if (root1)
        out.push_back(end_root(1, m1));

    std::sort(out.begin(), out.end(), [](const RootInterval& x, const RootInterval& y) {
        return x.lo != y.lo ? x.lo < y.lo : x.hi < y.hi;
    });
    // Clusters that touch (a root sitting on a split point shows up on both sides) merge; a
    // proved end root inside a cluster is already counted by it.
    using Kind = RootInterval::Kind;
    auto point_in = [](const RootInterval& pt, const RootInterval& c) {
        return pt.lo == pt.hi && c.kind == Kind::cluster && c.lo <= pt.lo && pt.hi <= c.hi;
    };
    // In place: out[0, w) is the merged prefix.
    std::size_t w = 0;
    for (std::size_t k = 0; k < out.size(); ++k) {
        const RootInterval r = out[k];
        RootInterval* last = w > 0 ? &out[w - 1] : nullptr;
        if (last && point_in(*last, r)) {
            *last = r;
            continue;
        }
        if (last && point_in(r, *last))
            continue;
        if (last && last->kind == RootInterval::Kind::cluster &&
            r.kind == RootInterval::Kind::cluster && last->hi >= r.lo) {
            last->hi = std::max(last->hi, r.hi);
            // Each piece's bound counts the roots in it, so the sum bounds the union; a
            // nonzero polynomial of degree n has at most n roots.
            last->max_roots = std::min(last->max_roots + r.max_roots, int(n));
        } else {
            out[w++] = r;
        }
    }
    out.resize(w);
}

} // namespace algvor

#include "algebra/roots/isolate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace algvor {

namespace {

// -1, +1, or 0 for a coefficient whose sign the enclosure leaves open.
int coef_sign(double c, double rad) {
    if (rad == 0) return c > 0 ? 1 : (c < 0 ? -1 : 0);
    if (c > 0 && std::nextafter(c - rad, -INFINITY) > 0) return 1;
    if (c < 0 && std::nextafter(c + rad, INFINITY) < 0) return -1;
    return 0;
}

// Largest number of sign variations over sign choices for the undecided coefficients in
// c[first .. last]: a dynamic programme over the last sign taken.
int max_variations(const std::vector<double>& c, double rad, std::size_t first, std::size_t last) {
    const int neg_inf = -1000000;
    int best_pos = neg_inf, best_neg = neg_inf; // best count ending with + / with -
    bool started = false;
    for (std::size_t k = first; k <= last; ++k) {
        const int s = coef_sign(c[k], rad);
        // An exactly-zero coefficient (rad == 0, c == 0) does not count in Descartes' rule.
        if (s == 0 && rad == 0) continue;
        int np = neg_inf, nn = neg_inf;
        if (s >= 0) np = started ? std::max(best_pos, best_neg + 1) : 0;
        if (s <= 0) nn = started ? std::max(best_neg, best_pos + 1) : 0;
        best_pos = np;
        best_neg = nn;
        started = true;
    }
    return started ? std::max(best_pos, best_neg) : 0;
}

struct Piece {
    double a, b; // exact dyadic end points in [0, 1]
    int bits;    // a and b are multiples of 2^-bits
    Patch q;     // the patch over [a, b]
};

// Sign of the original patch at the unit parameter x, or 0 if undecided.
int value_sign(const Patch& p, double x) {
    const Interval v = evaluate_unit(p, &x);
    if (v.lo > 0) return 1;
    if (v.hi < 0) return -1;
    return 0;
}

RootInterval refine(const Patch& p, double a, double b, int bits, int sa, const IsolateOptions& o) {
    // Bisection: the invariant is sign(f(a)) = sa, sign(f(b)) = -sa, both certain.
    while (b - a > o.width && bits < 53) {
        const double m = 0.5 * (a + b); // exact: dyadic with bits + 1 <= 53 bits
        const int sm = value_sign(p, m);
        if (sm == 0) break;
        if (sm == sa)
            a = m;
        else
            b = m;
        ++bits;
    }
    return {a, b, RootInterval::Kind::isolated, 1, b - a <= o.width};
}

} // namespace

int max_sign_variations(const Patch& p) {
    if (p.nvars != 1) throw std::invalid_argument("max_sign_variations: a 1-variable patch is needed");
    return max_variations(p.c, p.rad, 0, p.c.size() - 1);
}

std::vector<RootInterval> isolate_roots(const Patch& p, const IsolateOptions& o) {
    if (p.nvars != 1) throw std::invalid_argument("isolate_roots: a 1-variable patch is needed");
    std::vector<RootInterval> out;
    const std::size_t n = std::size_t(p.deg[0]);
    if (p.rad == 0 && std::all_of(p.c.begin(), p.c.end(), [](double v) { return v == 0; })) {
        out.push_back({0, 1, RootInterval::Kind::cluster, int(n) + 1, false}); // the zero polynomial
        return out;
    }
    if (n == 0) {
        // A constant: no root if its sign is certain, else the enclosure admits zero.
        if (coef_sign(p.c[0], p.rad) == 0) out.push_back({0, 1, RootInterval::Kind::cluster, 0, false});
        return out;
    }
    // Exact roots at the ends: f(0) = c_0 and f(1) = c_n, exactly when rad == 0.
    const bool root0 = p.rad == 0 && p.c[0] == 0, root1 = p.rad == 0 && p.c[n] == 0;
    if (root0) out.push_back({0, 0, RootInterval::Kind::isolated, 1, true});

    std::vector<Piece> stack;
    stack.push_back({0.0, 1.0, 0, p});
    Patch lo, hi;
    while (!stack.empty()) {
        Piece piece = std::move(stack.back());
        stack.pop_back();
        const Patch& q = piece.q;
        // A proved root of f at an end of [0, 1] means f = t g (or (1 - t) g) there: the end
        // coefficient is exactly zero in every sub-piece that touches that end, and the other
        // coefficients are positive multiples of g's, so Descartes' rule runs on those.
        const std::size_t first = (piece.a == 0 && root0) ? 1 : 0;
        const std::size_t last = (piece.b == 1 && root1) ? n - 1 : n;
        if (first > last) continue;
        const int v = max_variations(q.c, q.rad, first, last);
        if (v == 0) continue;
        bool all_certain = true;
        for (std::size_t k = first; k <= last; ++k)
            all_certain = all_certain && coef_sign(q.c[k], q.rad) != 0;
        if (all_certain && v == 1) {
            out.push_back(refine(p, piece.a, piece.b, piece.bits, coef_sign(q.c[first], q.rad), o));
            continue;
        }
        if (piece.b - piece.a <= o.cluster_width || piece.bits >= 52) {
            out.push_back({piece.a, piece.b, RootInterval::Kind::cluster, v, false});
            continue;
        }
        const double m = 0.5 * (piece.a + piece.b);
        split(q, 0, lo, hi);
        stack.push_back({m, piece.b, piece.bits + 1, hi});
        stack.push_back({piece.a, m, piece.bits + 1, lo});
    }
    if (root1) out.push_back({1, 1, RootInterval::Kind::isolated, 1, true});

    std::sort(out.begin(), out.end(), [](const RootInterval& x, const RootInterval& y) { return x.lo < y.lo; });
    // Clusters that touch (a root sitting on a split point shows up on both sides) merge.
    std::vector<RootInterval> merged;
    for (const RootInterval& r : out) {
        if (!merged.empty() && merged.back().kind == RootInterval::Kind::cluster &&
            r.kind == RootInterval::Kind::cluster && merged.back().hi >= r.lo) {
            merged.back().hi = std::max(merged.back().hi, r.hi);
            // Each piece's bound counts the roots in it, so the sum bounds the union; a
            // nonzero polynomial of degree n has at most n roots.
            merged.back().max_roots = std::min(merged.back().max_roots + r.max_roots, int(n));
        } else {
            merged.push_back(r);
        }
    }
    return merged;
}

} // namespace algvor

// Bernstein kernels written once over an arithmetic policy.
//
// Contract
// - Every function here runs the textbook formula on the coefficients of a `Grid<A::num>`
//   with the arithmetic of the policy `A`; it does no error accounting of its own. With an
//   enclosing arithmetic (intervals, Arb balls) the results enclose the exact ones; with exact
//   rationals they are exact; with plain doubles they are approximations whose error the
//   caller bounds (bernstein/patch.hpp does, per operation).
// - Grids are Bernstein coefficients over the unit box [0,1]^nvars unless said otherwise.
//
// The policy interface (see IntervalArith in numeric/interval.hpp for one model):
//   using num;  zero(r); set(r, a); set_si(r, k); add(r, a, b); sub(r, a, b); mul(r, a, b);
//   mul_si(r, a, k); div_si(r, a, k); half_sum(r, a, b) = (a + b) / 2;
//   combine(r, a, s, b, t) = s a + t b.
#pragma once

#include "algebra/bernstein/grid.hpp"

#include <array>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace algvor::kernel {

/// Binomial coefficient C(n, k) for n <= max_degree (exact in a long and in a double).
inline long binomial(int n, int k) {
    if (k < 0 || k > n)
        return 0;
    if (k > n - k)
        k = n - k;
    long r = 1;
    for (int i = 1; i <= k; ++i)
        r = r * (n - k + i) / i;
    return r;
}

/// Scratch space for one line: on the stack for trivially copyable numbers (doubles,
/// intervals: no allocation on the subdivision's hot path), a vector otherwise.
template <class N> struct LineScratch {
    std::vector<N> v;
    explicit LineScratch(std::size_t n) : v(n) {}
    N& operator[](std::size_t i) { return v[i]; }
};
template <class N>
requires std::is_trivially_copyable_v<N>
struct LineScratch<N> {
    // Left uninitialised (a union member is not constructed): intervals have default member
    // initialisers, and zeroing 49 of them cost more than a quadratic's de Casteljau.
    union Storage {
        Storage() {}
        N v[max_degree + 1];
    } s;
    explicit LineScratch(std::size_t) {}
    N& operator[](std::size_t i) { return s.v[i]; }
};

/// de Casteljau split of every line along `axis` at parameter t (s = 1 - t), or at the
/// midpoint when `t` is null: lo and hi get the coefficients over [0, t] and [t, 1].
template <class A>
void split(const A& ar, const Grid<typename A::num>& in, int axis, const typename A::num* s,
           const typename A::num* t, Grid<typename A::num>& lo, Grid<typename A::num>& hi) {
    using N = typename A::num;
    lo.reshape(in.nvars, in.deg);
    hi.reshape(in.nvars, in.deg);
    const std::size_t n = std::size_t(in.deg[std::size_t(axis)]);
    const std::size_t st = in.stride(axis);
    if constexpr (std::is_trivially_copyable_v<N>) {
        if (n == 2 && !t) {
            // Quadratic lines at the midpoint (the common fields), unrolled: the same
            // operations in the same order as the loop below.
            for_each_line(in, axis, [&](std::size_t base) {
                const N c0 = in.c[base], c1 = in.c[base + st], c2 = in.c[base + 2 * st];
                N l1, m, l2;
                ar.half_sum(l1, c0, c1);
                ar.half_sum(m, c1, c2);
                ar.half_sum(l2, l1, m);
                lo.c[base] = c0;
                lo.c[base + st] = l1;
                lo.c[base + 2 * st] = l2;
                hi.c[base] = l2;
                hi.c[base + st] = m;
                hi.c[base + 2 * st] = c2;
            });
            return;
        }
    }
    LineScratch<N> w(n + 1);
    auto run = [&](auto step) {
        for_each_line(in, axis, [&](std::size_t base) {
            for (std::size_t i = 0; i <= n; ++i)
                ar.set(w[i], in.c[base + i * st]);
            ar.set(lo.c[base], w[0]);
            ar.set(hi.c[base + n * st], w[n]);
            for (std::size_t k = 1; k <= n; ++k) {
                for (std::size_t i = 0; i + k <= n; ++i)
                    step(w[i], w[i + 1]);
                ar.set(lo.c[base + k * st], w[0]);
                ar.set(hi.c[base + (n - k) * st], w[n - k]);
            }
        });
    };
    if (t)
        run([&](N& a, const N& b) { ar.combine(a, a, *s, b, *t); });
    else
        run([&](N& a, const N& b) { ar.half_sum(a, a, b); });
}

/// The grid on the side {u_axis = 0} (side = 0) or {u_axis = 1} (side = 1): the coefficients
/// with index 0 (resp. deg) along `axis`, a grid in one variable fewer. Exact in any arithmetic.
template <class N> Grid<N> restrict_to_side(const Grid<N>& in, int axis, int side) {
    std::array<int, max_vars> d{0, 0, 0};
    int m = 0;
    for (int a = 0; a < in.nvars; ++a)
        if (a != axis)
            d[std::size_t(m++)] = in.deg[std::size_t(a)];
    Grid<N> out(m > 0 ? m : 1, d);
    const std::size_t off = side ? std::size_t(in.deg[std::size_t(axis)]) * in.stride(axis) : 0;
    // Walk the input indices with i_axis fixed, in the output's axis-0-fastest order.
    std::size_t k = 0;
    const int d0 = in.deg[0], d1 = in.deg[1], d2 = in.deg[2];
    for (int i2 = 0; i2 <= (axis == 2 ? 0 : d2); ++i2)
        for (int i1 = 0; i1 <= (axis == 1 ? 0 : d1); ++i1)
            for (int i0 = 0; i0 <= (axis == 0 ? 0 : d0); ++i0)
                out.c[k++] = in.c[in.index(i0, i1, i2) + off];
    return out;
}

/// Derivative with respect to the unit parameter u_axis: degree n - 1, coefficients
/// n (b_{i+1} - b_i). A grid of degree 0 along axis has derivative 0 (kept at degree 0).
template <class A>
void derivative(const A& ar, const Grid<typename A::num>& in, int axis,
                Grid<typename A::num>& out) {
    const int n = in.deg[std::size_t(axis)];
    auto d = in.deg;
    d[std::size_t(axis)] = n > 0 ? n - 1 : 0;
    out.reshape(in.nvars, d);
    if (n == 0) {
        for (auto& v : out.c)
            ar.zero(v);
        return;
    }
    const std::size_t si = in.stride(axis), so = out.stride(axis);
    std::size_t line = 0;
    for_each_line(out, axis, [&](std::size_t ob) {
        // The input line with the same outer indices: recover them from the line counter.
        const std::size_t inner = line % so, outer = line / so;
        const std::size_t ib = outer * si * std::size_t(n + 1) + inner;
        for (int i = 0; i < n; ++i) {
            auto& r = out.c[ob + std::size_t(i) * so];
            ar.sub(r, in.c[ib + std::size_t(i + 1) * si], in.c[ib + std::size_t(i) * si]);
            ar.mul_si(r, r, n);
        }
        ++line;
    });
}

/// Degree elevation along `axis` to degree m >= deg[axis], one degree at a time:
/// b'_i = (i b_{i-1} + (n + 1 - i) b_i) / (n + 1).
template <class A>
void elevate(const A& ar, const Grid<typename A::num>& in, int axis, int m,
             Grid<typename A::num>& out) {
    using N = typename A::num;
    Grid<N> cur = in;
    N tmp, tmp2;
    while (cur.deg[std::size_t(axis)] < m) {
        const int n = cur.deg[std::size_t(axis)];
        auto d = cur.deg;
        d[std::size_t(axis)] = n + 1;
        Grid<N> next(cur.nvars, d);
        const std::size_t si = cur.stride(axis), so = next.stride(axis);
        std::size_t line = 0;
        for_each_line(next, axis, [&](std::size_t ob) {
            const std::size_t inner = line % so, outer = line / so;
            const std::size_t ib = outer * si * std::size_t(n + 1) + inner;
            for (int i = 0; i <= n + 1; ++i) {
                auto& r = next.c[ob + std::size_t(i) * so];
                if (i == 0) {
                    ar.set(r, cur.c[ib]);
                } else if (i == n + 1) {
                    ar.set(r, cur.c[ib + std::size_t(n) * si]);
                } else {
                    ar.mul_si(tmp, cur.c[ib + std::size_t(i - 1) * si], i);
                    ar.mul_si(tmp2, cur.c[ib + std::size_t(i) * si], n + 1 - i);
                    ar.add(r, tmp, tmp2);
                    ar.div_si(r, r, n + 1);
                }
            }
            ++line;
        });
        cur = std::move(next);
    }
    out = std::move(cur);
}

/// Elementwise r = a + b or a - b of two grids of one shape.
template <class A>
void add(const A& ar, const Grid<typename A::num>& a, const Grid<typename A::num>& b, bool minus,
         Grid<typename A::num>& out) {
    out.reshape(a.nvars, a.deg);
    for (std::size_t k = 0; k < a.c.size(); ++k) {
        if (minus)
            ar.sub(out.c[k], a.c[k], b.c[k]);
        else
            ar.add(out.c[k], a.c[k], b.c[k]);
    }
}

/// Value at the unit-box point t (s[a] = 1 - t[a]) by de Casteljau along each axis in turn.
template <class A>
typename A::num evaluate(const A& ar, const Grid<typename A::num>& in, const typename A::num* s,
                         const typename A::num* t) {
    using N = typename A::num;
    GridStorage<N> w(in.c);
    std::size_t len = w.size();
    for (int a = 0; a < in.nvars; ++a) {
        const std::size_t n = std::size_t(in.deg[std::size_t(a)]);
        const std::size_t lines = len / (n + 1);
        // Axis a is the fastest of what is left: line j holds w[j (n+1) ... j (n+1) + n].
        for (std::size_t j = 0; j < lines; ++j) {
            N* b = &w[j * (n + 1)];
            for (std::size_t k = 1; k <= n; ++k)
                for (std::size_t i = 0; i + k <= n; ++i)
                    ar.combine(b[i], b[i], s[a], b[i + 1], t[a]);
            ar.set(w[j], b[0]);
        }
        len = lines;
    }
    return w[0];
}

/// From monomial coefficients (grid of coefficients of x0^i0 x1^i1 x2^i2) to Bernstein
/// coefficients over the box with lower corners lo[a] and widths w[a], of the same degrees:
/// per axis, the Taylor shift p(lo + w u) by Horner, then b_i = sum_k C(i,k)/C(n,k) q_k.
template <class A>
void power_to_bernstein(const A& ar, const Grid<typename A::num>& power, const typename A::num* lo,
                        const typename A::num* w, Grid<typename A::num>& out) {
    using N = typename A::num;
    out = power;
    N tmp, tmp2;
    for (int a = 0; a < power.nvars; ++a) {
        const int n = power.deg[std::size_t(a)];
        const std::size_t st = out.stride(a);
        LineScratch<N> q(std::size_t(n) + 1), b(std::size_t(n) + 1);
        for_each_line(out, a, [&](std::size_t base) {
            if (n == 2) {
                // The quadratic fields' lines (every field's patch over the domain): the
                // loops below written out, the same operations in the same order (the
                // binomials C(i, k) and C(2, k) as constants).
                N* c = &out.c[base];
                ar.zero(q[0]), ar.zero(q[1]), ar.zero(q[2]);
                ar.mul(tmp, q[0], lo[a]), ar.add(q[0], tmp, c[2 * st]);
                ar.mul(tmp, q[1], lo[a]), ar.mul(tmp2, q[0], w[a]), ar.add(q[1], tmp, tmp2);
                ar.mul(tmp, q[0], lo[a]), ar.add(q[0], tmp, c[st]);
                ar.mul(tmp, q[2], lo[a]), ar.mul(tmp2, q[1], w[a]), ar.add(q[2], tmp, tmp2);
                ar.mul(tmp, q[1], lo[a]), ar.mul(tmp2, q[0], w[a]), ar.add(q[1], tmp, tmp2);
                ar.mul(tmp, q[0], lo[a]), ar.add(q[0], tmp, c[0]);
                auto term = [&](N& bi, int k, long cik) {
                    ar.mul_si(tmp, q[std::size_t(k)], cik);
                    ar.div_si(tmp, tmp, k == 1 ? 2 : 1);
                    ar.add(bi, bi, tmp);
                };
                ar.zero(b[0]), term(b[0], 0, 1);
                ar.zero(b[1]), term(b[1], 0, 1), term(b[1], 1, 1);
                ar.zero(b[2]), term(b[2], 0, 1), term(b[2], 1, 2), term(b[2], 2, 1);
                ar.set(c[0], b[0]), ar.set(c[st], b[1]), ar.set(c[2 * st], b[2]);
                return;
            }
            // Horner: q <- q (lo + w u) + coef_k, from the leading coefficient down.
            for (int j = 0; j <= n; ++j)
                ar.zero(q[std::size_t(j)]);
            for (int k = n; k >= 0; --k) {
                for (int j = n - k; j >= 1; --j) {
                    ar.mul(tmp, q[std::size_t(j)], lo[a]);
                    ar.mul(tmp2, q[std::size_t(j - 1)], w[a]);
                    ar.add(q[std::size_t(j)], tmp, tmp2);
                }
                ar.mul(tmp, q[0], lo[a]);
                ar.add(q[0], tmp, out.c[base + std::size_t(k) * st]);
            }
            for (int i = 0; i <= n; ++i) {
                ar.zero(b[std::size_t(i)]);
                for (int k = 0; k <= i; ++k) {
                    ar.mul_si(tmp, q[std::size_t(k)], binomial(i, k));
                    ar.div_si(tmp, tmp, binomial(n, k));
                    ar.add(b[std::size_t(i)], b[std::size_t(i)], tmp);
                }
            }
            for (int i = 0; i <= n; ++i)
                ar.set(out.c[base + std::size_t(i) * st], b[std::size_t(i)]);
        });
    }
}

} // namespace algvor::kernel

#include "src/mesh/leaf.hpp"

#include "algebra/numeric/interval_ops.hpp"
#include "algebra/numeric/rounding.hpp"
#include "algebra/roots/isolate.hpp"
#include "certify/ladder/ball_krawczyk.hpp"
#include "src/fields/difference.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <type_traits>
#include <utility>

namespace algvor {

namespace {

// Which variable a side fixes, and at which end.
int fixed_axis(int side) {
    return side == bottom || side == top ? 1 : 0;
}
int side_end(int side) {
    return side == right || side == top ? 1 : 0;
}

// (min_bound and max_bound in one pass: the same values.)
Interval bounds(const Patch& p) {
    Interval r;
    algvor::bounds(p, r.lo, r.hi);
    return r;
}

// Enclosure of -n / d for d of certain sign: the slope of a graph g' = -b_x / b_y.
Interval neg_quotient(Interval n, Interval d) {
    UpwardRounding g;
    return ineg(idiv(n, d));
}

// A k x k table of one leaf's fields, t[i][j]: inline for up to four fields (the usual leaf;
// a table of vectors was about a third of the allocations of the whole diagram), on the heap
// beyond. Only the k x k entries are made (most leaves have two or three fields).
template <class T> class Table {
  public:
    /// Entries T() (a default patch is cheaper to make than a copy of one).
    explicit Table(std::size_t k) : k_(k) {
        if (k * k > small) {
            big_.resize(k * k);
            base_ = big_.data();
        } else {
            for (std::size_t i = 0; i < k * k; ++i)
                new (inline_at(i)) T();
            base_ = inline_at(0);
        }
    }
    Table(std::size_t k, const T& init) : k_(k) {
        if (k * k > small) {
            big_.assign(k * k, init);
            base_ = big_.data();
        } else {
            for (std::size_t i = 0; i < k * k; ++i)
                new (inline_at(i)) T(init);
            base_ = inline_at(0);
        }
    }
    ~Table() {
        if (k_ * k_ <= small)
            for (std::size_t i = 0; i < k_ * k_; ++i)
                inline_at(i)->~T();
    }
    Table(const Table&) = delete;
    Table& operator=(const Table&) = delete;
    T* operator[](std::size_t i) { return base_ + i * k_; }
    const T* operator[](std::size_t i) const { return base_ + i * k_; }

  private:
    static constexpr std::size_t small = 16;
    T* inline_at(std::size_t i) { return std::launder(reinterpret_cast<T*>(raw_)) + i; }
    const T* inline_at(std::size_t i) const {
        return std::launder(reinterpret_cast<const T*>(raw_)) + i;
    }
    std::size_t k_;
    T* base_; // the first entry, inline or in big_ (the table is neither copied nor moved)
    alignas(T) unsigned char raw_[small * sizeof(T)];
    std::vector<T> big_;
};

// Pushes b's four quadrants, split at the midpoints (exact for the subdivision's dyadic
// boxes; any double between the ends would do: the quadrants cover b). False, pushing
// nothing, when b is at the resolution of doubles.
bool push_quadrants(const Box& b, std::vector<Box>& stack) {
    const double mx = 0.5 * (b.lo[0] + b.hi[0]), my = 0.5 * (b.lo[1] + b.hi[1]);
    if (!(b.lo[0] < mx && mx < b.hi[0] && b.lo[1] < my && my < b.hi[1]))
        return false;
    for (int q = 0; q < 4; ++q) {
        Box c = b;
        (q & 1 ? c.lo[0] : c.hi[0]) = mx;
        (q & 2 ? c.lo[1] : c.hi[1]) = my;
        stack.push_back(c);
    }
    return true;
}

struct Krawczyk {
    enum Result { unique, none, undecided } result = undecided;
    double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
};

// Krawczyk test for F = (p, q) on the box, with the Jacobian enclosed by the derivative
// patches' bounds over the whole box (valid for every sub-box, so the iteration X <- K(X) n X
// may reuse it).
// F(m, out) writes enclosures of the two components at the point m.
// `F_upward` says that F_at gives the same results when called in upward rounding (closed
// forms that set it themselves: affine_value): then it runs under the step's own guard (one
// rounding-mode switch per step, not three).
template <class Eval>
Krawczyk krawczyk(const Eval& F_at, const Box& box, const Interval J[2][2],
                  bool F_upward = false) {
    // Y = inverse of the midpoint Jacobian (any matrix is valid; a good one contracts).
    const double a = J[0][0].mid(), b = J[0][1].mid(), c = J[1][0].mid(), d = J[1][1].mid();
    const double det = a * d - b * c;
    Krawczyk r;
    if (!std::isfinite(det) || det == 0)
        return r;
    const double Y[2][2] = {{d / det, -b / det}, {-c / det, a / det}};
    Interval X[2] = {{box.lo[0], box.hi[0]}, {box.lo[1], box.hi[1]}};
    // K(X) = m - Y F(m) + (I - Y J)(X - m), in interval arithmetic. I - Y J is the same in
    // every step (Y and J are): made in the first, under its guard.
    Interval M[2][2];
    bool have_M = false;
    auto K_of = [&](Interval K[2]) {
        const double m[2] = {X[0].mid(), X[1].mid()};
        Interval F[2];
        if (!F_upward)
            F_at(m, F);
        UpwardRounding g;
        if (F_upward)
            F_at(m, F);
        // (iops: the inline operations of iadd, isub, imul, under the guard; out of line they
        // were a seventh of the test's instructions, random anisotropic n = 1000 179.7M ->
        // 154.4M.)
        using iops::add, iops::mul, iops::sub;
        if (!have_M) {
            for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 2; ++j) {
                    const Interval s = add(mul(Interval::point(Y[i][0]), J[0][j]),
                                           mul(Interval::point(Y[i][1]), J[1][j]));
                    M[i][j] = sub(Interval::point(i == j ? 1.0 : 0.0), s);
                }
            have_M = true;
        }
        const Interval dX[2] = {sub(X[0], Interval::point(m[0])), sub(X[1], Interval::point(m[1]))};
        for (int i = 0; i < 2; ++i) {
            const Interval yf =
                add(mul(Interval::point(Y[i][0]), F[0]), mul(Interval::point(Y[i][1]), F[1]));
            K[i] = add(sub(Interval::point(m[i]), yf), add(mul(M[i][0], dX[0]), mul(M[i][1], dX[1])));
        }
    };
    Interval K[2];
    K_of(K);
    if (K[0].hi < X[0].lo || K[0].lo > X[0].hi || K[1].hi < X[1].lo || K[1].lo > X[1].hi) {
        r.result = Krawczyk::none; // every zero in X lies in K(X), which misses X
        return r;
    }
    if (!(K[0].lo > X[0].lo && K[0].hi < X[0].hi && K[1].lo > X[1].lo && K[1].hi < X[1].hi))
        return r;
    // K(X) inside the interior of X: exactly one zero in X. Contract towards it (J encloses the
    // Jacobian on every sub-box, so the same J serves).
    for (int iter = 0; iter < 60; ++iter) {
        const Interval N[2] = {{std::max(K[0].lo, X[0].lo), std::min(K[0].hi, X[0].hi)},
                               {std::max(K[1].lo, X[1].lo), std::min(K[1].hi, X[1].hi)}};
        const bool progress =
            N[0].lo > X[0].lo || N[0].hi < X[0].hi || N[1].lo > X[1].lo || N[1].hi < X[1].hi;
        X[0] = N[0];
        X[1] = N[1];
        if (!progress)
            break;
        K_of(K);
    }
    r.result = Krawczyk::unique;
    r.x_lo = X[0].lo, r.x_hi = X[0].hi, r.y_lo = X[1].lo, r.y_hi = X[1].hi;
    return r;
}

// The Krawczyk test for the vertex of three explicit fields on a box, from their patches
// over that box.
Krawczyk krawczyk_on(const Field* const f[3], const Box& b) {
    Patch d[2];
    Interval J[2][2];
    for (std::size_t c = 0; c < 2; ++c) {
        d[c] = sub(f[0]->on_box(b), f[c + 1]->on_box(b));
        for (int a = 0; a < 2; ++a)
            J[c][a] = bounds(derivative(d[c], a, b.width(a)));
    }
    auto F = [&](const double* m, Interval out[2]) {
        for (std::size_t c = 0; c < 2; ++c)
            out[c] = evaluate(d[c], b, m);
    };
    return krawczyk(F, b, J);
}

// f_a - f_b for two fields of one linear family (Field::affine): exactly da x + db y + dc,
// the enclosed differences of their affine parts. Its gradient is (da, db) everywhere, its
// value at a point is enclosed in closed form (no patch evaluation).
struct AffineDifference {
    Interval da, db, dc;
};
Interval affine_value(const AffineDifference& d, double x, double y) {
    UpwardRounding guard;
    return iops::add(iops::add(iops::mul(d.da, Interval::point(x)), iops::mul(d.db, Interval::point(y))),
                     d.dc);
}

// iops::div(a, b) for b of certain sign, under the guard: the same interval from the two
// quotients that bound it instead of all eight (a division costs several cycles; a linear
// pair takes five, a vertex two). Rounding upward is monotone, so the largest of iops::div's
// rounded quotients is the rounding of the largest exact one, which is the one picked here
// (b > 0: a.hi / b.lo for a.hi >= 0, else a.hi / b.hi; b < 0: a.lo over b.lo or b.hi; the
// lower end likewise from -a.lo or -a.hi). With finite ends no quotient is NaN, and equal
// values are the same double unless they are zeros of either sign, which iops::div's
// std::max orders: where an end is not finite or a picked bound is zero, iops::div itself.
[[gnu::always_inline]] inline Interval div_signed(const Interval& a, const Interval& b) {
    if (std::isfinite(a.lo + a.hi + b.lo + b.hi)) {
        const double na = -a.lo, nb = -a.hi;
        double hi, nlo;
        if (b.lo > 0) {
            hi = a.hi / (a.hi >= 0 ? b.lo : b.hi);
            nlo = na / (na >= 0 ? b.lo : b.hi);
        } else if (b.hi < 0) {
            hi = a.lo / (a.lo >= 0 ? b.lo : b.hi);
            nlo = nb / (nb >= 0 ? b.lo : b.hi);
        } else {
            return iops::div(a, b);
        }
        if ((hi > 0 || hi < 0) && (nlo > 0 || nlo < 0))
            return {-nlo, hi};
    }
    return iops::div(a, b);
}

// The vertex of three fields of one linear family, where b_01 = f_0 - f_1 and b_02 = f_0 - f_2
// are the affine functions p and q: the solution of a 2 x 2 linear system with enclosed
// coefficients, by Cramer's rule in interval arithmetic. Each formula evaluated on the
// enclosures encloses its value for every choice of coefficients inside them, so the
// exact vertex lies in (x, y); with a determinant of certain sign it is the only common
// zero in the plane: unique in the box when (x, y) lies inside the box's interior, none
// when it misses the closed box. Otherwise (a vertex next to the boundary, nearly parallel
// bisectors) undecided, and the Krawczyk test takes over. (The test's iterations, each a
// dozen interval operations, cost 2% of random point n = 800.)
Krawczyk linear_vertex(const AffineDifference& p, const AffineDifference& q, const Box& box) {
    Krawczyk r;
    UpwardRounding guard;
    // (iops: the inline operations of imul, isub, idiv, under the guard.)
    const Interval det = iops::sub(iops::mul(p.da, q.db), iops::mul(p.db, q.da));
    if (det.contains_zero())
        return r;
    const Interval x = div_signed(iops::sub(iops::mul(p.db, q.dc), iops::mul(p.dc, q.db)), det),
                   y = div_signed(iops::sub(iops::mul(p.dc, q.da), iops::mul(p.da, q.dc)), det);
    if (x.hi < box.lo[0] || x.lo > box.hi[0] || y.hi < box.lo[1] || y.lo > box.hi[1]) {
        r.result = Krawczyk::none;
    } else if (x.lo > box.lo[0] && x.hi < box.hi[0] && y.lo > box.lo[1] && y.hi < box.hi[1]) {
        r.result = Krawczyk::unique;
        r.x_lo = x.lo, r.x_hi = x.hi, r.y_lo = y.lo, r.y_hi = y.hi;
    }
    return r;
}

// The bisector of two fields of one linear family on a box, in closed form: their difference
// d (exactly da x + db y + dc), whether it is a line (da or db of certain sign), its slope
// -da / db (or -db / da, over the axis of db's certain sign) and its zeros on the sides: on
// each side none, one (its enclosure in closed form), or left to the root isolation of the
// difference's patch on the side.
struct LinearPair {
    AffineDifference d;
    bool linear = false;
    Interval slope;
    /// Of the sides in `ones`: the zero's free coordinate (its enclosure). (Not initialised:
    /// read only there.)
    struct {
        double lo, hi;
    } side_at[4];
    /// Bit `side` set: one zero there, in closed form (ones); left to the isolation
    /// (isolates); in neither: none. (Not a line: all left to the isolation.)
    unsigned char ones = 0, isolates = 15;
};
// (Under the caller's UpwardRounding: one rounding-mode switch for the differences, their
// slopes and their zeros on the sides, each switch costing more than the arithmetic; the
// differences' intervals as iops::sub makes them, the zeros' quotients as iops::div, by
// div_signed.)
[[gnu::always_inline]] inline void linear_pair_upward(const AffinePart& A, const AffinePart& B,
                                                      const Box& box, LinearPair& r) {
    AffineDifference& ad = r.d;
    ad = {iops::sub(A.a, B.a), iops::sub(A.b, B.b), iops::sub(A.c, B.c)};
    const bool a_signed = ad.da.lo > 0 || ad.da.hi < 0, b_signed = ad.db.lo > 0 || ad.db.hi < 0;
    r.linear = a_signed || b_signed;
    if (!r.linear)
        return;
    r.slope = b_signed ? iops::neg(div_signed(ad.da, ad.db)) : iops::neg(div_signed(ad.db, ad.da));
    // On the side x_fa = c the difference is exactly S t + (F c + dc) in the free coordinate
    // t, S and F the enclosed coefficients of the free and the fixed axis (da or db). S of
    // certain sign: the line crosses the side's line once, at t* = -(F c + dc) / S, enclosed
    // here for every choice of the coefficients in their enclosures, so the enclosure holds
    // the one zero of the exact difference on the line. Inside the open side: that zero, the
    // only one on the closed side; off the closed side: none there. Anything else (S
    // enclosing 0, the enclosure touching a corner) is left to the patch's isolation.
    // (The sides by the axis of S: bottom and top have S = da, right and left S = db.)
    unsigned ones = 0, isolates = 15;
    auto on_side = [&](int side, const Interval& S, const Interval& F, double c,
                       std::size_t fr) {
        const Interval t = iops::neg(div_signed(iops::add(iops::mul_point(F, c), ad.dc), S));
        if (t.hi < box.lo[fr] || t.lo > box.hi[fr]) {
            isolates &= ~(1u << side);
        } else if (t.lo > box.lo[fr] && t.hi < box.hi[fr]) {
            r.side_at[side] = {t.lo, t.hi};
            ones |= 1u << side;
            isolates &= ~(1u << side);
        }
    };
    if (a_signed) {
        on_side(bottom, ad.da, ad.db, box.lo[1], 0);
        on_side(top, ad.da, ad.db, box.hi[1], 0);
    }
    if (b_signed) {
        on_side(right, ad.db, ad.da, box.hi[0], 1);
        on_side(left, ad.db, ad.da, box.lo[0], 1);
    }
    r.ones = (unsigned char)ones;
    r.isolates = (unsigned char)isolates;
}
[[gnu::always_inline]] inline void linear_pair(const AffinePart& A, const AffinePart& B,
                                               const Box& box, LinearPair& r) {
    UpwardRounding guard;
    linear_pair_upward(A, B, box, r);
}

// A zero's enclosure along `axis`: the side's fixed coordinate, or the zero's along the side.
[[gnu::always_inline]] inline Interval zero_coord(const LeafZero& z, int axis, const Box& box) {
    const int fa = fixed_axis(z.side);
    if (fa == axis) {
        const double c = side_end(z.side) ? box.hi[std::size_t(fa)] : box.lo[std::size_t(fa)];
        return {c, c};
    }
    return {z.u_lo, z.u_hi};
}

// order_along_axis for two zeros: the insertion sort's one step.
[[gnu::always_inline]] inline bool order_two(LeafZero* zs, int axis, const Box& box) {
    Interval a = zero_coord(zs[0], axis, box), b = zero_coord(zs[1], axis, box);
    if (b.lo < a.lo) {
        std::swap(zs[0], zs[1]);
        std::swap(a, b);
    }
    return a.hi < b.lo;
}

// Orders one bisector's zeros on the sides along its graph axis and tells whether they pair
// consecutively into arcs: arcs of a graph occupy disjoint ranges of the axis, so the
// enclosures there (a side's fixed coordinate, or the zero's along the side) must be disjoint
// and their number even. (Sorted by insertion: a few zeros. Where they pass, the order by lower
// ends is the one strictly increasing order, whichever sort made it.)
bool order_along_axis(LeafZero* zs, std::size_t n, int axis, const Box& box) {
    auto coord = [&](const LeafZero& z) { return zero_coord(z, axis, box); };
    if (n % 2)
        return false;
    if (n == 2) // one arc (most bisectors in most leaves)
        return order_two(zs, axis, box);
    for (std::size_t t = 1; t < n; ++t) {
        const LeafZero z = zs[t];
        const double lo = coord(z).lo;
        std::size_t u = t;
        for (; u > 0 && lo < coord(zs[u - 1]).lo; --u)
            zs[u] = zs[u - 1];
        zs[u] = z;
    }
    for (std::size_t t = 1; t < n; ++t)
        if (!(coord(zs[t - 1]).hi < coord(zs[t]).lo))
            return false;
    return true;
}

// On each of the three bisectors the vertex (kr, unique) splits the one arc whose graph-axis
// range holds it into two halves that end there (z1 = -1); the other arcs stay. False when
// the vertex is too close to an arc's end to tell, or a bisector does not pass through it
// exactly once.
// (Pair: LeafPair, or linear_leaf's PairData, each with its axis; Arcs: a SmallVector, or
// linear_leaf's ArcSink, each with push_back.)
template <class Pair, class Arcs>
bool split_at_vertex(const Krawczyk& kr, const Box& box, const Pair* pairs,
                     const LeafZero* zeros, const LeafArc* arcs_in, std::size_t n_arcs,
                     Arcs& arcs) {
    int halves[3] = {0, 0, 0}; // by pair (arcs_in has none)
    for (std::size_t t = 0; t < n_arcs; ++t) {
        const LeafArc& a = arcs_in[t];
        const Pair& lp = pairs[std::size_t(a.pair)];
        const double vlo = lp.axis == 0 ? kr.x_lo : kr.y_lo, vhi = lp.axis == 0 ? kr.x_hi : kr.y_hi;
        auto coord = [&](const LeafZero& z, bool upper) {
            const int fa = fixed_axis(z.side);
            if (fa == lp.axis)
                return side_end(z.side) ? box.hi[std::size_t(fa)] : box.lo[std::size_t(fa)];
            return upper ? z.u_hi : z.u_lo;
        };
        const LeafZero &z0 = zeros[std::size_t(a.z0)], &z1 = zeros[std::size_t(a.z1)];
        const double lo = coord(z0, true), hi = coord(z1, false);
        if (vlo > lo && vhi < hi) {
            arcs.push_back({a.pair, a.z0, -1});
            arcs.push_back({a.pair, a.z1, -1});
            halves[a.pair] += 2;
        } else if (vhi < coord(z0, false) || vlo > coord(z1, true)) {
            arcs.push_back(a);
        } else {
            return false;
        }
    }
    return halves[0] == 2 && halves[1] == 2 && halves[2] == 2;
}

// Whether every coefficient of the 2-variable patch p on a side (the row that
// restrict_to_side(p, axis, side) takes) is of one certain sign, |c| > rad: isolate_roots
// finds no zero there then (its first test), and the side's patch need not be made (most
// sides of most leaves).
bool one_sign_on_side(const Patch& p, int axis, int side) {
    const int free = 1 - axis;
    const std::size_t n = std::size_t(p.deg[std::size_t(free)]);
    const std::size_t st = p.stride(free);
    const std::size_t off = side ? std::size_t(p.deg[std::size_t(axis)]) * p.stride(axis) : 0;
    const double* c = p.c.data();
    const double r = p.rad;
    const bool pos = c[off] > r;
    if (!pos && !(-c[off] > r))
        return false;
    for (std::size_t i = 1; i <= n; ++i) {
        const double v = c[off + i * st];
        if (pos ? !(v > r) : !(-v > r))
            return false;
    }
    return true;
}

Box grown_box(const Box& box) {
    Box big = box;
    for (std::size_t a = 0; a < 2; ++a) {
        const double g = 0.25 * box.width(int(a)); // exact: boxes are dyadic
        big.lo[a] -= g;
        big.hi[a] += g;
    }
    return big;
}

// The test on the box grown by a quarter of its sides, read for the box: a unique zero there,
// contracted to its tight enclosure, lies inside the box (unique), outside it (none), or
// still on its boundary (undecided).
Krawczyk grown_krawczyk(const Field* const f[3], const Box& box) {
    const Krawczyk kb = krawczyk_on(f, grown_box(box));
    Krawczyk r;
    if (kb.result == Krawczyk::none) {
        r.result = Krawczyk::none;
    } else if (kb.result == Krawczyk::unique) {
        if (kb.x_lo > box.lo[0] && kb.x_hi < box.hi[0] && kb.y_lo > box.lo[1] &&
            kb.y_hi < box.hi[1])
            r = kb;
        else if (kb.x_hi < box.lo[0] || kb.x_lo > box.hi[0] || kb.y_hi < box.lo[1] ||
                 kb.y_lo > box.hi[1])
            r.result = Krawczyk::none;
    }
    return r;
}

// The vertex test on sub-boxes of the box (quadrants, adaptively, at most `budget`): each is
// excluded by a difference of certain sign, or decided by the Krawczyk test on it or on its
// grown copy. Unique when exactly one sub-box holds a zero (sub-boxes' interiors are
// disjoint, and a zero found is inside one's interior), none when none does; undecided when
// two do (two vertices: the leaf cannot mesh them) or some sub-box stays undecided. For a
// vertex whose bisectors meet at a small angle, next to the box: the Jacobian's spread over
// the whole box defeats the test on it, not on smaller boxes.
Krawczyk subbox_krawczyk(const Field* const f[3], const Box& box, int budget) {
    Krawczyk found;
    found.result = Krawczyk::none;
    std::vector<Box> stack{box};
    while (!stack.empty()) {
        if (budget-- <= 0)
            return {};
        const Box b = stack.back();
        stack.pop_back();
        const Patch p[3] = {f[0]->on_box(b), f[1]->on_box(b), f[2]->on_box(b)};
        if (sign_of_difference(p[0], p[1]) != Sign::unknown ||
            sign_of_difference(p[0], p[2]) != Sign::unknown ||
            sign_of_difference(p[1], p[2]) != Sign::unknown)
            continue; // the three fields are not equal anywhere in b
        Krawczyk k = krawczyk_on(f, b);
        if (k.result == Krawczyk::undecided)
            k = grown_krawczyk(f, b);
        if (k.result == Krawczyk::none)
            continue;
        if (k.result == Krawczyk::unique) {
            if (found.result == Krawczyk::unique)
                return {}; // a second zero
            found = k;
            continue;
        }
        if (!push_quadrants(b, stack))
            return {};
    }
    return found;
}

// The sign of D = f_a - f_b in the box off one of its sides, where D vanishes on that whole
// side (tied_on_segment: a bisector on a split line) and its partial derivative across the side
// has a certain sign over the box: then D = -(integral of that derivative from the point to
// the side) has that certain sign everywhere else in the closed box (0 on the side only). The
// field that is larger there is minimal in the box on the side alone, a set of no area: the
// cell boundary along the side is the segment envelope's (segments.hpp, ties), so the field
// is dropped as dominated. Unknown when no side is such.
Sign sign_off_tied_side(const Field& a, const Field& b, const Box& box, const BoxEnclosure& e) {
    for (int fa = 0; fa < 2; ++fa) {
        const Interval& g = e.gradient[std::size_t(fa)];
        if (!(g.lo > 0 || g.hi < 0))
            continue;
        const int gs = g.lo > 0 ? 1 : -1;
        for (int end = 0; end < 2; ++end) {
            const double c = end ? box.hi[std::size_t(fa)] : box.lo[std::size_t(fa)];
            {
                // The mean-value form on that side first (no value needed): most sides of
                // most boxes are far from any zero of D.
                const std::array<double, 2> m = box_centre(box);
                UpwardRounding guard;
                const std::size_t fr = std::size_t(1 - fa);
                Interval side = iadd(e.centre_value,
                                     imul(g, isub(Interval::point(c), Interval::point(m[std::size_t(fa)]))));
                side = iadd(side, imul(e.gradient[fr], isub(Interval{box.lo[fr], box.hi[fr]},
                                                            Interval::point(m[fr]))));
                if (side.lo > 0 || side.hi < 0)
                    continue;
            }
            const double u = 0.5 * (box.lo[std::size_t(1 - fa)] + box.hi[std::size_t(1 - fa)]);
            const Interval v = fa == 0 ? difference_value(a, b, c, u) : difference_value(a, b, u, c);
            if (v.lo > 0 || v.hi < 0 ||
                !tied_on_segment(a, b, fa, c, box.lo[std::size_t(1 - fa)],
                                 box.hi[std::size_t(1 - fa)]))
                continue;
            // On the high side x = hi: D(x) = -int_x^hi D_x, of sign -gs; on the low side +gs.
            const int s = end ? -gs : gs;
            return s > 0 ? Sign::positive : Sign::negative;
        }
    }
    return Sign::unknown;
}

// The same for two explicit fields, from their patch difference d over the box: a side on
// which every Bernstein coefficient of d encloses 0 (the restriction to a side is that row of
// the grid, so D may vanish on the whole side), D proved to vanish identically on the side's
// line (tied_on_line: the exact polynomials restricted to it), and the partial derivative
// across the side of certain sign over the box. Curved explicit fields mirrored about a split
// line or the domain's boundary (l_4 sites, polynomial fields): without it every box along
// the line failed its side's root isolation (a zero on the whole side) down to eps. Straight
// bisectors too (two points, or Moebius sites of equal v, mirrored about a split line) where
// the caller asks: in leaves of one linear family the exact leaves mesh such ties
// (degenerate.cpp); beside a field of another family nothing did, and the pair's vertex was
// left `unresolved` (tests/src/affine_side_tie_test).
Sign sign_off_tied_side(const Field& a, const Field& b, const Box& box, const Patch& d) {
    for (int fa = 0; fa < 2; ++fa)
        for (int end = 0; end < 2; ++end) {
            // That row in place (no patch built: this runs on every leaf's explicit pairs),
            // corners first (most sides of most boxes are far from any zero of D).
            const int n_fixed = d.deg[std::size_t(fa)], n_free = d.deg[std::size_t(1 - fa)];
            const int i_fixed = end ? n_fixed : 0;
            auto coef = [&](int t) {
                return fa == 0 ? d.at(i_fixed, t) : d.at(t, i_fixed);
            };
            bool vanishes = std::fabs(coef(0)) <= d.rad && std::fabs(coef(n_free)) <= d.rad;
            for (int t = 1; t < n_free && vanishes; ++t)
                vanishes = std::fabs(coef(t)) <= d.rad;
            if (!vanishes)
                continue;
            const Interval g = bounds(derivative(d, fa, box.width(fa)));
            if (!(g.lo > 0 || g.hi < 0))
                continue;
            const double c = end ? box.hi[std::size_t(fa)] : box.lo[std::size_t(fa)];
            if (!tied_on_line(a, b, fa, c))
                continue;
            const int gs = g.lo > 0 ? 1 : -1;
            const int s = end ? -gs : gs;
            return s > 0 ? Sign::positive : Sign::negative;
        }
    return Sign::unknown;
}

// Whether field d lies above the lower envelope of `others` on the whole closed box, shown
// on sub-boxes that each have one field certainly below d (their double patches' difference
// of certain sign). That is the dominance test by the envelope, not by one field: a field
// whose bisectors with three others cross next to their vertex (a near-degenerate quadruple)
// is below each of them somewhere in the box, yet never minimal. False when some sub-box has
// d below all the others (d is minimal there) or after `budget` sub-boxes.
bool above_envelope(const Field& d, const std::vector<const Field*>& others, const Box& box,
                    int budget) {
    std::vector<Box> stack{box};
    std::vector<Patch> po(others.size());
    Patch pd;
    while (!stack.empty()) {
        if (budget-- <= 0)
            return false;
        const Box b = stack.back();
        stack.pop_back();
        d.on_box_into(b, pd);
        bool above_one = false, below_all = true;
        for (std::size_t j = 0; j < others.size() && !above_one; ++j) {
            others[j]->on_box_into(b, po[j]);
            const Sign s = sign_of_difference(pd, po[j]);
            above_one = s == Sign::positive;
            below_all = below_all && s == Sign::negative;
        }
        if (above_one)
            continue;
        if (below_all)
            return false;
        if (!push_quadrants(b, stack))
            return false;
    }
    return true;
}

// Drops the fields that are never minimal in the box: f_i - f_j > 0 on the whole box drops i
// (sgn[i][j], i < j, is the sign of f_i - f_j; the one of a dropped field no longer counts).
template <class Signs> void drop_dominated(std::size_t k, const Signs& sgn, unsigned char* alive) {
    if (k == 2) { // (most leaves: the loops' answer in closed form)
        if (sgn[0][1] == Sign::positive)
            alive[0] = 0;
        else if (sgn[0][1] == Sign::negative)
            alive[1] = 0;
        return;
    }
    for (std::size_t i = 0; i < k; ++i)
        for (std::size_t j = 0; j < k; ++j) {
            if (i == j || !alive[i] || !alive[j])
                continue;
            const Sign s = i < j ? sgn[i][j] : sgn[j][i];
            // f_i - f_j > 0 (i < j: s positive; i > j: s negative means f_j - f_i < 0).
            if ((i < j && s == Sign::positive) || (i > j && s == Sign::negative))
                alive[i] = false;
        }
}

// Room for up to N objects of a trivially destructible T, none made: the caller makes them in
// place (placement new).
template <class T, std::size_t N> struct Slots {
    static_assert(std::is_trivially_destructible_v<T>);
    Slots() {}
    Slots(const Slots&) = delete;
    Slots& operator=(const Slots&) = delete;
    T* data() { return std::launder(reinterpret_cast<T*>(raw)); }
    alignas(T) unsigned char raw[N * sizeof(T)];
};

// out = LeafMesh{} with its box (what analyze_leaf starts from), without the temporary's
// construction and move: its lists released.
void reset_leaf(LeafMesh& out, const Box& box) {
    // These are all of LeafMesh's members, each reset below: the binding stops compiling when
    // one is added or removed (a sum of their sizes did not see a bool or an int that fits in
    // the end padding), and a new member is to be reset here too.
    [[maybe_unused]] auto& [box_, fields_, pairs_, zeros_, arcs_, vertex_, has_vertex_,
                            fallback_, exact_, ball_vertex_, side_tie_] = out;
    out.box = box;
    out.fields.clear();
    out.pairs = LeafList<LeafPair>();
    out.zeros = LeafList<LeafZero>();
    out.arcs = LeafList<LeafArc>();
    out.vertex = {0, 0};
    out.has_vertex = out.fallback = out.exact = out.ball_vertex = false;
    out.side_tie = {-1, -1};
}

} // namespace

// The closed form (leaf.hpp) of a leaf of two or three explicit fields of one linear family
// (points, power sites, Moebius sites of equal v: random point scenes have nearly only such
// leaves): the decisions that analyze_leaf's general path takes for them, from the same
// numbers, so the same leaf, without what that path builds for other pairs (tables of
// patches, patch differences, enclosures; the leaf's lists grown one push at a time, its arcs
// stored twice at a vertex): random point n = 800, analyze_leaf 35.2M -> 19.5M instructions.
// Signs by the patches' corners (sign_of_affine_difference), each bisector a line with its
// slope and its zeros on the sides in closed form (linear_pair), the vertex by Cramer's rule
// (linear_vertex). `general` wherever the general path would leave the closed form: a sign
// left undecided where a ladder is given, a difference whose gradient encloses 0, a zero that
// the closed form leaves to the root isolation, a slope wide enough to keep derivative
// patches, a vertex that Cramer's rule leaves undecided; the caller then runs the general
// path from the start (nothing here has counted or cached anything, and it resets `out`).
using leaf_paths::LinearLeaf;
LinearLeaf linear_leaf(const Box& box, const std::vector<int>& fields, const Sign (*sgn)[3],
                       const FieldSet& fs, LeafMesh& out, bool ladder, LeafArena* arena) {
    const std::size_t k0 = fields.size();
    if (k0 < 2 || k0 > 3)
        throw std::logic_error("linear_leaf: two or three fields");
    const Field* f[3];
    for (std::size_t i = 0; i < k0; ++i)
        f[i] = fs.fields[std::size_t(fields[i])].get();
    if (ladder)
        for (std::size_t i = 0; i < k0; ++i)
            for (std::size_t j = i + 1; j < k0; ++j)
                if (sgn[i][j] == Sign::unknown)
                    return LinearLeaf::general;
    unsigned char alive[3] = {1, 1, 1};
    drop_dominated(k0, sgn, alive);
    reset_leaf(out, box);
    std::size_t keep[3], k = 0;
    int ids[3];
    for (std::size_t i = 0; i < k0; ++i)
        if (alive[i]) {
            ids[k] = fields[i];
            keep[k++] = i;
        }
    out.fields.assign(ids, ids + k);
    if (k <= 1)
        return LinearLeaf::proved;

    // First every bisector's closed form and what sends the leaf to the general path, then
    // the leaf's pairs, zeros and arcs, gathered here and stored in one block at the end
    // (SharedBlock: one allocation and one free for the three lists instead of three).
    // (Made as the pairs are found: most leaves have one, and three made up front, zeroed,
    // were a twentieth of this function.)
    union Slot {
        Slot() {}
        LinearPair p;
    } lin[3];
    std::size_t pair_ab[3][2], n_pairs = 0;
    {
        UpwardRounding guard; // (one switch for the leaf's pairs)
        for (std::size_t ia = 0; ia < k; ++ia)
            for (std::size_t ib = ia + 1; ib < k; ++ib) {
                const std::size_t i = keep[ia], j = keep[ib];
                if (sgn[i][j] != Sign::unknown)
                    continue; // no zero in the box
                LinearPair& L = *new (&lin[n_pairs].p) LinearPair;
                linear_pair_upward(f[i]->affine(), f[j]->affine(), box, L);
                if (!L.linear || L.isolates)
                    return LinearLeaf::general;
                pair_ab[n_pairs][0] = ia;
                pair_ab[n_pairs][1] = ib;
                ++n_pairs;
            }
    }
    // (Not initialised: zeroing them was a twentieth of this function. The pairs as plain
    // data, made LeafPairs in the leaf's block: not made, moved and destroyed here.)
    struct PairData {
        int a, b, axis;
        unsigned char single_crossing;
        double slope_width;
        void make(LeafPair& lp) const {
            lp.a = a;
            lp.b = b;
            lp.axis = axis;
            lp.single_crossing = single_crossing;
            lp.slope_width = slope_width;
        }
    } pairs[3];
    Slots<LeafZero, 12> zero_slots; // at most four a pair
    Slots<LeafArc, 6> arc_slots;    // at most two a pair (a zero on each side)
    LeafZero* const zeros = zero_slots.data();
    LeafArc* const arcs = arc_slots.data();
    std::size_t n_zeros = 0, n_arcs = 0;
    for (std::size_t p = 0; p < n_pairs; ++p) {
        const LinearPair& L = lin[p].p;
        const AffineDifference& ad = L.d;
        const bool db_signed = ad.db.lo > 0 || ad.db.hi < 0, da_signed = ad.da.lo > 0 || ad.da.hi < 0;
        const double slope_width = L.slope.width_up();
        if (slope_width > 0x1p-20 * std::max(1.0, std::fabs(L.slope.mid())))
            return LinearLeaf::general; // its derivative patches are kept (LeafPair)
        PairData& lp = pairs[p];
        lp.a = int(pair_ab[p][0]);
        lp.b = int(pair_ab[p][1]);
        lp.axis = db_signed ? 0 : 1;
        lp.slope_width = slope_width;
        lp.single_crossing = (unsigned char)((db_signed ? 1 : 0) | (da_signed ? 2 : 0));
        const std::size_t first = n_zeros;
        for (int side = 0; side < 4; ++side)
            if (L.ones & (1u << side))
                new (zeros + n_zeros++) LeafZero{int(p), side, L.side_at[side].lo, L.side_at[side].hi};
        const std::size_t n = n_zeros - first;
        if (!(n == 2 ? order_two(zeros + first, lp.axis, box)
                     : order_along_axis(zeros + first, n, lp.axis, box)))
            return LinearLeaf::split;
        for (std::size_t t = 0; t < n; t += 2)
            new (arcs + n_arcs++) LeafArc{int(p), int(first + t), int(first + t + 1)};
    }
    if (k == 3 && n_pairs == 3) {
        const Krawczyk kr = linear_vertex(lin[0].p.d, lin[1].p.d, box);
        if (kr.result == Krawczyk::undecided)
            return LinearLeaf::general; // the Krawczyk test's (analyze_leaf)
        if (kr.result == Krawczyk::unique) {
            out.has_vertex = true;
            out.vertex = {0.5 * (kr.x_lo + kr.x_hi), 0.5 * (kr.y_lo + kr.y_hi)};
            // At most two arcs out for each one in (six: two a pair), not initialised.
            struct ArcSink {
                LeafArc* p;
                std::size_t n = 0;
                void push_back(const LeafArc& a) { new (p + n++) LeafArc(a); }
            };
            Slots<LeafArc, 12> split_slots;
            ArcSink split{split_slots.data()};
            if (!split_at_vertex(kr, box, pairs, zeros, arcs, n_arcs, split))
                return LinearLeaf::split;
            SharedBlock<LeafPair, LeafZero, LeafArc>::fill(out.pairs, pairs, n_pairs, out.zeros,
                                                           zeros, n_zeros, out.arcs, split.p,
                                                           split.n, arena);
            return LinearLeaf::proved;
        }
    }
    SharedBlock<LeafPair, LeafZero, LeafArc>::fill(out.pairs, pairs, n_pairs, out.zeros, zeros,
                                                   n_zeros, out.arcs, arcs, n_arcs, arena);
    return LinearLeaf::proved;
}

namespace {

// linear_leaf from the fields' patches, where they are of one linear family with 2-variable
// polynomial patches (otherwise `general`).
LinearLeaf linear_leaf_of_patches(const Box& box, const std::vector<int>& fields,
                                  const std::vector<const Patch*>& patches, const FieldSet& fs,
                                  LeafMesh& out, bool ladder) {
    const std::size_t k0 = fields.size();
    if (k0 < 2 || k0 > 3)
        return LinearLeaf::general;
    const Field* f[3];
    for (std::size_t i = 0; i < k0; ++i)
        f[i] = fs.fields[std::size_t(fields[i])].get();
    const int fam = f[0]->affine().family;
    if (fam < 0)
        return LinearLeaf::general;
    Corners c[3];
    for (std::size_t i = 0; i < k0; ++i) {
        if (f[i]->affine().family != fam || !f[i]->polynomial_patches() || patches[i]->nvars != 2)
            return LinearLeaf::general;
        c[i] = corners(*patches[i]);
    }
    Sign sgn[3][3];
    for (std::size_t i = 0; i < k0; ++i)
        for (std::size_t j = i + 1; j < k0; ++j)
            sgn[i][j] = sign_of_affine_difference(c[i], c[j]);
    return linear_leaf(box, fields, sgn, fs, out, ladder);
}

// analyze_leaf's general path (analyze_leaf itself is the dispatch: most leaves take the
// closed form, without this function's frame).
[[gnu::noinline]] bool general_leaf(const Box& box, const std::vector<int>& fields,
                                    const std::vector<const Patch*>& patches,
                                    const FieldSet& fs, LeafMesh& out, const LeafLadder* ladder,
                                    bool grown_vertex_test, const LeafLadder* vertex_ladder) {
    auto field = [&](std::size_t i) -> const Field& { return *fs.fields[std::size_t(fields[i])]; };
    const std::size_t k0 = fields.size();
    // Pairs with an implicit field are tracked through range and gradient enclosures
    // (fields/difference.hpp, needs_enclosures): their patches are constants. Asked once per
    // field (a virtual call; the Krawczyk steps ask again for each of their evaluations).
    SmallVector<unsigned char, 8> constant;
    constant.resize(k0);
    for (std::size_t i = 0; i < k0; ++i)
        constant[i] = !field(i).polynomial_patches();
    auto by_enclosures = [&](std::size_t i, std::size_t j) { return constant[i] || constant[j]; };
    auto exact_of = [&](std::size_t i) -> const Polynomial& {
        return ladder->fields->fields[std::size_t(fields[i])]->exact();
    };
    auto exact_bisector = [&](std::size_t i, std::size_t j) { return exact_of(i) - exact_of(j); };
    // The ladder recomputes from polynomials in x, y (not an implicit field's g(x, y, z)).
    auto on_ladder = [&](std::size_t i, std::size_t j) {
        return ladder && exact_of(i).nvars() == 2 && exact_of(j).nvars() == 2;
    };
    out = LeafMesh{};
    out.box = box;
    // Drop dominated fields: f_i - f_j > 0 on the whole box means i is never minimal.
    SmallVector<unsigned char, 8> alive;
    alive.resize(k0);
    std::fill(alive.begin(), alive.end(), 1);
    Table<Patch> diff(k0);
    // Read for the pairs by_enclosures only: none where no field is constant.
    const bool any_constant = std::find(constant.begin(), constant.end(), 1) != constant.end();
    Table<BoxEnclosure> enc(any_constant ? k0 : 0);
    Table<Sign> sgn(k0, Sign::unknown);
    DifferencesOnBox dob(fs, box);
    SmallVector<std::array<std::size_t, 3>, 2> explicit_ties; // i, j, the Sign off the side
    // Whether the leaf's fields are all of one linear family: then a pair tied along a side
    // is meshed exactly (degenerate.cpp) and not told apart off it here; beside a field of
    // another family nothing else does (tests/src/affine_side_tie_test).
    bool one_family = true;
    for (std::size_t i = 0; i < k0 && one_family; ++i)
        one_family = field(i).affine().family >= 0 &&
                     field(i).affine().family == field(0).affine().family;
    for (std::size_t i = 0; i < k0; ++i)
        for (std::size_t j = i + 1; j < k0; ++j) {
            if (by_enclosures(i, j)) {
                enc[i][j] = dob(fields[i], fields[j]);
                const Interval& r = enc[i][j].range;
                sgn[i][j] = r.lo > 0 ? Sign::positive : r.hi < 0 ? Sign::negative : Sign::unknown;
                if (sgn[i][j] == Sign::unknown) {
                    sgn[i][j] = sign_off_tied_side(field(i), field(j), box, enc[i][j]);
                    if (sgn[i][j] != Sign::unknown && out.side_tie[0] < 0)
                        out.side_tie = {fields[i], fields[j]};
                }
                continue;
            }
            // Two fields of one linear family: an affine difference, signed by its corners
            // (the same answers as its patch's or better); its patch only where that fails.
            const int fam = field(i).affine().family;
            const bool affine_pair = fam >= 0 && fam == field(j).affine().family;
            if (affine_pair) {
                sgn[i][j] = sign_of_affine_difference(*patches[i], *patches[j]);
                if (sgn[i][j] != Sign::unknown)
                    continue;
            }
            sub(*patches[i], *patches[j], diff[i][j]);
            if (!affine_pair)
                sgn[i][j] = sign(diff[i][j]);
            // Two nearly equal fields (an anisotropic site and a polynomial written the same
            // way but for one decimal, f_i - f_j = 2.2e-17 (x - 1)(y - 1)): the difference of
            // their patches is rounding noise, of no sign and no roots anywhere, and every box
            // went down to min_box (213070 `unresolved` vertices of two sites, 73 s). There the
            // exact difference (rounded once per coefficient) decides the pair where it has a
            // certain sign or vanishes on a side (sign_off_tied_side, below): 0.06 s, two
            // edges. Elsewhere the noisy patch stays, and the leaf fails as before: the
            // segments' roots and the polylines come from the fields' own enclosures, as noisy,
            // so a bisector meshed from the exact difference would be drawn up to 5 eps off its
            // curve, unflagged (r3_t12_b: the line y = -0.3 is no split line).
            if (!affine_pair && sgn[i][j] == Sign::unknown && rounding_noise(diff[i][j])) {
                Patch q = exact_difference(field(i), field(j), box,
                                           {diff[i][j].deg[0], diff[i][j].deg[1], 0});
                sgn[i][j] = sign(q);
                if (sgn[i][j] != Sign::unknown ||
                    sign_off_tied_side(field(i), field(j), box, q) != Sign::unknown)
                    diff[i][j] = std::move(q);
            }
            if (sgn[i][j] == Sign::unknown && !(affine_pair && one_family)) {
                const Sign t = sign_off_tied_side(field(i), field(j), box, diff[i][j]);
                if (t != Sign::unknown) {
                    explicit_ties.push_back({i, j, std::size_t(t)});
                    continue; // D = 0 on a side: no strict sign for the ladder to find
                }
            }
            if (sgn[i][j] == Sign::unknown && on_ladder(i, j) && precision_may_decide(diff[i][j]))
                sgn[i][j] =
                    ladder_sign(exact_bisector(i, j), box, -1, ladder->options, *ladder->counts);
        }
    // One pair of explicit fields tied along a side is told apart off it. Two or more (two
    // pairs mirrored about one line, their four fields equal at a point of it) are left as
    // they were: the segment's envelope takes one tie only, and the leaves at the size limit
    // search the degenerate vertex exactly (faces.cpp).
    if (explicit_ties.size() == 1) {
        const auto [i, j, t] = explicit_ties[0];
        sgn[i][j] = Sign(t);
        if (out.side_tie[0] < 0)
            out.side_tie = {fields[i], fields[j]};
    }
    drop_dominated(k0, sgn, alive.data());
    // More than three fields left at the last size (where the caller passes vertex_ladder):
    // one may still be above the envelope of the others without being above any one of
    // them on the whole box; shown on sub-boxes (explicit fields), it is dropped too.
    auto alive_count = [&] { return std::size_t(std::count(alive.begin(), alive.end(), true)); };
    if (vertex_ladder && alive_count() > 3) {
        bool explicit_fields = true;
        for (std::size_t i = 0; i < k0 && explicit_fields; ++i)
            for (std::size_t j = i + 1; j < k0 && explicit_fields; ++j)
                explicit_fields = !(alive[i] && alive[j] && by_enclosures(i, j));
        for (std::size_t d = 0; d < k0 && explicit_fields && alive_count() > 3; ++d) {
            if (!alive[d])
                continue;
            std::vector<const Field*> others;
            for (std::size_t j = 0; j < k0; ++j)
                if (j != d && alive[j])
                    others.push_back(&field(j));
            if (above_envelope(field(d), others, box, 1024))
                alive[d] = false;
        }
    }
    SmallVector<std::size_t, 8> keep;
    SmallVector<int, 8> kept; // their sites
    for (std::size_t i = 0; i < k0; ++i)
        if (alive[i]) {
            keep.push_back(i);
            kept.push_back(fields[i]);
        }
    out.fields.assign(kept.data(), kept.data() + kept.size());
    const std::size_t k = keep.size();
    if (k <= 1)
        return true;
    if (k > 3)
        return false;

    const double w[2] = {box.width(0), box.width(1)};
    SmallVector<std::array<std::size_t, 2>, 3> bis; // per pair: its two fields
    SmallVector<Interval, 3> grad[2]; // per pair: enclosures of b_x and b_y over the box
    struct PairAffine {
        bool linear;
        AffineDifference d;
    };
    SmallVector<PairAffine, 3> affine; // per pair: of one linear family, and its difference
    const IsolateOptions iso{0x1p-24, 0x1p-34}; // ordering only; transitions come from segments
    // The pairs, zeros and arcs are gathered here and stored once, at their size (growing the
    // leaf's vectors one push at a time cost several allocations per leaf).
    std::size_t vanishing = 0;
    for (std::size_t ia = 0; ia < k; ++ia)
        for (std::size_t ib = ia + 1; ib < k; ++ib)
            vanishing += sgn[keep[ia]][keep[ib]] == Sign::unknown;
    out.pairs.reserve(vanishing);
    SmallVector<LeafZero, 8> zeros;
    SmallVector<LeafArc, 8> arcs_found;
    RootList rs;
    Patch on_side; // a bisector's patch on one side (the same storage for all)
    for (std::size_t ia = 0; ia < k; ++ia)
        for (std::size_t ib = ia + 1; ib < k; ++ib) {
            const std::size_t i = keep[ia], j = keep[ib];
            const Patch& b = diff[i][j];
            if (sgn[i][j] != Sign::unknown)
                continue; // no zero in the box (zero: identical fields, excluded upstream)
            const bool generic = by_enclosures(i, j);
            // A pair of one linear family: its gradient is (da, db) exactly, its zeros on the
            // sides and its values in closed form (linear_pair, and F_at); a gradient of no
            // certain sign (nearly identical sites) is left to the patches.
            const bool family = !generic && field(i).affine().family >= 0 &&
                                field(i).affine().family == field(j).affine().family;
            LinearPair lin;
            if (family)
                linear_pair(field(i).affine(), field(j).affine(), box, lin);
            const bool linear = lin.linear;
            const AffineDifference& ad = lin.d;
            const Interval& linear_slope = lin.slope;
            const auto* side_at = lin.side_at;
            Patch dx, dy;
            Interval gx, gy;
            if (generic) {
                gx = enc[i][j].gradient[0];
                gy = enc[i][j].gradient[1];
            } else if (linear) {
                gx = ad.da;
                gy = ad.db;
            } else {
                dx = derivative(b, 0, w[0]);
                dy = derivative(b, 1, w[1]);
                gx = bounds(dx);
                gy = bounds(dy);
            }
            // Neither partial derivative of certain sign in doubles: the ladder, for the
            // ones whose failure is only their radius.
            if (!generic && on_ladder(i, j) && !(gy.lo > 0 || gy.hi < 0) && !(gx.lo > 0 || gx.hi < 0)) {
                for (int axis : {1, 0}) {
                    Interval& g = axis == 1 ? gy : gx;
                    if (precision_may_decide(axis == 1 ? dy : dx) &&
                        ladder_sign(exact_bisector(i, j), box, axis, ladder->options,
                                    *ladder->counts, &g) != Sign::unknown)
                        break;
                }
            }
            LeafPair lp;
            lp.a = int(ia);
            lp.b = int(ib);
            Interval slope;
            if (gy.lo > 0 || gy.hi < 0) {
                lp.axis = 0;
                slope = linear ? linear_slope : neg_quotient(gx, gy);
            } else if (gx.lo > 0 || gx.hi < 0) {
                lp.axis = 1;
                slope = linear ? linear_slope : neg_quotient(gy, gx);
            } else {
                return false; // not a graph over either axis: split
            }
            lp.slope_width = slope.width_up();
            lp.enclosures = generic;
            // Bit fa: the line crosses each line x_fa = c at most once (its coefficient
            // along the free axis 1 - fa excludes 0), read by the meshing (LeafPair).
            if (linear)
                lp.single_crossing =
                    (ad.db.lo > 0 || ad.db.hi < 0 ? 1 : 0) | (ad.da.lo > 0 || ad.da.hi < 0 ? 2 : 0);
            // A curved bisector keeps its derivative patches: its slope's enclosure is wider
            // than a linear one's, whose width is rounding and radius only (about 1e-12 of
            // the slope on eps-boxes). The threshold decides cost, not results (see
            // LeafPair::derivatives).
            if (!generic && lp.slope_width > 0x1p-20 * std::max(1.0, std::fabs(slope.mid()))) {
                if (linear) { // not made above
                    dx = derivative(b, 0, w[0]);
                    dy = derivative(b, 1, w[1]);
                }
                lp.derivatives = std::make_shared<const std::array<Patch, 2>>(
                    std::array<Patch, 2>{std::move(dx), std::move(dy)});
            }
            const int pair = int(out.pairs.size());
            out.pairs.emplace_back() = std::move(lp); // (its derivatives not counted twice)
            bis.push_back({i, j});
            grad[0].push_back(gx);
            grad[1].push_back(gy);
            affine.push_back({linear, ad});
            // Zeros on the four sides: a linear pair's in closed form where that is clean
            // (linear_pair), else by root isolation of the difference's side patch. (The closed
            // form's enclosures are tighter than the segments' cuts need for the slack by
            // which the meshing once matched them: 028ac22; the meshing now takes a linear
            // pair's one zero on a side without it, LeafPair::single_crossing.)
            SmallVector<LeafZero, 8> zs; // u_lo, u_hi: the unit parameters until all are found
            LeafZero closed[4];          // the closed form's, in the box's coordinates already
            int n_closed = 0;
            for (int side = 0; side < 4; ++side) {
                const int fa = fixed_axis(side), free = 1 - fa;
                if (lin.ones & (1u << side)) {
                    closed[n_closed++] = {pair, side, side_at[side].lo, side_at[side].hi};
                    continue;
                }
                if (!(lin.isolates & (1u << side))) // none there
                    continue;
                if (generic) {
                    const std::vector<RootInterval> r = difference_roots(
                        field(i), field(j), fa,
                        side_end(side) ? box.hi[std::size_t(fa)] : box.lo[std::size_t(fa)],
                        box.lo[std::size_t(free)], box.hi[std::size_t(free)], iso);
                    rs.assign(r.data(), r.data() + r.size());
                } else if (b.nvars == 2 && one_sign_on_side(b, fa, side_end(side))) {
                    rs.clear(); // no zero: isolate_roots' first test, without the side's patch
                } else {
                    restrict_to_side(b, fa, side_end(side), on_side);
                    isolate_roots(on_side, iso, rs);
                }
                for (const RootInterval& r : rs) {
                    if (r.kind != RootInterval::Kind::isolated || r.lo == 0 || r.hi == 1 ||
                        r.lo == r.hi)
                        return false; // a cluster, or a zero at a corner: not certified here
                    zs.push_back({pair, side, r.lo, r.hi});
                }
            }
            if (!zs.empty()) { // the box's coordinates, under one guard for the pair
                UpwardRounding g;
                for (LeafZero& z : zs) {
                    const std::size_t free = std::size_t(1 - fixed_axis(z.side));
                    const Interval u = iadd(Interval::point(box.lo[free]),
                                            imul(Interval{z.u_lo, z.u_hi},
                                                 isub(Interval::point(box.hi[free]),
                                                      Interval::point(box.lo[free]))));
                    z.u_lo = u.lo;
                    z.u_hi = u.hi;
                }
            }
            for (int c = 0; c < n_closed; ++c)
                zs.push_back(closed[c]);
            if (!order_along_axis(zs.data(), zs.size(), out.pairs[std::size_t(pair)].axis, box))
                return false;
            const int base = int(zeros.size());
            for (const LeafZero& z : zs)
                zeros.push_back(z);
            for (std::size_t t = 0; t < zs.size(); t += 2)
                arcs_found.push_back({pair, base + int(t), base + int(t) + 1});
        }
    out.zeros.assign(zeros.begin(), zeros.end());
    out.arcs.assign(arcs_found.begin(), arcs_found.end());

    // Three fields with three vanishing bisectors: the common zero of b_01, b_02.
    if (k == 3 && out.pairs.size() == 3) {
        const Interval J[2][2] = {{grad[0][0], grad[1][0]}, {grad[0][1], grad[1][1]}};
        // F = (b_01, b_02) at a point: the patch differences, or the fields' values.
        auto F_at = [&](const double* m, Interval F[2]) {
            for (int c = 0; c < 2; ++c) {
                const auto [i, j] = bis[std::size_t(c)];
                const PairAffine& pa = affine[std::size_t(c)];
                F[c] = by_enclosures(i, j) ? difference_value(field(i), field(j), m[0], m[1])
                       : pa.linear         ? affine_value(pa.d, m[0], m[1])
                                           : evaluate(diff[i][j], box, m);
            }
        };
        const bool linear_triple = affine[0].linear && affine[1].linear;
        Krawczyk kr = linear_triple ? linear_vertex(affine[0].d, affine[1].d, box) : Krawczyk{};
        if (kr.result == Krawczyk::undecided)
            kr = krawczyk(F_at, box, J, linear_triple);
        auto explicit_pairs = [&] {
            return !by_enclosures(bis[0][0], bis[0][1]) && !by_enclosures(bis[1][0], bis[1][1]);
        };
        const Field* const f3[3] = {&field(bis[0][0]), &field(bis[0][1]), &field(bis[1][1])};
        // A vertex closer to the box's boundary than the width of K(X) (about the box's size
        // times the spread of the Jacobian over it) fails the test on every box that holds
        // it, down to the size limit: the split lines are fixed, so a vertex next to one stays
        // next to the boundary of every box along it. Retried on the box grown by a quarter of
        // its sides (patches of the grown box from the fields): a unique zero there,
        // contracted to its tight enclosure, lies inside the box (the vertex), outside it
        // (none here: a neighbour holds it), or still on the boundary (undecided).
        if (kr.result == Krawczyk::undecided && grown_vertex_test && explicit_pairs())
            kr = grown_krawczyk(f3, box);
        // Still undecided in doubles: the same test on Arb balls from the exact polynomials
        // (three explicit fields), on the box, then as above on the grown box. Reached only
        // here: on generic input the double test decides nearly every vertex leaf.
        if (kr.result == Krawczyk::undecided && vertex_ladder && explicit_pairs() &&
            field(bis[0][0]).exact().nvars() == 2 && field(bis[0][1]).exact().nvars() == 2 &&
            field(bis[1][1]).exact().nvars() == 2) {
            const Polynomial p = field(bis[0][0]).exact() - field(bis[0][1]).exact();
            const Polynomial q = field(bis[1][0]).exact() - field(bis[1][1]).exact();
            BallKrawczyk kb =
                ball_krawczyk(p, q, box, vertex_ladder->options, *vertex_ladder->counts);
            if (kb.result == BallKrawczyk::undecided && grown_vertex_test)
                kb = ball_krawczyk(p, q, grown_box(box), vertex_ladder->options,
                                   *vertex_ladder->counts, &box);
            if (kb.result == BallKrawczyk::none) {
                kr.result = Krawczyk::none;
            } else if (kb.result == BallKrawczyk::unique) {
                kr.result = Krawczyk::unique;
                kr.x_lo = kb.lo[0], kr.x_hi = kb.hi[0], kr.y_lo = kb.lo[1], kr.y_hi = kb.hi[1];
                out.ball_vertex = true;
            }
            // Precision did not decide: smaller boxes may (doubles).
            if (kr.result == Krawczyk::undecided)
                kr = subbox_krawczyk(f3, box, 256);
        }
        if (kr.result == Krawczyk::undecided)
            return false;
        if (kr.result == Krawczyk::unique) {
            out.has_vertex = true;
            out.vertex = {0.5 * (kr.x_lo + kr.x_hi), 0.5 * (kr.y_lo + kr.y_hi)};
            SmallVector<LeafArc, 8> arcs;
            if (!split_at_vertex(kr, box, out.pairs.data(), out.zeros.data(), out.arcs.data(),
                                 out.arcs.size(), arcs))
                return false;
            out.arcs.assign(arcs.begin(), arcs.end());
        }
    }
    return true;
}

} // namespace

bool analyze_leaf(const Box& box, const std::vector<int>& fields,
                  const std::vector<const Patch*>& patches, const FieldSet& fs, LeafMesh& out,
                  const LeafLadder* ladder, bool grown_vertex_test,
                  const LeafLadder* vertex_ladder) {
    switch (linear_leaf_of_patches(box, fields, patches, fs, out, ladder != nullptr)) {
    case LinearLeaf::proved:
        return true;
    case LinearLeaf::split:
        return false;
    case LinearLeaf::general:
        break;
    }
    return general_leaf(box, fields, patches, fs, out, ladder, grown_vertex_test, vertex_ladder);
}

leaf_paths::LinearLeaf leaf_paths::linear(const Box& box, const std::vector<int>& fields,
                                          const std::vector<const Patch*>& patches,
                                          const FieldSet& fs, LeafMesh& out, bool ladder) {
    return linear_leaf_of_patches(box, fields, patches, fs, out, ladder);
}

bool leaf_paths::general(const Box& box, const std::vector<int>& fields,
                         const std::vector<const Patch*>& patches, const FieldSet& fs,
                         LeafMesh& out, const LeafLadder* ladder, bool grown_vertex_test,
                         const LeafLadder* vertex_ladder) {
    return general_leaf(box, fields, patches, fs, out, ladder, grown_vertex_test, vertex_ladder);
}

} // namespace algvor

#include "certify/ladder/ball_krawczyk.hpp"

#include "certify/arb/ball_patch.hpp"
#include "certify/exact/rational_patch.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace algvor {

namespace {

// RAII for one arf_t.
struct Arf {
    arf_t v;
    Arf() { arf_init(v); }
    ~Arf() { arf_clear(v); }
    Arf(const Arf& o) {
        arf_init(v);
        arf_set(v, o.v);
    }
    Arf& operator=(const Arf& o) {
        arf_set(v, o.v);
        return *this;
    }
};

// A polynomial's monomial coefficients as balls at prec bits (each rounded once).
Grid<Ball> coefficient_balls(const Polynomial& p, slong prec) {
    const Grid<Rational> q = p.dense();
    Grid<Ball> b(q.nvars, q.deg);
    for (std::size_t k = 0; k < q.c.size(); ++k)
        arb_set_fmpq(b.c[k].get(), q.c[k].get(), prec);
    return b;
}

// Horner in x inside Horner in y: an enclosure of the value at (x, y).
void evaluate(Ball& out, const Grid<Ball>& c, const Ball& x, const Ball& y, slong prec) {
    Ball row;
    arb_zero(out.get());
    for (int j = c.deg[1]; j >= 0; --j) {
        arb_zero(row.get());
        for (int i = c.deg[0]; i >= 0; --i) {
            arb_mul(row.get(), row.get(), x.get(), prec);
            arb_add(row.get(), row.get(), c.at(i, j).get(), prec);
        }
        arb_mul(out.get(), out.get(), y.get(), prec);
        arb_add(out.get(), out.get(), row.get(), prec);
    }
}

// A ball that contains every coefficient of the patch: the range of the polynomial over the
// patch's box.
Ball coefficient_hull(const BallPatch& b, slong prec) {
    Ball h = b.c[0];
    for (std::size_t k = 1; k < b.c.size(); ++k)
        arb_union(h.get(), h.get(), b.c[k].get(), prec);
    return h;
}

bool below(const arf_t a, double d) {
    return arf_cmp_d(a, d) < 0;
}
bool above(const arf_t a, double d) {
    return arf_cmp_d(a, d) > 0;
}

// One precision level: the data that do not depend on X.
struct Level {
    slong prec;
    Grid<Ball> F[2]; // p and q, monomial coefficients
    Ball J[2][2];    // J[c][a] = d F_c / d x_a over the box
    Ball Y[2][2];    // exact balls (midpoints): an approximate inverse of mid J
    Ball M[2][2];    // I - Y J
    bool ok = false; // mid J invertible at this precision
};

Level make_level(const Polynomial& p, const Polynomial& q, const Box& box, slong prec) {
    Level L;
    L.prec = prec;
    const Polynomial* P[2] = {&p, &q};
    for (int c = 0; c < 2; ++c) {
        L.F[c] = coefficient_balls(*P[c], prec);
        const BallPatch b = ball_from_power(*P[c], box, prec);
        for (int a = 0; a < 2; ++a)
            L.J[c][a] = coefficient_hull(ball_derivative(b, a, exact_width(box, a), prec), prec);
    }
    Ball m[2][2], det, t;
    for (int c = 0; c < 2; ++c)
        for (int a = 0; a < 2; ++a)
            arb_get_mid_arb(m[c][a].get(), L.J[c][a].get());
    arb_mul(det.get(), m[0][0].get(), m[1][1].get(), prec);
    arb_mul(t.get(), m[0][1].get(), m[1][0].get(), prec);
    arb_sub(det.get(), det.get(), t.get(), prec);
    if (arb_contains_zero(det.get()))
        return L;
    // Y = (1 / det) [[d, -b], [-c, a]], then only its midpoints.
    arb_div(L.Y[0][0].get(), m[1][1].get(), det.get(), prec);
    arb_div(L.Y[0][1].get(), m[0][1].get(), det.get(), prec);
    arb_neg(L.Y[0][1].get(), L.Y[0][1].get());
    arb_div(L.Y[1][0].get(), m[1][0].get(), det.get(), prec);
    arb_neg(L.Y[1][0].get(), L.Y[1][0].get());
    arb_div(L.Y[1][1].get(), m[0][0].get(), det.get(), prec);
    for (auto& row : L.Y)
        for (Ball& y : row) {
            if (!arb_is_finite(y.get()))
                return L;
            arb_get_mid_arb(y.get(), y.get());
        }
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
            arb_mul(L.M[i][j].get(), L.Y[i][0].get(), L.J[0][j].get(), prec);
            arb_addmul(L.M[i][j].get(), L.Y[i][1].get(), L.J[1][j].get(), prec);
            arb_neg(L.M[i][j].get(), L.M[i][j].get());
            if (i == j)
                arb_add_si(L.M[i][j].get(), L.M[i][j].get(), 1, prec);
        }
    L.ok = true;
    return L;
}

// X as exact ends (prec-bit floats) on each axis.
struct Region {
    Arf lo[2], hi[2];
};

// K(X) for the region, at the point m = its (rounded) midpoint, which lies in X.
void krawczyk_image(const Level& L, const Region& X, Ball K[2]) {
    const slong prec = L.prec;
    Ball m[2], D[2];
    for (int a = 0; a < 2; ++a) {
        Arf s;
        // lo + hi rounded to nearest lies in [2 lo, 2 hi] (both representable): m in X.
        arf_add(s.v, X.lo[a].v, X.hi[a].v, prec, ARF_RND_NEAR);
        arf_mul_2exp_si(s.v, s.v, -1);
        arb_set_arf(m[a].get(), s.v);
        arb_set_interval_arf(D[a].get(), X.lo[a].v, X.hi[a].v, prec);
        arb_sub(D[a].get(), D[a].get(), m[a].get(), prec);
    }
    Ball F[2];
    for (int c = 0; c < 2; ++c)
        evaluate(F[c], L.F[c], m[0], m[1], prec);
    for (int i = 0; i < 2; ++i) {
        Ball& k = K[i];
        arb_mul(k.get(), L.Y[i][0].get(), F[0].get(), prec);
        arb_addmul(k.get(), L.Y[i][1].get(), F[1].get(), prec);
        arb_sub(k.get(), m[i].get(), k.get(), prec);
        arb_addmul(k.get(), L.M[i][0].get(), D[0].get(), prec);
        arb_addmul(k.get(), L.M[i][1].get(), D[1].get(), prec);
    }
}

enum class Where { inside, outside, across };

// The region against a box with double corners: inside its interior, outside the closed box,
// or neither.
Where where(const Region& X, const Box& b) {
    bool inside = true;
    for (int a = 0; a < 2; ++a) {
        const double lo = b.lo[std::size_t(a)], hi = b.hi[std::size_t(a)];
        if (below(X.hi[a].v, lo) || above(X.lo[a].v, hi))
            return Where::outside;
        inside = inside && above(X.lo[a].v, lo) && below(X.hi[a].v, hi);
    }
    return inside ? Where::inside : Where::across;
}

// X <- K(X) n X; false when K(X) misses X (the caller knows X held a zero: cannot happen
// then, but an empty set is kept out of the arithmetic anyway).
bool intersect(Region& X, const Ball K[2], slong prec) {
    for (int a = 0; a < 2; ++a) {
        Arf l, u;
        arb_get_lbound_arf(l.v, K[a].get(), prec);
        arb_get_ubound_arf(u.v, K[a].get(), prec);
        if (arf_cmp(l.v, X.lo[a].v) > 0)
            X.lo[a] = l;
        if (arf_cmp(u.v, X.hi[a].v) < 0)
            X.hi[a] = u;
        if (arf_cmp(X.lo[a].v, X.hi[a].v) > 0)
            return false;
    }
    return true;
}

// Width of the region along axis a (rounded up).
double width(const Region& X, int a) {
    Arf w;
    arf_sub(w.v, X.hi[a].v, X.lo[a].v, 53, ARF_RND_UP);
    return arf_get_d(w.v, ARF_RND_UP);
}

void check(const Polynomial& p, const Polynomial& q, const Box& box, const Box* inner,
           const LadderOptions& opt) {
    auto fail = [](const char* what) {
        throw std::invalid_argument(std::string("ball_krawczyk: ") + what);
    };
    if (p.nvars() != 2 || q.nvars() != 2)
        fail("polynomials must be in 2 variables");
    if (box.nvars != 2 || !(box.lo[0] < box.hi[0]) || !(box.lo[1] < box.hi[1]))
        fail("box must be a nonempty box in 2 variables");
    if (inner &&
        (inner->nvars != 2 || !(box.lo[0] <= inner->lo[0]) || !(inner->lo[0] < inner->hi[0]) ||
         !(inner->hi[0] <= box.hi[0]) || !(box.lo[1] <= inner->lo[1]) ||
         !(inner->lo[1] < inner->hi[1]) || !(inner->hi[1] <= box.hi[1])))
        fail("inner must be a nonempty box inside box");
    if (opt.first_prec < 2)
        fail("first_prec below 2 bits");
}

} // namespace

BallKrawczyk ball_krawczyk(const Polynomial& p, const Polynomial& q, const Box& box,
                           const LadderOptions& opt, LadderCounts& counts, const Box* inner) {
    check(p, q, box, inner, opt);
    BallKrawczyk r;
    auto decide = [&](BallKrawczyk::Result res, long prec, int level) {
        r.result = res;
        r.prec = prec;
        ++counts.ball;
        ++counts.by_prec[level < 8 ? level : 7];
        return r;
    };
    double last_width[2] = {INFINITY, INFINITY};
    int level = 0;
    for (long prec = opt.first_prec; prec <= opt.max_prec; prec *= 2, ++level) {
        const Level L = make_level(p, q, box, slong(prec));
        if (!L.ok)
            continue;
        Region X;
        for (int a = 0; a < 2; ++a) {
            arf_set_d(X.lo[a].v, box.lo[std::size_t(a)]);
            arf_set_d(X.hi[a].v, box.hi[std::size_t(a)]);
        }
        Ball K[2];
        krawczyk_image(L, X, K);
        bool misses = false, inside = true;
        double w[2];
        for (int a = 0; a < 2; ++a) {
            Arf l, u;
            arb_get_lbound_arf(l.v, K[a].get(), slong(prec));
            arb_get_ubound_arf(u.v, K[a].get(), slong(prec));
            const double lo = box.lo[std::size_t(a)], hi = box.hi[std::size_t(a)];
            misses = misses || below(u.v, lo) || above(l.v, hi);
            inside = inside && above(l.v, lo) && below(u.v, hi);
            Arf d;
            arf_sub(d.v, u.v, l.v, 53, ARF_RND_UP);
            w[a] = arf_get_d(d.v, ARF_RND_UP);
        }
        if (misses)
            return decide(BallKrawczyk::none, prec, level);
        if (!inside) {
            // Not tighter than at the previous precision: the width is J's spread over the
            // box (or the midpoint's residual), which more bits do not change.
            const bool tighter = !(w[0] >= 0.99 * last_width[0] && w[1] >= 0.99 * last_width[1]);
            last_width[0] = w[0];
            last_width[1] = w[1];
            if (!tighter)
                break;
            continue;
        }
        // Exactly one zero in the box: contract towards it.
        if (!intersect(X, K, slong(prec)))
            break; // cannot happen (K(X) inside X)
        Where at = inner ? where(X, *inner) : Where::inside;
        for (int iter = 0; iter < 200; ++iter) {
            const double before[2] = {width(X, 0), width(X, 1)};
            // Without an inner box: as tight as a double enclosure can be.
            if (!inner) {
                bool tight = true;
                for (int a = 0; a < 2; ++a) {
                    const double scale = std::fmax(std::fabs(arf_get_d(X.lo[a].v, ARF_RND_NEAR)),
                                                   std::fabs(arf_get_d(X.hi[a].v, ARF_RND_NEAR)));
                    tight = tight && before[a] <= 0x1p-60 * std::fmax(scale, 0x1p-900);
                }
                if (tight)
                    break;
            } else if (at != Where::across) {
                break;
            }
            krawczyk_image(L, X, K);
            if (!intersect(X, K, slong(prec)))
                break;
            if (inner)
                at = where(X, *inner);
            if (!(width(X, 0) < 0.99 * before[0] || width(X, 1) < 0.99 * before[1]))
                break; // at this precision's floor
        }
        if (at == Where::across)
            continue; // the zero is within this precision's reach of inner's boundary
        if (at == Where::outside)
            return decide(BallKrawczyk::none, prec, level);
        for (int a = 0; a < 2; ++a) {
            r.lo[std::size_t(a)] = arf_get_d(X.lo[a].v, ARF_RND_FLOOR);
            r.hi[std::size_t(a)] = arf_get_d(X.hi[a].v, ARF_RND_CEIL);
        }
        return decide(BallKrawczyk::unique, prec, level);
    }
    ++counts.undecided;
    return r;
}

} // namespace algvor

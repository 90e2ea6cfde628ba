#include "certify/exact/algebraic_point.hpp"

#include "certify/arb_compat.hpp"
#include "certify/exact/resultant.hpp"

#include <flint/fmpz_poly.h>
#include <flint/fmpz_poly_factor.h>

#include <algorithm>
#include <memory>
#include <set>

namespace algvor {

std::string QPoly::str() const {
    char* s = fmpq_poly_get_str(p_);
    std::string out(s);
    flint_free(s);
    return out;
}

namespace {

using KPoly = std::vector<QPoly>; ///< a polynomial over Q[t]/(m), low degree first

struct ArbBall {
    arb_t v;
    ArbBall() { arb_init(v); }
    ~ArbBall() { arb_clear(v); }
    ArbBall(const ArbBall&) = delete;
    ArbBall& operator=(const ArbBall&) = delete;
};

int sign_at(const QPoly& m, const Rational& t) {
    Rational v;
    fmpq_poly_evaluate_fmpq(v.get(), m.get(), t.get());
    return v.sign();
}

// One bisection of an isolating interval of a simple root of m (sign change at the ends).
void bisect(const QPoly& m, Rational& lo, Rational& hi) {
    const Rational mid = (lo + hi) * Rational(1, 2);
    const int s = sign_at(m, mid);
    if (s == 0) { // a rational root: only for degree 1, whose intervals are points already
        lo = mid;
        hi = mid;
    } else if (s == sign_at(m, lo)) {
        lo = mid;
    } else {
        hi = mid;
    }
}

void ball_of(arb_t x, const Rational& lo, const Rational& hi, slong prec) {
    ArbBall a, b;
    arb_set_fmpq(a.v, lo.get(), prec);
    arb_set_fmpq(b.v, hi.get(), prec);
    arb_union(x, a.v, b.v, prec);
}

int ball_sign(const arb_t v) {
    if (arb_is_positive(v))
        return 1;
    if (arb_is_negative(v))
        return -1;
    return 2;
}

// The sign of r(root) for r not 0 modulo the root's minimal polynomial.
int sign_on_root(const AlgebraicCoordinate& c, const QPoly& r, int max_steps) {
    if (c.m.degree() == 1) {
        Rational v;
        fmpq_poly_evaluate_fmpq(v.get(), r.get(), c.lo.get());
        return v.sign();
    }
    Rational lo = c.lo, hi = c.hi;
    slong prec = 64;
    arb_poly_t p;
    arb_poly_init(p);
    int s = 2;
    for (int steps = 0; steps <= max_steps; steps += 4) {
        ArbBall x, v;
        ball_of(x.v, lo, hi, prec);
        arb_poly_set_fmpq_poly(p, r.get(), prec);
        arb_poly_evaluate(v.v, p, x.v, prec);
        s = ball_sign(v.v);
        if (s != 2)
            break;
        for (int k = 0; k < 4; ++k)
            bisect(c.m, lo, hi);
        prec = std::min<slong>(prec + 16, 8192);
    }
    arb_poly_clear(p);
    return s;
}

int compare_coordinate(const AlgebraicCoordinate& c, const Rational& v, int max_steps) {
    if (c.m.degree() == 1)
        return (c.lo - v).sign();
    Rational lo = c.lo, hi = c.hi;
    for (int steps = 0; steps <= max_steps; ++steps) {
        if (v <= lo) // the root is inside (lo, hi): m(lo) != 0
            return 1;
        if (hi <= v)
            return -1;
        bisect(c.m, lo, hi);
    }
    return 2;
}

QPoly mulmod(const QPoly& a, const QPoly& b, const QPoly& m) {
    QPoly r;
    fmpq_poly_mul(r.get(), a.get(), b.get());
    fmpq_poly_rem(r.get(), r.get(), m.get());
    return r;
}

// The inverse of a (not 0 modulo the irreducible m) in Q[t]/(m).
QPoly invmod(const QPoly& a, const QPoly& m) {
    QPoly g, s, t;
    fmpq_poly_xgcd(g.get(), s.get(), t.get(), a.get(), m.get());
    // g = gcd = 1 (monic): s a + t m = 1.
    fmpq_poly_rem(s.get(), s.get(), m.get());
    return s;
}

void strip(KPoly& a) {
    while (!a.empty() && a.back().is_zero())
        a.pop_back();
}

// gcd in K[e], K = Q[t]/(m), made monic; empty for gcd(0, 0).
KPoly kgcd(KPoly a, KPoly b, const QPoly& m) {
    strip(a);
    strip(b);
    while (!b.empty()) {
        // a <- a rem b
        const QPoly inv = invmod(b.back(), m);
        while (a.size() >= b.size()) {
            const QPoly q = mulmod(a.back(), inv, m);
            const std::size_t shift = a.size() - b.size();
            for (std::size_t i = 0; i < b.size(); ++i) {
                const QPoly qb = mulmod(q, b[i], m);
                fmpq_poly_sub(a[i + shift].get(), a[i + shift].get(), qb.get());
            }
            a.back() = QPoly{}; // exactly cancelled
            strip(a);
        }
        std::swap(a, b);
    }
    if (!a.empty()) {
        const QPoly inv = invmod(a.back(), m);
        for (QPoly& c : a)
            c = mulmod(c, inv, m);
    }
    return a;
}

// P(x, y) as a polynomial in the other variable with coefficients in Q[t]/(m), t the base.
KPoly fiber(const Polynomial& P, int base, const QPoly& m) {
    const Grid<Rational> g = P.dense();
    const int other = 1 - base;
    KPoly out(std::size_t(g.deg[std::size_t(other)] + 1));
    for (int j = 0; j <= g.deg[1]; ++j)
        for (int i = 0; i <= g.deg[0]; ++i) {
            const Rational& v = g.at(i, j);
            if (v.sign() == 0)
                continue;
            const int e = other == 1 ? j : i, t = base == 0 ? i : j;
            Rational cur;
            fmpq_poly_get_coeff_fmpq(cur.get(), out[std::size_t(e)].get(), t);
            cur = cur + v;
            fmpq_poly_set_coeff_fmpq(out[std::size_t(e)].get(), t, cur.get());
        }
    for (QPoly& c : out)
        fmpq_poly_rem(c.get(), c.get(), m.get());
    strip(out);
    return out;
}

// P with the other variable replaced by rep(t), modulo m.
QPoly reduce(const Polynomial& P, int base, const QPoly& rep, const QPoly& m) {
    const KPoly f = fiber(P, base, m);
    QPoly acc;
    for (std::size_t k = f.size(); k-- > 0;) {
        acc = mulmod(acc, rep, m);
        fmpq_poly_add(acc.get(), acc.get(), f[k].get());
    }
    return acc;
}

// The monic irreducible factors over Q of p (p != 0).
std::vector<QPoly> factors(const QPoly& p) {
    fmpz_poly_t z;
    fmpz_poly_init(z);
    fmpq_poly_get_numerator(z, p.get());
    fmpz_poly_factor_t fac;
    fmpz_poly_factor_init(fac);
    fmpz_poly_factor(fac, z);
    std::vector<QPoly> out;
    for (slong i = 0; i < fac->num; ++i) {
        if (fmpz_poly_degree(fac->p + i) < 1)
            continue;
        QPoly q;
        fmpq_poly_set_fmpz_poly(q.get(), fac->p + i);
        fmpq_poly_make_monic(q.get(), q.get());
        out.push_back(std::move(q));
    }
    fmpz_poly_factor_clear(fac);
    fmpz_poly_clear(z);
    return out;
}

struct RootInterval {
    Rational lo, hi;
};

// Isolating intervals of the real roots of the irreducible m, ascending; false if a sign
// change could not be certified (nothing is claimed then).
bool real_roots(const QPoly& m, std::vector<RootInterval>& out) {
    out.clear();
    const slong d = fmpq_poly_degree(m.get());
    if (d == 1) {
        Rational c0, c1;
        fmpq_poly_get_coeff_fmpq(c0.get(), m.get(), 0);
        fmpq_poly_get_coeff_fmpq(c1.get(), m.get(), 1);
        const Rational r = Rational(0) - c0 / c1;
        out.push_back({r, r});
        return true;
    }
    fmpz_poly_t z;
    fmpz_poly_init(z);
    fmpq_poly_get_numerator(z, m.get());
    acb_ptr roots = _acb_vec_init(d);
    arb_fmpz_poly_complex_roots(roots, z, 0, 64);
    bool ok = true;
    arf_t b;
    arf_init(b);
    for (slong i = 0; i < d && ok; ++i) {
        if (!arb_is_zero(acb_imagref(roots + i)))
            break; // the real roots come first
        RootInterval r;
        arb_get_lbound_arf(b, acb_realref(roots + i), 256);
        arf_get_fmpq(r.lo.get(), b);
        arb_get_ubound_arf(b, acb_realref(roots + i), 256);
        arf_get_fmpq(r.hi.get(), b);
        ok = sign_at(m, r.lo) * sign_at(m, r.hi) < 0;
        out.push_back(r);
    }
    arf_clear(b);
    _acb_vec_clear(roots, d);
    fmpz_poly_clear(z);
    return ok;
}

// False when m certainly has no root in [lo, hi] (Arb evaluation on the interval).
bool may_vanish_on(const QPoly& m, const Rational& lo, const Rational& hi) {
    const slong prec = 128;
    ArbBall x, v;
    ball_of(x.v, lo, hi, prec);
    arb_poly_t p;
    arb_poly_init(p);
    arb_poly_set_fmpq_poly(p, m.get(), prec);
    arb_poly_evaluate(v.v, p, x.v, prec);
    arb_poly_clear(p);
    return ball_sign(v.v) == 2;
}

Polynomial lift(const QPoly& p, int var) {
    Polynomial out(2);
    fmpq_mpoly_set_fmpq_poly(out.get(), p.get(), var, out.ctx());
    return out;
}

// The coordinate rep(root of base): its minimal polynomial, index and isolating interval.
bool other_coordinate(const AlgebraicCoordinate& base, const QPoly& rep,
                      AlgebraicCoordinate& out) {
    if (rep.degree() <= 0) {
        Rational r0;
        fmpq_poly_get_coeff_fmpq(r0.get(), rep.get(), 0);
        fmpq_poly_zero(out.m.get());
        fmpq_poly_set_coeff_si(out.m.get(), 1, 1);
        const Rational neg = Rational(0) - r0;
        fmpq_poly_set_coeff_fmpq(out.m.get(), 0, neg.get());
        out.index = 0;
        out.lo = out.hi = r0;
        return true;
    }
    // The characteristic polynomial Res_t(m(t), s - rep(t)), and its factor that vanishes at
    // rep (exactly, in Q[t]/(m)).
    const Polynomial s = Polynomial::variable(2, 1);
    const Polynomial chi = resultant(lift(base.m, 0), s - lift(rep, 0), 0);
    QPoly c;
    if (!fmpq_mpoly_get_fmpq_poly(c.get(), chi.get(), 1, chi.ctx()) || c.is_zero())
        return false;
    for (const QPoly& q : factors(c)) {
        QPoly comp;
        fmpq_poly_compose(comp.get(), q.get(), rep.get());
        fmpq_poly_rem(comp.get(), comp.get(), base.m.get());
        if (!comp.is_zero())
            continue;
        std::vector<RootInterval> roots;
        if (!real_roots(q, roots))
            return false;
        // Which real root of q is rep(base root): refine the base until the enclosure of
        // rep meets exactly one of q's (disjoint) isolating intervals.
        Rational lo = base.lo, hi = base.hi;
        arb_poly_t p;
        arb_poly_init(p);
        int found = -1;
        for (int step = 0; step < 400 && found < 0; ++step) {
            const slong prec = 128 + 8 * step;
            ArbBall x, v;
            ball_of(x.v, lo, hi, prec);
            arb_poly_set_fmpq_poly(p, rep.get(), prec);
            arb_poly_evaluate(v.v, p, x.v, prec);
            int hits = 0, last = -1;
            for (std::size_t k = 0; k < roots.size(); ++k) {
                ArbBall r;
                ball_of(r.v, roots[k].lo, roots[k].hi, prec);
                if (arb_overlaps(r.v, v.v))
                    ++hits, last = int(k);
            }
            if (hits == 1)
                found = last;
            else if (hits == 0)
                break; // cannot happen: rep(root) is a real root of q
            else
                for (int k = 0; k < 4; ++k)
                    bisect(base.m, lo, hi);
        }
        arb_poly_clear(p);
        if (found < 0)
            return false;
        out.m = q;
        out.index = found;
        out.lo = roots[std::size_t(found)].lo;
        out.hi = roots[std::size_t(found)].hi;
        return true;
    }
    return false;
}

// The points found with `base` as the generating coordinate; `settled` false when some root
// of the resultant in the box's base range had no linear gcd.
// The largest degree of the field Q(x*) in which the gcd is computed (see zeros_over).
constexpr long max_field_degree = 16;

void zeros_over(const Polynomial& f, const Polynomial& g, const std::array<Rational, 4>& box,
                int base, long max_resultant_degree, std::vector<AlgebraicPoint>& out,
                std::set<std::string>& keys, bool& settled) {
    settled = true;
    const int other = 1 - base;
    // deg Res <= tdeg f * tdeg g: skip hopeless directions before the resultant itself.
    if (fmpq_mpoly_total_degree_si(f.get(), f.ctx()) * fmpq_mpoly_total_degree_si(g.get(), g.ctx()) >
        max_resultant_degree) {
        settled = false;
        return;
    }
    // Neither depends on the eliminated variable: Res is the empty Sylvester determinant, 1,
    // whatever f and g are, so it cannot tell whether they share a root in the base. If they
    // do (gcd not constant), f and g vanish on whole lines: nothing isolated, not settled.
    // (Found by review: f = x^2 - 2, g = (x^2 - 2)(x + 3) was reported complete with no zero.)
    if (f.degree(other) == 0 && g.degree(other) == 0) {
        const Polynomial h = gcd(f, g);
        settled = !h.is_zero() && h.degree(base) == 0;
        return;
    }
    const Polynomial R = resultant(f, g, other);
    QPoly r;
    if (!fmpq_mpoly_get_fmpq_poly(r.get(), R.get(), base, R.ctx()) || r.is_zero()) {
        settled = false;
        return;
    }
    if (r.degree() < 1)
        return; // a nonzero constant: no common zero at all
    if (r.degree() > max_resultant_degree) {
        settled = false;
        return;
    }
    const Rational &b0 = box[std::size_t(2 * base)], &b1 = box[std::size_t(2 * base + 1)];
    const Rational &e0 = box[std::size_t(2 * other)], &e1 = box[std::size_t(2 * other + 1)];
    std::vector<RootInterval> roots;
    for (const QPoly& m : factors(r)) {
        if (!may_vanish_on(m, b0, b1))
            continue; // no root in the box's range: not isolated at all
        // Euclid in Q[t]/(m) lets the rational coefficients grow with deg m and the input's
        // bits: a near-degenerate l_8 scene (four sites, one moved by 2^-30) has irreducible
        // factors of degree about 49 and spent over 10 minutes here (review). A factor of
        // higher degree that may vanish in the box's range is left unsettled (nothing
        // claimed); the degenerate vertices of symmetric and rational inputs lie on factors of
        // low degree (l_8 mirror pairs: 7).
        if (m.degree() > max_field_degree) {
            settled = false;
            continue;
        }
        if (!real_roots(m, roots)) {
            settled = false;
            continue;
        }
        for (std::size_t i = 0; i < roots.size(); ++i) {
            AlgebraicPoint p;
            AlgebraicCoordinate& cb = p.c[std::size_t(base)];
            cb.m = m;
            cb.index = int(i);
            cb.lo = roots[i].lo;
            cb.hi = roots[i].hi;
            const int s0 = compare_coordinate(cb, b0, 4000), s1 = compare_coordinate(cb, b1, 4000);
            if (s0 == 2 || s1 == 2) {
                settled = false;
                continue;
            }
            if (s0 < 0 || s1 > 0)
                continue; // outside the box's range
            const KPoly h = kgcd(fiber(f, base, m), fiber(g, base, m), m);
            if (h.size() == 1)
                continue; // no common zero above this root
            if (h.size() != 2) {
                settled = false; // several (or a whole line of) common zeros above it
                continue;
            }
            p.base = base;
            fmpq_poly_neg(p.rep.get(), h[0].get()); // h monic: e + h0, e = -h0
            if (!reduce(f, base, p.rep, m).is_zero() || !reduce(g, base, p.rep, m).is_zero()) {
                settled = false; // cannot happen; nothing is claimed
                continue;
            }
            if (!other_coordinate(cb, p.rep, p.c[std::size_t(other)])) {
                settled = false;
                continue;
            }
            const int t0 = p.compare(other, e0), t1 = p.compare(other, e1);
            if (t0 == 2 || t1 == 2) {
                settled = false;
                continue;
            }
            if (t0 < 0 || t1 > 0)
                continue;
            if (keys.insert(p.key()).second)
                out.push_back(std::move(p));
        }
    }
}

} // namespace

std::string AlgebraicPoint::key() const {
    return c[0].m.str() + "#" + std::to_string(c[0].index) + "|" + c[1].m.str() + "#" +
           std::to_string(c[1].index);
}

int AlgebraicPoint::compare(int axis, const Rational& v, int max_steps) const {
    return compare_coordinate(c[std::size_t(axis)], v, max_steps);
}

int AlgebraicPoint::sign(const Polynomial& P, int max_steps) const {
    const AlgebraicCoordinate& b = c[std::size_t(base)];
    const QPoly r = reduce(P, base, rep, b.m);
    if (r.is_zero())
        return 0;
    return sign_on_root(b, r, max_steps);
}

std::array<double, 2> AlgebraicPoint::approx() const {
    std::array<double, 2> out{};
    for (std::size_t k = 0; k < 2; ++k)
        out[k] = ((c[k].lo + c[k].hi) * Rational(1, 2)).to_double_down();
    return out;
}

std::vector<AlgebraicPoint> common_zeros(const Polynomial& f, const Polynomial& g,
                                         const std::array<Rational, 4>& box, bool& complete,
                                         long max_resultant_degree) {
    std::vector<AlgebraicPoint> out;
    std::set<std::string> keys;
    bool settled = false;
    zeros_over(f, g, box, 0, max_resultant_degree, out, keys, settled);
    complete = settled;
    if (!settled) {
        zeros_over(f, g, box, 1, max_resultant_degree, out, keys, settled);
        complete = settled;
    }
    return out;
}

} // namespace algvor

#include "certify/exact/apollonius.hpp"

#include <flint/fmpq.h>
#include <flint/fmpz.h>

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <utility>

namespace algvor {

bool circle_from_offset(const Polynomial& g, ExactCircle& out) {
    if (g.nvars() != 3 || g.degree(0) != 2 || g.degree(1) != 2 || g.degree(2) != 2)
        return false;
    // g = x^2 + y^2 - z^2 - 2 cx x - 2 cy y - 2 r z + (cx^2 + cy^2 - r^2), term by term (the
    // form of circle_offset, implicitize.hpp), and no other term.
    const Grid<Rational> q = g.dense();
    const Rational minus_half(-1, 2);
    ExactCircle c{q.at(1, 0, 0) * minus_half, q.at(0, 1, 0) * minus_half,
                  q.at(0, 0, 1) * minus_half};
    if (c.r.sign() < 0)
        return false;
    for (int k = 0; k <= 2; ++k)
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 2; ++i) {
                const int total = i + j + k;
                Rational want(0);
                if (total == 0)
                    want = c.cx * c.cx + c.cy * c.cy - c.r * c.r;
                else if (total == 1)
                    continue; // the linear terms define c
                else if (total == 2 && (i == 2 || j == 2))
                    want = Rational(1);
                else if (total == 2 && k == 2)
                    want = Rational(-1);
                if (!(q.at(i, j, k) == want))
                    return false;
            }
    out = std::move(c);
    return true;
}

namespace {

const Rational& zero() {
    static const Rational z(0);
    return z;
}

// a + b sqrt(D) for the D of the triple being solved (b = 0 for every number when D is a
// rational square or no root was taken).
struct QD {
    Rational a, b;
};

struct Field2 {
    Rational D; ///< > 0 and no rational square, or 0 (then every b is 0)

    QD add(const QD& u, const QD& v) const { return {u.a + v.a, u.b + v.b}; }
    QD sub(const QD& u, const QD& v) const { return {u.a - v.a, u.b - v.b}; }
    QD mul(const QD& u, const QD& v) const {
        return {u.a * v.a + u.b * v.b * D, u.a * v.b + u.b * v.a};
    }
    QD sub(const QD& u, const Rational& v) const { return {u.a - v, u.b}; }
    QD add(const QD& u, const Rational& v) const { return {u.a + v, u.b}; }
    // Exact: sqrt(D) is irrational, so a + b sqrt(D) = 0 only for a = b = 0, and where a and b
    // have opposite signs the larger of a^2, b^2 D decides.
    int sign(const QD& u) const {
        const int sa = u.a.sign(), sb = u.b.sign();
        if (sb == 0)
            return sa;
        if (sa == 0 || sa == sb)
            return sb;
        const Rational a2 = u.a * u.a, b2d = u.b * u.b * D;
        return b2d < a2 ? sa : sb;
    }
};

bool is_square(const Rational& q) {
    return q.sign() >= 0 && fmpz_is_square(fmpq_numref(q.get())) &&
           fmpz_is_square(fmpq_denref(q.get()));
}

Rational rational_sqrt(const Rational& q) { // q a square
    Rational r;
    fmpz_sqrt(fmpq_numref(r.get()), fmpq_numref(q.get()));
    fmpz_sqrt(fmpq_denref(r.get()), fmpq_denref(q.get()));
    return r;
}

// floor(q 2^k) / 2^k, or with `up` ceil(q 2^k) / 2^k, exactly.
Rational dyadic_floor(const Rational& q, long k, bool up) {
    fmpz_t n, s;
    fmpz_init(n);
    fmpz_init(s);
    fmpz_mul_2exp(n, fmpq_numref(q.get()), ulong(k));
    if (up)
        fmpz_cdiv_q(s, n, fmpq_denref(q.get()));
    else
        fmpz_fdiv_q(s, n, fmpq_denref(q.get()));
    Rational r;
    fmpz_one(n);
    fmpz_mul_2exp(n, n, ulong(k));
    fmpq_set_fmpz_frac(r.get(), s, n);
    fmpz_clear(n);
    fmpz_clear(s);
    return r;
}

// [lo, hi] with lo <= sqrt(D) <= hi, of width about 2^-k relative to the scale of D.
void sqrt_bounds(const Rational& D, long k, Rational& lo, Rational& hi) {
    // sqrt(p / q) = sqrt(p q) / q; isqrt(p q 4^k) / (q 2^k) <= sqrt(D) < (that + 1) / (q 2^k)
    fmpz_t N, s, den;
    fmpz_init(N);
    fmpz_init(s);
    fmpz_init(den);
    fmpz_mul(N, fmpq_numref(D.get()), fmpq_denref(D.get()));
    fmpz_mul_2exp(N, N, ulong(2 * k));
    fmpz_sqrt(s, N);
    fmpz_mul_2exp(den, fmpq_denref(D.get()), ulong(k));
    fmpq_set_fmpz_frac(lo.get(), s, den);
    fmpz_add_ui(s, s, 1);
    fmpq_set_fmpz_frac(hi.get(), s, den);
    fmpz_clear(N);
    fmpz_clear(s);
    fmpz_clear(den);
}

QPoly linear_poly(const Rational& c0, const Rational& c1) { // c0 + c1 t
    QPoly p;
    fmpq_poly_set_coeff_fmpq(p.get(), 0, c0.get());
    fmpq_poly_set_coeff_fmpq(p.get(), 1, c1.get());
    return p;
}

// The coordinate a + b sqrt(D): monic minimal polynomial, root index, dyadic isolating
// interval certified by a sign change of m (for b = 0: the rational a).
AlgebraicCoordinate coordinate(const Field2& F, const QD& u) {
    AlgebraicCoordinate c;
    if (u.b.sign() == 0) {
        c.m = linear_poly(zero() - u.a, Rational(1));
        c.index = 0;
        c.lo = u.a;
        c.hi = u.a;
        return c;
    }
    // (t - a)^2 - b^2 D; the larger root when b > 0.
    fmpq_poly_set_coeff_fmpq(c.m.get(), 2, Rational(1).get());
    fmpq_poly_set_coeff_fmpq(c.m.get(), 1, (Rational(-2) * u.a).get());
    fmpq_poly_set_coeff_fmpq(c.m.get(), 0, (u.a * u.a - u.b * u.b * F.D).get());
    c.index = u.b.sign() > 0 ? 1 : 0;
    auto m_sign = [&](const Rational& t) {
        Rational v;
        fmpq_poly_evaluate_fmpq(v.get(), c.m.get(), t.get());
        return v.sign();
    };
    for (long k = 64;; k *= 2) {
        Rational slo, shi;
        sqrt_bounds(F.D, k, slo, shi);
        Rational lo = u.a + u.b * slo, hi = u.a + u.b * shi;
        if (hi < lo)
            std::swap(lo, hi);
        lo = dyadic_floor(lo, k, false);
        hi = dyadic_floor(hi, k, true);
        // The conjugate a - b sqrt(D) is 2 |b| sqrt(D) away: for k large it is outside, and
        // a sign change then proves that exactly one root (this one) is inside.
        if (m_sign(lo) * m_sign(hi) < 0) {
            c.lo = std::move(lo);
            c.hi = std::move(hi);
            return c;
        }
    }
}

// The canonical point of (x, y) in Q(sqrt D).
AlgebraicPoint canonical(const Field2& F, const QD& x, const QD& y) {
    AlgebraicPoint p;
    p.c[0] = coordinate(F, x);
    p.c[1] = coordinate(F, y);
    // The base generates the field: an irrational coordinate if there is one; the other is
    // affine in it (y = c + e sqrt D = c + e (x - a) / b).
    const int base = x.b.sign() != 0 ? 0 : y.b.sign() != 0 ? 1 : 0;
    const QD& bu = base == 0 ? x : y;
    const QD& ou = base == 0 ? y : x;
    p.base = base;
    if (bu.b.sign() == 0) {
        p.rep = linear_poly(ou.a, zero());
    } else {
        const Rational s = ou.b / bu.b;
        p.rep = linear_poly(ou.a - s * bu.a, s);
    }
    return p;
}

double approx_of(const AlgebraicCoordinate& c) {
    if (c.m.degree() == 1)
        return c.lo.to_double_down();
    return ((c.lo + c.hi) * Rational(1, 2)).to_double_down();
}

} // namespace

std::vector<ApolloniusPoint> apollonius_points(const std::vector<ExactCircle>& C,
                                               const std::array<Rational, 4>& box,
                                               bool& complete) {
    complete = true;
    const std::size_t n = C.size();
    std::vector<ApolloniusPoint> out;
    std::map<std::string, std::size_t> seen; // canonical key -> index into out
    std::vector<Rational> K(n);              // cx^2 + cy^2 - r^2
    for (std::size_t i = 0; i < n; ++i)
        K[i] = C[i].cx * C[i].cx + C[i].cy * C[i].cy - C[i].r * C[i].r;
    const Rational half(1, 2);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
            for (std::size_t k = j + 1; k < n; ++k) {
                // Rows: (c_m - c_i, r_m - r_i) . (x, y, t) = (K_m - K_i) / 2, m = j, k.
                std::array<std::array<Rational, 3>, 2> A;
                std::array<Rational, 2> b;
                const std::size_t mm[2] = {j, k};
                for (int row = 0; row < 2; ++row) {
                    const ExactCircle& c = C[mm[row]];
                    A[std::size_t(row)] = {c.cx - C[i].cx, c.cy - C[i].cy, c.r - C[i].r};
                    b[std::size_t(row)] = (K[mm[row]] - K[i]) * half;
                }
                // Pivot columns (p, q), free column f: (x, y) first.
                static constexpr int choices[3][3] = {{0, 1, 2}, {0, 2, 1}, {1, 2, 0}};
                int p = -1, q = -1, f = -1;
                Rational det;
                for (const auto& ch : choices) {
                    det = A[0][std::size_t(ch[0])] * A[1][std::size_t(ch[1])] -
                          A[0][std::size_t(ch[1])] * A[1][std::size_t(ch[0])];
                    if (det.sign() != 0) {
                        p = ch[0];
                        q = ch[1];
                        f = ch[2];
                        break;
                    }
                }
                if (p < 0) { // rank < 2: no isolated point from this triple
                    // (parallel bisector lines, or a solution set of positive dimension: not
                    // told apart, both noted as incomplete)
                    complete = false;
                    continue;
                }
                // u_p = P0 + P1 s, u_q = Q0 + Q1 s, u_f = s (Cramer).
                const auto P = std::size_t(p), Q = std::size_t(q), Fc = std::size_t(f);
                std::array<Rational, 3> alpha, beta;
                alpha[P] = (b[0] * A[1][Q] - b[1] * A[0][Q]) / det;
                beta[P] = (A[1][Fc] * A[0][Q] - A[0][Fc] * A[1][Q]) / det;
                alpha[Q] = (A[0][P] * b[1] - A[1][P] * b[0]) / det;
                beta[Q] = (A[1][P] * A[0][Fc] - A[0][P] * A[1][Fc]) / det;
                alpha[Fc] = zero();
                beta[Fc] = Rational(1);
                // E_i = x^2 + y^2 - t^2 - 2 cx x - 2 cy y - 2 r t + K_i = a2 s^2 + a1 s + a0.
                const ExactCircle& ci = C[i];
                const Rational lin[3] = {Rational(-2) * ci.cx, Rational(-2) * ci.cy,
                                         Rational(-2) * ci.r};
                const Rational sgn[3] = {Rational(1), Rational(1), Rational(-1)};
                Rational a2(0), a1(0), a0 = K[i];
                for (std::size_t v = 0; v < 3; ++v) {
                    a2 = a2 + sgn[v] * beta[v] * beta[v];
                    a1 = a1 + Rational(2) * sgn[v] * alpha[v] * beta[v] + lin[v] * beta[v];
                    a0 = a0 + sgn[v] * alpha[v] * alpha[v] + lin[v] * alpha[v];
                }
                // Roots s = sa + sb sqrt(D).
                Field2 F;
                std::vector<QD> roots;
                if (a2.sign() == 0) {
                    if (a1.sign() == 0) {
                        if (a0.sign() == 0)
                            complete = false; // a curve of solutions
                        continue;
                    }
                    roots.push_back({zero() - a0 / a1, zero()});
                } else {
                    const Rational disc = a1 * a1 - Rational(4) * a2 * a0;
                    if (disc.sign() < 0)
                        continue;
                    const Rational mid = zero() - a1 / (Rational(2) * a2);
                    if (is_square(disc)) {
                        const Rational w = rational_sqrt(disc) / (Rational(2) * a2);
                        roots.push_back({mid + w, zero()});
                        if (w.sign() != 0)
                            roots.push_back({mid - w, zero()});
                    } else {
                        F.D = disc;
                        const Rational w = Rational(1) / (Rational(2) * a2);
                        roots.push_back({mid, w});
                        roots.push_back({mid, zero() - w});
                    }
                }
                for (const QD& s : roots) {
                    std::array<QD, 3> u; // x, y, t
                    for (std::size_t v = 0; v < 3; ++v)
                        u[v] = {alpha[v] + beta[v] * s.a, beta[v] * s.b};
                    // In the closed box.
                    if (F.sign(F.sub(u[0], box[0])) < 0 || F.sign(F.sub(u[0], box[1])) > 0 ||
                        F.sign(F.sub(u[1], box[2])) < 0 || F.sign(F.sub(u[1], box[3])) > 0)
                        continue;
                    // Every circle against t: equal, larger, or smaller (then no vertex).
                    std::vector<int> equal;
                    bool least = true, triple_ok = true;
                    for (std::size_t m = 0; m < n && least && triple_ok; ++m) {
                        const QD dx = F.sub(u[0], C[m].cx), dy = F.sub(u[1], C[m].cy);
                        const QD w = F.add(u[2], C[m].r);
                        const int sw = F.sign(w);
                        const int se =
                            sw < 0 ? 1
                                   : F.sign(F.sub(F.add(F.mul(dx, dx), F.mul(dy, dy)), F.mul(w, w)));
                        const bool in_triple = m == i || m == j || m == k;
                        if (sw >= 0 && se == 0)
                            equal.push_back(int(m));
                        else if (in_triple)
                            triple_ok = false; // the other sheet: t + r < 0 there
                        else if (!(sw < 0 || se > 0))
                            least = false;
                    }
                    if (!triple_ok || !least)
                        continue;
                    ApolloniusPoint ap;
                    ap.point = canonical(F, u[0], u[1]);
                    const std::string key = ap.point.key();
                    const auto it = seen.find(key);
                    if (it != seen.end())
                        continue; // the same point from another triple: the same equal set
                    ap.rational = u[0].b.sign() == 0 && u[1].b.sign() == 0;
                    if (ap.rational) {
                        ap.x = u[0].a;
                        ap.y = u[1].a;
                    }
                    ap.approx = {approx_of(ap.point.c[0]), approx_of(ap.point.c[1])};
                    ap.equal = std::move(equal);
                    seen.emplace(key, out.size());
                    out.push_back(std::move(ap));
                }
            }
    return out;
}

bool circles_reaching(const std::vector<ExactCircle>& C, const ApolloniusPoint& ap,
                      std::vector<int>& reaches) {
    const Polynomial X = Polynomial::variable(2, 0), Y = Polynomial::variable(2, 1);
    // The sign of P at the point: exact at a rational point, else AlgebraicPoint::sign.
    auto sign = [&](const Polynomial& P) {
        if (ap.rational) {
            const Rational q[2] = {ap.x, ap.y};
            return P.evaluate(q).sign();
        }
        return ap.point.sign(P);
    };
    const std::size_t k = ap.equal.size();
    std::vector<std::array<Polynomial, 2>> v(k); // q - c_i
    for (std::size_t a = 0; a < k; ++a) {
        const ExactCircle& c = C[std::size_t(ap.equal[a])];
        v[a] = {X - Polynomial(2, c.cx), Y - Polynomial(2, c.cy)};
        const int s = sign(v[a][0] * v[a][0] + v[a][1] * v[a][1]);
        if (s != 1)
            return false; // a centre (or undecided)
    }
    reaches.assign(k, 1);
    for (std::size_t a = 0; a < k; ++a)
        for (std::size_t b = a + 1; b < k; ++b) {
            const int cross = sign(v[a][0] * v[b][1] - v[a][1] * v[b][0]);
            const int dot = sign(v[a][0] * v[b][0] + v[a][1] * v[b][1]);
            if (cross < -1 || cross > 1 || dot < -1 || dot > 1)
                return false;
            if (cross != 0 || dot != 1)
                continue;
            // One direction: the nearer centre's cell is empty.
            const int farther = sign(v[a][0] * v[a][0] + v[a][1] * v[a][1] - v[b][0] * v[b][0] -
                                     v[b][1] * v[b][1]);
            if (farther == 1)
                reaches[b] = 0;
            else if (farther == -1)
                reaches[a] = 0;
            else
                return false; // one centre and radius: identical sites (excluded upstream)
        }
    return true;
}

} // namespace algvor

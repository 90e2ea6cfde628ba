// Offset implicitization by exact resultants. See implicitize.hpp.
//
// How: the parameter s is a fourth variable, so the work happens in a private FLINT context
// of x, y, z, s (lex order); the curve is built in its own frame (centred, axis-aligned for the
// ellipse), s is eliminated by fmpq_mpoly_resultant, the factors free of z are dropped, and
// the result moves to the scene's frame by one composition (a translation, and for the
// ellipse a rotation), which keeps the resultant's inputs small.
#include "certify/exact/implicitize.hpp"

#include <flint/fmpq_mpoly_factor.h>
#include <flint/fmpq_poly.h>
#include <flint/fmpz_poly.h>

#include <stdexcept>

namespace algvor {

namespace {

constexpr int vx = 0, vy = 1, vz = 2, vs = 3;

const fmpq_mpoly_ctx_struct* ctx4() {
    struct Ctx {
        fmpq_mpoly_ctx_t c;
        Ctx() { fmpq_mpoly_ctx_init(c, 4, ORD_LEX); }
        ~Ctx() { fmpq_mpoly_ctx_clear(c); }
    };
    static const Ctx ctx;
    return ctx.c;
}

/// A polynomial in x, y, z, s.
class Q4 {
  public:
    Q4() { fmpq_mpoly_init(p_, ctx4()); }
    explicit Q4(const Rational& c) : Q4() { fmpq_mpoly_set_fmpq(p_, c.get(), ctx4()); }
    static Q4 gen(int v) {
        Q4 r;
        fmpq_mpoly_gen(r.p_, v, ctx4());
        return r;
    }
    Q4(const Q4& o) : Q4() { fmpq_mpoly_set(p_, o.p_, ctx4()); }
    Q4& operator=(const Q4& o) {
        fmpq_mpoly_set(p_, o.p_, ctx4());
        return *this;
    }
    ~Q4() { fmpq_mpoly_clear(p_, ctx4()); }

    friend Q4 operator+(const Q4& a, const Q4& b) {
        Q4 r;
        fmpq_mpoly_add(r.p_, a.p_, b.p_, ctx4());
        return r;
    }
    friend Q4 operator-(const Q4& a, const Q4& b) {
        Q4 r;
        fmpq_mpoly_sub(r.p_, a.p_, b.p_, ctx4());
        return r;
    }
    friend Q4 operator*(const Q4& a, const Q4& b) {
        Q4 r;
        fmpq_mpoly_mul(r.p_, a.p_, b.p_, ctx4());
        return r;
    }
    Q4 pow(unsigned e) const {
        Q4 r;
        fmpq_mpoly_pow_ui(r.p_, p_, e, ctx4());
        return r;
    }
    fmpq_mpoly_struct* get() { return p_; }
    const fmpq_mpoly_struct* get() const { return p_; }

  private:
    fmpq_mpoly_t p_;
};

/// sum_j c[j] s^j.
Q4 in_s(const std::vector<Rational>& c) {
    const Q4 s = Q4::gen(vs);
    Q4 r;
    for (std::size_t j = c.size(); j-- > 0;)
        r = r * s + Q4(c[j]);
    return r;
}

/// Res_s(a, b), its factors free of z dropped, squarefree, as a polynomial in x, y, z.
Polynomial eliminate_s(const Q4& a, const Q4& b) {
    Q4 res;
    if (!fmpq_mpoly_resultant(res.get(), a.get(), b.get(), vs, ctx4()))
        throw EliminationError("implicitize: FLINT could not compute the resultant");
    if (fmpq_mpoly_is_zero(res.get(), ctx4()))
        throw EliminationError("implicitize: the resultant vanishes identically");
    fmpq_mpoly_factor_t f;
    fmpq_mpoly_factor_init(f, ctx4());
    if (!fmpq_mpoly_factor_squarefree(f, res.get(), ctx4())) {
        fmpq_mpoly_factor_clear(f, ctx4());
        throw EliminationError("implicitize: FLINT could not factor the resultant");
    }
    Q4 kept(Rational(1));
    for (slong i = 0; i < f->num; ++i)
        if (fmpq_mpoly_degree_si(f->poly + i, vz, ctx4()) > 0)
            fmpq_mpoly_mul(kept.get(), kept.get(), f->poly + i, ctx4());
    fmpq_mpoly_factor_clear(f, ctx4());

    // Into 3 variables: s no longer occurs.
    Polynomial g(3);
    const slong n = fmpq_mpoly_length(kept.get(), ctx4());
    ulong e4[4];
    fmpq_t c;
    fmpq_init(c);
    for (slong k = 0; k < n; ++k) {
        fmpq_mpoly_get_term_exp_ui(e4, kept.get(), k, ctx4());
        fmpq_mpoly_get_term_coeff_fmpq(c, kept.get(), k, ctx4());
        const ulong e3[3] = {e4[0], e4[1], e4[2]};
        fmpq_mpoly_push_term_fmpq_ui(g.get(), c, e3, g.ctx());
    }
    fmpq_clear(c);
    fmpq_mpoly_sort_terms(g.get(), g.ctx());
    fmpq_mpoly_combine_like_terms(g.get(), g.ctx());
    // Canonical scale: FLINT's monic normalisation (leading coefficient 1 in lex order).
    fmpq_mpoly_make_monic(g.get(), g.get(), g.ctx());
    return g;
}

/// g(X, Y, z) with X = u0 + u1 x + u2 y and Y = w0 + w1 x + w2 y: the move to the scene frame.
Polynomial to_scene_frame(const Polynomial& g, const Polynomial& X, const Polynomial& Y) {
    const Polynomial z = Polynomial::variable(3, 2);
    const fmpq_mpoly_struct* vals[3] = {X.get(), Y.get(), z.get()};
    Polynomial r(3);
    if (!fmpq_mpoly_compose_fmpq_mpoly(
            r.get(), g.get(), const_cast<fmpq_mpoly_struct* const*>(vals), g.ctx(), r.ctx()))
        throw EliminationError("implicitize: FLINT could not compose");
    return r;
}

/// binomial(m, j), exactly.
Rational binomial(int m, int j) {
    Rational r;
    fmpz_bin_uiui(fmpq_numref(r.get()), ulong(m), ulong(j)); // the denominator stays 1
    return r;
}

std::vector<Rational> poly_mul(const std::vector<Rational>& a, const std::vector<Rational>& b) {
    std::vector<Rational> r(a.size() + b.size() - 1, Rational(0));
    for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j)
            r[i + j] = r[i + j] + a[i] * b[j];
    return r;
}

} // namespace

std::vector<Rational> trig_to_rational(const std::vector<Rational>& u, int K) {
    if (u.empty() || u.size() % 2 == 0)
        throw std::invalid_argument("trig_to_rational: 1, 3, 5, ... coefficients are needed");
    if (int(u.size() / 2) > K)
        throw std::invalid_argument("trig_to_rational: K below the highest harmonic");
    const std::vector<Rational> one_s2 = {Rational(1), Rational(0), Rational(1)};
    std::vector<Rational> total(std::size_t(2 * K + 1), Rational(0));
    for (int k = 0; k <= K; ++k) {
        if (std::size_t(2 * k) >= u.size())
            break; // beyond the harmonics given
        const Rational zero(0);
        const Rational& ck = k == 0 ? u[0] : u[std::size_t(2 * k - 1)];
        const Rational& sk = k == 0 ? zero : u[std::size_t(2 * k)];
        if (ck.sign() == 0 && sk.sign() == 0)
            continue;
        // cos kt + i sin kt = (1 + i s)^(2k) / (1 + s^2)^k.
        std::vector<Rational> part(std::size_t(2 * k + 1), Rational(0));
        for (int j = 0; j <= 2 * k; ++j) {
            const Rational b = binomial(2 * k, j);
            // i^j: real for even j with sign (-1)^(j/2), imaginary for odd j, (-1)^((j-1)/2).
            if (j % 2 == 0)
                part[std::size_t(j)] = (j / 2) % 2 == 0 ? ck * b : Rational(0) - ck * b;
            else
                part[std::size_t(j)] = ((j - 1) / 2) % 2 == 0 ? sk * b : Rational(0) - sk * b;
        }
        for (int m = k; m < K; ++m)
            part = poly_mul(part, one_s2);
        for (std::size_t j = 0; j < part.size(); ++j)
            total[j] = total[j] + part[j];
    }
    return total;
}

int support_harmonics(const std::vector<Rational>& fourier) {
    int K = 1;
    for (std::size_t i = 1; i < fourier.size(); ++i)
        if (fourier[i].sign() != 0)
            K = std::max(K, int((i + 1) / 2));
    return K;
}

bool trig_positive(const std::vector<Rational>& u) {
    const int K = std::max(1, int(u.size() / 2));
    const std::vector<Rational> c = trig_to_rational(u, K);
    // Positive at t = pi (the coefficient of s^(2K)) and at t = 0 (the constant), and no real
    // root in s: then positive on the whole circle (t = pi is s at infinity).
    if (c.back().sign() <= 0 || c.front().sign() <= 0)
        return false;
    fmpq_poly_t p, dp, g;
    fmpq_poly_init(p);
    fmpq_poly_init(dp);
    fmpq_poly_init(g);
    for (std::size_t j = 0; j < c.size(); ++j)
        fmpq_poly_set_coeff_fmpq(p, slong(j), c[j].get());
    // Sturm's theorem needs a squarefree polynomial: p / gcd(p, p') has the same real roots.
    fmpq_poly_derivative(dp, p);
    fmpq_poly_gcd(g, p, dp);
    fmpq_poly_div(p, p, g);
    fmpz_poly_t z;
    fmpz_poly_init(z);
    fmpq_poly_get_numerator(z, p);
    const slong roots = fmpz_poly_num_real_roots_sturm(z);
    fmpz_poly_clear(z);
    fmpq_poly_clear(p);
    fmpq_poly_clear(dp);
    fmpq_poly_clear(g);
    return roots == 0;
}

namespace {

/// f (3 variables, z absent) as a squarefree polynomial in x, y, made monic.
Polynomial squarefree_in_xy(const Polynomial& f) {
    if (f.is_zero() || f.degree(2) != 0)
        throw EliminationError("bisector: the elimination vanishes identically");
    fmpq_mpoly_factor_t fac;
    fmpq_mpoly_factor_init(fac, f.ctx());
    if (!fmpq_mpoly_factor_squarefree(fac, f.get(), f.ctx())) {
        fmpq_mpoly_factor_clear(fac, f.ctx());
        throw EliminationError("bisector: FLINT could not factor");
    }
    Polynomial kept(3, Rational(1));
    for (slong i = 0; i < fac->num; ++i)
        fmpq_mpoly_mul(kept.get(), kept.get(), fac->poly + i, f.ctx());
    fmpq_mpoly_factor_clear(fac, f.ctx());
    Polynomial out(2);
    const slong n = fmpq_mpoly_length(kept.get(), kept.ctx());
    ulong e3[3];
    fmpq_t c;
    fmpq_init(c);
    for (slong k = 0; k < n; ++k) {
        fmpq_mpoly_get_term_exp_ui(e3, kept.get(), k, kept.ctx());
        fmpq_mpoly_get_term_coeff_fmpq(c, kept.get(), k, kept.ctx());
        const ulong e2[2] = {e3[0], e3[1]};
        fmpq_mpoly_push_term_fmpq_ui(out.get(), c, e2, out.ctx());
    }
    fmpq_clear(c);
    fmpq_mpoly_sort_terms(out.get(), out.ctx());
    fmpq_mpoly_combine_like_terms(out.get(), out.ctx());
    fmpq_mpoly_make_monic(out.get(), out.get(), out.ctx());
    return out;
}

} // namespace

Polynomial bisector_polynomial(const Polynomial& ga, const Polynomial& gb) {
    if (ga.nvars() != 3 || gb.nvars() != 3)
        throw std::invalid_argument("bisector_polynomial: polynomials in x, y, z are needed");
    return squarefree_in_xy(resultant(ga, gb, 2));
}

Polynomial bisector_polynomial_explicit(const Polynomial& g, const Polynomial& f) {
    if (g.nvars() != 3 || f.nvars() != 2)
        throw std::invalid_argument(
            "bisector_polynomial_explicit: g in x, y, z and f in x, y are needed");
    // f as a polynomial in 3 variables (z absent), then g(x, y, f).
    Polynomial f3(3);
    {
        const slong n = fmpq_mpoly_length(f.get(), f.ctx());
        ulong e2[2];
        fmpq_t c;
        fmpq_init(c);
        for (slong k = 0; k < n; ++k) {
            fmpq_mpoly_get_term_exp_ui(e2, f.get(), k, f.ctx());
            fmpq_mpoly_get_term_coeff_fmpq(c, f.get(), k, f.ctx());
            const ulong e3[3] = {e2[0], e2[1], 0};
            fmpq_mpoly_push_term_fmpq_ui(f3.get(), c, e3, f3.ctx());
        }
        fmpq_clear(c);
        fmpq_mpoly_sort_terms(f3.get(), f3.ctx());
        fmpq_mpoly_combine_like_terms(f3.get(), f3.ctx());
    }
    const Polynomial x = Polynomial::variable(3, 0), y = Polynomial::variable(3, 1);
    const fmpq_mpoly_struct* vals[3] = {x.get(), y.get(), f3.get()};
    Polynomial r(3);
    if (!fmpq_mpoly_compose_fmpq_mpoly(
            r.get(), g.get(), const_cast<fmpq_mpoly_struct* const*>(vals), g.ctx(), r.ctx()))
        throw EliminationError("bisector_polynomial_explicit: FLINT could not compose");
    return squarefree_in_xy(r);
}

Polynomial circle_offset(const Rational& cx, const Rational& cy, const Rational& r) {
    if (r.sign() < 0)
        throw std::invalid_argument("circle_offset: negative radius");
    const Polynomial x = Polynomial::variable(3, 0), y = Polynomial::variable(3, 1),
                     z = Polynomial::variable(3, 2);
    return (x - Polynomial(3, cx)).pow(2) + (y - Polynomial(3, cy)).pow(2) -
           (z + Polynomial(3, r)).pow(2);
}

Polynomial ellipse_offset(const Rational& cx, const Rational& cy, const Rational& a,
                          const Rational& b, const Rational& rc, const Rational& rs) {
    if (b.sign() <= 0 || a < b)
        throw std::invalid_argument("ellipse_offset: a >= b > 0 is required");
    if (!(rc * rc + rs * rs == Rational(1)))
        throw std::invalid_argument("ellipse_offset: rc^2 + rs^2 != 1");
    // A circle: the normal condition and the distance then share the factor 1 + s^2 (both
    // vanish at s = +-i), so their resultant is 0; its offset is the cone.
    if (a == b)
        return circle_offset(cx, cy, a);
    const Q4 X = Q4::gen(vx), Y = Q4::gen(vy), Z = Q4::gen(vz), s = Q4::gen(vs);
    const Q4 one(Rational(1)), A(a), B(b);
    const Q4 p = one + s * s, m = one - s * s;
    // (q - P) . T with T = (-2 a s, b (1 - s^2)) along P', times (1 + s^2).
    const Q4 ex = X * p - A * m, ey = Y * p - Q4(Rational(2)) * B * s;
    const Q4 normal = ex * (Q4(Rational(-2)) * A * s) + ey * (B * m);
    const Q4 dist = ex * ex + ey * ey - Z * Z * p * p;
    const Polynomial local = eliminate_s(normal, dist);
    // Local coordinates of q: R^T (q - c).
    const Polynomial x = Polynomial::variable(3, 0), y = Polynomial::variable(3, 1);
    const Polynomial dx = x - Polynomial(3, cx), dy = y - Polynomial(3, cy);
    const Polynomial C(3, rc), S(3, rs);
    return to_scene_frame(local, C * dx + S * dy, C * dy - S * dx);
}

Polynomial support_offset(const Rational& cx, const Rational& cy,
                          const std::vector<Rational>& fourier) {
    if (fourier.empty() || fourier.size() % 2 == 0)
        throw std::invalid_argument("support_offset: an odd number of Fourier coefficients");
    const int K = support_harmonics(fourier);
    std::vector<Rational> h(std::size_t(2 * K + 1), Rational(0)), dh = h;
    for (std::size_t i = 0; i < h.size() && i < fourier.size(); ++i) // the rest are zeros
        h[i] = fourier[i];
    // h' = sum_k k (f(2k) cos kt - f(2k-1) sin kt).
    for (int k = 1; k <= K; ++k) {
        dh[std::size_t(2 * k - 1)] = Rational(k) * h[std::size_t(2 * k)];
        dh[std::size_t(2 * k)] = Rational(0) - Rational(k) * h[std::size_t(2 * k - 1)];
    }
    std::vector<Rational> cos_t(std::size_t(2 * K + 1), Rational(0)), sin_t = cos_t;
    cos_t[1] = Rational(1);
    sin_t[2] = Rational(1);
    const Q4 X = Q4::gen(vx), Y = Q4::gen(vy), Z = Q4::gen(vz), s = Q4::gen(vs);
    const Q4 C = in_s(trig_to_rational(cos_t, K)), S = in_s(trig_to_rational(sin_t, K));
    const Q4 H = in_s(trig_to_rational(h, K)), dH = in_s(trig_to_rational(dh, K));
    const Q4 p = (Q4(Rational(1)) + s * s).pow(unsigned(K));
    // A = (z - phi) (1 + s^2)^K, B = phi' (1 + s^2)^K, phi = n . q - h, phi' = n' . q - h'.
    const Q4 Aeq = Z * p - (X * C + Y * S) + H;
    const Q4 Beq = (Y * C - X * S) - dH;
    const Polynomial local = eliminate_s(Aeq, Beq);
    const Polynomial x = Polynomial::variable(3, 0), y = Polynomial::variable(3, 1);
    return to_scene_frame(local, x - Polynomial(3, cx), y - Polynomial(3, cy));
}

} // namespace algvor

#include "src/io/verify.hpp"

#include "certify/arb/ball.hpp"

#include <flint/fmpq_mpoly.h>
#include <flint/fmpq_poly.h>
#include <flint/fmpz_poly.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <memory>

namespace algvor {

namespace {

// ---------------------------------------------------------------------------------------------
// Random points: xoshiro256** (Blackman and Vigna), seeded by splitmix64.

std::uint64_t splitmix64(std::uint64_t& s) {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

class Xoshiro256 {
  public:
    explicit Xoshiro256(std::uint64_t seed) {
        for (auto& w : s_)
            w = splitmix64(seed);
    }
    std::uint64_t next() {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }
    /// Uniform in [0, 1): the top 53 bits.
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }

  private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    std::uint64_t s_[4];
};

// ---------------------------------------------------------------------------------------------
// Fields in doubles: monomial coefficients, x fastest.

constexpr double unit_roundoff = 0x1.0p-53;

struct DoubleField {
    int dx = 0, dy = 0;
    std::vector<double> c;   ///< (dx+1)(dy+1), index i + (dx+1) j: coefficient of x^i y^j
    std::vector<double> abs; ///< |c|
    double at(int i, int j) const { return c[std::size_t(i + (dx + 1) * j)]; }
    /// Rounding-error factor of a Horner evaluation or a Taylor shift, with room to spare
    /// (see value() and enclose()).
    double gamma() const { return double(4 * (dx + dy) + 8) * unit_roundoff; }
};

DoubleField to_double_field(const Polynomial& f) {
    const Grid<Rational> g = f.dense();
    DoubleField d;
    d.dx = g.deg[0];
    d.dy = g.nvars > 1 ? g.deg[1] : 0;
    const std::size_t n = std::size_t(d.dx + 1) * std::size_t(d.dy + 1);
    d.c.resize(n);
    d.abs.resize(n);
    for (int j = 0; j <= d.dy; ++j)
        for (int i = 0; i <= d.dx; ++i) {
            const std::size_t k = std::size_t(i + (d.dx + 1) * j);
            // the nearest double below: within one ulp, inside the error bound's room
            const double v = g.at(i, j).to_double_down();
            d.c[k] = v;
            d.abs[k] = std::fabs(v) + std::fabs(g.at(i, j).to_double_up() - v);
        }
    return d;
}

/// Value at (x, y) with an error bound: |f(x,y) - value| <= err. Nested Horner: the error is
/// at most gamma_{2dx+2dy+1} sum |c_ij| |x|^i |y|^j, plus the coefficients' rounding
/// (u |c_ij|); gamma() holds twice that, which also covers the rounding in the magnitude sum.
struct ValueBound {
    double v, err;
};

ValueBound value(const DoubleField& f, double x, double y) {
    const double ax = std::fabs(x), ay = std::fabs(y);
    double acc = 0, mag = 0;
    for (int j = f.dy; j >= 0; --j) {
        double q = 0, m = 0;
        for (int i = f.dx; i >= 0; --i) {
            const std::size_t k = std::size_t(i + (f.dx + 1) * j);
            q = q * x + f.c[k];
            m = m * ax + f.abs[k];
        }
        acc = acc * y + q;
        mag = mag * ay + m;
    }
    return {acc, f.gamma() * mag + std::numeric_limits<double>::denorm_min() * 16};
}

/// Range of f over the box [cx +- rx] x [cy +- ry]: the Taylor form at the centre,
/// f(c + h) = sum t_ij hx^i hy^j, encloses f in t_00 +- sum_{(i,j) != 0} |t_ij| rx^i ry^j
/// (quadratically tight). Rounding: the Taylor shift's error, weighted by rx^i ry^j, is at
/// most gamma * sum |c_kl| (|cx| + rx)^k (|cy| + ry)^l, which is added on both sides.
struct Range {
    double lo, hi;
};

Range enclose(const DoubleField& f, double cx, double cy, double rx, double ry,
              std::vector<double>& work) {
    const int nx = f.dx + 1, ny = f.dy + 1;
    const std::size_t count = f.c.size();
    double local[64]; // fields of degree <= 7 in x and y need no heap
    double* t = local;
    if (count > 64) {
        work.resize(count);
        t = work.data();
    }
    for (std::size_t k = 0; k < count; ++k)
        t[k] = f.c[k];
    // Shift in x: each row (fixed j) by repeated synthetic division at cx.
    for (int j = 0; j < ny; ++j) {
        double* row = t + std::size_t(nx * j);
        for (int k = 0; k < nx - 1; ++k)
            for (int i = nx - 2; i >= k; --i)
                row[i] += cx * row[i + 1];
    }
    // Shift in y: each column (fixed i).
    for (int i = 0; i < nx; ++i)
        for (int k = 0; k < ny - 1; ++k)
            for (int j = ny - 2; j >= k; --j)
                t[std::size_t(i + nx * j)] += cy * t[std::size_t(i + nx * (j + 1))];

    double spread = 0, ryj = 1;
    for (int j = 0; j < ny; ++j, ryj *= ry) {
        double rxi = 1;
        for (int i = 0; i < nx; ++i, rxi *= rx)
            if (i || j)
                spread += std::fabs(t[std::size_t(i + nx * j)]) * rxi * ryj;
    }
    const double X = std::fabs(cx) + rx, Y = std::fabs(cy) + ry;
    double mag = 0;
    for (int j = ny - 1; j >= 0; --j) {
        double m = 0;
        for (int i = nx - 1; i >= 0; --i)
            m = m * X + f.abs[std::size_t(i + nx * j)];
        mag = mag * Y + m;
    }
    const double pad = f.gamma() * mag + spread * 4 * unit_roundoff +
                       std::numeric_limits<double>::denorm_min() * 16;
    return {t[0] - spread - pad, t[0] + spread + pad};
}

// ---------------------------------------------------------------------------------------------
// Fields in Arb balls: the exact coefficients, rounded once to 512 bits into the radius.

struct BallField {
    int dx = 0, dy = 0;
    std::vector<Ball> c;
};

BallField to_ball_field(const Polynomial& f) {
    const Grid<Rational> g = f.dense();
    BallField b;
    b.dx = g.deg[0];
    b.dy = g.nvars > 1 ? g.deg[1] : 0;
    b.c.reserve(std::size_t(b.dx + 1) * std::size_t(b.dy + 1));
    for (int j = 0; j <= b.dy; ++j)
        for (int i = 0; i <= b.dx; ++i)
            b.c.push_back(Ball::from_rational(g.at(i, j), 512));
    return b;
}

/// A ball containing f(x, y) (x, y exact doubles), Horner in Arb at `prec` bits.
Ball evaluate(const BallField& f, const Ball& x, const Ball& y, slong prec) {
    Ball acc, q;
    for (int j = f.dy; j >= 0; --j) {
        arb_zero(q.get());
        for (int i = f.dx; i >= 0; --i) {
            arb_mul(q.get(), q.get(), x.get(), prec);
            arb_add(q.get(), q.get(), f.c[std::size_t(i + (f.dx + 1) * j)].get(), prec);
        }
        arb_mul(acc.get(), acc.get(), y.get(), prec);
        arb_add(acc.get(), acc.get(), q.get(), prec);
    }
    return acc;
}

// ---------------------------------------------------------------------------------------------
// Implicit sites: their distances from the numbers that define them (scene.hpp's
// ImplicitSite), never from src/fields/implicit.*: circle |q - c| - r in closed form;
// ellipse and support the maximum over the directions t of phi(t) = n(t).(q - c) - h(t);
// implicit the smallest root z >= 0 of g(q, z).

enum class Kind { explicit_field, circle, convex, root };

/// |q - c| for a centre known as doubles lo/hi around it: an enclosure with room for the
/// roundings (the distance is 1-Lipschitz in c, and sqrt(dx^2 + dy^2) loses at most 3 ulps).
Range distance_to(double x, double y, double cx, double cy, double ecx, double ecy) {
    const double dx = x - cx, dy = y - cy;
    const double d = std::sqrt(dx * dx + dy * dy);
    const double err = 8 * unit_roundoff * (d + std::fabs(dx) + std::fabs(dy)) + 2 * (ecx + ecy) +
                       std::numeric_limits<double>::denorm_min() * 16;
    return {std::max(0.0, d - err), d + err};
}

/// min and max of |q - c| over the box [x0, x1] x [y0, y1], enclosed the same way.
Range box_distance(double x0, double x1, double y0, double y1, double cx, double cy, double ecx,
                   double ecy) {
    const double nx = std::max({0.0, x0 - cx, cx - x1}), ny = std::max({0.0, y0 - cy, cy - y1});
    const double fx = std::max(std::fabs(cx - x0), std::fabs(cx - x1));
    const double fy = std::max(std::fabs(cy - y0), std::fabs(cy - y1));
    const double dn = std::sqrt(nx * nx + ny * ny), df = std::sqrt(fx * fx + fy * fy);
    const double err = 8 * unit_roundoff *
                           (df + std::fabs(cx) + std::fabs(cy) + std::fabs(x0) + std::fabs(x1) +
                            std::fabs(y0) + std::fabs(y1)) +
                       2 * (ecx + ecy) + std::numeric_limits<double>::denorm_min() * 16;
    return {std::max(0.0, dn - err), df + err};
}

/// A convex curve (ellipse or support curve) given by its support function h about c.
struct ConvexCurve {
    bool ellipse = true;
    Ball cx, cy, a2, b2, rc, rs; ///< exact numbers rounded to 512 bits into the radius
    Ball F_range;                ///< ellipse: [b^2, a^2], the range of h^2
    std::vector<Ball> f;         ///< support: the Fourier coefficients
    double dcx = 0, dcy = 0, ecx = 0, ecy = 0; ///< centre as doubles and their errors
    double da2 = 0, db2 = 0, drc = 1, drs = 0;
    std::vector<double> df;
    double hmin = 0, hmax = 0; ///< rigorous bounds of h over every direction
    Ball h2min;                ///< a lower bound of h'' (so phi'' <= |q - c| - h2min)
    int K = 1;                 ///< highest harmonic (1 for the ellipse)
};

double lower_double(const Ball& b) {
    return b.to_interval().lo;
}
double upper_double(const Ball& b) {
    return b.to_interval().hi;
}

ConvexCurve make_curve(const Site& s) {
    const ImplicitSite& im = *s.implicit;
    ConvexCurve c;
    c.ellipse = s.type == SiteType::ellipse;
    c.cx = Ball::from_rational(im.cx, 512);
    c.cy = Ball::from_rational(im.cy, 512);
    c.dcx = im.cx.to_double_down();
    c.ecx = im.cx.to_double_up() - c.dcx;
    c.dcy = im.cy.to_double_down();
    c.ecy = im.cy.to_double_up() - c.dcy;
    if (c.ellipse) {
        Ball a = Ball::from_rational(im.a, 512), b = Ball::from_rational(im.b, 512);
        arb_mul(c.a2.get(), a.get(), a.get(), 512);
        arb_mul(c.b2.get(), b.get(), b.get(), 512);
        arb_union(c.F_range.get(), c.a2.get(), c.b2.get(), 512);
        c.rc = Ball::from_rational(im.rc, 512);
        c.rs = Ball::from_rational(im.rs, 512);
        c.da2 = c.a2.to_interval().mid();
        c.db2 = c.b2.to_interval().mid();
        c.drc = im.rc.to_double_down();
        c.drs = im.rs.to_double_down();
        c.hmin = lower_double(b); // the disk of radius b lies inside, that of radius a outside
        c.hmax = upper_double(a);
        // h + h'' is the radius of curvature, at least b^2 / a, and h <= a
        arb_div(c.h2min.get(), c.b2.get(), a.get(), 512);
        arb_sub(c.h2min.get(), c.h2min.get(), a.get(), 512);
    } else {
        Ball spread;
        for (const Rational& q : im.fourier) {
            c.f.push_back(Ball::from_rational(q, 512));
            c.df.push_back(c.f.back().to_interval().mid());
            if (c.f.size() > 1) {
                Ball m;
                arb_abs(m.get(), c.f.back().get());
                arb_add(spread.get(), spread.get(), m.get(), 512);
            }
        }
        c.K = int(im.fourier.size() / 2);
        Ball lo, hi;
        arb_sub(lo.get(), c.f[0].get(), spread.get(), 512);
        arb_add(hi.get(), c.f[0].get(), spread.get(), 512);
        c.hmin = lower_double(lo);
        c.hmax = upper_double(hi);
        for (int k = 1; k <= c.K; ++k) // |h''| <= sum k^2 |f|
            for (int j : {2 * k - 1, 2 * k}) {
                Ball m;
                arb_abs(m.get(), c.f[std::size_t(j)].get());
                arb_submul_si(c.h2min.get(), m.get(), long(k) * k, 512);
            }
    }
    return c;
}

/// The curve with its balls rounded to prec bits (still enclosing the exact numbers): products
/// at 128 bits with 512-bit midpoints would cost full 512-bit multiplications.
ConvexCurve rounded(const ConvexCurve& c, slong prec) {
    ConvexCurve r = c;
    for (Ball* b : {&r.cx, &r.cy, &r.a2, &r.b2, &r.rc, &r.rs, &r.F_range, &r.h2min})
        arb_set_round(b->get(), b->get(), prec);
    for (Ball& b : r.f)
        arb_set_round(b.get(), b.get(), prec);
    return r;
}

/// phi and its first two derivatives in t, in doubles (only to find where the maxima are).
struct DJet {
    double v, d1, d2;
};

DJet phi_double(const ConvexCurve& c, double wx, double wy, double t) {
    const double co = std::cos(t), si = std::sin(t);
    const double nw = co * wx + si * wy, nw1 = -si * wx + co * wy;
    double h, h1, h2;
    if (c.ellipse) {
        const double A = co * c.drc + si * c.drs, B = -co * c.drs + si * c.drc; // A' = -B, B' = A
        const double F = c.da2 * A * A + c.db2 * B * B;
        const double F1 = -2 * (c.da2 - c.db2) * A * B, F2 = 2 * (c.da2 - c.db2) * (B * B - A * A);
        h = std::sqrt(F);
        h1 = F1 / (2 * h);
        h2 = (F2 / 2 - h1 * h1) / h;
    } else {
        h = c.df[0], h1 = 0, h2 = 0;
        for (int k = 1; k <= c.K; ++k) {
            const double ck = std::cos(k * t), sk = std::sin(k * t);
            const double p = c.df[std::size_t(2 * k - 1)], q = c.df[std::size_t(2 * k)];
            h += p * ck + q * sk;
            h1 += k * (-p * sk + q * ck);
            h2 -= k * k * (p * ck + q * sk);
        }
    }
    return {nw - h, nw1 - h1, -nw - h2};
}

/// phi, phi', phi'' over the ball t (every value of t in it), in Arb at prec bits.
struct Jet {
    Ball v, d1, d2;
};

void phi_jet(const ConvexCurve& c, const Ball& wx, const Ball& wy, const Ball& t, slong prec,
             Jet& out) {
    Ball co, si, nw, nw1, h, h1, h2, tmp;
    arb_sin_cos(si.get(), co.get(), t.get(), prec);
    arb_mul(nw.get(), co.get(), wx.get(), prec);
    arb_addmul(nw.get(), si.get(), wy.get(), prec);
    arb_mul(nw1.get(), co.get(), wy.get(), prec);
    arb_submul(nw1.get(), si.get(), wx.get(), prec);
    if (c.ellipse) {
        Ball A, B, F, F1, F2, d;
        arb_mul(A.get(), co.get(), c.rc.get(), prec);
        arb_addmul(A.get(), si.get(), c.rs.get(), prec);
        arb_mul(B.get(), si.get(), c.rc.get(), prec);
        arb_submul(B.get(), co.get(), c.rs.get(), prec);
        arb_mul(tmp.get(), A.get(), A.get(), prec);
        arb_mul(F.get(), c.a2.get(), tmp.get(), prec);
        arb_mul(tmp.get(), B.get(), B.get(), prec);
        arb_addmul(F.get(), c.b2.get(), tmp.get(), prec);
        arb_sub(d.get(), c.a2.get(), c.b2.get(), prec);
        arb_mul_2exp_si(d.get(), d.get(), 1);
        arb_mul(F1.get(), A.get(), B.get(), prec); // A' = -B, B' = A: F' = -2 (a^2 - b^2) A B
        arb_mul(F1.get(), F1.get(), d.get(), prec);
        arb_neg(F1.get(), F1.get());
        arb_mul(F2.get(), B.get(), B.get(), prec);
        arb_submul(F2.get(), A.get(), A.get(), prec);
        arb_mul(F2.get(), F2.get(), d.get(), prec);
        // F lies in [b^2, a^2] (A^2 + B^2 = 1): say so, or a wide t would take sqrt of a
        // ball reaching below 0
        arb_intersection(F.get(), F.get(), c.F_range.get(), prec);
        arb_sqrt(h.get(), F.get(), prec);
        arb_div(h1.get(), F1.get(), h.get(), prec);
        arb_mul_2exp_si(h1.get(), h1.get(), -1);
        arb_mul_2exp_si(h2.get(), F2.get(), -1);
        arb_submul(h2.get(), h1.get(), h1.get(), prec);
        arb_div(h2.get(), h2.get(), h.get(), prec);
    } else {
        arb_set(h.get(), c.f[0].get());
        Ball kt, ck, sk, p;
        for (int k = 1; k <= c.K; ++k) {
            arb_mul_si(kt.get(), t.get(), k, prec);
            arb_sin_cos(sk.get(), ck.get(), kt.get(), prec);
            const Ball& fc = c.f[std::size_t(2 * k - 1)];
            const Ball& fs = c.f[std::size_t(2 * k)];
            arb_addmul(h.get(), fc.get(), ck.get(), prec);
            arb_addmul(h.get(), fs.get(), sk.get(), prec);
            arb_mul(p.get(), fs.get(), ck.get(), prec); // k (fs cos kt - fc sin kt)
            arb_submul(p.get(), fc.get(), sk.get(), prec);
            arb_addmul_si(h1.get(), p.get(), k, prec);
            arb_mul(p.get(), fc.get(), ck.get(), prec); // -k^2 (fc cos kt + fs sin kt)
            arb_addmul(p.get(), fs.get(), sk.get(), prec);
            arb_submul_si(h2.get(), p.get(), long(k) * k, prec);
        }
    }
    arb_sub(out.v.get(), nw.get(), h.get(), prec);
    arb_sub(out.d1.get(), nw1.get(), h1.get(), prec);
    arb_neg(tmp.get(), nw.get());
    arb_sub(out.d2.get(), tmp.get(), h2.get(), prec);
}

/// An upper bound of phi(tm) + phi'(tm) s + phi''(T) s^2 / 2 over |s| <= r (Taylor with the
/// Lagrange remainder: it bounds phi on T = [tm - r, tm + r]). With phi'' < 0 on T the
/// quadratic's maximum d1^2 / (2 |M2|) is used (M2 = sup phi''(T)), which is tiny when tm is
/// near a critical point whatever r is.
void taylor_upper(arf_t ub, const Jet& at_mid, const Ball& d2_on_T, const arf_t r, slong prec) {
    if (!arb_is_finite(d2_on_T.get()) || !arb_is_finite(at_mid.v.get()) ||
        !arb_is_finite(at_mid.d1.get())) {
        arf_pos_inf(ub); // no bound: the caller splits
        return;
    }
    arf_t m2;
    arf_init(m2);
    arb_get_ubound_arf(m2, d2_on_T.get(), prec);
    Ball a, b, rb;
    arb_set_arf(rb.get(), r);
    arb_abs(a.get(), at_mid.d1.get());
    arb_mul(a.get(), a.get(), rb.get(), prec); // |d1| r
    if (arf_sgn(m2) < 0) {
        Ball q, m;
        arb_set_arf(m.get(), m2);
        arb_neg(m.get(), m.get());
        arb_mul_2exp_si(m.get(), m.get(), 1);
        arb_sqr(q.get(), at_mid.d1.get(), prec);
        arb_div(q.get(), q.get(), m.get(), prec); // d1^2 / (2 |M2|)
        arb_get_ubound_arf(ub, q.get(), prec);
        arf_t ua;
        arf_init(ua);
        arb_get_ubound_arf(ua, a.get(), prec);
        if (arf_cmp(ua, ub) < 0)
            arf_set(ub, ua);
        arf_clear(ua);
        arb_set_arf(b.get(), ub);
    } else {
        arb_set_arf(b.get(), m2);
        arb_mul(b.get(), b.get(), rb.get(), prec);
        arb_mul(b.get(), b.get(), rb.get(), prec);
        arb_mul_2exp_si(b.get(), b.get(), -1);
        arb_add(b.get(), b.get(), a.get(), prec);
    }
    arb_add(b.get(), b.get(), at_mid.v.get(), prec);
    arb_get_ubound_arf(ub, b.get(), prec);
    arf_clear(m2);
}

/// An enclosure [L, U] of d(q) = max_t phi(t) for the convex curve, at prec bits.
/// L: the largest lower bound of phi at the maxima found by sampling 64 K directions and
/// Newton in doubles (refined by Newton steps in Arb above 128 bits), and at every midpoint
/// evaluated below. U: the circle of directions [s0, s0 + 2 pi] (s0 the lowest sample) is
/// covered by an interval about each maximum (where phi'' < 0 is proved when it can be) and
/// by a branch and bound over the rest, each interval bounded by taylor_upper; an interval
/// whose bound is at most L is dropped, and U is the largest bound kept. U - L is the honest
/// error: it is small (about 2^(30 - prec) of the scale) unless a maximum was missed by the
/// sampling, when the branch and bound stops at its depth limit and U stays wide.
Ball convex_distance(const ConvexCurve& c, double x, double y, slong prec) {
    // Where the maxima are, in doubles (K = 0, a support function that is a constant, is a
    // circle: still sampled, its maximum is towards (x, y)).
    const int N = 64 * std::max(c.K, 1);
    const double two_pi = 6.283185307179586;
    const double wxd = x - c.dcx, wyd = y - c.dcy;
    std::vector<double> ph(std::size_t(N), 0.0);
    for (int j = 0; j < N; ++j)
        ph[std::size_t(j)] = phi_double(c, wxd, wyd, two_pi * j / N).v;
    int lowest = 0;
    std::vector<std::pair<double, double>> maxima; // (value, t)
    for (int j = 0; j < N; ++j) {
        const double p = ph[std::size_t(j)];
        if (p < ph[std::size_t(lowest)])
            lowest = j;
        if (p >= ph[std::size_t((j + N - 1) % N)] && p > ph[std::size_t((j + 1) % N)])
            maxima.push_back({p, two_pi * j / N});
    }
    if (maxima.empty()) // a constant phi (a circle at its centre): every direction is a maximum
        maxima.push_back({ph[0], 0.0});
    std::sort(maxima.begin(), maxima.end(), std::greater<>());
    if (maxima.size() > 8)
        maxima.resize(8);
    const double spacing = two_pi / N;
    for (auto& [v, t] : maxima) {
        const double t0 = t;
        for (int it = 0; it < 60; ++it) {
            const DJet j = phi_double(c, wxd, wyd, t);
            if (!(j.d2 < 0))
                break;
            const double step = std::clamp(-j.d1 / j.d2, -spacing, spacing);
            const double next = std::clamp(t + step, t0 - spacing, t0 + spacing);
            if (next == t)
                break;
            t = next;
        }
        v = phi_double(c, wxd, wyd, t).v;
    }

    Ball wx, wy, xb = Ball::from_double(x), yb = Ball::from_double(y);
    arb_sub(wx.get(), xb.get(), c.cx.get(), prec);
    arb_sub(wy.get(), yb.get(), c.cy.get(), prec);
    const double s0 = two_pi * lowest / N;
    arf_t L, U, ub, lo, hi, mid, r, target, tmp;
    for (arf_ptr p : {L, U, ub, lo, hi, mid, r, target, tmp})
        arf_init(p);
    arf_neg_inf(L);
    arf_neg_inf(U);
    const double scale = 1 + std::fabs(wxd) + std::fabs(wyd) + c.hmax - std::min(0.0, c.hmin);
    arf_set_d(target, scale);
    arf_mul_2exp_si(target, target, 30 - prec);
    Ball pi2, tb, T;
    arb_const_pi(pi2.get(), prec);
    arb_mul_2exp_si(pi2.get(), pi2.get(), 1);
    Jet jm, jT;
    long pieces = 0;
    Ball K2; // phi'' = -n.w - h'' <= |w| - min h'', on every interval
    arb_hypot(K2.get(), wx.get(), wy.get(), prec);
    arb_sub(K2.get(), K2.get(), c.h2min.get(), prec);
    auto raise_L = [&](const Jet& j) {
        arb_get_lbound_arf(tmp, j.v.get(), prec);
        if (arf_cmp(tmp, L) > 0)
            arf_set(L, tmp);
    };
    // Intervals about the maxima, in [s0, s0 + 2 pi): [lo_k, hi_k] with exact ends.
    struct Around {
        Ball t; // exact
        double r;
    };
    std::vector<Around> around;
    for (const auto& [v, t] : maxima) {
        Around a;
        arb_set_d(a.t.get(), t);
        // another name of the same direction, in [s0, s0 + 2 pi)
        if (t < s0)
            arb_add(a.t.get(), a.t.get(), pi2.get(), prec);
        else if (t >= s0 + two_pi)
            arb_sub(a.t.get(), a.t.get(), pi2.get(), prec);
        arb_get_mid_arb(a.t.get(), a.t.get());
        for (int it = 0; prec > 128 && it < 8; ++it) { // Newton in Arb, on midpoints
            phi_jet(c, wx, wy, a.t, prec, jm);
            if (!arb_is_negative(jm.d2.get()))
                break;
            Ball step;
            arb_div(step.get(), jm.d1.get(), jm.d2.get(), prec);
            arb_sub(a.t.get(), a.t.get(), step.get(), prec);
            arb_get_mid_arb(a.t.get(), a.t.get());
        }
        around.push_back(std::move(a));
    }
    std::sort(around.begin(), around.end(), [](const Around& p, const Around& q) {
        return arf_cmp(arb_midref(p.t.get()), arb_midref(q.t.get())) < 0;
    });
    // as wide as the neighbours allow (up to 1 radian): the rest then lies where phi is low
    for (std::size_t k = 0; k < around.size(); ++k) {
        const double t = arf_get_d(arb_midref(around[k].t.get()), ARF_RND_NEAR);
        double gap = std::min(t - s0, s0 + two_pi - t);
        if (around.size() > 1) {
            const std::size_t prev = (k + around.size() - 1) % around.size();
            const std::size_t next = (k + 1) % around.size();
            const double tp = arf_get_d(arb_midref(around[prev].t.get()), ARF_RND_NEAR);
            const double tn = arf_get_d(arb_midref(around[next].t.get()), ARF_RND_NEAR);
            gap = std::min({gap, 0.5 * std::fabs(t - tp), 0.5 * std::fabs(tn - t)});
        }
        around[k].r = std::clamp(gap, 0x1.0p-30, 1.0);
    }
    std::vector<std::pair<Ball, Ball>> rest; // complement pieces, exact ends
    Ball prev_end = Ball::from_double(s0);
    for (Around& a : around) {
        for (int halvings = 0;; ++halvings) {
            Ball rb = Ball::from_double(a.r);
            Ball l, h;
            arb_sub(l.get(), a.t.get(), rb.get(), prec);
            arb_add(h.get(), a.t.get(), rb.get(), prec);
            arb_get_lbound_arf(lo, l.get(), prec);
            arb_get_ubound_arf(hi, h.get(), prec);
            arb_set_interval_arf(T.get(), lo, hi, prec);
            phi_jet(c, wx, wy, T, prec, jT);
            ++pieces;
            if (arb_is_negative(jT.d2.get()) || halvings >= 24)
                break;
            a.r *= 0.5;
        }
        phi_jet(c, wx, wy, a.t, prec, jm);
        ++pieces;
        raise_L(jm);
        // r covers both halves: the ends were rounded outward
        Ball rl, rh, tt;
        arb_set_arf(tt.get(), lo);
        arb_sub(rl.get(), a.t.get(), tt.get(), prec);
        arb_set_arf(tt.get(), hi);
        arb_sub(rh.get(), tt.get(), a.t.get(), prec);
        arb_get_ubound_arf(r, rl.get(), prec);
        arb_get_ubound_arf(tmp, rh.get(), prec);
        if (arf_cmp(tmp, r) > 0)
            arf_set(r, tmp);
        taylor_upper(ub, jm, jT.d2, r, prec);
        if (arf_cmp(ub, U) > 0)
            arf_set(U, ub);
        Ball l;
        arb_set_arf(l.get(), lo);
        if (arf_cmp(arb_midref(prev_end.get()), lo) < 0)
            rest.push_back({prev_end, l});
        arb_set_arf(prev_end.get(), hi);
    }
    {
        Ball end = Ball::from_double(s0);
        arb_add(end.get(), end.get(), pi2.get(), prec);
        arb_get_ubound_arf(tmp, end.get(), prec);
        arb_set_arf(end.get(), tmp);
        if (arf_cmp(arb_midref(prev_end.get()), tmp) < 0)
            rest.push_back({prev_end, end});
    }
    // Branch and bound over the rest.
    struct Piece {
        Ball lo, hi;
        int depth;
    };
    std::vector<Piece> stack;
    for (auto& [l, h] : rest)
        stack.push_back({std::move(l), std::move(h), 0});
    while (!stack.empty()) {
        Piece p = std::move(stack.back());
        stack.pop_back();
        Ball m;
        arb_add(m.get(), p.lo.get(), p.hi.get(), prec);
        arb_mul_2exp_si(m.get(), m.get(), -1);
        arb_get_mid_arb(m.get(), m.get());
        phi_jet(c, wx, wy, m, prec, jm);
        ++pieces;
        raise_L(jm);
        Ball rl, rh;
        arb_sub(rl.get(), m.get(), p.lo.get(), prec);
        arb_sub(rh.get(), p.hi.get(), m.get(), prec);
        arb_get_ubound_arf(r, rl.get(), prec);
        arb_get_ubound_arf(tmp, rh.get(), prec);
        if (arf_cmp(tmp, r) > 0)
            arf_set(r, tmp);
        // first with the global bound of phi'' (no evaluation over the interval), then with
        // phi'' enclosed over it
        taylor_upper(ub, jm, K2, r, prec);
        if (arf_is_finite(ub) && arf_cmp(ub, L) <= 0)
            continue;
        arb_set_interval_arf(T.get(), arb_midref(p.lo.get()), arb_midref(p.hi.get()), prec);
        phi_jet(c, wx, wy, T, prec, jT);
        ++pieces;
        arf_set(tmp, ub);
        taylor_upper(ub, jm, jT.d2, r, prec);
        if (arf_cmp(tmp, ub) < 0)
            arf_set(ub, tmp);
        if (arf_is_finite(ub) && arf_cmp(ub, L) <= 0)
            continue;
        arf_sub(tmp, ub, L, prec, ARF_RND_UP);
        if ((arf_is_finite(ub) && arf_cmp(tmp, target) <= 0) || p.depth >= 60 || pieces > 4000) {
            if (arf_cmp(ub, U) > 0)
                arf_set(U, ub);
            continue;
        }
        stack.push_back({p.lo, m, p.depth + 1});
        stack.push_back({std::move(m), std::move(p.hi), p.depth + 1});
    }
    if (arf_cmp(L, U) > 0) // U bounds phi everywhere, L is a value of phi: only by rounding
        arf_set(U, L);
    Ball out;
    arb_set_interval_arf(out.get(), L, U, prec);
    for (arf_ptr p : {L, U, ub, lo, hi, mid, r, target, tmp})
        arf_clear(p);
    return out;
}

/// An `implicit` site: the terms of g(x, y, z), for substituting a point exactly.
struct RootSite {
    struct Term {
        int i, j, k;
        Rational c;
    };
    std::vector<Term> terms;
    int dz = 0;
};

RootSite make_root_site(const Site& s) {
    const Polynomial& g = s.implicit->g;
    RootSite r;
    ulong exp[3];
    Rational c;
    for (slong t = 0; t < fmpq_mpoly_length(g.get(), g.ctx()); ++t) {
        fmpq_mpoly_get_term_exp_ui(exp, g.get(), t, g.ctx());
        fmpq_mpoly_get_term_coeff_fmpq(c.get(), g.get(), t, g.ctx());
        r.terms.push_back({int(exp[0]), int(exp[1]), int(exp[2]), c});
        r.dz = std::max(r.dz, int(exp[2]));
    }
    return r;
}

/// The smallest root z >= 0 of g(x, y, z) (x, y exact doubles), +infinity when there is none:
/// g(x, y, .) in Q[z] exactly, its squarefree part, every root isolated and refined by Arb's
/// arb_fmpz_poly_complex_roots (real roots proved real, in ascending order), at prec bits
/// and more until the root nearest 0 has a sign.
Ball smallest_root(const RootSite& g, double x, double y, slong prec) {
    const Rational X = Rational::from_double(x), Y = Rational::from_double(y);
    fmpq_poly_t p;
    fmpq_poly_init(p);
    Rational term, pw;
    for (const RootSite::Term& t : g.terms) {
        fmpq_pow_si(pw.get(), X.get(), t.i);
        fmpq_mul(term.get(), t.c.get(), pw.get());
        fmpq_pow_si(pw.get(), Y.get(), t.j);
        fmpq_mul(term.get(), term.get(), pw.get());
        fmpq_poly_get_coeff_fmpq(pw.get(), p, t.k);
        fmpq_add(pw.get(), pw.get(), term.get());
        fmpq_poly_set_coeff_fmpq(p, t.k, pw.get());
    }
    fmpz_poly_t num, d, gcd;
    fmpz_poly_init(num);
    fmpz_poly_init(d);
    fmpz_poly_init(gcd);
    fmpq_poly_get_numerator(num, p);
    fmpq_poly_clear(p);
    Ball out;
    if (fmpz_poly_length(num) > 0 && fmpz_is_zero(num->coeffs)) {
        fmpz_poly_clear(num);
        fmpz_poly_clear(d);
        fmpz_poly_clear(gcd);
        return out; // z = 0 is a root: exactly 0
    }
    fmpz_poly_derivative(d, num);
    fmpz_poly_gcd(gcd, num, d);
    fmpz_poly_div(num, num, gcd); // exact: the squarefree part
    const slong deg = fmpz_poly_degree(num);
    arb_pos_inf(out.get());
    if (deg >= 1) {
        acb_ptr roots = _acb_vec_init(deg);
        for (slong bits = prec;; bits *= 2) {
            arb_fmpz_poly_complex_roots(roots, num, 0, bits);
            bool undecided = false;
            for (slong k = 0; k < deg; ++k) {
                if (!arb_is_zero(acb_imagref(roots + k)))
                    break; // the real roots come first
                const arb_srcptr z = acb_realref(roots + k);
                if (arb_is_negative(z))
                    continue;
                if (arb_is_positive(z))
                    arb_set(out.get(), z);
                else
                    undecided = true;
                break;
            }
            if (!undecided)
                break;
            if (bits > 1 << 14) { // root separation makes this unreachable: stay honest anyway
                arb_zero_pm_inf(out.get());
                break;
            }
        }
        _acb_vec_clear(roots, deg);
    }
    fmpz_poly_clear(num);
    fmpz_poly_clear(d);
    fmpz_poly_clear(gcd);
    return out;
}

// ---------------------------------------------------------------------------------------------
// The true argmin at a point.

double down(double v) {
    return std::nextafter(v, -std::numeric_limits<double>::infinity());
}
double up(double v) {
    return std::nextafter(v, std::numeric_limits<double>::infinity());
}

struct CircleSite {
    Ball cx, cy, r;
    double dcx = 0, dcy = 0, ecx = 0, ecy = 0, rlo = 0, rhi = 0;
};

CircleSite make_circle(const ImplicitSite& im) {
    CircleSite c;
    c.cx = Ball::from_rational(im.cx, 512);
    c.cy = Ball::from_rational(im.cy, 512);
    c.r = Ball::from_rational(im.r, 512);
    c.dcx = im.cx.to_double_down();
    c.ecx = im.cx.to_double_up() - c.dcx;
    c.dcy = im.cy.to_double_down();
    c.ecy = im.cy.to_double_up() - c.dcy;
    c.rlo = im.r.to_double_down();
    c.rhi = im.r.to_double_up();
    return c;
}

/// One site as the oracle sees it: explicit polynomial, circle, convex curve or root of g.
struct SiteModel {
    Kind kind = Kind::explicit_field;
    DoubleField f;
    std::unique_ptr<BallField> ball; ///< made on first use
    std::unique_ptr<CircleSite> circle;
    std::unique_ptr<ConvexCurve> curve, curve128; ///< the numbers at 512 bits, and at 128
    std::unique_ptr<RootSite> root;
};

SiteModel make_model(const Site& s) {
    SiteModel m;
    if (!is_implicit(s.type)) {
        m.f = to_double_field(s.field);
        return m;
    }
    switch (s.type) {
    case SiteType::circle:
        m.kind = Kind::circle;
        m.circle = std::make_unique<CircleSite>(make_circle(*s.implicit));
        break;
    case SiteType::ellipse:
    case SiteType::support:
        m.kind = Kind::convex;
        m.curve = std::make_unique<ConvexCurve>(make_curve(s));
        m.curve128 = std::make_unique<ConvexCurve>(rounded(*m.curve, 128));
        break;
    default:
        m.kind = Kind::root;
        m.root = std::make_unique<RootSite>(make_root_site(s));
        break;
    }
    return m;
}

/// The ball of site s's distance at (x, y) at prec bits.
Ball site_ball(SiteModel& m, const Site& s, double x, double y, slong prec) {
    switch (m.kind) {
    case Kind::explicit_field: {
        if (!m.ball)
            m.ball = std::make_unique<BallField>(to_ball_field(s.field));
        return evaluate(*m.ball, Ball::from_double(x), Ball::from_double(y), prec);
    }
    case Kind::circle: {
        const CircleSite& c = *m.circle;
        Ball dx = Ball::from_double(x), dy = Ball::from_double(y), out;
        arb_sub(dx.get(), dx.get(), c.cx.get(), prec);
        arb_sub(dy.get(), dy.get(), c.cy.get(), prec);
        arb_hypot(out.get(), dx.get(), dy.get(), prec);
        arb_sub(out.get(), out.get(), c.r.get(), prec);
        return out;
    }
    case Kind::convex:
        return convex_distance(prec <= 128 ? *m.curve128 : *m.curve, x, y, prec);
    case Kind::root:
        break;
    }
    return smallest_root(*m.root, x, y, prec);
}

class Oracle {
  public:
    Oracle(const Scene& scene) : scene_(scene) {
        const std::size_t n = scene.sites.size();
        std::vector<char> duplicate(n, 0);
        for (const auto& [dup, owner] : scene.duplicates)
            if (dup >= 0 && std::size_t(dup) < n)
                duplicate[std::size_t(dup)] = 1;
        models_.reserve(n);
        for (const Site& s : scene.sites)
            models_.push_back(make_model(s));
        Node root;
        const auto& d = scene.domain;
        root.x0 = d[0], root.x1 = d[1], root.y0 = d[2], root.y1 = d[3];
        for (std::size_t i = 0; i < n; ++i)
            if (!duplicate[i])
                root.candidates.push_back(int(i));
        nodes_.push_back(std::move(root));
        settle(0);
    }

    enum class Answer { unique, tie };
    struct Result {
        Answer answer;
        int site;
    };

    Result argmin(double x, double y, long& arb_count) {
        const Node& leaf = nodes_[find_leaf(x, y)];
        // Enclosures in doubles first: the fields whose value may be the least.
        double least_hi = std::numeric_limits<double>::infinity();
        vals_.clear();
        for (std::size_t k = 0; k < leaf.candidates.size(); ++k) {
            const Range v = point_range(leaf, k, x, y);
            vals_.push_back(v);
            least_hi = std::min(least_hi, v.hi);
        }
        near_.clear();
        for (std::size_t k = 0; k < leaf.candidates.size(); ++k)
            if (!(vals_[k].lo > least_hi))
                near_.push_back(leaf.candidates[k]);
        if (near_.empty())
            return {Answer::tie, -1}; // only with non-finite values
        if (near_.size() == 1 && least_hi < std::numeric_limits<double>::infinity())
            return {Answer::unique, near_[0]};

        // Arb at 128 bits, then 512: the ball of least midpoint must lie certainly below
        // every other ball (a site without a distance, +infinity, lies above every finite one).
        ++arb_count;
        std::vector<Ball> b(near_.size());
        for (slong prec : {slong(128), slong(512)}) {
            for (std::size_t k = 0; k < near_.size(); ++k)
                b[k] = site_ball(models_[std::size_t(near_[k])],
                                 scene_.sites[std::size_t(near_[k])], x, y, prec);
            std::size_t lowest = 0;
            for (std::size_t k = 1; k < b.size(); ++k)
                if (arf_cmp(arb_midref(b[k].get()), arb_midref(b[lowest].get())) < 0)
                    lowest = k;
            if (!arb_is_finite(b[lowest].get()))
                continue;
            bool unique = true;
            for (std::size_t k = 0; k < b.size() && unique; ++k)
                if (k != lowest && !arf_is_pos_inf(arb_midref(b[k].get())) &&
                    !arb_lt(b[lowest].get(), b[k].get()))
                    unique = false;
            if (unique)
                return {Answer::unique, near_[lowest]};
        }
        return {Answer::tie, -1};
    }

  private:
    struct Node {
        double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
        std::vector<int> candidates;
        /// For convex-curve candidates, an enclosure of d at the box centre ({nan, nan} when
        /// not computed): d is 1-Lipschitz, so it bounds d at every point of the box.
        std::vector<Range> at_centre;
        int child = -1; ///< index of the first of four children, -1 for a leaf
        int depth = 0;
        bool leaf = false;
    };

    /// Enclosure of candidate k of the leaf at (x, y), in doubles.
    Range point_range(const Node& leaf, std::size_t k, double x, double y) const {
        const SiteModel& m = models_[std::size_t(leaf.candidates[k])];
        switch (m.kind) {
        case Kind::explicit_field: {
            const ValueBound v = value(m.f, x, y);
            return {v.v - v.err, v.v + v.err};
        }
        case Kind::circle: {
            const CircleSite& c = *m.circle;
            const Range d = distance_to(x, y, c.dcx, c.dcy, c.ecx, c.ecy);
            return {down(d.lo - c.rhi), up(d.hi - c.rlo)};
        }
        case Kind::convex: {
            const ConvexCurve& c = *m.curve;
            const Range d = distance_to(x, y, c.dcx, c.dcy, c.ecx, c.ecy);
            Range r{down(d.lo - c.hmax), up(d.hi - c.hmin)};
            const Range& e = leaf.at_centre[k];
            if (!std::isnan(e.lo)) {
                const double mx = 0.5 * (leaf.x0 + leaf.x1), my = 0.5 * (leaf.y0 + leaf.y1);
                const double s = distance_to(x, y, mx, my, 0, 0).hi;
                r.lo = std::max(r.lo, down(e.lo - s));
                r.hi = std::min(r.hi, up(e.hi + s));
            }
            return r;
        }
        case Kind::root:
            break;
        }
        return {0, std::numeric_limits<double>::infinity()}; // a root z >= 0, if any
    }

    /// Enclosure of site i over the box of node n, in doubles.
    Range box_range(const Node& n, int i, double cx, double cy, double rx, double ry) {
        const SiteModel& m = models_[std::size_t(i)];
        switch (m.kind) {
        case Kind::explicit_field:
            return enclose(m.f, cx, cy, rx, ry, work_);
        case Kind::circle: {
            const CircleSite& c = *m.circle;
            const Range d = box_distance(n.x0, n.x1, n.y0, n.y1, c.dcx, c.dcy, c.ecx, c.ecy);
            return {down(d.lo - c.rhi), up(d.hi - c.rlo)};
        }
        case Kind::convex: {
            const ConvexCurve& c = *m.curve;
            const Range d = box_distance(n.x0, n.x1, n.y0, n.y1, c.dcx, c.dcy, c.ecx, c.ecy);
            return {down(d.lo - c.hmax), up(d.hi - c.hmin)};
        }
        case Kind::root:
            break;
        }
        return {0, std::numeric_limits<double>::infinity()}; // no bound on a box: kept
    }

    /// Keeps the candidates of node k that may be minimal somewhere on its box, and marks it
    /// a leaf when few are left or the box is small.
    void settle(std::size_t k) {
        Node& n = nodes_[k];
        const double cx = 0.5 * (n.x0 + n.x1), cy = 0.5 * (n.y0 + n.y1);
        // radii rounded up so that the box [c +- r] covers [x0, x1] x [y0, y1]
        const double rx = std::max(n.x1 - cx, cx - n.x0) * (1 + 4 * unit_roundoff);
        const double ry = std::max(n.y1 - cy, cy - n.y0) * (1 + 4 * unit_roundoff);
        ranges_.resize(n.candidates.size());
        double least_hi = std::numeric_limits<double>::infinity();
        for (std::size_t a = 0; a < n.candidates.size(); ++a) {
            ranges_[a] = box_range(n, n.candidates[a], cx, cy, rx, ry);
            least_hi = std::min(least_hi, ranges_[a].hi);
        }
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const double half_diagonal = distance_to(rx, ry, 0, 0, 0, 0).hi;
        std::size_t kept = 0;
        n.at_centre.clear();
        for (std::size_t a = 0; a < n.candidates.size(); ++a) {
            if (ranges_[a].lo > least_hi)
                continue;
            Range centre{nan, nan};
            const SiteModel& m = models_[std::size_t(n.candidates[a])];
            // The Lipschitz bound is worth an Arb evaluation only on boxes small beside the
            // band [|q - c| - hmax, |q - c| - hmin] that box_range gives.
            if (m.kind == Kind::convex && 2 * half_diagonal < m.curve->hmax - m.curve->hmin) {
                const Interval e = convex_distance(*m.curve128, cx, cy, 128).to_interval();
                centre = {e.lo, e.hi};
                ranges_[a].lo = std::max(ranges_[a].lo, down(e.lo - half_diagonal));
                ranges_[a].hi = std::min(ranges_[a].hi, up(e.hi + half_diagonal));
                least_hi = std::min(least_hi, ranges_[a].hi);
            }
            ranges_[kept] = ranges_[a];
            n.candidates[kept] = n.candidates[a];
            n.at_centre.push_back(centre);
            ++kept;
        }
        n.candidates.resize(kept);
        std::size_t again = 0, bounded = 0; // once more with the Lipschitz bounds
        for (std::size_t a = 0; a < kept; ++a)
            if (!(ranges_[a].lo > least_hi)) {
                n.candidates[again] = n.candidates[a];
                n.at_centre[again] = n.at_centre[a];
                ++again;
                if (models_[std::size_t(n.candidates[a])].kind != Kind::root)
                    ++bounded;
            }
        n.candidates.resize(again);
        n.at_centre.resize(again);
        n.candidates.shrink_to_fit();
        n.at_centre.shrink_to_fit();
        const double side = std::max(n.x1 - n.x0, n.y1 - n.y0);
        const double root_side = std::max(nodes_[0].x1 - nodes_[0].x0, nodes_[0].y1 - nodes_[0].y0);
        // `implicit` sites stay in every box: they do not count against the leaf size
        n.leaf = bounded <= 4 || n.depth >= 40 || side <= root_side * 0x1.0p-40;
    }

    std::size_t find_leaf(double x, double y) {
        std::size_t k = 0;
        while (!nodes_[k].leaf) {
            if (nodes_[k].child < 0)
                split(k);
            const Node& n = nodes_[k];
            const double mx = 0.5 * (n.x0 + n.x1), my = 0.5 * (n.y0 + n.y1);
            k = std::size_t(n.child + (x < mx ? 0 : 1) + (y < my ? 0 : 2));
        }
        return k;
    }

    void split(std::size_t k) {
        const std::size_t first = nodes_.size();
        for (int q = 0; q < 4; ++q) {
            const Node& n = nodes_[k]; // nodes_ may have grown
            const double mx = 0.5 * (n.x0 + n.x1), my = 0.5 * (n.y0 + n.y1);
            Node c;
            c.x0 = (q & 1) ? mx : n.x0;
            c.x1 = (q & 1) ? n.x1 : mx;
            c.y0 = (q & 2) ? my : n.y0;
            c.y1 = (q & 2) ? n.y1 : my;
            c.depth = n.depth + 1;
            c.candidates = n.candidates;
            nodes_.push_back(std::move(c));
            settle(nodes_.size() - 1);
        }
        nodes_[k].child = int(first);
        std::vector<int>().swap(nodes_[k].candidates); // inner nodes need no list
        std::vector<Range>().swap(nodes_[k].at_centre);
    }

    const Scene& scene_;
    std::vector<SiteModel> models_;
    std::vector<Node> nodes_;
    std::vector<Range> ranges_;
    std::vector<double> work_;
    std::vector<Range> vals_;
    std::vector<int> near_;
};

// ---------------------------------------------------------------------------------------------
// Cells: polygons, a uniform grid over their bounding boxes, point location.

struct PolyRef {
    const Polygon* poly;
    int site;
    double x0, x1, y0, y1; ///< bounding box of the outer ring
};

/// Even-odd crossing parity of the horizontal ray from p to +x with ring r. Each segment is
/// taken from its lower end to its upper end, so that the rings of two cells that share a
/// segment compute the same predicate for it: a point is on one side for both.
bool ray_parity(const Ring& r, double px, double py) {
    bool inside = false;
    const auto& v = r.pts;
    for (std::size_t i = 0; i + 1 < v.size(); ++i) {
        const Point2* a = &v[i];
        const Point2* b = &v[i + 1];
        if ((*a)[1] > (*b)[1])
            std::swap(a, b);
        if (!((*a)[1] <= py && py < (*b)[1]))
            continue;
        const double orient =
            ((*b)[0] - (*a)[0]) * (py - (*a)[1]) - ((*b)[1] - (*a)[1]) * (px - (*a)[0]);
        if (orient > 0)
            inside = !inside;
    }
    return inside;
}

bool contains(const PolyRef& r, double px, double py) {
    if (px < r.x0 || px > r.x1 || py < r.y0 || py > r.y1)
        return false;
    bool in = ray_parity(r.poly->outer, px, py);
    for (const Ring& h : r.poly->holes)
        in ^= ray_parity(h, px, py);
    return in;
}

double segment_distance2(const Point2& a, const Point2& b, double px, double py) {
    const double ux = b[0] - a[0], uy = b[1] - a[1];
    const double wx = px - a[0], wy = py - a[1];
    const double len2 = ux * ux + uy * uy;
    double t = len2 > 0 ? (wx * ux + wy * uy) / len2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    const double dx = wx - t * ux, dy = wy - t * uy;
    return dx * dx + dy * dy;
}

/// True when p is within `tol` of a ring of the polygon, not counting the segments that lie
/// on the domain's boundary (the cells end there for every diagram).
bool near_boundary(const Polygon& poly, const std::array<double, 4>& dom, double px, double py,
                   double tol) {
    const double tol2 = tol * tol;
    auto on_domain_side = [&](const Point2& a, const Point2& b) {
        return (a[0] == b[0] && (a[0] == dom[0] || a[0] == dom[1])) ||
               (a[1] == b[1] && (a[1] == dom[2] || a[1] == dom[3]));
    };
    auto ring_near = [&](const Ring& r) {
        for (std::size_t i = 0; i + 1 < r.pts.size(); ++i) {
            const Point2& a = r.pts[i];
            const Point2& b = r.pts[i + 1];
            // cheap reject by the segment's box grown by tol
            if (px < std::min(a[0], b[0]) - tol || px > std::max(a[0], b[0]) + tol ||
                py < std::min(a[1], b[1]) - tol || py > std::max(a[1], b[1]) + tol)
                continue;
            if (on_domain_side(a, b))
                continue;
            if (segment_distance2(a, b, px, py) < tol2)
                return true;
        }
        return false;
    };
    if (ring_near(poly.outer))
        return true;
    for (const Ring& h : poly.holes)
        if (ring_near(h))
            return true;
    return false;
}

class CellIndex {
  public:
    CellIndex(const Diagram& d) : dom_(d.domain) {
        for (const Cell& c : d.cells)
            for (const Polygon& p : c.polygons) {
                PolyRef r{&p, c.site, 0, 0, 0, 0};
                r.x0 = r.y0 = std::numeric_limits<double>::infinity();
                r.x1 = r.y1 = -std::numeric_limits<double>::infinity();
                for (const Point2& q : p.outer.pts) {
                    r.x0 = std::min(r.x0, q[0]);
                    r.x1 = std::max(r.x1, q[0]);
                    r.y0 = std::min(r.y0, q[1]);
                    r.y1 = std::max(r.y1, q[1]);
                }
                if (p.outer.pts.empty())
                    continue;
                polys_.push_back(r);
            }
        n_ = int(std::clamp(std::ceil(std::sqrt(double(polys_.size()))), 1.0, 2048.0));
        sx_ = double(n_) / (dom_[1] - dom_[0]);
        sy_ = double(n_) / (dom_[3] - dom_[2]);
        // Counting sort of (grid cell, polygon) pairs into a CSR layout.
        start_.assign(std::size_t(n_) * std::size_t(n_) + 1, 0);
        auto each_cell = [&](const PolyRef& r, auto&& f) {
            const int i0 = col(r.x0), i1 = col(r.x1), j0 = row(r.y0), j1 = row(r.y1);
            for (int j = j0; j <= j1; ++j)
                for (int i = i0; i <= i1; ++i)
                    f(std::size_t(i + n_ * j));
        };
        for (const PolyRef& r : polys_)
            each_cell(r, [&](std::size_t g) { ++start_[g + 1]; });
        for (std::size_t g = 1; g < start_.size(); ++g)
            start_[g] += start_[g - 1];
        items_.resize(start_.back());
        std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
        for (std::size_t k = 0; k < polys_.size(); ++k)
            each_cell(polys_[k], [&](std::size_t g) { items_[fill[g]++] = int(k); });
    }

    /// The polygons containing p (indices into polys()).
    void locate(double px, double py, std::vector<int>& out) const {
        out.clear();
        const std::size_t g = std::size_t(col(px) + n_ * row(py));
        for (std::size_t k = start_[g]; k < start_[g + 1]; ++k)
            if (contains(polys_[std::size_t(items_[k])], px, py))
                out.push_back(items_[k]);
    }
    const std::vector<PolyRef>& polys() const { return polys_; }

  private:
    int col(double x) const {
        const double t = std::floor((x - dom_[0]) * sx_);
        return int(std::clamp(t, 0.0, double(n_ - 1)));
    }
    int row(double y) const {
        const double t = std::floor((y - dom_[2]) * sy_);
        return int(std::clamp(t, 0.0, double(n_ - 1)));
    }

    std::array<double, 4> dom_;
    std::vector<PolyRef> polys_;
    int n_ = 1;
    double sx_ = 1, sy_ = 1;
    std::vector<std::size_t> start_;
    std::vector<int> items_;
};

} // namespace

VerifyReport verify_diagram(const Scene& scene, const Diagram& diagram, long samples,
                            std::uint64_t seed) {
    const std::size_t n = scene.sites.size();
    if (diagram.cells.size() != n)
        throw VerifyError("the diagram has " + std::to_string(diagram.cells.size()) +
                          " cells, the scene " + std::to_string(n) + " sites");
    for (std::size_t i = 0; i < n; ++i) {
        const int s = diagram.cells[i].site;
        if (s < 0 || std::size_t(s) >= n)
            throw VerifyError("cell " + std::to_string(i) + " names site " + std::to_string(s) +
                              ", which the scene does not have");
    }
    if (diagram.domain != scene.domain)
        throw VerifyError("the diagram's domain is not the scene's");
    if (samples < 0)
        throw VerifyError("the number of samples is negative");

    const auto& dom = scene.domain;
    const double eps = diagram.eps > 0 ? diagram.eps : scene.eps;
    const CellIndex index(diagram);
    Oracle oracle(scene);
    Xoshiro256 rng(seed);

    VerifyReport rep;
    rep.samples = samples;
    std::vector<int> found;
    for (long s = 0; s < samples; ++s) {
        const double px = std::min(dom[0] + rng.uniform() * (dom[1] - dom[0]), dom[1]);
        const double py = std::min(dom[2] + rng.uniform() * (dom[3] - dom[2]), dom[3]);
        index.locate(px, py, found);
        auto wrong = [&](int truth) {
            ++rep.wrong;
            if (rep.first_wrong.size() < 10) {
                WrongSample w;
                w.p = {px, py};
                for (int k : found)
                    w.cells.push_back(index.polys()[std::size_t(k)].site);
                w.truth = truth;
                rep.first_wrong.push_back(std::move(w));
            }
        };
        if (found.size() != 1) {
            ++rep.counted;
            wrong(-1);
            continue;
        }
        const PolyRef& cell = index.polys()[std::size_t(found[0])];
        if (near_boundary(*cell.poly, dom, px, py, 2 * eps)) {
            ++rep.skipped;
            ++rep.skipped_boundary;
            continue;
        }
        const Oracle::Result r = oracle.argmin(px, py, rep.arb_evaluations);
        if (r.answer == Oracle::Answer::tie) {
            ++rep.skipped;
            ++rep.skipped_tie;
            continue;
        }
        ++rep.counted;
        if (r.site != cell.site)
            wrong(r.site);
    }
    return rep;
}

std::vector<int> true_argmin(const Scene& scene, const std::vector<Point2>& points) {
    Oracle oracle(scene);
    long arb = 0;
    std::vector<int> out;
    out.reserve(points.size());
    const auto& d = scene.domain;
    for (const Point2& p : points) {
        if (!(p[0] >= d[0] && p[0] <= d[1] && p[1] >= d[2] && p[1] <= d[3]))
            throw std::invalid_argument("true_argmin: a point lies outside the domain");
        const Oracle::Result r = oracle.argmin(p[0], p[1], arb);
        out.push_back(r.answer == Oracle::Answer::unique ? r.site : -1);
    }
    return out;
}

Interval site_distance(const Site& site, double x, double y, bool fine) {
    if (!std::isfinite(x) || !std::isfinite(y))
        throw std::invalid_argument("site_distance: a coordinate is not finite");
    SiteModel m = make_model(site);
    return site_ball(m, site, x, y, fine ? 512 : 128).to_interval();
}

std::string summary(const VerifyReport& r) {
    return "wrong " + std::to_string(r.wrong) + ", counted " + std::to_string(r.counted) +
           ", skipped-as-ties " + std::to_string(r.skipped_tie) + ", skipped-near-boundaries " +
           std::to_string(r.skipped_boundary);
}

} // namespace algvor

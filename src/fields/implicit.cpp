// Implicit distance fields. See implicit.hpp for what is proved and how.
#include "src/fields/implicit.hpp"

#include "algebra/numeric/rounding.hpp"
#include "algebra/roots/isolate.hpp"

#include <flint/fmpq_mpoly.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

namespace algvor {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

Interval enclose_rational(const Rational& q) {
    return {q.to_double_down(), q.to_double_up()};
}

Grid<Interval> enclose_coefficients(const Polynomial& g) {
    const Grid<Rational> q = g.dense();
    Grid<Interval> out(q.nvars, q.deg);
    for (std::size_t k = 0; k < q.c.size(); ++k)
        out.c[k] = enclose_rational(q.c[k]);
    return out;
}

Polynomial partial(const Polynomial& g, int var) {
    Polynomial d(g.nvars());
    fmpq_mpoly_derivative(d.get(), g.get(), var, g.ctx());
    return d;
}

/// sqrt of an enclosure of a nonnegative number (negative parts clipped: callers pass sums of
/// squares). A correctly rounded sqrt, in whatever mode, is within one ulp: step out by one.
Interval isqrt(const Interval& a) {
    const double lo = a.lo > 0 ? std::nextafter(std::sqrt(a.lo), 0.0) : 0.0;
    const double hi = std::nextafter(std::sqrt(std::max(a.hi, 0.0)), inf);
    return {std::max(lo, 0.0), hi};
}

/// Under an UpwardRounding guard: the coefficients in z of g(x, y, z), for x, y enclosed.
Grid<Interval> coefficients_in_z(const Grid<Interval>& g, const Interval& X, const Interval& Y) {
    Grid<Interval> out(1, {g.deg[2], 0, 0});
    for (int k = 0; k <= g.deg[2]; ++k) {
        Interval acc{0, 0};
        for (int j = g.deg[1]; j >= 0; --j) {
            Interval row{0, 0};
            for (int i = g.deg[0]; i >= 0; --i)
                row = iadd(imul(row, X), g.at(i, j, k));
            acc = iadd(imul(acc, Y), row);
        }
        out.c[std::size_t(k)] = acc;
    }
    return out;
}

/// z = lo + t w for the unit parameters [t0, t1] of an interval [lo, lo + w] (guard held).
Interval from_unit(const Interval& I, double t0, double t1) {
    const Interval w = isub(Interval::point(I.hi), Interval::point(I.lo));
    const Interval a = iadd(Interval::point(I.lo), imul(Interval::point(t0), w));
    const Interval b = iadd(Interval::point(I.lo), imul(Interval::point(t1), w));
    return {std::max(a.lo, I.lo), std::min(b.hi, I.hi)};
}

double magnitude(const Interval& a) {
    return std::max(std::fabs(a.lo), std::fabs(a.hi));
}

/// Fujiwara's bound (guard held): every root of sum_k a_k z^k has |z| <= 2 max_k
/// |a_k / a_d|^(1 / (d - k)), given upper bounds `mags` of |a_k| (k < d) and a_d, a nonzero
/// constant. Far tighter than Cauchy's 1 + max |a_k / a_d| for high degrees (z^48 - x^48 - 1
/// at x = 1.5: 3 against 2.8e8, whose powers overflow). pow is within an ulp or two and
/// 1 / (d - k) is rounded: a relative margin of 2^-30 covers both (|log| <= 745 for doubles).
double root_bound(const std::vector<double>& mags, const Interval& ad) {
    const double amin = std::min(std::fabs(ad.lo), std::fabs(ad.hi));
    const int d = int(mags.size()) - 1;
    double m = 0;
    for (int k = 0; k < d; ++k) {
        const double q = idiv(Interval::point(mags[std::size_t(k)]), Interval::point(amin)).hi;
        if (q > 0)
            m = std::max(m, std::pow(q, 1.0 / double(d - k)));
    }
    return imul(Interval::point(2 * m), Interval::point(1 + 0x1p-30)).hi;
}

// v^2 (under the caller's guard): not v * v, which for v around 0 dips below 0.
Interval square(const Interval& v) {
    const double m = std::max(std::fabs(v.lo), std::fabs(v.hi));
    const double l = v.contains_zero() ? 0.0 : std::min(std::fabs(v.lo), std::fabs(v.hi));
    return Interval{imul(Interval::point(l), Interval::point(l)).lo,
                    imul(Interval::point(m), Interval::point(m)).hi};
}

// The exact unit vector ((1 - h^2), 2 h) / (1 + h^2) for the double h (negated when `flip`),
// enclosed (under the caller's guard): directions and points of a curve written rationally,
// so that what is enclosed lies exactly on the unit circle.
void half_angle_unit(double h, bool flip, Interval& c, Interval& s) {
    const Interval H = Interval::point(h);
    const Interval den = iadd(Interval::point(1), imul(H, H));
    c = idiv(isub(Interval::point(1), imul(H, H)), den);
    s = idiv(imul_si(H, 2), den);
    if (flip) {
        c = ineg(c);
        s = ineg(s);
    }
}

} // namespace

ImplicitField::ImplicitField(const Site& site) : type_(site.type), im_(site.implicit) {
    if (!im_ || !is_implicit(type_))
        throw std::invalid_argument("ImplicitField: not an implicit site");
    g_ = enclose_coefficients(im_->g);
    gx_ = enclose_coefficients(partial(im_->g, 0));
    gy_ = enclose_coefficients(partial(im_->g, 1));
    gz_ = enclose_coefficients(partial(im_->g, 2));
    cx_ = enclose_rational(im_->cx);
    cy_ = enclose_rational(im_->cy);
    r_ = enclose_rational(im_->r);
    UpwardRounding guard;
    if (type_ == SiteType::ellipse) {
        const Interval a = enclose_rational(im_->a), b = enclose_rational(im_->b);
        a_ = a;
        b_ = b;
        a2_ = imul(a, a);
        b2_ = imul(b, b);
        rc_ = enclose_rational(im_->rc);
        rs_ = enclose_rational(im_->rs);
        // h + h'' is the radius of curvature, between b^2/a and a^2/b, and b <= h <= a, so
        // |h''| <= a^2 / b.
        k2_ = idiv(a2_, b).hi;
        reach_ = a.hi;
    } else if (type_ == SiteType::support) {
        for (const Rational& f : im_->fourier)
            fourier_.push_back(enclose_rational(f));
        K_ = int(fourier_.size() / 2);
        Interval s{0, 0};
        for (std::size_t i = 1; i < fourier_.size(); ++i) {
            const long k = long((i + 1) / 2);
            s = iadd(s, imul_si(Interval::point(magnitude(fourier_[i])), k * k));
        }
        k2_ = s.hi;
        // |p(t) - c| = sqrt(h^2 + h'^2) <= |h| + |h'| <= |f0| + sum_i |f_i| (1 + k_i).
        Interval r = Interval::point(magnitude(fourier_[0]));
        for (std::size_t i = 1; i < fourier_.size(); ++i)
            r = iadd(r, imul_si(Interval::point(magnitude(fourier_[i])), 1 + long((i + 1) / 2)));
        reach_ = r.hi;
    }
}

Interval ImplicitField::phi(double x, double y, const Interval& c, const Interval& s) const {
    // Guard held by the caller. phi = n . (q - c) - h(n).
    const Interval dx = isub(Interval::point(x), cx_), dy = isub(Interval::point(y), cy_);
    const Interval lin = iadd(imul(c, dx), imul(s, dy));
    Interval h{0, 0};
    if (type_ == SiteType::ellipse) {
        const Interval pu = iadd(imul(c, rc_), imul(s, rs_));
        const Interval pv = isub(imul(s, rc_), imul(c, rs_));
        h = isqrt(iadd(imul(a2_, imul(pu, pu)), imul(b2_, imul(pv, pv))));
    } else {
        h = fourier_[0];
        Interval ck = c, sk = s; // cos kt, sin kt by complex powers
        for (int k = 1; k <= K_; ++k) {
            h = iadd(h, iadd(imul(fourier_[std::size_t(2 * k - 1)], ck),
                             imul(fourier_[std::size_t(2 * k)], sk)));
            const Interval nc = isub(imul(ck, c), imul(sk, s));
            const Interval ns = iadd(imul(sk, c), imul(ck, s));
            ck = nc;
            sk = ns;
        }
    }
    return isub(lin, h);
}

Interval ImplicitField::support_window(double x, double y, double slack,
                                       std::array<Interval, 2>* normals) const {
    // Branch and bound for max_t phi(t) over the directions n(s) = ((1 - s^2), 2 s) / (1 + s^2)
    // and -n(s), s in [-1, 1]: the two halves of the circle. Between samples s0 < s1 the angle
    // changes by 2 (atan s1 - atan s0) <= 2 (s1 - s0), and phi exceeds the larger end value by
    // at most K2 gap^2 / 8 (K2 >= sup |phi''| = sup |n . (q - c) + h''|).
    UpwardRounding guard;
    const double k2 =
        iadd(iadd(Interval::point(k2_), Interval::point(magnitude(isub(Interval::point(x), cx_)))),
             Interval::point(magnitude(isub(Interval::point(y), cy_))))
            .hi;
    auto direction = [&](double s, int half) {
        Interval c, sn;
        half_angle_unit(s, half < 0, c, sn);
        return phi(x, y, c, sn);
    };
    struct Gap {
        double s0, s1;
        int half;
        Interval p0, p1;
    };
    std::vector<Gap> gaps, next;
    constexpr int start = 16;
    for (int half : {1, -1}) {
        Interval prev = direction(-1.0, half);
        for (int j = 1; j <= 2 * start; ++j) {
            const double s = -1.0 + double(j) / start;
            const Interval cur = direction(s, half);
            gaps.push_back({s - 1.0 / start, s, half, prev, cur});
            prev = cur;
        }
    }
    // With `normals`, the directions kept are those where phi may reach L - slack, and the
    // search goes on until they are resolved to a fraction of their spread (~ sqrt(slack)).
    const double resolved = std::max(0x1p-30, 0.05 * std::sqrt(slack));
    double L = -inf, U = inf;
    for (int level = 0; level < 60; ++level) {
        L = -inf;
        for (const Gap& g : gaps)
            L = std::max({L, g.p0.lo, g.p1.lo});
        const double keep = isub(Interval::point(L), Interval::point(slack)).lo;
        next.clear();
        U = -inf;
        double widest = 0;
        for (const Gap& g : gaps) {
            const Interval gap = imul_si(isub(Interval::point(g.s1), Interval::point(g.s0)), 2);
            const double ub = iadd(Interval::point(std::max(g.p0.hi, g.p1.hi)),
                                   idiv_si(imul(Interval::point(k2), imul(gap, gap)), 8))
                                  .hi;
            if (ub >= keep) {
                next.push_back(g);
                U = std::max(U, ub);
                widest = std::max(widest, g.s1 - g.s0);
            }
        }
        // 2^-24 of the scale: enough to separate the distance from the other critical values
        // in all but near-ties, which the caller refines further.
        const bool done = normals ? widest <= resolved
                                  : U - L <= 0x1p-24 * (1 + std::fabs(L));
        if (done || next.size() > 2048)
            break;
        gaps.clear();
        for (const Gap& g : next) {
            const double m = 0.5 * (g.s0 + g.s1);
            const Interval pm = direction(m, g.half);
            gaps.push_back({g.s0, m, g.half, g.p0, pm});
            gaps.push_back({m, g.s1, g.half, pm, g.p1});
        }
    }
    if (normals) {
        // The hull of n(s) over the kept gaps, s in [s0, s1]: every maximiser is in one.
        Interval nx{inf, -inf}, ny{inf, -inf};
        for (const Gap& g : next) {
            const Interval S{g.s0, g.s1};
            const Interval S2 = square(S);
            const Interval den = iadd(Interval::point(1), S2);
            Interval c = idiv(isub(Interval::point(1), S2), den), sn = idiv(imul_si(S, 2), den);
            if (g.half < 0) {
                c = ineg(c);
                sn = ineg(sn);
            }
            nx = {std::min(nx.lo, c.lo), std::max(nx.hi, c.hi)};
            ny = {std::min(ny.lo, sn.lo), std::max(ny.hi, sn.hi)};
        }
        *normals = {Interval{std::max(nx.lo, -1.0), std::min(nx.hi, 1.0)},
                    Interval{std::max(ny.lo, -1.0), std::min(ny.hi, 1.0)}};
    }
    return {L, U};
}

BoxEnclosure ImplicitField::with_gradient(const Box& box, const std::array<Interval, 2>& grad) const {
    // The range: the mean-value form at the centre, within the Lipschitz window there.
    const auto [mx, my] = box_centre(box);
    const Interval v = value(mx, my);
    const Interval w = window(box, v);
    UpwardRounding guard;
    Interval mv = v;
    mv = iadd(mv, imul(grad[0], isub(Interval{box.lo[0], box.hi[0]}, Interval::point(mx))));
    mv = iadd(mv, imul(grad[1], isub(Interval{box.lo[1], box.hi[1]}, Interval::point(my))));
    return {{std::max(mv.lo, w.lo), std::min(mv.hi, w.hi)}, grad, v};
}

BoxEnclosure ImplicitField::curve_enclosure(const Box& box) const {
    // d = max_t phi_q(t) is a maximum of functions affine in q: convex, with subgradients
    // n(t) for the maximisers t. For q in the box (|q - m| <= r) a maximiser t has
    // phi_m(t) >= phi_q(t) - r = d(q) - r >= d(m) - 2 r, so the gradients over the box lie in
    // the hull of n over {t : phi_m(t) >= d(m) - 2 r}, which the branch and bound finds.
    const auto [mx, my] = box_centre(box);
    double r;
    {
        UpwardRounding guard;
        const double hx = std::max(box.hi[0] - mx, mx - box.lo[0]);
        const double hy = std::max(box.hi[1] - my, my - box.lo[1]);
        r = isqrt(iadd(imul(Interval::point(hx), Interval::point(hx)),
                       imul(Interval::point(hy), Interval::point(hy))))
                .hi;
    }
    std::array<Interval, 2> grad;
    {
        UpwardRounding guard;
        const double slack = imul(Interval::point(2), Interval::point(r)).hi;
        (void)support_window(mx, my, slack, &grad);
    }
    return with_gradient(box, grad);
}

std::optional<Interval> ImplicitField::nearest_point_window(double x, double y) const {
    // In doubles, a candidate only: q in the ellipse's frame (X along u = (rc, rs), Y along
    // v = (-rs, rc)), and the angle t of its nearest point (a cos t, b sin t) by Newton on
    // the derivative of the squared distance, from the best of 16 angles.
    const double a = a_.mid(), b = b_.mid(), rc = rc_.mid(), rs = rs_.mid();
    const double dx = x - cx_.mid(), dy = y - cy_.mid();
    const double X = dx * rc + dy * rs, Y = dy * rc - dx * rs;
    auto dist2 = [&](double t) {
        const double ex = X - a * std::cos(t), ey = Y - b * std::sin(t);
        return ex * ex + ey * ey;
    };
    double t = 0, best = inf;
    for (int k = 0; k < 16; ++k) {
        const double tk = k * (std::numbers::pi / 8);
        if (const double d2 = dist2(tk); d2 < best) {
            best = d2;
            t = tk;
        }
    }
    for (int it = 0; it < 8; ++it) {
        const double c = std::cos(t), s = std::sin(t);
        const double d1 = a * X * s - b * Y * c + (b * b - a * a) * s * c;
        const double d2 = a * X * c + b * Y * s + (b * b - a * a) * (c * c - s * s);
        if (!(d2 > 0))
            break;
        t -= d1 / d2;
    }
    // Proved from here. The point p = c + a cos t u + b sin t v of the exact ellipse (cos t,
    // sin t written rationally from the double tan(t/2) or cot(t/2), so that the enclosed
    // pair is an exact unit vector) bounds the distance from above where q is outside:
    // dist(q, E) <= |q - p|; phi at any unit direction bounds max phi from below, and a
    // positive phi proves q outside (then d = dist(q, E)). The direction is p's normal,
    // (cos t / a, sin t / b) in the frame, where the two bounds meet.
    const double c = std::cos(t), s = std::sin(t);
    const double nxl = c / a, nyl = s / b, nl = std::hypot(nxl, nyl);
    const double nx = (nxl * rc - nyl * rs) / nl, ny = (nxl * rs + nyl * rc) / nl;
    UpwardRounding guard;
    // The half-angle form of (ux, uy), from the side that keeps |h| <= 1.
    auto unit = [](double ux, double uy, Interval& cu, Interval& su) {
        const bool flip = ux < 0;
        half_angle_unit(flip ? -uy / (1 - ux) : uy / (1 + ux), flip, cu, su);
    };
    Interval cn, sn, ct, st;
    unit(nx, ny, cn, sn);
    unit(c, s, ct, st);
    const double L = phi(x, y, cn, sn).lo;
    if (!(L > 0))
        return std::nullopt;
    const Interval pu = imul(a_, ct), pv = imul(b_, st);
    const Interval px = iadd(cx_, isub(imul(pu, rc_), imul(pv, rs_)));
    const Interval py = iadd(cy_, iadd(imul(pu, rs_), imul(pv, rc_)));
    const Interval ex = isub(Interval::point(x), px), ey = isub(Interval::point(y), py);
    const double U = isqrt(iadd(square(ex), square(ey))).hi;
    // support_window's own stopping width: wider means Newton missed the nearest point.
    if (!(U >= L) || U - L > 0x1p-24 * (1 + L))
        return std::nullopt;
    return Interval{L, U};
}

Interval ImplicitField::refine_in(double x, double y, Interval w, bool first_only) const {
    // The roots of g(q, .) in the window w; the distance is one of them (first_only: the
    // first), so their hull within w encloses it.
    Grid<Interval> coef;
    {
        UpwardRounding guard;
        coef = coefficients_in_z(g_, Interval::point(x), Interval::point(y));
    }
    if (!(w.hi > w.lo))
        return w;
    if (!first_only) {
        Patch p;
        try {
            p = from_power(coef, Box{1, {w.lo, 0, 0}, {w.hi, 0, 0}});
        } catch (const std::overflow_error&) {
            return w; // beyond doubles: the proved window is still an enclosure
        }
        const std::vector<RootInterval> roots = isolate_roots(p);
        if (roots.empty())
            return w;
        UpwardRounding guard;
        return from_unit(w, roots.front().lo, roots.back().hi);
    }
    // The smallest root >= 0 in [0, B]: search from slightly below 0, so that a root at 0
    // itself is inside the window and isolated rather than an end that the enclosure cannot
    // pin down; roots proved negative are skipped.
    if (coef.c[0].lo == 0 && coef.c[0].hi == 0)
        return {0, 0}; // g(q, 0) = 0 exactly
    const double below = -0x1p-20 * w.hi;
    const Interval sw{below, w.hi};
    Patch p;
    try {
        p = from_power(coef, Box{1, {sw.lo, 0, 0}, {sw.hi, 0, 0}});
    } catch (const std::overflow_error&) {
        return {0, inf};
    }
    const std::vector<RootInterval> roots = isolate_roots(p);
    UpwardRounding guard;
    for (std::size_t k = 0; k < roots.size(); ++k) {
        const Interval z = from_unit(sw, roots[k].lo, roots[k].hi);
        if (z.hi < 0)
            continue;
        if (z.lo >= 0)
            return z;
        // Straddles 0: the root(s) there may be negative; then the next root is the answer.
        const double hi =
            k + 1 < roots.size() ? from_unit(sw, roots[k + 1].lo, roots[k + 1].hi).hi : z.hi;
        return {0, hi};
    }
    return {inf, inf};
}

Interval ImplicitField::value(double x, double y) const {
    switch (type_) {
    case SiteType::circle: {
        UpwardRounding guard;
        const Interval dx = isub(Interval::point(x), cx_), dy = isub(Interval::point(y), cy_);
        return isub(isqrt(iadd(imul(dx, dx), imul(dy, dy))), r_);
    }
    case SiteType::implicit: {
        Interval B;
        {
            UpwardRounding guard;
            const Grid<Interval> coef =
                coefficients_in_z(g_, Interval::point(x), Interval::point(y));
            std::vector<double> mags;
            for (const Interval& a : coef.c)
                mags.push_back(magnitude(a));
            B = {0, root_bound(mags, g_.at(0, 0, g_.deg[2]))};
        }
        return refine_in(x, y, B, true);
    }
    default: {
        // Outside an ellipse the nearest point gives the window in a few operations (the
        // branch and bound costs about 110 values of phi; random ellipse scenes spent most
        // of their time here, in the polylines of their bisectors).
        const std::optional<Interval> near =
            type_ == SiteType::ellipse ? nearest_point_window(x, y) : std::nullopt;
        // Its window is then about as tight as the root isolation below makes one.
        if (near && near->hi - near->lo <= 0x1p-40 * (1 + near->lo))
            return *near;
        Interval w = near ? *near : support_window(x, y);
        const Interval z = refine_in(x, y, w, false);
        return {std::max(w.lo, z.lo), std::min(w.hi, z.hi)};
    }
    }
}

Interval ImplicitField::window(const Box& box) const {
    if (type_ != SiteType::implicit)
        return window(box, value(box_centre(box)[0], box_centre(box)[1]));
    return implicit_window(box);
}

Interval ImplicitField::window(const Box& box, const Interval& v) const {
    const double mx = 0.5 * (box.lo[0] + box.hi[0]), my = 0.5 * (box.lo[1] + box.hi[1]);
    {
        // d is 1-Lipschitz: within the half-diagonal of its value v at the centre (mx, my may
        // be rounded: the half-diagonal is taken from the rounded centre to the far corners).
        UpwardRounding guard;
        const double hx = std::max(box.hi[0] - mx, mx - box.lo[0]);
        const double hy = std::max(box.hi[1] - my, my - box.lo[1]);
        const double R = isqrt(iadd(imul(Interval::point(hx), Interval::point(hx)),
                                    imul(Interval::point(hy), Interval::point(hy))))
                             .hi;
        Interval I = {isub(Interval::point(v.lo), Interval::point(R)).lo,
                      iadd(Interval::point(v.hi), Interval::point(R)).hi};
        if (type_ == SiteType::circle)
            I.lo = std::max(I.lo, -r_.hi);
        return I;
    }
}

Interval ImplicitField::implicit_window(const Box& box) const {
    // implicit: [0, B], B a root bound over the box; +infinity on top unless a root in
    // [0, B] is proved for every q (g(q, 0) of certain sign, opposite to a_d's, or zero).
    Interval g0;
    const double B = root_bound_on(box, g0);
    const Interval ad = g_.at(0, 0, g_.deg[2]);
    const bool exists = (ad.lo > 0 && g0.hi <= 0) || (ad.hi < 0 && g0.lo >= 0);
    return {0, exists ? B : inf};
}

double ImplicitField::root_bound_on(const Box& box, Interval& g0) const {
    // sup |a_k| over the box for every coefficient a_k(x, y) of z^k.
    const int d = g_.deg[2];
    std::vector<double> mags(std::size_t(d + 1), 0.0);
    g0 = {0, 0};
    for (int k = 0; k < d; ++k) {
        Grid<Interval> slice(2, {g_.deg[0], g_.deg[1], 0});
        for (int j = 0; j <= g_.deg[1]; ++j)
            for (int i = 0; i <= g_.deg[0]; ++i)
                slice.at(i, j) = g_.at(i, j, k);
        const Patch p = from_power(slice, box);
        const Interval bound{min_bound(p), max_bound(p)};
        mags[std::size_t(k)] = magnitude(bound);
        if (k == 0)
            g0 = bound;
    }
    UpwardRounding guard;
    return root_bound(mags, g_.at(0, 0, d));
}

std::optional<BoxEnclosure> ImplicitField::far_enclosure(const Box& box) const {
    if (type_ != SiteType::ellipse && type_ != SiteType::support)
        return std::nullopt;
    // Outside the disc |p - c| <= reach that holds the curve, grad d(q) = (q - p) / |q - p|
    // for the curve's nearest point p: within the cone of directions from that disc's
    // bounding square to the box.
    std::array<Interval, 2> grad;
    {
        UpwardRounding guard;
        const Interval R{-reach_, reach_};
        const Interval dx = isub(isub(Interval{box.lo[0], box.hi[0]}, cx_), R),
                       dy = isub(isub(Interval{box.lo[1], box.hi[1]}, cy_), R);
        const Interval n = isqrt(iadd(square(dx), square(dy)));
        if (!(n.lo > 0))
            return std::nullopt;
        grad = {idiv(dx, n), idiv(dy, n)};
        for (Interval& v : grad) {
            v = {std::max(v.lo, -1.0), std::min(v.hi, 1.0)};
            if (v.hi - v.lo > 0.5)
                return std::nullopt; // too near: Section 3.1's patches do better
        }
    }
    return with_gradient(box, grad);
}

Interval ImplicitField::range(const Box& box) const {
    if (type_ == SiteType::circle)
        return circle_range(box);
    if (const auto far = far_enclosure(box))
        return far->range;
    try {
        return bounded_range(box);
    } catch (const std::overflow_error&) {
        // Patches beyond the double range (huge coordinates or coefficients): no bound.
        return {-inf, inf};
    }
}

Interval ImplicitField::bounded_range(const Box& box) const {
    const Interval I = window(box);
    const bool bounded = std::isfinite(I.hi);
    Interval search = I;
    if (!bounded) { // the lower end is still searched for in [0, B]
        Interval g0;
        search.hi = root_bound_on(box, g0);
    }
    const Patch p = from_power(
        g_, Box{3, {box.lo[0], box.lo[1], search.lo}, {box.hi[0], box.hi[1], search.hi}});
    // The envelopes m_g and M_g: per power of the z Bernstein basis, the least and greatest
    // coefficient over the (x, y) grid.
    const int dz = p.deg[2];
    Patch mg(1, {dz, 0, 0}), Mg(1, {dz, 0, 0});
    mg.rad = Mg.rad = p.rad;
    for (int k = 0; k <= dz; ++k) {
        double lo = inf, hi = -inf;
        for (int j = 0; j <= p.deg[1]; ++j)
            for (int i = 0; i <= p.deg[0]; ++i) {
                lo = std::min(lo, p.at(i, j, k));
                hi = std::max(hi, p.at(i, j, k));
            }
        mg.c[std::size_t(k)] = lo;
        Mg.c[std::size_t(k)] = hi;
    }
    IsolateOptions opt;
    opt.width = opt.cluster_width = 0x1p-24;
    // Roots in I can only be where m_g <= 0 <= M_g. At an end where m_g > 0 (M_g < 0) the
    // first (last) such place is the first (last) root of m_g (M_g).
    auto end_root = [&](int end) -> std::optional<double> {
        const std::size_t k = end == 0 ? 0 : std::size_t(dz);
        const Patch* which = nullptr;
        if (mg.c[k] - mg.rad > 0)
            which = &mg;
        else if (Mg.c[k] + Mg.rad < 0)
            which = &Mg;
        if (!which)
            return end == 0 ? 0.0 : 1.0;
        const auto roots = isolate_roots(*which, opt);
        if (roots.empty())
            return std::nullopt; // g has one sign on box x I: no root there
        return end == 0 ? roots.front().lo : roots.back().hi;
    };
    const auto t0 = end_root(0);
    const auto t1 = end_root(1);
    if (!t0 || !t1) // no root in I for any q of the box: only possible for `implicit`
        return bounded ? I : Interval{inf, inf};
    // `implicit` without a root proved by the signs at 0 and B (g(q, 0) of a_d's sign: an
    // even number of roots in [0, B], dbl.json's (z - S/2)(z - S)): where g(q, 0) has one
    // certain sign over the box, the first root of the envelope on the other side (M_g where
    // g(q, 0) > 0, m_g where < 0), when isolated, ends where that envelope has the opposite
    // certain sign: g(q, z*) is of that sign for every q (m_g <= g(q, .) <= M_g), so every
    // g(q, .) has a root in (0, z*) and d(q) < z*. Without it the range's upper end was
    // +infinity, the gradient unbounded, and every box side the bisector crossed was bisected
    // by difference_roots to its work limit (dbl.json: past 60 s).
    double upper = inf;
    if (!bounded) {
        const Patch* other = mg.c[0] - mg.rad > 0 ? &Mg : Mg.c[0] + Mg.rad < 0 ? &mg : nullptr;
        if (other) {
            const auto roots = isolate_roots(*other, opt);
            if (!roots.empty() && roots.front().kind == RootInterval::Kind::isolated &&
                roots.front().lo < roots.front().hi) {
                UpwardRounding guard;
                upper = from_unit(search, roots.front().hi, roots.front().hi).hi;
            }
        }
    }
    UpwardRounding guard;
    const Interval z = from_unit(search, *t0, *t1);
    return {z.lo, bounded ? z.hi : std::max(z.lo, upper)};
}

std::array<Interval, 2> ImplicitField::gradient(const Box& box) const {
    return enclose(box).gradient;
}

BoxEnclosure ImplicitField::enclose(const Box& box) const {
    if (type_ == SiteType::ellipse || type_ == SiteType::support)
        return curve_enclosure(box);
    const std::array<double, 2> m = box_centre(box);
    const Interval all = type_ == SiteType::circle ? Interval{-1, 1} : Interval{-inf, inf};
    BoxEnclosure out{{-inf, inf}, {all, all}, value(m[0], m[1])};
    if (type_ == SiteType::circle) {
        out.range = range(box);
        out.gradient = circle_gradient(box);
        return out;
    }
    // implicit: -g_x / g_z and -g_y / g_z over box x range, where g_z excludes 0 there.
    out.range = range(box);
    if (!(std::isfinite(out.range.lo) && std::isfinite(out.range.hi)))
        return out;
    const Box b3{3, {box.lo[0], box.lo[1], out.range.lo}, {box.hi[0], box.hi[1], out.range.hi}};
    try {
        auto bounds = [&](const Grid<Interval>& dg) {
            const Patch d = from_power(dg, b3);
            return Interval{min_bound(d), max_bound(d)};
        };
        const Interval gz = bounds(gz_);
        if (gz.contains_zero())
            return out;
        const Interval gx = bounds(gx_), gy = bounds(gy_);
        UpwardRounding guard;
        out.gradient = {ineg(idiv(gx, gz)), ineg(idiv(gy, gz))};
    } catch (const std::overflow_error&) {
        // Patches beyond the double range: the valid, useless enclosures set above.
    }
    return out;
}

Interval ImplicitField::circle_range(const Box& box) const {
    // |q - c| - r over the box: from the box's nearest point to c to its farthest corner.
    UpwardRounding guard;
    const Interval dx = isub(Interval{box.lo[0], box.hi[0]}, cx_),
                   dy = isub(Interval{box.lo[1], box.hi[1]}, cy_);
    return isub(isqrt(iadd(square(dx), square(dy))), r_);
}

std::array<Interval, 2> ImplicitField::circle_gradient(const Box& box) const {
    // (q - c) / |q - c| in closed form: tighter than -g_x / g_z, and defined wherever the box
    // misses the centre.
    UpwardRounding guard;
    const Interval dx = isub(Interval{box.lo[0], box.hi[0]}, cx_),
                   dy = isub(Interval{box.lo[1], box.hi[1]}, cy_);
    const Interval n = isqrt(iadd(square(dx), square(dy)));
    if (!(n.lo > 0))
        return {Interval{-1, 1}, Interval{-1, 1}};
    std::array<Interval, 2> out = {idiv(dx, n), idiv(dy, n)};
    for (Interval& v : out)
        v = {std::max(v.lo, -1.0), std::min(v.hi, 1.0)};
    return out;
}

Patch ImplicitField::on_box(const Box& box) const {
    return constant_patch(range(box), 2);
}

Patch ImplicitField::on_segment(int fixed_axis, double c, double lo, double hi) const {
    Box b{2, {0, 0, 0}, {0, 0, 0}};
    b.lo[std::size_t(fixed_axis)] = b.hi[std::size_t(fixed_axis)] = c;
    b.lo[std::size_t(1 - fixed_axis)] = lo;
    b.hi[std::size_t(1 - fixed_axis)] = hi;
    return constant_patch(range(b), 1);
}

namespace {

// p divided by its first coefficient (FLINT's term order): equal for polynomials that differ
// by a constant factor only.
Polynomial normalized(const Polynomial& p) {
    Polynomial out = p;
    if (fmpq_mpoly_length(out.get(), out.ctx()) == 0)
        return out;
    fmpq_t lc;
    fmpq_init(lc);
    fmpq_mpoly_get_term_coeff_fmpq(lc, out.get(), 0, out.ctx());
    fmpq_mpoly_scalar_div_fmpq(out.get(), out.get(), lc, out.ctx());
    fmpq_clear(lc);
    return out;
}

// p after the reflection about a line: kind 0: x = k; 1: y = k; 2: y - x = k ((x, y) ->
// (y - k, x + k)); 3: y + x = k ((x, y) -> (k - y, k - x)).
Polynomial reflected(const Polynomial& p, int kind, const Rational& k) {
    const int n = p.nvars();
    const Polynomial X = Polynomial::variable(n, 0), Y = Polynomial::variable(n, 1),
                     K(n, k), K2(n, k * Rational(2));
    std::vector<Polynomial> img;
    for (int v = 0; v < n; ++v)
        img.push_back(Polynomial::variable(n, v));
    switch (kind) {
    case 0: img[0] = K2 - X; break;
    case 1: img[1] = K2 - Y; break;
    case 2: img[0] = Y - K; img[1] = X + K; break;
    default: img[0] = K - Y; img[1] = K - X; break;
    }
    return p.compose(img);
}

} // namespace

bool ImplicitField::mirror_about(const ImplicitField& other, int kind, const Rational& k) const {
    if (type_ != other.type_ || im_->g.nvars() != other.im_->g.nvars())
        return false;
    for (int a = 0; a < im_->g.nvars(); ++a)
        if (im_->g.degree(a) != other.im_->g.degree(a))
            return false;
    std::shared_ptr<const Polynomial> mine;
    {
        std::lock_guard<std::mutex> lock(mirror_mutex_);
        for (const Mirror& m : mirrors_)
            if (m.kind == kind && m.k == k)
                mine = m.g;
    }
    if (!mine) {
        mine = std::make_shared<const Polynomial>(normalized(reflected(im_->g, kind, k)));
        std::lock_guard<std::mutex> lock(mirror_mutex_);
        if (mirrors_.size() >= 64) // a few lines per field; bounded memory
            mirrors_.erase(mirrors_.begin());
        mirrors_.push_back({kind, k, mine});
    }
    std::shared_ptr<const Polynomial> theirs;
    {
        std::lock_guard<std::mutex> lock(other.mirror_mutex_);
        theirs = other.normalized_g_;
    }
    if (!theirs) {
        theirs = std::make_shared<const Polynomial>(normalized(other.im_->g));
        std::lock_guard<std::mutex> lock(other.mirror_mutex_);
        other.normalized_g_ = theirs;
    }
    return *mine == *theirs;
}

bool ImplicitField::mirror_of(const ImplicitField& other, int fixed_axis, double c) const {
    return std::isfinite(c) && mirror_about(other, fixed_axis, Rational::from_double(c));
}

bool ImplicitField::mirror_through(const ImplicitField& other, double x, double y) const {
    if (!std::isfinite(x) || !std::isfinite(y))
        return false;
    const Rational X = Rational::from_double(x), Y = Rational::from_double(y);
    return mirror_about(other, 0, X) || mirror_about(other, 1, Y) ||
           mirror_about(other, 2, Y - X) || mirror_about(other, 3, Y + X);
}

bool ImplicitField::one_root_in(const Box& box, const Interval& I) const {
    if (!(std::isfinite(I.lo) && std::isfinite(I.hi) && I.lo <= I.hi))
        return false;
    try {
        const Patch d =
            from_power(gz_, Box{3, {box.lo[0], box.lo[1], I.lo}, {box.hi[0], box.hi[1], I.hi}});
        double lo = 0, hi = 0;
        bounds(d, lo, hi);
        return lo > 0 || hi < 0;
    } catch (const std::overflow_error&) {
        return false;
    }
}

bool ImplicitField::one_distinct_root_on_line(int fixed_axis, double c, double lo, double hi,
                                              const Interval& I) const {
    if (!std::isfinite(c) || (fixed_axis != 0 && fixed_axis != 1) || !(lo <= hi) ||
        !(std::isfinite(I.lo) && std::isfinite(I.hi) && I.lo <= I.hi))
        return false;
    std::shared_ptr<const Polynomial> hz;
    {
        std::lock_guard<std::mutex> lock(mirror_mutex_);
        for (const SquareFree& q : square_free_)
            if (q.fixed_axis == fixed_axis && q.c == c)
                hz = q.hz;
    }
    if (!hz) {
        // g on the line, in (u, z); its square-free part h = g / gcd(g, g_z); h_z.
        std::vector<Polynomial> img{Polynomial::variable(2, 0), Polynomial::variable(2, 0),
                                    Polynomial::variable(2, 1)};
        img[std::size_t(fixed_axis)] = Polynomial(2, Rational::from_double(c));
        const Polynomial g2 = im_->g.compose(img);
        Polynomial common(2), h(2);
        const Polynomial gz = partial(g2, 1);
        const bool ok = !g2.is_zero() &&
                        fmpq_mpoly_gcd(common.get(), g2.get(), gz.get(), g2.ctx()) &&
                        !common.is_zero() &&
                        fmpq_mpoly_divides(h.get(), g2.get(), common.get(), g2.ctx());
        hz = std::make_shared<const Polynomial>(ok ? partial(h, 1) : Polynomial(2));
        std::lock_guard<std::mutex> lock(mirror_mutex_);
        if (square_free_.size() >= 64) // a few lines per field; bounded memory
            square_free_.erase(square_free_.begin());
        square_free_.push_back({fixed_axis, c, hz});
    }
    if (hz->is_zero()) // not computed, or h constant in z
        return false;
    try {
        const Patch d = from_power(*hz, Box{2, {lo, I.lo, 0}, {hi, I.hi, 0}});
        double blo = 0, bhi = 0;
        bounds(d, blo, bhi);
        return blo > 0 || bhi < 0;
    } catch (const std::exception&) { // beyond the double range
        return false;
    }
}

// (An explicit `other` is its own distance: make_fields subtracts no shared part when a
// scene has implicit sites.)
bool ImplicitField::roots_shared_on_line(const Field& other, int fixed_axis, double c) const {
    if (!std::isfinite(c) || (fixed_axis != 0 && fixed_axis != 1))
        return false;
    {
        std::lock_guard<std::mutex> lock(mirror_mutex_);
        for (const Shared& s : shared_)
            if (s.fixed_axis == fixed_axis && s.c == c && *s.other == other.exact())
                return s.result;
    }
    const Rational k = Rational::from_double(c);
    // g with x_fixed -> c, into n variables (the free coordinate kept, z -> `z`).
    auto on_line = [&](const Polynomial& g, int n, const Polynomial& z) {
        std::vector<Polynomial> img{Polynomial::variable(n, 0), Polynomial::variable(n, 1), z};
        img[std::size_t(fixed_axis)] = Polynomial(n, k);
        img.resize(std::size_t(g.nvars()));
        return g.compose(img);
    };
    bool result = false;
    const auto* io = dynamic_cast<const ImplicitField*>(&other);
    if (io) {
        const Polynomial z = Polynomial::variable(3, 2);
        const Polynomial mine = on_line(im_->g, 3, z), theirs = on_line(io->im_->g, 3, z);
        result = !mine.is_zero() && normalized(mine) == normalized(theirs);
    } else if (other.polynomial_patches() && other.exact().nvars() == 2) {
        // f(q) for z, f restricted to the line as g is.
        result = on_line(im_->g, 2, on_line(other.exact(), 2, Polynomial(2))).is_zero();
    }
    std::lock_guard<std::mutex> lock(mirror_mutex_);
    if (shared_.size() >= 64)
        shared_.erase(shared_.begin());
    shared_.push_back({std::make_shared<const Polynomial>(other.exact()), fixed_axis, c, result});
    return result;
}

} // namespace algvor

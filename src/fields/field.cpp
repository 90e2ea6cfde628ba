#include "src/fields/field.hpp"

#include "src/fields/implicit.hpp"

#include "algebra/numeric/rounding.hpp"

#include <flint/fmpq_mpoly.h>
#include <gmp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace algvor {

namespace {

Grid<Interval> enclose_coefficients(const Grid<Rational>& q) {
    Grid<Interval> g(2, q.deg);
    for (std::size_t k = 0; k < q.c.size(); ++k)
        if (q.c[k].sign() != 0) // a zero is {0, 0} already (most of a quadratic's grid)
            g.c[k] = {q.c[k].to_double_down(), q.c[k].to_double_up()};
    return g;
}

// The Bernstein coefficients over [lo, hi] of (t - a)^p, a in `a`: (t - a) is the linear
// (lo - a)(1 - u) + (hi - a) u of the unit parameter u, so the i-th coefficient of its p-th
// power is (lo - a)^(p - i) (hi - a)^i. In interval arithmetic (the caller holds an
// UpwardRounding guard): each coefficient is within about p ulps of its size on this
// interval, whatever the size of the field elsewhere.
void power_coefficients(int p, const Interval& a, double lo, double hi, Interval* out) {
    const Interval t0 = isub(Interval::point(lo), a), t1 = isub(Interval::point(hi), a);
    std::array<Interval, max_degree + 1> p0, p1;
    p0[0] = p1[0] = Interval::point(1);
    for (int j = 1; j <= p; ++j) {
        p0[std::size_t(j)] = imul(p0[std::size_t(j - 1)], t0);
        p1[std::size_t(j)] = imul(p1[std::size_t(j - 1)], t1);
    }
    for (int i = 0; i <= p; ++i)
        out[i] = imul(p0[std::size_t(p - i)], p1[std::size_t(i)]);
}

// (x - a)^p as an interval, a in `a` (under the caller's UpwardRounding guard).
Interval power_of_difference(int p, double x, const Interval& a) {
    const Interval t = isub(Interval::point(x), a);
    Interval r = Interval::point(1);
    for (int j = 0; j < p; ++j)
        r = imul(r, t);
    return r;
}

// The radius of a closed-form patch is never 0, even where every operation was exact (dyadic
// sites and boxes): with rad 0 the filter drops a field whose least value on the box equals
// the others' largest only at one corner (four l_4 sites symmetric about 0 meet at a corner
// of the split lines through 0), and the fallback leaves around such a corner then miss the
// fields that meet there, which the exact test of degenerate vertices (mesh/faces.hpp)
// needs. Patches split from the root never had rad 0 either. Any positive bound is valid.
constexpr double least_rad = std::numeric_limits<double>::denorm_min();

// The patch whose enclosures are these intervals: midpoints, and the largest distance to an
// end as the radius (under the caller's UpwardRounding guard, so rounded up).
void set_from_intervals(Patch& out, const Interval* v) {
    double rad = 0;
    for (std::size_t k = 0; k < out.c.size(); ++k) {
        if (!std::isfinite(v[k].lo) || !std::isfinite(v[k].hi))
            throw std::overflow_error("l_p patch overflowed the double range");
        const double m = 0.5 * v[k].lo + 0.5 * v[k].hi;
        out.c[k] = m;
        rad = std::max(rad, std::max(v[k].hi - m, m - v[k].lo));
    }
    out.rad = std::max(rad, least_rad);
}

// One term of a family key: "i,j:" then the exact coefficient, "d" and the 16 hex digits of
// its bits when it is a double (lo == hi: its tightest enclosure is a point), else "q" and
// its canonical fraction (`exact`, called only then). Equal coefficients give equal text.
template <class Exact>
void append_key_term(std::string& key, int i, int j, const Interval& iv, Exact exact) {
    char t[24] = {char('0' + i / 10), char('0' + i % 10), ',', char('0' + j / 10),
                  char('0' + j % 10), ':'};
    if (iv.lo == iv.hi && std::isfinite(iv.lo)) {
        std::uint64_t bits;
        std::memcpy(&bits, &iv.lo, sizeof bits);
        t[6] = 'd';
        for (int k = 22; k >= 7; --k, bits >>= 4)
            t[k] = "0123456789abcdef"[bits & 15];
        t[23] = ';';
        key.append(t, 24); // (one append: this runs once a term for every site)
        return;
    }
    t[6] = 'q';
    key.append(t, 7);
    key += exact();
    key += ';';
}

// N 2^-k, N != 0, rounded down and up to doubles into `out`, when its magnitude lies within
// [2^-1000, 2^1000] (then both are normal doubles and the only inexactness is the cut after
// the 53 leading bits of |N|: the tightest enclosure, as Rational::to_double_down/up give);
// false otherwise.
bool round_dyadic(const fmpz_t N, slong k, Interval& out) {
    const slong bits = slong(fmpz_bits(N)); // 2^(bits - 1) <= |N| < 2^bits
    const slong e = bits - k;               // |N 2^-k| < 2^e
    if (e < -999 || e > 1000)
        return false;
    const slong s = bits > 53 ? bits - 53 : 0; // the bits cut off
    std::uint64_t m;                           // the 53 (or fewer) leading bits
    bool inexact;
    if (!COEFF_IS_MPZ(*N)) {
        const std::uint64_t u = std::uint64_t(std::llabs(*N)); // |N| < 2^62
        m = u >> s;
        inexact = s > 0 && (u & ((std::uint64_t(1) << s) - 1)) != 0;
    } else {
        const mpz_srcptr z = COEFF_TO_PTR(*N);
        const mp_size_t n = mp_size_t(mpz_size(z)), li = mp_size_t(s / 64);
        const int off = int(s % 64);
        const std::uint64_t lo = mpz_getlimbn(z, li), hi = li + 1 < n ? mpz_getlimbn(z, li + 1) : 0;
        m = off == 0 ? lo : (lo >> off) | (hi << (64 - off)); // (|N| < 2^(s + 53))
        // The lowest set bit of a negative number is that of its magnitude.
        inexact = mpz_scan1(z, 0) < mp_bitcnt_t(s);
    }
    const double d = std::ldexp(double(m), int(s - k)); // exact: m <= 2^53, normal range
    const double d1 = inexact ? std::ldexp(double(m + 1), int(s - k)) : d;
    out = fmpz_sgn(N) < 0 ? Interval{-d1, -d} : Interval{d, d1};
    return true;
}

} // namespace

std::string linear_family_key(const Grid<Rational>& q) {
    std::string key;
    for (int j = 0; j <= q.deg[1]; ++j)
        for (int i = 0; i <= q.deg[0]; ++i)
            if (i + j >= 2 && q.at(i, j).sign() != 0) {
                const Rational& c = q.at(i, j);
                append_key_term(key, i, j, {c.to_double_down(), c.to_double_up()},
                                [&] { return c.str(); });
            }
    return key;
}

bool enclose_quadratic_terms(const Polynomial& f, Grid<Interval>& power,
                             Grid<Interval> (&dpower)[2], std::string* key) {
    if (f.nvars() != 2)
        return false;
    TermReader T(f);
    const slong n = T.length();
    if (T.dyadic_exponent() < 0 || n > 9)
        return false;
    std::array<ulong, 2> e[9];
    std::array<int, max_vars> deg{0, 0, 0};
    for (slong i = 0; i < n; ++i) {
        T.exponents(i, e[i].data());
        if (e[i][0] > 2 || e[i][1] > 2)
            return false;
        deg[0] = std::max(deg[0], int(e[i][0]));
        deg[1] = std::max(deg[1], int(e[i][1]));
    }
    power = Grid<Interval>(2, deg);
    for (int axis = 0; axis < 2; ++axis) {
        std::array<int, max_vars> d = deg;
        d[std::size_t(axis)] = std::max(0, d[std::size_t(axis)] - 1);
        dpower[axis] = Grid<Interval>(2, d);
    }
    std::string exact[3][3]; // the fractions of top terms that are not doubles
    for (slong i = 0; i < n; ++i) {
        Interval v;
        if (!round_dyadic(T.numerator(i), T.dyadic_exponent(), v))
            return false;
        const int a = int(e[i][0]), b = int(e[i][1]);
        power.at(a, b) = v;
        // (a c) x^(a - 1) y^b and (b c) x^a y^(b - 1): a, b <= 2, so a c is enclosed by a
        // times the ends exactly (no overflow below 2^1001).
        if (a > 0)
            dpower[0].at(a - 1, b) = a == 1 ? v : Interval{2 * v.lo, 2 * v.hi};
        if (b > 0)
            dpower[1].at(a, b - 1) = b == 1 ? v : Interval{2 * v.lo, 2 * v.hi};
        if (key && a + b >= 2 && v.lo != v.hi)
            exact[a][b] = T.coefficient(i).str();
    }
    if (key) {
        key->clear();
        for (int j = 0; j <= deg[1]; ++j)
            for (int i = 0; i <= deg[0]; ++i) {
                const Interval& v = power.at(i, j);
                if (i + j >= 2 && !(v.lo == 0 && v.hi == 0))
                    append_key_term(*key, i, j, v, [&] { return exact[i][j]; });
            }
    }
    return true;
}

std::array<Rational, 3> exact_affine_coefficients(const Polynomial& f) {
    if (f.nvars() != 2)
        throw std::invalid_argument("exact_affine_coefficients: a polynomial in x, y is needed");
    std::array<Rational, 3> out; // constant, x, y
    TermReader T(f);
    for (slong i = T.length() - 1; i >= 0; --i) { // lex order: the low terms come last
        ulong e[2];
        T.exponents(i, e);
        if (e[0] + e[1] <= 1) // (not a break: x comes after y^2 in lex order)
            out[e[0] == 1 ? 1 : e[1] == 1 ? 2 : 0] = T.coefficient(i);
    }
    return out;
}

PolynomialField::PolynomialField(Polynomial f) : own_(std::move(f)), f_(&own_) {
    init(nullptr);
}

PolynomialField::PolynomialField(Polynomial f, std::string& family_key)
    : own_(std::move(f)), f_(&own_) {
    init(&family_key);
}

PolynomialField::PolynomialField(const Polynomial* f, std::string& family_key) : f_(f) {
    init(&family_key);
}

void PolynomialField::init(std::string* family_key) {
    if (f_->nvars() != 2)
        throw std::invalid_argument("PolynomialField: a polynomial in x, y is needed");
    // Quadratic fields of dyadic coefficients (point, power, anisotropic and Moebius sites of
    // doubles: nearly all) are enclosed from FLINT's terms directly, the same enclosures as
    // the exact route's below (about 3.5K instructions a point site against 22K).
    if (enclose_quadratic_terms(*f_, power_, dpower_, family_key)) {
        AffinePart ap;
        auto at = [&](int i, int j) -> Interval {
            return i > power_.deg[0] || j > power_.deg[1] ? Interval{0, 0} : power_.at(i, j);
        };
        ap.a = at(1, 0);
        ap.b = at(0, 1);
        ap.c = at(0, 0);
        set_affine(ap);
        return; // degree <= 2: no l_p field (lp_ stays 0)
    }
    init(f_->dense(), family_key); // once: each conversion from FLINT costs
}

void PolynomialField::init(const Grid<Rational>& q, std::string* family_key) {
    power_ = enclose_coefficients(q);
    {
        // The affine part from the coefficients' enclosures (its family is make_fields' to
        // set, from the key).
        auto at = [&](int i, int j) -> Interval {
            return i > q.deg[0] || j > q.deg[1] ? Interval{0, 0} : power_.at(i, j);
        };
        AffinePart ap;
        ap.a = at(1, 0);
        ap.b = at(0, 1);
        ap.c = at(0, 0);
        set_affine(ap);
        if (family_key)
            *family_key = linear_family_key(q);
    }
    // An l_p field (x - a)^p + (y - b)^p, p > 2: a and b from the coefficients of x^(p-1) and
    // y^(p-1), the form confirmed exactly. (p = 2, points, keeps the interval route.)
    {
        const int p = q.deg[0];
        if (p > 2 && q.deg[1] == p && q.at(p, 0) == Rational(1) && q.at(0, p) == Rational(1)) {
            const Rational a = Rational(0) - q.at(p - 1, 0) / Rational(p),
                           b = Rational(0) - q.at(0, p - 1) / Rational(p);
            const Polynomial x = Polynomial::variable(2, 0), y = Polynomial::variable(2, 1);
            if ((x - Polynomial(2, a)).pow(unsigned(p)) + (y - Polynomial(2, b)).pow(unsigned(p)) ==
                *f_) {
                lp_ = p;
                lp_a_ = {a.to_double_down(), a.to_double_up()};
                lp_b_ = {b.to_double_down(), b.to_double_up()};
            }
        }
    }
    // The partial derivatives' coefficients, exactly ((i + 1) c_{i+1,j} is a product of a
    // small integer and a rational), then enclosed.
    for (int axis = 0; axis < 2; ++axis) {
        std::array<int, max_vars> deg = q.deg;
        deg[std::size_t(axis)] = std::max(0, deg[std::size_t(axis)] - 1);
        Grid<Interval>& d = dpower_[axis];
        d = Grid<Interval>(2, deg);
        for (int j = 0; j <= deg[1]; ++j)
            for (int i = 0; i <= deg[0]; ++i) {
                const int si = axis == 0 ? i + 1 : i, sj = axis == 1 ? j + 1 : j;
                if (si > q.deg[0] || sj > q.deg[1] || q.at(si, sj).sign() == 0)
                    continue; // {0, 0} already
                const Rational c = q.at(si, sj) * Rational(axis == 0 ? si : sj);
                d.at(i, j) = {c.to_double_down(), c.to_double_up()};
            }
    }
}

BoxEnclosure PolynomialField::enclose(const Box& box) const {
    auto bounds = [](const Patch& p) { return Interval{min_bound(p), max_bound(p)}; };
    const std::array<double, 2> m = box_centre(box);
    if (lp_ > 2) { // d/dx = p (x - a)^(p - 1): the hull of its Bernstein coefficients
        std::array<Interval, 2> g;
        UpwardRounding guard;
        for (int axis = 0; axis < 2; ++axis) {
            std::array<Interval, max_degree + 1> c;
            power_coefficients(lp_ - 1, axis == 0 ? lp_a_ : lp_b_, box.lo[std::size_t(axis)],
                               box.hi[std::size_t(axis)], c.data());
            Interval h = c[0];
            for (int i = 1; i < lp_; ++i)
                h = ihull(h, c[std::size_t(i)]);
            g[std::size_t(axis)] = imul_si(h, lp_);
        }
        return {bounds(on_box(box)), g, value(m[0], m[1])};
    }
    return {bounds(on_box(box)),
            {bounds(from_power(dpower_[0], box)), bounds(from_power(dpower_[1], box))},
            value(m[0], m[1])};
}

Patch PolynomialField::on_box(const Box& box) const {
    if (lp_ > 2) {
        Patch out;
        on_box_into(box, out);
        return out;
    }
    // Interval arithmetic through the Taylor shift loses digits that grow with the degree and
    // the box (an l_8 field on [-2, 2]^2: rad 1.6e-9 against values of 1e-7 near its site,
    // enough to stop every certificate there). Above degree 2 the conversion is exact, then
    // rounded once (rad 1e-13); quadratic fields keep the cheaper interval route.
    if (std::max(power_.deg[0], power_.deg[1]) > 2)
        return from_power(*f_, box);
    return from_power(power_, box);
}

void PolynomialField::on_box_into(const Box& box, Patch& out) const {
    if (lp_ <= 2) {
        out = on_box(box);
        return;
    }
    // Closed form: coefficient (i, j) is X_i + Y_j, X and Y those of (x - a)^p, (y - b)^p.
    std::array<Interval, max_degree + 1> X, Y;
    UpwardRounding guard;
    power_coefficients(lp_, lp_a_, box.lo[0], box.hi[0], X.data());
    power_coefficients(lp_, lp_b_, box.lo[1], box.hi[1], Y.data());
    out.reshape(2, {lp_, lp_, 0}); // keeps the storage when the shape is the same
    double rad = 0;
    for (int j = 0; j <= lp_; ++j)
        for (int i = 0; i <= lp_; ++i) {
            const Interval v = iadd(X[std::size_t(i)], Y[std::size_t(j)]);
            if (!std::isfinite(v.lo) || !std::isfinite(v.hi))
                throw std::overflow_error("l_p patch overflowed the double range");
            const double m = 0.5 * v.lo + 0.5 * v.hi;
            out.at(i, j) = m;
            rad = std::max(rad, std::max(v.hi - m, m - v.lo));
        }
    out.rad = std::max(rad, least_rad);
}

Patch PolynomialField::on_segment(int fixed_axis, double c, double lo, double hi) const {
    if (lp_ > 2) { // (c - a)^p + (t - b)^p for x = c (fixed_axis 0), in closed form
        std::array<Interval, max_degree + 1> T;
        UpwardRounding guard;
        const Interval C = power_of_difference(lp_, c, fixed_axis == 0 ? lp_a_ : lp_b_);
        power_coefficients(lp_, fixed_axis == 0 ? lp_b_ : lp_a_, lo, hi, T.data());
        for (int i = 0; i <= lp_; ++i)
            T[std::size_t(i)] = iadd(C, T[std::size_t(i)]);
        Patch out(1, {lp_, 0, 0});
        set_from_intervals(out, T.data());
        return out;
    }
    // g(t) = f(c, t) or f(t, c): Horner in the fixed variable, in interval arithmetic.
    return from_power_on_line(power_, fixed_axis, c, lo, hi);
}

Interval PolynomialField::value(double x, double y) const {
    UpwardRounding guard;
    if (lp_ > 2)
        return iadd(power_of_difference(lp_, x, lp_a_), power_of_difference(lp_, y, lp_b_));
    const Interval X = Interval::point(x), Y = Interval::point(y);
    Interval acc{0, 0};
    for (int j = power_.deg[1]; j >= 0; --j) {
        Interval row{0, 0};
        for (int i = power_.deg[0]; i >= 0; --i)
            row = iadd(imul(row, X), power_.at(i, j));
        acc = iadd(imul(acc, Y), row);
    }
    return acc;
}

namespace {

// make_fields on sites given by pointers (see field.hpp); `borrow`: the fields read the
// sites' polynomials (only where nothing is subtracted).
FieldSet build_fields(const std::vector<const Site*>& sites,
                      const std::vector<std::pair<int, int>>& duplicates, bool subtract_common,
                      bool borrow) {
    FieldSet out;
    std::vector<bool> dup(sites.size(), false);
    for (const auto& d : duplicates)
        dup[std::size_t(d.first)] = true;
    for (std::size_t i = 0; i < sites.size(); ++i)
        if (!dup[i])
            out.participants.push_back(int(i));
    const bool implicit_sites =
        std::any_of(sites.begin(), sites.end(), [](const Site* s) { return is_implicit(s->type); });

    // The shared part: the terms of total degree >= 2 of the first participant, if every
    // participant has exactly those terms (f_i - f_0 of total degree <= 1).
    Polynomial common(2);
    if (subtract_common && !out.participants.empty() && !implicit_sites) {
        const Polynomial& f0 = sites[std::size_t(out.participants[0])]->field;
        const Grid<Rational> d0 = f0.dense();
        for (int j = 0; j <= d0.deg[1]; ++j)
            for (int i = 0; i <= d0.deg[0]; ++i)
                if (i + j >= 2 && d0.at(i, j).sign() != 0) {
                    Polynomial term(2, d0.at(i, j));
                    term = term * Polynomial::variable(2, 0).pow(unsigned(i)) *
                           Polynomial::variable(2, 1).pow(unsigned(j));
                    common = common + term;
                }
        bool shared = !common.is_zero();
        for (std::size_t k = 1; shared && k < out.participants.size(); ++k) {
            const Polynomial diff = sites[std::size_t(out.participants[k])]->field - f0;
            const Grid<Rational> dd = diff.dense();
            for (int j = 0; shared && j <= dd.deg[1]; ++j)
                for (int i = 0; shared && i <= dd.deg[0]; ++i)
                    if (i + j >= 2 && dd.at(i, j).sign() != 0)
                        shared = false;
        }
        out.subtracted_common = shared;
        if (!shared)
            common = Polynomial(2);
    }
    out.fields.reserve(sites.size());
    // Linear families: fields with the same terms of degree >= 2, numbered in order of first
    // appearance.
    std::unordered_map<std::string, int> families;
    std::string key;
    for (const Site* s : sites) {
        if (is_implicit(s->type)) {
            out.fields.push_back(std::make_unique<ImplicitField>(*s));
            continue;
        }
        std::unique_ptr<PolynomialField> f;
        if (out.subtracted_common)
            f = std::make_unique<PolynomialField>(s->field - common, key);
        else if (borrow)
            f = std::make_unique<PolynomialField>(&s->field, key);
        else
            f = std::make_unique<PolynomialField>(Polynomial(s->field), key);
        AffinePart ap = f->affine();
        auto family = families.find(key); // (emplace would build a node every time)
        if (family == families.end())
            family = families.emplace(key, int(families.size())).first;
        ap.family = family->second;
        f->set_affine(ap);
        out.fields.push_back(std::move(f));
    }
    return out;
}

} // namespace

FieldSet make_fields(const Scene& scene, bool subtract_common) {
    std::vector<const Site*> sites(scene.sites.size());
    for (std::size_t i = 0; i < sites.size(); ++i)
        sites[i] = &scene.sites[i];
    return build_fields(sites, scene.duplicates, subtract_common, false);
}

FieldSet make_fields_borrowing(const std::vector<const Site*>& sites,
                               const std::vector<std::pair<int, int>>& duplicates) {
    return build_fields(sites, duplicates, false, true);
}

} // namespace algvor

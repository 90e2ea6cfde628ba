#include "src/fields/field.hpp"

#include "src/fields/implicit.hpp"

#include "algebra/numeric/rounding.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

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

} // namespace

std::string linear_family_key(const Grid<Rational>& q) {
    std::string key;
    for (int j = 0; j <= q.deg[1]; ++j)
        for (int i = 0; i <= q.deg[0]; ++i)
            if (i + j >= 2 && q.at(i, j).sign() != 0)
                key += std::to_string(i) + "," + std::to_string(j) + ":" + q.at(i, j).str() + ";";
    return key;
}

PolynomialField::PolynomialField(Polynomial f) : f_(std::move(f)) {
    if (f_.nvars() != 2)
        throw std::invalid_argument("PolynomialField: a polynomial in x, y is needed");
    init(f_.dense(), nullptr); // once: each conversion from FLINT costs
}

PolynomialField::PolynomialField(Polynomial f, std::string& family_key) : f_(std::move(f)) {
    if (f_.nvars() != 2)
        throw std::invalid_argument("PolynomialField: a polynomial in x, y is needed");
    init(f_.dense(), &family_key);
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
                f_) {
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
        return from_power(f_, box);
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

FieldSet make_fields(const Scene& scene, bool subtract_common) {
    FieldSet out;
    std::vector<bool> dup(scene.sites.size(), false);
    for (const auto& d : scene.duplicates)
        dup[std::size_t(d.first)] = true;
    for (std::size_t i = 0; i < scene.sites.size(); ++i)
        if (!dup[i])
            out.participants.push_back(int(i));

    // The shared part: the terms of total degree >= 2 of the first participant, if every
    // participant has exactly those terms (f_i - f_0 of total degree <= 1).
    Polynomial common(2);
    if (subtract_common && !out.participants.empty() && !has_implicit_sites(scene)) {
        const Polynomial& f0 = scene.sites[std::size_t(out.participants[0])].field;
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
            const Polynomial diff = scene.sites[std::size_t(out.participants[k])].field - f0;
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
    out.fields.reserve(scene.sites.size());
    // Linear families: fields with the same terms of degree >= 2, numbered in order of first
    // appearance.
    std::map<std::string, int> families;
    std::string key;
    for (const Site& s : scene.sites) {
        if (is_implicit(s.type)) {
            out.fields.push_back(std::make_unique<ImplicitField>(s));
            continue;
        }
        auto f = std::make_unique<PolynomialField>(
            out.subtracted_common ? s.field - common : s.field, key);
        AffinePart ap = f->affine();
        ap.family = families.emplace(key, int(families.size())).first->second;
        f->set_affine(ap);
        out.fields.push_back(std::move(f));
    }
    return out;
}

} // namespace algvor

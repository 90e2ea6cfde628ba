#include "src/fields/field.hpp"

#include "src/fields/implicit.hpp"

#include "algebra/numeric/rounding.hpp"

#include <algorithm>

namespace algvor {

namespace {

Grid<Interval> enclose_coefficients(const Polynomial& f) {
    const Grid<Rational> q = f.dense();
    Grid<Interval> g(2, q.deg);
    for (std::size_t k = 0; k < q.c.size(); ++k)
        g.c[k] = {q.c[k].to_double_down(), q.c[k].to_double_up()};
    return g;
}

} // namespace

PolynomialField::PolynomialField(Polynomial f) : f_(std::move(f)) {
    if (f_.nvars() != 2)
        throw std::invalid_argument("PolynomialField: a polynomial in x, y is needed");
    power_ = enclose_coefficients(f_);
    // The partial derivatives' coefficients, exactly ((i + 1) c_{i+1,j} is a product of a
    // small integer and a rational), then enclosed.
    const Grid<Rational> q = f_.dense();
    for (int axis = 0; axis < 2; ++axis) {
        std::array<int, max_vars> deg = q.deg;
        deg[std::size_t(axis)] = std::max(0, deg[std::size_t(axis)] - 1);
        Grid<Interval>& d = dpower_[axis];
        d = Grid<Interval>(2, deg);
        for (int j = 0; j <= deg[1]; ++j)
            for (int i = 0; i <= deg[0]; ++i) {
                const int si = axis == 0 ? i + 1 : i, sj = axis == 1 ? j + 1 : j;
                if (si > q.deg[0] || sj > q.deg[1])
                    continue;
                const Rational c = q.at(si, sj) * Rational(axis == 0 ? si : sj);
                d.at(i, j) = {c.to_double_down(), c.to_double_up()};
            }
    }
}

BoxEnclosure PolynomialField::enclose(const Box& box) const {
    auto bounds = [](const Patch& p) { return Interval{min_bound(p), max_bound(p)}; };
    const std::array<double, 2> m = box_centre(box);
    return {bounds(on_box(box)),
            {bounds(from_power(dpower_[0], box)), bounds(from_power(dpower_[1], box))},
            value(m[0], m[1])};
}

Patch PolynomialField::on_box(const Box& box) const {
    // Interval arithmetic through the Taylor shift loses digits that grow with the degree and
    // the box (an l_8 field on [-2, 2]^2: rad 1.6e-9 against values of 1e-7 near its site,
    // enough to stop every certificate there). Above degree 2 the conversion is exact, then
    // rounded once (rad 1e-13); quadratic fields keep the cheaper interval route.
    if (std::max(power_.deg[0], power_.deg[1]) > 2)
        return from_power(f_, box);
    return from_power(power_, box);
}

Patch PolynomialField::on_segment(int fixed_axis, double c, double lo, double hi) const {
    // g(t) = f(c, t) or f(t, c): Horner in the fixed variable, in interval arithmetic.
    return from_power_on_line(power_, fixed_axis, c, lo, hi);
}

Interval PolynomialField::value(double x, double y) const {
    UpwardRounding guard;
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
    for (const Site& s : scene.sites) {
        if (is_implicit(s.type)) {
            out.fields.push_back(std::make_unique<ImplicitField>(s));
            continue;
        }
        out.fields.push_back(
            std::make_unique<PolynomialField>(out.subtracted_common ? s.field - common : s.field));
    }
    return out;
}

} // namespace algvor

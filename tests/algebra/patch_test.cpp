// Double Bernstein patches (algebra/bernstein/patch.hpp): every operation must return a
// patch whose c[k] +- rad encloses the exact Bernstein coefficients of the exact result over
// the box concerned. The oracle is exact (oracle.hpp: RationalArith kernels over Rational
// box corners, checked in kernel_test.cpp); containment is decided in fmpq.
#include "oracle.hpp"

#include "algebra/bernstein/patch.hpp"
#include "algebra/numeric/rounding.hpp"

#include <catch2/catch.hpp>

#include <cfenv>
#include <limits>
#include <stdexcept>

using namespace algvor;
using namespace algvor::test;

namespace {

constexpr int cases = 300;

/// A random double t in (0, 1): 53 random bits (so 1 - t is often inexact), a dyadic, tiny,
/// or close to 1.
double random_split_parameter(Rng& rng) {
    switch (uniform_int(rng, 0, 4)) {
    case 0:
        return std::ldexp(double(2 * uniform_int(rng, 0, 31) + 1), -6);
    case 1:
        return std::ldexp(uniform_real(rng, 1, 2), -int(uniform_int(rng, 10, 40)));
    case 2:
        return 1.0 - std::ldexp(uniform_real(rng, 1, 2), -int(uniform_int(rng, 10, 40)));
    default: {
        double t = uniform01(rng);
        return t > 0 ? t : 0.5;
    }
    }
}

/// A random coordinate of the box as a caller would have it: an end, or
/// lo + t (hi - lo) rounded and kept inside [lo, hi].
double random_coordinate(Rng& rng, double lo, double hi) {
    const long kind = uniform_int(rng, 0, 9);
    if (kind == 0)
        return lo;
    if (kind == 1)
        return hi;
    const double x = lo + uniform01(rng) * (hi - lo);
    return std::min(hi, std::max(lo, x));
}

bool interval_contains(const Interval& v, const Rational& x) {
    return std::isfinite(v.lo) && std::isfinite(v.hi) && Rational::from_double(v.lo) <= x &&
           x <= Rational::from_double(v.hi);
}

std::string deg_str(const std::array<int, max_vars>& d, int n) {
    std::string s;
    for (int a = 0; a < n; ++a)
        s.append(a ? " " : "").append(std::to_string(d[std::size_t(a)]));
    return s;
}

} // namespace

TEST_CASE("from_power of a monomial grid of doubles encloses the exact coefficients",
          "[patch][from_power]") {
    Rng rng = make_rng(0x5a01);
    RandomPolyOptions opt;
    opt.doubles_only = true;
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng, opt);
        const Grid<double> grid = to_double_grid(power);
        const Box box = random_box(rng, power.nvars);
        const Patch p = from_power(grid, box);
        std::string msg = enclosure_failure(exact_bernstein(power, ExactBox(box)), p);
        if (!msg.empty())
            msg += describe(power, box, i) + "\n" + fmt(p);
        CHECK(msg == "");
    }
}

TEST_CASE("from_power of a Polynomial encloses the exact coefficients, at any min_deg",
          "[patch][from_power]") {
    Rng rng = make_rng(0x5a02);
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Polynomial poly = polynomial_from_dense(power);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        // The shape of the generated grid (its leading coefficients may be zero).
        Patch p = from_power(poly, box, power.deg);
        std::string msg = enclosure_failure(exact_bernstein(power, eb), p);
        // The polynomial's own degrees.
        if (msg.empty()) {
            p = from_power(poly, box);
            msg = enclosure_failure(exact_bernstein(poly.dense(), eb), p);
            for (int a = 0; a < poly.nvars() && msg.empty(); ++a)
                if (p.deg[std::size_t(a)] != poly.degree(a))
                    msg = "degree differs from the polynomial's";
        }
        // Higher degrees: the exact coefficients of the elevated form.
        if (msg.empty()) {
            auto deg = power.deg;
            for (int a = 0; a < power.nvars; ++a)
                deg[std::size_t(a)] += int(uniform_int(rng, 0, 4));
            p = from_power(poly, box, deg);
            msg = enclosure_failure(exact_bernstein(pad(power, deg), eb), p);
            if (!msg.empty())
                msg += "\nmin_deg " + deg_str(deg, power.nvars);
        }
        if (!msg.empty())
            msg += describe(power, box, i) + "\n" + fmt(p);
        CHECK(msg == "");
    }
}

TEST_CASE("from_power of interval coefficients encloses the conversion of every member",
          "[patch][from_power]") {
    Rng rng = make_rng(0x5a0b);
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        // Intervals around the exact coefficients, some of them a few ulps wide.
        Grid<Interval> g(power.nvars, power.deg);
        for (std::size_t k = 0; k < g.c.size(); ++k) {
            double lo = power.c[k].to_double_down(), hi = power.c[k].to_double_up();
            for (long j = uniform_int(rng, 0, 3); j > 0; --j)
                lo = std::nextafter(lo, -INFINITY);
            for (long j = uniform_int(rng, 0, 3); j > 0; --j)
                hi = std::nextafter(hi, INFINITY);
            g.c[k] = {lo, hi};
        }
        const Patch p = from_power(g, box);
        // The members checked: the exact coefficients, and a random choice of interval ends
        // (a vertex of the coefficient box, where the conversion is extreme).
        Grid<Rational> vertex = power;
        for (std::size_t k = 0; k < g.c.size(); ++k)
            vertex.c[k] = Rational::from_double(coin(rng, 50) ? g.c[k].lo : g.c[k].hi);
        const ExactBox eb(box);
        std::string msg = enclosure_failure(exact_bernstein(power, eb), p);
        if (msg.empty()) {
            msg = enclosure_failure(exact_bernstein(vertex, eb), p);
            if (!msg.empty())
                msg += "\n(a vertex of the coefficient intervals: " + fmt(vertex) + ")";
        }
        if (!msg.empty())
            msg += describe(power, box, i) + "\n" + fmt(p);
        CHECK(msg == "");
    }
}

TEST_CASE("split at the midpoint and at a double t encloses the exact sub-box coefficients",
          "[patch][split]") {
    Rng rng = make_rng(0x5a03);
    Patch lo, hi; // reused across cases of different shapes
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        const Patch p = from_power(polynomial_from_dense(power), box, power.deg);
        const int axis = int(uniform_int(rng, 0, power.nvars - 1));
        const Rational half(1, 2);

        split(p, axis, lo, hi);
        std::string msg = enclosure_failure(exact_bernstein(power, eb.part(axis, 0, half)), lo);
        if (msg.empty())
            msg = enclosure_failure(exact_bernstein(power, eb.part(axis, half, 1)), hi);
        if (!msg.empty())
            msg += "\nmidpoint split, axis " + std::to_string(axis);

        const double t = random_split_parameter(rng);
        if (msg.empty()) {
            const Rational tq = Rational::from_double(t);
            split(p, axis, t, lo, hi);
            msg = enclosure_failure(exact_bernstein(power, eb.part(axis, 0, tq)), lo);
            if (msg.empty())
                msg = enclosure_failure(exact_bernstein(power, eb.part(axis, tq, 1)), hi);
            if (!msg.empty())
                msg += "\nsplit at t = " + fmt(t) + ", axis " + std::to_string(axis);
        }
        if (!msg.empty())
            msg += describe(power, box, i) + "\n" + fmt(p);
        CHECK(msg == "");
    }
}

TEST_CASE("chains of splits keep enclosing the exact sub-box coefficients", "[patch][split]") {
    // The subdivision's use: many splits in a row, the radius carried along. The exact side
    // follows with RationalArith splits (equal to conversion on the sub-box: kernel_test).
    Rng rng = make_rng(0x5a04);
    for (int i = 0; i < cases / 3; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        Patch p = from_power(polynomial_from_dense(power), box, power.deg);
        Grid<Rational> exact = exact_bernstein(power, ExactBox(box));
        std::string msg, path;
        const int depth = int(uniform_int(rng, 1, 12));
        for (int k = 0; k < depth && msg.empty(); ++k) {
            const int axis = int(uniform_int(rng, 0, power.nvars - 1));
            const bool keep_hi = coin(rng, 50);
            Patch lo, hi;
            Grid<Rational> elo, ehi;
            if (coin(rng, 50)) {
                split(p, axis, lo, hi);
                kernel::split(RationalArith{}, exact, axis, nullptr, nullptr, elo, ehi);
                path += " mid";
            } else {
                const double t = random_split_parameter(rng);
                const Rational tq = Rational::from_double(t), sq = Rational(1) - tq;
                split(p, axis, t, lo, hi);
                kernel::split(RationalArith{}, exact, axis, &sq, &tq, elo, ehi);
                path += " t=" + fmt(t);
            }
            path += "/axis " + std::to_string(axis) + (keep_hi ? "/hi" : "/lo") + ";";
            p = keep_hi ? hi : lo;
            exact = keep_hi ? ehi : elo;
            msg = enclosure_failure(exact, p);
        }
        if (!msg.empty())
            msg += "\nsplits:" + path + describe(power, box, i) + "\n" + fmt(p);
        CHECK(msg == "");
    }
}

TEST_CASE("bounds, evaluate and evaluate_unit enclose exact values; sign is never wrong",
          "[patch][bounds][evaluate]") {
    Rng rng = make_rng(0x5a05);
    int decided = 0;
    for (int i = 0; i < cases; ++i) {
        Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        // A third of the cases are shifted to one certain sign: adding C to the constant
        // term adds C to every Bernstein coefficient.
        const long shift = uniform_int(rng, -1, 1);
        if (shift != 0) {
            const Grid<Rational> b = exact_bernstein(power, eb);
            Rational m;
            for (const auto& v : b.c) {
                const Rational av = v.sign() < 0 ? Rational(0) - v : v;
                if (m < av)
                    m = av;
            }
            power.c[0] = power.c[0] + Rational(shift) * (Rational(2) * m + Rational(1));
        }
        const Polynomial poly = polynomial_from_dense(power);
        const Grid<Rational> exact = exact_bernstein(power, eb);
        const Patch p = from_power(poly, box, power.deg);
        const double lower = min_bound(p), upper = max_bound(p);
        const Sign s = sign(p);
        std::string msg;
        auto fail = [&](const std::string& what) {
            if (msg.empty())
                msg = what;
        };
        if (!(std::isfinite(lower) && std::isfinite(upper) && lower <= upper))
            fail("bounds " + fmt(lower) + ", " + fmt(upper));
        // The exact values seen, to judge sign().
        std::vector<Rational> values;
        auto check_bounds = [&](const Rational& v, const std::string& where) {
            values.push_back(v);
            if (!(Rational::from_double(lower) <= v && v <= Rational::from_double(upper)))
                fail("value " + v.str() + " at " + where + " outside [min_bound, max_bound] = [" +
                     fmt(lower) + ", " + fmt(upper) + "]");
        };
        for (int j = 0; j < 6 && msg.empty(); ++j) {
            // A rational point of the box.
            std::array<Rational, max_vars> t;
            std::string where = "t =";
            for (int a = 0; a < power.nvars; ++a) {
                t[std::size_t(a)] = random_unit_rational(rng);
                where.append(" ").append(t[std::size_t(a)].str());
            }
            const auto xq = eb.point(t);
            check_bounds(poly.evaluate(xq.data()), where);

            // evaluate() at a double point of the box.
            double x[max_vars];
            std::array<Rational, max_vars> xr;
            where = "x =";
            for (std::size_t a = 0; a < std::size_t(power.nvars); ++a) {
                x[a] = random_coordinate(rng, box.lo[a], box.hi[a]);
                xr[a] = Rational::from_double(x[a]);
                where.append(" ").append(fmt(x[a]));
            }
            const Rational vx = poly.evaluate(xr.data());
            check_bounds(vx, where);
            const Interval ev = evaluate(p, box, x);
            if (!interval_contains(ev, vx))
                fail("evaluate [" + fmt(ev.lo) + ", " + fmt(ev.hi) + "] misses " + vx.str() +
                     " at " + where);

            // evaluate_unit() at double unit parameters.
            double u[max_vars];
            std::array<Rational, max_vars> uq;
            where = "u =";
            for (std::size_t a = 0; a < std::size_t(power.nvars); ++a) {
                u[a] = random_unit_double(rng);
                uq[a] = Rational::from_double(u[a]);
                where.append(" ").append(fmt(u[a]));
            }
            const auto xu = eb.point(uq);
            const Rational vu = poly.evaluate(xu.data());
            check_bounds(vu, where);
            const Interval eu = evaluate_unit(p, u);
            if (!interval_contains(eu, vu))
                fail("evaluate_unit [" + fmt(eu.lo) + ", " + fmt(eu.hi) + "] misses " + vu.str() +
                     " at " + where);
        }
        // sign(): certain answers must hold for every sampled value and, through the
        // enclosure, for every exact Bernstein coefficient.
        auto all = [&](auto pred) {
            for (const auto& v : values)
                if (!pred(v.sign()))
                    return false;
            for (const auto& v : exact.c)
                if (!pred(v.sign()))
                    return false;
            return true;
        };
        if (s == Sign::positive && !all([](int g) { return g > 0; }))
            fail("sign positive is wrong");
        if (s == Sign::negative && !all([](int g) { return g < 0; }))
            fail("sign negative is wrong");
        if (s == Sign::zero && !all([](int g) { return g == 0; }))
            fail("sign zero is wrong");
        // And sign() is not vacuous: a shifted polynomial has every exact coefficient at
        // least max|b| + 1 away from zero, far beyond any sane radius.
        if (shift > 0 && s != Sign::positive)
            fail(std::string("shifted up, sign ") + to_string(s));
        if (shift < 0 && s != Sign::negative)
            fail(std::string("shifted down, sign ") + to_string(s));
        if (s != Sign::unknown)
            ++decided;
        if (!msg.empty())
            msg += describe(power, box, i) + "\n" + fmt(p);
        CHECK(msg == "");
    }
    CHECK(decided >= cases / 3);
}

TEST_CASE("evaluate_range encloses the exact values over a parameter sub-box",
          "[patch][evaluate]") {
    Rng rng = make_rng(0x5a0c);
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        const Polynomial poly = polynomial_from_dense(power);
        const Patch p = from_power(poly, box, power.deg);
        Interval t[max_vars];
        for (int a = 0; a < power.nvars; ++a) {
            double u0 = random_unit_double(rng), u1 = coin(rng, 20) ? u0 : random_unit_double(rng);
            if (u1 < u0)
                std::swap(u0, u1);
            t[a] = {u0, u1};
        }
        const Interval range = evaluate_range(p, t);
        std::string msg;
        for (int j = 0; j < 8 && msg.empty(); ++j) {
            // A rational point of the parameter box t (the corners now and then).
            std::array<Rational, max_vars> tq;
            for (std::size_t a = 0; a < std::size_t(power.nvars); ++a) {
                const Rational lo = Rational::from_double(t[a].lo),
                               hi = Rational::from_double(t[a].hi);
                const Rational s =
                    j == 0 ? Rational(0) : (j == 1 ? Rational(1) : random_unit_rational(rng));
                tq[a] = lo + s * (hi - lo);
            }
            const auto x = eb.point(tq);
            const Rational v = poly.evaluate(x.data());
            if (!interval_contains(range, v))
                msg = "range [" + fmt(range.lo) + ", " + fmt(range.hi) + "] misses " + v.str();
        }
        if (!msg.empty()) {
            msg += "\nparameter box";
            for (int a = 0; a < power.nvars; ++a)
                msg += " [" + fmt(t[a].lo) + ", " + fmt(t[a].hi) + "]";
            msg += describe(power, box, i);
        }
        CHECK(msg == "");
    }
    const Patch p = from_power(Polynomial::parse("x^2 - y", 2), Box{2, {0, 0, 0}, {1, 1, 0}});
    const Interval bad[2] = {{0.5, 0.25}, {0, 1}};
    CHECK_THROWS_AS(evaluate_range(p, bad), std::invalid_argument);
    const Interval outside[2] = {{0, 1}, {-0.5, 0.5}};
    CHECK_THROWS_AS(evaluate_range(p, outside), std::invalid_argument);
}

namespace {
// What is wrong with claiming sign s for a polynomial of these exact Bernstein coefficients
// (positive, negative or zero: every coefficient so), or "" (unknown claims nothing).
std::string wrong_sign_claim(Sign s, const Grid<Rational>& exact) {
    auto all = [&](auto pred) {
        for (const auto& v : exact.c)
            if (!pred(v.sign()))
                return false;
        return true;
    };
    if (s == Sign::positive && !all([](int g) { return g > 0; }))
        return "positive is wrong";
    if (s == Sign::negative && !all([](int g) { return g < 0; }))
        return "negative is wrong";
    if (s == Sign::zero && !all([](int g) { return g == 0; }))
        return "zero is wrong";
    return "";
}
} // namespace

TEST_CASE("sign_of_difference is never wrong and decides clear differences", "[patch][bounds]") {
    Rng rng = make_rng(0x5a0d);
    int decided = 0;
    for (int i = 0; i < cases; ++i) {
        RandomPolyOptions opt;
        opt.min_vars = opt.max_vars = int(uniform_int(rng, 1, 3));
        const Grid<Rational> pa = random_power(rng, opt);
        const Box box = random_box(rng, pa.nvars);
        const ExactBox eb(box);
        // b: a - C (a clear difference C of either sign), a itself, a + a small random
        // perturbation, or an unrelated polynomial (then often of other degrees).
        Grid<Rational> pb = pa;
        const long kind = uniform_int(rng, 0, 3);
        long expect = 0; // the sign that must be found, when not 0
        if (kind == 0) {
            Rational m;
            for (const auto& v : exact_bernstein(pa, eb).c) {
                const Rational av = v.sign() < 0 ? Rational(0) - v : v;
                if (m < av)
                    m = av;
            }
            expect = coin(rng, 50) ? 1 : -1;
            pb.c[0] = pb.c[0] - Rational(expect) * (Rational(2) * m + Rational(1));
        } else if (kind == 2) {
            for (auto& c : pb.c)
                c = c + Rational::from_double(std::ldexp(random_scaled_double(rng), -40));
        } else if (kind == 3) {
            pb = random_power(rng, opt);
        }
        const Patch a = from_power(polynomial_from_dense(pa), box, pa.deg);
        const Patch b = from_power(polynomial_from_dense(pb), box, pb.deg);
        const Sign s = sign_of_difference(a, b);
        // The exact difference's Bernstein coefficients at the common degrees.
        std::array<int, max_vars> deg{0, 0, 0};
        for (std::size_t k = 0; k < std::size_t(pa.nvars); ++k)
            deg[k] = std::max(pa.deg[k], pb.deg[k]);
        Grid<Rational> diff = pad(pa, deg);
        const Grid<Rational> pbd = pad(pb, deg);
        for (std::size_t k = 0; k < diff.c.size(); ++k)
            diff.c[k] = diff.c[k] - pbd.c[k];
        const Grid<Rational> exact = exact_bernstein(diff, eb);
        std::string msg = wrong_sign_claim(s, exact);
        if (expect > 0 && s != Sign::positive)
            msg = std::string("a - b >= max|b| + 1, but ") + to_string(s);
        if (expect < 0 && s != Sign::negative)
            msg = std::string("a - b <= -max|b| - 1, but ") + to_string(s);
        if (s != Sign::unknown)
            ++decided;
        if (!msg.empty())
            msg += describe(pa, box, i) + "\nsecond polynomial " + polynomial_from_dense(pb).str();
        CHECK(msg == "");
    }
    CHECK(decided >= cases / 4);
}

TEST_CASE("sign_of_affine_difference: never wrong, decides whenever sign_of_difference does",
          "[patch][bounds]") {
    // b = a + an affine function L (what two fields of one linear family are): L clear of 0
    // on the box, small, zero, or crossing it; the patches of a and b at their own degrees.
    Rng rng = make_rng(0xaff1);
    int decided = 0, more = 0;
    for (int i = 0; i < cases; ++i) {
        RandomPolyOptions opt;
        opt.min_vars = opt.max_vars = 2;
        Grid<Rational> pa = random_power(rng, opt);
        pa = pad(pa, {std::max(pa.deg[0], 1), std::max(pa.deg[1], 1), 0});
        const Box box = random_box(rng, 2);
        const ExactBox eb(box);
        Grid<Rational> pb = pa;
        const long kind = uniform_int(rng, 0, 3);
        if (kind != 2) {
            const int scale = kind == 0 ? 0 : kind == 1 ? -45 : -10;
            for (auto [x, y] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{0, 1}})
                pb.at(x, y) = pb.at(x, y) +
                              Rational::from_double(std::ldexp(random_scaled_double(rng, -3, 3), scale));
        }
        std::array<int, max_vars> db = pb.deg;
        if (coin(rng, 30))
            db[0] = std::min(db[0] + 1, 8); // b at higher degrees than a
        const Patch a = from_power(polynomial_from_dense(pa), box, pa.deg);
        const Patch b = from_power(polynomial_from_dense(pb), box, db);
        const Sign s = sign_of_affine_difference(a, b);
        const Sign t = sign_of_difference(a, b);
        Grid<Rational> diff = pa;
        for (std::size_t k = 0; k < diff.c.size(); ++k)
            diff.c[k] = diff.c[k] - pb.c[k];
        const Grid<Rational> exact = exact_bernstein(diff, eb);
        std::string msg = wrong_sign_claim(s, exact);
        if (t != Sign::unknown && s != t)
            msg = std::string("sign_of_difference decides ") + to_string(t) + ", affine " +
                  to_string(s);
        decided += s != Sign::unknown;
        more += s != Sign::unknown && t == Sign::unknown;
        if (!msg.empty())
            msg += describe(pa, box, i) + "\nsecond polynomial " + polynomial_from_dense(pb).str();
        CHECK(msg == "");
    }
    CHECK(decided >= cases / 4);
    // Patches in one variable: sign_of_difference's answer.
    const Box line{1, {0, 0, 0}, {1, 0, 0}};
    const Patch p = from_power(Polynomial::parse("x^2 + 2", 1), line);
    const Patch q = from_power(Polynomial::parse("x^2", 1), line);
    CHECK(sign_of_affine_difference(p, q) == Sign::positive);
    CHECK(sign_of_affine_difference(q, p) == Sign::negative);
    // Exactly equal corners, no radius: zero; a radius: unknown.
    Patch z(2, {1, 1, 0}), w(2, {2, 2, 0});
    for (double& c : z.c)
        c = 1.5;
    for (double& c : w.c)
        c = 1.5;
    CHECK(sign_of_affine_difference(z, w) == Sign::zero);
    w.rad = 0x1p-1074;
    CHECK(sign_of_affine_difference(z, w) == Sign::unknown);
    // Not finite: unknown.
    z.c[0] = INFINITY;
    w.c[0] = INFINITY;
    w.rad = 0;
    CHECK(sign_of_affine_difference(z, w) == Sign::unknown);
}

TEST_CASE("sign of exact constants and of the zero patch", "[patch][bounds]") {
    Patch z(2, {2, 1, 0});
    CHECK(sign(z) == Sign::zero);
    CHECK(min_bound(z) == 0);
    CHECK(max_bound(z) == 0);
    z.rad = 0x1p-1074;
    CHECK(sign(z) == Sign::unknown);
    Patch c(1, {0, 0, 0});
    c.c[0] = 0x1p-1074;
    CHECK(sign(c) == Sign::positive);
    c.rad = 0x1p-1074;
    CHECK(sign(c) == Sign::unknown); // c - rad = 0 could be the value
    c.c[0] = -3;
    c.rad = 2.9999999999999996;
    CHECK(sign(c) == Sign::negative);
    c.rad = 3;
    CHECK(sign(c) == Sign::unknown);
}

TEST_CASE("derivative encloses the exact coefficients of the partial derivative",
          "[patch][derivative]") {
    Rng rng = make_rng(0x5a06);
    Patch lo, hi;
    int rounded = 0;
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        const Polynomial poly = polynomial_from_dense(power);
        const Patch p = from_power(poly, box, power.deg);
        const int axis = int(uniform_int(rng, 0, power.nvars - 1));
        const auto a = std::size_t(axis);
        const Polynomial dp = derivative(poly, axis);
        // The contract asks for the box's exact width; box.width(axis) is exact unless
        // hi - lo rounds (arbitrary corners of opposite signs, say): those boxes are skipped.
        const double width = box.width(axis);
        if (!(Rational::from_double(width) == eb.w[a])) {
            ++rounded;
            continue;
        }
        Patch d = derivative(p, axis, width);
        std::string msg = enclosure_failure(exact_bernstein(dp.dense(d.deg), eb), d);
        // The derivative of a half patch, with the half width.
        if (msg.empty()) {
            split(p, axis, lo, hi);
            const bool take_hi = coin(rng, 50);
            const ExactBox half =
                take_hi ? eb.part(axis, Rational(1, 2), 1) : eb.part(axis, 0, Rational(1, 2));
            d = derivative(take_hi ? hi : lo, axis, 0.5 * width);
            msg = enclosure_failure(exact_bernstein(dp.dense(d.deg), half), d);
            if (!msg.empty())
                msg += take_hi ? "\n(upper half)" : "\n(lower half)";
        }
        if (!msg.empty())
            msg += "\naxis " + std::to_string(axis) + describe(power, box, i) + "\n" + fmt(p);
        CHECK(msg == "");
    }
    CHECK(rounded < cases / 4); // most boxes are checked
}

TEST_CASE("restrict_to_side encloses the polynomial with that variable at the bound",
          "[patch][restrict]") {
    Rng rng = make_rng(0x5a07);
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const ExactBox eb(box);
        const Patch p = from_power(polynomial_from_dense(power), box, power.deg);
        const int axis = int(uniform_int(rng, 0, power.nvars - 1));
        const int side = int(uniform_int(rng, 0, 1));
        const Patch r = restrict_to_side(p, axis, side);
        const double bound = side ? box.hi[std::size_t(axis)] : box.lo[std::size_t(axis)];
        const Grid<Rational> want = exact_bernstein(
            restrict_dense(power, axis, Rational::from_double(bound)), eb.without(axis));
        std::string msg = enclosure_failure(want, r);
        if (!msg.empty())
            msg += "\naxis " + std::to_string(axis) + " side " + std::to_string(side) +
                   describe(power, box, i) + "\n" + fmt(p);
        CHECK(msg == "");
    }
}

TEST_CASE("elevate encloses the exact coefficients at the higher degrees", "[patch][elevate]") {
    Rng rng = make_rng(0x5a08);
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        const Box box = random_box(rng, power.nvars);
        const Patch p = from_power(polynomial_from_dense(power), box, power.deg);
        auto deg = power.deg;
        if (power.nvars == 1 && coin(rng, 30)) {
            deg[0] = int(uniform_int(rng, deg[0], max_degree)); // many steps in one variable
        } else {
            for (int a = 0; a < power.nvars; ++a)
                deg[std::size_t(a)] += int(uniform_int(rng, 0, 4));
        }
        const Patch e = elevate(p, deg);
        std::string msg = enclosure_failure(exact_bernstein(pad(power, deg), ExactBox(box)), e);
        if (!msg.empty())
            msg += "\nto degrees " + deg_str(deg, power.nvars) + describe(power, box, i);
        CHECK(msg == "");
    }
}

TEST_CASE("add and sub of patches of different degrees enclose the exact results", "[patch][add]") {
    Rng rng = make_rng(0x5a09);
    for (int i = 0; i < cases; ++i) {
        RandomPolyOptions opt;
        opt.min_vars = opt.max_vars = int(uniform_int(rng, 1, 3));
        const Grid<Rational> pa = random_power(rng, opt), pb = random_power(rng, opt);
        const Box box = random_box(rng, pa.nvars);
        const ExactBox eb(box);
        const Patch a = from_power(polynomial_from_dense(pa), box, pa.deg);
        const Patch b = from_power(polynomial_from_dense(pb), box, pb.deg);
        std::array<int, max_vars> deg{0, 0, 0};
        for (std::size_t k = 0; k < std::size_t(pa.nvars); ++k)
            deg[k] = std::max(pa.deg[k], pb.deg[k]);
        const Grid<Rational> ea = pad(pa, deg), eb_ = pad(pb, deg);
        Grid<Rational> sum = ea, diff = ea;
        for (std::size_t k = 0; k < sum.c.size(); ++k) {
            sum.c[k] = ea.c[k] + eb_.c[k];
            diff.c[k] = ea.c[k] - eb_.c[k];
        }
        std::string msg = enclosure_failure(exact_bernstein(sum, eb), add(a, b));
        if (!msg.empty())
            msg = "add: " + msg;
        if (msg.empty()) {
            msg = enclosure_failure(exact_bernstein(diff, eb), sub(a, b));
            if (!msg.empty())
                msg = "sub: " + msg;
        }
        if (!msg.empty())
            msg += describe(pa, box, i) + "\nsecond polynomial " + polynomial_from_dense(pb).str();
        CHECK(msg == "");
    }
}

namespace {

/// A patch whose exact polynomial sits on the edge of its enclosure: random double
/// coefficients c and radius rad, and exact Bernstein coefficients b_k = c_k + s_k rad with
/// s_k in {-1, 1} (alternating, or random), 0, or a random fraction. Patches made by
/// from_power are far from their worst case (their radius bounds errors they rarely make),
/// which would let a radius that forgets a term pass; these do not.
struct EdgePatch {
    Patch p;
    Grid<Rational> exact; // Bernstein coefficients over the unit box
};

EdgePatch random_edge_patch(Rng& rng, int nvars, int max_deg = 8) {
    std::array<int, max_vars> d{0, 0, 0};
    for (int a = 0; a < nvars; ++a)
        d[std::size_t(a)] = int(uniform_int(rng, 0, max_deg));
    EdgePatch e{Patch(nvars, d), Grid<Rational>(nvars, d)};
    double m = 0;
    for (double& c : e.p.c) {
        c = coin(rng, 10) ? 0.0 : random_scaled_double(rng, -20, 20);
        m = std::max(m, std::fabs(c));
    }
    const long kind = uniform_int(rng, 0, 9);
    e.p.rad = kind == 0 ? 0.0
                        : (m > 0 ? m : 1.0) *
                              std::ldexp(uniform_real(rng, 1, 2), -int(uniform_int(rng, 1, 60)));
    const long pattern = uniform_int(rng, 0, 2);
    const Rational rad = Rational::from_double(e.p.rad);
    for (std::size_t k = 0; k < e.p.c.size(); ++k) {
        Rational s;
        if (pattern == 0)
            s = Rational(k % 2 ? 1 : -1);
        else if (pattern == 1 || coin(rng, 70))
            s = Rational(coin(rng, 50) ? 1 : -1);
        else
            s = Rational(uniform_int(rng, -8, 8), 8);
        e.exact.c[k] = Rational::from_double(e.p.c[k]) + s * rad;
    }
    return e;
}

/// Elevation of an exact grid to degrees deg, axis by axis.
Grid<Rational> exact_elevate(Grid<Rational> g, const std::array<int, max_vars>& deg) {
    for (int a = 0; a < g.nvars; ++a) {
        Grid<Rational> next;
        kernel::elevate(RationalArith{}, g, a, deg[std::size_t(a)], next);
        g = std::move(next);
    }
    return g;
}

Rational exact_value(const Grid<Rational>& b, const double* t) {
    std::array<Rational, max_vars> tq, sq;
    for (std::size_t a = 0; a < std::size_t(b.nvars); ++a) {
        tq[a] = Rational::from_double(t[a]);
        sq[a] = Rational(1) - tq[a];
    }
    return kernel::evaluate(RationalArith{}, b, sq.data(), tq.data());
}

} // namespace

TEST_CASE("operations enclose also when the exact coefficients sit on the enclosure's edge",
          "[patch][edge]") {
    Rng rng = make_rng(0x5a0e);
    Patch lo, hi;
    for (int i = 0; i < cases; ++i) {
        const int nvars = int(uniform_int(rng, 1, 3));
        const EdgePatch e = random_edge_patch(rng, nvars);
        const Patch& p = e.p;
        const int axis = int(uniform_int(rng, 0, nvars - 1));
        std::string msg;
        auto check = [&](const std::string& what, const std::string& m) {
            if (msg.empty() && !m.empty())
                msg = what + ": " + m;
        };
        Grid<Rational> elo, ehi;
        // Splits.
        split(p, axis, lo, hi);
        kernel::split(RationalArith{}, e.exact, axis, nullptr, nullptr, elo, ehi);
        check("split lo", enclosure_failure(elo, lo));
        check("split hi", enclosure_failure(ehi, hi));
        const double t = random_split_parameter(rng);
        const Rational tq = Rational::from_double(t), sq = Rational(1) - tq;
        split(p, axis, t, lo, hi);
        kernel::split(RationalArith{}, e.exact, axis, &sq, &tq, elo, ehi);
        check("split at " + fmt(t) + " lo", enclosure_failure(elo, lo));
        check("split at " + fmt(t) + " hi", enclosure_failure(ehi, hi));
        // Derivative for a box of width w (any positive double is some box's exact width).
        const double w = std::ldexp(uniform_real(rng, 1, 2), int(uniform_int(rng, -20, 20)));
        Grid<Rational> ed;
        kernel::derivative(RationalArith{}, e.exact, axis, ed);
        for (auto& v : ed.c)
            v = v / Rational::from_double(w);
        check("derivative, width " + fmt(w), enclosure_failure(ed, derivative(p, axis, w)));
        // Elevation.
        auto deg = p.deg;
        for (int a = 0; a < nvars; ++a)
            deg[std::size_t(a)] += int(uniform_int(rng, 0, 3));
        check("elevate", enclosure_failure(exact_elevate(e.exact, deg), elevate(p, deg)));
        // Restriction.
        const int side = int(uniform_int(rng, 0, 1));
        check("restrict", enclosure_failure(kernel::restrict_to_side(e.exact, axis, side),
                                            restrict_to_side(p, axis, side)));
        // Sum, difference and the sign of the difference with a second edge patch.
        const EdgePatch f = random_edge_patch(rng, nvars);
        std::array<int, max_vars> common{0, 0, 0};
        for (std::size_t a = 0; a < std::size_t(nvars); ++a)
            common[a] = std::max(p.deg[a], f.p.deg[a]);
        const Grid<Rational> ea = exact_elevate(e.exact, common),
                             eb = exact_elevate(f.exact, common);
        Grid<Rational> esum, ediff;
        kernel::add(RationalArith{}, ea, eb, false, esum);
        kernel::add(RationalArith{}, ea, eb, true, ediff);
        check("add", enclosure_failure(esum, add(p, f.p)));
        check("sub", enclosure_failure(ediff, sub(p, f.p)));
        const Sign sd = sign_of_difference(p, f.p);
        for (const auto& v : ediff.c) {
            if (sd == Sign::positive && v.sign() <= 0)
                check("sign_of_difference", "positive is wrong");
            if (sd == Sign::negative && v.sign() >= 0)
                check("sign_of_difference", "negative is wrong");
            if (sd == Sign::zero && v.sign() != 0)
                check("sign_of_difference", "zero is wrong");
        }
        // Bounds, sign and values: at the corners (exact values b at the corner indices) and
        // at random parameters.
        const double lower = min_bound(p), upper = max_bound(p);
        const Sign s = sign(p);
        for (int j = 0; j < 8 + (1 << nvars); ++j) {
            double u[max_vars];
            for (int a = 0; a < nvars; ++a)
                u[a] = j < (1 << nvars) ? double((j >> a) & 1) : random_unit_double(rng);
            const Rational v = exact_value(e.exact, u);
            if (!(Rational::from_double(lower) <= v && v <= Rational::from_double(upper)))
                check("bounds",
                      "value " + v.str() + " outside [" + fmt(lower) + ", " + fmt(upper) + "]");
            if ((s == Sign::positive && v.sign() <= 0) || (s == Sign::negative && v.sign() >= 0) ||
                (s == Sign::zero && v.sign() != 0))
                check("sign", std::string(to_string(s)) + " is wrong at value " + v.str());
            if (!interval_contains(evaluate_unit(p, u), v))
                check("evaluate_unit", "misses " + v.str());
        }
        if (!msg.empty())
            msg += case_header(i) + "\naxis " + std::to_string(axis) + "\n" + fmt(p) + "\nexact " +
                   fmt(e.exact);
        CHECK(msg == "");
    }
}

TEST_CASE("evaluate maps box coordinates to parameters with outward rounding",
          "[patch][evaluate]") {
    // An exact linear patch 0 .. 2^k (rad 0) over [lo, hi]: its value at x is
    // 2^k (x - lo) / (hi - lo), and interval de Casteljau scales the parameter enclosure
    // exactly, so the result holds the value only if the parameter enclosure holds t.
    Rng rng = make_rng(0x5a0f);
    for (int i = 0; i < 3 * cases; ++i) {
        Box box;
        box.nvars = 1;
        random_axis(rng, box.lo[0], box.hi[0]);
        Patch p(1, {1, 0, 0});
        const int k = int(uniform_int(rng, -10, 10));
        p.c = {0.0, std::ldexp(1.0, k)};
        const double x = random_coordinate(rng, box.lo[0], box.hi[0]);
        const Interval v = evaluate(p, box, &x);
        const ExactBox eb(box);
        const Rational want =
            Rational::from_double(p.c[1]) * (Rational::from_double(x) - eb.lo[0]) / eb.w[0];
        std::string msg;
        if (!interval_contains(v, want))
            msg = "[" + fmt(v.lo) + ", " + fmt(v.hi) + "] misses " + want.str() +
                  " at x = " + fmt(x) + "\n" + fmt(box) + case_header(i);
        CHECK(msg == "");
    }
}

TEST_CASE("the radius stays small for moderate inputs", "[patch][radius]") {
    // Moderate: corners in [-1, 1], coefficients of mixed magnitude. The conversion's
    // intermediates (the Taylor shift to lo + w u) are bounded by
    //   S = sum_k |a_k| prod_axis (|lo| + |w|)^k_axis,
    // so a radius of a few dozen u S is what the error analysis allows; the limits below are
    // 64 u S after conversion and 256 u S after ten midpoint splits (each adds about n u M),
    // a few times what the seeded run reaches. Relative to max |b| the radius may be far
    // larger, by the cancellation of the shift (over [-1, 1]^3 at degree 8, 3^24). On
    // boxes inside [0, 1]^n, where nothing cancels in the shift, also
    // rad <= 1e-10 (1 + max |a_k|).
    Rng rng = make_rng(0x5a0a);
    double worst_conv = 0, worst_split = 0;
    int unit_boxes = 0;
    for (int i = 0; i < cases; ++i) {
        const Grid<Rational> power = random_power(rng);
        Box box = random_box(rng, power.nvars, true);
        const bool unit = coin(rng, 30);
        for (std::size_t a = 0; a < std::size_t(power.nvars); ++a) {
            box.lo[a] = std::max(unit ? 0.0 : -1.0, std::min(box.lo[a], 0.5));
            box.hi[a] = std::min(1.0, std::max(box.hi[a], box.lo[a] + 0.25));
        }
        double S = 0, max_a = 0;
        for (int i2 = 0; i2 <= power.deg[2]; ++i2)
            for (int i1 = 0; i1 <= power.deg[1]; ++i1)
                for (int i0 = 0; i0 <= power.deg[0]; ++i0) {
                    const Rational& c = power.at(i0, i1, i2);
                    double f = std::max(std::fabs(c.to_double_up()), std::fabs(c.to_double_down()));
                    max_a = std::max(max_a, f);
                    const int k[max_vars] = {i0, i1, i2};
                    for (std::size_t a = 0; a < std::size_t(power.nvars); ++a)
                        f *= std::pow(std::fabs(box.lo[a]) + (box.hi[a] - box.lo[a]), k[a]);
                    S += f;
                }
        // The additive 1e-300 leaves room for the subnormal terms (n eta per split).
        const double uS = unit_roundoff * S + 1e-300;
        Patch p = from_power(polynomial_from_dense(power), box, power.deg);
        std::string msg;
        if (!(p.rad <= 64 * uS))
            msg = "from_power radius " + fmt(p.rad) + " > 64 u S = " + fmt(64 * uS);
        if (S > 0)
            worst_conv = std::max(worst_conv, p.rad / uS);
        if (unit) {
            ++unit_boxes;
            if (!(p.rad <= 1e-10 * (1 + max_a)))
                msg = "from_power radius " + fmt(p.rad) +
                      " > 1e-10 (1 + max|a|) on a box in [0, 1]^n";
        }
        Patch lo, hi;
        for (int k = 0; k < 10; ++k) {
            split(p, int(uniform_int(rng, 0, power.nvars - 1)), lo, hi);
            p = coin(rng, 50) ? lo : hi;
        }
        if (msg.empty() && !(p.rad <= 256 * uS))
            msg = "radius after 10 splits " + fmt(p.rad) + " > 256 u S = " + fmt(256 * uS);
        if (S > 0)
            worst_split = std::max(worst_split, p.rad / uS);
        if (!msg.empty())
            msg += "\nS = " + fmt(S) + describe(power, box, i);
        CHECK(msg == "");
    }
    INFO("largest rad / (u S): " << worst_conv << " after conversion, " << worst_split
                                 << " after ten splits");
    CHECK(worst_conv > 0); // the inputs do exercise rounding
    CHECK(unit_boxes > cases / 5);
}

TEST_CASE("patch operations refuse invalid arguments", "[patch][contract]") {
    Box box;
    box.nvars = 2;
    box.lo = {0, 0, 0};
    box.hi = {1, 2, 0};
    Grid<double> g(2, {1, 1, 0});
    g.c = {1, 2, 3, 4};
    const Patch p = from_power(g, box);
    Patch lo, hi;
    CHECK_THROWS_AS(split(p, 0, 0.0, lo, hi), std::invalid_argument);
    CHECK_THROWS_AS(split(p, 0, 1.0, lo, hi), std::invalid_argument);
    CHECK_THROWS_AS(split(p, 0, std::numeric_limits<double>::quiet_NaN(), lo, hi),
                    std::invalid_argument);
    CHECK_THROWS_AS(derivative(p, 0, 0.0), std::invalid_argument);
    CHECK_THROWS_AS(derivative(p, 0, -1.0), std::invalid_argument);
    CHECK_THROWS_AS(derivative(p, 0, INFINITY), std::invalid_argument);
    CHECK_THROWS_AS(elevate(p, {0, 1, 0}), std::invalid_argument);
    Box box1;
    box1.nvars = 1;
    box1.hi[0] = 1;
    CHECK_THROWS_AS(from_power(g, box1), std::invalid_argument);
    CHECK_THROWS_AS(from_power(Polynomial::parse("x*y", 2), box1), std::invalid_argument);
    Grid<double> bad = g;
    bad.c[1] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(from_power(bad, box), std::invalid_argument);
    bad.c[1] = INFINITY;
    CHECK_THROWS_AS(from_power(bad, box), std::invalid_argument);
    CHECK_THROWS_AS(add(p, from_power(Polynomial::parse("x", 1), box1)), std::invalid_argument);
    const double outside[2] = {0.5, 2.5};
    CHECK_THROWS_AS(evaluate(p, box, outside), std::invalid_argument);
    const double bad_t[2] = {0.5, -0.25};
    CHECK_THROWS_AS(evaluate_unit(p, bad_t), std::invalid_argument);
}

TEST_CASE("patch operations leave round-to-nearest in place, also when they throw",
          "[patch][rounding]") {
    REQUIRE(algvor::double_rounding() == FE_TONEAREST);
    Box box;
    box.nvars = 1;
    box.lo[0] = 1e5;
    box.hi[0] = 1e5 + 1;
    const Patch p = from_power(Polynomial::parse("x^3 - 2*x + 1/3", 1), box);
    CHECK(algvor::double_rounding() == FE_TONEAREST);
    const double x = 1e5 + 0.25, t = 0.75;
    (void)evaluate(p, box, &x);
    CHECK(algvor::double_rounding() == FE_TONEAREST);
    (void)evaluate_unit(p, &t);
    CHECK(algvor::double_rounding() == FE_TONEAREST);
    // 1e300 x^8 over [1e5, 1e5 + 1] overflows the double range in the conversion.
    Grid<double> huge(1, {8, 0, 0});
    huge.c[8] = 1e300;
    CHECK_THROWS_AS(from_power(huge, box), std::overflow_error);
    CHECK(algvor::double_rounding() == FE_TONEAREST);
}

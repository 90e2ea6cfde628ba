// Ball patches against the exact oracle: for random polynomials (1..3 variables, degrees up
// to 8 per variable, coefficients p/q and doubles times 2^k) on random boxes with double
// corners, every ball patch operation at 256 and at 64 bits must contain the exact
// rational result of the same operation (RationalArith kernels, certify/exact/). At 64 bits
// the midpoints alone are often wrong: the test counts those cases and requires some, so that
// containment there proves Arb's radius tracking, not just high precision.
#include "certify/arb/ball_patch.hpp"
#include "certify/exact/rational_patch.hpp"

#include "algebra/bernstein/patch.hpp"
#include "random_inputs.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace algvor;
using namespace algvor::test;

namespace {

constexpr slong precisions[] = {256, 64};

struct Case {
    int nvars;
    Polynomial p;
    Box box;
    std::string describe() const { return "p = " + p.str() + " on " + str(box); }
};

/// Trials per number of variables: 3-variable patches of degree 8 have 729 coefficients.
constexpr int trials[max_vars] = {160, 100, 24};

template <class F> void for_random_cases(std::uint64_t salt, F&& f) {
    auto rng = test_rng(salt);
    for (int nvars = 1; nvars <= max_vars; ++nvars)
        for (int trial = 0; trial < trials[nvars - 1]; ++trial) {
            const auto deg = random_degrees(rng, nvars, 8);
            Case c{nvars, random_polynomial(rng, nvars, deg), random_box(rng, nvars)};
            INFO("trial " << trial << ", " << nvars << " variables, " << c.describe());
            f(c, rng);
        }
}

/// Counts the coefficients, over the whole run, where a 64-bit ball's midpoint differs from
/// the exact value (containment there needs the radius).
struct Teeth {
    long inexact_midpoints = 0;
    long checked = 0;
};

/// Whether every ball of b contains the exact coefficient of e at the same place (and the
/// shapes agree); on failure, prints where and what.
bool contains_all(const BallPatch& b, const RationalPatch& e, Teeth* teeth = nullptr) {
    if (b.nvars != e.nvars || b.deg != e.deg) {
        UNSCOPED_INFO("shapes differ: ball " << str(b.deg, b.nvars) << ", exact "
                                             << str(e.deg, e.nvars));
        return false;
    }
    for (std::size_t k = 0; k < b.c.size(); ++k) {
        if (!b.c[k].contains(e.c[k])) {
            UNSCOPED_INFO("coefficient " << k << ": ball " << b.c[k].str(30) << " misses "
                                         << e.c[k].str());
            return false;
        }
        if (teeth) {
            Rational mid;
            arf_get_fmpq(mid.get(), arb_midref(b.c[k].get()));
            teeth->inexact_midpoints += !(mid == e.c[k]);
            ++teeth->checked;
        }
    }
    return true;
}

} // namespace

TEST_CASE("ball_from_power contains the exact Bernstein coefficients", "[certify][ball]") {
    Teeth teeth;
    for_random_cases(1, [&](const Case& c, std::mt19937_64&) {
        const RationalPatch exact = exact_from_power(c.p, c.box);
        for (slong prec : precisions) {
            INFO("prec " << prec);
            CHECK(contains_all(ball_from_power(c.p, c.box, prec), exact,
                               prec == 64 ? &teeth : nullptr));
        }
        // The double patch of algebra/ seen as balls encloses the same coefficients.
        CHECK(contains_all(ball_from_patch(from_power(c.p, c.box)), exact));
    });
    INFO(teeth.inexact_midpoints << " of " << teeth.checked << " 64-bit midpoints inexact");
    CHECK(teeth.inexact_midpoints > teeth.checked / 10);
}

TEST_CASE("ball operations on exact inputs account for their own rounding", "[certify][ball]") {
    // Coefficients are exact dyadics of about 160 bits, held exactly in the balls; the
    // operations then run at 24..64 bits, so every rounding is the operation's own and
    // containment checks that each operation adds it to the radius.
    auto rng = test_rng(9);
    std::uniform_real_distribution<double> u(-1, 1);
    auto dyadic = [&] {
        return Rational::from_double(u(rng)) + Rational::from_double(std::ldexp(u(rng), -53)) +
               Rational::from_double(std::ldexp(u(rng), -106));
    };
    Teeth teeth;
    for (int trial = 0; trial < 200; ++trial) {
        const int nvars = uniform_int(rng, 1, 3);
        const auto deg = random_degrees(rng, nvars, nvars == 3 ? 4 : 8);
        RationalPatch e(nvars, deg);
        BallPatch b(nvars, deg);
        for (std::size_t k = 0; k < e.c.size(); ++k) {
            e.c[k] = dyadic();
            arb_set_fmpq(b.c[k].get(), e.c[k].get(), 1000);
            REQUIRE(b.c[k].is_exact());
        }
        const slong prec = uniform_int(rng, 24, 64);
        const int axis = uniform_int(rng, 0, nvars - 1);
        const Rational t = random_open_unit(rng);
        INFO("trial " << trial << ": degrees " << str(deg, nvars) << ", prec " << prec << ", axis "
                      << axis << ", t = " << t.str());
        BallPatch blo, bhi;
        RationalPatch elo, ehi;
        ball_split(b, axis, prec, blo, bhi);
        exact_split(e, axis, elo, ehi);
        CHECK(contains_all(blo, elo, &teeth));
        CHECK(contains_all(bhi, ehi, &teeth));
        ball_split(b, axis, t, prec, blo, bhi);
        exact_split(e, axis, t, elo, ehi);
        CHECK(contains_all(blo, elo, &teeth));
        CHECK(contains_all(bhi, ehi, &teeth));
        const Rational w(long(uniform_int(rng, 1, 99)), (unsigned long)(uniform_int(rng, 1, 99)));
        CHECK(
            contains_all(ball_derivative(b, axis, w, prec), exact_derivative(e, axis, w), &teeth));
        auto up = deg;
        up[std::size_t(axis)] += uniform_int(rng, 1, 3);
        CHECK(contains_all(ball_elevate(b, up, prec), exact_elevate(e, up), &teeth));
        RationalPatch e2(nvars, deg);
        BallPatch b2(nvars, deg);
        for (std::size_t k = 0; k < e2.c.size(); ++k) {
            e2.c[k] = dyadic();
            arb_set_fmpq(b2.c[k].get(), e2.c[k].get(), 1000);
        }
        CHECK(contains_all(ball_add(b, b2, prec), exact_add(e, e2), &teeth));
        CHECK(contains_all(ball_sub(b, b2, prec), exact_sub(e, e2), &teeth));
        std::array<Rational, max_vars> x;
        for (int a = 0; a < nvars; ++a)
            x[std::size_t(a)] = random_closed_unit(rng);
        INFO("unit point " << str(x, nvars));
        CHECK(ball_evaluate_unit(b, x.data(), prec).contains(exact_evaluate_unit(e, x.data())));
    }
    INFO(teeth.inexact_midpoints << " of " << teeth.checked << " midpoints inexact");
    CHECK(teeth.inexact_midpoints > teeth.checked / 2);
}

TEST_CASE("ball_from_power honours minimum degrees", "[certify][ball]") {
    const Polynomial p = Polynomial::parse("x^2*y - 3/7*y + 1", 2);
    const Box box{2, {-1.5, 0.25, 0}, {2.0, 0.75, 0}};
    const std::array<int, max_vars> min_deg{4, 3, 0};
    const BallPatch b = ball_from_power(p, box, 128, min_deg);
    CHECK(b.deg == std::array<int, max_vars>{4, 3, 0});
    CHECK(contains_all(b, exact_from_power(p, box, min_deg)));
    CHECK(contains_all(b, exact_elevate(exact_from_power(p, box), min_deg)));
}

TEST_CASE("ball_split contains the exact split", "[certify][ball]") {
    Teeth teeth;
    for_random_cases(3, [&](const Case& c, std::mt19937_64& rng) {
        const RationalPatch exact0 = exact_from_power(c.p, c.box);
        for (slong prec : precisions) {
            INFO("prec " << prec);
            // A chain of three splits, each at the midpoint or at a random rational t along a
            // random axis, keeping a random half: the radii of the chain must stay honest.
            BallPatch b = ball_from_power(c.p, c.box, prec);
            RationalPatch e = exact0;
            for (int level = 0; level < 3; ++level) {
                const int axis = uniform_int(rng, 0, c.nvars - 1);
                const bool mid = uniform_int(rng, 0, 1) == 0;
                const Rational t = mid ? Rational(1, 2) : random_open_unit(rng);
                const int keep = uniform_int(rng, 0, 1);
                INFO("level " << level << ": axis " << axis << ", t = "
                              << (mid ? std::string("mid") : t.str()) << ", keep " << keep);
                BallPatch blo, bhi;
                RationalPatch elo, ehi;
                if (mid) {
                    ball_split(b, axis, prec, blo, bhi);
                    exact_split(e, axis, elo, ehi);
                } else {
                    ball_split(b, axis, t, prec, blo, bhi);
                    exact_split(e, axis, t, elo, ehi);
                }
                const bool ok = contains_all(blo, elo, prec == 64 ? &teeth : nullptr) &&
                                contains_all(bhi, ehi, prec == 64 ? &teeth : nullptr);
                CHECK(ok);
                if (!ok)
                    break;
                b = keep ? std::move(bhi) : std::move(blo);
                e = keep ? std::move(ehi) : std::move(elo);
            }
        }
    });
    INFO(teeth.inexact_midpoints << " of " << teeth.checked << " 64-bit midpoints inexact");
    CHECK(teeth.inexact_midpoints > teeth.checked / 10);
}

TEST_CASE("ball_derivative contains the exact derivative", "[certify][ball]") {
    int double_widths = 0;
    for_random_cases(4, [&](const Case& c, std::mt19937_64& rng) {
        const RationalPatch exact = exact_from_power(c.p, c.box);
        const int axis = uniform_int(rng, 0, c.nvars - 1);
        INFO("axis " << axis);
        const Rational w = exact_width(c.box, axis);
        const RationalPatch de = exact_derivative(exact, axis, w);
        // The double overload takes the width as exact: only where hi - lo rounds to itself.
        const bool width_exact = Rational::from_double(c.box.width(axis)) == w;
        double_widths += width_exact;
        for (slong prec : precisions) {
            INFO("prec " << prec);
            const BallPatch b = ball_from_power(c.p, c.box, prec);
            CHECK(contains_all(ball_derivative(b, axis, w, prec), de));
            if (width_exact)
                CHECK(contains_all(ball_derivative(b, axis, c.box.width(axis), prec), de));
        }
    });
    CHECK(double_widths > 0);
    // On dyadic boxes (those of a subdivision) the double width is always exact.
    auto rng = test_rng(40);
    for (int trial = 0; trial < 20; ++trial) {
        const int nvars = uniform_int(rng, 1, 2), axis = uniform_int(rng, 0, nvars - 1);
        const Polynomial p = random_polynomial(rng, nvars, random_degrees(rng, nvars, 8));
        const Box box = random_dyadic_box(rng, nvars);
        INFO("p = " << p.str() << " on " << str(box) << ", axis " << axis);
        const RationalPatch de =
            exact_derivative(exact_from_power(p, box), axis, exact_width(box, axis));
        CHECK(contains_all(ball_derivative(ball_from_power(p, box, 64), axis, box.width(axis), 64),
                           de));
    }
}

TEST_CASE("ball_derivative of a degree-0 axis is exactly zero", "[certify][ball]") {
    const Polynomial p = Polynomial::parse("x^3 - 2*x + 5", 2); // constant in y
    const Box box{2, {0.5, -1, 0}, {1.5, 3, 0}};
    const BallPatch d = ball_derivative(ball_from_power(p, box, 64), 1, 4.0, 64);
    CHECK(d.deg == std::array<int, max_vars>{3, 0, 0});
    CHECK(ball_sign(d) == Sign::zero);
}

TEST_CASE("ball_restrict_to_side and ball_elevate contain the exact results", "[certify][ball]") {
    for_random_cases(5, [&](const Case& c, std::mt19937_64& rng) {
        const RationalPatch exact = exact_from_power(c.p, c.box);
        const int axis = uniform_int(rng, 0, c.nvars - 1), side = uniform_int(rng, 0, 1);
        std::array<int, max_vars> up{0, 0, 0};
        for (int a = 0; a < c.nvars; ++a)
            up[std::size_t(a)] = exact.deg[std::size_t(a)] + uniform_int(rng, 0, 3);
        INFO("axis " << axis << ", side " << side << ", elevated to " << str(up, c.nvars));
        const RationalPatch er = exact_restrict_to_side(exact, axis, side);
        const RationalPatch ee = exact_elevate(exact, up);
        for (slong prec : precisions) {
            INFO("prec " << prec);
            const BallPatch b = ball_from_power(c.p, c.box, prec);
            CHECK(contains_all(ball_restrict_to_side(b, axis, side), er));
            CHECK(contains_all(ball_elevate(b, up, prec), ee));
        }
    });
}

TEST_CASE("ball_add and ball_sub contain the exact sums", "[certify][ball]") {
    for_random_cases(6, [&](const Case& c, std::mt19937_64& rng) {
        const Polynomial q = random_polynomial(rng, c.nvars, random_degrees(rng, c.nvars, 8));
        INFO("q = " << q.str());
        const RationalPatch ep = exact_from_power(c.p, c.box), eq = exact_from_power(q, c.box);
        const RationalPatch sum = exact_add(ep, eq), diff = exact_sub(ep, eq);
        for (slong prec : precisions) {
            INFO("prec " << prec);
            const BallPatch bp = ball_from_power(c.p, c.box, prec);
            const BallPatch bq = ball_from_power(q, c.box, prec);
            CHECK(contains_all(ball_add(bp, bq, prec), sum));
            CHECK(contains_all(ball_sub(bp, bq, prec), diff));
        }
    });
}

TEST_CASE("ball_evaluate contains the exact value", "[certify][ball]") {
    Teeth teeth;
    for_random_cases(7, [&](const Case& c, std::mt19937_64& rng) {
        for (slong prec : precisions) {
            INFO("prec " << prec);
            const BallPatch b = ball_from_power(c.p, c.box, prec);
            for (int k = 0; k < 4; ++k) {
                const auto x = random_point(rng, c.box);
                const Rational v = c.p.evaluate(x.data());
                INFO("point " << str(x, c.nvars) << ", exact value " << v.str());
                const Ball got = ball_evaluate(b, c.box, x.data(), prec);
                INFO("ball " << got.str(30));
                CHECK(got.contains(v));
                if (prec == 64) {
                    Rational mid;
                    arf_get_fmpq(mid.get(), arb_midref(got.get()));
                    teeth.inexact_midpoints += !(mid == v);
                    ++teeth.checked;
                }
            }
        }
    });
    INFO(teeth.inexact_midpoints << " of " << teeth.checked << " 64-bit midpoints inexact");
    CHECK(teeth.inexact_midpoints > teeth.checked / 10);
}

TEST_CASE("ball bounds and signs are certain", "[certify][ball]") {
    for_random_cases(8, [&](const Case& c, std::mt19937_64&) {
        const RationalPatch exact = exact_from_power(c.p, c.box);
        const Rational emin = exact_min_coefficient(exact), emax = exact_max_coefficient(exact);
        for (slong prec : precisions) {
            INFO("prec " << prec);
            const BallPatch b = ball_from_power(c.p, c.box, prec);
            const double lo = ball_min_bound(b), hi = ball_max_bound(b);
            INFO("bounds [" << lo << ", " << hi << "], exact [" << emin.str() << ", " << emax.str()
                            << "]");
            CHECK(Rational::from_double(lo) <= emin);
            CHECK(emax <= Rational::from_double(hi));
            const Sign s = ball_sign(b);
            INFO("ball sign " << to_string(s) << ", exact " << to_string(exact_sign(exact)));
            CHECK((s == Sign::unknown || s == exact_sign(exact)));
        }
    });
}

TEST_CASE("ball_sign decides clear cases and leaves the rest unknown", "[certify][ball]") {
    const Box box{2, {-1, -1, 0}, {1, 1, 0}};
    auto sign_of = [&](const char* text) {
        return ball_sign(ball_from_power(Polynomial::parse(text, 2), box, 128));
    };
    CHECK(sign_of("3 + x^2 + y^2") == Sign::positive);
    CHECK(sign_of("-2 - x*y") == Sign::negative);
    CHECK(sign_of("0") == Sign::zero);
    CHECK(sign_of("x*y") == Sign::unknown);
    // Non-negative, zero at the origin: its control grid has negative entries.
    CHECK(sign_of("x^2 + y^2") == Sign::unknown);
    // 1/3 is inexact at any precision, but the ball sign is still certain.
    CHECK(sign_of("1/3") == Sign::positive);
}

TEST_CASE("ball patch operations reject invalid arguments", "[certify][ball]") {
    const Polynomial p = Polynomial::parse("x^2 + y", 2);
    const Box box{2, {0, 0, 0}, {1, 1, 0}};
    const BallPatch b = ball_from_power(p, box, 64);
    BallPatch lo, hi;
    CHECK_THROWS_AS(ball_from_power(p, Box{1, {0, 0, 0}, {1, 0, 0}}, 64), std::invalid_argument);
    CHECK_THROWS_AS(ball_from_power(p, Box{2, {0, 1, 0}, {1, 0, 0}}, 64), std::invalid_argument);
    CHECK_THROWS_AS(ball_from_power(p, box, 1), std::invalid_argument);
    const Polynomial x = Polynomial::parse("x", 2);
    CHECK_THROWS_AS(ball_from_power(x.pow(max_degree + 1), box, 64), std::invalid_argument);
    CHECK_THROWS_AS(ball_from_power(p, box, 64, {max_degree + 1, 0, 0}), std::invalid_argument);
    CHECK_THROWS_AS(ball_split(b, 2, 64, lo, hi), std::invalid_argument);
    CHECK_THROWS_AS(ball_split(b, 0, Rational(1), 64, lo, hi), std::invalid_argument);
    CHECK_THROWS_AS(ball_split(b, 0, Rational(-1, 2), 64, lo, hi), std::invalid_argument);
    CHECK_THROWS_AS(ball_restrict_to_side(b, 0, 2), std::invalid_argument);
    CHECK_THROWS_AS(ball_derivative(b, 0, 0.0, 64), std::invalid_argument);
    CHECK_THROWS_AS(ball_derivative(b, 0, Rational(-1), 64), std::invalid_argument);
    CHECK_THROWS_AS(ball_elevate(b, {1, 1, 0}, 64), std::invalid_argument);
    CHECK_THROWS_AS(ball_elevate(b, {max_degree + 1, 1, 0}, 64), std::invalid_argument);
    CHECK_THROWS_AS(
        ball_add(b, ball_from_power(Polynomial::parse("x", 1), Box{1, {0, 0, 0}, {1, 0, 0}}, 64),
                 64),
        std::invalid_argument);
    const Rational outside[2] = {Rational(2), Rational(0)};
    CHECK_THROWS_AS(ball_evaluate(b, box, outside, 64), std::invalid_argument);
}

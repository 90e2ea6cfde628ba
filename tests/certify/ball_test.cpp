// Ball as a value type, its conversions, and BallArith against exact rational arithmetic.
#include "certify/arb/ball.hpp"

#include "random_inputs.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <utility>

using namespace algvor;
using namespace algvor::test;

TEST_CASE("Ball is a value type over arb_t", "[certify][ball]") {
    Ball zero;
    CHECK(zero.is_exact());
    CHECK(arb_is_zero(zero.get()));

    Ball a = Ball::from_double(0.1);
    CHECK(a.is_exact());
    CHECK(a.contains(Rational::from_double(0.1)));
    Ball b = a; // copy: independent
    arb_add_si(b.get(), b.get(), 1, 64);
    CHECK(a.contains(Rational::from_double(0.1)));
    CHECK(!a.contains(Rational::from_double(0.1) + Rational(1)));

    Ball c = std::move(b);
    CHECK(c.contains(Rational::from_double(0.1) + Rational(1)));
    c = a;
    CHECK(arb_equal(c.get(), a.get()));
    Ball d;
    d = std::move(c);
    CHECK(arb_equal(d.get(), a.get()));

    CHECK_THROWS_AS(Ball::from_double(std::numeric_limits<double>::quiet_NaN()),
                    std::invalid_argument);
    CHECK_THROWS_AS(Ball::from_double(std::numeric_limits<double>::infinity()),
                    std::invalid_argument);
    CHECK_THROWS_AS(Ball::from_rational(Rational(1, 3), 1), std::invalid_argument);
}

TEST_CASE("Ball conversions enclose", "[certify][ball]") {
    auto rng = test_rng(21);
    for (int k = 0; k < 500; ++k) {
        const Rational q =
            random_coefficient(rng) * Rational(1, (unsigned long)(uniform_int(rng, 1, 999)));
        const slong prec = uniform_int(rng, 2, 300);
        INFO("q = " << q.str() << ", prec " << prec);
        const Ball b = Ball::from_rational(q, prec);
        INFO("ball " << b.str(40));
        CHECK(b.contains(q));
        const Interval iv = b.to_interval();
        INFO("interval [" << iv.lo << ", " << iv.hi << "]");
        CHECK(Rational::from_double(iv.lo) <= q);
        CHECK(q <= Rational::from_double(iv.hi));
        // Outward but tight: within a few ulps of q at high precision.
        if (prec >= 60) {
            CHECK(std::nextafter(std::nextafter(q.to_double_down(), -INFINITY), -INFINITY) <=
                  iv.lo);
            CHECK(iv.hi <= std::nextafter(std::nextafter(q.to_double_up(), INFINITY), INFINITY));
        }
    }
    // Exact doubles convert to point intervals.
    const Interval p = Ball::from_double(-0.3).to_interval();
    CHECK(p.lo == -0.3);
    CHECK(p.hi == -0.3);
}

TEST_CASE("Ball to_interval outside the double range and for NaN", "[certify][ball]") {
    constexpr double inf = std::numeric_limits<double>::infinity();
    Ball huge;
    arb_set_si(huge.get(), 1);
    arb_mul_2exp_si(huge.get(), huge.get(), 5000);
    const Interval h = huge.to_interval();
    CHECK(h.lo == std::numeric_limits<double>::max());
    CHECK(h.hi == inf);

    Ball tiny;
    arb_set_si(tiny.get(), -1);
    arb_mul_2exp_si(tiny.get(), tiny.get(), -5000);
    const Interval t = tiny.to_interval();
    CHECK(t.lo == -std::numeric_limits<double>::denorm_min());
    CHECK(t.hi == 0);

    Ball wide;
    arb_zero_pm_inf(wide.get());
    const Interval w = wide.to_interval();
    CHECK(w.lo == -inf);
    CHECK(w.hi == inf);

    Ball nan;
    arb_indeterminate(nan.get());
    const Interval n = nan.to_interval();
    CHECK(n.lo == -inf);
    CHECK(n.hi == inf);
}

TEST_CASE("BallArith encloses the exact operations", "[certify][ball]") {
    auto rng = test_rng(22);
    const RationalArith ex;
    for (int k = 0; k < 400; ++k) {
        const BallArith ar{slong(uniform_int(rng, 2, 200))};
        const Rational qa = random_coefficient(rng), qb = random_coefficient(rng);
        const Rational qs = random_open_unit(rng), qt = Rational(1) - qs;
        const long si = uniform_int(rng, -50, 50), den = uniform_int(rng, 1, 50);
        INFO("prec " << ar.prec << ", a = " << qa.str() << ", b = " << qb.str()
                     << ", s = " << qs.str() << ", k = " << si << ", d = " << den);
        // Inputs as (inexact) balls at the working precision: the results must contain the
        // exact results of the exact inputs.
        const Ball a = Ball::from_rational(qa, ar.prec), b = Ball::from_rational(qb, ar.prec);
        const Ball s = Ball::from_rational(qs, ar.prec), t = Ball::from_rational(qt, ar.prec);
        Ball r;
        Rational e;
        ar.add(r, a, b);
        ex.add(e, qa, qb);
        CHECK(r.contains(e));
        ar.sub(r, a, b);
        ex.sub(e, qa, qb);
        CHECK(r.contains(e));
        ar.mul(r, a, b);
        ex.mul(e, qa, qb);
        CHECK(r.contains(e));
        ar.mul_si(r, a, si);
        ex.mul_si(e, qa, si);
        CHECK(r.contains(e));
        ar.div_si(r, a, den);
        ex.div_si(e, qa, den);
        CHECK(r.contains(e));
        ar.half_sum(r, a, b);
        ex.half_sum(e, qa, qb);
        CHECK(r.contains(e));
        ar.combine(r, a, s, b, t);
        ex.combine(e, qa, qs, qb, qt);
        CHECK(r.contains(e));
        ar.set_si(r, si);
        CHECK(r.contains(Rational(si)));
        CHECK(r.is_exact());
        ar.zero(r);
        CHECK(arb_is_zero(r.get()));

        // Aliasing of the result with each operand of combine.
        Ball ra = a, rb = b, rs = s, rt = t;
        ar.combine(ra, ra, s, b, t);
        ar.combine(rb, a, s, rb, t);
        ar.combine(rs, a, rs, b, t);
        ar.combine(rt, a, s, b, rt);
        CHECK(ra.contains(e));
        CHECK(rb.contains(e));
        CHECK(rs.contains(e));
        CHECK(rt.contains(e));
        Ball h = a;
        ar.half_sum(h, h, h);
        CHECK(h.contains(qa));
    }
}

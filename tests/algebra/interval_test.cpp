// Interval arithmetic (algebra/numeric/interval.hpp) under UpwardRounding
// (numeric/rounding.hpp): on random doubles from subnormals to the top of the range, every
// operation encloses the exact result, checked in fmpq. For the basic operations the ends
// must be the best doubles (directed rounding of the exact extreme values), so a bound that
// is merely loose fails too. The guard must restore the rounding mode.
#include "oracle.hpp"

#include "algebra/numeric/interval.hpp"
#include "algebra/numeric/rounding.hpp"

#include <catch2/catch.hpp>

#include <cfenv>
#include <cfloat>
#include <functional>
#include <stdexcept>

using namespace algvor;
using namespace algvor::test;

namespace {

constexpr int cases = 3000;

/// A random double: zero, subnormal, smallest normals, moderate, huge, or a small integer.
double random_double(Rng& rng) {
    double v = 0;
    switch (uniform_int(rng, 0, 6)) {
    case 0:
        return 0.0;
    case 1:
        v = std::ldexp(double(rng() >> 12), -1074);
        break; // subnormal (52 bits)
    case 2:
        v = std::ldexp(1.0 + uniform01(rng), int(uniform_int(rng, -1022, -1000)));
        break;
    case 3:
        v = random_scaled_double(rng, -60, 60);
        break;
    case 4:
        v = std::ldexp(1.0 + uniform01(rng), int(uniform_int(rng, 900, 1023)));
        break;
    case 5:
        v = double(uniform_int(rng, -9, 9));
        break;
    default:
        v = random_scaled_double(rng, -400, 400);
        break;
    }
    return coin(rng, 50) ? -v : v;
}

/// A random interval: a point, or two random doubles (ordered), or a double and a neighbour.
Interval random_interval(Rng& rng) {
    const double a = random_double(rng);
    switch (uniform_int(rng, 0, 2)) {
    case 0:
        return Interval::point(a);
    case 1: {
        const double b = random_double(rng);
        return {std::min(a, b), std::max(a, b)};
    }
    default:
        return {a, std::nextafter(a, INFINITY)};
    }
}

Rational q(double d) {
    return Rational::from_double(d);
}

std::string fmt(const Interval& v) {
    return "[" + algvor::test::fmt(v.lo) + ", " + algvor::test::fmt(v.hi) + "]";
}

/// "" if r is exactly [down(lo), up(hi)] for the exact extremes lo <= hi; else a message.
std::string optimal_failure(const Interval& r, const Rational& lo, const Rational& hi) {
    const double want_lo = lo.to_double_down(), want_hi = hi.to_double_up();
    if (r.lo == want_lo && r.hi == want_hi)
        return "";
    return "got " + fmt(r) + ", best [" + algvor::test::fmt(want_lo) + ", " +
           algvor::test::fmt(want_hi) + "] around [" + lo.str() + ", " + hi.str() + "]";
}

/// "" if the exact value x lies in r (infinite ends bound everything).
std::string contains_failure(const Interval& r, const Rational& x) {
    const bool lo_ok = r.lo == -INFINITY || (std::isfinite(r.lo) && q(r.lo) <= x);
    const bool hi_ok = r.hi == INFINITY || (std::isfinite(r.hi) && x <= q(r.hi));
    if (lo_ok && hi_ok && !std::isnan(r.lo) && !std::isnan(r.hi))
        return "";
    return "got " + fmt(r) + ", exact " + x.str();
}

std::pair<Rational, Rational> min_max(std::vector<Rational> v) {
    Rational lo = v[0], hi = v[0];
    for (const auto& x : v) {
        if (x < lo)
            lo = x;
        if (hi < x)
            hi = x;
    }
    return {lo, hi};
}

} // namespace

TEST_CASE("iadd, isub, imul give the best enclosure of the exact extremes", "[interval]") {
    Rng rng = make_rng(0x7001);
    for (int i = 0; i < cases; ++i) {
        const Interval a = random_interval(rng), b = random_interval(rng);
        Interval s, d, m;
        {
            UpwardRounding up_guard;
            s = iadd(a, b);
            d = isub(a, b);
            m = imul(a, b);
        }
        REQUIRE(algvor::double_rounding() == FE_TONEAREST);
        const Rational al = q(a.lo), ah = q(a.hi), bl = q(b.lo), bh = q(b.hi);
        std::string msg = optimal_failure(s, al + bl, ah + bh);
        if (!msg.empty())
            msg = "iadd: " + msg;
        if (msg.empty()) {
            msg = optimal_failure(d, al - bh, ah - bl);
            if (!msg.empty())
                msg = "isub: " + msg;
        }
        if (msg.empty()) {
            const auto [lo, hi] = min_max({al * bl, al * bh, ah * bl, ah * bh});
            msg = optimal_failure(m, lo, hi);
            if (!msg.empty())
                msg = "imul: " + msg;
        }
        if (!msg.empty())
            msg += "\na = " + fmt(a) + ", b = " + fmt(b) + case_header(i);
        CHECK(msg == "");
    }
}

TEST_CASE("imul_si, idiv_si, idiv, ineg, ihull enclose the exact results", "[interval]") {
    Rng rng = make_rng(0x7002);
    for (int i = 0; i < cases; ++i) {
        const Interval a = random_interval(rng), b = random_interval(rng);
        long k = uniform_int(rng, 1, 1L << uniform_int(rng, 1, 52));
        if (coin(rng, 50))
            k = -k;
        Interval ms, ds, dv, ng, hl;
        {
            UpwardRounding up_guard;
            ms = imul_si(a, k);
            ds = idiv_si(a, k);
            dv = idiv(a, b);
            ng = ineg(a);
            hl = ihull(a, b);
        }
        REQUIRE(algvor::double_rounding() == FE_TONEAREST);
        const Rational al = q(a.lo), ah = q(a.hi), bl = q(b.lo), bh = q(b.hi), kq(k);
        std::string msg;
        auto step = [&](const std::string& what, const std::string& m) {
            if (msg.empty() && !m.empty())
                msg = what + ": " + m;
        };
        {
            const auto [lo, hi] = min_max({al * kq, ah * kq});
            step("imul_si", optimal_failure(ms, lo, hi));
        }
        {
            const auto [lo, hi] = min_max({al / kq, ah / kq});
            step("idiv_si", optimal_failure(ds, lo, hi));
        }
        if (b.contains_zero()) {
            if (!(dv.lo == -INFINITY && dv.hi == INFINITY))
                step("idiv", "divisor holds 0, got " + fmt(dv));
        } else {
            const auto [lo, hi] = min_max({al / bl, al / bh, ah / bl, ah / bh});
            step("idiv", optimal_failure(dv, lo, hi));
        }
        step("ineg", optimal_failure(ng, Rational(0) - ah, Rational(0) - al));
        step("ihull", optimal_failure(hl, bl < al ? bl : al, ah < bh ? bh : ah));
        if (!msg.empty())
            msg += "\na = " + fmt(a) + ", b = " + fmt(b) + ", k = " + std::to_string(k) +
                   case_header(i);
        CHECK(msg == "");
    }
}

TEST_CASE("IntervalArith policy: half_sum, combine, set_si, and width_up", "[interval]") {
    Rng rng = make_rng(0x7003);
    const IntervalArith ar;
    for (int i = 0; i < cases; ++i) {
        const Interval a = random_interval(rng), b = random_interval(rng);
        // combine(s, a, t, b) = s a + t b with s, t in [0, 1] (a de Casteljau step).
        const double t0 = random_unit_double(rng);
        const Interval t = Interval::point(t0);
        Interval h, c, s, k;
        {
            UpwardRounding up_guard;
            s = isub(Interval::point(1.0), t);
            ar.half_sum(h, a, b);
            ar.combine(c, a, s, b, t);
            ar.set_si(k, -(1L << 40) - 1);
        }
        REQUIRE(algvor::double_rounding() == FE_TONEAREST);
        const Rational tq = q(t0), sq = Rational(1) - tq;
        std::string msg;
        for (const double x : {a.lo, a.hi})
            for (const double y : {b.lo, b.hi}) {
                if (!msg.empty())
                    break;
                msg = contains_failure(h, (q(x) + q(y)) / Rational(2));
                if (!msg.empty())
                    msg = "half_sum: " + msg;
                if (msg.empty()) {
                    msg = contains_failure(c, sq * q(x) + tq * q(y));
                    if (!msg.empty())
                        msg = "combine: " + msg;
                }
            }
        if (msg.empty() && !(k.lo == k.hi && q(k.lo) == Rational(-(1L << 40) - 1)))
            msg = "set_si";
        if (msg.empty() && std::isfinite(a.hi - a.lo)) {
            const double w = a.width_up();
            if (!(q(a.hi) - q(a.lo) <= q(w)))
                msg = "width_up " + algvor::test::fmt(w) + " below the width";
        }
        if (!msg.empty())
            msg += "\na = " + fmt(a) + ", b = " + fmt(b) + ", t = " + algvor::test::fmt(t0) +
                   case_header(i);
        CHECK(msg == "");
    }
}

TEST_CASE("UpwardRounding rounds up inside and restores the previous mode",
          "[interval][rounding]") {
    REQUIRE(algvor::double_rounding() == FE_TONEAREST);
    volatile double one = 1.0, three = 3.0;
    const double nearest = one / three;
    {
        UpwardRounding guard;
        CHECK(algvor::double_rounding() == FE_UPWARD);
        CHECK(one / three > nearest); // 1/3 rounds down to nearest; up is one ulp above
        {
            UpwardRounding nested;
            CHECK(algvor::double_rounding() == FE_UPWARD);
        }
        CHECK(algvor::double_rounding() == FE_UPWARD);
    }
    CHECK(algvor::double_rounding() == FE_TONEAREST);
    // Restores whatever was set before, not always round-to-nearest.
    REQUIRE(std::fesetround(FE_DOWNWARD) == 0);
    {
        UpwardRounding guard;
        CHECK(algvor::double_rounding() == FE_UPWARD);
    }
    CHECK(algvor::double_rounding() == FE_DOWNWARD);
    std::fesetround(FE_TONEAREST);
    // And on the way out of an exception.
    try {
        UpwardRounding guard;
        throw std::runtime_error("inside the guard");
    } catch (const std::runtime_error&) {
    }
    CHECK(algvor::double_rounding() == FE_TONEAREST);
}

TEST_CASE("up() bounds the exact value a round-to-nearest result stands for",
          "[interval][rounding]") {
    // For s = fl(x op y) >= 0, up(s) >= x op y, over the whole range (underflow included).
    Rng rng = make_rng(0x7004);
    for (int i = 0; i < cases; ++i) {
        const double x = std::fabs(random_double(rng)), y = std::fabs(random_double(rng));
        std::string msg;
        const double sum = x + y, prod = x * y, diff = std::fabs(x - y);
        if (std::isfinite(sum) && !(q(x) + q(y) <= q(up(sum))))
            msg = "sum";
        if (std::isfinite(prod) && std::isfinite(up(prod)) && !(q(x) * q(y) <= q(up(prod))))
            msg = "product";
        const Rational ed = q(x) < q(y) ? q(y) - q(x) : q(x) - q(y);
        if (!(ed <= q(up(diff))))
            msg = "difference";
        if (!msg.empty())
            msg +=
                ": x = " + algvor::test::fmt(x) + ", y = " + algvor::test::fmt(y) + case_header(i);
        CHECK(msg == "");
    }
}

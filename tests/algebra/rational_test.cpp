// Exact rationals (algebra/exact/rational.hpp): parse takes decimal text exactly and
// refuses malformed text without touching its output; from_double is the double's exact
// binary value; to_double_down / to_double_up are the neighbouring doubles, also for
// subnormals and beyond the double range. Oracles: integer arithmetic in fmpq, and
// nextafter.
#include "oracle.hpp"

#include "algebra/exact/rational.hpp"

#include <catch2/catch.hpp>

#include <cfloat>
#include <limits>
#include <stdexcept>

using namespace algvor;
using namespace algvor::test;

namespace {

Rational parsed(const std::string& text) {
    Rational r;
    REQUIRE(Rational::parse(text, r));
    return r;
}

/// 2^e exactly, for any e.
Rational pow2(int e) {
    Rational r(1);
    if (e >= 0)
        fmpq_mul_2exp(r.get(), r.get(), ulong(e));
    else
        fmpq_div_2exp(r.get(), r.get(), ulong(-e));
    return r;
}

Rational pow10(int e) {
    Rational r(1);
    for (int i = 0; i < (e < 0 ? -e : e); ++i)
        r = e < 0 ? r / Rational(10) : r * Rational(10);
    return r;
}

} // namespace

TEST_CASE("Rational::parse reads integers, fractions and decimals exactly", "[rational][parse]") {
    CHECK(parsed("0") == Rational(0));
    CHECK(parsed("-0") == Rational(0));
    CHECK(parsed("007") == Rational(7));
    CHECK(parsed("+12") == Rational(12));
    CHECK(parsed("0.1") == Rational(1, 10));
    CHECK(parsed("-2.5e-3") == Rational(-1, 400));
    CHECK(parsed("1.5e-3") == Rational(3, 2000));
    CHECK(parsed("1E+2") == Rational(100));
    CHECK(parsed("1e0") == Rational(1));
    CHECK(parsed(".5") == Rational(1, 2));
    CHECK(parsed("5.") == Rational(5));
    CHECK(parsed("3/6") == Rational(1, 2));
    CHECK(parsed("-3/6") == Rational(-1, 2));
    CHECK(parsed("0/5") == Rational(0));
    CHECK(parsed("123456789012345678901234567890") ==
          Rational(1234567890123456789L) * pow10(11) + Rational(1234567890));
    CHECK(parsed("0.30000000000000004") == Rational(30000000000000004L) * pow10(-17));
    CHECK(parsed("1e-400") == pow10(-400));
    CHECK(parsed("4.9406564584124654e-324") == Rational(49406564584124654L) * pow10(-340));
}

TEST_CASE("Rational::parse refuses malformed text and leaves its output alone",
          "[rational][parse]") {
    for (const std::string text :
         {"",    "+",   "-",     ".",     "e5",    "1e",  "1e+",   "1/0",  "-1/0",
          "1/",  "/2",  "1/-2",  "1/+2",  "1.2.3", " 1",  "1 ",    "0x10", "1e1234567",
          "inf", "nan", "1/2/3", "1.5/2", "1/2e3", "--1", "1_000", "1,5",  "1e2.5"}) {
        Rational r(42);
        INFO("text '" << text << "'");
        CHECK_FALSE(Rational::parse(text, r));
        CHECK(r == Rational(42));
    }
}

TEST_CASE("Rational::from_double is the exact binary value", "[rational][from_double]") {
    CHECK(Rational::from_double(0.0) == Rational(0));
    CHECK(Rational::from_double(-0.0) == Rational(0));
    CHECK(Rational::from_double(0.5) == Rational(1, 2));
    CHECK(Rational::from_double(-3.0) == Rational(-3));
    CHECK(Rational::from_double(0.1) == Rational(3602879701896397L) * pow2(-55));
    CHECK(Rational::from_double(0x1p-1074) == pow2(-1074));
    CHECK(Rational::from_double(-0x1p-1074) == Rational(0) - pow2(-1074));
    CHECK(Rational::from_double(DBL_MIN) == pow2(-1022));
    CHECK(Rational::from_double(DBL_MAX) == Rational((1L << 53) - 1) * pow2(971));
    CHECK_THROWS_AS(Rational::from_double(INFINITY), std::invalid_argument);
    CHECK_THROWS_AS(Rational::from_double(-INFINITY), std::invalid_argument);
    CHECK_THROWS_AS(Rational::from_double(std::numeric_limits<double>::quiet_NaN()),
                    std::invalid_argument);

    // m 2^e for random 53-bit m and every exponent range, subnormals included.
    Rng rng = make_rng(0x8001);
    for (int i = 0; i < 2000; ++i) {
        const long m = long(rng() >> 11) | 1; // odd: the representation is unique
        const int e = int(uniform_int(rng, -1126, 971));
        const double d = std::ldexp(double(m), e); // may round (subnormal) or be exact
        // Recover the exact m' 2^e' of d with frexp-free integer work: scale by 2^1126.
        const double back = std::ldexp(d, -e); // exact when no rounding happened
        std::string msg;
        if (double(m) == back && d != 0) {
            if (!(Rational::from_double(d) == Rational(m) * pow2(e)))
                msg = "exact value differs";
            if (!(Rational::from_double(-d) == Rational(-m) * pow2(e)))
                msg = "negative differs";
        }
        // In any case the value converts back to the same double.
        if (Rational::from_double(d).to_double_down() != d ||
            Rational::from_double(d).to_double_up() != d)
            msg = "does not convert back";
        if (!msg.empty())
            msg += ": m = " + std::to_string(m) + ", e = " + std::to_string(e) + case_header(i);
        CHECK(msg == "");
    }
}

TEST_CASE("to_double_down and to_double_up are the neighbouring doubles", "[rational][to_double]") {
    // Hand cases, including the subnormal range and beyond the double range.
    CHECK(Rational(1, 3).to_double_down() == 0x1.5555555555555p-2);
    CHECK(Rational(1, 3).to_double_up() == 0x1.5555555555556p-2);
    CHECK(Rational(-1, 3).to_double_down() == -0x1.5555555555556p-2);
    CHECK(Rational(-1, 3).to_double_up() == -0x1.5555555555555p-2);
    CHECK(Rational(0).to_double_down() == 0);
    CHECK(Rational(0).to_double_up() == 0);
    const Rational half_eta = pow2(-1075);
    CHECK(half_eta.to_double_down() == 0);
    CHECK(half_eta.to_double_up() == 0x1p-1074);
    CHECK((Rational(0) - half_eta).to_double_down() == -0x1p-1074);
    CHECK((Rational(0) - half_eta).to_double_up() == 0);
    const Rational tiny = pow10(-400);
    CHECK(tiny.to_double_down() == 0);
    CHECK(tiny.to_double_up() == 0x1p-1074);
    const Rational sub = Rational::from_double(0x1p-1070) + Rational(1, 3) * pow2(-1074);
    CHECK(sub.to_double_down() == 0x1p-1070);
    CHECK(sub.to_double_up() == 0x1p-1070 + 0x1p-1074);
    const Rational max = Rational::from_double(DBL_MAX);
    CHECK(max.to_double_down() == DBL_MAX);
    CHECK(max.to_double_up() == DBL_MAX);
    const Rational above = max + Rational(1);
    CHECK(above.to_double_down() == DBL_MAX);
    CHECK(above.to_double_up() == INFINITY);
    const Rational huge = pow10(400);
    CHECK(huge.to_double_down() == DBL_MAX);
    CHECK(huge.to_double_up() == INFINITY);
    CHECK((Rational(0) - huge).to_double_down() == -INFINITY);
    CHECK((Rational(0) - huge).to_double_up() == -DBL_MAX);

    // Random p/q of every size: down <= r <= up, equal iff r is a double, else adjacent.
    Rng rng = make_rng(0x8002);
    for (int i = 0; i < 3000; ++i) {
        Rational r = Rational(long(rng() >> uniform_int(rng, 1, 63)),
                              (unsigned long)(rng() >> uniform_int(rng, 1, 63)) | 1);
        r = r * pow2(int(uniform_int(rng, -1100, 1050)));
        if (coin(rng, 50))
            r = Rational(0) - r;
        const double lo = r.to_double_down(), hi = r.to_double_up();
        std::string msg;
        const bool lo_ok = lo == -INFINITY || (std::isfinite(lo) && Rational::from_double(lo) <= r);
        const bool hi_ok = hi == INFINITY || (std::isfinite(hi) && r <= Rational::from_double(hi));
        if (!lo_ok || !hi_ok) {
            msg = "not a bracket";
        } else if (lo == hi) {
            if (!(Rational::from_double(lo) == r))
                msg = "equal ends for a non-double";
        } else if (std::nextafter(lo, INFINITY) != hi) {
            msg = "ends not adjacent";
        } else if (std::isfinite(lo) && std::isfinite(hi) &&
                   (Rational::from_double(lo) == r || Rational::from_double(hi) == r)) {
            msg = "a double given as two different ends";
        }
        if (!msg.empty())
            msg += ": r = " + r.str() + ", down " + fmt(lo) + ", up " + fmt(hi) + case_header(i);
        CHECK(msg == "");
    }
}

TEST_CASE("Rational value semantics and arithmetic", "[rational]") {
    Rational a(6, 4);
    CHECK(a == Rational(3, 2));
    CHECK(a.str() == "3/2");
    CHECK(Rational(-4, 2).str() == "-2");
    CHECK(a.sign() == 1);
    CHECK((Rational(0) - a).sign() == -1);
    CHECK(Rational(0).sign() == 0);
    Rational b = a; // copy
    b = b + Rational(1, 2);
    CHECK(a == Rational(3, 2));
    CHECK(b == Rational(2));
    Rational c = std::move(b); // move
    CHECK(c == Rational(2));
    b = Rational(5); // the moved-from object is assignable
    CHECK(b == Rational(5));
    const Rational& same = c;
    c = same; // self-assignment
    CHECK(c == Rational(2));
    CHECK(a * c == Rational(3));
    CHECK(a / c == Rational(3, 4));
    CHECK(a - c == Rational(-1, 2));
    CHECK(Rational(1, 3) < Rational(1, 2));
    CHECK(Rational(1, 2) <= Rational(1, 2));
    CHECK_FALSE(Rational(1, 2) < Rational(1, 3));
    CHECK_THROWS_AS(Rational(1, 0ul), std::invalid_argument);

    const RationalArith ar;
    Rational r;
    ar.div_si(r, Rational(3), -6);
    CHECK(r == Rational(-1, 2));
    ar.half_sum(r, Rational(1, 3), Rational(1, 6));
    CHECK(r == Rational(1, 4));
    ar.combine(r, Rational(2), Rational(1, 4), Rational(6), Rational(3, 4));
    CHECK(r == Rational(5));
    ar.mul_si(r, Rational(1, 3), -9);
    CHECK(r == Rational(-3));
}

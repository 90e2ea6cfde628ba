// The enclosures of quadratic fields read from FLINT's terms (enclose_quadratic_terms,
// exact_affine_coefficients: src/fields/field.hpp) against the exact route they stand for:
// each coefficient's Rational::to_double_down/up from the dense grid, linear_family_key of
// that grid, and linear_forms' own numbering of the families (src/mesh/degenerate.hpp). On
// random polynomials of degree <= 2 in x and y whose coefficients are dyadic of every size
// (numerators of 1 to 200 bits, exponents from -1200 to 1200: the cut after 53 bits, the
// ends of the double range, multi-limb numerators), with a common odd factor (FLINT's content
// then has a numerator other than 1) and, for the fallback, non-dyadic ones.
#include "src/fields/field.hpp"
#include "src/mesh/degenerate.hpp"

#include <catch2/catch.hpp>

#include <flint/fmpz.h>

#include <random>
#include <string>

using namespace algvor;

namespace {

// A random nonzero dyadic N 2^-k, N of 1 to 200 bits, k in [-1200, 1200], times `factor`.
Rational random_dyadic(std::mt19937_64& rng, long factor) {
    fmpz_t n;
    fmpz_init(n);
    const int bits = 1 + int(rng() % 200);
    for (int b = 0; b < bits; b += 32) {
        fmpz_mul_2exp(n, n, 32);
        fmpz_add_ui(n, n, ulong(rng() & 0xffffffffu));
    }
    fmpz_fdiv_q_2exp(n, n, ulong((bits + 31) / 32 * 32 - bits));
    if (rng() % 3 == 0) // runs of ones and zeros: exact cuts, carries
        fmpz_set_ui(n, rng() % 2 ? (ulong(1) << (rng() % 63)) - 1 : ulong(1) << (rng() % 63));
    if (fmpz_is_zero(n))
        fmpz_one(n);
    fmpz_mul_si(n, n, factor);
    if (rng() % 2)
        fmpz_neg(n, n);
    Rational r;
    const long k = long(rng() % 2401) - 1200;
    fmpz_t d;
    fmpz_init(d);
    fmpz_one(d);
    if (k >= 0)
        fmpz_mul_2exp(d, d, ulong(k));
    else
        fmpz_mul_2exp(n, n, ulong(-k));
    fmpq_set_fmpz_frac(r.get(), n, d);
    fmpz_clear(n);
    fmpz_clear(d);
    return r;
}

Polynomial monomial(const Rational& c, int i, int j) {
    return Polynomial(2, c) * Polynomial::variable(2, 0).pow(unsigned(i)) *
           Polynomial::variable(2, 1).pow(unsigned(j));
}

std::string show(const Polynomial& f) {
    return f.str();
}

} // namespace

TEST_CASE("quadratic fields from FLINT's terms: the exact route's enclosures and keys",
          "[src][fields]") {
    std::mt19937_64 rng(20261224);
    int fast = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        const long factor = trial % 4 == 0 ? 1 : long(2 * (rng() % 1000) + 1);
        // Small exponents for a quarter of the trials: most coefficients in the double range.
        const bool small = trial % 4 == 1;
        Polynomial f(2);
        for (int j = 0; j <= 2; ++j)
            for (int i = 0; i <= 2; ++i)
                if (rng() % 3 != 0) {
                    Rational c = random_dyadic(rng, factor);
                    if (small)
                        c = Rational::from_double(std::ldexp(double(rng() % 4096) + 1, -8)) *
                            Rational(long(factor));
                    f = f + monomial(c, i, j);
                }
        if (trial % 50 == 0) // not dyadic: the function refuses (the caller's exact route)
            f = f + Polynomial(2, Rational(1, 3));
        INFO("f = " << show(f));
        Grid<Interval> power, dpower[2];
        std::string key;
        const Grid<Rational> q = f.dense();
        const bool ok = enclose_quadratic_terms(f, power, dpower, &key);
        if (trial % 50 == 0)
            CHECK(!ok);
        const std::array<Rational, 3> affine = exact_affine_coefficients(f);
        const Grid<Rational> q1 = f.dense({1, 1, 0});
        CHECK(affine[0] == q1.at(0, 0));
        CHECK(affine[1] == q1.at(1, 0));
        CHECK(affine[2] == q1.at(0, 1));
        if (!ok)
            continue;
        ++fast;
        REQUIRE(power.deg == q.deg);
        for (int j = 0; j <= q.deg[1]; ++j)
            for (int i = 0; i <= q.deg[0]; ++i) {
                const Rational& c = q.at(i, j);
                INFO("term " << i << "," << j << " = " << c.str());
                CHECK(power.at(i, j).lo == c.to_double_down());
                CHECK(power.at(i, j).hi == c.to_double_up());
            }
        for (int axis = 0; axis < 2; ++axis)
            for (int j = 0; j <= dpower[axis].deg[1]; ++j)
                for (int i = 0; i <= dpower[axis].deg[0]; ++i) {
                    const int si = axis == 0 ? i + 1 : i, sj = axis == 1 ? j + 1 : j;
                    const Rational c = si > q.deg[0] || sj > q.deg[1]
                                           ? Rational(0)
                                           : q.at(si, sj) * Rational(axis == 0 ? si : sj);
                    INFO("axis " << axis << " term " << i << "," << j << " = " << c.str());
                    CHECK(dpower[axis].at(i, j).lo == c.to_double_down());
                    CHECK(dpower[axis].at(i, j).hi == c.to_double_up());
                }
        CHECK(key == linear_family_key(q));
    }
    CHECK(fast > 1500); // the fast route was taken, not only its fallback
}

TEST_CASE("linear families: one numbering for make_fields and linear_forms, by exact terms",
          "[src][fields]") {
    // Quadratic parts equal exactly, or a 2^-60 apart (one double, the other not), reached by
    // the terms (dyadic) and by the dense grid (a non-dyadic or a cubic term elsewhere).
    const Rational one(1), near = Rational(1) + Rational(1, 1ul << 60), third(1, 3);
    const Polynomial x = Polynomial::variable(2, 0), y = Polynomial::variable(2, 1);
    const Polynomial fs_[] = {
        monomial(one, 2, 0) + monomial(one, 0, 2) + x,                      // 0: family A
        monomial(one, 2, 0) + monomial(one, 0, 2) + Polynomial(2, third),   // A (dense route)
        monomial(near, 2, 0) + monomial(one, 0, 2),                         // B
        monomial(near, 2, 0) + monomial(one, 0, 2) + monomial(third, 1, 0), // B (dense route)
        monomial(one, 2, 0) + monomial(near, 0, 2) + y,                     // C
        monomial(one, 3, 0) + monomial(one, 0, 2),                          // D (cubic)
        monomial(one, 2, 0) + monomial(one, 0, 2) - y,                      // A
    };
    Scene scene;
    scene.domain = {-2, 2, -2, 2};
    for (const Polynomial& f : fs_) {
        Site s;
        s.type = SiteType::polynomial;
        s.field = f;
        scene.sites.push_back(s);
    }
    const FieldSet made = make_fields(scene, false);
    const std::vector<int> want{0, 0, 1, 1, 2, 3, 0};
    for (std::size_t k = 0; k < want.size(); ++k)
        CHECK(made.fields[k]->affine().family == want[k]);
    // linear_forms from make_fields' numbering, and from its own keys (fields of no family).
    FieldSet plain;
    for (const Polynomial& f : fs_)
        plain.fields.push_back(std::make_unique<PolynomialField>(f));
    const LinearForms a = linear_forms(made), b = linear_forms(plain);
    CHECK(a.family == want);
    CHECK(b.family == want);
    for (std::size_t k = 0; k < want.size(); ++k)
        for (int t = 0; t < 3; ++t)
            CHECK(a.l(int(k))[std::size_t(t)] == b.l(int(k))[std::size_t(t)]);
}

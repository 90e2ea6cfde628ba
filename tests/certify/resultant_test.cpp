// Resultants, discriminants and gcds over Q: values computed by hand, Sylvester
// determinants built here and evaluated with fmpq_mat_det (an oracle independent of FLINT's
// resultant code), and identities on random polynomials.
#include "certify/exact/resultant.hpp"

#include "random_inputs.hpp"

#include <catch2/catch.hpp>

#include <flint/fmpq_mat.h>
#include <flint/fmpq_poly.h>

#include <vector>

using namespace algvor;
using namespace algvor::test;

namespace {

Polynomial P(const char* text, int nvars) {
    return Polynomial::parse(text, nvars);
}

/// det of the Sylvester matrix of f = sum f_i x^i (degree m) and g (degree n), m + n >= 1:
/// n shifted rows of f's coefficients from the leading one down, then m rows of g's.
Rational sylvester_det(const std::vector<Rational>& f, const std::vector<Rational>& g) {
    const slong m = slong(f.size()) - 1, n = slong(g.size()) - 1, size = m + n;
    fmpq_mat_t s;
    fmpq_mat_init(s, size, size);
    for (slong r = 0; r < n; ++r)
        for (slong i = 0; i <= m; ++i)
            fmpq_set(fmpq_mat_entry(s, r, r + i), f[std::size_t(m - i)].get());
    for (slong r = 0; r < m; ++r)
        for (slong i = 0; i <= n; ++i)
            fmpq_set(fmpq_mat_entry(s, n + r, r + i), g[std::size_t(n - i)].get());
    Rational d;
    fmpq_mat_det(d.get(), s);
    fmpq_mat_clear(s);
    return d;
}

/// Coefficients in x (index 0 of the first variable) of a polynomial, after substituting the
/// rationals `rest` for the other variables.
std::vector<Rational> coefficients_in_x(const Polynomial& f, const std::vector<Rational>& rest) {
    const Grid<Rational> d = f.dense();
    std::vector<Rational> c(std::size_t(d.deg[0]) + 1);
    for (int i2 = 0; i2 <= d.deg[2]; ++i2)
        for (int i1 = 0; i1 <= d.deg[1]; ++i1)
            for (int i0 = 0; i0 <= d.deg[0]; ++i0) {
                Rational term = d.at(i0, i1, i2);
                for (int k = 0; k < i1; ++k)
                    term = term * rest[0];
                for (int k = 0; k < i2; ++k)
                    term = term * rest[1];
                c[std::size_t(i0)] = c[std::size_t(i0)] + term;
            }
    return c;
}

Polynomial random_poly(std::mt19937_64& rng, int nvars, int max_deg) {
    auto deg = random_degrees(rng, nvars, max_deg);
    if (deg[0] == 0)
        deg[0] = 1; // positive degree in the eliminated variable
    return random_polynomial(rng, nvars, deg);
}

} // namespace

TEST_CASE("resultants computed by hand", "[certify][resultant]") {
    // Res_x(x^2 - y, x - 2) = (2)^2 - y.
    CHECK(resultant(P("x^2 - y", 2), P("x - 2", 2), 0) == P("4 - y", 2));
    // Eliminating y instead: Res_y(x^2 - y, x - 2) = x - 2 up to the sign (-1)^(1*0) = 1:
    // the Sylvester matrix of -y + x^2 (degree 1 in y) and x - 2 (degree 0) is [x - 2].
    CHECK(resultant(P("x^2 - y", 2), P("x - 2", 2), 1) == P("x - 2", 2));
    // Two circles x^2 + y^2 - 1 and (x - 1)^2 + y^2 - 1 meet where x = 1/2:
    // Res_y = (x^2 - 1 - ((x - 1)^2 - 1))^2 = (2x - 1)^2.
    CHECK(resultant(P("x^2 + y^2 - 1", 2), P("(x - 1)^2 + y^2 - 1", 2), 1) == P("(2*x - 1)^2", 2));
    // In three variables the result stays in three variables, z eliminated.
    const Polynomial r = resultant(P("x + z", 3), P("y - z^2", 3), 2);
    CHECK(r.nvars() == 3);
    CHECK(r == P("y - x^2", 3));
    // A constant: Res(c, g) = c^deg g.
    CHECK(resultant(P("3", 1), P("x^2 + 1", 1), 0) == P("9", 1));
}

TEST_CASE("univariate resultants equal the Sylvester determinant", "[certify][resultant]") {
    auto rng = test_rng(31);
    for (int trial = 0; trial < 60; ++trial) {
        const Polynomial f = random_poly(rng, 1, 6), g = random_poly(rng, 1, 6);
        INFO("f = " << f.str() << ", g = " << g.str());
        const Rational det = sylvester_det(coefficients_in_x(f, {}), coefficients_in_x(g, {}));
        CHECK(resultant(f, g, 0) == Polynomial(1, det));
    }
}

TEST_CASE("bivariate resultants specialise to Sylvester determinants", "[certify][resultant]") {
    auto rng = test_rng(32);
    int checked = 0;
    for (int trial = 0; trial < 30; ++trial) {
        const Polynomial f = random_poly(rng, 2, 3), g = random_poly(rng, 2, 3);
        INFO("f = " << f.str() << ", g = " << g.str());
        const Polynomial r = resultant(f, g, 0);
        for (int k = 0; k < 3; ++k) {
            const Rational y0(long(uniform_int(rng, -20, 20)),
                              (unsigned long)(uniform_int(rng, 1, 9)));
            const auto cf = coefficients_in_x(f, {y0}), cg = coefficients_in_x(g, {y0});
            // Specialisation commutes with the resultant when the leading coefficients survive.
            if (cf.back().sign() == 0 || cg.back().sign() == 0)
                continue;
            INFO("y = " << y0.str());
            const Rational at[2] = {Rational(0), y0};
            CHECK(r.evaluate(at) == sylvester_det(cf, cg));
            ++checked;
        }
    }
    CHECK(checked > 50);
}

TEST_CASE("resultants are multiplicative: Res(fg, h) = Res(f, h) Res(g, h)",
          "[certify][resultant]") {
    auto rng = test_rng(33);
    for (int nvars = 1; nvars <= 3; ++nvars)
        for (int trial = 0; trial < (nvars == 3 ? 4 : 10); ++trial) {
            const int max_deg = nvars == 1 ? 5 : nvars == 2 ? 3 : 2;
            const Polynomial f = random_poly(rng, nvars, max_deg),
                             g = random_poly(rng, nvars, max_deg);
            const Polynomial h = random_poly(rng, nvars, max_deg);
            const int var = uniform_int(rng, 0, nvars - 1);
            INFO("f = " << f.str() << ", g = " << g.str() << ", h = " << h.str() << ", var "
                        << var);
            CHECK(resultant(f * g, h, var) == resultant(f, h, var) * resultant(g, h, var));
            // Antisymmetry: Res(f, g) = (-1)^(deg f deg g) Res(g, f).
            const int sign = (f.degree(var) * g.degree(var)) % 2 ? -1 : 1;
            CHECK(resultant(f, g, var) == Polynomial(nvars, Rational(sign)) * resultant(g, f, var));
        }
}

TEST_CASE("a common factor makes the resultant vanish; gcd finds it", "[certify][resultant]") {
    auto rng = test_rng(34);
    for (int nvars = 1; nvars <= 3; ++nvars)
        for (int trial = 0; trial < 6; ++trial) {
            const int max_deg = nvars == 3 ? 2 : 3;
            const Polynomial f = random_poly(rng, nvars, max_deg),
                             g = random_poly(rng, nvars, max_deg);
            const Polynomial h = random_poly(rng, nvars, max_deg); // degree >= 1 in x
            INFO("f = " << f.str() << ", g = " << g.str() << ", h = " << h.str());
            CHECK(resultant(f * h, g * h, 0).is_zero());
            const Polynomial d = gcd(f * h, g * h);
            INFO("gcd = " << d.str());
            // h divides the gcd, and the gcd divides both products.
            Polynomial q(nvars);
            CHECK(fmpq_mpoly_divides(q.get(), d.get(), h.get(), d.ctx()));
            CHECK(fmpq_mpoly_divides(q.get(), (f * h).get(), d.get(), d.ctx()));
            CHECK(fmpq_mpoly_divides(q.get(), (g * h).get(), d.get(), d.ctx()));
        }
    CHECK(gcd(P("x^2 - 1", 1), P("x^2 + 2*x + 1", 1)) == P("x + 1", 1));
    CHECK(gcd(P("0", 2), P("0", 2)).is_zero());
}

TEST_CASE("discriminants", "[certify][resultant]") {
    CHECK(discriminant(P("x^2 - y", 2), 0) == P("4*y", 2));
    CHECK(discriminant(P("y*x^2 + 3*x - 2", 2), 0) == P("9 + 8*y", 2));
    // Cubic x^3 + p x + q: -4 p^3 - 27 q^2 (here p = y, q = 1).
    CHECK(discriminant(P("x^3 + y*x + 1", 2), 0) == P("-4*y^3 - 27", 2));
    // The identity lc(f) disc(f) = (-1)^(n(n-1)/2) Res(f, f') on random polynomials.
    auto rng = test_rng(35);
    for (int trial = 0; trial < 15; ++trial) {
        const int nvars = uniform_int(rng, 1, 2);
        const Polynomial f = random_poly(rng, nvars, 4);
        INFO("f = " << f.str());
        const int n = f.degree(0);
        Polynomial df(nvars), lc(nvars);
        fmpq_mpoly_derivative(df.get(), f.get(), 0, f.ctx());
        const ulong var_deg = ulong(n);
        slong vars[1] = {0};
        fmpq_mpoly_get_coeff_vars_ui(lc.get(), f.get(), vars, &var_deg, 1, f.ctx());
        const int sign = (n * (n - 1) / 2) % 2 ? -1 : 1;
        CHECK(lc * discriminant(f, 0) == Polynomial(nvars, Rational(sign)) * resultant(f, df, 0));
    }
}

TEST_CASE("elimination rejects invalid arguments", "[certify][resultant]") {
    CHECK_THROWS_AS(resultant(P("x", 1), P("x", 2), 0), std::invalid_argument);
    CHECK_THROWS_AS(resultant(P("x", 2), P("y", 2), 2), std::invalid_argument);
    CHECK_THROWS_AS(discriminant(P("x", 2), -1), std::invalid_argument);
    CHECK_THROWS_AS(gcd(P("x", 1), P("x", 3)), std::invalid_argument);
}

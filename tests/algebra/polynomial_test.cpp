// Exact polynomials (algebra/poly/polynomial.hpp): the checked parser (accepts the scene
// format exactly, rejects malformed text with a PolynomialError naming a column), str()
// round trips, evaluation, dense extraction and arithmetic against independent exact sums;
// TermReader against FLINT's own canonical coefficients.
#include "oracle.hpp"

#include "algebra/poly/polynomial.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>
#include <utility>

using namespace algvor;
using namespace algvor::test;

namespace {

Polynomial P(const std::string& text, int nvars) {
    return Polynomial::parse(text, nvars);
}
Polynomial C(int nvars, const Rational& c) {
    return Polynomial(nvars, c);
}
Polynomial X(int nvars) {
    return Polynomial::variable(nvars, 0);
}
Polynomial Y(int nvars) {
    return Polynomial::variable(nvars, 1);
}
Polynomial Z(int nvars) {
    return Polynomial::variable(nvars, 2);
}

/// What parse says about text: "" when it parses, the PolynomialError's message when it
/// refuses, or a note about any other exception.
std::string parse_error(const std::string& text, int nvars) {
    try {
        (void)Polynomial::parse(text, nvars);
        return "";
    } catch (const PolynomialError& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("not a PolynomialError: ") + e.what();
    }
}

/// sum_k a_k x^k from the dense grid, by explicit powers: an evaluation that shares nothing
/// with FLINT.
Rational dense_value(const Grid<Rational>& g, const std::array<Rational, max_vars>& x) {
    Rational sum;
    for (int i2 = 0; i2 <= g.deg[2]; ++i2)
        for (int i1 = 0; i1 <= g.deg[1]; ++i1)
            for (int i0 = 0; i0 <= g.deg[0]; ++i0) {
                Rational term = g.at(i0, i1, i2);
                const int k[max_vars] = {i0, i1, i2};
                for (std::size_t a = 0; a < std::size_t(g.nvars); ++a)
                    for (int j = 0; j < k[a]; ++j)
                        term = term * x[a];
                sum = sum + term;
            }
    return sum;
}

std::array<Rational, max_vars> random_point(Rng& rng) {
    std::array<Rational, max_vars> x;
    for (auto& v : x)
        v = Rational(uniform_int(rng, -50, 50), (unsigned long)uniform_int(rng, 1, 16));
    return x;
}

} // namespace

TEST_CASE("parse accepts the scene format and reads numbers exactly", "[polynomial][parse]") {
    const Polynomial x = X(2), y = Y(2);
    const Polynomial one = C(2, 1), half = C(2, Rational(1, 2));
    CHECK(P("(x-1)^2 + 2*(y+0.5)^4", 2) == (x - one).pow(2) + C(2, 2) * (y + half).pow(4));
    CHECK(P("0.1", 1) == C(1, Rational(1, 10)));
    CHECK(P("0.1*x", 1) == C(1, Rational(1, 10)) * X(1));
    CHECK(P("1.5e-3", 1) == C(1, Rational(3, 2000)));
    CHECK(P("1.5E+3*y", 2) == C(2, 1500) * y);
    CHECK(P("2.5e2", 1) == C(1, 250));
    CHECK(P(".5 + 5.", 1) == C(1, Rational(11, 2)));
    CHECK(P("3/6*x - 7/3", 1) == C(1, Rational(1, 2)) * X(1) - C(1, Rational(7, 3)));
    CHECK(P("x^4.0", 1) == X(1).pow(4));
    CHECK(P("x^4.000 - x^0", 1) == X(1).pow(4) - C(1, 1));
    CHECK(P("  x ^ 2 *\ty  ", 2) == x * x * y);
    CHECK(P("-(x - y) + 1", 2) == y - x + one);
    CHECK(P("x*y*z - z^2", 3) == X(3) * Y(3) * Z(3) - Z(3).pow(2));
    CHECK(P("2^3", 1) == C(1, 8));
    CHECK(P("(((x)))", 1) == X(1));
    CHECK(P("0", 2).is_zero());
    CHECK(P("x - x", 2).is_zero());
    CHECK(P("x^48", 1) == X(1).pow(48)); // the degree cap itself is allowed
    CHECK(P("0.000000000000000000001", 1) == C(1, Rational(1)) * P("1e-21", 1));
}

TEST_CASE("parse takes a sign after a binary operator as the sign of the next factor",
          "[polynomial][parse]") {
    const Polynomial x = X(2), y = Y(2);
    CHECK(P("x*-2", 2) == C(2, -2) * x);
    CHECK(P("x - -y", 2) == x + y);
    CHECK(P("x + -y", 2) == x - y);
    CHECK(P("x*+y", 2) == x * y);
    CHECK(P("x + +1", 1) == X(1) + C(1, 1));   // refused before this fix
    CHECK(P("2*-x^2", 2) == C(2, -2) * x * x); // the power binds tighter than the sign
    CHECK(P("y^2*-x^3*-1", 2) == y * y * x.pow(3));
    CHECK(P("(z+1)*-(z-1)", 3) == C(3, 1) - Z(3).pow(2));
    CHECK(P("x*--2", 2) == C(2, 2) * x);
    CHECK_THROWS_AS(P("x*-", 2), PolynomialError);
    CHECK_THROWS_AS(P("x^-2", 2), PolynomialError); // still no negative exponent
}

TEST_CASE("parse refuses malformed text with a PolynomialError naming the column",
          "[polynomial][parse]") {
    struct Bad {
        std::string text;
        int nvars;
        int column; // 0: any column
    };
    const std::vector<Bad> bad = {
        {"2x", 1, 2},            // implicit multiplication
        {"x^^2", 1, 3},          //
        {"x^-1", 1, 3},          // negative exponent
        {"x^1.5", 1, 5},         // non-integer exponent
        {"x^", 1, 3},            //
        {"(x+1", 1, 5},          // missing ')'
        {"x + z", 2, 5},         // z in 2 variables
        {"y", 1, 1},             // y in 1 variable
        {"", 2, 1},              //
        {"   ", 2, 4},           //
        {"x +", 2, 4},           //
        {"x*", 2, 3},            //
        {"x y", 2, 3},           //
        {"1/0", 1, 1},           // zero denominator
        {"1..2*x", 1, 1},        // malformed number
        {"1e*x", 1, 1},          //
        {"((x+y)^40)^40", 2, 0}, // degree cap, before FLINT expands it
        {"x^49", 1, 0},          //
        {"x^48*x", 1, 0},        //
        {"sin(x)", 1, 1},        // unknown names
        {"xy", 2, 2},            //
        {"x2", 1, 2},            //
        {"e", 1, 1},             //
        {"x/2", 1, 2},           // '/' only inside a number
        {"x)", 1, 2},            //
        {"2(x)", 1, 2},          //
        {"x^2^3", 1, 4},         //
    };
    for (const auto& b : bad) {
        const std::string msg = parse_error(b.text, b.nvars);
        INFO("text '" << b.text << "' in " << b.nvars << " variables: " << msg);
        CHECK(!msg.empty());
        CHECK(msg.find("not a PolynomialError") == std::string::npos);
        if (b.column > 0)
            CHECK(msg.find("column " + std::to_string(b.column)) != std::string::npos);
        else
            CHECK(msg.find("column ") != std::string::npos);
    }
}

TEST_CASE("parse errors say what is wrong", "[polynomial][parse]") {
    CHECK(parse_error("2x", 1).find("implicit multiplication") != std::string::npos);
    CHECK(parse_error("2(x+1)", 1).find("implicit multiplication") != std::string::npos);
    CHECK(parse_error("(x+1", 1).find("missing ')'") != std::string::npos);
    CHECK(parse_error("x^1.5", 1).find("non-negative integer") != std::string::npos);
    CHECK(parse_error("z", 2).find("variable z") != std::string::npos);
    CHECK(parse_error("1/0", 1).find("malformed number") != std::string::npos);
}

TEST_CASE("parse refuses a degree beyond the cap in one variable with a column",
          "[polynomial][parse]") {
    // Below the checker's total-degree bound (48 per variable times nvars) but above 48 in x:
    // FLINT expands it and the late check's message names no column.
    for (const std::string text : {"x^30*x^30", "(x+1)^48*(x-1)^48", "x^48*y*x"}) {
        const std::string msg = parse_error(text, 2);
        INFO("text '" << text << "': " << msg);
        CHECK(!msg.empty());
        CHECK(msg.find("column ") != std::string::npos);
    }
}

TEST_CASE("str() parses back to an equal polynomial", "[polynomial][parse]") {
    Rng rng = make_rng(0x9001);
    for (int i = 0; i < 300; ++i) {
        RandomPolyOptions opt;
        opt.max_deg = 6;
        const Grid<Rational> g = random_power(rng, opt);
        const Polynomial p = polynomial_from_dense(g);
        const std::string text = p.str();
        std::string msg = parse_error(text, p.nvars());
        if (msg.empty() && !(Polynomial::parse(text, p.nvars()) == p))
            msg = "parses to another polynomial";
        if (!msg.empty())
            msg += "\ntext " + text + case_header(i);
        CHECK(msg == "");
    }
}

TEST_CASE("evaluate matches hand-computed and independently summed values",
          "[polynomial][evaluate]") {
    const Polynomial p = P("(x-1)^2 + 2*(y+0.5)^4", 2);
    const Rational a[2] = {Rational(3), Rational(1, 2)};
    CHECK(p.evaluate(a) == Rational(6)); // 2^2 + 2 * 1^4
    const Rational b[2] = {Rational(1, 3), Rational(-1, 2)};
    CHECK(p.evaluate(b) == Rational(4, 9)); // (-2/3)^2 + 0
    const Rational c[3] = {Rational(2), Rational(3), Rational(5)};
    CHECK(P("x*y*z - z^2", 3).evaluate(c) == Rational(5));
    const Rational d[1] = {Rational(1, 10)};
    CHECK(P("1e3*x^3 - 0.1", 1).evaluate(d) == Rational(9, 10));

    Rng rng = make_rng(0x9002);
    for (int i = 0; i < 200; ++i) {
        const Grid<Rational> g = random_power(rng);
        const Polynomial q = polynomial_from_dense(g);
        const auto x = random_point(rng);
        const Rational got = q.evaluate(x.data()), want = dense_value(g, x);
        std::string msg;
        if (!(got == want))
            msg = got.str() + " != " + want.str() + "\n" + q.str() + case_header(i);
        CHECK(msg == "");
    }
}

TEST_CASE("dense, degree and arithmetic agree with the coefficients", "[polynomial]") {
    Rng rng = make_rng(0x9003);
    for (int i = 0; i < 200; ++i) {
        const Grid<Rational> g = random_power(rng);
        const Polynomial p = polynomial_from_dense(g);
        std::string msg;
        // degree(var): the highest exponent with a nonzero coefficient.
        std::array<int, max_vars> deg{0, 0, 0};
        for (int i2 = 0; i2 <= g.deg[2]; ++i2)
            for (int i1 = 0; i1 <= g.deg[1]; ++i1)
                for (int i0 = 0; i0 <= g.deg[0]; ++i0)
                    if (g.at(i0, i1, i2).sign() != 0) {
                        deg[0] = std::max(deg[0], i0);
                        deg[1] = std::max(deg[1], i1);
                        deg[2] = std::max(deg[2], i2);
                    }
        for (int a = 0; a < g.nvars; ++a)
            if (p.degree(a) != deg[std::size_t(a)])
                msg = "degree(" + std::to_string(a) + ") wrong";
        // dense at the grid's degrees gives the grid back.
        if (msg.empty())
            msg = equality_failure(p.dense(g.deg), g);
        // Arithmetic is a ring homomorphism to values.
        const Polynomial q = polynomial_from_dense(random_power(rng, {g.nvars, g.nvars, 3, false}));
        const auto x = random_point(rng);
        const Rational px = p.evaluate(x.data()), qx = q.evaluate(x.data());
        if (!((p + q).evaluate(x.data()) == px + qx))
            msg = "p + q";
        if (!((p - q).evaluate(x.data()) == px - qx))
            msg = "p - q";
        if (!((p * q).evaluate(x.data()) == px * qx))
            msg = "p q";
        if (!(q.pow(3).evaluate(x.data()) == qx * qx * qx))
            msg = "q^3";
        if (!(p - p).is_zero())
            msg = "p - p is not zero";
        if (!msg.empty())
            msg += "\np = " + p.str() + "\nq = " + q.str() + case_header(i);
        CHECK(msg == "");
    }
}

TEST_CASE("polynomials copy, move and assign across variable counts", "[polynomial]") {
    Polynomial a = P("x^2 + y", 2);
    const Polynomial b = P("x*y*z + 1", 3);
    Polynomial c = b; // copy
    CHECK(c == b);
    a = c; // copy-assign from 3 to 2 variables
    CHECK(a.nvars() == 3);
    CHECK(a == b);
    Polynomial d = P("x - 1/3", 1);
    a = std::move(d); // move-assign from 1 to 3 variables
    CHECK(a.nvars() == 1);
    CHECK(a == P("x - 1/3", 1));
    Polynomial e(std::move(a));
    CHECK(e == P("x - 1/3", 1));
    a = e; // the moved-from object is usable again
    CHECK(a == e);
    CHECK_FALSE(P("x", 1) == P("x", 2)); // different variable counts never compare equal
}

TEST_CASE("polynomial contracts are checked", "[polynomial][contract]") {
    CHECK_THROWS_AS(Polynomial(0), std::invalid_argument);
    CHECK_THROWS_AS(Polynomial(4), std::invalid_argument);
    CHECK_THROWS_AS(Polynomial::variable(2, 2), std::invalid_argument);
    CHECK_THROWS_AS(Polynomial::variable(2, -1), std::invalid_argument);
    CHECK_THROWS_AS(X(1) + X(2), std::invalid_argument);
    CHECK_THROWS_AS(X(1) - X(2), std::invalid_argument);
    CHECK_THROWS_AS(X(1) * X(3), std::invalid_argument);
    CHECK(Polynomial(2).is_zero());
    CHECK(Polynomial(2).degree(0) == 0);
    CHECK(Polynomial(2).dense().c.size() == 1);
}

TEST_CASE("TermReader reads each term's coefficient as FLINT's canonical one",
          "[polynomial][terms]") {
    // Dyadic contents (the power-of-two route, shared powers of two of every size) and
    // others, in 2 and 3 variables.
    const char* texts[] = {
        "x^2 + y^2 - 2*x + 1",      "3/4*x^2 - 5/8*x*y + 7/1024",
        "6*x - 10*y + 4",           "1/3*x^2 + 2/9*y + 5",
        "x^3*y - 1/4096*y^2 + 3/2", "0",
        "-12/7*x*y*z + z^2 - 1",    "2^40*2^30*x + 3/2^45*(1/2)^45*y - ((1/2)^40)^5"};
    for (const char* t : texts) {
        for (int nvars : {2, 3}) {
            if (nvars == 2 && std::string(t).find('z') != std::string::npos)
                continue;
            const Polynomial f = P(t, nvars);
            INFO(t << " in " << nvars << " variables");
            TermReader r(f);
            const fmpq_mpoly_struct* A = f.get();
            REQUIRE(r.length() == fmpq_mpoly_length(A, f.ctx()));
            const bool dyadic =
                fmpz_val2(fmpq_denref(A->content)) + 1 == fmpz_bits(fmpq_denref(A->content));
            CHECK((r.dyadic_exponent() >= 0) == dyadic);
            for (slong i = 0; i < r.length(); ++i) {
                Rational c;
                fmpq_mpoly_get_term_coeff_fmpq(c.get(), A, i, f.ctx());
                CHECK(r.coefficient(i) == c);
                CHECK(fmpq_is_canonical(r.coefficient(i).get()));
                CHECK(r.log2_bits(i) == slong(fmpz_bits(fmpq_numref(c.get()))) -
                                            slong(fmpz_bits(fmpq_denref(c.get()))));
                Rational n; // numerator / cden is the coefficient
                fmpq_set_fmpz_frac(n.get(), r.numerator(i), fmpq_denref(A->content));
                CHECK(n == c);
                ulong e[3], g[3];
                r.exponents(i, e);
                fmpq_mpoly_get_term_exp_ui(g, A, i, f.ctx());
                for (int v = 0; v < nvars; ++v)
                    CHECK(e[v] == g[v]);
            }
        }
    }
}

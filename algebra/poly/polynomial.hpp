// Exact polynomials in x, y (and z) with rational coefficients: a thin owner of FLINT's
// fmpq_mpoly, used for the inputs of algvor and for exact work.
//
// Contract
// - A `Polynomial` has 1, 2 or 3 variables named x, y, z (in that order) and exact rational
//   coefficients. Arithmetic is exact.
// - `parse` accepts the scene format's polynomial text (FORMATS.md): numbers (integers,
//   decimals with optional exponent, p/q), the variables, + - * ^ with non-negative integer
//   exponents, parentheses, blanks; no implicit multiplication. Decimals are taken exactly
//   (0.1 is 1/10). The text is tokenised and checked here, so that an error names the place;
//   the checked text, with decimals rewritten as fractions, goes to FLINT's parser.
//   Errors throw `PolynomialError` with a message naming the 1-based column.
#pragma once

#include "algebra/bernstein/grid.hpp"
#include "algebra/exact/rational.hpp"

#include <flint/fmpq_mpoly.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace algvor {

struct PolynomialError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class Polynomial {
  public:
    explicit Polynomial(int nvars = 2);
    Polynomial(int nvars, const Rational& constant);
    static Polynomial variable(int nvars, int var);
    static Polynomial parse(const std::string& text, int nvars);

    Polynomial(const Polynomial& o);
    Polynomial(Polynomial&& o) noexcept;
    Polynomial& operator=(const Polynomial& o);
    Polynomial& operator=(Polynomial&& o) noexcept;
    ~Polynomial();

    int nvars() const { return nvars_; }
    /// Degree in variable `var` (0 for the zero polynomial).
    int degree(int var) const;
    bool is_zero() const;
    /// Monomial coefficients as a dense grid over the per-variable degrees (at least `min_deg`).
    Grid<Rational> dense(std::array<int, max_vars> min_deg = {0, 0, 0}) const;
    /// Exact value at a rational point (nvars coordinates).
    Rational evaluate(const Rational* point) const;
    std::string str() const;

    friend Polynomial operator+(const Polynomial& a, const Polynomial& b);
    friend Polynomial operator-(const Polynomial& a, const Polynomial& b);
    friend Polynomial operator*(const Polynomial& a, const Polynomial& b);
    Polynomial pow(unsigned e) const;
    /// p(images[0], ..., images[nvars - 1]): each variable replaced by a polynomial, all of
    /// them in one number of variables, the result's (FLINT's fmpq_mpoly_compose_fmpq_mpoly).
    Polynomial compose(std::vector<Polynomial>& images) const;
    friend bool operator==(const Polynomial& a, const Polynomial& b);

    fmpq_mpoly_struct* get() { return p_; }
    const fmpq_mpoly_struct* get() const { return p_; }
    /// The FLINT context shared by every polynomial in `nvars` variables.
    static const fmpq_mpoly_ctx_struct* context(int nvars);
    const fmpq_mpoly_ctx_struct* ctx() const { return context(nvars_); }

  private:
    int nvars_;
    fmpq_mpoly_t p_;
};

/// A polynomial's terms read in place, as FLINT stores them: term i's coefficient is the
/// content cnum / cden (a canonical fraction) times an integer z_i. `numerator` gives
/// cnum z_i, over cden, without the gcd that its canonical fraction costs
/// (fmpq_mpoly_get_term_coeff_fmpq, about 1.6K instructions a term). Terms in FLINT's order
/// (lex, x > y > z, highest first). The polynomial must outlive the reader, unchanged.
class TermReader {
  public:
    explicit TermReader(const Polynomial& f);
    ~TermReader();
    TermReader(const TermReader&) = delete;
    TermReader& operator=(const TermReader&) = delete;

    slong length() const { return A_->zpoly->length; }
    /// Term i's exponents (nvars of them).
    void exponents(slong i, ulong* e) const;
    /// k when cden = 2^k (every coefficient dyadic, as in scenes of doubles), else -1.
    slong dyadic_exponent() const { return k_; }
    /// cnum z_i (valid until the next call).
    const fmpz* numerator(slong i);
    /// Term i's coefficient, canonical.
    Rational coefficient(slong i) const;
    /// bits(p) - bits(q) of term i's coefficient p / q in lowest terms (so log2 |p / q|
    /// within 1).
    slong log2_bits(slong i);

  private:
    const fmpq_mpoly_struct* A_;
    const fmpz_mpoly_ctx_struct* zctx_;
    slong k_;
    fmpz_t n_; ///< numerator's scratch
};

} // namespace algvor

// Exact elimination over Q: resultants, discriminants and gcds of polynomials in x, y, z.
//
// Contract
// - Everything is exact (FLINT's fmpq_mpoly). The inputs share their number of variables
//   (1..3); results are polynomials in that same number of variables, the eliminated one
//   simply absent.
// - `resultant(f, g, var)` is the determinant of the Sylvester matrix of f and g seen as
//   polynomials in x_var of degrees deg_var f and deg_var g, with coefficients in the other
//   variables. So Res_x(x^2 - y, x - 2) = 4 - y, and Res(fg, h) = Res(f, h) Res(g, h). It
//   vanishes exactly when f and g have a common factor of positive degree in x_var, or both
//   leading coefficients in x_var vanish (at the point of the other variables considered).
// - `discriminant(f, var)` is FLINT's: (-1)^(n(n-1)/2) Res(f, df/dx_var) / lc(f), n = deg_var
//   f; for a x^2 + b x + c it is b^2 - 4 a c.
// - `gcd(f, g)` is the greatest common divisor, normalised by FLINT (leading coefficient 1 in
//   its lex order); gcd(0, 0) = 0.
// - Invalid arguments (different numbers of variables, var outside 0..nvars-1) throw
//   std::invalid_argument. When FLINT reports failure (it may, e.g. when exponents overflow
//   its packing), `EliminationError` is thrown: never a wrong answer.
#pragma once

#include "algebra/poly/polynomial.hpp"

#include <stdexcept>

namespace algvor {

struct EliminationError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Res_{x_var}(f, g).
Polynomial resultant(const Polynomial& f, const Polynomial& g, int var);
/// Disc_{x_var}(f).
Polynomial discriminant(const Polynomial& f, int var);
/// gcd(f, g) over Q, made monic by FLINT.
Polynomial gcd(const Polynomial& f, const Polynomial& g);

} // namespace algvor

// Implicit equations of offset curves, exactly over Q: the distance fields of circles,
// ellipses and curves given by support functions, as polynomials g(x, y, z) whose zero set
// contains every point (x, y) at signed distance z from the curve (the paper's Section 3.3).
//
// Contract
// - Everything is exact (FLINT). Results are polynomials in x, y, z (3 variables), squarefree,
//   with every factor of positive degree in z (a factor free of z would vanish for all z on a
//   whole curve of the plane and carries no distance); their scale is FLINT's canonical one.
// - `circle_offset`: (x - cx)^2 + (y - cy)^2 - (z + r)^2. Its roots in z at q are -r +- |q - c|;
//   the signed distance |q - c| - r is the larger.
// - `ellipse_offset`: the ellipse c + R (a cos t, b sin t), R the rotation with cosine `rc`
//   and sine `rs` (rc^2 + rs^2 = 1 is required, so that R is a rotation exactly), a >= b > 0.
//   Derived from the rational parametrization P(s) = (a (1 - s^2), 2 b s) / (1 + s^2) as
//   Res_s(N, D): N the normal condition (q - P(s)) . P'(s) = 0 and D = |q - P(s)|^2 - z^2,
//   both cleared of denominators, then its factors free of z dropped and the rest made
//   squarefree. It is even in z (the squared distance is what is eliminated): its roots at q
//   are +- |q - P(s)| for every foot s of a normal through q, so the signed distance is one of
//   them but not simply the smallest or largest (see src/fields/implicit.hpp for which).
//   For a == b (a circle) the result is circle_offset(c, a): the two equations then share the
//   factor 1 + s^2 and their resultant vanishes identically.
//   Degrees found (tests/certify/implicitize_test.cpp checks them): 8 in z (4 in z^2), 8 in x
//   and y together, for a > b; the paper's "degree 4 in z" counts z^2.
// - `support_offset`: the convex curve with centre c and support function
//   h(t) = f0 + sum_k (f(2k-1) cos kt + f(2k) sin kt) (FORMATS.md), K the highest harmonic
//   present (at least 1). With n(t) = (cos t, sin t) the signed distance is
//   max_t phi(t), phi(t) = n(t) . (q - c) - h(t), and every critical value of phi is a root:
//   g = Res_s(A, B), A = (z - phi) (1 + s^2)^K and B = phi' (1 + s^2)^K after s = tan(t/2).
//   The Sylvester matrix is taken at the formal degree 2K in s, so the direction t = pi
//   (s at infinity) is included. Degree 2K in z (before removing factors), at most 2K in x, y.
//   Convexity is not checked here (the scene does it: h + h'' > 0).
// - Invalid arguments (a < b, b <= 0, r < 0, rc^2 + rs^2 != 1, an even-length or empty
//   fourier list) throw std::invalid_argument; FLINT failures throw EliminationError.
#pragma once

#include "algebra/exact/rational.hpp"
#include "algebra/poly/polynomial.hpp"
#include "certify/exact/resultant.hpp"

#include <vector>

namespace algvor {

Polynomial circle_offset(const Rational& cx, const Rational& cy, const Rational& r);

Polynomial ellipse_offset(const Rational& cx, const Rational& cy, const Rational& a,
                          const Rational& b, const Rational& rc, const Rational& rs);

Polynomial support_offset(const Rational& cx, const Rational& cy,
                          const std::vector<Rational>& fourier);

/// Bisector polynomials, for meshing pairs that involve implicit fields (not used by the
/// meshing yet): polynomials in x, y (2 variables) whose zero set contains the bisector.
/// - of two implicit fields: Res_z(g_a, g_b), squarefree, its constant factor dropped. It also
///   vanishes where other roots of g_a and g_b agree (spurious branches: a caller keeps only
///   the points where the value enclosures of both fields agree).
/// - of an implicit and an explicit field: g(x, y, f(x, y)), squarefree.
/// Degrees found (x and y each): circle-circle 2 (the hyperbola; the resultant is its
/// square), ellipse-circle 12, support (K = 2)-circle 10, ellipse-point field 16,
/// ellipse-ellipse 28 (about 2 s).
/// EliminationError when the result vanishes identically (g_a, g_b share a factor) or FLINT
/// fails; std::invalid_argument for wrong variable counts.
Polynomial bisector_polynomial(const Polynomial& ga, const Polynomial& gb);
Polynomial bisector_polynomial_explicit(const Polynomial& g, const Polynomial& f);

/// The largest k with f(2k-1) or f(2k) nonzero, at least 1: the highest harmonic of h.
int support_harmonics(const std::vector<Rational>& fourier);

/// The coefficients, in s, of the trigonometric polynomial
/// u0 + sum_k (u(2k-1) cos kt + u(2k) sin kt) times (1 + s^2)^K, s = tan(t/2):
/// a polynomial of degree <= 2K in s, whose value at s is (1 + s^2)^K times the trigonometric
/// polynomial at t = 2 atan(s), and whose coefficient of s^(2K) is its value at t = pi.
std::vector<Rational> trig_to_rational(const std::vector<Rational>& u, int K);

/// True when the trigonometric polynomial above is > 0 for every t, proved exactly (no real
/// root of the rational form by Sturm's theorem, a positive value at t = 0, and a positive
/// value at t = pi). Used for the convexity of support curves: h + h'' > 0.
bool trig_positive(const std::vector<Rational>& u);

} // namespace algvor

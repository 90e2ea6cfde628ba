// Exact real algebraic points of the plane: isolated common zeros of two polynomials in x, y
// over Q, described canonically, and exact signs of polynomials at them.
//
// Contract
// - An `AlgebraicPoint` p* = (x*, y*) holds, per coordinate, the monic minimal polynomial m
//   over Q of the coordinate, its index among the real roots of m (ascending, from 0), and an
//   isolating interval [lo, hi] with dyadic ends (m has exactly that one root in it, a sign
//   change of m certifies it; lo == hi for a rational coordinate). `key()` is (m_x, index_x,
//   m_y, index_y) as text: two points are equal exactly when their keys are, whichever way
//   each was found.
// - One coordinate, the base, generates the field: the other is rep(base), rep in Q[t] of
//   degree < deg m_base. A polynomial P(x, y) at p* is therefore an element of
//   Q(base) = Q[t]/(m_base), and P(p*) = 0 exactly when P(x, y) with the other coordinate
//   replaced by rep(t) is 0 modulo m_base (m_base is irreducible).
// - `sign(P)`: the sign of P(p*), exact: 0 is proved in Q[t]/(m_base); a nonzero element is a
//   nonzero number, whose sign comes from Arb on the base's isolating interval, bisected
//   (exactly) until the ball excludes 0. `compare(axis, v)` is sign(coordinate - v), exact the
//   same way. Both give 2 (undecided) past `max_steps` bisections: never a wrong sign.
// - `common_zeros(f, g, box)` (box = {x0, x1, y0, y1}, closed): points of the box where f and g
//   vanish. For each real root x* in [x0, x1] of an irreducible factor of Res_y(f, g) the gcd
//   of f(x*, y) and g(x*, y) over Q(x*) is computed (Euclid in Q(x*)[y]); where it is linear,
//   its root y* = rep(x*) is the only common zero above x*, and it is returned if it lies in
//   [y0, y1]. Where no linear gcd settles a root (gcd of degree >= 2, or Res_y(f, g) = 0), the
//   same is done with x and y exchanged. Each returned point is proved: m(x*) = 0 with a
//   certified sign change, and f, g reduce to 0 in Q(x*). Points can be missing (f, g with a
//   common factor, or both directions non-linear); `complete` is false then. Duplicates (the
//   same key) are returned once. Cost grows fast with the degree of the resultant (factoring,
//   root isolation, arithmetic in Q(x*)): a direction whose resultant has degree above
//   `max_resultant_degree` (bounded first by the product of the total degrees) is not tried
//   (incomplete). l_8 bisectors give degree 49, l_16 ones 225. Nor is a root of an
//   irreducible factor of degree above 16 (Euclid over that field grows too costly: minutes
//   for near-degenerate l_8 sites); and where f and g both lack the eliminated variable,
//   the direction is settled only if they have no common factor (their Res is 1).
// - FLINT's elimination failures throw EliminationError (certify/exact/resultant.hpp).
#pragma once

#include "algebra/exact/rational.hpp"
#include "algebra/poly/polynomial.hpp"

#include <flint/fmpq_poly.h>

#include <array>
#include <string>
#include <vector>

namespace algvor {

/// A univariate polynomial over Q (FLINT fmpq_poly) as a value type.
class QPoly {
  public:
    QPoly() { fmpq_poly_init(p_); }
    QPoly(const QPoly& o) {
        fmpq_poly_init(p_);
        fmpq_poly_set(p_, o.p_);
    }
    QPoly(QPoly&& o) noexcept {
        fmpq_poly_init(p_);
        fmpq_poly_swap(p_, o.p_);
    }
    QPoly& operator=(const QPoly& o) {
        fmpq_poly_set(p_, o.p_);
        return *this;
    }
    QPoly& operator=(QPoly&& o) noexcept {
        fmpq_poly_swap(p_, o.p_);
        return *this;
    }
    ~QPoly() { fmpq_poly_clear(p_); }

    fmpq_poly_struct* get() { return p_; }
    const fmpq_poly_struct* get() const { return p_; }
    long degree() const { return long(fmpq_poly_degree(p_)); } ///< -1 for 0
    bool is_zero() const { return fmpq_poly_is_zero(p_) != 0; }
    std::string str() const;

  private:
    fmpq_poly_t p_;
};

struct AlgebraicCoordinate {
    QPoly m;         ///< monic, irreducible over Q
    int index = 0;   ///< among the real roots of m, ascending
    Rational lo, hi; ///< the root is the only one of m in [lo, hi]; lo == hi if deg m == 1
};

class AlgebraicPoint {
  public:
    std::array<AlgebraicCoordinate, 2> c; ///< x*, y*
    int base = 0;                         ///< the coordinate that generates the field
    QPoly rep;                            ///< c[1 - base] = rep(c[base])

    std::string key() const;
    /// sign(coordinate `axis` - v): -1, 0, 1, or 2 if undecided within max_steps bisections.
    int compare(int axis, const Rational& v, int max_steps = 4000) const;
    /// sign of P(x*, y*) (P in 2 variables): -1, 0, 1, or 2 if undecided.
    int sign(const Polynomial& P, int max_steps = 4000) const;
    /// Doubles near x*, y* (the midpoints of the isolating intervals, or the rational
    /// coordinate rounded down).
    std::array<double, 2> approx() const;
};

std::vector<AlgebraicPoint> common_zeros(const Polynomial& f, const Polynomial& g,
                                         const std::array<Rational, 4>& box, bool& complete,
                                         long max_resultant_degree = 64);

} // namespace algvor

// Implicit distance fields (the paper's Section 3): circle, ellipse, support, implicit.
//
// Contract
// - An `ImplicitField` stands for the distance d(q) of one implicit site (scene.hpp), a root
//   in z of its exact g(x, y, z) (certify/exact/implicitize.hpp). Which root (FORMATS.md):
//   * circle: |q - c| - r, the larger root of the cone; negative inside the circle.
//   * ellipse, support: the signed Euclidean distance to a convex curve,
//     d(q) = max_t phi(t), phi(t) = n(t) . (q - c) - h(t), n(t) = (cos t, sin t), h the
//     support function (for the ellipse h(t) = sqrt(a^2 (n . u)^2 + b^2 (n . v)^2), u, v its
//     axes). Negative inside.
//   * implicit: the smallest root z >= 0 of g(q, z); +infinity where there is none.
// - `value(x, y)`: an enclosure of d(q), proved as follows. circle: closed form in interval
//   arithmetic. ellipse, support: a branch and bound over the circle of directions gives
//   [L, U] with L <= max phi <= U (L from interval values of phi at sampled directions, U
//   from those plus the bound |phi''| <= K2 times gap^2 / 8 over each gap between samples);
//   that window is what proves which root is the distance: the roots of g(q, .) in it are
//   then isolated (Descartes, algebra/roots) and their hull, within [L, U], is the answer,
//   tight to about 2^-40 of the window when one root is there. Spurious roots of g (other
//   critical values of phi, the negated ones of the even ellipse equation) cannot be taken:
//   only roots inside the proved window count. Outside an ellipse the window comes first
//   from its nearest point, found in doubles and proved afterwards: L = phi at that point's
//   normal (a lower bound of max phi, and q is outside when L > 0), U = the distance from q
//   to the point (the exact point of the ellipse for an exact unit vector), taken when U - L
//   is within the branch and bound's stopping width, and returned as the value when within
//   2^-40 (random ellipse scenes 4-10x faster; the rest falls back). implicit: the roots of g(q, .) in [0, B], B a
//   root bound (Fujiwara's); the first isolating interval holds the smallest.
// - `range(box)`: the paper's Section 3.1 field bound. I = a window of the distances over
//   the box (value at the centre +- the half-diagonal, d being 1-Lipschitz, for circle,
//   ellipse, support; [0, B] with B a root bound over the box for implicit), the 3-variate
//   Bernstein patch of g over box x I, the coefficient envelopes m_g(z) = sum_k min_ij
//   c_ijk B_k(z) and M_g(z) (max), and their first/last roots in I bound the roots in I of
//   g(q, .) for every q in the box, hence d. `on_box` returns that range as a degree-0 patch
//   (mid +- rad), which is what the filter of Algorithm 2 reads. For `implicit` the upper end
//   is +infinity unless a root is proved for every q of the box: g(q, 0) of certain sign,
//   opposite to that of the leading coefficient (the last root of the envelopes bounds it),
//   or g(q, 0) of one certain sign and the first root of the envelope on the other side
//   (M_g where g(q, 0) > 0, m_g where < 0) isolated: beyond it that envelope, hence every
//   g(q, .), has the opposite sign, and d(q) is below its end (two root branches with
//   g(q, 0) of a_d's sign, dbl.json's (z - S/2)(z - S)).
// - A circle's range is instead the closed form: |q - c| over the box (interval norm of
//   box - c, exact up to rounding) minus r, tighter than any patch bound and about 30 times
//   cheaper (measured: the Section 3.1 patches were 91% of a 100-circle diagram's
//   instructions).
// - Far from an ellipse or support curve (the box outside the disc |p - c| <= reach that
//   holds the curve, and the cone of directions from that disc's bounding square to the box
//   narrower than 1/2 in each component), `range` is instead the mean-value form at the
//   centre with that cone as gradient, within the Lipschitz window: a value costs about
//   40 us, Section 3.1's degree-(8, 8, 8) patch of an ellipse's g about 270 us, and far
//   boxes are most of the filter's.
// - `enclose(box)` (range, gradient, centre value; `gradient(box)` is its gradient):
//   * circle: the range above and (q - c) / |q - c| over the box in closed form, defined
//     wherever the box misses the centre (else [-1, 1]: d is 1-Lipschitz).
//   * ellipse, support: d = max_t phi_q(t) is a maximum of functions affine in q, hence
//     convex with subgradients n(t) at its maximisers; those of every q in the box (|q - m|
//     <= r, m the centre) have phi_m(t) >= d(m) - 2 r, so the branch and bound at m, kept
//     to that slack, gives the gradient as a hull of normals: it shrinks with the box (as
//     sqrt(r)) and needs no patch of g, whose double enclosures lose too much at the
//     degrees of an ellipse's offset equation to give gradients on small boxes (measured:
//     g_z's enclosure contained 0 on boxes of side 1e-7 at distance 0.27 from an ellipse of
//     semi-axis 0.07). The range is the mean-value form with it.
//   * implicit: -g_x / g_z and -g_y / g_z over box x range(box) by implicit
//     differentiation; valid where g_z excludes 0 there (then g(q, .) has at most one root
//     in the range: d is that smooth branch), else [-inf, inf].
// - `exact()` is g (3 variables). degree(axis) is 0: the patches are constant enclosures.
// - Never throws on valid input; an enclosure that cannot be decided is wide, not wrong
//   (patches that overflow the double range give [-inf, inf] ranges, and values keep their
//   proved window). High degrees in z (tens) give valid but wide value enclosures: there is
//   no escalation to Arb or exact arithmetic here yet.
#pragma once

#include "src/fields/field.hpp"

#include <array>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace algvor {

class ImplicitField final : public Field {
  public:
    explicit ImplicitField(const Site& site); ///< site.implicit must be set
    int degree(int) const override { return 0; }
    Patch on_box(const Box& box) const override;
    Patch on_segment(int fixed_axis, double c, double lo, double hi) const override;
    Interval value(double x, double y) const override;
    const Polynomial& exact() const override { return im_->g; }
    BoxEnclosure enclose(const Box& box) const override;
    bool polynomial_patches() const override { return false; }

    /// Enclosure of d over the box (Section 3.1).
    Interval range(const Box& box) const;
    /// Enclosures of the partial derivatives of d over the box.
    std::array<Interval, 2> gradient(const Box& box) const;

    SiteType type() const { return type_; }

    /// Whether `other` is this field's mirror image about the line {x_fixed = c}, proved
    /// exactly: the same type and other's g equal to this g with x_fixed -> 2 c - x_fixed, up
    /// to a constant factor. Then d_other(q) = d(R q), R the reflection (each type's distance
    /// is a function of its g alone: a root of it chosen by a rule that commutes with R), so
    /// the two fields are equal on the whole line. False when not proved.
    bool mirror_of(const ImplicitField& other, int fixed_axis, double c) const;
    /// The same about one of the four lines through (x, y) of slope 0, infinity, 1 or -1
    /// (where a bisector meets dyadic corners): d = d_other at (x, y), proved.
    bool mirror_through(const ImplicitField& other, double x, double y) const;

    /// Whether g(q, .) has at most one root in the window I for every q of the box: g_z
    /// excludes 0 on box x I (a double patch bound; Rolle). False when not proved (I not
    /// finite, patches beyond the double range).
    bool one_root_in(const Box& box, const Interval& I) const;
    /// Whether g(q, .) has at most one distinct root in the window I for every q of the
    /// segment {x_fixed = c} x [lo, hi]: the z-derivative of the square-free part h of g on
    /// that line (g(c, u, z) / gcd(g, g_z) over Q, u the free coordinate) excludes 0 on
    /// [lo, hi] x I (a double patch bound of the exact h_z; Rolle). g's leading coefficient in
    /// z is a constant (scene.hpp), so each factor of g involves z and g(q, .) has the roots
    /// of h(q, .), multiplicity aside. For a double root along the line, where one_root_in
    /// fails: gz0.json's z^2 - x^2 on x = 0 (g = z^2 there, h = z). False when not proved.
    bool one_distinct_root_on_line(int fixed_axis, double c, double lo, double hi,
                                   const Interval& I) const;
    /// Whether, on the whole line {x_fixed = c}, every value of `other` is a root of this g,
    /// proved exactly: for an explicit `other` (a polynomial f in x, y) g(q, f(q)) restricted
    /// to the line is the zero polynomial; for an implicit one, the two g's restricted to the
    /// line are equal up to a constant factor (the same roots). False when not proved.
    /// (With one_root_in on a window holding both fields' values over a segment of the line:
    /// both are that one root, equal there. difference.hpp's tied_on_segment.)
    bool roots_shared_on_line(const Field& other, int fixed_axis, double c) const;

  private:
    Interval bounded_range(const Box& box) const;
    Interval circle_range(const Box& box) const;
    std::array<Interval, 2> circle_gradient(const Box& box) const;
    Interval window(const Box& box) const;
    Interval window(const Box& box, const Interval& centre_value) const; ///< not `implicit`
    Interval implicit_window(const Box& box) const;
    std::optional<BoxEnclosure> far_enclosure(const Box& box) const;
    /// A bound of the roots in z over the box; g0 gets the range of g(., ., 0) there.
    double root_bound_on(const Box& box, Interval& g0) const;
    /// [L, U] with L <= max_t phi(t) <= U at (x, y); with `normals`, also the hull of n(t)
    /// over the directions where phi may exceed max phi - slack.
    Interval support_window(double x, double y, double slack = 0,
                            std::array<Interval, 2>* normals = nullptr) const;
    /// ellipse, outside it: [L, U] from the nearest point found in doubles (L = phi at its
    /// normal, U = the distance to it), when that proves q outside (L > 0) and is as tight as
    /// support_window's; else nothing.
    std::optional<Interval> nearest_point_window(double x, double y) const;
    BoxEnclosure curve_enclosure(const Box& box) const;
    /// Range (mean-value form) and centre value over the box, given a gradient enclosure.
    BoxEnclosure with_gradient(const Box& box, const std::array<Interval, 2>& grad) const;
    Interval refine_in(double x, double y, Interval w, bool first_only) const;
    Interval phi(double x, double y, const Interval& c, const Interval& s) const;

    SiteType type_;
    std::shared_ptr<const ImplicitSite> im_;
    /// The reflection about line `kind` (0: x = k, 1: y = k, 2: y - x = k, 3: y + x = k).
    bool mirror_about(const ImplicitField& other, int kind, const Rational& k) const;
    struct Mirror {
        int kind;
        Rational k;
        std::shared_ptr<const Polynomial> g; ///< this g reflected, first coefficient 1
    };
    mutable std::mutex mirror_mutex_;
    mutable std::vector<Mirror> mirrors_; ///< reflected g's, a few lines
    struct Shared {
        std::shared_ptr<const Polynomial> other; ///< the other field's exact polynomial
        int fixed_axis;
        double c;
        bool result;
    };
    mutable std::vector<Shared> shared_; ///< roots_shared_on_line's answers, a few lines
    struct SquareFree {
        int fixed_axis;
        double c;
        std::shared_ptr<const Polynomial> hz; ///< d/dz of g's square-free part on the line
    };
    mutable std::vector<SquareFree> square_free_; ///< one_distinct_root_on_line's, a few lines
    mutable std::shared_ptr<const Polynomial> normalized_g_; ///< g, first coefficient 1
    Grid<Interval> g_;            ///< monomial coefficients of g, enclosed
    Grid<Interval> gx_, gy_, gz_; ///< of its partial derivatives
    Interval cx_, cy_, r_, a_, b_, a2_, b2_, rc_, rs_;
    std::vector<Interval> fourier_;
    double k2_ = 0;    ///< sup |h''| (rounded up)
    double reach_ = 0; ///< ellipse, support: the curve lies in |p - c| <= reach_
    int K_ = 1;     ///< harmonics of the support function
};

} // namespace algvor

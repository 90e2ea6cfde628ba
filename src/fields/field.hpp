// Distance fields: the paper's two ingredients behind one interface.
//
// Contract
// - A `Field` answers, for boxes and segments of the plane, with certified enclosures:
//   * the bound ingredient: `on_box` gives a Bernstein patch over a box whose min/max
//     coefficients bound the field there (the filter of Algorithm 2 reads only that);
//   * the bisector-tracking ingredient: patches on boxes and on axis-parallel segments and
//     value enclosures at points, from which the meshing forms differences of two fields,
//     their partial derivatives (gradient enclosures) and their roots.
//   Everything downstream works on "the difference of two fields on a box", so any mix of
//   field types works.
// - `enclose` is the ingredient pair without patches: a range and a gradient enclosure over
//   a box, which may be degenerate (a segment, a point). Fields whose patches are enclosures
//   of one exact polynomial (`polynomial_patches`) are meshed from patch differences, which
//   cancel what two fields share; the others (implicit fields, src/fields/implicit.hpp, whose
//   patches are constant enclosures: their derivatives would mean nothing) are meshed from
//   `enclose` alone (src/fields/difference.hpp).
// - `PolynomialField` is every explicit field (point, lp, anisotropic, power, moebius,
//   polynomial): its exact polynomial (its own copy, or the site's, read in place by
//   make_fields_borrowing), and enclosures of its monomial coefficients from which all
//   double-level patches are built (rigorously, in interval arithmetic). The enclosures are
//   the tightest (each exact coefficient rounded down and up); quadratic fields with dyadic
//   coefficients take them from FLINT's terms without rationals (enclose_quadratic_terms),
//   the others from the exact dense grid.
// - An l_p field (x - a)^p + (y - b)^p with p > 2 (found in the exact polynomial, whatever the
//   site type) takes its patches, segment patches and values in closed form: over [lo, hi]
//   the Bernstein coefficients of (x - a)^p are (lo - a)^(p - i) (hi - a)^i, computed in
//   interval arithmetic, so the radius is a few ulps of the field's size on that box, not of
//   its size on the root box (4^8 on [-2, 2]^2 for l_8, against 1e-8 between sites 0.2
//   apart). `fresh_patches` says so: the subdivision then takes each box's patches from
//   on_box instead of splitting its parent's (cheaper than a de Casteljau split, too).
// - `make_fields` may subtract a polynomial that all fields share (for point sites |q|^2,
//   leaving linear fields): the minimisation diagram is unchanged, the patches get cheaper.
// - `Field::affine` (explicit fields from make_fields): f = Q + a x + b y + c, where Q, the
//   terms of total degree >= 2, is shared exactly by every field of the same `family` (point,
//   power and Moebius sites of equal v: their bisectors are lines), and a, b, c enclose the
//   exact coefficients. Within a family f_i - f_j is the affine function of the enclosed
//   differences, which the segment envelopes use in closed form (mesh/segments.cpp). Family
//   -1: none known (implicit fields, explicit ones not made by make_fields). Families are told
//   by `linear_family_key`, which mesh/degenerate.hpp's exact linear forms use too.
#pragma once

#include <string>

#include "algebra/bernstein/patch.hpp"
#include "algebra/poly/polynomial.hpp"
#include "src/scene/scene.hpp"

#include <array>
#include <memory>
#include <utility>
#include <vector>

namespace algvor {

/// The key of a polynomial's linear family: its terms of total degree >= 2 with their exact
/// coefficients, in grid order (a coefficient that is a double by its bits, any other by its
/// canonical fraction). Two fields of equal keys differ by an affine function.
std::string linear_family_key(const Grid<Rational>& q);

/// The exact coefficients of the terms of total degree <= 1 of a polynomial in x, y:
/// {constant, of x, of y} (read from FLINT's terms directly, no dense grid).
std::array<Rational, 3> exact_affine_coefficients(const Polynomial& f);

/// Enclosures of the monomial coefficients of f (2 variables, degree <= 2 in each), each the
/// tightest: [v, v] for an exact double v, else the two doubles about it, as
/// Rational::to_double_down/up give; into `power` (f's dense grid) and `dpower` (its partial
/// derivatives' grids), and the key of its linear family (linear_family_key's) into `key`.
/// Read from FLINT's terms without rationals, where the content's denominator is a power of
/// two (doubles in the scene); false (nothing promised) otherwise or near the ends of the
/// double range, where the caller takes the exact route.
bool enclose_quadratic_terms(const Polynomial& f, Grid<Interval>& power,
                             Grid<Interval> (&dpower)[2], std::string* key);

/// The affine part of an explicit field and its linear family (see the contract above).
struct AffinePart {
    int family = -1;
    Interval a{0, 0}, b{0, 0}, c{0, 0}; ///< of x, of y, constant
};

struct BoxEnclosure {
    Interval range;
    std::array<Interval, 2> gradient; ///< d/dx, d/dy
    Interval centre_value;            ///< at box_centre(box)
};

/// The centre of a box, as enclosures and mean-value forms take it (rounded to nearest).
inline std::array<double, 2> box_centre(const Box& box) {
    return {0.5 * (box.lo[0] + box.hi[0]), 0.5 * (box.lo[1] + box.hi[1])};
}

class Field {
  public:
    virtual ~Field() = default;
    /// Degree in x (axis 0) or y (axis 1) of the patches this field gives.
    virtual int degree(int axis) const = 0;
    /// Bernstein enclosure over a 2-variable box.
    virtual Patch on_box(const Box& box) const = 0;
    /// The same into `out`, whose storage it may reuse.
    virtual void on_box_into(const Box& box, Patch& out) const { out = on_box(box); }
    /// 1-variable enclosure on the segment {x_fixed = c} x [lo, hi] of the other variable.
    virtual Patch on_segment(int fixed_axis, double c, double lo, double hi) const = 0;
    /// Enclosure of the value at a point.
    virtual Interval value(double x, double y) const = 0;
    /// The exact polynomial (the escalation ladder recomputes from it).
    virtual const Polynomial& exact() const = 0;
    /// Enclosures of the field and of its partial derivatives over a box (lo <= hi; a side
    /// of width 0 is allowed), and of its value at the box's centre.
    virtual BoxEnclosure enclose(const Box& box) const = 0;
    /// Whether on_box/on_segment patches enclose one polynomial (so that their differences,
    /// derivatives and Bernstein roots are those of the field).
    virtual bool polynomial_patches() const { return true; }
    /// Whether on_box is cheap and its radius relative to the field's size on the box (so
    /// that a box's patch is better taken from on_box than split from its parent's).
    virtual bool fresh_patches() const { return false; }
    /// The affine part and linear family (family -1 unless make_fields set one).
    const AffinePart& affine() const { return affine_; }
    void set_affine(const AffinePart& a) { affine_ = a; }

  private:
    AffinePart affine_;
};

class PolynomialField final : public Field {
  public:
    explicit PolynomialField(Polynomial f);
    /// The same, and the key of its linear family into `family_key` (make_fields).
    PolynomialField(Polynomial f, std::string& family_key);
    /// A field that reads `*f` (not copied: it must outlive the field), and its family's key.
    PolynomialField(const Polynomial* f, std::string& family_key);
    PolynomialField(const PolynomialField&) = delete;
    PolynomialField& operator=(const PolynomialField&) = delete;
    int degree(int axis) const override { return power_.deg[std::size_t(axis)]; }
    Patch on_box(const Box& box) const override;
    void on_box_into(const Box& box, Patch& out) const override;
    Patch on_segment(int fixed_axis, double c, double lo, double hi) const override;
    Interval value(double x, double y) const override;
    const Polynomial& exact() const override { return *f_; }
    BoxEnclosure enclose(const Box& box) const override;
    bool fresh_patches() const override { return lp_ > 2; }

  private:
    void init(std::string* family_key);
    void init(const Grid<Rational>& q, std::string* family_key);
    Polynomial own_{2};   ///< the polynomial, when the field owns it
    const Polynomial* f_; ///< &own_, or the borrowed one
    /// f_ = (x - a)^lp_ + (y - b)^lp_ with a in lp_a_, b in lp_b_; 0 when it is not.
    int lp_ = 0;
    Interval lp_a_, lp_b_;
    Grid<Interval> power_;     ///< enclosures of the monomial coefficients of f_
    Grid<Interval> dpower_[2]; ///< of its partial derivatives
};

struct FieldSet {
    std::vector<std::unique_ptr<Field>> fields; ///< one per site (duplicates included)
    /// Sites that take part (duplicates excluded: the owner stands for them).
    std::vector<int> participants;
    bool subtracted_common = false; ///< whether a shared part was subtracted
};

/// Fields of the scene's sites; `subtract_common` subtracts the terms of degree >= 2 that
/// all participating fields share, when they all share them (never with implicit sites,
/// which become ImplicitFields).
FieldSet make_fields(const Scene& scene, bool subtract_common);

/// The same for the sites `sites` in this order, `duplicates` as Scene::duplicates over these
/// positions, nothing subtracted: the explicit fields read the sites' polynomials without
/// copying them, so the sites must outlive the FieldSet (compute_diagram's input scene).
FieldSet make_fields_borrowing(const std::vector<const Site*>& sites,
                               const std::vector<std::pair<int, int>>& duplicates);

} // namespace algvor

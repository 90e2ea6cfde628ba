// The difference D = f_a - f_b of two fields, from their range and gradient enclosures
// alone (Field::enclose): how bisectors with an implicit field are tracked.
//
// Contract
// - `enclose_difference(a, b, box)`: enclosures of D and of its gradient over the box. The
//   range is the mean-value form D(m) + grad D(box) . (box - m) at the box's centre m,
//   intersected with range_a - range_b: where the gradients are tight (small boxes away from
//   the centres of circles) it narrows with the box's size, as a patch difference does.
// - `difference_roots(a, b, fixed_axis, c, lo, hi, options)`: the zeros of D on the segment
//   {x_fixed = c} x [lo, hi], as isolate_roots reports them (algebra/roots/isolate.hpp):
//   unit-parameter intervals, sorted, disjoint, each `isolated` (one simple zero: D has
//   certain and opposite signs at its ends and a derivative of certain sign along it) or a
//   `cluster` (not separated down to options.cluster_width, or a zero that may be at an end
//   of the segment: reported as a cluster touching that end). Every zero lies in one of them.
//   Where both fields have polynomial patches it is isolate_roots on the patch difference.
//   A segment on which D vanishes identically (tied_on_segment) is one cluster [0, 1], found
//   without bisection; so is one with a zero proved at an end (tied_at, or tied_on_segment at
//   that one point of the line across the segment: a side leaving a tie line).
// - `tied_on_line(a, b, fixed_axis, c)`: D = 0 on the whole line {x_fixed = c}, proved
//   exactly: two implicit fields, mirror images about it (ImplicitField::mirror_of), or two
//   explicit fields whose exact difference restricted to the line is the zero polynomial
//   (over Q: c is a double). False when not proved.
//   `tied_at(a, b, x, y)`: D = 0 at the point, proved the same way (a zero exactly at a
//   segment's end: difference_roots reports it as one cluster at once).
// - `difference_value(a, b, x, y)`: an enclosure of D at a point.
// - `DifferencesOnBox`: the same enclosures as enclose_difference for the pairs of a box.
#pragma once

#include "algebra/roots/isolate.hpp"
#include "src/fields/field.hpp"

namespace algvor {

BoxEnclosure enclose_difference(const Field& a, const Field& b, const Box& box);

std::vector<RootInterval> difference_roots(const Field& a, const Field& b, int fixed_axis, double c,
                                           double lo, double hi, const IsolateOptions& options);

Interval difference_value(const Field& a, const Field& b, double x, double y);

bool tied_on_line(const Field& a, const Field& b, int fixed_axis, double c);

/// D = 0 on the segment {x_fixed = c} x [lo, hi], proved: tied_on_line, or one field
/// implicit (ImplicitField, g) and the other's values roots of g all along the line
/// (ImplicitField::roots_shared_on_line: exact) while g(q, .) has at most one root in a
/// window holding both fields' ranges over the segment (ImplicitField::one_root_in): both
/// values are that root. An implicit field against an explicit or implicit one of another
/// kind mirrored across a split line (impl_lin.json: (x+1)^2 + (y-1)^2 - z and the point
/// (1, 1) on x = 0), which tied_on_line does not prove: every box along the line bisected
/// its sides' D, zero throughout, to the work limit, each piece an enclosure (no end at
/// 120 s). Where g_z vanishes at the common root (a multiple root of g along the line:
/// gz0.json's z^2 - x^2 against x^2 on x = 0), one distinct root in the window is proved
/// instead from the square-free part of g on the line (ImplicitField::
/// one_distinct_root_on_line). False when not proved.
bool tied_on_segment(const Field& a, const Field& b, int fixed_axis, double c, double lo,
                     double hi);

/// Whether d, a patch difference of two fields, is rounding noise: every coefficient less
/// than 2^8 times its radius (nearly equal fields: an anisotropic site and the polynomial
/// written the same way but for one decimal differ by 2.2e-17 (x - 1)(y - 1)). Most
/// differences stop at their first coefficient.
bool rounding_noise(const Patch& d);

/// The exact difference f_a - f_b of two explicit fields (Field::exact, in x, y) in Bernstein
/// form over the box, of degrees at least deg, converted exactly and rounded once per
/// coefficient: its radius relative to its own size, where the patches' difference is
/// rounding_noise. Throws std::invalid_argument for fields that are not explicit.
Patch exact_difference(const Field& a, const Field& b, const Box& box, std::array<int, 3> deg);

/// D(x, y) = 0, proved: mirror images about a line through (x, y) of slope 0, infinity, 1
/// or -1 (ImplicitField::mirror_through). False when not proved.
bool tied_at(const Field& a, const Field& b, double x, double y);

/// enclose_difference over one box for several pairs, each field's enclosure and centre value
/// computed once (an implicit field's enclosure costs a 3-variate patch).
class DifferencesOnBox {
  public:
    DifferencesOnBox(const FieldSet& fs, const Box& box) : fs_(fs), box_(box) {}
    BoxEnclosure operator()(int site_a, int site_b);

  private:
    struct Entry {
        int site;
        BoxEnclosure e;
    };
    const BoxEnclosure& entry(int site);
    const FieldSet& fs_;
    Box box_;
    std::vector<Entry> entries_;
};

/// Whether the pair must be tracked through enclose_difference (not patch differences).
inline bool needs_enclosures(const Field& a, const Field& b) {
    return !a.polynomial_patches() || !b.polynomial_patches();
}

} // namespace algvor

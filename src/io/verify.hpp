// An independent check of a diagram against the distance fields, at random points.
//
// Contract
// - `verify_diagram(scene, diagram, samples, seed)` draws `samples` points uniformly in the
//   scene's domain (xoshiro256** seeded through splitmix64 with `seed`, mapped to [0, 1) by
//   the top 53 bits: the same seed gives the same points on every machine) and, for each,
//   - finds the cell polygons that contain it (even-odd rule over each polygon's rings, with
//     every segment tested in one canonical direction, so that two cells sharing a segment
//     agree on which side a point is). In no cell, or in more than one: `wrong` (the cells
//     must tile the domain).
//   - within 2 eps of the boundary of its cell (the rings, leaving out the pieces on the
//     domain's boundary; eps is the diagram's): `skipped` (the diagram is only eps-precise).
//   - otherwise finds the true minimum of the fields at the point: a quadtree over the domain
//     keeps, for each box, the fields whose rigorous range enclosure on the box can be
//     minimal; the survivors are enclosed in doubles with an error bound; those that may
//     still be minimal are enclosed in Arb ball arithmetic at 128 bits, then 512. A minimum
//     whose ball is not certainly below every other ball at 512 bits: `skipped` as a tie.
//     Duplicate sites (Scene::duplicates) are left out: their owner stands for them.
//     Each field is computed from the scene's own description, independently of src/fields:
//     * explicit sites: the exact polynomial Scene::sites[i].field. Box range: its Taylor
//       form at the box centre, padded by a bound on rounding; point: Horner with an error
//       bound; ball: Horner in Arb.
//     * circle: |q - c| - r, closed form. Box: the least and largest distance from c to the
//       box, minus r; point and ball: the same at the point.
//     * ellipse, support: d(q) = max_t phi(t), phi(t) = n(t).(q - c) - h(t) (FORMATS.md;
//       for the ellipse h(t) = sqrt(a^2 (n.u)^2 + b^2 (n.v)^2)). Box and point (doubles):
//       |q - c| - [hmax, hmin], hmin <= h <= hmax (b and a; f0 -+ sum |fk|), intersected on
//       small boxes with d(box centre) +- the distance to the centre (d is 1-Lipschitz).
//       Ball: [L, U], L the largest proved value of phi at the maxima found by 64 K samples
//       of t and Newton (doubles, then Newton steps in Arb at 512 bits), U a proved bound of
//       phi over the whole circle of directions (intervals about each maximum where phi'' < 0
//       is proved, bounded by the Taylor quadratic's maximum; a branch and bound with the
//       Lagrange remainder elsewhere). U - L is about 2^(30 - prec) of the scale; it is wider
//       (never wrong) when the sampling misses a maximum and the branch and bound stops at
//       its limit (depth 60, 4000 evaluations), and a wide ball counts as a tie.
//     * implicit: the smallest root z >= 0 of g(q, z), q the exact rational of the sample:
//       g(q, .) in Q[z] exactly, its squarefree part, its real roots isolated and refined by
//       Arb (arb_fmpz_poly_complex_roots); exactly 0 when g(q, 0) = 0; +infinity when there
//       is no root z >= 0 (never the minimum; all candidates infinite is a tie). No bound on
//       a box (only d >= 0): these sites stay in every box and do not count towards its size.
//     Cost (measured on the 2-core development machine, under load): one ellipse enclosure
//     about 70 us at 128 bits and 300 us at 512; an `implicit` site about 40 us for a cone and
//     3 ms for an ellipse's degree-8 offset equation, at every sample (no box bound); a circle
//     1.5 us. Most samples need no ball (the double bounds decide): true_argmin over 20000
//     points costs 29 us a point among 20 random ellipses, 76 us among 100, 0.2-0.7 us among
//     100-500 circles.
//   - else `counted`, and `wrong` when the cell's site is not the argmin. Every sample is
//     either counted or skipped; the wrong ones are among the counted.
// - The first 10 wrong samples are kept with their point, the sites of the cells that
//   contain it, and the true argmin.
// - A diagram that does not belong to the scene (cells not one per site, another domain)
//   throws VerifyError with a message saying what differs.
#pragma once

#include "algebra/numeric/interval.hpp"
#include "src/diagram/diagram.hpp"
#include "src/scene/scene.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace algvor {

struct VerifyError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct WrongSample {
    Point2 p{0, 0};
    std::vector<int> cells; ///< sites of the cells containing p (none, one or several)
    int truth = -1;         ///< the true argmin, -1 when not computed (p not in one cell)
};

struct VerifyReport {
    long samples = 0;
    long wrong = 0;
    long counted = 0;                     ///< samples not skipped (wrong ones included)
    long skipped = 0;                     ///< skipped_boundary + skipped_tie
    long skipped_boundary = 0;            ///< within 2 eps of their cell's boundary
    long skipped_tie = 0;                 ///< true minimum not separated at 512 bits
    long arb_evaluations = 0;             ///< samples that needed Arb (diagnostics)
    std::vector<WrongSample> first_wrong; ///< at most 10
};

VerifyReport verify_diagram(const Scene& scene, const Diagram& diagram, long samples,
                            std::uint64_t seed);

/// The true argmin of the fields at each point, as verify_diagram finds it (duplicate sites
/// left out), or -1 where the minimum is not separated from the next at 512 bits. The points must
/// lie in the scene's domain (std::invalid_argument otherwise).
std::vector<int> true_argmin(const Scene& scene, const std::vector<Point2>& points);

/// The oracle's enclosure of one site's distance at (x, y) (finite doubles, taken exactly): the
/// ball at 128 bits (512 when `fine`), rounded outward. For an `implicit` site without a root
/// z >= 0 it is [+inf, +inf]. Throws std::invalid_argument for non-finite coordinates.
Interval site_distance(const Site& site, double x, double y, bool fine = false);

/// One line: "wrong W, counted C, skipped-as-ties T, skipped-near-boundaries B" (T + B is
/// `skipped`; the samples within 2 eps of their cell's boundary are not ties).
std::string summary(const VerifyReport& r);

} // namespace algvor

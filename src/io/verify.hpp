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
//     keeps, for each box, the fields whose rigorous range enclosure on the box (Taylor form
//     at the box centre, padded by a bound on rounding) can be minimal; the survivors are
//     evaluated in doubles with an error bound; those that may still be minimal are evaluated
//     exactly as written (the exact polynomial Scene::sites[i].field) in Arb ball arithmetic
//     at 128 bits, then 512. A minimum that is not unique at 512 bits: `skipped` as a tie.
//     Duplicate sites (Scene::duplicates) are left out: their owner stands for them.
//   - else `counted`, and `wrong` when the cell's site is not the argmin. Every sample is
//     either counted or skipped; the wrong ones are among the counted.
// - The first 10 wrong samples are kept with their point, the sites of the cells that
//   contain it, and the true argmin.
// - A diagram that does not belong to the scene (cells not one per site, another domain)
//   throws VerifyError with a message saying what differs.
#pragma once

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
    long skipped_tie = 0;                 ///< true minimum not unique at 512 bits
    long arb_evaluations = 0;             ///< samples that needed Arb (diagnostics)
    std::vector<WrongSample> first_wrong; ///< at most 10
};

VerifyReport verify_diagram(const Scene& scene, const Diagram& diagram, long samples,
                            std::uint64_t seed);

/// The true argmin of the fields at each point, as verify_diagram finds it (duplicate sites
/// left out), or -1 where the minimum is not unique at 512 bits. The points must lie in the
/// scene's domain (std::invalid_argument otherwise).
std::vector<int> true_argmin(const Scene& scene, const std::vector<Point2>& points);

/// One line: "wrong W, counted C, skipped-as-ties S".
std::string summary(const VerifyReport& r);

} // namespace algvor

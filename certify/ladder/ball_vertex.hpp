// A three-site vertex of linear bisectors, proved on Arb balls.
//
// Contract
// - `ball_line_intersection(l1, l2)`: the lines a x + b y + c = 0 given by exact rational
//   (a, b, c) meet in exactly one point when their determinant a1 b2 - a2 b1 is nonzero;
//   that is decided on Arb balls at 128 bits (then 256, 512), the coordinates
//   ((b1 c2 - b2 c1) / det, (a2 c1 - a1 c2) / det) enclosed on the same balls. Returns the
//   balls' midpoints (as doubles) and their radii (rounded up), or nothing when no precision
//   up to 512 bits shows the determinant nonzero (parallel or identical lines: the caller
//   keeps its exact answer).
// - Used for the three-site vertices that exact leaves find (src/mesh/degenerate.hpp): their
//   position and uniqueness are proved here with Arb, which FORMATS.md's certificate `ball`
//   names; `exact` is reserved for degenerate vertices of four or more sites.
#pragma once

#include "algebra/exact/rational.hpp"

#include <array>
#include <optional>

namespace algvor {

struct BallPoint {
    std::array<double, 2> mid;
    std::array<double, 2> rad;
};

std::optional<BallPoint> ball_line_intersection(const std::array<Rational, 3>& l1,
                                                const std::array<Rational, 3>& l2);

} // namespace algvor

// Argument checks shared by the ball and the exact patch operations (internal to certify/).
//
// Contract: each check throws std::invalid_argument with a message that names the operation
// (`what`) and the offending argument; it returns normally otherwise.
#pragma once

#include "algebra/bernstein/grid.hpp"
#include "algebra/poly/polynomial.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace algvor::detail {

[[noreturn]] inline void fail(const char* what, const std::string& why) {
    throw std::invalid_argument(std::string(what) + ": " + why);
}

inline void check_axis(int nvars, int axis, const char* what) {
    if (axis < 0 || axis >= nvars)
        fail(what, "axis " + std::to_string(axis) + " outside 0.." + std::to_string(nvars - 1));
}

inline void check_side(int side, const char* what) {
    if (side != 0 && side != 1)
        fail(what, "side must be 0 or 1, not " + std::to_string(side));
}

inline void check_prec(long prec, const char* what) {
    if (prec < 2)
        fail(what, "precision " + std::to_string(prec) + " below 2 bits");
}

/// A box of `nvars` variables with finite corners and lo <= hi on every axis.
inline void check_box(const Box& box, int nvars, const char* what) {
    if (box.nvars != nvars)
        fail(what, "box has " + std::to_string(box.nvars) + " variables, the polynomial " +
                       std::to_string(nvars));
    for (int a = 0; a < nvars; ++a) {
        const double lo = box.lo[std::size_t(a)], hi = box.hi[std::size_t(a)];
        if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi))
            fail(what, "box side " + std::to_string(a) + " is not a finite interval lo <= hi");
    }
}

/// Degrees of a conversion from the power basis: those of p, raised to min_deg, must not
/// exceed max_degree (the kernels' binomials and scratch space are sized for it).
inline void check_power_degrees(const Polynomial& p, const std::array<int, max_vars>& min_deg,
                                const char* what) {
    for (int a = 0; a < p.nvars(); ++a) {
        const int d = std::max(p.degree(a), min_deg[std::size_t(a)]);
        if (d > max_degree)
            fail(what, "degree " + std::to_string(d) + " along axis " + std::to_string(a) +
                           " exceeds " + std::to_string(max_degree));
    }
}

/// The per-variable maximum of the degrees of two grids in the same number of variables.
template <class N>
std::array<int, max_vars> common_degrees(const Grid<N>& a, const Grid<N>& b, const char* what) {
    if (a.nvars != b.nvars)
        fail(what, "patches in " + std::to_string(a.nvars) + " and " + std::to_string(b.nvars) +
                       " variables");
    std::array<int, max_vars> d{0, 0, 0};
    for (int k = 0; k < a.nvars; ++k)
        d[std::size_t(k)] = std::max(a.deg[std::size_t(k)], b.deg[std::size_t(k)]);
    return d;
}

/// Target degrees of an elevation: none below the grid's, none above max_degree.
template <class N>
void check_elevation(const Grid<N>& p, const std::array<int, max_vars>& deg, const char* what) {
    for (int a = 0; a < p.nvars; ++a) {
        const int d = deg[std::size_t(a)];
        if (d < p.deg[std::size_t(a)])
            fail(what, "degree along axis " + std::to_string(a) + " would drop");
        if (d > max_degree)
            fail(what, "degree " + std::to_string(d) + " exceeds " + std::to_string(max_degree));
    }
}

} // namespace algvor::detail

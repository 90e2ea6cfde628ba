// Tensor grids of coefficients in 1, 2 or 3 variables, and the boxes they live on.
//
// Contract
// - A `Grid<Num>` holds the (deg[0]+1) x ... x (deg[nvars-1]+1) coefficients of a tensor
//   polynomial, axis 0 fastest: index(i0, i1, i2) = i0 + (deg0+1) (i1 + (deg1+1) i2).
//   Which basis (Bernstein over [0,1]^nvars, or monomials) is the holder's business.
// - Trivially copyable coefficients (doubles, intervals) live in a SmallVector whose inline
//   buffer holds a degree-(2,2) grid: the patches of the quadratic fields (point, power,
//   anisotropic, Moebius) never allocate, and a patch stays small (112 bytes) where the
//   meshing keeps many. Other numbers (rationals, balls) live in a vector.
// - `Box` is an axis-aligned box in 1..3 variables with double corners. Boxes of a
//   subdivision are dyadic refinements of the domain, so their corners are exact doubles.
#pragma once

#include "algebra/bernstein/small_vector.hpp"

#include <array>
#include <cassert>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace algvor {

inline constexpr int max_vars = 3;
/// Largest degree per variable that the kernels accept (binomials stay exact in doubles).
inline constexpr int max_degree = 48;

struct Box {
    int nvars = 2;
    std::array<double, max_vars> lo{0, 0, 0};
    std::array<double, max_vars> hi{0, 0, 0};

    double width(int axis) const { return hi[std::size_t(axis)] - lo[std::size_t(axis)]; }
};

/// Coefficient storage of a Grid<Num> (see the contract above).
template <class Num>
using GridStorage =
    std::conditional_t<std::is_trivially_copyable_v<Num>, SmallVector<Num, 9>, std::vector<Num>>;

template <class Num> struct Grid {
    int nvars = 0;
    std::array<int, max_vars> deg{0, 0, 0};
    GridStorage<Num> c;

    Grid() = default;
    Grid(int n, std::array<int, max_vars> d) { reshape(n, d); }

    /// Sets the shape; coefficients are value-initialised only where the size grows.
    /// Throws std::length_error beyond max_degree (the kernels' scratch is sized for it).
    void reshape(int n, std::array<int, max_vars> d) {
        if (n == nvars && same_degrees(d) && c.size() == count())
            return; // the common case of a reused patch: already of that shape
        if (n < 1 || n > max_vars)
            bad_shape(n, -1);
        nvars = n;
        deg = {0, 0, 0};
        for (int a = 0; a < n; ++a) {
            if (d[std::size_t(a)] < 0 || d[std::size_t(a)] > max_degree)
                bad_shape(n, d[std::size_t(a)]);
            deg[std::size_t(a)] = d[std::size_t(a)];
        }
        c.resize(count());
    }
    /// deg == d, compared one by one (std::array's == calls memcmp).
    bool same_degrees(const std::array<int, max_vars>& d) const {
        return deg[0] == d[0] && deg[1] == d[1] && deg[2] == d[2];
    }
    std::size_t count() const {
        return std::size_t(deg[0] + 1) * std::size_t(deg[1] + 1) * std::size_t(deg[2] + 1);
    }
    std::size_t stride(int axis) const {
        std::size_t s = 1;
        for (int a = 0; a < axis; ++a)
            s *= std::size_t(deg[std::size_t(a)] + 1);
        return s;
    }
    std::size_t index(int i0, int i1 = 0, int i2 = 0) const {
        return std::size_t(i0) + std::size_t(deg[0] + 1) *
                                     (std::size_t(i1) + std::size_t(deg[1] + 1) * std::size_t(i2));
    }
    Num& at(int i0, int i1 = 0, int i2 = 0) { return c[index(i0, i1, i2)]; }
    const Num& at(int i0, int i1 = 0, int i2 = 0) const { return c[index(i0, i1, i2)]; }

  private:
    // Out of line and cold: keeps the string building off reshape's fast path.
    [[noreturn, gnu::cold, gnu::noinline]] static void bad_shape(int n, int degree) {
        if (n < 1 || n > max_vars)
            throw std::invalid_argument("Grid: 1 to 3 variables");
        throw std::length_error("Grid: degree " + std::to_string(degree) + " outside 0.." +
                                std::to_string(max_degree));
    }
};

/// Calls f(base) for the first index of every line of g along `axis` (a line is the
/// deg[axis]+1 coefficients base, base + stride(axis), ...).
template <class Num, class F> void for_each_line(const Grid<Num>& g, int axis, F&& f) {
    const std::size_t s = g.stride(axis);
    const std::size_t n = std::size_t(g.deg[std::size_t(axis)] + 1);
    const std::size_t total = g.count();
    for (std::size_t outer = 0; outer < total; outer += s * n)
        for (std::size_t inner = 0; inner < s; ++inner)
            f(outer + inner);
}

} // namespace algvor

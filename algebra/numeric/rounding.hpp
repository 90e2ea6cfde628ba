// Rounding control and upper-bound helpers for double enclosures.
//
// Contract
// - `UpwardRounding` is the only place where algvor changes the FPU rounding mode: it sets
//   round-toward-+inf on construction and restores the previous mode on destruction. Code that
//   computes under it must be compiled with -frounding-math (the algebra library is), or call
//   out-of-line functions that are (see interval.hpp).
// - Everything else runs in round-to-nearest. Error bounds computed there use `up`: for a
//   nonnegative double s that is the round-to-nearest result of one +, - or * of exact inputs
//   (or an upper bound built from such results), up(s) >= the exact result. This holds over
//   the whole double range, subnormals included (the additive term covers underflow).
#pragma once

#include <cfenv>

namespace algvor {

/// Unit roundoff of binary64 round-to-nearest: |fl(x) - x| <= u |x| for normal results.
inline constexpr double unit_roundoff = 0x1p-53;
/// Smallest positive subnormal: bounds the absolute error of an underflowing operation.
inline constexpr double eta = 0x1p-1074;

/// An upper bound of the exact value that the round-to-nearest result s >= 0 stands for.
/// fl(s (1 + 8u)) >= s (1 + 8u)(1 - u) >= s (1 + 2u) >= s / (1 - u) for normal s; + eta for
/// underflow.
inline double up(double s) {
    return s * (1.0 + 0x1p-50) + eta;
}

/// RAII guard: round toward +inf inside its scope, previous mode restored on exit.
class UpwardRounding {
  public:
    UpwardRounding() : saved_(std::fegetround()) { std::fesetround(FE_UPWARD); }
    ~UpwardRounding() { std::fesetround(saved_); }
    UpwardRounding(const UpwardRounding&) = delete;
    UpwardRounding& operator=(const UpwardRounding&) = delete;

  private:
    int saved_;
};

} // namespace algvor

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
/// On x86-64 it sets the SSE control register (where doubles are computed) and the x87
/// control word (long double, and what std::fegetround reports) directly, as fesetround does,
/// without the two library calls; a guard nested in an upward one writes nothing.
#if defined(__x86_64__) && defined(__GNUC__)
class UpwardRounding {
  public:
    UpwardRounding() {
        asm volatile("stmxcsr %0" : "=m"(mxcsr_));
        asm volatile("fnstcw %0" : "=m"(x87_));
        if ((mxcsr_ & 0x6000u) == 0x4000u && (x87_ & 0x0c00u) == 0x0800u)
            return; // already upward: nothing to set, nothing to restore
        changed_ = true;
        const unsigned mx = (mxcsr_ & ~0x6000u) | 0x4000u;
        const unsigned short cw = static_cast<unsigned short>((x87_ & ~0x0c00u) | 0x0800u);
        asm volatile("ldmxcsr %0" : : "m"(mx) : "memory");
        asm volatile("fldcw %0" : : "m"(cw) : "memory");
    }
    ~UpwardRounding() {
        if (!changed_)
            return;
        asm volatile("ldmxcsr %0" : : "m"(mxcsr_) : "memory");
        asm volatile("fldcw %0" : : "m"(x87_) : "memory");
    }
    UpwardRounding(const UpwardRounding&) = delete;
    UpwardRounding& operator=(const UpwardRounding&) = delete;

  private:
    unsigned mxcsr_ = 0;
    unsigned short x87_ = 0;
    bool changed_ = false;
};
#else
class UpwardRounding {
  public:
    UpwardRounding() : saved_(std::fegetround()) { std::fesetround(FE_UPWARD); }
    ~UpwardRounding() { std::fesetround(saved_); }
    UpwardRounding(const UpwardRounding&) = delete;
    UpwardRounding& operator=(const UpwardRounding&) = delete;

  private:
    int saved_;
};
#endif

} // namespace algvor

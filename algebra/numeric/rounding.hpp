// Rounding control and upper-bound helpers for double enclosures.
//
// Contract
// - `UpwardRounding` is the only place where algvor changes the FPU rounding mode: it sets
//   round-toward-+inf for doubles on construction and restores the previous mode on
//   destruction (x86-64: the SSE mode only; no long double under a guard). Code that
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
/// On x86-64 it sets the SSE control register (MXCSR), where doubles are computed, directly,
/// without the library calls; a guard nested in an upward one writes nothing. The x87 control
/// word (long double) is left alone: no long double is computed under a guard, and writing it
/// (fldcw) was most of the cost of a switch on this machine (random anisotropic n = 1000: 0.74
/// -> 0.38 s user, the same output). So std::fegetround, which glibc reads from the x87
/// word, does not see the guard: `double_rounding` below does.
#if defined(__x86_64__) && defined(__GNUC__)
class UpwardRounding {
  public:
    UpwardRounding() {
        asm volatile("stmxcsr %0" : "=m"(mxcsr_));
        if ((mxcsr_ & 0x6000u) == 0x4000u)
            return; // already upward: nothing to set, nothing to restore
        changed_ = true;
        const unsigned mx = (mxcsr_ & ~0x6000u) | 0x4000u;
        asm volatile("ldmxcsr %0" : : "m"(mx) : "memory");
    }
    ~UpwardRounding() {
        if (changed_)
            asm volatile("ldmxcsr %0" : : "m"(mxcsr_) : "memory");
    }
    UpwardRounding(const UpwardRounding&) = delete;
    UpwardRounding& operator=(const UpwardRounding&) = delete;

  private:
    unsigned mxcsr_ = 0;
    bool changed_ = false;
};

/// The rounding mode of double arithmetic (FE_TONEAREST, FE_UPWARD, FE_DOWNWARD or
/// FE_TOWARDZERO), read from MXCSR.
inline int double_rounding() {
    unsigned mxcsr;
    asm volatile("stmxcsr %0" : "=m"(mxcsr));
    switch (mxcsr & 0x6000u) {
    case 0x0000u:
        return FE_TONEAREST;
    case 0x2000u:
        return FE_DOWNWARD;
    case 0x4000u:
        return FE_UPWARD;
    default:
        return FE_TOWARDZERO;
    }
}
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

/// The rounding mode of double arithmetic (as std::fegetround reports it here).
inline int double_rounding() { return std::fegetround(); }
#endif

} // namespace algvor

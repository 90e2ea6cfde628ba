// Google Benchmark figures of the algebra kernels (built with the rest, not run as tests).
//
//   BM_split/d          midpoint de Casteljau split along x of a 2-variate patch of degree
//                       (d, d), into preallocated halves (the subdivision's hot operation)
//   BM_split_t/d        the same at t = 0.3
//   BM_from_power/d     power basis -> Bernstein enclosure on a box, degree (d, d)
//   BM_isolate_roots/d  root isolation of a degree-d univariate patch with d simple roots
//   BM_sign/d           certain-sign test of a (d, d) patch
//   BM_ball_split/d     the same split over Arb balls at 128 bits (certify layer)
//
// Run: build/release/experiments/bench_kernels [--benchmark_filter=...]
#include "algebra/bernstein/patch.hpp"
#include "algebra/roots/isolate.hpp"

#include <benchmark/benchmark.h>

#include <random>

using namespace algvor;

namespace {

Patch random_patch(int d, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    Patch p(2, {d, d, 0});
    for (double& c : p.c)
        c = u(rng);
    p.rad = 1e-15;
    return p;
}

void BM_split(benchmark::State& st) {
    const int d = int(st.range(0));
    const Patch p = random_patch(d, 1);
    Patch lo, hi;
    split(p, 0, lo, hi); // shape the outputs once: the loop measures the split alone
    for (auto _ : st) {
        split(p, 0, lo, hi);
        benchmark::DoNotOptimize(lo.c.data());
        benchmark::DoNotOptimize(hi.c.data());
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_split)->Arg(2)->Arg(4)->Arg(8);

void BM_split_t(benchmark::State& st) {
    const int d = int(st.range(0));
    const Patch p = random_patch(d, 2);
    Patch lo, hi;
    split(p, 0, 0.3, lo, hi);
    for (auto _ : st) {
        split(p, 0, 0.3, lo, hi);
        benchmark::DoNotOptimize(lo.c.data());
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_split_t)->Arg(2)->Arg(8);

void BM_from_power(benchmark::State& st) {
    const int d = int(st.range(0));
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    Grid<double> power(2, {d, d, 0});
    for (double& c : power.c)
        c = u(rng);
    const Box box{2, {-2, -2, 0}, {2, 2, 0}};
    for (auto _ : st) {
        Patch p = from_power(power, box);
        benchmark::DoNotOptimize(p.c.data());
    }
}
BENCHMARK(BM_from_power)->Arg(2)->Arg(8);

void BM_isolate_roots(benchmark::State& st) {
    const int d = int(st.range(0));
    // prod (x - r_k) with roots spread over (0, 1).
    Polynomial f(1, Rational(1));
    const Polynomial x = Polynomial::variable(1, 0);
    for (int k = 0; k < d; ++k)
        f = f * (x - Polynomial(1, Rational(2 * k + 1, 2 * unsigned(d) + 1)));
    const Patch p = from_power(f, Box{1, {0, 0, 0}, {1, 0, 0}});
    for (auto _ : st) {
        auto roots = isolate_roots(p);
        benchmark::DoNotOptimize(roots.data());
    }
}
BENCHMARK(BM_isolate_roots)->Arg(2)->Arg(8);

void BM_sign(benchmark::State& st) {
    const Patch p = random_patch(int(st.range(0)), 4);
    for (auto _ : st)
        benchmark::DoNotOptimize(sign(p));
}
BENCHMARK(BM_sign)->Arg(2)->Arg(8);

} // namespace

BENCHMARK_MAIN();

// Engine benchmarks: one force evaluation and one Heun step for N staples at packing
// fraction phi, on packings made by compression from random sequential addition at
// phi = 0.2 (cached in the working directory as packing_v*_..._N*_phi*_....xyz).
//
//   ./build/bench/bench_engine --benchmark_counters_tabular=true
//   STAPLES_THREADS=1 ./build/bench/bench_engine
#include "staples/forces.hpp"
#include "staples/integrator.hpp"
#include "staples/io.hpp"
#include "staples/packing.hpp"
#include "staples/pair_kernel.hpp"
#include "staples/rods.hpp"

#include <benchmark/benchmark.h>
#if STAPLES_HAVE_XSIMD
#include <xsimd/xsimd.hpp>
#endif

#include <cmath>
#include <filesystem>
#include <map>

namespace {

using namespace staples;

// Compresses from phi = 0.2 at a fast rate, then relaxes briefly: a compression-made
// packing, cached under a name that holds every parameter of the recipe and the
// builder's version (packing.hpp), so a changed builder never reuses an old state.
PackingRecipe recipe(int N, double phi) {
    PackingRecipe r;
    r.N = N;
    r.phi = phi;
    r.seed = 7;
    r.rate = 2e-3;
    r.relax_time = 4.0;
    return r;
}

const State& packing(int N, double phi) {
    static std::map<std::string, State> cache;
    const std::string key = packing_cache_name(recipe(N, phi));
    auto it = cache.find(key);
    if (it == cache.end()) it = cache.emplace(key, cached_packing(".", recipe(N, phi))).first;
    return it->second;
}

void use_threads(benchmark::State& st) {
    const int threads = static_cast<int>(st.range(2));
    // 0: all the CPUs the process may use; pinned either way (a benchmark measures a fixed team)
    staples::set_threads(threads > 0 ? threads : staples::available_cpus());
}

void BM_ForceEvaluation(benchmark::State& st) {
    use_threads(st);
    const State& s = packing(static_cast<int>(st.range(0)), st.range(1) / 100.0);
    ForceField field(s.shape, 0.5);
    Forces out;
    for (auto _ : st) {
        field.evaluate(s.position, s.theta, s.box(), out);
        benchmark::DoNotOptimize(out.force.data());
    }
    st.counters["staple_evals/s"] =
        benchmark::Counter(static_cast<double>(st.iterations()) * s.size(), benchmark::Counter::kIsRate);
    st.counters["pairs"] = static_cast<double>(field.neighbours().size());
}

// One Heun step of shear at gamma-dot = 1e-5 with the given skin.
void heun_steps(benchmark::State& st, double skin) {
    use_threads(st);
    State s = packing(static_cast<int>(st.range(0)), st.range(1) / 100.0);
    ForceField field(s.shape, skin);
    Integrator heun(Method::heun, field);
    // Slow shear, as in the paper's steady states.
    Flow flow{0.0, 1e-5, s.time, s.L, s.strain};
    long n = 0;
    // Warm up (first list, first touches of every buffer), so that the rate counts the
    // steady state: rebuilds at their own frequency.
    for (; n < 20; ++n) heun.step(s, flow, 0.02, flow.t0 + (n + 1) * 0.02);
    const long rebuilds_before = field.rebuilds(), steps_before = n;
    for (auto _ : st) {
        ++n;
        heun.step(s, flow, 0.02, flow.t0 + n * 0.02);
    }
    st.counters["staple_steps/s"] =
        benchmark::Counter(static_cast<double>(st.iterations()) * s.size(), benchmark::Counter::kIsRate);
    st.counters["steps/s"] = benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
    st.counters["rebuilds/step"] = static_cast<double>(field.rebuilds() - rebuilds_before) /
                                   static_cast<double>(std::max<long>(n - steps_before, 1));
}

void BM_HeunStep(benchmark::State& st) { heun_steps(st, 0.5); }
// range(3): the skin in hundredths of D.
void BM_HeunStepSkin(benchmark::State& st) { heun_steps(st, st.range(3) / 100.0); }

void BM_NeighbourBuild(benchmark::State& st) {
    use_threads(st);
    const State& s = packing(static_cast<int>(st.range(0)), st.range(1) / 100.0);
    ForceField field(s.shape, 0.5);
    for (auto _ : st) field.rebuild_list(s.position, s.theta, s.box());
    st.counters["pairs"] = static_cast<double>(field.neighbours().size());
}

// The pair loop alone, one thread, on the rods of a packing in the user's order: the
// kernel's time per listed pair (scalar: arg 0, vector: arg 1).
void BM_PairKernel(benchmark::State& st) {
    const State& s = packing(static_cast<int>(st.range(0)), st.range(1) / 100.0);
    const PairKernel kernel = st.range(2) ? PairKernel::vector : PairKernel::scalar;
    const std::size_t n = static_cast<std::size_t>(s.size());
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) {
        x[i] = s.position[i].x();
        y[i] = s.position[i].y();
    }
    RodArrays rods;
    rods.resize(n, s.shape);
    std::vector<std::uint32_t> user_rod(rods.size());
    for (std::size_t k = 0; k < n; ++k)
        for (std::size_t m = 0; m < rods_per_staple; ++m)
            user_rod[rods.index(k, m)] = static_cast<std::uint32_t>(rods_per_staple * k + m);
    std::vector<double> sines(n), cosines(n);
    place_rods(s.shape, x.data(), y.data(), s.theta.data(), IndexRange{0, n}, rods, sines.data(), cosines.data());
    NeighbourList list;
    list.build(Team(), rods, user_rod, s.box(), s.shape.D + 0.5, s.shape.A + s.shape.D + 0.5);
    PairForces out;
    out.resize(list.size());
    const PairFrame frame(s.box(), s.shape);
    for (auto _ : st) {
        pair_forces(kernel, rods, list, frame, IndexRange{0, list.size()}, out);
        benchmark::DoNotOptimize(out.records.data());
    }
    // Seconds of CPU time per pair (printed with an SI prefix: "7.1n" is 7.1 ns).
    st.counters["s/pair"] = benchmark::Counter(static_cast<double>(st.iterations()) * static_cast<double>(list.size()),
                                               benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    st.counters["pairs"] = static_cast<double>(list.size());
}
// Placing the rods (sines and cosines, three rods per staple), one thread.
void BM_PlaceRods(benchmark::State& st) {
    const State& s = packing(static_cast<int>(st.range(0)), 0.55);
    const std::size_t n = static_cast<std::size_t>(s.size());
    std::vector<double> x(n), y(n), sines(n), cosines(n);
    for (std::size_t i = 0; i < n; ++i) {
        x[i] = s.position[i].x();
        y[i] = s.position[i].y();
    }
    RodArrays rods;
    rods.resize(n, s.shape);
    for (auto _ : st) {
        place_rods(s.shape, x.data(), y.data(), s.theta.data(), IndexRange{0, n}, rods, sines.data(), cosines.data());
        benchmark::DoNotOptimize(rods.axes.data());
    }
    st.counters["ns/staple"] = benchmark::Counter(static_cast<double>(st.iterations()) * static_cast<double>(n),
                                                  benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PlaceRods)->Arg(1024)->ArgName("N");

BENCHMARK(BM_PairKernel)->ArgsProduct({{1024, 16384}, {20, 55, 80}, {0, 1}})->ArgNames({"N", "phi%", "vector"});

void sizes(benchmark::internal::Benchmark* b) {
    for (int threads : {1, 0})
        for (int N : {256, 1024, 4096, 16384, 65536})
            for (int phi : {20, 55, 80}) b->Args({N, phi, threads});
    b->ArgNames({"N", "phi%", "threads(0=all)"});
    b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_ForceEvaluation)->Apply(sizes);
BENCHMARK(BM_HeunStep)->Apply(sizes);
// The skin's trade (fewer pairs against more rebuilds) at N = 1024, phi = 0.55, both cores.
BENCHMARK(BM_HeunStepSkin)
    ->ArgsProduct({{1024}, {55}, {0}, {20, 30, 40, 50, 70, 100}})
    ->ArgNames({"N", "phi%", "threads(0=all)", "skin%"})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NeighbourBuild)->Apply(sizes);
// Where two threads start to pay (team.hpp's parallel_min_staples): Heun steps for
// N = 256 ... 1024 on one thread and on two, whatever the threshold says.
void BM_HeunStepTeam(benchmark::State& st) {
    staples::set_parallel_min_staples(0);
    heun_steps(st, 0.5);
    staples::set_parallel_min_staples(-1);
}
BENCHMARK(BM_HeunStepTeam)
    ->ArgsProduct({{256, 384, 512, 768, 1024}, {20, 55, 80}, {1, 2}})
    ->ArgNames({"N", "phi%", "threads"})
    ->Unit(benchmark::kMicrosecond);

#if STAPLES_HAVE_XSIMD
// The machine's peak on one core, against which the pair kernel is measured (README
// "Speed"): ten independent chains of fused multiply-adds on the build's widest vectors,
// two flops per lane each (xsimd::fma, which the kernel's simd::fma matches). No memory traffic, no dependency stalls.
void BM_PeakFlops(benchmark::State& st) {
    using V = xsimd::batch<double>;
    constexpr int chains = 10;
    V acc[chains];
    for (int c = 0; c < chains; ++c) acc[c] = V(1.0 + 1e-3 * c);
    const V m(0.9999999), a(1e-9);
    constexpr int rounds = 1000;
    for (auto _ : st) {
        V reg[chains];  // its address never escapes, so it stays in registers
        for (int c = 0; c < chains; ++c) reg[c] = acc[c];
        for (int r = 0; r < rounds; ++r)
            for (int c = 0; c < chains; ++c) reg[c] = xsimd::fma(reg[c], m, a);
        for (int c = 0; c < chains; ++c) acc[c] = reg[c];
        benchmark::DoNotOptimize(acc);
    }
    st.counters["flop/s"] = benchmark::Counter(2.0 * V::size * chains * rounds * static_cast<double>(st.iterations()),
                                               benchmark::Counter::kIsRate);
    st.counters["lanes"] = static_cast<double>(V::size);
}
BENCHMARK(BM_PeakFlops);
#endif

}  // namespace

BENCHMARK_MAIN();

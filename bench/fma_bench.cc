// The CPU's peak rate of fused multiply-adds on 8-lane (AVX2) and 16-lane
// (AVX-512) float vectors: 12 independent accumulator chains (enough to
// cover the FMA latency; 12 ymm accumulators and 2 operands fit AVX2's 16
// registers), no memory operands. The GEMM kernels' speeds in
// docs/performance.md are compared with these peaks: a kernel cannot beat its
// width's peak.
// x86-64 only.
#include <benchmark/benchmark.h>

#if defined(__x86_64__)
#include <immintrin.h>

namespace {

constexpr int kChains = 12;
constexpr int64_t kSteps = 1 << 16;  // FMAs per chain per iteration

__attribute__((target("avx2,fma"))) float RunYmm(float x, float y) {
  __m256 acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = _mm256_set1_ps(0.001f * static_cast<float>(i));
  const __m256 a = _mm256_set1_ps(x), b = _mm256_set1_ps(y);
  for (int64_t k = 0; k < kSteps; ++k) {
#pragma GCC unroll 12
    for (int i = 0; i < kChains; ++i) acc[i] = _mm256_fmadd_ps(acc[i], a, b);
  }
  float s = 0;
  for (int i = 0; i < kChains; ++i) s += _mm256_cvtss_f32(acc[i]);
  return s;
}

__attribute__((target("avx512f"))) float RunZmm(float x, float y) {
  __m512 acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = _mm512_set1_ps(0.001f * static_cast<float>(i));
  const __m512 a = _mm512_set1_ps(x), b = _mm512_set1_ps(y);
  for (int64_t k = 0; k < kSteps; ++k) {
#pragma GCC unroll 12
    for (int i = 0; i < kChains; ++i) acc[i] = _mm512_fmadd_ps(acc[i], a, b);
  }
  float s = 0;
  for (int i = 0; i < kChains; ++i) s += _mm512_cvtss_f32(acc[i]);
  return s;
}

// items_per_second: FMA instructions per second; GFLOPs: 2 * lanes of them.
void BM_FmaPeak(benchmark::State& state) {
  const bool zmm = state.range(0) == 16;
  const bool supported = zmm ? __builtin_cpu_supports("avx512f")
                             : __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  if (!supported) {
    state.SkipWithError("not supported by this CPU");
    return;
  }
  // Operands the compiler cannot know, so that it cannot fold the chains.
  volatile float x = 0.999f, y = 0.0001f;
  for (auto _ : state) benchmark::DoNotOptimize(zmm ? RunZmm(x, y) : RunYmm(x, y));
  const double fmas = static_cast<double>(state.iterations()) * kChains * kSteps;
  state.SetItemsProcessed(static_cast<int64_t>(fmas));
  state.counters["GFLOPs"] =
      benchmark::Counter(fmas * 2 * static_cast<double>(state.range(0)) / 1e9,
                         benchmark::Counter::kIsRate);
  state.SetLabel(zmm ? "zmm (AVX-512)" : "ymm (AVX2+FMA)");
}
BENCHMARK(BM_FmaPeak)->Arg(8)->Arg(16);

}  // namespace
#endif

BENCHMARK_MAIN();

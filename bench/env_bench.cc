// CartPole throughput: steps per second with random actions (resets on
// termination or truncation included), and the cost of a reset.
//
//   build/bench/env_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "core/random.h"
#include "env/cartpole.h"
#include "env/vector_cartpole.h"

namespace qpole {
namespace {

// One item = one env.step(); episode ends trigger an unseeded Reset(), as a
// training loop would. Actions are coin flips from their own Pcg64.
void BM_StepRandomActions(benchmark::State& state) {
  CartPoleConfig config;
  config.integrator =
      state.range(0) == 0 ? Integrator::kEuler : Integrator::kSemiImplicitEuler;
  CartPole env(config);
  Pcg64 actions(MakeStream(1, Stream::kExploration));
  env.Reset(0);
  int64_t episodes = 0;
  uint64_t bits = 0;
  int bits_left = 0;
  for (auto _ : state) {
    if (bits_left == 0) {
      bits = actions.NextUint64();
      bits_left = 64;
    }
    const int action = static_cast<int>(bits & 1);
    bits >>= 1;
    --bits_left;
    const StepResult r = env.Step(action);
    benchmark::DoNotOptimize(r);
    if (r.terminated || r.truncated) {
      env.Reset();
      ++episodes;
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["steps_per_episode"] = benchmark::Counter(
      static_cast<double>(state.iterations()) / (episodes > 0 ? episodes : 1));
}
BENCHMARK(BM_StepRandomActions)->Arg(0)->Arg(1)->ArgNames({"semi_implicit"});

// As above, but one action draw (NextUint64) per step: the cost a plain
// epsilon-greedy loop that draws a fresh number every step would see.
void BM_StepRandomActionsOneDrawPerStep(benchmark::State& state) {
  CartPole env;
  Pcg64 actions(MakeStream(1, Stream::kExploration));
  env.Reset(0);
  for (auto _ : state) {
    const StepResult r = env.Step(static_cast<int>(actions.UniformInt(2)));
    benchmark::DoNotOptimize(r);
    if (r.terminated || r.truncated) env.Reset();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_StepRandomActionsOneDrawPerStep);

// Unseeded reset: four uniform draws from the env's generator.
void BM_Reset(benchmark::State& state) {
  CartPole env;
  env.Reset(0);
  for (auto _ : state) benchmark::DoNotOptimize(env.Reset());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Reset);

// Seeded reset: builds SeedSequence + Pcg64 (allocates in SeedSequence).
void BM_ResetSeeded(benchmark::State& state) {
  CartPole env;
  uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(env.Reset(seed++));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ResetSeeded);

// The vector env (Python's qpole.vector.CartPole without Python): one item
// = one sub-environment step, autoresets included; args: envs, threads (0:
// the default, one per core for batches of 2 x 512 or more). Actions are
// pre-drawn coin flips, 64 batches of them cycled.
void BM_VectorStep(benchmark::State& state) {
  const int64_t n = state.range(0);
  VectorCartPole env(n, CartPoleConfig{}, static_cast<int>(state.range(1)));
  std::vector<float> obs(static_cast<size_t>(4 * n));
  std::vector<double> reward(static_cast<size_t>(n));
  std::vector<char> terminated(static_cast<size_t>(n)), truncated(static_cast<size_t>(n));
  Pcg64 rng(MakeStream(1, Stream::kExploration));
  std::vector<int64_t> actions(static_cast<size_t>(64 * n));
  for (int64_t& a : actions) a = static_cast<int64_t>(rng.UniformInt(2));
  env.Reset(uint64_t{0}, obs.data());
  int64_t batch = 0;
  for (auto _ : state) {
    env.Step(actions.data() + n * (batch++ & 63), obs.data(), reward.data(),
             reinterpret_cast<bool*>(terminated.data()), reinterpret_cast<bool*>(truncated.data()));
    benchmark::DoNotOptimize(obs.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_VectorStep)
    ->ArgsProduct({{256, 1024, 4096}, {1, 0}})
    ->ArgNames({"envs", "threads"})
    ->UseRealTime();

}  // namespace
}  // namespace qpole

BENCHMARK_MAIN();

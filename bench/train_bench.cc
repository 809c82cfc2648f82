// Whole-run timings of the training loops (no files written):
//   * tabular Q-learning steps per second and the report's full
//     10,000-episode preset (configs/seed/tabular.toml);
//   * the report's DQN and Double DQN presets (180 episodes);
//   * the tuned Double DQN preset until its periodic evaluation scores 500.
//
//   build/bench/train_bench --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <filesystem>

#include "agents/dqn.h"
#include "run/run_config.h"
#include "tabular/q_learning.h"

namespace qpole {
namespace {

RunConfig Preset(const char* relative) {
  static std::vector<std::unique_ptr<BoundRunConfig>> keep;
  keep.push_back(std::make_unique<BoundRunConfig>());
  keep.back()->Load(std::filesystem::path(QPOLE_SOURCE_DIR) / "configs" / relative, {});
  return keep.back()->config();
}

// The report's tabular preset, all 10,000 episodes. items = env steps.
void BM_TabularReportPreset(benchmark::State& state) {
  const RunConfig c = Preset("seed/tabular.toml");
  int64_t steps = 0;
  for (auto _ : state) {
    TabularTrainer t(c.tabular, c.env, static_cast<uint64_t>(state.range(0)));
    while (!t.Finished()) t.RunEpisode();
    steps += t.total_steps();
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_TabularReportPreset)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(3);

void RunDqn(benchmark::State& state, const char* preset) {
  const RunConfig c = Preset(preset);
  int64_t steps = 0, updates = 0;
  for (auto _ : state) {
    DqnTrainer t(c.dqn, c.env, static_cast<uint64_t>(state.range(0)));
    while (!t.Finished()) t.RunEpisode();
    steps += t.total_steps();
    updates += t.updates();
  }
  state.SetItemsProcessed(steps);
  state.counters["env_steps"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.counters["updates"] =
      benchmark::Counter(static_cast<double>(updates), benchmark::Counter::kAvgIterations);
}

// The report's DQN preset: 180 episodes, 4-24-24-2, batch 64.
void BM_DqnReportPreset(benchmark::State& state) { RunDqn(state, "seed/dqn.toml"); }
BENCHMARK(BM_DqnReportPreset)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_DdqnReportPreset(benchmark::State& state) { RunDqn(state, "seed/ddqn.toml"); }
BENCHMARK(BM_DdqnReportPreset)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(3);

// The hand-made Double DQN config (configs/base/ddqn.toml, the base of its
// tuning, whose shipped preset trains its whole budget) until a 10-episode
// evaluation scores 500 (seeds 0-4 as in the learning test).
void BM_TunedDdqnToSolve(benchmark::State& state) { RunDqn(state, "base/ddqn.toml"); }
BENCHMARK(BM_TunedDdqnToSolve)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Iterations(1);

// The Rainbow family's hand-made configs (configs/base/) until their periodic
// evaluation scores 500 (or the step budget ends), seeds 0-4; wall time
// includes the periodic evaluations.
void BM_TunedRainbowToSolve(benchmark::State& state) { RunDqn(state, "base/rainbow.toml"); }
BENCHMARK(BM_TunedRainbowToSolve)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_TunedC51ToSolve(benchmark::State& state) { RunDqn(state, "base/c51.toml"); }
BENCHMARK(BM_TunedC51ToSolve)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_TunedDuelingToSolve(benchmark::State& state) { RunDqn(state, "base/dueling.toml"); }
BENCHMARK(BM_TunedDuelingToSolve)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace qpole

BENCHMARK_MAIN();

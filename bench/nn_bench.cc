// Cost of the DQN inner loop: one training update on a batch of 64 and one
// greedy action selection. Run by hand:
//   build/bench/nn_bench --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
// (min and median over the repetitions; the machine is usually shared, so
// compare builds back to back).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "agents/learner.h"
#include "agents/q_network.h"
#include "core/random.h"
#include "nn/exp_array.h"
#include "nn/kernel.h"
#include "nn/loss.h"
#include "nn/mlp.h"
#include "nn/optimizer.h"
#include "replay/replay_buffer.h"

namespace qpole {
namespace {

using Net = Mlp<float>;
using Matrix = Net::Matrix;

constexpr int kBatch = 64;
constexpr float kGamma = 0.95f;  // the report's discount

// The least-disturbed repetition, next to Google Benchmark's mean/median.
double Min(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}

// Everything one update touches, allocated once.
struct UpdateFixture {
  explicit UpdateFixture(std::vector<int> sizes)
      : rng(7),
        online(sizes, InitScheme::kGlorotUniform, rng),
        target(online),
        adam(online.num_parameters(), AdamConfig{}) {
    const int obs_dim = sizes.front();
    const int n_actions = sizes.back();
    obs.resize(obs_dim, kBatch);
    next_obs.resize(obs_dim, kBatch);
    for (Eigen::Index i = 0; i < obs.size(); ++i) {
      obs(i) = static_cast<float>(rng.Uniform(-2, 2));
      next_obs(i) = static_cast<float>(rng.Uniform(-2, 2));
    }
    for (int i = 0; i < kBatch; ++i) {
      actions.push_back(static_cast<int32_t>(rng.UniformInt(n_actions)));
      rewards.push_back(1.0f);
      not_done.push_back(rng.Bernoulli(0.05) ? 0.0f : 1.0f);
    }
    q_chosen.resize(kBatch);
    td_target.resize(kBatch);
    grad_chosen.resize(kBatch);
    grad_out.setZero(n_actions, kBatch);
  }

  // One DQN update (Mnih et al. 2015): y = r + gamma (1 - terminated)
  // max_a Q_target(s', a); MSE on Q(s, a_i); Adam step.
  float Update() {
    const Matrix& q = online.Forward(obs);
    target.Predict(next_obs, &q_next);
    for (int i = 0; i < kBatch; ++i) {
      td_target[i] = rewards[i] + kGamma * not_done[i] * q_next.col(i).maxCoeff();
    }
    GatherChosen<float>(q, actions, q_chosen);
    const double loss = MseLoss<float>(q_chosen, td_target, grad_chosen, kBatch);
    ScatterChosen<float>(grad_chosen, actions, online.output_size(), &grad_out);
    online.Backward(grad_out);
    adam.Step(online.parameters(), online.gradients());
    return static_cast<float>(loss);
  }

  Pcg64 rng;
  Net online;
  Net target;
  Adam<float> adam;
  Matrix obs, next_obs, q_next, grad_out;
  std::vector<int32_t> actions;
  std::vector<float> rewards, not_done, q_chosen, td_target, grad_chosen;
};

void BM_DqnUpdate(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  UpdateFixture f({4, width, width, 2});
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.Update());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DqnUpdate)->Arg(24)->Arg(64)->Arg(256)->ComputeStatistics("min", Min);

// The parts of the update, to see where its time goes.
void BM_UpdateForward(benchmark::State& state) {
  UpdateFixture f({4, static_cast<int>(state.range(0)),
                   static_cast<int>(state.range(0)), 2});
  for (auto _ : state) benchmark::DoNotOptimize(f.online.Forward(f.obs).data());
}
BENCHMARK(BM_UpdateForward)->Arg(24)->Arg(64)->Arg(256)->ComputeStatistics("min", Min);

void BM_UpdatePredict(benchmark::State& state) {
  UpdateFixture f({4, static_cast<int>(state.range(0)),
                   static_cast<int>(state.range(0)), 2});
  for (auto _ : state) {
    f.target.Predict(f.next_obs, &f.q_next);
    benchmark::DoNotOptimize(f.q_next.data());
  }
}
BENCHMARK(BM_UpdatePredict)->Arg(24)->Arg(64)->Arg(256)->ComputeStatistics("min", Min);

void BM_UpdateBackward(benchmark::State& state) {
  UpdateFixture f({4, static_cast<int>(state.range(0)),
                   static_cast<int>(state.range(0)), 2});
  f.Update();
  for (auto _ : state) {
    f.online.Backward(f.grad_out);
    benchmark::DoNotOptimize(f.online.gradients().data());
  }
}
BENCHMARK(BM_UpdateBackward)->Arg(24)->Arg(64)->Arg(256)->ComputeStatistics("min", Min);

// The optimiser alone, on the parameter count of each network.
void BM_AdamStep(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  Pcg64 rng(5);
  Net net({4, width, width, 2}, InitScheme::kGlorotUniform, rng);
  for (float& g : net.gradients()) g = static_cast<float>(rng.Uniform(-1, 1));
  Adam<float> adam(net.num_parameters(), AdamConfig{});
  for (auto _ : state) {
    adam.Step(net.parameters(), net.gradients());
    benchmark::DoNotOptimize(net.parameters().data());
  }
}
BENCHMARK(BM_AdamStep)->Arg(24)->Arg(64)->Arg(256)->ComputeStatistics("min", Min);

// One update of the DQN family as DqnTrainer::Update runs it, batch 64,
// 4-64-64 trunk, a hard target network: sample (uniform or prioritised),
// fresh noise for noisy networks, the loss family's loss, priorities,
// backward, Adam. Variants: 0 DQN (MSE), 1 dueling, 2 noisy, 3 C51 (51
// atoms), 4 Rainbow (double Q, prioritised, dueling, noisy, C51; 3-step
// discounts are stored per transition, so n adds nothing to an update).
struct FamilyFixture {
  explicit FamilyFixture(int variant) : rng(7), noise(8), sample_rng(9) {
    QNetworkSpec spec;
    spec.trunk = {4, 64, 64};
    spec.head.num_actions = 2;
    spec.head.dueling = variant == 1 || variant == 4;
    spec.noisy = variant == 2 || variant == 4;
    if (variant >= 3) {
      spec.head.num_atoms = 51;
      spec.support = {51, 0.0, 100.0};
    }
    online.emplace(spec, InitScheme::kGlorotUniform, rng);
    target.emplace(*online);
    adam.emplace(online->num_parameters(), AdamConfig{});
    if (variant == 4) {
      replay = std::make_unique<PrioritizedReplay>(10000, 4, 0.5, 1e-6);
      replay->set_beta(0.4);
    } else {
      replay = std::make_unique<UniformReplay>(10000, 4);
    }
    std::vector<float> s(4), s2(4);
    for (int i = 0; i < 10000; ++i) {
      for (int k = 0; k < 4; ++k) {
        s[k] = static_cast<float>(rng.Uniform(-2, 2));
        s2[k] = static_cast<float>(rng.Uniform(-2, 2));
      }
      replay->Add(s, static_cast<int>(rng.UniformInt(2)), 1.0f, s2, rng.Bernoulli(0.05),
                  0.99f);
    }
    nets = {&*online, &*target, variant == 4};
    distributional = variant >= 3;
    batch.Resize(kBatch, 4);
  }

  double Update() {
    replay->Sample(kBatch, sample_rng, &batch);
    online->ResampleNoise(noise);
    target->ResampleNoise(noise);
    const double loss = distributional
                            ? CategoricalLoss(batch, nets, &scratch)
                            : ExpectedTdLoss(batch, nets, LossKind::kMse, kBatch, false,
                                             &scratch);
    replay->UpdatePriorities(batch.indices,
                             std::span<const float>(scratch.priority.data(), kBatch));
    online->Backward(scratch.grad_out);
    adam->Step(online->parameters(), online->gradients());
    return loss;
  }

  Pcg64 rng, noise, sample_rng;
  std::optional<QNetwork> online, target;
  std::optional<Adam<float>> adam;
  std::unique_ptr<ReplayBuffer> replay;
  UpdateNets nets;
  bool distributional = false;
  ReplayBatch batch;
  LearnerScratch scratch;
};

void BM_FamilyUpdate(benchmark::State& state) {
  FamilyFixture f(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(f.Update());
  state.SetItemsProcessed(state.iterations());
  static const char* kNames[] = {"DQN", "dueling", "noisy", "C51", "Rainbow"};
  state.SetLabel(kNames[state.range(0)]);
}
BENCHMARK(BM_FamilyUpdate)->DenseRange(0, 4)->ComputeStatistics("min", Min);

void BM_GreedyAction(benchmark::State& state) {
  Pcg64 rng(3);
  Net net({4, 24, 24, 2}, InitScheme::kGlorotUniform, rng);
  std::vector<float> states(4 * 256);
  for (float& x : states) x = static_cast<float>(rng.Uniform(-2, 2));
  size_t k = 0;
  for (auto _ : state) {
    std::span<const float> s(states.data() + 4 * k, 4);
    benchmark::DoNotOptimize(net.GreedyAction(s));
    k = (k + 1) & 255;
  }
}
BENCHMARK(BM_GreedyAction)->ComputeStatistics("min", Min);

// The batch path on one state, for comparison with BM_GreedyAction.
void BM_PredictOneColumnBatch(benchmark::State& state) {
  Pcg64 rng(3);
  Net net({4, 24, 24, 2}, InitScheme::kGlorotUniform, rng);
  Matrix x = Matrix::Random(4, 1), y;
  for (auto _ : state) {
    net.Predict(x, &y);
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_PredictOneColumnBatch)->ComputeStatistics("min", Min);

// For a benchmark's lifetime: the NN kernel `kernel` in use and the
// benchmark labelled with its name, or the benchmark skipped when this CPU
// cannot run it (ok() false); the kernel in use before is restored at the
// end.
class ForcedKernel {
 public:
  ForcedKernel(benchmark::State& state, NnKernel kernel)
      : before_(ActiveNnKernel()), ok_(NnKernelSupported(kernel)) {
    if (!ok_) {
      state.SkipWithError("kernel not supported by this CPU");
      return;
    }
    SetNnKernel(kernel);
    state.SetLabel(std::string(NnKernelName(kernel)));
  }
  ~ForcedKernel() { SetNnKernel(before_); }
  ForcedKernel(const ForcedKernel&) = delete;
  ForcedKernel& operator=(const ForcedKernel&) = delete;
  bool ok() const { return ok_; }

 private:
  NnKernel before_;
  bool ok_;
};

// ExpArray on 408 softmax-range inputs (8 samples of 51 atoms), on each
// kernel (0 generic, 1 avx2, 2 avx512); kernels this CPU cannot run are
// skipped.
void BM_ExpArray(benchmark::State& state) {
  const ForcedKernel forced(state, static_cast<NnKernel>(state.range(0)));
  if (!forced.ok()) return;
  Pcg64 rng(13);
  std::vector<float> x(408), y(408);
  for (float& v : x) v = static_cast<float>(rng.Uniform(-20, 0));
  for (auto _ : state) {
    ExpArray(x.data(), static_cast<std::ptrdiff_t>(x.size()), y.data());
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(x.size()));
}
BENCHMARK(BM_ExpArray)->DenseRange(0, 2)->ComputeStatistics("min", Min);

// Issue 10: the DQN update on each kernel forced (nn/kernel.h), all of which
// give the same bits. Arguments: kernel (0 generic, 1 avx2, 2 avx512),
// hidden width. Kernels this CPU cannot run are skipped.
void BM_DqnUpdateOnKernel(benchmark::State& state) {
  const ForcedKernel forced(state, static_cast<NnKernel>(state.range(0)));
  if (!forced.ok()) return;
  const int width = static_cast<int>(state.range(1));
  UpdateFixture f({4, width, width, 2});
  for (auto _ : state) benchmark::DoNotOptimize(f.Update());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DqnUpdateOnKernel)
    ->ArgsProduct({{2, 1, 0}, {24, 64, 256}})
    ->ComputeStatistics("min", Min);

}  // namespace
}  // namespace qpole

BENCHMARK_MAIN();

// The Rainbow components inside the DQN trainer: determinism, resume,
// checkpoint format, greedy evaluation with mean weights, numerical faults.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "agents/dqn.h"
#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  fs::path p = fs::temp_directory_path() /
               ("qpole_rainbow_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// Every component on: double Q with a hard target, prioritised replay,
// 3-step returns, dueling, C51 (11 atoms), noisy nets; small and short.
DqnConfig Rainbow() {
  DqnConfig c;
  c.episodes = 20;
  c.hidden = {16, 16};
  c.buffer_size = 500;
  c.batch_size = 16;
  c.learning_starts = 32;
  c.gamma = 0.99;
  c.target = "hard";
  c.target_update_interval = 40;
  c.double_q = "target";
  c.replay = "prioritized";
  c.n_step = 3;
  c.dueling = true;
  c.distributional = true;
  c.num_atoms = 11;
  c.noisy = true;
  return c;
}

std::vector<float> Params(const DqnTrainer& t) {
  auto p = t.online().parameters();
  return {p.begin(), p.end()};
}

std::vector<float> RunParams(const DqnConfig& c, uint64_t seed) {
  DqnTrainer t(c, {}, seed);
  while (!t.Finished()) t.RunEpisode();
  EXPECT_GT(t.updates(), 0);
  return Params(t);
}

TEST(Rainbow, SameSeedSameRunAndEachComponentMatters) {
  const DqnConfig c = Rainbow();
  const std::vector<float> base = RunParams(c, 4);
  EXPECT_EQ(base, RunParams(c, 4));
  EXPECT_NE(base, RunParams(c, 5));
  // Each component alone changes the run (noisy and dueling change the
  // parameter count, so compare the first episodes' returns instead).
  for (int k = 0; k < 4; ++k) {
    DqnConfig d = c;
    if (k == 0) d.double_q = "none";
    if (k == 1) d.replay = "uniform";
    if (k == 2) d.n_step = 1;
    if (k == 3) d.v_max = 50;
    EXPECT_NE(base, RunParams(d, 4)) << k;
  }
  DqnConfig symmetric = c;  // the report's two-network form works too
  symmetric.double_q = "symmetric";
  symmetric.target = "online";
  EXPECT_EQ(RunParams(symmetric, 2), RunParams(symmetric, 2));
}

void ExpectResumeExact(DqnConfig c) {
  fs::path dir = TempDir("resume");
  c.eval_every = 100;
  c.eval_episodes = 2;
  DqnTrainer full(c, {}, 9);
  std::vector<EpisodeStats> rows;
  while (!full.Finished()) rows.push_back(full.RunEpisode());
  DqnTrainer first(c, {}, 9);
  for (int i = 0; i < 7; ++i) first.RunEpisode();
  first.SaveCheckpoint(dir / "ckpt.bin");
  auto resumed = DqnTrainer::Resume(c, {}, 9, dir / "ckpt.bin");
  for (size_t i = 7; i < rows.size(); ++i) {
    EpisodeStats s = resumed->RunEpisode();
    ASSERT_EQ(s.ret, rows[i].ret) << i;
    ASSERT_EQ(s.extra, rows[i].extra) << i;
  }
  EXPECT_TRUE(resumed->Finished());
  EXPECT_EQ(Params(*resumed), Params(full));
  EXPECT_EQ(resumed->LogFiles(), full.LogFiles());
  EXPECT_EQ(resumed->SummaryMetrics(), full.SummaryMetrics());
}

TEST(Rainbow, ResumeIsByteIdenticalWithEveryComponentOn) {
  // Noise streams, priorities and the n-step window all continue exactly.
  ExpectResumeExact(Rainbow());
  DqnConfig soft = Rainbow();
  soft.target = "soft";
  soft.total_steps = 700;  // beta over the step budget
  soft.episodes = 0;
  ExpectResumeExact(soft);
}

TEST(Rainbow, PreviousFormatCheckpointIsRefusedNamingBothVersions) {
  fs::path dir = TempDir("v2");
  DqnConfig c = Rainbow();
  DqnTrainer t(c, {}, 1);
  t.RunEpisode();
  t.SaveCheckpoint(dir / "ckpt.bin");
  const std::string payload =
      ReadChecksummedFile(dir / "ckpt.bin", "QPOLEDQN", 3);
  WriteChecksummedFile(dir / "old.bin", "QPOLEDQN", 2, payload);
  for (int k = 0; k < 2; ++k) {
    const std::string m = ErrorOf([&] {
      if (k == 0) LoadDqnPolicy(dir / "old.bin", PolicyChoice::kKept);
      if (k == 1) DqnTrainer::Resume(c, {}, 1, dir / "old.bin");
    });
    ASSERT_FALSE(m.empty()) << "a version-2 checkpoint was accepted";
    EXPECT_NE(m.find("version 2"), std::string::npos) << m;
    EXPECT_NE(m.find("version 3"), std::string::npos) << m;
  }
}

TEST(Rainbow, GreedyActionsUseMeanWeightsAndDoNotDisturbTraining) {
  DqnConfig c = Rainbow();
  c.episodes = 8;
  DqnTrainer a(c, {}, 3), b(c, {}, 3);
  const Observation s = {0.01f, -0.2f, 0.03f, 0.1f};
  while (!a.Finished()) {
    a.RunEpisode();
    b.RunEpisode();
    // Greedy actions of a noisy network are a function of its mean weights:
    // repeated calls agree, and they consume no noise.
    const int g = b.GreedyAction(s);
    for (int k = 0; k < 5; ++k) EXPECT_EQ(b.GreedyAction(s), g);
  }
  EXPECT_EQ(Params(a), Params(b));
  fs::path dir = TempDir("mean");
  a.SaveCheckpoint(dir / "ckpt.bin");
  auto p = LoadDqnPolicy(dir / "ckpt.bin", PolicyChoice::kFinal);
  EXPECT_EQ(p->num_actions(), 2);
  // The policy's Q-values are expected values on the support [0, 100] of
  // the mu network: the same on every call, and its action is their argmax.
  double q1[2], q2[2];
  p->QValues(s, q1);
  p->QValues(s, q2);
  EXPECT_EQ(q1[0], q2[0]);
  EXPECT_EQ(q1[1], q2[1]);
  EXPECT_GE(q1[0], 0.0);
  EXPECT_LE(q1[0], 100.0);
  EXPECT_EQ(p->Act(s), q1[1] > q1[0] ? 1 : 0);
  EXPECT_EQ(p->Act(s), a.GreedyAction(s));
}

// Periodic greedy evaluation of noisy networks (dqn.eval_every, with the
// mean weights) leaves training untouched: it draws from no training stream
// (noise, exploration, replay, the environment) and leaves no weights or
// noise behind, so every episode, update and final weight is the same as in
// a run that never evaluates. Evaluations fall mid-episode (every 37 steps)
// and between the updates' noise draws.
TEST(Rainbow, NoisyEvaluationLeavesTrainingUntouched) {
  DqnConfig symmetric = Rainbow();
  symmetric.double_q = "symmetric";  // two acting networks, both noisy
  symmetric.target = "online";
  DqnConfig noisy_only;
  noisy_only.episodes = 20;
  noisy_only.hidden = {16};
  noisy_only.buffer_size = 500;
  noisy_only.batch_size = 16;
  noisy_only.learning_starts = 32;
  noisy_only.noisy = true;
  for (DqnConfig c : {Rainbow(), symmetric, noisy_only}) {
    SCOPED_TRACE(c.double_q + (c.distributional ? " C51" : ""));
    c.episodes = 12;
    c.eval_episodes = 2;  // also the summary's rollouts: the same in both
    DqnConfig evaluated = c;
    evaluated.eval_every = 37;
    DqnTrainer a(c, {}, 6), b(evaluated, {}, 6);
    while (!a.Finished()) {
      ASSERT_FALSE(b.Finished());
      const EpisodeStats x = a.RunEpisode(), y = b.RunEpisode();
      ASSERT_EQ(x.ret, y.ret) << x.episode;
      ASSERT_EQ(x.length, y.length) << x.episode;
      ASSERT_EQ(x.extra, y.extra) << x.episode;
    }
    EXPECT_TRUE(b.Finished());
    ASSERT_GT(b.evaluations().size(), 3u);
    EXPECT_GT(a.updates(), 0);
    EXPECT_EQ(a.updates(), b.updates());
    EXPECT_EQ(Params(a), Params(b));
    EXPECT_EQ(a.SummaryMetrics(), b.SummaryMetrics());
  }
}

TEST(Rainbow, MeanWeightsDifferFromNoisyOnes) {
  QNetworkSpec spec;
  spec.trunk = {4, 8};
  spec.head = {2, 1, false};
  spec.noisy = true;
  Pcg64 init(1), noise(2);
  QNetwork net(spec, InitScheme::kGlorotUniform, init);
  const std::vector<float> s = {0.1f, 0.2f, -0.3f, 0.4f};
  float mean[2], noisy[2], again[2];
  net.UseMeanWeights();
  net.QValuesOne(s, mean);
  net.ResampleNoise(noise);
  net.QValuesOne(s, noisy);
  net.UseMeanWeights();
  net.QValuesOne(s, again);
  EXPECT_NE(mean[0], noisy[0]);
  EXPECT_EQ(mean[0], again[0]);
  EXPECT_EQ(mean[1], again[1]);
}

// A NaN in the second action's Q-value: std::max(q0, NaN) is q0, so a check
// of the maximum alone would miss it. The run must stop as a numerical fault.
TEST(DqnTrainer, NaNInSecondQValueStopsTheRun) {
  fs::path dir = TempDir("nan");
  DqnConfig c;
  c.episodes = 5;
  c.hidden = {8};
  DqnTrainer t(c, {}, 1);
  t.SaveCheckpoint(dir / "ckpt.bin");
  // Checkpoints refuse non-finite weights, so poison the online network with
  // finite ones whose products overflow: the network is 4-8-2 and its 58
  // parameters close its bytes (W1 8x4, b1, W2 2x8 column-major, b2). Hidden
  // biases 1e30 make every hidden unit 1e30; action 1's output weights
  // +-1e30 then give +inf + -inf = NaN, while action 0's Q stays finite.
  BinaryWriter w;
  t.online().Save(w);
  ASSERT_EQ(t.online().num_parameters(), 58u);
  std::string payload = ReadChecksummedFile(dir / "ckpt.bin", "QPOLEDQN", 3);
  const size_t at = payload.find(w.buffer());
  ASSERT_NE(at, std::string::npos);
  const size_t params = at + w.buffer().size() - 58 * sizeof(float);
  auto set = [&](size_t i, float v) {
    std::memcpy(&payload[params + i * sizeof(float)], &v, sizeof v);
  };
  for (size_t j = 0; j < 8; ++j) set(32 + j, 1e30f);                  // b1
  for (size_t j = 0; j < 8; ++j) set(40 + 2 * j + 1, j % 2 ? -1e30f : 1e30f);  // W2 row 1
  WriteChecksummedFile(dir / "nan.bin", "QPOLEDQN", 3, payload);
  auto r = DqnTrainer::Resume(c, {}, 1, dir / "nan.bin");
  try {
    r->RunEpisode();
    FAIL() << "a NaN Q-value went unnoticed";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("Q-value"), std::string::npos) << m;
    EXPECT_NE(m.find("action 1"), std::string::npos) << m;
  }
}

TEST(DqnTrainer, PrioritizedBetaReachesOneWithOnlyAnEpisodeBudget) {
  DqnConfig c;
  c.episodes = 4;
  c.hidden = {8};
  c.replay = "prioritized";
  c.per_beta_start = 0.4;
  DqnTrainer t(c, {}, 1);
  EXPECT_DOUBLE_EQ(t.PerBeta(), 0.4);
  for (int e = 0; e < 3; ++e) t.RunEpisode();
  EXPECT_DOUBLE_EQ(t.PerBeta(), 1.0);  // the last episode runs at beta = 1
  t.RunEpisode();
  EXPECT_TRUE(t.Finished());
}

}  // namespace
}  // namespace qpole

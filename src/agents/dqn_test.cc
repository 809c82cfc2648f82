#include "agents/dqn.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <cmath>
#include <iostream>
#include <sstream>

#include "core/heap_shift.h"
#include "core/io.h"

#include "core/error.h"
#include "core/error_testing.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  // The process id keeps concurrent test processes apart.
  fs::path p = fs::temp_directory_path() /
               ("qpole_dqn_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// A hand-made batch of three transitions: ordinary, terminated, and one that
// was truncated by the time limit (stored with done = 0, so it bootstraps).
struct HandBatch {
  Eigen::VectorXf rewards{{1.0f, 1.0f, 1.0f}};
  Eigen::VectorXf done{{0.0f, 1.0f, 0.0f}};
  // Columns are transitions, rows actions.
  Eigen::MatrixXf eval{{2.0f, 5.0f, 3.0f}, {4.0f, 1.0f, -1.0f}};
  Eigen::MatrixXf select{{0.5f, 9.0f, 7.0f}, {0.1f, 0.0f, 7.0f}};
};

TEST(DqnTargets, MaxOverEvaluatorNoBootstrapOnTermination) {
  HandBatch b;
  Eigen::VectorXf y;
  DqnTargets(b.rewards, b.done, b.eval, 0.5f, &y);
  EXPECT_FLOAT_EQ(y(0), 1.0f + 0.5f * 4.0f);
  EXPECT_FLOAT_EQ(y(1), 1.0f);               // terminated
  EXPECT_FLOAT_EQ(y(2), 1.0f + 0.5f * 3.0f);  // truncated: bootstrapped
}

TEST(DoubleDqnTargets, SelectorPicksEvaluatorValues) {
  HandBatch b;
  Eigen::VectorXf y;
  DoubleDqnTargets(b.rewards, b.done, b.select, b.eval, 0.5f, &y);
  // Column 0: selector prefers action 0 (0.5 > 0.1), evaluator says 2.
  EXPECT_FLOAT_EQ(y(0), 1.0f + 0.5f * 2.0f);
  EXPECT_FLOAT_EQ(y(1), 1.0f);
  // Column 2: a tie in the selector goes to action 0: evaluator 3.
  EXPECT_FLOAT_EQ(y(2), 1.0f + 0.5f * 3.0f);
  // Double DQN's target is never above DQN's on the same batch.
  Eigen::VectorXf y_dqn;
  DqnTargets(b.rewards, b.done, b.eval, 0.5f, &y_dqn);
  for (int i = 0; i < 3; ++i) EXPECT_LE(y(i), y_dqn(i));
}

TEST(StopsBootstrap, TruncationBootstrapsUnlessAsked) {
  StepResult s;
  s.truncated = true;
  EXPECT_FALSE(StopsBootstrap(s, false));
  EXPECT_TRUE(StopsBootstrap(s, true));
  s.truncated = false;
  s.terminated = true;
  EXPECT_TRUE(StopsBootstrap(s, false));
  s.terminated = false;
  EXPECT_FALSE(StopsBootstrap(s, true));
}

DqnConfig Small() {
  DqnConfig c;
  c.episodes = 25;
  c.hidden = {16, 16};
  c.buffer_size = 500;
  c.batch_size = 32;
  c.learning_starts = 32;
  return c;
}

// Prioritised 3-step DQN that stops at its first evaluation, at step 130,
// inside an episode.
DqnConfig PerNStepForStop() {
  DqnConfig c = Small();
  c.episodes = 0;
  c.total_steps = 5000;
  c.replay = "prioritized";
  c.n_step = 3;
  c.eval_every = 130;
  c.eval_episodes = 2;
  c.stop_at_eval_return = 1.0;
  return c;
}

std::vector<float> Params(const DqnTrainer& t) {
  auto p = t.online().parameters();
  return {p.begin(), p.end()};
}

void ExpectSameRun(const DqnConfig& c) {
  DqnTrainer a(c, {}, 5), b(c, {}, 5);
  while (!a.Finished()) {
    EpisodeStats x = a.RunEpisode(), y = b.RunEpisode();
    ASSERT_EQ(x.ret, y.ret);
    ASSERT_EQ(x.extra, y.extra);
  }
  EXPECT_GT(a.updates(), 0);
  EXPECT_EQ(Params(a), Params(b));
}

TEST(DqnTrainer, SameSeedSameRunEveryVariant) {
  DqnConfig c = Small();
  ExpectSameRun(c);
  c.double_q = "symmetric";
  ExpectSameRun(c);
  c.double_q = "target";
  c.target = "hard";
  c.target_update_interval = 50;
  ExpectSameRun(c);
  c.target = "soft";
  c.loss = "huber";
  c.optimizer = "sgd";
  ExpectSameRun(c);
}

TEST(DqnTrainer, DifferentSeedDiffers) {
  DqnConfig c = Small();
  DqnTrainer a(c, {}, 1), b(c, {}, 2);
  while (!a.Finished()) {
    a.RunEpisode();
    b.RunEpisode();
  }
  EXPECT_NE(Params(a), Params(b));
}

void ExpectResumeExact(DqnConfig c) {
  fs::path dir = TempDir("resume");
  c.eval_every = 100;
  c.eval_episodes = 2;
  c.log_targets = true;
  DqnTrainer full(c, {}, 9);
  std::vector<EpisodeStats> rows;
  while (!full.Finished()) rows.push_back(full.RunEpisode());

  DqnTrainer first(c, {}, 9);
  for (int i = 0; i < 11; ++i) first.RunEpisode();
  first.SaveCheckpoint(dir / "ckpt.bin");
  auto resumed = DqnTrainer::Resume(c, {}, 9, dir / "ckpt.bin");
  for (size_t i = 11; i < rows.size(); ++i) {
    EpisodeStats s = resumed->RunEpisode();
    ASSERT_EQ(s.ret, rows[i].ret) << i;
    ASSERT_EQ(s.extra, rows[i].extra) << i;
    ASSERT_EQ(s.epsilon, rows[i].epsilon) << i;
  }
  EXPECT_TRUE(resumed->Finished());
  EXPECT_EQ(Params(*resumed), Params(full));
  EXPECT_EQ(resumed->LogFiles(), full.LogFiles());
  EXPECT_EQ(resumed->updates(), full.updates());
  EXPECT_EQ(resumed->SummaryMetrics(), full.SummaryMetrics());
}

TEST(DqnTrainer, ResumeEqualsUninterrupted) {
  DqnConfig c = Small();
  ExpectResumeExact(c);
  c.double_q = "symmetric";
  ExpectResumeExact(c);
  c.double_q = "target";
  c.target = "hard";
  c.target_update_interval = 40;
  ExpectResumeExact(c);
}

TEST(DqnTrainer, CorruptCheckpointRejected) {
  fs::path dir = TempDir("corrupt");
  DqnConfig c = Small();
  c.episodes = 3;
  DqnTrainer t(c, {}, 1);
  t.RunEpisode();
  t.SaveCheckpoint(dir / "ckpt.bin");
  std::string data = ReadFile(dir / "ckpt.bin");
  data[data.size() / 3] ^= 1;
  WriteFileAtomic(dir / "bad.bin", data);
  EXPECT_THROW(LoadDqnPolicy(dir / "bad.bin", PolicyChoice::kFinal), Error);
  EXPECT_THROW(DqnTrainer::Resume(c, {}, 1, dir / "bad.bin"), Error);
  // A checkpoint of another architecture is refused by Resume.
  DqnConfig other = c;
  other.hidden = {8};
  EXPECT_THROW(DqnTrainer::Resume(other, {}, 1, dir / "ckpt.bin"), Error);
}

TEST(DqnTrainer, DivergenceStopsWithStepAndQuantity) {
  DqnConfig c = Small();
  c.episodes = 200;
  c.optimizer = "sgd";
  c.learning_rate = 1e30;
  DqnTrainer t(c, {}, 3);
  try {
    while (!t.Finished()) t.RunEpisode();
    FAIL() << "no numerical fault detected";
  } catch (const NumericalError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("env step"), std::string::npos) << m;
    EXPECT_TRUE(m.find("loss") != std::string::npos ||
                m.find("Q-value") != std::string::npos) << m;
  }
}

TEST(DqnTrainer, HardTargetCopiedOnSchedule) {
  DqnConfig c = Small();
  c.target = "hard";
  c.target_update_interval = 1;  // copied after every step
  c.double_q = "target";
  c.log_targets = true;
  c.episodes = 6;
  DqnTrainer t(c, {}, 4);
  while (!t.Finished()) t.RunEpisode();
  // With the target equal to the online network at every update, the
  // Double DQN target equals the DQN target whenever the argmax agrees with
  // the max, i.e. always: both columns of targets.csv are identical.
  std::string csv = t.LogFiles()[0].second;
  std::stringstream in(csv);
  std::string line;
  std::getline(in, line);
  int rows = 0;
  while (std::getline(in, line)) {
    size_t c3 = line.rfind(','), c2 = line.rfind(',', c3 - 1);
    EXPECT_EQ(line.substr(c2 + 1, c3 - c2 - 1), line.substr(c3 + 1)) << line;
    ++rows;
  }
  EXPECT_EQ(rows, t.updates());
}

TEST(DqnTrainer, PeriodicEvaluationKeepsBest) {
  DqnConfig c = Small();
  c.episodes = 40;
  c.eval_every = 200;
  c.eval_episodes = 3;
  DqnTrainer t(c, {}, 2);
  while (!t.Finished()) t.RunEpisode();
  ASSERT_FALSE(t.evaluations().empty());
  EXPECT_EQ(t.evaluations()[0].env_steps, 200);
  EXPECT_TRUE(t.HasBestPolicy());
  double best = 0;
  for (const auto& e : t.evaluations()) best = std::max(best, e.mean);
  EvalResult r = EvaluatePolicy([&](const Observation& o) { return t.BestGreedyAction(o); },
                                CartPoleConfig{}, 3, 7919);
  EXPECT_EQ(r.mean, best);  // the same episodes as the evaluation that kept it
}

// dqn.stop_at_eval_return ends training at the evaluation that reaches it,
// mid-episode: no further step or update, and the cut episode is not counted.
// Before the fix the episode ran on to its end, updating at every step.
TEST(DqnTrainer, EarlyStopEndsTrainingAtTheStoppingEvaluation) {
  for (int64_t n_step : {1, 3}) {
    SCOPED_TRACE("n_step " + std::to_string(n_step));
    DqnConfig c = Small();
    c.episodes = 0;
    c.total_steps = 5000;
    c.n_step = n_step;
    c.eval_every = 50;
    c.eval_episodes = 1;
    c.stop_at_eval_return = 1.0;  // every evaluation scores at least 1
    DqnTrainer t(c, {}, 5);
    std::vector<EpisodeStats> rows;
    while (!t.Finished()) rows.push_back(t.RunEpisode());
    ASSERT_EQ(t.evaluations().size(), 1u);
    const EvalPoint& stop = t.evaluations()[0];
    EXPECT_EQ(stop.env_steps, 50);
    EXPECT_EQ(t.total_steps(), 50);
    // One update per step from learning_starts (32) on, up to step 50.
    EXPECT_EQ(t.updates(), 50 - c.learning_starts + 1);
    // Step 50 falls inside an episode on this seed: that episode is cut.
    ASSERT_TRUE(rows.back().unfinished);
    EXPECT_FALSE(rows.back().terminated || rows.back().truncated);
    EXPECT_EQ(rows.back().total_steps, 50);
    EXPECT_EQ(t.episodes_done(), static_cast<int64_t>(rows.size()) - 1);
    EXPECT_EQ(t.episodes_done(), stop.episodes);
    int64_t steps = 0;
    for (const EpisodeStats& r : rows) steps += r.length;
    EXPECT_EQ(steps, 50);
    // A run that stopped saves a checkpoint (the n-step window is empty).
    fs::path dir = TempDir("early_stop");
    t.SaveCheckpoint(dir / "ckpt.bin");
    auto r = DqnTrainer::Resume(c, {}, 5, dir / "ckpt.bin");
    EXPECT_TRUE(r->Finished());
    EXPECT_EQ(r->total_steps(), 50);
  }
}

// A run that stops early, checkpointed before the stop and resumed, stops
// at the same step with the same logs and networks.
TEST(DqnTrainer, EarlyStopResumesExactly) {
  fs::path dir = TempDir("early_stop_resume");
  DqnConfig c = PerNStepForStop();
  DqnTrainer full(c, {}, 9);
  std::vector<EpisodeStats> rows;
  while (!full.Finished()) rows.push_back(full.RunEpisode());
  ASSERT_TRUE(rows.back().unfinished);
  ASSERT_GT(rows.size(), 3u);
  DqnTrainer first(c, {}, 9);
  for (int i = 0; i < 3; ++i) first.RunEpisode();
  first.SaveCheckpoint(dir / "ckpt.bin");
  auto resumed = DqnTrainer::Resume(c, {}, 9, dir / "ckpt.bin");
  for (size_t i = 3; i < rows.size(); ++i) {
    EpisodeStats s = resumed->RunEpisode();
    ASSERT_EQ(s.ret, rows[i].ret) << i;
    ASSERT_EQ(s.length, rows[i].length) << i;
    ASSERT_EQ(s.extra, rows[i].extra) << i;
    ASSERT_EQ(s.unfinished, rows[i].unfinished) << i;
  }
  EXPECT_TRUE(resumed->Finished());
  EXPECT_EQ(resumed->total_steps(), full.total_steps());
  EXPECT_EQ(resumed->episodes_done(), full.episodes_done());
  EXPECT_EQ(resumed->updates(), full.updates());
  EXPECT_EQ(Params(*resumed), Params(full));
  EXPECT_EQ(resumed->LogFiles(), full.LogFiles());
  resumed->SaveCheckpoint(dir / "a.bin");
  full.SaveCheckpoint(dir / "b.bin");
  EXPECT_EQ(ReadFile(dir / "a.bin"), ReadFile(dir / "b.bin"));
}

TEST(DqnConfig, ValidationNamesKeys) {
  DqnConfig c;
  Schema s;
  Describe(c, s);
  auto message = [&](const std::string& set) {
    DqnConfig d;
    Schema t;
    Describe(d, t);
    return ErrorOf([&] {
      for (size_t a = 0, b; a < set.size(); a = b + 1) {
        b = set.find(';', a);
        if (b == std::string::npos) b = set.size();
        t.SetAssignment(set.substr(a, b - a));
      }
      t.Validate();
    });
  };
  EXPECT_NE(message("dqn.batch_size=6000").find("'dqn.batch_size' = 6000 exceeds"), std::string::npos);
  EXPECT_NE(message("dqn.hidden=[24, 0]").find("dqn.hidden[1]"), std::string::npos);
  EXPECT_NE(message("dqn.learning_rate=0").find("'dqn.learning_rate'"), std::string::npos);
  EXPECT_NE(message("dqn.gamma=2").find("key 'dqn.gamma': 2.0 is out of range"), std::string::npos);
  EXPECT_NE(message("dqn.double_q=target").find("needs a target network"), std::string::npos);
  EXPECT_NE(message("dqn.double_q=symmetric;dqn.target=hard").find("needs 'dqn.target'"),
            std::string::npos);
  EXPECT_NE(message("dqn.episodes=0").find("both 0"), std::string::npos);
  EXPECT_EQ(message(""), "");
}

TEST(DqnConfig, LearningRateScheduleNeedsAStepBudget) {
  auto message = [](std::vector<std::string> sets) {
    DqnConfig d;
    Schema t;
    Describe(d, t);
    return ErrorOf([&] {
      for (const std::string& set : sets) t.SetAssignment(set);
      t.Validate();
    });
  };
  // The default budget is in episodes: a decay over total_steps has no end.
  EXPECT_NE(message({"dqn.lr_schedule=cosine", "dqn.episodes=25"})
                .find("config key 'dqn.lr_schedule' = \"cosine\" needs 'dqn.total_steps' > 0 "
                      "(the rate decays over the step budget); with only an episode budget "
                      "the allowed value is \"constant\""),
            std::string::npos);
  EXPECT_NE(message({"dqn.lr_schedule=linear"}).find("'dqn.lr_schedule' = \"linear\" needs"),
            std::string::npos);
  EXPECT_NE(message({"dqn.lr_schedule=step"}).find("'dqn.lr_schedule'"), std::string::npos);
  EXPECT_NE(message({"dqn.lr_schedule=linear", "dqn.total_steps=1000",
                     "dqn.learning_rate_final=0.01"})
                .find("'dqn.learning_rate_final' = 0.01 must not exceed 'dqn.learning_rate'"),
            std::string::npos);
  EXPECT_NE(message({"dqn.learning_rate_final=-1"}).find("'dqn.learning_rate_final'"),
            std::string::npos);
  EXPECT_EQ(message({"dqn.lr_schedule=cosine", "dqn.total_steps=1000",
                     "dqn.learning_rate_final=0.0001"}),
            "");
  // A constant rate ignores the floor, as before the schedule existed.
  EXPECT_EQ(message({"dqn.learning_rate_final=0.01"}), "");
}

TEST(DqnTrainer, LearningRateScheduleSteersTheOptimiser) {
  DqnConfig c = Small();
  c.episodes = 0;
  c.total_steps = 600;
  DqnTrainer constant(c, {}, 3);
  c.lr_schedule = "linear";
  c.learning_rate_final = c.learning_rate;  // a "schedule" that stays put
  DqnTrainer flat(c, {}, 3);
  c.learning_rate_final = 1e-5;
  DqnTrainer linear(c, {}, 3);
  EXPECT_EQ(linear.LearningRate(), c.learning_rate);
  while (!constant.Finished()) {
    constant.RunEpisode();
    flat.RunEpisode();
  }
  while (!linear.Finished()) linear.RunEpisode();
  // A linear decay to the same rate is the constant run, bit for bit.
  EXPECT_EQ(Params(flat), Params(constant));
  EXPECT_NE(Params(linear), Params(constant));
  EXPECT_DOUBLE_EQ(linear.LearningRate(), 1e-5);
  c.lr_schedule = "cosine";
  ExpectResumeExact(c);
  ExpectSameRun(c);
}

}  // namespace
}  // namespace qpole

namespace qpole {
namespace {

// Vectorised kernels must not make results depend on where the heap placed
// a buffer (Eigen peels unaligned heads differently): trainers built after
// allocations of assorted sizes must agree bit for bit.
TEST(DqnTrainer, ResultsIndependentOfHeapLayout) {
  DqnConfig c = Small();
  c.episodes = 12;
  // Every trainer stays alive and is built and trained under a different heap
  // shift (core/heap_shift.h), so each one's buffers sit at new addresses
  // modulo 64 under any allocator, a sanitizer's included.
  std::vector<std::unique_ptr<DqnTrainer>> trainers;
  std::set<uintptr_t> alignments;
  for (int shift = 0; shift < 16; ++shift) {
    ScopedHeapShift moved(shift);
    trainers.push_back(std::make_unique<DqnTrainer>(c, CartPoleConfig{}, 21));
    DqnTrainer& t = *trainers.back();
    alignments.insert(reinterpret_cast<uintptr_t>(t.online().parameters().data()) % 64);
    while (!t.Finished()) t.RunEpisode();
    ASSERT_EQ(Params(t), Params(*trainers.front())) << "heap shift " << shift;
  }
  // The check means something only if the parameters really moved relative
  // to a 64-byte boundary.
  EXPECT_GT(alignments.size(), 1u);
}

}  // namespace
}  // namespace qpole

namespace qpole {
namespace {

TEST(DqnTrainer, SummaryMetricsCompareEstimatesWithRollouts) {
  DqnConfig c = Small();
  c.episodes = 5;
  c.eval_episodes = 3;
  DqnTrainer t(c, {}, 8);
  while (!t.Finished()) t.RunEpisode();
  std::map<std::string, double> m;
  for (const auto& [k, v] : t.SummaryMetrics()) m[k] = v;
  ASSERT_EQ(m.size(), 6u);
  EXPECT_DOUBLE_EQ(m["q_bias"], m["q_estimate"] - m["true_return"]);
  // Rewards are 1 per step: every discounted return lies in [1, 1/(1-gamma)).
  EXPECT_GE(m["true_return"], 1.0);
  EXPECT_LT(m["true_return"], 1.0 / (1.0 - c.gamma));
  EXPECT_GE(m["return_start"], m["true_return"] - 1e-9);  // the start has the longest future
  EXPECT_EQ(m["updates"], static_cast<double>(t.updates()));
}

}  // namespace
}  // namespace qpole

namespace qpole {
namespace {

// ---- Prioritised replay and n-step returns ----

// The logged batch mean keeps one order whatever the vector width. Where
// Eigen sums with 4-lane SSE packets (a build without AVX: the default, not
// QPOLE_NATIVE) it is Eigen's mean bit for bit, which kept the logs' bytes.
TEST(LoggedBatchMean, FixedOrderIsEigensSseSum) {
  Eigen::VectorXf one{{3.0f}};
  EXPECT_EQ(LoggedBatchMean(one), 3.0f);
  // In order, ((2^24 + 1) - 2^24) + 1 = 1 (2^24 + 1 rounds to 2^24); the
  // lane order gives (2^24 - 2^24) + (1 + 1) = 2.
  Eigen::VectorXf lanes{{16777216.0f, 1.0f, -16777216.0f, 1.0f}};
  EXPECT_EQ(LoggedBatchMean(lanes), 0.5f);
#if defined(EIGEN_VECTORIZE_SSE) && !defined(EIGEN_VECTORIZE_AVX)
  Pcg64 rng(21);
  for (int n = 1; n <= 300; ++n) {
    Eigen::VectorXf y(n);
    for (int i = 0; i < n; ++i) y(i) = static_cast<float>(rng.Uniform(-30, 30));
    EXPECT_EQ(LoggedBatchMean(y), y.mean()) << "n = " << n;
  }
#endif
}

TEST(DqnTargets, PerTransitionDiscounts) {
  HandBatch b;
  Eigen::VectorXf disc{{0.25f, 0.5f, 0.125f}};
  Eigen::VectorXf y;
  DqnTargets(b.rewards, b.done, b.eval, disc, &y);
  EXPECT_EQ(y(0), 1.0f + 0.25f * 4.0f);
  EXPECT_EQ(y(1), 1.0f);
  EXPECT_EQ(y(2), 1.0f + 0.125f * 3.0f);
  DoubleDqnTargets(b.rewards, b.done, b.select, b.eval, disc, &y);
  EXPECT_EQ(y(0), 1.0f + 0.25f * 2.0f);
  // With every discount gamma both equal the scalar-gamma targets.
  Eigen::VectorXf g = Eigen::VectorXf::Constant(3, 0.5f), y1, y2;
  DqnTargets(b.rewards, b.done, b.eval, g, &y1);
  DqnTargets(b.rewards, b.done, b.eval, 0.5f, &y2);
  EXPECT_EQ(y1, y2);
}

DqnConfig PerNStep(DqnConfig c) {
  c.replay = "prioritized";
  c.n_step = 3;
  return c;
}

TEST(DqnTrainer, PrioritizedNStepSameSeedSameRun) {
  DqnConfig c = PerNStep(Small());
  ExpectSameRun(c);
  c.double_q = "target";
  c.target = "hard";
  c.target_update_interval = 50;
  c.loss = "huber";
  ExpectSameRun(c);
  // Each option changes the run.
  DqnTrainer a(Small(), {}, 5), b(PerNStep(Small()), {}, 5);
  DqnConfig n_only = Small();
  n_only.n_step = 3;
  DqnTrainer d(n_only, {}, 5);
  while (!a.Finished()) {
    a.RunEpisode();
    b.RunEpisode();
    d.RunEpisode();
  }
  EXPECT_NE(Params(a), Params(b));
  EXPECT_NE(Params(a), Params(d));
  EXPECT_NE(Params(b), Params(d));
}

TEST(DqnTrainer, PrioritizedNStepResumeEqualsUninterrupted) {
  DqnConfig c = PerNStep(Small());
  ExpectResumeExact(c);
  c.double_q = "target";
  c.target = "hard";
  c.target_update_interval = 40;
  c.total_steps = 600;  // beta annealed over the step budget
  c.episodes = 0;
  ExpectResumeExact(c);
  // A prioritised checkpoint does not resume a uniform run.
  fs::path dir = TempDir("per_kind");
  DqnTrainer t(PerNStep(Small()), {}, 1);
  t.RunEpisode();
  t.SaveCheckpoint(dir / "ckpt.bin");
  DqnConfig uniform = Small();
  uniform.n_step = 3;
  EXPECT_THROW(DqnTrainer::Resume(uniform, {}, 1, dir / "ckpt.bin"), Error);
}

// Learning smoke check: the tuned Double DQN preset (configs/tuned/ddqn.toml)
// with --set dqn.replay=prioritized --set dqn.n_step=3 and training stopped
// once a periodic evaluation scores 500 (the preset itself trains its whole
// budget; its tuning kept the hand-made values) still learns to
// balance on fixed seeds 0 and 1: greedy mean over 100 evaluation episodes
// (seed 1000003, 500-step limit) of the best evaluated network. Measured:
// 500.0 and 490.69 with the AVX-512 kernel (seeds 2-4: 495.47, 487.99,
// 482.61), 486.89 and 457.9 in a build without it (Eigen's arithmetic differs
// in the last bits, so runs differ). The threshold, 400, sits below both and
// far above the report's DQN (about 200) and a random policy (about 22).
// No retries.
TEST(DqnTrainer, TunedPresetWithPrioritizedNStepStillLearns) {
  const std::string toml = ReadFile(fs::path(QPOLE_SOURCE_DIR) / "configs/tuned/ddqn.toml");
  const size_t begin = toml.find("[dqn]");
  ASSERT_NE(begin, std::string::npos);
  const size_t end = toml.find("\n[", begin);
  DqnConfig c;
  Schema s;
  Describe(c, s);
  s.ApplyToml(toml.substr(begin, end - begin), "configs/tuned/ddqn.toml");
  s.SetAssignment("dqn.replay=prioritized");
  s.SetAssignment("dqn.n_step=3");
  s.SetAssignment("dqn.stop_at_eval_return=500");
  s.Validate();
  ASSERT_EQ(c.total_steps, 50000);
  std::string results;
  for (uint64_t seed : {0, 1}) {
    DqnTrainer t(c, {}, seed);
    while (!t.Finished()) t.RunEpisode();
    CartPoleConfig ec;
    ec.max_episode_steps = 500;
    EvalResult r = EvaluatePolicy([&](const Observation& o) { return t.BestGreedyAction(o); },
                                  ec, 100, 1000003);
    EXPECT_GE(r.mean, 400.0) << "seed " << seed;
    results += " " + std::to_string(r.mean);
  }
  std::cout << "greedy means over 100 episodes:" << results << "\n";
}

TEST(DqnConfig, ValidationOfPrioritizedAndNStepKeys) {
  auto message = [](const std::string& set) {
    DqnConfig d;
    Schema t;
    Describe(d, t);
    return ErrorOf([&] {
      t.SetAssignment(set);
      t.Validate();
    });
  };
  EXPECT_NE(message("dqn.per_alpha=1.5").find("key 'dqn.per_alpha': 1.5 is out of range"), std::string::npos);
  EXPECT_NE(message("dqn.per_beta_start=-0.1").find("'dqn.per_beta_start'"), std::string::npos);
  EXPECT_NE(message("dqn.per_epsilon=0").find("'dqn.per_epsilon'"), std::string::npos);
  EXPECT_NE(message("dqn.n_step=0").find("key 'dqn.n_step': 0 is out of range"), std::string::npos);
  EXPECT_NE(message("dqn.n_step=101").find("[1, 100]"), std::string::npos);
  EXPECT_NE(message("dqn.replay=ranked").find("'dqn.replay'"), std::string::npos);
  EXPECT_EQ(message("dqn.replay=prioritized"), "");
  EXPECT_EQ(message("dqn.n_step=100"), "");
}

}  // namespace
}  // namespace qpole

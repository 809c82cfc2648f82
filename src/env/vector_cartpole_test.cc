#include "env/vector_cartpole.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/error_testing.h"

namespace qpole {
namespace {

// A deterministic action pattern that ends episodes at different times.
int64_t PatternAction(int64_t env, int64_t t) { return ((env * 7 + t * 3) / 5) % 2; }

// Steps a batch and, next to it, one scalar CartPole per sub-environment
// driven with Gymnasium's next-step autoreset by hand; every number must be
// equal bit for bit. With `pause`, sleeps that long before every other step
// (the vector env's workers then block between jobs instead of spinning).
void ExpectVectorEqualsScalar(int64_t n, int threads, int64_t steps,
                              std::chrono::microseconds pause = std::chrono::microseconds(0)) {
  CartPoleConfig config;
  config.max_episode_steps = 40;  // exercise truncation too
  VectorCartPole vec(n, config, threads);
  std::vector<CartPole> scalar(n, CartPole(config));
  std::vector<float> obs(4 * n);
  std::vector<double> reward(n);
  std::unique_ptr<bool[]> term(new bool[n]), trunc(new bool[n]);
  vec.Reset(uint64_t{123}, obs.data());
  std::vector<bool> done(n, false);
  for (int64_t i = 0; i < n; ++i) {
    Observation o = scalar[i].Reset(123 + i);
    for (int k = 0; k < 4; ++k) ASSERT_EQ(obs[4 * i + k], o[k]);
  }
  std::vector<int64_t> actions(n);
  int64_t resets = 0;
  for (int64_t t = 0; t < steps; ++t) {
    for (int64_t i = 0; i < n; ++i) actions[i] = PatternAction(i, t);
    if (pause.count() > 0 && t % 2 == 1) std::this_thread::sleep_for(pause);
    vec.Step(actions.data(), obs.data(), reward.data(), term.get(), trunc.get());
    for (int64_t i = 0; i < n; ++i) {
      Observation o;
      double r = 0;
      bool te = false, tr = false;
      if (done[i]) {
        o = scalar[i].Reset();
        done[i] = false;
        ++resets;
      } else {
        StepResult s = scalar[i].Step(static_cast<int>(actions[i]));
        o = s.obs;
        r = s.reward;
        te = s.terminated;
        tr = s.truncated;
        done[i] = te || tr;
      }
      for (int k = 0; k < 4; ++k) ASSERT_EQ(obs[4 * i + k], o[k]) << "env " << i << " t " << t;
      ASSERT_EQ(reward[i], r);
      ASSERT_EQ(term[i], te);
      ASSERT_EQ(trunc[i], tr);
      ASSERT_EQ(vec.autoreset_pending(i), done[i]);
    }
  }
  EXPECT_GT(resets, 0);  // the test saw autoresets
}

TEST(VectorCartPoleTest, EqualsScalarEnvsWithNextStepAutoreset) {
  ExpectVectorEqualsScalar(5, 1, 200);
}

TEST(VectorCartPoleTest, ThreadCountDoesNotChangeResults) {
  // 2048 envs with 4 threads splits the batch into 4 chunks.
  ExpectVectorEqualsScalar(2048, 4, 60);
}

TEST(VectorCartPoleTest, WorkersThatBlockBetweenStepsWakeForTheNext) {
  // 2 ms between steps: longer than the workers spin, so each of those
  // steps must wake blocked workers.
  ExpectVectorEqualsScalar(2048, 3, 30, std::chrono::microseconds(2000));
}

TEST(VectorCartPoleTest, OversubscribedPoolGivesTheSameResults) {
  // 8 threads on this machine's cores, 3 envs past a block boundary: workers
  // are descheduled in their blocks, the calling thread claims theirs, and
  // long runs switch to inline stretches and back; every number must still
  // equal the scalar envs'.
  ExpectVectorEqualsScalar(8 * VectorCartPole::kMinEnvsPerThread + 3, 8, 400);
}

// Step with each sub-environment's std::cos and std::sin given (what
// trig="numpy" passes, numpy's values there) equals Step bit for bit,
// through autoresets and a split batch; other values change the states.
TEST(VectorCartPoleTest, GivenCosSinOfTheCLibraryEqualsStep) {
  const int64_t n = 2 * VectorCartPole::kMinEnvsPerThread + 70;
  CartPoleConfig config;
  config.max_episode_steps = 40;
  VectorCartPole a(n, config, 2), b(n, config, 2);
  std::vector<float> obs_a(4 * n), obs_b(4 * n);
  std::vector<double> reward_a(n), reward_b(n), cos_theta(n), sin_theta(n);
  std::unique_ptr<bool[]> term_a(new bool[n]), trunc_a(new bool[n]), term_b(new bool[n]),
      trunc_b(new bool[n]);
  a.Reset(uint64_t{77}, obs_a.data());
  b.Reset(uint64_t{77}, obs_b.data());
  std::vector<int64_t> actions(n);
  int64_t resets = 0;
  for (int64_t t = 0; t < 120; ++t) {
    for (int64_t i = 0; i < n; ++i) {
      actions[i] = PatternAction(i, t);
      const double theta = b.env(i).state()[2];
      cos_theta[i] = std::cos(theta);
      sin_theta[i] = std::sin(theta);
      resets += b.autoreset_pending(i);
    }
    a.Step(actions.data(), obs_a.data(), reward_a.data(), term_a.get(), trunc_a.get());
    b.Step(actions.data(), cos_theta.data(), sin_theta.data(), obs_b.data(), reward_b.data(),
           term_b.get(), trunc_b.get());
    for (int64_t i = 0; i < n; ++i) {
      ASSERT_EQ(a.env(i).state(), b.env(i).state()) << "env " << i << " t " << t;
      for (int k = 0; k < 4; ++k) ASSERT_EQ(obs_a[4 * i + k], obs_b[4 * i + k]);
      ASSERT_EQ(reward_a[i], reward_b[i]);
      ASSERT_EQ(term_a[i], term_b[i]);
      ASSERT_EQ(trunc_a[i], trunc_b[i]);
    }
  }
  EXPECT_GT(resets, 0);
  for (int64_t i = 0; i < n; ++i) {
    actions[i] = 0;
    const double theta = b.env(i).state()[2];
    cos_theta[i] = std::cos(theta);
    sin_theta[i] = std::sin(theta) + 1e-9;
  }
  a.Step(actions.data(), obs_a.data(), reward_a.data(), term_a.get(), trunc_a.get());
  b.Step(actions.data(), cos_theta.data(), sin_theta.data(), obs_b.data(), reward_b.data(),
         term_b.get(), trunc_b.get());
  int64_t differ = 0;
  for (int64_t i = 0; i < n; ++i) differ += a.env(i).state() != b.env(i).state();
  EXPECT_GT(differ, n / 2);
}

// Feeds `jobs` jobs to `pay`, each taking parallel_s or inline_s by its
// mode, and returns the lengths of the runs of one mode in a row, the sign
// saying which (+ parallel, - inline).
std::vector<int64_t> ModeRuns(WorkerPayCheck& pay, int64_t jobs, double parallel_s,
                              double inline_s) {
  std::vector<int64_t> runs;
  for (int64_t j = 0; j < jobs; ++j) {
    const int64_t sign = pay.parallel() ? 1 : -1;
    if (runs.empty() || (runs.back() > 0) != (sign > 0)) runs.push_back(0);
    runs.back() += sign;
    pay.Record(pay.parallel() ? parallel_s : inline_s);
  }
  return runs;
}

TEST(WorkerPayCheckTest, AFasterSplitRunsInStretchesThatDoubleBetweenProbes) {
  WorkerPayCheck pay;
  const int64_t w = WorkerPayCheck::kWindowJobs;
  const std::vector<int64_t> runs = ModeRuns(pay, 20000, 1.0, 2.0);
  // Parallel for w, 2w, 4w, ... up to the cap, each followed by a probe of
  // one window inline.
  int64_t stretch = w;
  for (size_t i = 0; i + 2 < runs.size(); i += 2) {  // the last run is cut short
    ASSERT_EQ(runs[i], stretch) << "stretch " << i / 2;
    ASSERT_EQ(runs[i + 1], -w) << "probe " << i / 2;
    stretch = std::min(2 * stretch, WorkerPayCheck::kMaxStretchJobs);
  }
  EXPECT_EQ(stretch, WorkerPayCheck::kMaxStretchJobs);
}

TEST(WorkerPayCheckTest, AFasterCallingThreadTakesOverAfterOneProbe) {
  WorkerPayCheck pay;
  const int64_t w = WorkerPayCheck::kWindowJobs;
  const std::vector<int64_t> runs = ModeRuns(pay, 20000, 3.0, 1.0);
  // Parallel for one window; inline wins its probe and runs one stretch of
  // w (2w inline in a row), then 2w, 4w, ... between probes of the split.
  ASSERT_GE(runs.size(), size_t{4});
  EXPECT_EQ(runs[0], w);
  EXPECT_EQ(runs[1], -2 * w);
  int64_t stretch = 2 * w;
  for (size_t i = 2; i + 2 < runs.size(); i += 2) {  // the last run is cut short
    ASSERT_EQ(runs[i], w) << "probe " << i / 2;
    ASSERT_EQ(runs[i + 1], -stretch) << "stretch " << i / 2;
    stretch = std::min(2 * stretch, WorkerPayCheck::kMaxStretchJobs);
  }
  EXPECT_EQ(stretch, WorkerPayCheck::kMaxStretchJobs);
}

TEST(WorkerPayCheckTest, AChangeOfLoadIsNoticedAtTheNextProbe) {
  WorkerPayCheck pay;
  ModeRuns(pay, 10000, 1.0, 2.0);  // idle: settled on the split
  // The machine gets busy: the split now takes 3, inline still 2. Within one
  // longest stretch and its probe the calling thread runs alone.
  const std::vector<int64_t> runs =
      ModeRuns(pay, 2 * (WorkerPayCheck::kMaxStretchJobs + WorkerPayCheck::kWindowJobs), 3.0, 2.0);
  int64_t inline_jobs = 0;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (runs[i] < 0) inline_jobs -= runs[i];
  }
  EXPECT_GT(inline_jobs, WorkerPayCheck::kMaxStretchJobs / 2);
  if (runs.back() > 0) EXPECT_LE(runs.back(), WorkerPayCheck::kWindowJobs);  // a probe at most
}

TEST(VectorCartPoleTest, DestroyedWhileWorkersSpinOrBlock) {
  std::vector<float> obs(4 * 2048);
  std::vector<double> reward(2048);
  std::unique_ptr<bool[]> term(new bool[2048]), trunc(new bool[2048]);
  const std::vector<int64_t> actions(2048, 1);
  for (int pause_us : {0, 2000}) {
    VectorCartPole vec(2048, CartPoleConfig{}, 4);
    vec.Reset(uint64_t{0}, obs.data());
    vec.Step(actions.data(), obs.data(), reward.data(), term.get(), trunc.get());
    std::this_thread::sleep_for(std::chrono::microseconds(pause_us));
  }  // each destructor joins its workers (the test would hang otherwise)
}

TEST(VectorCartPoleTest, UnseededResetContinuesEachGenerator) {
  VectorCartPole vec(3, CartPoleConfig{}, 1);
  std::vector<float> a(12), b(12);
  vec.Reset(uint64_t{7}, a.data());
  vec.Reset(std::nullopt, b.data());
  CartPole env;
  env.Reset(8);
  Observation second = env.Reset();
  for (int k = 0; k < 4; ++k) EXPECT_EQ(b[4 + k], second[k]);
  EXPECT_NE(a, b);
}

TEST(VectorCartPoleTest, ResetWithBoundsEqualsScalarResets) {
  VectorCartPole vec(3, CartPoleConfig{}, 1);
  std::vector<float> obs(12);
  for (int64_t i = 0; i < 3; ++i) vec.env(i).set_rng_state(Pcg64(uint64_t(20 + i)).GetState());
  vec.Reset(obs.data(), -0.2, 0.3);
  EXPECT_TRUE(vec.was_reset());
  for (int64_t i = 0; i < 3; ++i) {
    CartPole env;
    env.Reset(20 + i);
    env.set_rng_state(Pcg64(uint64_t(20 + i)).GetState());
    const Observation o = env.Reset(-0.2, 0.3);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(obs[4 * i + k], o[k]);
  }
}

TEST(VectorCartPoleTest, RestoredCopyContinuesWithItsAutoresets) {
  CartPoleConfig config;
  config.max_episode_steps = 3;
  VectorCartPole vec(2, config, 1), copy(2, config, 1);
  std::vector<float> obs(8), obs2(8);
  std::vector<double> r(2), r2(2);
  bool te[2], tr[2], te2[2], tr2[2];
  int64_t actions[2] = {1, 0};
  vec.Reset(uint64_t{5}, obs.data());
  for (int t = 0; t < 3; ++t) vec.Step(actions, obs.data(), r.data(), te, tr);
  ASSERT_TRUE(vec.autoreset_pending(0) && vec.autoreset_pending(1));  // truncated
  for (int64_t i = 0; i < 2; ++i) {
    copy.env(i).set_state(vec.env(i).state());
    copy.env(i).set_rng_state(vec.env(i).rng_state());
    copy.env(i).set_episode_counters(vec.env(i).elapsed_steps(),
                                     vec.env(i).steps_beyond_terminated());
    copy.set_autoreset_pending(i, vec.autoreset_pending(i));
  }
  copy.set_was_reset(vec.was_reset());
  for (int t = 0; t < 5; ++t) {
    vec.Step(actions, obs.data(), r.data(), te, tr);
    copy.Step(actions, obs2.data(), r2.data(), te2, tr2);
    EXPECT_EQ(obs, obs2) << "step " << t;
    EXPECT_EQ(r, r2) << "step " << t;
  }
}

TEST(VectorCartPoleTest, RejectsBadActionsAndStepBeforeReset) {
  VectorCartPole vec(2, CartPoleConfig{}, 1);
  std::vector<float> obs(8);
  std::vector<double> r(2);
  bool te[2], tr[2];
  int64_t actions[2] = {0, 1};
  EXPECT_THROW(vec.Step(actions, obs.data(), r.data(), te, tr), Error);
  vec.Reset(uint64_t{0}, obs.data());
  int64_t bad[2] = {1, 2};
  const std::string msg = ErrorOf([&] { vec.Step(bad, obs.data(), r.data(), te, tr); });
  ASSERT_FALSE(msg.empty()) << "no error";
  EXPECT_NE(msg.find("actions[1] = 2"), std::string::npos) << msg;
  EXPECT_THROW(VectorCartPole(0, CartPoleConfig{}), Error);
}

}  // namespace
}  // namespace qpole

// CartPole semantics that the golden trajectories do not pin down on their
// own: reset streams for seeds across [0, 2^64), unseeded resets, strict
// termination, rewards after termination, Sutton-Barto rewards, the time
// limit, and config validation.
#include "env/cartpole.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "core/error_testing.h"

namespace qpole {
namespace {

using nlohmann::json;

json LoadNumpyReference() {
  std::ifstream in(std::string(QPOLE_TEST_DATA_DIR) + "/numpy_reference.json");
  EXPECT_TRUE(in.good()) << "cannot open numpy_reference.json";
  return json::parse(in);
}

State StateFromJson(const json& v) {
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>(),
          v[3].get<double>()};
}

void ExpectSameBits(const State& expected, const State& actual,
                    const std::string& what) {
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(std::bit_cast<uint64_t>(expected[i]),
              std::bit_cast<uint64_t>(actual[i]))
        << what << " state[" << i << "]: expected " << expected[i] << ", got "
        << actual[i];
  }
}

void ExpectObsIsCast(const State& state, const Observation& obs) {
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(std::bit_cast<uint32_t>(static_cast<float>(state[i])),
              std::bit_cast<uint32_t>(obs[i]));
  }
}

const double kThetaThreshold = 12 * 2 * 3.141592653589793 / 360;

TEST(CartPoleResetTest, SeededResetMatchesNumpyAcrossSeedRange) {
  const json ref = LoadNumpyReference();
  ASSERT_GE(ref["cartpole_resets"].size(), 11u);
  CartPole env;
  for (const json& e : ref["cartpole_resets"]) {
    const uint64_t seed = e["seed"].get<uint64_t>();
    const Observation obs = env.Reset(seed);
    ExpectSameBits(StateFromJson(e["state"]), env.state(),
                   "reset(seed=" + std::to_string(seed) + ")");
    ExpectObsIsCast(env.state(), obs);
  }
}

TEST(CartPoleResetTest, UnseededResetContinuesTheGenerator) {
  const json ref = LoadNumpyReference();
  ASSERT_FALSE(ref["cartpole_reset_chains"].empty());
  for (const json& chain : ref["cartpole_reset_chains"]) {
    const uint64_t seed = chain["seed"].get<uint64_t>();
    const json& states = chain["states"];
    ASSERT_EQ(states.size(), 4u);
    CartPole env;
    env.Reset(seed);
    ExpectSameBits(StateFromJson(states[0]), env.state(), "seeded reset");
    for (size_t i = 1; i < states.size(); ++i) {
      // Steps in between do not touch the generator.
      env.Step(static_cast<int>(i % 2));
      const Observation obs = env.Reset();
      ExpectSameBits(StateFromJson(states[i]), env.state(),
                     "seed " + std::to_string(seed) + " unseeded reset " +
                         std::to_string(i));
      ExpectObsIsCast(env.state(), obs);
    }
  }
}

TEST(CartPoleResetTest, FreshEnvUnseededResetEqualsSeedZero) {
  const json ref = LoadNumpyReference();
  const json& chain = ref["cartpole_reset_chains"][0];
  ASSERT_EQ(chain["seed"].get<uint64_t>(), 0u);
  CartPole env;
  for (size_t i = 0; i < 4; ++i) {
    env.Reset();
    ExpectSameBits(StateFromJson(chain["states"][i]), env.state(),
                   "fresh env reset " + std::to_string(i));
  }
}

TEST(CartPoleResetTest, ResetRangeFollowsConfig) {
  CartPoleConfig config;
  config.reset_low = -0.2;
  config.reset_high = 0.2;
  CartPole wide(config);
  CartPole narrow;
  wide.Reset(7);
  narrow.Reset(7);
  // Same draws u in [0, 1): low + (high - low) * u.
  Pcg64 rng(7);
  for (size_t i = 0; i < 4; ++i) {
    const double u = rng.NextDouble();
    EXPECT_EQ(wide.state()[i], -0.2 + (0.2 - -0.2) * u);
    EXPECT_EQ(narrow.state()[i], -0.05 + (0.05 - -0.05) * u);
    EXPECT_LE(std::abs(wide.state()[i]), 0.2);
  }
}

TEST(CartPoleResetTest, ResetWithBoundsDrawsInThem) {
  // Gymnasium's reset(options={"low": -0.3, "high": 0.1}).
  CartPole env;
  env.Reset(7);
  const Observation obs = env.Reset(-0.3, 0.1);
  Pcg64 rng(7);
  for (size_t i = 0; i < 4; ++i) rng.NextDouble();  // Reset(7)'s draws
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(env.state()[i], -0.3 + (0.1 - -0.3) * rng.NextDouble());
    EXPECT_EQ(obs[i], static_cast<float>(env.state()[i]));
  }
  env.Reset(0.25, 0.25);  // low == high is allowed, as in numpy
  for (double v : env.state()) EXPECT_EQ(v, 0.25);
}

TEST(CartPoleResetTest, EpisodeCountersRestoreTheEnv) {
  // state + rng_state + episode counters: a copy continues bit for bit.
  CartPoleConfig config;
  config.max_episode_steps = 5;
  CartPole env(config);
  env.Reset(3);
  env.set_state({3.0, 0.0, 0.0, 0.0});
  env.Step(0);  // terminated
  env.Step(0);  // one step beyond
  ASSERT_EQ(env.steps_beyond_terminated().value_or(-1), 1);
  CartPole copy(config);
  copy.set_state(env.state());
  copy.set_rng_state(env.rng_state());
  copy.set_episode_counters(env.elapsed_steps(), env.steps_beyond_terminated());
  for (int t = 0; t < 4; ++t) {
    const StepResult a = env.Step(1), b = copy.Step(1);
    EXPECT_EQ(a.reward, b.reward);
    EXPECT_EQ(a.truncated, b.truncated) << "step " << t;
  }
  ExpectSameBits(env.state(), copy.state(), "restored copy");
  EXPECT_EQ(env.Reset(), copy.Reset());
  EXPECT_FALSE(copy.steps_beyond_terminated().has_value());
}

TEST(CartPoleResetTest, RngStateRoundTrips) {
  CartPole env;
  env.Reset(123);
  const Pcg64::State saved = env.rng_state();
  env.Reset();
  const State first = env.state();
  env.Reset();
  env.set_rng_state(saved);
  env.Reset();
  ExpectSameBits(first, env.state(), "after set_rng_state");
}

TEST(CartPoleResetTest, ResetClearsTerminationAndElapsedSteps) {
  CartPole env;
  env.Reset(1);
  env.set_state({3.0, 0.0, 0.0, 0.0});
  EXPECT_TRUE(env.Step(0).terminated);
  EXPECT_EQ(env.Step(0).reward, 0.0);
  EXPECT_EQ(env.elapsed_steps(), 2);
  env.Reset(1);
  EXPECT_EQ(env.elapsed_steps(), 0);
  env.set_state({3.0, 0.0, 0.0, 0.0});
  // A fresh episode's terminating step earns 1.0 again.
  EXPECT_EQ(env.Step(0).reward, 1.0);
}

// Termination is `x < -2.4 or x > 2.4 or theta < -thr or theta > thr` on the
// float64 state after the update. With x_dot = theta_dot = 0 the euler update
// leaves x and theta unchanged, so the state after the step is the one set.
TEST(CartPoleTerminationTest, StrictAtThresholds) {
  const double kInf = std::numeric_limits<double>::infinity();
  struct Case {
    double x, theta;
    bool terminated;
  } cases[] = {
      {2.4, 0.0, false},
      {-2.4, 0.0, false},
      {std::nextafter(2.4, kInf), 0.0, true},
      {std::nextafter(-2.4, -kInf), 0.0, true},
      {0.0, kThetaThreshold, false},
      {0.0, -kThetaThreshold, false},
      {0.0, std::nextafter(kThetaThreshold, kInf), true},
      {0.0, std::nextafter(-kThetaThreshold, -kInf), true},
      // math.radians(12) = 12 * (pi / 180) is one ulp above Gymnasium's 12 * 2
      // * pi / 360.
      {0.0, 12.0 * (3.141592653589793 / 180.0), true},
      {2.4, kThetaThreshold, false},
  };
  for (const Case& c : cases) {
    for (int action : {0, 1}) {
      CartPole env;
      env.Reset(0);
      env.set_state({c.x, 0.0, c.theta, 0.0});
      const StepResult r = env.Step(action);
      EXPECT_EQ(env.state()[0], c.x);
      EXPECT_EQ(env.state()[2], c.theta);
      EXPECT_EQ(r.terminated, c.terminated)
          << "x=" << c.x << " theta=" << c.theta << " action=" << action;
      EXPECT_FALSE(r.truncated);
      EXPECT_EQ(r.reward, 1.0);
    }
  }
}

TEST(CartPoleTerminationTest, ThetaThresholdIsGymnasiumsDouble) {
  EXPECT_EQ(CartPoleConfig{}.theta_threshold_radians, 0.20943951023931953);
  EXPECT_NE(CartPoleConfig{}.theta_threshold_radians,
            12.0 * (3.141592653589793 / 180.0));
}

TEST(CartPoleRewardTest, OneUntilTerminationThenZero) {
  CartPole env;
  env.Reset(5);
  EXPECT_EQ(env.Step(1).reward, 1.0);
  env.set_state({0.0, 0.0, 0.3, 0.0});
  StepResult r = env.Step(1);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 1.0);  // the terminating step is rewarded
  for (int i = 0; i < 3; ++i) {
    r = env.Step(i % 2);
    EXPECT_TRUE(r.terminated);
    EXPECT_EQ(r.reward, 0.0);
  }
}

TEST(CartPoleRewardTest, SuttonBartoZeroThenMinusOne) {
  CartPoleConfig config;
  config.sutton_barto_reward = true;
  CartPole env(config);
  env.Reset(5);
  StepResult r = env.Step(0);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_FALSE(std::signbit(r.reward));
  env.set_state({-2.5, 0.0, 0.0, 0.0});
  r = env.Step(0);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, -1.0);
  for (int i = 0; i < 3; ++i) {
    r = env.Step(1);
    EXPECT_EQ(r.reward, -1.0);
  }
}

// Keeps the pole upright by rewriting the state before every step, so only the
// time limit can end the episode.
int64_t StepsUntilTruncated(int64_t limit, int64_t max_steps) {
  CartPoleConfig config;
  config.max_episode_steps = limit;
  CartPole env(config);
  env.Reset(3);
  for (int64_t t = 1; t <= max_steps; ++t) {
    env.set_state({0.0, 0.0, 0.0, 0.0});
    const StepResult r = env.Step(static_cast<int>(t % 2));
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(env.elapsed_steps(), t);
    if (r.truncated) return t;
  }
  return -1;
}

TEST(CartPoleTimeLimitTest, TruncatesAtLimit) {
  EXPECT_EQ(StepsUntilTruncated(500, 10000), 500);
  EXPECT_EQ(StepsUntilTruncated(200, 10000), 200);
  EXPECT_EQ(StepsUntilTruncated(1, 10000), 1);
  EXPECT_EQ(StepsUntilTruncated(0, 10000), -1);  // no limit
}

TEST(CartPoleTimeLimitTest, TerminationAndTruncationReportedSeparately) {
  CartPoleConfig config;
  config.max_episode_steps = 3;
  CartPole env(config);
  env.Reset(0);
  env.set_state({0.0, 0.0, 0.0, 0.0});
  EXPECT_FALSE(env.Step(0).truncated);
  env.set_state({0.0, 0.0, 0.0, 0.0});
  EXPECT_FALSE(env.Step(0).truncated);
  env.set_state({0.0, 0.0, 1.0, 0.0});
  const StepResult r = env.Step(0);
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.truncated);
  EXPECT_EQ(r.reward, 1.0);
  // TimeLimit keeps reporting truncation if stepped on.
  EXPECT_TRUE(env.Step(0).truncated);
}

TEST(CartPoleStepTest, IntegratorsDiffer) {
  CartPoleConfig semi;
  semi.integrator = Integrator::kSemiImplicitEuler;
  CartPole a, b(semi);
  a.Reset(9);
  b.Reset(9);
  ASSERT_EQ(a.state(), b.state());
  const State start = a.state();
  a.Step(1);
  b.Step(1);
  // Euler moves x by the old velocity, semi-implicit by the new one.
  EXPECT_EQ(a.state()[0], start[0] + 0.02 * start[1]);
  EXPECT_EQ(b.state()[0], start[0] + 0.02 * b.state()[1]);
  EXPECT_EQ(a.state()[1], b.state()[1]);
  EXPECT_NE(a.state()[0], b.state()[0]);
}

TEST(CartPoleStepTest, ObservationIsFloat32CastOfState) {
  CartPole env;
  env.Reset(11);
  for (int t = 0; t < 50; ++t) {
    const StepResult r = env.Step(t % 3 == 0);
    ExpectObsIsCast(env.state(), r.obs);
    if (r.terminated) break;
  }
}

// Step(action, cos, sin) is the step the Python envs take with
// trig="numpy": given std::cos and std::sin it must be Step(action) bit for
// bit, and the values given must be the ones used.
TEST(CartPoleStepTest, GivenCosSinOfTheCLibraryEqualsStep) {
  for (const Integrator integrator : {Integrator::kEuler, Integrator::kSemiImplicitEuler}) {
    CartPoleConfig config;
    config.integrator = integrator;
    CartPole a(config), b(config);
    a.Reset(21);
    b.Reset(21);
    int episodes = 0;
    for (int t = 0; t < 3000; ++t) {
      const int action = (t * 7 / 3) % 2;
      const double theta = b.state()[2];
      const StepResult ra = a.Step(action);
      const StepResult rb = b.Step(action, std::cos(theta), std::sin(theta));
      for (int k = 0; k < 4; ++k) {
        ASSERT_EQ(std::bit_cast<uint64_t>(a.state()[k]), std::bit_cast<uint64_t>(b.state()[k]))
            << "t " << t << " k " << k;
        ASSERT_EQ(std::bit_cast<uint32_t>(ra.obs[k]), std::bit_cast<uint32_t>(rb.obs[k]));
      }
      ASSERT_EQ(ra.reward, rb.reward);
      ASSERT_EQ(ra.terminated, rb.terminated);
      ASSERT_EQ(ra.truncated, rb.truncated);
      if (ra.terminated || ra.truncated) {
        a.Reset();
        b.Reset();
        ++episodes;
      }
    }
    EXPECT_GT(episodes, 10);
  }
}

TEST(CartPoleStepTest, GivenCosSinAreTheOnesUsed) {
  CartPole a, b;
  a.Reset(5);
  b.Reset(5);
  const double theta = b.state()[2];
  a.Step(1);
  // One ULP off in the cosine: a different state.
  b.Step(1, std::nextafter(std::cos(theta), 2.0), std::sin(theta));
  EXPECT_NE(a.state(), b.state());
}

// Validation: each bad value is rejected with a message naming the field and
// the value.
void ExpectRejected(const CartPoleConfig& config, const std::string& field,
                    const std::string& value) {
  const std::string msg = ErrorOf([&] { Validate(config); });
  EXPECT_FALSE(msg.empty()) << field << " = " << value << " was accepted";
  EXPECT_NE(msg.find(field), std::string::npos) << msg;
  EXPECT_NE(msg.find(value), std::string::npos) << msg;
  EXPECT_THROW(CartPole{config}, Error) << field;
}

TEST(CartPoleConfigTest, DefaultsAreValid) {
  EXPECT_NO_THROW(Validate(CartPoleConfig{}));
}

TEST(CartPoleConfigTest, RejectsBadValuesNamingTheField) {
  const double kNan = std::numeric_limits<double>::quiet_NaN();
  const double kInf = std::numeric_limits<double>::infinity();
  struct Bad {
    double CartPoleConfig::*field;
    const char* name;
  } fields[] = {
      {&CartPoleConfig::gravity, "gravity"},
      {&CartPoleConfig::masscart, "masscart"},
      {&CartPoleConfig::masspole, "masspole"},
      {&CartPoleConfig::length, "length"},
      {&CartPoleConfig::force_mag, "force_mag"},
      {&CartPoleConfig::tau, "tau"},
      {&CartPoleConfig::theta_threshold_radians, "theta_threshold_radians"},
      {&CartPoleConfig::x_threshold, "x_threshold"},
  };
  for (const Bad& b : fields) {
    for (auto [value, text] :
         {std::pair{0.0, "0"}, std::pair{-1.5, "-1.5"}, std::pair{kNan, "nan"},
          std::pair{kInf, "inf"}}) {
      CartPoleConfig c;
      c.*b.field = value;
      ExpectRejected(c, b.name, text);
    }
  }
  CartPoleConfig c;
  c.reset_low = 0.1;
  c.reset_high = 0.1;
  ExpectRejected(c, "reset_low", "0.1");
  c.reset_low = kNan;
  ExpectRejected(c, "reset_low", "nan");
  c = {};
  c.reset_high = -kInf;
  ExpectRejected(c, "reset_high", "-inf");
  c = {};
  c.max_episode_steps = -1;
  ExpectRejected(c, "max_episode_steps", "-1");
}

}  // namespace
}  // namespace qpole

// CartPole against trajectories recorded from Gymnasium 1.4.0, replayed both
// directly (independently of the verifier) and through VerifyGoldenFile; and
// the verifier against modified copies, to show that it does detect
// mismatches and malformed files.
#include "env/golden.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"
#include "env/cartpole.h"

namespace qpole {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kGoldenPath =
    fs::path(QPOLE_TEST_DATA_DIR) / "cartpole_golden_public.json";

json LoadGolden() { return json::parse(ReadFile(kGoldenPath)); }

uint64_t Bits(double v) { return std::bit_cast<uint64_t>(v); }

// Replays every case without going through golden.cc.
TEST(GoldenTest, EveryCaseBitExact) {
  const json golden = LoadGolden();
  ASSERT_FALSE(golden["cases"].empty());
  int64_t steps = 0;
  for (const json& c : golden["cases"]) {
    const uint64_t id = c["id"].get<uint64_t>();
    CartPoleConfig config;
    config.max_episode_steps = 500;
    config.integrator = c["integrator"] == "euler"
                            ? Integrator::kEuler
                            : Integrator::kSemiImplicitEuler;
    config.reset_low = c["init_range"][0].get<double>();
    config.reset_high = c["init_range"][1].get<double>();
    config.sutton_barto_reward = c["sutton_barto_reward"].get<bool>();
    CartPole env(config);
    env.Reset(id);
    env.set_state({c["initial_state"][0].get<double>(),
                   c["initial_state"][1].get<double>(),
                   c["initial_state"][2].get<double>(),
                   c["initial_state"][3].get<double>()});
    ASSERT_EQ(c["steps"].size(), c["num_steps"].get<size_t>());
    size_t t = 0;
    for (const json& s : c["steps"]) {
      const StepResult r = env.Step(s["action"].get<int>());
      for (size_t i = 0; i < 4; ++i) {
        ASSERT_EQ(Bits(env.state()[i]), Bits(s["state"][i].get<double>()))
            << "case " << id << " step " << t << " state[" << i << "]";
        ASSERT_EQ(Bits(static_cast<double>(r.obs[i])),
                  Bits(s["obs"][i].get<double>()))
            << "case " << id << " step " << t << " obs[" << i << "]";
      }
      ASSERT_EQ(r.reward, s["reward"].get<double>())
          << "case " << id << " step " << t;
      ASSERT_EQ(r.terminated, s["terminated"].get<bool>()) << "case " << id;
      ASSERT_EQ(r.truncated, s["truncated"].get<bool>()) << "case " << id;
      ++t;
      ++steps;
    }
  }
  EXPECT_GT(steps, 1000);
}

TEST(GoldenTest, EveryResetExampleBitExact) {
  const json golden = LoadGolden();
  ASSERT_FALSE(golden["reset_examples"].empty());
  for (const json& e : golden["reset_examples"]) {
    CartPole env;
    const Observation obs = env.Reset(e["seed"].get<uint64_t>());
    for (size_t i = 0; i < 4; ++i) {
      EXPECT_EQ(Bits(env.state()[i]), Bits(e["state"][i].get<double>()));
      EXPECT_EQ(Bits(static_cast<double>(obs[i])),
                Bits(e["obs"][i].get<double>()));
    }
  }
}

TEST(GoldenVerifierTest, PublicFileVerifiesWithCountsFromTheFile) {
  const json golden = LoadGolden();
  int64_t steps = 0;
  for (const json& c : golden["cases"]) steps += c["steps"].size();

  const GoldenReport report = VerifyGoldenFile(kGoldenPath);
  EXPECT_TRUE(report.ok()) << FormatReport(report);
  EXPECT_EQ(report.mismatches, 0);
  EXPECT_EQ(report.cases, static_cast<int64_t>(golden["cases"].size()));
  EXPECT_EQ(report.reset_examples,
            static_cast<int64_t>(golden["reset_examples"].size()));
  EXPECT_EQ(report.steps, steps);
  EXPECT_GT(report.constants, 10);
  EXPECT_TRUE(report.first_mismatch.empty());
  EXPECT_NE(FormatReport(report).find("all bit-exact"), std::string::npos);
}

class GoldenModifiedTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("qpole_golden_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    golden_ = LoadGolden();
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& text) {
    const fs::path p = dir_ / "golden.json";
    WriteFileAtomic(p, text);
    return p;
  }
  GoldenReport VerifyModified() {
    return VerifyGoldenFile(Write(golden_.dump()));
  }
  void ExpectParseError(const std::string& text, const std::string& needle) {
    const fs::path p = Write(text);
    const std::string msg = ErrorOf([&] { VerifyGoldenFile(p); });
    EXPECT_FALSE(msg.empty()) << "accepted a malformed file; expected '" << needle << "'";
    EXPECT_NE(msg.find(p.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  }

  fs::path dir_;
  json golden_;
};

TEST_F(GoldenModifiedTest, DetectsOneUlpInAState) {
  json& step = golden_["cases"][3]["steps"][5];
  const double old = step["state"][2].get<double>();
  const double changed = std::nextafter(old, 1.0);
  step["state"][2] = changed;
  const GoldenReport r = VerifyModified();
  EXPECT_FALSE(r.ok());
  // The replay resynchronises on the recorded state, so the one change shows
  // up twice: at step 5, and at step 6, which was recorded from the
  // unmodified state but is now replayed from the modified one.
  EXPECT_EQ(r.mismatches, 2) << FormatReport(r);
  EXPECT_EQ(r.first_mismatch_case, golden_["cases"][3]["id"].get<int64_t>());
  EXPECT_EQ(r.first_mismatch_step, 5);
  char expected[64], actual[64];
  std::snprintf(expected, sizeof(expected), "%.17g", changed);
  std::snprintf(actual, sizeof(actual), "%.17g", old);
  EXPECT_NE(r.first_mismatch.find(expected), std::string::npos)
      << r.first_mismatch;
  EXPECT_NE(r.first_mismatch.find(actual), std::string::npos)
      << r.first_mismatch;
  EXPECT_NE(r.first_mismatch.find("theta"), std::string::npos);
  const std::string text = FormatReport(r);
  EXPECT_NE(text.find("2 mismatches"), std::string::npos) << text;
  EXPECT_NE(text.find("case 3 step 5"), std::string::npos) << text;
}

TEST_F(GoldenModifiedTest, DetectsObservationRewardAndFlags) {
  json& steps = golden_["cases"][0]["steps"];
  const float obs = static_cast<float>(steps[1]["obs"][0].get<double>());
  steps[1]["obs"][0] = static_cast<double>(std::nextafter(obs, 1.0f));
  steps[2]["reward"] = 0.0;
  steps[3]["terminated"] = true;
  steps[4]["truncated"] = true;
  const GoldenReport r = VerifyModified();
  EXPECT_EQ(r.mismatches, 4) << FormatReport(r);
  EXPECT_EQ(r.first_mismatch_step, 1);
  EXPECT_NE(r.first_mismatch.find("obs[0]"), std::string::npos)
      << r.first_mismatch;
}

TEST_F(GoldenModifiedTest, DetectsResetExampleAndConstant) {
  golden_["reset_examples"][1]["state"][3] = 0.0;
  golden_["constants"]["theta_threshold_radians"] =
      12.0 * (3.141592653589793 / 180.0);
  const GoldenReport r = VerifyModified();
  EXPECT_EQ(r.mismatches, 2) << FormatReport(r);
  EXPECT_EQ(r.first_mismatch_case, -1);
  EXPECT_NE(r.first_mismatch.find("theta_threshold_radians"), std::string::npos)
      << r.first_mismatch;
}

TEST_F(GoldenModifiedTest, DetectsWrongIntegratorAndReward) {
  // Recorded with euler; replayed as semi-implicit it must diverge at once.
  golden_["cases"][0]["integrator"] = "semi-implicit euler";
  golden_["cases"][1]["sutton_barto_reward"] = true;
  const GoldenReport r = VerifyModified();
  EXPECT_GE(r.mismatches, golden_["cases"][0]["steps"].size() +
                              golden_["cases"][1]["steps"].size())
      << FormatReport(r);
  EXPECT_EQ(r.first_mismatch_step, 0);
}

TEST_F(GoldenModifiedTest, MalformedFilesNameTheProblem) {
  ExpectParseError("{\"cases\": [", "not valid JSON");
  ExpectParseError("[]", "expected a JSON object");
  ExpectParseError("{\"cases\": []}", "missing field \"constants\"");

  json g = golden_;
  g["cases"][2].erase("initial_state");
  ExpectParseError(g.dump(),
                   "cases[2] (id 2): missing field \"initial_state\"");

  g = golden_;
  g["cases"][1]["steps"][0]["state"] = json::array({1.0, 2.0});
  ExpectParseError(g.dump(), "cases[1] (id 1).steps[0].state");

  g = golden_;
  g["cases"][0]["num_steps"] = 3;
  ExpectParseError(g.dump(), "num_steps");

  g = golden_;
  g["cases"][0]["integrator"] = "rk4";
  ExpectParseError(g.dump(), "rk4");

  g = golden_;
  g["cases"][0]["steps"][0]["action"] = 2;
  ExpectParseError(g.dump(), "expected 0 or 1");

  g = golden_;
  g["reset_examples"][0]["seed"] = -1;
  ExpectParseError(g.dump(), "non-negative integer");

  g = golden_;
  g["cases"][0]["init_range"] = json::array({0.05, -0.05});
  ExpectParseError(g.dump(), "reset_low");
}

// A verification that checked nothing is a failure, and a misspelt field
// (which would leave what it names unchecked) is an error.
TEST_F(GoldenModifiedTest, RefusesToCheckNothingAndUnknownFields) {
  json g = golden_;
  g["cases"] = json::array();
  ExpectParseError(g.dump(), "cases: empty");

  g = golden_;
  g["reset_examples"] = json::array();
  ExpectParseError(g.dump(), "reset_examples: empty");

  g = golden_;
  g["cases"][4]["steps"] = json::array();
  g["cases"][4]["num_steps"] = 0;
  ExpectParseError(g.dump(), "cases[4] (id 4).steps: empty");

  g = golden_;
  g.erase("constants");
  ExpectParseError(g.dump(), "missing field \"constants\"");

  g = golden_;
  g["constants"].erase("tau");
  ExpectParseError(g.dump(), "constants: missing field \"tau\"");

  g = golden_;
  g["constants"]["gravty"] = 9.8;
  ExpectParseError(g.dump(), "unknown field \"gravty\"");

  g = golden_;
  g["kases"] = g["cases"];
  ExpectParseError(g.dump(), "top level: unknown field \"kases\"");

  g = golden_;
  g["cases"][1]["sutton_barto_rewards"] = true;
  ExpectParseError(g.dump(), "cases[1] (id 1): unknown field");

  g = golden_;
  g["cases"][0]["steps"][2]["truncate"] = true;
  ExpectParseError(g.dump(), "cases[0] (id 0).steps[2]: unknown field");

  g = golden_;
  g["reset_examples"][0]["sead"] = 3;
  ExpectParseError(g.dump(), "reset_examples[0]: unknown field \"sead\"");
}

TEST(GoldenVerifierTest, MissingFileNamesIt) {
  const std::string msg = ErrorOf([] { VerifyGoldenFile("/nonexistent/golden.json"); });
  EXPECT_FALSE(msg.empty()) << "no error";
  EXPECT_NE(msg.find("/nonexistent/golden.json"), std::string::npos);
}

}  // namespace
}  // namespace qpole

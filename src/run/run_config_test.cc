#include "run/run_config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/error_testing.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

const fs::path kSeed = fs::path(QPOLE_SOURCE_DIR) / "configs/seed";

TEST(AlgoUsesKeyTest, EachAlgorithmReadsTheSharedSectionsAndItsOwn) {
  EXPECT_EQ(SectionsUsedBy("tabular"),
            (std::vector<std::string>{"run", "env", "tabular", "eval", "output"}));
  EXPECT_EQ(SectionsUsedBy("dqn"), (std::vector<std::string>{"run", "env", "dqn", "eval", "output"}));
  for (const std::string& algo : Algorithms()) {
    for (const char* key : {"run.seed", "env.gravity", "eval.episodes", "output.window"}) {
      EXPECT_TRUE(AlgoUsesKey(algo, key)) << algo << " " << key;
    }
  }
  EXPECT_TRUE(AlgoUsesKey("tabular", "tabular.alpha"));
  EXPECT_FALSE(AlgoUsesKey("tabular", "dqn.learning_rate"));
  EXPECT_TRUE(AlgoUsesKey("dqn", "dqn.learning_rate"));
  EXPECT_FALSE(AlgoUsesKey("dqn", "tabular.alpha"));
}

// The resolved config holds exactly the sections the algorithm reads.
TEST(AlgoUsesKeyTest, TheResolvedConfigHasTheSectionsTheAlgorithmUses) {
  for (const std::string& algo : Algorithms()) {
    BoundRunConfig bound;
    bound.Load(kSeed / (algo + ".toml"), {});
    const std::string toml = bound.ResolvedToml();
    std::vector<std::string> sections;
    for (size_t at = toml.find('['); at != std::string::npos; at = toml.find("\n[", at + 1)) {
      const size_t open = toml[at] == '[' ? at : at + 1;
      sections.push_back(toml.substr(open + 1, toml.find(']', open) - open - 1));
    }
    EXPECT_EQ(sections, SectionsUsedBy(algo)) << algo;
  }
}

class IgnoredKeyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("qpole_run_config_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& text) {
    const fs::path p = dir_ / "c.toml";
    std::ofstream(p) << text;
    return p;
  }
  static std::string LoadError(const fs::path& file, const std::vector<std::string>& sets) {
    BoundRunConfig bound;
    return ErrorOf([&] { bound.Load(file, sets); });
  }
  fs::path dir_;
};

TEST_F(IgnoredKeyTest, SetOfAnotherAlgorithmsKeyIsRefusedNamingKeyValueAndAlgorithm) {
  const std::string e = LoadError(kSeed / "tabular.toml", {"dqn.learning_rate=0.1"});
  EXPECT_EQ(e.find("--set dqn.learning_rate=0.1: key 'dqn.learning_rate' = 0.1 is ignored: "
                   "run.algo = \"tabular\" ("),
            0u)
      << e;
  EXPECT_NE(e.find("does not use the [dqn] section; allowed: the keys of the sections tabular "
                   "uses, run.*, env.*, tabular.*, eval.*, output.*"),
            std::string::npos)
      << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  // The same key on the algorithm that reads it is accepted.
  EXPECT_EQ(LoadError(kSeed / "dqn.toml", {"dqn.learning_rate=0.1"}), "");
  EXPECT_NE(LoadError(kSeed / "dqn.toml", {"tabular.alpha=0.5"}).find("key 'tabular.alpha' = 0.5 is ignored"),
            std::string::npos);
}

TEST_F(IgnoredKeyTest, AFileSectionTheDefaultAlgorithmIgnoresIsRefusedAtItsLine) {
  // run.algo left at its default ("tabular"): the [dqn] keys would be ignored.
  const fs::path file = Write("[run]\nseed = 1\n\n[dqn]\ngamma = 0.9\nhidden = [8]\n");
  const std::string e = LoadError(file, {});
  // The first ignored key in `qpole keys` order is named, the others listed.
  EXPECT_EQ(e.find(file.string() + ":6: key 'dqn.hidden' = [8] is ignored: run.algo = \"tabular\" "
                                   "(the default) does not use the [dqn] section (ignored too: "
                                   "dqn.gamma)"),
            0u)
      << e;
  EXPECT_EQ(LoadError(file, {"run.algo=dqn"}), "");
}

TEST_F(IgnoredKeyTest, ChangingRunAlgoNamesTheKeysTheNewAlgorithmIgnores) {
  const std::string e = LoadError(kSeed / "dqn.toml", {"run.algo=tabular"});
  EXPECT_NE(e.find("is ignored: run.algo = \"tabular\" (--set run.algo=tabular) does not use the "
                   "[dqn] section"),
            std::string::npos)
      << e;
  EXPECT_EQ(e.find((kSeed / "dqn.toml").string() + ":"), 0u) << e;
}

// Keys left at their defaults, and keys of shared sections, are never refused.
TEST_F(IgnoredKeyTest, SharedSectionsAreAcceptedForEveryAlgorithm) {
  for (const std::string& algo : Algorithms()) {
    const fs::path file = Write("[run]\nalgo = \"" + algo +
                                "\"\n[env]\ngravity = 9.8\n[eval]\nepisodes = 2\n[output]\n"
                                "figures = false\n");
    EXPECT_EQ(LoadError(file, {"env.tau=0.02", "output.window=10"}), "") << algo;
  }
}

// --- the shifted evaluation (eval.shift_*) -----------------------------------

// Off by default; each nonzero shift key replaces its env value in the
// shifted env and nothing else (the time limit is eval's).
TEST(ShiftedEvalEnvTest, EachNonzeroShiftReplacesItsEnvValue) {
  for (const std::string& algo : Algorithms()) {
    BoundRunConfig bound;
    bound.Load(kSeed / (algo + ".toml"), {});
    EXPECT_EQ(bound.config().eval.shift_episodes, 0) << algo;
  }
  BoundRunConfig bound;
  bound.Load(kSeed / "dqn.toml", {"env.length=0.4", "eval.max_episode_steps=300",
                                  "eval.shift_episodes=5", "eval.shift_length=1.0",
                                  "eval.shift_gravity=12"});
  const CartPoleConfig plain = EvalEnv(bound.config());
  EXPECT_EQ(plain.length, 0.4);
  EXPECT_EQ(plain.max_episode_steps, 300);
  const CartPoleConfig shifted = ShiftedEvalEnv(bound.config());
  EXPECT_EQ(shifted.length, 1.0);
  EXPECT_EQ(shifted.gravity, 12.0);
  EXPECT_EQ(shifted.masspole, bound.config().env.masspole);
  EXPECT_EQ(shifted.force_mag, bound.config().env.force_mag);
  EXPECT_EQ(shifted.max_episode_steps, 300);
  // The shift keys may change on --resume: they only add an evaluation.
  for (const char* key : {"eval.shift_episodes", "eval.shift_length", "eval.shift_masspole",
                          "eval.shift_force_mag", "eval.shift_gravity"}) {
    EXPECT_TRUE(bound.schema().IsResumeSafe(key)) << key;
  }
}

TEST_F(IgnoredKeyTest, AShiftWithoutItsEvaluationIsRefusedNamingKeyAndValue) {
  const std::string e = LoadError(kSeed / "dqn.toml", {"eval.shift_length=1.0"});
  EXPECT_EQ(e, "--set eval.shift_length=1.0: config key 'eval.shift_length' = 1.0 is ignored: "
               "only the shifted evaluation reads it, and 'eval.shift_episodes' = 0 (none); "
               "allowed: eval.shift_episodes > 0 with it, or eval.shift_length = 0");
  // Where the file set the count to 0, its line is named too.
  const fs::path file = Write("[run]\nalgo = \"tabular\"\n[eval]\nshift_episodes = 0\n"
                              "shift_force_mag = 5.0\n");
  EXPECT_EQ(LoadError(file, {}).find(file.string() + ":5, " + file.string() + ":4: config key "
                                     "'eval.shift_force_mag' = 5.0 is ignored"),
            0u)
      << LoadError(file, {});
  // A shift key at 0 is the training env's value: accepted.
  EXPECT_EQ(LoadError(kSeed / "dqn.toml", {"eval.shift_masspole=0"}), "");
}

TEST_F(IgnoredKeyTest, AShiftedEvaluationWithoutAShiftIsRefused) {
  const std::string e = LoadError(kSeed / "tabular.toml", {"eval.shift_episodes=10"});
  EXPECT_EQ(e, "--set eval.shift_episodes=10: config key 'eval.shift_episodes' = 10 asks for a "
               "shifted evaluation, but 'eval.shift_length', 'eval.shift_masspole', "
               "'eval.shift_force_mag', 'eval.shift_gravity' are all 0 (the training env's "
               "values); allowed: at least one of them > 0, or eval.shift_episodes = 0");
  for (const std::string& algo : Algorithms()) {
    EXPECT_EQ(LoadError(kSeed / (algo + ".toml"), {"eval.shift_episodes=10",
                                                   "eval.shift_force_mag=5"}),
              "")
        << algo;
  }
  EXPECT_NE(LoadError(kSeed / "dqn.toml", {"eval.shift_episodes=-1"})
                .find("key 'eval.shift_episodes': -1 is out of range"),
            std::string::npos);
  EXPECT_NE(LoadError(kSeed / "dqn.toml", {"eval.shift_episodes=5", "eval.shift_length=-1.0"})
                .find("key 'eval.shift_length': -1.0 is out of range"),
            std::string::npos);
}

}  // namespace
}  // namespace qpole

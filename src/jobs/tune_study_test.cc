#include "jobs/tune_study.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"
#include "jobs/reproduce.h"
#include "studies/study.h"
#include "studies/sweep.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

// A tabular study of two variants, each tuned on a 4-trial space (2 rungs of
// 100 and 200 episodes on tuning seeds 0 and 1) before its runs on seeds 5
// and 6.
class TunedStudyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("qpole_tune_study_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "studies");
    base_ = std::string(QPOLE_SOURCE_DIR) + "/configs/seed/tabular.toml";
    WriteSpace();
  }
  void TearDown() override { fs::remove_all(dir_); }

  void WriteSpace(const std::string& base = "", const std::string& steps = "200") {
    std::ofstream(dir_ / "space.toml")
        << "[tune]\nname = \"each\"\nbase = \"" << (base.empty() ? base_ : base)
        << "\"\nseed = 3\ntrials = 4\neta = 2\nrungs = 2\nsteps = " << steps
        << "\nbudget_key = \"tabular.episodes\"\ntuning_seeds = [0, 1]\nheldout_seeds = []\n"
        << "[objective]\nmetric = \"final_avg_return\"\ndirection = \"maximize\"\n"
        << "[space]\n\"tabular.alpha\" = { uniform = [0.05, 0.5] }\n"
        << "\"tabular.epsilon_decay\" = { log_uniform = [0.0005, 0.05] }\n";
  }
  fs::path WriteStudy(const std::string& study_extra = "sequential = false\n",
                      const std::string& seeds = "seed_list = [5, 6]\n") {
    const fs::path p = dir_ / "studies" / "each.toml";
    std::ofstream(p) << "[study]\nname = \"each\"\nbase = \"" << base_ << "\"\n"
                     << seeds << "tune = \"../space.toml\"\non_request = true\n" << study_extra
                     << "[set]\ntabular.episodes = 200\neval.episodes = 3\n"
                     << "[variants]\ncoarse = { \"tabular.bins\" = [6, 6, 12, 12] }\n"
                     << "fine = { \"tabular.bins\" = [10, 10, 20, 20] }\n";
    return p;
  }
  TuneOptions Options(int jobs) {
    TuneOptions o;
    o.jobs = jobs;
    o.progress = false;
    return o;
  }

  fs::path dir_;
  std::string base_;
};

TEST_F(TunedStudyTest, EveryPointRunsWithItsOwnBestValues) {
  Study s = Study::Load(WriteStudy());
  EXPECT_FALSE(s.tuned());
  EXPECT_TRUE(s.on_request());
  // Untuned, it cannot be swept.
  EXPECT_NE(ErrorOf([&] { PrepareStudyDirectory(s, dir_ / "untuned"); }).find("reproduce --only each"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ListRuns(s, dir_ / "untuned", "qpole"); }).find("tunes its points first"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "untuned"));
  const TunedStudyResult r =
      TuneStudyPoints(s, dir_ / "tune", Options(2), /*write_reports=*/false);
  EXPECT_FALSE(r.stopped);
  EXPECT_TRUE(s.tuned());
  ASSERT_EQ(r.best_ids.size(), 2u);
  EXPECT_EQ(r.runs_trained, 2u * (4 * 2 + 2 * 2));  // two points, no held-out
  for (const char* point : {"coarse", "fine"}) {
    SCOPED_TRACE(point);
    const fs::path t = dir_ / "tune" / point;
    ASSERT_TRUE(fs::exists(t / "best.toml"));
    EXPECT_FALSE(fs::exists(t / "heldout"));
    // The point's own keys were part of its tuning.
    EXPECT_NE(ReadFile(t / "studies" / "rung-0.toml").find(
                  std::string(point) == "coarse" ? "[6, 6, 12, 12]" : "[10, 10, 20, 20]"),
              std::string::npos);
    EXPECT_NE(ReadFile(t / "best.toml").find("Held-out seeds: none"), std::string::npos);
  }
  // Each point's config carries its best trial's values and its own keys,
  // as best.toml has them.
  auto line = [](const std::string& text, const std::string& start) {
    const size_t at = text.find("\n" + start);
    return at == std::string::npos ? std::string()
                                   : text.substr(at + 1, text.find('\n', at + 1) - at - 1);
  };
  for (size_t p = 0; p < 2; ++p) {
    const std::string best = ReadFile(dir_ / "tune" / s.points()[p].label / "best.toml");
    const std::string config = s.PointConfig(p);
    for (const char* key : {"alpha = ", "epsilon_decay = ", "bins = ", "episodes = "}) {
      SCOPED_TRACE(key);
      EXPECT_NE(line(config, key), "");
      EXPECT_EQ(line(config, key), line(best, key));
    }
  }
  // Each point was tuned on its own runs (the trials are the same draws).
  EXPECT_NE(ReadFile(dir_ / "tune" / "coarse" / "tune.json"),
            ReadFile(dir_ / "tune" / "fine" / "tune.json"));
  // The tunings are kept: a second call trains nothing and gives the same
  // values, with any jobs.
  Study again = Study::Load(WriteStudy());
  const TunedStudyResult r2 =
      TuneStudyPoints(again, dir_ / "tune", Options(1), /*write_reports=*/false);
  EXPECT_EQ(r2.runs_trained, 0u);
  EXPECT_EQ(r2.best_ids, r.best_ids);
  EXPECT_EQ(again.PointConfig(0), s.PointConfig(0));
  EXPECT_EQ(again.PointConfig(1), s.PointConfig(1));
  Study other = Study::Load(WriteStudy());
  TuneStudyPoints(other, dir_ / "tune1", Options(1), /*write_reports=*/false);
  EXPECT_EQ(ReadFile(dir_ / "tune1" / "fine" / "tune.json"),
            ReadFile(dir_ / "tune" / "fine" / "tune.json"));
  EXPECT_EQ(other.PointConfig(1), s.PointConfig(1));
}

TEST_F(TunedStudyTest, RefusesWhatWouldMakeTheComparisonUnfair) {
  // sequential must be false.
  EXPECT_NE(ErrorOf([&] { Study::Load(WriteStudy("")); }).find("sequential = false"),
            std::string::npos);
  // A run seed that tuning saw.
  {
    Study s = Study::Load(WriteStudy("sequential = false\n", "seed_list = [1, 5]\n"));
    const std::string e = ErrorOf([&] { TuneStudyPoints(s, dir_ / "t", Options(1)); });
    EXPECT_NE(e.find("seed 1, one of the space's tuning seeds (tune.tuning_seeds)"),
              std::string::npos) << e;
  }
  // A run seed that the last rung trained on; the message names that list.
  {
    std::string space = ReadFile(dir_ / "space.toml");
    const std::string key = "tuning_seeds = [0, 1]\n";
    ASSERT_NE(space.find(key), std::string::npos);
    space.replace(space.find(key), key.size(), key + "last_rung_seeds = [2, 5]\n");
    std::ofstream(dir_ / "space.toml") << space;
    Study s = Study::Load(WriteStudy());
    const std::string e = ErrorOf([&] { TuneStudyPoints(s, dir_ / "t", Options(1)); });
    EXPECT_NE(e.find("seed 5, one of the space's last-rung seeds (tune.last_rung_seeds)"),
              std::string::npos) << e;
    WriteSpace();
  }
  // Another budget.
  WriteSpace("", "400");
  {
    Study s = Study::Load(WriteStudy());
    EXPECT_NE(ErrorOf([&] { TuneStudyPoints(s, dir_ / "t", Options(1)); }).find("tune.steps"),
              std::string::npos);
  }
  // Another base (of the same algorithm: a DQN base would be refused by the
  // space itself, whose tabular keys it ignores).
  WriteSpace(std::string(QPOLE_SOURCE_DIR) + "/configs/tuned/tabular.toml");
  {
    Study s = Study::Load(WriteStudy());
    EXPECT_NE(ErrorOf([&] { TuneStudyPoints(s, dir_ / "t", Options(1)); }).find("base"),
              std::string::npos);
  }
  EXPECT_FALSE(fs::exists(dir_ / "t"));  // refused before anything was written
}

// reproduce runs an on_request study only when --only names it, and then
// tunes it first into OUT/tune/<study>/.
TEST_F(TunedStudyTest, ReproduceTunesItOnlyWhenNamed) {
  WriteStudy();
  std::ofstream(dir_ / "studies" / "plain.toml")
      << "[study]\nname = \"plain\"\nbase = \"" << base_ << "\"\nseeds = 1\n"
      << "[set]\ntabular.episodes = 50\neval.episodes = 2\n";
  ReproduceOptions o;
  o.studies_dir = dir_ / "studies";
  o.out_dir = dir_ / "all";
  o.seeds = 0;
  o.jobs = 2;
  o.progress = false;
  ReproduceResult all = RunReproduction(o);
  ASSERT_EQ(all.studies.size(), 1u);
  EXPECT_EQ(all.studies[0].name, "plain");
  EXPECT_FALSE(fs::exists(dir_ / "all" / "tune"));

  o.out_dir = dir_ / "each";
  o.only = {"each"};
  ReproduceResult each = RunReproduction(o);
  ASSERT_EQ(each.studies.size(), 1u);
  EXPECT_EQ(each.studies[0].sweep.trained, 4u);  // 2 variants x 2 seeds
  EXPECT_TRUE(fs::exists(dir_ / "each" / "tune" / "each" / "coarse" / "best.toml"));
  const std::string study_json = ReadFile(dir_ / "each" / "each" / "study.json");
  EXPECT_NE(study_json.find("\"tune\""), std::string::npos);
  // Resumed: nothing is trained again, the study directory is accepted.
  ReproduceResult again = RunReproduction(o);
  EXPECT_EQ(again.studies[0].sweep.trained, 0u);
  EXPECT_EQ(ReadFile(dir_ / "each" / "each" / "study.json"), study_json);
}

// The shipped each-tuned ablation: every variant is tuned on the same search
// (keys, ranges, budget, tuning seeds), with its own components added, and
// its runs use seeds that tuning never saw.
TEST(ShippedTunedStudyTest, EveryVariantOfTheEachTunedAblationGetsTheSameSearch) {
  const fs::path file =
      fs::path(QPOLE_SOURCE_DIR) / "configs" / "studies" / "rainbow_each_tuned.toml";
  const Study s = Study::Load(file);
  EXPECT_TRUE(s.on_request());
  EXPECT_FALSE(s.sequential());
  const std::vector<TuneSpace> spaces = PointSpaces(s);
  ASSERT_EQ(spaces.size(), 8u);
  for (size_t p = 0; p < spaces.size(); ++p) {
    SCOPED_TRACE(s.points()[p].label);
    EXPECT_EQ(spaces[p].rungs(), spaces[0].rungs());
    EXPECT_EQ(spaces[p].tuning_seeds(), spaces[0].tuning_seeds());
    EXPECT_EQ(spaces[p].metric(), "eval_auc");
    ASSERT_EQ(spaces[p].keys().size(), spaces[0].keys().size());
    for (size_t k = 0; k < spaces[p].keys().size(); ++k) {
      EXPECT_EQ(spaces[p].TrialInlineTable(k), spaces[0].TrialInlineTable(k));
    }
    // The variant's own keys are in its space's [set].
    for (const std::vector<std::string>& kv : s.PointSettings(p)) {
      bool found = false;
      for (const auto& [key, text] : spaces[p].settings()) found |= key == kv[0] && text == kv[1];
      EXPECT_TRUE(found) << kv[0];
    }
  }
  // The same add-one variants, on the same budget and protocol.
  const Study add_one =
      Study::Load(fs::path(QPOLE_SOURCE_DIR) / "configs" / "studies" / "rainbow_add_one.toml");
  ASSERT_EQ(add_one.points().size(), s.points().size());
  for (size_t p = 0; p < s.points().size(); ++p) {
    EXPECT_EQ(add_one.points()[p].label, s.points()[p].label);
    EXPECT_EQ(add_one.PointConfig(p), s.PointConfig(p));
  }
}

}  // namespace
}  // namespace qpole

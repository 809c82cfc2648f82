#include "studies/sweep.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"
#include "studies/aggregate.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

// A tiny two-axis study: 4 points x 2 seeds, 150 episodes each with a small
// table, so the whole sweep takes a fraction of a second.
class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("qpole_sweep_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    study_file_ = WriteStudy("tiny", "tabular.alpha = [0.1, 0.5]\n"
                                     "tabular.epsilon_decay = [0.001, 0.01]\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path WriteStudy(const std::string& name, const std::string& axes,
                      const std::string& study_extra = "seeds = 2\n") {
    fs::path p = dir_ / (name + ".toml");
    std::ofstream(p) << "[study]\nname = \"" << name << "\"\ndescription = \"tiny\"\n"
                     << "base = \"" << QPOLE_SOURCE_DIR << "/configs/seed/tabular.toml\"\n"
                     << "seed = 3\n" << study_extra
                     << "[set]\ntabular.episodes = 150\neval.episodes = 3\n"
                     << "tabular.bins = [6, 6, 12, 12]\n[axes]\n" << axes;
    return p;
  }
  Study Load(int64_t seeds = 0) {
    StudyOptions o;
    o.seeds = seeds;
    return Study::Load(study_file_, o);
  }
  SweepResult Sweep(const Study& s, const fs::path& out, int jobs,
                    std::optional<size_t> index = std::nullopt) {
    SweepOptions o;
    o.out_dir = out;
    o.jobs = jobs;
    o.index = index;
    o.progress = false;
    return RunSweep(s, o);
  }
  static std::string Read(const fs::path& p) { return ReadFile(p); }
  // Every file the summaries consist of, for byte comparisons.
  static void ExpectSameSummaries(const fs::path& a, const fs::path& b, size_t points) {
    EXPECT_EQ(Read(a / "summary.json"), Read(b / "summary.json"));
    EXPECT_EQ(Read(a / "summary.csv"), Read(b / "summary.csv"));
    for (size_t p = 0; p < points; ++p) {
      std::string f = "curves/p0" + std::to_string(p) + ".csv";
      EXPECT_EQ(Read(a / f), Read(b / f)) << f;
    }
  }

  fs::path dir_, study_file_;
};

TEST_F(SweepTest, OneAndTwoJobsGiveIdenticalBytes) {
  Study s = Load();
  SweepResult r1 = Sweep(s, dir_ / "j1", 1);
  SweepResult r2 = Sweep(s, dir_ / "j2", 2);
  EXPECT_EQ(r1.trained, 8u);
  EXPECT_EQ(r2.trained, 8u);
  EXPECT_TRUE(r1.aggregated && r2.aggregated);
  ExpectSameSummaries(dir_ / "j1", dir_ / "j2", 4);
  EXPECT_EQ(Read(dir_ / "j1/study.json"), Read(dir_ / "j2/study.json"));
  for (const StudyRun& r : s.runs()) {
    for (const char* f : {"episodes.csv", "summary.json", "config.toml"}) {
      EXPECT_EQ(Read(dir_ / "j1/runs" / r.id / f), Read(dir_ / "j2/runs" / r.id / f))
          << r.id << "/" << f;
    }
  }
  // Different points really differ (the comparison above can fail).
  EXPECT_NE(Read(dir_ / "j1/runs/p00-s000/episodes.csv"),
            Read(dir_ / "j1/runs/p01-s000/episodes.csv"));
  // The run's config carries the derived seed.
  EXPECT_NE(Read(dir_ / "j1/runs/p02-s001/config.toml")
                .find("seed = " + std::to_string(s.runs()[6].seed) + "\n"),
            std::string::npos);
}

TEST_F(SweepTest, ResumeRedoesUnfinishedRunsAndKeepsFinishedOnes) {
  Study s = Load();
  Sweep(s, dir_ / "full", 2);
  const fs::path part = dir_ / "part";
  Sweep(s, part, 2);
  // Simulate a kill -9: two runs lose their summary (unfinished), one is a
  // half-written directory, the summaries are gone; a finished run gets a
  // marker that must survive.
  fs::remove(part / "runs/p01-s000/summary.json");
  fs::remove(part / "runs/p03-s001/summary.json");
  fs::remove_all(part / "runs/p02-s001");
  fs::create_directories(part / "runs/p02-s001");
  std::ofstream(part / "runs/p02-s001/config.toml") << "[run]\nalgo = \"tab";
  std::ofstream(part / "runs/p02-s001/episodes.csv") << "episode,return\n0,1";
  fs::remove(part / "summary.json");
  fs::remove(part / "summary.csv");
  std::ofstream(part / "runs/p00-s000/marker") << "kept";

  SweepResult r = Sweep(s, part, 2);
  EXPECT_EQ(r.selected, 8u);
  EXPECT_EQ(r.skipped, 5u);
  EXPECT_EQ(r.trained, 3u);
  EXPECT_TRUE(fs::exists(part / "runs/p00-s000/marker"));
  ExpectSameSummaries(dir_ / "full", part, 4);
  EXPECT_EQ(Read(dir_ / "full/runs/p02-s001/episodes.csv"),
            Read(part / "runs/p02-s001/episodes.csv"));

  // Nothing left to do: a rerun trains nothing and gives the same summary.
  SweepResult again = Sweep(s, part, 2);
  EXPECT_EQ(again.trained, 0u);
  ExpectSameSummaries(dir_ / "full", part, 4);
}

std::atomic<int> episodes_left{0};
bool StopAfterSomeEpisodes() { return --episodes_left > 0; }

TEST_F(SweepTest, StoppedSweepLeavesNoSummaryAndResumesToTheSameResult) {
  Study s = Load();
  Sweep(s, dir_ / "full", 1);
  SweepOptions o;
  o.out_dir = dir_ / "stopped";
  o.jobs = 1;
  o.progress = false;
  episodes_left = 450;  // stop after 450 episodes in all, inside the third run
  o.keep_going = StopAfterSomeEpisodes;
  SweepResult r = RunSweep(s, o);
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.aggregated);
  EXPECT_LT(r.trained, 8u);
  EXPECT_FALSE(fs::exists(dir_ / "stopped/summary.json"));
  SweepResult rest = Sweep(s, dir_ / "stopped", 2);
  EXPECT_EQ(rest.skipped + rest.trained, 8u);
  ExpectSameSummaries(dir_ / "full", dir_ / "stopped", 4);
}

TEST_F(SweepTest, EveryIndexSeparatelyThenAggregateEqualsTheFullSweep) {
  Study s = Load();
  Sweep(s, dir_ / "full", 2);
  const fs::path split = dir_ / "split";
  for (size_t i = s.runs().size(); i-- > 0;) {  // any order
    SweepResult r = Sweep(s, split, 1, i);
    EXPECT_EQ(r.selected, 1u);
    EXPECT_EQ(r.trained, 1u);
    EXPECT_FALSE(r.aggregated);
  }
  EXPECT_FALSE(fs::exists(split / "summary.json"));
  AggregateResult a = AggregateStudy(split);
  EXPECT_EQ(a.runs_finished, 8u);
  ExpectSameSummaries(dir_ / "full", split, 4);
}

TEST_F(SweepTest, ListNamesEveryRunWithTheCommandForIt) {
  Study s = Load();
  std::vector<std::string> lines = ListRuns(s, "out dir", "qpole");
  ASSERT_EQ(lines.size(), 8u);
  auto j = nlohmann::json::parse(lines[5]);
  EXPECT_EQ(j["index"], 5);
  EXPECT_EQ(j["id"], "p01-s001");
  EXPECT_EQ(j["point"], 1);
  EXPECT_EQ(j["seed_index"], 1);
  EXPECT_EQ(j["seed"].get<int64_t>(), s.runs()[5].seed);
  EXPECT_DOUBLE_EQ(j["axes"]["tabular.alpha"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j["axes"]["tabular.epsilon_decay"].get<double>(), 0.01);
  EXPECT_EQ(j["command"], "qpole sweep " + study_file_.string() +
                              " --out 'out dir' --seeds 2 --index 5");
  EXPECT_FALSE(fs::exists("out dir"));  // listing writes nothing
}

TEST_F(SweepTest, MoreSeedsLaterTrainsOnlyTheNewRuns) {
  Sweep(Load(2), dir_ / "grow", 2);
  SweepResult r = Sweep(Load(3), dir_ / "grow", 2);
  EXPECT_EQ(r.skipped, 8u);
  EXPECT_EQ(r.trained, 4u);
  auto summary = nlohmann::json::parse(Read(dir_ / "grow/summary.json"));
  EXPECT_EQ(summary["points"][0]["runs_finished"], 3);
}

TEST_F(SweepTest, ADifferentStudyIsRefusedAndNothingIsTouched) {
  const fs::path out = dir_ / "out";
  Sweep(Load(), out, 2);
  const std::string study_json = Read(out / "study.json");
  const std::string summary = Read(out / "summary.json");
  auto expect_refused = [&](const fs::path& file, const std::string& why) {
    Study other = Study::Load(file);
    const std::string msg = ErrorOf([&] { Sweep(other, out, 2); });
    EXPECT_FALSE(msg.empty()) << "no error for " << file;
    EXPECT_NE(msg.find("holds a different study"), std::string::npos);
    EXPECT_NE(msg.find(why), std::string::npos) << msg;
    EXPECT_EQ(Read(out / "study.json"), study_json);
    EXPECT_EQ(Read(out / "summary.json"), summary);
    EXPECT_EQ(std::distance(fs::directory_iterator(out / "runs"), fs::directory_iterator()), 8);
  };
  expect_refused(WriteStudy("renamed", "tabular.alpha = [0.1, 0.5]\n"
                                       "tabular.epsilon_decay = [0.001, 0.01]\n"),
                 "not 'renamed'");
  // Same name, one value changed: the point's config differs.
  fs::path changed = WriteStudy("tiny2", "tabular.alpha = [0.1, 0.5]\n"
                                         "tabular.epsilon_decay = [0.001, 0.02]\n");
  std::string text = Read(changed);
  text.replace(text.find("\"tiny2\""), 7, "\"tiny\"");
  std::ofstream(changed) << text;
  expect_refused(changed, "tabular.epsilon_decay=0.02");
}

TEST_F(SweepTest, CheckpointsAreDeletedOnlyWhenTheStudySaysSo) {
  Study keep = Load();
  Sweep(keep, dir_ / "keep", 2, 0);
  EXPECT_TRUE(fs::exists(dir_ / "keep/runs/p00-s000/checkpoint.bin"));
  study_file_ = WriteStudy("drop", "tabular.alpha = [0.1]\n",
                           "seeds = 1\nkeep_checkpoints = false\n");
  Study drop = Load();
  EXPECT_FALSE(drop.keep_checkpoints());
  Sweep(drop, dir_ / "drop", 1);
  EXPECT_TRUE(fs::exists(dir_ / "drop/runs/p00-s000/summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "drop/runs/p00-s000/checkpoint.bin"));
}

TEST_F(SweepTest, ConcurrentPreparationOfOneDirectoryIsSafe) {
  Study s = Load();
  for (int round = 0; round < 50; ++round) {
    const fs::path out = dir_ / ("c" + std::to_string(round));
    std::atomic<int> errors{0}, ready{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&] {
        ++ready;
        while (ready < 4) {  // start together
        }
        try {
          PrepareStudyDirectory(s, out);
          fs::create_directories(out / "runs");  // as RunSweep does next
        } catch (const Error&) {
          ++errors;
        }
      });
    }
    for (auto& t : threads) t.join();
    EXPECT_EQ(errors, 0);
    EXPECT_EQ(Read(out / "study.json"), StudyJson(s));
  }
}

TEST_F(SweepTest, NonStudyDirectoryAndIndexOutOfRangeAreRefused) {
  fs::create_directories(dir_ / "busy");
  std::ofstream(dir_ / "busy/notes.txt") << "mine";
  Study s = Load();
  EXPECT_THROW(Sweep(s, dir_ / "busy", 1), Error);
  EXPECT_EQ(Read(dir_ / "busy/notes.txt"), "mine");
  EXPECT_FALSE(fs::exists(dir_ / "busy/study.json"));
  const std::string msg = ErrorOf([&] { Sweep(s, dir_ / "fresh", 1, 8); });
  EXPECT_FALSE(msg.empty());
  EXPECT_NE(msg.find("--index 8 is out of range"), std::string::npos);
  EXPECT_NE(msg.find("0 to 7"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "fresh"));
}

}  // namespace
}  // namespace qpole

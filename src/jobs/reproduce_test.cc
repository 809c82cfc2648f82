// Running a directory of studies: each into its own study directory,
// resumable (a second run trains nothing), checked before anything runs.
#include "jobs/reproduce.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"
#include "studies/project_paths.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

const fs::path kRoot = QPOLE_SOURCE_DIR;

class ReproduceTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) /
           ("qpole_reproduce_test_" +
            std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "studies");
    WriteStudy("b_second.toml", "second", "[0.1, 0.5]");
    WriteStudy("a_first.toml", "first", "[0.5]");
  }
  void TearDown() override { fs::remove_all(dir_); }

  void WriteStudy(const std::string& file, const std::string& name, const std::string& alphas) {
    std::ofstream(dir_ / "studies" / file)
        << "[study]\nname = \"" << name << "\"\nbase = \""
        << (kRoot / "configs/seed/tabular.toml").string()
        << "\"\nseeds = 5\nquick_seeds = 2\nkeep_checkpoints = false\n"
           "[set]\n\"tabular.episodes\" = 400\n\"eval.episodes\" = 2\n"
           "[axes]\n\"tabular.alpha\" = "
        << alphas << "\n[quick]\n\"tabular.episodes\" = 40\n";
  }

  ReproduceOptions Options() const {
    ReproduceOptions o;
    o.studies_dir = dir_ / "studies";
    o.out_dir = dir_ / "out";
    o.quick = true;
    o.seeds = 0;
    o.jobs = 2;
    o.progress = false;
    o.command = "qpole reproduce --quick";
    return o;
  }

  fs::path dir_;
};

TEST_F(ReproduceTest, ListStudyFilesSortsByFileName) {
  std::ofstream(dir_ / "studies" / "notes.txt") << "not a study\n";
  auto files = ListStudyFiles(dir_ / "studies");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "a_first.toml");
  EXPECT_EQ(files[1].filename(), "b_second.toml");
  fs::create_directories(dir_ / "none");
  EXPECT_THROW(ListStudyFiles(dir_ / "none"), Error);
  EXPECT_THROW(ListStudyFiles(dir_ / "missing"), Error);
}

TEST_F(ReproduceTest, RunsEveryStudyThenResumesWithoutTraining) {
  ReproduceResult r = RunReproduction(Options());
  ASSERT_EQ(r.studies.size(), 2u);
  EXPECT_EQ(r.studies[0].name, "first");
  EXPECT_EQ(r.studies[1].name, "second");
  EXPECT_EQ(r.studies[0].sweep.trained, 2u);  // quick_seeds = 2, one point
  EXPECT_EQ(r.studies[1].sweep.trained, 4u);
  EXPECT_FALSE(r.stopped);
  EXPECT_TRUE(r.failed.empty());
  for (const char* f : {"reproduce.json", "timing.json", "first/summary.json",
                        "second/summary.csv", "second/curves/p01.csv"}) {
    EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  }
  const std::string record = ReadFile(dir_ / "out/reproduce.json");
  nlohmann::json j = nlohmann::json::parse(record);
  EXPECT_EQ(j["command"], "qpole reproduce --quick");
  EXPECT_EQ(j["quick"], true);
  ASSERT_EQ(j["studies"].size(), 2u);
  EXPECT_EQ(j["studies"][1]["dir"], "second");
  const std::string summary = ReadFile(dir_ / "out/second/summary.json");

  ReproduceResult again = RunReproduction(Options());
  EXPECT_EQ(again.studies[0].sweep.trained, 0u);
  EXPECT_EQ(again.studies[1].sweep.trained, 0u);
  EXPECT_EQ(again.studies[1].sweep.skipped, 4u);
  EXPECT_EQ(ReadFile(dir_ / "out/reproduce.json"), record);
  EXPECT_EQ(ReadFile(dir_ / "out/second/summary.json"), summary);
}

TEST_F(ReproduceTest, SeedsAndOnly) {
  ReproduceOptions o = Options();
  o.seeds = 3;
  o.only = {"second"};
  ReproduceResult r = RunReproduction(o);
  ASSERT_EQ(r.studies.size(), 1u);
  EXPECT_EQ(r.studies[0].seeds, 3u);
  EXPECT_EQ(r.studies[0].sweep.trained, 6u);
  EXPECT_FALSE(fs::exists(dir_ / "out/first"));
  o.only = {"third"};
  const std::string msg = ErrorOf([&] { RunReproduction(o); });
  EXPECT_FALSE(msg.empty()) << "no error for an unknown study";
  EXPECT_NE(msg.find("no study named 'third'"), std::string::npos) << msg;
}

// With looks (--decide), a study whose seeds are a seed_list (rlzoo_peer:
// the presets' held-out seeds) runs all its seeds, whatever the first look's
// --seeds, rather than being refused after the studies before it have run;
// the others go look by look.
TEST_F(ReproduceTest, ASeedListStudyKeepsItsSeedsUnderLooks) {
  std::ofstream(dir_ / "studies" / "c_listed.toml")
      << "[study]\nname = \"listed\"\nbase = \"" << (kRoot / "configs/seed/tabular.toml").string()
      << "\"\nseed_list = [100, 101, 102]\nkeep_checkpoints = false\n"
         "[set]\n\"tabular.episodes\" = 40\n\"eval.episodes\" = 2\n";
  ReproduceOptions o = Options();
  o.quick = false;
  o.seeds = 2;
  o.looks = {2, 4};
  o.undecided = [](const fs::path&) { return true; };
  o.only = {"first", "listed"};
  const ReproduceResult r = RunReproduction(o);
  ASSERT_EQ(r.studies.size(), 2u);
  EXPECT_EQ(r.studies[0].name, "first");
  EXPECT_EQ(r.studies[0].seeds, 4u);  // both looks: always undecided
  EXPECT_EQ(r.studies[1].name, "listed");
  // All 3 listed seeds: --seeds 2 is the first look's size, not its.
  EXPECT_EQ(r.studies[1].seeds, 3u);
  EXPECT_EQ(r.studies[1].sweep.trained, 3u);
  const auto run = nlohmann::json::parse(ReadFile(dir_ / "out/listed/runs/p00-s002/summary.json"));
  EXPECT_EQ(run["seed"], 102);
}

TEST_F(ReproduceTest, RefusesBadInputBeforeRunningAnything) {
  // A directory that is not a reproduction's.
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / "precious.txt") << "keep me\n";
  EXPECT_THROW(RunReproduction(Options()), Error);
  EXPECT_EQ(ReadFile(dir_ / "out" / "precious.txt"), "keep me\n");
  EXPECT_FALSE(fs::exists(dir_ / "out" / "first"));
  fs::remove_all(dir_ / "out");

  // Two study files with one name.
  WriteStudy("c_dup.toml", "first", "[0.1]");
  EXPECT_THROW(RunReproduction(Options()), Error);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  fs::remove(dir_ / "studies" / "c_dup.toml");

  // A bad study file anywhere stops everything before the first run.
  std::ofstream(dir_ / "studies" / "z_bad.toml")
      << "[study]\nname = \"bad\"\nbase = \"" << (kRoot / "configs/seed/tabular.toml").string()
      << "\"\nseeds = 2\n[axes]\n\"tabular.alpah\" = [0.1]\n";
  EXPECT_THROW(RunReproduction(Options()), Error);
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// An installed qpole has no source tree: configs/ lies beside its code (the
// Python module's shared object or the executable), found before the source
// tree and after the current directory.
TEST(ResolveProjectPathTest, LooksBesideTheRunningCodeBeforeTheSourceTree) {
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe").parent_path();
  const std::vector<fs::path> dirs = CodeDirectories();
  ASSERT_NE(std::find(dirs.begin(), dirs.end(), exe_dir), dirs.end());
  const fs::path probe = "reproduce_test_probe_dir";
  fs::create_directories(exe_dir / probe / "studies");
  const fs::path cwd = fs::current_path();
  fs::current_path(testing::TempDir());
  EXPECT_EQ(ResolveProjectPath(probe / "studies"), exe_dir / probe / "studies");
  // The current directory still comes first.
  fs::create_directories(probe / "studies");
  EXPECT_EQ(ResolveProjectPath(probe / "studies"), probe / "studies");
  fs::remove_all(probe);
  fs::current_path(cwd);
  fs::remove_all(exe_dir / probe);
}

TEST(ResolveProjectPathTest, FallsBackToTheSourceTree) {
  const fs::path cwd = fs::current_path();
  fs::current_path(testing::TempDir());
  const fs::path studies = ResolveProjectPath("configs/studies");
  EXPECT_EQ(studies, SourceDirectory() / "configs/studies");
  EXPECT_FALSE(ListStudyFiles(studies).empty());
  EXPECT_THROW(ResolveProjectPath("configs/no_such_thing"), Error);
  fs::current_path(cwd);
}

}  // namespace
}  // namespace qpole

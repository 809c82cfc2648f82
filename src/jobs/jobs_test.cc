// The orchestration layer's own contract: each job checks its request in the
// front-end's words before anything is written, and does what the library
// calls it stands for do, byte for byte.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"
#include "studies/study.h"
#include "studies/sweep.h"
#include "jobs/job.h"
#include "jobs/judge_job.h"
#include "jobs/policy_job.h"
#include "jobs/report_job.h"
#include "jobs/reproduce_job.h"
#include "jobs/sweep_job.h"
#include "jobs/train_job.h"
#include "jobs/tune_job.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

const fs::path kRoot = QPOLE_SOURCE_DIR;

class JobsTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(testing::TempDir()) /
           ("qpole_jobs_test_" +
            std::string(testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "tiny.toml")
        << "[study]\nname = \"tiny\"\nbase = \""
        << (kRoot / "configs/seed/tabular.toml").string()
        << "\"\nseeds = 2\nkeep_checkpoints = false\n"
           "[set]\n\"tabular.episodes\" = 30\n\"eval.episodes\" = 1\n"
           "[axes]\n\"tabular.alpha\" = [0.1, 0.5]\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  SweepRequest TinySweep(const std::string& out) const {
    SweepRequest r;
    r.study = dir_ / "tiny.toml";
    r.out = dir_ / out;
    r.jobs = 2;
    r.progress = false;
    return r;
  }

  fs::path dir_;
};

TEST(JobTest, OptionsAreSpelledAsEachFrontEndSpellsThem) {
  EXPECT_EQ(OptionName(FrontEnd::kCli, "max_seeds"), "--max-seeds");
  EXPECT_EQ(OptionName(FrontEnd::kPython, "max_seeds"), "max_seeds");
  EXPECT_EQ(FlagName(FrontEnd::kCli, "decide"), "--decide");
  EXPECT_EQ(FlagName(FrontEnd::kPython, "decide"), "decide=True");
}

TEST(JobTest, RunsStoppedByANumericalFaultAreOneError) {
  EXPECT_NO_THROW(ThrowIfRunsFailed({}));
  try {
    ThrowIfRunsFailed({"p01-s000: loss is NaN"}, /*report_written=*/true);
    FAIL() << "no NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_EQ(std::string(e.what()),
              "1 run(s) stopped on a numerical fault (their directories are left unfinished; "
              "the report covers the others):\n  p01-s000: loss is NaN");
  }
}

TEST_F(JobsTest, SweepRefusesOptionCombinationsInTheCallersWordsBeforeWriting) {
  SweepRequest r = TinySweep("refused");
  r.decide = true;
  r.index = 0;
  EXPECT_EQ(ErrorOf([&] { Sweep(r, FrontEnd::kCli); }),
            "--decide chooses its runs look by look; it cannot be combined with --index (run a "
            "fixed number of seeds with --seeds for that)");
  r.index.reset();
  r.decide = false;
  r.max_seeds = 40;
  EXPECT_EQ(ErrorOf([&] { Sweep(r, FrontEnd::kPython); }),
            "max_seeds is given without decide=True");
  r.max_seeds = 0;
  r.list = true;
  r.index = 1;
  EXPECT_EQ(ErrorOf([&] { Sweep(r, FrontEnd::kCli); }), "give --list or --index, not both");
  EXPECT_FALSE(fs::exists(dir_ / "refused"));
}

TEST_F(JobsTest, SweepWritesWhatRunSweepWrites) {
  const SweepOutcome o = Sweep(TinySweep("job"), FrontEnd::kCli);
  EXPECT_EQ(o.name, "tiny");
  EXPECT_EQ(o.points, 2u);
  EXPECT_EQ(o.seeds, 2u);
  EXPECT_EQ(o.sweep.trained, 4u);
  EXPECT_TRUE(o.sweep.aggregated);
  SweepOptions opt;
  opt.out_dir = dir_ / "direct";
  opt.jobs = 1;
  opt.progress = false;
  RunSweep(Study::Load(dir_ / "tiny.toml", {}), opt);
  EXPECT_EQ(ReadFile(dir_ / "job" / "summary.json"), ReadFile(dir_ / "direct" / "summary.json"));
  // Listing runs nothing and names every run.
  SweepRequest list = TinySweep("listed");
  list.list = true;
  EXPECT_EQ(Sweep(list, FrontEnd::kCli).listed.size(), 4u);
  EXPECT_FALSE(fs::exists(dir_ / "listed"));
}

// The report job aggregates a study whose summary is stale (here missing)
// before the report, to the same bytes the sweep wrote.
TEST_F(JobsTest, ReportAggregatesAStaleStudyFirst) {
  Sweep(TinySweep("study"), FrontEnd::kCli);
  const fs::path study = dir_ / "study";
  const std::string summary = ReadFile(study / "summary.json");
  fs::remove(study / "summary.json");
  ReportRequest r;
  r.dir = study;
  r.progress = false;
  const ReportResult report = Report(r);
  EXPECT_EQ(ReadFile(study / "summary.json"), summary);
  EXPECT_EQ(report.studies, 1u);
  EXPECT_TRUE(fs::exists(study / "report.html"));
}

TEST_F(JobsTest, TrainChecksItsRequestFirst) {
  TrainRequest r;
  r.resume = dir_ / "run";
  r.config = kRoot / "configs/seed/tabular.toml";
  EXPECT_EQ(ErrorOf([&] { Train(r, FrontEnd::kPython); }),
            "resume takes the run directory's own config.toml; do not give config with it (set "
            "may change its budget and output keys, see 'qpole keys')");
  r = TrainRequest();
  EXPECT_EQ(ErrorOf([&] { Train(r, FrontEnd::kCli); }),
            "train needs a CONFIG file (or --resume RUN_DIR)");
  r.config = kRoot / "configs/seed/tabular.toml";
  r.seed = -1;
  r.out = dir_ / "run";
  EXPECT_EQ(ErrorOf([&] { Train(r, FrontEnd::kPython); }), "seed = -1, must be >= 0");
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

TEST_F(JobsTest, TrainNamesTheRunDirectoryAfterConfigAndSeed) {
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  TrainRequest r;
  r.config = kRoot / "configs/seed/tabular.toml";
  r.sets = {"tabular.episodes=20", "eval.episodes=1", "output.figures=false"};
  r.seed = 7;
  r.progress = false;
  const TrainOutcome o = Train(r, FrontEnd::kCli);
  fs::current_path(cwd);
  EXPECT_EQ(o.run.dir, fs::path("runs") / "tabular-seed7");
  EXPECT_TRUE(o.run.finished);
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "tabular-seed7" / "summary.json"));
  EXPECT_FALSE(o.figures);
}

TEST_F(JobsTest, PolicyJobsUseTheRunsEvalSettingsUnlessTold) {
  TrainRequest r;
  r.config = kRoot / "configs/seed/tabular.toml";
  r.sets = {"tabular.episodes=20", "eval.episodes=3", "eval.seed=11",
            "eval.max_episode_steps=40", "output.figures=false"};
  r.out = dir_ / "run";
  r.progress = false;
  Train(r, FrontEnd::kCli);
  RunPolicy p(dir_ / "run", PolicyChoice::kKept);
  const EvalOutcome defaults = Evaluate(p, {}, FrontEnd::kCli);
  EXPECT_EQ(defaults.result.episodes, 3);
  EXPECT_EQ(defaults.seed, 11);
  EXPECT_EQ(defaults.max_episode_steps, 40);
  EXPECT_LE(defaults.result.max, 40);
  const EvalOutcome told = Evaluate(p, EvalRequest{5, 2}, FrontEnd::kCli);
  EXPECT_EQ(told.result.episodes, 5);
  EXPECT_EQ(told.seed, 2);
  EXPECT_EQ(ErrorOf([&] { Evaluate(p, EvalRequest{0, std::nullopt}, FrontEnd::kCli); }),
            "--episodes = 0, must be >= 1");
  EXPECT_EQ(ErrorOf([&] { Record(p, RecordRequest{1, -3, {}, 50}, FrontEnd::kPython); }),
            "seed = -3, must be >= 0");
  EXPECT_EQ(Record(p, RecordRequest{2, std::nullopt, {}, 50}, FrontEnd::kCli).size(), 2u);
  fs::remove(dir_ / "run" / "checkpoint.bin");
  EXPECT_EQ(ErrorOf([&] { RunPolicy(dir_ / "run", PolicyChoice::kKept); }),
            (dir_ / "run" / "checkpoint.bin").string() +
                " does not exist (sweeps delete checkpoints unless the study keeps them)");
}

TEST_F(JobsTest, JudgeWritesItsPagesOnlyWhenAskedAndAfterItsChecks) {
  std::ofstream values(dir_ / "runs.csv");
  values << "point,seed,final_return\n";
  for (int seed = 0; seed < 10; ++seed) {
    values << "a," << seed << "," << 400 + seed << "\n" << "b," << seed << "," << 100 + seed << "\n";
  }
  values.close();
  std::ofstream(dir_ / "claims.toml") << "[[claim]]\nid = \"a_best\"\ntext = \"a is best\"\n"
                                         "metric = \"final_return\"\nkind = \"best\"\n"
                                         "point = { variant = \"a\" }\n";
  JudgeRequest r;
  r.values = dir_ / "runs.csv";
  r.claims = dir_ / "claims.toml";
  EXPECT_EQ(Judge(r).findings.size(), 1u);
  r.out = dir_ / "judged";
  r.seeds = 5;  // without decide: refused before anything is written
  EXPECT_NE(ErrorOf([&] { Judge(r); }), "");
  EXPECT_FALSE(fs::exists(r.out));
  r.seeds.reset();
  Judge(r);
  EXPECT_TRUE(fs::exists(r.out / "findings.json"));
  EXPECT_TRUE(fs::exists(r.out / "report.html"));
}

TEST_F(JobsTest, ReproduceRefusesMaxSeedsWithoutDecideBeforeWriting) {
  ReproduceRequest r;
  r.out = dir_ / "repro";
  r.max_seeds = 40;
  r.progress = false;
  EXPECT_EQ(ErrorOf([&] { Reproduce(r, FrontEnd::kCli); }),
            "--max-seeds is given without --decide");
  EXPECT_FALSE(fs::exists(dir_ / "repro"));
}

TEST_F(JobsTest, TuneNeedsAnOutDirectory) {
  TuneRequest r;
  r.space = kRoot / "configs/tune/dqn.toml";
  EXPECT_EQ(ErrorOf([&] { Tune(r, FrontEnd::kPython); }),
            "out is required: the tuning directory");
}

}  // namespace
}  // namespace qpole

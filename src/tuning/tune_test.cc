#include "tuning/tune.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"
#include "studies/aggregate.h"
#include "stats/stats.h"
#include "run/run.h"
#include "run/run_config.h"
#include "tuning/successive_halving.h"
#include "tuning/tune_space.h"
#include "report/html.h"
#include "report/tune_report.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------
// Successive halving as pure functions.

TEST(HalvingRungsTest, BudgetsGrowByEtaAndTrialsShrinkByEta) {
  EXPECT_EQ(HalvingRungs(64, 45000, 3, 3),
            (std::vector<Rung>{{64, 5000}, {21, 15000}, {7, 45000}}));
  EXPECT_EQ(HalvingRungs(8, 1000, 4, 2),
            (std::vector<Rung>{{8, 125}, {4, 250}, {2, 500}, {1, 1000}}));
  // Budgets and counts are floored.
  EXPECT_EQ(HalvingRungs(10, 100, 3, 3), (std::vector<Rung>{{10, 11}, {3, 33}, {1, 100}}));
  EXPECT_EQ(HalvingRungs(5, 7, 1, 3), (std::vector<Rung>{{5, 7}}));
}

// A rung never trains more configs than the one before, the base trial's
// extra place at the last rung included, and none is empty: a schedule
// that would leave one empty (trials < eta^(rungs - 1)) is refused with
// its numbers. It once gave 5 -> 1 -> 1 (2 with the base trial).
TEST(HalvingRungsTest, RungsNeverGrowAndNoneIsEmpty) {
  const std::string e = ErrorOf([] { HalvingRungs(5, 900, 3, 3); });
  EXPECT_NE(e.find("rung 2 would train no trial: rungs of 5, 1, 0 trials"), std::string::npos) << e;
  EXPECT_NE(e.find("trials >= 3^2"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([] { HalvingRungs(2, 100, 3, 3); }), "");
  EXPECT_EQ(ErrorOf([] { HalvingRungs(9, 900, 3, 3); }), "");
  size_t accepted = 0;
  for (size_t trials = 1; trials <= 40; ++trials) {
    for (int64_t eta = 2; eta <= 4; ++eta) {
      for (size_t rungs = 1; rungs <= 4; ++rungs) {
        std::vector<Rung> r;
        try {
          r = HalvingRungs(trials, 10000, rungs, eta);
        } catch (const Error&) {
          size_t need = 1;
          for (size_t k = 1; k < rungs; ++k) need *= static_cast<size_t>(eta);
          EXPECT_LT(trials, need) << trials << " " << eta << " " << rungs;
          continue;
        }
        ++accepted;
        for (const bool base : {false, true}) {
          for (size_t k = 1; k < r.size(); ++k) {
            const size_t here = r[k].trials + (base && k + 1 == r.size() ? 1 : 0);
            EXPECT_LE(here, r[k - 1].trials) << trials << " " << eta << " " << rungs;
            EXPECT_GE(r[k].trials, 1u);
          }
        }
      }
    }
  }
  EXPECT_GT(accepted, 100u);
}

TEST(HalvingRungsTest, RefusesABudgetOfZero) {
  EXPECT_NE(ErrorOf([] { HalvingRungs(9, 8, 3, 3); }).find("budget of 0"), std::string::npos);
  // eta^(rungs-1) far beyond the budget must not overflow into a "valid" budget.
  EXPECT_NE(ErrorOf([] { HalvingRungs(9, 100, 80, 3); }).find("budget of 0"), std::string::npos);
  EXPECT_NE(ErrorOf([] { HalvingRungs(9, 100, 2, 1); }), "");
  EXPECT_NE(ErrorOf([] { HalvingRungs(0, 100, 2, 3); }), "");
}

TEST(PromoteTest, RanksBestFirstTiesByIndexNanLast) {
  const std::vector<double> s = {3, kNaN, 7, 7, 1, 9};
  EXPECT_EQ(Promote(s, 3, true), (std::vector<size_t>{5, 2, 3}));
  EXPECT_EQ(Promote(s, 6, true), (std::vector<size_t>{5, 2, 3, 0, 4, 1}));
  EXPECT_EQ(Promote(s, 3, false), (std::vector<size_t>{4, 0, 2}));
  EXPECT_EQ(Promote(s, 6, false), (std::vector<size_t>{4, 0, 2, 3, 5, 1}));
  EXPECT_EQ(Promote(s, 99, true).size(), 6u);
  EXPECT_TRUE(Promote({}, 2, true).empty());
}

// A solve rate ties often (0, 1/3, 2/3, 1 of three seeds): equal scores are
// ranked by the tie-break (the mean), NaN last, and equal on both keys by
// index.
TEST(PromoteTest, TieBreaksRankEqualScores) {
  const std::vector<double> s = {0.5, 1, 1, kNaN, 1, 0.5};
  const std::vector<double> t = {400, 300, 480, 500, 480, 450};
  EXPECT_EQ(Promote(s, 6, true, t), (std::vector<size_t>{2, 4, 1, 5, 0, 3}));
  EXPECT_EQ(Promote(s, 2, true, t), (std::vector<size_t>{2, 4}));
  // Without tie-breaks, the index alone.
  EXPECT_EQ(Promote(s, 6, true), (std::vector<size_t>{1, 2, 4, 0, 5, 3}));
  // Minimizing turns both keys around.
  EXPECT_EQ(Promote(s, 6, false, t), (std::vector<size_t>{0, 5, 1, 2, 4, 3}));
  // A NaN tie-break ranks after a number.
  EXPECT_EQ(Promote({1, 1, 1}, 3, true, {kNaN, 10, kNaN}), (std::vector<size_t>{1, 0, 2}));
}

TEST(SuccessiveHalvingTest, PromotesByTheTieBreakWhereScoresTie) {
  const std::vector<Rung> rungs = HalvingRungs(4, 400, 2, 2);  // 4x200, 2x400
  auto evaluate = [&](size_t k, const std::vector<size_t>& trials) {
    RungScores out;
    for (size_t t : trials) {
      out.scores.push_back(k == 0 ? (t == 0 ? 0.0 : 1.0) : 0.5);
      out.tie_breaks.push_back(k == 0 ? 100.0 * static_cast<double>(4 - t)
                                      : static_cast<double>(t));
    }
    return out;
  };
  const HalvingResult r = SuccessiveHalving(rungs, true, evaluate);
  // Rung 0: trials 1-3 tie at 1; their means 300, 200, 100 promote 1 and 2.
  EXPECT_EQ(r.trials[1], (std::vector<size_t>{1, 2}));
  // Rung 1: both 0.5; trial 2's tie-break (2) beats trial 1's (1).
  EXPECT_EQ(r.best, 2u);
  EXPECT_EQ(r.tie_breaks[1], (std::vector<double>{1, 2}));
  EXPECT_EQ(r.scores[0], (std::vector<double>{0, 1, 1, 1}));
}

// A synthetic objective whose ranking changes between rungs: SH must promote
// from the rung-0 ranking, then pick the best of the last rung by its own
// scores, and ask each rung for exactly the promoted trials.
TEST(SuccessiveHalvingTest, PromotesTheRightTrialsOnASyntheticObjective) {
  const std::vector<Rung> rungs = HalvingRungs(9, 900, 3, 3);  // 9x100, 3x300, 1x900
  ASSERT_EQ(rungs.size(), 3u);
  const std::vector<double> at_low = {5, 1, 9, 3, 9, 0, 2, 8, 4};
  std::vector<std::vector<size_t>> asked;
  std::vector<int64_t> budgets;
  auto evaluate = [&](size_t k, const std::vector<size_t>& trials) {
    asked.push_back(trials);
    budgets.push_back(rungs[k].budget);
    std::vector<double> out;
    for (size_t t : trials) {
      // Rung 0: at_low. Rung 1: trial 7 overtakes. Rung 2: only one trial.
      out.push_back(k == 0 ? at_low[t] : k == 1 ? (t == 7 ? 20.0 : static_cast<double>(t)) : 1.0);
    }
    return out;
  };
  HalvingResult r = SuccessiveHalving(rungs, true, evaluate);
  ASSERT_EQ(asked.size(), 3u);
  EXPECT_EQ(asked[0], (std::vector<size_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(asked[1], (std::vector<size_t>{2, 4, 7}));  // 9, 9 (tie: index), 8
  EXPECT_EQ(asked[2], (std::vector<size_t>{7}));
  EXPECT_EQ(budgets, (std::vector<int64_t>{100, 300, 900}));
  EXPECT_EQ(r.best, 7u);
  EXPECT_EQ(r.trials, asked);
  EXPECT_EQ(r.scores[1], (std::vector<double>{2, 4, 20}));

  // Minimizing the same objective promotes the other end; a failed (NaN)
  // trial is never promoted while a finite one is left.
  std::vector<double> low2 = at_low;
  low2[5] = kNaN;
  asked.clear();
  auto evaluate_min = [&](size_t k, const std::vector<size_t>& trials) {
    asked.push_back(trials);
    std::vector<double> out;
    for (size_t t : trials) out.push_back(k == 0 ? low2[t] : -static_cast<double>(t));
    return out;
  };
  r = SuccessiveHalving(rungs, false, evaluate_min);
  EXPECT_EQ(asked[1], (std::vector<size_t>{1, 3, 6}));  // 1, 3, 2 (5 is NaN)
  EXPECT_EQ(asked[2], (std::vector<size_t>{6}));
  EXPECT_EQ(r.best, 6u);
}

// ---------------------------------------------------------------------------
// The fields a run writes, which a space's objective is checked against.

// Flattens a summary.json into (dotted name, is a number), the children of
// a time to a threshold (avg_195) left out: an objective may not name them.
void Flatten(const nlohmann::ordered_json& j, const std::string& prefix,
             std::set<std::pair<std::string, bool>>& out) {
  for (const auto& [k, v] : j.items()) {
    const std::string name = prefix.empty() ? k : prefix + "." + k;
    out.insert({name, v.is_number()});
    if (v.is_object() && k.rfind("avg_", 0) != 0) Flatten(v, name, out);
  }
}

// RunSummaryFields says, for each config, exactly what a trained run of it
// writes: a field added to run.cc or a trainer's SummaryMetrics without its
// row fails here.
TEST(RunSummaryFieldsTest, AreTheFieldsTrainedRunsWrite) {
  const fs::path dir = fs::temp_directory_path() /
                       ("qpole_summary_fields_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path configs = fs::path(QPOLE_SOURCE_DIR) / "configs";
  const std::vector<std::string> small_dqn = {
      "dqn.total_steps=300", "dqn.hidden=[16, 16]", "dqn.learning_starts=100",
      "dqn.buffer_size=1000", "dqn.stop_at_eval_return=0.0", "eval.episodes=2"};
  auto with = [](std::vector<std::string> v, const std::vector<std::string>& more) {
    v.insert(v.end(), more.begin(), more.end());
    return v;
  };
  const std::vector<std::pair<fs::path, std::vector<std::string>>> cases = {
      {configs / "seed/tabular.toml", {"tabular.episodes=20", "eval.episodes=2"}},
      {configs / "seed/tabular.toml", {"tabular.episodes=20", "eval.episodes=0"}},
      {configs / "tuned/dqn.toml",
       with(small_dqn, {"dqn.eval_every=100", "dqn.eval_episodes=2", "dqn.log_targets=true"})},
      {configs / "tuned/dqn.toml", with(small_dqn, {"dqn.eval_every=0"})},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(i);
    BoundRunConfig bound;
    bound.Load(cases[i].first, cases[i].second);
    RunOptions ro;
    ro.out_dir = dir / std::to_string(i);
    ro.progress = false;
    ASSERT_TRUE(TrainRun(bound, ro).finished);
    std::set<std::pair<std::string, bool>> written, predicted;
    Flatten(ReadRunSummary(ro.out_dir), "", written);
    for (const SummaryField& f : RunSummaryFields()) {
      if (f.written(bound.config())) predicted.insert({f.name, f.number});
    }
    EXPECT_EQ(written, predicted);
  }
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------
// Space files.

class TuneSpaceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("qpole_tune_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Options for a tuning into `out` with `jobs` workers and no progress.
  static TuneOptions Quiet(const fs::path& out, int jobs) {
    TuneOptions o;
    o.out_dir = out;
    o.jobs = jobs;
    o.progress = false;
    return o;
  }

  // A tabular space: 4 trials, 2 rungs of tabular.episodes 100 and 200.
  fs::path Write(const std::string& tune_extra = "", const std::string& space =
                     "\"tabular.alpha\" = { uniform = [0.05, 0.5] }\n"
                     "\"tabular.epsilon_decay\" = { log_uniform = [0.0005, 0.05] }\n"
                     "\"tabular.gamma\" = { choice = [0.95, 0.99] }\n",
                 const std::string& seeds = "tuning_seeds = [0, 1]\nheldout_seeds = [5, 6]\n") {
    fs::path p = dir_ / "space.toml";
    std::ofstream(p) << "[tune]\nname = \"tiny\"\nbase = \"" << QPOLE_SOURCE_DIR
                     << "/configs/seed/tabular.toml\"\nseed = 4\ntrials = 4\neta = 2\n"
                     << "rungs = 2\nsteps = 200\nbudget_key = \"tabular.episodes\"\n"
                     << seeds << tune_extra
                     << "[objective]\nmetric = \"final_avg_return\"\ndirection = \"maximize\"\n"
                     << "[set]\neval.episodes = 3\ntabular.bins = [6, 6, 12, 12]\n"
                     << "[space]\n" << space;
    return p;
  }
  fs::path dir_;
};

TEST_F(TuneSpaceTest, LoadsAndSamplesDeterministicallyInsideTheBounds) {
  const TuneSpace s = TuneSpace::Load(Write());
  EXPECT_EQ(s.rungs(), (std::vector<Rung>{{4, 100}, {2, 200}}));
  ASSERT_EQ(s.keys().size(), 3u);
  EXPECT_EQ(s.keys()[1].kind, SearchKey::Kind::kLogUniform);
  std::set<std::string> distinct;
  for (size_t t = 0; t < 50; ++t) {
    const std::vector<std::string> v = s.Sample(t);
    EXPECT_EQ(v, s.Sample(t));
    distinct.insert(v[0]);
    const double alpha = std::strtod(v[0].c_str(), nullptr);
    const double decay = std::strtod(v[1].c_str(), nullptr);
    EXPECT_GE(alpha, 0.05);
    EXPECT_LE(alpha, 0.5);
    EXPECT_GE(decay, 0.0005);
    EXPECT_LE(decay, 0.05);
    EXPECT_TRUE(v[2] == "0.95" || v[2] == "0.99") << v[2];
    // Rounded to 4 significant digits.
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", alpha);
    EXPECT_EQ(std::strtod(buf, nullptr), alpha);
  }
  EXPECT_GT(distinct.size(), 40u);
  // Another sampler seed draws other values.
  std::string text = ReadFile(dir_ / "space.toml");
  text.replace(text.find("seed = 4"), 8, "seed = 5");
  std::ofstream(dir_ / "space.toml") << text;
  EXPECT_NE(TuneSpace::Load(dir_ / "space.toml").Sample(0), s.Sample(0));
}

TEST_F(TuneSpaceTest, IntegerDrawsCoverTheInclusiveRange) {
  const TuneSpace s = TuneSpace::Load(Write("", "\"tabular.gamma\" = { choice = [0.9, 0.99] }\n"
                                                "\"output.window\" = { integer = [2, 4] }\n"));
  std::set<std::string> seen;
  for (size_t t = 0; t < 60; ++t) seen.insert(s.Sample(t)[1]);
  EXPECT_EQ(seen, (std::set<std::string>{"2", "3", "4"}));
}

TEST_F(TuneSpaceTest, RefusesHeldOutSeedsThatOverlapTheTuningSeeds) {
  const fs::path p = Write("", "\"tabular.alpha\" = { uniform = [0.05, 0.5] }\n",
                           "tuning_seeds = [0, 1, 3]\nheldout_seeds = [5, 3]\n");
  const std::string e = ErrorOf([&] { TuneSpace::Load(p); });
  EXPECT_NE(e.find(p.string() + ":"), std::string::npos) << e;
  EXPECT_NE(e.find("tune.heldout_seeds"), std::string::npos) << e;
  EXPECT_NE(e.find("seed 3 is also a tuning seed"), std::string::npos) << e;
  EXPECT_NE(e.find("disjoint"), std::string::npos) << e;
}

// last_rung_seeds: the last rung's study trains on them, everything else on
// the tuning seeds; best.toml and tune.json say so; held-out seeds may not
// overlap them.
TEST_F(TuneSpaceTest, TheLastRungTrainsOnItsOwnSeeds) {
  const TuneSpace s = TuneSpace::Load(Write("last_rung_seeds = [0, 1, 2, 3]\n"));
  EXPECT_EQ(s.RungSeeds(0), (std::vector<int64_t>{0, 1}));
  EXPECT_EQ(s.RungSeeds(1), (std::vector<int64_t>{0, 1, 2, 3}));
  const TuneOptions o = Quiet(dir_ / "out", 2);
  const TuneResult r = RunTune(s, o);
  EXPECT_EQ(r.runs_trained, 4u * 2 + 2 * 4 + 2 * 2);
  const auto j = nlohmann::json::parse(ReadFile(o.out_dir / "tune.json"));
  EXPECT_EQ(j["last_rung_seeds"], nlohmann::json::parse("[0, 1, 2, 3]"));
  for (const auto& t : j["trials"]) {
    ASSERT_FALSE(t["seed_values"].empty());
    EXPECT_EQ(t["seed_values"][0].size(), 2u);
    if (t["last_rung"] == 1) {
      EXPECT_EQ(t["seed_values"][1].size(), 4u);
    }
  }
  // The last rung's score is the mean over its four seeds.
  const auto& best = j["trials"][r.halving.best];
  double sum = 0;
  for (const auto& v : best["seed_values"][1]) sum += v.get<double>();
  EXPECT_DOUBLE_EQ(best["scores"][1].get<double>(), sum / 4);
  EXPECT_TRUE(fs::exists(o.out_dir / "rung-1" / "runs" / "p01-s003"));
  const std::string preset = ReadFile(o.out_dir / "best.toml");
  EXPECT_NE(preset.find("# Last rung's seeds: [0, 1, 2, 3]"), std::string::npos) << preset;
  const TuneSpace plain = TuneSpace::Load(Write());
  EXPECT_TRUE(plain.last_rung_seeds().empty());
  EXPECT_EQ(plain.RungSeeds(1), (std::vector<int64_t>{0, 1}));

  const std::string e =
      ErrorOf([&] { TuneSpace::Load(Write("last_rung_seeds = [0, 6]\n")); });
  EXPECT_NE(e.find("tune.heldout_seeds"), std::string::npos) << e;
  EXPECT_NE(e.find("seed 6 is also a last-rung seed"), std::string::npos) << e;
}

// base_trial: the base config is one more trial, named "base", with the
// base's values of the searched keys, that runs the base as it is and joins
// the finalists at the last rung only.
TEST_F(TuneSpaceTest, TheBaseTrialRunsTheBaseConfigAtTheLastRung) {
  const TuneSpace s = TuneSpace::Load(Write("base_trial = true\n"));
  EXPECT_EQ(s.trials(), 4u);
  EXPECT_EQ(s.candidates(), 5u);
  EXPECT_EQ(s.rungs(), (std::vector<Rung>{{4, 100}, {2, 200}}));
  EXPECT_EQ(s.TrialName(4), "base");
  EXPECT_EQ(s.TrialName(3), "t003");
  // configs/seed/tabular.toml: alpha 0.1, epsilon decay 0.0002, gamma 0.95.
  EXPECT_EQ(s.Sample(4), (std::vector<std::string>{"0.1", "2e-04", "0.95"}));
  EXPECT_EQ(s.TrialInlineTable(4), "");
  const TuneOptions o = Quiet(dir_ / "out", 2);
  const TuneResult r = RunTune(s, o);
  EXPECT_EQ(r.runs_trained, 4u * 2 + 3 * 2 + 2 * 2);
  EXPECT_EQ(r.halving.trials[0], (std::vector<size_t>{0, 1, 2, 3}));
  ASSERT_EQ(r.halving.trials[1].size(), 3u);
  EXPECT_EQ(r.halving.trials[1][2], 4u);
  EXPECT_EQ(ReadFile(o.out_dir / "studies" / "rung-0.toml").find("\nbase = {"), std::string::npos);
  const std::string study = ReadFile(o.out_dir / "studies" / "rung-1.toml");
  EXPECT_NE(study.find("\nbase = {  }\n"), std::string::npos) << study;
  // The base trial's run (the last rung's third point) trains the base's alpha.
  const std::string config = ReadFile(o.out_dir / "rung-1" / "runs" / "p02-s000" / "config.toml");
  EXPECT_NE(config.find("alpha = 0.1\n"), std::string::npos) << config;
  const auto j = nlohmann::json::parse(ReadFile(o.out_dir / "tune.json"));
  ASSERT_EQ(j["trials"].size(), 5u);
  EXPECT_EQ(j["trials"][4]["id"], "base");
  EXPECT_EQ(j["trials"][4]["values"]["tabular.gamma"], 0.95);
  EXPECT_EQ(j["rungs"][1]["trials"], 3);
  EXPECT_EQ(j["trials"][4]["last_rung"], 1);
  EXPECT_TRUE(j["trials"][4]["scores"][0].is_null());
  EXPECT_TRUE(j["trials"][4]["scores"][1].is_number());
  EXPECT_NE(ReadFile(o.out_dir / "best.toml").find("and the base config."), std::string::npos);
  EXPECT_FALSE(r.base_won);  // a drawn trial wins here: both are held out
  EXPECT_EQ(j["best"]["base_won"], false);
}

// When the base trial wins, the held-out seeds train it once, not once as
// "best" and again as "base": one held-out point, and both results are it.
TEST_F(TuneSpaceTest, AWinningBaseIsHeldOutOnce) {
  // A base that learns within the 200 episodes (epsilon decays in 100),
  // against drawn configs that keep exploring at random.
  std::string base = ReadFile(fs::path(QPOLE_SOURCE_DIR) / "configs/seed/tabular.toml");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\nalpha = 0.1\n", "\nalpha = 0.5\n"},
           {"\nepsilon_decay = 0.0002\n", "\nepsilon_decay = 0.01\n"}}) {
    ASSERT_NE(base.find(from), std::string::npos) << from;
    base.replace(base.find(from), from.size(), to);
  }
  std::ofstream(dir_ / "base.toml") << base;
  const fs::path p =
      Write("base_trial = true\n", "\"tabular.epsilon_decay\" = { log_uniform = [1e-6, 1e-5] }\n");
  std::string text = ReadFile(p);
  const std::string line = std::string("base = \"") + QPOLE_SOURCE_DIR + "/configs/seed/tabular.toml\"";
  ASSERT_NE(text.find(line), std::string::npos);
  text.replace(text.find(line), line.size(), "base = \"base.toml\"");
  std::ofstream(p) << text;
  const TuneSpace s = TuneSpace::Load(p);
  const TuneOptions o = Quiet(dir_ / "out", 2);
  const TuneResult r = RunTune(s, o);
  ASSERT_EQ(r.best_id, "base");
  EXPECT_TRUE(r.base_won);
  // Rung 0: 4 trials x 2 seeds; rung 1: 2 promoted and the base x 2; held
  // out: the base alone x 2.
  EXPECT_EQ(r.runs_trained, 4u * 2 + 3 * 2 + 2);
  const auto held = nlohmann::json::parse(ReadFile(o.out_dir / "heldout" / "summary.json"));
  EXPECT_EQ(held["points"].size(), 1u);
  EXPECT_EQ(r.best.values, r.base.values);
  EXPECT_EQ(r.best.values.size(), 2u);
  const std::string best = ReadFile(o.out_dir / "best.toml");
  EXPECT_NE(best.find("#   this config: mean "), std::string::npos) << best;
  EXPECT_NE(best.find("#   base config: this config (the base trial won)\n"), std::string::npos)
      << best;
  const auto j = nlohmann::json::parse(ReadFile(o.out_dir / "tune.json"));
  EXPECT_EQ(j["best"]["base_won"], true);
  EXPECT_EQ(j["heldout"]["best"], j["heldout"]["base"]);
}

// A winner whose held-out interval lies entirely below the base's (here
// drawn configs that never stop exploring, against a base that learns) is
// still written as best.toml, but with a one-line warning in its header, on
// the report page, in tune.json and in the result (for the CLI's summary).
// The report's log-scaled axis has readable ticks: 1, 2 and 5 per decade.
TEST_F(TuneSpaceTest, WarnsWhenTheWinnerLosesToTheBaseOnHeldOutSeeds) {
  std::string base = ReadFile(fs::path(QPOLE_SOURCE_DIR) / "configs/seed/tabular.toml");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\nalpha = 0.1\n", "\nalpha = 0.5\n"},
           {"\nepsilon_decay = 0.0002\n", "\nepsilon_decay = 0.01\n"}}) {
    ASSERT_NE(base.find(from), std::string::npos) << from;
    base.replace(base.find(from), from.size(), to);
  }
  std::ofstream(dir_ / "base.toml") << base;
  std::string text =
      ReadFile(Write("", "\"tabular.epsilon_decay\" = { log_uniform = [1e-6, 1e-5] }\n",
                     "tuning_seeds = [0, 1]\nheldout_seeds = [5, 6, 7]\n"));
  const std::string line = std::string("base = \"") + QPOLE_SOURCE_DIR + "/configs/seed/tabular.toml\"";
  text.replace(text.find(line), line.size(), "base = \"base.toml\"");
  std::ofstream(dir_ / "space.toml") << text;
  TuneOptions o = Quiet(dir_ / "out", 2);
  const TuneSpace space = TuneSpace::Load(dir_ / "space.toml");
  const TuneResult r = RunTune(space, o);
  WriteTuneReport(space, r, o.out_dir);
  ASSERT_FALSE(r.base_won);
  ASSERT_LT(r.best.ci_high, r.base.ci_low) << r.best.mean << " against " << r.base.mean;
  EXPECT_NE(r.warning.find("Warning: on the held-out seeds the winner " + r.best_id +
                           " does worse than the base config: its mean final_avg_return "),
            std::string::npos) << r.warning;
  EXPECT_NE(r.warning.find(" lies entirely below the base's "), std::string::npos) << r.warning;
  EXPECT_EQ(r.warning.find('\n'), std::string::npos);
  const std::string best = ReadFile(o.out_dir / "best.toml");
  EXPECT_NE(best.find("\n# " + r.warning + "\n"), std::string::npos) << best;
  EXPECT_NE(best.find("# Base: base.toml (relative to the space file).\n"), std::string::npos);
  EXPECT_NE(ReadFile(o.out_dir / "report.html").find(HtmlEscape(r.warning)), std::string::npos);
  // The page and best.toml say how many held-out seeds each network solved,
  // whatever the aggregate.
  EXPECT_NE(ReadFile(o.out_dir / "report.html")
                .find("<p>" + HtmlEscape(DescribeHeldoutSolved(space, r)) + ".</p>"),
            std::string::npos);
  EXPECT_EQ(DescribeHeldoutSolved(space, r).rfind("solved on the held-out seeds (>= 475), final / "
                                                  "kept network: this config ", 0),
            0u)
      << DescribeHeldoutSolved(space, r);
  EXPECT_NE(best.find("\n#   " + DescribeHeldoutSolved(space, r) + "\n"), std::string::npos)
      << best;
  const auto j = nlohmann::json::parse(ReadFile(o.out_dir / "tune.json"));
  EXPECT_EQ(j["heldout"]["warning"], r.warning);
  // A preset never gets worse than its base: neither network solves a
  // held-out seed in 200 episodes (a tie of the counts), and the winner's
  // held-out mean is below the base's, so best.toml holds the base config,
  // as the header, the page and tune.json say.
  ASSERT_EQ(r.best.solved_kept, r.base.solved_kept);
  EXPECT_TRUE(r.base_kept);
  EXPECT_EQ(PresetValues(space, r), space.base_values());
  EXPECT_NE(best.find("\nepsilon_decay = 0.01\n"), std::string::npos) << best;
  EXPECT_EQ(r.preset.rfind("Preset: the base config, kept: the winner " + r.best_id +
                               " does worse than the base on the held-out seeds (",
                           0),
            0u) << r.preset;
  EXPECT_NE(best.find("# Preset: the base config, kept: the winner " + r.best_id), std::string::npos)
      << best;
  // The preset's sentence is wrapped at 80 columns, up to the config.
  std::istringstream lines(best.substr(best.find("# Preset: "), best.find("\n[run]")));
  for (std::string line; std::getline(lines, line) && line.rfind("[", 0) != 0;) {
    EXPECT_EQ(line.rfind("# ", 0), 0u) << line;
    EXPECT_LE(line.size(), 80u) << line;
  }
  EXPECT_NE(ReadFile(o.out_dir / "report.html").find(HtmlEscape(r.preset)), std::string::npos);
  EXPECT_EQ(j["preset"]["id"], "base");
  EXPECT_EQ(j["preset"]["base_kept"], true);
  EXPECT_EQ(j["preset"]["values"]["tabular.epsilon_decay"], 0.01);
  EXPECT_EQ(j["best"]["id"], r.best_id);  // the tuning's winner, still named
  const std::string gp = ReadFile(o.out_dir / "figures" / "tabular.epsilon_decay.gp");
  for (const char* tick : {"'1e-06' 1e-06", "'2e-06' 2e-06", "'5e-06' 5e-06", "'1e-05' 1e-05"}) {
    EXPECT_NE(gp.find(tick), std::string::npos) << tick << "\n" << gp;
  }
}

// The keep-base rule on its own: the winner must solve at least as many
// held-out seeds as the base with each network that both have; a tie of
// the counts goes to the held-out objective (the mean under solve_rate),
// and with no count at all the objective alone decides.
TEST_F(TuneSpaceTest, TheWinnerReplacesTheBaseOnlyWhenAtLeastAsGoodOnBothCounts) {
  std::string text = ReadFile(Write());
  const std::string from = "direction = \"maximize\"\n";
  text.replace(text.find(from), from.size(), "direction = \"maximize\"\naggregate = \"solve_rate\"\n");
  std::ofstream(dir_ / "rate.toml") << text;
  const TuneSpace rate = TuneSpace::Load(dir_ / "rate.toml");
  const TuneSpace mean = TuneSpace::Load(Write());
  auto result = [](int64_t best_final, int64_t best_kept, double best_mean, int64_t base_final,
                   int64_t base_kept, double base_mean) {
    TuneResult r;
    r.best.solved_final = best_final;
    r.best.solved_kept = best_kept;
    r.best.mean = r.best.score = best_mean;
    r.base.solved_final = base_final;
    r.base.solved_kept = base_kept;
    r.base.mean = r.base.score = base_mean;
    return r;
  };
  // More seeds with one network and as many with the other: whatever the means.
  EXPECT_TRUE(WinnerHoldsUp(rate, result(17, 20, 300, 12, 20, 400)));
  // Fewer with either network: the base stays, whatever the means.
  EXPECT_FALSE(WinnerHoldsUp(rate, result(20, 18, 500, 12, 19, 300)));
  EXPECT_FALSE(WinnerHoldsUp(rate, result(11, 20, 480, 12, 17, 300)));
  // A tie of both counts: the mean decides, and a tie of it keeps the winner.
  EXPECT_FALSE(WinnerHoldsUp(rate, result(19, 20, 480, 19, 20, 490)));
  EXPECT_TRUE(WinnerHoldsUp(rate, result(19, 20, 490, 19, 20, 490)));
  // A count one of them lacks (a tabular run has no final network) is not
  // compared; with none, the objective decides, and a NaN loses.
  EXPECT_TRUE(WinnerHoldsUp(rate, result(-1, 5, 100, 3, 4, 200)));
  EXPECT_FALSE(WinnerHoldsUp(mean, result(-1, -1, 100, -1, -1, 200)));
  EXPECT_TRUE(WinnerHoldsUp(mean, result(-1, -1, 200, -1, -1, 100)));
  EXPECT_FALSE(WinnerHoldsUp(mean, result(-1, -1, std::nan(""), -1, -1, 100)));
}

// objective.aggregate = "solve_rate": the fraction of seeds whose metric
// reaches objective.solve_threshold (475 unless given), the mean breaking
// ties; the threshold is refused with another aggregate, and the rate with
// "minimize", before anything runs.
TEST_F(TuneSpaceTest, SolveRateCountsSeedsAtTheThreshold) {
  auto with_objective = [&](const std::string& lines) {
    std::string text = ReadFile(Write());
    const std::string from = "direction = \"maximize\"\n";
    text.replace(text.find(from), from.size(), lines);
    std::ofstream(dir_ / "space.toml") << text;
    return dir_ / "space.toml";
  };
  const TuneSpace s =
      TuneSpace::Load(with_objective("direction = \"maximize\"\naggregate = \"solve_rate\"\n"));
  EXPECT_EQ(s.aggregate(), "solve_rate");
  EXPECT_EQ(s.solve_threshold(), 475.0);
  EXPECT_TRUE(s.has_tie_break());
  EXPECT_EQ(s.Score({500, 474.9, 475, 100}), 0.5);
  EXPECT_EQ(s.TieBreak({500, 474.9, 475, 100}), Mean(std::vector<double>{500, 474.9, 475, 100}));
  EXPECT_EQ(s.Score({500, 500, 500}), 1.0);
  EXPECT_TRUE(std::isnan(s.Score({500, kNaN})));
  EXPECT_TRUE(std::isnan(s.TieBreak({500, kNaN})));
  EXPECT_TRUE(std::isnan(s.Score({})));
  const TuneSpace at195 = TuneSpace::Load(with_objective(
      "direction = \"maximize\"\naggregate = \"solve_rate\"\nsolve_threshold = 195\n"));
  EXPECT_EQ(at195.solve_threshold(), 195.0);
  EXPECT_EQ(at195.Score({200, 100, 195}), 2.0 / 3.0);
  // The other aggregates have no tie-break and ignore no threshold.
  const TuneSpace mean = TuneSpace::Load(with_objective("direction = \"maximize\"\n"));
  EXPECT_FALSE(mean.has_tie_break());
  EXPECT_EQ(mean.Score({500, 100}), 300.0);

  std::string e = ErrorOf([&] {
    TuneSpace::Load(with_objective("direction = \"maximize\"\nsolve_threshold = 475\n"));
  });
  EXPECT_NE(e.find("key 'objective.solve_threshold': is only read with aggregate = "
                   "\"solve_rate\"; this objective's aggregate is \"mean\""),
            std::string::npos) << e;
  EXPECT_NE(e.find("space.toml:"), std::string::npos) << e;
  e = ErrorOf([&] {
    TuneSpace::Load(with_objective(
        "direction = \"maximize\"\naggregate = \"iqm\"\nsolve_threshold = 475\n"));
  });
  EXPECT_NE(e.find("this objective's aggregate is \"iqm\""), std::string::npos) << e;
  e = ErrorOf([&] {
    TuneSpace::Load(with_objective("direction = \"minimize\"\naggregate = \"solve_rate\"\n"));
  });
  EXPECT_NE(e.find("key 'objective.direction': \"minimize\" with aggregate = \"solve_rate\""),
            std::string::npos) << e;
  e = ErrorOf([&] {
    TuneSpace::Load(with_objective(
        "direction = \"maximize\"\naggregate = \"solve_rate\"\nsolve_threshold = \"high\"\n"));
  });
  EXPECT_NE(e.find("objective.solve_threshold"), std::string::npos) << e;
  e = ErrorOf([&] {
    TuneSpace::Load(with_objective("direction = \"maximize\"\naggregate = \"solved\"\n"));
  });
  EXPECT_NE(e.find("solve_rate"), std::string::npos) << e;
}

// A whole tuning ranked by solve rate: each score is the fraction of the
// rung's seeds at the threshold, the promotions follow (score, mean), and
// best.toml's header and tune.json say what was maximised.
TEST_F(TuneSpaceTest, RunTuneRanksBySolveRateThenMean) {
  std::string text = ReadFile(Write());
  const std::string from = "direction = \"maximize\"\n";
  text.replace(text.find(from), from.size(),
               "direction = \"maximize\"\naggregate = \"solve_rate\"\nsolve_threshold = 20\n");
  std::ofstream(dir_ / "space.toml") << text;
  const TuneSpace space = TuneSpace::Load(dir_ / "space.toml");
  const TuneOptions o = Quiet(dir_ / "out", 2);
  const TuneResult r = RunTune(space, o);
  ASSERT_FALSE(r.stopped);
  const auto j = nlohmann::json::parse(ReadFile(o.out_dir / "tune.json"));
  EXPECT_EQ(j["objective"]["aggregate"], "solve_rate");
  EXPECT_EQ(j["objective"]["solve_threshold"], 20.0);
  for (size_t k = 0; k < r.halving.trials.size(); ++k) {
    ASSERT_EQ(r.halving.tie_breaks[k].size(), r.halving.trials[k].size());
    for (size_t i = 0; i < r.halving.trials[k].size(); ++i) {
      const size_t t = r.halving.trials[k][i];
      std::vector<double> values;
      for (const auto& v : j["trials"][t]["seed_values"][k]) values.push_back(v.get<double>());
      size_t solved = 0;
      for (double v : values) solved += v >= 20 ? 1 : 0;
      EXPECT_EQ(r.halving.scores[k][i], static_cast<double>(solved) / values.size());
      EXPECT_EQ(r.halving.tie_breaks[k][i], Mean(values));
    }
  }
  std::vector<size_t> promoted;
  for (size_t i : Promote(r.halving.scores[0], 2, true, r.halving.tie_breaks[0])) {
    promoted.push_back(r.halving.trials[0][i]);
  }
  std::sort(promoted.begin(), promoted.end());
  EXPECT_EQ(r.halving.trials[1], promoted);
  const std::string best = ReadFile(o.out_dir / "best.toml");
  EXPECT_NE(best.find("# Objective: maximize the solve rate, the fraction of the tuning seeds "
                      "whose final_avg_return >= 20 (ties: the higher mean)\n"),
            std::string::npos) << best;
  EXPECT_NE(best.find("#   this config: solve_rate "), std::string::npos) << best;
  EXPECT_NE(best.find(" of 2 seeds with final_avg_return >= 20, mean "), std::string::npos) << best;
  // The held-out seeds solved by the final and the kept network: a tabular
  // run writes no eval_final (n/a), and its eval.mean is its one network's.
  ASSERT_FALSE(r.base_won);
  auto kept_solved = [&](const std::string& point) {
    int64_t n = 0;
    for (const char* seed : {"s000", "s001"}) {
      const auto run = nlohmann::json::parse(
          ReadFile(o.out_dir / "heldout" / "runs" / (point + "-" + seed) / "summary.json"));
      n += run["eval"]["mean"].get<double>() >= 20 ? 1 : 0;
    }
    return n;
  };
  EXPECT_EQ(r.best.solved_final, -1);
  EXPECT_EQ(r.best.solved_kept, kept_solved("p00"));
  EXPECT_EQ(r.base.solved_kept, kept_solved("p01"));
  EXPECT_NE(best.find("\n#   solved on the held-out seeds (>= 20), final / kept network: this "
                      "config n/a / " + std::to_string(r.best.solved_kept) + " of 2, base config "
                      "n/a / " + std::to_string(r.base.solved_kept) + " of 2\n"),
            std::string::npos) << best;
  EXPECT_EQ(j["heldout"]["best"]["solved_kept"], r.best.solved_kept);
  EXPECT_TRUE(j["heldout"]["best"]["solved_final"].is_null());
}

TEST_F(TuneSpaceTest, RefusesBadSpacesNamingTheKey) {
  auto error = [&](const std::string& extra, const std::string& space) {
    return ErrorOf([&] { TuneSpace::Load(Write(extra, space)); });
  };
  const std::string ok = "\"tabular.alpha\" = { uniform = [0.05, 0.5] }\n";
  EXPECT_NE(error("", "\"tabular.alpa\" = { uniform = [0.1, 0.5] }\n").find("did you mean 'tabular.alpha'"),
            std::string::npos);
  EXPECT_NE(error("", "\"tabular.alpha\" = { normal = [0.1, 0.5] }\n").find("not a distribution"),
            std::string::npos);
  EXPECT_NE(error("", "\"tabular.alpha\" = { uniform = [0.5, 0.1] }\n").find("low < high"),
            std::string::npos);
  EXPECT_NE(error("", "\"tabular.alpha\" = { log_uniform = [0.0, 0.1] }\n").find("0 < low"),
            std::string::npos);
  EXPECT_NE(error("", "\"tabular.alpha\" = { uniform = [0.1, 1.5] }\n").find("tabular.alpha"),
            std::string::npos);  // 1.5 is outside the key's range
  EXPECT_NE(error("", "\"tabular.gamma\" = { choice = [0.9, 0.9] }\n").find("twice"),
            std::string::npos);
  EXPECT_NE(error("", "\"tabular.episodes\" = { integer = [10, 20] }\n").find("budget key"),
            std::string::npos);
  EXPECT_NE(error("", "\"run.seed\" = { integer = [10, 20] }\n").find("run.seed"),
            std::string::npos);
  // Searched and also in [set] (eval.episodes = 3 there).
  EXPECT_NE(error("", ok + "\"eval.episodes\" = { integer = [1, 2] }\n").find("also set in [set]"),
            std::string::npos);
  EXPECT_NE(error("colour = 1\n", ok).find("colour"), std::string::npos);
  const fs::path p = Write();
  std::string text = ReadFile(p);
  text.replace(text.find("rungs = 2"), 9, "rungs = 9");  // 200 / 2^8 < 1
  std::ofstream(p) << text;
  EXPECT_NE(ErrorOf([&] { TuneSpace::Load(p); }).find("tune.rungs"), std::string::npos);
  // A line number is given for the offending value.
  const std::string e = error("", "\"tabular.alpha\" = { uniform = [0.5, 0.1] }\n");
  EXPECT_NE(e.find("space.toml:"), std::string::npos) << e;
}

// A searched, [set] or budget key that the base's algorithm ignores is
// refused at load, naming the trial (or the base config) and the key.
TEST_F(TuneSpaceTest, RefusesKeysTheAlgorithmIgnores) {
  auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos;
  };
  const std::string ok = "\"tabular.alpha\" = { uniform = [0.05, 0.5] }\n";
  std::string e = ErrorOf([&] {
    TuneSpace::Load(Write("", ok + "\"dqn.learning_rate\" = { log_uniform = [0.0001, 0.01] }\n"));
  });
  EXPECT_TRUE(has(e, "trial t000 (") && has(e, "space.toml:20: key 'dqn.learning_rate' = ") &&
              has(e, "is ignored: run.algo = \"tabular\"")) << e;
  e = ErrorOf([&] {
    TuneSpace::Load(Write(), {{"dqn.gamma", "0.9", "--set dqn.gamma=0.9"}});
  });
  EXPECT_TRUE(has(e, "--set dqn.gamma=0.9: key 'dqn.gamma' = 0.9 is ignored")) << e;
  // A space may search run.algo: the trials that draw dqn ignore tabular.*.
  e = ErrorOf([&] { TuneSpace::Load(Write("", ok + "\"run.algo\" = { choice = [\"tabular\", \"dqn\"] }\n")); });
  EXPECT_TRUE(has(e, "is ignored: run.algo = \"dqn\"") && has(e, "does not use the [tabular] section"))
      << e;
  // The budget key, too, must be one the algorithm reads.
  const fs::path p = Write();
  std::string text = ReadFile(p);
  text.replace(text.find("\"tabular.episodes\""), 18, "\"dqn.total_steps\"");
  std::ofstream(p) << text;
  e = ErrorOf([&] { TuneSpace::Load(p); });
  EXPECT_TRUE(has(e, "(tune.steps): key 'dqn.total_steps' = ") && has(e, "is ignored")) << e;
  EXPECT_EQ(ErrorOf([&] { TuneSpace::Load(Write()); }), "");
}

TEST_F(TuneSpaceTest, RefusesACensoredObjective) {
  fs::path p = Write();
  std::string text = ReadFile(p);
  text.replace(text.find("final_avg_return"), 16, "episodes_to_195");
  std::ofstream(p) << text;
  EXPECT_NE(ErrorOf([&] { TuneSpace::Load(p); }).find("time to a threshold"), std::string::npos);
}

// The objective is checked when the space is loaded, against the fields a
// run of each trial's config writes into summary.json (RunSummaryFields),
// with the space file's own key named: once a typo surfaced only after a
// whole rung had trained.
TEST_F(TuneSpaceTest, RefusesAnObjectiveTheRunsDoNotWrite) {
  auto error = [&](const std::string& metric, const std::string& episodes = "3") {
    std::string text = ReadFile(Write());
    text.replace(text.find("final_avg_return"), 16, metric);
    text.replace(text.find("eval.episodes = 3"), 17, "eval.episodes = " + episodes);
    std::ofstream(dir_ / "space.toml") << text;
    return ErrorOf([&] { TuneSpace::Load(dir_ / "space.toml"); });
  };
  std::string e = error("eval.mena");
  EXPECT_NE(e.find((dir_ / "space.toml").string() + ":"), std::string::npos) << e;
  EXPECT_NE(e.find("key 'objective.metric': unknown metric 'eval.mena'; did you mean 'eval.mean'?"),
            std::string::npos) << e;
  EXPECT_EQ(e.find("study.metrics"), std::string::npos) << e;
  // A tabular run keeps no best network, so it writes no eval_final.
  e = error("eval_final.mean");
  EXPECT_NE(e.find("key 'objective.metric': 'eval_final.mean' is not in the summary.json of a run "
                   "of trial t000"), std::string::npos) << e;
  EXPECT_NE(e.find("run.algo = \"tabular\""), std::string::npos) << e;
  EXPECT_NE(e.find("only with run.algo = \"dqn\" with dqn.eval_every > 0"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed: a number these runs write: "), std::string::npos) << e;
  e = error("eval");
  EXPECT_NE(e.find("'eval' is not a number but a table of summary.json; did you mean 'eval.mean'?"),
            std::string::npos) << e;
  EXPECT_NE(error("algo").find("'algo' is not a number but a string"), std::string::npos);
  // Without the final evaluation there is no eval.mean.
  e = error("eval.mean", "0");
  EXPECT_NE(e.find("'eval.mean' is not in the summary.json"), std::string::npos) << e;
  EXPECT_NE(e.find("only with eval.episodes > 0"), std::string::npos) << e;
  EXPECT_EQ(error("eval.mean"), "");
  EXPECT_EQ(error("eval.std"), "");
}

// eval_mean (a study's and a claim's name) and eval.mean (its summary.json
// field) are one objective: the same trials, scores and preset, each
// tuning recording the spelling its space file uses.
TEST_F(TuneSpaceTest, EvalMeanAndItsFieldNameAreOneObjective) {
  std::string text = ReadFile(Write());
  text.replace(text.find("final_avg_return"), 16, "eval.mean");
  std::ofstream(dir_ / "dotted.toml") << text;
  text.replace(text.find("eval.mean"), 9, "eval_mean");
  std::ofstream(dir_ / "study.toml") << text;
  const TuneResult a = RunTune(TuneSpace::Load(dir_ / "dotted.toml"), Quiet(dir_ / "a", 2));
  const TuneResult b = RunTune(TuneSpace::Load(dir_ / "study.toml"), Quiet(dir_ / "b", 2));
  EXPECT_EQ(a.halving.trials, b.halving.trials);
  EXPECT_EQ(a.halving.scores, b.halving.scores);
  EXPECT_EQ(a.best.values, b.best.values);
  std::string best = ReadFile(dir_ / "a" / "best.toml");
  const std::string other = ReadFile(dir_ / "b" / "best.toml");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"dotted.toml", "study.toml"}, {"seeds of eval.mean", "seeds of eval_mean"},
           {"Held-out eval.mean", "Held-out eval_mean"}}) {
    ASSERT_NE(best.find(from), std::string::npos) << from;
    best.replace(best.find(from), from.size(), to);
  }
  EXPECT_EQ(best, other);
}

// A space of choice and integer keys alone has finitely many configs; more
// trials than that would train duplicates, and are refused with the count.
TEST_F(TuneSpaceTest, RefusesMoreTrialsThanDistinctConfigs) {
  const std::string finite = "\"tabular.gamma\" = { choice = [0.9, 0.99] }\n"
                             "\"output.window\" = { integer = [2, 3] }\n";
  auto load = [&](const std::string& trials, const std::string& space) {
    std::string text = ReadFile(Write("", space));
    text.replace(text.find("trials = 4"), 10, "trials = " + trials);
    std::ofstream(dir_ / "space.toml") << text;
    return ErrorOf([&] { TuneSpace::Load(dir_ / "space.toml"); });
  };
  const std::string e = load("5", finite);
  EXPECT_NE(e.find("key 'tune.trials': 5 trials drawn from a space of 4 distinct configs "
                   "(2 (tabular.gamma) x 2 (output.window))"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed: at most 4 trials"), std::string::npos) << e;
  EXPECT_EQ(load("4", finite), "");
  // A continuous key: as many configs as draws.
  EXPECT_EQ(load("5", finite + "\"tabular.alpha\" = { uniform = [0.05, 0.5] }\n"), "");
}

TEST_F(TuneSpaceTest, RefusesAScheduleThatLeavesARungEmpty) {
  std::string text = ReadFile(Write());
  text.replace(text.find("trials = 4\neta = 2\nrungs = 2"), 28, "trials = 5\neta = 3\nrungs = 3");
  std::ofstream(dir_ / "space.toml") << text;
  const std::string e = ErrorOf([&] { TuneSpace::Load(dir_ / "space.toml"); });
  EXPECT_NE(e.find("key 'tune.rungs': 3 rungs with trials = 5, eta = 3 and steps = 200: rung 2 "
                   "would train no trial: rungs of 5, 1, 0 trials"), std::string::npos) << e;
}

int polls_left = 0;
bool PollsLeft() { return --polls_left > 0; }

// qpole tune --trials N on a tuning of fewer trials adds trials to it: rung
// 0 keeps its finished runs, the rest is redone, and the directory ends
// with the bytes of a tuning that drew N from the start, also when the
// extension is stopped and run again. Fewer trials are refused.
TEST_F(TuneSpaceTest, MoreTrialsExtendATuningToTheBytesOfAFreshOne) {
  const fs::path p = Write();
  const fs::path ext = dir_ / "ext", fresh = dir_ / "fresh";
  RunTune(TuneSpace::Load(p), Quiet(ext, 2));
  const std::string four = ReadFile(ext / "tune.json");
  const std::string e = ErrorOf([&] { RunTune(TuneSpace::Load(p, {}, 3), Quiet(ext, 2)); });
  EXPECT_NE(e.find("holds a tuning of 4 trials, more than 3; --trials can add trials"),
            std::string::npos) << e;
  EXPECT_EQ(ReadFile(ext / "tune.json"), four);

  const TuneSpace six = TuneSpace::Load(p, {}, 6);
  EXPECT_EQ(six.trials(), 6u);
  EXPECT_NE(six.text().find("# [tune] trials = 6 (--trials)\n"), std::string::npos);
  TuneOptions stop = Quiet(ext, 1);
  polls_left = 3;
  stop.keep_going = PollsLeft;
  EXPECT_TRUE(RunTune(six, stop).stopped);
  const TuneResult extended = RunTune(six, Quiet(ext, 2));
  EXPECT_GE(extended.runs_skipped, 4u * 2);  // rung 0's first four trials
  RunTune(six, Quiet(fresh, 2));
  for (const char* f : {"space.toml", "tune.json", "best.toml", "studies/rung-0.toml",
                        "studies/rung-1.toml", "studies/heldout.toml", "rung-0/summary.csv",
                        "rung-1/summary.csv", "heldout/summary.csv"}) {
    EXPECT_TRUE(ReadFile(ext / f) == ReadFile(fresh / f)) << f;
  }
  for (const char* rung : {"rung-0", "rung-1", "heldout"}) {
    std::set<std::string> a, b;
    for (const auto& d : fs::directory_iterator(ext / rung / "runs")) a.insert(d.path().filename());
    for (const auto& d : fs::directory_iterator(fresh / rung / "runs")) b.insert(d.path().filename());
    EXPECT_EQ(a, b) << rung;
    for (const std::string& run : a) {
      EXPECT_TRUE(ReadFile(ext / rung / "runs" / run / "summary.json") ==
                  ReadFile(fresh / rung / "runs" / run / "summary.json")) << rung << "/" << run;
    }
  }
  // The file's own count is no override: the same text as without --trials.
  EXPECT_EQ(TuneSpace::Load(p, {}, 4).text(), TuneSpace::Load(p).text());
}

// Every space file shipped in configs/tune/ loads: its keys, bounds and
// every trial's config are valid, and its seeds are disjoint.
TEST(ShippedSpacesTest, EveryConfigsTuneFileLoads) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(QPOLE_SOURCE_DIR) / "configs" / "tune")) {
    if (e.path().extension() != ".toml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_EQ(ErrorOf([&] { TuneSpace::Load(e.path()); }), "");
    ++n;
  }
  EXPECT_EQ(n, 8u);  // the six below, tiny and ablation (rainbow_each_tuned)
  // Every preset of configs/tuned/ has a space file of its name, whose base
  // is a fixed starting point in configs/base/ (the seed report's config for
  // tabular; for DQN, Double DQN, dueling and C51 the second-round bases made
  // by hand from the DQN preset of 25 December, docs/tuning.md), never a file
  // of configs/tuned/: a base that is the tuning's own output would change
  // the next tuning's header.
  const std::vector<std::pair<std::string, std::string>> spaces = {
      {"dqn", "../base/round2/dqn.toml"},         {"ddqn", "../base/round2/ddqn.toml"},
      {"dueling", "../base/round2/dueling.toml"}, {"c51", "../base/round2/c51.toml"},
      {"rainbow", "../base/rainbow.toml"}, {"tabular", "../seed/tabular.toml"}};
  const fs::path tune_dir = fs::path(QPOLE_SOURCE_DIR) / "configs" / "tune";
  for (const auto& [name, base] : spaces) {
    SCOPED_TRACE(name);
    const fs::path file = tune_dir / (name + ".toml");
    ASSERT_TRUE(fs::exists(file));
    const TuneSpace s = TuneSpace::Load(file);
    EXPECT_EQ(s.name(), name);
    EXPECT_EQ(s.base_as_written(), base);
    EXPECT_TRUE(s.base_text() == ReadFile(tune_dir / base)) << "base text is not " << base;
  }
  for (const auto& e : fs::directory_iterator(fs::path(QPOLE_SOURCE_DIR) / "configs" / "tuned")) {
    if (e.path().extension() != ".toml") continue;
    EXPECT_TRUE(fs::exists(tune_dir / e.path().filename())) << e.path() << " has no space file";
  }
  // The DQN family tunes alike: 64 trials, eta 3, 3 rungs up to 50,000 steps.
  for (const char* name : {"dqn", "ddqn", "dueling", "c51", "rainbow"}) {
    SCOPED_TRACE(name);
    const TuneSpace s = TuneSpace::Load(tune_dir / (std::string(name) + ".toml"));
    EXPECT_EQ(s.rungs(), (std::vector<Rung>{{64, 5555}, {21, 16666}, {7, 50000}}));
    EXPECT_EQ(s.metric(), "eval_final.mean");
  }
  // Every preset's space trains its finalists and the base on 10 seeds.
  for (const auto& [name, base] : spaces) {
    SCOPED_TRACE(name);
    const TuneSpace s = TuneSpace::Load(tune_dir / (name + ".toml"));
    EXPECT_TRUE(s.base_trial());
    EXPECT_EQ(s.last_rung_seeds(), (std::vector<int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  }
  const TuneSpace tabular = TuneSpace::Load(tune_dir / "tabular.toml");
  EXPECT_EQ(tabular.budget_key(), "tabular.episodes");
  EXPECT_EQ(tabular.rungs(), (std::vector<Rung>{{64, 1111}, {21, 3333}, {7, 10000}}));
}

// The whole tuning, tiny: the same best.toml and tune.json with 1 and 2
// jobs, a tune.json whose table agrees with SH, and a directory of another
// space refused.
TEST_F(TuneSpaceTest, RunTuneIsTheSameWithAnyJobsAndRefusesAnotherSpace) {
  const TuneSpace s = TuneSpace::Load(Write());
  auto run = [&](const fs::path& out, int jobs) {
    return RunTune(s, Quiet(out, jobs));
  };
  const TuneResult a = run(dir_ / "j1", 1);
  const TuneResult b = run(dir_ / "j2", 2);
  EXPECT_FALSE(a.stopped);
  EXPECT_EQ(a.runs_trained, 4u * 2 + 2 * 2 + 2 * 2);
  EXPECT_EQ(ReadFile(dir_ / "j1" / "best.toml"), ReadFile(dir_ / "j2" / "best.toml"));
  EXPECT_EQ(ReadFile(dir_ / "j1" / "tune.json"), ReadFile(dir_ / "j2" / "tune.json"));
  EXPECT_EQ(a.best_id, b.best_id);
  EXPECT_EQ(a.halving.trials[1].size(), 2u);

  const auto j = nlohmann::json::parse(ReadFile(dir_ / "j1" / "tune.json"));
  EXPECT_EQ(j["format"], "qpole-tune/1");
  EXPECT_EQ(j["trials"].size(), 4u);
  EXPECT_EQ(j["best"]["id"], a.best_id);
  EXPECT_EQ(j["heldout"]["best"]["values"].size(), 2u);
  // The best has the highest last-rung score (ties: the lowest index).
  const std::vector<size_t>& finalists = a.halving.trials.back();
  const std::vector<double>& last = a.halving.scores.back();
  const size_t at = std::find(finalists.begin(), finalists.end(), a.halving.best) - finalists.begin();
  ASSERT_LT(at, finalists.size());
  for (size_t i = 0; i < last.size(); ++i) EXPECT_LE(last[i], last[at]);
  const std::string best = ReadFile(dir_ / "j1" / "best.toml");
  EXPECT_NE(best.find("# Tuning seeds: [0, 1]"), std::string::npos) << best;
  EXPECT_NE(best.find("# Held-out seeds: [5, 6]"), std::string::npos) << best;
  EXPECT_NE(best.find("episodes = 200"), std::string::npos) << best;
  EXPECT_NE(best.find(std::string("# Base: ") + QPOLE_SOURCE_DIR +
                      "/configs/seed/tabular.toml (an absolute path).\n"),
            std::string::npos) << best;
  // No warning unless the winner's held-out interval lies below the base's.
  EXPECT_EQ(a.warning.empty(), !(a.best.ci_high < a.base.ci_low)) << a.warning;
  EXPECT_EQ(best.find("# Warning") == std::string::npos, a.warning.empty());
  // best.toml is a run config that loads.
  BoundRunConfig bound;
  bound.Load(dir_ / "j1" / "best.toml", {});

  // Rerunning finished work trains nothing and writes the same bytes.
  const TuneResult again = run(dir_ / "j1", 2);
  EXPECT_EQ(again.runs_trained, 0u);
  EXPECT_EQ(ReadFile(dir_ / "j1" / "best.toml"), ReadFile(dir_ / "j2" / "best.toml"));

  // Another space in the same directory is refused, changing nothing.
  std::string text = ReadFile(dir_ / "space.toml");
  text.replace(text.find("seed = 4"), 8, "seed = 9");
  std::ofstream(dir_ / "space.toml") << text;
  const TuneSpace other = TuneSpace::Load(dir_ / "space.toml");
  TuneOptions o;
  o.out_dir = dir_ / "j1";
  o.progress = false;
  EXPECT_NE(ErrorOf([&] { RunTune(other, o); }).find("another space"), std::string::npos);
}

}  // namespace
}  // namespace qpole

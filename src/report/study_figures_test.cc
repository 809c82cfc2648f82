// The figures of a tiny ablation study with [variants] (the Rainbow
// ablation's shape): its greedy-evaluation curves and per-variant metrics
// hold exactly the series and categories report.toml asks for, and claims
// that select variants by name (with `among`) are judged on its runs. Also
// the overlaid learning curves of a grid study beside its per-point panels.
#include "report/study_figures.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"
#include "studies/aggregate.h"
#include "studies/study.h"
#include "studies/sweep.h"
#include "verdicts/claims.h"
#include "verdicts/findings.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

const fs::path kRoot = QPOLE_SOURCE_DIR;

// The series names of a figure's CSV (plot/figure.h FigureCsv), in order.
std::vector<std::string> SeriesOf(const fs::path& csv) {
  std::vector<std::string> out;
  const std::string text = ReadFile(csv);
  size_t pos = text.find('\n') + 1;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    std::string row = text.substr(pos, end - pos);
    pos = end + 1;
    std::string name;
    if (!row.empty() && row[0] == '"') {
      name = row.substr(1, row.find('"', 1) - 1);
    } else {
      name = row.substr(0, row.find(','));
    }
    if (out.empty() || out.back() != name) out.push_back(name);
  }
  return out;
}

// Rows of one series: (x, y, lo, hi) as text.
size_t RowsOf(const fs::path& csv, const std::string& series) {
  const std::string text = ReadFile(csv);
  size_t n = 0;
  for (size_t p = text.find("\n" + series + ","); p != std::string::npos;
       p = text.find("\n" + series + ",", p + 1)) {
    ++n;
  }
  return n;
}

class StudyFiguresTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::path(testing::TempDir()) /
                        ("qpole_study_figures_test_" + std::to_string(getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    // Four variants of a tiny target-network DQN, 5 seeds (enough for a
    // verdict), evaluated every 100 env steps over 600 steps.
    std::ofstream(*dir_ / "abl.toml")
        << "[study]\nname = \"abl\"\nbase = \"" << (kRoot / "configs/tuned/dqn.toml").string()
        << "\"\nseeds = 5\nkeep_checkpoints = false\n"
           "[set]\n\"dqn.total_steps\" = 600\n\"dqn.learning_starts\" = 100\n"
           "\"dqn.hidden\" = [16]\n\"dqn.stop_at_eval_return\" = 0.0\n"
           "\"dqn.eval_every\" = 100\n\"dqn.eval_episodes\" = 2\n\"eval.episodes\" = 2\n"
           "[variants]\n"
           "base = {}\n"
           "n_step = { \"dqn.n_step\" = 3 }\n"
           "rainbow = { \"dqn.n_step\" = 3, \"dqn.double_q\" = \"target\" }\n"
           "no_n_step = { \"dqn.double_q\" = \"target\" }\n";
    std::ofstream(*dir_ / "tab.toml")
        << "[study]\nname = \"tab\"\nbase = \"" << (kRoot / "configs/seed/tabular.toml").string()
        << "\"\nseeds = 2\nkeep_checkpoints = false\n"
           "[set]\n\"tabular.episodes\" = 120\n\"eval.episodes\" = 2\n"
           "[axes]\n\"tabular.alpha\" = [0.1, 0.5, 1.0]\n";
    // Two target-network agents with both targets logged; the second trains
    // twice the episodes, so its runs make more updates (as the
    // overestimation study's Double DQN agent does, at a fixed episode count).
    std::ofstream(*dir_ / "tgt.toml")
        << "[study]\nname = \"tgt\"\nbase = \"" << (kRoot / "configs/seed/dqn.toml").string()
        << "\"\nseeds = 2\nkeep_checkpoints = false\n"
           "[set]\n\"eval.episodes\" = 2\n\"dqn.target\" = \"hard\"\n"
           "\"dqn.target_update_interval\" = 50\n\"dqn.log_targets\" = true\n"
           "[variants]\n"
           "dqn = { \"dqn.double_q\" = \"none\", \"dqn.episodes\" = 6 }\n"
           "ddqn = { \"dqn.double_q\" = \"target\", \"dqn.episodes\" = 12 }\n";
    for (const char* name : {"abl", "tab", "tgt"}) {
      Study s = Study::Load(*dir_ / (std::string(name) + ".toml"));
      SweepOptions o;
      o.out_dir = *dir_ / "out" / name;
      o.jobs = 2;
      o.progress = false;
      RunSweep(s, o);
      AggregateStudy(o.out_dir);
    }
    std::ofstream(*dir_ / "report.toml") << R"(
[[study]]
name = "abl"
label = "{variant}"
[study.names."variant"]
base = "DQN"
n_step = "+ 3-step"
rainbow = "Rainbow"
no_n_step = "- 3-step"
[[study.figure]]
kind = "eval_curves"
only = ["base", "n_step", "dueling", "rainbow"]
title = "add one"
[[study.figure]]
kind = "eval_curves"
only = ["rainbow", "no_n_step"]
title = "remove one"
[[study.figure]]
kind = "metric"
metric = "eval_auc"
axis = "variant"
only = ["rainbow", "no_n_step"]
title = "auc"

[[study]]
name = "tab"
label = "α = {tabular.alpha}"
[[study.figure]]
kind = "curves"
title = "overlaid"
[[study.figure]]
kind = "curves"
per_point = true
title = "panel"

[[study]]
name = "tgt"
label = "{variant}"
[[study.figure]]
kind = "targets"
per_point = true
title = "targets"
[[study.figure]]
kind = "targets"
gap = true
title = "gap"
)";
    config_ = new ReportConfig(LoadReportConfig(*dir_ / "report.toml"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete config_;
  }

  static std::vector<DrawnFigure> Draw(const std::string& name, StudyData* data = nullptr) {
    StudyData d = LoadStudyData(*dir_ / "out" / name);
    const StudySpec& spec = *config_->Find(name);
    std::vector<DrawnFigure> f =
        DrawStudyFigures(d, spec, PointLabels(spec, d), *dir_ / "figures" / name);
    if (data) *data = std::move(d);
    return f;
  }

  static fs::path* dir_;
  static ReportConfig* config_;
};
fs::path* StudyFiguresTest::dir_ = nullptr;
ReportConfig* StudyFiguresTest::config_ = nullptr;

TEST_F(StudyFiguresTest, VariantsAreLabelledAndSelectableByName) {
  StudyData d;
  Draw("abl", &d);
  ASSERT_EQ(d.points.size(), 4u);
  EXPECT_EQ(d.points[2].label, "rainbow");
  EXPECT_EQ(PointLabels(*config_->Find("abl"), d),
            (std::vector<std::string>{"DQN", "+ 3-step", "Rainbow", "- 3-step"}));
  EXPECT_EQ(d.FindPoint(ParseConfigValues("variant = \"no_n_step\"")), std::optional<size_t>(3));
  EXPECT_EQ(d.FindPoint(ParseConfigValues("variant = \"dueling\"")), std::nullopt);
  // eval_auc comes from each run's eval.csv: the mean of its evaluations.
  const fs::path run = d.dir / "runs" / d.points[1].run_ids[0] / "eval.csv";
  const EvalCurve c = ReadEvalCurve(run);
  ASSERT_GE(c.mean.size(), 6u);
  EXPECT_EQ(c.env_steps[0], 100.0);
  EXPECT_DOUBLE_EQ(d.points[1].run_summaries[0].at("eval_auc").get<double>(), EvalCurveAuc(c));
}

TEST_F(StudyFiguresTest, AblationFiguresHoldTheAskedSeries) {
  const std::vector<DrawnFigure> figs = Draw("abl");
  ASSERT_EQ(figs.size(), 3u);
  for (const DrawnFigure& f : figs) EXPECT_TRUE(f.drawn) << f.basename << ": " << f.note;
  const fs::path dir = *dir_ / "figures" / "abl";
  EXPECT_EQ(figs[0].basename, "01-eval-curves");
  // "dueling" is no variant of this study: left out, the others in order.
  EXPECT_EQ(SeriesOf(dir / "01-eval-curves.csv"),
            (std::vector<std::string>{"DQN (IQM of 5 seeds)", "+ 3-step (IQM of 5 seeds)",
                                      "Rainbow (IQM of 5 seeds)"}));
  EXPECT_EQ(SeriesOf(dir / "02-eval-curves.csv"),
            (std::vector<std::string>{"Rainbow (IQM of 5 seeds)", "- 3-step (IQM of 5 seeds)"}));
  // One row per evaluation on the common grid (100, 200, ..., 600 at least).
  EXPECT_GE(RowsOf(dir / "02-eval-curves.csv", "Rainbow (IQM of 5 seeds)"), 6u);
  // The metric figure: one series, one category per selected variant.
  EXPECT_EQ(SeriesOf(dir / "03-metric.csv").size(), 1u);
  EXPECT_EQ(RowsOf(dir / "03-metric.csv", "\"mean over seeds, 95% bootstrap interval\""), 2u);
  EXPECT_NE(ReadFile(dir / "03-metric.gp").find("'- 3-step'"), std::string::npos);
}

TEST_F(StudyFiguresTest, OverlaidCurvesBesidePerPointPanels) {
  const std::vector<DrawnFigure> figs = Draw("tab");
  ASSERT_EQ(figs.size(), 4u);  // the overlay, then three panels
  const fs::path dir = *dir_ / "figures" / "tab";
  EXPECT_FALSE(figs[0].panel);
  // Each name is the point's label, and says where its band was clamped.
  const std::vector<std::string> names = SeriesOf(dir / "01-curves.csv");
  ASSERT_EQ(names.size(), 3u);
  const std::vector<std::string> labels = {"α = 0.1", "α = 0.5", "α = 1"};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(names[i] == labels[i] || names[i] == labels[i] + " (band clamped to [0, 10000])")
        << names[i];
  }
  // Every overlaid series has its band (lo and hi on every row).
  const std::string csv = ReadFile(dir / "01-curves.csv");
  EXPECT_EQ(csv.find(",,"), std::string::npos);
  for (size_t i = 1; i < 4; ++i) {
    EXPECT_TRUE(figs[i].panel);
    EXPECT_EQ(SeriesOf(dir / (figs[i].basename + ".csv")).size(), 1u);
  }
}

TEST_F(StudyFiguresTest, VariantClaimsAreJudgedOnTheRuns) {
  StudyData d;
  Draw("abl", &d);
  const std::vector<std::string> labels = PointLabels(*config_->Find("abl"), d);
  Claim better;
  better.id = "b";
  better.study = "abl";
  better.metric = "eval_auc";
  better.kind = ClaimKind::kBetter;
  better.point = ParseConfigValues("variant = \"rainbow\"");
  better.other = ParseConfigValues("variant = \"base\"");
  Finding f = JudgeClaim(better, 0, &d, labels);
  EXPECT_NE(f.verdict, Verdict::kNotMeasured) << f.reason;
  ASSERT_EQ(f.measured.size(), 2u);
  EXPECT_NE(f.measured[0].find("Rainbow"), std::string::npos);

  Claim worst;
  worst.id = "w";
  worst.study = "abl";
  worst.metric = "eval_auc";
  worst.kind = ClaimKind::kWorst;
  worst.point = ParseConfigValues("variant = \"no_n_step\"");
  worst.among = {ParseConfigValues("variant = \"rainbow\""),
                 ParseConfigValues("variant = \"no_dueling\"")};
  f = JudgeClaim(worst, 1, &d, labels);
  EXPECT_NE(f.verdict, Verdict::kNotMeasured) << f.reason;
  // Compared with Rainbow only: one comparison, and the missing one named.
  EXPECT_EQ(f.comparisons.size(), 1u);
  EXPECT_NE(f.reason.find("not compared: variant = no_dueling"), std::string::npos) << f.reason;
  worst.among = {ParseConfigValues("variant = \"no_noisy\""),
                 ParseConfigValues("variant = \"no_dueling\"")};
  EXPECT_EQ(JudgeClaim(worst, 1, &d, labels).verdict, Verdict::kNotMeasured);
}

// Curve files are read by core/csv.h's reader, the one aggregate uses: a
// damaged one is an error naming the file and the column.
TEST_F(StudyFiguresTest, ADamagedCurveFileNamesTheFileAndColumn) {
  const fs::path copy = *dir_ / "out" / "tab_damaged";
  fs::remove_all(copy);
  fs::copy(*dir_ / "out" / "tab", copy, fs::copy_options::recursive);
  StudyData d = LoadStudyData(copy);
  ASSERT_FALSE(d.points.empty());
  ASSERT_FALSE(d.points[0].curve_file.empty());
  const fs::path curve = copy / d.points[0].curve_file;
  std::string text = ReadFile(curve);
  const size_t at = text.find("env_steps_mean");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 14, "env_steps_mead");
  WriteFileAtomic(curve, text);
  const StudySpec& spec = *config_->Find("tab");
  const std::string msg = ErrorOf(
      [&] { DrawStudyFigures(d, spec, PointLabels(spec, d), *dir_ / "figures" / "tab_damaged"); });
  EXPECT_FALSE(msg.empty()) << "a curve file without env_steps_mean was drawn";
  EXPECT_NE(msg.find("'" + curve.string() + "': no 'env_steps_mean' column"), std::string::npos)
      << msg;
}

// The rows of one series of a figure's CSV as numbers (x, y, lo, hi).
std::vector<std::array<double, 4>> Rows(const fs::path& csv, const std::string& series) {
  std::vector<std::array<double, 4>> out;
  const std::string text = ReadFile(csv);
  const std::string start = "\"" + series + "\",";
  const std::string plain = series + ",";
  size_t pos = text.find('\n') + 1;
  while (pos < text.size()) {
    const size_t end = text.find('\n', pos);
    const std::string row = text.substr(pos, end - pos);
    pos = end + 1;
    std::string rest;
    if (row.rfind(start, 0) == 0) {
      rest = row.substr(start.size());
    } else if (row.rfind(plain, 0) == 0) {
      rest = row.substr(plain.size());
    } else {
      continue;
    }
    std::array<double, 4> v{};
    std::istringstream in(rest);
    std::string cell;
    for (double& x : v) {
      std::getline(in, cell, ',');
      x = std::stod(cell);
    }
    out.push_back(v);
  }
  return out;
}

TEST(EpisodeReturnRangeTest, FollowsTheRewardAndTheTimeLimit) {
  const ValueRange v1 = EpisodeReturnRange(ParseConfigValues("env.max_episode_steps = 500\n"));
  EXPECT_EQ(v1.lo, 0.0);
  EXPECT_EQ(v1.hi, 500.0);
  // The tabular preset: a cap of 10,000 steps. Its -300 penalty is in the
  // shaped reward, not the return.
  const ValueRange tab = EpisodeReturnRange(
      ParseConfigValues(ReadFile(kRoot / "configs/seed/tabular.toml")));
  EXPECT_EQ(tab.lo, 0.0);
  EXPECT_EQ(tab.hi, 10000.0);
  EXPECT_TRUE(std::isinf(EpisodeReturnRange(ParseConfigValues("env.max_episode_steps = 0\n")).hi));
  const ValueRange sb = EpisodeReturnRange(
      ParseConfigValues("env.max_episode_steps = 500\nenv.sutton_barto_reward = true\n"));
  EXPECT_EQ(sb.lo, -1.0);
  EXPECT_EQ(sb.hi, 0.0);
}

// With 2 seeds the Student-t band of curves/<point>.csv reaches below 0
// (t = 12.7); the figures' bands stay within the returns an episode can
// have, [0, 10000] for the tabular preset, overlaid and in the panels.
TEST_F(StudyFiguresTest, CurveBandsStayWithinThePossibleReturns) {
  StudyData d;
  const std::vector<DrawnFigure> figs = Draw("tab", &d);
  double raw_lowest = 0;
  for (const PointData& p : d.points) {
    const std::string text = ReadFile(d.dir / p.curve_file);
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::istringstream row(line);
      std::string cell;
      for (int c = 0; c < 3; ++c) std::getline(row, cell, ',');
      raw_lowest = std::min(raw_lowest, std::stod(cell));
    }
  }
  ASSERT_LT(raw_lowest, 0.0) << "the aggregate's band no longer goes below 0: test data too easy";
  const fs::path dir = *dir_ / "figures" / "tab";
  size_t checked = 0, said = 0;
  for (const DrawnFigure& f : figs) {
    const fs::path csv = dir / (f.basename + ".csv");
    for (const std::string& series : SeriesOf(csv)) {
      // A clamped band says so in its legend entry.
      if (series.find("clamped to [0, 10000]") != std::string::npos) ++said;
      for (const auto& r : Rows(csv, series)) {
        EXPECT_GE(r[2], 0.0) << f.basename << " " << series << " x = " << r[0];
        EXPECT_LE(r[3], 10000.0) << f.basename << " " << series << " x = " << r[0];
        EXPECT_LE(r[2], r[1]);
        EXPECT_GE(r[3], r[1]);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100u);
  EXPECT_GT(said, 0u);
}

// The second agent makes more updates than the first; on the fraction of
// training both series of the gap, and both panels, span the same x values,
// and the gap's band is never below 0 (a DQN target is never below the
// Double DQN target on the same batch).
TEST_F(StudyFiguresTest, TargetSeriesShareTheFractionOfTrainingAxis) {
  StudyData d;
  const std::vector<DrawnFigure> figs = Draw("tgt", &d);
  ASSERT_EQ(d.points.size(), 2u);
  size_t most_of_first = 0, fewest_of_second = std::numeric_limits<size_t>::max();
  for (size_t p = 0; p < 2; ++p) {
    for (const std::string& run : d.points[p].run_ids) {
      const std::string t = ReadFile(d.dir / "runs" / run / "targets.csv");
      const size_t updates = static_cast<size_t>(std::count(t.begin(), t.end(), '\n')) - 1;
      if (p == 0) most_of_first = std::max(most_of_first, updates);
      if (p == 1) fewest_of_second = std::min(fewest_of_second, updates);
    }
  }
  ASSERT_GT(most_of_first, 0u);
  ASSERT_LT(most_of_first, fewest_of_second) << "the two agents' runs must differ in updates";
  ASSERT_EQ(figs.size(), 3u);  // two panels, the gap
  for (const DrawnFigure& f : figs) EXPECT_TRUE(f.drawn) << f.basename << ": " << f.note;
  const fs::path dir = *dir_ / "figures" / "tgt";
  const fs::path gap = dir / (figs[2].basename + ".csv");
  const std::vector<std::string> names = SeriesOf(gap);
  ASSERT_EQ(names.size(), 2u);
  std::vector<std::vector<double>> xs;
  for (const std::string& n : names) {
    std::vector<double> x;
    for (const auto& r : Rows(gap, n)) {
      x.push_back(r[0]);
      EXPECT_GE(r[2], 0.0) << n << " x = " << r[0];
    }
    xs.push_back(std::move(x));
  }
  ASSERT_FALSE(xs[0].empty());
  EXPECT_EQ(xs[0], xs[1]);
  EXPECT_GT(xs[0].front(), 0.0);
  EXPECT_LT(xs[0].back(), 1.0);
  EXPECT_GT(xs[0].back(), 0.9);
  // Each legend says how many updates the runs made.
  EXPECT_NE(names[0].find(" updates"), std::string::npos) << names[0];
  // The panels: the same grid.
  for (size_t i = 0; i < 2; ++i) {
    const fs::path csv = dir / (figs[i].basename + ".csv");
    for (const std::string& n : SeriesOf(csv)) {
      std::vector<double> x;
      for (const auto& r : Rows(csv, n)) x.push_back(r[0]);
      EXPECT_EQ(x, xs[0]) << figs[i].basename << " " << n;
    }
  }
  EXPECT_NE(ReadFile(gap.parent_path() / (figs[2].basename + ".gp")).find("fraction of training"),
            std::string::npos);
}

// Runs shorter than the 100-episode window (6 and 12 episodes) and 2 seeds:
// both caveats; the tabular runs (120 episodes) only the IQM's.
TEST_F(StudyFiguresTest, StatisticCaveatsNameWhatShortRunsMakeMeaningless) {
  StudyData tgt, tab;
  Draw("tgt", &tgt);
  Draw("tab", &tab);
  const std::vector<std::string> c = StatisticCaveats(tgt);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NE(c[0].find("Every run of this study has fewer episodes (6-12) than the 100-episode "
                      "window"),
            std::string::npos)
      << c[0];
  EXPECT_NE(c[0].find("the same number as its AUC"), std::string::npos) << c[0];
  EXPECT_NE(c[0].find("no such run can reach 195 or 475"), std::string::npos) << c[0];
  EXPECT_NE(c[1].find("With 2 seed(s) at a point, its IQM trims nothing"), std::string::npos)
      << c[1];
  const std::vector<std::string> t = StatisticCaveats(tab);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NE(t[0].find("IQM"), std::string::npos);
}

}  // namespace
}  // namespace qpole

#include "studies/aggregate.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

TEST(ReadMetricTest, StandardAndCensoredAndNestedFields) {
  const std::string summary = R"({"final_avg_return": 150.5, "auc": 80,
    "avg_195": {"reached": true, "episode": 41, "env_steps": 5000},
    "avg_475": {"reached": false, "episode": null, "env_steps": null},
    "eval": {"mean": 321.0, "std": null}, "name": "x"})";
  RunMetric m = ReadMetric(summary, "final_avg_return");
  EXPECT_TRUE(m.present);
  EXPECT_EQ(m.value, 150.5);
  EXPECT_EQ(ReadMetric(summary, "eval_mean").value, 321.0);
  m = ReadMetric(summary, "episodes_to_195");  // a count: index 41 + 1
  EXPECT_TRUE(m.present && m.reached);
  EXPECT_EQ(m.value, 42.0);
  EXPECT_EQ(ReadMetric(summary, "env_steps_to_195").value, 5000.0);
  m = ReadMetric(summary, "env_steps_to_475");
  EXPECT_TRUE(m.present);
  EXPECT_FALSE(m.reached);
  EXPECT_FALSE(ReadMetric(summary, "eval.std").present);  // NaN written as null
  EXPECT_FALSE(ReadMetric(summary, "best_avg_return").present);
  EXPECT_FALSE(ReadMetric(R"({"auc": 1})", "eval_mean").present);
  EXPECT_THROW(ReadMetric(summary, "name"), Error);
  EXPECT_THROW(ReadMetric("{nope", "auc"), Error);
  // A number too large for a double is nlohmann's out_of_range, not a
  // parse_error (found by fuzz_csv): still qpole's Error.
  EXPECT_THROW(ReadMetric(R"({"auc": 199e44444444})", "auc"), Error);
  EXPECT_TRUE(IsCensoredMetric("episodes_to_475"));
  EXPECT_FALSE(IsCensoredMetric("auc"));
}

// peak_drop and rise are differences of two fields of the same summary;
// a missing or diverged input leaves them unmeasured.
TEST(ReadMetricTest, DerivedMetricsAreDifferencesOfTwoFields) {
  const std::string summary =
      R"({"final_avg_return": 150.5, "best_avg_return": 200.0, "auc": 90.25})";
  RunMetric drop = ReadMetric(summary, "peak_drop");
  ASSERT_TRUE(drop.present);
  EXPECT_EQ(drop.value, 200.0 - 150.5);
  RunMetric rise = ReadMetric(summary, "rise");
  ASSERT_TRUE(rise.present);
  EXPECT_EQ(rise.value, 150.5 - 90.25);
  EXPECT_FALSE(ReadMetric(R"({"final_avg_return": 1.0})", "peak_drop").present);
  const RunMetric diverged =
      ReadMetric(R"({"final_avg_return": null, "best_avg_return": 2.0})", "peak_drop");
  EXPECT_FALSE(diverged.present);
  EXPECT_TRUE(diverged.diverged);
  EXPECT_NE(FindDerivedMetric("rise"), nullptr);
  EXPECT_EQ(FindDerivedMetric("auc"), nullptr);
}

// shift_drop is the kept network's return on the training env (eval.mean)
// minus its return on the shifted env (eval_shift.mean); a run without a
// shifted evaluation has none, and a diverged shifted mean is diverged.
TEST(ReadMetricTest, ShiftDropIsTheEvalMeanLessTheShiftedMean) {
  const std::string summary =
      R"({"eval": {"mean": 480.5, "std": 3.0},
          "eval_shift": {"mean": 120.25, "std": 9.0, "length": 1.0}})";
  const RunMetric drop = ReadMetric(summary, "shift_drop");
  ASSERT_TRUE(drop.present);
  EXPECT_EQ(drop.value, 480.5 - 120.25);
  // A shifted env can also be easier: the drop is then negative.
  const RunMetric gain =
      ReadMetric(R"({"eval": {"mean": 100.0}, "eval_shift": {"mean": 150.0}})", "shift_drop");
  ASSERT_TRUE(gain.present);
  EXPECT_EQ(gain.value, -50.0);
  EXPECT_FALSE(ReadMetric(R"({"eval": {"mean": 480.5}})", "shift_drop").present);
  EXPECT_FALSE(ReadMetric(R"({"eval_shift": {"mean": 480.5}})", "shift_drop").present);
  const RunMetric diverged =
      ReadMetric(R"({"eval": {"mean": 2.0}, "eval_shift": {"mean": null}})", "shift_drop");
  EXPECT_FALSE(diverged.present);
  EXPECT_TRUE(diverged.diverged);
  ASSERT_NE(FindDerivedMetric("shift_drop"), nullptr);
  EXPECT_STREQ(FindDerivedMetric("shift_drop")->subtrahend, "eval_shift.mean");
}

TEST(SummarizeMetricTest, PlainMetricAgainstHandComputedValues) {
  std::vector<RunMetric> v;
  for (double x : {4.0, 1.0, 3.0, 2.0, 100.0}) v.push_back({true, true, x});
  v.push_back({false, true, 0.0});  // a run without the metric is not counted
  BootstrapOptions b;
  b.seed = 5;
  MetricSummary s = SummarizeMetric(v, false, b);
  EXPECT_EQ(s.n, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 22.0);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.iqm, 3.0);  // sorted 1 2 3 4 100, drop one each end
  EXPECT_DOUBLE_EQ(s.std, std::sqrt((18 * 18 + 21 * 21 + 19 * 19 + 20 * 20 + 78 * 78) / 4.0));
  EXPECT_DOUBLE_EQ(s.mean_ci.point, 22.0);
  EXPECT_LE(s.mean_ci.lower, s.mean_ci.upper);
  EXPECT_GE(s.mean_ci.lower, 1.0);
  EXPECT_LE(s.mean_ci.upper, 100.0);
  EXPECT_LT(s.mean_ci.lower, 22.0);
  EXPECT_GT(s.mean_ci.upper, 22.0);
  EXPECT_LE(s.iqm_ci.upper, 100.0);
  // The same seed gives the same interval; the IQM's stream is its own.
  MetricSummary again = SummarizeMetric(v, false, b);
  EXPECT_EQ(again.mean_ci.lower, s.mean_ci.lower);
  EXPECT_EQ(again.iqm_ci.upper, s.iqm_ci.upper);
}

TEST(SummarizeMetricTest, CensoredMedianCountsUnreachedAsInfinite) {
  // Reached at 10 and 20, one run never: median 20, two thirds reached.
  std::vector<RunMetric> v = {{true, true, 20}, {true, false, 0}, {true, true, 10}};
  MetricSummary s = SummarizeMetric(v, true, {});
  EXPECT_EQ(s.n, 3u);
  EXPECT_EQ(s.reached, 2u);
  EXPECT_DOUBLE_EQ(s.fraction_reached, 2.0 / 3.0);
  EXPECT_TRUE(s.median_reached);
  EXPECT_DOUBLE_EQ(s.median, 20.0);
  // Half never reached: the median is not reached.
  v = {{true, true, 20}, {true, false, 0}, {true, true, 10}, {true, false, 0}};
  s = SummarizeMetric(v, true, {});
  EXPECT_FALSE(s.median_reached);
  EXPECT_DOUBLE_EQ(s.fraction_reached, 0.5);
  EXPECT_EQ(SummarizeMetric({}, true, {}).n, 0u);
}

// A study directory written by hand: one axis with two points, two seeds;
// point p01 has only one finished run.
class AggregateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("qpole_aggregate_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void WriteStudyJson(const std::vector<std::string>& metrics) {
    Json runs = Json::array();
    for (int s = 0; s < 2; ++s) {
      for (int p = 0; p < 2; ++p) {
        runs.push_back({{"index", s * 2 + p},
                        {"id", "p0" + std::to_string(p) + "-s00" + std::to_string(s)},
                        {"point", p},
                        {"seed_index", s},
                        {"seed", 100 + s * 2 + p}});
      }
    }
    Json points = Json::array();
    for (int p = 0; p < 2; ++p) {
      points.push_back({{"id", "p0" + std::to_string(p)},
                        {"index", p},
                        {"label", "tabular.bins=[" + std::to_string(p + 1) + ", 2]"},
                        {"axes", {{"tabular.bins", {p + 1, 2}}}},
                        {"config", ""}});
    }
    Json j = {{"format", "qpole-study/1"}, {"name", "hand"}, {"description", "by hand"},
              {"file", "hand.toml"},       {"base", "base.toml"}, {"seed", 9},
              {"seeds", 2},                {"seed_list", nullptr}, {"quick", false},
              {"metrics", metrics},        {"settings", Json::object()},
              {"axes", Json::array({{{"key", "tabular.bins"}, {"values", {{1, 2}, {2, 2}}}}})},
              {"fingerprint", "0"},        {"points", points},     {"runs", runs}};
    WriteFileAtomic(dir_ / "study.json", j.dump(2));
  }
  // A finished run: returns (window 2) and crossing of 195 at `crossing`
  // (-1: never).
  void WriteRun(const std::string& id, const std::vector<double>& returns,
                double final_avg, int crossing) {
    fs::path d = dir_ / "runs" / id;
    fs::create_directories(d);
    std::string csv = "episode,return,length,epsilon,terminated,truncated,total_steps,extra\n";
    int64_t steps = 0;
    for (size_t i = 0; i < returns.size(); ++i) {
      steps += static_cast<int64_t>(returns[i]);
      csv += std::to_string(i) + "," + std::to_string(returns[i]) + ",1,0.5,1,0," +
             std::to_string(steps) + ",0\n";
    }
    WriteFileAtomic(d / "episodes.csv", csv);
    Json s = {{"final_avg_return", final_avg}, {"window", 2}, {"auc", 1.0}};
    s["avg_195"] = crossing >= 0 ? Json{{"reached", true}, {"episode", crossing},
                                        {"env_steps", 1000 + crossing}}
                                 : Json{{"reached", false}, {"episode", nullptr},
                                        {"env_steps", nullptr}};
    WriteFileAtomic(d / "summary.json", s.dump());
  }

  fs::path dir_;
};

TEST_F(AggregateTest, SummarisesFinishedRunsOnly) {
  WriteStudyJson({"final_avg_return", "episodes_to_195", "eval_mean"});
  WriteRun("p00-s000", {10, 20, 30, 40}, 100, 9);
  WriteRun("p00-s001", {30, 40, 50}, 200, -1);  // shorter: the curve is cut to 3
  WriteRun("p01-s000", {1, 1}, 50, 3);
  fs::create_directories(dir_ / "runs/p01-s001");  // unfinished: ignored
  WriteFileAtomic(dir_ / "runs/p01-s001/episodes.csv", "episode,return\n0,1000\n");

  AggregateResult r = AggregateStudy(dir_);
  EXPECT_EQ(r.points, 2u);
  EXPECT_EQ(r.runs_planned, 4u);
  EXPECT_EQ(r.runs_finished, 3u);

  Json j = Json::parse(ReadFile(dir_ / "summary.json"));
  EXPECT_EQ(j["study"]["name"], "hand");
  const Json& p0 = j["points"][0];
  EXPECT_EQ(p0["runs_finished"], 2);
  EXPECT_EQ(p0["runs"], Json({"p00-s000", "p00-s001"}));
  EXPECT_EQ(p0["seeds"], Json({100, 102}));
  const Json& fin = p0["metrics"]["final_avg_return"];
  EXPECT_EQ(fin["n"], 2);
  EXPECT_DOUBLE_EQ(fin["mean"].get<double>(), 150.0);
  EXPECT_DOUBLE_EQ(fin["std"].get<double>(), std::sqrt(5000.0));
  EXPECT_EQ(fin["values"], Json({100.0, 200.0}));
  const Json& ep = p0["metrics"]["episodes_to_195"];
  EXPECT_EQ(ep["reached"], 1);
  EXPECT_DOUBLE_EQ(ep["fraction_reached"].get<double>(), 0.5);
  EXPECT_TRUE(ep["median"].is_null());  // half never reached
  EXPECT_EQ(ep["values"], Json({10.0, nullptr}));
  EXPECT_EQ(p0["metrics"]["eval_mean"]["n"], 0);  // no run has eval
  EXPECT_TRUE(p0["metrics"]["eval_mean"]["mean"].is_null());
  const Json& p1 = j["points"][1];
  EXPECT_EQ(p1["runs_finished"], 1);
  EXPECT_TRUE(p1["metrics"]["final_avg_return"]["std"].is_null());  // one run
  EXPECT_DOUBLE_EQ(p1["metrics"]["episodes_to_195"]["median"].get<double>(), 4.0);

  // Curve of p00: rolling mean (window 2) of each run, then mean across
  // runs: run A 10, 15, 25; run B 30, 35, 45 -> 20, 25, 35.
  EXPECT_EQ(p0["curve"]["episodes"], 3);
  std::string curve = ReadFile(dir_ / "curves/p00.csv");
  EXPECT_EQ(curve.substr(0, curve.find('\n')), "episode,mean,lower,upper,env_steps_mean,runs");
  EXPECT_NE(curve.find("\n1,20,"), std::string::npos) << curve;
  EXPECT_NE(curve.find("\n3,35,"), std::string::npos) << curve;
  EXPECT_EQ(curve.find("\n4,"), std::string::npos);
  // env steps: run A 10, 30, 60; run B 30, 70, 120 -> mean 20, 50, 90.
  EXPECT_NE(curve.find(",90,2\n"), std::string::npos) << curve;

  // summary.csv: a row per point and metric; a list-valued axis is quoted.
  std::string csv = ReadFile(dir_ / "summary.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 3);
  EXPECT_NE(csv.find("p00,\"tabular.bins=[1, 2]\",\"[1,2]\",final_avg_return,2,150,150,150,"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("p00,\"tabular.bins=[1, 2]\",\"[1,2]\",episodes_to_195,2,,inf,,,,,,,1,0.5\n"),
            std::string::npos)
      << csv;

  // Aggregating again gives the same bytes.
  std::string before = ReadFile(dir_ / "summary.json");
  AggregateStudy(dir_);
  EXPECT_EQ(ReadFile(dir_ / "summary.json"), before);
}

TEST_F(AggregateTest, MissingNonStandardMetricAndMissingStudyAreErrors) {
  EXPECT_THROW(AggregateStudy(dir_), Error);  // no study.json
  WriteStudyJson({"q_bias"});
  WriteRun("p00-s000", {1, 2}, 1, -1);
  EXPECT_THROW(AggregateStudy(dir_), Error);
  EXPECT_FALSE(fs::exists(dir_ / "summary.json"));
}

TEST(EvalCurveTest, ReadsEvalCsvAndRefusesMalformedFiles) {
  const fs::path file = fs::temp_directory_path() /
                        ("qpole_eval_curve_test_" + std::to_string(::getpid()) + ".csv");
  WriteFileAtomic(file, "env_steps,episodes,eval_mean,eval_std\n500,10,21.5,3\n1000,14,500,0\n");
  const EvalCurve c = ReadEvalCurve(file);
  EXPECT_EQ(c.env_steps, (std::vector<double>{500, 1000}));
  EXPECT_EQ(c.mean, (std::vector<double>{21.5, 500}));
  EXPECT_DOUBLE_EQ(EvalCurveAuc(c), 260.75);
  EXPECT_TRUE(std::isnan(EvalCurveAuc(EvalCurve{})));
  WriteFileAtomic(file, "env_steps,episodes,eval_mean,eval_std\n500,10,x,3\n");
  const std::string msg = ErrorOf([&] { ReadEvalCurve(file); });
  EXPECT_FALSE(msg.empty()) << "no error";
  EXPECT_NE(msg.find("malformed row '500,10,x,3'"), std::string::npos);
  WriteFileAtomic(file, "steps,mean\n1,2\n");
  EXPECT_THROW(ReadEvalCurve(file), Error);
  fs::remove(file);
}

// eval_auc, the ablation's metric, is derived from eval.csv, so a study or a
// tuning can summarise and rank by it; a summary's own field wins.
TEST(EvalCurveTest, RunSummaryGainsEvalAucFromEvalCsv) {
  const fs::path run = fs::temp_directory_path() /
                       ("qpole_run_summary_test_" + std::to_string(::getpid()));
  fs::create_directories(run);
  WriteFileAtomic(run / "summary.json", "{\"auc\": 3}");
  EXPECT_FALSE(ReadRunSummary(run).contains("eval_auc"));  // no eval.csv
  WriteFileAtomic(run / "eval.csv", "env_steps,episodes,eval_mean,eval_std\n500,10,21.5,3\n1000,14,500,0\n");
  EXPECT_DOUBLE_EQ(ReadRunSummary(run).at("eval_auc").get<double>(), 260.75);
  const RunMetric m = ReadSummaryMetric(ReadRunSummary(run), "eval_auc");
  EXPECT_TRUE(m.present);
  EXPECT_DOUBLE_EQ(m.value, 260.75);
  WriteFileAtomic(run / "summary.json", "{\"eval_auc\": 7}");
  EXPECT_EQ(ReadRunSummary(run).at("eval_auc").get<double>(), 7);
  WriteFileAtomic(run / "summary.json", "{");
  EXPECT_NE(ErrorOf([&] { ReadRunSummary(run); }).find("is not valid JSON"), std::string::npos);
  fs::remove_all(run);
}

TEST(EvalCurveTest, CommonGridIsTheSharedPrefix) {
  // The third run stopped early; the second evaluated at 3100 past the budget.
  EvalCurve a{{1000, 2000, 3000}, {10, 20, 30}};
  EvalCurve b{{1000, 2000, 3100}, {11, 21, 31}};
  EvalCurve c{{1000, 2000, 3000, 4000}, {12, 22, 32, 42}};
  EvalGrid g = CommonEvalGrid({a, b, c});
  EXPECT_EQ(g.grid, (std::vector<double>{1000, 2000}));
  ASSERT_EQ(g.values.size(), 3u);
  EXPECT_EQ(g.values[2], (std::vector<double>{12, 22}));
  g = CommonEvalGrid({a, c});
  EXPECT_EQ(g.grid, (std::vector<double>{1000, 2000, 3000}));
  EXPECT_TRUE(CommonEvalGrid({}).grid.empty());
}

TEST(EvalCurveTest, IqmBandIsThePerStepIqmWithABootstrapInterval) {
  // 8 runs at 2 steps: at step 0 the values 1..8 (IQM of the middle four:
  // 4.5); at step 1 all equal (no spread: a zero-width band).
  std::vector<std::vector<double>> runs;
  for (int r = 1; r <= 8; ++r) runs.push_back({double(r), 7.0});
  runs[0][0] = 1000;  // an outlier the IQM ignores: values 2..8 and 1000
  BootstrapOptions b;
  b.seed = 5;
  const CurveBand band = IqmBand(runs, b);
  ASSERT_EQ(band.mean.size(), 2u);
  EXPECT_DOUBLE_EQ(band.mean[0], InterquartileMean(std::vector<double>{2, 3, 4, 5, 6, 7, 8, 1000}));
  EXPECT_LT(band.lower[0], band.mean[0]);
  EXPECT_GT(band.upper[0], band.mean[0]);
  EXPECT_LT(band.upper[0], 1000.0);
  EXPECT_EQ(band.lower[1], 7.0);
  EXPECT_EQ(band.upper[1], 7.0);
  // Deterministic for a seed.
  const CurveBand again = IqmBand(runs, b);
  EXPECT_EQ(again.lower, band.lower);
  EXPECT_EQ(again.upper, band.upper);
}

}  // namespace
}  // namespace qpole

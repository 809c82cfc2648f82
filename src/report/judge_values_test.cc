// `qpole judge`'s values file: what it loads (points, seed order, censored
// and diverged runs, the cells' forms), every refusal with its message, and
// that the judged verdicts are those of the verdict functions on the same
// samples. tests/judge_test.sh checks that they are the bytes `qpole report`
// gives on a study whose runs carry the same values.
#include "report/judge_values.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "core/error_testing.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();

StudyData Load(const std::string& text) { return StudyDataFromValues(text, "'v.csv'", "v"); }
std::string LoadError(const std::string& text) {
  return ErrorOf([&] { Load(text); });
}

TEST(JudgeValuesTest, PointsInFirstAppearanceOrderRunsInSeedOrder) {
  const StudyData d = Load(
      "seed, point ,ret,episodes_to_195,eval_mean\r\n"
      "3,ppo,30,40,1\r\n"
      "1,dqn,11,inf,2\n"
      "\n"
      "-2,ppo,10,20,3\n"
      "0,dqn,diverged,7,4\n");
  EXPECT_EQ(d.name, "v");
  EXPECT_EQ(d.study.at("metrics"), (nlohmann::ordered_json{"ret", "episodes_to_195", "eval_mean"}));
  EXPECT_EQ(d.study.at("seeds"), 2u);
  EXPECT_EQ(d.runs_finished, 4u);
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(d.points[0].label, "ppo");
  EXPECT_EQ(d.points[1].label, "dqn");
  // Selected as a study's variant.
  SettingValues sel;
  sel["variant"].kind = SettingValue::Kind::kString;
  sel["variant"].string = "dqn";
  EXPECT_EQ(d.FindPoint(sel), std::optional<size_t>(1));
  // Seed order; run k has seed index k.
  EXPECT_EQ(d.points[0].run_ids, (std::vector<std::string>{"p00-s000", "p00-s001"}));
  EXPECT_EQ(d.points[0].summary.at("seeds"), (nlohmann::ordered_json{-2, 3}));
  EXPECT_EQ(PointMetricSample(d.points[0], "ret", SIZE_MAX).values,
            (std::vector<double>{10, 30}));
  EXPECT_EQ(PointMetricSample(d.points[0], "ret", 1).values, (std::vector<double>{10}));
  EXPECT_EQ(PointMetricSample(d.points[0], "episodes_to_195", SIZE_MAX).values,
            (std::vector<double>{20, 40}));
  EXPECT_EQ(PointMetricSample(d.points[0], "eval_mean", SIZE_MAX).values,
            (std::vector<double>{3, 1}));
  // Never reached: +inf; diverged: counted, not a value.
  EXPECT_EQ(PointMetricSample(d.points[1], "episodes_to_195", SIZE_MAX).values,
            (std::vector<double>{7, kInf}));
  const PointMetric diverged = PointMetricSample(d.points[1], "ret", SIZE_MAX);
  EXPECT_EQ(diverged.values, (std::vector<double>{11}));
  EXPECT_EQ(diverged.diverged, 1u);
  // No summary statistics: every interval is bootstrapped by the findings.
  EXPECT_FALSE(d.points[0].summary.contains("metrics"));
}

TEST(JudgeValuesTest, RefusesABadHeaderNamingTheColumns) {
  EXPECT_EQ(LoadError(""), "'v.csv': no header row (the file is empty)");
  EXPECT_EQ(LoadError("run,seed,ret\nppo,0,1\n"),
            "'v.csv': no 'point' column (columns: 'run', 'seed', 'ret'); the header must be "
            "point,seed,<metric>[,<metric>...]");
  EXPECT_EQ(LoadError("point,ret\nppo,1\n"),
            "'v.csv': no 'seed' column (columns: 'point', 'ret'); the header must be "
            "point,seed,<metric>[,<metric>...]");
  EXPECT_EQ(LoadError("point,seed\nppo,0\n"),
            "'v.csv': no metric column (columns: 'point', 'seed'); the header must be "
            "point,seed,<metric>[,<metric>...]");
  EXPECT_EQ(LoadError("point,seed,ret,ret\nppo,0,1,1\n"),
            "'v.csv': the header names column 'ret' twice (columns: 'point', 'seed', 'ret', "
            "'ret')");
  EXPECT_EQ(LoadError("point,seed,,ret\nppo,0,1,1\n"),
            "'v.csv': the header has an empty column name (columns: 'point', 'seed', '', "
            "'ret'); allowed: point,seed,<metric>[,<metric>...]");
  EXPECT_EQ(LoadError("point,seed,ret\n"),
            "'v.csv': no run (no row after the header 'point', 'seed', 'ret')");
  EXPECT_EQ(LoadError("point,seed,eval,eval.std\nppo,0,1,2\n"),
            "'v.csv': column 'eval' overlaps another metric column as a field of a run's "
            "summary.json (as 'eval' and 'eval.std', or 'eval_mean' and 'eval.mean' do; "
            "columns: 'point', 'seed', 'eval', 'eval.std'); rename one");
  EXPECT_NE(LoadError("point,seed,eval_mean,eval.mean\nppo,0,1,2\n"), "");
}

TEST(JudgeValuesTest, RefusesABadRowNamingRowLineColumnAndCell) {
  const std::string h = "point,seed,ret,episodes_to_195\nppo,0,1,1\n\n";
  EXPECT_EQ(LoadError(h + "ppo,1,2\n"),
            "'v.csv': row 2 (line 4) has 3 cell(s); the header has 4 ('point', 'seed', 'ret', "
            "'episodes_to_195')");
  EXPECT_EQ(LoadError(h + ",1,2,3\n"),
            "'v.csv': row 2 (line 4), column 'point': empty; allowed: a point's name");
  for (const char* seed : {"1.5", "x", "", "1e3"}) {
    EXPECT_EQ(LoadError(h + "ppo," + seed + ",2,3\n"),
              std::string("'v.csv': row 2 (line 4), column 'seed': '") + seed +
                  "' is not an integer; allowed: the run's seed, an integer")
        << seed;
  }
  EXPECT_EQ(LoadError(h + "dqn,0,2,3\nppo,0,2,3\n"),
            "'v.csv': row 3 (line 5): point 'ppo' seed 0 is given twice (also row 1 (line 2)); "
            "allowed: one row per run");
  const std::string plain_allowed =
      "; allowed: a finite number, or diverged for a run whose metric is not finite (a rank "
      "claim counts it as the worst run, a ratio or above claim refuses it)";
  EXPECT_EQ(LoadError(h + "ppo,1,nan,3\n"),
            "'v.csv': row 2 (line 4), column 'ret': 'nan' is not finite" + plain_allowed);
  EXPECT_EQ(LoadError(h + "ppo,1,inf,3\n"),
            "'v.csv': row 2 (line 4), column 'ret': 'inf' is not finite" + plain_allowed);
  EXPECT_EQ(LoadError(h + "ppo,1,1e999,3\n"),
            "'v.csv': row 2 (line 4), column 'ret': '1e999' is not a number" + plain_allowed);
  EXPECT_EQ(LoadError(h + "ppo,1,,3\n"),
            "'v.csv': row 2 (line 4), column 'ret': is empty" + plain_allowed);
  EXPECT_EQ(LoadError(h + "ppo,1,12abc,3\n"),
            "'v.csv': row 2 (line 4), column 'ret': '12abc' is not a number" + plain_allowed);
  const std::string censored_allowed =
      "; allowed: a finite number, or inf for a run that never reached the threshold";
  EXPECT_EQ(LoadError(h + "ppo,1,2,-inf\n"),
            "'v.csv': row 2 (line 4), column 'episodes_to_195': '-inf' is not finite" +
                censored_allowed);
  EXPECT_EQ(LoadError(h + "ppo,1,2,diverged\n"),
            "'v.csv': row 2 (line 4): 'diverged' in the censored metric 'episodes_to_195'; "
            "allowed: a number, or inf for a run that never reached the threshold");
  EXPECT_EQ(LoadError(h + "ppo,1,2,3.5\n"),
            "'v.csv': row 2 (line 4), column 'episodes_to_195': '3.5' is not a whole number of "
            "episodes; allowed: an integer, or inf");
}

// Files in a scratch directory, removed at the end.
class JudgeRequestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("qpole_judge_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // Points a (values 100 + k), b (k) and c (50 + k), `seeds` runs each.
  fs::path Values(int seeds, int c_seeds = -1) {
    std::string t = "point,seed,ret\n";
    for (int k = 0; k < seeds; ++k) {
      t += "a," + std::to_string(k) + "," + std::to_string(100 + k) + "\n";
      t += "b," + std::to_string(k) + "," + std::to_string(k) + "\n";
    }
    for (int k = 0; k < (c_seeds < 0 ? seeds : c_seeds); ++k) {
      t += "c," + std::to_string(k) + "," + std::to_string(50 + k) + "\n";
    }
    return Write("runs.csv", t);
  }
  fs::path Claims(const std::string& body) { return Write("claims.toml", body); }
  JudgeRequest Request(const fs::path& values, const fs::path& claims) {
    JudgeRequest r;
    r.values = values;
    r.claims = claims;
    return r;
  }
  std::string RequestError(const JudgeRequest& r) {
    return ErrorOf([&] { JudgeValues(r); });
  }

  static constexpr char kBetter[] =
      "[[claim]]\nid = \"a_beats_b\"\ntext = \"a beats b\"\nmetric = \"ret\"\n"
      "kind = \"better\"\npoint = { variant = \"a\" }\nother = { variant = \"b\" }\n";
  fs::path dir_;
};

TEST_F(JudgeRequestTest, AClaimWithoutStudyIsAboutTheValuesFile) {
  const JudgeOutcome o = JudgeValues(Request(Values(6), Claims(kBetter)));
  ASSERT_EQ(o.claims.size(), 1u);
  EXPECT_EQ(o.claims[0].study, "runs");
  EXPECT_EQ(o.findings[0].verdict, Verdict::kHolds) << o.findings[0].reason;
  EXPECT_EQ(o.findings[0].seeds, 6u);
  EXPECT_EQ(o.findings[0].looks, 0u);  // fixed seeds
  EXPECT_FALSE(o.decided_by_data);
  // `qpole report` still requires it.
  EXPECT_NE(ErrorOf([&] { LoadClaims(dir_ / "claims.toml"); }), "");
  // A given study is kept.
  const JudgeOutcome named = JudgeValues(
      Request(Values(6), Claims(std::string(kBetter) + "study = \"sb3\"\n")));
  EXPECT_EQ(named.claims[0].study, "sb3");
}

TEST_F(JudgeRequestTest, VerdictsAreTheVerdictFunctionsOnTheSameSamples) {
  const JudgeOutcome o = JudgeValues(Request(Values(7), Claims(kBetter)));
  std::vector<double> a, b;
  for (int k = 0; k < 7; ++k) {
    a.push_back(100 + k);
    b.push_back(k);
  }
  JudgeOptions opt;
  opt.bootstrap.seed = kFindingsBootstrapSeed;
  opt.bootstrap.stream_index = ClaimStreamIndex(o.claims[0]) << 16;
  const Finding want = JudgeBetter({"a", a}, {"b", b}, true, opt);
  const Finding& got = o.findings[0];
  EXPECT_EQ(got.verdict, want.verdict);
  EXPECT_EQ(got.reason, want.reason);
  EXPECT_EQ(got.measured, want.measured);
  EXPECT_EQ(got.comparison_lines, want.comparison_lines);
  ASSERT_EQ(got.comparisons.size(), 1u);
  EXPECT_EQ(got.comparisons[0].probability.lower, want.comparisons[0].probability.lower);
  EXPECT_EQ(got.comparisons[0].p_value, want.comparisons[0].p_value);
}

TEST_F(JudgeRequestTest, DecideStopsAtTheFirstDecidedLookOnTheFirstSeeds) {
  // a (100 + k) and b (k) never overlap: some look with the 25 seeds there
  // are (looks at 5, 10 and 20 of the plan 5, 10, 20, 40) decides it.
  JudgeRequest r = Request(Values(25), Claims(kBetter));
  r.decide = true;
  r.seeds = 5;
  r.max_seeds = 40;
  const JudgeOutcome o = JudgeValues(r);
  EXPECT_TRUE(o.decided_by_data);
  EXPECT_EQ(o.plan.seeds, (std::vector<size_t>{5, 10, 20, 40}));
  const Finding& f = o.findings[0];
  EXPECT_EQ(f.verdict, Verdict::kHolds) << f.reason;
  EXPECT_EQ(f.looks, 4u);
  ASSERT_GE(f.look, 1u);
  ASSERT_LE(f.look, 3u);
  EXPECT_EQ(f.seeds, o.plan.seeds[f.look - 1]);
  // Every earlier look, judged alone on its first seeds at its level, is
  // inconclusive, and the deciding one is that look's judgement.
  const Claim& c = o.claims[0];
  const std::vector<std::string> labels = {"a", "b", "c"};
  for (size_t k = 0; k < f.look; ++k) {
    const Finding at =
        JudgeClaim(c, ClaimStreamIndex(c), &o.study, labels, o.plan.seeds[k], o.plan.levels[k], k);
    if (k + 1 < f.look) {
      EXPECT_EQ(at.verdict, Verdict::kInconclusive) << "look " << k + 1 << ": " << at.reason;
    } else {
      EXPECT_EQ(at.verdict, f.verdict);
      EXPECT_EQ(at.reason, f.reason);
      EXPECT_EQ(at.measured, f.measured);
    }
  }
}

TEST_F(JudgeRequestTest, UndecidedWithTooFewValuesStopsAtTheLastLookTheyHave) {
  // c and d take the same values in another order: no look decides; with
  // 12 seeds only the looks at 5 and 10 can be judged, so the verdict is
  // the second look's, inconclusive.
  const std::string claim =
      "[[claim]]\nid = \"c_vs_a\"\ntext = \"c vs a\"\nmetric = \"ret\"\n"
      "kind = \"better\"\npoint = { variant = \"c\" }\nother = { variant = \"d\" }\n";
  std::string t = "point,seed,ret\n";
  for (int k = 0; k < 12; ++k) {
    t += "c," + std::to_string(k) + "," + std::to_string(k % 4) + "\n";
    t += "d," + std::to_string(k) + "," + std::to_string((k + 1) % 4) + "\n";
  }
  JudgeRequest r = Request(Write("runs.csv", t), Claims(claim));
  r.decide = true;
  r.seeds = 5;
  r.max_seeds = 40;
  const Finding f = JudgeValues(r).findings[0];
  EXPECT_EQ(f.verdict, Verdict::kInconclusive) << f.reason;
  EXPECT_EQ(f.look, 2u);
  EXPECT_EQ(f.seeds, 10u);
}

TEST_F(JudgeRequestTest, RefusesClaimsTheValuesCannotAnswer) {
  const fs::path values = Values(6);
  const std::string head = "'" + (dir_ / "claims.toml").string() + "', claim 'x': ";
  auto claim = [&](const std::string& body) {
    return Claims("[[claim]]\nid = \"x\"\ntext = \"t\"\n" + body);
  };
  EXPECT_EQ(RequestError(Request(values, claim("metric = \"auc\"\nkind = \"best\"\n"
                                               "point = { variant = \"a\" }\n"))),
            head + "metric 'auc' is no column of '" + values.string() +
                "' (columns: 'point', 'seed', 'ret')");
  const std::string points =
      " (points: 'a', 'b', 'c'); name a point as { variant = \"NAME\" }, NAME a value of the "
      "point column";
  EXPECT_EQ(RequestError(Request(values, claim("metric = \"ret\"\nkind = \"better\"\n"
                                               "point = { variant = \"a\" }\n"
                                               "other = { variant = \"z\" }\n"))),
            head + "no point of '" + values.string() + "' is { variant = \"z\" }" + points);
  EXPECT_EQ(RequestError(Request(values, claim("metric = \"ret\"\nkind = \"best\"\n"
                                               "point = { variant = \"a\" }\n"
                                               "among = [{ variant = \"b\" }, { algo = 1 }]\n"))),
            head + "no point of '" + values.string() + "' is { algo = 1 }" + points);
  // Too few runs at a compared point; a point no claim compares may have any.
  const fs::path few = Values(6, 4);
  EXPECT_EQ(RequestError(Request(few, Claims(kBetter))), "");
  EXPECT_EQ(RequestError(Request(few, claim("metric = \"ret\"\nkind = \"best\"\n"
                                            "point = { variant = \"a\" }\n"))),
            head + "point 'c' has 4 run(s) in '" + few.string() +
                "'; a verdict needs at least 5 per point");
  JudgeRequest r = Request(Values(8), Claims(kBetter));
  r.decide = true;
  EXPECT_EQ(RequestError(r), "'" + (dir_ / "claims.toml").string() +
                                 "', claim 'a_beats_b': point 'a' has 8 run(s) in '" +
                                 (dir_ / "runs.csv").string() +
                                 "'; --decide's first look needs 10 (--seeds) per point");
}

TEST_F(JudgeRequestTest, RefusesBadOptionsAndFiles) {
  JudgeRequest r = Request(Values(6), Claims(kBetter));
  r.seeds = 5;
  EXPECT_EQ(RequestError(r),
            "--seeds is given without --decide; without it every run is judged at once");
  r.seeds.reset();
  r.max_seeds = 20;
  EXPECT_EQ(RequestError(r),
            "--max-seeds is given without --decide; without it every run is judged at once");
  r.decide = true;
  r.seeds = 3;
  EXPECT_NE(RequestError(r).find("--seeds 3 with --decide"), std::string::npos);
  EXPECT_NE(RequestError(Request(dir_ / "missing.csv", dir_ / "claims.toml")), "");
  EXPECT_NE(RequestError(Request(Values(6), Claims("# no claims\n"))).find("claim"),
            std::string::npos);
}

TEST_F(JudgeRequestTest, OutputsAreDeterministicAndNameTheValues) {
  const JudgeOutcome o = JudgeValues(Request(Values(6), Claims(kBetter)));
  const nlohmann::ordered_json j = JudgeFindingsJson(o);
  EXPECT_EQ(j.at("format"), "qpole-findings/1");
  EXPECT_EQ(j.at("claims").size(), 1u);
  EXPECT_EQ(j.at("claims")[0].at("verdict"), "holds");
  EXPECT_EQ(j.at("claims")[0].at("study"), "runs");
  EXPECT_EQ(j.at("values").at("points").size(), 3u);
  EXPECT_EQ(j.at("rules").get<std::vector<std::string>>(), VerdictRules());
  EXPECT_EQ(j.dump(), JudgeFindingsJson(JudgeValues(Request(Values(6), Claims(kBetter)))).dump());
  const std::string html = JudgeReportHtml(o);
  EXPECT_NE(html.find("a beats b"), std::string::npos);
  EXPECT_NE(html.find("id=\"study-runs\""), std::string::npos);
  WriteJudgeReport(o, dir_ / "out" / "deep");
  EXPECT_TRUE(fs::exists(dir_ / "out" / "deep" / "findings.json"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "deep" / "report.html"));
}

}  // namespace
}  // namespace qpole

// Verdict rules on hand-made samples (a clear winner holds, a clear loser
// does not, overlapping samples are inconclusive), claim selection on a
// hand-made study, the claims file parser, and that the shipped
// configs/claims.toml matches the shipped studies.
#include "verdicts/claims.h"
#include "verdicts/findings.h"
#include "verdicts/sequential.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "core/error.h"
#include "core/error_testing.h"
#include "core/io.h"
#include "core/random.h"
#include "studies/study.h"
#include "studies/study_data.h"

namespace qpole {
namespace {
namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();

// n values start, start + step, ...
std::vector<double> Range(double start, double step, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(start + step * i);
  return v;
}

JudgeOptions Boot() {
  JudgeOptions o;
  o.bootstrap.seed = 7;
  return o;
}

TEST(JudgeBestTest, ClearWinnerHolds) {
  std::vector<PointSample> s = {{"low", Range(0, 1, 10)},
                                {"high", Range(100, 1, 10)},
                                {"mid", Range(50, 1, 10)}};
  Finding f = JudgeBest(s, 1, true, Boot());
  EXPECT_EQ(f.verdict, Verdict::kHolds) << f.reason;
  ASSERT_EQ(f.comparisons.size(), 2u);
  for (const Comparison& c : f.comparisons) {
    EXPECT_DOUBLE_EQ(c.probability.point, 1.0);
    EXPECT_GT(c.probability.lower, 0.5);
  }
  // Every point's line and every comparison's line are shown.
  EXPECT_EQ(f.measured.size(), 3u);
  EXPECT_EQ(f.comparison_lines.size(), 2u);
}

TEST(JudgeTest, TooFewRunsIsInconclusiveWhateverTheIntervals) {
  // Two runs each, perfectly separated: P = 1, but two seeds decide nothing.
  PointSample hi{"hi", {100, 101}}, lo{"lo", {0, 1}};
  Finding f = JudgeBetter(hi, lo, true, Boot());
  EXPECT_EQ(f.comparisons[0].probability.point, 1.0);
  EXPECT_EQ(f.verdict, Verdict::kInconclusive);
  EXPECT_NE(f.reason.find("only 2 run(s)"), std::string::npos) << f.reason;
  EXPECT_EQ(JudgeBest({hi, lo}, 0, true, Boot()).verdict, Verdict::kInconclusive);
  EXPECT_EQ(JudgeAbove({hi}, 0, Boot()).verdict, Verdict::kInconclusive);
  EXPECT_EQ(JudgeRatio(hi, {"lo", {1, 2}}, 1, 1000, Boot()).verdict, Verdict::kInconclusive);
  // Exactly kMinRunsForVerdict is enough for the intervals to decide (at
  // 0.05 the variance floor keeps 5 against 5 inconclusive even perfectly
  // separated; at 0.2 it holds).
  PointSample hi5{"hi", Range(100, 1, kMinRunsForVerdict)};
  PointSample lo5{"lo", Range(0, 1, kMinRunsForVerdict)};
  JudgeOptions loose = Boot();
  loose.alpha = 0.2;
  EXPECT_EQ(JudgeBetter(hi5, lo5, true, loose).verdict, Verdict::kHolds);
}

TEST(JudgeBestTest, ClearLoserDoesNotHold) {
  std::vector<PointSample> s = {{"low", Range(0, 1, 10)}, {"high", Range(100, 1, 10)}};
  Finding f = JudgeBest(s, 0, true, Boot());
  EXPECT_EQ(f.verdict, Verdict::kDoesNotHold) << f.reason;
  EXPECT_NE(f.reason.find("high"), std::string::npos);
}

TEST(JudgeBestTest, OverlappingIsInconclusive) {
  std::vector<PointSample> s = {{"a", Range(1, 1, 10)}, {"b", Range(1.5, 1, 10)}};
  EXPECT_EQ(JudgeBest(s, 0, true, Boot()).verdict, Verdict::kInconclusive);
  EXPECT_EQ(JudgeBest(s, 1, true, Boot()).verdict, Verdict::kInconclusive);
}

TEST(JudgeBestTest, BeatsAllButOneIsInconclusive) {
  // Clearly above "low", indistinguishable from "twin".
  std::vector<PointSample> s = {{"me", Range(100, 1, 10)},
                                {"low", Range(0, 1, 10)},
                                {"twin", Range(100.5, 1, 10)}};
  Finding f = JudgeBest(s, 0, true, Boot());
  EXPECT_EQ(f.verdict, Verdict::kInconclusive) << f.reason;
  EXPECT_NE(f.reason.find("twin"), std::string::npos);
}

TEST(JudgeBestTest, LowerIsBetterFlipsTheOrder) {
  std::vector<PointSample> s = {{"fast", Range(10, 1, 8)}, {"slow", Range(90, 1, 8)}};
  EXPECT_EQ(JudgeBest(s, 0, false, Boot()).verdict, Verdict::kHolds);
  EXPECT_EQ(JudgeBest(s, 1, false, Boot()).verdict, Verdict::kDoesNotHold);
}

TEST(JudgeWorstTest, ClearLoserHoldsAndWinnerDoesNot) {
  std::vector<PointSample> s = {{"low", Range(0, 1, 10)},
                                {"high", Range(100, 1, 10)},
                                {"mid", Range(50, 1, 10)}};
  EXPECT_EQ(JudgeWorst(s, 0, true, Boot()).verdict, Verdict::kHolds);
  EXPECT_EQ(JudgeWorst(s, 1, true, Boot()).verdict, Verdict::kDoesNotHold);
  std::vector<PointSample> t = {{"a", Range(1, 1, 10)}, {"b", Range(1.5, 1, 10)}};
  EXPECT_EQ(JudgeWorst(t, 0, true, Boot()).verdict, Verdict::kInconclusive);
}

TEST(JudgeBetterTest, ThreeOutcomes) {
  PointSample hi{"hi", Range(100, 1, 10)}, lo{"lo", Range(0, 1, 10)};
  PointSample a{"a", Range(1, 1, 10)}, b{"b", Range(1.5, 1, 10)};
  EXPECT_EQ(JudgeBetter(hi, lo, true, Boot()).verdict, Verdict::kHolds);
  EXPECT_EQ(JudgeBetter(lo, hi, true, Boot()).verdict, Verdict::kDoesNotHold);
  EXPECT_EQ(JudgeBetter(a, b, true, Boot()).verdict, Verdict::kInconclusive);
  EXPECT_EQ(JudgeBetter(lo, hi, false, Boot()).verdict, Verdict::kHolds);
}

TEST(JudgeBetterTest, CensoredRunsCountAsSlowest) {
  // Episodes to a threshold, lower is better; +inf = never reached.
  PointSample reached{"reached", Range(100, 10, 10)};
  PointSample never{"never", std::vector<double>(10, kInf)};
  Finding f = JudgeBetter(reached, never, false, Boot());
  EXPECT_EQ(f.verdict, Verdict::kHolds) << f.reason;
  EXPECT_NE(f.measured[1].find("0/10 runs reached"), std::string::npos) << f.measured[1];
  // Half reached, half not, against all reached late: not decided.
  std::vector<double> half = Range(10, 1, 5);
  half.insert(half.end(), 5, kInf);
  EXPECT_EQ(JudgeBetter({"half", half}, {"late", Range(500, 1, 10)}, false, Boot()).verdict,
            Verdict::kInconclusive);
}

TEST(JudgeRatioTest, ThreeOutcomes) {
  PointSample base{"two", Range(100, 1, 10)};
  // Twice the base (small noise): the interval sits around 2.
  Finding f = JudgeRatio({"three", Range(200, 2, 10)}, base, 1.5, 2.5, Boot());
  EXPECT_EQ(f.verdict, Verdict::kHolds) << f.reason;
  EXPECT_NEAR(f.ratio.point, 2.0, 0.05);
  EXPECT_LT(f.ratio.lower, f.ratio.point);
  EXPECT_GT(f.ratio.upper, f.ratio.point);
  // The same as the base: ratio 1, far from [1.5, 2.5] and inside the
  // equivalence band [1/1.1, 1.1].
  EXPECT_EQ(JudgeRatio({"same", Range(100, 1, 10)}, base, 1.5, 2.5, Boot()).verdict,
            Verdict::kNoDifference);
  // 1.3 times the base: outside the claimed range and outside the band.
  EXPECT_EQ(JudgeRatio({"more", Range(135, 1.3, 10)}, base, 1.5, 2.5, Boot()).verdict,
            Verdict::kDoesNotHold);
  // Very noisy numerator: the interval meets [1.5, 2.5] and contains 1.
  std::vector<double> noisy = {10, 400, 20, 350, 30, 300, 15, 380, 25, 60};
  Finding g = JudgeRatio({"noisy", noisy}, base, 1.5, 2.5, Boot());
  EXPECT_EQ(g.verdict, Verdict::kInconclusive) << g.reason;
  EXPECT_LT(g.ratio.lower, 1.0);
  EXPECT_GT(g.ratio.upper, 1.5);
}

// A ratio holds only when its interval lies inside the claimed range: here it
// excludes 1 and meets [1.5, 2.5] but reaches beyond 2.5.
TEST(JudgeRatioTest, IntervalReachingOutsideTheRangeIsInconclusive) {
  PointSample base{"two", Range(100, 1, 10)};
  std::vector<double> v = {210, 310, 230, 290, 250, 270, 220, 300, 240, 280};
  Finding f = JudgeRatio({"x", v}, base, 1.5, 2.5, Boot());
  EXPECT_GT(f.ratio.lower, 1.0);
  EXPECT_LT(f.ratio.lower, 2.5);
  EXPECT_GT(f.ratio.upper, 2.5);
  EXPECT_EQ(f.verdict, Verdict::kInconclusive) << f.reason;
}

// A best claim's k - 1 comparisons are corrected with Holm: the levels are
// 0.05 / 4, 0.05 / 3, 0.05 / 2, 0.05 in rank order, and there are samples
// whose every pairwise comparison is significant on its own (JudgeBetter
// holds against each) while the best claim, corrected, is not decided.
TEST(JudgeBestTest, HolmCorrectsTheFamilyOfComparisons) {
  std::vector<PointSample> s = {{"a", Range(0, 1, 10)}};
  for (int k = 0; k < 4; ++k) s.push_back({"o" + std::to_string(k), Range(0, 1, 10)});
  bool found = false;
  for (double shift = 1.0; shift <= 8.0 && !found; shift += 0.25) {
    s[0].values = Range(shift, 1, 10);
    bool each_holds = true;
    for (size_t j = 1; j < s.size(); ++j) {
      each_holds = each_holds && JudgeBetter(s[0], s[j], true, Boot()).verdict == Verdict::kHolds;
    }
    const Finding f = JudgeBest(s, 0, true, Boot());
    std::vector<double> levels;
    for (const Comparison& c : f.comparisons) levels.push_back(1.0 - c.confidence);
    std::sort(levels.begin(), levels.end());
    ASSERT_EQ(levels.size(), 4u);
    EXPECT_NEAR(levels[0], 0.05 / 4, 1e-12);
    EXPECT_NEAR(levels[1], 0.05 / 3, 1e-12);
    EXPECT_NEAR(levels[2], 0.05 / 2, 1e-12);
    EXPECT_NEAR(levels[3], 0.05, 1e-12);
    if (each_holds && f.verdict == Verdict::kInconclusive) found = true;
  }
  EXPECT_TRUE(found) << "no shift where uncorrected tests all pass but Holm does not";
}

TEST(JudgeAboveTest, ThreeOutcomes) {
  EXPECT_EQ(JudgeAbove({{"pos", Range(4, 0.2, 10)}}, 0.0, Boot()).verdict, Verdict::kHolds);
  EXPECT_EQ(JudgeAbove({{"neg", Range(-6, 0.2, 10)}}, 0.0, Boot()).verdict,
            Verdict::kDoesNotHold);
  EXPECT_EQ(JudgeAbove({{"mixed", Range(-4.5, 1, 10)}}, 0.0, Boot()).verdict,
            Verdict::kInconclusive);
  // Several points: one below decides "does not hold".
  EXPECT_EQ(JudgeAbove({{"pos", Range(4, 0.2, 10)}, {"neg", Range(-6, 0.2, 10)}}, 0.0, Boot())
                .verdict,
            Verdict::kDoesNotHold);
}

// An above claim at k > 1 points is one family, corrected with Holm like
// best's: there are thresholds that every point's 95% interval clears on its
// own (JudgeAbove of each point alone holds) while the claim at all three,
// corrected, is not decided. Clear cases stay decided.
TEST(JudgeAboveTest, HolmCorrectsTheFamilyOfPoints) {
  const std::vector<PointSample> s = {
      {"a", Range(0, 1, 10)}, {"b", Range(0.1, 1, 10)}, {"c", Range(0.2, 1, 10)}};
  bool found = false;
  for (double threshold = 0.0; threshold <= 4.0 && !found; threshold += 0.05) {
    bool each_holds = true;
    for (const PointSample& p : s) {
      each_holds = each_holds && JudgeAbove({p}, threshold, Boot()).verdict == Verdict::kHolds;
    }
    const Finding f = JudgeAbove(s, threshold, Boot());
    ASSERT_EQ(f.comparison_lines.size(), 3u);
    std::string lines;
    for (const std::string& l : f.comparison_lines) lines += l + "\n";
    EXPECT_NE(lines.find("98.3% interval: Holm step 1 of 3"), std::string::npos) << lines;
    EXPECT_NE(lines.find("97.5% interval: Holm step 2 of 3"), std::string::npos) << lines;
    EXPECT_NE(lines.find("95.0% interval: Holm step 3 of 3"), std::string::npos) << lines;
    if (each_holds && f.verdict == Verdict::kInconclusive) {
      found = true;
      EXPECT_NE(f.reason.find("Holm-adjusted across the 3 points"), std::string::npos) << f.reason;
    }
  }
  EXPECT_TRUE(found) << "no threshold where uncorrected tests all pass but Holm does not";
  EXPECT_EQ(JudgeAbove(s, -10.0, Boot()).verdict, Verdict::kHolds);
  EXPECT_EQ(JudgeAbove(s, 20.0, Boot()).verdict, Verdict::kDoesNotHold);
  // The rules findings prints say so.
  bool stated = false;
  for (const std::string& rule : VerdictRules()) {
    stated = stated || (rule.rfind("above:", 0) == 0 && rule.find("Holm-Bonferroni") != std::string::npos);
  }
  EXPECT_TRUE(stated);
}

// What an above claim shows as measured is the interval of the mean that
// its verdict judged, at that verdict's level (Holm's step, or a look's share
// of alpha), labelled with the level: not the 95% one.
TEST(JudgeAboveTest, MeasuredLinesShowTheJudgedIntervalAndItsLevel) {
  const std::vector<PointSample> s = {
      {"a", Range(0, 1, 10)}, {"b", Range(0.1, 1, 10)}, {"c", Range(0.2, 1, 10)}};
  const Finding f = JudgeAbove(s, 1.0, Boot());
  ASSERT_EQ(f.measured.size(), 3u);
  ASSERT_EQ(f.comparison_lines.size(), 3u);
  std::string lines;
  for (size_t i = 0; i < 3; ++i) {
    // "a: mean 4.50 [l, u] vs 1.00 (level)" and "a: mean 4.50 [l, u] (level), n = 10".
    const std::string& cmp = f.comparison_lines[i];
    const std::string interval = cmp.substr(0, cmp.find(" vs "));
    const std::string level = cmp.substr(cmp.find(" ("));
    EXPECT_EQ(f.measured[i], interval + level + ", n = 10");
    lines += f.measured[i] + "\n";
  }
  EXPECT_NE(lines.find("(98.3% interval: Holm step 1 of 3), n = 10"), std::string::npos) << lines;
  EXPECT_NE(lines.find("(95.0% interval: Holm step 3 of 3), n = 10"), std::string::npos) << lines;
  // One point at a sequential look's level.
  JudgeOptions look = Boot();
  look.alpha = 0.0124;
  const Finding one = JudgeAbove({s[0]}, 1.0, look);
  ASSERT_EQ(one.measured.size(), 1u);
  EXPECT_NE(one.measured[0].find("(98.8% interval), n = 10"), std::string::npos)
      << one.measured[0];
  // The interval is wider than the 95% one of the same sample.
  const Finding at95 = JudgeAbove({s[0]}, 1.0, Boot());
  EXPECT_NE(at95.measured[0], one.measured[0]);
  // A point without spread has no interval to show: its summary line stays.
  const Finding flat = JudgeAbove({{"flat", std::vector<double>(10, 3.0)}}, 1.0, Boot());
  EXPECT_EQ(flat.measured[0].find("flat: mean 3.00 [3.00, 3.00], n = 10"), 0u)
      << flat.measured[0];
}

TEST(JudgeTest, SameInputsSameIntervals) {
  PointSample a{"a", Range(1, 1, 10)}, b{"b", Range(1.5, 1, 10)};
  Finding f1 = JudgeBetter(a, b, true, Boot()), f2 = JudgeBetter(a, b, true, Boot());
  EXPECT_EQ(f1.measured, f2.measured);
  EXPECT_EQ(f1.comparisons[0].probability.lower, f2.comparisons[0].probability.lower);
}

// A study with points alpha = 0.1, 0.5, 1.0 and hand-made run summaries.
StudyData HandMadeStudy() {
  StudyData d;
  d.name = "hand";
  const double alphas[] = {0.1, 0.5, 1.0};
  const double centre[] = {100, 300, 20};
  for (size_t p = 0; p < 3; ++p) {
    PointData pt;
    pt.id = "p0" + std::to_string(p);
    pt.index = p;
    pt.label = "tabular.alpha=" + std::to_string(alphas[p]);
    pt.config = ParseConfigValues("[tabular]\nalpha = " + std::to_string(alphas[p]) +
                                  "\nbins = [20, 50]\n[dqn]\ndouble_q = \"none\"\n");
    for (int s = 0; s < 8; ++s) {
      nlohmann::ordered_json j;
      j["final_avg_return"] = centre[p] + s;
      j["auc"] = centre[p] / 2 + s;
      j["avg_195"] = {{"reached", p == 1}, {"episode", p == 1 ? 50 + s : 0}, {"env_steps", 0}};
      pt.run_summaries.push_back(j);
      pt.run_ids.push_back(pt.id + "-s00" + std::to_string(s));
    }
    d.points.push_back(pt);
  }
  return d;
}

Claim MakeClaim(ClaimKind kind, const std::string& metric, double alpha) {
  Claim c;
  c.id = "c";
  c.text = "text";
  c.study = "hand";
  c.metric = metric;
  c.kind = kind;
  c.point = ParseConfigValues("tabular.alpha = " + std::to_string(alpha));
  return c;
}

const std::vector<std::string> kLabels = {"α = 0.1", "α = 0.5", "α = 1"};

TEST(JudgeClaimTest, SelectsPointsByConfigValue) {
  const StudyData d = HandMadeStudy();
  EXPECT_EQ(JudgeClaim(MakeClaim(ClaimKind::kBest, "final_avg_return", 0.5), 0, &d, kLabels)
                .verdict,
            Verdict::kHolds);
  EXPECT_EQ(JudgeClaim(MakeClaim(ClaimKind::kBest, "final_avg_return", 0.1), 0, &d, kLabels)
                .verdict,
            Verdict::kDoesNotHold);
  EXPECT_EQ(JudgeClaim(MakeClaim(ClaimKind::kWorst, "final_avg_return", 1.0), 0, &d, kLabels)
                .verdict,
            Verdict::kHolds);
  // An integer in the claim selects a float config value.
  Claim one = MakeClaim(ClaimKind::kWorst, "auc", 1.0);
  one.point = ParseConfigValues("tabular.alpha = 1");
  EXPECT_EQ(JudgeClaim(one, 0, &d, kLabels).verdict, Verdict::kHolds);
  // Censored: only alpha = 0.5 reaches 195; lower is better.
  Claim fast = MakeClaim(ClaimKind::kBest, "episodes_to_195", 0.5);
  fast.higher_is_better = false;
  Finding f = JudgeClaim(fast, 0, &d, kLabels);
  EXPECT_EQ(f.verdict, Verdict::kHolds) << f.reason;
  // The labels given are the ones shown.
  EXPECT_NE(f.measured[1].find("α = 0.5"), std::string::npos);
}

TEST(JudgeClaimTest, RatioAndAboveAndBetter) {
  const StudyData d = HandMadeStudy();
  Claim r = MakeClaim(ClaimKind::kRatio, "final_avg_return", 0.5);
  r.other = ParseConfigValues("tabular.alpha = 0.1");
  r.ratio = 3.0;
  r.ratio_low = 2.5;
  r.ratio_high = 3.5;
  EXPECT_EQ(JudgeClaim(r, 0, &d, kLabels).verdict, Verdict::kHolds);
  Claim b = MakeClaim(ClaimKind::kBetter, "auc", 0.1);
  b.other = ParseConfigValues("tabular.alpha = 0.5");
  EXPECT_EQ(JudgeClaim(b, 0, &d, kLabels).verdict, Verdict::kDoesNotHold);
  Claim a = MakeClaim(ClaimKind::kAbove, "final_avg_return", 0.1);
  a.point.clear();  // every point
  a.threshold = 50;
  EXPECT_EQ(JudgeClaim(a, 0, &d, kLabels).verdict, Verdict::kDoesNotHold);  // alpha = 1: 20
  a.threshold = 10;
  EXPECT_EQ(JudgeClaim(a, 0, &d, kLabels).verdict, Verdict::kHolds);
}

TEST(JudgeClaimTest, NotMeasured) {
  const StudyData d = HandMadeStudy();
  Claim c = MakeClaim(ClaimKind::kBest, "final_avg_return", 0.3);
  Finding f = JudgeClaim(c, 0, &d, kLabels);
  EXPECT_EQ(f.verdict, Verdict::kNotMeasured);
  EXPECT_NE(f.reason.find("tabular.alpha = 0.3"), std::string::npos) << f.reason;
  EXPECT_EQ(JudgeClaim(MakeClaim(ClaimKind::kBest, "q_bias", 0.5), 0, &d, kLabels).verdict,
            Verdict::kNotMeasured);
  Finding missing = JudgeClaim(c, 0, nullptr, {});
  EXPECT_EQ(missing.verdict, Verdict::kNotMeasured);
  EXPECT_NE(missing.reason.find("not run"), std::string::npos);
  // A ratio needs positive values in both points (its interval is of the
  // log of the ratio of means): one negative run makes it not measured.
  StudyData negative = HandMadeStudy();
  negative.points[0].run_summaries[3]["final_avg_return"] = -5.0;
  Claim ratio = MakeClaim(ClaimKind::kRatio, "final_avg_return", 0.1);
  ratio.other = ParseConfigValues("tabular.alpha = 0.5");
  ratio.ratio_low = 0.1;
  ratio.ratio_high = 0.5;
  const Finding r = JudgeClaim(ratio, 0, &negative, kLabels);
  EXPECT_EQ(r.verdict, Verdict::kNotMeasured);
  EXPECT_NE(r.reason.find("positive values in every run of both points"), std::string::npos)
      << r.reason;
  // A selector that matches several points is not a point.
  Claim several = c;
  several.point = ParseConfigValues("dqn.double_q = \"none\"");
  EXPECT_EQ(JudgeClaim(several, 0, &d, kLabels).verdict, Verdict::kNotMeasured);
}

fs::path WriteTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p;
}

TEST(LoadClaimsTest, ParsesEveryField) {
  const fs::path f = WriteTemp("claims_ok.toml", R"(
[[claim]]
id = "x"
text = "3 layers double 2"
figure = "7"
source = "the seed report"
study = "s"
metric = "final_avg_return"
kind = "ratio"
point = { "dqn.hidden" = [24, 24, 24] }
other = { dqn.hidden = [24, 24] }
ratio = 2.0
ratio_low = 1.5
ratio_high = 2.5
note = "n"

[[claim]]
id = "y"
text = "fast"
study = "s"
metric = "episodes_to_195"
kind = "best"
point = { "tabular.alpha" = 0.5 }
)");
  std::vector<Claim> c = LoadClaims(f);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].kind, ClaimKind::kRatio);
  EXPECT_EQ(c[0].point.at("dqn.hidden").ToString(), "[24, 24, 24]");
  EXPECT_EQ(c[0].other.at("dqn.hidden").ToString(), "[24, 24]");  // dotted key
  EXPECT_EQ(c[0].ratio_low, 1.5);
  EXPECT_TRUE(c[0].higher_is_better);
  EXPECT_FALSE(c[1].higher_is_better);  // censored default
  EXPECT_EQ(c[1].figure, "");
  EXPECT_EQ(c[0].source, "the seed report");
  EXPECT_EQ(c[1].source, "");
}

// A point's config (study.json) is read by the same TOML reader: flattened
// to dotted keys, and a damaged one names where it came from and the line.
TEST(ParseConfigValuesTest, FlattensAndNamesTheOriginOfInvalidToml) {
  const SettingValues v = ParseConfigValues("[dqn]\nhidden = [24, 24]\n[env]\ngravity = 9.8\n");
  EXPECT_EQ(v.at("dqn.hidden").ToString(), "[24, 24]");
  EXPECT_EQ(v.at("env.gravity").ToString(), "9.8");
  const std::string msg = ErrorOf(
      [] { ParseConfigValues("[dqn]\nhidden = = 3\n", "s/study.json (point p01 config)"); });
  EXPECT_FALSE(msg.empty()) << "invalid TOML was accepted";
  EXPECT_EQ(msg.rfind("s/study.json (point p01 config):2:", 0), 0u) << msg;
  EXPECT_NE(msg.find("invalid TOML"), std::string::npos) << msg;
}

TEST(LoadClaimsTest, BadInputIsAnErrorNamingFileLineAndKey) {
  // `needle` with "@" standing for the file's path.
  auto expect_error = [](const std::string& body, std::string needle) {
    const fs::path f = WriteTemp("claims_bad.toml", body);
    for (size_t at; (at = needle.find('@')) != std::string::npos;) {
      needle.replace(at, 1, f.string());
    }
    const std::string msg = ErrorOf([&] { LoadClaims(f); });
    EXPECT_FALSE(msg.empty()) << "no error for: " << body;
    EXPECT_NE(msg.find(needle), std::string::npos) << msg;
  };
  const std::string head = "[[claim]]\nid = \"a\"\ntext = \"t\"\nstudy = \"s\"\nmetric = \"auc\"\n";
  // Unknown key.
  expect_error(head + "kind = \"best\"\npoint = { x = 1 }\ncolour = 1\n",
               "@:8: key 'claim[1].colour': unknown key; allowed: id, text, figure");
  expect_error(head + "kind = \"best\"\nponit = { x = 1 }\n",
               "@:7: key 'claim[1].ponit': unknown key (did you mean 'claim[1].point'?)");
  expect_error("[claims]\nx = 1\n", "@:1: key 'claims': unknown key (did you mean 'claim'?)");
  // Bad value.
  expect_error(head + "kind = \"greatest\"\npoint = { x = 1 }\n",
               "@:6: key 'claim[1].kind': \"greatest\" is not allowed; allowed: one of \"best\", "
               "\"worst\", \"better\", \"ratio\", \"above\"");
  expect_error(head + "kind = \"best\"\npoint = { x = 1 }\nbetter = \"more\"\n",
               "@:8: key 'claim[1].better': \"more\" is not allowed; allowed: one of \"higher\", "
               "\"lower\"");
  expect_error(head + "kind = \"ratio\"\npoint = { x = 1 }\nother = { x = 2 }\nratio_low = 3\n",
               "@:9: key 'claim[1].ratio_low': ratio_low, ratio, ratio_high = 3.0, 2.0, 2.0; "
               "allowed: 0 < ratio_low <= ratio <= ratio_high");
  expect_error(head + "kind = \"above\"\nthreshold = 1\n" + head + "kind = \"above\"\n",
               "@:9: key 'claim[2].id': \"a\" is the id of an earlier claim");
  expect_error(head + "kind = \"best\"\npoint = {}\n",
               "@:7: key 'claim[1].point': the table is empty");
  // Wrong type.
  expect_error(head + "kind = \"above\"\nthreshold = \"high\"\n",
               "@:7: key 'claim[1].threshold': string \"high\" is not a number; allowed: a "
               "finite number");
  expect_error(head + "kind = \"above\"\nthreshold = nan\n",
               "@:7: key 'claim[1].threshold': nan is not finite");
  expect_error(head + "kind = \"best\"\npoint = 3\n",
               "@:7: key 'claim[1].point': integer 3 is not a table");
  expect_error(head + "kind = \"best\"\npoint = { x = 1 }\namong = [{ x = 2 }]\n",
               "@:8: key 'claim[1].among': the array has 1 table; allowed: an array of at least 2 "
               "tables");
  expect_error("claim = 3\n", "@:1: key 'claim': integer 3 is not an array of tables");
  // Missing key: the line of its [[claim]].
  expect_error(head + "kind = \"better\"\npoint = { x = 1 }\n",
               "@:1: key 'claim[1].other': missing (kind \"better\" needs it)");
  expect_error(head + "kind = \"best\"\n", "@:1: key 'claim[1].point': missing");
  expect_error(head + "kind = \"best\"\npoint = { x = 1 }\n\n[[claim]]\ntext = \"t\"\n",
               "@:9: key 'claim[2].id': missing (required); allowed: a string");
  expect_error("", "@:1: key 'claim': missing; allowed: an array of at least 1 tables");
  expect_error("[[claim]\n", "@:1:");
  expect_error("[[claim]\n", "invalid TOML");
}

// Samples shaped like returns with a known probability of improvement: 500
// with probability `solved`, else 500 u^2 (verdicts/verdict_simulation.h).
std::vector<double> Returns(uint64_t seed, double solved, size_t n) {
  Pcg64 rng = MakeStream(seed, Stream::kAgent, 0);
  std::vector<double> v;
  for (size_t i = 0; i < n; ++i) {
    const bool tie = rng.NextDouble() < solved;
    const double u = rng.NextDouble();
    v.push_back(tie ? 500.0 : 500.0 * u * u);
  }
  return v;
}

TEST(JudgeBetterTest, PValueIsBrunnerMunzels) {
  // A clear win at 10 seeds: P = 1, and the floored variance (two pseudo-
  // placements per point) leaves a p-value of P = 1/2 above 0 but below the
  // first look's level.
  Finding f = JudgeBetter({"hi", Range(100, 1, 10)}, {"lo", Range(0, 1, 10)}, true, Boot());
  EXPECT_EQ(f.verdict, Verdict::kHolds);
  EXPECT_GT(f.comparisons[0].p_value, 0.0);
  EXPECT_LT(f.comparisons[0].p_value, 0.0026);
  // Overlapping: a p-value well away from 0 and below 1.
  Finding g = JudgeBetter({"a", Range(1, 1, 10)}, {"b", Range(1.5, 1, 10)}, true, Boot());
  EXPECT_GT(g.comparisons[0].p_value, 0.2);
  EXPECT_LE(g.comparisons[0].p_value, 1.0);
}

TEST(JudgeBetterTest, EquivalentSamplesShowNoMeaningfulDifference) {
  // Two large samples from one distribution: P about 1/2 with a narrow
  // interval, inside 1/2 +- 0.06.
  PointSample a{"a", Returns(1, 0.3, 600)}, b{"b", Returns(2, 0.3, 600)};
  Finding f = JudgeBetter(a, b, true, Boot());
  EXPECT_EQ(f.verdict, Verdict::kNoDifference) << f.reason;
  EXPECT_TRUE(f.comparisons[0].equivalent);
  EXPECT_NEAR(f.comparisons[0].equivalence_confidence, 0.9, 1e-12);
  EXPECT_NE(f.margin.find("Vargha and Delaney"), std::string::npos);
  // The same samples at 10 runs each are too few to show it.
  PointSample a10{"a", Returns(1, 0.3, 10)}, b10{"b", Returns(2, 0.3, 10)};
  Finding g = JudgeBetter(a10, b10, true, Boot());
  EXPECT_EQ(g.verdict, Verdict::kInconclusive) << g.reason;
  ASSERT_TRUE(g.seeds_needed.has_value());
  EXPECT_GT(*g.seeds_needed, 10.0);
  // A tighter margin than the data can show: inconclusive again.
  JudgeOptions tight = Boot();
  tight.margin = 0.005;
  EXPECT_EQ(JudgeBetter(a, b, true, tight).verdict, Verdict::kInconclusive);
  // A real effect (A = 0.65) is not equivalent: it holds.
  PointSample c{"c", Returns(3, 0.6, 600)};
  EXPECT_EQ(JudgeBetter(c, b, true, Boot()).verdict, Verdict::kHolds);
}

TEST(JudgeBestTest, EquivalentToAnotherPointIsNoMeaningfulDifference) {
  // The named point is like the second (A = 1/2) and both beat the third: it
  // is not the best, and not worse either.
  std::vector<PointSample> s = {{"x", Returns(1, 0.5, 700)},
                                {"y", Returns(2, 0.5, 700)},
                                {"z", Range(0, 0.1, 700)}};
  Finding f = JudgeBest(s, 0, true, Boot());
  EXPECT_EQ(f.verdict, Verdict::kNoDifference) << f.reason;
  EXPECT_NE(f.reason.find("equivalent to y"), std::string::npos) << f.reason;
  EXPECT_TRUE(f.comparisons[0].equivalent);
  EXPECT_FALSE(f.comparisons[1].equivalent);
  // Some point significantly better wins over equivalence with another.
  std::vector<PointSample> t = {{"x", Returns(1, 0.5, 700)},
                                {"y", Returns(2, 0.5, 700)},
                                {"w", Range(600, 0.1, 700)}};
  EXPECT_EQ(JudgeBest(t, 0, true, Boot()).verdict, Verdict::kDoesNotHold);
}

TEST(JudgeRatioTest, RatioNearOneIsNoMeaningfulDifference) {
  PointSample a{"a", Returns(1, 0.3, 800)}, b{"b", Returns(2, 0.3, 800)};
  for (double& v : a.values) v += 100;  // means about 240: a 10% band is +-24
  for (double& v : b.values) v += 100;
  Finding f = JudgeRatio(a, b, 1.5, 2.5, Boot());
  EXPECT_EQ(f.verdict, Verdict::kNoDifference) << f.reason;
  // A claimed range that includes 1 has no such reading.
  EXPECT_NE(JudgeRatio(a, b, 0.8, 1.25, Boot()).verdict, Verdict::kNoDifference);
}

TEST(JudgeAboveTest, MeanAtTheThresholdIsNoMeaningfulDifference) {
  // 400 values with mean 0 and sd about 1: |d| < 0.2 is shown.
  std::vector<double> v;
  for (int i = 0; i < 400; ++i) v.push_back((i % 2 ? 1.0 : -1.0) * (0.5 + (i % 7) * 0.1));
  Finding f = JudgeAbove({{"flat", v}}, 0.0, Boot());
  EXPECT_EQ(f.verdict, Verdict::kNoDifference) << f.reason;
  // With a margin in units too tight for the data: inconclusive.
  JudgeOptions o = Boot();
  o.margin = 0.001;
  EXPECT_EQ(JudgeAbove({{"flat", v}}, 0.0, o).verdict, Verdict::kInconclusive);
  // Clearly above stays "holds".
  EXPECT_EQ(JudgeAbove({{"pos", Range(4, 0.2, 10)}}, 0.0, Boot()).verdict, Verdict::kHolds);
}

TEST(JudgeClaimTest, DivergedRunsCountAsTheWorstAndAreCounted) {
  StudyData d = HandMadeStudy();
  // Two runs of alpha = 0.5, the best point, diverged: null metrics.
  d.points[1].run_summaries[0]["final_avg_return"] = nullptr;
  d.points[1].run_summaries[1]["final_avg_return"] = nullptr;
  Claim best = MakeClaim(ClaimKind::kBest, "final_avg_return", 0.5);
  Finding f = JudgeClaim(best, 0, &d, kLabels);
  EXPECT_NE(f.measured[1].find("2 diverged"), std::string::npos) << f.measured[1];
  // Counted as the worst, 2 of its 8 runs now lose to every run of alpha = 0.1.
  EXPECT_LT(f.comparisons[0].probability.point, 1.0);
  EXPECT_NEAR(f.comparisons[0].probability.point, 0.75, 1e-12);
  // A mean-based claim cannot use them.
  Claim above = MakeClaim(ClaimKind::kAbove, "final_avg_return", 0.5);
  above.threshold = 10;
  Finding g = JudgeClaim(above, 0, &d, kLabels);
  EXPECT_EQ(g.verdict, Verdict::kNotMeasured);
  EXPECT_NE(g.reason.find("2 run(s) of α = 0.5 diverged"), std::string::npos) << g.reason;
}

TEST(JudgeClaimTest, SeedLimitUsesOnlyTheFirstSeeds) {
  const StudyData d = HandMadeStudy();
  Claim c = MakeClaim(ClaimKind::kBest, "final_avg_return", 0.5);
  EXPECT_EQ(JudgeClaim(c, 0, &d, kLabels, 5).seeds, 5u);
  EXPECT_EQ(JudgeClaim(c, 0, &d, kLabels).seeds, 8u);
  // Fewer than kMinRunsForVerdict: inconclusive.
  EXPECT_EQ(JudgeClaim(c, 0, &d, kLabels, 4).verdict, Verdict::kInconclusive);
}

TEST(LookPlanTest, DoublingLooksSpendAlphaByThePocockTypeFunction) {
  const LookPlan plan = DoublingLookPlan(10, 320);
  EXPECT_EQ(plan.seeds, (std::vector<size_t>{10, 20, 40, 80, 160, 320}));
  double sum = 0;
  for (size_t k = 0; k < plan.levels.size(); ++k) {
    EXPECT_GT(plan.levels[k], 0.0);
    sum += plan.levels[k];
    // Cumulative spending: alpha ln(1 + (e - 1) t).
    const double t = static_cast<double>(plan.seeds[k]) / 320.0;
    EXPECT_NEAR(sum, 0.05 * std::log(1 + (std::exp(1.0) - 1) * t), 1e-15);
  }
  EXPECT_NEAR(sum, 0.05, 1e-15);
  // A cap that is not a doubling of the first look is the last look.
  EXPECT_EQ(DoublingLookPlan(10, 50).seeds, (std::vector<size_t>{10, 20, 40, 50}));
  EXPECT_EQ(FixedSeedPlan(10).levels, (std::vector<double>{0.05}));
}

TEST(JudgeSequentialTest, StopsAtTheFirstDecidedLookAndKeepsIt) {
  const LookPlan plan = DoublingLookPlan(10, 80);
  // A clear effect decides at the first look.
  std::vector<double> hi = Range(100, 1, 80), lo = Range(0, 1, 80);
  std::vector<size_t> judged;
  auto judge = [&](const std::vector<double>& x, const std::vector<double>& y) {
    return [&, x, y](size_t k) {
      judged.push_back(k);
      const size_t n = plan.seeds[k];
      JudgeOptions o = Boot();
      o.alpha = plan.levels[k];
      o.bootstrap.stream_index = k << 10;
      return JudgeBetter({"x", {x.begin(), x.begin() + n}}, {"y", {y.begin(), y.begin() + n}},
                         true, o);
    };
  };
  Finding f = JudgeSequential(plan, plan.seeds.size(), judge(hi, lo));
  EXPECT_EQ(f.verdict, Verdict::kHolds);
  EXPECT_EQ(f.look, 1u);
  EXPECT_EQ(f.looks, 4u);
  EXPECT_EQ(f.seeds, 10u);
  EXPECT_EQ(judged, (std::vector<size_t>{0}));
  // A moderate effect (A about 0.74) needs more looks; each look judges only
  // its first seeds, and the verdict says which look decided.
  judged.clear();
  Finding g = JudgeSequential(plan, plan.seeds.size(),
                              judge(Returns(5, 0.75, 80), Returns(6, 0.27, 80)));
  EXPECT_EQ(g.verdict, Verdict::kHolds) << g.reason;
  EXPECT_GT(g.look, 1u);
  EXPECT_EQ(g.seeds, plan.seeds[g.look - 1]);
  EXPECT_EQ(judged.size(), g.look);
  // No effect (the same runs on both sides: P = 1/2 at every look) at a cap
  // too small to show equivalence: inconclusive at the last look, with an
  // estimate of the seeds a decision needs.
  Finding h = JudgeSequential(plan, plan.seeds.size(),
                              judge(Returns(7, 0.3, 80), Returns(7, 0.3, 80)));
  EXPECT_EQ(h.verdict, Verdict::kInconclusive);
  EXPECT_EQ(h.look, 4u);
  ASSERT_TRUE(h.seeds_needed.has_value());
  EXPECT_GT(*h.seeds_needed, 80.0);
  // Only the looks available are judged; no estimate before the cap.
  Finding i = JudgeSequential(plan, 2, judge(Returns(7, 0.3, 80), Returns(7, 0.3, 80)));
  EXPECT_EQ(i.look, 2u);
  EXPECT_FALSE(i.seeds_needed.has_value());
}

TEST(LoadClaimsTest, MarginAndRatioRangeAreChecked) {
  const std::string head = "[[claim]]\nid = \"a\"\ntext = \"t\"\nstudy = \"s\"\nmetric = \"auc\"\n";
  auto error_of = [](const std::string& body) {
    const fs::path f = WriteTemp("claims_margin.toml", body);
    return ErrorOf([&] { LoadClaims(f); });
  };
  // A ratio claim with only `ratio` could never hold.
  std::string msg = error_of(head + "kind = \"ratio\"\npoint = { x = 1 }\nother = { x = 2 }\n"
                                    "ratio = 2.0\n");
  EXPECT_NE(msg.find("key 'claim[1].ratio': a ratio claim without ratio_low and ratio_high"),
            std::string::npos)
      << msg;
  // A probability margin must lie in (0, 0.5).
  msg = error_of(head + "kind = \"best\"\npoint = { x = 1 }\nmargin = 0.7\n");
  EXPECT_NE(msg.find("key 'claim[1].margin': 0.7 is out of range; allowed: a number in (0, 0.5)"),
            std::string::npos)
      << msg;
  msg = error_of(head + "kind = \"above\"\nmargin = -1\n");
  EXPECT_NE(msg.find("key 'claim[1].margin': -1.0 is out of range; allowed: a number > 0"),
            std::string::npos)
      << msg;
  const fs::path ok = WriteTemp("claims_margin_ok.toml",
                                head + "kind = \"better\"\npoint = { x = 1 }\nother = { x = 2 }\n"
                                       "margin = 0.1\n");
  const std::vector<Claim> claims = LoadClaims(ok);
  ASSERT_EQ(claims.size(), 1u);
  EXPECT_EQ(claims[0].margin, 0.1);
  EXPECT_NE(DescribeMargin(ClaimKind::kBetter, claims[0].margin).find("the claim's margin"),
            std::string::npos);
}

// The shipped claims name shipped studies, and every selector picks exactly
// one point of its study, in full and in quick mode: CheckClaimsFitStudy
// accepts every shipped claim (as qpole reproduce checks it before running).
TEST(ShippedClaimsTest, EveryClaimSelectsPointsOfAShippedStudy) {
  const fs::path root = QPOLE_SOURCE_DIR;
  const std::vector<Claim> claims = LoadClaims(root / "configs/claims.toml");
  EXPECT_GE(claims.size(), 10u);
  for (const Claim& c : claims) {
    SCOPED_TRACE(c.id);
    const fs::path file = root / "configs/studies" / (c.study + ".toml");
    ASSERT_TRUE(fs::exists(file)) << file;
    for (bool quick : {false, true}) {
      StudyOptions options;
      options.quick = quick;
      const Study study = Study::Load(file, options);
      EXPECT_EQ(study.name(), c.study);
      const StudyData d = PlannedStudyData(study);
      EXPECT_NO_THROW(CheckClaimsFitStudy({c}, d)) << ErrorOf([&] { CheckClaimsFitStudy({c}, d); });
      if (!c.point.empty()) {
        EXPECT_TRUE(d.FindPoint(c.point).has_value());
      }
      if (!c.other.empty()) {
        EXPECT_TRUE(d.FindPoint(c.other).has_value());
      }
      // `among` may name variants a study does not have yet (they are left
      // out and named in the verdict), but at least one other point is there.
      size_t among = 0;
      for (const SettingValues& sel : c.among) among += d.FindPoint(sel).has_value() ? 1 : 0;
      if (!c.among.empty()) {
        EXPECT_GE(among, 2u);
      }
    }
  }
}

// A claim that names a point, a key or a metric its study does not have is
// refused before the study runs (CheckClaimsFitStudy), with the claims
// file's line and key, the claim, what it named and what the study has;
// claims about other studies are left alone.
TEST(CheckClaimsFitStudyTest, RefusesWhatTheStudyLacks) {
  const StudyData d = HandMadeStudy();
  const std::string head = "[[claim]]\nid = \"a\"\ntext = \"t\"\nstudy = \"hand\"\n";
  auto error_of = [&](const std::string& body) {
    const fs::path f = WriteTemp("claims_fit.toml", head + body);
    const std::vector<Claim> claims = LoadClaims(f);
    return ErrorOf([&] { CheckClaimsFitStudy(claims, d); });
  };
  const std::string file = (fs::path(testing::TempDir()) / "claims_fit.toml").string();
  // A point the study lacks: the nearest point is suggested, all are listed.
  std::string msg = error_of("metric = \"auc\"\nkind = \"better\"\n"
                             "point = { \"tabular.alpha\" = 0.3 }\n"
                             "other = { \"tabular.alpha\" = 0.1 }\n");
  EXPECT_EQ(msg.find(file + ":7"), 0u) << msg;
  EXPECT_NE(msg.find("key 'claim[1].point': { tabular.alpha = 0.3 } is no point of study 'hand'; "
                     "did you mean { tabular.alpha = 0.5 }? (claim 'a'); allowed: one of its 3 "
                     "points, nearest first: { tabular.alpha = 0.5 } (tabular.alpha=0.500000), "
                     "{ tabular.alpha = 0.1 } (tabular.alpha=0.100000), { tabular.alpha = 1 } "
                     "(tabular.alpha=1.000000)"),
            std::string::npos)
      << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  // `other` is checked as `point` is.
  msg = error_of("metric = \"auc\"\nkind = \"ratio\"\npoint = { \"tabular.alpha\" = 0.5 }\n"
                 "other = { \"tabular.alpha\" = 2 }\nratio_low = 1.5\nratio_high = 3\n");
  EXPECT_NE(msg.find("key 'claim[1].other': { tabular.alpha = 2 } is no point of study 'hand'; did you "
                     "mean { tabular.alpha = 1 }?"), std::string::npos)
      << msg;
  // A key no point has: the nearest config key.
  msg = error_of("metric = \"auc\"\nkind = \"best\"\npoint = { \"tabular.alhpa\" = 0.5 }\n");
  EXPECT_NE(msg.find("'tabular.alhpa' is neither a config key nor an axis of study 'hand'; did "
                     "you mean 'tabular.alpha'?"),
            std::string::npos)
      << msg;
  // A variant's name is matched as a string: a typo suggests the nearest.
  StudyData variants = d;
  const char* names[] = {"base", "double", "rainbow"};
  for (size_t p = 0; p < 3; ++p) variants.points[p].axes = {{"variant", names[p]}};
  Claim typo = MakeClaim(ClaimKind::kBest, "auc", 0.5);
  typo.point = ParseConfigValues("variant = \"rainbw\"");
  const std::string variant_msg = ErrorOf([&] { CheckClaimsFitStudy({typo}, variants); });
  EXPECT_NE(variant_msg.find("{ variant = \"rainbw\" } is no point of study 'hand'; did you mean "
                             "{ variant = \"rainbow\" }?"),
            std::string::npos)
      << variant_msg;
  // A selector of several points.
  msg = error_of("metric = \"auc\"\nkind = \"above\"\npoint = { \"dqn.double_q\" = \"none\" }\n");
  EXPECT_NE(msg.find("{ dqn.double_q = \"none\" } selects 3 points of study 'hand'"),
            std::string::npos)
      << msg;
  // A metric no run records, with the nearest one.
  msg = error_of("metric = \"final_avg_retrun\"\nkind = \"best\"\n"
                 "point = { \"tabular.alpha\" = 0.5 }\n");
  EXPECT_NE(msg.find("key 'claim[1].metric': 'final_avg_retrun' is not recorded by study 'hand' "
                     "at tabular.alpha=0.100000; did you mean 'final_avg_return'? (claim 'a'); "
                     "allowed: a metric its runs record: final_avg_return, auc, "
                     "episodes_to_195, env_steps_to_195"),
            std::string::npos)
      << msg;
  // `among` with no other point of the study.
  msg = error_of("metric = \"auc\"\nkind = \"worst\"\npoint = { \"tabular.alpha\" = 0.5 }\n"
                 "among = [{ \"tabular.alpha\" = 0.5 }, { \"tabular.alpha\" = 7 }]\n");
  EXPECT_NE(msg.find("key 'claim[1].among': no point of 'among' but 'point' itself"),
            std::string::npos)
      << msg;
  // What fits passes, and claims about another study are not checked here.
  const fs::path ok = WriteTemp(
      "claims_fit_ok.toml",
      head + "metric = \"episodes_to_195\"\nkind = \"best\"\npoint = { \"tabular.alpha\" = 0.5 }\n"
             "among = [{ \"tabular.alpha\" = 0.1 }, { \"tabular.alpha\" = 7 }]\n"
             "[[claim]]\nid = \"b\"\ntext = \"t\"\nstudy = \"other\"\nmetric = \"nothing\"\n"
             "kind = \"above\"\npoint = { x = 1 }\n");
  EXPECT_NO_THROW(CheckClaimsFitStudy(LoadClaims(ok), d));
}

// docs/statistics.md's "Writing claims" examples are valid claims that fit
// the shipped studies, one of each kind.
TEST(ShippedClaimsTest, DocsExamplesFitTheShippedStudies) {
  const fs::path root = QPOLE_SOURCE_DIR;
  const std::string doc = ReadFile(root / "docs/statistics.md");
  const size_t section = doc.find("**Writing claims.**");
  ASSERT_NE(section, std::string::npos);
  const size_t begin = doc.find("```toml\n", section);
  ASSERT_NE(begin, std::string::npos);
  const size_t end = doc.find("```\n", begin + 8);
  const fs::path file = WriteTemp("docs_claims.toml", doc.substr(begin + 8, end - begin - 8));
  const std::vector<Claim> claims = LoadClaims(file);
  std::set<ClaimKind> kinds;
  for (const Claim& c : claims) {
    SCOPED_TRACE(c.id);
    kinds.insert(c.kind);
    const Study study = Study::Load(root / "configs/studies" / (c.study + ".toml"));
    EXPECT_NO_THROW(CheckClaimsFitStudy({c}, PlannedStudyData(study)))
        << ErrorOf([&] { CheckClaimsFitStudy({c}, PlannedStudyData(study)); });
  }
  EXPECT_EQ(kinds.size(), 6u);
}

// Before any run, a metric is recorded when it is standard (eval_mean with
// eval.episodes > 0, eval_auc with dqn.eval_every > 0) or in the study's
// [study] metrics.
TEST(CheckClaimsFitStudyTest, PlannedStudyKnowsItsMetrics) {
  const fs::path root = QPOLE_SOURCE_DIR;
  const StudyData d = PlannedStudyData(Study::Load(root / "configs/studies/tabular_alpha.toml"));
  ASSERT_EQ(d.points.size(), 5u);
  EXPECT_TRUE(d.points[0].run_summaries.empty());
  Claim c;
  c.id = "c";
  c.study = "tabular_alpha";
  c.kind = ClaimKind::kBest;
  c.point = ParseConfigValues("tabular.alpha = 0.5");
  for (const char* metric : {"final_avg_return", "auc", "eval_mean", "episodes_to_475"}) {
    c.metric = metric;
    EXPECT_NO_THROW(CheckClaimsFitStudy({c}, d)) << metric;
  }
  for (const char* metric : {"eval_auc", "q_bias"}) {
    c.metric = metric;
    const std::string msg = ErrorOf([&] { CheckClaimsFitStudy({c}, d); });
    EXPECT_NE(msg.find("claim 'c': key 'metric': '" + std::string(metric) +
                       "' is not recorded by study 'tabular_alpha' at tabular.alpha=0.01"),
              std::string::npos)
        << msg;
  }
}

// n runs at 500 (solved) and the rest failing at 20 (a CartPole-shaped
// count: `solved` of `n` reach 475).
PointSample Solved(const std::string& label, size_t solved, size_t n) {
  PointSample s{label, {}};
  for (size_t i = 0; i < n; ++i) s.values.push_back(i < solved ? 500.0 : 20.0);
  return s;
}

// One-sample rate: Clopper-Pearson against the threshold. Ten runs at 500
// (every run tied) are a count like any other: 10 of 10 holds against 1/2
// ([0.69, 1] at 95 %), where a bootstrap of their mean had no interval.
TEST(JudgeRateTest, ThresholdVerdictsFromTheExactInterval) {
  const JudgeOptions o = Boot();
  Finding f = JudgeRateThreshold(Solved("p", 10, 10), 475, 0.5, true, o);
  EXPECT_EQ(f.verdict, Verdict::kHolds) << f.reason;
  EXPECT_NEAR(f.rate.lower, 0.691502892181, 1e-11);
  EXPECT_EQ(f.rate.upper, 1.0);
  EXPECT_EQ(f.rate_confidence, 0.95);
  ASSERT_EQ(f.measured.size(), 1u);
  EXPECT_NE(f.measured[0].find("p: 10 of 10 (100%) reach >= 475, 95.0% interval ["),
            std::string::npos)
      << f.measured[0];
  EXPECT_EQ(f.seeds, 10u);
  EXPECT_NE(f.margin.find("+- 0.1"), std::string::npos) << f.margin;
  // 0 of 10: the interval [0, 0.31] lies below 1/2.
  f = JudgeRateThreshold(Solved("p", 0, 10), 475, 0.5, true, o);
  EXPECT_EQ(f.verdict, Verdict::kDoesNotHold) << f.reason;
  // 10 of 10 against 0.9: [0.69, 1] contains 0.9; an estimate of the seeds
  // a decision needs.
  f = JudgeRateThreshold(Solved("p", 10, 10), 475, 0.9, true, o);
  EXPECT_EQ(f.verdict, Verdict::kInconclusive) << f.reason;
  ASSERT_TRUE(f.seeds_needed.has_value());
  EXPECT_GT(*f.seeds_needed, 10.0);
  // 500 of 1000 against 1/2: the 90 % interval about [0.47, 0.53] lies
  // inside 0.5 +- 0.1; with a margin of 0.01 it does not.
  f = JudgeRateThreshold(Solved("p", 500, 1000), 475, 0.5, true, o);
  EXPECT_EQ(f.verdict, Verdict::kNoDifference) << f.reason;
  JudgeOptions narrow = o;
  narrow.margin = 0.01;
  f = JudgeRateThreshold(Solved("p", 500, 1000), 475, 0.5, true, narrow);
  EXPECT_EQ(f.verdict, Verdict::kInconclusive) << f.reason;
  // 18 of 20 (90 %): the counts are shown, and `at` is inclusive.
  f = JudgeRateThreshold(Solved("p", 18, 20), 500, 0.5, true, o);
  EXPECT_NE(f.measured[0].find("18 of 20 (90%)"), std::string::npos) << f.measured[0];
  EXPECT_NEAR(f.rate.lower, 0.683017285981, 1e-11);
  EXPECT_EQ(f.verdict, Verdict::kHolds) << f.reason;
  // Lower is better: a run reaches when its value is <= at; a run that never
  // got there (+inf) does not.
  PointSample episodes{"e", {50, 60, 70, 80, 90, 100, 110, kInf, kInf, kInf}};
  f = JudgeRateThreshold(episodes, 100, 0.5, false, o);
  EXPECT_NE(f.measured[0].find("6 of 10 (60%) reach <= 100"), std::string::npos)
      << f.measured[0];
  // Fewer than kMinRunsForVerdict runs: inconclusive whatever the counts.
  f = JudgeRateThreshold(Solved("p", 4, 4), 475, 0.01, true, o);
  EXPECT_EQ(f.verdict, Verdict::kInconclusive);
  EXPECT_NE(f.reason.find("only 4 run(s)"), std::string::npos) << f.reason;
}

// Two-sample rate: Newcombe's hybrid score interval of the difference.
// Ten runs at 500 against ten at 500 show no difference either way.
TEST(JudgeRateTest, DifferenceVerdictsFromNewcombesInterval) {
  const JudgeOptions o = Boot();
  Finding f = JudgeRateDifference(Solved("a", 10, 10), Solved("b", 10, 10), 475, true, o);
  EXPECT_EQ(f.verdict, Verdict::kInconclusive) << f.reason;
  EXPECT_NEAR(f.rate.lower, -0.2775328, 1e-7);
  EXPECT_NEAR(f.rate.upper, 0.2775328, 1e-7);
  ASSERT_EQ(f.measured.size(), 3u);
  EXPECT_NE(f.measured[0].find("a: 10 of 10 (100%)"), std::string::npos) << f.measured[0];
  EXPECT_NE(f.measured[2].find("difference of rates 0.00, 95.0% interval"), std::string::npos)
      << f.measured[2];
  f = JudgeRateDifference(Solved("a", 20, 20), Solved("b", 4, 20), 475, true, o);
  EXPECT_EQ(f.verdict, Verdict::kHolds) << f.reason;
  f = JudgeRateDifference(Solved("a", 4, 20), Solved("b", 20, 20), 475, true, o);
  EXPECT_EQ(f.verdict, Verdict::kDoesNotHold) << f.reason;
  // 900 of 1000 against 900 of 1000: the 90 % interval about +- 0.022 lies
  // inside +- 0.1.
  f = JudgeRateDifference(Solved("a", 900, 1000), Solved("b", 900, 1000), 475, true, o);
  EXPECT_EQ(f.verdict, Verdict::kNoDifference) << f.reason;
  // Newcombe's example (a), 56/70 against 48/80, at 95 %.
  f = JudgeRateDifference(Solved("a", 56, 70), Solved("b", 48, 80), 475, true, o);
  EXPECT_NEAR(f.rate.lower, 0.0524, 5e-5);
  EXPECT_NEAR(f.rate.upper, 0.3339, 5e-5);
  EXPECT_EQ(f.verdict, Verdict::kHolds) << f.reason;
}

// A rate claim on a study: its point's runs read as any claim's, a diverged
// run counted as one that does not reach, and the look-by-look rule applies
// as to every kind.
TEST(JudgeClaimTest, RateClaims) {
  const StudyData d = HandMadeStudy();
  // alpha = 0.5 scores 300..307: all 8 reach 300; 8 of 8 against 1/2 holds.
  Claim one = MakeClaim(ClaimKind::kRate, "final_avg_return", 0.5);
  one.at = 300;
  one.threshold = 0.5;
  Finding f = JudgeClaim(one, 0, &d, kLabels);
  EXPECT_EQ(f.verdict, Verdict::kHolds) << f.reason;
  EXPECT_NE(f.measured[0].find("α = 0.5: 8 of 8 (100%)"), std::string::npos) << f.measured[0];
  // at 304 only 4 of 8 reach.
  one.at = 304;
  f = JudgeClaim(one, 0, &d, kLabels);
  EXPECT_EQ(f.verdict, Verdict::kInconclusive) << f.reason;
  EXPECT_NE(f.measured[0].find("4 of 8 (50%)"), std::string::npos) << f.measured[0];
  // Two-sample: alpha = 0.1 (100..107, all reach 100) against alpha = 1
  // (20..27, none).
  Claim two = MakeClaim(ClaimKind::kRate, "final_avg_return", 0.1);
  two.at = 100;
  two.other = ParseConfigValues("tabular.alpha = 1");
  f = JudgeClaim(two, 0, &d, kLabels);
  EXPECT_EQ(f.verdict, Verdict::kHolds) << f.reason;
  EXPECT_GT(f.rate.lower, 0.0);
  // A diverged run is counted, as not reaching.
  StudyData diverged = HandMadeStudy();
  diverged.points[1].run_summaries[0]["final_avg_return"] = nullptr;
  one.at = 300;
  f = JudgeClaim(one, 0, &diverged, kLabels);
  EXPECT_NE(f.verdict, Verdict::kNotMeasured) << f.reason;
  EXPECT_NE(f.measured[0].find("7 of 8"), std::string::npos) << f.measured[0];
  EXPECT_NE(f.measured[0].find("1 diverged (counted as not reaching)"), std::string::npos)
      << f.measured[0];
  // Look by look: every run at 500 against 0.9 is undecided at 10 and 20
  // seeds (at those looks' levels), and holds once the exact interval's
  // lower end (level / 2)^(1 / n) passes 0.9: at 80 seeds.
  const LookPlan plan = DoublingLookPlan(10, 320);
  const PointSample all = Solved("p", 320, 320);
  const Finding seq = JudgeSequential(plan, plan.seeds.size(), [&](size_t k) {
    JudgeOptions o = Boot();
    o.alpha = plan.levels[k];
    PointSample s{"p", {all.values.begin(), all.values.begin() + plan.seeds[k]}};
    return JudgeRateThreshold(s, 475, 0.9, true, o);
  });
  EXPECT_EQ(seq.verdict, Verdict::kHolds) << seq.reason;
  EXPECT_EQ(seq.seeds, 80u);
  EXPECT_EQ(seq.look, 4u);
  EXPECT_GT(seq.rate.lower, 0.9);
}

// `at`, `threshold`, `other` and `margin` of a rate claim are checked as
// they are read.
TEST(LoadClaimsTest, RateClaimsAreChecked) {
  const std::string head =
      "[[claim]]\nid = \"a\"\ntext = \"t\"\nstudy = \"s\"\nmetric = \"eval_mean\"\n";
  auto error_of = [](const std::string& body) {
    const fs::path f = WriteTemp("claims_rate.toml", body);
    return ErrorOf([&] { LoadClaims(f); });
  };
  const std::string file = (fs::path(testing::TempDir()) / "claims_rate.toml").string();
  std::string msg = error_of(head + "kind = \"rate\"\npoint = { x = 1 }\nthreshold = 0.5\n");
  EXPECT_NE(msg.find(file + ":6: key 'claim[1].kind': a rate claim without 'at'; allowed: "
                     "'at', the metric value that counts as reaching"),
            std::string::npos)
      << msg;
  msg = error_of(head + "kind = \"better\"\npoint = { x = 1 }\nother = { x = 2 }\nat = 475\n");
  EXPECT_NE(msg.find(file + ":9: key 'claim[1].at': given for kind \"better\"; allowed: only "
                     "with kind \"rate\""),
            std::string::npos)
      << msg;
  msg = error_of(head + "kind = \"rate\"\npoint = { x = 1 }\nat = 475\n");
  EXPECT_NE(msg.find("key 'claim[1].kind': a rate claim with neither 'threshold' nor 'other'; "
                     "allowed: exactly one of 'threshold'"),
            std::string::npos)
      << msg;
  msg = error_of(head + "kind = \"rate\"\npoint = { x = 1 }\nother = { x = 2 }\nat = 475\n"
                        "threshold = 0.5\n");
  EXPECT_NE(msg.find(file + ":10: key 'claim[1].threshold': given with 'other'; allowed: "
                     "exactly one of"),
            std::string::npos)
      << msg;
  msg = error_of(head + "kind = \"rate\"\npoint = { x = 1 }\nat = 475\nthreshold = 50\n");
  EXPECT_NE(msg.find(file + ":9: key 'claim[1].threshold': 50.0 is out of range; allowed: a "
                     "fraction of runs in (0, 1)"),
            std::string::npos)
      << msg;
  msg = error_of(head + "kind = \"rate\"\npoint = { x = 1 }\nat = 475\nthreshold = 0.5\n"
                        "margin = 1.5\n");
  EXPECT_NE(msg.find("key 'claim[1].margin': 1.5 is out of range; allowed: a number in (0, 1)"),
            std::string::npos)
      << msg;
  msg = error_of(head + "kind = \"rate\"\nat = 475\nthreshold = 0.5\n");
  EXPECT_NE(msg.find("key 'claim[1].point': missing (kind \"rate\" needs it)"),
            std::string::npos)
      << msg;
  const fs::path ok = WriteTemp(
      "claims_rate_ok.toml",
      head + "kind = \"rate\"\npoint = { x = 1 }\nat = 475\nthreshold = 0.5\n"
             "[[claim]]\nid = \"b\"\ntext = \"t\"\nstudy = \"s\"\nmetric = \"episodes_to_195\"\n"
          "kind = \"rate\"\npoint = { x = 1 }\nother = { x = 2 }\nat = 100\nmargin = 0.2\n");
  const std::vector<Claim> claims = LoadClaims(ok);
  ASSERT_EQ(claims.size(), 2u);
  EXPECT_EQ(claims[0].kind, ClaimKind::kRate);
  EXPECT_EQ(claims[0].at, 475.0);
  EXPECT_EQ(claims[0].threshold, 0.5);
  EXPECT_TRUE(claims[0].other.empty());
  EXPECT_EQ(claims[1].at, 100.0);
  EXPECT_FALSE(claims[1].higher_is_better);  // episodes: lower is better
  EXPECT_FALSE(claims[1].other.empty());
  EXPECT_EQ(claims[1].margin, 0.2);
  EXPECT_EQ(ClaimKindName(ClaimKind::kRate), "rate");
}

}  // namespace
}  // namespace qpole

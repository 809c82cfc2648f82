#include "report/findings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "config/toml_doc.h"
#include "core/error.h"
#include "core/random.h"
#include "experiment/aggregate.h"

namespace qpole {
namespace fs = std::filesystem;

namespace {

std::string Fmt(double v) { return FormatShort(v); }

std::string Interval(const Estimate& e) { return "[" + Fmt(e.lower) + ", " + Fmt(e.upper) + "]"; }

// "98.3%": a confidence level to one decimal.
std::string Percent(double confidence) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * confidence);
  return buf;
}

// Values with "better" meaning larger.
std::vector<double> Oriented(const std::vector<double>& values, bool higher_is_better) {
  std::vector<double> out = values;
  if (!higher_is_better) {
    for (double& v : out) v = -v;
  }
  return out;
}

Estimate Improvement(const PointSample& x, const PointSample& y, bool higher_is_better,
                     const BootstrapOptions& options) {
  const std::vector<double> xs = Oriented(x.values, higher_is_better);
  const std::vector<double> ys = Oriented(y.values, higher_is_better);
  return ProbabilityOfImprovementCi(ScoreMatrix::SingleTask(xs), ScoreMatrix::SingleTask(ys),
                                    options);
}

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// "label: mean 12.3 [10.1, 14.5], n = 10", or for censored values the median
// and how many runs reached.
std::string Describe(const PointSample& s, const BootstrapOptions& options) {
  const size_t n = s.values.size();
  if (!AllFinite(s.values)) {
    size_t reached = 0;
    for (double v : s.values) reached += std::isfinite(v) ? 1 : 0;
    const double median = Median(s.values);
    return s.label + ": median " + (std::isfinite(median) ? Fmt(median) : "not reached") + ", " +
           std::to_string(reached) + "/" + std::to_string(n) + " runs reached";
  }
  const Estimate m = s.mean ? *s.mean : StratifiedBootstrapCi(s.values, Aggregate::kMean, options);
  return s.label + ": mean " + Fmt(m.point) + " " + Interval(m) + ", n = " + std::to_string(n);
}

// Makes `f` inconclusive when a sample has fewer than kMinRunsForVerdict
// runs; returns whether it did.
bool TooFewRuns(const std::vector<const PointSample*>& samples, Finding& f) {
  for (const PointSample* s : samples) {
    if (s->values.size() < kMinRunsForVerdict) {
      f.verdict = Verdict::kInconclusive;
      f.reason = "only " + std::to_string(s->values.size()) + " run(s) at " + s->label +
                 "; a verdict needs at least " + std::to_string(kMinRunsForVerdict) +
                 " per point";
      return true;
    }
  }
  return false;
}

std::string PString(const Comparison& c) {
  return "P(" + c.label + ") = " + Fmt(c.probability.point) + " " + Interval(c.probability);
}

// One bootstrap test of a family judged by Holm's step-down procedure.
struct HolmTest {
  HolmStep step;
  double p_value = 1.0;
  Estimate interval;  // the percentile interval at 1 - step.level
  int decided = 0;    // +1: significantly above the null value, -1: below, 0: not decided
};

// Holm's step-down (Holm 1979) at kFamilyAlpha over the tests "statistic i
// equals `null_value`", test i given by its observed statistic points[i] and
// its bootstrap resamples[i]: p-values by BootstrapPValue, test i judged by
// its percentile interval at 1 - (its Holm level); in rank order, and once
// one is not significant, none of higher rank is.
std::vector<HolmTest> HolmStepDown(const std::vector<double>& points,
                                   const std::vector<std::vector<double>>& resamples,
                                   double null_value) {
  QPOLE_CHECK_EQ(points.size(), resamples.size());
  const size_t m = points.size();
  std::vector<double> p_values(m);
  for (size_t i = 0; i < m; ++i) p_values[i] = BootstrapPValue(resamples[i], null_value);
  const std::vector<HolmStep> steps = HolmLevels(p_values, kFamilyAlpha);
  std::vector<HolmTest> tests(m);
  std::vector<size_t> by_rank(m);
  for (size_t i = 0; i < m; ++i) {
    tests[i].step = steps[i];
    tests[i].p_value = p_values[i];
    tests[i].interval = PercentileIntervalOf(points[i], resamples[i], 1.0 - steps[i].level);
    by_rank[steps[i].rank] = i;
  }
  for (size_t r = 0; r < m; ++r) {
    HolmTest& t = tests[by_rank[r]];
    if (t.interval.lower > null_value) {
      t.decided = 1;
    } else if (t.interval.upper < null_value) {
      t.decided = -1;
    } else {
      break;
    }
  }
  return tests;
}

// best: samples[index] against all others (higher_is_better as given); worst
// is best with the orientation flipped. The k - 1 comparisons are one family:
// Holm's step-down procedure at kFamilyAlpha, each comparison judged by its
// percentile interval at 1 - (its Holm level), from one set of resamples.
Finding JudgeExtreme(const std::vector<PointSample>& samples, size_t index,
                     bool higher_is_better, const BootstrapOptions& bootstrap, bool best) {
  QPOLE_CHECK_LT(index, samples.size());
  QPOLE_CHECK_GE(samples.size(), size_t{2});
  Finding f;
  BootstrapOptions b = bootstrap;
  for (const PointSample& s : samples) {
    QPOLE_CHECK(!s.values.empty());
    f.measured.push_back(Describe(s, b));
    ++b.stream_index;
  }
  const bool oriented = best ? higher_is_better : !higher_is_better;
  const char* verb = best ? " beats " : " is beaten by ";
  // Resample every comparison first: Holm needs all p-values before any level.
  std::vector<size_t> others;
  std::vector<double> points;
  std::vector<std::vector<double>> resamples;
  for (size_t j = 0; j < samples.size(); ++j) {
    if (j == index) continue;
    const std::vector<double> xs = Oriented(samples[index].values, oriented);
    const std::vector<double> ys = Oriented(samples[j].values, oriented);
    const ScoreMatrix mx = ScoreMatrix::SingleTask(xs), my = ScoreMatrix::SingleTask(ys);
    others.push_back(j);
    points.push_back(ProbabilityOfImprovement(mx, my));
    resamples.push_back(ProbabilityOfImprovementResamples(mx, my, b));
    ++b.stream_index;
  }
  const std::vector<HolmTest> tests = HolmStepDown(points, resamples, 0.5);
  const size_t m = others.size();
  std::vector<std::string> beaten_by, unclear;  // labels with P's interval
  double min_lower = 1.0;
  for (size_t i = 0; i < m; ++i) {
    const size_t j = others[i];
    Comparison c;
    c.label = samples[index].label + (best ? " better than " : " worse than ") + samples[j].label;
    c.confidence = 1.0 - tests[i].step.level;
    c.p_value = tests[i].p_value;
    c.probability = tests[i].interval;
    const std::string with_p = samples[j].label + " (P = " + Fmt(c.probability.point) + " " +
                               Interval(c.probability) + ")";
    if (tests[i].decided < 0) {
      beaten_by.push_back(with_p);
    } else if (tests[i].decided == 0) {
      unclear.push_back(with_p);
    }
    min_lower = std::min(min_lower, c.probability.lower);
    f.comparison_lines.push_back(PString(c) + " (" + Percent(c.confidence) +
                                 " interval: Holm step " + std::to_string(tests[i].step.rank + 1) +
                                 " of " + std::to_string(m) + ")");
    f.comparisons.push_back(c);
  }
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
  };
  const std::string& me = samples[index].label;
  std::vector<const PointSample*> all;
  for (const PointSample& s : samples) all.push_back(&s);
  if (TooFewRuns(all, f)) return f;
  if (!beaten_by.empty()) {
    f.verdict = Verdict::kDoesNotHold;
    f.reason = best ? me + " is significantly worse than " + join(beaten_by)
                    : me + " is significantly better than " + join(beaten_by);
  } else if (!unclear.empty()) {
    f.verdict = Verdict::kInconclusive;
    f.reason = "no other point is significantly " + std::string(best ? "better" : "worse") +
               " than " + me + ", but its difference from " + join(unclear) +
               " is not significant (Holm-adjusted interval contains 1/2, or an earlier step "
               "was not significant)";
  } else {
    f.verdict = Verdict::kHolds;
    f.reason = me + std::string(verb) + "each of the " + std::to_string(m) +
               " other points significantly (Holm-adjusted intervals; lowest lower end " +
               Fmt(min_lower) + " > 1/2)";
  }
  return f;
}

ClaimKind ParseKind(const std::string& s) {
  for (ClaimKind k : {ClaimKind::kBest, ClaimKind::kWorst, ClaimKind::kBetter, ClaimKind::kRatio,
                      ClaimKind::kAbove}) {
    if (s == ClaimKindName(k)) return k;
  }
  QPOLE_CHECK(false);  // RequireString checked it is one of the names
  return ClaimKind::kBest;
}

const std::string kSelectorAllowed =
    "a non-empty table of config keys, e.g. { \"tabular.alpha\" = 0.5 }";

// A selector table's config keys and values (nested tables as dotted keys).
SettingValues Selector(const TomlTable& sel) {
  if (sel.empty()) ThrowKeyError(sel.Where(), sel.path(), "the table is empty", kSelectorAllowed);
  SettingValues out;
  for (const TomlTable::Leaf& leaf : sel.Leaves()) {
    // Round-trip through TOML text so the value parses exactly as a config
    // value does.
    std::ostringstream text;
    text << "v = " << toml::node_view<const toml::node>(leaf.node);
    SettingValues v = ParseConfigValues(text.str());
    if (!v.count("v")) {
      ThrowKeyError(leaf.where, sel.path() + "." + leaf.key,
                    DescribeTomlValue(*leaf.node) + " is not a config value",
                    "a boolean, number, string or list");
    }
    out[leaf.key] = v.at("v");
  }
  return out;
}

}  // namespace

std::string ClaimKindName(ClaimKind kind) {
  switch (kind) {
    case ClaimKind::kBest: return "best";
    case ClaimKind::kWorst: return "worst";
    case ClaimKind::kBetter: return "better";
    case ClaimKind::kRatio: return "ratio";
    case ClaimKind::kAbove: return "above";
  }
  return "";
}

std::string VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kHolds: return "holds";
    case Verdict::kDoesNotHold: return "does not hold";
    case Verdict::kInconclusive: return "inconclusive";
    case Verdict::kNotMeasured: return "not measured";
  }
  return "";
}

std::vector<Claim> LoadClaims(const fs::path& file) {
  const TomlDoc doc = TomlDoc::Load(file, "claims file");
  const TomlTable root = doc.Root();
  root.AllowKeys({"claim"});
  static const std::vector<std::string> kKeys = {
      "id",    "text",  "figure", "study",     "metric",    "better",     "kind",
      "point", "other", "ratio",  "ratio_low", "ratio_high", "threshold", "note", "among"};
  std::vector<Claim> claims;
  std::set<std::string> ids;
  for (const TomlTable& t : root.GetTableArray("claim", 1)) {
    t.AllowKeys(kKeys);
    Claim c;
    c.id = t.RequireString("id");
    if (!ids.insert(c.id).second) {
      t.Fail("id", "\"" + c.id + "\" is the id of an earlier claim", "an id no other claim has");
    }
    c.text = t.RequireString("text");
    c.figure = t.GetString("figure").value_or("");
    c.study = t.RequireString("study");
    c.metric = t.RequireString("metric");
    const std::string kind = t.RequireString("kind", {"best", "worst", "better", "ratio", "above"});
    c.kind = ParseKind(kind);
    const std::optional<std::string> better = t.GetString("better", {"higher", "lower"});
    c.higher_is_better = better ? *better == "higher" : !IsCensoredMetric(c.metric);
    if (auto sel = t.GetTable("point")) c.point = Selector(*sel);
    if (auto sel = t.GetTable("other")) c.other = Selector(*sel);
    c.ratio = t.GetDouble("ratio").value_or(2.0);
    c.ratio_low = t.GetDouble("ratio_low").value_or(c.ratio);
    c.ratio_high = t.GetDouble("ratio_high").value_or(c.ratio);
    c.threshold = t.GetDouble("threshold").value_or(0.0);
    c.note = t.GetString("note").value_or("");
    if (t.Has("among")) {
      for (const TomlTable& sel : t.GetTableArray("among", 2)) c.among.push_back(Selector(sel));
      if (c.kind != ClaimKind::kBest && c.kind != ClaimKind::kWorst) {
        t.Fail("among", "given for kind \"" + kind + "\"", "only with kind \"best\" or \"worst\"");
      }
    }
    const bool needs_point = c.kind != ClaimKind::kAbove;
    const bool needs_other = c.kind == ClaimKind::kBetter || c.kind == ClaimKind::kRatio;
    if (needs_point && c.point.empty()) {
      t.Fail("point", "missing (kind \"" + kind + "\" needs it)", kSelectorAllowed);
    }
    if (needs_other && c.other.empty()) {
      t.Fail("other", "missing (kind \"" + kind + "\" needs it)", kSelectorAllowed);
    }
    if (!needs_other && !c.other.empty()) {
      t.Fail("other", "given for kind \"" + kind + "\"", "only with kind \"better\" or \"ratio\"");
    }
    if (c.kind == ClaimKind::kRatio &&
        !(c.ratio_low > 0 && c.ratio_low <= c.ratio && c.ratio <= c.ratio_high)) {
      t.Fail(t.Has("ratio_low") ? "ratio_low" : "ratio",
             "ratio_low, ratio, ratio_high = " + FormatDouble(c.ratio_low) + ", " +
                 FormatDouble(c.ratio) + ", " + FormatDouble(c.ratio_high),
             "0 < ratio_low <= ratio <= ratio_high");
    }
    if ((c.kind == ClaimKind::kRatio || c.kind == ClaimKind::kAbove) &&
        IsCensoredMetric(c.metric)) {
      t.Fail("metric", "'" + c.metric + "' is censored (a run may never reach it)",
             "a plain metric for kind \"ratio\" or \"above\"");
    }
    claims.push_back(std::move(c));
  }
  return claims;
}

Finding JudgeBest(const std::vector<PointSample>& samples, size_t index, bool higher_is_better,
                  const BootstrapOptions& bootstrap) {
  return JudgeExtreme(samples, index, higher_is_better, bootstrap, true);
}

Finding JudgeWorst(const std::vector<PointSample>& samples, size_t index,
                   bool higher_is_better, const BootstrapOptions& bootstrap) {
  return JudgeExtreme(samples, index, higher_is_better, bootstrap, false);
}

Finding JudgeBetter(const PointSample& point, const PointSample& other, bool higher_is_better,
                    const BootstrapOptions& bootstrap) {
  QPOLE_CHECK(!point.values.empty() && !other.values.empty());
  Finding f;
  BootstrapOptions b = bootstrap;
  f.measured.push_back(Describe(point, b));
  ++b.stream_index;
  f.measured.push_back(Describe(other, b));
  ++b.stream_index;
  Comparison c;
  c.label = point.label + " better than " + other.label;
  c.probability = Improvement(point, other, higher_is_better, b);
  f.comparison_lines.push_back(PString(c));
  f.comparisons.push_back(c);
  if (TooFewRuns({&point, &other}, f)) return f;
  if (c.probability.lower > 0.5) {
    f.verdict = Verdict::kHolds;
    f.reason = point.label + " is significantly better than " + other.label + " (P = " +
               Fmt(c.probability.point) + " " + Interval(c.probability) + ", above 1/2)";
  } else if (c.probability.upper < 0.5) {
    f.verdict = Verdict::kDoesNotHold;
    f.reason = other.label + " is significantly better than " + point.label + " (P = " +
               Fmt(c.probability.point) + " " + Interval(c.probability) + ", below 1/2)";
  } else {
    f.verdict = Verdict::kInconclusive;
    f.reason = "the difference is not significant (P = " + Fmt(c.probability.point) + " " +
               Interval(c.probability) + " contains 1/2)";
  }
  return f;
}

Finding JudgeRatio(const PointSample& point, const PointSample& other, double ratio_low,
                   double ratio_high, const BootstrapOptions& bootstrap) {
  QPOLE_CHECK(!point.values.empty() && !other.values.empty());
  QPOLE_CHECK(AllFinite(point.values) && AllFinite(other.values));
  QPOLE_CHECK_LE(ratio_low, ratio_high);
  Finding f;
  BootstrapOptions b = bootstrap;
  f.measured.push_back(Describe(point, b));
  ++b.stream_index;
  f.measured.push_back(Describe(other, b));
  ++b.stream_index;
  QPOLE_CHECK_GE(b.resamples, 1);
  // Independent resamples of both points, as ProbabilityOfImprovementCi draws.
  Pcg64 rng = MakeStream(b.seed, Stream::kBootstrap, b.stream_index);
  std::vector<double> ratios(static_cast<size_t>(b.resamples));
  const size_t na = point.values.size(), nb = other.values.size();
  for (double& r : ratios) {
    double sa = 0, sb = 0;
    for (size_t i = 0; i < na; ++i) sa += point.values[rng.UniformInt(na)];
    for (size_t i = 0; i < nb; ++i) sb += other.values[rng.UniformInt(nb)];
    QPOLE_CHECK(sb > 0);
    r = (sa / static_cast<double>(na)) / (sb / static_cast<double>(nb));
  }
  f.ratio.point = Mean(point.values) / Mean(other.values);
  f.ratio.lower = Quantile(ratios, (1 - b.confidence) / 2);
  f.ratio.upper = Quantile(ratios, (1 + b.confidence) / 2);
  f.measured.push_back("ratio of means " + Fmt(f.ratio.point) + " " + Interval(f.ratio));
  const std::string band = "[" + Fmt(ratio_low) + ", " + Fmt(ratio_high) + "]";
  const bool meets = f.ratio.lower <= ratio_high && f.ratio.upper >= ratio_low;
  const bool inside = f.ratio.lower >= ratio_low && f.ratio.upper <= ratio_high;
  if (TooFewRuns({&point, &other}, f)) return f;
  if (!meets) {
    f.verdict = Verdict::kDoesNotHold;
    f.reason = "the ratio's interval " + Interval(f.ratio) + " lies outside " + band;
  } else if (inside) {
    f.verdict = Verdict::kHolds;
    f.reason = "the ratio's interval " + Interval(f.ratio) + " lies inside " + band;
  } else {
    f.verdict = Verdict::kInconclusive;
    f.reason = "the ratio's interval " + Interval(f.ratio) + " overlaps " + band +
               " but does not lie inside it";
  }
  return f;
}

Finding JudgeAbove(const std::vector<PointSample>& samples, double threshold,
                   const BootstrapOptions& bootstrap) {
  QPOLE_CHECK(!samples.empty());
  Finding f;
  BootstrapOptions b = bootstrap;
  const size_t m = samples.size();
  // The mean's interval at each point: with one point the 95% interval (the
  // summary's where given); with several, one family judged by Holm's
  // step-down at kFamilyAlpha, each point's interval at 1 - its Holm level.
  std::vector<Estimate> intervals;
  std::vector<int> decided(m, 0);
  std::vector<std::string> levels(m);
  for (const PointSample& s : samples) {
    QPOLE_CHECK(!s.values.empty() && AllFinite(s.values));
    f.measured.push_back(Describe(s, b));
    if (m == 1) {
      const Estimate e = s.mean ? *s.mean : StratifiedBootstrapCi(s.values, Aggregate::kMean, b);
      intervals.push_back(e);
      decided[0] = e.lower > threshold ? 1 : e.upper < threshold ? -1 : 0;
    }
    ++b.stream_index;
  }
  if (m > 1) {
    QPOLE_CHECK_GE(b.resamples, 1);
    std::vector<double> points;
    std::vector<std::vector<double>> resamples;
    for (const PointSample& s : samples) {
      // The stratified bootstrap of the mean (one task): each resample draws
      // n runs uniformly with replacement.
      Pcg64 rng = MakeStream(b.seed, Stream::kBootstrap, b.stream_index++);
      const size_t n = s.values.size();
      std::vector<double> means(static_cast<size_t>(b.resamples));
      for (double& mean : means) {
        double sum = 0;
        for (size_t i = 0; i < n; ++i) sum += s.values[rng.UniformInt(n)];
        mean = sum / static_cast<double>(n);
      }
      points.push_back(Mean(s.values));
      resamples.push_back(std::move(means));
    }
    const std::vector<HolmTest> tests = HolmStepDown(points, resamples, threshold);
    for (size_t i = 0; i < m; ++i) {
      intervals.push_back(tests[i].interval);
      decided[i] = tests[i].decided;
      const double confidence = 1.0 - tests[i].step.level;
      levels[i] = ", " + Percent(confidence) + " interval: Holm step " +
                  std::to_string(tests[i].step.rank + 1) + " of " + std::to_string(m);
      f.comparison_lines.push_back(samples[i].label + ": mean " + Fmt(intervals[i].point) + " " +
                                   Interval(intervals[i]) + " vs " + Fmt(threshold) + " (" +
                                   levels[i].substr(2) + ")");
    }
  }
  std::vector<std::string> below, unclear;
  for (size_t i = 0; i < m; ++i) {
    const std::string at =
        m == 1 ? samples[i].label
               : samples[i].label + " (" + Interval(intervals[i]) + levels[i] + ")";
    if (decided[i] < 0) {
      below.push_back(at);
    } else if (decided[i] == 0) {
      unclear.push_back(at);
    }
  }
  const std::string t = Fmt(threshold);
  std::vector<const PointSample*> all;
  for (const PointSample& s : samples) all.push_back(&s);
  if (TooFewRuns(all, f)) return f;
  const std::string adjusted = m > 1 ? " (Holm-adjusted across the " + std::to_string(m) +
                                           " points)"
                                     : "";
  if (!below.empty()) {
    f.verdict = Verdict::kDoesNotHold;
    f.reason = "the mean's interval" + adjusted + " lies below " + t + " for " + below.front();
  } else if (!unclear.empty()) {
    f.verdict = Verdict::kInconclusive;
    f.reason = "the mean's interval" + adjusted + " contains " + t + " for " + unclear.front() +
               (m > 1 ? " (or an earlier Holm step was not significant)" : "");
  } else {
    f.verdict = Verdict::kHolds;
    f.reason = "the mean's interval" + adjusted + " lies above " + t +
               (m > 1 ? " at each point" : "");
  }
  return f;
}

Finding JudgeClaim(const Claim& claim, size_t claim_index, const StudyData* study,
                   const std::vector<std::string>& point_labels) {
  Finding f;
  if (!study) {
    f.reason = "study '" + claim.study + "' was not run";
    return f;
  }
  QPOLE_CHECK_EQ(point_labels.size(), study->points.size());
  auto describe = [](const SettingValues& sel) {
    std::string s;
    for (const auto& [k, v] : sel) s += (s.empty() ? "" : ", ") + k + " = " + v.ToString();
    return s;
  };
  auto find = [&](const SettingValues& sel) -> std::optional<size_t> {
    auto p = study->FindPoint(sel);
    if (!p) f.reason = "no single point of '" + claim.study + "' has " + describe(sel);
    return p;
  };
  auto sample = [&](size_t p) -> std::optional<PointSample> {
    const PointData& point = study->points[p];
    PointSample s{point_labels[p], PointMetricValues(point, claim.metric)};
    if (s.values.empty()) {
      f.reason = "no finished run of " + point_labels[p] + " has metric '" + claim.metric + "'";
      return std::nullopt;
    }
    // The summary's interval, when it summarises these very values.
    const nlohmann::ordered_json& m = point.summary.contains("metrics")
                                          ? point.summary.at("metrics")
                                          : nlohmann::ordered_json();
    if (m.is_object() && m.contains(claim.metric)) {
      const nlohmann::ordered_json& e = m.at(claim.metric);
      if (e.value("n", size_t{0}) == s.values.size() && e.contains("mean") &&
          e.at("mean").is_number() && e.contains("mean_ci") && e.at("mean_ci").is_array() &&
          e.at("mean_ci").size() == 2 && e.at("mean_ci")[0].is_number()) {
        s.mean = Estimate{e.at("mean").get<double>(), e.at("mean_ci")[0].get<double>(),
                          e.at("mean_ci")[1].get<double>()};
      }
    }
    return s;
  };
  BootstrapOptions b;
  b.seed = kFindingsBootstrapSeed;
  b.stream_index = static_cast<uint64_t>(claim_index) << 16;

  switch (claim.kind) {
    case ClaimKind::kBest:
    case ClaimKind::kWorst: {
      auto p = find(claim.point);
      if (!p) return f;
      if (study->points.size() < 2) {
        f.reason = "study '" + claim.study + "' has only one point";
        return f;
      }
      // The compared points: `among` (with `point`), else all, in study order.
      std::vector<size_t> compared;
      std::string left_out;
      if (claim.among.empty()) {
        for (size_t i = 0; i < study->points.size(); ++i) compared.push_back(i);
      } else {
        // A point of `among` that the study lacks (e.g. a component not yet
        // in its variants) is left out, and the verdict says so.
        std::vector<bool> in(study->points.size(), false);
        in[*p] = true;
        for (const SettingValues& sel : claim.among) {
          if (auto q = study->FindPoint(sel)) {
            in[*q] = true;
          } else {
            left_out += (left_out.empty() ? "" : ", ") + describe(sel);
          }
        }
        for (size_t i = 0; i < in.size(); ++i) {
          if (in[i]) compared.push_back(i);
        }
        if (compared.size() < 2) {
          f.reason = "no point of 'among' is in study '" + claim.study + "'";
          return f;
        }
      }
      std::vector<PointSample> all;
      size_t index = 0;
      for (size_t i : compared) {
        auto s = sample(i);
        if (!s) return f;
        if (i == *p) index = all.size();
        all.push_back(*s);
      }
      Finding judged = claim.kind == ClaimKind::kBest
                           ? JudgeBest(all, index, claim.higher_is_better, b)
                           : JudgeWorst(all, index, claim.higher_is_better, b);
      if (!left_out.empty()) {
        judged.reason += " (not in the study, so not compared: " + left_out + ")";
      }
      return judged;
    }
    case ClaimKind::kBetter:
    case ClaimKind::kRatio: {
      auto p = find(claim.point);
      if (!p) return f;
      auto o = find(claim.other);
      if (!o) return f;
      auto sp = sample(*p);
      if (!sp) return f;
      auto so = sample(*o);
      if (!so) return f;
      if (claim.kind == ClaimKind::kBetter) {
        return JudgeBetter(*sp, *so, claim.higher_is_better, b);
      }
      if (!AllFinite(sp->values) || !AllFinite(so->values) ||
          std::any_of(so->values.begin(), so->values.end(), [](double v) { return v <= 0; })) {
        f.reason = "a ratio needs finite values and a positive denominator in every run";
        return f;
      }
      return JudgeRatio(*sp, *so, claim.ratio_low, claim.ratio_high, b);
    }
    case ClaimKind::kAbove: {
      std::vector<PointSample> samples;
      if (!claim.point.empty()) {
        auto p = find(claim.point);
        if (!p) return f;
        auto s = sample(*p);
        if (!s) return f;
        samples.push_back(*s);
      } else {
        for (size_t i = 0; i < study->points.size(); ++i) {
          auto s = sample(i);
          if (!s) return f;
          samples.push_back(*s);
        }
      }
      for (const PointSample& s : samples) {
        if (!AllFinite(s.values)) {
          f.reason = "metric '" + claim.metric + "' is not finite in every run";
          return f;
        }
      }
      return JudgeAbove(samples, claim.threshold, b);
    }
  }
  return f;
}

std::vector<std::string> VerdictRules() {
  const std::string resamples = std::to_string(BootstrapOptions{}.resamples);
  return {
      "Every interval is a stratified bootstrap percentile interval (Agarwal et al. 2021) of " +
          resamples + " resamples, 95% unless stated, with a fixed seed, so the verdicts are "
          "reproducible. A point's mean interval is the one in its study's summary.json.",
      "\"X beats Y\" is judged by the probability of improvement P(X > Y): the chance that a "
      "random run of X scores better than a random run of Y (ties count 1/2). X significantly "
      "beats Y when the interval of P(X > Y) lies above 1/2; Y significantly beats X when it "
      "lies below 1/2.",
      "best: the point is compared with each of the k - 1 other points at once, so the "
      "family-wise error is controlled by Holm-Bonferroni (Holm 1979) at 5%: comparisons are "
      "ranked by bootstrap p-value, the r-th (from 1) is judged by its interval at confidence "
      "1 - 0.05 / (k - r), and once one is not significant none after it is. Holds when the "
      "point significantly beats every other point; does not hold when some other point "
      "significantly beats it; inconclusive otherwise. worst: the same with the roles swapped.",
      "better: holds when the first point significantly beats the second; does not hold when "
      "the second significantly beats the first; inconclusive otherwise.",
      "ratio: from the interval of mean(first) / mean(second) (independent resamples): holds "
      "only when the interval lies inside the claimed range; does not hold when it lies "
      "outside it; inconclusive when it overlaps the range without lying inside.",
      "above: holds when the interval of the mean lies above the threshold (at every point "
      "when the claim names none); does not hold when it lies below at some point; "
      "inconclusive otherwise. At one point that is the 95% interval; at k > 1 points the k "
      "tests are one family, judged by Holm-Bonferroni at 5% as for best: ranked by "
      "bootstrap p-value, the r-th (from 1) by its interval at confidence 1 - 0.05 / "
      "(k - r + 1), and once one is neither above nor below, none after it is decided.",
      "Episodes to reach a 100-episode average (episodes_to_195/475) count a run that never "
      "reached it as infinitely slow.",
      "Every verdict needs at least " + std::to_string(kMinRunsForVerdict) +
          " runs at each compared point; with fewer it is inconclusive (a percentile "
          "bootstrap of 2 or 3 runs is overconfident).",
      "Inconclusive means: not decided at this number of seeds; more seeds (--seeds) may "
      "decide it.",
  };
}

}  // namespace qpole

#include "verdicts/findings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "core/error.h"
#include "core/io.h"
#include "core/portable_math.h"
#include "core/random.h"
#include "studies/aggregate.h"
#include "stats/hypothesis_tests.h"
#include "verdicts/finding_text.h"

namespace qpole {
namespace fs = std::filesystem;

using finding_text::Fmt;
using finding_text::Interval;
using finding_text::Percent;
using finding_text::TooFewRuns;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Values with "better" meaning larger.
std::vector<double> Oriented(const std::vector<double>& values, bool higher_is_better) {
  std::vector<double> out = values;
  if (!higher_is_better) {
    for (double& v : out) v = -v;
  }
  return out;
}

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

// "label: mean 12.3 [10.1, 14.5], n = 10", or for censored values the median
// and how many runs reached, or for diverged runs the median and their count.
std::string Describe(const PointSample& s, const BootstrapOptions& options) {
  const size_t n = s.values.size();
  if (s.diverged > 0) {
    const double median = Median(s.values);
    return s.label + ": median " + Fmt(median) + ", n = " + std::to_string(n) + " (" +
           std::to_string(s.diverged) + " diverged: metric not finite, counted as the worst)";
  }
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

size_t FewestRuns(const std::vector<PointSample>& samples) {
  size_t n = SIZE_MAX;
  for (const PointSample& s : samples) n = std::min(n, s.values.size());
  return n == SIZE_MAX ? 0 : n;
}

std::string PString(const Comparison& c) {
  return "P(" + c.label + ") = " + Fmt(c.probability.point) + " " + Interval(c.probability);
}

// best: samples[index] against all others (higher_is_better as given); worst
// is best with the orientation flipped. The k - 1 superiority tests are one
// family and the k - 1 equivalence tests another, each under Holm's
// step-down at options.alpha, each comparison a Brunner-Munzel test.
Finding JudgeExtreme(const std::vector<PointSample>& samples, size_t index,
                     bool higher_is_better, const JudgeOptions& options, bool best) {
  QPOLE_CHECK_LT(index, samples.size());
  QPOLE_CHECK_GE(samples.size(), size_t{2});
  QPOLE_CHECK(options.alpha > 0 && options.alpha < 0.5);
  Finding f;
  f.alpha = options.alpha;
  const ClaimKind kind = best ? ClaimKind::kBest : ClaimKind::kWorst;
  const double margin = MarginFor(kind, options.margin);
  f.margin = DescribeMargin(kind, options.margin);
  f.seeds = FewestRuns(samples);
  BootstrapOptions b = options.bootstrap;
  for (const PointSample& s : samples) {
    QPOLE_CHECK(!s.values.empty());
    f.measured.push_back(Describe(s, b));
    ++b.stream_index;
  }
  const bool oriented = best ? higher_is_better : !higher_is_better;
  const char* verb = best ? " beats " : " is beaten by ";
  // Every comparison first: Holm needs all p-values before any level.
  std::vector<size_t> others;
  std::vector<StudentizedStatistic> statistics;
  const std::vector<double> xs = Oriented(samples[index].values, oriented);
  for (size_t j = 0; j < samples.size(); ++j) {
    if (j == index) continue;
    others.push_back(j);
    statistics.push_back(BrunnerMunzel(xs, Oriented(samples[j].values, oriented)));
  }
  const std::vector<HolmTest> tests = HolmStepDown(statistics, 0.5, options.alpha, 0.0, 1.0);
  const std::vector<EquivalenceTest> equiv =
      HolmEquivalence(statistics, std::vector<double>(others.size(), 0.5 - margin),
                      std::vector<double>(others.size(), 0.5 + margin), options.alpha, 0.0, 1.0);
  const size_t m = others.size();
  std::vector<std::string> beaten_by, unclear, equivalent;  // labels with P's interval
  double min_lower = 1.0;
  for (size_t i = 0; i < m; ++i) {
    const size_t j = others[i];
    Comparison c;
    c.label = samples[index].label + (best ? " better than " : " worse than ") + samples[j].label;
    c.confidence = 1.0 - tests[i].step.level;
    c.p_value = tests[i].p_value;
    c.probability = tests[i].interval;
    c.equivalence = equiv[i].interval;
    c.equivalence_confidence = 1.0 - 2.0 * equiv[i].step.level;
    c.equivalence_p_value = equiv[i].p_value;
    c.equivalent = equiv[i].equivalent;
    const std::string with_p = samples[j].label + " (P = " + Fmt(c.probability.point) + " " +
                               Interval(c.probability) + ")";
    if (tests[i].decided < 0) {
      beaten_by.push_back(with_p);
    } else if (tests[i].decided == 0) {
      unclear.push_back(with_p);
    }
    if (c.equivalent) {
      equivalent.push_back(samples[j].label + " (P = " + Fmt(c.probability.point) + ", " +
                           Percent(c.equivalence_confidence) + " interval " +
                           Interval(c.equivalence) + ")");
    }
    min_lower = std::min(min_lower, c.probability.lower);
    f.comparison_lines.push_back(
        PString(c) + " (" + Percent(c.confidence) + " interval: Holm step " +
        std::to_string(tests[i].step.rank + 1) + " of " + std::to_string(m) + "); equivalence " +
        Percent(c.equivalence_confidence) + " interval " + Interval(c.equivalence) +
        (c.equivalent ? " inside" : " not inside") + " the margin");
    f.comparisons.push_back(c);
  }
  const std::string& me = samples[index].label;
  std::vector<const PointSample*> all;
  for (const PointSample& s : samples) all.push_back(&s);
  if (TooFewRuns(all, f)) return f;
  if (!beaten_by.empty()) {
    f.verdict = Verdict::kDoesNotHold;
    f.reason = best ? me + " is significantly worse than " + Join(beaten_by)
                    : me + " is significantly better than " + Join(beaten_by);
  } else if (!equivalent.empty()) {
    f.verdict = Verdict::kNoDifference;
    f.reason = me + " is equivalent to " + Join(equivalent) + ": no meaningful difference (" +
               f.margin + "), so it is not meaningfully " + (best ? "better" : "worse") +
               " than every other point";
  } else if (!unclear.empty()) {
    f.verdict = Verdict::kInconclusive;
    f.reason = "no other point is significantly " + std::string(best ? "better" : "worse") +
               " than " + me + ", but its difference from " + Join(unclear) +
               " is not significant (Holm-adjusted interval contains 1/2, or an earlier step "
               "was not significant), nor shown negligible";
  } else {
    f.verdict = Verdict::kHolds;
    f.reason = me + std::string(verb) + "each of the " + std::to_string(m) +
               " other points significantly (Holm-adjusted intervals; lowest lower end " +
               Fmt(min_lower) + " > 1/2)";
  }
  if (f.verdict == Verdict::kInconclusive) {
    // The nearest decision at the observed effects, one test per comparison
    // at this verdict's level / (k - 1) (Bonferroni).
    const double a = f.alpha / static_cast<double>(m);
    const double z2 = NormalQuantile(1.0 - a / 2.0), z1 = NormalQuantile(1.0 - a);
    double holds = 0, refuted = kInf, negligible = kInf;
    for (size_t i = 0; i < m; ++i) {
      const Comparison& c = f.comparisons[i];
      const double se = statistics[i].se;
      const double effect = c.probability.point - 0.5;
      holds = effect > 0 ? std::max(holds, SeedsFor(f.seeds, se, effect, z2)) : kInf;
      if (effect < 0) refuted = std::min(refuted, SeedsFor(f.seeds, se, -effect, z2));
      negligible = std::min(negligible, SeedsFor(f.seeds, se, margin - std::fabs(effect), z1));
    }
    f.seeds_needed = SeedsEstimate(std::min({holds, refuted, negligible}));
  }
  return f;
}

}  // namespace

std::string VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kHolds: return "holds";
    case Verdict::kDoesNotHold: return "does not hold";
    case Verdict::kNoDifference: return "no meaningful difference";
    case Verdict::kInconclusive: return "inconclusive";
    case Verdict::kNotMeasured: return "not measured";
  }
  return "";
}

double MarginFor(ClaimKind kind, const std::optional<double>& margin) {
  if (margin) return *margin;
  switch (kind) {
    case ClaimKind::kBest:
    case ClaimKind::kWorst:
    case ClaimKind::kBetter: return kProbabilityMargin;
    case ClaimKind::kRatio: return kRatioMargin;
    case ClaimKind::kAbove: return kStandardizedMargin;
    case ClaimKind::kRate: return kRateMargin;
  }
  return kProbabilityMargin;
}

std::string DescribeMargin(ClaimKind kind, const std::optional<double>& margin) {
  const double m = MarginFor(kind, margin);
  const std::string source = margin ? " (the claim's margin)" : "";
  switch (kind) {
    case ClaimKind::kBest:
    case ClaimKind::kWorst:
    case ClaimKind::kBetter:
      return "P(X > Y) within 1/2 +- " + Fmt(m) +
             (margin ? source : " (Vargha and Delaney 2000: A = 0.56 is a small effect)");
    case ClaimKind::kRatio:
      return "ratio within [1/" + Fmt(1 + m) + ", " + Fmt(1 + m) + "]" +
             (margin ? source : " (a " + Fmt(100 * m) + "% difference of means)");
    case ClaimKind::kAbove:
      return margin ? "mean within the threshold +- " + Fmt(m) + source
                    : "(mean - threshold) / sd within +- " + Fmt(m) +
                          " (Cohen's small effect d = 0.2)";
    case ClaimKind::kRate:
      return "rate within the threshold (or the other point's rate) +- " + Fmt(m) +
             (margin ? source
                     : " (ten percentage points: about Cohen's small effect h = 0.2 near a "
                       "rate of 1/2)");
  }
  return "";
}

Finding JudgeBest(const std::vector<PointSample>& samples, size_t index, bool higher_is_better,
                  const JudgeOptions& options) {
  return JudgeExtreme(samples, index, higher_is_better, options, true);
}

Finding JudgeWorst(const std::vector<PointSample>& samples, size_t index,
                   bool higher_is_better, const JudgeOptions& options) {
  return JudgeExtreme(samples, index, higher_is_better, options, false);
}

namespace {

// The start of a two-point finding (better, ratio): its level, margin and
// seeds, and both points described, each on the next stream of `b` (left
// at the stream after them).
Finding StartPairFinding(ClaimKind kind, const PointSample& point, const PointSample& other,
                         const JudgeOptions& options, BootstrapOptions& b) {
  Finding f;
  f.alpha = options.alpha;
  f.margin = DescribeMargin(kind, options.margin);
  f.seeds = std::min(point.values.size(), other.values.size());
  f.measured.push_back(Describe(point, b));
  ++b.stream_index;
  f.measured.push_back(Describe(other, b));
  ++b.stream_index;
  return f;
}

}  // namespace

Finding JudgeBetter(const PointSample& point, const PointSample& other, bool higher_is_better,
                    const JudgeOptions& options) {
  QPOLE_CHECK(!point.values.empty() && !other.values.empty());
  QPOLE_CHECK(options.alpha > 0 && options.alpha < 0.5);
  BootstrapOptions b = options.bootstrap;
  Finding f = StartPairFinding(ClaimKind::kBetter, point, other, options, b);
  const double margin = MarginFor(ClaimKind::kBetter, options.margin);
  const StudentizedStatistic test = BrunnerMunzel(Oriented(point.values, higher_is_better),
                                                  Oriented(other.values, higher_is_better));
  const double p = test.point;
  Comparison c;
  c.label = point.label + " better than " + other.label;
  c.confidence = 1.0 - options.alpha;
  c.probability = test.Interval(c.confidence, 0.0, 1.0);
  c.p_value = test.TwoSidedP(0.5);
  c.equivalence_confidence = 1.0 - 2.0 * options.alpha;
  c.equivalence = test.Interval(c.equivalence_confidence, 0.0, 1.0);
  c.equivalence_p_value = std::max(test.PAbove(0.5 - margin), test.PBelow(0.5 + margin));
  c.equivalent = c.equivalence.lower > 0.5 - margin && c.equivalence.upper < 0.5 + margin;
  f.comparison_lines.push_back(PString(c) + " (" + Percent(c.confidence) +
                               " interval); equivalence " + Percent(c.equivalence_confidence) +
                               " interval " + Interval(c.equivalence));
  f.comparisons.push_back(c);
  if (TooFewRuns({&point, &other}, f)) return f;
  const std::string pi = "P = " + Fmt(c.probability.point) + " " + Interval(c.probability);
  if (c.probability.upper < 0.5) {
    f.verdict = Verdict::kDoesNotHold;
    f.reason = other.label + " is significantly better than " + point.label + " (" + pi +
               ", below 1/2)";
  } else if (c.equivalent) {
    f.verdict = Verdict::kNoDifference;
    f.reason = "no meaningful difference: the " + Percent(c.equivalence_confidence) +
               " interval of P, " + Interval(c.equivalence) + ", lies inside the margin (" +
               f.margin + ")";
  } else if (c.probability.lower > 0.5) {
    f.verdict = Verdict::kHolds;
    f.reason = point.label + " is significantly better than " + other.label + " (" + pi +
               ", above 1/2)";
  } else {
    f.verdict = Verdict::kInconclusive;
    f.reason = "the difference is neither significant (" + pi +
               " contains 1/2) nor shown negligible (" + f.margin + ")";
    const double se = test.se;
    const double effect = std::fabs(p - 0.5);
    f.seeds_needed = SeedsEstimate(std::min(
        SeedsFor(f.seeds, se, effect, NormalQuantile(1.0 - f.alpha / 2.0)),
        SeedsFor(f.seeds, se, margin - effect, NormalQuantile(1.0 - f.alpha))));
  }
  return f;
}

Finding JudgeRatio(const PointSample& point, const PointSample& other, double ratio_low,
                   double ratio_high, const JudgeOptions& options) {
  QPOLE_CHECK(!point.values.empty() && !other.values.empty());
  QPOLE_CHECK(AllFinite(point.values) && AllFinite(other.values));
  QPOLE_CHECK_LE(ratio_low, ratio_high);
  QPOLE_CHECK(options.alpha > 0 && options.alpha < 0.5);
  BootstrapOptions b = options.bootstrap;
  Finding f = StartPairFinding(ClaimKind::kRatio, point, other, options, b);
  const double margin = MarginFor(ClaimKind::kRatio, options.margin);
  const double point_ratio = Mean(point.values) / Mean(other.values);
  // The bootstrap-t law of log(ratio), its interval mapped back by exp.
  const std::optional<StudentizedStatistic> log_ratio =
      StudentizedLogRatio(point.values, other.values, b, b.stream_index);
  auto ratio_interval = [&](double confidence) {
    if (!log_ratio) return Estimate{point_ratio, point_ratio, point_ratio};
    const Estimate e = log_ratio->Interval(confidence);
    return Estimate{point_ratio, Exp(e.lower), Exp(e.upper)};
  };
  f.ratio = ratio_interval(1.0 - options.alpha);
  const double band_low = 1.0 / (1.0 + margin), band_high = 1.0 + margin;
  // Equivalence with "no difference" refutes the claim only when the claimed
  // range excludes that band.
  const bool band_applies = ratio_low > band_high || ratio_high < band_low;
  const Estimate eq = ratio_interval(1.0 - 2.0 * options.alpha);
  const bool equivalent = band_applies && eq.lower > band_low && eq.upper < band_high;
  f.measured.push_back("ratio of means " + Fmt(f.ratio.point) + " " + Interval(f.ratio) +
                       (options.alpha == kFamilyAlpha ? std::string()
                                                      : " (" + Percent(1.0 - options.alpha) +
                                                            " interval)"));
  const std::string band = "[" + Fmt(ratio_low) + ", " + Fmt(ratio_high) + "]";
  const bool meets = f.ratio.lower <= ratio_high && f.ratio.upper >= ratio_low;
  const bool inside = f.ratio.lower >= ratio_low && f.ratio.upper <= ratio_high;
  if (TooFewRuns({&point, &other}, f)) return f;
  if (!log_ratio) {
    f.verdict = Verdict::kInconclusive;
    f.reason = "every run of " + point.label + " and of " + other.label +
               " has the same value as the others of its point: without spread no interval "
               "can be formed";
  } else if (equivalent) {
    f.verdict = Verdict::kNoDifference;
    f.reason = "no meaningful difference: the ratio's " + Percent(1.0 - 2.0 * options.alpha) +
               " interval " + Interval(eq) + " lies inside the margin (" + f.margin +
               "), far from the claimed " + band;
  } else if (!meets) {
    f.verdict = Verdict::kDoesNotHold;
    f.reason = "the ratio's interval " + Interval(f.ratio) + " lies outside " + band;
  } else if (inside) {
    f.verdict = Verdict::kHolds;
    f.reason = "the ratio's interval " + Interval(f.ratio) + " lies inside " + band;
  } else {
    f.verdict = Verdict::kInconclusive;
    f.reason = "the ratio's interval " + Interval(f.ratio) + " overlaps " + band +
               " but does not lie inside it";
    // The ratio's standard error by the delta method: r se(log r).
    const double se = point_ratio * log_ratio->se;
    const double z2 = NormalQuantile(1.0 - f.alpha / 2.0);
    const double r = point_ratio;
    double need = r >= ratio_low && r <= ratio_high
                      ? SeedsFor(f.seeds, se, std::min(r - ratio_low, ratio_high - r), z2)
                      : SeedsFor(f.seeds, se, r < ratio_low ? ratio_low - r : r - ratio_high, z2);
    if (band_applies && r > band_low && r < band_high) {
      need = std::min(need, SeedsFor(f.seeds, se, std::min(r - band_low, band_high - r),
                                     NormalQuantile(1.0 - f.alpha)));
    }
    f.seeds_needed = SeedsEstimate(need);
  }
  return f;
}

namespace {

// Per point of an above claim, the statistics its verdict tests: the
// bootstrap-t law of the mean against the threshold and, for equivalence,
// that of the mean inside threshold +- margin (in the metric's units), or by
// default that of the standardised distance (mean - threshold) / sd inside
// +- margin (Cohen's d). A point whose runs have no spread can be judged
// neither way: its statistics get an infinite standard error.
struct AboveStatistics {
  std::vector<StudentizedStatistic> means, distances;
  std::vector<double> lows, highs;  // each distance's equivalence band
  std::vector<bool> spread;         // whether the point's runs have spread
  std::vector<std::string> flat;    // the points without spread, for the reason
};

// The statistics of `samples`, each from its own stream from b.stream_index.
AboveStatistics MeasureAbove(const std::vector<PointSample>& samples, double threshold,
                             double margin, bool in_units, BootstrapOptions b) {
  const size_t m = samples.size();
  AboveStatistics a;
  a.means.resize(m);
  a.distances.resize(m);
  a.lows.resize(m);
  a.highs.resize(m);
  a.spread.resize(m);
  const auto unbounded = [](double point, size_t n) {
    StudentizedStatistic t;
    t.point = point;
    t.se = kInf;
    t.df = static_cast<double>(n - 1);
    return t;
  };
  for (size_t i = 0; i < m; ++i) {
    const PointSample& s = samples[i];
    const size_t n = s.values.size();
    std::optional<StudentizedStatistic> t = StudentizedMean(s.values, b, b.stream_index++);
    a.spread[i] = t.has_value();
    if (!t) a.flat.push_back(s.label + " (every run " + Fmt(s.values.front()) + ")");
    a.means[i] = t ? std::move(*t) : unbounded(Mean(s.values), n);
    if (in_units) {
      a.distances[i] = a.means[i];
      a.lows[i] = threshold - margin;
      a.highs[i] = threshold + margin;
    } else {
      std::optional<StudentizedStatistic> d =
          StudentizedStandardized(s.values, threshold, b, b.stream_index++);
      a.distances[i] = d ? std::move(*d) : unbounded(0.0, n);
      a.lows[i] = -margin;
      a.highs[i] = margin;
    }
  }
  return a;
}

// For an inconclusive above verdict at `seeds` runs per point: the nearest
// decision at the observed effects, one test per point at alpha / m
// (Bonferroni).
std::optional<double> AboveSeedsNeeded(const AboveStatistics& a, size_t seeds, double alpha,
                                       double threshold, double margin, bool in_units) {
  const size_t m = a.means.size();
  const double level = alpha / static_cast<double>(m);
  const double z2 = NormalQuantile(1.0 - level / 2.0), z1 = NormalQuantile(1.0 - level);
  double holds = 0, refuted = kInf, negligible = kInf;
  for (size_t i = 0; i < m; ++i) {
    const double se = a.means[i].se;
    const double effect = a.means[i].point - threshold;
    holds = effect > 0 ? std::max(holds, SeedsFor(seeds, se, effect, z2)) : kInf;
    if (effect < 0) refuted = std::min(refuted, SeedsFor(seeds, se, -effect, z2));
    const StudentizedStatistic& d = a.distances[i];
    const double centre = in_units ? threshold : 0.0;
    negligible =
        std::min(negligible, SeedsFor(seeds, d.se, margin - std::fabs(d.point - centre), z1));
  }
  return SeedsEstimate(std::min({holds, refuted, negligible}));
}

}  // namespace

Finding JudgeAbove(const std::vector<PointSample>& samples, double threshold,
                   const JudgeOptions& options) {
  QPOLE_CHECK(!samples.empty());
  QPOLE_CHECK(options.alpha > 0 && options.alpha < 0.5);
  Finding f;
  f.alpha = options.alpha;
  const bool in_units = options.margin.has_value();
  const double margin = MarginFor(ClaimKind::kAbove, options.margin);
  f.margin = DescribeMargin(ClaimKind::kAbove, options.margin);
  f.seeds = FewestRuns(samples);
  BootstrapOptions b = options.bootstrap;
  const size_t m = samples.size();
  for (const PointSample& s : samples) {
    QPOLE_CHECK(!s.values.empty() && AllFinite(s.values));
    f.measured.push_back(Describe(s, b));
    ++b.stream_index;
  }
  std::vector<const PointSample*> all;
  for (const PointSample& s : samples) all.push_back(&s);
  if (TooFewRuns(all, f)) return f;
  const AboveStatistics a = MeasureAbove(samples, threshold, margin, in_units, b);
  const std::vector<HolmTest> tests = HolmStepDown(a.means, threshold, options.alpha);
  const std::vector<EquivalenceTest> equiv =
      HolmEquivalence(a.distances, a.lows, a.highs, options.alpha);
  std::vector<std::string> below, unclear, equivalent;
  for (size_t i = 0; i < m; ++i) {
    const Estimate& e = tests[i].interval;
    const std::string level =
        Percent(1.0 - tests[i].step.level) + " interval" +
        (m > 1 ? ": Holm step " + std::to_string(tests[i].step.rank + 1) + " of " +
                     std::to_string(m)
               : "");
    f.comparison_lines.push_back(samples[i].label + ": mean " + Fmt(e.point) + " " +
                                 Interval(e) + " vs " + Fmt(threshold) + " (" + level + ")");
    // What was measured is the interval the verdict judged, at its level
    // (Holm's step of this look's alpha), not the summary's 95% one.
    if (a.spread[i]) {
      f.measured[i] = samples[i].label + ": mean " + Fmt(e.point) + " " + Interval(e) + " (" +
                      level + "), n = " + std::to_string(samples[i].values.size());
    }
    const std::string at = samples[i].label + " (" + Interval(e) + ", " + level + ")";
    if (tests[i].decided < 0) {
      below.push_back(at);
    } else if (tests[i].decided == 0) {
      unclear.push_back(at);
    }
    if (equiv[i].equivalent) {
      equivalent.push_back(samples[i].label + " (" +
                           (in_units ? "mean's " : "(mean - threshold) / sd's ") +
                           Percent(1.0 - 2.0 * equiv[i].step.level) + " interval " +
                           Interval(equiv[i].interval) + " inside (" + Fmt(a.lows[i]) + ", " +
                           Fmt(a.highs[i]) + "))");
    }
  }
  const std::string t = Fmt(threshold);
  const std::string adjusted = m > 1 ? " (Holm-adjusted across the " + std::to_string(m) +
                                           " points)"
                                     : "";
  if (!below.empty()) {
    f.verdict = Verdict::kDoesNotHold;
    f.reason = "the mean's interval" + adjusted + " lies below " + t + " for " + below.front();
  } else if (!equivalent.empty()) {
    f.verdict = Verdict::kNoDifference;
    f.reason = "no meaningful difference from " + t + " at " + equivalent.front() + " (" +
               f.margin + ")";
  } else if (!unclear.empty()) {
    f.verdict = Verdict::kInconclusive;
    f.reason = "the mean's interval" + adjusted + " contains " + t + " for " + unclear.front() +
               (m > 1 ? " (or an earlier Holm step was not significant)" : "") +
               ", and it is not shown to be within the margin";
    if (!a.flat.empty()) {
      f.reason += "; no interval at " + Join(a.flat) +
                  ": runs without spread bound no mean (more seeds will)";
    }
    f.seeds_needed = AboveSeedsNeeded(a, f.seeds, f.alpha, threshold, margin, in_units);
  } else {
    f.verdict = Verdict::kHolds;
    f.reason = "the mean's interval" + adjusted + " lies above " + t +
               (m > 1 ? " at each point" : "");
  }
  return f;
}

std::string ReportErrorStatement(size_t claims) {
  const std::string a = FormatShort(100 * kFamilyAlpha) + " %";
  return "Errors are controlled per claim: each claim's chance of a wrong \"holds\", of a "
         "wrong \"does not hold\" and of a wrong \"no meaningful difference\" is each at most " +
         a + " over all its looks. Nothing here covers the " + std::to_string(claims) +
         " claims together: were every claim's truth at its least favourable point, about " +
         FormatShort(static_cast<double>(claims) * kFamilyAlpha) +
         " of them would be expected to get a wrong verdict of one kind (" +
         std::to_string(claims) + " x " + FormatShort(kFamilyAlpha) +
         ", by linearity of expectation, whatever the dependence between claims). Read the "
         "verdicts one claim at a time, not as one test of the whole report. The bounds are "
         "measured by simulation on returns bounded by the time limit; a mean or a ratio of "
         "means of a metric without bounds (a time, a loss) can have no such guarantee at a "
         "fixed number of seeds (Bahadur and Savage 1956), and on skewed ones a wrong \"does "
         "not hold\" was measured at up to 4.3 % (docs/statistics.md).";
}

std::vector<std::string> VerdictRules() {
  const std::string resamples = std::to_string(BootstrapOptions{}.resamples);
  return {
      "P(X > Y) is judged by Brunner and Munzel (2000)'s test: the fraction of pairs of runs "
      "in which X scores higher (ties count 1/2), its variance from each run's placement "
      "among the other point's runs, and a t law with Satterthwaite's degrees of freedom. "
      "Each point's placements get two pseudo-observations, one at 0 and one at 1, before "
      "their variance is taken (after Agresti and Caffo 2000), so that runs tied at 500 or "
      "a few seeds without spread never give an interval of width 0. Means (above) and "
      "ratios of means (ratio) are judged by studentized bootstrap (bootstrap-t) intervals "
      "of " + resamples + " resamples (Hall 1988), with a fixed seed; a point whose runs are "
      "all equal gets no interval. A point's mean interval in the measured lines is the "
      "percentile interval of its study's summary.json (Agarwal et al. 2021).",
      "Four verdicts: holds; does not hold (the opposite is significant); no meaningful "
      "difference (the effect is shown to lie inside the claim's equivalence margin: two "
      "one-sided tests, Schuirmann 1987, Lakens 2017: the 1 - 2 alpha interval inside the "
      "margin); inconclusive (none of these at the seeds run).",
      "\"X beats Y\" is judged by the probability of improvement P(X > Y): the chance that a "
      "random run of X scores better than a random run of Y (ties count 1/2). X significantly "
      "beats Y when the interval of P(X > Y) lies above 1/2; Y significantly beats X when it "
      "lies below 1/2. The default margin is |P - 1/2| < 0.06: Vargha and Delaney (2000) call "
      "A = 0.56 a small effect.",
      "best: the point is compared with each of the k - 1 other points at once, so each family "
      "of k - 1 tests (superiority, equivalence) is held at 5% by Holm-Bonferroni (Holm 1979): "
      "tests are ranked by bootstrap p-value, the r-th (from 1) is judged at level "
      "0.05 / (k - r), and once one is not significant none after it is. Does not hold when "
      "some other point significantly beats the point; no meaningful difference when the "
      "point is equivalent to some other point (then it is not meaningfully better than all "
      "of them); holds when it significantly beats every other point; inconclusive otherwise. "
      "worst: the same with the roles swapped.",
      "better: does not hold when the second point significantly beats the first; no "
      "meaningful difference when they are equivalent; holds when the first significantly "
      "beats the second; inconclusive otherwise.",
      "ratio: from the bootstrap-t interval of mean(first) / mean(second) (on the log scale, "
      "independent resamples): no "
      "meaningful difference when its 1 - 2 alpha interval lies inside [1/1.1, 1.1] (default "
      "margin 10%; only for a claimed range that excludes it); holds when the interval lies "
      "inside the claimed range; does not hold when it lies outside it; inconclusive "
      "otherwise.",
      "above: does not hold when the mean's interval lies below the threshold at some point; "
      "no meaningful difference when the mean is equivalent to the threshold at some point "
      "(by default the bootstrap-t interval of (mean - threshold) / sd inside +- 0.2, Cohen's "
      "small effect; a claim may give a margin in the metric's units); holds when "
      "it lies above at every point (every point of the study when the claim names none); "
      "inconclusive otherwise. At k > 1 points each family of k tests is judged by "
      "Holm-Bonferroni as for best.",
      "rate: how often runs reach a value (`at`: metric >= at, or <= at where lower is "
      "better; a diverged run never reaches), judged on counts. Against a threshold, by "
      "Clopper and Pearson (1934)'s exact interval of the fraction reaching; against another "
      "point, by Newcombe (1998)'s hybrid score interval (method 10, from Wilson 1927 score "
      "intervals) of the difference of the two fractions, against 0. Does not hold when the "
      "interval lies below the threshold (below 0); no meaningful difference when its 1 - 2 "
      "alpha interval lies inside the threshold +- 0.1 (+- 0.1 for a difference; ten "
      "percentage points, about Cohen's small effect h = 0.2 near 1/2; a claim may set its "
      "own margin); holds when it lies above; inconclusive otherwise. Ten runs that all "
      "reach have an interval like any other count (10 of 10: [0.69, 1] at 95%).",
      "Episodes to reach a 100-episode average (episodes_to_195/475) count a run that never "
      "reached it as infinitely slow. A run whose metric is not finite (it diverged) counts "
      "as the worst run in best, worst and better, and leaves ratio and above claims not "
      "measured; the measured lines count such runs.",
      "Every verdict needs at least " + std::to_string(kMinRunsForVerdict) +
          " runs at each compared point; with fewer it is inconclusive.",
      "With seeds chosen by the data (--decide), each look judges every undecided claim at "
      "that look's share of alpha; a verdict, once reached, is kept, and the seeds it took "
      "are shown. For a claim still inconclusive at the last look, the seeds a decision "
      "would need are estimated from the observed effect and spread (normal approximation, "
      "one test per comparison at that look's level, Bonferroni across the comparisons): an "
      "estimate, not a promise.",
  };
}

}  // namespace qpole

// JudgeRateThreshold and JudgeRateDifference (verdicts/findings.h): the
// rate claims, judged on counts of runs reaching a value.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "core/error.h"
#include "stats/hypothesis_tests.h"
#include "verdicts/finding_text.h"
#include "verdicts/findings.h"

namespace qpole {

using finding_text::Fmt;
using finding_text::Interval;
using finding_text::Percent;
using finding_text::TooFewRuns;

namespace {

// How many of `s`'s runs reach `at`: metric >= at, or <= at where lower is
// better (a diverged run, -inf or +inf on the worse side, never does).
size_t Reached(const PointSample& s, double at, bool higher_is_better) {
  size_t n = 0;
  for (double v : s.values) n += (higher_is_better ? v >= at : v <= at) ? 1 : 0;
  return n;
}

// "18 of 20 (90%)", "2 of 3 (66.7%)".
std::string Count(size_t reached, size_t n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f",
                100.0 * static_cast<double>(reached) / static_cast<double>(n));
  std::string pct = buf;
  if (pct.size() > 2 && pct.compare(pct.size() - 2, 2, ".0") == 0) pct.resize(pct.size() - 2);
  return std::to_string(reached) + " of " + std::to_string(n) + " (" + pct + "%)";
}

// ">= 475", "<= 100": `at` as the claim gives it.
std::string Reach(double at, bool higher_is_better) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", at);
  return (higher_is_better ? ">= " : "<= ") + std::string(buf);
}

// A proportion's standard error for the seeds-needed estimate: the normal
// approximation at the Laplace-smoothed rate (x + 1) / (n + 2), so that 10 of
// 10 (rate 1, no spread) still has one.
double RateStandardError(size_t reached, size_t n) {
  const double p = (static_cast<double>(reached) + 1.0) / (static_cast<double>(n) + 2.0);
  return std::sqrt(p * (1.0 - p) / static_cast<double>(n));
}

// The verdict of a rate claim from its two intervals of `effect` (the rate,
// or the difference of rates) against `null_value` (the threshold, or 0):
// `test` at 1 - alpha, `equivalence` at 1 - 2 alpha; then, inconclusive,
// the normal-approximation estimate of the seeds a decision would need.
void DecideRate(const Estimate& test, const Estimate& equivalence, double null_value,
                double margin, double se, const std::string& what, const std::string& against,
                Finding& f) {
  const double low = null_value - margin, high = null_value + margin;
  const std::string level = what + " has the " + Percent(1.0 - f.alpha) + " interval " +
                            Interval(test);
  if (test.upper < null_value) {
    f.verdict = Verdict::kDoesNotHold;
    f.reason = level + ", below " + against;
  } else if (equivalence.lower > low && equivalence.upper < high) {
    f.verdict = Verdict::kNoDifference;
    f.reason = "no meaningful difference: " + what + " has the " +
               Percent(1.0 - 2.0 * f.alpha) + " interval " + Interval(equivalence) +
               ", inside " + against + " +- " + Fmt(margin) + " (" + f.margin + ")";
  } else if (test.lower > null_value) {
    f.verdict = Verdict::kHolds;
    f.reason = level + ", above " + against;
  } else {
    f.verdict = Verdict::kInconclusive;
    f.reason = level + ", which contains " + against +
               " and is not shown to lie within the margin (" + f.margin + ")";
    const double effect = std::fabs(test.point - null_value);
    f.seeds_needed = SeedsEstimate(
        std::min(SeedsFor(f.seeds, se, effect, NormalQuantile(1.0 - f.alpha / 2.0)),
                 SeedsFor(f.seeds, se, margin - effect, NormalQuantile(1.0 - f.alpha))));
  }
}

}  // namespace

Finding JudgeRateThreshold(const PointSample& point, double at, double threshold,
                           bool higher_is_better, const JudgeOptions& options) {
  QPOLE_CHECK(!point.values.empty());
  QPOLE_CHECK(threshold > 0 && threshold < 1);
  QPOLE_CHECK(options.alpha > 0 && options.alpha < 0.5);
  Finding f;
  f.alpha = options.alpha;
  f.margin = DescribeMargin(ClaimKind::kRate, options.margin);
  const double margin = MarginFor(ClaimKind::kRate, options.margin);
  const size_t n = point.values.size();
  f.seeds = n;
  const size_t x = Reached(point, at, higher_is_better);
  // Two one-sided tests at alpha / 2 each for holds and does not hold (the
  // 1 - alpha interval), at alpha each for equivalence (1 - 2 alpha), as
  // for the other kinds.
  f.rate_confidence = 1.0 - options.alpha;
  f.rate = ClopperPearsonInterval(x, n, f.rate_confidence);
  const Estimate eq = ClopperPearsonInterval(x, n, 1.0 - 2.0 * options.alpha);
  const std::string reach = Reach(at, higher_is_better);
  f.measured.push_back(point.label + ": " + Count(x, n) + " reach " + reach + ", " +
                       Percent(f.rate_confidence) + " interval " + Interval(f.rate) +
                       " (Clopper-Pearson)" +
                       (point.diverged ? ", " + std::to_string(point.diverged) +
                                             " diverged (counted as not reaching)"
                                       : std::string()));
  f.comparison_lines.push_back(
      "rate " + Fmt(f.rate.point) + " " + Interval(f.rate) + " vs " + Fmt(threshold) + " (" +
      Percent(f.rate_confidence) + " interval); equivalence " +
      Percent(1.0 - 2.0 * options.alpha) + " interval " + Interval(eq) +
      (eq.lower > threshold - margin && eq.upper < threshold + margin ? " inside" : " not inside") +
      " " + Fmt(threshold) + " +- " + Fmt(margin));
  if (TooFewRuns({&point}, f)) return f;
  DecideRate(f.rate, eq, threshold, margin, RateStandardError(x, n),
             "the rate of runs reaching " + reach + " at " + point.label, Fmt(threshold), f);
  return f;
}

Finding JudgeRateDifference(const PointSample& point, const PointSample& other, double at,
                            bool higher_is_better, const JudgeOptions& options) {
  QPOLE_CHECK(!point.values.empty() && !other.values.empty());
  QPOLE_CHECK(options.alpha > 0 && options.alpha < 0.5);
  Finding f;
  f.alpha = options.alpha;
  f.margin = DescribeMargin(ClaimKind::kRate, options.margin);
  const double margin = MarginFor(ClaimKind::kRate, options.margin);
  const size_t n1 = point.values.size(), n2 = other.values.size();
  f.seeds = std::min(n1, n2);
  const size_t x1 = Reached(point, at, higher_is_better);
  const size_t x2 = Reached(other, at, higher_is_better);
  f.rate_confidence = 1.0 - options.alpha;
  f.rate = NewcombeDifferenceInterval(x1, n1, x2, n2, f.rate_confidence);
  const Estimate eq = NewcombeDifferenceInterval(x1, n1, x2, n2, 1.0 - 2.0 * options.alpha);
  const std::string reach = Reach(at, higher_is_better);
  const std::string level = Percent(f.rate_confidence) + " interval ";
  for (const auto& [s, x] : {std::pair{&point, x1}, std::pair{&other, x2}}) {
    const size_t n = s->values.size();
    f.measured.push_back(s->label + ": " + Count(x, n) + " reach " + reach + ", " +
                         level + Interval(WilsonInterval(x, n, f.rate_confidence)) +
                         " (Wilson)" +
                         (s->diverged ? ", " + std::to_string(s->diverged) +
                                            " diverged (counted as not reaching)"
                                      : std::string()));
  }
  f.measured.push_back("difference of rates " + Fmt(f.rate.point) + ", " + level +
                       Interval(f.rate) + " (Newcombe's hybrid score)");
  f.comparison_lines.push_back(
      "rate(" + point.label + ") - rate(" + other.label + ") = " + Fmt(f.rate.point) + " " +
      Interval(f.rate) + " (" + Percent(f.rate_confidence) + " interval); equivalence " +
      Percent(1.0 - 2.0 * options.alpha) + " interval " + Interval(eq) +
      (eq.lower > -margin && eq.upper < margin ? " inside" : " not inside") + " +- " +
      Fmt(margin));
  if (TooFewRuns({&point, &other}, f)) return f;
  const double se1 = RateStandardError(x1, n1), se2 = RateStandardError(x2, n2);
  DecideRate(f.rate, eq, 0.0, margin, std::sqrt(se1 * se1 + se2 * se2),
             "the difference of the rates of runs reaching " + reach + " (" + point.label +
                 " minus " + other.label + ")",
             "0", f);
  return f;
}

}  // namespace qpole

// JudgeClaim (verdicts/findings.h): a claim's points read from its study,
// then judged by the verdict on plain samples that its kind names.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/error.h"
#include "core/io.h"
#include "studies/aggregate.h"
#include "verdicts/findings.h"

namespace qpole {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool AllFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// "tabular.alpha = 0.5, dqn.gamma = 0.99".
std::string DescribeSelector(const SettingValues& sel) {
  std::string s;
  for (const auto& [k, v] : sel) s += (s.empty() ? "" : ", ") + k + " = " + v.ToString();
  return s;
}

// The mean with its interval that the study's summary.json has for `metric`
// at `point`, when it summarises exactly `runs` runs; else nullopt.
std::optional<Estimate> SummaryMean(const PointData& point, const std::string& metric,
                                    size_t runs) {
  const nlohmann::ordered_json& m = point.summary.contains("metrics")
                                        ? point.summary.at("metrics")
                                        : nlohmann::ordered_json();
  if (!m.is_object() || !m.contains(metric)) return std::nullopt;
  const nlohmann::ordered_json& e = m.at(metric);
  if (e.value("n", size_t{0}) == runs && e.contains("mean") && e.at("mean").is_number() &&
      e.contains("mean_ci") && e.at("mean_ci").is_array() && e.at("mean_ci").size() == 2 &&
      e.at("mean_ci")[0].is_number()) {
    return Estimate{e.at("mean").get<double>(), e.at("mean_ci")[0].get<double>(),
                    e.at("mean_ci")[1].get<double>()};
  }
  return std::nullopt;
}

// A claim's points in its study, as one judgement reads them (JudgeClaim).
// A lookup that fails says why in `missing`: the claim is then not measured.
struct ClaimPoints {
  const Claim& claim;
  const StudyData& study;
  const std::vector<std::string>& labels;  // one per point of the study
  size_t seed_limit;                       // runs with a lower seed index count
  std::string missing;

  // The point `sel` selects; nullopt when none or several do.
  std::optional<size_t> Find(const SettingValues& sel) {
    auto p = study.FindPoint(sel);
    if (!p) missing = "no single point of '" + claim.study + "' has " + DescribeSelector(sel);
    return p;
  }

  // Point `p`'s values of the claim's metric, a diverged run counted as the
  // worst outcome of a rank-based comparison; nullopt when it has no finished
  // run with the metric, or diverged runs in a mean-based claim.
  std::optional<PointSample> Sample(size_t p) {
    // A rate counts a diverged run as one that does not reach, as the rank-
    // based kinds count it as the worst.
    const bool rank_based = claim.kind == ClaimKind::kBest || claim.kind == ClaimKind::kWorst ||
                            claim.kind == ClaimKind::kBetter || claim.kind == ClaimKind::kRate;
    const PointData& point = study.points[p];
    const PointMetric pm = PointMetricSample(point, claim.metric, seed_limit);
    PointSample s{labels[p], pm.values};
    s.diverged = pm.diverged;
    if (pm.diverged > 0 && !rank_based) {
      missing = std::to_string(pm.diverged) + " run(s) of " + labels[p] + " diverged (metric '" +
                claim.metric + "' not finite), which a " + ClaimKindName(claim.kind) +
                " claim, built on means, cannot use";
      return std::nullopt;
    }
    for (size_t i = 0; i < pm.diverged; ++i) {
      s.values.push_back(claim.higher_is_better ? -kInf : kInf);
    }
    if (s.values.empty()) {
      missing = "no finished run of " + labels[p] + " has metric '" + claim.metric + "'";
      return std::nullopt;
    }
    // The summary's interval, when it summarises these very values.
    if (pm.diverged == 0) s.mean = SummaryMean(point, claim.metric, s.values.size());
    return s;
  }
};

// How JudgeClaim judges look `look` of claim `claim_index`: at `alpha`, with
// the claim's margin, on bootstrap streams of its own.
JudgeOptions ClaimJudgeOptions(const Claim& claim, size_t claim_index, double alpha,
                               size_t look) {
  JudgeOptions o;
  o.alpha = alpha;
  o.margin = claim.margin;
  o.bootstrap.seed = kFindingsBootstrapSeed;
  o.bootstrap.stream_index = (static_cast<uint64_t>(claim_index) << 16) +
                             (static_cast<uint64_t>(look) << 10);
  return o;
}

// The points a best or worst claim compares, in study order: `point` (index
// `point`) and those of `among`, or every point when `among` is empty. A
// point of `among` that the study lacks (e.g. a component not yet in its
// variants) is left out and named in `left_out`.
std::vector<size_t> ComparedPoints(const Claim& claim, const StudyData& study, size_t point,
                                   std::string& left_out) {
  std::vector<size_t> compared;
  if (claim.among.empty()) {
    for (size_t i = 0; i < study.points.size(); ++i) compared.push_back(i);
    return compared;
  }
  std::vector<bool> in(study.points.size(), false);
  in[point] = true;
  for (const SettingValues& sel : claim.among) {
    if (auto q = study.FindPoint(sel)) {
      in[*q] = true;
    } else {
      left_out += (left_out.empty() ? "" : ", ") + DescribeSelector(sel);
    }
  }
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i]) compared.push_back(i);
  }
  return compared;
}

// best, worst: JudgeBest or JudgeWorst over the compared points.
std::optional<Finding> JudgeExtremeClaim(ClaimPoints& points, const JudgeOptions& options) {
  const Claim& claim = points.claim;
  auto p = points.Find(claim.point);
  if (!p) return std::nullopt;
  if (points.study.points.size() < 2) {
    points.missing = "study '" + claim.study + "' has only one point";
    return std::nullopt;
  }
  std::string left_out;
  const std::vector<size_t> compared = ComparedPoints(claim, points.study, *p, left_out);
  if (compared.size() < 2) {
    points.missing = "no point of 'among' is in study '" + claim.study + "'";
    return std::nullopt;
  }
  std::vector<PointSample> all;
  size_t index = 0;
  for (size_t i : compared) {
    auto s = points.Sample(i);
    if (!s) return std::nullopt;
    if (i == *p) index = all.size();
    all.push_back(*s);
  }
  Finding judged = claim.kind == ClaimKind::kBest
                       ? JudgeBest(all, index, claim.higher_is_better, options)
                       : JudgeWorst(all, index, claim.higher_is_better, options);
  if (!left_out.empty()) {
    judged.reason += " (not in the study, so not compared: " + left_out + ")";
  }
  return judged;
}

// better, ratio: JudgeBetter or JudgeRatio of `point` against `other`.
std::optional<Finding> JudgePairClaim(ClaimPoints& points, const JudgeOptions& options) {
  const Claim& claim = points.claim;
  auto p = points.Find(claim.point);
  if (!p) return std::nullopt;
  auto o = points.Find(claim.other);
  if (!o) return std::nullopt;
  auto sp = points.Sample(*p);
  if (!sp) return std::nullopt;
  auto so = points.Sample(*o);
  if (!so) return std::nullopt;
  if (claim.kind == ClaimKind::kBetter) {
    return JudgeBetter(*sp, *so, claim.higher_is_better, options);
  }
  const auto positive = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return x > 0; });
  };
  if (!AllFinite(sp->values) || !AllFinite(so->values) || !positive(sp->values) ||
      !positive(so->values)) {
    points.missing = "a ratio's interval (of the log of the ratio of means) needs finite, "
                     "positive values in every run of both points";
    return std::nullopt;
  }
  return JudgeRatio(*sp, *so, claim.ratio_low, claim.ratio_high, options);
}

// above: JudgeAbove at `point`, or at every point when the claim names none.
std::optional<Finding> JudgeAboveClaim(ClaimPoints& points, const JudgeOptions& options) {
  const Claim& claim = points.claim;
  std::vector<PointSample> samples;
  if (!claim.point.empty()) {
    auto p = points.Find(claim.point);
    if (!p) return std::nullopt;
    auto s = points.Sample(*p);
    if (!s) return std::nullopt;
    samples.push_back(*s);
  } else {
    for (size_t i = 0; i < points.study.points.size(); ++i) {
      auto s = points.Sample(i);
      if (!s) return std::nullopt;
      samples.push_back(*s);
    }
  }
  for (const PointSample& s : samples) {
    if (!AllFinite(s.values)) {
      points.missing = "metric '" + claim.metric + "' is not finite in every run";
      return std::nullopt;
    }
  }
  return JudgeAbove(samples, claim.threshold, options);
}

// rate: JudgeRateThreshold at `point`, or JudgeRateDifference of `point`
// against `other` when the claim names one.
std::optional<Finding> JudgeRateClaim(ClaimPoints& points, const JudgeOptions& options) {
  const Claim& claim = points.claim;
  auto p = points.Find(claim.point);
  if (!p) return std::nullopt;
  auto sp = points.Sample(*p);
  if (!sp) return std::nullopt;
  if (claim.other.empty()) {
    return JudgeRateThreshold(*sp, claim.at, claim.threshold, claim.higher_is_better, options);
  }
  auto o = points.Find(claim.other);
  if (!o) return std::nullopt;
  auto so = points.Sample(*o);
  if (!so) return std::nullopt;
  return JudgeRateDifference(*sp, *so, claim.at, claim.higher_is_better, options);
}

}  // namespace

Finding JudgeClaim(const Claim& claim, size_t claim_index, const StudyData* study,
                   const std::vector<std::string>& point_labels, size_t seed_limit,
                   double alpha, size_t look) {
  Finding not_measured;
  not_measured.alpha = alpha;
  not_measured.margin = DescribeMargin(claim.kind, claim.margin);
  if (!study) {
    not_measured.reason = "study '" + claim.study + "' was not run";
    return not_measured;
  }
  QPOLE_CHECK_EQ(point_labels.size(), study->points.size());
  ClaimPoints points{claim, *study, point_labels, seed_limit, {}};
  const JudgeOptions options = ClaimJudgeOptions(claim, claim_index, alpha, look);
  std::optional<Finding> judged;
  switch (claim.kind) {
    case ClaimKind::kBest:
    case ClaimKind::kWorst: judged = JudgeExtremeClaim(points, options); break;
    case ClaimKind::kBetter:
    case ClaimKind::kRatio: judged = JudgePairClaim(points, options); break;
    case ClaimKind::kAbove: judged = JudgeAboveClaim(points, options); break;
    case ClaimKind::kRate: judged = JudgeRateClaim(points, options); break;
  }
  if (judged) return std::move(*judged);
  not_measured.reason = points.missing;
  return not_measured;
}

uint64_t ClaimStreamIndex(const Claim& claim) { return Crc32c(claim.id); }

}  // namespace qpole

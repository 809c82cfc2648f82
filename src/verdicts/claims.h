// The seed report's findings as data: a claim (configs/claims.toml)
// compares grid points of one study on one metric. LoadClaims reads a
// claims file and CheckClaimsFitStudy checks its claims against a study
// before anything runs; verdicts/findings.h judges them.
#ifndef QPOLE_VERDICTS_CLAIMS_H_
#define QPOLE_VERDICTS_CLAIMS_H_

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "studies/study_data.h"

namespace qpole {

enum class ClaimKind { kBest, kWorst, kBetter, kRatio, kAbove, kRate };

// "best", "worst", "better", "ratio", "above", "rate" (as in claims.toml).
std::string ClaimKindName(ClaimKind kind);

// One claim of the seed report (see configs/claims.toml for the fields).
struct Claim {
  std::string id;
  std::string text;
  std::string figure;  // the figure of `source` it comes from; "" none
  // Who makes the claim, as a reader would look it up ("the seed report",
  // "Hessel et al. 2018"); "" not said.
  std::string source;
  std::string study;
  std::string metric;
  bool higher_is_better = true;
  ClaimKind kind = ClaimKind::kBest;
  SettingValues point;  // best/worst/above/rate: the point; better/ratio: the first
  // better/ratio: the second point; rate: the point whose rate `point`'s
  // must exceed (two-sample; empty: one-sample, against `threshold`).
  SettingValues other;
  // best/worst: the points `point` is compared with (it is one of them or
  // added); empty = every point of the study. Those the study lacks are left
  // out of the comparison, and the verdict's reason names them.
  std::vector<SettingValues> among;
  double ratio = 2.0, ratio_low = 2.0, ratio_high = 2.0;  // ratio
  // above: the mean's threshold; rate (one-sample): the fraction of runs,
  // in (0, 1), that the rate must exceed.
  double threshold = 0.0;
  // rate: the metric value that counts as reaching: a run reaches when its
  // metric is >= at (<= at where lower is better; a diverged run never does).
  double at = 0.0;
  // The equivalence margin (`margin` in claims.toml): best/worst/better the
  // largest |P(X > Y) - 1/2| that counts as no difference; ratio the largest
  // |ratio - 1| (as [1 / (1 + m), 1 + m]); above the largest |mean -
  // threshold|, in the metric's units; rate the largest |rate - threshold|
  // or |rate difference|, in (0, 1). nullopt: the kind's default.
  std::optional<double> margin;
  std::string note;
  // Where LoadClaims read it, for messages: its table ("claim[2]") and the
  // FILE:LINE of the table and of each key given ("" key: the table).
  // Empty for a claim made in code.
  std::string table;
  std::map<std::string, std::string> where;
};

// Reads a claims file. Throws Error naming the file, the claim and the key
// for invalid TOML, an unknown key, a missing id/text/study/metric/kind, a
// duplicate id, an unknown kind or `better`, a kind that lacks `point` or
// `other`, `among` on a kind other than best/worst or with fewer than two
// points, or a ratio range that does not hold ratio_low <= ratio <=
// ratio_high with ratio_low > 0, a ratio claim that gives `ratio` without a
// range (a single value can never hold), or a margin that is not positive
// (best/worst/better: in (0, 0.5); rate: in (0, 1)); and for rate, a
// missing `at` (refused on other kinds), both or neither of `threshold`
// and `other`, or a threshold outside (0, 1).
struct ClaimsFileOptions {
  // Whether each claim must name its `study`: yes for `qpole report`,
  // reproduce and --decide, which match claims to studies by it; no for
  // `qpole judge`, whose claims all concern one values file (a claim
  // without it gets study "").
  bool require_study = true;
};
std::vector<Claim> LoadClaims(const std::filesystem::path& file,
                              const ClaimsFileOptions& options = {});

// Checks, before anything runs, the claims about `study` (those whose
// `study` is its name; the others are left alone) against what it has:
// `study` is PlannedStudyData of a study about to run or LoadStudyData of a
// study directory. Throws Error naming the claim's file, line and key, for
// the first claim whose `point` or `other` selects no single point (naming
// the points the study has, the nearest first, or the nearest config key
// when the selector's key is in no point), whose `among` leaves fewer than
// two points (a point of `among` the study lacks is left out, as
// JudgeClaim does), a best or worst claim on a one-point study, or a metric
// the study does not record at a point it compares: recorded means present
// in a finished run's summary.json, or, at a point with no finished run, a
// standard metric (studies/study.h; eval_mean needs eval.episodes > 0,
// eval_auc dqn.eval_every > 0) or one of the study's `metrics`.
// Used by qpole sweep --decide, qpole reproduce (with and without --decide),
// qpole report and their Python forms, so that a typo in a claim never costs
// a study's training.
void CheckClaimsFitStudy(const std::vector<Claim>& claims, const StudyData& study);

}  // namespace qpole

#endif  // QPOLE_VERDICTS_CLAIMS_H_

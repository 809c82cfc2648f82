// Successive halving (SH), as pure functions: Li et al. 2017, "Hyperband: A
// Novel Bandit-Based Approach to Hyperparameter Optimization" (JMLR 18;
// Algorithm 1's inner loop). n configs are trained with a small budget, the
// best floor(n / eta) are promoted to eta times the budget, and so on up to
// the full budget; the best of the last rung is the result. The evaluation
// of a rung is the caller's (tuning/tune.h trains studies).
#ifndef QPOLE_TUNING_SUCCESSIVE_HALVING_H_
#define QPOLE_TUNING_SUCCESSIVE_HALVING_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

namespace qpole {

// One rung: how many trials run, each with which budget.
struct Rung {
  size_t trials = 0;
  int64_t budget = 0;
  bool operator==(const Rung&) const = default;
};

// The rungs of SH for `trials` configs, `rungs` rungs and the last rung's
// `budget`: rung k (0-based) trains floor(trials / eta^k) trials with budget
// floor(budget / eta^(rungs-1-k)), so each rung keeps at most 1/eta of the
// one before. Throws Error, with the numbers, when a budget would be < 1, a
// rung would train no trial (trials < eta^(rungs - 1)), rungs < 1, eta < 2
// or trials < 1.
std::vector<Rung> HalvingRungs(size_t trials, int64_t budget, size_t rungs, int64_t eta);

// Ranks `scores` best first (descending when `maximize`), NaN last; equal
// scores by `tie_breaks` when it is given (one per score, the same
// direction, NaN last), then by index. Returns the first `keep` indices
// (all when keep >= size). REQUIRES: tie_breaks empty or of scores' size.
std::vector<size_t> Promote(const std::vector<double>& scores, size_t keep, bool maximize,
                            const std::vector<double>& tie_breaks = {});

// A rung's scores of its trials, in the order asked; NaN for a trial that
// failed. `tie_breaks` is empty, or one per score: the second key of the
// ranking (a solve rate's mean, tune_space.h).
struct RungScores {
  RungScores(std::vector<double> s = {}, std::vector<double> t = {})  // NOLINT: implicit
      : scores(std::move(s)), tie_breaks(std::move(t)) {}
  std::vector<double> scores;
  std::vector<double> tie_breaks;
};

// The scores of `trials` (trial indices) at `rung`, in the same order.
using RungEvaluator =
    std::function<RungScores(size_t rung, const std::vector<size_t>& trials)>;

struct HalvingResult {
  // Per rung, the trial indices trained there (ascending), their scores and
  // their tie-breaks (empty where the evaluator gave none).
  std::vector<std::vector<size_t>> trials;
  std::vector<std::vector<double>> scores;
  std::vector<std::vector<double>> tie_breaks;
  size_t best = 0;  // the trial ranked first in the last rung
};

// Runs SH: rung 0 evaluates trials 0 .. rungs[0].trials - 1, rung k the
// Promote()d best rungs[k].trials of rung k - 1, sorted by index; a
// `finalist` joins the last rung without the earlier ones (the base trial).
// REQUIRES: rungs non-empty, as HalvingRungs makes them; finalist >=
// rungs[0].trials.
HalvingResult SuccessiveHalving(const std::vector<Rung>& rungs, bool maximize,
                                const RungEvaluator& evaluate,
                                std::optional<size_t> finalist = std::nullopt);

}  // namespace qpole

#endif  // QPOLE_TUNING_SUCCESSIVE_HALVING_H_

#include "tuning/successive_halving.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"

namespace qpole {

std::vector<Rung> HalvingRungs(size_t trials, int64_t budget, size_t rungs, int64_t eta) {
  if (trials < 1) throw Error("successive halving needs at least 1 trial");
  if (rungs < 1) throw Error("successive halving needs at least 1 rung");
  if (eta < 2) throw Error("successive halving needs eta >= 2, not " + std::to_string(eta));
  const std::string power = std::to_string(eta) + "^" + std::to_string(rungs - 1);
  std::vector<Rung> out;
  for (size_t k = 0; k < rungs; ++k) {
    int64_t d = 1;  // eta^(rungs - 1 - k), capped once it exceeds the budget
    for (size_t i = k + 1; i < rungs && d <= budget; ++i) d *= eta;
    const int64_t b = budget / d;
    if (b < 1) {
      throw Error("rung " + std::to_string(k) + " would have a budget of 0: " +
                  std::to_string(budget) + " / " + std::to_string(eta) + "^" +
                  std::to_string(rungs - 1 - k) + " < 1");
    }
    out.push_back({0, b});
  }
  // Rung k keeps floor(trials / eta^k): each rung keeps at most 1/eta of the
  // one before, so none trains more configs than the one before it, and the
  // last keeps at least one when trials >= eta^(rungs - 1).
  size_t n = trials;
  for (size_t k = 0; k < rungs; ++k) {
    if (n == 0) {
      std::string counts;
      for (size_t i = 0, m = trials; i < rungs; ++i, m /= static_cast<size_t>(eta)) {
        counts += (i ? ", " : "") + std::to_string(m);
      }
      throw Error("rung " + std::to_string(k) + " would train no trial: rungs of " + counts +
                  " trials (each the previous / " + std::to_string(eta) +
                  ", rounded down); successive halving needs trials >= " + power);
    }
    out[k].trials = n;
    n /= static_cast<size_t>(eta);
  }
  return out;
}

std::vector<size_t> Promote(const std::vector<double>& scores, size_t keep, bool maximize,
                            const std::vector<double>& tie_breaks) {
  QPOLE_CHECK(tie_breaks.empty() || tie_breaks.size() == scores.size());
  std::vector<size_t> order(scores.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  // Whether x ranks before y on one key: better, or a number before NaN.
  // false both ways means a tie on that key.
  auto before = [maximize](double x, double y) {
    if (std::isnan(x) || std::isnan(y)) return !std::isnan(x) && std::isnan(y);
    return maximize ? x > y : x < y;
  };
  // stable_sort keeps ties on both keys in index order.
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (before(scores[a], scores[b])) return true;
    if (before(scores[b], scores[a]) || tie_breaks.empty()) return false;
    return before(tie_breaks[a], tie_breaks[b]);
  });
  order.resize(std::min(keep, order.size()));
  return order;
}

HalvingResult SuccessiveHalving(const std::vector<Rung>& rungs, bool maximize,
                                const RungEvaluator& evaluate, std::optional<size_t> finalist) {
  QPOLE_CHECK(!rungs.empty());
  QPOLE_CHECK(!finalist || *finalist >= rungs[0].trials);
  HalvingResult r;
  std::vector<size_t> current(rungs[0].trials);
  for (size_t i = 0; i < current.size(); ++i) current[i] = i;
  for (size_t k = 0; k < rungs.size(); ++k) {
    if (finalist && k + 1 == rungs.size()) current.push_back(*finalist);
    RungScores scores = evaluate(k, current);
    QPOLE_CHECK_EQ(scores.scores.size(), current.size());
    QPOLE_CHECK(scores.tie_breaks.empty() || scores.tie_breaks.size() == current.size());
    r.trials.push_back(current);
    r.scores.push_back(scores.scores);
    r.tie_breaks.push_back(scores.tie_breaks);
    const size_t keep = k + 1 < rungs.size() ? rungs[k + 1].trials : 1;
    std::vector<size_t> promoted;
    for (size_t i : Promote(scores.scores, keep, maximize, scores.tie_breaks)) {
      promoted.push_back(current[i]);
    }
    if (k + 1 == rungs.size()) {
      r.best = promoted.front();
      break;
    }
    std::sort(promoted.begin(), promoted.end());
    current = std::move(promoted);
  }
  return r;
}

}  // namespace qpole

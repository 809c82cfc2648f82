#include "report/verdict_tests.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/random.h"

namespace qpole {


std::vector<HolmTest> HolmStepDown(const std::vector<double>& points,
                                   const std::vector<std::vector<double>>& resamples,
                                   double null_value, double alpha) {
  QPOLE_CHECK_EQ(points.size(), resamples.size());
  const size_t m = points.size();
  std::vector<double> p_values(m);
  for (size_t i = 0; i < m; ++i) p_values[i] = BootstrapPValue(resamples[i], null_value);
  const std::vector<HolmStep> steps = HolmLevels(p_values, alpha);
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


double OneSidedPValue(std::span<const double> statistics, double bound, bool below) {
  uint64_t twice = 0;
  for (double v : statistics) {
    if (below ? v < bound : v > bound) {
      twice += 2;
    } else if (v == bound) {
      ++twice;
    }
  }
  return static_cast<double>(twice) / (2.0 * static_cast<double>(statistics.size()));
}

std::vector<EquivalenceTest> HolmEquivalence(const std::vector<double>& points,
                                             const std::vector<std::vector<double>>& resamples,
                                             double low, double high, double alpha) {
  QPOLE_CHECK_EQ(points.size(), resamples.size());
  const size_t m = points.size();
  std::vector<double> p_values(m);
  for (size_t i = 0; i < m; ++i) {
    p_values[i] = std::max(OneSidedPValue(resamples[i], low, /*below=*/true),
                           OneSidedPValue(resamples[i], high, /*below=*/false));
  }
  const std::vector<HolmStep> steps = HolmLevels(p_values, alpha);
  std::vector<EquivalenceTest> tests(m);
  std::vector<size_t> by_rank(m);
  for (size_t i = 0; i < m; ++i) {
    tests[i].step = steps[i];
    tests[i].p_value = p_values[i];
    tests[i].interval = PercentileIntervalOf(points[i], resamples[i], 1.0 - 2.0 * steps[i].level);
    by_rank[steps[i].rank] = i;
  }
  for (size_t r = 0; r < m; ++r) {
    EquivalenceTest& t = tests[by_rank[r]];
    if (t.interval.lower > low && t.interval.upper < high) {
      t.equivalent = true;
    } else {
      break;
    }
  }
  return tests;
}

double StandardErrorOf(const Estimate& e, double confidence) {
  return (e.upper - e.lower) / (2.0 * NormalQuantile((1.0 + confidence) / 2.0));
}

double SeedsFor(size_t n, double se, double distance, double z) {
  if (!(distance > 0) || !(se >= 0)) return std::numeric_limits<double>::infinity();
  const double ratio = z * se / distance;
  return std::max(static_cast<double>(n), static_cast<double>(n) * ratio * ratio);
}

std::optional<double> SeedsEstimate(double seeds) {
  if (!std::isfinite(seeds)) return std::nullopt;
  return std::ceil(seeds);
}

void MeanResamples(const std::vector<double>& values, const BootstrapOptions& b, uint64_t stream,
                   std::vector<double>& means, std::vector<double>& sds) {
  Pcg64 rng = MakeStream(b.seed, Stream::kBootstrap, stream);
  const size_t n = values.size();
  means.assign(static_cast<size_t>(b.resamples), 0.0);
  sds.assign(static_cast<size_t>(b.resamples), 0.0);
  std::vector<double> drawn(n);
  for (size_t r = 0; r < means.size(); ++r) {
    for (size_t i = 0; i < n; ++i) drawn[i] = values[rng.UniformInt(n)];
    means[r] = Mean(drawn);
    sds[r] = n > 1 ? StdDev(drawn) : 0.0;
  }
}

double Standardized(double mean, double sd, double threshold) {
  const double diff = mean - threshold;
  if (sd > 0) return diff / sd;
  return diff == 0 ? 0.0 : (diff > 0 ? 1e300 : -1e300);
}

}  // namespace qpole

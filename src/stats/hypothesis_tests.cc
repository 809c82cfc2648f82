#include "stats/hypothesis_tests.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/error.h"
#include "core/portable_math.h"
#include "core/random.h"

namespace qpole {

namespace {

constexpr double kHugePivot = 1e300;

// Quantile q of ascending `sorted`, interpolated between order statistics
// (as the percentile intervals of stats/stats.h).
double SortedQuantileOf(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  if (lo + 1 >= sorted.size()) return sorted.back();
  const double frac = pos - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[lo + 1] - sorted[lo]);
}

// The fraction of ascending `sorted` at or above t (equal ones count half).
double FractionAtOrAbove(const std::vector<double>& sorted, double t) {
  const auto lo = std::lower_bound(sorted.begin(), sorted.end(), t);
  const auto hi = std::upper_bound(sorted.begin(), sorted.end(), t);
  const double above = static_cast<double>(sorted.end() - hi);
  const double equal = static_cast<double>(hi - lo);
  return (above + 0.5 * equal) / static_cast<double>(sorted.size());
}

// Sample variance (ddof 1) of `values` with one more value at 0 and one at 1.
double AugmentedVariance(const std::vector<double>& values) {
  const double n = static_cast<double>(values.size() + 2);
  double sum = 1.0;  // the pseudo-observations 0 and 1
  for (double v : values) sum += v;
  const double mean = sum / n;
  double ss = mean * mean + (1.0 - mean) * (1.0 - mean);
  for (double v : values) ss += (v - mean) * (v - mean);
  return ss / (n - 1.0);
}

// Satterthwaite's degrees of freedom of a sum a + b of two variance terms,
// each from a sample of na (nb) runs.
double Satterthwaite(double a, size_t na, double b, size_t nb) {
  const double den = (na > 1 ? a * a / static_cast<double>(na - 1) : 0.0) +
                     (nb > 1 ? b * b / static_cast<double>(nb - 1) : 0.0);
  if (!(den > 0)) return static_cast<double>(std::max<size_t>(1, std::min(na, nb) - 1));
  return std::max(1.0, (a + b) * (a + b) / den);
}

// b.resamples resamples of `values`, each values.size() runs drawn
// uniformly with replacement from MakeStream(b.seed, kBootstrap, stream),
// mapped by pivot_of and sorted ascending.
template <typename PivotOf>
std::vector<double> SortedPivots(std::span<const double> values, const BootstrapOptions& b,
                                 uint64_t stream, const PivotOf& pivot_of) {
  const size_t n = values.size();
  Pcg64 rng = MakeStream(b.seed, Stream::kBootstrap, stream);
  std::vector<double> drawn(n), pivots(static_cast<size_t>(b.resamples));
  for (double& pivot : pivots) {
    for (size_t i = 0; i < n; ++i) drawn[i] = values[rng.UniformInt(n)];
    pivot = pivot_of(std::span<const double>(drawn));
  }
  std::sort(pivots.begin(), pivots.end());
  return pivots;
}

// The pivot (resampled - observed) / resampled_se, with a zero standard error
// read as a huge pivot of the difference's sign.
double Pivot(double resampled, double observed, double resampled_se) {
  const double diff = resampled - observed;
  if (resampled_se > 0) return diff / resampled_se;
  return diff == 0 ? 0.0 : (diff > 0 ? kHugePivot : -kHugePivot);
}

}  // namespace

Estimate StudentizedStatistic::Interval(double confidence, double low, double high) const {
  QPOLE_CHECK(confidence > 0 && confidence < 1);
  const double a = 1.0 - confidence;
  double upper_q = StudentTQuantile(1.0 - a / 2.0, df);
  double lower_q = -upper_q;
  if (!pivots.empty()) {
    upper_q = std::max(upper_q, SortedQuantileOf(pivots, 1.0 - a / 2.0));
    lower_q = std::min(lower_q, SortedQuantileOf(pivots, a / 2.0));
  }
  Estimate e;
  e.point = point;
  e.lower = std::clamp(point - upper_q * se, low, high);
  e.upper = std::clamp(point - lower_q * se, low, high);
  return e;
}

double StudentizedStatistic::PAbove(double bound) const {
  const double t = (point - bound) / se;
  const double p = 1.0 - StudentTCdf(t, df);
  return pivots.empty() ? p : std::max(p, FractionAtOrAbove(pivots, t));
}

double StudentizedStatistic::PBelow(double bound) const {
  const double t = (point - bound) / se;
  const double p = StudentTCdf(t, df);
  return pivots.empty() ? p : std::max(p, 1.0 - FractionAtOrAbove(pivots, t));
}

double StudentizedStatistic::TwoSidedP(double null_value) const {
  return std::min(1.0, 2.0 * std::min(PAbove(null_value), PBelow(null_value)));
}

StudentizedStatistic BrunnerMunzel(std::span<const double> x, std::span<const double> y) {
  QPOLE_CHECK(!x.empty() && !y.empty());
  QPOLE_CHECK_GE(x.size() + y.size(), size_t{3});
  const size_t nx = x.size(), ny = y.size();
  // Placements in half counts: 2 #{other below} + #{other equal}.
  std::vector<uint64_t> px(nx, 0), py(ny, 0);
  for (size_t i = 0; i < nx; ++i) {
    QPOLE_CHECK(!std::isnan(x[i]));
    for (size_t j = 0; j < ny; ++j) {
      if (x[i] > y[j]) {
        px[i] += 2;
      } else if (x[i] < y[j]) {
        py[j] += 2;
      } else {
        ++px[i];
        ++py[j];
      }
    }
  }
  uint64_t twice = 0;
  for (uint64_t v : px) twice += v;
  StudentizedStatistic s;
  s.point = static_cast<double>(twice) / (2.0 * static_cast<double>(nx) * static_cast<double>(ny));
  std::vector<double> fx(nx), fy(ny);
  for (size_t i = 0; i < nx; ++i) fx[i] = static_cast<double>(px[i]) / (2.0 * ny);
  for (size_t j = 0; j < ny; ++j) fy[j] = static_cast<double>(py[j]) / (2.0 * nx);
  const double vx = AugmentedVariance(fx) / static_cast<double>(nx);
  const double vy = AugmentedVariance(fy) / static_cast<double>(ny);
  s.se = std::sqrt(vx + vy);
  s.df = Satterthwaite(vx, nx, vy, ny);
  return s;
}

std::optional<StudentizedStatistic> StudentizedMean(std::span<const double> values,
                                                    const BootstrapOptions& b,
                                                    uint64_t stream) {
  QPOLE_CHECK_GE(values.size(), size_t{2});
  QPOLE_CHECK_GE(b.resamples, 1);
  const size_t n = values.size();
  const double root_n = std::sqrt(static_cast<double>(n));
  StudentizedStatistic s;
  s.point = Mean(values);
  const double sd = StdDev(values);
  if (!(sd > 0)) return std::nullopt;
  s.se = sd / root_n;
  s.df = static_cast<double>(n - 1);
  s.pivots = SortedPivots(values, b, stream, [&](std::span<const double> drawn) {
    return Pivot(Mean(drawn), s.point, StdDev(drawn) / root_n);
  });
  return s;
}

std::optional<StudentizedStatistic> StudentizedStandardized(std::span<const double> values,
                                                            double threshold,
                                                            const BootstrapOptions& b,
                                                            uint64_t stream) {
  QPOLE_CHECK_GE(values.size(), size_t{2});
  QPOLE_CHECK_GE(b.resamples, 1);
  const size_t n = values.size();
  // d and its delta-method standard error from the sample's own moments:
  // var(d) = (1 - d skewness + d^2 (kurtosis - 1) / 4) / n, which is
  // (1 + d^2 / 2) / n for normal runs; nullopt without spread.
  const auto distance = [&](std::span<const double> v) -> std::optional<std::pair<double, double>> {
    const double mean = Mean(v), sd = StdDev(v);
    if (!(sd > 0)) return std::nullopt;
    double m3 = 0, m4 = 0;
    for (double x : v) {
      const double z = (x - mean) / sd;
      m3 += z * z * z;
      m4 += z * z * z * z;
    }
    const double skew = m3 / static_cast<double>(n), kurt = m4 / static_cast<double>(n);
    const double d = (mean - threshold) / sd;
    const double var = std::max(1e-12, 1.0 - d * skew + d * d * (kurt - 1.0) / 4.0);
    return std::pair<double, double>{d, std::sqrt(var / static_cast<double>(n))};
  };
  const auto observed = distance(values);
  if (!observed) return std::nullopt;
  StudentizedStatistic s;
  s.point = observed->first;
  s.se = observed->second;
  s.df = static_cast<double>(n - 1);
  s.pivots = SortedPivots(values, b, stream, [&](std::span<const double> drawn) {
    if (const auto r = distance(drawn)) return (r->first - s.point) / r->second;
    const double gap = drawn[0] - threshold;
    return gap == 0 ? -s.point / s.se : (gap > 0 ? kHugePivot : -kHugePivot);
  });
  return s;
}

std::optional<StudentizedStatistic> StudentizedLogRatio(std::span<const double> x,
                                                        std::span<const double> y,
                                                        const BootstrapOptions& b,
                                                        uint64_t stream) {
  QPOLE_CHECK(x.size() >= 2 && y.size() >= 2);
  QPOLE_CHECK_GE(b.resamples, 1);
  const size_t nx = x.size(), ny = y.size();
  auto log_ratio_and_se = [&](std::span<const double> a, std::span<const double> c) {
    const double ma = Mean(a), mc = Mean(c);
    QPOLE_CHECK(ma > 0 && mc > 0);
    const double sa = StdDev(a), sc = StdDev(c);
    const double var = sa * sa / (static_cast<double>(a.size()) * ma * ma) +
                       sc * sc / (static_cast<double>(c.size()) * mc * mc);
    return std::pair<double, double>{Log(ma / mc), std::sqrt(var)};
  };
  const auto [point, se] = log_ratio_and_se(x, y);
  if (!(se > 0)) return std::nullopt;
  StudentizedStatistic s;
  s.point = point;
  s.se = se;
  s.df = static_cast<double>(std::min(nx, ny) - 1);
  Pcg64 rng = MakeStream(b.seed, Stream::kBootstrap, stream);
  std::vector<double> dx(nx), dy(ny);
  s.pivots.resize(static_cast<size_t>(b.resamples));
  for (double& pivot : s.pivots) {
    for (size_t i = 0; i < nx; ++i) dx[i] = x[rng.UniformInt(nx)];
    for (size_t i = 0; i < ny; ++i) dy[i] = y[rng.UniformInt(ny)];
    const auto [r, r_se] = log_ratio_and_se(dx, dy);
    pivot = Pivot(r, point, r_se);
  }
  std::sort(s.pivots.begin(), s.pivots.end());
  return s;
}

std::vector<HolmTest> HolmStepDown(const std::vector<StudentizedStatistic>& statistics,
                                   double null_value, double alpha, double low, double high) {
  const size_t m = statistics.size();
  std::vector<double> p_values(m);
  for (size_t i = 0; i < m; ++i) p_values[i] = statistics[i].TwoSidedP(null_value);
  const std::vector<HolmStep> steps = HolmLevels(p_values, alpha);
  std::vector<HolmTest> tests(m);
  std::vector<size_t> by_rank(m);
  for (size_t i = 0; i < m; ++i) {
    tests[i].step = steps[i];
    tests[i].p_value = p_values[i];
    tests[i].interval = statistics[i].Interval(1.0 - steps[i].level, low, high);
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

std::vector<EquivalenceTest> HolmEquivalence(const std::vector<StudentizedStatistic>& statistics,
                                             const std::vector<double>& lows,
                                             const std::vector<double>& highs, double alpha,
                                             double low, double high) {
  const size_t m = statistics.size();
  QPOLE_CHECK_EQ(lows.size(), m);
  QPOLE_CHECK_EQ(highs.size(), m);
  std::vector<double> p_values(m);
  for (size_t i = 0; i < m; ++i) {
    p_values[i] = std::max(statistics[i].PAbove(lows[i]), statistics[i].PBelow(highs[i]));
  }
  const std::vector<HolmStep> steps = HolmLevels(p_values, alpha);
  std::vector<EquivalenceTest> tests(m);
  std::vector<size_t> by_rank(m);
  for (size_t i = 0; i < m; ++i) {
    tests[i].step = steps[i];
    tests[i].p_value = p_values[i];
    tests[i].interval = statistics[i].Interval(1.0 - 2.0 * steps[i].level, low, high);
    by_rank[steps[i].rank] = i;
  }
  for (size_t r = 0; r < m; ++r) {
    const size_t i = by_rank[r];
    EquivalenceTest& t = tests[i];
    if (t.interval.lower > lows[i] && t.interval.upper < highs[i]) {
      t.equivalent = true;
    } else {
      break;
    }
  }
  return tests;
}

Estimate ClopperPearsonInterval(size_t successes, size_t n, double confidence) {
  QPOLE_CHECK_GE(n, size_t{1});
  QPOLE_CHECK_LE(successes, n);
  QPOLE_CHECK(confidence > 0 && confidence < 1);
  const double x = static_cast<double>(successes), m = static_cast<double>(n);
  const double tail = (1.0 - confidence) / 2.0;
  Estimate e;
  e.point = x / m;
  e.lower = successes == 0 ? 0.0 : BetaQuantile(tail, x, m - x + 1.0);
  e.upper = successes == n ? 1.0 : BetaQuantile(1.0 - tail, x + 1.0, m - x);
  return e;
}

Estimate WilsonInterval(size_t successes, size_t n, double confidence) {
  QPOLE_CHECK_GE(n, size_t{1});
  QPOLE_CHECK_LE(successes, n);
  QPOLE_CHECK(confidence > 0 && confidence < 1);
  const double m = static_cast<double>(n);
  const double p = static_cast<double>(successes) / m;
  const double z = NormalQuantile((1.0 + confidence) / 2.0);
  const double z2 = z * z;
  const double centre = 2.0 * m * p + z2;
  const double half = z * std::sqrt(z2 + 4.0 * m * p * (1.0 - p));
  const double denominator = 2.0 * (m + z2);
  Estimate e;
  e.point = p;
  e.lower = successes == 0 ? 0.0 : std::clamp((centre - half) / denominator, 0.0, p);
  e.upper = successes == n ? 1.0 : std::clamp((centre + half) / denominator, p, 1.0);
  return e;
}

Estimate NewcombeDifferenceInterval(size_t x1, size_t n1, size_t x2, size_t n2,
                                    double confidence) {
  const Estimate a = WilsonInterval(x1, n1, confidence);
  const Estimate b = WilsonInterval(x2, n2, confidence);
  const double d = a.point - b.point;
  const double below = (a.point - a.lower) * (a.point - a.lower) +
                       (b.upper - b.point) * (b.upper - b.point);
  const double above = (a.upper - a.point) * (a.upper - a.point) +
                       (b.point - b.lower) * (b.point - b.lower);
  Estimate e;
  e.point = d;
  e.lower = std::max(-1.0, d - std::sqrt(below));
  e.upper = std::min(1.0, d + std::sqrt(above));
  return e;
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

}  // namespace qpole

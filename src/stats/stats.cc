#include "stats/stats.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "core/error.h"
#include "core/portable_math.h"
#include "core/random.h"

namespace qpole {

namespace {

double SumLeftToRight(std::span<const double> values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum;
}

// Quantile of already sorted values (numpy "linear").
double SortedQuantile(std::span<const double> sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  if (lo + 1 >= sorted.size()) return sorted.back();
  const double frac = pos - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[lo + 1] - sorted[lo]);
}

// The median of `values`, which it reorders.
double MedianInPlace(std::span<double> values) {
  const size_t n = values.size();
  const size_t k = n / 2;
  std::nth_element(values.begin(), values.begin() + k, values.end());
  const double upper = values[k];
  if (n % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + k);
  return (lower + upper) / 2.0;
}

// The interquartile mean of `values`, which it sorts. Summing in sorted order
// keeps the result independent of the standard library's nth_element.
double InterquartileMeanInPlace(std::span<double> values) {
  std::sort(values.begin(), values.end());
  const size_t cut = values.size() / 4;  // floor(0.25 * n), exactly
  const auto kept = values.subspan(cut, values.size() - 2 * cut);
  return SumLeftToRight(kept) / static_cast<double>(kept.size());
}

// `aggregate` of `values`, which it may reorder.
double AggregateInPlace(Aggregate aggregate, std::span<double> values) {
  QPOLE_CHECK(!values.empty());
  switch (aggregate) {
    case Aggregate::kMean:
      return Mean(values);
    case Aggregate::kMedian:
      return MedianInPlace(values);
    case Aggregate::kInterquartileMean:
      return InterquartileMeanInPlace(values);
    case Aggregate::kStdDev:
      return StdDev(values);
  }
  QPOLE_CHECK(false);
  return 0.0;
}

void CheckOptions(const BootstrapOptions& options) {
  QPOLE_CHECK_GE(options.resamples, 1);
  QPOLE_CHECK(options.confidence > 0.0 && options.confidence < 1.0);
}

// Percentile interval of the bootstrap statistics, which it sorts.
Estimate PercentileInterval(double point, std::vector<double>& statistics,
                            double confidence) {
  std::sort(statistics.begin(), statistics.end());
  const double alpha = 1.0 - confidence;
  return Estimate{point, SortedQuantile(statistics, alpha / 2.0),
                  SortedQuantile(statistics, 1.0 - alpha / 2.0)};
}

// Fills `out` (task-major, like ScoreMatrix) with one stratified resample of
// `scores`: for each task in order, runs() indices drawn with replacement.
void StratifiedResample(const ScoreMatrix& scores, Pcg64& rng,
                        std::vector<double>& out) {
  out.resize(scores.runs() * scores.tasks());
  size_t k = 0;
  for (size_t t = 0; t < scores.tasks(); ++t) {
    const auto task = scores.Task(t);
    for (size_t i = 0; i < scores.runs(); ++i) {
      out[k++] = task[rng.UniformInt(task.size())];
    }
  }
}

// Twice the Mann-Whitney U of x over y: 2 * #(x > y) + #(x == y).
uint64_t TwiceMannWhitneyU(std::span<const double> x,
                           std::span<const double> y) {
  uint64_t twice_u = 0;
  for (double xi : x) {
    for (double yj : y) {
      if (xi > yj) {
        twice_u += 2;
      } else if (xi == yj) {
        twice_u += 1;
      }
    }
  }
  return twice_u;
}

// PoI of task-major buffers with the given numbers of runs per task.
double PoiOfBuffers(std::span<const double> x, size_t x_runs,
                    std::span<const double> y, size_t y_runs, size_t tasks) {
  double sum = 0.0;
  const double pairs = 2.0 * static_cast<double>(x_runs * y_runs);
  for (size_t t = 0; t < tasks; ++t) {
    sum += static_cast<double>(TwiceMannWhitneyU(
               x.subspan(t * x_runs, x_runs), y.subspan(t * y_runs, y_runs))) /
           pairs;
  }
  return sum / static_cast<double>(tasks);
}

// log(1 + x) for x > -1 from Log alone: with u = 1 + x rounded, x / (u - 1)
// corrects the rounding of u (Goldberg 1991, "What every computer scientist
// should know about floating-point arithmetic", Theorem 4), so small x keep
// their relative accuracy.
double PortableLog1p(double x) {
  const double u = 1.0 + x;
  if (u == 1.0) return x;
  return Log(u) * (x / (u - 1.0));
}

// log Gamma(x) for x > 0: shifted up to x >= 10 by Gamma(x + 1) = x Gamma(x),
// then Stirling's series to the x^-13 term (truncation error below
// 3e-17 at x = 10). Fixed operations on Log only, so the same bits on every
// IEEE-754 machine (std::lgamma is glibc's, which may differ by CPU).
double PortableLogGamma(double x) {
  QPOLE_CHECK(x > 0.0);
  double shift = 1.0;
  while (x < 10.0) {
    shift *= x;
    x += 1.0;
  }
  const double inv = 1.0 / x;
  const double inv2 = inv * inv;
  // B_{2k} / (2k (2k - 1)), k = 1 .. 7.
  const double series =
      inv * (1.0 / 12.0 +
             inv2 * (-1.0 / 360.0 +
                     inv2 * (1.0 / 1260.0 +
                             inv2 * (-1.0 / 1680.0 +
                                     inv2 * (1.0 / 1188.0 +
                                             inv2 * (-691.0 / 360360.0 +
                                                     inv2 * (1.0 / 156.0)))))));
  constexpr double kHalfLogTwoPi = 0.91893853320467274178;
  return (x - 0.5) * Log(x) - x + kHalfLogTwoPi + series - Log(shift);
}

// Regularised incomplete beta function I_x(a, b) by its continued fraction
// (modified Lentz evaluation), using the symmetry I_x(a, b) =
// 1 - I_{1-x}(b, a) where the fraction converges slowly. Exp, Log and the
// functions above only, so the same bits on every CPU.
double RegularizedIncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  if (x > (a + 1.0) / (a + b + 2.0)) {
    return 1.0 - RegularizedIncompleteBeta(b, a, 1.0 - x);
  }
  const double log_front = a * Log(x) + b * PortableLog1p(-x) -
                           (PortableLogGamma(a) + PortableLogGamma(b) -
                            PortableLogGamma(a + b));
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-16;
  auto guard = [](double v) { return std::fabs(v) < kTiny ? kTiny : v; };
  double c = 1.0;
  double d = 1.0 / guard(1.0 - (a + b) * x / (a + 1.0));
  double f = d;
  for (int m = 1; m <= 10000; ++m) {
    const double dm = static_cast<double>(m);
    // Even term d_{2m}.
    double num = dm * (b - dm) * x / ((a + 2.0 * dm - 1.0) * (a + 2.0 * dm));
    d = 1.0 / guard(1.0 + num * d);
    c = guard(1.0 + num / c);
    f *= d * c;
    // Odd term d_{2m+1}.
    num = -(a + dm) * (a + b + dm) * x / ((a + 2.0 * dm) * (a + 2.0 * dm + 1.0));
    d = 1.0 / guard(1.0 + num * d);
    c = guard(1.0 + num / c);
    const double delta = d * c;
    f *= delta;
    if (std::fabs(delta - 1.0) < kEps) break;
  }
  return Exp(log_front) * f / a;
}

// CDF of Student's t at t >= 0.
double StudentTCdfNonNegative(double t, double dof) {
  const double x = dof / (dof + t * t);
  return 1.0 - 0.5 * RegularizedIncompleteBeta(dof / 2.0, 0.5, x);
}

}  // namespace

double Mean(std::span<const double> values) {
  QPOLE_CHECK(!values.empty());
  return SumLeftToRight(values) / static_cast<double>(values.size());
}

double Median(std::span<const double> values) {
  QPOLE_CHECK(!values.empty());
  std::vector<double> copy(values.begin(), values.end());
  return MedianInPlace(copy);
}

double InterquartileMean(std::span<const double> values) {
  QPOLE_CHECK(!values.empty());
  std::vector<double> copy(values.begin(), values.end());
  return InterquartileMeanInPlace(copy);
}

double StdDev(std::span<const double> values) {
  QPOLE_CHECK(!values.empty());
  if (values.size() == 1) return std::numeric_limits<double>::quiet_NaN();
  const double mean = Mean(values);
  double sum_sq = 0.0;
  for (double v : values) sum_sq += (v - mean) * (v - mean);
  return std::sqrt(sum_sq / static_cast<double>(values.size() - 1));
}

double Quantile(std::span<const double> values, double q) {
  QPOLE_CHECK(!values.empty());
  QPOLE_CHECK(q >= 0.0 && q <= 1.0);
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  return SortedQuantile(sorted, q);
}

std::string_view AggregateName(Aggregate aggregate) {
  switch (aggregate) {
    case Aggregate::kMean:
      return "mean";
    case Aggregate::kMedian:
      return "median";
    case Aggregate::kInterquartileMean:
      return "iqm";
    case Aggregate::kStdDev:
      return "std";
  }
  QPOLE_CHECK(false);
  return "";
}

double ComputeAggregate(Aggregate aggregate, std::span<const double> values) {
  std::vector<double> copy(values.begin(), values.end());
  return AggregateInPlace(aggregate, copy);
}

// --- ScoreMatrix -----------------------------------------------------------

ScoreMatrix::ScoreMatrix(size_t runs, size_t tasks)
    : runs_(runs), tasks_(tasks), values_(runs * tasks, 0.0) {
  QPOLE_CHECK_GE(runs, size_t{1});
  QPOLE_CHECK_GE(tasks, size_t{1});
}

ScoreMatrix ScoreMatrix::SingleTask(std::span<const double> scores) {
  ScoreMatrix m(scores.size(), 1);
  std::copy(scores.begin(), scores.end(), m.values_.begin());
  return m;
}

ScoreMatrix ScoreMatrix::FromRows(
    const std::vector<std::vector<double>>& rows) {
  QPOLE_CHECK(!rows.empty());
  ScoreMatrix m(rows.size(), rows[0].size());
  for (size_t r = 0; r < rows.size(); ++r) {
    QPOLE_CHECK_EQ(rows[r].size(), m.tasks_);
    for (size_t t = 0; t < m.tasks_; ++t) m.set(r, t, rows[r][t]);
  }
  return m;
}

double ScoreMatrix::at(size_t run, size_t task) const {
  QPOLE_CHECK_LT(run, runs_);
  QPOLE_CHECK_LT(task, tasks_);
  return values_[task * runs_ + run];
}

void ScoreMatrix::set(size_t run, size_t task, double value) {
  QPOLE_CHECK_LT(run, runs_);
  QPOLE_CHECK_LT(task, tasks_);
  values_[task * runs_ + run] = value;
}

std::span<const double> ScoreMatrix::Task(size_t task) const {
  QPOLE_CHECK_LT(task, tasks_);
  return std::span<const double>(values_).subspan(task * runs_, runs_);
}

// --- Bootstrap ---------------------------------------------------------------

Estimate StratifiedBootstrapCi(const ScoreMatrix& scores, Aggregate aggregate,
                               const BootstrapOptions& options) {
  CheckOptions(options);
  const double point = ComputeAggregate(aggregate, scores.AllScores());
  Pcg64 rng = MakeStream(options.seed, Stream::kBootstrap, options.stream_index);
  std::vector<double> statistics(static_cast<size_t>(options.resamples));
  std::vector<double> buffer;
  for (double& statistic : statistics) {
    StratifiedResample(scores, rng, buffer);
    statistic = AggregateInPlace(aggregate, buffer);
  }
  return PercentileInterval(point, statistics, options.confidence);
}

Estimate StratifiedBootstrapCi(std::span<const double> scores,
                               Aggregate aggregate,
                               const BootstrapOptions& options) {
  return StratifiedBootstrapCi(ScoreMatrix::SingleTask(scores), aggregate,
                               options);
}

double ProbabilityOfImprovement(const ScoreMatrix& x, const ScoreMatrix& y) {
  QPOLE_CHECK_EQ(x.tasks(), y.tasks());
  return PoiOfBuffers(x.AllScores(), x.runs(), y.AllScores(), y.runs(),
                      x.tasks());
}

std::vector<double> ProbabilityOfImprovementResamples(const ScoreMatrix& x,
                                                      const ScoreMatrix& y,
                                                      const BootstrapOptions& options) {
  QPOLE_CHECK_EQ(x.tasks(), y.tasks());
  CheckOptions(options);
  Pcg64 rng = MakeStream(options.seed, Stream::kBootstrap, options.stream_index);
  std::vector<double> statistics(static_cast<size_t>(options.resamples));
  const size_t tasks = x.tasks(), nx = x.runs(), ny = y.runs();
  // Per task, the distinct values of x and y together, sorted; each run's
  // value as its rank there. A resample then needs only how many of y's draws
  // fall at each rank: with c[r] those counts and below[r] = c[0] + ... +
  // c[r-1], x's draw of rank r adds 2 * below[r] + c[r] to twice U. That is
  // O(runs + distinct values) per resample instead of O(runs^2), with the
  // same integer twice U, hence the same bits, as PoiOfBuffers.
  std::vector<std::vector<uint32_t>> x_rank(tasks), y_rank(tasks);
  std::vector<size_t> distinct(tasks);
  for (size_t t = 0; t < tasks; ++t) {
    std::vector<double> all(x.Task(t).begin(), x.Task(t).end());
    all.insert(all.end(), y.Task(t).begin(), y.Task(t).end());
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    distinct[t] = all.size();
    auto rank_of = [&](double v) {
      return static_cast<uint32_t>(std::lower_bound(all.begin(), all.end(), v) - all.begin());
    };
    for (double v : x.Task(t)) x_rank[t].push_back(rank_of(v));
    for (double v : y.Task(t)) y_rank[t].push_back(rank_of(v));
  }
  std::vector<uint32_t> x_draws(tasks * nx);
  std::vector<uint64_t> counts;
  std::vector<std::vector<uint64_t>> y_counts(tasks);
  const double pairs = 2.0 * static_cast<double>(nx * ny);
  for (double& statistic : statistics) {
    // The draws in StratifiedResample's order: x's runs task by task, then y's.
    for (size_t t = 0; t < tasks; ++t) {
      for (size_t i = 0; i < nx; ++i) x_draws[t * nx + i] = x_rank[t][rng.UniformInt(nx)];
    }
    double sum = 0.0;
    for (size_t t = 0; t < tasks; ++t) {
      y_counts[t].assign(distinct[t], 0);
      for (size_t j = 0; j < ny; ++j) ++y_counts[t][y_rank[t][rng.UniformInt(ny)]];
    }
    for (size_t t = 0; t < tasks; ++t) {
      // below[r] in place: counts[r] = 2 * (y draws below rank r) + (at r).
      counts.assign(distinct[t], 0);
      uint64_t below = 0;
      for (size_t r = 0; r < distinct[t]; ++r) {
        counts[r] = 2 * below + y_counts[t][r];
        below += y_counts[t][r];
      }
      uint64_t twice_u = 0;
      for (size_t i = 0; i < nx; ++i) twice_u += counts[x_draws[t * nx + i]];
      sum += static_cast<double>(twice_u) / pairs;
    }
    statistic = sum / static_cast<double>(tasks);
  }
  return statistics;
}

Estimate ProbabilityOfImprovementCi(const ScoreMatrix& x, const ScoreMatrix& y,
                                    const BootstrapOptions& options) {
  std::vector<double> statistics = ProbabilityOfImprovementResamples(x, y, options);
  return PercentileInterval(ProbabilityOfImprovement(x, y), statistics, options.confidence);
}

Estimate PercentileIntervalOf(double point, std::span<const double> statistics,
                              double confidence) {
  QPOLE_CHECK(!statistics.empty());
  QPOLE_CHECK(confidence > 0.0 && confidence < 1.0);
  std::vector<double> sorted(statistics.begin(), statistics.end());
  return PercentileInterval(point, sorted, confidence);
}

double BootstrapPValue(std::span<const double> statistics, double null_value) {
  QPOLE_CHECK(!statistics.empty());
  uint64_t twice_below = 0, twice_above = 0;  // in half counts
  for (double v : statistics) {
    if (v < null_value) {
      twice_below += 2;
    } else if (v > null_value) {
      twice_above += 2;
    } else {
      ++twice_below;
      ++twice_above;
    }
  }
  const double tail = static_cast<double>(std::min(twice_below, twice_above)) /
                      (2.0 * static_cast<double>(statistics.size()));
  return std::min(1.0, 2.0 * tail);
}

std::vector<HolmStep> HolmLevels(std::span<const double> p_values, double alpha) {
  QPOLE_CHECK(alpha > 0.0 && alpha < 1.0);
  const size_t m = p_values.size();
  std::vector<size_t> order(m);
  for (size_t i = 0; i < m; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return p_values[a] < p_values[b]; });
  std::vector<HolmStep> steps(m);
  for (size_t r = 0; r < m; ++r) {
    steps[order[r]] = HolmStep{r, alpha / static_cast<double>(m - r)};
  }
  return steps;
}

std::vector<bool> HolmReject(std::span<const double> p_values, double alpha) {
  const std::vector<HolmStep> steps = HolmLevels(p_values, alpha);
  const size_t m = p_values.size();
  std::vector<size_t> by_rank(m);
  for (size_t i = 0; i < m; ++i) by_rank[steps[i].rank] = i;
  std::vector<bool> reject(m, false);
  for (size_t r = 0; r < m; ++r) {
    const size_t i = by_rank[r];
    if (!(p_values[i] <= steps[i].level)) break;
    reject[i] = true;
  }
  return reject;
}

// --- Learning curves ---------------------------------------------------------

std::vector<double> RollingMean(std::span<const double> values,
                                size_t window) {
  QPOLE_CHECK_GE(window, size_t{1});
  // Each window is summed afresh (O(n * window)) rather than by a running
  // sum, so every entry is exactly the mean of its window.
  std::vector<double> out(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const size_t begin = i + 1 >= window ? i + 1 - window : 0;
    out[i] = Mean(values.subspan(begin, i + 1 - begin));
  }
  return out;
}

namespace {
// Rolling extreme with a monotonic deque of indices; `better(a, b)` is true
// when a should replace b as the extreme.
template <typename Better>
std::vector<double> RollingExtreme(std::span<const double> values,
                                   size_t window, Better better) {
  QPOLE_CHECK_GE(window, size_t{1});
  std::vector<double> out(values.size());
  std::deque<size_t> candidates;
  for (size_t i = 0; i < values.size(); ++i) {
    while (!candidates.empty() && !better(values[candidates.back()], values[i])) {
      candidates.pop_back();
    }
    candidates.push_back(i);
    if (candidates.front() + window <= i) candidates.pop_front();
    out[i] = values[candidates.front()];
  }
  return out;
}
}  // namespace

std::vector<double> RollingMax(std::span<const double> values, size_t window) {
  return RollingExtreme(values, window, [](double a, double b) { return a > b; });
}

std::vector<double> RollingMin(std::span<const double> values, size_t window) {
  return RollingExtreme(values, window, [](double a, double b) { return a < b; });
}

double AreaUnderCurve(std::span<const double> returns) { return Mean(returns); }

ThresholdCrossing FirstCrossing(std::span<const double> returns,
                                double threshold, size_t window) {
  QPOLE_CHECK_GE(window, size_t{1});
  for (size_t i = window - 1; i < returns.size(); ++i) {
    if (Mean(returns.subspan(i + 1 - window, window)) >= threshold) {
      return ThresholdCrossing{true, i};
    }
  }
  return ThresholdCrossing{};
}

CrossingSummary SummarizeCrossings(
    std::span<const ThresholdCrossing> crossings) {
  QPOLE_CHECK(!crossings.empty());
  CrossingSummary summary;
  summary.runs = crossings.size();
  std::vector<double> episodes;
  episodes.reserve(crossings.size());
  for (const ThresholdCrossing& c : crossings) {
    if (c.reached) {
      ++summary.reached;
      episodes.push_back(static_cast<double>(c.episode));
    } else {
      episodes.push_back(std::numeric_limits<double>::infinity());
    }
  }
  summary.fraction_reached = static_cast<double>(summary.reached) /
                             static_cast<double>(summary.runs);
  const double median = Median(episodes);
  summary.median_reached = std::isfinite(median);
  summary.median_episode = summary.median_reached ? median : 0.0;
  return summary;
}

CurveBand MeanBand(std::span<const std::vector<double>> curves,
                   double confidence) {
  QPOLE_CHECK(!curves.empty());
  QPOLE_CHECK(confidence > 0.0 && confidence < 1.0);
  const size_t length = curves[0].size();
  for (const auto& curve : curves) QPOLE_CHECK_EQ(curve.size(), length);
  const size_t runs = curves.size();
  const double t =
      runs > 1 ? StudentTQuantile((1.0 + confidence) / 2.0,
                                  static_cast<double>(runs - 1))
               : 0.0;
  CurveBand band;
  band.mean.resize(length);
  band.lower.resize(length);
  band.upper.resize(length);
  std::vector<double> column(runs);
  for (size_t i = 0; i < length; ++i) {
    for (size_t r = 0; r < runs; ++r) column[r] = curves[r][i];
    const double mean = Mean(column);
    const double half =
        runs > 1 ? t * StdDev(column) / std::sqrt(static_cast<double>(runs))
                 : 0.0;
    band.mean[i] = mean;
    band.lower[i] = mean - half;
    band.upper[i] = mean + half;
  }
  return band;
}

CurveBand ClampBand(CurveBand band, double lo, double hi) {
  QPOLE_CHECK(lo <= hi);
  for (double& v : band.lower) v = std::clamp(v, lo, hi);
  for (double& v : band.upper) v = std::clamp(v, lo, hi);
  return band;
}

double StudentTQuantile(double p, double dof) {
  QPOLE_CHECK(p > 0.0 && p < 1.0);
  QPOLE_CHECK(dof > 0.0);
  if (p < 0.5) return -StudentTQuantile(1.0 - p, dof);
  if (p == 0.5) return 0.0;
  double lo = 0.0;
  double hi = 1.0;
  while (StudentTCdfNonNegative(hi, dof) < p) {
    lo = hi;
    hi *= 2.0;
    QPOLE_CHECK(std::isfinite(hi));
  }
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (StudentTCdfNonNegative(mid, dof) < p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

double StudentTCdf(double t, double dof) {
  QPOLE_CHECK(dof > 0.0 && !std::isnan(t));
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  return t >= 0 ? StudentTCdfNonNegative(t, dof) : 1.0 - StudentTCdfNonNegative(-t, dof);
}

double BetaCdf(double x, double a, double b) {
  QPOLE_CHECK(a > 0.0 && b > 0.0 && !std::isnan(x));
  return RegularizedIncompleteBeta(a, b, x);
}

double BetaQuantile(double p, double a, double b) {
  QPOLE_CHECK(p >= 0.0 && p <= 1.0);
  QPOLE_CHECK(a > 0.0 && b > 0.0);
  if (p == 0.0) return 0.0;
  if (p == 1.0) return 1.0;
  // Bisection on [0, 1] until the bracket is one ulp wide (at most about
  // 1,100 halvings, from the smallest subnormal up): fixed operations, so
  // the same bits on every CPU.
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 2000; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (RegularizedIncompleteBeta(a, b, mid) < p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace qpole

namespace qpole {

double NormalQuantile(double p) {
  QPOLE_CHECK(p > 0.0 && p < 1.0);
  // Acklam's rational approximations of the central region and the tails.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  if (p < kLow || p > 1.0 - kLow) {
    const double q = std::sqrt(-2.0 * Log(p < kLow ? p : 1.0 - p));
    const double x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                     ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    return p < kLow ? x : -x;
  }
  const double q = p - 0.5;
  const double r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

double PocockTypeSpending(double alpha, double t) {
  QPOLE_CHECK(alpha > 0.0 && alpha < 1.0);
  QPOLE_CHECK(t >= 0.0 && t <= 1.0);
  constexpr double kEMinusOne = 1.71828182845904523536;
  return alpha * Log(1.0 + kEMinusOne * t);
}

}  // namespace qpole

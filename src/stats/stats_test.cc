#include "stats/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/random.h"

namespace qpole {
namespace {

// --- Plain aggregates, against hand-computed values -------------------------

TEST(StatsTest, MeanAndStdDev) {
  const std::vector<double> v = {2, 4, 4, 4, 5, 5, 7, 9};
  EXPECT_DOUBLE_EQ(Mean(v), 5.0);
  // Sum of squared deviations 32, ddof = 1.
  EXPECT_DOUBLE_EQ(StdDev(v), std::sqrt(32.0 / 7.0));
  EXPECT_TRUE(std::isnan(StdDev(std::vector<double>{3.0})));
}

TEST(StatsTest, MedianOddAndEven) {
  EXPECT_DOUBLE_EQ(Median(std::vector<double>{3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(Median(std::vector<double>{4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(Median(std::vector<double>{7}), 7.0);
  EXPECT_DOUBLE_EQ(Median(std::vector<double>{10, -10}), 0.0);
}

TEST(StatsTest, InterquartileMeanOfOneToEight) {
  // n = 8: drop 2 from each end, mean of {3, 4, 5, 6}.
  EXPECT_DOUBLE_EQ(InterquartileMean(std::vector<double>{8, 1, 7, 2, 6, 3, 5, 4}),
                   4.5);
}

TEST(StatsTest, InterquartileMeanIgnoresOutliers) {
  // n = 10: floor(2.5) = 2 dropped from each end (scipy trim_mean).
  const std::vector<double> high = {1, 2, 3, 4, 5, 6, 7, 8, 9, 1000};
  EXPECT_DOUBLE_EQ(InterquartileMean(high), 5.5);  // mean of 3..8
  EXPECT_DOUBLE_EQ(Mean(high), 104.5);
  const std::vector<double> low = {-1000, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  EXPECT_DOUBLE_EQ(InterquartileMean(low), 4.5);  // mean of 2..7
}

TEST(StatsTest, InterquartileMeanOfSmallSamples) {
  // n < 4 drops nothing; n = 4 and n = 5 drop one from each end.
  EXPECT_DOUBLE_EQ(InterquartileMean(std::vector<double>{1, 2, 9}), 4.0);
  EXPECT_DOUBLE_EQ(InterquartileMean(std::vector<double>{1, 2, 3, 100}), 2.5);
  EXPECT_DOUBLE_EQ(InterquartileMean(std::vector<double>{100, 1, 2, 3, -50}),
                   2.0);
}

TEST(StatsTest, InterquartileMeanTrimsAQuarterNotLess) {
  // n = 12: floor(3) = 3 from each end leaves {1, ..., 6}; trimming only 2
  // would keep a 0 and the 100.
  const std::vector<double> v = {300, 0, 5, 0, 1, 200, 2, 3, 0, 4, 100, 6};
  EXPECT_DOUBLE_EQ(InterquartileMean(v), 3.5);
}

TEST(StatsTest, QuantileInterpolatesLinearly) {
  const std::vector<double> v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.25), 1.75);  // numpy.quantile: 1.75
  EXPECT_DOUBLE_EQ(Quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 4.0);
}

TEST(StatsTest, ComputeAggregateDispatches) {
  const std::vector<double> v = {1, 2, 3, 4, 5, 6, 7, 8, 9, 1000};
  EXPECT_DOUBLE_EQ(ComputeAggregate(Aggregate::kMean, v), 104.5);
  EXPECT_DOUBLE_EQ(ComputeAggregate(Aggregate::kMedian, v), 5.5);
  EXPECT_DOUBLE_EQ(ComputeAggregate(Aggregate::kInterquartileMean, v), 5.5);
  EXPECT_DOUBLE_EQ(ComputeAggregate(Aggregate::kStdDev, v), StdDev(v));
  EXPECT_EQ(AggregateName(Aggregate::kInterquartileMean), "iqm");
}

// --- Probability of improvement ---------------------------------------------

TEST(StatsTest, ProbabilityOfImprovementSmallCases) {
  auto poi = [](std::vector<double> x, std::vector<double> y) {
    return ProbabilityOfImprovement(ScoreMatrix::SingleTask(x),
                                    ScoreMatrix::SingleTask(y));
  };
  EXPECT_DOUBLE_EQ(poi({3, 4}, {1, 2}), 1.0);
  EXPECT_DOUBLE_EQ(poi({1, 2}, {3, 4}), 0.0);
  EXPECT_DOUBLE_EQ(poi({1, 2, 3}, {1, 2, 3}), 0.5);
  // Pairs against 2: 1 < 2, 2 = 2 (1/2), 3 > 2: 1.5 / 3.
  EXPECT_DOUBLE_EQ(poi({1, 2, 3}, {2}), 0.5);
  // x = {1, 2, 2, 5}, y = {2, 3}: 5 beats both (2), each 2 ties one 2
  // (2 * 1/2): 3 of 8 pairs.
  EXPECT_DOUBLE_EQ(poi({1, 2, 2, 5}, {2, 3}), 3.0 / 8.0);
  EXPECT_DOUBLE_EQ(poi({2, 3}, {1, 2, 2, 5}), 5.0 / 8.0);
}

TEST(StatsTest, ProbabilityOfImprovementAveragesTasks) {
  // Task 0: x always better (1); task 1: x always worse (0).
  const ScoreMatrix x = ScoreMatrix::FromRows({{10, 0}, {11, 1}});
  const ScoreMatrix y = ScoreMatrix::FromRows({{1, 5}, {2, 6}, {3, 7}});
  EXPECT_DOUBLE_EQ(ProbabilityOfImprovement(x, y), 0.5);
}

TEST(StatsTest, ProbabilityOfImprovementIntervalContainsPoint) {
  const std::vector<double> x = {5, 6, 7, 8, 9, 3, 6, 7};
  const std::vector<double> y = {1, 2, 3, 4, 5, 6, 2, 3};
  const Estimate e = ProbabilityOfImprovementCi(ScoreMatrix::SingleTask(x),
                                                ScoreMatrix::SingleTask(y),
                                                {.resamples = 500, .seed = 3});
  EXPECT_GT(e.point, 0.8);
  EXPECT_LE(e.lower, e.point);
  EXPECT_GE(e.upper, e.point);
  EXPECT_LT(e.lower, e.upper);
  EXPECT_LE(e.upper, 1.0);
  EXPECT_GT(e.lower, 0.5);
}

// --- Stratified bootstrap -----------------------------------------------------

TEST(StatsTest, BootstrapIsReproducibleAndSeeded) {
  const std::vector<double> v = {3, 1, 4, 1, 5, 9, 2, 6, 5, 3, 5};
  const BootstrapOptions a{.resamples = 300, .seed = 7};
  const Estimate e1 = StratifiedBootstrapCi(v, Aggregate::kInterquartileMean, a);
  const Estimate e2 = StratifiedBootstrapCi(v, Aggregate::kInterquartileMean, a);
  EXPECT_EQ(e1.lower, e2.lower);
  EXPECT_EQ(e1.upper, e2.upper);
  EXPECT_DOUBLE_EQ(e1.point, InterquartileMean(v));
  EXPECT_LT(e1.lower, e1.upper);

  BootstrapOptions b = a;
  b.seed = 8;
  BootstrapOptions c = a;
  c.stream_index = 1;
  const Estimate e3 = StratifiedBootstrapCi(v, Aggregate::kInterquartileMean, b);
  const Estimate e4 = StratifiedBootstrapCi(v, Aggregate::kInterquartileMean, c);
  EXPECT_TRUE(e3.lower != e1.lower || e3.upper != e1.upper);
  EXPECT_TRUE(e4.lower != e1.lower || e4.upper != e1.upper);
}

TEST(StatsTest, BootstrapResamplesWithinEachTask) {
  // Each task is constant, so a resample within tasks always has mean 50;
  // resampling across tasks would not.
  const ScoreMatrix m =
      ScoreMatrix::FromRows({{0, 100}, {0, 100}, {0, 100}, {0, 100}, {0, 100}});
  const Estimate e = StratifiedBootstrapCi(m, Aggregate::kMean, {.seed = 1});
  EXPECT_DOUBLE_EQ(e.point, 50.0);
  EXPECT_DOUBLE_EQ(e.lower, 50.0);
  EXPECT_DOUBLE_EQ(e.upper, 50.0);
}

TEST(StatsTest, BootstrapIntervalOfMeanCoversTrueMean) {
  // 200 independent samples of n = 30 from N(10, 2^2), each with a 95%
  // percentile interval of the mean from 2000 resamples. The percentile
  // bootstrap is slightly liberal at n = 30 (about 0.93-0.94); with 200
  // trials the binomial standard error is about 0.017, so [0.90, 0.98]
  // holds a correct method and rejects one that is badly off.
  constexpr int kTrials = 200;
  constexpr int kN = 30;
  constexpr double kTrueMean = 10.0;
  Pcg64 data_rng(20240601);
  int covered = 0;
  std::vector<double> sample(kN);
  for (int trial = 0; trial < kTrials; ++trial) {
    for (double& x : sample) x = kTrueMean + 2.0 * data_rng.Normal();
    const Estimate e = StratifiedBootstrapCi(
        sample, Aggregate::kMean,
        {.seed = 99, .stream_index = static_cast<uint64_t>(trial)});
    if (e.lower <= kTrueMean && kTrueMean <= e.upper) ++covered;
  }
  const double coverage = static_cast<double>(covered) / kTrials;
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.98);
}

// --- Learning curves ----------------------------------------------------------

TEST(StatsTest, RollingStatisticsUseEpisodesSoFarAtTheStart) {
  const std::vector<double> v = {1, 5, 3, 2, 8, 4};
  const std::vector<double> mean = RollingMean(v, 3);
  const std::vector<double> expected_mean = {1, 3, 3, 10.0 / 3.0, 13.0 / 3.0,
                                             14.0 / 3.0};
  ASSERT_EQ(mean.size(), v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    EXPECT_DOUBLE_EQ(mean[i], expected_mean[i]) << i;
  }
  EXPECT_EQ(RollingMax(v, 3), (std::vector<double>{1, 5, 5, 5, 8, 8}));
  EXPECT_EQ(RollingMin(v, 3), (std::vector<double>{1, 1, 1, 2, 2, 2}));
  EXPECT_EQ(RollingMax(v, 1), v);
  EXPECT_EQ(RollingMin(v, 100), (std::vector<double>{1, 1, 1, 1, 1, 1}));
}

TEST(StatsTest, AreaUnderCurveIsMeanReturn) {
  EXPECT_DOUBLE_EQ(AreaUnderCurve(std::vector<double>{10, 20, 30, 500}), 140.0);
}

TEST(StatsTest, FirstCrossingNeedsAFullWindow) {
  // Returns rise 1, 2, 3, ...: the mean of returns[i-9..i] is i - 3.5, so
  // with window 10 it first reaches 20 at i = 23.5 -> i = 24.
  std::vector<double> returns(40);
  for (size_t i = 0; i < returns.size(); ++i) returns[i] = static_cast<double>(i + 1);
  const ThresholdCrossing c = FirstCrossing(returns, 20.0, 10);
  ASSERT_TRUE(c.reached);
  EXPECT_EQ(c.episode, 24u);
  EXPECT_FALSE(FirstCrossing(returns, 1000.0, 10).reached);

  // A partial window never counts: 3 episodes of 500 with window 100.
  EXPECT_FALSE(FirstCrossing(std::vector<double>{500, 500, 500}, 195.0).reached);
  // Exactly at the threshold counts ("reaches").
  std::vector<double> flat(100, 195.0);
  const ThresholdCrossing at = FirstCrossing(flat, 195.0);
  ASSERT_TRUE(at.reached);
  EXPECT_EQ(at.episode, 99u);
}

TEST(StatsTest, SummarizeCrossingsTreatsUnreachedAsInfinite) {
  const ThresholdCrossing no{};
  auto yes = [](size_t e) { return ThresholdCrossing{true, e}; };

  // Reached 3 of 4: sorted {100, 200, 300, inf}, median (200 + 300) / 2.
  std::vector<ThresholdCrossing> most = {yes(300), no, yes(100), yes(200)};
  CrossingSummary s = SummarizeCrossings(most);
  EXPECT_EQ(s.runs, 4u);
  EXPECT_EQ(s.reached, 3u);
  EXPECT_DOUBLE_EQ(s.fraction_reached, 0.75);
  ASSERT_TRUE(s.median_reached);
  EXPECT_DOUBLE_EQ(s.median_episode, 250.0);

  // Reached 2 of 4: the upper middle value is +inf, so the median is censored.
  std::vector<ThresholdCrossing> half = {yes(100), no, yes(50), no};
  s = SummarizeCrossings(half);
  EXPECT_DOUBLE_EQ(s.fraction_reached, 0.5);
  EXPECT_FALSE(s.median_reached);

  // Reached 2 of 3: median is the middle value, 70.
  std::vector<ThresholdCrossing> odd = {yes(70), no, yes(10)};
  s = SummarizeCrossings(odd);
  ASSERT_TRUE(s.median_reached);
  EXPECT_DOUBLE_EQ(s.median_episode, 70.0);
}

// --- Bands --------------------------------------------------------------------

// I_x(a, b) against mpmath's betainc (25 digits), and its quantile as its
// inverse: Beta(1, 1) is uniform, and the 2.5 % point of Beta(5, 6) is the
// Clopper-Pearson lower end of 5 of 10 at 95 %.
TEST(StatsTest, BetaCdfAndQuantileMatchReferenceValues) {
  EXPECT_NEAR(BetaCdf(0.3, 2, 3), 0.3483, 1e-13);
  EXPECT_NEAR(BetaCdf(0.1, 0.5, 0.5), 0.2048327646991334575, 1e-13);
  EXPECT_EQ(BetaCdf(0.0, 2, 3), 0.0);
  EXPECT_EQ(BetaCdf(1.0, 2, 3), 1.0);
  EXPECT_NEAR(BetaQuantile(0.37, 1, 1), 0.37, 1e-14);
  EXPECT_NEAR(BetaQuantile(0.025, 5, 6), 0.187086028447, 1e-11);
  EXPECT_NEAR(BetaCdf(BetaQuantile(0.9, 0.5, 3), 0.5, 3), 0.9, 1e-13);
  EXPECT_EQ(BetaQuantile(0.0, 2, 3), 0.0);
  EXPECT_EQ(BetaQuantile(1.0, 2, 3), 1.0);
}

TEST(StatsTest, StudentTQuantileMatchesTables) {
  EXPECT_NEAR(StudentTQuantile(0.975, 1), 12.706204736, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.975, 4), 2.776445105, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.975, 9), 2.262157163, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.975, 29), 2.045229642, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.95, 10), 1.812461123, 1e-8);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e7), 1.959963985, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.025, 9), -2.262157163, 1e-8);
}

TEST(StatsTest, MeanBandByHand) {
  // Two runs: at each index mean (a + b) / 2, s = |a - b| / sqrt(2), half
  // width t_{0.975, 1} * s / sqrt(2) = 12.7062 * |a - b| / 2.
  const std::vector<std::vector<double>> curves = {{0, 10, 5}, {2, 10, 1}};
  const CurveBand band = MeanBand(curves);
  const double t = StudentTQuantile(0.975, 1);
  EXPECT_DOUBLE_EQ(band.mean[0], 1.0);
  EXPECT_NEAR(band.lower[0], 1.0 - t, 1e-12);
  EXPECT_NEAR(band.upper[0], 1.0 + t, 1e-12);
  EXPECT_DOUBLE_EQ(band.lower[1], 10.0);
  EXPECT_DOUBLE_EQ(band.upper[1], 10.0);
  EXPECT_NEAR(band.upper[2] - band.lower[2], 4.0 * t, 1e-12);

  const std::vector<std::vector<double>> one = {{3, 4}};
  const CurveBand single = MeanBand(one);
  EXPECT_EQ(single.lower, single.mean);
  EXPECT_EQ(single.upper, single.mean);
}

// Returns near 0 with two seeds: the t band reaches below 0 (and above
// the cap), which no mean of returns in [0, 500] can; clamped, it does not.
TEST(StatsTest, ClampBandKeepsTheBandInTheRange) {
  const std::vector<std::vector<double>> curves = {{0, 10, 499}, {9, 30, 500}};
  const CurveBand raw = MeanBand(curves);
  ASSERT_LT(raw.lower[0], 0.0);  // the case this is for
  ASSERT_GT(raw.upper[2], 500.0);
  const CurveBand band = ClampBand(raw, 0.0, 500.0);
  EXPECT_EQ(band.mean, raw.mean);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_GE(band.lower[i], 0.0) << i;
    EXPECT_LE(band.upper[i], 500.0) << i;
    EXPECT_LE(band.lower[i], band.mean[i]) << i;
    EXPECT_GE(band.upper[i], band.mean[i]) << i;
  }
  // Inside the range nothing moves; an infinite end clamps nothing.
  EXPECT_EQ(band.upper[0], raw.upper[0]);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ClampBand(raw, -inf, inf).lower, raw.lower);
}

TEST(StatsTest, MeanBandCoversTrueMeanPointwise) {
  // 10 runs of 500 independent N(0, 1) points: the 95% t band should cover 0
  // at about 95% of indices (binomial s.e. about 0.01 over 500 points).
  constexpr size_t kRuns = 10;
  constexpr size_t kLength = 500;
  Pcg64 rng(5);
  std::vector<std::vector<double>> curves(kRuns, std::vector<double>(kLength));
  for (auto& curve : curves) {
    for (double& x : curve) x = rng.Normal();
  }
  const CurveBand band = MeanBand(curves);
  size_t covered = 0;
  for (size_t i = 0; i < kLength; ++i) {
    if (band.lower[i] <= 0.0 && 0.0 <= band.upper[i]) ++covered;
  }
  const double coverage = static_cast<double>(covered) / kLength;
  EXPECT_GE(coverage, 0.92);
  EXPECT_LE(coverage, 0.98);
}

// Holm 1979 on a worked example: alpha = 0.05, m = 4, p sorted 0.01, 0.02,
// 0.03, 0.04 against levels 0.0125, 0.0167, 0.025, 0.05: the first rejects,
// the second (0.02 > 0.0167) stops the procedure, so the last two do not
// reject although 0.04 < 0.05. Bonferroni alone would reject only the first;
// uncorrected tests would reject all four.
TEST(StatsTest, HolmStepsDownAndStopsAtTheFirstAcceptance) {
  const std::vector<double> p = {0.03, 0.01, 0.04, 0.02};  // not in order
  const std::vector<HolmStep> steps = HolmLevels(p, 0.05);
  EXPECT_EQ(steps[1].rank, 0u);
  EXPECT_EQ(steps[3].rank, 1u);
  EXPECT_EQ(steps[0].rank, 2u);
  EXPECT_EQ(steps[2].rank, 3u);
  EXPECT_DOUBLE_EQ(steps[1].level, 0.05 / 4);
  EXPECT_DOUBLE_EQ(steps[3].level, 0.05 / 3);
  EXPECT_DOUBLE_EQ(steps[0].level, 0.05 / 2);
  EXPECT_DOUBLE_EQ(steps[2].level, 0.05);
  EXPECT_EQ(HolmReject(p, 0.05), (std::vector<bool>{false, true, false, false}));
  // All below their levels: all rejected; equal p-values rank by index.
  EXPECT_EQ(HolmReject(std::vector<double>{0.001, 0.02, 0.001}, 0.05),
            (std::vector<bool>{true, true, true}));
  const std::vector<HolmStep> tied = HolmLevels(std::vector<double>{0.5, 0.5}, 0.05);
  EXPECT_EQ(tied[0].rank, 0u);
  EXPECT_EQ(tied[1].rank, 1u);
  EXPECT_TRUE(HolmReject(std::vector<double>{}, 0.05).empty());
}

TEST(StatsTest, BootstrapPValueCountsTheSmallerTailTwice) {
  const std::vector<double> s = {0.1, 0.2, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95};
  // Below 0.5: 2, equal: 1 (half each side), above: 5 -> 2 * 2.5 / 8.
  EXPECT_DOUBLE_EQ(BootstrapPValue(s, 0.5), 2 * 2.5 / 8);
  EXPECT_DOUBLE_EQ(BootstrapPValue(s, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(BootstrapPValue(s, 0.65), 1.0);  // 4 and 4: capped at 1
  EXPECT_DOUBLE_EQ(BootstrapPValue(std::vector<double>{0.5, 0.5}, 0.5), 1.0);
}

// The resamples are the very draws behind the interval, so a level chosen
// after the fact (Holm) uses the same bootstrap as the 95% interval.
TEST(StatsTest, ProbabilityOfImprovementResamplesGiveItsInterval) {
  const std::vector<double> x = {3, 5, 6, 8, 9, 4};
  const std::vector<double> y = {1, 4, 2, 5, 3};
  BootstrapOptions o;
  o.resamples = 3000;
  o.seed = 5;
  o.stream_index = 2;
  const ScoreMatrix mx = ScoreMatrix::SingleTask(x), my = ScoreMatrix::SingleTask(y);
  const std::vector<double> r = ProbabilityOfImprovementResamples(mx, my, o);
  ASSERT_EQ(r.size(), 3000u);
  const Estimate ci = ProbabilityOfImprovementCi(mx, my, o);
  const Estimate same = PercentileIntervalOf(ci.point, r, 0.95);
  EXPECT_EQ(same.lower, ci.lower);
  EXPECT_EQ(same.upper, ci.upper);
  const Estimate wider = PercentileIntervalOf(ci.point, r, 0.99);
  EXPECT_LE(wider.lower, ci.lower);
  EXPECT_GE(wider.upper, ci.upper);
  EXPECT_LT(wider.upper - wider.lower, 1.0);
}

TEST(StatsTest, ProbabilityOfImprovementResamplesEqualPairwiseCountingBitForBit) {
  // The rank-count resampler against the pairwise count on the same draws:
  // ties, infinities (censored runs), two tasks, unequal sizes.
  Pcg64 gen(11);
  std::vector<std::vector<double>> xr, yr;
  for (int i = 0; i < 13; ++i) {
    const double v = std::floor(gen.NextDouble() * 6);
    xr.push_back({v, i % 5 == 0 ? INFINITY : v * 2});
  }
  for (int i = 0; i < 9; ++i) {
    const double v = std::floor(gen.NextDouble() * 6);
    yr.push_back({v, i % 4 == 0 ? -INFINITY : v});
  }
  const ScoreMatrix x = ScoreMatrix::FromRows(xr), y = ScoreMatrix::FromRows(yr);
  BootstrapOptions o;
  o.resamples = 500;
  o.seed = 3;
  const std::vector<double> fast = ProbabilityOfImprovementResamples(x, y, o);
  // The same draws by hand: x's runs task by task, then y's.
  Pcg64 rng = MakeStream(o.seed, Stream::kBootstrap, o.stream_index);
  for (int r = 0; r < o.resamples; ++r) {
    std::vector<std::vector<double>> bx(x.runs(), std::vector<double>(2)),
        by(y.runs(), std::vector<double>(2));
    for (size_t t = 0; t < 2; ++t) {
      for (size_t i = 0; i < x.runs(); ++i) bx[i][t] = x.at(rng.UniformInt(x.runs()), t);
    }
    for (size_t t = 0; t < 2; ++t) {
      for (size_t i = 0; i < y.runs(); ++i) by[i][t] = y.at(rng.UniformInt(y.runs()), t);
    }
    const double slow =
        ProbabilityOfImprovement(ScoreMatrix::FromRows(bx), ScoreMatrix::FromRows(by));
    ASSERT_EQ(fast[r], slow) << "resample " << r;
  }
}

TEST(StatsTest, NormalQuantileMatchesTables) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963984540054, 1e-8);
  EXPECT_NEAR(NormalQuantile(0.95), 1.644853626951472, 1e-8);
  EXPECT_NEAR(NormalQuantile(0.001), -3.090232306167813, 1e-8);
  EXPECT_EQ(NormalQuantile(0.5), 0.0);
}

TEST(StatsTest, PocockTypeSpendingSpendsAlphaByTheEnd) {
  EXPECT_EQ(PocockTypeSpending(0.05, 0.0), 0.0);
  EXPECT_NEAR(PocockTypeSpending(0.05, 1.0), 0.05, 1e-16);
  EXPECT_NEAR(PocockTypeSpending(0.05, 0.5), 0.05 * std::log(1 + (std::exp(1.0) - 1) / 2),
              1e-15);
}

TEST(StatsTest, DefaultResamplesAreAtLeastTenThousand) {
  EXPECT_GE(BootstrapOptions{}.resamples, 10000);
}

}  // namespace
}  // namespace qpole

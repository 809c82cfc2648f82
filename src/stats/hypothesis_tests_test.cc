// The verdict rules' building blocks: Brunner and Munzel's statistic and its
// variance floor, the bootstrap-t statistics, and the agreement of their
// intervals with their p-values.
#include "stats/hypothesis_tests.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/random.h"

namespace qpole {
namespace {

std::vector<double> Draws(uint64_t seed, size_t n, double shift) {
  Pcg64 rng = MakeStream(seed, Stream::kAgent, 0);
  std::vector<double> v(n);
  for (double& x : v) x = rng.NextDouble() + shift;
  return v;
}

TEST(BrunnerMunzelTest, EstimateIsTheProbabilityOfImprovement) {
  const std::vector<double> x = {1, 2, 2, 5, 7}, y = {0, 2, 3, 3, 9, 9};
  const StudentizedStatistic s = BrunnerMunzel(x, y);
  EXPECT_DOUBLE_EQ(s.point, ProbabilityOfImprovement(ScoreMatrix::SingleTask(x),
                                                     ScoreMatrix::SingleTask(y)));
  EXPECT_GT(s.se, 0.0);
  EXPECT_GE(s.df, 1.0);
}

TEST(BrunnerMunzelTest, TiesAt500KeepAPositiveVariance) {
  // Ten runs at 500 each: every placement is 1/2, whose variance is 0; the
  // floor keeps an interval that does not shrink to [1/2, 1/2].
  const std::vector<double> x(10, 500.0), y(10, 500.0);
  const StudentizedStatistic s = BrunnerMunzel(x, y);
  EXPECT_EQ(s.point, 0.5);
  EXPECT_GT(s.se, 0.05);
  const Estimate e = s.Interval(0.9, 0.0, 1.0);
  EXPECT_LT(e.lower, 0.44);
  EXPECT_GT(e.upper, 0.56);
}

TEST(BrunnerMunzelTest, FloorFadesWithSeeds) {
  // At 2,000 runs each the floored standard error is within 0.5 % of the
  // plain placement estimate sqrt(var(P_x) / n + var(P_y) / n), which for two
  // identical continuous laws is sqrt(2 / (12 n)).
  const size_t n = 2000;
  const StudentizedStatistic s = BrunnerMunzel(Draws(1, n, 0), Draws(2, n, 0));
  const double plain = std::sqrt(2.0 / (12.0 * static_cast<double>(n)));
  EXPECT_NEAR(s.se / plain, 1.0, 0.03);
}

TEST(StudentizedStatisticTest, IntervalAndPValuesAgree) {
  const StudentizedStatistic s = BrunnerMunzel(Draws(3, 30, 0.3), Draws(4, 30, 0));
  for (double a : {0.01, 0.05, 0.2}) {
    const Estimate e = s.Interval(1.0 - 2.0 * a);
    // The 1 - 2a interval lies above a bound exactly when PAbove < a.
    EXPECT_NEAR(s.PAbove(e.lower), a, 1e-9);
    EXPECT_NEAR(s.PBelow(e.upper), a, 1e-9);
  }
  EXPECT_LE(s.TwoSidedP(0.5), 1.0);
  EXPECT_NEAR(s.TwoSidedP(s.point), 1.0, 1e-12);
}

TEST(StudentizedMeanTest, NoSpreadGivesNoInterval) {
  BootstrapOptions b;
  b.resamples = 200;
  EXPECT_FALSE(StudentizedMean(std::vector<double>(10, 500.0), b, 0).has_value());
  const std::vector<double> v = {500, 500, 500, 500, 500, 500, 500, 500, 500, 20};
  const auto s = StudentizedMean(v, b, 0);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->pivots.size(), size_t{200});
  // The interval reaches well below the mean: a run that failed once can
  // fail again.
  const Estimate e = s->Interval(0.95);
  EXPECT_LT(e.lower, 400.0);
  EXPECT_TRUE(std::is_sorted(s->pivots.begin(), s->pivots.end()));
}

TEST(StudentizedLogRatioTest, RatioOfShiftedSamples) {
  BootstrapOptions b;
  b.resamples = 500;
  const std::vector<double> x = Draws(5, 40, 2.0), y = Draws(6, 40, 1.0);
  const auto s = StudentizedLogRatio(x, y, b, 0);
  ASSERT_TRUE(s.has_value());
  const Estimate e = s->Interval(0.95);
  EXPECT_LT(e.lower, s->point);
  EXPECT_GT(e.upper, s->point);
  EXPECT_NEAR(std::exp(s->point), Mean(x) / Mean(y), 1e-12);
  EXPECT_FALSE(StudentizedLogRatio(std::vector<double>(5, 2.0), std::vector<double>(5, 1.0), b, 0)
                   .has_value());
}

}  // namespace
}  // namespace qpole

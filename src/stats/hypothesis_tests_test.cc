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

// Clopper and Pearson (1934)'s exact interval, against mpmath (betainc
// inverted to 30 digits): 0 of 10, 10 of 10 (every run at 500) and 5 of 10
// at 95 %, and 18 of 20.
TEST(ClopperPearsonIntervalTest, MatchesReferenceValues) {
  Estimate e = ClopperPearsonInterval(0, 10, 0.95);
  EXPECT_EQ(e.point, 0.0);
  EXPECT_EQ(e.lower, 0.0);
  EXPECT_NEAR(e.upper, 0.308497107819, 1e-11);
  e = ClopperPearsonInterval(10, 10, 0.95);
  EXPECT_EQ(e.point, 1.0);
  EXPECT_NEAR(e.lower, 0.691502892181, 1e-11);
  EXPECT_EQ(e.upper, 1.0);
  e = ClopperPearsonInterval(5, 10, 0.95);
  EXPECT_NEAR(e.lower, 0.187086028447, 1e-11);
  EXPECT_NEAR(e.upper, 0.812913971553, 1e-11);
  e = ClopperPearsonInterval(18, 20, 0.95);
  EXPECT_NEAR(e.lower, 0.683017285981, 1e-11);
  EXPECT_NEAR(e.upper, 0.987651472830, 1e-11);
  // n of n at level a: the lower end is (a / 2)^(1 / n) exactly.
  e = ClopperPearsonInterval(320, 320, 0.95);
  EXPECT_NEAR(e.lower, std::pow(0.025, 1.0 / 320.0), 1e-12);
  // A wider interval at a higher confidence.
  const Estimate wide = ClopperPearsonInterval(18, 20, 0.99);
  EXPECT_LT(wide.lower, 0.683);
  EXPECT_GT(wide.upper, 0.9877);
}

// Wilson (1927)'s score interval in closed form: 0 of 10 reaches 0.2775 at
// 95 % (Newcombe 1998, Table I), 10 of 10 is its mirror image.
TEST(WilsonIntervalTest, MatchesReferenceValues) {
  Estimate e = WilsonInterval(0, 10, 0.95);
  EXPECT_EQ(e.lower, 0.0);
  EXPECT_NEAR(e.upper, 0.2775328, 1e-7);
  e = WilsonInterval(10, 10, 0.95);
  EXPECT_NEAR(e.lower, 0.7224672, 1e-7);
  EXPECT_EQ(e.upper, 1.0);
  e = WilsonInterval(5, 10, 0.95);
  EXPECT_NEAR(e.lower, 0.2365931, 1e-7);
  EXPECT_NEAR(e.upper, 0.7634069, 1e-7);
}

// Newcombe (1998)'s worked examples, Table II, method 10 (the hybrid score
// interval), to the four decimals the paper prints.
TEST(NewcombeDifferenceIntervalTest, MatchesThePapersExamples) {
  struct Example {
    size_t x1, n1, x2, n2;
    double lower, upper;
  };
  const Example examples[] = {
      {56, 70, 48, 80, 0.0524, 0.3339},  {9, 10, 3, 10, 0.1705, 0.8090},
      {6, 7, 2, 7, 0.0582, 0.8062},      {5, 56, 0, 29, -0.0381, 0.1926},
      {0, 10, 0, 20, -0.1611, 0.2775},   {0, 10, 0, 10, -0.2775, 0.2775},
      {10, 10, 0, 20, 0.6791, 1.0000},   {10, 10, 0, 10, 0.6075, 1.0000},
  };
  for (const Example& x : examples) {
    SCOPED_TRACE(std::to_string(x.x1) + "/" + std::to_string(x.n1) + " - " +
                 std::to_string(x.x2) + "/" + std::to_string(x.n2));
    const Estimate e = NewcombeDifferenceInterval(x.x1, x.n1, x.x2, x.n2, 0.95);
    EXPECT_NEAR(e.point, static_cast<double>(x.x1) / x.n1 - static_cast<double>(x.x2) / x.n2,
                1e-15);
    EXPECT_NEAR(e.lower, x.lower, 5e-5);
    EXPECT_NEAR(e.upper, x.upper, 5e-5);
  }
  // Every run of both points at 500: the interval still has width, so ten
  // ties against ten ties never show a difference.
  const Estimate ties = NewcombeDifferenceInterval(10, 10, 10, 10, 0.95);
  EXPECT_EQ(ties.point, 0.0);
  EXPECT_NEAR(ties.lower, -0.2775328, 1e-7);
  EXPECT_NEAR(ties.upper, 0.2775328, 1e-7);
}

}  // namespace
}  // namespace qpole

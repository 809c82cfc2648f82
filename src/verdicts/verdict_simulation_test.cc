// The verdict rules' error rates at a small size (docs/statistics.md's table
// comes from build/bench/verdict_sim at full size): under no effect the rule
// seldom says "holds", at the equivalence margin it seldom says "no meaningful
// difference", at a large effect it mostly holds; the same for "best" over 5
// points; rate claims at their hard cases; and the simulation is
// deterministic whatever the thread count.
#include "verdicts/verdict_simulation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace qpole {
namespace {

// 200 studies, looks at 10, 20, 40, 80, 1,000 resamples (small enough for
// the sanitizer suite), and a margin of 0.15 on P so that equivalence is
// within reach of 80 seeds.
SimulationOptions Small() {
  SimulationOptions o;
  o.studies = 200;
  o.max_seeds = 80;
  o.resamples = 1000;
  o.threads = 2;
  o.margin = 0.15;
  return o;
}

// A rank-based case: the named point at P(X > Y) = effect over points - 1
// others, all with CartPole's squared failures around `solved`.
SimulationCase Case(ClaimKind kind, size_t points, double effect, double solved = 0.3) {
  SimulationCase c;
  c.kind = kind;
  c.points = {{solved + 2.0 * (effect - 0.5)}};
  for (size_t p = 1; p < points; ++p) c.points.push_back({solved});
  return c;
}

// The rate may exceed `bound` by three binomial standard errors at most.
void ExpectRateAtMost(const SimulationResult& r, size_t count, double bound) {
  const double se = std::sqrt(bound * (1 - bound) / static_cast<double>(r.studies));
  EXPECT_LE(r.Rate(count), bound + 3 * se) << r.sim.name << ": " << count << " of " << r.studies;
}

TEST(VerdictSimulationTest, BetterKeepsItsErrorRatesAndHasPower) {
  const SimulationOptions o = Small();
  // No effect: a false "holds" (one-sided) at most alpha / 2, a false "does
  // not hold" likewise; "no meaningful difference" is the right answer and
  // should be common with a margin of 0.15.
  const SimulationResult null = SimulateVerdicts(Case(ClaimKind::kBetter, 2, 0.5), o);
  ExpectRateAtMost(null, null.holds, 0.025);
  ExpectRateAtMost(null, null.does_not_hold, 0.025);
  EXPECT_GT(null.Rate(null.no_difference), 0.5);
  // At the margin (A = 0.65): "no meaningful difference" is wrong.
  const SimulationResult edge = SimulateVerdicts(Case(ClaimKind::kBetter, 2, 0.65), o);
  ExpectRateAtMost(edge, edge.no_difference, 0.05);
  // A large effect (A = 0.8) holds in most studies, before the cap.
  const SimulationResult large = SimulateVerdicts(Case(ClaimKind::kBetter, 2, 0.8), o);
  EXPECT_GT(large.Rate(large.holds), 0.8);
  EXPECT_LT(large.mean_seeds, 40.0);
}

TEST(VerdictSimulationTest, BestOfFiveKeepsItsErrorRates) {
  const SimulationOptions o = Small();
  const SimulationResult null = SimulateVerdicts(Case(ClaimKind::kBest, 5, 0.5), o);
  ExpectRateAtMost(null, null.holds, 0.025);
  const SimulationResult edge = SimulateVerdicts(Case(ClaimKind::kBest, 5, 0.65), o);
  ExpectRateAtMost(edge, edge.no_difference, 0.05);
  const SimulationResult large = SimulateVerdicts(Case(ClaimKind::kBest, 5, 0.8), o);
  EXPECT_GT(large.Rate(large.holds), 0.6);
}

// Where most runs tie at 500 (solved 0.97 against 0.85, A = 0.56, the default
// margin), the percentile bootstrap's interval of P collapsed to [1/2, 1/2]
// and said "no meaningful difference" in about 21 % of studies; the rule must
// keep it within its 5 %.
TEST(VerdictSimulationTest, TiesAt500KeepTheEquivalenceErrorRate) {
  SimulationOptions o = Small();
  o.margin.reset();
  const SimulationResult better = SimulateVerdicts(Case(ClaimKind::kBetter, 2, 0.56, 0.85), o);
  ExpectRateAtMost(better, better.no_difference, 0.05);
  const SimulationResult best = SimulateVerdicts(Case(ClaimKind::kBest, 5, 0.56, 0.85), o);
  ExpectRateAtMost(best, best.no_difference, 0.05);
}

// A mean-based claim at the true mean of runs that mostly score 500 (solved
// 0.948, failures at 10-30): ten runs at 500 gave the interval [500, 500],
// a false "holds" in about 60 % of studies.
TEST(VerdictSimulationTest, AboveAtTheTrueMeanSeldomDecides) {
  SimulationOptions o = Small();
  o.margin.reset();
  o.resamples = 2000;
  SimulationCase c;
  c.kind = ClaimKind::kAbove;
  c.points = {{0.948, FailureShape::kLow}};
  c.threshold = c.points[0].Mean();
  const SimulationResult r = SimulateVerdicts(c, o);
  ExpectRateAtMost(r, r.holds, 0.025);
  ExpectRateAtMost(r, r.does_not_hold, 0.025);
}

// Rate claims at their hard cases (RateSimulationCases, the default margin
// 0.1): at the threshold, a false "holds" or "does not hold" at most alpha /
// 2 each, at fixed 10 seeds and with seeds chosen by the data; every run at
// 500 against 0.9 holds once the seeds allow it (80 seeds), and two points
// that both always tie at 500 are never told apart; at threshold + margin, "no
// meaningful difference" at most alpha.
TEST(VerdictSimulationTest, RateClaimsKeepTheirErrorRates) {
  SimulationOptions o = Small();
  o.margin.reset();
  SimulationOptions fixed = o;
  fixed.first_seeds = fixed.max_seeds = 10;
  for (const SimulationCase& c : RateSimulationCases(FailureShape::kSquared)) {
    SCOPED_TRACE(c.name);
    for (const SimulationOptions& plan : {o, fixed}) {
      const SimulationResult r = SimulateVerdicts(c, plan);
      if (c.wrong == "holds, does not hold") {
        ExpectRateAtMost(r, r.holds, 0.025);
        ExpectRateAtMost(r, r.does_not_hold, 0.025);
      } else if (c.wrong == "no meaningful difference") {
        ExpectRateAtMost(r, r.no_difference, 0.05);
      }
    }
  }
  SimulationCase all;
  all.kind = ClaimKind::kRate;
  all.points = {{1.0}};
  all.threshold = 0.9;
  const SimulationResult r = SimulateVerdicts(all, o);
  EXPECT_EQ(r.holds, r.studies);
  EXPECT_EQ(r.mean_seeds, 80.0);
  all.points = {{1.0}, {1.0}};
  const SimulationResult ties = SimulateVerdicts(all, o);
  EXPECT_EQ(ties.holds + ties.does_not_hold, 0u);
  // ... and are shown equivalent once the seeds allow (80 of 80 against 80
  // of 80: the look's interval about +- 0.07, inside +- 0.1).
  EXPECT_EQ(ties.no_difference, ties.studies);
}

TEST(VerdictSimulationTest, SameResultWhateverTheThreads) {
  SimulationOptions o = Small();
  o.studies = 40;
  const SimulationCase c = Case(ClaimKind::kBest, 3, 0.6);
  const SimulationResult a = SimulateVerdicts(c, o);
  o.threads = 1;
  const SimulationResult b = SimulateVerdicts(c, o);
  EXPECT_EQ(a.holds, b.holds);
  EXPECT_EQ(a.no_difference, b.no_difference);
  EXPECT_EQ(a.inconclusive, b.inconclusive);
  EXPECT_EQ(a.mean_seeds, b.mean_seeds);
}

}  // namespace
}  // namespace qpole

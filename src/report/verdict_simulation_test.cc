// The verdict rules' error rates at a small size (docs/statistics.md's table
// comes from build/bench/verdict_sim at full size): under no effect the rule
// seldom says "holds", at the equivalence margin it seldom says "no meaningful
// difference", at a large effect it mostly holds; the same for "best" over 5
// points; and the simulation is deterministic whatever the thread count.
#include "report/verdict_simulation.h"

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
  const SimulationResult null = SimulateVerdicts({"null", ClaimKind::kBetter, 2, 0.5}, o);
  ExpectRateAtMost(null, null.holds, 0.025);
  ExpectRateAtMost(null, null.does_not_hold, 0.025);
  EXPECT_GT(null.Rate(null.no_difference), 0.5);
  // At the margin (A = 0.65): "no meaningful difference" is wrong.
  const SimulationResult edge = SimulateVerdicts({"edge", ClaimKind::kBetter, 2, 0.65}, o);
  ExpectRateAtMost(edge, edge.no_difference, 0.05);
  // A large effect (A = 0.8) holds in most studies, before the cap.
  const SimulationResult large = SimulateVerdicts({"large", ClaimKind::kBetter, 2, 0.8}, o);
  EXPECT_GT(large.Rate(large.holds), 0.8);
  EXPECT_LT(large.mean_seeds, 40.0);
}

TEST(VerdictSimulationTest, BestOfFiveKeepsItsErrorRates) {
  const SimulationOptions o = Small();
  const SimulationResult null = SimulateVerdicts({"null", ClaimKind::kBest, 5, 0.5}, o);
  ExpectRateAtMost(null, null.holds, 0.025);
  const SimulationResult edge = SimulateVerdicts({"edge", ClaimKind::kBest, 5, 0.65}, o);
  ExpectRateAtMost(edge, edge.no_difference, 0.05);
  const SimulationResult large = SimulateVerdicts({"large", ClaimKind::kBest, 5, 0.8}, o);
  EXPECT_GT(large.Rate(large.holds), 0.6);
}

TEST(VerdictSimulationTest, SameResultWhateverTheThreads) {
  SimulationOptions o = Small();
  o.studies = 40;
  const SimulationCase c{"c", ClaimKind::kBest, 3, 0.6};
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

// NStepWindow (replay/n_step.h): hand-computed n-step returns, discounts and
// next states, for episodes that end in termination or in truncation.
#include "replay/n_step.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

namespace qpole {
namespace {

// CartPole's observation type (env/cartpole.h), without depending on env/.
using Observation = std::array<float, 4>;

Observation Obs(int k) {
  const float f = static_cast<float>(k);
  return {f, f + 0.5f, -f, 2 * f};
}

// A hand-made 5-step episode (obs o0..o5, actions k % 2, rewards 1..5),
// n = 3, gamma = 0.5. Windows: [0,3) at step 3 and [1,4) at step 4, then
// the last step flushes [2,5), [3,5) and [4,5), all ending at o5.
// Returns: 1 + 0.5*2 + 0.25*3 = 2.75; 2 + 1.5 + 1 = 4.5; 3 + 2 + 1.25 =
// 6.25; 4 + 2.5 = 6.5; 5.
std::vector<NStepTransition<Observation>> HandEpisode(bool done) {
  NStepWindow<Observation> w(3, 0.5);
  std::vector<NStepTransition<Observation>> out;
  for (int k = 0; k < 5; ++k) {
    const bool last = k == 4;
    w.Push(Obs(k), k % 2, k + 1.0, Obs(k + 1), last, last && done, &out);
    if (k < 2) EXPECT_TRUE(out.empty()) << k;
    if (k == 2 || k == 3) EXPECT_EQ(out.size(), static_cast<size_t>(k - 1)) << k;
  }
  EXPECT_TRUE(w.empty());
  return out;
}

void ExpectHandEpisode(const std::vector<NStepTransition<Observation>>& t, bool done) {
  ASSERT_EQ(t.size(), 5u);
  const double ret[5] = {2.75, 4.5, 6.25, 6.5, 5.0};
  const int steps[5] = {3, 3, 3, 2, 1};
  const int next[5] = {3, 4, 5, 5, 5};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(t[i].obs, Obs(i)) << i;
    EXPECT_EQ(t[i].action, i % 2) << i;
    EXPECT_EQ(t[i].ret, ret[i]) << i;
    EXPECT_EQ(t[i].steps, steps[i]) << i;
    EXPECT_EQ(t[i].next_obs, Obs(next[i])) << i;
    // The two full windows cut before the end always bootstrap.
    const bool d = i >= 2 && done;
    EXPECT_EQ(t[i].done, d) << i;
    EXPECT_EQ(t[i].discount, d ? 0.0f : std::pow(0.5f, steps[i])) << i;
  }
}

TEST(NStepWindow, HandEpisodeEndingInTermination) { ExpectHandEpisode(HandEpisode(true), true); }

// Truncation (not treated as terminal): the flushed windows bootstrap from
// the final next state with gamma^m. (With truncation_as_terminal the
// trainer passes done = true, which is the termination case above.)
TEST(NStepWindow, HandEpisodeEndingInTruncation) {
  ExpectHandEpisode(HandEpisode(false), false);
}

TEST(NStepWindow, OneStepIsTheTransitionItself) {
  NStepWindow<Observation> w(1, 0.9);
  std::vector<NStepTransition<Observation>> out;
  w.Push(Obs(0), 1, 1.0, Obs(1), false, false, &out);
  w.Push(Obs(1), 0, 1.0, Obs(2), true, true, &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].next_obs, Obs(1));
  EXPECT_EQ(out[0].discount, 0.9f);
  EXPECT_EQ(out[1].ret, 1.0);
  EXPECT_TRUE(out[1].done);
}

}  // namespace
}  // namespace qpole

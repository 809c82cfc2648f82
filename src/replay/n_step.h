// n-step returns (Sutton 1988; Hessel et al. 2018, Rainbow, eq. 2): the
// stored transition from s_t is
//   (s_t, a_t, R = sum_{k<m} gamma^k r_{t+k}, s_{t+m}, done, gamma^m)
// with m = n, or m < n for the windows cut by the episode's end; the target
// is y = R + gamma^m (1 - done) * (bootstrap value of s_{t+m}). `done` is
// whether bootstrapping stops after the episode's last step, for the windows
// that reach it, and false otherwise.
//
// Header-only, templated on the observation type (e.g. CartPole's
// std::array<float, 4>), so replay/ does not depend on env/.
#ifndef QPOLE_REPLAY_N_STEP_H_
#define QPOLE_REPLAY_N_STEP_H_

#include <cstddef>
#include <vector>

#include "core/error.h"

namespace qpole {

// One n-step transition.
template <typename Obs>
struct NStepTransition {
  Obs obs{}, next_obs{};
  int action = 0;
  double ret = 0;      // sum_{k<m} gamma^k r_{t+k}
  int steps = 0;       // m
  bool done = false;   // no bootstrapping from next_obs
  float discount = 0;  // gamma^m as float (0 when done)
};

// The window of the last n steps from which n-step transitions are cut.
// Push one step at a time; it returns the transitions that became complete:
// the window starting n - 1 steps ago once n steps are held, or, at the
// episode's last step (terminal or truncated), every window still open, each
// ending at that step's next state. Empty again after an episode's last step.
template <typename Obs>
class NStepWindow {
 public:
  // REQUIRES: n >= 1; 0 <= gamma <= 1.
  NStepWindow(int n, double gamma) : n_(n), gamma_(gamma) {
    QPOLE_CHECK_GE(n, 1);
    QPOLE_CHECK(gamma >= 0.0 && gamma <= 1.0);
    steps_.reserve(static_cast<size_t>(n));
  }
  // `last` marks the episode's last step and `done` whether bootstrapping
  // stops after it. Appends the completed transitions to *out (which it does
  // not clear).
  void Push(const Obs& obs, int action, double reward, const Obs& next_obs,
            bool last, bool done, std::vector<NStepTransition<Obs>>* out) {
    steps_.push_back({obs, action, reward});
    if (last) {
      for (size_t first = 0; first < steps_.size(); ++first) {
        Emit(first, next_obs, done, out);
      }
      steps_.clear();
    } else if (steps_.size() == static_cast<size_t>(n_)) {
      // Not the last step, so bootstrapping continues past it.
      Emit(0, next_obs, /*done=*/false, out);
      steps_.erase(steps_.begin());
    }
  }
  bool empty() const { return steps_.empty(); }
  // Drops the open windows unemitted (training stopped inside an episode).
  void Clear() { steps_.clear(); }

 private:
  struct Step {
    Obs obs;
    int action;
    double reward;
  };
  void Emit(size_t first, const Obs& next_obs, bool done,
            std::vector<NStepTransition<Obs>>* out) const {
    NStepTransition<Obs> t;
    t.obs = steps_[first].obs;
    t.action = steps_[first].action;
    t.next_obs = next_obs;
    double g = 1.0;
    for (size_t k = first; k < steps_.size(); ++k) {
      t.ret += g * steps_[k].reward;
      g *= gamma_;
    }
    t.steps = static_cast<int>(steps_.size() - first);
    t.done = done;
    t.discount = done ? 0.0f : static_cast<float>(g);
    out->push_back(t);
  }
  int n_;
  double gamma_;
  std::vector<Step> steps_;  // oldest first; at most n
};

}  // namespace qpole

#endif  // QPOLE_REPLAY_N_STEP_H_

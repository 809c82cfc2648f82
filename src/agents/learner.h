// The loss of one DQN-family update, one function per loss family, the same
// for every combination of network, target rule and replay:
//
//   ExpectedTdLoss: y = r + discount (1 - done) Q_E(s', a*) with
//       a* = argmax_a Q_E(s', a) (DQN) or argmax_a Q_L(s', a) (double Q: the
//       learner selects, the evaluator E evaluates), and the importance-
//       weighted MSE or Huber loss of Q_L(s, a) against y (nn/loss.h).
//   CategoricalLoss (Bellemare et al. 2017, Algorithm 1; Hessel et al. 2018,
//       eq. 3-4): a* from expected values as above, the evaluator's
//       distribution of a* projected onto the support after r + discount z
//       (nn/categorical.h), and the importance-weighted cross-entropy of the
//       learner's distribution of (s, a) against it, averaged over the batch.
//
// Both write dLoss/d(head output) of the learner's last Forward, per-sample
// priorities for prioritised replay (the TD error; the cross-entropy, as in
// Rainbow) and the batch's targets (their expected values) into the scratch,
// and return the loss. The caller then backpropagates and steps. Replay's
// weights are 1 for uniform sampling.
#ifndef QPOLE_AGENTS_LEARNER_H_
#define QPOLE_AGENTS_LEARNER_H_

#include <Eigen/Core>
#include <vector>

#include "agents/q_network.h"
#include "nn/loss.h"
#include "replay/replay_buffer.h"

namespace qpole {

struct UpdateNets {
  QNetwork* learner = nullptr;    // the network trained by this update
  QNetwork* evaluator = nullptr;  // bootstrap values; may be the learner
  bool double_q = false;          // the learner selects a*, the evaluator evaluates
};

struct LearnerScratch {
  Eigen::MatrixXf next_select, next_eval, next_probs, next_best, target_dist, grad_out;
  Eigen::MatrixXf chosen_logits, chosen_grad;  // (s, a)'s logits and gradient (categorical)
  Eigen::VectorXf y, y_alt, chosen, grad_chosen, priority, discount, scale;
  std::vector<double> sample_loss;
  std::vector<int> best;                   // a* per sample (categorical)
  std::vector<const float*> target_probs;  // a*'s next-state distribution per sample
};

// REQUIRES: the learner's head is scalar; denominator > 0. With log_alt the
// target of the other rule (double Q for DQN and vice versa) goes to y_alt.
double ExpectedTdLoss(const ReplayBatch& batch, const UpdateNets& nets,
                      LossKind kind, double denominator, bool log_alt,
                      LearnerScratch* s);

// REQUIRES: the learner's head is categorical.
double CategoricalLoss(const ReplayBatch& batch, const UpdateNets& nets,
                       LearnerScratch* s);

}  // namespace qpole

#endif  // QPOLE_AGENTS_LEARNER_H_

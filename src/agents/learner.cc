#include "agents/learner.h"

#include <algorithm>
#include <span>

#include "agents/td_target.h"
#include "nn/categorical.h"

namespace qpole {

double ExpectedTdLoss(const ReplayBatch& batch, const UpdateNets& nets,
                      LossKind kind, double denominator, bool log_alt,
                      LearnerScratch* s) {
  QNetwork& learner = *nets.learner;
  const size_t b = static_cast<size_t>(batch.batch_size());
  // 1. Bootstrap values of the next states: the learner's (which selects
  //    under double Q) and the evaluator's, when it is another network.
  learner.Predict(batch.next_obs, &s->next_select);
  const bool other = nets.evaluator != nets.learner;
  if (other) nets.evaluator->Predict(batch.next_obs, &s->next_eval);
  const Eigen::MatrixXf& eval = other ? s->next_eval : s->next_select;
  // 2. Targets y = r + discount (1 - done) Q_E(s', a*).
  const auto& r = batch.rewards;
  const auto& done = batch.terminated;
  const auto& disc = batch.discounts;
  if (nets.double_q) {
    DoubleDqnTargets(r, done, s->next_select, eval, disc, &s->y);
    if (log_alt) DqnTargets(r, done, eval, disc, &s->y_alt);
  } else {
    DqnTargets(r, done, eval, disc, &s->y);
    if (log_alt) DoubleDqnTargets(r, done, s->next_select, eval, disc, &s->y_alt);
  }
  // 3. Importance-weighted loss of Q_L(s, a) (Schaul et al. 2016, Algorithm
  //    1 line 12) and its gradient on the chosen actions.
  const Eigen::MatrixXf& q = learner.Forward(batch.obs);
  s->chosen.resize(static_cast<Eigen::Index>(b));
  s->grad_chosen.resize(static_cast<Eigen::Index>(b));
  GatherChosen<float>(q, batch.actions, std::span<float>(s->chosen.data(), b));
  const double loss = ComputeWeightedLoss<float>(
      kind, std::span<const float>(s->chosen.data(), b),
      std::span<const float>(s->y.data(), b),
      std::span<const float>(batch.weights.data(), b),
      std::span<float>(s->grad_chosen.data(), b), denominator);
  ScatterChosen<float>(std::span<const float>(s->grad_chosen.data(), b), batch.actions,
                       static_cast<int>(q.rows()), &s->grad_out);
  // 4. Priorities: the TD errors, before the step (Algorithm 1 line 11).
  s->priority = s->y - s->chosen;
  return loss;
}

double CategoricalLoss(const ReplayBatch& batch, const UpdateNets& nets,
                       LearnerScratch* s) {
  QNetwork& learner = *nets.learner;
  const QNetworkSpec& spec = learner.spec();
  const int na = spec.head.num_actions, nz = spec.head.num_atoms;
  const Eigen::Index b = batch.batch_size();
  // 1. The evaluator's next-state distributions and expected values; under
  //    double Q the learner's expected values pick a*.
  //    Under double Q only a*'s distribution of the evaluator is needed: its
  //    logits are turned into probabilities below, one action per sample.
  if (nets.double_q) {
    learner.QValues(batch.next_obs, &s->next_select);
    nets.evaluator->Predict(batch.next_obs, &s->next_probs);
  } else {
    nets.evaluator->QValues(batch.next_obs, &s->next_eval, &s->next_probs);
  }
  const Eigen::MatrixXf& select = nets.double_q ? s->next_select : s->next_eval;
  // 2. Target distributions: Phi(r + discount z) of the evaluator's a*
  //    (terminal: discount 0, all mass at r).
  //    Under double Q the a* logits of all samples are gathered into
  //    next_best and turned into probabilities in one pass (SoftmaxBlocks:
  //    the same bits as one Softmax per sample).
  s->target_dist.resize(nz, b);
  s->y.resize(b);
  s->best.resize(static_cast<size_t>(b));
  for (Eigen::Index i = 0; i < b; ++i) {
    int best = 0;
    for (int a = 1; a < na; ++a) {
      if (select(a, i) > select(best, i)) best = a;
    }
    s->best[static_cast<size_t>(i)] = best;
  }
  if (nets.double_q) {
    s->next_best.resize(nz, b);
    for (Eigen::Index i = 0; i < b; ++i) {
      const float* p = s->next_probs.col(i).data() + s->best[static_cast<size_t>(i)] * nz;
      std::copy(p, p + nz, s->next_best.col(i).data());
    }
    SoftmaxBlocks(s->next_best.data(), nz, b);
  }
  s->discount.resize(b);
  s->target_probs.resize(static_cast<size_t>(b));
  for (Eigen::Index i = 0; i < b; ++i) {
    s->discount(i) = (1.0f - batch.terminated(i)) * batch.discounts(i);
    s->target_probs[static_cast<size_t>(i)] =
        nets.double_q ? s->next_best.col(i).data()
                      : s->next_probs.col(i).data() + s->best[static_cast<size_t>(i)] * nz;
  }
  ProjectDistributions<float>(spec.support, b, batch.rewards.data(), s->discount.data(),
                              s->target_probs.data(), s->target_dist.data(), nz);
  ExpectedValues<float>(spec.support, s->target_dist.data(), b, s->y.data());
  // 3. Weighted cross-entropy of the learner's distribution of (s, a),
  //    averaged over the batch; per-sample loss as the priority.
  //    The chosen actions' logits are gathered so that all samples go
  //    through one CategoricalCrossEntropyBlocks (the same bits as one
  //    CategoricalCrossEntropy per sample).
  const Eigen::MatrixXf& logits = learner.Forward(batch.obs);
  s->chosen_logits.resize(nz, b);
  s->chosen_grad.resize(nz, b);
  s->scale.resize(b);
  s->sample_loss.resize(static_cast<size_t>(b));
  const float inv_b = 1.0f / static_cast<float>(b);
  for (Eigen::Index i = 0; i < b; ++i) {
    const float* p = logits.col(i).data() + batch.actions[static_cast<size_t>(i)] * nz;
    std::copy(p, p + nz, s->chosen_logits.col(i).data());
    s->scale(i) = batch.weights(i) * inv_b;
  }
  CategoricalCrossEntropyBlocks<float>(s->chosen_logits.data(), s->target_dist.data(), nz, b,
                                       s->scale.data(), s->chosen_grad.data(),
                                       s->sample_loss.data());
  s->grad_out.setZero(logits.rows(), b);
  s->priority.resize(b);
  double loss = 0;
  for (Eigen::Index i = 0; i < b; ++i) {
    const float* g = s->chosen_grad.col(i).data();
    std::copy(g, g + nz,
              s->grad_out.col(i).data() + batch.actions[static_cast<size_t>(i)] * nz);
    const double li = s->sample_loss[static_cast<size_t>(i)];
    s->priority(i) = static_cast<float>(li);
    loss += static_cast<double>(batch.weights(i)) * li;
  }
  return loss / static_cast<double>(b);
}

}  // namespace qpole

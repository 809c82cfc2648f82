#include "agents/td_target.h"

#include "core/error.h"

namespace qpole {

void DqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                const Eigen::MatrixXf& next_eval, float gamma, Eigen::VectorXf* y) {
  const Eigen::Index n = rewards.size();
  y->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    (*y)(i) = rewards(i) + gamma * (1.0f - done(i)) * next_eval.col(i).maxCoeff();
  }
}

void DoubleDqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                      const Eigen::MatrixXf& next_select,
                      const Eigen::MatrixXf& next_eval, float gamma,
                      Eigen::VectorXf* y) {
  const Eigen::Index n = rewards.size();
  y->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Index best = 0;
    for (Eigen::Index a = 1; a < next_select.rows(); ++a) {
      if (next_select(a, i) > next_select(best, i)) best = a;
    }
    (*y)(i) = rewards(i) + gamma * (1.0f - done(i)) * next_eval(best, i);
  }
}

void DqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                const Eigen::MatrixXf& next_eval, const Eigen::VectorXf& discounts,
                Eigen::VectorXf* y) {
  const Eigen::Index n = rewards.size();
  QPOLE_CHECK_EQ(discounts.size(), n);
  y->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    (*y)(i) = rewards(i) + discounts(i) * (1.0f - done(i)) * next_eval.col(i).maxCoeff();
  }
}

void DoubleDqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                      const Eigen::MatrixXf& next_select,
                      const Eigen::MatrixXf& next_eval,
                      const Eigen::VectorXf& discounts, Eigen::VectorXf* y) {
  const Eigen::Index n = rewards.size();
  QPOLE_CHECK_EQ(discounts.size(), n);
  y->resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Index best = 0;
    for (Eigen::Index a = 1; a < next_select.rows(); ++a) {
      if (next_select(a, i) > next_select(best, i)) best = a;
    }
    (*y)(i) = rewards(i) + discounts(i) * (1.0f - done(i)) * next_eval(best, i);
  }
}

}  // namespace qpole

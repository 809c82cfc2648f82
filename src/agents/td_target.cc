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

float LoggedBatchMean(const Eigen::VectorXf& y) {
  const Eigen::Index n = y.size();
  QPOLE_CHECK(n >= 1);
  const float* v = y.data();
  float s = 0;
  if (n < 4) {
    s = v[0];
    for (Eigen::Index j = 1; j < n; ++j) s += v[j];
    return s / static_cast<float>(n);
  }
  const Eigen::Index end4 = n / 4 * 4, end8 = n / 8 * 8;
  float a[4], b[4];
  for (int q = 0; q < 4; ++q) a[q] = v[q];
  if (end4 > 4) {
    for (int q = 0; q < 4; ++q) b[q] = v[4 + q];
    for (Eigen::Index k = 8; k < end8; k += 8) {
      for (int q = 0; q < 4; ++q) a[q] += v[k + q];
      for (int q = 0; q < 4; ++q) b[q] += v[k + 4 + q];
    }
    for (int q = 0; q < 4; ++q) a[q] += b[q];
    if (end4 > end8) {
      for (int q = 0; q < 4; ++q) a[q] += v[end8 + q];
    }
  }
  s = (a[0] + a[2]) + (a[1] + a[3]);
  for (Eigen::Index j = end4; j < n; ++j) s += v[j];
  return s / static_cast<float>(n);
}

}  // namespace qpole

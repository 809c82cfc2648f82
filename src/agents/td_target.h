// Expected-value TD targets of one batch (Mnih et al. 2015; van Hasselt,
// Guez & Silver 2016, eq. 4), as pure functions. Sums run in batch order;
// ties in an argmax go to the lowest action.
#ifndef QPOLE_AGENTS_TD_TARGET_H_
#define QPOLE_AGENTS_TD_TARGET_H_

#include <Eigen/Core>

namespace qpole {

// Bootstrap targets of one batch. REQUIRES: equal sizes; next_eval,
// next_select are (n_actions x batch), one transition per column.
// y_i = r_i + gamma * (1 - done_i) * max_a next_eval(a, i)
void DqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                const Eigen::MatrixXf& next_eval, float gamma, Eigen::VectorXf* y);
// y_i = r_i + gamma * (1 - done_i) * next_eval(argmax_a next_select(a, i), i),
// ties to the lowest action.
void DoubleDqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                      const Eigen::MatrixXf& next_select,
                      const Eigen::MatrixXf& next_eval, float gamma,
                      Eigen::VectorXf* y);
// The same with a per-transition discount instead of gamma (n-step returns):
// y_i = r_i + discounts_i * (1 - done_i) * (bootstrap value). REQUIRES:
// discounts has the batch's size.
void DqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                const Eigen::MatrixXf& next_eval, const Eigen::VectorXf& discounts,
                Eigen::VectorXf* y);
void DoubleDqnTargets(const Eigen::VectorXf& rewards, const Eigen::VectorXf& done,
                      const Eigen::MatrixXf& next_select,
                      const Eigen::MatrixXf& next_eval,
                      const Eigen::VectorXf& discounts, Eigen::VectorXf* y);

}  // namespace qpole

#endif  // QPOLE_AGENTS_TD_TARGET_H_

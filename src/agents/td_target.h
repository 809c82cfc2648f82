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

// The batch mean of the targets that the logs report (episodes.csv's
// mean_td_target, targets.csv), in one fixed order whatever the vector
// width: the order of Eigen 3.4's SSE sum, which computed these logs
// before, so that they keep their bytes. With P = 4 and n = y.size():
// n < 4: y_0 + y_1 + ... in order. Otherwise two 4-lane partial sums,
// a = y[0..4) and b = y[4..8) (b only when n >= 8), then for each further
// full block of 8 at k: a += y[k..k+4), b += y[k+4..k+8); then a += b
// (lane by lane), a += y[8m..8m+4) when 8m + 4 <= n for the block count
// m = floor(n / 8); s = (a_0 + a_2) + (a_1 + a_3); s += y_j for the tail
// j >= 4 floor(n / 4), in order. Returns s / n. REQUIRES: n >= 1.
float LoggedBatchMean(const Eigen::VectorXf& y);

}  // namespace qpole

#endif  // QPOLE_AGENTS_TD_TARGET_H_

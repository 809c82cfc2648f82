// Q heads: what turns a trunk's last linear output into per-action values.
//
// A head has num_actions actions and num_atoms values per action (1: a
// scalar Q; N: the logits of a categorical distribution, Bellemare et al.
// 2017). Its output is (num_actions * num_atoms x batch), row a * N + z for
// action a, atom z, one sample per column.
//
//   plain:   the trunk's output is the head's output.
//   dueling (Wang et al. 2016, eq. 9): the trunk outputs [V, A] with V the
//     first N rows (V(z)) and A the next num_actions * N rows (row N + a*N + z),
//     and Q(a, z) = V(z) + A(a, z) - (1/num_actions) sum_a' A(a', z), per
//     atom for distributional heads (Hessel et al. 2018, eq. 4). The mean is
//     summed over a' in order.
#ifndef QPOLE_NN_Q_HEAD_H_
#define QPOLE_NN_Q_HEAD_H_

#include <Eigen/Core>

namespace qpole {

struct QHeadSpec {
  int num_actions = 2;
  int num_atoms = 1;
  bool dueling = false;

  // Rows of the trunk's output the head reads.
  int input_size() const { return (num_actions + (dueling ? 1 : 0)) * num_atoms; }
  // Rows of the head's output.
  int output_size() const { return num_actions * num_atoms; }
  bool operator==(const QHeadSpec&) const = default;
};

// Dueling aggregation of `in` (spec.input_size() x batch) into *out
// (spec.output_size() x batch, resized if needed). REQUIRES: spec.dueling.
template <typename Scalar>
void DuelingForward(const QHeadSpec& spec,
                    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& in,
                    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* out);

// dL/din from dL/dout of DuelingForward: dV(z) = sum_a g(a, z),
// dA(a, z) = g(a, z) - (1/num_actions) sum_a' g(a', z). REQUIRES: spec.dueling.
template <typename Scalar>
void DuelingBackward(const QHeadSpec& spec,
                     const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& grad_out,
                     Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* grad_in);

}  // namespace qpole

#endif  // QPOLE_NN_Q_HEAD_H_

#include "nn/q_head.h"

#include <vector>

#include "core/error.h"

namespace qpole {

template <typename Scalar>
void DuelingForward(const QHeadSpec& spec,
                    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& in,
                    Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* out) {
  QPOLE_CHECK(spec.dueling);
  QPOLE_CHECK_EQ(in.rows(), spec.input_size());
  const int na = spec.num_actions, nz = spec.num_atoms;
  const Eigen::Index b = in.cols();
  out->resize(spec.output_size(), b);
  const Scalar inv = Scalar(1) / static_cast<Scalar>(na);
  std::vector<Scalar> sum(static_cast<size_t>(nz));
  for (Eigen::Index i = 0; i < b; ++i) {
    const Scalar* x = in.col(i).data();
    Scalar* y = out->col(i).data();
    // Per atom z, sum_a A(a, z) in action order; z innermost (independent
    // outputs) so the loops vectorise without reordering any sum.
    for (int z = 0; z < nz; ++z) sum[z] = 0;
    for (int a = 0; a < na; ++a) {
      for (int z = 0; z < nz; ++z) sum[z] += x[nz + a * nz + z];
    }
    for (int a = 0; a < na; ++a) {
      for (int z = 0; z < nz; ++z) y[a * nz + z] = (x[z] - sum[z] * inv) + x[nz + a * nz + z];
    }
  }
}

template <typename Scalar>
void DuelingBackward(const QHeadSpec& spec,
                     const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& grad_out,
                     Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>* grad_in) {
  QPOLE_CHECK(spec.dueling);
  QPOLE_CHECK_EQ(grad_out.rows(), spec.output_size());
  const int na = spec.num_actions, nz = spec.num_atoms;
  const Eigen::Index b = grad_out.cols();
  grad_in->resize(spec.input_size(), b);
  const Scalar inv = Scalar(1) / static_cast<Scalar>(na);
  for (Eigen::Index i = 0; i < b; ++i) {
    const Scalar* g = grad_out.col(i).data();
    Scalar* d = grad_in->col(i).data();
    for (int z = 0; z < nz; ++z) d[z] = 0;
    for (int a = 0; a < na; ++a) {
      for (int z = 0; z < nz; ++z) d[z] += g[a * nz + z];
    }
    for (int a = 0; a < na; ++a) {
      for (int z = 0; z < nz; ++z) d[nz + a * nz + z] = g[a * nz + z] - d[z] * inv;
    }
  }
}

template void DuelingForward<float>(const QHeadSpec&, const Eigen::MatrixXf&,
                                    Eigen::MatrixXf*);
template void DuelingForward<double>(const QHeadSpec&, const Eigen::MatrixXd&,
                                     Eigen::MatrixXd*);
template void DuelingBackward<float>(const QHeadSpec&, const Eigen::MatrixXf&,
                                     Eigen::MatrixXf*);
template void DuelingBackward<double>(const QHeadSpec&, const Eigen::MatrixXd&,
                                      Eigen::MatrixXd*);

}  // namespace qpole

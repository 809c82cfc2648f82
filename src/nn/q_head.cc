#include "nn/q_head.h"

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
  for (Eigen::Index i = 0; i < b; ++i) {
    const Scalar* x = in.col(i).data();
    Scalar* y = out->col(i).data();
    for (int z = 0; z < nz; ++z) {
      Scalar sum = 0;
      for (int a = 0; a < na; ++a) sum += x[nz + a * nz + z];
      const Scalar base = x[z] - sum * inv;
      for (int a = 0; a < na; ++a) y[a * nz + z] = base + x[nz + a * nz + z];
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
    for (int z = 0; z < nz; ++z) {
      Scalar sum = 0;
      for (int a = 0; a < na; ++a) sum += g[a * nz + z];
      d[z] = sum;
      const Scalar mean = sum * inv;
      for (int a = 0; a < na; ++a) d[nz + a * nz + z] = g[a * nz + z] - mean;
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

#include "nn/q_head.h"

#include <gtest/gtest.h>

#include "core/random.h"

namespace qpole {
namespace {

TEST(DuelingHead, QIsValuePlusCenteredAdvantage) {
  const QHeadSpec spec{3, 1, true};
  Eigen::MatrixXd in(4, 1);
  in << 10.0, 1.0, 2.0, 6.0;  // V, A_0, A_1, A_2 (mean 3)
  Eigen::MatrixXd out;
  DuelingForward(spec, in, &out);
  EXPECT_EQ(out(0, 0), 8.0);
  EXPECT_EQ(out(1, 0), 9.0);
  EXPECT_EQ(out(2, 0), 13.0);
}

// L = sum G .* DuelingForward(X): the analytic dL/dX against central
// differences, for a scalar and a categorical (per-atom) head.
void CheckGradient(const QHeadSpec& spec) {
  Pcg64 rng(11);
  const int b = 3;
  Eigen::MatrixXd x(spec.input_size(), b), g(spec.output_size(), b);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = rng.Uniform(-2, 2);
  for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = rng.Uniform(-1, 1);
  Eigen::MatrixXd grad;
  DuelingBackward(spec, g, &grad);
  ASSERT_EQ(grad.rows(), x.rows());
  auto loss = [&](const Eigen::MatrixXd& in) {
    Eigen::MatrixXd out;
    DuelingForward(spec, in, &out);
    double s = 0;
    for (Eigen::Index i = 0; i < out.size(); ++i) s += g.data()[i] * out.data()[i];
    return s;
  };
  const double h = 1e-6;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::MatrixXd up = x, down = x;
    up.data()[i] += h;
    down.data()[i] -= h;
    EXPECT_NEAR(grad.data()[i], (loss(up) - loss(down)) / (2 * h), 1e-8) << i;
  }
}

TEST(DuelingHead, GradientMatchesFiniteDifferences) {
  CheckGradient({2, 1, true});
  CheckGradient({3, 5, true});  // per atom
}

}  // namespace
}  // namespace qpole

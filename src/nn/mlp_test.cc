#include "nn/mlp.h"
#include "nn/dense_kernel.h"
#include "nn/kernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "nn/flush_denormals.h"
#include "nn/loss.h"

namespace qpole {
namespace {

using MlpD = Mlp<double>;
using MlpF = Mlp<float>;

template <typename Scalar>
typename Mlp<Scalar>::Matrix RandomMatrix(int rows, int cols, double scale,
                                          Pcg64& rng) {
  typename Mlp<Scalar>::Matrix m(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) {
      m(i, j) = static_cast<Scalar>(rng.Uniform(-scale, scale));
    }
  }
  return m;
}

// Loss of the whole output matrix against `targets`, mean over all entries.
double LossOf(LossKind kind, const MlpD::Matrix& out,
              const MlpD::Matrix& targets, MlpD::Matrix* grad) {
  grad->resize(out.rows(), out.cols());
  const size_t n = static_cast<size_t>(out.size());
  return ComputeLoss<double>(kind, {out.data(), n}, {targets.data(), n},
                             {grad->data(), n}, static_cast<double>(n));
}

struct GradCase {
  std::vector<int> sizes;
  int batch;
  LossKind loss;
  InitScheme init;
};

void PrintTo(const GradCase& c, std::ostream* os) {
  *os << "sizes {";
  for (size_t i = 0; i < c.sizes.size(); ++i) *os << (i ? "," : "") << c.sizes[i];
  *os << "} batch " << c.batch << " " << LossKindName(c.loss) << " "
      << InitSchemeName(c.init);
}

class MlpGradientTest : public ::testing::TestWithParam<GradCase> {};

// Backward's gradients of every weight and bias equal central finite
// differences of the loss computed through Predict. With h = 1e-5 in double
// the truncation error is O(h^2) ~ 1e-10 and rounding O(1e-16 / h) ~ 1e-11,
// so |analytic - numeric| <= 1e-7 * (1 + |numeric|) only fails on a real
// error (a wrong layer, transposed weights, a missing ReLU mask, a bias
// gradient not summed over the batch).
TEST_P(MlpGradientTest, MatchesCentralFiniteDifferences) {
  const GradCase& c = GetParam();
  Pcg64 rng(123);
  MlpD net(c.sizes, c.init, rng);
  // Non-zero biases so that bias gradients are tested away from zero.
  for (double& p : net.parameters()) p += rng.Uniform(-0.1, 0.1);
  const MlpD::Matrix x = RandomMatrix<double>(c.sizes.front(), c.batch, 2.0, rng);
  // Targets far enough from the outputs that Huber uses both branches.
  const MlpD::Matrix targets =
      RandomMatrix<double>(c.sizes.back(), c.batch, 3.0, rng);

  MlpD::Matrix grad_out;
  const MlpD::Matrix out = net.Forward(x);
  LossOf(c.loss, out, targets, &grad_out);
  if (c.loss == LossKind::kHuber) {
    const double max_abs_diff = (out - targets).cwiseAbs().maxCoeff();
    const double min_abs_diff = (out - targets).cwiseAbs().minCoeff();
    ASSERT_GT(max_abs_diff, 1.0);  // quadratic and linear branches both used
    ASSERT_LT(min_abs_diff, 1.0);
  }
  net.Backward(grad_out);
  const std::vector<double> analytic(net.gradients().begin(),
                                     net.gradients().end());

  const double h = 1e-5;
  MlpD::Matrix y, scratch;
  std::span<double> params = net.parameters();
  ASSERT_EQ(params.size(), analytic.size());
  for (size_t i = 0; i < params.size(); ++i) {
    const double saved = params[i];
    params[i] = saved + h;
    net.Predict(x, &y);
    const double plus = LossOf(c.loss, y, targets, &scratch);
    params[i] = saved - h;
    net.Predict(x, &y);
    const double minus = LossOf(c.loss, y, targets, &scratch);
    params[i] = saved;
    const double numeric = (plus - minus) / (2 * h);
    ASSERT_NEAR(analytic[i], numeric, 1e-7 * (1 + std::abs(numeric)))
        << "parameter " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Architectures, MlpGradientTest,
    ::testing::Values(
        GradCase{{4, 24, 24, 2}, 7, LossKind::kMse, InitScheme::kGlorotUniform},
        GradCase{{4, 24, 24, 2}, 7, LossKind::kHuber, InitScheme::kGlorotUniform},
        GradCase{{3, 2}, 5, LossKind::kMse, InitScheme::kTorchDefault},
        GradCase{{3, 2}, 5, LossKind::kHuber, InitScheme::kTorchDefault},
        GradCase{{5, 9, 3}, 1, LossKind::kMse, InitScheme::kHeUniform},
        GradCase{{5, 9, 3}, 4, LossKind::kHuber, InitScheme::kHeUniform},
        GradCase{{2, 6, 7, 5, 8, 3}, 6, LossKind::kMse, InitScheme::kHeUniform},
        GradCase{{2, 6, 7, 5, 8, 3}, 6, LossKind::kHuber,
                 InitScheme::kTorchDefault},
        GradCase{{4, 33, 1}, 3, LossKind::kMse, InitScheme::kGlorotUniform}));

TEST(MlpTest, LayerViewsFollowTheDocumentedLayout) {
  Pcg64 rng(1);
  MlpD net({3, 4, 2}, InitScheme::kTorchDefault, rng);
  std::span<const double> p = net.parameters();
  ASSERT_EQ(p.size(), 3u * 4 + 4 + 4 * 2 + 2);
  // W_1 column-major (4 x 3), then b_1, then W_2 (2 x 4), then b_2.
  EXPECT_EQ(net.Weights(0)(1, 2), p[2 * 4 + 1]);
  EXPECT_EQ(net.Biases(0)(3), p[12 + 3]);
  EXPECT_EQ(net.Weights(1)(1, 3), p[16 + 3 * 2 + 1]);
  EXPECT_EQ(net.Biases(1)(1), p[24 + 1]);
}

TEST(MlpTest, ForwardComputesReluLayersAndLinearOutput) {
  Pcg64 rng(1);
  MlpD net({2, 2, 1}, InitScheme::kGlorotUniform, rng);
  net.Weights(0) << 1, -1,  // Eigen's << fills row by row
                    2, 0.5;
  net.Biases(0) << 0.5, -1;
  net.Weights(1) << 3, -2;
  net.Biases(1) << 0.25;
  MlpD::Matrix x(2, 3);  // one sample per column
  x << 3, -1, -2,
       1, -4, 1;
  // z1 = W1 x + b1; a1 = max(z1, 0); out = W2 a1 + b2 (no ReLU):
  //   [3, 1]:   z1 = [2.5, 5.5]   -> out = 7.5 - 11 + 0.25 = -3.25
  //   [-1, -4]: z1 = [3.5, -5]    -> a1 = [3.5, 0] -> out = 10.75
  //   [-2, 1]:  z1 = [-2.5, -4.5] -> a1 = [0, 0]   -> out = 0.25
  const MlpD::Matrix& out = net.Forward(x);
  ASSERT_EQ(out.rows(), 1);
  ASSERT_EQ(out.cols(), 3);
  EXPECT_DOUBLE_EQ(out(0, 0), -3.25);
  EXPECT_DOUBLE_EQ(out(0, 1), 10.75);
  EXPECT_DOUBLE_EQ(out(0, 2), 0.25);
}

TEST(MlpTest, AccumulateAddsToExistingGradients) {
  Pcg64 rng(5);
  MlpD net({4, 8, 3}, InitScheme::kGlorotUniform, rng);
  const MlpD::Matrix x = RandomMatrix<double>(4, 6, 1.0, rng);
  const MlpD::Matrix g = RandomMatrix<double>(3, 6, 1.0, rng);
  net.Forward(x);
  net.Backward(g);
  const std::vector<double> once(net.gradients().begin(), net.gradients().end());
  net.Backward(g, GradientMode::kAccumulate);
  for (size_t i = 0; i < once.size(); ++i) {
    EXPECT_DOUBLE_EQ(net.gradients()[i], 2 * once[i]);
  }
  net.Backward(g);  // overwrite
  for (size_t i = 0; i < once.size(); ++i) {
    EXPECT_DOUBLE_EQ(net.gradients()[i], once[i]);
  }
  net.ZeroGradients();
  for (double v : net.gradients()) EXPECT_EQ(v, 0.0);
}

TEST(MlpTest, PredictBetweenForwardAndBackwardLeavesTheCacheAlone) {
  Pcg64 rng(6);
  MlpD net({4, 10, 10, 2}, InitScheme::kGlorotUniform, rng);
  const MlpD::Matrix x = RandomMatrix<double>(4, 8, 1.0, rng);
  const MlpD::Matrix other = RandomMatrix<double>(4, 8, 1.0, rng);
  const MlpD::Matrix g = RandomMatrix<double>(2, 8, 1.0, rng);
  net.Forward(x);
  net.Backward(g);
  const std::vector<double> want(net.gradients().begin(), net.gradients().end());
  net.Forward(x);
  MlpD::Matrix y;
  net.Predict(other, &y);  // Double DQN: argmax on next states
  net.Backward(g);
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(net.gradients()[i], want[i]);
  }
}

TEST(MlpTest, ForwardAndPredictAgree) {
  Pcg64 rng(7);
  MlpF net({4, 24, 24, 2}, InitScheme::kGlorotUniform, rng);
  const MlpF::Matrix x = RandomMatrix<float>(4, 64, 2.0, rng);
  MlpF::Matrix y;
  net.Predict(x, &y);
  const MlpF::Matrix& out = net.Forward(x);
  ASSERT_EQ(y.rows(), out.rows());
  ASSERT_EQ(y.cols(), out.cols());
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    EXPECT_NEAR(y(i), out(i), 1e-5f * (1 + std::abs(out(i))));
  }
}

TEST(MlpTest, SingleStatePathEqualsBatchPath) {
  Pcg64 rng(8);
  for (const std::vector<int>& sizes :
       {std::vector<int>{4, 24, 24, 2}, std::vector<int>{4, 64, 64, 2},
        std::vector<int>{3, 5}, std::vector<int>{6, 17, 3, 9, 4}}) {
    MlpF net(sizes, InitScheme::kTorchDefault, rng);
    const int batch = 50;
    const MlpF::Matrix x = RandomMatrix<float>(sizes.front(), batch, 2.5, rng);
    MlpF::Matrix y;
    net.Predict(x, &y);
    for (int j = 0; j < batch; ++j) {
      std::span<const float> state(x.col(j).data(), sizes.front());
      std::span<const float> q = net.PredictOne(state);
      ASSERT_EQ(q.size(), static_cast<size_t>(sizes.back()));
      Eigen::Index want_action;
      y.col(j).maxCoeff(&want_action);
      for (int i = 0; i < sizes.back(); ++i) {
        EXPECT_NEAR(q[i], y(i, j), 1e-5f * (1 + std::abs(y(i, j))));
      }
      EXPECT_EQ(net.GreedyAction(state), static_cast<int>(want_action));
    }
  }
}

// The float networks run on their own kernel (nn/dense_kernel.h), the
// double ones on Eigen, checked above against finite differences. Same
// weights, inputs and output gradients: float outputs, gradients (both
// modes) and PredictOne must match the double results to float rounding.
// Sizes cover row tails (33, 40 not multiples of 16), tiles taller than 64
// rows (130), the narrow-output path (fan_out < 16) and a batch that is not
// a multiple of the tile width.
// Forward, Predict and PredictOne of a float network compute every output
// the same way (same bits), on every kernel.
void ExpectSameKernelValue(float a, float b) { EXPECT_EQ(a, b); }

TEST(MlpTest, FloatKernelMatchesDoubleReference) {
  Pcg64 rng(11);
  for (const std::vector<int>& sizes :
       {std::vector<int>{4, 24, 24, 2}, std::vector<int>{4, 33, 40, 3},
        std::vector<int>{5, 130, 17, 1}, std::vector<int>{3, 2}}) {
    for (int batch : {1, 13, 64}) {
      MlpD d(sizes, InitScheme::kTorchDefault, rng);
      MlpF f(sizes, InitScheme::kTorchDefault, rng);
      for (size_t i = 0; i < d.num_parameters(); ++i) {
        f.parameters()[i] = static_cast<float>(d.parameters()[i]);
        d.parameters()[i] = f.parameters()[i];
      }
      const MlpF::Matrix xf = RandomMatrix<float>(sizes.front(), batch, 2.0, rng);
      const MlpF::Matrix gf = RandomMatrix<float>(sizes.back(), batch, 1.0, rng);
      const MlpD::Matrix xd = xf.cast<double>(), gd = gf.cast<double>();
      const MlpD::Matrix out_d = d.Forward(xd);
      const MlpF::Matrix out_f = f.Forward(xf);
      MlpF::Matrix pred_f;
      f.Predict(xf, &pred_f);
      for (Eigen::Index i = 0; i < out_d.size(); ++i) {
        EXPECT_NEAR(out_f(i), out_d(i), 1e-5 * (1 + std::abs(out_d(i))));
        ExpectSameKernelValue(pred_f(i), out_f(i));
      }
      for (int j = 0; j < batch; ++j) {
        std::span<const float> q = f.PredictOne(
            std::span<const float>(xf.col(j).data(), sizes.front()));
        for (int i = 0; i < sizes.back(); ++i) ExpectSameKernelValue(q[i], out_f(i, j));
      }
      for (GradientMode mode : {GradientMode::kOverwrite, GradientMode::kAccumulate}) {
        d.Backward(gd, mode);
        f.Backward(gf, mode);
        for (size_t i = 0; i < d.num_parameters(); ++i) {
          const double want = d.gradients()[i];
          ASSERT_NEAR(f.gradients()[i], want, 1e-4 * (1 + std::abs(want)))
              << "parameter " << i << " batch " << batch;
        }
      }
    }
  }
}

// Bit patterns of every float a network computes for one batch: Forward,
// Predict, PredictOne and the gradients of both modes.
std::vector<uint32_t> KernelFingerprint(const std::vector<int>& sizes, int batch) {
  Pcg64 rng(23);
  MlpF f(sizes, InitScheme::kTorchDefault, rng);
  const MlpF::Matrix x = RandomMatrix<float>(sizes.front(), batch, 2.0, rng);
  const MlpF::Matrix g = RandomMatrix<float>(sizes.back(), batch, 1.0, rng);
  std::vector<float> values;
  const MlpF::Matrix out = f.Forward(x);
  values.insert(values.end(), out.data(), out.data() + out.size());
  MlpF::Matrix pred;
  f.Predict(x, &pred);
  values.insert(values.end(), pred.data(), pred.data() + pred.size());
  for (int j = 0; j < batch; ++j) {
    std::span<const float> q =
        f.PredictOne(std::span<const float>(x.col(j).data(), sizes.front()));
    values.insert(values.end(), q.begin(), q.end());
  }
  for (GradientMode mode : {GradientMode::kOverwrite, GradientMode::kAccumulate}) {
    f.Backward(g, mode);
    values.insert(values.end(), f.gradients().begin(), f.gradients().end());
  }
  std::vector<uint32_t> bits(values.size());
  std::memcpy(bits.data(), values.data(), values.size() * sizeof(float));
  return bits;
}

// The claim of nn/kernel.h: every kernel this CPU can run gives the generic
// kernel's bits, for shapes that exercise row tails of 8 and 16 lanes,
// every tile height, tiles taller than 4 vectors, the narrow-output path and
// batches that are not multiples of the tile width. (On a CPU without AVX2
// only the generic kernel runs, and the recorded checksums of
// tests/checksums_test.sh carry the comparison across machines.)
TEST(MlpTest, EveryKernelGivesTheSameBits) {
  const NnKernel before = ActiveNnKernel();
  const std::vector<std::vector<int>> shapes = {
      {4, 24, 24, 2}, {4, 33, 40, 3}, {5, 130, 17, 1}, {3, 2},
      {7, 9, 65, 8}, {4, 64, 64, 2}, {2, 300, 5}};
  for (const std::vector<int>& sizes : shapes) {
    for (int batch : {1, 7, 13, 64, 100}) {
      SetNnKernel(NnKernel::kGeneric);
      const std::vector<uint32_t> want = KernelFingerprint(sizes, batch);
      for (NnKernel k : {NnKernel::kAvx2, NnKernel::kAvx512}) {
        if (!NnKernelSupported(k)) continue;
        SetNnKernel(k);
        const std::vector<uint32_t> got = KernelFingerprint(sizes, batch);
        ASSERT_EQ(got.size(), want.size());
        size_t differing = 0;
        for (size_t i = 0; i < got.size(); ++i) differing += got[i] != want[i];
        EXPECT_EQ(differing, 0u) << NnKernelName(k) << " batch " << batch
                                 << " first layer " << sizes[1];
      }
    }
  }
  SetNnKernel(before);
}

// The generic kernel's fused multiply-add (binary64 emulation) equals the
// correctly rounded fma (std::fma) bit for bit, on random triples and on the
// hard cases: c cancelling most of a * b, and a * b + c at or near a tie.
// With p = 1 the kernel computes exactly C(i) = fma(L(i), R, bias(i)).
TEST(MlpTest, GenericKernelFmaIsCorrectlyRounded) {
  Pcg64 rng(77);
  constexpr int kRows = 4096;
  std::vector<float> l(kRows), bias(kRows), out(kRows);
  size_t wrong = 0;
  for (int round = 0; round < 200; ++round) {
    const float r = static_cast<float>(rng.Uniform(-4.0, 4.0));
    for (int i = 0; i < kRows; ++i) {
      l[i] = static_cast<float>(rng.Uniform(-4.0, 4.0));
      const double p = static_cast<double>(l[i]) * r;
      switch (i % 4) {
        case 0: bias[i] = static_cast<float>(rng.Uniform(-16.0, 16.0)); break;
        case 1: bias[i] = -static_cast<float>(p); break;  // cancellation
        case 2:  // a tie of p + c between two floats, or next to one
          bias[i] = static_cast<float>(std::ldexp(1.0, static_cast<int>(rng.UniformInt(8))));
          break;
        default: bias[i] = static_cast<float>(p * 1e-7); break;
      }
    }
    internal::GemmArgs g;
    g.m = kRows;
    g.n = 1;
    g.p = 1;
    g.l = l.data();
    g.ldl = kRows;
    g.r = &r;
    g.rk = 1;
    g.rn = 1;
    g.c = out.data();
    g.ldc = kRows;
    g.bias = bias.data();
    internal::GemmGeneric(g);
    for (int i = 0; i < kRows; ++i) {
      const float want = std::fma(l[i], r, bias[i]);
      wrong += std::memcmp(&want, &out[i], sizeof(float)) != 0;
    }
  }
  EXPECT_EQ(wrong, 0u);
  // (1 + 2^-12)^2 = 1 + 2^-11 + 2^-24 is a tie between two floats; c = +-2^-70
  // decides it, though binary64 rounding of p + c would absorb c (a naive
  // double emulation rounds both to even).
  const float a = 1.0f + std::ldexp(1.0f, -12);
  const float ties[3] = {a, a, a};
  const float cs[3] = {std::ldexp(1.0f, -70), -std::ldexp(1.0f, -70), 0.0f};
  float got[3];
  internal::GemmArgs t;
  t.m = 3;
  t.n = 1;
  t.p = 1;
  t.l = ties;
  t.ldl = 3;
  t.r = &a;
  t.rk = 1;
  t.rn = 1;
  t.c = got;
  t.ldc = 3;
  t.bias = cs;
  internal::GemmGeneric(t);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(got[i], std::fma(a, a, cs[i])) << i;
  EXPECT_NE(got[0], got[1]);
}

// Every kernel's Transpose is the exact transposition, for shapes with and
// without 8- and 16-wide blocks and tails on either side.
TEST(MlpTest, EveryKernelTransposes) {
  const NnKernel before = ActiveNnKernel();
  for (NnKernel k : {NnKernel::kGeneric, NnKernel::kAvx2, NnKernel::kAvx512}) {
    if (!NnKernelSupported(k)) continue;
    SetNnKernel(k);
    for (int rows : {1, 3, 8, 15, 16, 17, 24, 40, 64}) {
      for (int cols : {1, 2, 8, 9, 16, 23, 32, 33}) {
        std::vector<float> a(static_cast<size_t>(rows) * cols);
        for (size_t i = 0; i < a.size(); ++i) a[i] = static_cast<float>(i) + 0.5f;
        std::vector<float> t(a.size(), -1.0f);
        internal::Transpose(a.data(), rows, cols, t.data());
        size_t wrong = 0;
        for (int i = 0; i < rows; ++i) {
          for (int j = 0; j < cols; ++j) {
            wrong += t[j + static_cast<size_t>(i) * cols] != a[i + static_cast<size_t>(j) * rows];
          }
        }
        EXPECT_EQ(wrong, 0u) << NnKernelName(k) << " " << rows << " x " << cols;
      }
    }
  }
  SetNnKernel(before);
}

TEST(MlpTest, KernelNamesAndSupport) {
  EXPECT_EQ(NnKernelName(NnKernel::kGeneric), "generic");
  EXPECT_EQ(NnKernelName(NnKernel::kAvx2), "avx2");
  EXPECT_EQ(NnKernelName(NnKernel::kAvx512), "avx512");
  EXPECT_TRUE(NnKernelSupported(NnKernel::kGeneric));
  EXPECT_TRUE(NnKernelSupported(BestNnKernel()));
  // AVX-512F implies AVX2 and FMA on every CPU that has shipped it.
  if (NnKernelSupported(NnKernel::kAvx512)) {
    EXPECT_TRUE(NnKernelSupported(NnKernel::kAvx2));
  }
}

TEST(MlpTest, GreedyActionBreaksTiesTowardsTheLowestIndex) {
  Pcg64 rng(9);
  MlpF net({4, 3, 3}, InitScheme::kGlorotUniform, rng);
  for (float& p : net.parameters()) p = 0.0f;
  const float state[4] = {0.1f, -0.2f, 0.3f, 0.0f};
  EXPECT_EQ(net.GreedyAction(state), 0);  // all outputs 0
  net.Biases(1) << 1.0f, 3.0f, 3.0f;
  EXPECT_EQ(net.GreedyAction(state), 1);
  net.Biases(1) << std::nanf(""), 3.0f, 4.0f;
  EXPECT_EQ(net.GreedyAction(state), 2);
}

TEST(MlpTest, GlorotUniformLimitsAndZeroBiases) {
  Pcg64 rng(10);
  MlpD net({4, 24, 24, 2}, InitScheme::kGlorotUniform, rng);
  for (int l = 0; l < net.num_layers(); ++l) {
    const double fan_in = net.layer_sizes()[l];
    const double fan_out = net.layer_sizes()[l + 1];
    const double limit = std::sqrt(6.0 / (fan_in + fan_out));
    const double max_abs = net.Weights(l).cwiseAbs().maxCoeff();
    EXPECT_LE(max_abs, limit) << "layer " << l;
    // With >= 48 draws the largest |w| is above 0.8 * limit with probability
    // > 1 - 0.8^48; a wrong (e.g. halved) limit fails this.
    EXPECT_GT(max_abs, 0.8 * limit) << "layer " << l;
    EXPECT_LT(std::abs(net.Weights(l).mean()), 0.25 * limit);
    EXPECT_TRUE(net.Biases(l).isZero(0.0)) << "layer " << l;
  }
}

TEST(MlpTest, HeUniformAndTorchDefaultLimits) {
  Pcg64 rng(11);
  MlpD he({4, 24, 24, 2}, InitScheme::kHeUniform, rng);
  MlpD torch({4, 24, 24, 2}, InitScheme::kTorchDefault, rng);
  for (int l = 0; l < he.num_layers(); ++l) {
    const double fan_in = he.layer_sizes()[l];
    const double he_limit = std::sqrt(6.0 / fan_in);
    EXPECT_LE(he.Weights(l).cwiseAbs().maxCoeff(), he_limit);
    EXPECT_GT(he.Weights(l).cwiseAbs().maxCoeff(), 0.8 * he_limit);
    EXPECT_TRUE(he.Biases(l).isZero(0.0));
    const double k = 1.0 / std::sqrt(fan_in);
    EXPECT_LE(torch.Weights(l).cwiseAbs().maxCoeff(), k);
    EXPECT_GT(torch.Weights(l).cwiseAbs().maxCoeff(), 0.8 * k);
    EXPECT_LE(torch.Biases(l).cwiseAbs().maxCoeff(), k);
    EXPECT_GT(torch.Biases(l).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(MlpTest, InitDrawsInTheDocumentedOrder) {
  Pcg64 rng(12);
  MlpD net({2, 3, 1}, InitScheme::kTorchDefault, rng);
  Pcg64 replay(12);
  const double k0 = 1.0 / std::sqrt(2.0), k1 = 1.0 / std::sqrt(3.0);
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(net.Weights(0)(i, j), replay.Uniform(-k0, k0));
    }
  }
  for (int i = 0; i < 3; ++i) EXPECT_EQ(net.Biases(0)(i), replay.Uniform(-k0, k0));
  for (int j = 0; j < 3; ++j) EXPECT_EQ(net.Weights(1)(0, j), replay.Uniform(-k1, k1));
  EXPECT_EQ(net.Biases(1)(0), replay.Uniform(-k1, k1));
  EXPECT_EQ(rng.NextUint64(), replay.NextUint64());  // nothing else drawn
}

TEST(MlpTest, SameSeedGivesIdenticalWeights) {
  Pcg64 a(42), b(42), c(43);
  MlpF na({4, 24, 24, 2}, InitScheme::kGlorotUniform, a);
  MlpF nb({4, 24, 24, 2}, InitScheme::kGlorotUniform, b);
  MlpF nc({4, 24, 24, 2}, InitScheme::kGlorotUniform, c);
  ASSERT_EQ(na.num_parameters(), 770u);
  EXPECT_TRUE(std::equal(na.parameters().begin(), na.parameters().end(),
                         nb.parameters().begin()));
  EXPECT_FALSE(std::equal(na.parameters().begin(), na.parameters().end(),
                          nc.parameters().begin()));
}

TEST(MlpTest, CopyIsIndependent) {
  Pcg64 rng(13);
  MlpF online({4, 24, 24, 2}, InitScheme::kGlorotUniform, rng);
  const MlpF::Matrix x = RandomMatrix<float>(4, 16, 1.0, rng);
  MlpF target = online;
  MlpF::Matrix before, after;
  target.Predict(x, &before);
  const std::vector<float> saved(target.parameters().begin(),
                                 target.parameters().end());
  for (float& p : online.parameters()) p += 0.5f;
  online.Forward(x);
  online.Backward(MlpF::Matrix::Ones(2, 16));
  target.Predict(x, &after);
  EXPECT_EQ(before, after);
  EXPECT_TRUE(std::equal(saved.begin(), saved.end(),
                         target.parameters().begin()));
  for (float g : target.gradients()) EXPECT_EQ(g, 0.0f);
  // Assignment is a copy too.
  target = online;
  EXPECT_TRUE(std::equal(online.parameters().begin(), online.parameters().end(),
                         target.parameters().begin()));
  target.parameters()[0] = 99.0f;
  EXPECT_NE(online.parameters()[0], 99.0f);
}

TEST(MlpTest, SoftUpdateIsPolyakAveraging) {
  Pcg64 rng(14);
  MlpD online({3, 4, 2}, InitScheme::kGlorotUniform, rng);
  MlpD target({3, 4, 2}, InitScheme::kGlorotUniform, rng);
  const std::vector<double> t0(target.parameters().begin(),
                               target.parameters().end());
  target.SoftUpdateFrom(online, 0.25);
  for (size_t i = 0; i < t0.size(); ++i) {
    EXPECT_DOUBLE_EQ(target.parameters()[i],
                     0.75 * t0[i] + 0.25 * online.parameters()[i]);
  }
  target.SoftUpdateFrom(online, 1.0);
  EXPECT_TRUE(std::equal(online.parameters().begin(), online.parameters().end(),
                         target.parameters().begin()));
  MlpD other({3, 4, 2}, InitScheme::kGlorotUniform, rng);
  target.CopyParametersFrom(other);
  EXPECT_TRUE(std::equal(other.parameters().begin(), other.parameters().end(),
                         target.parameters().begin()));
}

TEST(MlpTest, SaveLoadRoundTripIsExact) {
  Pcg64 rng(15);
  MlpF net({4, 24, 24, 2}, InitScheme::kTorchDefault, rng);
  BinaryWriter w;
  net.Save(w);
  BinaryReader r(w.buffer(), "net.bin");
  MlpF loaded = MlpF::Load(r);
  EXPECT_TRUE(r.AtEnd());
  EXPECT_EQ(loaded.layer_sizes(), net.layer_sizes());
  ASSERT_EQ(loaded.num_parameters(), net.num_parameters());
  EXPECT_EQ(0, std::memcmp(loaded.parameters().data(), net.parameters().data(),
                           net.num_parameters() * sizeof(float)));
  const MlpF::Matrix x = RandomMatrix<float>(4, 9, 1.0, rng);
  MlpF::Matrix a, b;
  net.Predict(x, &a);
  loaded.Predict(x, &b);
  EXPECT_EQ(a, b);
}

TEST(MlpTest, LoadRejectsTruncatedAndCorruptData) {
  Pcg64 rng(16);
  MlpF net({4, 5, 2}, InitScheme::kGlorotUniform, rng);
  BinaryWriter w;
  net.Save(w);
  const std::string& full = w.buffer();
  for (size_t n = 0; n < full.size(); ++n) {
    BinaryReader r(std::string_view(full).substr(0, n), "net.bin");
    EXPECT_THROW(MlpF::Load(r), Error) << "prefix of " << n << " bytes";
  }
  {  // Wrong scalar type.
    BinaryReader r(full, "net.bin");
    EXPECT_THROW(MlpD::Load(r), Error);
  }
  {  // Bad tag.
    std::string bad = full;
    bad[8] = 'X';
    BinaryReader r(bad, "net.bin");
    EXPECT_THROW(MlpF::Load(r), Error);
  }
  {  // A layer size that does not match the parameter count.
    BinaryWriter w2;
    w2.PutString("qpole.Mlp");
    w2.Put<uint32_t>(1);
    w2.Put<uint32_t>(sizeof(float));
    w2.PutVector(std::vector<int32_t>{4, 6, 2});
    w2.PutVector(std::vector<float>(net.parameters().begin(),
                                    net.parameters().end()));
    BinaryReader r(w2.buffer(), "net.bin");
    EXPECT_THROW(MlpF::Load(r), Error);
  }
  {  // Impossible sizes.
    BinaryWriter w2;
    w2.PutString("qpole.Mlp");
    w2.Put<uint32_t>(1);
    w2.Put<uint32_t>(sizeof(float));
    w2.PutVector(std::vector<int32_t>{4, -3, 2});
    w2.PutVector(std::vector<float>{});
    BinaryReader r(w2.buffer(), "net.bin");
    EXPECT_THROW(MlpF::Load(r), Error);
  }
}

TEST(MlpTest, ConstructorRejectsBadSizes) {
  Pcg64 rng(17);
  EXPECT_THROW(MlpF({4}, InitScheme::kGlorotUniform, rng), Error);
  EXPECT_THROW(MlpF({4, 0, 2}, InitScheme::kGlorotUniform, rng), Error);
  EXPECT_THROW(ParseInitScheme("xavier"), Error);
  EXPECT_EQ(ParseInitScheme("he_uniform"), InitScheme::kHeUniform);
}

TEST(MlpTest, KerasSummaryOfTheReportNetwork) {
  Pcg64 rng(18);
  MlpF net({4, 24, 24, 2}, InitScheme::kGlorotUniform, rng);
  const std::string blank(65, ' ');
  const std::string want =
      "Model: \"sequential\"\n" + std::string(65, '_') + "\n" +
      " Layer (type)                Output Shape              Param #   \n" +
      std::string(65, '=') + "\n" +
      " dense (Dense)               (None, 24)                120       \n" +
      blank + "\n" +
      " dense_1 (Dense)             (None, 24)                600       \n" +
      blank + "\n" +
      " dense_2 (Dense)             (None, 2)                 50        \n" +
      blank + "\n" + std::string(65, '=') + "\n" +
      "Total params: 770\n"
      "Trainable params: 770\n"
      "Non-trainable params: 0\n" +
      std::string(65, '_') + "\n";
  EXPECT_EQ(net.KerasSummary(), want);
}

TEST(MlpTest, KerasSummaryTotalsUseThousandsSeparators) {
  Pcg64 rng(19);
  MlpF net({4, 256, 256, 2}, InitScheme::kGlorotUniform, rng);
  const std::string s = net.KerasSummary();
  // 4*256+256 + 256*256+256 + 256*2+2 = 1280 + 65792 + 514 = 67586.
  EXPECT_NE(s.find(" 65792 "), std::string::npos) << s;
  EXPECT_NE(s.find("Total params: 67,586\n"), std::string::npos) << s;
}

#ifdef QPOLE_NN_HAVE_MXCSR
// The kernels flush subnormals only while they run: the caller's mode (and
// so the physics' IEEE semantics) is restored on return.
TEST(MlpTest, KernelsRestoreTheCallersFloatingPointMode) {
  Pcg64 rng(20);
  MlpF net({4, 8, 2}, InitScheme::kGlorotUniform, rng);
  constexpr unsigned kControl = ~0x3fu;  // ignore sticky status flags
  const unsigned before = _mm_getcsr() & kControl;
  const MlpF::Matrix x = RandomMatrix<float>(4, 3, 1.0, rng);
  MlpF::Matrix y;
  net.Forward(x);
  net.Backward(MlpF::Matrix::Ones(2, 3));
  net.Predict(x, &y);
  EXPECT_EQ(_mm_getcsr() & kControl, before);
  // Inside a scope the flag is set, and a subnormal product becomes zero.
  volatile float tiny = 1e-30f;
  {
    internal::ScopedFlushDenormals flush;
    EXPECT_EQ(tiny * tiny * 1e10f, 0.0f);
  }
  EXPECT_GT(tiny * 1e-10f, 0.0f);  // 1e-40 is subnormal, kept outside
  {
    internal::ScopedFlushDenormals flush;
    EXPECT_NE(_mm_getcsr() & kControl, before);
  }
  EXPECT_EQ(_mm_getcsr() & kControl, before);
}
#endif

}  // namespace
}  // namespace qpole

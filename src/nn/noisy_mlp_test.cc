#include "nn/noisy_mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace qpole {
namespace {

TEST(NoisyMlp, InitialisationFollowsFortunato) {
  Pcg64 rng(3);
  NoisyMlp<double> net({4, 8, 2}, 0.5, rng);
  const size_t n = net.num_parameters() / 2;
  // Layer 1: p = 4 -> |mu| <= 0.5, sigma = 0.25; layer 2: p = 8.
  const size_t l1 = 4 * 8 + 8;
  for (size_t i = 0; i < n; ++i) {
    const double bound = i < l1 ? 0.5 : 1.0 / std::sqrt(8.0);
    EXPECT_LE(std::abs(net.parameters()[i]), bound);
    EXPECT_DOUBLE_EQ(net.parameters()[n + i], 0.5 * bound);
  }
  for (double e : net.noise()) EXPECT_EQ(e, 0.0);  // mean weights at first
}

TEST(NoisyMlp, NoiseStatistics) {
  // eps_b = f(x), eps_W = f(x) f(y), f(x) = sgn(x) sqrt(|x|), x, y ~ N(0, 1):
  // means 0, E[f(x)^2] = E|x| = sqrt(2/pi), E[eps_W^2] = 2/pi.
  Pcg64 init(1), noise(2);
  NoisyMlp<double> net({6, 5}, 0.5, init);
  double sw = 0, sw2 = 0, sb = 0, sb2 = 0, cross = 0;
  int nw = 0, nb = 0;
  for (int r = 0; r < 4000; ++r) {
    net.Resample(noise);
    auto e = net.noise();
    for (int k = 0; k < 30; ++k) {
      sw += e[k];
      sw2 += e[k] * e[k];
      ++nw;
    }
    for (int k = 30; k < 35; ++k) {
      sb += e[k];
      sb2 += e[k] * e[k];
      ++nb;
    }
    // Factorised: eps_W(j, i) = eps_b(j) * f(eps_in_i), so the ratio of two
    // weights of one input equals the ratio of the output noises.
    cross += std::abs(e[0] * e[30 + 1] - e[1] * e[30 + 0]);
  }
  const double pi = 3.14159265358979323846;
  EXPECT_NEAR(sw / nw, 0.0, 0.02);
  EXPECT_NEAR(sb / nb, 0.0, 0.03);
  EXPECT_NEAR(sw2 / nw, 2.0 / pi, 0.02);
  EXPECT_NEAR(sb2 / nb, std::sqrt(2.0 / pi), 0.03);
  EXPECT_NEAR(cross, 0.0, 1e-9);
}

TEST(NoisyMlp, MeanWeightsGiveTheMuNetwork) {
  Pcg64 init(5), noise(6), dense_init(0);
  NoisyMlp<double> net({3, 4, 2}, 0.5, init);
  Mlp<double> mu({3, 4, 2}, InitScheme::kGlorotUniform, dense_init);
  const size_t n = mu.num_parameters();
  for (size_t i = 0; i < n; ++i) mu.parameters()[i] = net.parameters()[i];
  const std::vector<double> s = {0.3, -0.7, 1.1};
  net.Resample(noise);
  const auto noisy = std::vector<double>(net.PredictOne(s).begin(), net.PredictOne(s).end());
  net.UseMeanWeights();
  const auto mean = net.PredictOne(s);
  const auto want = mu.PredictOne(s);
  EXPECT_EQ(mean[0], want[0]);
  EXPECT_EQ(mean[1], want[1]);
  EXPECT_NE(noisy[0], want[0]);
}

TEST(NoisyMlp, GradientMatchesFiniteDifferencesWithNoiseFixed) {
  Pcg64 init(7), noise(8), data(9);
  NoisyMlp<double> net({3, 5, 2}, 0.5, init);
  net.Resample(noise);
  Eigen::MatrixXd x(3, 4), g(2, 4);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = data.Uniform(-1, 1);
  for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = data.Uniform(-1, 1);
  auto loss = [&] {
    const Eigen::MatrixXd& y = net.Forward(x);
    double s = 0;
    for (Eigen::Index i = 0; i < y.size(); ++i) s += g.data()[i] * y.data()[i];
    return s;
  };
  loss();
  net.Backward(g);
  const std::vector<double> grad(net.gradients().begin(), net.gradients().end());
  const double h = 1e-6;
  for (size_t k = 0; k < net.num_parameters(); ++k) {
    const double keep = net.parameters()[k];
    net.parameters()[k] = keep + h;
    const double up = loss();
    net.parameters()[k] = keep - h;
    const double down = loss();
    net.parameters()[k] = keep;
    EXPECT_NEAR(grad[k], (up - down) / (2 * h), 1e-7) << k;
  }
}

TEST(NoisyMlp, SaveLoadRoundTrip) {
  Pcg64 init(1);
  NoisyMlp<float> net({4, 6, 2}, 0.4, init);
  BinaryWriter w;
  net.Save(w);
  BinaryReader r(w.buffer(), "test");
  NoisyMlp<float> back = NoisyMlp<float>::Load(r);
  EXPECT_TRUE(r.AtEnd());
  EXPECT_EQ(std::vector<float>(back.parameters().begin(), back.parameters().end()),
            std::vector<float>(net.parameters().begin(), net.parameters().end()));
}

}  // namespace
}  // namespace qpole

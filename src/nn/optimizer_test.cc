#include "nn/optimizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "core/error_testing.h"

namespace qpole {
namespace {

// First Adam step from zero moments, derived by hand: m = (1-b1) g,
// v = (1-b2) g^2, so with bc1 = 1-b1, bc2 = 1-b2:
//   Keras:   lr*sqrt(bc2)/bc1 * (1-b1) g / (sqrt(1-b2)|g| + eps)
//              = lr * g / (|g| + eps / sqrt(1-b2))
//   PyTorch: lr/bc1 * (1-b1) g / (sqrt(1-b2)|g|/sqrt(bc2) + eps)
//              = lr * g / (|g| + eps)
TEST(AdamTest, FirstStepMatchesClosedFormForBothEpsilonModes) {
  const std::vector<double> g = {0.5, -0.1, 0.0, 1e-4};
  const std::vector<double> theta0 = {1.0, -2.0, 0.5, 3.0};
  for (AdamEpsilonMode mode :
       {AdamEpsilonMode::kKeras, AdamEpsilonMode::kPyTorch}) {
    AdamConfig config;
    config.epsilon_mode = mode;
    Adam<double> adam(4, config);
    std::vector<double> theta = theta0;
    adam.Step(theta, g);
    EXPECT_EQ(adam.step_count(), 1);
    const double eff_eps = mode == AdamEpsilonMode::kKeras
                               ? 1e-7 / std::sqrt(1 - 0.999)
                               : 1e-7;
    for (size_t i = 0; i < g.size(); ++i) {
      const double want = theta0[i] - 0.001 * g[i] / (std::abs(g[i]) + eff_eps);
      EXPECT_NEAR(theta[i], want, 1e-15) << "entry " << i;
    }
  }
  // For |g| = 1e-4 the two forms differ clearly: step 0.9693 lr vs 0.999 lr.
  std::vector<double> keras = {0.0}, torch = {0.0};
  const std::vector<double> small = {1e-4};
  AdamConfig k;
  AdamConfig t;
  t.epsilon_mode = AdamEpsilonMode::kPyTorch;
  Adam<double>(1, k).Step(keras, small);
  Adam<double>(1, t).Step(torch, small);
  EXPECT_NEAR(keras[0], -0.001 * 1e-4 / (1e-4 + 1e-7 / std::sqrt(0.001)), 1e-15);
  EXPECT_NEAR(torch[0], -0.001 * 1e-4 / (1e-4 + 1e-7), 1e-15);
  EXPECT_GT(std::abs(keras[0] - torch[0]), 2e-5);
}

// Two steps against Kingma & Ba's Algorithm 1 written out independently
// (textbook moment updates, explicit bias-corrected estimates).
TEST(AdamTest, TwoStepsMatchTextbookAlgorithm) {
  const std::vector<std::vector<double>> grads = {{0.5, -0.1, 0.0},
                                                  {-0.3, 0.2, 1e-3}};
  for (AdamEpsilonMode mode :
       {AdamEpsilonMode::kKeras, AdamEpsilonMode::kPyTorch}) {
    AdamConfig config;
    config.learning_rate = 0.01;
    config.beta1 = 0.8;
    config.beta2 = 0.99;
    config.epsilon = 1e-3;  // large, so the epsilon placement matters
    config.epsilon_mode = mode;
    Adam<double> adam(3, config);
    std::vector<double> theta = {1.0, -2.0, 0.5};
    std::vector<double> want = theta, m(3, 0.0), v(3, 0.0);
    for (int t = 1; t <= 2; ++t) {
      adam.Step(theta, grads[t - 1]);
      for (size_t i = 0; i < 3; ++i) {
        const double g = grads[t - 1][i];
        m[i] = 0.8 * m[i] + 0.2 * g;
        v[i] = 0.99 * v[i] + 0.01 * g * g;
        const double m_hat = m[i] / (1 - std::pow(0.8, t));
        const double v_hat = v[i] / (1 - std::pow(0.99, t));
        if (mode == AdamEpsilonMode::kPyTorch) {
          want[i] -= 0.01 * m_hat / (std::sqrt(v_hat) + 1e-3);
        } else {
          // epsilon_hat = epsilon * sqrt(1 - beta2^t) in bias-corrected terms.
          want[i] -= 0.01 * m_hat /
                     (std::sqrt(v_hat) + 1e-3 / std::sqrt(1 - std::pow(0.99, t)));
        }
        EXPECT_NEAR(theta[i], want[i], 1e-14) << "step " << t << " entry " << i;
        EXPECT_NEAR(adam.first_moment()[i], m[i], 1e-16);
        EXPECT_NEAR(adam.second_moment()[i], v[i], 1e-17);
      }
    }
  }
}

TEST(AdamTest, SaveLoadResumesBitForBit) {
  AdamConfig config;
  Adam<float> a(5, config);
  std::vector<float> theta = {1, 2, 3, 4, 5};
  std::vector<float> g = {0.1f, -0.2f, 0.3f, 0.0f, 2.0f};
  for (int i = 0; i < 3; ++i) a.Step(theta, g);
  BinaryWriter w;
  a.Save(w);
  Adam<float> b(5, config);
  BinaryReader r(w.buffer(), "opt.bin");
  b.Load(r);
  EXPECT_TRUE(r.AtEnd());
  EXPECT_EQ(b.step_count(), 3);
  std::vector<float> theta_b = theta;
  for (int i = 0; i < 4; ++i) {
    g[i] *= -1.5f;
    a.Step(theta, g);
    b.Step(theta_b, g);
  }
  EXPECT_EQ(0, std::memcmp(theta.data(), theta_b.data(), 5 * sizeof(float)));

  for (size_t n = 0; n < w.buffer().size(); ++n) {
    Adam<float> c(5, config);
    BinaryReader rr(std::string_view(w.buffer()).substr(0, n), "opt.bin");
    EXPECT_THROW(c.Load(rr), Error) << n;
    EXPECT_EQ(c.step_count(), 0);  // untouched on failure
  }
  {
    Adam<float> wrong_size(6, config);
    BinaryReader rr(w.buffer(), "opt.bin");
    EXPECT_THROW(wrong_size.Load(rr), Error);
  }
  {
    AdamConfig other;
    other.learning_rate = 0.002;
    Adam<float> wrong_lr(5, other);
    BinaryReader rr(w.buffer(), "opt.bin");
    EXPECT_THROW(wrong_lr.Load(rr), Error);
  }
  {
    Adam<double> wrong_scalar(5, config);
    BinaryReader rr(w.buffer(), "opt.bin");
    EXPECT_THROW(wrong_scalar.Load(rr), Error);
  }
  {
    Sgd<float> sgd(5, SgdConfig{});
    BinaryReader rr(w.buffer(), "opt.bin");
    EXPECT_THROW(sgd.Load(rr), Error);
  }
}

TEST(SgdTest, PlainStep) {
  SgdConfig config;
  config.learning_rate = 0.1;
  Sgd<double> sgd(3, config);
  std::vector<double> theta = {1.0, -1.0, 0.0};
  sgd.Step(theta, std::vector<double>{2.0, 0.5, -4.0});
  EXPECT_DOUBLE_EQ(theta[0], 0.8);
  EXPECT_DOUBLE_EQ(theta[1], -1.05);
  EXPECT_DOUBLE_EQ(theta[2], 0.4);
}

TEST(SgdTest, MomentumStepsAndSaveLoad) {
  SgdConfig config;
  config.learning_rate = 0.1;
  config.momentum = 0.5;
  Sgd<double> sgd(1, config);
  std::vector<double> theta = {1.0};
  sgd.Step(theta, std::vector<double>{2.0});  // buf = 2; theta = 0.8
  EXPECT_DOUBLE_EQ(theta[0], 0.8);
  BinaryWriter w;
  sgd.Save(w);
  sgd.Step(theta, std::vector<double>{1.0});  // buf = 1 + 1 = 2; theta = 0.6
  EXPECT_DOUBLE_EQ(theta[0], 0.6);
  sgd.Step(theta, std::vector<double>{-4.0});  // buf = 1 - 4 = -3; 0.9
  EXPECT_DOUBLE_EQ(theta[0], 0.9);

  Sgd<double> resumed(1, config);
  BinaryReader r(w.buffer(), "opt.bin");
  resumed.Load(r);
  std::vector<double> theta_r = {0.8};
  resumed.Step(theta_r, std::vector<double>{1.0});
  EXPECT_DOUBLE_EQ(theta_r[0], 0.6);
}

TEST(ClipGradientNormTest, ScalesLikeTorchClipGradNorm) {
  std::vector<float> g = {3.0f, 4.0f};
  EXPECT_DOUBLE_EQ(ClipGradientNorm<float>(g, 1.0), 5.0);
  const double c = 1.0 / (5.0 + 1e-6);
  EXPECT_FLOAT_EQ(g[0], static_cast<float>(3.0 * c));
  EXPECT_FLOAT_EQ(g[1], static_cast<float>(4.0 * c));

  std::vector<double> big = {3.0, 4.0};
  EXPECT_DOUBLE_EQ(ClipGradientNorm<double>(big, 10.0), 5.0);
  EXPECT_EQ(big, (std::vector<double>{3.0, 4.0}));
  EXPECT_DOUBLE_EQ(ClipGradientNorm<double>(big, 0.0), 5.0);  // disabled
  EXPECT_EQ(big, (std::vector<double>{3.0, 4.0}));
}

TEST(OptimizerConfigTest, ValidateNamesTheBadKey) {
  AdamConfig a;
  a.beta1 = 1.0;
  const std::string msg = ErrorOf([&] { a.Validate(); });
  ASSERT_FALSE(msg.empty()) << "beta1 = 1 accepted";
  EXPECT_NE(msg.find("adam.beta1"), std::string::npos) << msg;
  a = AdamConfig{};
  a.learning_rate = -1;
  EXPECT_THROW(Adam<float>(3, a), Error);
  SgdConfig s;
  s.momentum = -0.1;
  EXPECT_THROW(s.Validate(), Error);
  s = SgdConfig{};
  s.learning_rate = std::nan("");
  EXPECT_THROW(s.Validate(), Error);
  EXPECT_NO_THROW(AdamConfig{}.Validate());
  EXPECT_NO_THROW(SgdConfig{}.Validate());
}

TEST(OptimizerTest, RuntimeInterface) {
  std::vector<std::unique_ptr<Optimizer<float>>> opts;
  opts.push_back(std::make_unique<Adam<float>>(2, AdamConfig{}));
  opts.push_back(std::make_unique<Sgd<float>>(2, SgdConfig{}));
  for (auto& opt : opts) {
    std::vector<float> theta = {1.0f, 1.0f};
    opt->Step(theta, std::vector<float>{1.0f, -1.0f});
    EXPECT_LT(theta[0], 1.0f) << opt->name();
    EXPECT_GT(theta[1], 1.0f) << opt->name();
    EXPECT_EQ(opt->num_parameters(), 2u);
    EXPECT_EQ(opt->step_count(), 1);
  }
}

// A rate set before a step is the rate of an optimiser built with it (the
// same bits), and Save/Load keep the configured rate: a checkpoint of a
// scheduled run resumes into an optimiser of the same config.
TEST(OptimizerTest, SetLearningRateActsLikeTheConfiguredRate) {
  const std::vector<float> g = {0.5f, -2.0f, 1e-3f};
  AdamConfig a;
  a.epsilon_mode = AdamEpsilonMode::kPyTorch;
  AdamConfig a_small = a;
  a_small.learning_rate = 2.5e-4;
  SgdConfig s;
  SgdConfig s_small = s;
  s_small.learning_rate = 2.5e-4;
  std::vector<std::unique_ptr<Optimizer<float>>> set, built;
  set.push_back(std::make_unique<Adam<float>>(3, a));
  built.push_back(std::make_unique<Adam<float>>(3, a_small));
  set.push_back(std::make_unique<Sgd<float>>(3, s));
  built.push_back(std::make_unique<Sgd<float>>(3, s_small));
  for (size_t k = 0; k < set.size(); ++k) {
    std::vector<float> x = {1.0f, 2.0f, 3.0f}, y = x;
    EXPECT_EQ(set[k]->learning_rate(), k == 0 ? a.learning_rate : s.learning_rate);
    set[k]->set_learning_rate(2.5e-4);
    EXPECT_EQ(set[k]->learning_rate(), 2.5e-4);
    for (int i = 0; i < 3; ++i) {
      set[k]->Step(x, g);
      built[k]->Step(y, g);
    }
    EXPECT_EQ(x, y) << set[k]->name();
    BinaryWriter w;
    set[k]->Save(w);
    // Loads into an optimiser of the configured rate, not of the set one.
    std::unique_ptr<Optimizer<float>> fresh;
    if (k == 0) {
      fresh = std::make_unique<Adam<float>>(3, a);
    } else {
      fresh = std::make_unique<Sgd<float>>(3, s);
    }
    BinaryReader r(w.buffer(), "test");
    EXPECT_NO_THROW(fresh->Load(r)) << set[k]->name();
  }
}

}  // namespace
}  // namespace qpole

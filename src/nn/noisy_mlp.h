// A fully connected network of noisy linear layers (Fortunato et al. 2018,
// "Noisy Networks for Exploration", Sec. 3, factorised Gaussian noise):
// every weight and bias is w = mu + sigma * eps, with mu and sigma learned
// and eps redrawn by Resample.
//
//   Factorised noise, per layer with p inputs and q outputs: eps_in (p) and
//   eps_out (q) standard normals, f(x) = sgn(x) sqrt(|x|), and
//   eps_W(j, i) = f(eps_out_j) f(eps_in_i), eps_b(j) = f(eps_out_j) (eq. 11).
//   Initialisation (Sec. 3.2): mu ~ U(-1/sqrt(p), 1/sqrt(p)) for weights and
//   biases, sigma = sigma0 / sqrt(p) (sigma0 = 0.5 in the paper).
//
// Implementation. The effective weights mu + sigma * eps are written into a
// plain Mlp's parameter vector before each forward pass, so the forward and
// backward passes are the dense kernel's; Backward maps the Mlp's flat
// gradient g back to dL/dmu = g and dL/dsigma = g * eps.
//
// Parameters. parameters() is ONE flat vector [mu, sigma], each in the Mlp's
// layout (W_1 column-major, b_1, W_2, b_2, ...); gradients() has the same
// layout, so an optimiser walks it like an Mlp's.
#ifndef QPOLE_NN_NOISY_MLP_H_
#define QPOLE_NN_NOISY_MLP_H_

#include <cmath>
#include <span>
#include <vector>

#include "core/io.h"
#include "core/random.h"
#include "nn/mlp.h"

namespace qpole {

// f(x) = sgn(x) sqrt(|x|) of factorised noise (Fortunato et al. 2018, eq. 11).
inline double NoiseScale(double x) {
  const double r = std::sqrt(std::abs(x));
  return x < 0 ? -r : r;
}

template <typename Scalar>
class NoisyMlp {
 public:
  using Matrix = typename Mlp<Scalar>::Matrix;
  using ConstMatrixRef = typename Mlp<Scalar>::ConstMatrixRef;

  // Layer sizes as for Mlp ({4, 64, 64, 2}). Draw order from `rng`: layer by
  // layer, the mu of the weights in storage order then of the biases, each
  // static_cast<Scalar>(rng.Uniform(-1/sqrt(p), 1/sqrt(p))). The noise starts
  // at zero (mean weights). REQUIRES: sigma0 >= 0; sizes as for Mlp.
  NoisyMlp(std::vector<int> layer_sizes, double sigma0, Pcg64& rng);

  const std::vector<int>& layer_sizes() const { return net_.layer_sizes(); }
  int input_size() const { return net_.input_size(); }
  int output_size() const { return net_.output_size(); }
  // mu and sigma of every weight and bias: 2 * (Mlp's parameter count).
  size_t num_parameters() const { return params_.size(); }
  // The mutable span marks the effective weights stale, so that they are
  // rewritten at the next pass: write through it before that pass (get it
  // again for writes after a pass).
  std::span<Scalar> parameters() {
    stale_ = true;
    return params_;
  }
  std::span<const Scalar> parameters() const { return params_; }
  std::span<Scalar> gradients() { return grads_; }
  std::span<const Scalar> gradients() const { return grads_; }
  // The eps of every weight and bias, in the Mlp's layout (formed from the
  // factors on demand: the passes use the factors directly).
  std::span<const Scalar> noise() const;

  // Draws fresh factorised noise from `rng`: per layer, eps_in (p normals,
  // as rng.Normal() draws them) then eps_out (q normals).
  void Resample(Pcg64& rng);
  // Sets every eps to 0, so that the network computes with mu alone (greedy
  // evaluation).
  void UseMeanWeights();

  // As Mlp's, with the effective weights of the current parameters and noise.
  const Matrix& Forward(const ConstMatrixRef& inputs);
  // Writes dL/dmu and dL/dsigma for the batch of the last Forward.
  void Backward(const ConstMatrixRef& grad_outputs);
  void Predict(const ConstMatrixRef& inputs, Matrix* outputs);
  std::span<const Scalar> PredictOne(std::span<const Scalar> state);

  // theta = theta * (1 - tau) + tau * theta_online over [mu, sigma], as
  // Mlp::SoftUpdateFrom. REQUIRES: same layer sizes; 0 <= tau <= 1.
  void SoftUpdateFrom(const NoisyMlp& online, Scalar tau);
  void CopyParametersFrom(const NoisyMlp& other);

  // Writes tag "qpole.NoisyMlp", version, layer sizes, mu and sigma (not the
  // noise). Load throws Error on a truncated or inconsistent stream.
  void Save(BinaryWriter& out) const;
  static NoisyMlp Load(BinaryReader& in);

  // The equivalent dense network's summary, with the noisy layers' doubled
  // parameter counts in a closing line.
  std::string Summary() const;

 private:
  explicit NoisyMlp(std::vector<int> layer_sizes);
  // Writes mu + sigma * eps into net_'s parameters when stale (new noise,
  // new parameters, or a mutable parameters() span handed out).
  void Apply();
  // Calls visit(offset, q, f(eps_out), factor) for every run of q
  // consecutive parameters of a layer, whose eps are f(eps_out) * factor.
  template <typename Visit>
  void ForEachNoise(Visit visit) const;

  Mlp<Scalar> net_;          // holds the effective weights
  std::vector<Scalar> params_, grads_;  // [mu, sigma]
  // Per layer f(eps_in) (p values) then f(eps_out) (q), in draw order; all
  // 0 for the mean weights.
  std::vector<Scalar> factors_;
  std::vector<double> normals_;          // scratch for Resample
  mutable std::vector<Scalar> eps_;      // noise()'s view, Mlp layout
  mutable bool eps_stale_ = true;
  bool mean_weights_ = true;  // factors_ all 0
  bool stale_ = true;
};

extern template class NoisyMlp<float>;
extern template class NoisyMlp<double>;

}  // namespace qpole

#endif  // QPOLE_NN_NOISY_MLP_H_

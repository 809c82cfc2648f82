// The Q-network of the DQN family: a trunk of fully connected layers (dense,
// nn/mlp.h, or noisy, nn/noisy_mlp.h) whose last linear output feeds a head
// (nn/q_head.h: plain or dueling; one value per action, or num_atoms logits
// of a categorical distribution per action, nn/categorical.h).
//
// Outputs. Forward and Predict return the head's output (num_actions *
// num_atoms x batch, row a * num_atoms + z): Q-values for scalar heads,
// logits for categorical ones. QValues gives expected values (num_actions x
// batch) for both. With a plain scalar dense network every value is the
// Mlp's own, bit for bit.
//
// Noise. A noisy network computes with the noise of its last ResampleNoise
// (or with its mean weights after UseMeanWeights); the caller decides when to
// redraw. Dense networks ignore both calls.
#ifndef QPOLE_AGENTS_Q_NETWORK_H_
#define QPOLE_AGENTS_Q_NETWORK_H_

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/io.h"
#include "core/random.h"
#include "nn/categorical.h"
#include "nn/mlp.h"
#include "nn/noisy_mlp.h"
#include "nn/q_head.h"

namespace qpole {

struct QNetworkSpec {
  std::vector<int> trunk;  // input size, then the hidden widths
  QHeadSpec head;
  CategoricalSupport support;  // used when head.num_atoms > 1
  bool noisy = false;
  double noisy_sigma0 = 0.5;

  // Trunk sizes with the head's input size appended (the Mlp's layers).
  std::vector<int> layer_sizes() const;
  bool distributional() const { return head.num_atoms > 1; }
  bool operator==(const QNetworkSpec&) const = default;
};

class QNetwork {
 public:
  // Dense trunks are initialised with `init` (Mlp's draw order); noisy ones
  // as NoisyMlp's. Both draw from `rng` only.
  QNetwork(const QNetworkSpec& spec, InitScheme init, Pcg64& rng);

  const QNetworkSpec& spec() const { return spec_; }
  int num_actions() const { return spec_.head.num_actions; }
  size_t num_parameters() const;
  // The trainable parameters and their gradients (the trunk's flat vectors).
  std::span<float> parameters();
  std::span<const float> parameters() const;
  std::span<float> gradients();

  // Head output for a batch (see top), cached for Backward.
  const Eigen::MatrixXf& Forward(const Eigen::MatrixXf& obs);
  // Gradients (overwritten) from dLoss/d(head output) of the last Forward.
  void Backward(const Eigen::MatrixXf& grad_out);
  // Head output without disturbing Forward's cache.
  void Predict(const Eigen::MatrixXf& obs, Eigen::MatrixXf* out);
  // Expected Q-values (num_actions x batch); for categorical heads also the
  // probabilities (head-output layout) into *probs when given.
  void QValues(const Eigen::MatrixXf& obs, Eigen::MatrixXf* q,
               Eigen::MatrixXf* probs = nullptr);
  // Expected Q-values of one state into q[0..num_actions).
  void QValuesOne(std::span<const float> obs, float* q);

  void ResampleNoise(Pcg64& rng);
  void UseMeanWeights();

  // Target updates. REQUIRES: the same spec.
  void CopyParametersFrom(const QNetwork& other);
  void SoftUpdateFrom(const QNetwork& online, float tau);

  // Writes the spec and the trunk; Load reads it back and throws Error on a
  // truncated or inconsistent stream.
  void Save(BinaryWriter& out) const;
  static QNetwork Load(BinaryReader& in);

  // The trunk's summary and a line naming the head.
  std::string Summary() const;

 private:
  QNetwork(const QNetworkSpec& spec, std::optional<Mlp<float>> dense,
           std::optional<NoisyMlp<float>> noisy);
  // Trunk output -> head output (dueling only).
  const Eigen::MatrixXf& TrunkForward(const Eigen::MatrixXf& obs);
  void TrunkPredict(const Eigen::MatrixXf& obs, Eigen::MatrixXf* out);

  QNetworkSpec spec_;
  std::optional<Mlp<float>> dense_;
  std::optional<NoisyMlp<float>> noisy_;
  Eigen::MatrixXf head_out_, head_grad_, trunk_scratch_, predict_scratch_, one_in_,
      one_out_;
};

}  // namespace qpole

#endif  // QPOLE_AGENTS_Q_NETWORK_H_

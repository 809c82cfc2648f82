#include "agents/q_network.h"

#include "config/schema.h"
#include "core/error.h"

namespace qpole {

std::vector<int> QNetworkSpec::layer_sizes() const {
  std::vector<int> s = trunk;
  s.push_back(head.input_size());
  return s;
}

QNetwork::QNetwork(const QNetworkSpec& spec, std::optional<Mlp<float>> dense,
                   std::optional<NoisyMlp<float>> noisy)
    : spec_(spec), dense_(std::move(dense)), noisy_(std::move(noisy)) {}

QNetwork::QNetwork(const QNetworkSpec& spec, InitScheme init, Pcg64& rng) : spec_(spec) {
  QPOLE_CHECK(spec.head.num_atoms >= 1 && spec.head.num_actions >= 1);
  if (spec.noisy) {
    noisy_.emplace(spec.layer_sizes(), spec.noisy_sigma0, rng);
  } else {
    dense_.emplace(spec.layer_sizes(), init, rng);
  }
}

size_t QNetwork::num_parameters() const {
  return dense_ ? dense_->num_parameters() : noisy_->num_parameters();
}
std::span<float> QNetwork::parameters() {
  return dense_ ? dense_->parameters() : noisy_->parameters();
}
std::span<const float> QNetwork::parameters() const {
  return dense_ ? dense_->parameters() : noisy_->parameters();
}
std::span<float> QNetwork::gradients() {
  return dense_ ? dense_->gradients() : noisy_->gradients();
}

const Eigen::MatrixXf& QNetwork::TrunkForward(const Eigen::MatrixXf& obs) {
  return dense_ ? dense_->Forward(obs) : noisy_->Forward(obs);
}

void QNetwork::TrunkPredict(const Eigen::MatrixXf& obs, Eigen::MatrixXf* out) {
  if (dense_) {
    dense_->Predict(obs, out);
  } else {
    noisy_->Predict(obs, out);
  }
}

const Eigen::MatrixXf& QNetwork::Forward(const Eigen::MatrixXf& obs) {
  const Eigen::MatrixXf& t = TrunkForward(obs);
  if (!spec_.head.dueling) return t;
  DuelingForward(spec_.head, t, &head_out_);
  return head_out_;
}

void QNetwork::Backward(const Eigen::MatrixXf& grad_out) {
  const Eigen::MatrixXf* g = &grad_out;
  if (spec_.head.dueling) {
    DuelingBackward(spec_.head, grad_out, &head_grad_);
    g = &head_grad_;
  }
  if (dense_) {
    dense_->Backward(*g);
  } else {
    noisy_->Backward(*g);
  }
}

void QNetwork::Predict(const Eigen::MatrixXf& obs, Eigen::MatrixXf* out) {
  if (!spec_.head.dueling) {
    TrunkPredict(obs, out);
    return;
  }
  TrunkPredict(obs, &trunk_scratch_);
  DuelingForward(spec_.head, trunk_scratch_, out);
}

void QNetwork::QValues(const Eigen::MatrixXf& obs, Eigen::MatrixXf* q,
                       Eigen::MatrixXf* probs) {
  if (!spec_.distributional()) {
    Predict(obs, q);
    return;
  }
  Eigen::MatrixXf& p = probs ? *probs : predict_scratch_;
  Predict(obs, &p);  // logits, turned into probabilities in place
  const int na = spec_.head.num_actions, nz = spec_.head.num_atoms;
  q->resize(na, obs.cols());
  // Softmax of every (action, sample) block at once (its exponentials in
  // one vectorised pass), the same bits as Softmax block by block.
  SoftmaxBlocks(p.data(), nz, static_cast<std::ptrdiff_t>(na) * obs.cols());
  // q(a, i) is block i * na + a of p, in both layouts.
  ExpectedValues(spec_.support, static_cast<const float*>(p.data()),
                 static_cast<std::ptrdiff_t>(na) * obs.cols(), q->data());
}

void QNetwork::QValuesOne(std::span<const float> obs, float* q) {
  const int na = spec_.head.num_actions, nz = spec_.head.num_atoms;
  std::span<const float> out = dense_ ? dense_->PredictOne(obs) : noisy_->PredictOne(obs);
  if (!spec_.head.dueling && !spec_.distributional()) {
    for (int a = 0; a < na; ++a) q[a] = out[a];
    return;
  }
  // The head on one column: the same arithmetic as DuelingForward and
  // QValues, without a batch matrix.
  one_out_.resize(spec_.head.output_size(), 1);
  float* y = one_out_.data();
  if (spec_.head.dueling) {
    const float inv = 1.0f / static_cast<float>(na);
    for (int z = 0; z < nz; ++z) {
      float sum = 0;
      for (int a = 0; a < na; ++a) sum += out[nz + a * nz + z];
      for (int a = 0; a < na; ++a) y[a * nz + z] = (out[z] - sum * inv) + out[nz + a * nz + z];
    }
  } else {
    for (int k = 0; k < spec_.head.output_size(); ++k) y[k] = out[k];
  }
  if (!spec_.distributional()) {
    for (int a = 0; a < na; ++a) q[a] = y[a];
    return;
  }
  // Every action's block at once, as QValues does: the same bits as
  // Softmax and ExpectedValue action by action.
  SoftmaxBlocks(y, nz, na);
  ExpectedValues(spec_.support, static_cast<const float*>(y), na, q);
}

void QNetwork::ResampleNoise(Pcg64& rng) {
  if (noisy_) noisy_->Resample(rng);
}
void QNetwork::UseMeanWeights() {
  if (noisy_) noisy_->UseMeanWeights();
}

void QNetwork::CopyParametersFrom(const QNetwork& other) {
  QPOLE_CHECK(other.spec_ == spec_);
  if (dense_) {
    dense_->CopyParametersFrom(*other.dense_);
  } else {
    noisy_->CopyParametersFrom(*other.noisy_);
  }
}

void QNetwork::SoftUpdateFrom(const QNetwork& online, float tau) {
  QPOLE_CHECK(online.spec_ == spec_);
  if (dense_) {
    dense_->SoftUpdateFrom(*online.dense_, tau);
  } else {
    noisy_->SoftUpdateFrom(*online.noisy_, tau);
  }
}

namespace {
constexpr char kTag[] = "qpole.QNetwork";
}  // namespace

void QNetwork::Save(BinaryWriter& out) const {
  out.PutString(kTag);
  out.Put<uint8_t>(spec_.noisy);
  out.Put<double>(spec_.noisy_sigma0);
  out.Put<int32_t>(spec_.head.num_actions);
  out.Put<int32_t>(spec_.head.num_atoms);
  out.Put<uint8_t>(spec_.head.dueling);
  out.Put<int32_t>(spec_.support.num_atoms);
  out.Put<double>(spec_.support.v_min);
  out.Put<double>(spec_.support.v_max);
  if (dense_) {
    dense_->Save(out);
  } else {
    noisy_->Save(out);
  }
}

QNetwork QNetwork::Load(BinaryReader& in) {
  if (in.GetString() != kTag) throw Error(in.what() + ": corrupt (not a Q-network)");
  QNetworkSpec spec;
  spec.noisy = in.Get<uint8_t>() != 0;
  spec.noisy_sigma0 = in.Get<double>();
  spec.head.num_actions = in.Get<int32_t>();
  spec.head.num_atoms = in.Get<int32_t>();
  spec.head.dueling = in.Get<uint8_t>() != 0;
  spec.support.num_atoms = in.Get<int32_t>();
  spec.support.v_min = in.Get<double>();
  spec.support.v_max = in.Get<double>();
  if (spec.head.num_actions < 1 || spec.head.num_actions > 4096 ||
      spec.head.num_atoms < 1 || spec.head.num_atoms > 1001 ||
      (spec.head.num_atoms > 1 && (spec.support.num_atoms != spec.head.num_atoms ||
                                   !(spec.support.v_min < spec.support.v_max)))) {
    throw Error(in.what() + ": corrupt (Q-network head)");
  }
  std::optional<Mlp<float>> dense;
  std::optional<NoisyMlp<float>> noisy;
  std::vector<int> sizes;
  if (spec.noisy) {
    noisy.emplace(NoisyMlp<float>::Load(in));
    sizes = noisy->layer_sizes();
  } else {
    dense.emplace(Mlp<float>::Load(in));
    sizes = dense->layer_sizes();
  }
  if (sizes.back() != spec.head.input_size()) {
    throw Error(in.what() + ": corrupt (Q-network output size)");
  }
  spec.trunk.assign(sizes.begin(), sizes.end() - 1);
  return QNetwork(spec, std::move(dense), std::move(noisy));
}

std::string QNetwork::Summary() const {
  std::string s = dense_ ? dense_->KerasSummary() : noisy_->Summary();
  std::string head = spec_.head.dueling ? "dueling head (V + A - mean A)" : "plain head";
  if (spec_.distributional()) {
    head += ", categorical: " + std::to_string(spec_.head.num_atoms) + " atoms in [" +
            FormatDouble(spec_.support.v_min) + ", " +
            FormatDouble(spec_.support.v_max) + "]";
  }
  return s + (spec_.head.dueling || spec_.distributional() ? "Head: " + head + "\n" : "");
}

}  // namespace qpole

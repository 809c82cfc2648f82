#include "replay/replay_buffer.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/portable_math.h"

namespace qpole {
namespace {

constexpr char kTag[] = "qpole.UniformReplay";
// Version 2 added the per-transition discounts.
constexpr uint32_t kFormatVersion = 2;
constexpr char kPrioritizedTag[] = "qpole.PrioritizedReplay";
constexpr uint32_t kPrioritizedFormatVersion = 1;
constexpr size_t kMaxCapacity = size_t{1} << 31;
constexpr int kMaxObsDim = 4096;

// Reads and checks a buffer's tag and format version.
void ExpectHeader(BinaryReader& in, const char* tag, uint32_t expected) {
  const std::string& what = in.what();
  const std::string got = in.GetString();
  if (got != tag) {
    throw Error(what + ": replay state is '" + got + "', expected '" + tag +
                "'");
  }
  const uint32_t version = in.Get<uint32_t>();
  if (version != expected) {
    throw Error(what + ": replay format version " + std::to_string(version) +
                ", expected " + std::to_string(expected));
  }
}

}  // namespace

void ReplayBatch::Resize(int batch_size, int obs_dim) {
  QPOLE_CHECK_GE(batch_size, 1);
  QPOLE_CHECK_GE(obs_dim, 1);
  if (obs.rows() != obs_dim || obs.cols() != batch_size) {
    obs.resize(obs_dim, batch_size);
    next_obs.resize(obs_dim, batch_size);
  }
  if (static_cast<int>(actions.size()) != batch_size) {
    actions.resize(batch_size);
    indices.resize(batch_size);
    rewards.resize(batch_size);
    terminated.resize(batch_size);
    weights.resize(batch_size);
    discounts.resize(batch_size);
  }
}

TransitionRing::TransitionRing(size_t capacity, int obs_dim)
    : capacity_(capacity), obs_dim_(obs_dim) {
  if (capacity < 1 || capacity > kMaxCapacity) {
    throw Error("replay capacity = " + std::to_string(capacity) +
                ": must be in [1, " + std::to_string(kMaxCapacity) + "]");
  }
  if (obs_dim < 1 || obs_dim > kMaxObsDim) {
    throw Error("replay obs_dim = " + std::to_string(obs_dim) +
                ": must be in [1, " + std::to_string(kMaxObsDim) + "]");
  }
  const Eigen::Index cap = static_cast<Eigen::Index>(capacity);
  obs_ = Eigen::MatrixXf::Zero(obs_dim, cap);
  next_obs_ = Eigen::MatrixXf::Zero(obs_dim, cap);
  actions_.assign(capacity, 0);
  rewards_.assign(capacity, 0.0f);
  terminated_.assign(capacity, 0);
  discounts_.assign(capacity, 0.0f);
}

size_t TransitionRing::Add(std::span<const float> obs, int action,
                           float reward, std::span<const float> next_obs,
                           bool terminated, float discount) {
  QPOLE_CHECK_EQ(obs.size(), static_cast<size_t>(obs_dim_));
  QPOLE_CHECK_EQ(next_obs.size(), static_cast<size_t>(obs_dim_));
  QPOLE_CHECK_GE(action, 0);
  const size_t written = pos_;
  const Eigen::Index slot = static_cast<Eigen::Index>(pos_);
  for (int k = 0; k < obs_dim_; ++k) {
    obs_(k, slot) = obs[k];
    next_obs_(k, slot) = next_obs[k];
  }
  actions_[pos_] = action;
  rewards_[pos_] = reward;
  terminated_[pos_] = terminated ? 1 : 0;
  discounts_[pos_] = discount;
  pos_ = (pos_ + 1 == capacity_) ? 0 : pos_ + 1;
  if (size_ < capacity_) ++size_;
  return written;
}

void TransitionRing::CopyTo(size_t slot, int column, ReplayBatch* out) const {
  QPOLE_CHECK_LT(slot, size_);
  const Eigen::Index s = static_cast<Eigen::Index>(slot);
  out->obs.col(column) = obs_.col(s);
  out->next_obs.col(column) = next_obs_.col(s);
  out->actions[column] = actions_[slot];
  out->rewards[column] = rewards_[slot];
  out->terminated[column] = terminated_[slot] ? 1.0f : 0.0f;
  out->discounts[column] = discounts_[slot];
  out->indices[column] = static_cast<int64_t>(slot);
}

void TransitionRing::Save(BinaryWriter& out) const {
  out.Put<uint64_t>(capacity_);
  out.Put<int32_t>(obs_dim_);
  out.Put<uint64_t>(size_);
  out.Put<uint64_t>(pos_);
  // Slots [0, size) are the filled ones (the ring only wraps once full).
  const size_t n_floats = size_ * static_cast<size_t>(obs_dim_);
  out.PutArray(obs_.data(), n_floats);
  out.PutArray(next_obs_.data(), n_floats);
  out.PutArray(actions_.data(), size_);
  out.PutArray(rewards_.data(), size_);
  out.PutArray(terminated_.data(), size_);
  out.PutArray(discounts_.data(), size_);
}

void TransitionRing::Load(BinaryReader& in) {
  const std::string& what = in.what();
  const uint64_t capacity = in.Get<uint64_t>();
  const int32_t obs_dim = in.Get<int32_t>();
  if (capacity != capacity_ || obs_dim != obs_dim_) {
    throw Error(what + ": replay buffer saved with capacity " +
                std::to_string(capacity) + " and obs_dim " +
                std::to_string(obs_dim) + ", this one has " +
                std::to_string(capacity_) + " and " + std::to_string(obs_dim_));
  }
  const uint64_t size = in.Get<uint64_t>();
  const uint64_t pos = in.Get<uint64_t>();
  if (size > capacity_ || pos >= capacity_ ||
      (size < capacity_ && pos != size)) {
    throw Error(what + ": corrupt replay buffer (size " + std::to_string(size) +
                ", position " + std::to_string(pos) + ", capacity " +
                std::to_string(capacity_) + ")");
  }
  // Read into fresh storage so that a failure leaves *this unchanged.
  TransitionRing loaded(capacity_, obs_dim_);
  const size_t n_floats = size * static_cast<size_t>(obs_dim_);
  in.GetArray(loaded.obs_.data(), n_floats);
  in.GetArray(loaded.next_obs_.data(), n_floats);
  in.GetArray(loaded.actions_.data(), size);
  in.GetArray(loaded.rewards_.data(), size);
  in.GetArray(loaded.terminated_.data(), size);
  in.GetArray(loaded.discounts_.data(), size);
  for (size_t i = 0; i < size; ++i) {
    // An action indexes the network's outputs: CartPole has two.
    if (loaded.actions_[i] < 0 || loaded.actions_[i] > 1 ||
        loaded.terminated_[i] > 1 || !std::isfinite(loaded.rewards_[i]) ||
        !std::isfinite(loaded.discounts_[i])) {
      throw Error(what + ": corrupt replay buffer (transition " +
                  std::to_string(i) + ")");
    }
  }
  loaded.size_ = size;
  loaded.pos_ = pos;
  *this = std::move(loaded);
}

UniformReplay::UniformReplay(size_t capacity, int obs_dim)
    : ring_(capacity, obs_dim) {}

void UniformReplay::Add(std::span<const float> obs, int action, float reward,
                        std::span<const float> next_obs, bool terminated,
                        float discount) {
  ring_.Add(obs, action, reward, next_obs, terminated, discount);
}

void UniformReplay::Sample(int batch_size, Pcg64& rng,
                           ReplayBatch* out) const {
  QPOLE_CHECK_GE(ring_.size(), 1u);
  QPOLE_CHECK_GE(batch_size, 1);
  out->Resize(batch_size, ring_.obs_dim());
  for (int i = 0; i < batch_size; ++i) {
    ring_.CopyTo(rng.UniformInt(ring_.size()), i, out);
  }
  out->weights.setOnes();
}

void UniformReplay::Save(BinaryWriter& out) const {
  out.PutString(kTag);
  out.Put<uint32_t>(kFormatVersion);
  ring_.Save(out);
}

void UniformReplay::Load(BinaryReader& in) {
  ExpectHeader(in, kTag, kFormatVersion);
  ring_.Load(in);
}

PrioritizedReplay::PrioritizedReplay(size_t capacity, int obs_dim,
                                     double alpha, double epsilon)
    : ring_(capacity, obs_dim),
      tree_(capacity),
      alpha_(alpha),
      epsilon_(epsilon) {
  if (!(alpha >= 0.0 && alpha <= 1.0)) {
    throw Error("prioritized replay alpha = " + std::to_string(alpha) +
                ": must be in [0, 1]");
  }
  if (!(epsilon > 0.0 && std::isfinite(epsilon))) {
    throw Error("prioritized replay epsilon = " + std::to_string(epsilon) +
                ": must be > 0");
  }
}

void PrioritizedReplay::Add(std::span<const float> obs, int action,
                            float reward, std::span<const float> next_obs,
                            bool terminated, float discount) {
  const size_t slot =
      ring_.Add(obs, action, reward, next_obs, terminated, discount);
  tree_.Set(slot, max_priority_);
}

void PrioritizedReplay::Sample(int batch_size, Pcg64& rng,
                               ReplayBatch* out) const {
  QPOLE_CHECK_GE(ring_.size(), 1u);
  QPOLE_CHECK_GE(batch_size, 1);
  out->Resize(batch_size, ring_.obs_dim());
  const double total = tree_.Total();
  const double segment = total / batch_size;
  const double p_min = tree_.Min();
  // One mass per segment, in order; then all descents at once.
  masses_.resize(static_cast<size_t>(batch_size));
  slots_.resize(static_cast<size_t>(batch_size));
  for (int i = 0; i < batch_size; ++i) masses_[i] = segment * (i + rng.NextDouble());
  tree_.FindMany(masses_.data(), masses_.size(), slots_.data());
  for (int i = 0; i < batch_size; ++i) {
    const size_t slot = slots_[i];
    ring_.CopyTo(slot, i, out);
    masses_[i] = tree_.Get(slot) / p_min;  // the masses are used up: reuse them
  }
  // (N P(i))^-beta / (N P_min)^-beta = (p_i / p_min)^-beta.
  PowArray(masses_.data(), -beta_, batch_size, masses_.data());
  for (int i = 0; i < batch_size; ++i) out->weights[i] = static_cast<float>(masses_[i]);
}

void PrioritizedReplay::UpdatePriorities(std::span<const int64_t> indices,
                                         std::span<const float> td_errors) {
  QPOLE_CHECK_EQ(indices.size(), td_errors.size());
  const size_t n = indices.size();
  update_slots_.resize(n);
  update_p_.resize(n);
  for (size_t k = 0; k < n; ++k) {
    QPOLE_CHECK(indices[k] >= 0 &&
                static_cast<size_t>(indices[k]) < ring_.size());
    QPOLE_CHECK(std::isfinite(td_errors[k]));
    update_slots_[k] = static_cast<size_t>(indices[k]);
    update_p_[k] = std::abs(static_cast<double>(td_errors[k])) + epsilon_;
  }
  PowArray(update_p_.data(), alpha_, static_cast<std::ptrdiff_t>(n), update_p_.data());
  tree_.SetMany(update_slots_.data(), update_p_.data(), n);
  for (size_t k = 0; k < n; ++k) max_priority_ = std::max(max_priority_, update_p_[k]);
}

void PrioritizedReplay::set_beta(double beta) {
  QPOLE_CHECK(beta >= 0.0 && beta <= 1.0);
  beta_ = beta;
}

void PrioritizedReplay::Save(BinaryWriter& out) const {
  out.PutString(kPrioritizedTag);
  out.Put<uint32_t>(kPrioritizedFormatVersion);
  ring_.Save(out);
  std::vector<double> leaves(ring_.size());
  for (size_t i = 0; i < leaves.size(); ++i) leaves[i] = tree_.Get(i);
  out.PutVector(leaves);
  out.Put<double>(max_priority_);
}

void PrioritizedReplay::Load(BinaryReader& in) {
  const std::string& what = in.what();
  ExpectHeader(in, kPrioritizedTag, kPrioritizedFormatVersion);
  PrioritizedReplay loaded(ring_.capacity(), ring_.obs_dim(), alpha_,
                           epsilon_);
  loaded.ring_.Load(in);
  const std::vector<double> leaves = in.GetVector<double>();
  const double max_priority = in.Get<double>();
  if (leaves.size() != loaded.ring_.size() || !std::isfinite(max_priority) ||
      !(max_priority > 0.0)) {
    throw Error(what + ": corrupt prioritized replay (priorities)");
  }
  for (size_t i = 0; i < leaves.size(); ++i) {
    if (!(leaves[i] > 0.0 && leaves[i] <= max_priority)) {
      throw Error(what + ": corrupt prioritized replay (priority of slot " +
                  std::to_string(i) + ")");
    }
    loaded.tree_.Set(i, leaves[i]);
  }
  loaded.max_priority_ = max_priority;
  loaded.beta_ = beta_;
  *this = std::move(loaded);
}

}  // namespace qpole

#include "replay/replay_buffer.h"

#include <string>

#include "core/error.h"

namespace qpole {
namespace {

constexpr char kTag[] = "qpole.UniformReplay";
constexpr uint32_t kFormatVersion = 1;
constexpr size_t kMaxCapacity = size_t{1} << 31;
constexpr int kMaxObsDim = 4096;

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
  }
}

UniformReplay::UniformReplay(size_t capacity, int obs_dim)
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
}

void UniformReplay::Add(std::span<const float> obs, int action, float reward,
                        std::span<const float> next_obs, bool terminated) {
  QPOLE_CHECK_EQ(obs.size(), static_cast<size_t>(obs_dim_));
  QPOLE_CHECK_EQ(next_obs.size(), static_cast<size_t>(obs_dim_));
  QPOLE_CHECK_GE(action, 0);
  const Eigen::Index slot = static_cast<Eigen::Index>(pos_);
  for (int k = 0; k < obs_dim_; ++k) {
    obs_(k, slot) = obs[k];
    next_obs_(k, slot) = next_obs[k];
  }
  actions_[pos_] = action;
  rewards_[pos_] = reward;
  terminated_[pos_] = terminated ? 1 : 0;
  pos_ = (pos_ + 1 == capacity_) ? 0 : pos_ + 1;
  if (size_ < capacity_) ++size_;
}

void UniformReplay::Sample(int batch_size, Pcg64& rng,
                           ReplayBatch* out) const {
  QPOLE_CHECK_GE(size_, 1u);
  QPOLE_CHECK_GE(batch_size, 1);
  out->Resize(batch_size, obs_dim_);
  for (int i = 0; i < batch_size; ++i) {
    const uint64_t slot = rng.UniformInt(size_);
    const Eigen::Index s = static_cast<Eigen::Index>(slot);
    out->obs.col(i) = obs_.col(s);
    out->next_obs.col(i) = next_obs_.col(s);
    out->actions[i] = actions_[slot];
    out->rewards[i] = rewards_[slot];
    out->terminated[i] = terminated_[slot] ? 1.0f : 0.0f;
    out->indices[i] = static_cast<int64_t>(slot);
  }
  out->weights.setOnes();
}

void UniformReplay::Save(BinaryWriter& out) const {
  out.PutString(kTag);
  out.Put<uint32_t>(kFormatVersion);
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
}

void UniformReplay::Load(BinaryReader& in) {
  const std::string& what = in.what();
  const std::string tag = in.GetString();
  if (tag != kTag) {
    throw Error(what + ": replay state is '" + tag + "', expected '" + kTag +
                "'");
  }
  const uint32_t version = in.Get<uint32_t>();
  if (version != kFormatVersion) {
    throw Error(what + ": replay format version " + std::to_string(version) +
                ", expected " + std::to_string(kFormatVersion));
  }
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
  UniformReplay loaded(capacity_, obs_dim_);
  const size_t n_floats = size * static_cast<size_t>(obs_dim_);
  in.GetArray(loaded.obs_.data(), n_floats);
  in.GetArray(loaded.next_obs_.data(), n_floats);
  in.GetArray(loaded.actions_.data(), size);
  in.GetArray(loaded.rewards_.data(), size);
  in.GetArray(loaded.terminated_.data(), size);
  for (size_t i = 0; i < size; ++i) {
    if (loaded.actions_[i] < 0 || loaded.terminated_[i] > 1) {
      throw Error(what + ": corrupt replay buffer (transition " +
                  std::to_string(i) + ")");
    }
  }
  loaded.size_ = size;
  loaded.pos_ = pos;
  *this = std::move(loaded);
}

}  // namespace qpole

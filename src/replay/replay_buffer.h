// Experience replay (Lin 1992; Mnih et al. 2015): a bounded memory of
// transitions from which the DQN agents sample training batches. The report
// (Sec. V-A) uses capacity 5000 and batches of 64.
//
// What is stored per transition: obs and next_obs (float32, obs_dim each),
// the action (int32), the reward (float32: CartPole's rewards are 1.0, and
// SB3 stores rewards as float32 too) and `terminated`. Truncation (the time
// limit) is NOT termination: the caller passes only Gymnasium's
// `terminated`, so a truncated transition still bootstraps from next_obs.
//
// ReplayBuffer is a runtime interface so that a prioritised buffer (Schaul
// et al. 2016) can be added behind it later; only UniformReplay exists now.
#ifndef QPOLE_REPLAY_REPLAY_BUFFER_H_
#define QPOLE_REPLAY_REPLAY_BUFFER_H_

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "core/io.h"
#include "core/random.h"

namespace qpole {

// A sampled batch, laid out like the Mlp's batches: ONE TRANSITION PER
// COLUMN. All members are sized by Resize and reused between Sample calls.
struct ReplayBatch {
  Eigen::MatrixXf obs;         // obs_dim x batch
  Eigen::MatrixXf next_obs;    // obs_dim x batch
  std::vector<int32_t> actions;  // batch
  Eigen::VectorXf rewards;     // batch
  Eigen::VectorXf terminated;  // batch; 1.0 if terminated, else 0.0
  std::vector<int64_t> indices;  // batch; storage slot of each transition
  Eigen::VectorXf weights;     // batch; importance-sampling weights (1.0 for
                               // uniform sampling)

  int batch_size() const { return static_cast<int>(actions.size()); }
  // Sizes every member for `batch_size` transitions of `obs_dim` floats.
  // Allocates only when a size changes. REQUIRES: both >= 1.
  void Resize(int batch_size, int obs_dim);
};

class ReplayBuffer {
 public:
  virtual ~ReplayBuffer() = default;

  // Stores one transition, overwriting the oldest when full.
  // REQUIRES: obs.size() == next_obs.size() == obs_dim(); action >= 0.
  virtual void Add(std::span<const float> obs, int action, float reward,
                   std::span<const float> next_obs, bool terminated) = 0;

  // Number of transitions stored (<= capacity()).
  virtual size_t size() const = 0;
  virtual size_t capacity() const = 0;
  virtual int obs_dim() const = 0;

  // Fills *out with `batch_size` transitions (resizing it only if its size
  // differs), drawing randomness only from `rng`. Does not allocate when *out
  // already has the right size. REQUIRES: size() >= 1; batch_size >= 1.
  virtual void Sample(int batch_size, Pcg64& rng, ReplayBatch* out) const = 0;

  // Reports new TD errors for the transitions at `indices` (from the batch's
  // `indices`). Prioritised buffers use them; uniform replay ignores them,
  // so agents may call this unconditionally.
  // REQUIRES: indices.size() == td_errors.size().
  virtual void UpdatePriorities(std::span<const int64_t> indices,
                                std::span<const float> td_errors) {
    (void)indices;
    (void)td_errors;
  }

  // Writes the complete contents and ring position.
  virtual void Save(BinaryWriter& out) const = 0;
  // Replaces the contents with what Save wrote, so that later Add and Sample
  // calls behave exactly as in the saved run. Throws Error if the data is
  // truncated, of another kind, for a different capacity or obs_dim, or
  // inconsistent (size > capacity, position out of range).
  virtual void Load(BinaryReader& in) = 0;
};

// A ring buffer sampled uniformly with replacement, like SB3's ReplayBuffer:
// each of the batch_size draws is an independent rng.UniformInt(size())
// in batch order, giving a storage slot.
class UniformReplay final : public ReplayBuffer {
 public:
  // Throws Error if capacity is 0 or above 2^31, or obs_dim is not in
  // [1, 4096]. Allocates all storage up front.
  explicit UniformReplay(size_t capacity, int obs_dim = 4);

  void Add(std::span<const float> obs, int action, float reward,
           std::span<const float> next_obs, bool terminated) override;
  size_t size() const override { return size_; }
  size_t capacity() const override { return capacity_; }
  int obs_dim() const override { return obs_dim_; }
  void Sample(int batch_size, Pcg64& rng, ReplayBatch* out) const override;
  void Save(BinaryWriter& out) const override;
  void Load(BinaryReader& in) override;

  // Slot the next Add writes to (in [0, capacity)).
  size_t position() const { return pos_; }

 private:
  size_t capacity_;
  int obs_dim_;
  size_t size_ = 0;
  size_t pos_ = 0;
  Eigen::MatrixXf obs_;       // obs_dim x capacity
  Eigen::MatrixXf next_obs_;  // obs_dim x capacity
  std::vector<int32_t> actions_;
  std::vector<float> rewards_;
  std::vector<uint8_t> terminated_;
};

}  // namespace qpole

#endif  // QPOLE_REPLAY_REPLAY_BUFFER_H_

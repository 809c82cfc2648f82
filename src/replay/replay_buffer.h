// Experience replay (Lin 1992; Mnih et al. 2015): a bounded memory of
// transitions from which the DQN agents sample training batches. The report
// (Sec. V-A) uses capacity 5000 and batches of 64.
//
// What is stored per transition: obs and next_obs (float32, obs_dim each),
// the action (int32), the reward (float32: CartPole's rewards are 1.0, and
// SB3 stores rewards as float32 too), `terminated` and the bootstrap
// discount (float32). Truncation (the time limit) is NOT termination: the
// caller passes only Gymnasium's `terminated`, so a truncated transition
// still bootstraps from next_obs. For one-step transitions the discount is
// gamma; for an m-step transition (Sutton 1988; Hessel et al. 2018) the
// reward is the discounted m-step return and the discount gamma^m.
//
// ReplayBuffer is a runtime interface with two implementations:
// UniformReplay (SB3's ReplayBuffer) and PrioritizedReplay (Schaul et al.
// 2016, proportional variant). Both keep their transitions in a
// TransitionRing.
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
#include "replay/sum_tree.h"

namespace qpole {

// A sampled batch, laid out like the Mlp's batches: ONE TRANSITION PER
// COLUMN. All members are sized by Resize and reused between Sample calls.
struct ReplayBatch {
  Eigen::MatrixXf obs;         // obs_dim x batch
  Eigen::MatrixXf next_obs;    // obs_dim x batch
  std::vector<int32_t> actions;  // batch
  Eigen::VectorXf rewards;     // batch
  Eigen::VectorXf terminated;  // batch; 1.0 if terminated, else 0.0
  Eigen::VectorXf discounts;   // batch; bootstrap discount as stored by Add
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

  // Stores one transition, overwriting the oldest when full. `discount` is
  // the factor of the bootstrap value in its TD target (gamma for one-step
  // transitions, gamma^m for m-step ones; unused when terminated).
  // REQUIRES: obs.size() == next_obs.size() == obs_dim(); action >= 0.
  virtual void Add(std::span<const float> obs, int action, float reward,
                   std::span<const float> next_obs, bool terminated,
                   float discount) = 0;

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

  // Sets the importance-sampling exponent of later Sample calls.
  // Prioritised buffers use it; uniform replay's weights are always 1, so
  // agents may call this unconditionally. REQUIRES: 0 <= beta <= 1.
  virtual void set_beta(double beta) { (void)beta; }

  // Writes the complete contents and ring position.
  virtual void Save(BinaryWriter& out) const = 0;
  // Replaces the contents with what Save wrote, so that later Add and Sample
  // calls behave exactly as in the saved run. Throws Error if the data is
  // truncated, of another kind, for a different capacity or obs_dim, or
  // inconsistent (size > capacity, position out of range).
  virtual void Load(BinaryReader& in) = 0;
};

// The storage shared by the replay buffers: a ring of `capacity`
// transitions, filled in slot order 0, 1, ... and then overwriting the
// oldest. Not a ReplayBuffer itself (it does not sample).
class TransitionRing {
 public:
  // Throws Error if capacity is 0 or above 2^31, or obs_dim is not in
  // [1, 4096]. Allocates all storage up front.
  TransitionRing(size_t capacity, int obs_dim);

  // Stores a transition and returns the slot it went to.
  // REQUIRES: as ReplayBuffer::Add.
  size_t Add(std::span<const float> obs, int action, float reward,
             std::span<const float> next_obs, bool terminated, float discount);
  // Copies the transition in `slot` into column `column` of *out (whose
  // members must already be sized), and sets out->indices[column] = slot.
  // Does not touch out->weights. REQUIRES: slot < size(); column in range.
  void CopyTo(size_t slot, int column, ReplayBatch* out) const;

  size_t size() const { return size_; }
  size_t capacity() const { return capacity_; }
  int obs_dim() const { return obs_dim_; }
  // Slot the next Add writes to (in [0, capacity)).
  size_t position() const { return pos_; }

  // Writes capacity, obs_dim, size, position and the filled slots.
  void Save(BinaryWriter& out) const;
  // Reads what Save wrote into *this, which must have the same capacity and
  // obs_dim; throws Error (leaving *this unchanged) on a mismatch, a
  // truncated stream or inconsistent contents.
  void Load(BinaryReader& in);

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
  std::vector<float> discounts_;
};

// A ring buffer sampled uniformly with replacement, like SB3's ReplayBuffer:
// each of the batch_size draws is an independent rng.UniformInt(size())
// in batch order, giving a storage slot. Weights are all 1.
class UniformReplay final : public ReplayBuffer {
 public:
  // Throws Error as TransitionRing's constructor.
  explicit UniformReplay(size_t capacity, int obs_dim = 4);

  void Add(std::span<const float> obs, int action, float reward,
           std::span<const float> next_obs, bool terminated,
           float discount) override;
  size_t size() const override { return ring_.size(); }
  size_t capacity() const override { return ring_.capacity(); }
  int obs_dim() const override { return ring_.obs_dim(); }
  void Sample(int batch_size, Pcg64& rng, ReplayBatch* out) const override;
  void Save(BinaryWriter& out) const override;
  void Load(BinaryReader& in) override;

  // Slot the next Add writes to (in [0, capacity)).
  size_t position() const { return ring_.position(); }

 private:
  TransitionRing ring_;
};

// Proportional prioritised experience replay (Schaul, Quan, Antonoglou &
// Silver 2016, Sec. 3.3 and Algorithm 1).
//
//   Priority of transition i: p_i = (|delta_i| + epsilon)^alpha, set by
//     UpdatePriorities from its latest TD error delta_i; a new transition
//     gets the largest priority seen so far (initially 1), so that it is
//     replayed at least once soon.
//   Sampling, P(i) = p_i / sum_k p_k, stratified as in Dopamine and SB3's
//     relatives: the total mass is split into batch_size equal segments and
//     draw j is the transition whose prefix-sum interval contains
//     (j + rng.NextDouble()) * total / batch_size (one NextDouble per draw,
//     in batch order).
//   Importance weights (eq. in Sec. 3.4): w_i = (N P(i))^-beta / max_k w_k
//     over all N stored transitions, i.e. w_i = (p_i / p_min)^-beta, computed
//     in double; beta is set by set_beta (the agent anneals it to 1).
//
// Priorities live in a SumTree over the ring's slots; an empty slot has
// priority 0 and is never drawn.
class PrioritizedReplay final : public ReplayBuffer {
 public:
  // Throws Error as TransitionRing's constructor, or if alpha is not in
  // [0, 1] or epsilon is not > 0 (and finite).
  PrioritizedReplay(size_t capacity, int obs_dim, double alpha,
                    double epsilon);

  void Add(std::span<const float> obs, int action, float reward,
           std::span<const float> next_obs, bool terminated,
           float discount) override;
  size_t size() const override { return ring_.size(); }
  size_t capacity() const override { return ring_.capacity(); }
  int obs_dim() const override { return ring_.obs_dim(); }
  void Sample(int batch_size, Pcg64& rng, ReplayBatch* out) const override;
  // Sets p_i = (|td_errors[k]| + epsilon)^alpha for i = indices[k], in
  // order (a slot drawn twice keeps its last error).
  // REQUIRES: equal sizes; every index < size(); every error finite.
  void UpdatePriorities(std::span<const int64_t> indices,
                        std::span<const float> td_errors) override;
  // Writes the ring, the priorities and the running maximum priority.
  void Save(BinaryWriter& out) const override;
  void Load(BinaryReader& in) override;

  // The importance-sampling exponent used by later Sample calls.
  // REQUIRES: 0 <= beta <= 1.
  void set_beta(double beta) override;
  double beta() const { return beta_; }
  // Stored priority of `slot` (0 for an empty slot). REQUIRES: slot < capacity.
  double priority(size_t slot) const { return tree_.Get(slot); }
  double max_priority() const { return max_priority_; }
  size_t position() const { return ring_.position(); }

 private:
  TransitionRing ring_;
  SumTree tree_;
  double alpha_, epsilon_;
  double beta_ = 1.0;
  double max_priority_ = 1.0;
  // Sample's scratch (one sampler per buffer, as everywhere in qpole).
  mutable std::vector<double> masses_;
  mutable std::vector<size_t> slots_;
  std::vector<size_t> update_slots_;  // UpdatePriorities' slots and priorities
  std::vector<double> update_p_;
};

}  // namespace qpole

#endif  // QPOLE_REPLAY_REPLAY_BUFFER_H_

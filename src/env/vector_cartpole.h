// A batch of independent CartPoles stepped together, with Gymnasium 1.x
// VectorEnv semantics (SyncVectorEnv, autoreset_mode NEXT_STEP): the step
// after a sub-environment terminated or was truncated resets it instead
// (its action is ignored; reward 0, terminated and truncated false), and
// Reset(seed) seeds sub-environment i with seed + i. Each sub-environment is
// a CartPole (env/cartpole.h), so its trajectory equals the scalar env's bit
// for bit. Large batches are split over worker threads; the results do not
// depend on the thread count (sub-environments share nothing).
#ifndef QPOLE_ENV_VECTOR_CARTPOLE_H_
#define QPOLE_ENV_VECTOR_CARTPOLE_H_

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "env/cartpole.h"

namespace qpole {

// Whether a batch's steps run faster split over the workers or on the
// calling thread alone, decided by timing both. On an idle machine the
// split wins; on a busy one a worker can be descheduled in the block it
// claimed (the calling thread then waits for it) or spin on a core the
// calling thread needs, and the calling thread alone is faster. The mode
// that won runs for a stretch, then the other is timed for one window of
// kWindowJobs jobs: if it is faster it takes over, else the stretch of the
// winner doubles (from kWindowJobs up to kMaxStretchJobs), so a settled
// choice costs one window in 65 and a change of load is noticed within
// that. Only speed depends on it: results are the same on any thread.
class WorkerPayCheck {
 public:
  static constexpr int64_t kWindowJobs = 32;
  static constexpr int64_t kMaxStretchJobs = 2048;

  // The mode of the next job; the first is parallel.
  bool parallel() const { return parallel_; }
  // Records the wall time of a job run in the mode parallel() gave.
  void Record(double seconds);

 private:
  bool parallel_ = true;
  bool probing_ = false;  // the current window times the mode that lost
  int64_t stretch_ = kWindowJobs;
  int64_t left_ = kWindowJobs;  // jobs left in the stretch or the probe
  double sum_ = 0.0;
  int64_t count_ = 0;
  double mean_[2] = {0.0, 0.0};  // [inline, parallel]: the last window's mean
};

class VectorCartPole {
 public:
  // Throws Error when num_envs < 1 or threads < 0, or when `config` is
  // invalid (Validate). threads: worker threads for large batches (0: one per
  // hardware core); batches under kMinEnvsPerThread per thread run inline.
  VectorCartPole(int64_t num_envs, const CartPoleConfig& config,
                 int threads = 0);
  ~VectorCartPole();
  VectorCartPole(const VectorCartPole&) = delete;
  VectorCartPole& operator=(const VectorCartPole&) = delete;

  int64_t num_envs() const { return static_cast<int64_t>(envs_.size()); }
  const CartPoleConfig& config() const { return envs_[0].config(); }

  // Resets every sub-environment: env i with seed + i (wrapping modulo 2^64)
  // when `seed` is given, else continuing its own generator. Writes
  // num_envs * 4 observations (row-major) to obs.
  void Reset(std::optional<uint64_t> seed, float* obs);
  // Resets env i with seeds[i], or continuing its generator where that is
  // nullopt (Gymnasium's reset(seed=[...])). REQUIRES: seeds.size() ==
  // num_envs().
  void Reset(const std::vector<std::optional<uint64_t>>& seeds, float* obs);
  // Resets every sub-environment continuing its generator (reseed one first
  // with env(i).set_rng_state), each state variable uniform in [low, high)
  // (Gymnasium's reset options; autoresets keep the config's range, as
  // SyncVectorEnv's do). REQUIRES: as CartPole::Reset(low, high).
  void Reset(float* obs, double low, double high);

  // One step of every sub-environment. actions: num_envs values in {0, 1}
  // (ignored for sub-environments being autoreset). Writes num_envs rows of
  // 4 observations, num_envs rewards and flags. Throws Error naming the
  // first bad index and value, before stepping anything. REQUIRES: Reset()
  // was called.
  void Step(const int64_t* actions, float* obs, double* reward,
            bool* terminated, bool* truncated);
  // Step() with the cosine and sine of each sub-environment's pole angle
  // env(i).state()[2] given, num_envs values each (those of sub-environments
  // being autoreset are not read): e.g. numpy's, where they differ from the
  // C library's. The same result, bit for bit, as Step() when they are
  // CartPole::CosSin's.
  void Step(const int64_t* actions, const double* costheta,
            const double* sintheta, float* obs, double* reward,
            bool* terminated, bool* truncated);

  // True for sub-environments whose next Step() resets them.
  bool autoreset_pending(int64_t i) const { return prev_done_[i] != 0; }
  CartPole& env(int64_t i) { return envs_[i]; }
  bool was_reset() const { return was_reset_; }
  // Restore what Step() needs beyond each env(i) (for pickling): whether
  // env i resets at the next Step(), and whether Reset() was called.
  void set_autoreset_pending(int64_t i, bool pending) {
    prev_done_[i] = pending;
  }
  void set_was_reset(bool was_reset) { was_reset_ = was_reset; }

  // Per-thread share below which a batch is not split.
  static constexpr int64_t kMinEnvsPerThread = 512;
  // Sub-environments per block that a thread claims at a time.
  static constexpr int64_t kClaimEnvs = 128;

 private:
  // costheta, sintheta: Step's given values, or nullptr to compute them.
  void StepRange(int64_t begin, int64_t end, const int64_t* actions,
                 const double* costheta, const double* sintheta, float* obs,
                 double* reward, bool* terminated, bool* truncated);
  // Runs fn(begin, end) over [0, num_envs) in blocks of kClaimEnvs. Each
  // thread (the workers and the calling thread) has a home chunk of
  // contiguous blocks, the same at every step (its envs stay in its cache),
  // and once its own are done claims those no one has started in the
  // others': a worker the scheduler has not run (a busy machine) costs at
  // most the one block it claimed, not its share of every step. Which thread
  // runs a block does not change its results.
  // `timed`: the job's time goes to the pay check (steps; resets, rarer and
  // slower, run in its mode without counting).
  void ParallelFor(const std::function<void(int64_t, int64_t)>& fn, bool timed = false);
  // Runs the blocks of job `generation` that `thread`, and then any other
  // thread, has not claimed; returns how many it ran. Stops at a later job.
  int64_t RunBlocks(int thread, uint64_t generation);
  // One job over the pool (the calling thread claiming blocks too).
  void RunParallel(const std::function<void(int64_t, int64_t)>& fn);
  void WorkerLoop(int thread);
  std::vector<CartPole> envs_;
  std::vector<uint8_t> prev_done_;
  bool was_reset_ = false;

  // Worker pool (empty when the batch is too small to split). A step is
  // tens of microseconds, about what waking a thread blocked on a condition
  // variable costs, so workers spin for a while after each job before they
  // block (sleepers_ counts the blocked ones, which the next job must wake),
  // and the calling thread, once no block is left to claim, spins for the
  // blocks that workers are still running.
  //
  // Each chunk's Claim holds the job's generation (high 32 bits) and the
  // chunk's next unclaimed block (low 32 bits): a claim is a compare-and-
  // swap that fails once the generation has moved on, so a worker that wakes
  // late never runs a block of a job it did not see start. job_ stays valid
  // until every block of its generation is done (done_), and no block is
  // claimed after that.
  struct alignas(64) Claim {
    std::atomic<uint64_t> next{0};
    int64_t end = 0;  // the chunk's end block
  };
  std::vector<std::thread> workers_;
  std::unique_ptr<Claim[]> claims_;  // one per thread, the caller's first
  int threads_ = 1;                  // workers + the calling thread
  int64_t blocks_ = 1;               // blocks of one job
  std::mutex mu_;
  std::condition_variable start_cv_;
  const std::function<void(int64_t, int64_t)>* job_ = nullptr;
  std::atomic<uint64_t> generation_{0};
  std::atomic<int64_t> done_{0};
  std::atomic<int> sleepers_{0};
  std::atomic<bool> stop_{false};

  WorkerPayCheck pay_;
};

}  // namespace qpole

#endif  // QPOLE_ENV_VECTOR_CARTPOLE_H_

#include "env/vector_cartpole.h"

#include <algorithm>
#include <chrono>
#include <string>

#include "core/error.h"

namespace qpole {

VectorCartPole::VectorCartPole(int64_t num_envs, const CartPoleConfig& config,
                               int threads) {
  if (num_envs < 1) {
    throw Error("num_envs = " + std::to_string(num_envs) + ", must be >= 1");
  }
  if (threads < 0) {
    throw Error("threads = " + std::to_string(threads) +
                ", must be >= 0 (0: one per core)");
  }
  Validate(config);
  envs_.assign(static_cast<size_t>(num_envs), CartPole(config));
  prev_done_.assign(static_cast<size_t>(num_envs), 0);
  int t = threads > 0 ? threads
                      : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  t = static_cast<int>(std::min<int64_t>(t, std::max<int64_t>(1, num_envs / kMinEnvsPerThread)));
  blocks_ = (num_envs + kClaimEnvs - 1) / kClaimEnvs;
  threads_ = static_cast<int>(std::min<int64_t>(t, blocks_));
  claims_ = std::make_unique<Claim[]>(static_cast<size_t>(threads_));
  for (int c = 0; c < threads_; ++c) claims_[c].end = blocks_ * (c + 1) / threads_;
  for (int w = 1; w < threads_; ++w) workers_.emplace_back([this, w] { WorkerLoop(w); });
}

namespace {

// How long a worker spins for the next job before it blocks: longer than
// the Python and numpy work between two step() calls, short enough not to
// hold a core once the caller stops stepping.
constexpr auto kWorkerSpin = std::chrono::microseconds(200);

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

}  // namespace

VectorCartPole::~VectorCartPole() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_.store(true);
  }
  start_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
}

int64_t VectorCartPole::RunBlocks(int thread, uint64_t generation) {
  const int64_t n = num_envs();
  const uint64_t tag = (generation & 0xffffffffu) << 32;
  int64_t ran = 0;
  for (int k = 0; k < threads_; ++k) {
    Claim& chunk = claims_[(thread + k) % threads_];
    uint64_t claim = chunk.next.load(std::memory_order_acquire);
    for (;;) {
      if ((claim & ~uint64_t{0xffffffffu}) != tag) return ran;  // a later job
      const int64_t block = static_cast<int64_t>(claim & 0xffffffffu);
      if (block >= chunk.end) break;
      if (!chunk.next.compare_exchange_weak(claim, claim + 1, std::memory_order_acq_rel,
                                            std::memory_order_acquire)) {
        continue;  // another thread claimed it (claim now holds the new value)
      }
      (*job_)(block * kClaimEnvs, std::min(n, (block + 1) * kClaimEnvs));
      ++ran;
      done_.fetch_add(1, std::memory_order_release);
      claim = chunk.next.load(std::memory_order_acquire);
    }
  }
  return ran;
}

void VectorCartPole::WorkerLoop(int thread) {
  uint64_t seen = 0;
  for (;;) {
    // Spin, then block, until a new generation (or the stop) is published.
    const auto spin_end = std::chrono::steady_clock::now() + kWorkerSpin;
    for (int i = 0; generation_.load() == seen && !stop_.load(); ++i) {
      CpuRelax();
      if ((i & 255) == 255 && std::chrono::steady_clock::now() > spin_end) {
        std::unique_lock<std::mutex> lock(mu_);
        sleepers_.fetch_add(1);
        start_cv_.wait(lock, [&] { return stop_.load() || generation_.load() != seen; });
        sleepers_.fetch_sub(1);
      }
    }
    if (stop_.load()) return;
    seen = generation_.load();
    RunBlocks(thread, seen);
  }
}

void VectorCartPole::ParallelFor(const std::function<void(int64_t, int64_t)>& fn, bool timed) {
  const int64_t n = num_envs();
  if (workers_.empty()) {
    fn(0, n);
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  if (pay_.parallel()) {
    RunParallel(fn);
  } else {
    fn(0, n);
  }
  if (timed) {
    pay_.Record(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
}

void VectorCartPole::RunParallel(const std::function<void(int64_t, int64_t)>& fn) {
  job_ = &fn;
  done_.store(0, std::memory_order_relaxed);
  const uint64_t generation = generation_.load() + 1;
  const uint64_t tag = (generation & 0xffffffffu) << 32;
  for (int c = 0; c < threads_; ++c) {
    const int64_t begin = blocks_ * c / threads_;
    claims_[c].next.store(tag | static_cast<uint64_t>(begin), std::memory_order_release);
  }
  generation_.store(generation);  // seq_cst: ordered before the load of sleepers_
  if (sleepers_.load() > 0) {
    // A worker that counted itself a sleeper checks the generation under
    // the lock before it waits, so taking the lock here loses no wake-up.
    { std::lock_guard<std::mutex> lock(mu_); }
    start_cv_.notify_all();
  }
  RunBlocks(0, generation);
  for (int i = 0; done_.load(std::memory_order_acquire) != blocks_; ++i) {
    if (i < 4096) {
      CpuRelax();
    } else {
      std::this_thread::yield();  // a worker was descheduled in its block
    }
  }
  job_ = nullptr;
}

void WorkerPayCheck::Record(double seconds) {
  sum_ += seconds;
  ++count_;
  --left_;
  if (count_ == kWindowJobs) {
    mean_[parallel_ ? 1 : 0] = sum_ / static_cast<double>(count_);
    sum_ = 0.0;
    count_ = 0;
  }
  if (left_ > 0) return;
  if (!probing_) {  // the stretch is over: time the other mode
    probing_ = true;
    parallel_ = !parallel_;
    left_ = kWindowJobs;
    return;
  }
  probing_ = false;
  if (mean_[parallel_ ? 1 : 0] < mean_[parallel_ ? 0 : 1]) {
    stretch_ = kWindowJobs;  // the probed mode wins
  } else {
    parallel_ = !parallel_;
    stretch_ = std::min(2 * stretch_, kMaxStretchJobs);
  }
  left_ = stretch_;
}

// Resets are split as steps are: seeding a generator (SeedSequence) costs
// more than a step, and a short loop of a large batch is mostly its reset.
void VectorCartPole::Reset(std::optional<uint64_t> seed, float* obs) {
  ParallelFor([&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const Observation o = seed ? envs_[i].Reset(*seed + static_cast<uint64_t>(i))
                                 : envs_[i].Reset();
      std::copy(o.begin(), o.end(), obs + 4 * i);
      prev_done_[i] = 0;
    }
  });
  was_reset_ = true;
}

void VectorCartPole::Reset(const std::vector<std::optional<uint64_t>>& seeds, float* obs) {
  QPOLE_CHECK_EQ(static_cast<int64_t>(seeds.size()), num_envs());
  ParallelFor([&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const Observation o = seeds[i] ? envs_[i].Reset(*seeds[i]) : envs_[i].Reset();
      std::copy(o.begin(), o.end(), obs + 4 * i);
      prev_done_[i] = 0;
    }
  });
  was_reset_ = true;
}

void VectorCartPole::Reset(float* obs, double low, double high) {
  ParallelFor([&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const Observation o = envs_[i].Reset(low, high);
      std::copy(o.begin(), o.end(), obs + 4 * i);
      prev_done_[i] = 0;
    }
  });
  was_reset_ = true;
}

void VectorCartPole::StepRange(int64_t begin, int64_t end,
                               const int64_t* actions, const double* costheta,
                               const double* sintheta, float* obs,
                               double* reward, bool* terminated,
                               bool* truncated) {
  // In blocks: first the cosines and sines of the block's pole angles (one
  // independent library call each, unless given), then the steps, whose
  // arithmetic chains are independent from env to env.
  constexpr int64_t kBlock = 64;
  double cos_block[kBlock], sin_block[kBlock];
  for (int64_t block = begin; block < end; block += kBlock) {
    const int64_t block_end = std::min(end, block + kBlock);
    const double* cos_theta = cos_block;
    const double* sin_theta = sin_block;
    if (costheta != nullptr) {
      cos_theta = costheta + block;
      sin_theta = sintheta + block;
    } else {
      for (int64_t i = block; i < block_end; ++i) {
        if (!prev_done_[i]) {
          CartPole::CosSin(envs_[i].state()[2], &cos_block[i - block], &sin_block[i - block]);
        }
      }
    }
    for (int64_t i = block; i < block_end; ++i) {
      CartPole& env = envs_[i];
      if (prev_done_[i]) {
        const Observation o = env.Reset();
        std::copy(o.begin(), o.end(), obs + 4 * i);
        reward[i] = 0.0;
        terminated[i] = false;
        truncated[i] = false;
        prev_done_[i] = 0;
        continue;
      }
      const StepResult r =
          env.Step(static_cast<int>(actions[i]), cos_theta[i - block], sin_theta[i - block]);
      std::copy(r.obs.begin(), r.obs.end(), obs + 4 * i);
      reward[i] = r.reward;
      terminated[i] = r.terminated;
      truncated[i] = r.truncated;
      prev_done_[i] = r.terminated || r.truncated;
    }
  }
}

void VectorCartPole::Step(const int64_t* actions, float* obs, double* reward,
                          bool* terminated, bool* truncated) {
  Step(actions, nullptr, nullptr, obs, reward, terminated, truncated);
}

void VectorCartPole::Step(const int64_t* actions, const double* costheta,
                          const double* sintheta, float* obs, double* reward,
                          bool* terminated, bool* truncated) {
  QPOLE_CHECK((costheta == nullptr) == (sintheta == nullptr));
  if (!was_reset_) throw Error("step() called before reset()");
  const int64_t n = num_envs();
  for (int64_t i = 0; i < n; ++i) {
    if ((actions[i] != 0 && actions[i] != 1) && !prev_done_[i]) {
      throw Error("actions[" + std::to_string(i) + "] = " +
                  std::to_string(actions[i]) + ", must be 0 or 1");
    }
  }
  ParallelFor(
      [&](int64_t begin, int64_t end) {
        StepRange(begin, end, actions, costheta, sintheta, obs, reward,
                  terminated, truncated);
      },
      /*timed=*/true);
}

}  // namespace qpole

#include "env/vector_cartpole.h"

#include <algorithm>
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
  for (int w = 1; w < t; ++w) workers_.emplace_back([this, w] { WorkerLoop(w); });
}

VectorCartPole::~VectorCartPole() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void VectorCartPole::WorkerLoop(int worker) {
  uint64_t seen = 0;
  const int64_t n = num_envs();
  for (;;) {
    const std::function<void(int64_t, int64_t)>* job;
    int chunks;
    {
      std::unique_lock<std::mutex> lock(mu_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      job = job_;
      chunks = static_cast<int>(workers_.size()) + 1;
    }
    const int64_t begin = n * worker / chunks, end = n * (worker + 1) / chunks;
    (*job)(begin, end);
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (--pending_ == 0) done_cv_.notify_one();
    }
  }
}

void VectorCartPole::ParallelFor(const std::function<void(int64_t, int64_t)>& fn) {
  const int64_t n = num_envs();
  if (workers_.empty()) {
    fn(0, n);
    return;
  }
  const int chunks = static_cast<int>(workers_.size()) + 1;
  {
    std::lock_guard<std::mutex> lock(mu_);
    job_ = &fn;
    pending_ = chunks - 1;
    ++generation_;
  }
  start_cv_.notify_all();
  fn(0, n / chunks);
  std::unique_lock<std::mutex> lock(mu_);
  done_cv_.wait(lock, [&] { return pending_ == 0; });
  job_ = nullptr;
}

void VectorCartPole::Reset(std::optional<uint64_t> seed, float* obs) {
  for (int64_t i = 0; i < num_envs(); ++i) {
    const Observation o = seed ? envs_[i].Reset(*seed + static_cast<uint64_t>(i))
                               : envs_[i].Reset();
    std::copy(o.begin(), o.end(), obs + 4 * i);
    prev_done_[i] = 0;
  }
  was_reset_ = true;
}

void VectorCartPole::Reset(const std::vector<std::optional<uint64_t>>& seeds, float* obs) {
  QPOLE_CHECK_EQ(static_cast<int64_t>(seeds.size()), num_envs());
  for (int64_t i = 0; i < num_envs(); ++i) {
    const Observation o = seeds[i] ? envs_[i].Reset(*seeds[i]) : envs_[i].Reset();
    std::copy(o.begin(), o.end(), obs + 4 * i);
    prev_done_[i] = 0;
  }
  was_reset_ = true;
}

void VectorCartPole::Reset(float* obs, double low, double high) {
  for (int64_t i = 0; i < num_envs(); ++i) {
    const Observation o = envs_[i].Reset(low, high);
    std::copy(o.begin(), o.end(), obs + 4 * i);
    prev_done_[i] = 0;
  }
  was_reset_ = true;
}

void VectorCartPole::StepRange(int64_t begin, int64_t end,
                               const int64_t* actions, float* obs,
                               double* reward, bool* terminated,
                               bool* truncated) {
  for (int64_t i = begin; i < end; ++i) {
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
    const StepResult r = env.Step(static_cast<int>(actions[i]));
    std::copy(r.obs.begin(), r.obs.end(), obs + 4 * i);
    reward[i] = r.reward;
    terminated[i] = r.terminated;
    truncated[i] = r.truncated;
    prev_done_[i] = r.terminated || r.truncated;
  }
}

void VectorCartPole::Step(const int64_t* actions, float* obs, double* reward,
                          bool* terminated, bool* truncated) {
  if (!was_reset_) throw Error("step() called before reset()");
  const int64_t n = num_envs();
  for (int64_t i = 0; i < n; ++i) {
    if ((actions[i] != 0 && actions[i] != 1) && !prev_done_[i]) {
      throw Error("actions[" + std::to_string(i) + "] = " +
                  std::to_string(actions[i]) + ", must be 0 or 1");
    }
  }
  ParallelFor([&](int64_t begin, int64_t end) {
    StepRange(begin, end, actions, obs, reward, terminated, truncated);
  });
}

}  // namespace qpole

#pragma once
// N environments stepped together by worker threads (make_vec). Environment i is always stepped
// by worker i % threads, so its renderer's OSMesa context stays in one thread. Autoreset follows
// gymnasium 1.x's default "next-step" mode: the step after an episode ends resets that
// environment (its action is ignored) and returns the new first observation with reward 0 and
// terminated = truncated = false.
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "env_core.h"

namespace rb::py {

class VecCore {
 public:
  // threads 0: min(num_envs, hardware threads).
  VecCore(const EnvOptions& options, int num_envs, int threads);
  ~VecCore();
  VecCore(const VecCore&) = delete;
  VecCore& operator=(const VecCore&) = delete;

  int size() const { return static_cast<int>(envs_.size()); }
  int threads() const { return threads_; }
  // Environment i is seeded with seed + i (as gymnasium's vector envs do); no seed: each stream
  // continues. `starts` (m, one per environment, or empty) replace the sampled starts. `out` gets
  // one outcome per environment.
  void Reset(std::optional<std::uint64_t> seed, const std::vector<Eigen::Vector3d>& starts,
             std::vector<StepOutcome>* out);
  // `branches`: num_envs x 3 indices, row-major. `autoreset` (out) marks the environments that
  // were reset by this call instead of stepped.
  void Step(const std::vector<int>& branches, std::vector<StepOutcome>* out, std::vector<char>* autoreset);
  EnvCore& env(int i) { return *envs_[i]; }

 private:
  // Runs job(i) for every environment on its worker; rethrows the first exception.
  void RunAll(const std::function<void(int)>& job);
  void Worker(int w);

  std::vector<std::unique_ptr<EnvCore>> envs_;
  std::vector<char> needs_reset_;
  int threads_ = 1;  // set before any worker starts (workers read it)
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  const std::function<void(int)>* job_ = nullptr;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::vector<std::exception_ptr> errors_;  // per environment, of the current job
};

}  // namespace rb::py

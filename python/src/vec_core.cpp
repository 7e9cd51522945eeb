#include "vec_core.h"

#include "retractbench/common/error.h"

namespace rb::py {

VecCore::VecCore(const EnvOptions& options, int num_envs, int threads) {
  if (num_envs < 1 || num_envs > 4096) {
    throw Error("num_envs: expected 1..4096, got " + std::to_string(num_envs));
  }
  if (threads < 0 || threads > 256) throw Error("num_threads: expected 0 (auto) or 1..256, got " + std::to_string(threads));
  if (threads == 0) {
    threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  }
  threads_ = std::min(threads, num_envs);
  // Built here, one after another: each backend settles once (~0.2 s).
  for (int i = 0; i < num_envs; ++i) envs_.push_back(std::make_unique<EnvCore>(options));
  needs_reset_.assign(num_envs, 1);
  errors_.resize(num_envs);
  workers_.reserve(threads_);
  for (int w = 0; w < threads_; ++w) workers_.emplace_back([this, w] { Worker(w); });
}

VecCore::~VecCore() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void VecCore::Worker(int w) {
  std::uint64_t seen = 0;
  const int n = size(), stride = threads();
  for (;;) {
    const std::function<void(int)>* job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) break;
      seen = generation_;
      job = job_;
    }
    for (int i = w; i < n; i += stride) {
      try {
        (*job)(i);
      } catch (...) {
        errors_[i] = std::current_exception();
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_cv_.notify_one();
    }
  }
  // Each renderer's context was made current in this thread; release it here.
  for (int i = w; i < n; i += stride) envs_[i].reset();
}

void VecCore::RunAll(const std::function<void(int)>& job) {
  std::fill(errors_.begin(), errors_.end(), nullptr);
  {
    std::unique_lock<std::mutex> lock(mutex_);
    job_ = &job;
    pending_ = threads();
    ++generation_;
  }
  start_cv_.notify_all();
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [&] { return pending_ == 0; });
    job_ = nullptr;
  }
  for (const std::exception_ptr& e : errors_) {
    if (e) std::rethrow_exception(e);
  }
}

void VecCore::Reset(std::optional<std::uint64_t> seed, const std::vector<Eigen::Vector3d>& starts,
                    std::vector<StepOutcome>* out) {
  if (!starts.empty() && starts.size() != envs_.size()) {
    throw Error("options['start_mm']: expected one start per environment (" + std::to_string(size()) + ")");
  }
  out->assign(size(), {});
  RunAll([&](int i) {
    (*out)[i] = envs_[i]->Reset(seed ? std::optional<std::uint64_t>(*seed + i) : std::nullopt,
                                starts.empty() ? std::nullopt : std::optional<Eigen::Vector3d>(starts[i]));
    needs_reset_[i] = 0;
  });
}

void VecCore::Step(const std::vector<int>& branches, std::vector<StepOutcome>* out,
                   std::vector<char>* autoreset) {
  if (branches.size() != 3 * envs_.size()) {
    throw Error("actions: expected shape (" + std::to_string(size()) + ", 3), got " +
                std::to_string(branches.size()) + " values");
  }
  // Validate every action before any environment moves, so a bad one leaves all unchanged.
  for (size_t k = 0; k < branches.size(); ++k) {
    if (branches[k] < 0 || branches[k] > 2) {
      throw Error("actions[" + std::to_string(k / 3) + "][" + std::to_string(k % 3) +
                  "]: expected 0, 1 or 2 (no motion, -1, +1), got " + std::to_string(branches[k]));
    }
  }
  out->assign(size(), {});
  autoreset->assign(size(), 0);
  RunAll([&](int i) {
    if (needs_reset_[i]) {
      (*out)[i] = envs_[i]->Reset(std::nullopt, std::nullopt);
      (*autoreset)[i] = 1;
      needs_reset_[i] = 0;
      return;
    }
    (*out)[i] = envs_[i]->Step({branches[3 * i], branches[3 * i + 1], branches[3 * i + 2]});
    needs_reset_[i] = (*out)[i].terminated || (*out)[i].truncated;
  });
}

}  // namespace rb::py

#pragma once
// One writer per run folder: a second `run`, `train` or `job` on the same folder would
// interleave checkpoints and logs. The lock is a file DIR/.lock holding "pid host start" made
// with O_EXCL; a lock whose process is gone (same host, pid not alive) is stale -- left by a
// killed run -- and is taken over. Released (the file removed) when the object is destroyed.
#include <filesystem>
#include <string>

namespace rb {

class DirLock {
 public:
  // Creates `dir` if needed and takes its lock, or throws rb::Error naming the folder and the
  // process (pid, host, start time) that holds it.
  explicit DirLock(const std::filesystem::path& dir);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

  const std::filesystem::path& file() const { return file_; }
  bool took_over_stale() const { return took_over_stale_; }

 private:
  std::filesystem::path file_;
  std::string content_;  // what we wrote: removed on release only if still ours
  bool took_over_stale_ = false;
};

}  // namespace rb

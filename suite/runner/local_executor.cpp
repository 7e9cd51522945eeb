#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <iostream>
#include <thread>

#include "retractbench/common/error.h"
#include "retractbench/runner/executor.h"
#include "retractbench/runner/job.h"
#include "retractbench/common/validate.h"

extern char** environ;

namespace rb {

bool ExecutorOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "jobs", jobs, 0, 1024) &&
         valid::That(why, progress_interval_s > 0 && progress_interval_s <= 86400, "progress_interval_s",
                     "seconds in (0, 86400], got " + valid::Shown(progress_interval_s)) &&
         valid::That(why, executable.empty() || std::filesystem::is_regular_file(executable), "executable",
                     "empty (this binary) or an existing file, got " + executable.string());
}
namespace {

// A `retractbench job` child process; its output goes to the job's job.log.
struct Worker {
  pid_t pid = -1;
  SuiteJob job;
  long long start_step = 0;
  std::chrono::steady_clock::time_point started;
};

pid_t Spawn(const std::filesystem::path& exe, const std::vector<std::string>& args,
            const std::filesystem::path& log) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error("cannot start " + exe.string() + ": " + std::strerror(rc));
  return pid;
}

}  // namespace

void RunLocal(const SuiteConfig& suite, const std::filesystem::path& runs_dir,
              const ExecutorOptions& options) {
  CheckValid(suite, suite.source.string());
  CheckValid(options, "run");
  const std::filesystem::path exe =
      options.executable.empty() ? std::filesystem::read_symlink("/proc/self/exe") : options.executable;
  const int workers = options.jobs > 0 ? options.jobs
                                       : std::max(1u, std::thread::hardware_concurrency());
  std::vector<SuiteJob> pending;
  for (const SuiteJob& j : suite.Jobs()) {
    if (!JobDone(runs_dir, j)) pending.push_back(j);
  }
  const size_t total = suite.Jobs().size();
  std::cerr << "run: " << total - pending.size() << "/" << total << " jobs already done, "
            << pending.size() << " to run on " << workers << " workers\n";
  std::vector<Worker> running;
  std::vector<std::string> failed;
  size_t next = 0, finished = total - pending.size();
  auto last_report = std::chrono::steady_clock::now();
  while (next < pending.size() || !running.empty()) {
    while (next < pending.size() && static_cast<int>(running.size()) < workers) {
      const SuiteJob& job = pending[next++];
      const auto dir = JobDir(runs_dir, job);
      std::filesystem::create_directories(dir);
      Worker w;
      w.job = job;
      w.start_step = ReadProgress(runs_dir, job).step;
      w.started = std::chrono::steady_clock::now();
      w.pid = Spawn(exe, {"job", "--suite", suite.source.string(), "--job", job.name(),
                          "--runs", runs_dir.string()},
                    dir / "job.log");
      running.push_back(w);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      if (waitpid(it->pid, &status, WNOHANG) == it->pid) {
        ++finished;
        const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && JobDone(runs_dir, it->job);
        if (!ok) failed.push_back(it->job.name() + " (see " + (JobDir(runs_dir, it->job) / "job.log").string() + ")");
        std::cerr << "run: " << it->job.name() << (ok ? " finished" : " FAILED") << " [" << finished
                  << "/" << total << "]\n";
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_report).count() >= options.progress_interval_s &&
        !running.empty()) {
      last_report = now;
      std::cerr << "run: " << finished << "/" << total << " done\n";
      for (Worker& w : running) {
        const JobProgress p = ReadProgress(runs_dir, w.job);
        // Resuming, the job cuts its episodes back to the checkpoint: the rate counts from there.
        w.start_step = std::min(w.start_step, p.step);
        std::cerr << ProgressLine(suite, w.job, p, w.start_step,
                                  std::chrono::duration<double>(now - w.started).count())
                  << "\n";
      }
    }
  }
  if (!failed.empty()) {
    std::string list;
    for (const auto& f : failed) list += "\n  " + f;
    throw Error("run: " + std::to_string(failed.size()) + " job(s) failed:" + list);
  }
}

}  // namespace rb

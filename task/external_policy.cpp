#include "retractbench/task/external_policy.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <thread>

#include "retractbench/common/error.h"
#include "retractbench/task/retraction_environment.h"

extern char** environ;

namespace rb {
namespace {

constexpr size_t kMaxLine = 1 << 20;  // a reply is ~20 bytes; more than 1 MiB is garbage

// What the user sees of a bad reply: printable, and short.
std::string Excerpt(const std::string& s) {
  std::string out;
  for (char c : s.substr(0, 120)) out += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 120) out += "...";
  return "\"" + out + "\"";
}

std::string ExitDescription(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "stopped";
}

}  // namespace

TaskAction ActionFromBranchIndices(const std::vector<double>& indices, const std::string& where) {
  if (indices.size() != 3) {
    throw Error(where + ": expected 3 branch indices (x, y, z), got " + std::to_string(indices.size()));
  }
  TaskAction a;
  for (int i = 0; i < 3; ++i) {
    const double v = indices[i];
    if (!(v == 0 || v == 1 || v == 2)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      throw Error(where + ": branch " + std::to_string(i) + ": expected 0, 1 or 2 (no motion, -1, +1), got " + buf);
    }
    a[i] = BetaOfBranchIndex(static_cast<int>(v));
  }
  return a;
}

bool ProcessPolicyOptions::IsValid(std::string* why) const {
  if (command.find_first_not_of(" \t") == std::string::npos) {
    *why = "--policy-cmd: expected a command, got an empty string";
    return false;
  }
  if (!(reply_timeout_s > 0 && reply_timeout_s <= 86400)) {
    *why = "--policy-timeout: expected seconds in (0, 86400]";
    return false;
  }
  return true;
}

ProcessPolicy::ProcessPolicy(const ProcessPolicyOptions& options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error(why);
  // A write to a policy that has exited must fail with EPIPE, not kill us.
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, &old_sigpipe_);

  int in_pipe[2], out_pipe[2];
  if (pipe2(in_pipe, O_CLOEXEC) != 0) throw Error(std::string("policy command: pipe: ") + std::strerror(errno));
  if (pipe2(out_pipe, O_CLOEXEC) != 0) {
    close(in_pipe[0]), close(in_pipe[1]);
    throw Error(std::string("policy command: pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_pipe[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Its own process group, so a timeout kills the shell and everything it started.
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  const char* argv[] = {"sh", "-c", options_.command.c_str(), nullptr};
  const int rc = posix_spawn(&pid_, "/bin/sh", &actions, &attr, const_cast<char**>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  close(in_pipe[0]);
  close(out_pipe[1]);
  to_child_ = in_pipe[1];
  from_child_ = out_pipe[0];
  if (rc != 0) {
    pid_ = -1;
    close(to_child_), close(from_child_);
    sigaction(SIGPIPE, &old_sigpipe_, nullptr);
    throw Error("policy command \"" + options_.command + "\": cannot start /bin/sh: " + std::strerror(rc));
  }
  nlohmann::json hello = {{"type", "hello"},
                          {"protocol", 1},
                          {"observation_size", 12},
                          {"branches", {3, 3, 3}},
                          {"backend", options_.backend}};
  Send(hello.dump());
}

ProcessPolicy::~ProcessPolicy() {
  if (pid_ > 0) {
    if (to_child_ >= 0) close(to_child_), to_child_ = -1;
    // Give a well-behaved policy a moment to exit on EOF, then stop it.
    for (int i = 0; i < 100 && pid_ > 0; ++i) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) pid_ = -1;
      else std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    Kill();
  }
  if (to_child_ >= 0) close(to_child_);
  if (from_child_ >= 0) close(from_child_);
  sigaction(SIGPIPE, &old_sigpipe_, nullptr);
}

void ProcessPolicy::Kill() {
  if (pid_ <= 0) return;
  kill(-pid_, SIGKILL);
  kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

std::string ProcessPolicy::ExitedOr(const std::string& otherwise) {
  // It usually has exited already; wait a little for its status, never indefinitely.
  for (int i = 0; i < 200 && pid_ > 0; ++i) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return ExitDescription(status);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return otherwise;
}

void ProcessPolicy::Fail(const std::string& message) {
  Kill();
  throw Error("policy command \"" + options_.command + "\": " + message);
}

void ProcessPolicy::Send(const std::string& line) {
  const std::string data = line + "\n";
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = write(to_child_, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string where = "episode " + std::to_string(episode_) + ", step " + std::to_string(step_);
      if (errno == EPIPE) Fail(where + ": the policy process " + ExitedOr("closed its stdin"));
      Fail(where + ": writing to the policy process: " + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
}

std::string ProcessPolicy::ReceiveLine(const std::string& context) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(options_.reply_timeout_s);
  for (;;) {
    const size_t eol = buffer_.find('\n');
    if (eol != std::string::npos) {
      std::string line = buffer_.substr(0, eol);
      buffer_.erase(0, eol + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return line;
    }
    if (buffer_.size() > kMaxLine) Fail(context + ": a reply line longer than 1 MiB");
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", options_.reply_timeout_s);
      Fail(context + ": no reply within " + buf + " s (--policy-timeout)");
    }
    pollfd p{from_child_, POLLIN, 0};
    const int r = poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1 << 30)));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) Fail(std::string("poll: ") + std::strerror(errno));
    if (r == 0) continue;
    char chunk[4096];
    const ssize_t n = read(from_child_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // End of its stdout: it exited (or closed it). Report how.
      Fail(context + ": the policy process " + ExitedOr("closed its stdout") + " before answering" +
           (buffer_.empty() ? "" : " (after the partial line " + Excerpt(buffer_) + ")"));
    }
    buffer_.append(chunk, static_cast<size_t>(n));
  }
}

void ProcessPolicy::Reset(const RetractionTask&, std::uint64_t) {
  ++episode_;
  step_ = 0;
}

TaskAction ProcessPolicy::Act(const RetractionTask& task) {
  const TaskState s = task.State();
  const nlohmann::json msg = {{"type", "act"},
                              {"episode", episode_},
                              {"step", step_},
                              {"observation", std::vector<double>(s.begin(), s.end())}};
  Send(msg.dump());
  const std::string where = "episode " + std::to_string(episode_) + ", step " + std::to_string(step_);
  const std::string line = ReceiveLine(where);
  const nlohmann::json reply = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  const std::string expected = "expected one line {\"action\": [i, j, k]} with i, j, k in {0, 1, 2}, got ";
  if (reply.is_discarded() || !reply.is_object() || !reply.contains("action") ||
      !reply["action"].is_array()) {
    Fail(where + ": " + expected + Excerpt(line));
  }
  std::vector<double> indices;
  for (const auto& v : reply["action"]) {
    if (!v.is_number()) Fail(where + ": " + expected + Excerpt(line));
    indices.push_back(v.get<double>());
  }
  ++step_;
  try {
    return ActionFromBranchIndices(indices, where + ": action");
  } catch (const Error& e) {
    Fail(std::string(e.what()) + " (line " + Excerpt(line) + ")");
  }
}

void ProcessPolicy::Finish() {
  if (to_child_ >= 0) close(to_child_), to_child_ = -1;
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration<double>(options_.reply_timeout_s);
  while (pid_ > 0) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
        Fail("the policy process " + ExitDescription(status) + " after the evaluation");
      }
      return;
    }
    if (Clock::now() > deadline) Fail("the policy process did not exit after its stdin was closed");
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

TaskAction CallbackPolicy::Act(const RetractionTask& task) {
  const std::vector<double> a = f_(task.State());
  const std::string where = "policy: episode " + std::to_string(episode_) + ", step " + std::to_string(step_);
  ++step_;
  return ActionFromBranchIndices(a, where + ": action");
}

}  // namespace rb

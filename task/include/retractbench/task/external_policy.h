#pragma once
// Policies from outside the suite, in any language: a child process speaking JSON lines over its
// stdin and stdout (docs/python.md, "The JSON-lines protocol"), or a callback (the Python
// module's evaluate()). Both see the task's 12 observations and answer with three branch indices
// in {0, 1, 2} (0 -> no motion, 1 -> -1, 2 -> +1, as the trained networks' branches).
#include <sys/types.h>

#include <csignal>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "retractbench/task/policies.h"

namespace rb {

// Three branch indices as read from a policy, checked: exactly 3 integers, each 0, 1 or 2.
// Throws rb::Error starting with `where` otherwise.
TaskAction ActionFromBranchIndices(const std::vector<double>& indices, const std::string& where);

struct ProcessPolicyOptions {
  std::string command;       // run as /bin/sh -c COMMAND; required
  double reply_timeout_s = 30;  // s a reply may take (the first one includes the start-up)
  std::string backend;       // sent in the hello message; informative
  bool IsValid(std::string* why) const;
};

// Protocol version 1. The policy process gets one JSON object per line on stdin:
//   {"type": "hello", "protocol": 1, "observation_size": 12, "branches": [3, 3, 3], "backend": B}
//   {"type": "act", "episode": E, "step": T, "observation": [12 numbers]}   (step 0: a new episode)
// and answers every "act" line with one line {"action": [i, j, k]} (i, j, k in {0, 1, 2}). Its
// stdin is closed when the evaluation ends; it should then exit. A reply that is not such a line,
// no reply within the timeout, or the process exiting early throws rb::Error naming the episode,
// step and what was received; the process is then killed. Its stderr is passed through.
class ProcessPolicy final : public TaskPolicy {
 public:
  explicit ProcessPolicy(const ProcessPolicyOptions& options);
  ~ProcessPolicy() override;  // closes stdin, waits briefly, kills if still running
  ProcessPolicy(const ProcessPolicy&) = delete;
  ProcessPolicy& operator=(const ProcessPolicy&) = delete;

  std::string name() const override { return "external"; }
  void Reset(const RetractionTask& task, std::uint64_t seed) override;
  TaskAction Act(const RetractionTask& task) override;
  // Closes the policy's stdin and waits for it to exit (up to the timeout); throws rb::Error if it
  // exits with a non-zero status. Called at the end of a successful evaluation.
  void Finish();

 private:
  void Send(const std::string& line);
  std::string ReceiveLine(const std::string& context);
  [[noreturn]] void Fail(const std::string& message);
  // How the process ended if it exits within a second (and reaps it), else `otherwise`.
  std::string ExitedOr(const std::string& otherwise);
  void Kill();

  ProcessPolicyOptions options_;
  pid_t pid_ = -1;
  int to_child_ = -1, from_child_ = -1;
  std::string buffer_;  // bytes read past the last line
  struct sigaction old_sigpipe_ {};
  int episode_ = -1, step_ = 0;
};

// A policy given as a function of the observation, e.g. a Python callable. It returns branch
// indices, checked by ActionFromBranchIndices.
class CallbackPolicy final : public TaskPolicy {
 public:
  using Function = std::function<std::vector<double>(const TaskState& observation)>;
  explicit CallbackPolicy(Function f) : f_(std::move(f)) {}
  std::string name() const override { return "external"; }
  void Reset(const RetractionTask&, std::uint64_t) override { ++episode_, step_ = 0; }
  TaskAction Act(const RetractionTask& task) override;

 private:
  Function f_;
  int episode_ = -1, step_ = 0;
};

}  // namespace rb

#pragma once
// Executors run a suite's jobs. Both run the same `retractbench job` for each job and produce
// the same run folders; finished jobs (done.json) are skipped, killed ones resume.
//   local: a pool of `jobs` worker processes on this machine (default one per core), with live
//          progress on stderr: per job steps, steps/s, ETA and mean return of the last 20
//          episodes; overall done/total.
//   slurm: one sbatch array task per job plus a dependent report job; waits for them and shows
//          the same progress from the run folders.
#include <filesystem>
#include <cmath>
#include <functional>
#include <string>

#include "retractbench/suite/suite_config.h"

namespace rb {

struct ExecutorOptions {
  int jobs = 0;                      // local workers; 0 = one per core
  double progress_interval_s = 5.0;  // seconds between progress lines
  std::filesystem::path executable;  // the retractbench binary (default /proc/self/exe)
  std::string slurm_partition;       // empty: the cluster's default

  bool IsValid(std::string* why) const;
};

// Runs every unfinished job; throws rb::Error naming the failed jobs and their logs.
void RunLocal(const SuiteConfig& suite, const std::filesystem::path& runs_dir,
              const ExecutorOptions& options);
// Submits, waits, and throws rb::Error if a job or the report failed. `report_command` is the
// argument list of the dependent report job (after the executable).
void RunSlurm(const SuiteConfig& suite, const std::filesystem::path& runs_dir,
              const ExecutorOptions& options, const std::vector<std::string>& report_command);

// What a job's run folder says of its progress.
struct JobProgress {
  bool done = false;
  long long step = 0;        // env steps of its last finished episode
  double mean_return = NAN;  // of its last 20 episodes
};
JobProgress ReadProgress(const std::filesystem::path& runs_dir, const SuiteJob& job);
// One line: steps, steps/s since (elapsed_s ago, at start_step), ETA, mean return.
std::string ProgressLine(const SuiteConfig& suite, const SuiteJob& job, const JobProgress& p,
                         long long start_step, double elapsed_s);

// Expected wall time of the suite from measured throughput (env steps/s of one job), in s.
double ExpectedSeconds(const SuiteConfig& suite, double steps_per_s, int workers);

}  // namespace rb

#pragma once
// One suite job: train one (backend, algorithm, seed) in its own run folder, then evaluate the
// policy over the start grid on its backend and (by default) every other backend.
//
// Run folder RUNS_DIR/<backend>-<algo>-seed<N>/:
//   manifest.json               what ran, on which code, libraries and machine; start/end times
//   config.yaml, episodes.csv, updates.csv, checkpoints/   written by algorithms' Train()
//   evaluation-<backend>.json   the grid evaluation on each backend
//   done.json                   written last: the job is finished and is skipped on rerun
// Every file is written atomically; a killed job restarts from its last checkpoint (training)
// or from its first missing evaluation file, and ends with the same files as an uninterrupted
// run.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "retractbench/suite/suite_config.h"
#include "retractbench/task/retraction_environment.h"

namespace rb {

struct JobOutcome {
  bool skipped = false;       // already done
  double final_mean_return = 0;
  double seconds = 0;
};

// What a job trains on: its options (seeded), its scene, its environment (the variant's network
// layout and grasped starts applied) and its demonstrations (when the options use them). RunJob
// trains exactly this; tests train it for a few episodes against committed run folders.
struct JobTraining {
  TrainOptions options;
  Scene scene;
  std::unique_ptr<RetractionEnvironment> env;
  std::optional<Demonstrations> demos;
};
JobTraining MakeJobTraining(const SuiteConfig& suite, const SuiteJob& job);

std::filesystem::path JobDir(const std::filesystem::path& runs_dir, const SuiteJob& job);
bool JobDone(const std::filesystem::path& runs_dir, const SuiteJob& job);
JobOutcome RunJob(const SuiteConfig& suite, const SuiteJob& job,
                  const std::filesystem::path& runs_dir);

}  // namespace rb

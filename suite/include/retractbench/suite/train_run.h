#pragma once
// One training in a run folder with its manifest, as `retractbench train` and every suite job do
// it: manifest.json before the first step, Train(), then the manifest stamped with the end of
// training. The caller holds the folder's DirLock and builds the environment and demonstrations.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "retractbench/algorithms/demonstrations.h"
#include "retractbench/algorithms/environment.h"
#include "retractbench/algorithms/options.h"
#include "retractbench/algorithms/train.h"

namespace rb {

// Whether a training with `options` reads demonstrations (GAIL's discriminator, or BC).
bool UsesDemonstrations(const TrainOptions& options);

struct TrainRunOptions {
  std::filesystem::path run_dir;  // required; a folder holding a checkpoint is resumed
  // The manifest written to run_dir/manifest.json before training: MakeManifest() plus the
  // caller's keys. Called only when a manifest is to be written; required.
  std::function<nlohmann::json()> manifest;
  // false (default): the manifest is written anew (a resumed `train` records its new start);
  // true: a manifest.json already in run_dir is kept (a resumed suite job keeps its first start).
  bool keep_existing_manifest = false;
  // Stamped with UtcNow() after training, unless the manifest has it already: "end_time" for
  // `train`; "train_end_time" for a suite job, whose "end_time" follows its evaluations.
  std::string end_time_key = "end_time";
  bool record_finished = true;  // also record TrainResult::finished as "finished"
};

struct TrainedRun {
  TrainResult result;
  nlohmann::json manifest;  // as last written
};

// Trains `env` with `options` (and `demos`, if the options use them) in options.run_dir.
TrainedRun TrainRun(const TrainOptions& options, Environment& env, const Demonstrations* demos,
                    const TrainRunOptions& run);

}  // namespace rb

#pragma once
// A benchmark suite: which backends, algorithms (with ML-Agents hyperparameters), seeds and
// steps to train, on which demonstrations, evaluated how. Read from YAML (data/suites/*.yaml;
// docs/suite.md); every key is checked and unknown keys are refused with file, line and key.
// Each (backend, algorithm or variant, seed) is one job with its own run folder.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "retractbench/algorithms/options.h"
#include "retractbench/backends/scene.h"
#include "retractbench/task/network_io.h"

namespace rb {

// A variant's task options (`task:` of a variant); unset keeps the scene's.
struct SuiteTaskOptions {
  std::optional<double> observation_scale;  // observation_units: m | cm | mm (1, 100, 1000 per m)
  std::optional<double> step;               // step_mm: tip motion per action unit [m]
  std::optional<double> slip_strain;        // slip_strain: the grasp slips above this strain
  std::optional<double> success_distance;   // success_mm: success radius around p_T [m], 0.1-50 mm
  // observation_split: true feeds the network [s (1 - g), s g] (24 values; network_io.h).
  std::optional<bool> observation_split;
  // action_branches: axes (three branches of 3, the default) | joint (one branch of 27).
  std::optional<bool> joint_actions;
  // grasped_start_share: the share (0, 1] of training episodes that start grasped on the
  // demonstrations' retraction paths (a diagnostic; needs the suite's or the variant's demos).
  std::optional<double> grasped_start_share;
  bool empty() const {
    return !observation_scale && !step && !slip_strain && !success_distance && !observation_split &&
           !joint_actions && !grasped_start_share;
  }
  // The network's layout these options give (the shipped one when unset).
  NetworkIo network_io() const { return {observation_split.value_or(false), joint_actions.value_or(false)}; }
  // The scene's task constants these options set (observation_scale, step, slip_strain,
  // success_distance); the network's input and action layout are the environment's.
  void ApplyTo(Scene* scene) const;

  bool IsValid(std::string* why) const;
};

// A baseline algorithm (`algorithms:`) or a variant of one (`variants:`). Jobs, run folders and
// report rows are named by `name`.
struct SuiteAlgorithm {
  std::string name;                        // "ppo" | "gail" | a variant's name
  std::string algorithm;                   // "ppo" | "gail": the baseline it is (a variant) of
  std::filesystem::path hyperparameters;   // the preset file the options came from
  TrainOptions options;                    // preset + overrides (+ a variant's) + steps
  std::filesystem::path demos_path;        // the suite's demonstrations, or the variant's own
  // Whether the job reads demos_path: GAIL's or BC's expert data, or grasped starts.
  bool uses_demos() const;
  SuiteTaskOptions task;                   // a variant's task options
  std::string changes;                     // a variant's changes in one line; empty for a baseline
  bool is_variant() const { return name != algorithm; }
};

// Which policy of a training the suite evaluates on the grid: the last (the paper's "final
// policy"), or in addition the checkpoint (one per checkpoint_every steps, or the final) that
// scores best on the validation starts.
enum class CheckpointSelect { kFinal, kBestValidation };

struct SuiteEvaluation {
  int nx = 7, ny = 7;         // start grid over the scene's evaluation area
  bool all_backends = true;   // evaluate on every backend (the transfer matrix), else training only
  // Evaluate on these backends (a list in the file), beside the training one: a suite may train
  // on the fast backend alone and still fill the transfer matrix on the engines. Empty: as
  // all_backends says. Registered names, each once.
  std::vector<std::string> backends;
  // The backends a policy trained on `training` is evaluated on: the suite's (all), the training
  // one (training), or the training one and then the listed ones.
  std::vector<std::string> On(const std::string& training, const std::vector<std::string>& suite_backends) const;
  bool greedy = false;        // ML-Agents samples at inference; greedy is an option
  int repetitions = 1;        // episodes per start (different sampling seeds)
  // Also evaluate every policy on the scene's validation_grid, on its training backend
  // (validation-<backend>.json), to choose variants without the evaluation grid.
  bool validation = false;
  // select: final | best-validation. best-validation needs validation: every job keeps a
  // checkpoint per `checkpoint_every` env steps (TrainOptions::keep_checkpoint_every), evaluates
  // each on the validation starts, and evaluates the best one on the grid beside the final one
  // (docs/suite.md "Checkpoint selection").
  CheckpointSelect select = CheckpointSelect::kFinal;
  std::int64_t checkpoint_every = 250000;  // [env steps], [1000, 1e12]; with best-validation

  bool IsValid(std::string* why) const;
};

struct SuiteJob {
  std::string backend, algo;  // algo: a SuiteAlgorithm's name (a baseline or a variant)
  std::uint64_t seed = 0;
  std::string name() const { return backend + "-" + algo + "-seed" + std::to_string(seed); }
};

struct SuiteConfig {
  std::string name;
  std::filesystem::path source;            // the suite file
  std::filesystem::path scene_path;
  std::filesystem::path demos_path;        // for GAIL (and BC)
  std::vector<std::string> backends;
  std::vector<SuiteAlgorithm> algorithms;  // the baselines, then the variants, in file order
  std::vector<std::uint64_t> seeds;
  long long steps = 0;                     // environment steps per training (max_steps)
  int episode_steps = 0;                   // overrides the scene's max_steps if > 0
  SuiteEvaluation evaluation;

  // Backend-major, then algorithm, then seed: a stable order for job indices (Slurm arrays).
  std::vector<SuiteJob> Jobs() const;
  const SuiteAlgorithm& Algorithm(const std::string& name) const;
  // The scene with the suite's episode length and evaluation grid applied.
  Scene LoadSuiteScene() const;
  // ... and the task options of `algo` (a baseline's scene is LoadSuiteScene()'s).
  Scene LoadSuiteScene(const SuiteAlgorithm& algo) const;

  // The ranges of docs/formats.md "Suite files" and each algorithm's options, fields named as
  // in the file (algorithms.NAME.batch_size); RunJob and the executors check it.
  bool IsValid(std::string* why) const;
};

// Reads a suite file; relative paths inside it are relative to the data directory.
SuiteConfig LoadSuite(const std::filesystem::path& path);
// "quick" | "paper" | "screen" -> data/suites/<name>.yaml; any other value is a file path.
std::filesystem::path SuitePath(const std::string& preset_or_file);

}  // namespace rb

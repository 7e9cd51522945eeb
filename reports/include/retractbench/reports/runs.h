#pragma once
// Reading the run folders the suite writes (docs/suite.md "Jobs and run folders"): one folder per
// training job with manifest.json, config.yaml, episodes.csv, updates.csv and one
// evaluation-<backend>.json per evaluation backend. Every reader checks what it uses and throws
// rb::Error naming the file and the line or key.
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rb {

struct Scene;

// What the report needs of the scene: the fat outline and the evaluation grid (millimetres).
struct SceneOutline {
  std::array<double, 2> fat_x_mm{-25, 45}, fat_y_mm{-30, 30};
  std::string attachment = "x_min";  // the pinned edge: x_min | x_max | y_min | y_max
  std::array<double, 2> grid_x_mm{-25, 45}, grid_y_mm{-30, 30};
  int nx = 7, ny = 7;
  std::int64_t max_episode_steps = 2500;  // the task's truncation (task: max_steps)
  // The shapes the policy-field figures outline, and p_T.
  std::array<double, 3> kidney_centre_mm{0, 0, 0}, kidney_semi_axes_mm{55, 30, 25};
  std::array<double, 3> tumour_centre_mm{15, 0, 26}, target_mm{-20, 0, 65};
  double tumour_radius_mm = 7;

  // The scene's validation_grid, if it has one (validation-<backend>.json follow it).
  bool has_validation_grid = false;
  std::array<double, 2> validation_x_mm{}, validation_y_mm{};
  int validation_nx = 0, validation_ny = 0;

  // Start position of grid cell (ix, iy), the order of per_start: index iy * nx + ix.
  std::array<double, 2> GridPoint(int ix, int iy) const;
  // This outline with the validation grid as its grid (for reading validation files).
  SceneOutline ValidationOutline() const;
};
// The outline of a scene read by LoadScene (backends/scene.h: the whole file is validated).
SceneOutline OutlineOf(const Scene& scene);
SceneOutline LoadSceneOutline(const std::filesystem::path& scene_file);

struct EpisodeRecord {
  std::int64_t step = 0;    // environment steps at the episode's end
  std::int64_t length = 0;  // steps of the episode
  double extrinsic = 0;     // the extrinsic reward sum times its strength, as logged
};

// One PPO update of updates.csv: its step and, for GAIL, the discriminator's accuracy on the
// update's policy and expert samples (absent for PPO, whose cells are empty).
struct UpdateRecord {
  std::int64_t step = 0;
  std::optional<double> d_accuracy_policy, d_accuracy_expert;
};

struct StartRecord {
  std::array<double, 3> start_mm{};
  bool success = false;
  std::optional<double> exposure;  // TE; absent when the episode did not succeed
  bool tear = false;
  std::int64_t steps = 0;
  // Horizontal distance from the first grasp to the tumour centre; absent if it never grasped.
  std::optional<double> grasp_to_tumour_mm;
  // TE as the ATE counts it: unsuccessful episodes (or a missing TE) count 0.
  double CountedExposure() const { return success && exposure ? *exposure : 0.0; }
};

struct EvaluationRecord {
  std::string backend;
  std::vector<StartRecord> per_start;  // grid order, index iy * nx + ix
  double success_rate = 0, tear_rate = 0;
};

// A run's policy_field.csv (`policy-field`, docs/formats.md), with its summary per panel: the
// share of grid points whose expected motion heads for the reward's goal (cosine > 0.5; q with
// the gripper open, p_T closed).
struct PolicyFieldRecord {
  std::string csv;  // the file as read
  int points = 0;   // per panel
  double open_toward_goal = 0, grasped_toward_goal = 0;
  double x_min_mm = 0, x_max_mm = 0, z_min_mm = 0, z_max_mm = 0;  // the grid's extent
};
// Checks the header and every row (9 cells, finite numbers, grasped 0 or 1, cos_to_goal empty
// or in [-1, 1]); throws rb::Error naming the file and line.
PolicyFieldRecord ReadPolicyField(const std::filesystem::path& path);

// value_line.csv (`retractbench diagnose value-line`), regrouped per checkpoint for the figure.
struct ValueLineRecord {
  std::vector<std::string> signals;  // the V_<signal> columns' signals, in order
  // Per checkpoint step (ascending): CSV "to_target_mm,V_<signal>...,cos_to_target,entropy".
  std::vector<std::pair<std::int64_t, std::string>> by_checkpoint;
};
// Checks the header (checkpoint_step,fraction,x_mm,y_mm,z_mm,to_target_mm first; V_<signal>,
// entropy and cos_to_target among the rest) and every row (finite numbers, a whole checkpoint
// step, cos empty or in [-1, 1]); throws rb::Error naming the file and line.
ValueLineRecord ReadValueLine(const std::filesystem::path& path);

struct RunRecord {
  std::string name;  // the folder's name, e.g. "xpbd-ppo-seed1"
  std::filesystem::path dir;
  // algo: the report's label, the manifest's algo or, for a suite variant, its variant name.
  std::string algo, backend;
  std::string variant_of;       // a variant's algorithm (the manifest's algo); empty otherwise
  std::string variant_changes;  // a variant's manifest variant_changes
  std::int64_t seed = 0, steps = 0;
  std::string start_time, end_time;  // ISO 8601 UTC as in the manifest; end empty if absent
  std::string machine;  // the manifest's machine.cpu and .cores, e.g. "AMD EPYC, 2 cores"
  bool finished = false;
  // A policy trained outside the suite (manifest key "external"): no episodes or updates.
  bool external = false;
  double extrinsic_strength = 1;  // config.yaml reward_signals.extrinsic.strength
  std::vector<EpisodeRecord> episodes;
  std::vector<UpdateRecord> updates;
  std::map<std::string, EvaluationRecord> evaluations;  // by evaluation backend
  std::map<std::string, EvaluationRecord> validations;  // validation-<backend>.json, if any
  // evaluation: {select: best-validation}: the grid evaluation of the checkpoint chosen on the
  // validation starts (selected-evaluation-<backend>.json), by evaluation backend, and from
  // selection-<training backend>.json its step and validation ATE.
  std::map<std::string, EvaluationRecord> selected_evaluations;
  std::optional<std::int64_t> selected_step;
  double selected_validation_ate = 0;
  std::optional<std::filesystem::path> montage;         // frames/montage.png if present
  std::optional<PolicyFieldRecord> policy_field;        // policy_field.csv if present
  std::optional<ValueLineRecord> value_line;            // value_line.csv if present (a diagnostic)
  // From timing.csv if present: wall seconds and steps of training between each session's start
  // and its last checkpoint (or end), summed over sessions; no gaps between a kill and a resume.
  std::optional<double> active_seconds;
  std::int64_t active_steps = 0;
  // timing.csv covers the whole training: its first session starts at step 0 and it ends with
  // "end" (a run resumed by a binary older than timing.csv has only its later sessions).
  bool timing_complete = false;

  std::int64_t max_episode_steps = 2500;  // from the scene: the longest an episode can run
  // An episode shorter than max_episode_steps ended at the target: the task's only terminal
  // state is a success (docs/task.md "Episode end").
  bool Succeeded(const EpisodeRecord& e) const { return e.length < max_episode_steps; }
  // The paper's normalised cumulative reward: raw extrinsic return / max_episode_steps, in
  // (-1, 0] for the paper's reward; an episode that succeeds early scores near 0
  // (docs/reports.md "Normalisation").
  double NormalisedReward(const EpisodeRecord& e) const;
  // Wall-clock seconds from start_time to end_time; nullopt if either is absent.
  std::optional<double> WallSeconds() const;
};

RunRecord LoadRun(const std::filesystem::path& dir, const SceneOutline& outline);
// Every sub-folder holding manifest.json, sorted by name. Throws if there is none.
std::vector<RunRecord> LoadRuns(const std::filesystem::path& runs_dir, const SceneOutline& outline);

// Seconds since the epoch of "YYYY-MM-DDTHH:MM:SSZ"; throws rb::Error naming `where`.
double ParseUtcTime(const std::string& text, const std::string& where);

}  // namespace rb

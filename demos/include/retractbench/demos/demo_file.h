#pragma once
// Demonstrations on disk: one CSV file of episodes, each step a row with the task state before
// the action, the action, the reward after it and whether the action ended the episode in
// success; metadata in `# key: value` comment lines at the top (docs/formats.md,
// "Demonstrations"). The reader checks every row against the scene and the task's rules and
// refuses anything else with the file and line.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "retractbench/algorithms/demonstrations.h"
#include "retractbench/backends/scene.h"
#include "retractbench/task/network_io.h"
#include "retractbench/task/retraction_environment.h"
#include "retractbench/task/retraction_task.h"

namespace rb {

inline constexpr char kDemoFormat[] = "retractbench-demos 1";

struct DemoStep {
  TaskState state{};      // observation before the action (the task's units: cm)
  TaskAction action{};    // beta per axis, each in {-1, 0, +1}
  double reward = 0;      // reward of the state after the action
  bool done = false;      // the action ended the episode in success (terminal)
};

struct RecordedEpisode {
  std::vector<DemoStep> steps;
  // An episode ends in success exactly when its last step is terminal; otherwise it was
  // truncated (step limit) or the recording ended.
  bool success() const { return !steps.empty() && steps.back().done; }
};

struct DemoMetadata {
  std::string scene;      // scene name; must equal the scene the file is read against
  std::string source;     // scripted-human-like | dvrk | mlagents | ...
  std::string generator;  // the command (or program) that wrote the file
  std::string backend;    // tissue backend the states and rewards were produced on
  std::string seed;       // seed of a scripted source; empty when not applicable
  // Further `key: value` lines in file order (e.g. an import's largest deviation).
  std::vector<std::pair<std::string, std::string>> extra;
};

struct DemoSet {
  DemoMetadata metadata;
  std::vector<RecordedEpisode> episodes;
  std::int64_t num_steps() const;
};

// Writes the canonical text (fixed precision: state 6 decimals of cm, reward 9 decimals), so
// writing what was read reproduces the file byte for byte.
std::string FormatDemoSet(const DemoSet& demos);
void WriteDemoSet(const std::filesystem::path& path, const DemoSet& demos);  // atomic

// Reads and validates against `scene`; throws rb::Error "file:line: what, expected ..." for
// a missing or unknown format line, a scene mismatch, a wrong column count, a non-numeric
// value, q or p_T not the scene's, distances inconsistent with the positions, g not 0/1, an
// action outside {-1, 0, 1}, a step of more than one action unit or against the action, a
// reward inconsistent with the next state, t or episode numbers out of sequence, or done
// anywhere but on an episode's last row.
DemoSet ReadDemoSet(const std::filesystem::path& path, const Scene& scene);
DemoSet ParseDemoSet(const std::string& text, const std::string& source, const Scene& scene);

// Demonstrations as plain arrays for a learner (GAIL's expert buffer). Field for field the
// algorithms library's rb::DemoEpisode, so adapting is a move per field. Actions are ML-Agents
// branch indices: beta 0 -> 0, beta -1 -> 1, beta +1 -> 2 (docs/formats.md).
// The demonstrations as GAIL and BC take them: decision-time observations and branch indices
// (ML-Agents' mapping, BranchIndexOfBeta in suite/retraction_environment.h: 0 -> no move,
// 1 -> -1, 2 -> +1).
Demonstrations ToDemonstrations(const DemoSet& demos);
// ReadDemoSet then ToDemonstrations, with the state lengths converted from the file's cm to the
// scene's observation units (scene.task.observation_scale).
Demonstrations LoadDemonstrations(const std::filesystem::path& path, const Scene& scene);
// Each episode's retraction path as a training start (RetractionEnvironment::set_grasped_starts):
// the tip at its first step with the gripper closed and its actions from there, short of the
// last step of a successful episode. Episodes that never grasp give none.
std::vector<GraspedStart> GraspedStartsOf(const DemoSet& demos);
// ... laid out for a network that reads and writes `io` (split observations, 27-way actions).
Demonstrations LoadDemonstrations(const std::filesystem::path& path, const Scene& scene, const NetworkIo& io);

}  // namespace rb

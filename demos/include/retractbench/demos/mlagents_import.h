#pragma once
// Import of Unity ML-Agents demonstration files (.demo, Demonstration Recorder; the release-7
// era layout, docs/formats.md "demos import mlagents"): a varint-length-prefixed
// DemonstrationMetaProto at offset 0 (padded to 33 bytes), a BrainParametersProto at offset
// 33, then AgentInfoActionPairProto records to the end of the file. Read with a small
// wire-format reader (no generated code), so the tests can encode with libprotobuf independently.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "retractbench/demos/demo_file.h"

namespace rb {

// The file's content, as recorded.
struct MlAgentsPair {
  std::vector<std::vector<int>> observation_shapes;  // one per ObservationProto
  std::vector<std::vector<float>> observations;      // float data per observation (empty if compressed)
  bool compressed = false;                           // some observation had compressed (PNG) data
  std::vector<float> actions;                        // vector_actions (discrete: branch indices)
  float reward = 0;
  bool done = false;
  bool max_step_reached = false;
  int agent_id = 0;
};

struct MlAgentsDemo {
  int api_version = 0;
  std::string name;
  int number_steps = 0;
  int number_episodes = 0;
  float mean_reward = 0;
  std::vector<int> action_sizes;   // one per discrete branch
  int action_space_type = 0;       // 0 discrete, 1 continuous
  std::string brain_name;
  std::vector<MlAgentsPair> pairs; // as the loader keeps them: at most number_steps
};

// Throws rb::Error naming the file and byte offset for malformed protobuf, and for an api
// version other than 0 or 1 (what ML-Agents' loader accepts).
MlAgentsDemo ReadMlAgentsDemo(const std::filesystem::path& path);
MlAgentsDemo ParseMlAgentsDemo(const std::string& bytes, const std::string& source);

// One episode under ML-Agents' loader semantics (make_demo_buffer): sample i takes pair i's
// observation and action, and pair i+1's reward and done; the last pair only closes; episodes
// split where done. Unlike the loader, a pair that is itself done (the terminal observation of
// the previous episode) is not kept as a sample of the next one.
struct MlAgentsEpisode {
  std::vector<std::vector<float>> observations;  // 12 each
  std::vector<TaskAction> actions;               // beta per axis (index 0 -> 0, 1 -> -1, 2 -> +1)
  std::vector<float> rewards;
  bool terminal = false;   // ended with done and not max_step_reached
  bool truncated = false;  // ended with max_step_reached
};

// Checks the shapes for the retraction task and refuses clearly: a continuous action space,
// action branches other than 3 of size 3, other than one uncompressed observation of 12
// floats per step, a non-integral branch index or one outside {0, 1, 2}.
std::vector<MlAgentsEpisode> MlAgentsEpisodes(const MlAgentsDemo& demo, const std::string& source);

struct MlAgentsImportOptions {
  double observation_units_per_m = 100;  // the observation's length unit (100: cm, as ours)
  double q_tolerance = 0.5e-3;           // m: recorded q may differ this much from the scene's

  bool IsValid(std::string* why) const;
};

struct MlAgentsImportReport {
  int episodes = 0, steps = 0, successes = 0;
  double max_deviation = 0;         // m: replayed tip vs the recorded next observation's tip
  double max_reward_difference = 0; // |replayed - recorded| reward
  int unused_actions = 0;           // recorded actions after the replay's episode ended
};

// Replays each episode's actions in `task` from its first observed tip position and records
// the task's states and rewards (so the file matches the scene like every other source).
// Refuses observations whose q is not the scene's tumour centre (wrong units or frame).
DemoSet ImportMlAgents(RetractionTask& task, const MlAgentsDemo& demo, const std::string& source,
                       const MlAgentsImportOptions& options = {}, MlAgentsImportReport* report = nullptr);
nlohmann::json ToJson(const MlAgentsImportReport& report);  // lengths in mm

}  // namespace rb

#pragma once
// Recording episodes of a policy, and the default demonstration set: the human-like expert from
// starts drawn uniformly in the scene's training box.
#include <cstdint>
#include <string>

#include "retractbench/demos/demo_file.h"
#include "retractbench/demos/human_like_expert.h"

namespace rb {

// Runs `policy` from `start` (m) until terminal or truncation and records every step.
RecordedEpisode RecordEpisode(RetractionTask& task, TaskPolicy& policy, const Eigen::Vector3d& start,
                              std::uint64_t seed);

struct GenerateOptions {
  int count = 35;              // episodes (the paper's 35 demonstrations)
  std::uint64_t seed = 1;      // fixes starts and the expert's choices
  // An episode that fails is redrawn (new start, new choices) up to this many times in total;
  // then generation fails. The shipped set needs none.
  int attempts = 5;
  HumanLikeExpertOptions expert;

  bool IsValid(std::string* why) const;
};

struct GenerateReport {
  int redrawn = 0;  // failed attempts that were replaced
};

// Metadata: scene and backend from the task, source "scripted-human-like", seed, and
// `generator` as given (the command line, so the file says how to regenerate it).
DemoSet GenerateDemos(RetractionTask& task, const GenerateOptions& options,
                      const std::string& generator, GenerateReport* report = nullptr);

}  // namespace rb

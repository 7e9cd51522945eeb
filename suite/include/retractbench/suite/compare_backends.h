#pragma once
// One fixed protocol on every backend with its current parameters, side by side: the rest
// shape, the expert's retraction from five fixed starts and the attachment retraction. Shapes are
// compared on the first backend's nodes: node by node where a backend uses the same lattice,
// else at the same flat-sheet points by bilinear interpolation of its own lattice.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "retractbench/backends/scene.h"
#include "retractbench/task/episode.h"

namespace rb {

struct BackendCase {
  EpisodeResult episode;
  // Node-position difference to the first backend, over the steps both episodes have:
  double step_rms_vs_first = 0;  // m, RMS over nodes and steps
  double step_max_vs_first = 0;  // m, largest over nodes and steps
};

struct BackendComparison {
  std::string name;
  int nodes = 0;
  double grasped_steps_per_s = 0, grasped_steps_per_cpu_s = 0, settle_s = 0;
  double rest_rms_vs_first = 0, rest_max_vs_first = 0;  // m
  std::vector<BackendCase> cases;  // the expert from each start, then the attachment policy
};

struct CompareOptions {
  int benchmark_grasped_steps = 2000;  // steps timed for grasped_steps_per_s

  bool IsValid(std::string* why) const;
};

std::vector<BackendComparison> CompareBackends(const Scene& scene,
                                               const std::vector<std::string>& backends,
                                               const CompareOptions& options = {});
// The fixed protocol's starts (m) and policies, in case order.
std::vector<std::pair<std::string, Eigen::Vector3d>> ComparisonCases();

nlohmann::json ToJson(const std::vector<BackendComparison>& c);
std::string ToCsv(const std::vector<BackendComparison>& c);
std::string ToMarkdown(const std::vector<BackendComparison>& c);

}  // namespace rb

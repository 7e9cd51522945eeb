#pragma once
// Summary statistics of a demonstration set (`demos inspect --json`) and a top-view picture of
// its paths over the fat outline.
#include <string>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "retractbench/demos/demo_file.h"

namespace rb {

struct DemoStats {
  int episodes = 0;
  std::int64_t steps = 0;
  double success_rate = 0;       // episodes whose last step is terminal
  int distinct_episodes = 0;     // episodes that differ in some state or action
  int grasped_episodes = 0;      // episodes with a grasped state (g = 1)
  // Horizontal distance from the tip at the first grasped state to the tumour centroid, m, over
  // the grasped episodes (NaN without any). The tip is within 2 mm above the grasp point then.
  double grasp_to_tumour_mean = NAN, grasp_to_tumour_max = NAN;
  double length_mean = 0;        // steps per episode
  int length_min = 0, length_max = 0;
};

DemoStats InspectDemos(const DemoSet& demos, const Scene& scene);
// The `demos inspect` fields of docs/formats.md: episodes, steps, success_rate, distinct_episodes,
// grasp_to_tumour_mm {mean, max}, length {mean, min, max}; plus grasped_episodes, source.
nlohmann::json ToJson(const DemoStats& stats);

struct TopViewOptions {
  double pixels_per_mm = 5;    // image scale
  double margin_mm = 5;        // around the kidney's outline

  bool IsValid(std::string* why) const;
};

// Paths (one colour per episode), grasp points, the fat flap with its attachment edge, the
// kidney and tumour outlines, the training box and p_T, seen from above (x right, y up).
// Written atomically as PNG.
void WriteTopViewPng(const DemoSet& demos, const Scene& scene, const std::filesystem::path& path,
                     const TopViewOptions& options = {});

}  // namespace rb

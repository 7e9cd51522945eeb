#pragma once
// Heatmaps over the 7x7 start grid, means over seeds: tumour exposure (paper Fig. 5) and where
// the policy grasped (the paper's explanation of Fig. 5).
#include <cmath>
#include <vector>

#include "retractbench/reports/runs.h"

namespace rb {

struct HeatmapCell {
  int ix = 0, iy = 0;
  double x_mm = 0, y_mm = 0;
  double exposure = 0;      // mean over seeds of the counted TE (0 when unsuccessful)
  double success_rate = 0;  // fraction of seeds that succeeded from this start
  double tear_rate = 0;
  double grasp_rate = 0;                 // fraction of seeds that grasped from this start
  double grasp_to_tumour_mm = NAN;       // mean over the seeds that grasped; NaN if none did
  // TE at p_T: the mean TE over the seeds whose episode reached p_T (NaN if none did), and
  // how many did.
  double exposure_at_target = NAN;
  int reached_target = 0;
};

// Cells in grid order (index iy * nx + ix, x fastest). Every evaluation must have nx * ny starts.
std::vector<HeatmapCell> ExposureGrid(const std::vector<const EvaluationRecord*>& evaluations,
                                      const SceneOutline& outline);

}  // namespace rb

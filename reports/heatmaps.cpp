#include "retractbench/reports/heatmaps.h"

#include "retractbench/common/error.h"

namespace rb {

std::vector<HeatmapCell> ExposureGrid(const std::vector<const EvaluationRecord*>& evaluations,
                                      const SceneOutline& outline) {
  const size_t n = static_cast<size_t>(outline.nx) * outline.ny;
  if (evaluations.empty()) throw Error("heatmap: no evaluations");
  std::vector<HeatmapCell> cells;
  for (int iy = 0; iy < outline.ny; ++iy) {
    for (int ix = 0; ix < outline.nx; ++ix) {
      HeatmapCell c;
      c.ix = ix;
      c.iy = iy;
      const auto p = outline.GridPoint(ix, iy);
      c.x_mm = p[0];
      c.y_mm = p[1];
      cells.push_back(c);
    }
  }
  std::vector<double> grasp_sum(n, 0.0), target_sum(n, 0.0);
  for (const EvaluationRecord* e : evaluations) {
    if (e->per_start.size() != n) {
      throw Error("heatmap: evaluation on " + e->backend + " has " +
                  std::to_string(e->per_start.size()) + " starts, the grid " + std::to_string(n));
    }
    for (size_t i = 0; i < n; ++i) {
      cells[i].exposure += e->per_start[i].CountedExposure();
      cells[i].success_rate += e->per_start[i].success;
      cells[i].tear_rate += e->per_start[i].tear;
      if (e->per_start[i].success && e->per_start[i].exposure) {
        cells[i].reached_target += 1;
        target_sum[i] += *e->per_start[i].exposure;
      }
      if (const auto& g = e->per_start[i].grasp_to_tumour_mm) {
        cells[i].grasp_rate += 1;
        grasp_sum[i] += *g;
      }
    }
  }
  const double k = 1.0 / static_cast<double>(evaluations.size());
  for (size_t i = 0; i < n; ++i) {
    HeatmapCell& c = cells[i];
    c.exposure *= k;
    c.success_rate *= k;
    c.tear_rate *= k;
    c.grasp_to_tumour_mm = c.grasp_rate > 0 ? grasp_sum[i] / c.grasp_rate : NAN;
    c.grasp_rate *= k;
    c.exposure_at_target = c.reached_target > 0 ? target_sum[i] / c.reached_target : NAN;
  }
  return cells;
}

}  // namespace rb

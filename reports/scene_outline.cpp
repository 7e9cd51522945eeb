// The report's view of a scene (SceneOutline), taken from the one scene reader (backends/scene.h).
#include <array>
#include <cmath>

#include "retractbench/backends/scene.h"
#include "retractbench/reports/runs.h"

namespace rb {

std::array<double, 2> SceneOutline::GridPoint(int ix, int iy) const {
  // A single row or column sits at the range's start, as the suite's grid does.
  const double fx = nx > 1 ? static_cast<double>(ix) / (nx - 1) : 0.0;
  const double fy = ny > 1 ? static_cast<double>(iy) / (ny - 1) : 0.0;
  return {grid_x_mm[0] + fx * (grid_x_mm[1] - grid_x_mm[0]),
          grid_y_mm[0] + fy * (grid_y_mm[1] - grid_y_mm[0])};
}

SceneOutline SceneOutline::ValidationOutline() const {
  SceneOutline v = *this;
  v.grid_x_mm = validation_x_mm;
  v.grid_y_mm = validation_y_mm;
  v.nx = validation_nx;
  v.ny = validation_ny;
  return v;
}

namespace {

// Scenes store metres; the report works in the scene file's millimetres. Rounding to the
// nanometre gives back the double the file's decimal parses to (any value with at most six
// decimals in mm), so outlines and grid points are the file's numbers, not a metre's round trip.
double Mm(double metres) { return std::round(metres * 1e9) / 1e6; }

std::array<double, 2> MmRange(double lo, double hi) { return {Mm(lo), Mm(hi)}; }

std::array<double, 3> Mm3(const Eigen::Vector3d& v) { return {Mm(v.x()), Mm(v.y()), Mm(v.z())}; }

const char* EdgeName(Edge e) {
  switch (e) {
    case Edge::kXMin: return "x_min";
    case Edge::kXMax: return "x_max";
    case Edge::kYMin: return "y_min";
    case Edge::kYMax: return "y_max";
  }
  return "x_min";
}

}  // namespace

SceneOutline OutlineOf(const Scene& scene) {
  SceneOutline o;
  o.fat_x_mm = MmRange(scene.fat.x_min, scene.fat.x_max);
  o.fat_y_mm = MmRange(scene.fat.y_min, scene.fat.y_max);
  o.attachment = EdgeName(scene.fat.attachment);
  const StartGrid& g = scene.evaluation_grid;
  o.grid_x_mm = MmRange(g.x_min, g.x_max);
  o.grid_y_mm = MmRange(g.y_min, g.y_max);
  o.nx = g.nx;
  o.ny = g.ny;
  if (scene.validation_grid) {
    const StartGrid& v = *scene.validation_grid;
    o.has_validation_grid = true;
    o.validation_x_mm = MmRange(v.x_min, v.x_max);
    o.validation_y_mm = MmRange(v.y_min, v.y_max);
    o.validation_nx = v.nx;
    o.validation_ny = v.ny;
  }
  o.kidney_centre_mm = Mm3(scene.kidney.centre);
  o.kidney_semi_axes_mm = Mm3(scene.kidney.semi_axes);
  o.tumour_centre_mm = Mm3(scene.tumour.centre);
  o.tumour_radius_mm = Mm(scene.tumour.radius);
  o.target_mm = Mm3(scene.target);
  o.max_episode_steps = scene.task.max_steps;
  return o;
}

SceneOutline LoadSceneOutline(const std::filesystem::path& scene_file) { return OutlineOf(LoadScene(scene_file)); }

}  // namespace rb

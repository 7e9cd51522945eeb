#include "retractbench/backends/scene.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>

#include "retractbench/common/atomic_file.h"

#include "retractbench/common/error.h"
#include "retractbench/common/names.h"
#include "retractbench/common/yaml_map.h"

#ifndef RETRACTBENCH_SOURCE_DATA_DIR
#define RETRACTBENCH_SOURCE_DATA_DIR "data"
#endif

namespace rb {
namespace {

constexpr double kMm = 1e-3;
// Every coordinate of a scene lies within this many mm of the origin: a surgical workspace is
// well under a metre, and far larger values only break the engines (Bullet's sparse SDF
// overflows on a 1e11 mm kidney). Sizes are bounded further by the workspace (CheckScales).
constexpr double kBig = 1000;

std::string Mm3(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "[" << v.x() / kMm << ", " << v.y() / kMm << ", " << v.z() / kMm << "] mm";
  return s.str();
}

Eigen::Vector3d Mm(const YamlMap& m, const std::string& key) {
  const Eigen::Vector3d v = m.Vector3(key);
  if ((v.array().abs() > kBig).any()) {
    throw Error(m.Where(key) + ": expected values in [-1000, 1000] mm, got " + Mm3(v * kMm));
  }
  return v * kMm;
}

void RequireOrdered(const YamlMap& m, const std::string& key, double& lo, double& hi) {
  const std::vector<double> v = m.Numbers(key);
  if (v.size() != 2 || !(v[0] < v[1]) || std::abs(v[0]) > kBig || std::abs(v[1]) > kBig) {
    throw Error(m.Where(key) + ": expected [min, max] with min < max, in [-1000, 1000] mm");
  }
  lo = v[0] * kMm;
  hi = v[1] * kMm;
}

Box ReadBox(const YamlMap& m) {
  Box b{Mm(m, "min_mm"), Mm(m, "max_mm")};
  if (!(b.min.array() < b.max.array()).all()) {
    throw Error(m.Where("max_mm") + ": expected every component greater than min_mm");
  }
  m.RejectUnknownKeys();
  return b;
}

Edge ReadEdge(const YamlMap& m, const std::string& key) {
  const std::string s = m.String(key);
  if (s == "x_min") return Edge::kXMin;
  if (s == "x_max") return Edge::kXMax;
  if (s == "y_min") return Edge::kYMin;
  if (s == "y_max") return Edge::kYMax;
  throw Error(m.Where(key) + ": expected one of x_min, x_max, y_min, y_max, got \"" + s + "\"");
}

Eigen::Vector3i ReadHsv(const YamlMap& m, const std::string& key) {
  const std::vector<double> v = m.Numbers(key);
  const double hi[3] = {179, 255, 255};
  bool ok = v.size() == 3;
  for (int i = 0; ok && i < 3; ++i) ok = v[i] == std::floor(v[i]) && v[i] >= 0 && v[i] <= hi[i];
  if (!ok) {
    throw Error(m.Where(key) +
                ": expected [H, S, V] integers with H in [0, 179] and S, V in [0, 255] (OpenCV 8-bit HSV)");
  }
  return Eigen::Vector3i(int(v[0]), int(v[1]), int(v[2]));
}

// Optional so that scene texts written before the metric existed still load (with the defaults
// of ExposureSettings); when present it is read strictly.
ExposureSettings ReadExposure(const YamlMap& root) {
  ExposureSettings e;
  const std::optional<YamlMap> m = root.OptionalMap("exposure");
  if (!m) return e;
  e.roi_radius_px = m->Number("roi_radius_px", 1, 4096);
  e.hsv_lower = ReadHsv(*m, "hsv_lower");
  e.hsv_upper = ReadHsv(*m, "hsv_upper");
  // Hue may wrap (lower > upper); saturation and value may not.
  if (e.hsv_lower[1] > e.hsv_upper[1] || e.hsv_lower[2] > e.hsv_upper[2]) {
    throw Error(m->Where("hsv_upper") + ": expected S and V not below those of hsv_lower");
  }
  m->RejectUnknownKeys();
  return e;
}

bool Inside(const Box& outer, const Box& inner) {
  return (inner.min.array() >= outer.min.array()).all() &&
         (inner.max.array() <= outer.max.array()).all();
}

// The workspace sets the scene's scale: with D its diagonal, the kidney's semi-axes are at most
// D and every point of the scene lies within D of the workspace box.
void CheckScales(const Scene& s, const YamlMap& root) {
  const double d = (s.workspace.max - s.workspace.min).norm();
  const Box near{(s.workspace.min.array() - d).matrix(), (s.workspace.max.array() + d).matrix()};
  const std::string dmm = std::to_string(static_cast<long long>(std::ceil(d / kMm)));
  if ((s.kidney.semi_axes.array() > d).any()) {
    throw Error(root.Map("kidney").Where("semi_axes_mm") + ": expected semi-axes of at most " + dmm +
                " mm (the workspace's diagonal), got " + Mm3(s.kidney.semi_axes));
  }
  auto near_point = [&](const Eigen::Vector3d& p, const std::string& where) {
    if (!near.Contains(p)) {
      throw Error(where + ": expected a point within " + dmm + " mm (the workspace's diagonal) of " +
                  "the workspace box, got " + Mm3(p));
    }
  };
  near_point(s.kidney.centre, root.Map("kidney").Where("centre_mm"));
  near_point(s.tumour.centre, root.Map("tumour").Where("centre_mm"));
  near_point(s.camera.position, root.Map("camera").Where("position_mm"));
  near_point(s.camera.look_at, root.Map("camera").Where("look_at_mm"));
  for (double x : {s.fat.x_min, s.fat.x_max}) {
    for (double y : {s.fat.y_min, s.fat.y_max}) {
      near_point({x, y, s.workspace.min.z()}, root.Map("fat").Where("x_range_mm"));
    }
  }
}

}  // namespace

double FatFlap::DistanceToAttachment(double x, double y) const {
  switch (attachment) {
    case Edge::kXMin: return std::abs(x - x_min);
    case Edge::kXMax: return std::abs(x - x_max);
    case Edge::kYMin: return std::abs(y - y_min);
    case Edge::kYMax: return std::abs(y - y_max);
  }
  return 0;
}

std::vector<Eigen::Vector3d> StartGrid::Points() const {
  std::vector<Eigen::Vector3d> points;
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const double fx = nx > 1 ? double(ix) / (nx - 1) : 0.5;
      const double fy = ny > 1 ? double(iy) / (ny - 1) : 0.5;
      points.emplace_back(x_min + fx * (x_max - x_min), y_min + fy * (y_max - y_min), z);
    }
  }
  return points;
}

Scene ParseScene(const std::string& yaml_text, const std::string& source) {
  const YamlMap root = YamlMap::Parse(yaml_text, source);
  Scene s;
  s.source = source;
  s.name = CheckName(root.String("name"), root.Where("name"));

  const YamlMap kidney = root.Map("kidney");
  s.kidney.centre = Mm(kidney, "centre_mm");
  s.kidney.semi_axes = Mm(kidney, "semi_axes_mm");
  if (!(s.kidney.semi_axes.array() > 0).all()) {
    throw Error(kidney.Where("semi_axes_mm") + ": expected three positive lengths (mm)");
  }
  kidney.RejectUnknownKeys();

  const YamlMap tumour = root.Map("tumour");
  s.tumour.centre = Mm(tumour, "centre_mm");
  s.tumour.radius = tumour.Number("radius_mm", 0.1, 100) * kMm;
  tumour.RejectUnknownKeys();

  const YamlMap fat = root.Map("fat");
  RequireOrdered(fat, "x_range_mm", s.fat.x_min, s.fat.x_max);
  RequireOrdered(fat, "y_range_mm", s.fat.y_min, s.fat.y_max);
  s.fat.thickness = fat.Number("thickness_mm", 0.1, 20) * kMm;
  s.fat.density = fat.Number("density_kg_m3", 100, 3000);
  s.fat.attachment = ReadEdge(fat, "attachment");
  fat.RejectUnknownKeys();

  s.target = Mm(root, "target_mm");

  const YamlMap cam = root.Map("camera");
  s.camera.position = Mm(cam, "position_mm");
  s.camera.look_at = Mm(cam, "look_at_mm");
  s.camera.up = cam.Vector3("up");
  s.camera.width = cam.Integer("width_px", 16, 4096);
  s.camera.height = cam.Integer("height_px", 16, 4096);
  s.camera.vertical_fov_deg = cam.Number("vertical_fov_deg", 1, 170);
  const Eigen::Vector3d view = s.camera.look_at - s.camera.position;
  if (view.norm() < 1e-6) throw Error(cam.Where("look_at_mm") + ": expected a point away from position_mm");
  if (s.camera.up.norm() < 1e-9 || view.normalized().cross(s.camera.up.normalized()).norm() < 1e-6) {
    throw Error(cam.Where("up") + ": expected a direction not parallel to the view direction");
  }
  s.camera.up.normalize();
  cam.RejectUnknownKeys();

  s.training_starts = ReadBox(root.Map("training_starts"));

  auto read_grid = [](const YamlMap& grid) {
    StartGrid g;
    RequireOrdered(grid, "x_range_mm", g.x_min, g.x_max);
    RequireOrdered(grid, "y_range_mm", g.y_min, g.y_max);
    g.z = grid.Number("z_mm", -kBig, kBig) * kMm;
    g.nx = grid.Integer("nx", 1, 100);
    g.ny = grid.Integer("ny", 1, 100);
    grid.RejectUnknownKeys();
    return g;
  };
  s.evaluation_grid = read_grid(root.Map("evaluation_grid"));
  if (auto v = root.OptionalMap("validation_grid")) s.validation_grid = read_grid(*v);

  const YamlMap ws = root.Map("workspace");
  s.workspace = ReadBox(ws);

  const YamlMap task = root.Map("task");
  s.task.step = task.Number("step_mm", 0.01, 10) * kMm;
  s.task.grasp_distance = task.Number("grasp_distance_mm", 0.1, 20) * kMm;
  s.task.capture_radius = task.Number("capture_radius_mm", 0.1, 50) * kMm;
  s.task.success_distance = task.Number("success_distance_mm", 0.1, 50) * kMm;
  s.task.max_steps = task.Integer("max_steps", 1, 1000000);
  s.task.tear_strain = task.Number("tear_strain", 0.01, 10);
  s.task.slip_strain = task.Number("slip_strain", 0.01, 50);
  if (s.task.slip_strain < s.task.tear_strain) {
    throw Error(task.Where("slip_strain") + ": expected a value >= tear_strain");
  }
  task.RejectUnknownKeys();
  s.exposure = ReadExposure(root);
  root.RejectUnknownKeys();

  // Cross-checks between sections.
  CheckScales(s, root);
  if (!s.workspace.Contains(s.target)) {
    throw Error(root.Where("target_mm") + ": expected a point inside the workspace box");
  }
  if (!Inside(s.workspace, s.training_starts)) {
    throw Error(root.Where("training_starts") + ": expected a box inside the workspace box");
  }
  for (const Eigen::Vector3d& p : s.evaluation_grid.Points()) {
    if (!s.workspace.Contains(p)) {
      throw Error(root.Where("evaluation_grid") + ": expected every grid point inside the workspace");
    }
  }
  if (s.validation_grid) {
    for (const Eigen::Vector3d& p : s.validation_grid->Points()) {
      if (!s.workspace.Contains(p)) {
        throw Error(root.Where("validation_grid") + ": expected every grid point inside the workspace");
      }
    }
  }
  if (s.kidney.Level(s.tumour.centre) >= 1.0 + 1e-9 &&
      (s.tumour.centre - s.kidney.centre).norm() > s.kidney.semi_axes.maxCoeff() + s.tumour.radius) {
    throw Error(root.Where("tumour") + ": expected the tumour to touch the kidney");
  }
  return s;
}

Scene LoadScene(const std::filesystem::path& path) {
  return ParseScene(ReadFile(path), path.string());
}

std::filesystem::path DataDir() {
  if (const char* env = std::getenv("RETRACTBENCH_DATA"); env && *env) return env;
  return RETRACTBENCH_SOURCE_DATA_DIR;
}

std::filesystem::path DefaultScenePath() { return DataDir() / "scenes" / "phantom-v1.yaml"; }

}  // namespace rb

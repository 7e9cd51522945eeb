#pragma once
// The scene description: geometry, attachment, target, camera, start distributions, workspace
// and task constants, read from a YAML file (data/scenes/*.yaml, millimetres) and held in SI
// units (metres). A Scene is a validated value: LoadScene throws rb::Error naming the file, line
// and key for anything missing, malformed or out of range.
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace rb {

struct Ellipsoid {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Ones();  // m
  // Signed algebraic level: < 1 inside. Cheap inside test for the tip.
  double Level(const Eigen::Vector3d& p) const {
    return (p - centre).cwiseQuotient(semi_axes).squaredNorm();
  }
};

struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // m
  double radius = 0;                                 // m
  bool Contains(const Eigen::Vector3d& p) const {
    return (p - centre).squaredNorm() < radius * radius;
  }
};

struct Box {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  // m
  bool Contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  Eigen::Vector3d Clamp(const Eigen::Vector3d& p) const { return p.cwiseMax(min).cwiseMin(max); }
  double Diagonal() const { return (max - min).norm(); }
};

enum class Edge { kXMin, kXMax, kYMin, kYMax };

struct FatFlap {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  // top-view extent, m
  double thickness = 0;                               // m
  double density = 0;                                 // kg/m^3
  Edge attachment = Edge::kXMin;                      // the pinned edge
  double Mass() const { return density * thickness * (x_max - x_min) * (y_max - y_min); }
  // Distance in the top view from (x, y) to the attachment line, m.
  double DistanceToAttachment(double x, double y) const;
};

struct Camera {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d look_at = Eigen::Vector3d::Zero();   // m
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  int width = 256, height = 256;    // px
  double vertical_fov_deg = 40;     // degrees
};

struct StartGrid {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0, z = 0;  // m
  int nx = 7, ny = 7;
  // Row-major over y then x: index = iy * nx + ix, x increasing fastest.
  std::vector<Eigen::Vector3d> Points() const;
};

struct TaskConstants {
  double step = 0.5e-3;               // m per action unit per axis
  double grasp_distance = 2e-3;       // m
  double capture_radius = 4e-3;       // m
  double success_distance = 2e-3;     // m
  int max_steps = 2500;
  double tear_strain = 0.5;           // dimensionless (length / rest length - 1)
  double slip_strain = 1.5;           // dimensionless
  // Units of the state's lengths per metre: 100 = cm, the shipped default (O(1) network inputs).
  // Not a scene-file key: a suite variant's `observation_units` sets it (docs/suite.md).
  double observation_scale = 100.0;
};

// The tumour-exposure (TE) metric's image settings (docs/exposure.md). HSV is OpenCV's 8-bit
// convention: H in [0, 180) (degrees / 2), S and V in [0, 255]. A lower hue above the upper hue
// means the range wraps through H = 0 (a red tumour).
struct ExposureSettings {
  double roi_radius_px = 40;                  // circular ROI around the projected tumour centre, px
  Eigen::Vector3i hsv_lower{45, 100, 60};     // inclusive lower (H, S, V) of the tumour colour
  Eigen::Vector3i hsv_upper{75, 255, 255};    // inclusive upper (H, S, V)
};

struct Scene {
  std::string name;
  std::filesystem::path source;  // the file it was read from
  Ellipsoid kidney;
  Sphere tumour;
  FatFlap fat;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  // p_T, m
  Camera camera;
  Box training_starts;
  StartGrid evaluation_grid;
  // Optional starts for choosing among variants without reading the evaluation grid
  // (docs/experiments.md); a suite checks that they are disjoint from its evaluation grid.
  std::optional<StartGrid> validation_grid;
  Box workspace;
  TaskConstants task;
  ExposureSettings exposure;
};

// Reads and validates a scene file (millimetre YAML) into SI units.
Scene LoadScene(const std::filesystem::path& path);
// The same from YAML text; `source` names it in error messages.
Scene ParseScene(const std::string& yaml_text, const std::string& source);
// The shipped default: data/scenes/phantom-v1.yaml under the data directory (see DataDir()).
std::filesystem::path DefaultScenePath();
// The data/ directory: $RETRACTBENCH_DATA if set, else the source tree's data/ (compiled in).
std::filesystem::path DataDir();

}  // namespace rb

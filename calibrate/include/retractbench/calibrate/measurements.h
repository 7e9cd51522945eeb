#pragma once
// Phantom measurements (docs/formats.md, "Phantom measurements"): a retraction protocol and the
// tracked 3D positions of surface markers on the fat at rest and after every tip displacement.
// What a lab's stereo tracker gives; held in SI units (metres) in memory, millimetres on disk.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "retractbench/backends/scene.h"

namespace rb {

// One grasp point and its retraction: the tip closes on the fat at the rest surface above the
// top-view point `point` and is then displaced to displacement[k] (k = 0 .. steps-1) relative to
// where it closed, one quasi-static step at a time.
struct GraspTrial {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();       // top-view (flat-sheet) x, y, m
  std::vector<Eigen::Vector3d> displacement;             // tip displacement per step, m
  std::vector<std::vector<Eigen::Vector3d>> markers;     // [step][marker] positions, m
};

struct MeasurementMetadata {
  std::string scene = "phantom-v1";
  std::string generator;     // the command that made the file
  std::string seed;          // empty for real measurements
  std::string model;         // what produced the positions (FEM description or tracker)
  double noise_sigma_mm = 0; // per-axis tracking noise, mm
};

struct PhantomMeasurements {
  std::string source;  // the file it was read from (messages); empty if made in memory
  MeasurementMetadata metadata;
  std::vector<Eigen::Vector2d> layout;   // marker flat-sheet coordinates (x, y), m
  std::vector<Eigen::Vector3d> rest;     // marker positions at rest, m
  std::vector<GraspTrial> grasps;

  int num_positions() const;  // rest plus every step of every grasp, markers each
};

// Writes the CSV atomically; throws rb::Error if the set is inconsistent.
void WriteMeasurements(const std::filesystem::path& path, const PhantomMeasurements& m);
std::string FormatMeasurements(const PhantomMeasurements& m);
// Reads and validates; any malformed row or missing metadata throws rb::Error naming the file
// and the line.
PhantomMeasurements ReadMeasurements(const std::filesystem::path& path);
PhantomMeasurements ParseMeasurements(const std::string& text, const std::string& source);
// Throws rb::Error naming the file unless the measurements fit `scene`: made for it (the
// '# scene:' line), grasp points and markers on its fat, displacements no longer than the
// workspace's diagonal (a replay moves the tip step_mm per env step, so a huge displacement
// would replay for millions of steps) and positions within that of the workspace.
void CheckAgainstScene(const PhantomMeasurements& m, const Scene& scene);

}  // namespace rb

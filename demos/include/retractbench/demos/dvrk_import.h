#pragma once
// Import of recorded dVRK PSM trajectories: CSV of tip positions (time, x, y, z, jaw) or of
// joint values (time, q1..q6, jaw) through the PSM forward kinematics, a rigid registration
// into the scene frame (YAML), resampling to one sample per task step, and closed-loop
// discretisation into the task's actions, replayed in the task (replay.h) for states and rewards.
#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "retractbench/demos/replay.h"

namespace rb {

// p_scene = rotation * (position_scale * p_csv) + translation, for CSV tip positions; joint
// recordings go through the FK (metres) and then rotation and translation.
struct Registration {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // scene from PSM base, proper rotation
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // m
  double position_scale = 1;                               // m per CSV position unit
};

// YAML (docs/formats.md): rotation (9 numbers, row-major), translation_mm, position_units m|mm.
// Refuses a matrix that is not a rotation (orthonormal to 1e-6, determinant +1).
Registration LoadRegistration(const std::filesystem::path& path);
Registration ParseRegistration(const std::string& yaml_text, const std::string& source);

struct DvrkRecording {
  bool joints = false;                 // recorded as joint values (through the FK)
  std::vector<double> time;            // s, strictly increasing
  std::vector<Eigen::Vector3d> tip;    // scene frame, m
  std::vector<double> jaw;             // rad
};

// Header line `time,x,y,z,jaw` or `time,q1,q2,q3,q4,q5,q6,jaw` (lines starting '#' are
// comments). Refuses, with file and line, an unknown header, a wrong column count, a
// non-numeric value and time not strictly increasing.
DvrkRecording ReadDvrkCsv(const std::filesystem::path& path, const Registration& registration);
DvrkRecording ParseDvrkCsv(const std::string& text, const std::string& source,
                           const Registration& registration);

// Tip positions at time[0] + k dt for every k with time[0] + k dt <= time.back(), linearly
// interpolated.
std::vector<Eigen::Vector3d> Resample(const DvrkRecording& recording, double dt);

struct DvrkImportOptions {
  double step_s = 0;          // s of recording per task step; 0: the backend's step_duration()
  double jaw_closed = 0.1;    // rad: the recorded jaw counts as closed below this (reported only)

  bool IsValid(std::string* why) const;
};

struct DvrkImportResult {
  RecordedEpisode episode;
  TrackReport track;
  int samples = 0;            // recorded samples
  double duration_s = 0;      // recorded time span
  double step_s = 0;          // s per task step used
  double jaw_close_s = -1;    // first recorded time the jaw closed (from the start), -1 never
  double grasp_s = -1;        // when the replay grasped (first grasped step * step_s), -1 never
};

// Refuses a recording whose first registered sample is not an allowed start (outside the
// workspace or inside kidney or tumour: usually a wrong registration).
DvrkImportResult ImportDvrk(RetractionTask& task, const DvrkRecording& recording,
                            const DvrkImportOptions& options = {});
nlohmann::json ToJson(const DvrkImportResult& result);  // lengths in mm

}  // namespace rb

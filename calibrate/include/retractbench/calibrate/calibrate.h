#pragma once
// Fitting a tissue backend's parameters to phantom measurements with Ceres (docs/calibration.md).
// Each parameter is fitted as p = 1 + ln(value / fit_lower), which is O(1), at least 1 (Ceres's
// numeric step is relative to |p|) and makes the fit scale-free. The simulator is not
// differentiable: Jacobians are central differences with a relative step of a few percent in
// value (far above the settling noise), and each marker's 3D error carries a Huber loss.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "retractbench/backends/tissue.h"
#include "retractbench/calibrate/measurements.h"
#include "retractbench/calibrate/replay.h"

namespace rb {

struct CalibrationOptions {
  std::vector<std::string> names;  // parameters to fit; empty: the specs flagged `calibrated`
  double relative_step = 1e-2;     // Ceres relative_step_size on p: 1-9% of the value
  double huber_mm = 1.5;           // Huber scale on each marker's error, mm (~3x tracking noise)
  // Markers within this flat-sheet distance of the grasp point are hidden under the jaws and left
  // out of residuals and RMSE during that grasp (replay.h, VisibleMarkers), mm.
  double occlusion_mm = 6.0;
  // Three stages (calibrate.cpp): a coarse grid of grid_levels values per parameter, a factor
  // grid_spacing apart and centred on the start (grid_levels^n simulations; < 2: none); a
  // compass search from its best point, first step a factor search_step on each value, halved
  // down to a factor search_min_step, at most search_evaluations simulations (0: none); then
  // Levenberg-Marquardt.
  int grid_levels = 3;
  double grid_spacing = 4.0;
  double search_step = 2.0;
  double search_min_step = 1.05;
  int search_evaluations = 150;
  int max_iterations = 25;         // Levenberg-Marquardt iterations
  double function_tolerance = 1e-4;
  // A parameter whose spec's lower bound is 0 is fitted over [fit_floor * upper, upper].
  double fit_floor = 1e-3;
  // A backend that refuses too few substeps for a stiffness (Simbody's stability check) is
  // retried with the substeps it asks for; the fitted set keeps the smallest stable count.
  bool auto_substeps = true;
  ReplayOptions replay;

  bool IsValid(std::string* why) const;
};

struct FittedParameter {
  std::string name, unit;
  double before = 0, after = 0;
  double std_dev = 0;  // from ceres::Covariance, in the parameter's unit (NaN if rank deficient)
};

struct CalibrationReport {
  std::string backend;
  std::vector<FittedParameter> parameters;
  MarkerErrors before, after;
  int iterations = 0;
  int simulations = 0;   // backend builds and protocol replays
  int grid_evaluations = 0;    // of those, the grid's
  int search_evaluations = 0;  // and the compass search's
  double seconds = 0;    // wall clock
  std::string termination;
  int substeps = 0;      // the fitted set's substeps (0 if the backend has none)
};

// Fits `start`'s free parameters; returns the fitted set in *fitted (all others as in start).
CalibrationReport Calibrate(const std::string& backend, const Scene& scene, const Parameters& start,
                            const PhantomMeasurements& measurements, const CalibrationOptions& options,
                            Parameters* fitted);

// The report as the JSON object `retractbench calibrate --json` prints (with the command's
// "measurements" and "out" added): RMSEs in mm, parameters before and after, their standard
// deviations (null where the covariance is rank deficient).
nlohmann::json CalibrationReportJson(const CalibrationReport& report);

// The markers a backend with these parameters gives for the protocol (build, settle, replay).
MarkerPositions SimulateProtocol(const std::string& backend, const Scene& scene,
                                 const Parameters& parameters, const PhantomMeasurements& protocol,
                                 const ReplayOptions& options = {});

}  // namespace rb

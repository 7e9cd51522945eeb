#pragma once
// Fitting a tissue backend's parameters to phantom measurements with Ceres (docs/calibration.md).
// The cost is on quasi-static equilibria: every protocol displacement is held until the sheet is
// at rest to a tolerance (EquilibriumReplay), so the markers are a smooth function of the
// parameters, not a transient's phase. Each parameter is fitted as p = 1 + ln(value / fit_lower),
// which is O(1), at least 1 (Ceres's numeric step is relative to |p|), bounded by the spec and
// scale-free. A coarse grid (on a cheaper fixed hold) may seed Ceres's Levenberg-Marquardt, whose
// Jacobians are central differences with a relative step of a few percent in value (far above
// the equilibrium tolerance's noise); each marker's 3D error carries a Huber loss. The report
// says what each stage gained and gives Ceres's iterations, costs and covariance.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "retractbench/backends/tissue.h"
#include "retractbench/calibrate/measurements.h"
#include "retractbench/calibrate/replay.h"

namespace rb {

// The calibration's default replay: every displacement held to a quasi-static equilibrium
// (nodes slower than 0.01 mm/s for 3 steps, at least 60 and at most 3000 env steps).
ReplayOptions EquilibriumReplay();

struct CalibrationOptions {
  std::vector<std::string> names;  // parameters to fit; empty: the specs flagged `calibrated`
  // Ceres relative_step_size on p (default 2e-2): 6-16 % of the value. Smaller steps see the
  // micrometre jumps that contact and friction events put in the equilibria (docs/calibration.md).
  double relative_step = 2e-2;
  double huber_mm = 1.5;           // Huber scale on each marker's error, mm (~3x tracking noise)
  // Markers within this flat-sheet distance of the grasp point are hidden under the jaws and left
  // out of residuals and RMSE during that grasp (replay.h, VisibleMarkers), mm.
  double occlusion_mm = 6.0;
  // Three stages (calibrate.cpp): a coarse grid of grid_levels values per parameter, a factor
  // grid_spacing apart and centred on the start (grid_levels^n simulations; < 2: none); a
  // compass search from its best point, first step a factor search_step on each value, halved
  // down to a factor search_min_step, at most search_evaluations simulations (0: none); then
  // Levenberg-Marquardt. Defaults: the grid (3 levels, a factor 4 apart), no compass search.
  int grid_levels = 3;
  double grid_spacing = 4.0;
  double search_step = 2.0;
  double search_min_step = 1.05;
  int search_evaluations = 0;      // default 0: Levenberg-Marquardt refines the grid's seed
  // The seed stages (grid, compass) on a fixed hold of seed_hold_steps env steps instead of
  // `replay`'s equilibrium hold (true by default): a few times cheaper, and a coarse search needs
  // no smooth cost. Each seed's result is then checked on the equilibrium cost and kept only if
  // it is no worse there than what it started from.
  bool seed_on_fixed_hold = true;
  int seed_hold_steps = 60;        // env steps (default 60)
  int max_iterations = 15;         // Levenberg-Marquardt iterations (default 15)
  // Levenberg-Marquardt stops after the iteration that passes this much CPU time since the fit
  // began (seed stages included), keeping its best point; s, default 480 (0: no limit), so a fit
  // with its final replay and covariance stays within 10 CPU minutes.
  double max_cpu_seconds = 480;
  double function_tolerance = 1e-4;
  // A parameter whose spec's lower bound is 0 is fitted over [fit_floor * upper, upper].
  double fit_floor = 1e-3;
  // A backend that refuses too few substeps for a stiffness (Simbody's stability check) is
  // retried with the substeps it asks for; the fitted set keeps the smallest stable count.
  bool auto_substeps = true;
  ReplayOptions replay = EquilibriumReplay();

  bool IsValid(std::string* why) const;
};

struct FittedParameter {
  std::string name, unit;
  double before = 0, after = 0;
  double std_dev = 0;  // from ceres::Covariance, in the parameter's unit (NaN if rank deficient)
};

// One stage of the fit and what it gained, in Ceres's cost (1/2 sum of Huber-weighted squared
// marker errors, mm^2), so the stages' gains add up to the whole fit's.
struct StageReport {
  std::string name;          // "grid", "compass" or "levenberg-marquardt"
  int simulations = 0;       // protocol replays the stage made
  double cost_before = 0, cost_after = 0;
  double rmse_after_mm = 0;  // marker RMSE at the stage's result
  double share = 0;          // (cost_before - cost_after) / (start cost - fitted cost), 0 if no gain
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
  std::vector<StageReport> stages;  // in order, the stages that ran
  double start_cost = 0, fitted_cost = 0;  // Ceres's cost at the start and of the written set
  // Ceres's Levenberg-Marquardt (Solver::Summary): its cost before and after, and its steps.
  double lm_initial_cost = 0, lm_final_cost = 0;
  int lm_successful_steps = 0, lm_unsuccessful_steps = 0;
  // ceres::Covariance of ln(value) of the fitted parameters (in `parameters`' order), scaled by
  // the residual variance; empty if Ceres found it rank deficient.
  std::vector<std::vector<double>> covariance;
  HoldStats hold;        // the holds of the written set's replay
  ReplayOptions replay;  // how the protocol was replayed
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
                                 const ReplayOptions& options = {}, HoldStats* stats = nullptr);


// One line for a fitted set's YAML provenance: the replay, the RMSE, each stage's simulations and
// gain, Ceres's iterations and final cost, and the standard deviations and correlations of the
// fitted values from Ceres's covariance.
std::string CalibrationSummary(const CalibrationReport& report);

// "hold 60 steps", or "equilibrium hold: nodes < 0.01 mm/s for 3 steps, 60-3000 steps".
std::string DescribeReplay(const ReplayOptions& replay);

}  // namespace rb

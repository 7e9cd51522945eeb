#pragma once
// Replaying a measurement protocol on a tissue backend the way the task would: grasp the nodes
// within the task's capture radius of the grasp point (in flat-sheet coordinates, so the set does
// not change with the parameters), move the tip in task-sized env steps to
// each recorded displacement, hold it there (a fixed number of env steps, or until the sheet is at
// rest: a quasi-static equilibrium to a tolerance), and read the markers by bilinear
// interpolation of the node positions at their flat-sheet coordinates.
#include <string>
#include <vector>

#include "retractbench/backends/tissue.h"
#include "retractbench/calibrate/measurements.h"

namespace rb {

struct ReplayOptions {
  // Env steps held at each displacement before reading the markers (default 60); with an
  // equilibrium tolerance, the fewest held.
  int hold_steps = 60;
  // > 0: an equilibrium hold. After hold_steps, keep holding until the fastest node has moved
  // slower than this for quiet_steps consecutive env steps (speed from consecutive positions, so
  // any backend works), at most max_hold_steps in all; mm/s, default 0 (a fixed hold). A fixed
  // hold reads a transient whose phase changes with the parameters (a kinked, noisy cost); an
  // equilibrium is a smooth function of them wherever the contact set does not change.
  double equilibrium_speed_mm_s = 0;
  int quiet_steps = 3;          // consecutive slow steps that count as rest (default 3)
  int max_hold_steps = 3000;    // cap on an equilibrium hold, env steps (default 3000)

  bool equilibrium() const { return equilibrium_speed_mm_s > 0; }
  bool IsValid(std::string* why) const;
};

// What the holds of one replay did (a fixed hold fills readings and held_steps only).
struct HoldStats {
  int readings = 0;            // displacements held
  int capped = 0;              // of those, stopped by max_hold_steps before reaching rest
  long held_steps = 0;         // env steps held in all
  double max_final_speed_mm_s = 0;  // the fastest node's speed at the worst reading, mm/s
};

// Marker positions in the file's order: rest, then grasp by grasp, step by step, marker by marker.
using MarkerPositions = std::vector<Eigen::Vector3d>;

// Runs from the backend's rest state (restored before each grasp). If `shapes` is given it
// receives the node positions at each reading after the rest one (grasp by grasp, step by step).
// If `stats` is given it receives what the holds did.
MarkerPositions ReplayProtocol(TissueBackend& backend, const Scene& scene,
                               const PhantomMeasurements& protocol, const ReplayOptions& options = {},
                               std::vector<std::vector<Eigen::Vector3d>>* shapes = nullptr,
                               HoldStats* stats = nullptr);

// Holds the tip at `tip` as `options` says (a fixed or an equilibrium hold), adding to *stats.
void HoldTip(TissueBackend& backend, const Eigen::Vector3d& tip, const ReplayOptions& options, HoldStats* stats);

// Bilinear interpolation of node positions x on the lattice at a flat-sheet point (m).
Eigen::Vector3d InterpolateLattice(const FlapLattice& lattice, const std::vector<Eigen::Vector3d>& x,
                                   const Eigen::Vector2d& material);

// The measured positions flattened in the same order as MarkerPositions.
MarkerPositions MeasuredPositions(const PhantomMeasurements& m);

// Which of those positions count, in the same order: during a grasp, markers within
// `occlusion_mm` (flat-sheet distance) of the grasp point are left out. Under a grasper's jaws a
// stereo tracker cannot see them, and in the models they measure how the grasp is discretised
// (which nodes fall inside the capture radius on a given grid), not the tissue.
std::vector<char> VisibleMarkers(const PhantomMeasurements& m, double occlusion_mm);

// The protocol's measurements with every marker position replaced by `simulated` (in
// MeasuredPositions' order), as a backend's replay to write in the measurement format: metadata
// name the backend, noise 0. Throws rb::Error if `simulated` does not match the protocol.
PhantomMeasurements WithSimulatedMarkers(const PhantomMeasurements& protocol,
                                         const MarkerPositions& simulated, const std::string& backend);

struct MarkerErrors {
  double overall_mm = 0;                // RMSE over every visible marker position, mm
  double rest_mm = 0;                   // rest markers only
  std::vector<double> per_grasp_mm;     // each grasp's steps
};
MarkerErrors CompareMarkers(const PhantomMeasurements& m, const MarkerPositions& simulated,
                            const std::vector<char>& visible);

}  // namespace rb

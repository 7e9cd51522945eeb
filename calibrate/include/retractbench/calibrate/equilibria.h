#pragma once
// Is the phantom reference's answer unique? A thin sheet pushed sideways can buckle, and past a
// buckle more than one equilibrium may exist: the quasi-static FEM follows one branch, a dynamic
// backend may land on another, and a calibration then fits a difference that no parameter can
// remove. CompareEquilibria replays the protocol on a backend and, at every step, re-solves the
// phantom's FEM starting from the backend's deformed shape instead of the FEM's own previous
// step. If the two FEM solutions differ, both are equilibria of the same reference, and the
// distance between them bounds how closely any model can be asked to match that step
// (docs/calibration.md, "Is the reference unique?").
#include <string>
#include <vector>

#include "retractbench/backends/tissue.h"
#include "retractbench/calibrate/phantom.h"
#include "retractbench/calibrate/replay.h"

namespace rb {

struct EquilibriumCheckOptions {
  PhantomOptions phantom;      // the reference's material and grid (noise is not used)
  ReplayOptions replay;        // how the backend is driven, as in calibration
  double occlusion_mm = 6.0;   // markers this close to the grasp point are left out, mm
  std::vector<int> grasps;     // protocol grasp indices to check; empty: all

  bool IsValid(std::string* why) const;
};

struct EquilibriumComparison {
  int grasp = 0;                      // index into the protocol's grasp points
  int step = 0;                       // 0-based displacement step
  Eigen::Vector3d displacement;       // m, the tip's displacement from its rest position
  double continued_energy = 0;        // J, the FEM's equilibrium continued from its last step
  double restarted_energy = 0;        // J, the FEM's equilibrium started from the backend's shape
  int restarted_iterations = 0;       // Newton iterations of the restart
  double continued_vs_restarted_mm = 0;  // RMS over the visible markers between the two, mm
  double backend_vs_continued_mm = 0;    // the backend's markers against each, mm
  double backend_vs_restarted_mm = 0;
};

// One row per checked grasp step, in protocol order (repeated grasp indices count once). Throws rb::Error if a grasp index is out of
// range or an FEM solve does not converge.
std::vector<EquilibriumComparison> CompareEquilibria(const Scene& scene, const PhantomProtocol& protocol,
                                                     TissueBackend& backend,
                                                     const EquilibriumCheckOptions& options = {});

}  // namespace rb

#pragma once
// The synthetic phantom: the retraction protocol and the independent shell-FEM reference that
// turns it into marker measurements (docs/calibration.md). No code is shared with the tissue
// backends being calibrated; only the scene's geometry (flap extent, kidney, tumour, target).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "retractbench/backends/scene.h"
#include "retractbench/calibrate/measurements.h"
#include "retractbench/calibrate/shell_fem.h"

namespace rb {

struct PhantomProtocol {
  std::vector<Eigen::Vector2d> grasp_points;  // top view, m
  int steps = 4;                 // displacements per grasp point
  double step_length = 5e-3;     // m between displacements, toward the scene target
  std::vector<Eigen::Vector2d> markers;       // flat-sheet coordinates, m
};

// Four grasp points (over the tumour, beside it, near a free corner, near the attachment), four
// 5 mm steps each toward the target, and a 5 x 5 marker grid inset 5 mm from the flap's edges.
PhantomProtocol DefaultPhantomProtocol(const Scene& scene);

struct PhantomOptions {
  ShellMaterial material;        // E, nu; density and thickness are taken from the scene
  ShellFemOptions fem;
  double element_size = 2.5e-3;  // m, target grid spacing (the grid fits the flap exactly)
  double max_increment = 2.5e-3; // m, largest tip move per equilibrium solve
  // An increment the FEM cannot solve (it would fold a bending stencil, or Newton stalls) is
  // retried from the last equilibrium as two halves, each halved again if it fails, this deep.
  int max_halvings = 5;          // 1: a 2.5 mm increment down to 0.08 mm
  double noise_sigma = 0.5e-3;   // m, Gaussian tracking noise per axis (0: exact)
  std::uint64_t seed = 1;

  bool IsValid(std::string* why) const;
};

// The stress-free, cast-in-place shape: the flap's mid-surface half a thickness above kidney and
// tumour, sloping down at 1.5 beyond the kidney's top-view outline (the scene's draped shape,
// docs/backends.md), at top-view point (x, y).
double CastHeight(const Scene& scene, double x, double y);

// The pieces SynthesizePhantom is made of, for tools that need the FEM itself (equilibria.h).
// The phantom FEM: the flap cast in place, kidney and tumour as obstacles, the attachment edge
// pinned, solved to rest. Throws rb::Error if the scene is unsupported or the FEM fails to converge.
ShellFem MakePhantomFem(const Scene& scene, const PhantomOptions& options);
// Solve() that throws rb::Error naming `what` unless it converged.
void SolvePhantom(ShellFem& fem, const std::string& what);
// The FEM nodes within the capture radius (flat-sheet distance) of a grasp point (m); not empty.
std::vector<int> PhantomGraspNodes(const ShellFem& fem, const Eigen::Vector2d& point, double capture_radius);
// Moves the grasped nodes (prescribed to rest + displacement) from displacement `from` to `to`
// (m) and solves; if the FEM cannot solve that, returns to the equilibrium at `from` and takes the
// move as two halves, each halved again if it fails, `halvings` deep (then throws rb::Error).
// Returns the number of solves that converged (1 if no halving was needed).
int MovePhantomGrasp(ShellFem& fem, const std::vector<Eigen::Vector3d>& rest, const std::vector<int>& grasped,
                     const Eigen::Vector3d& from, const Eigen::Vector3d& to, int halvings);
// One grasp of the protocol from `rest`: the grasped nodes are carried in increments of at most
// options.max_increment towards the scene target (MovePhantomGrasp, options.max_halvings deep);
// at_step(k) is called at each step's equilibrium (the FEM then holds it). Returns the displacements (m); frees the grasp at the end.
std::vector<Eigen::Vector3d> RunPhantomGrasp(ShellFem& fem, const std::vector<Eigen::Vector3d>& rest,
                                             const Scene& scene, const PhantomProtocol& protocol,
                                             const PhantomOptions& options, const Eigen::Vector2d& point,
                                             const std::function<void(int step)>& at_step);

// Runs the protocol on the FEM and returns its marker positions (plus noise).
PhantomMeasurements SynthesizePhantom(const Scene& scene, const PhantomProtocol& protocol,
                                      const PhantomOptions& options, const std::string& generator);

}  // namespace rb

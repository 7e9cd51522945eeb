#pragma once
// The tissue backend interface: the fat flap and its rigid surroundings (kidney, tumour) in one
// physics engine. A backend is built from a scene and its parameters, settles once to its rest
// shape, and then is stepped one environment step at a time with the grasped nodes carried by
// the tool tip. Everything measured from node positions (strain, surface distance) is done by
// flap.h on top of positions(), so every backend is measured the same way.
//
// To add a backend: implement this interface in backends/<name>/, publish its ParameterSpecs,
// and add one entry to the table in backends/registry.cpp. The conformance suite in
// tests/backends/ then runs on it automatically (docs/backends.md).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "retractbench/backends/flap.h"
#include "retractbench/backends/parameters.h"
#include "retractbench/backends/scene.h"

namespace rb {

// A full snapshot of a backend's dynamic state. Restoring it and stepping reproduces the same
// numbers bit for bit.
struct TissueState {
  std::vector<Eigen::Vector3d> x;          // node positions, m
  std::vector<Eigen::Vector3d> v;          // node velocities, m/s
  std::vector<int> grasped;                // grasped node indices (ascending)
  std::vector<Eigen::Vector3d> offsets;    // grasped node position minus tip, m
  double time = 0;                         // s of simulated time since rest
};

// Throws rb::Error ("<backend>: cannot restore ...") unless `state` fits `lattice`: one position
// and velocity per node, one offset per grasped node, grasped nodes in range and not pinned.
void CheckRestorable(const TissueState& state, const FlapLattice& lattice, const std::string& backend);

struct SettleReport {
  double simulated_s = 0;      // simulated time to reach rest
  double wall_s = 0;           // wall-clock time spent
  double kinetic_energy = 0;   // J, at the end
  int steps = 0;
};

class TissueBackend;

// Settle() for a backend that settles by stepping from where it is (xpbd, bullet): environment
// steps with nothing grasped until at least `min_s` of simulated time has passed and then the
// kinetic energy stays below `ke_rest` (J) for 30 consecutive steps, or until `max_s` (s). The end
// state with zero velocities and time 0 is the rest state: written to *rest and restored.
SettleReport SettleByStepping(TissueBackend& backend, double ke_rest, double min_s, double max_s,
                              TissueState* rest);

class TissueBackend {
 public:
  virtual ~TissueBackend() = default;

  virtual std::string name() const = 0;
  virtual const FlapLattice& lattice() const = 0;
  virtual const Parameters& parameters() const = 0;
  // Simulated time covered by one environment step, s.
  virtual double step_duration() const = 0;

  // Runs the flap from its draped guess to rest under gravity, and remembers that rest state.
  virtual SettleReport Settle() = 0;
  virtual const TissueState& rest_state() const = 0;

  virtual TissueState Save() const = 0;
  virtual void Restore(const TissueState& state) = 0;

  // Grasps `nodes` (not pinned ones) with the tip at `tip`: from now on they keep their offset to
  // the tip and move with it. Release returns them to the dynamics.
  virtual void Grasp(const std::vector<int>& nodes, const Eigen::Vector3d& tip) = 0;
  virtual void Release() = 0;
  virtual const std::vector<int>& grasped() const = 0;

  // Advances one environment step with the tip moving (linearly over the step) to `tip`.
  virtual void Step(const Eigen::Vector3d& tip) = 0;

  virtual const std::vector<Eigen::Vector3d>& positions() const = 0;
  virtual double KineticEnergy() const = 0;  // J, of the free nodes
};

// Backend registry: the names, their parameter specs and a factory. The factory builds and
// settles the backend (the rest shape is computed once per backend instance).
std::vector<std::string> BackendNames();
std::vector<ParameterSpec> BackendParameterSpecs(const std::string& name);
// data/calibration/<name>.yaml
std::filesystem::path DefaultParametersPath(const std::string& name);
Parameters LoadBackendParameters(const std::string& name, const std::filesystem::path& path);
std::unique_ptr<TissueBackend> MakeBackend(const std::string& name, const Scene& scene,
                                           const Parameters& parameters);
// The same with the shipped parameters of that backend.
std::unique_ptr<TissueBackend> MakeBackend(const std::string& name, const Scene& scene);

}  // namespace rb

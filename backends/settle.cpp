#include <chrono>

#include "retractbench/backends/tissue.h"

namespace rb {

SettleReport SettleByStepping(TissueBackend& backend, double ke_rest, double min_s, double max_s,
                              TissueState* rest) {
  const auto t0 = std::chrono::steady_clock::now();
  SettleReport r;
  const int max_steps = static_cast<int>(max_s / backend.step_duration());
  const int min_steps = static_cast<int>(min_s / backend.step_duration());
  int quiet = 0;
  const Eigen::Vector3d no_tip = Eigen::Vector3d::Zero();
  for (r.steps = 0; r.steps < max_steps && quiet < 30; ++r.steps) {
    backend.Step(no_tip);
    quiet = (r.steps >= min_steps && backend.KineticEnergy() < ke_rest) ? quiet + 1 : 0;
  }
  r.simulated_s = r.steps * backend.step_duration();
  r.kinetic_energy = backend.KineticEnergy();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  *rest = backend.Save();
  rest->v.assign(rest->x.size(), Eigen::Vector3d::Zero());
  rest->time = 0;
  backend.Restore(*rest);
  return r;
}

}  // namespace rb

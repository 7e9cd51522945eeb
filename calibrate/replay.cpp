#include "retractbench/calibrate/replay.h"

#include <algorithm>
#include <cmath>

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool ReplayOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "hold_steps", hold_steps, 0, 100000) &&
         valid::InRange(why, "equilibrium_speed_mm_s", equilibrium_speed_mm_s, 0.0, 1e6) &&
         valid::InRange(why, "quiet_steps", quiet_steps, 1, 100000) &&
         valid::That(why, max_hold_steps >= 0 && max_hold_steps <= 1'000'000 && (max_hold_steps >= hold_steps || !equilibrium()),
                     "max_hold_steps", "hold_steps <= max_hold_steps <= 1000000 (equilibrium hold), got " +
                         valid::Shown(max_hold_steps) + " with hold_steps " + valid::Shown(hold_steps));
}

void HoldTip(TissueBackend& backend, const Eigen::Vector3d& tip, const ReplayOptions& options, HoldStats* stats) {
  if (!options.equilibrium()) {
    for (int s = 0; s < options.hold_steps; ++s) backend.Step(tip);
    if (stats) {
      ++stats->readings;
      stats->held_steps += options.hold_steps;
    }
    return;
  }
  // The fastest node's speed over the last env step (pinned and grasped nodes move with the tip,
  // which is still, so every node counts), mm/s.
  std::vector<Eigen::Vector3d> before = backend.positions();
  const double to_mm_s = 1e3 / backend.step_duration();
  int quiet = 0, steps = 0;
  double speed = 0;
  while (steps < options.max_hold_steps) {
    backend.Step(tip);
    ++steps;
    const std::vector<Eigen::Vector3d>& now = backend.positions();
    double moved = 0;
    for (size_t i = 0; i < now.size(); ++i) moved = std::max(moved, (now[i] - before[i]).squaredNorm());
    speed = std::sqrt(moved) * to_mm_s;
    before = now;
    quiet = speed < options.equilibrium_speed_mm_s ? quiet + 1 : 0;
    if (steps >= options.hold_steps && quiet >= options.quiet_steps) break;
  }
  if (stats) {
    ++stats->readings;
    stats->held_steps += steps;
    stats->capped += quiet < options.quiet_steps ? 1 : 0;
    stats->max_final_speed_mm_s = std::max(stats->max_final_speed_mm_s, speed);
  }
}

Eigen::Vector3d InterpolateLattice(const FlapLattice& L, const std::vector<Eigen::Vector3d>& x,
                                   const Eigen::Vector2d& material) {
  const Eigen::Vector3d& lo = L.material.front();
  const Eigen::Vector3d& hi = L.material.back();
  const double fu = std::clamp((material.x() - lo.x()) / (hi.x() - lo.x()) * (L.nx - 1), 0.0, L.nx - 1.0);
  const double fv = std::clamp((material.y() - lo.y()) / (hi.y() - lo.y()) * (L.ny - 1), 0.0, L.ny - 1.0);
  const int iu = std::min(static_cast<int>(fu), L.nx - 2), iv = std::min(static_cast<int>(fv), L.ny - 2);
  const double s = fu - iu, t = fv - iv;
  return (1 - s) * (1 - t) * x[L.Index(iu, iv)] + s * (1 - t) * x[L.Index(iu + 1, iv)] +
         (1 - s) * t * x[L.Index(iu, iv + 1)] + s * t * x[L.Index(iu + 1, iv + 1)];
}

MarkerPositions ReplayProtocol(TissueBackend& backend, const Scene& scene,
                               const PhantomMeasurements& protocol, const ReplayOptions& options,
                               std::vector<std::vector<Eigen::Vector3d>>* shapes, HoldStats* stats) {
  CheckValid(options, "calibrate: replay");
  CheckAgainstScene(protocol, scene);
  const FlapLattice& L = backend.lattice();
  MarkerPositions out;
  auto read = [&] {
    for (const Eigen::Vector2d& m : protocol.layout) out.push_back(InterpolateLattice(L, backend.positions(), m));
  };
  backend.Restore(backend.rest_state());
  read();
  const TissueState rest = backend.rest_state();
  for (const GraspTrial& g : protocol.grasps) {
    backend.Restore(rest);
    const Eigen::Vector3d tip0 = InterpolateLattice(L, rest.x, g.point);
    // The grasped set by flat-sheet distance (as the FEM phantom does), not by distance to the
    // rest surface: the latter changes with the parameters being fitted, which made the cost
    // jump and stalled Levenberg-Marquardt far from the optimum.
    std::vector<int> nodes;
    for (int i = 0; i < L.size(); ++i)
      if (!L.is_pinned[i] && (L.material[i].head<2>() - g.point).norm() <= scene.task.capture_radius) nodes.push_back(i);
    if (nodes.empty()) throw Error("calibrate: no node within the capture radius of a grasp point");
    backend.Grasp(nodes, tip0);
    Eigen::Vector3d tip = tip0;
    for (const Eigen::Vector3d& d : g.displacement) {
      const Eigen::Vector3d to = tip0 + d, from = tip;
      // Task-sized moves: at most step_mm per axis per env step, as the agent's actions.
      const int steps = std::max(1, static_cast<int>(std::ceil((to - from).cwiseAbs().maxCoeff() / scene.task.step - 1e-9)));
      for (int s = 1; s <= steps; ++s) {
        tip = from + (to - from) * (static_cast<double>(s) / steps);
        backend.Step(tip);
      }
      HoldTip(backend, tip, options, stats);
      read();
      if (shapes) shapes->push_back(backend.positions());
    }
    backend.Release();
  }
  backend.Restore(rest);
  return out;
}

MarkerPositions MeasuredPositions(const PhantomMeasurements& m) {
  MarkerPositions out = m.rest;
  for (const GraspTrial& g : m.grasps)
    for (const auto& step : g.markers) out.insert(out.end(), step.begin(), step.end());
  return out;
}

std::vector<char> VisibleMarkers(const PhantomMeasurements& m, double occlusion_mm) {
  std::vector<char> visible(m.rest.size(), 1);
  for (const GraspTrial& g : m.grasps) {
    for (size_t step = 0; step < g.markers.size(); ++step) {
      for (const Eigen::Vector2d& at : m.layout) visible.push_back((at - g.point).norm() * 1e3 > occlusion_mm);
    }
  }
  return visible;
}

MarkerErrors CompareMarkers(const PhantomMeasurements& m, const MarkerPositions& sim,
                            const std::vector<char>& visible) {
  const MarkerPositions meas = MeasuredPositions(m);
  if (sim.size() != meas.size() || visible.size() != meas.size()) {
    throw Error("calibrate: simulated and measured marker counts differ");
  }
  auto rmse = [&](size_t a, size_t b) {
    double s = 0;
    size_t count = 0;
    for (size_t i = a; i < b; ++i) {
      if (!visible[i]) continue;
      s += (sim[i] - meas[i]).squaredNorm();
      ++count;
    }
    return count > 0 ? std::sqrt(s / count) * 1e3 : 0.0;
  };
  MarkerErrors e;
  e.overall_mm = rmse(0, sim.size());
  e.rest_mm = rmse(0, m.rest.size());
  size_t at = m.rest.size();
  for (const GraspTrial& g : m.grasps) {
    const size_t n = g.markers.size() * m.layout.size();
    e.per_grasp_mm.push_back(rmse(at, at + n));
    at += n;
  }
  return e;
}

PhantomMeasurements WithSimulatedMarkers(const PhantomMeasurements& protocol,
                                         const MarkerPositions& simulated, const std::string& backend) {
  if (simulated.size() != static_cast<size_t>(protocol.num_positions())) {
    throw Error("replay of " + backend + ": " + std::to_string(simulated.size()) + " marker positions, expected " +
                std::to_string(protocol.num_positions()) + " (the protocol's)");
  }
  PhantomMeasurements replay = protocol;
  size_t at = 0;
  for (Eigen::Vector3d& p : replay.rest) p = simulated[at++];
  for (GraspTrial& g : replay.grasps)
    for (auto& step : g.markers)
      for (Eigen::Vector3d& p : step) p = simulated[at++];
  replay.metadata.generator = "retractbench calibrate --backend " + backend + " (replay with the fitted parameters)";
  replay.metadata.seed.clear();
  replay.metadata.model = backend + " backend";
  replay.metadata.noise_sigma_mm = 0;
  return replay;
}

}  // namespace rb

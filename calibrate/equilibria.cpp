#include "retractbench/calibrate/equilibria.h"

#include <algorithm>
#include <cmath>

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool EquilibriumCheckOptions::IsValid(std::string* why) const {
  std::string inner;
  if (!phantom.IsValid(&inner)) {
    *why = "phantom." + inner;
    return false;
  }
  if (!replay.IsValid(&inner)) {
    *why = "replay." + inner;
    return false;
  }
  for (int g : grasps)
    if (!valid::InRange(why, "grasps", g, 0, 1'000'000)) return false;
  return valid::InRange(why, "occlusion_mm", occlusion_mm, 0.0, 1000.0);
}
namespace {

// RMS distance (mm) between two marker sets over the markers not hidden by the grasp.
double VisibleRms(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                  const std::vector<Eigen::Vector2d>& layout, const Eigen::Vector2d& grasp_point,
                  double occlusion_mm) {
  double sum = 0;
  int count = 0;
  for (size_t i = 0; i < layout.size(); ++i) {
    if ((layout[i] - grasp_point).norm() * 1e3 <= occlusion_mm) continue;
    sum += (a[i] - b[i]).squaredNorm();
    ++count;
  }
  return count > 0 ? std::sqrt(sum / count) * 1e3 : 0.0;
}

std::vector<Eigen::Vector3d> Markers(const ShellFem& fem, const std::vector<Eigen::Vector2d>& layout) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector2d& m : layout) out.push_back(fem.Interpolate(m));
  return out;
}

}  // namespace

std::vector<EquilibriumComparison> CompareEquilibria(const Scene& scene, const PhantomProtocol& protocol,
                                                     TissueBackend& backend,
                                                     const EquilibriumCheckOptions& options) {
  CheckValid(options, "equilibria");
  std::vector<int> grasps = options.grasps;
  if (grasps.empty())
    for (size_t g = 0; g < protocol.grasp_points.size(); ++g) grasps.push_back(static_cast<int>(g));
  std::sort(grasps.begin(), grasps.end());
  grasps.erase(std::unique(grasps.begin(), grasps.end()), grasps.end());
  for (int g : grasps) {
    if (g < 0 || g >= static_cast<int>(protocol.grasp_points.size())) {
      throw Error("phantom equilibria: grasp " + std::to_string(g) + " out of range (the protocol has " +
                  std::to_string(protocol.grasp_points.size()) + " grasp points)");
    }
  }
  ShellFem fem = MakePhantomFem(scene, options.phantom);
  const std::vector<Eigen::Vector3d> rest = fem.positions();

  // The reference's own path, noise-free: the positions at every step, and the protocol (as a
  // measurement set) that the backend replays.
  PhantomMeasurements path;
  path.layout = protocol.markers;
  path.rest = Markers(fem, protocol.markers);
  std::vector<std::vector<std::vector<Eigen::Vector3d>>> continued(grasps.size());
  std::vector<std::vector<double>> continued_energy(grasps.size());
  for (size_t j = 0; j < grasps.size(); ++j) {
    GraspTrial trial;
    trial.point = protocol.grasp_points[grasps[j]];
    trial.displacement = RunPhantomGrasp(fem, rest, scene, protocol, options.phantom, trial.point, [&](int) {
      trial.markers.push_back(Markers(fem, protocol.markers));
      continued[j].push_back(fem.positions());
      continued_energy[j].push_back(fem.Energy(fem.positions()));
    });
    path.grasps.push_back(std::move(trial));
  }
  std::vector<std::vector<Eigen::Vector3d>> shapes;
  const MarkerPositions simulated = ReplayProtocol(backend, scene, path, options.replay, &shapes);

  std::vector<EquilibriumComparison> rows;
  const FlapLattice& lattice = backend.lattice();
  size_t reading = 0;
  for (size_t j = 0; j < grasps.size(); ++j) {
    const GraspTrial& trial = path.grasps[j];
    const std::vector<int> grasped = PhantomGraspNodes(fem, trial.point, scene.task.capture_radius);
    for (int i : grasped) fem.Fix(i, rest[i]);
    for (size_t k = 0; k < trial.displacement.size(); ++k, ++reading) {
      // The backend's shape mapped onto the FEM grid by flat-sheet coordinates; pinned and
      // grasped nodes where the reference prescribes them.
      const std::vector<Eigen::Vector3d>& own = continued[j][k];
      std::vector<Eigen::Vector3d> start(fem.size());
      for (int i = 0; i < fem.size(); ++i) {
        start[i] = fem.fixed(i) ? Eigen::Vector3d(rest[i]) : InterpolateLattice(lattice, shapes[reading], fem.Material(i));
      }
      for (int i : grasped) start[i] = own[i];
      fem.set_positions(start);
      const ShellSolveReport report = fem.Solve();
      if (!report.converged) {
        throw Error("phantom equilibria: the FEM restarted from the " + backend.name() + " shape did not converge (grasp " +
                    std::to_string(grasps[j]) + ", step " + std::to_string(k + 1) + ")");
      }
      const std::vector<Eigen::Vector3d> restarted = Markers(fem, protocol.markers);
      const std::vector<Eigen::Vector3d> from_backend(simulated.begin() + (1 + reading) * protocol.markers.size(),
                                                      simulated.begin() + (2 + reading) * protocol.markers.size());
      EquilibriumComparison row;
      row.grasp = grasps[j];
      row.step = static_cast<int>(k);
      row.displacement = trial.displacement[k];
      row.continued_energy = continued_energy[j][k];
      row.restarted_energy = report.energy;
      row.restarted_iterations = report.iterations;
      row.continued_vs_restarted_mm = VisibleRms(trial.markers[k], restarted, protocol.markers, trial.point, options.occlusion_mm);
      row.backend_vs_continued_mm = VisibleRms(from_backend, trial.markers[k], protocol.markers, trial.point, options.occlusion_mm);
      row.backend_vs_restarted_mm = VisibleRms(from_backend, restarted, protocol.markers, trial.point, options.occlusion_mm);
      rows.push_back(row);
    }
    for (int i : grasped) fem.Free(i);
  }
  return rows;
}

}  // namespace rb

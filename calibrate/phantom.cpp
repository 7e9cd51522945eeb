#include "retractbench/calibrate/phantom.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool PhantomOptions::IsValid(std::string* why) const {
  std::string inner;
  if (!material.IsValid(&inner)) {
    *why = "material." + inner;
    return false;
  }
  if (!fem.IsValid(&inner)) {
    *why = "fem." + inner;
    return false;
  }
  return valid::Positive(why, "element_size", element_size, 0.1) &&
         valid::Positive(why, "max_increment", max_increment, 0.1) &&
         valid::InRange(why, "max_halvings", max_halvings, 0, 20) &&
         valid::InRange(why, "noise_sigma", noise_sigma, 0.0, 0.1);
}

PhantomProtocol DefaultPhantomProtocol(const Scene& scene) {
  PhantomProtocol p;
  p.grasp_points = {{15e-3, 0}, {25e-3, 15e-3}, {38e-3, -22e-3}, {0, -10e-3}};
  const FatFlap& f = scene.fat;
  const double inset = 5e-3;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i)
      p.markers.emplace_back(f.x_min + inset + i * (f.x_max - f.x_min - 2 * inset) / 4,
                             f.y_min + inset + j * (f.y_max - f.y_min - 2 * inset) / 4);
  return p;
}

double CastHeight(const Scene& s, double x, double y) {
  const double clearance = 0.5 * s.fat.thickness;
  const Eigen::Vector3d c = s.kidney.centre;
  const Eigen::Vector3d r = s.kidney.semi_axes.array() + clearance;
  const double u = (x - c.x()) / r.x(), v = (y - c.y()) / r.y(), rho = std::hypot(u, v);
  double z = rho < 1 ? c.z() + r.z() * std::sqrt(1 - rho * rho)
                     : c.z() - 1.5 * (rho - 1) * std::min(r.x(), r.y());
  const double dx = x - s.tumour.centre.x(), dy = y - s.tumour.centre.y();
  const double rt = s.tumour.radius + clearance;
  if (dx * dx + dy * dy < rt * rt) z = std::max(z, s.tumour.centre.z() + std::sqrt(rt * rt - dx * dx - dy * dy));
  return z;
}

ShellFem MakePhantomFem(const Scene& scene, const PhantomOptions& options) {
  CheckValid(options, "phantom");
  const FatFlap& f = scene.fat;
  if (f.attachment != Edge::kXMin) throw Error("phantom synthesize: only an x_min attachment is supported");
  const int nu = std::max(3, static_cast<int>(std::lround((f.x_max - f.x_min) / options.element_size)) + 1);
  const int nv = std::max(3, static_cast<int>(std::lround((f.y_max - f.y_min) / options.element_size)) + 1);
  std::vector<Eigen::Vector3d> reference(nu * nv);
  for (int iv = 0; iv < nv; ++iv) {
    for (int iu = 0; iu < nu; ++iu) {
      const double x = f.x_min + iu * (f.x_max - f.x_min) / (nu - 1);
      const double y = f.y_min + iv * (f.y_max - f.y_min) / (nv - 1);
      reference[iv * nu + iu] = {x, y, CastHeight(scene, x, y)};
    }
  }
  ShellMaterial material = options.material;
  material.density = f.density;
  material.thickness = f.thickness;
  ShellFem fem(nu, nv, {f.x_min, f.y_min}, {f.x_max, f.y_max}, reference, material, options.fem);
  fem.AddObstacle(scene.kidney);
  fem.AddObstacle(scene.tumour);
  for (int iv = 0; iv < nv; ++iv) fem.Fix(fem.Index(0, iv), reference[fem.Index(0, iv)]);
  SolvePhantom(fem, "rest");
  return fem;
}

namespace {
std::string Failure(const std::string& what, const ShellSolveReport& r) {
  return "phantom synthesize: the FEM did not converge (" + what + ", " + std::to_string(r.iterations) +
         " iterations, largest residual force " + std::to_string(r.max_force * 1e6) + " uN: " + r.failure + ")";
}
}  // namespace

int MovePhantomGrasp(ShellFem& fem, const std::vector<Eigen::Vector3d>& rest, const std::vector<int>& grasped,
                     const Eigen::Vector3d& from, const Eigen::Vector3d& to, int halvings) {
  const std::vector<Eigen::Vector3d> start = fem.positions();
  for (int i : grasped) fem.Fix(i, rest[i] + to);
  const ShellSolveReport r = fem.Solve();
  if (r.converged) return 1;
  if (halvings == 0) throw Error(Failure("retraction, after halving the increment", r));
  fem.set_positions(start);
  const Eigen::Vector3d mid = 0.5 * (from + to);
  return MovePhantomGrasp(fem, rest, grasped, from, mid, halvings - 1) +
         MovePhantomGrasp(fem, rest, grasped, mid, to, halvings - 1);
}

void SolvePhantom(ShellFem& fem, const std::string& what) {
  const ShellSolveReport r = fem.Solve();
  if (!r.converged) throw Error(Failure(what, r));
}

std::vector<int> PhantomGraspNodes(const ShellFem& fem, const Eigen::Vector2d& point, double capture_radius) {
  std::vector<int> grasped;
  for (int i = 0; i < fem.size(); ++i)
    if (!fem.fixed(i) && (fem.Material(i) - point).norm() <= capture_radius) grasped.push_back(i);
  if (grasped.empty()) throw Error("phantom synthesize: no FEM node within the capture radius of a grasp point");
  return grasped;
}

std::vector<Eigen::Vector3d> RunPhantomGrasp(ShellFem& fem, const std::vector<Eigen::Vector3d>& rest,
                                             const Scene& scene, const PhantomProtocol& protocol,
                                             const PhantomOptions& options, const Eigen::Vector2d& point,
                                             const std::function<void(int step)>& at_step) {
  CheckValid(options, "phantom");
  fem.set_positions(rest);
  const Eigen::Vector3d direction = (scene.target - fem.Interpolate(point)).normalized();
  const std::vector<int> grasped = PhantomGraspNodes(fem, point, scene.task.capture_radius);
  std::vector<Eigen::Vector3d> displacements;
  Eigen::Vector3d done = Eigen::Vector3d::Zero();
  for (int k = 0; k < protocol.steps; ++k) {
    const Eigen::Vector3d target = (k + 1) * protocol.step_length * direction;
    const int increments = std::max(1, static_cast<int>(std::ceil((target - done).norm() / options.max_increment - 1e-9)));
    const Eigen::Vector3d from = done;
    for (int s = 1; s <= increments; ++s) {
      const Eigen::Vector3d next = from + (target - from) * (static_cast<double>(s) / increments);
      MovePhantomGrasp(fem, rest, grasped, done, next, options.max_halvings);
      done = next;
    }
    displacements.push_back(target);
    if (at_step) at_step(k);
  }
  for (int i : grasped) fem.Free(i);
  return displacements;
}

PhantomMeasurements SynthesizePhantom(const Scene& scene, const PhantomProtocol& protocol,
                                      const PhantomOptions& options, const std::string& generator) {
  ShellFem fem = MakePhantomFem(scene, options);
  const std::vector<Eigen::Vector3d> rest = fem.positions();

  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto markers = [&] {
    std::vector<Eigen::Vector3d> out;
    for (const Eigen::Vector2d& m : protocol.markers) {
      Eigen::Vector3d x = fem.Interpolate(m);
      if (options.noise_sigma > 0)
        for (int c = 0; c < 3; ++c) x[c] += options.noise_sigma * noise(rng);
      out.push_back(x);
    }
    return out;
  };

  PhantomMeasurements m;
  m.layout = protocol.markers;
  m.rest = markers();
  for (const Eigen::Vector2d& point : protocol.grasp_points) {
    GraspTrial trial;
    trial.point = point;
    trial.displacement = RunPhantomGrasp(fem, rest, scene, protocol, options, point,
                                         [&](int) { trial.markers.push_back(markers()); });
    m.grasps.push_back(std::move(trial));
  }
  const ShellMaterial& material = options.material;
  std::ostringstream model;
  model << "shell FEM (compressible Neo-Hookean membrane + Koiter bending, frictionless penalty contact), E = "
        << material.youngs_modulus * 1e-3 << " kPa, nu = " << material.poisson_ratio << ", rho = "
        << scene.fat.density << " kg/m^3, t = " << scene.fat.thickness * 1e3 << " mm, grid " << fem.nu() << " x " << fem.nv();
  m.metadata = {scene.name, generator, std::to_string(options.seed), model.str(), options.noise_sigma * 1e3};
  return m;
}

}  // namespace rb

// rb_bench_backend: times one tissue backend on the default flap and prints one JSON object.
//
//   rb_bench_backend --backend simbody [--set substeps=8 ...] [--seconds 2] [--scene FILE]
//   rb_bench_backend --backend xpbd --xpbd-kernels avx2     # force a SIMD path (xpbd_sheet.h)
//
// Protocol (the same for every backend): build and settle (wall time = settle_s); then repeat
// until --seconds of stepping have passed: restore the rest state, grasp the nodes within the
// capture radius of the node nearest (top view) to the tumour, and retract the tip toward the
// scene target at the task's step per axis for 200 env steps (holding once there). The grasped
// steps/s is steps over the wall time of those Step() calls (and over their CPU time, and for
// the fastest single episode's CPU time). Free steps are env steps with
// nothing grasped, from rest. A developer tool: `retractbench bench env` is the user-facing one.
#include <nlohmann/json.hpp>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>

#include "xpbd/xpbd_tissue.h"
#include "retractbench/backends/geometry.h"
#include "retractbench/backends/tissue.h"
#include "retractbench/common/error.h"

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
// CPU time of this thread, s: on a shared 2-core machine wall time also counts other people's
// work, so rates are reported both ways.
double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

int Run(int argc, char** argv) {
  std::string backend = "xpbd";
  std::filesystem::path scene_path = rb::DefaultScenePath();
  double seconds = 2;
  std::vector<std::pair<std::string, double>> overrides;
  std::string kernels;  // empty: the backend's default (MakeBackend)
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw rb::Error(arg + ": expected a value");
      return argv[++i];
    };
    if (arg == "--backend") {
      backend = value();
    } else if (arg == "--scene") {
      scene_path = value();
    } else if (arg == "--seconds") {
      seconds = std::stod(value());
    } else if (arg == "--xpbd-kernels") {
      kernels = value();
    } else if (arg == "--set") {
      const std::string kv = value();
      const auto eq = kv.find('=');
      if (eq == std::string::npos) throw rb::Error("--set: expected name=value, got " + kv);
      overrides.emplace_back(kv.substr(0, eq), std::stod(kv.substr(eq + 1)));
    } else {
      throw rb::Error("unknown argument '" + arg +
                      "' (expected --backend, --scene, --seconds, --set name=value, --xpbd-kernels name)");
    }
  }
  const rb::Scene scene = rb::LoadScene(scene_path);
  rb::Parameters params = rb::LoadBackendParameters(backend, rb::DefaultParametersPath(backend));
  for (const auto& [name, v] : overrides) params.Set(name, v);

  const auto t0 = Clock::now();
  const double c0 = CpuSeconds();
  std::unique_ptr<rb::TissueBackend> tissue;
  if (kernels.empty()) {
    tissue = rb::MakeBackend(backend, scene, params);
  } else {
    if (backend != "xpbd") throw rb::Error("--xpbd-kernels: only for --backend xpbd");
    rb::XpbdOptions options;
    options.kernels = rb::ParseXpbdKernels(kernels);
    tissue = rb::MakeXpbdTissue(scene, params, options);
    tissue->Settle();
  }
  const double settle_s = Seconds(t0, Clock::now());
  const double settle_cpu_s = CpuSeconds() - c0;
  const rb::FlapLattice& lattice = tissue->lattice();
  const std::vector<Eigen::Vector3d> rest = tissue->positions();

  // Smallest signed distance (negative = penetration) from a node to kidney or tumour, over all
  // nodes and over the free (not pinned) ones.
  double clearance = std::numeric_limits<double>::infinity(), clearance_free = clearance;
  for (int i = 0; i < lattice.size(); ++i) {
    const double d = std::min(rb::SignedDistance(scene.kidney, rest[i]),
                              rb::SignedDistance(scene.tumour, rest[i]));
    clearance = std::min(clearance, d);
    if (!lattice.is_pinned[i]) clearance_free = std::min(clearance_free, d);
  }

  // Grasp point: the node nearest to the tumour in the top view.
  int centre = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < lattice.size(); ++i) {
    const double d = (rest[i] - scene.tumour.centre).head<2>().norm();
    if (d < best) best = d, centre = i;
  }
  std::vector<int> nodes;
  for (int i = 0; i < lattice.size(); ++i) {
    if (!lattice.is_pinned[i] && (rest[i] - rest[centre]).norm() <= scene.task.capture_radius) {
      nodes.push_back(i);
    }
  }

  const int kSteps = 200;
  long grasped_steps = 0;
  double grasped_wall = 0, grasped_cpu = 0, max_strain = 0;
  double best_episode_cpu = std::numeric_limits<double>::infinity();
  while (grasped_wall < seconds) {
    tissue->Restore(tissue->rest_state());
    Eigen::Vector3d tip = rest[centre];
    tissue->Grasp(nodes, tip);
    const auto a = Clock::now();
    const double c = CpuSeconds();
    for (int s = 0; s < kSteps; ++s) {
      const Eigen::Vector3d d = scene.target - tip;
      tip += d.cwiseMax(-scene.task.step).cwiseMin(scene.task.step);
      tissue->Step(tip);
    }
    grasped_wall += Seconds(a, Clock::now());
    grasped_cpu += CpuSeconds() - c;
    best_episode_cpu = std::min(best_episode_cpu, CpuSeconds() - c);
    grasped_steps += kSteps;
    max_strain = std::max(max_strain, rb::MaxStrain(lattice, tissue->positions()));
  }

  tissue->Restore(tissue->rest_state());
  long free_steps = 0;
  const auto b = Clock::now();
  const double c1 = CpuSeconds();
  while (Seconds(b, Clock::now()) < 0.25 * seconds) {
    for (int s = 0; s < 50; ++s) tissue->Step(rest[centre]);
    free_steps += 50;
  }
  const double free_wall = Seconds(b, Clock::now());
  const double free_cpu = CpuSeconds() - c1;

  nlohmann::json j;
  j["backend"] = backend;
  j["nodes"] = lattice.size();
  j["grasped_nodes"] = nodes.size();
  j["step_s"] = tissue->step_duration();
  j["settle_s"] = settle_s;
  j["rest_min_clearance_mm"] = clearance * 1e3;
  j["rest_min_clearance_free_mm"] = clearance_free * 1e3;
  j["settle_cpu_s"] = settle_cpu_s;
  j["grasped_steps_per_s"] = grasped_steps / grasped_wall;
  j["grasped_steps_per_cpu_s"] = grasped_steps / grasped_cpu;
  // The least disturbed episode: on a loaded machine the steadiest figure for comparisons.
  j["grasped_steps_per_cpu_s_best"] = kSteps / best_episode_cpu;
  j["free_steps_per_s"] = free_steps / free_wall;
  j["free_steps_per_cpu_s"] = free_steps / free_cpu;
  j["max_strain_after_retraction"] = max_strain;
  nlohmann::json o = nlohmann::json::object();
  for (const auto& [name, v] : overrides) o[name] = v;
  j["overrides"] = o;
  if (!kernels.empty()) j["xpbd_kernels"] = kernels;
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rb_bench_backend: %s\n", e.what());
    return 1;
  }
}

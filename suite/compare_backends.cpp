#include "retractbench/suite/compare_backends.h"

#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "retractbench/calibrate/replay.h"
#include "retractbench/common/error.h"
#include "retractbench/suite/benchmark.h"
#include "retractbench/task/exposure.h"
#include "retractbench/common/validate.h"

namespace rb {

bool CompareOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "benchmark_grasped_steps", benchmark_grasped_steps, 1, 1'000'000'000);
}
namespace {

using Trajectory = std::vector<std::vector<Eigen::Vector3d>>;  // node positions per step

struct Difference {
  double rms = 0, max = 0;
};

// Node positions `x` of lattice `from` at the flat-sheet points of lattice `to`: the same nodes
// when the lattices match, else bilinear interpolation (a backend may use a coarser lattice, as
// simbody does), so a difference always compares the same pieces of tissue.
std::vector<Eigen::Vector3d> OnLattice(const FlapLattice& from, const std::vector<Eigen::Vector3d>& x,
                                       const FlapLattice& to) {
  if (from.nx == to.nx && from.ny == to.ny) return x;
  std::vector<Eigen::Vector3d> out;
  out.reserve(to.size());
  for (const Eigen::Vector3d& m : to.material) out.push_back(InterpolateLattice(from, x, m.head<2>()));
  return out;
}

Difference Compare(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  Difference d;
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double e = (a[i] - b[i]).norm();
    sum += e * e;
    d.max = std::max(d.max, e);
  }
  d.rms = std::sqrt(sum / a.size());
  return d;
}

Difference Compare(const Trajectory& a, const Trajectory& b) {
  Difference d;
  double sum = 0;
  size_t count = 0;
  const size_t steps = std::min(a.size(), b.size());
  for (size_t s = 0; s < steps; ++s) {
    for (size_t i = 0; i < a[s].size(); ++i) {
      const double e = (a[s][i] - b[s][i]).norm();
      sum += e * e;
      d.max = std::max(d.max, e);
      ++count;
    }
  }
  d.rms = count ? std::sqrt(sum / count) : 0;
  return d;
}

}  // namespace

std::vector<std::pair<std::string, Eigen::Vector3d>> ComparisonCases() {
  return {{"expert", {20e-3, 0, 50e-3}},      {"expert", {0, -20e-3, 55e-3}},
          {"expert", {30e-3, 15e-3, 45e-3}},  {"expert", {-10e-3, 10e-3, 60e-3}},
          {"expert", {40e-3, -25e-3, 50e-3}}, {"attachment", {-20e-3, 0, 50e-3}}};
}

std::vector<BackendComparison> CompareBackends(const Scene& scene,
                                               const std::vector<std::string>& backends,
                                               const CompareOptions& options) {
  CheckValid(options, "compare-backends");
  if (backends.empty()) throw Error("compare-backends: no backends");
  Renderer renderer(scene);
  std::vector<BackendComparison> out;
  std::vector<Trajectory> first_trajectories;
  std::vector<Eigen::Vector3d> first_rest;
  std::optional<FlapLattice> first_lattice;  // positions are compared on the first backend's nodes
  for (const std::string& name : backends) {
    BackendComparison c;
    c.name = name;
    const Parameters params = LoadBackendParameters(name, DefaultParametersPath(name));
    EnvBenchmarkOptions bo;
    bo.free_steps = 1;
    bo.grasped_steps = options.benchmark_grasped_steps;
    const EnvBenchmark bench = BenchmarkEnv(scene, name, params, bo);
    c.grasped_steps_per_s = bench.grasped_steps_per_s;
    c.grasped_steps_per_cpu_s = bench.grasped_steps_per_cpu_s;
    c.settle_s = bench.settle_s;
    RetractionTask task(scene, MakeBackend(name, scene, params));
    task.set_exposure_function(RasterExposure(renderer));
    const FlapLattice& lattice = task.tissue().lattice();
    c.nodes = lattice.size();
    if (out.empty()) first_lattice = lattice;
    const std::vector<Eigen::Vector3d> rest = OnLattice(lattice, task.tissue().rest_state().x, *first_lattice);
    if (out.empty()) first_rest = rest;
    const Difference r = Compare(rest, first_rest);
    c.rest_rms_vs_first = r.rms;
    c.rest_max_vs_first = r.max;
    const auto cases = ComparisonCases();
    for (size_t k = 0; k < cases.size(); ++k) {
      auto policy = MakeScriptedPolicy(cases[k].first);
      Trajectory trajectory;
      BackendCase bc;
      bc.episode = RunEpisode(task, *policy, cases[k].second, 0, [&](const RetractionTask& t) {
        trajectory.push_back(OnLattice(lattice, t.tissue().positions(), *first_lattice));
      });
      if (out.empty()) {
        first_trajectories.push_back(std::move(trajectory));
      } else {
        const Difference d = Compare(trajectory, first_trajectories[k]);
        bc.step_rms_vs_first = d.rms;
        bc.step_max_vs_first = d.max;
      }
      c.cases.push_back(std::move(bc));
    }
    out.push_back(std::move(c));
  }
  return out;
}

nlohmann::json ToJson(const std::vector<BackendComparison>& all) {
  nlohmann::json list = nlohmann::json::array();
  for (const BackendComparison& c : all) {
    nlohmann::json cases = nlohmann::json::array();
    for (const BackendCase& k : c.cases) {
      nlohmann::json j = ToJson(k.episode);
      j["step_rms_vs_first_mm"] = k.step_rms_vs_first * 1e3;
      j["step_max_vs_first_mm"] = k.step_max_vs_first * 1e3;
      cases.push_back(j);
    }
    list.push_back({{"name", c.name},
                    {"nodes", c.nodes},
                    {"grasped_steps_per_s", c.grasped_steps_per_s},
                    {"grasped_steps_per_cpu_s", c.grasped_steps_per_cpu_s},
                    {"settle_s", c.settle_s},
                    {"rest_rms_vs_first_mm", c.rest_rms_vs_first * 1e3},
                    {"rest_max_vs_first_mm", c.rest_max_vs_first * 1e3},
                    {"cases", cases}});
  }
  return {{"reference", all.empty() ? "" : all[0].name}, {"backends", list}};
}

std::string ToCsv(const std::vector<BackendComparison>& all) {
  std::ostringstream s;
  s << std::setprecision(6)
    << "backend,policy,start_x_mm,start_y_mm,start_z_mm,success,steps,grasp_x_mm,grasp_y_mm,"
       "grasp_z_mm,grasp_to_tumour_mm,max_strain,tear,exposure,step_rms_vs_first_mm,"
       "step_max_vs_first_mm\n";
  for (const BackendComparison& c : all) {
    for (const BackendCase& k : c.cases) {
      const EpisodeResult& e = k.episode;
      const Eigen::Vector3d g = e.grasp_point.value_or(Eigen::Vector3d::Constant(NAN)) * 1e3;
      s << c.name << "," << e.policy << "," << e.start.x() * 1e3 << "," << e.start.y() * 1e3 << ","
        << e.start.z() * 1e3 << "," << e.success << "," << e.steps << "," << g.x() << "," << g.y()
        << "," << g.z() << "," << e.grasp_to_tumour * 1e3 << "," << e.max_strain << "," << e.tear
        << "," << e.exposure << "," << k.step_rms_vs_first * 1e3 << ","
        << k.step_max_vs_first * 1e3 << "\n";
    }
  }
  return s.str();
}

std::string ToMarkdown(const std::vector<BackendComparison>& all) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2);
  s << "| backend | nodes | grasped steps/s (CPU) | settle s | rest RMS vs " << all[0].name
    << " (mm) | rest max (mm) |\n|---|---|---|---|---|---|\n";
  for (const BackendComparison& c : all) {
    s << "| " << c.name << " | " << c.nodes << " | " << std::setprecision(0)
      << c.grasped_steps_per_cpu_s << std::setprecision(2) << " | " << c.settle_s << " | "
      << c.rest_rms_vs_first * 1e3 << " | " << c.rest_max_vs_first * 1e3 << " |\n";
  }
  s << "\n| backend | policy | start (mm) | success | steps | grasp to tumour (mm) | max strain | "
       "tear | TE | node RMS / max vs " << all[0].name << " (mm) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const BackendComparison& c : all) {
    for (const BackendCase& k : c.cases) {
      const EpisodeResult& e = k.episode;
      s << "| " << c.name << " | " << e.policy << " | " << std::setprecision(0) << e.start.x() * 1e3
        << ", " << e.start.y() * 1e3 << ", " << e.start.z() * 1e3 << std::setprecision(2) << " | "
        << (e.success ? "yes" : "no") << " | " << e.steps << " | " << e.grasp_to_tumour * 1e3
        << " | " << e.max_strain << " | " << (e.tear ? "yes" : "no") << " | " << e.exposure << " | "
        << k.step_rms_vs_first * 1e3 << " / " << k.step_max_vs_first * 1e3 << " |\n";
    }
  }
  return s.str();
}

}  // namespace rb

#include "retractbench/suite/suite_config.h"

#include <algorithm>
#include <set>

#include "retractbench/backends/tissue.h"
#include "retractbench/common/error.h"
#include "retractbench/common/names.h"
#include "retractbench/common/yaml_map.h"

namespace rb {
namespace {

std::filesystem::path DataRelative(const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? path : DataDir() / path;
}

}  // namespace

std::filesystem::path SuitePath(const std::string& preset_or_file) {
  if (preset_or_file == "quick" || preset_or_file == "paper") {
    return DataDir() / "suites" / (preset_or_file + ".yaml");
  }
  return preset_or_file;
}

SuiteConfig LoadSuite(const std::filesystem::path& path) {
  const YamlMap root = YamlMap::LoadFile(path);
  SuiteConfig s;
  s.source = path;
  s.name = CheckName(root.String("name"), root.Where("name"));  // Slurm job names, manifests
  s.scene_path = DataRelative(root.String("scene"));
  s.demos_path = DataRelative(root.String("demos"));
  s.steps = root.Integer("steps", 1000, 1'000'000'000);
  s.episode_steps = root.Integer("episode_steps", 0, 1'000'000, 0);

  s.backends = root.Strings("backends");
  const std::vector<std::string> known = BackendNames();
  std::set<std::string> seen;
  for (const std::string& b : s.backends) {
    if (std::find(known.begin(), known.end(), b) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw Error(root.Where("backends") + ": unknown backend '" + b + "' (expected " + list + ")");
    }
    if (!seen.insert(b).second) throw Error(root.Where("backends") + ": '" + b + "' listed twice");
  }
  if (s.backends.empty()) throw Error(root.Where("backends") + ": expected at least one backend");

  for (double seed : root.Numbers("seeds")) {
    if (seed < 0 || seed != static_cast<double>(static_cast<long long>(seed))) {
      throw Error(root.Where("seeds") + ": expected whole numbers >= 0");
    }
    if (seed > 1e9) throw Error(root.Where("seeds") + ": expected seeds of at most 1e9");
    if (std::find(s.seeds.begin(), s.seeds.end(), static_cast<std::uint64_t>(seed)) != s.seeds.end()) {
      // Two jobs would share one run folder and one random stream.
      throw Error(root.Where("seeds") + ": seed " + std::to_string(static_cast<long long>(seed)) +
                  " listed twice (expected distinct seeds)");
    }
    s.seeds.push_back(static_cast<std::uint64_t>(seed));
  }
  if (s.seeds.empty()) throw Error(root.Where("seeds") + ": expected at least one seed");

  const YamlMap algos = root.Map("algorithms");
  for (const std::string& name : algos.Keys()) {
    if (name != "ppo" && name != "gail") {
      throw Error(algos.Where(name) + ": expected an algorithm named ppo or gail");
    }
    const YamlMap a = algos.Map(name);
    SuiteAlgorithm alg;
    alg.name = name;
    alg.hyperparameters = DataRelative(a.String("hyperparameters"));
    alg.options = LoadTrainOptions(alg.hyperparameters);
    if (auto overrides = a.OptionalMap("overrides")) {
      if (overrides->Has("max_steps")) {
        throw Error(overrides->Where("max_steps") + ": set the training length with the top-level 'steps'");
      }
      alg.options = ParseTrainOptions(*overrides, alg.options);
    }
    alg.options.max_steps = s.steps;
    a.RejectUnknownKeys();
    if (name == "gail" && !alg.options.gail.enabled) {
      throw Error(algos.Where(name) + ": the gail algorithm needs a gail reward signal");
    }
    s.algorithms.push_back(std::move(alg));
  }
  algos.RejectUnknownKeys();
  if (s.algorithms.empty()) throw Error(root.Where("algorithms") + ": expected ppo and/or gail");

  if (auto ev = root.OptionalMap("evaluation")) {
    const std::vector<double> grid = ev->Has("grid") ? ev->Numbers("grid") : std::vector<double>{7, 7};
    if (grid.size() != 2 || grid[0] < 1 || grid[1] < 1 || grid[0] > 100 || grid[1] > 100 ||
        grid[0] != int(grid[0]) || grid[1] != int(grid[1])) {
      throw Error(ev->Where("grid") + ": expected [nx, ny] with whole numbers in 1..100");
    }
    s.evaluation.nx = int(grid[0]);
    s.evaluation.ny = int(grid[1]);
    const std::string on = ev->String("backends", "all");
    if (on != "all" && on != "training") {
      throw Error(ev->Where("backends") + ": expected all or training, got \"" + on + "\"");
    }
    s.evaluation.all_backends = on == "all";
    s.evaluation.greedy = ev->Boolean("greedy", false);
    s.evaluation.repetitions = ev->Integer("repetitions", 1, 100, 1);
    ev->RejectUnknownKeys();
  }
  root.RejectUnknownKeys();
  s.LoadSuiteScene();  // validate the scene now, not in the middle of a run
  return s;
}

std::vector<SuiteJob> SuiteConfig::Jobs() const {
  std::vector<SuiteJob> jobs;
  for (const std::string& b : backends)
    for (const SuiteAlgorithm& a : algorithms)
      for (std::uint64_t seed : seeds) jobs.push_back({b, a.name, seed});
  return jobs;
}

const SuiteAlgorithm& SuiteConfig::Algorithm(const std::string& name) const {
  for (const SuiteAlgorithm& a : algorithms) {
    if (a.name == name) return a;
  }
  throw Error(source.string() + ": no algorithm '" + name + "' in this suite");
}

Scene SuiteConfig::LoadSuiteScene() const {
  Scene scene = LoadScene(scene_path);
  if (episode_steps > 0) scene.task.max_steps = episode_steps;
  scene.evaluation_grid.nx = evaluation.nx;
  scene.evaluation_grid.ny = evaluation.ny;
  return scene;
}

}  // namespace rb

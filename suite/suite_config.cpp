#include "retractbench/suite/suite_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <regex>
#include <set>

#include "retractbench/algorithms/algorithm_names.h"
#include "retractbench/backends/backend_names.h"
#include "retractbench/backends/tissue.h"
#include "retractbench/common/error.h"
#include "retractbench/common/names.h"
#include "retractbench/common/yaml_map.h"
#include "retractbench/common/validate.h"

namespace rb {
namespace {

std::filesystem::path DataRelative(const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? path : DataDir() / path;
}

// A value in one line of YAML flow style, e.g. {normalize: true}, for a variant's `changes`.
std::string Flow(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

// The `task:` map of a variant: each key checked like the scene file's own.
SuiteTaskOptions ParseTaskOptions(const YamlMap& t) {
  SuiteTaskOptions o;
  if (t.Has("observation_units")) {
    const std::string u = t.String("observation_units");
    if (u == "m") o.observation_scale = 1.0;
    else if (u == "cm") o.observation_scale = 100.0;
    else if (u == "mm") o.observation_scale = 1000.0;
    else throw Error(t.Where("observation_units") + ": expected m, cm or mm, got '" + u + "'");
  }
  if (t.Has("step_mm")) o.step = t.Number("step_mm", 0.01, 10) * 1e-3;
  if (t.Has("slip_strain")) o.slip_strain = t.Number("slip_strain", 0.01, 50);
  if (t.Has("success_mm")) o.success_distance = t.Number("success_mm", 0.1, 50) * 1e-3;
  if (t.Has("observation_split")) o.observation_split = t.Boolean("observation_split", false);
  if (t.Has("action_branches")) {
    const std::string b = t.String("action_branches");
    if (b != "axes" && b != "joint") {
      throw Error(t.Where("action_branches") + ": expected axes or joint, got '" + ShownText(b) + "'");
    }
    o.joint_actions = b == "joint";
  }
  if (t.Has("grasped_start_share")) {
    o.grasped_start_share = t.Number("grasped_start_share", 0, 1);
    if (!(*o.grasped_start_share > 0)) {
      throw Error(t.Where("grasped_start_share") + ": expected a share in (0, 1], got 0 (leave the key out instead)");
    }
  }
  t.RejectUnknownKeys();
  if (o.empty()) {
    throw Error(t.Where("observation_units") +
                ": expected at least one of observation_units, step_mm, slip_strain, success_mm, "
                "observation_split, action_branches, grasped_start_share");
  }
  return o;
}

// `variants:` entries, each a copy of a baseline (its preset and overrides) with its own changes.
void ParseVariants(const YamlMap& vars, SuiteConfig* s) {
  // Strict and simple: the name becomes part of folder names and report labels.
  static const std::regex kName("[a-z0-9][a-z0-9_-]*");
  const size_t baselines = s->algorithms.size();
  for (const std::string& name : vars.Keys()) {
    if (!std::regex_match(name, kName) || name.size() > 40) {
      throw Error(vars.Where(name) + ": expected a variant name of lower-case letters, digits, '_' "
                  "and '-', starting with a letter or digit, at most 40 characters");
    }
    if (IsAlgorithmName(name)) {
      throw Error(vars.Where(name) + ": '" + name + "' is an algorithm's name; name the variant by its change, e.g. " +
                  name + "-normalize");
    }
    const YamlMap v = vars.Map(name);
    const std::string base = v.String("algorithm");
    const SuiteAlgorithm* of = nullptr;
    std::string list;
    for (size_t i = 0; i < baselines; ++i) {
      if (s->algorithms[i].name == base) of = &s->algorithms[i];
      list += (list.empty() ? "" : ", ") + s->algorithms[i].name;
    }
    if (!of) throw Error(v.Where("algorithm") + ": expected one of this suite's algorithms (" + list + "), got '" + base + "'");
    SuiteAlgorithm alg = *of;
    alg.name = name;
    std::vector<std::string> changes;
    if (auto overrides = v.OptionalMap("overrides")) {
      if (overrides->Has("max_steps")) {
        throw Error(overrides->Where("max_steps") + ": set the training length with the top-level 'steps'");
      }
      alg.options = ParseTrainOverrides(*overrides, alg.options);
      alg.options.max_steps = s->steps;
      // Overrides merge, so they cannot drop a signal; adding GAIL to ppo would make a GAIL run
      // labelled ppo.
      if (alg.options.gail.enabled != of->options.gail.enabled) {
        throw Error(overrides->Where("reward_signals") + ": a variant of " + base +
                    " cannot add a gail signal (make it a variant of gail)");
      }
      changes.push_back("overrides " + Flow(overrides->node()));
    }
    // Task options first: grasped starts make a ppo variant read demonstrations.
    std::string task_change;
    if (auto task = v.OptionalMap("task")) {
      alg.task = ParseTaskOptions(*task);
      task_change = "task " + Flow(task->node());
    }
    if (v.Has("demos")) {
      alg.demos_path = DataRelative(v.String("demos"));
      if (!std::filesystem::is_regular_file(alg.demos_path)) {
        throw Error(v.Where("demos") + ": no such file: " + alg.demos_path.string());
      }
      if (!alg.uses_demos()) {
        throw Error(v.Where("demos") + ": the variant's algorithm uses no demonstrations (no gail signal, "
                    "behavioral_cloning or task.grasped_start_share)");
      }
      changes.push_back("demos " + v.String("demos"));
    }
    if (!task_change.empty()) changes.push_back(task_change);
    v.RejectUnknownKeys();
    if (changes.empty()) {
      throw Error(vars.Where(name) + ": the variant changes nothing (expected overrides, demos or task)");
    }
    for (const std::string& c : changes) alg.changes += (alg.changes.empty() ? "" : "; ") + c;
    s->algorithms.push_back(std::move(alg));
  }
}

}  // namespace

bool SuiteAlgorithm::uses_demos() const {
  return options.gail.enabled || options.behavioral_cloning.enabled || task.grasped_start_share.has_value();
}

bool SuiteTaskOptions::IsValid(std::string* why) const {
  const double scale = observation_scale.value_or(1);
  return valid::That(why, scale == 1 || scale == 100 || scale == 1000, "observation_units",
                     "1, 100 or 1000 units per m (m, cm, mm), got " + valid::Shown(scale)) &&
         valid::InRange(why, "step_mm", step.value_or(1e-3) * 1e3, 0.01, 10.0) &&
         valid::InRange(why, "slip_strain", slip_strain.value_or(1.0), 0.01, 50.0) &&
         valid::InRange(why, "success_mm", success_distance.value_or(2e-3) * 1e3, 0.1, 50.0) &&
         valid::That(why, grasped_start_share.value_or(1) > 0 && grasped_start_share.value_or(1) <= 1,
                     "grasped_start_share", "a share in (0, 1], got " + valid::Shown(grasped_start_share.value_or(1)));
}

std::vector<std::string> SuiteEvaluation::On(const std::string& training,
                                             const std::vector<std::string>& suite_backends) const {
  if (backends.empty()) return all_backends ? suite_backends : std::vector<std::string>{training};
  std::vector<std::string> on{training};
  for (const std::string& b : backends) {
    if (b != training) on.push_back(b);
  }
  return on;
}

bool SuiteEvaluation::IsValid(std::string* why) const {
  return valid::InRange(why, "grid", nx, 1, 100) && valid::InRange(why, "grid", ny, 1, 100) &&
         valid::InRange(why, "repetitions", repetitions, 1, 100) &&
         valid::InRange<std::int64_t>(why, "checkpoint_every", checkpoint_every, 1000, 1'000'000'000'000) &&
         valid::That(why, select == CheckpointSelect::kFinal || validation, "select",
                     "final unless validation is true (best-validation chooses on the validation starts)");
}

bool SuiteConfig::IsValid(std::string* why) const {
  using valid::That;
  std::string inner;
  if (!That(why, IsValidName(name), "name", "a name of [a-z0-9_-], got \"" + ShownText(name) + "\"") ||
      !valid::InRange(why, "steps", steps, 1000LL, 1'000'000'000LL) ||
      !valid::InRange(why, "episode_steps", episode_steps, 0, 1'000'000) ||
      !That(why, !backends.empty(), "backends", "at least one backend") ||
      !That(why, !seeds.empty(), "seeds", "at least one seed") ||
      !That(why, !algorithms.empty(), "algorithms", "ppo and/or gail")) {
    return false;
  }
  const std::vector<std::string> known = BackendNames();
  for (const std::string& b : backends) {
    if (!That(why, std::find(known.begin(), known.end(), b) != known.end(), "backends",
              "registered backends, got '" + b + "'") ||
        !That(why, std::count(backends.begin(), backends.end(), b) == 1, "backends",
              "distinct backends, '" + b + "' is listed twice")) {
      return false;
    }
  }
  for (std::uint64_t seed : seeds) {
    if (!That(why, seed <= 1'000'000'000ULL, "seeds", "seeds of at most 1e9, got " + std::to_string(seed)) ||
        !That(why, std::count(seeds.begin(), seeds.end(), seed) == 1, "seeds",
              "distinct seeds, " + std::to_string(seed) + " is listed twice")) {
      return false;
    }
  }
  if (!evaluation.IsValid(&inner)) {
    *why = "evaluation." + inner;
    return false;
  }
  for (const SuiteAlgorithm& a : algorithms) {
    // Baselines are named by their algorithm (ppo, gail); anything else is a variant.
    const bool baseline = a.name == "ppo" || a.name == "gail";
    const std::string where = (baseline ? "algorithms." : "variants.") + a.name;
    if (!That(why, IsValidName(a.name), where, "a name of [a-z0-9_-]") ||
        !That(why, a.algorithm == "ppo" || a.algorithm == "gail", where + ".algorithm",
              "ppo or gail, got '" + a.algorithm + "'")) {
      return false;
    }
    if (!a.options.IsValid(&inner)) {
      *why = where + "." + inner;
      return false;
    }
    if (!a.task.IsValid(&inner)) {
      *why = where + ".task." + inner;
      return false;
    }
  }
  return true;
}

void SuiteTaskOptions::ApplyTo(Scene* scene) const {
  if (observation_scale) scene->task.observation_scale = *observation_scale;
  if (step) scene->task.step = *step;
  if (slip_strain) scene->task.slip_strain = *slip_strain;
  if (success_distance) scene->task.success_distance = *success_distance;
}

std::filesystem::path SuitePath(const std::string& preset_or_file) {
  if (preset_or_file == "quick" || preset_or_file == "paper" || preset_or_file == "screen") {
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
  std::set<std::string> seen;
  for (const std::string& b : s.backends) {
    if (!IsBackendName(b)) {
      throw Error(root.Where("backends") + ": unknown backend '" + b + "' (expected " +
                  BackendNamesText() + ")");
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
    if (!IsAlgorithmName(name)) {
      throw Error(algos.Where(name) + ": expected an algorithm named " + AlgorithmNamesText());
    }
    const YamlMap a = algos.Map(name);
    SuiteAlgorithm alg;
    alg.name = name;
    alg.algorithm = name;
    alg.demos_path = s.demos_path;
    alg.hyperparameters = DataRelative(a.String("hyperparameters"));
    alg.options = LoadTrainOptions(alg.hyperparameters);
    if (auto overrides = a.OptionalMap("overrides")) {
      if (overrides->Has("max_steps")) {
        throw Error(overrides->Where("max_steps") + ": set the training length with the top-level 'steps'");
      }
      alg.options = ParseTrainOverrides(*overrides, alg.options);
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
  if (auto vars = root.OptionalMap("variants")) ParseVariants(*vars, &s);

  if (auto ev = root.OptionalMap("evaluation")) {
    const std::vector<double> grid = ev->Has("grid") ? ev->Numbers("grid") : std::vector<double>{7, 7};
    if (grid.size() != 2 || grid[0] < 1 || grid[1] < 1 || grid[0] > 100 || grid[1] > 100 ||
        grid[0] != int(grid[0]) || grid[1] != int(grid[1])) {
      throw Error(ev->Where("grid") + ": expected [nx, ny] with whole numbers in 1..100");
    }
    s.evaluation.nx = int(grid[0]);
    s.evaluation.ny = int(grid[1]);
    if (ev->Has("backends") && ev->node()["backends"].IsSequence()) {
      s.evaluation.backends = ev->Strings("backends");
      std::set<std::string> listed;
      for (const std::string& b : s.evaluation.backends) {
        if (!IsBackendName(b)) {
          throw Error(ev->Where("backends") + ": unknown backend '" + b + "' (expected " + BackendNamesText() + ")");
        }
        if (!listed.insert(b).second) throw Error(ev->Where("backends") + ": '" + b + "' listed twice");
      }
      if (s.evaluation.backends.empty()) throw Error(ev->Where("backends") + ": expected at least one backend");
    } else {
      const std::string on = ev->String("backends", "all");
      if (on != "all" && on != "training") {
        throw Error(ev->Where("backends") + ": expected all, training or a list of backends, got \"" + on + "\"");
      }
      s.evaluation.all_backends = on == "all";
    }
    s.evaluation.greedy = ev->Boolean("greedy", false);
    s.evaluation.repetitions = ev->Integer("repetitions", 1, 100, 1);
    s.evaluation.validation = ev->Boolean("validation", false);
    const std::string select = ev->String("select", "final");
    if (select != "final" && select != "best-validation") {
      throw Error(ev->Where("select") + ": expected final or best-validation, got \"" + select + "\"");
    }
    s.evaluation.select = select == "final" ? CheckpointSelect::kFinal : CheckpointSelect::kBestValidation;
    if (s.evaluation.select == CheckpointSelect::kBestValidation && !s.evaluation.validation) {
      throw Error(ev->Where("select") + ": best-validation needs validation: true");
    }
    const double every = ev->Number("checkpoint_every", 1000, 1e12, 250000);
    if (every != static_cast<double>(static_cast<std::int64_t>(every))) {
      throw Error(ev->Where("checkpoint_every") + ": expected a whole number of env steps");
    }
    s.evaluation.checkpoint_every = static_cast<std::int64_t>(every);
    ev->RejectUnknownKeys();
  }
  // The checkpoints to choose among are kept by the training itself (it changes no number).
  if (s.evaluation.select == CheckpointSelect::kBestValidation) {
    for (SuiteAlgorithm& a : s.algorithms) a.options.keep_checkpoint_every = s.evaluation.checkpoint_every;
  }
  root.RejectUnknownKeys();
  CheckValid(s, path.string());  // every key was checked above with its line; this is the rest
  // Validate the scene (and each variant's) now, not in the middle of a run.
  const Scene scene = s.LoadSuiteScene();
  for (const SuiteAlgorithm& a : s.algorithms) {
    const Scene v = s.LoadSuiteScene(a);
    if (v.task.slip_strain < v.task.tear_strain) {
      throw Error(path.string() + ": variant '" + a.name + "': task.slip_strain must be >= the scene's tear_strain (" +
                  std::to_string(v.task.tear_strain) + ")");
    }
  }
  if (s.evaluation.validation) {
    if (!scene.validation_grid) {
      throw Error(root.Where("evaluation") + ": validation: true needs a validation_grid in the scene " +
                  s.scene_path.string());
    }
    // Choosing on starts the evaluation grid also holds would defeat the point of validation.
    for (const Eigen::Vector3d& v : scene.validation_grid->Points()) {
      for (const Eigen::Vector3d& e : scene.evaluation_grid.Points()) {
        if ((v - e).cwiseAbs().maxCoeff() < 1e-3) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f) mm", v.x() * 1e3, v.y() * 1e3, v.z() * 1e3);
          throw Error(s.scene_path.string() + ": validation_grid start " + buf +
                      " lies within 1 mm of an evaluation-grid start; expected disjoint sets");
        }
      }
    }
  }
  return s;
}

std::vector<SuiteJob> SuiteConfig::Jobs() const {
  std::vector<SuiteJob> jobs;
  for (const std::string& b : backends)
    for (const SuiteAlgorithm& a : algorithms)
      for (std::uint64_t seed : seeds) jobs.push_back({b, a.name, seed});
  return jobs;
}

Scene SuiteConfig::LoadSuiteScene(const SuiteAlgorithm& algo) const {
  Scene scene = LoadSuiteScene();
  algo.task.ApplyTo(&scene);
  return scene;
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

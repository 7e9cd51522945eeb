// `retractbench diagnose value-line|pulling --run DIR`: diagnostics of a trained run (issue 28's
// mechanisms; docs/experiments.md, "Diagnostics"). Both re-run the run's evaluation episodes
// from its evaluation file (same starts, same sampling seeds, so the same episodes) on its
// training backend, without rendering.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands/commands.h"
#include "retractbench/algorithms/value_heads.h"
#include "retractbench/backends/backend_names.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/json_file.h"
#include "retractbench/common/names.h"
#include "retractbench/reports/figures.h"
#include "retractbench/reports/runs.h"
#include "retractbench/suite/manifest.h"
#include "retractbench/task/episode.h"
#include "retractbench/task/pulling.h"
#include "retractbench/task/retraction_environment.h"
#include "retractbench/task/value_line.h"

namespace rb {
namespace {

namespace fs = std::filesystem;

// A trained run as the diagnostics need it: its scene as trained (task options, episode cap),
// its training backend, and the starts and first sampling seed of its evaluation there.
struct RunSetup {
  Scene scene;
  std::string backend;
  std::vector<Eigen::Vector3d> starts;  // the evaluation's, in its order
  std::uint64_t seed = 0;               // episode i sampled with seed + i
  nlohmann::json evaluation;
  fs::path evaluation_path;
};

RunSetup LoadRunSetup(const fs::path& run, const std::string& scene_option) {
  RunSetup s;
  const fs::path manifest_path = run / "manifest.json";
  const nlohmann::json m = LoadJsonFile(manifest_path);
  if (!m.is_object() || !m.contains("task") || m["task"] != "retraction") {
    throw Error(manifest_path.string() + ": key 'task': expected \"retraction\"");
  }
  if (!m.contains("backend") || !m["backend"].is_string()) {
    throw Error(manifest_path.string() + ": key 'backend': expected a string");
  }
  s.backend = CheckName(m["backend"].get<std::string>(), manifest_path.string() + ": key 'backend'");
  if (!IsBackendName(s.backend)) {
    throw Error(manifest_path.string() + ": key 'backend': unknown backend '" + s.backend + "' (expected " +
                BackendNamesText() + ")");
  }
  s.scene = SceneFromOption(scene_option);
  ApplyManifestTaskOptions(m, manifest_path.string(), &s.scene);
  if (m.contains("max_episode_steps")) {
    if (!m["max_episode_steps"].is_number_integer() || m["max_episode_steps"].get<long long>() < 1 ||
        m["max_episode_steps"].get<long long>() > 1'000'000) {
      throw Error(manifest_path.string() + ": key 'max_episode_steps': expected a whole number in [1, 1000000]");
    }
    s.scene.task.max_steps = m["max_episode_steps"].get<int>();
  }
  s.evaluation_path = run / ("evaluation-" + s.backend + ".json");
  s.evaluation = LoadJsonFile(s.evaluation_path);
  const std::string where = s.evaluation_path.string();
  if (!s.evaluation.is_object() || !s.evaluation.contains("sampling_seed") ||
      !s.evaluation["sampling_seed"].is_number_unsigned() || !s.evaluation.contains("per_start") ||
      !s.evaluation["per_start"].is_array() || s.evaluation["per_start"].empty()) {
    throw Error(where + ": expected an evaluation file with sampling_seed and per_start");
  }
  s.seed = s.evaluation["sampling_seed"].get<std::uint64_t>();
  for (const nlohmann::json& p : s.evaluation["per_start"]) {
    const nlohmann::json& x = p.is_object() && p.contains("start_mm") ? p["start_mm"] : nlohmann::json();
    if (!x.is_array() || x.size() != 3 || !x[0].is_number() || !x[1].is_number() || !x[2].is_number()) {
      throw Error(where + ": key 'per_start[].start_mm': expected three numbers");
    }
    s.starts.emplace_back(x[0].get<double>() * 1e-3, x[1].get<double>() * 1e-3, x[2].get<double>() * 1e-3);
  }
  return s;
}

// The run's evaluation episodes again; the final tip of each grasped, unsuccessful one (the
// park), and how many episodes match the file's steps and return (the same episodes).
struct ParkPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int parked = 0, reproduced = 0, episodes = 0;
};

ParkPoint FindParkPoint(const fs::path& run, const RunSetup& s) {
  NetworkPolicy policy(Policy::Load(run), false);
  RetractionTask task(s.scene, MakeBackend(s.backend, s.scene));
  ParkPoint park;
  std::vector<double> xs, ys, zs;
  for (size_t i = 0; i < s.starts.size(); ++i) {
    const EpisodeResult r = RunEpisode(task, policy, s.starts[i], s.seed + i);
    const nlohmann::json& e = s.evaluation["per_start"][i];
    ++park.episodes;
    if (e.is_object() && e.contains("steps") && e["steps"].is_number_integer() && e["steps"].get<long long>() == r.steps &&
        e.contains("return") && e["return"].is_number() && e["return"].get<double>() == r.episode_return) {
      ++park.reproduced;
    }
    if (r.grasped && !r.success && task.grasped()) {
      xs.push_back(task.tip().x());
      ys.push_back(task.tip().y());
      zs.push_back(task.tip().z());
    }
  }
  park.parked = static_cast<int>(xs.size());
  if (xs.empty()) {
    throw Error(s.evaluation_path.string() + ": no evaluation episode ends grasped short of p_T (no park point); "
                "pass --from x,y,z");
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  park.point = {median(xs), median(ys), median(zs)};
  return park;
}

nlohmann::json Mm(const Eigen::Vector3d& p) { return {p.x() * 1e3, p.y() * 1e3, p.z() * 1e3}; }

void AddValueLine(CLI::App& parent) {
  struct Options {
    std::string run, out, from, scene;
    std::vector<long long> checkpoints;
    int points = 41;
    bool render = true, json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = parent.add_subcommand(
      "value-line", "V of each reward signal and the policy along the straight line from the park point to p_T, "
                    "gripper closed, for the run's checkpoints (CSV + figure)");
  cmd->add_option("--run", opt->run, "A trained run folder (manifest, checkpoints, evaluation file)")->required();
  cmd->add_option("--checkpoint", opt->checkpoints,
                  "Steps: for each, the first kept checkpoint at or after it (default: every kept checkpoint)")
      ->check(CLI::Range(0LL, 1'000'000'000'000LL));
  cmd->add_option("--from", opt->from,
                  "Start of the line x,y,z in mm (default: the median final tip of the run's evaluation episodes "
                  "that end grasped short of p_T, re-run on its training backend)");
  cmd->add_option("--points", opt->points, "Points on the line, ends included")->capture_default_str()->check(CLI::Range(2, 10000));
  cmd->add_option("--out", opt->out, "Output folder (default: the run folder, where the report finds value_line.csv)")
      ->check(WritableDirectory());
  cmd->add_option("--scene", opt->scene, "Scene YAML (default data/scenes/phantom-v1.yaml)");
  cmd->add_flag("!--no-render", opt->render, "Write the gnuplot script and data, do not run gnuplot");
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
    const fs::path run = opt->run;
    const std::vector<std::pair<std::int64_t, fs::path>> all = RunCheckpoints(run);
    if (all.empty()) throw Error("--run: " + run.string() + ": no checkpoints/step-*.ckpt");
    std::vector<std::pair<std::int64_t, fs::path>> chosen;
    if (opt->checkpoints.empty()) chosen = all;
    for (long long at : opt->checkpoints) {
      auto it = std::find_if(all.begin(), all.end(), [&](const auto& c) { return c.first >= at; });
      if (it == all.end()) {
        throw Error("--checkpoint " + std::to_string(at) + ": no kept checkpoint at or after it (newest: " +
                    std::to_string(all.back().first) + "; keep more with keep_checkpoints_at)");
      }
      if (std::find(chosen.begin(), chosen.end(), *it) == chosen.end()) chosen.push_back(*it);
    }
    std::sort(chosen.begin(), chosen.end());
    ValueLineOptions o;
    o.points = opt->points;
    std::string why;
    if (!o.IsValid(&why)) throw Error("--" + why);

    Scene scene;
    nlohmann::json park_json;
    Eigen::Vector3d from;
    if (!opt->from.empty()) {
      scene = SceneForPolicy(SceneFromOption(opt->scene), opt->run);
      from = ParseMillimetres(opt->from, "--from");
      park_json = {{"from", "given"}};
    } else {
      const RunSetup s = LoadRunSetup(run, opt->scene);
      scene = s.scene;
      const ParkPoint park = FindParkPoint(run, s);
      from = park.point;
      park_json = {{"from", "median final tip of the parked evaluation episodes"},
                   {"backend", s.backend},
                   {"episodes", park.episodes},
                   {"parked", park.parked},
                   {"reproduced", park.reproduced}};
    }
    if (!scene.workspace.Contains(from)) throw Error("--from: the point lies outside the workspace");
    std::string csv;
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& [step, file] : chosen) {
      const ValueHeads heads = ValueHeads::Load(file);
      if (csv.empty()) csv = ValueLineCsvHeader(heads);
      csv += ValueLineCsvRows(step, ComputeValueLine(heads, scene, from, o));
      steps.push_back(step);
    }
    const fs::path out = opt->out.empty() ? run : fs::path(opt->out);
    fs::create_directories(out);
    WriteFileAtomic(out / "value_line.csv", csv);
    GnuplotOptions g;
    g.render = opt->render;
    const std::string name = run.filename().empty() ? run.parent_path().filename().string() : run.filename().string();
    // The figure in a folder of its own: its script and per-checkpoint data stay out of the run's files.
    const fs::path figure_dir = out / "value_line_figure";
    fs::create_directories(figure_dir);
    RenderFigure(ValueLineFigure("value_line", "Critic and policy on the line to p_T, " + name,
                                 ReadValueLine(out / "value_line.csv")),
                 figure_dir, g);
    nlohmann::json j = {{"run", run.string()},
                        {"out", (out / "value_line.csv").string()},
                        {"figure", (figure_dir / "value_line.png").string()},
                        {"from_mm", Mm(from)},
                        {"target_mm", Mm(scene.target)},
                        {"checkpoints", steps},
                        {"park", park_json}};
    WriteFileAtomic(out / "value_line.json", j.dump(2) + "\n");
    std::cout << (opt->json ? j.dump() : j.dump(2)) << "\n";
  });
}

// Counts of a set of pulls, overall and per grasp distance to the attachment.
nlohmann::json PullSummary(const std::vector<PullOutcome>& pulls) {
  static const double kEdges[] = {0, 5, 10, 20, 40, 1e9};  // mm
  auto count = [](const std::vector<const PullOutcome*>& v) {
    int slipped = 0, tore = 0, reached = 0;
    for (const PullOutcome* p : v) {
      slipped += p->slipped;
      tore += p->tear;
      reached += p->reached;
    }
    return nlohmann::json{{"grasped", v.size()}, {"slipped", slipped}, {"tore", tore}, {"reached", reached}};
  };
  std::vector<const PullOutcome*> grasped;
  for (const PullOutcome& p : pulls) {
    if (p.grasped) grasped.push_back(&p);
  }
  nlohmann::json j = count(grasped);
  j["episodes"] = pulls.size();
  nlohmann::json bins = nlohmann::json::array();
  for (size_t b = 0; b + 1 < std::size(kEdges); ++b) {
    std::vector<const PullOutcome*> in;
    for (const PullOutcome* p : grasped) {
      const double d = p->grasp_to_attachment * 1e3;
      if (d >= kEdges[b] && d < kEdges[b + 1]) in.push_back(p);
    }
    nlohmann::json c = count(in);
    c["attachment_mm"] = {kEdges[b], kEdges[b + 1] > 1e8 ? nlohmann::json(nullptr) : nlohmann::json(kEdges[b + 1])};
    bins.push_back(c);
  }
  j["by_grasp_to_attachment"] = bins;
  return j;
}

void AddPulling(CLI::App& parent) {
  struct Options {
    std::string run, out, scene;
    int max_pull_steps = 1000;
    bool expert = true, json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = parent.add_subcommand(
      "pulling", "From each of the run's evaluation grasps (and the expert's), pull straight to p_T: how often "
                 "it slips or tears, per grasp distance to the attachment (CSV + JSON)");
  cmd->add_option("--run", opt->run, "A trained run folder (manifest, checkpoints, evaluation file)")->required();
  cmd->add_option("--max-pull-steps", opt->max_pull_steps, "Pull steps after the grasp")
      ->capture_default_str()
      ->check(CLI::Range(1, 1'000'000));
  cmd->add_flag("!--no-expert", opt->expert, "Leave out the expert's episodes from the same starts");
  cmd->add_option("--out", opt->out, "Output folder (default: the run folder): pulling.csv, pulling.json")
      ->check(WritableDirectory());
  cmd->add_option("--scene", opt->scene, "Scene YAML (default data/scenes/phantom-v1.yaml)");
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
    const fs::path run = opt->run;
    const RunSetup s = LoadRunSetup(run, opt->scene);
    PullOptions o;
    o.max_pull_steps = opt->max_pull_steps;
    std::string why;
    if (!o.IsValid(&why)) throw Error("--" + why);
    RetractionTask task(s.scene, MakeBackend(s.backend, s.scene));
    std::string csv = PullCsvHeader();
    nlohmann::json summary;
    auto pull_all = [&](const std::string& who, TaskPolicy& policy) {
      std::vector<PullOutcome> pulls;
      for (size_t i = 0; i < s.starts.size(); ++i) {
        pulls.push_back(PullFromGrasp(task, policy, s.starts[i], s.seed + i, o));
        csv += PullCsvRow(who, static_cast<int>(i), pulls.back());
      }
      summary[who] = PullSummary(pulls);
    };
    NetworkPolicy policy(Policy::Load(run), false);
    pull_all("policy", policy);
    if (opt->expert) {
      ExpertPolicy expert;
      pull_all("expert", expert);
    }
    const fs::path out = opt->out.empty() ? run : fs::path(opt->out);
    fs::create_directories(out);
    WriteFileAtomic(out / "pulling.csv", csv);
    nlohmann::json j = {{"run", run.string()},
                        {"backend", s.backend},
                        {"slip_strain", s.scene.task.slip_strain},
                        {"tear_strain", s.scene.task.tear_strain},
                        {"max_pull_steps", o.max_pull_steps},
                        {"sampling_seed", s.seed},
                        {"summary", summary}};
    WriteFileAtomic(out / "pulling.json", j.dump(2) + "\n");
    std::cout << (opt->json ? j.dump() : j.dump(2)) << "\n";
  });
}

}  // namespace

void AddDiagnoseCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("diagnose", "Diagnostics of a trained run (value-line, pulling)");
  cmd->require_subcommand(1);
  AddValueLine(*cmd);
  AddPulling(*cmd);
}

}  // namespace rb

#include "retractbench/reports/runs.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <regex>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/json_file.h"
#include "retractbench/common/names.h"
#include "retractbench/common/yaml_map.h"
#include "retractbench/reports/csv.h"

#include "csv_rows.h"
#include "json_reader.h"

namespace rb {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::vector<EpisodeRecord> ReadEpisodes(const fs::path& path, std::int64_t max_length) {
  const CsvRows csv = ReadCsvRows(path);
  auto column = [&](const std::string& name) {
    const std::optional<size_t> c = csv.Column(name);
    if (!c) {
      throw Error(path.string() + ":1: missing column '" + name +
                  "' (expected step,episode,return,length,reward_extrinsic[,reward_gail])");
    }
    return *c;
  };
  const size_t c_step = column("step"), c_length = column("length"),
               c_extrinsic = column("reward_extrinsic");
  std::vector<EpisodeRecord> rows;
  for (const auto& [where, cells] : csv.rows) {
    EpisodeRecord r;
    r.step = ParseCsvInteger(cells[c_step], where + ": column 'step'", 1, kMaxSteps);
    r.length = ParseCsvInteger(cells[c_length], where + ": column 'length'", 1, kMaxSteps);
    r.extrinsic = ParseCsvNumber(cells[c_extrinsic], where + ": column 'reward_extrinsic'");
    if (r.length > max_length) {
      throw Error(where + ": column 'length': expected an integer in [1, " + std::to_string(max_length) +
                  "] (the longest episode: the manifest's max_episode_steps, else the scene's task.max_steps or the report's --episode-steps)");
    }
    if (r.length > r.step) {
      throw Error(where + ": column 'length': " + cells[c_length] + " is more than the step " + cells[c_step] +
                  " at the episode's end");
    }
    // Generous: 1e6 per step of the longest episode (the paper's reward is at most 1 per step).
    if (std::abs(r.extrinsic) > 1e6 * static_cast<double>(max_length)) {
      throw Error(where + ": column 'reward_extrinsic': expected a magnitude of at most 1e6 per step of the "
                  "longest episode, got \"" + cells[c_extrinsic] + "\"");
    }
    if (!rows.empty() && r.step < rows.back().step) {
      throw Error(where + ": column 'step': decreases (rows must be in training order)");
    }
    rows.push_back(r);
  }
  return rows;
}

// updates.csv: `step` is required; the discriminator's accuracies are optional columns whose
// cells are empty for PPO and otherwise in [0, 1].
std::vector<UpdateRecord> ReadUpdates(const fs::path& path) {
  if (!fs::exists(path)) throw Error(path.string() + ": missing (every run folder has one)");
  const CsvRows csv = ReadCsvRows(path);
  const std::optional<size_t> c_step = csv.Column("step");
  if (!c_step) throw Error(path.string() + ":1: missing column 'step' (expected step,update,buffer,...)");
  const std::optional<size_t> c_policy = csv.Column("d_accuracy_policy"), c_expert = csv.Column("d_accuracy_expert");
  std::vector<UpdateRecord> rows;
  for (const auto& [where, cells] : csv.rows) {
    UpdateRecord r;
    r.step = ParseCsvInteger(cells[*c_step], where + ": column 'step'", 0, kMaxSteps);
    if (!rows.empty() && r.step < rows.back().step) {
      throw Error(where + ": column 'step': decreases (rows must be in training order)");
    }
    auto accuracy = [&](std::optional<size_t> c, const char* name) -> std::optional<double> {
      if (!c || cells[*c].empty()) return std::nullopt;
      const double v = ParseCsvNumber(cells[*c], where + ": column '" + name + "'");
      if (v < 0 || v > 1) throw Error(where + ": column '" + name + "': expected a value in [0, 1]");
      return v;
    };
    r.d_accuracy_policy = accuracy(c_policy, "d_accuracy_policy");
    r.d_accuracy_expert = accuracy(c_expert, "d_accuracy_expert");
    rows.push_back(r);
  }
  return rows;
}

std::array<double, 3> Vector3(const json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
      !v[2].is_number()) {
    throw Error(where + ": expected [x, y, z]");
  }
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

EvaluationRecord ReadEvaluation(const fs::path& path, const SceneOutline& outline) {
  const json j = LoadJsonFile(path);
  const JsonReader r(j, path.string());
  EvaluationRecord e;
  e.backend = CheckName(r.String("backend"), path.string() + ": key 'backend'");
  e.success_rate = r.Number("success_rate");
  e.tear_rate = r.Number("tear_rate");
  const json& per = r.Get("per_start");
  const size_t expected = static_cast<size_t>(outline.nx) * outline.ny;
  if (!per.is_array() || per.size() != expected) {
    throw Error(path.string() + ": key 'per_start': expected an array of " +
                std::to_string(expected) + " starts (the scene's " + std::to_string(outline.nx) +
                "x" + std::to_string(outline.ny) + " grid)");
  }
  for (size_t i = 0; i < per.size(); ++i) {
    const std::string where = path.string() + ": per_start[" + std::to_string(i) + "]";
    const JsonReader s(per[i], where);
    StartRecord rec;
    rec.start_mm = Vector3(s.Get("start_mm"), where + ".start_mm");
    rec.success = s.Boolean("success");
    rec.tear = s.Boolean("tear");
    rec.steps = s.Integer("steps", 0);
    const json& g = s.Get("grasp_to_tumour_mm");
    if (g.is_number() && g.get<double>() >= 0) {
      rec.grasp_to_tumour_mm = g.get<double>();
    } else if (!g.is_null()) {
      throw Error(where + ".grasp_to_tumour_mm: expected a number >= 0 or null");
    }
    const json& x = s.Get("exposure");
    if (x.is_number()) {
      rec.exposure = x.get<double>();
      if (!(*rec.exposure >= 0 && *rec.exposure <= 1)) {
        throw Error(where + ".exposure: expected a number in [0, 1] or null");
      }
    } else if (!x.is_null()) {
      throw Error(where + ".exposure: expected a number in [0, 1] or null");
    }
    // The heatmap puts start i at cell (i % nx, i / nx); a file in another order would draw
    // a wrong figure without any error, so the order is checked here.
    const auto p = outline.GridPoint(static_cast<int>(i % outline.nx),
                                     static_cast<int>(i / outline.nx));
    if (std::abs(rec.start_mm[0] - p[0]) > 0.5 || std::abs(rec.start_mm[1] - p[1]) > 0.5) {
      throw Error(where + ".start_mm: expected x,y = " + FormatNumber(p[0]) + "," +
                  FormatNumber(p[1]) + " mm (grid order, x fastest), got " +
                  FormatNumber(rec.start_mm[0]) + "," + FormatNumber(rec.start_mm[1]));
    }
    e.per_start.push_back(rec);
  }
  return e;
}

// Sums each training session's span in timing.csv (see RunRecord::active_seconds).
void ReadTiming(const fs::path& path, RunRecord* run) {
  CsvReader in(ReadFile(path), path.string());
  if (!in.Next() || in.line() != 1 || in.text() != "unix_time_s,step,event") {
    throw Error(path.string() + ":1: expected the header unix_time_s,step,event");
  }
  in.SetColumnNames(in.fields());
  double seconds = 0, t0 = 0, t_last = 0;
  std::int64_t steps = 0, s0 = 0, s_last = 0;
  bool open = false, from_zero = false, ended = false;
  auto close = [&] {
    if (open) seconds += t_last - t0, steps += s_last - s0;
    open = false;
  };
  bool first = true;
  while (in.Next()) {
    if (in.comment()) in.Fail("expected a record, got a comment line (this file has none)");
    in.ExpectFields(3);
    const std::string where = in.Where();
    const std::vector<std::string>& cells = in.fields();
    const double t = in.Number(0);
    const std::int64_t step = in.Integer(1, 0, kMaxSteps);
    if (cells[2] == "start") {
      close();
      if (first) from_zero = step == 0;
      ended = false;
      open = true;
      t0 = t_last = t;
      s0 = s_last = step;
    } else if (cells[2] == "checkpoint" || cells[2] == "end") {
      if (!open) throw Error(where + ": '" + cells[2] + "' before any 'start'");
      if (t < t_last || step < s_last) throw Error(where + ": time or step decreases within a session");
      t_last = t;
      s_last = step;
      ended = cells[2] == "end";
    } else {
      throw Error(where + ": column 'event': expected start, checkpoint or end, got \"" + cells[2] + "\"");
    }
    first = false;
  }
  close();
  run->active_seconds = seconds;
  run->active_steps = steps;
  run->timing_complete = from_zero && ended;
}

}  // namespace

PolicyFieldRecord ReadPolicyField(const fs::path& path) {
  PolicyFieldRecord f;
  f.csv = ReadFile(path);
  CsvReader in(f.csv, path.string());
  const std::string header = "x_mm,y_mm,z_mm,grasped,dx_mm,dy_mm,dz_mm,entropy,cos_to_goal";
  if (!in.Next() || in.line() != 1 || in.text() != header) {
    throw Error(path.string() + ":1: expected the header " + header);
  }
  in.SetColumnNames(in.fields());
  int points[2] = {0, 0}, toward[2] = {0, 0};
  while (in.Next()) {
    if (in.comment()) in.Fail("expected a record, got a comment line (this file has none)");
    in.ExpectFields(9);
    const std::string where = in.Where();
    const std::vector<std::string>& cells = in.fields();
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = in.Number(i);
    const bool first = points[0] + points[1] == 0;
    f.x_min_mm = first ? v[0] : std::min(f.x_min_mm, v[0]);
    f.x_max_mm = first ? v[0] : std::max(f.x_max_mm, v[0]);
    f.z_min_mm = first ? v[2] : std::min(f.z_min_mm, v[2]);
    f.z_max_mm = first ? v[2] : std::max(f.z_max_mm, v[2]);
    const std::string& g = cells[3];
    if (g != "0" && g != "1") throw Error(where + ": column 'grasped': expected 0 or 1, got \"" + g + "\"");
    const int panel = g == "1";
    ++points[panel];
    if (!cells[8].empty()) {
      const double c = ParseCsvNumber(cells[8], where + ": column 'cos_to_goal'");
      if (c < -1 - 1e-9 || c > 1 + 1e-9) throw Error(where + ": column 'cos_to_goal': expected [-1, 1]");
      if (c > 0.5) ++toward[panel];
    }
  }
  if (points[0] == 0 || points[0] != points[1]) {
    throw Error(path.string() + ": expected the same, non-zero number of rows with the gripper "
                "open and closed, got " + std::to_string(points[0]) + " and " + std::to_string(points[1]));
  }
  f.points = points[0];
  f.open_toward_goal = static_cast<double>(toward[0]) / points[0];
  f.grasped_toward_goal = static_cast<double>(toward[1]) / points[1];
  return f;
}

double RunRecord::NormalisedReward(const EpisodeRecord& e) const {
  return e.extrinsic / extrinsic_strength / static_cast<double>(max_episode_steps);
}

std::optional<double> RunRecord::WallSeconds() const {
  if (start_time.empty() || end_time.empty()) return std::nullopt;
  const std::string where = (dir / "manifest.json").string();
  return ParseUtcTime(end_time, where + ": key 'end_time'") -
         ParseUtcTime(start_time, where + ": key 'start_time'");
}

RunRecord LoadRun(const fs::path& dir, const SceneOutline& outline) {
  RunRecord run;
  run.dir = dir;
  run.name = CheckName(dir.filename().string(), dir.string() + ": run folder name");
  const fs::path manifest_path = dir / "manifest.json";
  const json manifest = LoadJsonFile(manifest_path);
  const JsonReader m(manifest, manifest_path.string());
  if (m.String("task") != "retraction") {
    throw Error(manifest_path.string() + ": key 'task': expected \"retraction\"");
  }
  // Names become parts of output file names and figure scripts: only the names rule passes.
  run.algo = CheckName(m.String("algo"), manifest_path.string() + ": key 'algo'");
  if (manifest.contains("variant")) {
    run.variant_of = run.algo;
    run.algo = CheckName(m.String("variant"), manifest_path.string() + ": key 'variant'");
    if (manifest.contains("variant_changes")) run.variant_changes = m.String("variant_changes");
  }
  run.backend = CheckName(m.String("backend"), manifest_path.string() + ": key 'backend'");
  run.seed = m.Integer("seed", 0);
  // An external policy's run (eval --policy-cmd, the Python module's evaluate()) may have trained
  // outside the suite for an unknown number of steps: 0 is allowed there.
  run.external = manifest.contains("external");
  run.steps = m.Integer("steps", run.external ? 0 : 1);
  if (run.steps > kMaxSteps) throw Error(manifest_path.string() + ": key 'steps': expected at most 1e12");
  run.start_time = m.String("start_time");
  if (manifest.contains("end_time")) run.end_time = m.String("end_time");
  run.finished = manifest.contains("finished") && m.Boolean("finished");
  // Times are checked now so a bad one is reported as bad input, not later mid-report.
  const double started = ParseUtcTime(run.start_time, manifest_path.string() + ": key 'start_time'");
  if (!run.end_time.empty() &&
      ParseUtcTime(run.end_time, manifest_path.string() + ": key 'end_time'") < started) {
    throw Error(manifest_path.string() + ": key 'end_time': " + run.end_time + " is before start_time " +
                run.start_time);
  }
  if (manifest.contains("machine")) {
    const JsonReader machine(m.Get("machine"), manifest_path.string() + ": key 'machine'");
    // Both keys are optional: MachineDescription() leaves out what the machine does not report.
    const json& mj = m.Get("machine");
    run.machine = mj.contains("cpu") ? machine.String("cpu") : "unknown CPU";
    if (mj.contains("cores")) run.machine += ", " + std::to_string(machine.Integer("cores", 1)) + " cores";
  }

  const YamlMap config = YamlMap::LoadFile(dir / "config.yaml");
  run.extrinsic_strength =
      config.Map("reward_signals").Map("extrinsic").Number("strength", 1e-9, 1e9);

  // The run's own episode cap if its manifest records it (jobs since this key existed), else the
  // scene's or the report's --episode-steps.
  run.max_episode_steps = manifest.contains("max_episode_steps")
                              ? std::min<std::int64_t>(m.Integer("max_episode_steps", 1), kMaxSteps)
                              : outline.max_episode_steps;
  run.episodes = ReadEpisodes(dir / "episodes.csv", run.max_episode_steps);
  run.updates = ReadUpdates(dir / "updates.csv");
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string file = entry.path().filename().string();
    const std::string suffix = ".json";
    for (const std::string prefix : {"evaluation-", "validation-"}) {
      if (file.size() <= prefix.size() + suffix.size() || !file.starts_with(prefix) ||
          !file.ends_with(suffix)) {
        continue;
      }
      const bool validation = prefix == "validation-";
      if (validation && !outline.has_validation_grid) {
        throw Error(entry.path().string() + ": the scene has no validation_grid to read it against");
      }
      EvaluationRecord e = ReadEvaluation(entry.path(), validation ? outline.ValidationOutline() : outline);
      const std::string named =
          file.substr(prefix.size(), file.size() - prefix.size() - suffix.size());
      if (e.backend != named) {
        throw Error(entry.path().string() + ": key 'backend': \"" + e.backend +
                    "\" does not match the file name's \"" + named + "\"");
      }
      (validation ? run.validations : run.evaluations).emplace(named, std::move(e));
    }
  }
  // Checkpoint selection (docs/suite.md "Checkpoint selection"), if the job ran it.
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string file = entry.path().filename().string();
    const std::string prefix = "selected-evaluation-", suffix = ".json";
    if (file.size() <= prefix.size() + suffix.size() || !file.starts_with(prefix) || !file.ends_with(suffix)) continue;
    EvaluationRecord e = ReadEvaluation(entry.path(), outline);
    const std::string named = file.substr(prefix.size(), file.size() - prefix.size() - suffix.size());
    if (e.backend != named) {
      throw Error(entry.path().string() + ": key 'backend': \"" + e.backend +
                  "\" does not match the file name's \"" + named + "\"");
    }
    run.selected_evaluations.emplace(named, std::move(e));
  }
  const fs::path selection = dir / ("selection-" + run.backend + ".json");
  if (fs::is_regular_file(selection)) {
    const json j = LoadJsonFile(selection);
    const JsonReader r(j, selection.string());
    run.selected_step = std::min<std::int64_t>(r.Integer("selected_step", 0), kMaxSteps);
    run.selected_validation_ate = r.Number("selected_validation_ate");
    if (run.selected_validation_ate < 0 || run.selected_validation_ate > 1)
      throw Error(selection.string() + ": key 'selected_validation_ate': expected a number in [0, 1]");
  }
  if (fs::is_regular_file(dir / "frames" / "montage.png")) run.montage = dir / "frames" / "montage.png";
  if (fs::is_regular_file(dir / "policy_field.csv")) run.policy_field = ReadPolicyField(dir / "policy_field.csv");
  if (fs::is_regular_file(dir / "value_line.csv")) run.value_line = ReadValueLine(dir / "value_line.csv");
  if (fs::is_regular_file(dir / "timing.csv")) ReadTiming(dir / "timing.csv", &run);
  return run;
}

std::vector<RunRecord> LoadRuns(const fs::path& runs_dir, const SceneOutline& outline) {
  if (!fs::is_directory(runs_dir)) throw Error(runs_dir.string() + ": not a directory");
  // The middle part is an algorithm or a suite variant's name (which may hold '-').
  const std::regex kRunName("[A-Za-z0-9_]+-[A-Za-z0-9_-]+-seed[0-9]+");
  std::vector<fs::path> dirs;
  for (const auto& entry : fs::directory_iterator(runs_dir)) {
    if (!entry.is_directory()) continue;
    if (fs::exists(entry.path() / "manifest.json")) {
      dirs.push_back(entry.path());
    } else if (std::regex_match(entry.path().filename().string(), kRunName)) {
      // Named like a run but without a manifest: a job that never started or a copy gone
      // wrong. Leaving it out silently would make a report with a seed missing.
      throw Error((entry.path() / "manifest.json").string() + ": missing");
    }
  }
  if (dirs.empty()) {
    throw Error(runs_dir.string() +
                ": no run folders (expected sub-folders like xpbd-ppo-seed1/ with manifest.json)");
  }
  std::sort(dirs.begin(), dirs.end());  // directory order is arbitrary; the report is not
  std::vector<RunRecord> runs;
  for (const fs::path& d : dirs) runs.push_back(LoadRun(d, outline));
  return runs;
}

}  // namespace rb

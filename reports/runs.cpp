#include "retractbench/reports/runs.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/json_file.h"
#include "retractbench/common/names.h"
#include "retractbench/common/yaml_map.h"
#include "retractbench/reports/csv.h"

namespace rb {
namespace fs = std::filesystem;
using nlohmann::json;

std::array<double, 2> SceneOutline::GridPoint(int ix, int iy) const {
  // A single row or column sits at the range's start, as the suite's grid does.
  const double fx = nx > 1 ? static_cast<double>(ix) / (nx - 1) : 0.0;
  const double fy = ny > 1 ? static_cast<double>(iy) / (ny - 1) : 0.0;
  return {grid_x_mm[0] + fx * (grid_x_mm[1] - grid_x_mm[0]),
          grid_y_mm[0] + fy * (grid_y_mm[1] - grid_y_mm[0])};
}

SceneOutline SceneOutline::ValidationOutline() const {
  SceneOutline v = *this;
  v.grid_x_mm = validation_x_mm;
  v.grid_y_mm = validation_y_mm;
  v.nx = validation_nx;
  v.ny = validation_ny;
  return v;
}

namespace {

std::array<double, 2> Range(const YamlMap& m, const std::string& key) {
  const std::vector<double> v = m.Numbers(key);
  if (v.size() != 2 || !(v[0] < v[1])) {
    throw Error(m.Where(key) + ": expected [min, max] with min < max");
  }
  return {v[0], v[1]};
}

json ParseJsonFile(const fs::path& path) { return LoadJsonFile(path); }

// Typed access to a JSON object with messages naming the file and key.
class JsonReader {
 public:
  JsonReader(const json& j, std::string where) : j_(j), where_(std::move(where)) {
    if (!j_.is_object()) throw Error(where_ + ": expected a JSON object");
  }
  const json& Get(const std::string& key) const {
    auto it = j_.find(key);
    if (it == j_.end()) throw Error(where_ + ": missing key '" + key + "'");
    return *it;
  }
  std::string String(const std::string& key) const {
    const json& v = Get(key);
    if (!v.is_string()) throw Error(where_ + ": key '" + key + "': expected a string");
    return v.get<std::string>();
  }
  std::int64_t Integer(const std::string& key, std::int64_t lo) const {
    const json& v = Get(key);
    const bool too_big = v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX);
    if (!v.is_number_integer() || too_big || v.get<std::int64_t>() < lo) {
      throw Error(where_ + ": key '" + key + "': expected an integer >= " + std::to_string(lo));
    }
    return v.get<std::int64_t>();
  }
  double Number(const std::string& key) const {
    const json& v = Get(key);
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      throw Error(where_ + ": key '" + key + "': expected a finite number");
    }
    return v.get<double>();
  }
  bool Boolean(const std::string& key) const {
    const json& v = Get(key);
    if (!v.is_boolean()) throw Error(where_ + ": key '" + key + "': expected true or false");
    return v.get<bool>();
  }
  const std::string& where() const { return where_; }

 private:
  const json& j_;
  std::string where_;
};

double ParseCell(const std::string& cell, const std::string& where) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(cell, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != cell.size() || !std::isfinite(v)) {
    throw Error(where + ": expected a finite number, got \"" + cell + "\"");
  }
  return v;
}

// A whole number in [lo, hi] written as digits (with an optional '-'): "12.5", "1e30" (which
// would overflow int64) and "12abc" are refused.
std::int64_t ParseIntegerCell(const std::string& cell, const std::string& where, std::int64_t lo,
                              std::int64_t hi) {
  std::int64_t v = 0;
  const char* end = cell.data() + cell.size();
  const auto [ptr, ec] = std::from_chars(cell.data(), end, v);
  if (cell.empty() || ec != std::errc() || ptr != end || v < lo || v > hi) {
    throw Error(where + ": expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                "], got \"" + cell + "\"");
  }
  return v;
}

// Environment steps of any run: far beyond any training, far below int64 overflow.
constexpr std::int64_t kMaxSteps = 1'000'000'000'000;

// A CSV file with a header line: the header's cells and each non-empty record's cells with its
// "FILE:LINE" for messages. Every record must have as many cells as the header.
struct CsvRows {
  std::vector<std::string> header;
  std::vector<std::pair<std::string, std::vector<std::string>>> rows;  // (where, cells)

  std::optional<size_t> Column(const std::string& name) const {
    auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return std::nullopt;
    return static_cast<size_t>(it - header.begin());
  }
};

CsvRows ReadCsvRows(const fs::path& path) {
  const std::string text = ReadFile(path);
  // Every writer ends each row with a newline: a last line without one is a cut-off write, whose
  // last number may be short ("-0.52" of "-0.5213").
  if (!text.empty() && text.back() != '\n') {
    const size_t lines = static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
    throw Error(path.string() + ":" + std::to_string(lines) +
                ": the last line does not end with a newline (a truncated file?)");
  }
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw Error(path.string() + ":1: empty file, expected a header");
  CsvRows csv;
  csv.header = SplitCsvLine(line);
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    std::vector<std::string> cells = SplitCsvLine(line);
    std::string where = path.string() + ":" + std::to_string(number);
    if (cells.size() != csv.header.size()) {
      throw Error(where + ": expected " + std::to_string(csv.header.size()) + " cells, got " +
                  std::to_string(cells.size()));
    }
    csv.rows.emplace_back(std::move(where), std::move(cells));
  }
  return csv;
}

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
    r.step = ParseIntegerCell(cells[c_step], where + ": column 'step'", 1, kMaxSteps);
    r.length = ParseIntegerCell(cells[c_length], where + ": column 'length'", 1, kMaxSteps);
    r.extrinsic = ParseCell(cells[c_extrinsic], where + ": column 'reward_extrinsic'");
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
    r.step = ParseIntegerCell(cells[*c_step], where + ": column 'step'", 0, kMaxSteps);
    if (!rows.empty() && r.step < rows.back().step) {
      throw Error(where + ": column 'step': decreases (rows must be in training order)");
    }
    auto accuracy = [&](std::optional<size_t> c, const char* name) -> std::optional<double> {
      if (!c || cells[*c].empty()) return std::nullopt;
      const double v = ParseCell(cells[*c], where + ": column '" + name + "'");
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
  const json j = ParseJsonFile(path);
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
  std::istringstream in(ReadFile(path));
  std::string line;
  if (!std::getline(in, line) || line != "unix_time_s,step,event") {
    throw Error(path.string() + ":1: expected the header unix_time_s,step,event");
  }
  double seconds = 0, t0 = 0, t_last = 0;
  std::int64_t steps = 0, s0 = 0, s_last = 0;
  bool open = false, from_zero = false, ended = false;
  auto close = [&] {
    if (open) seconds += t_last - t0, steps += s_last - s0;
    open = false;
  };
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(number);
    const std::vector<std::string> cells = SplitCsvLine(line);
    if (cells.size() != 3) throw Error(where + ": expected 3 cells, got " + std::to_string(cells.size()));
    const double t = ParseCell(cells[0], where + ": column 'unix_time_s'");
    const std::int64_t step = ParseIntegerCell(cells[1], where + ": column 'step'", 0, kMaxSteps);
    if (cells[2] == "start") {
      close();
      if (number == 2) from_zero = step == 0;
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
  std::istringstream in(f.csv);
  std::string line;
  const std::string header = "x_mm,y_mm,z_mm,grasped,dx_mm,dy_mm,dz_mm,entropy,cos_to_goal";
  if (!std::getline(in, line) || line != header) {
    throw Error(path.string() + ":1: expected the header " + header);
  }
  int points[2] = {0, 0}, toward[2] = {0, 0};
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(number);
    const std::vector<std::string> cells = SplitCsvLine(line);
    if (cells.size() != 9) {
      throw Error(where + ": expected 9 cells, got " + std::to_string(cells.size()));
    }
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = ParseCell(cells[i], where + ": column " + std::to_string(i + 1));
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
      const double c = ParseCell(cells[8], where + ": column 'cos_to_goal'");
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

SceneOutline LoadSceneOutline(const fs::path& scene_file) {
  const YamlMap scene = YamlMap::LoadFile(scene_file);
  SceneOutline o;
  const YamlMap fat = scene.Map("fat");
  o.fat_x_mm = Range(fat, "x_range_mm");
  o.fat_y_mm = Range(fat, "y_range_mm");
  o.attachment = fat.String("attachment");
  if (o.attachment != "x_min" && o.attachment != "x_max" && o.attachment != "y_min" &&
      o.attachment != "y_max") {
    throw Error(fat.Where("attachment") + ": expected x_min, x_max, y_min or y_max");
  }
  const YamlMap grid = scene.Map("evaluation_grid");
  o.grid_x_mm = Range(grid, "x_range_mm");
  o.grid_y_mm = Range(grid, "y_range_mm");
  o.nx = grid.Integer("nx", 1, 100);
  o.ny = grid.Integer("ny", 1, 100);
  if (auto v = scene.OptionalMap("validation_grid")) {
    o.has_validation_grid = true;
    o.validation_x_mm = Range(*v, "x_range_mm");
    o.validation_y_mm = Range(*v, "y_range_mm");
    o.validation_nx = v->Integer("nx", 1, 100);
    o.validation_ny = v->Integer("ny", 1, 100);
  }
  auto vector3 = [](const YamlMap& m, const std::string& key) {
    const std::vector<double> v = m.Numbers(key);
    if (v.size() != 3) throw Error(m.Where(key) + ": expected [x, y, z]");
    return std::array<double, 3>{v[0], v[1], v[2]};
  };
  const YamlMap kidney = scene.Map("kidney"), tumour = scene.Map("tumour");
  o.kidney_centre_mm = vector3(kidney, "centre_mm");
  o.kidney_semi_axes_mm = vector3(kidney, "semi_axes_mm");
  o.tumour_centre_mm = vector3(tumour, "centre_mm");
  o.tumour_radius_mm = tumour.Number("radius_mm");
  o.target_mm = vector3(scene, "target_mm");
  o.max_episode_steps = scene.Map("task").Integer("max_steps", 1, 1000000000);
  return o;
}

double ParseUtcTime(const std::string& text, const std::string& where) {
  std::tm tm{};
  char z = 0;
  int n = std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%c", &tm.tm_year, &tm.tm_mon,
                      &tm.tm_mday, &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &z);
  if (n != 7 || z != 'Z') {
    throw Error(where + ": expected a UTC time like 2026-01-31T12:00:00Z, got \"" + text + "\"");
  }
  // timegm would normalise 2026-02-30 to March 2nd: every field is checked by a round trip.
  const std::tm given = tm;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  const std::time_t t = timegm(&tm);
  std::tm back{};
  gmtime_r(&t, &back);
  if (given.tm_year < 1970 || given.tm_year > 9999 || back.tm_year + 1900 != given.tm_year ||
      back.tm_mon + 1 != given.tm_mon || back.tm_mday != given.tm_mday || back.tm_hour != given.tm_hour ||
      back.tm_min != given.tm_min || back.tm_sec != given.tm_sec || given.tm_sec > 59) {
    throw Error(where + ": \"" + text + "\" is not a valid date and time (expected 1970..9999, "
                "months 01-12, days of the month, hours 00-23, minutes and seconds 00-59)");
  }
  return static_cast<double>(t);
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
  const json manifest = ParseJsonFile(manifest_path);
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
  if (fs::is_regular_file(dir / "frames" / "montage.png")) run.montage = dir / "frames" / "montage.png";
  if (fs::is_regular_file(dir / "policy_field.csv")) run.policy_field = ReadPolicyField(dir / "policy_field.csv");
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
                ": no run folders (expected sub-folders like bullet-ppo-seed1/ with manifest.json)");
  }
  std::sort(dirs.begin(), dirs.end());  // directory order is arbitrary; the report is not
  std::vector<RunRecord> runs;
  for (const fs::path& d : dirs) runs.push_back(LoadRun(d, outline));
  return runs;
}

}  // namespace rb

#include "retractbench/demos/demo_file.h"

#include <cmath>
#include <optional>
#include <cstdio>
#include <set>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/csv.h"
#include "retractbench/common/error.h"
#include "retractbench/task/retraction_environment.h"

namespace rb {
namespace {

constexpr char kTitle[] = "# retractbench demonstrations";
constexpr char kUnits[] =
    "state lengths in cm (p, q, p_T, |p-q|, |p-p_T|), g in {0,1}; action beta in {-1,0,1} per "
    "axis (one unit = the scene's step); reward per step (paper eq. 2)";
constexpr char kRows[] =
    "state before the action, the action, the reward after it; done = 1 on the terminal "
    "(successful) step";
constexpr char kColumns[] =
    "episode,t,p_x,p_y,p_z,q_x,q_y,q_z,pT_x,pT_y,pT_z,d_q,d_T,g,a_x,a_y,a_z,reward,done";
constexpr int kColumnCount = 19;

constexpr double kCm = 100.0;          // state units per metre
constexpr double kStateTol = 1e-5;     // cm: the printed 6 decimals plus a norm's rounding
constexpr double kRewardTol = 1e-6;    // reward recomputed from printed positions

void AppendFixed(std::string& out, double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string_view s(buf);
  // "-0.000000" and "0.000000" are the same value; print one spelling so files compare.
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string_view::npos) s.remove_prefix(1);
  out += s;
}

struct ParsedRow {
  long episode = 0, t = 0;
  DemoStep step;
  std::string where;
};

// The current record of `in` (its column names set from kColumns).
ParsedRow ParseRow(const CsvReader& in) {
  in.ExpectFields(kColumnCount);
  ParsedRow r;
  r.where = in.Where();
  r.episode = in.Integer(0, 0, 1'000'000'000);
  r.t = in.Integer(1, 0, 1'000'000'000);
  for (int i = 0; i < 12; ++i) r.step.state[i] = in.Number(2 + i);
  for (int i = 0; i < 3; ++i) r.step.action[i] = static_cast<int>(in.Integer(14 + i, -1, 1));
  r.step.reward = in.Number(17);
  r.step.done = in.Integer(18, 0, 1) == 1;
  return r;
}

Eigen::Vector3d Tip(const TaskState& s) { return Eigen::Vector3d(s[0], s[1], s[2]) / kCm; }

std::string Cm(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6f, %.6f, %.6f)", v.x(), v.y(), v.z());
  return buf;
}

// The state alone: q, p_T as the scene's, distances consistent, g a flag, tip in the workspace.
void CheckState(const ParsedRow& r, const Scene& scene) {
  const TaskState& s = r.step.state;
  const Eigen::Vector3d p(s[0], s[1], s[2]), q(s[3], s[4], s[5]), pT(s[6], s[7], s[8]);
  const Eigen::Vector3d scene_q = scene.tumour.centre * kCm, scene_pT = scene.target * kCm;
  if ((q - scene_q).cwiseAbs().maxCoeff() > kStateTol) {
    throw Error(r.where + ": q " + Cm(q) + " cm is not scene '" + scene.name + "''s tumour centre " +
                Cm(scene_q) + " cm");
  }
  if ((pT - scene_pT).cwiseAbs().maxCoeff() > kStateTol) {
    throw Error(r.where + ": p_T " + Cm(pT) + " cm is not scene '" + scene.name + "''s target " +
                Cm(scene_pT) + " cm");
  }
  const double tol = kStateTol;
  if ((Tip(s) - scene.workspace.Clamp(Tip(s))).cwiseAbs().maxCoeff() > tol / kCm) {
    throw Error(r.where + ": tip " + Cm(p) + " cm lies outside the scene's workspace");
  }
  if (std::abs(s[9] - (p - q).norm()) > tol) {
    throw Error(r.where + ": d_q = " + std::to_string(s[9]) + " cm, expected |p - q| = " +
                std::to_string((p - q).norm()) + " cm");
  }
  if (std::abs(s[10] - (p - pT).norm()) > tol) {
    throw Error(r.where + ": d_T = " + std::to_string(s[10]) + " cm, expected |p - p_T| = " +
                std::to_string((p - pT).norm()) + " cm");
  }
  if (s[11] != 0.0 && s[11] != 1.0) {
    throw Error(r.where + ": g = " + std::to_string(s[11]) + ", expected 0 or 1");
  }
}

double RewardOf(const TaskState& next, const Scene& scene) {
  const double k = 0.5 / scene.workspace.Diagonal();
  const Eigen::Vector3d p = Tip(next);
  if (next[11] == 1.0) return -(p - scene.target).norm() * k;
  return -(p - scene.tumour.centre).norm() * k - 0.5;
}

// Consecutive rows of one episode: the move follows the action, the reward the next state.
void CheckTransition(const ParsedRow& r, const ParsedRow& next, const Scene& scene) {
  const double step_cm = scene.task.step * kCm;
  for (int axis = 0; axis < 3; ++axis) {
    const double delta = next.step.state[axis] - r.step.state[axis];
    const int a = r.step.action[axis];
    const bool moved = std::abs(delta) > kStateTol;
    if (std::abs(delta) > step_cm + kStateTol || (moved && (delta > 0 ? 1 : -1) != a)) {
      throw Error(next.where + ": the tip moved " + std::to_string(delta) + " cm along " +
                  "xyz"[axis] + " after action " + std::to_string(a) + " on the previous row" +
                  " (expected a move of at most " + std::to_string(step_cm) +
                  " cm in the action's direction, or none when blocked)");
    }
  }
  const double expected = RewardOf(next.step.state, scene);
  if (std::abs(r.step.reward - expected) > kRewardTol) {
    throw Error(r.where + ": reward " + std::to_string(r.step.reward) + " is not the reward of the " +
                "next row's state (" + std::to_string(expected) + ", paper eq. 2)");
  }
}

void CheckTerminal(const ParsedRow& r, const Scene& scene) {
  const double k = 0.5 / scene.workspace.Diagonal();
  // After the grasp the reward is -|p - p_T| k: a terminal step must have ended within reach.
  if (-r.step.reward / k > scene.task.success_distance + 1e-6) {
    throw Error(r.where + ": done = 1 but the reward " + std::to_string(r.step.reward) +
                " puts the tip " + std::to_string(-r.step.reward / k * 1e3) +
                " mm from p_T (success needs the grasp and at most " +
                std::to_string(scene.task.success_distance * 1e3) + " mm)");
  }
}

}  // namespace

std::int64_t DemoSet::num_steps() const {
  std::int64_t n = 0;
  for (const auto& e : episodes) n += static_cast<std::int64_t>(e.steps.size());
  return n;
}

std::string FormatDemoSet(const DemoSet& demos) {
  const DemoMetadata& m = demos.metadata;
  std::string out;
  out.reserve(160 * static_cast<std::size_t>(demos.num_steps()) + 1024);
  auto meta = [&out](const std::string& key, const std::string& value) {
    if (value.find('\n') != std::string::npos) throw Error("demo metadata '" + key + "': newline in value");
    // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
    out.append("# ").append(key).append(": ").append(value).append("\n");
  };
  out += std::string(kTitle) + "\n";
  meta("format", kDemoFormat);
  meta("scene", m.scene);
  meta("source", m.source);
  meta("generator", m.generator);
  meta("backend", m.backend);
  meta("seed", m.seed);
  meta("units", kUnits);
  meta("rows", kRows);
  for (const auto& [k, v] : m.extra) meta(k, v);
  out += std::string(kColumns) + "\n";
  for (std::size_t e = 0; e < demos.episodes.size(); ++e) {
    const auto& steps = demos.episodes[e].steps;
    for (std::size_t t = 0; t < steps.size(); ++t) {
      const DemoStep& s = steps[t];
      out.append(std::to_string(e)).append(",").append(std::to_string(t));
      for (double v : s.state) {
        out += ',';
        AppendFixed(out, v, 6);
      }
      for (int a : s.action) out.append(",").append(std::to_string(a));
      out += ',';
      AppendFixed(out, s.reward, 9);
      out += s.done ? ",1\n" : ",0\n";
    }
  }
  return out;
}

void WriteDemoSet(const std::filesystem::path& path, const DemoSet& demos) {
  WriteFileAtomic(path, FormatDemoSet(demos));
}

DemoSet ParseDemoSet(const std::string& text, const std::string& source, const Scene& scene) {
  DemoSet demos;
  DemoMetadata& m = demos.metadata;
  CsvReader in(text, source);
  auto where = [&] { return in.Where(); };

  // Header: `# key: value` lines up to the column line.
  std::set<std::string> seen;
  bool columns = false;
  while (in.Next()) {
    const std::string& line = in.text();
    if (line == kTitle) continue;
    if (line == kColumns) {
      columns = true;
      in.SetColumnNames(in.fields());
      break;
    }
    if (!in.comment()) {
      throw Error(where() + ": expected a '# key: value' metadata line or the column line \"" +
                  kColumns + "\"");
    }
    const std::size_t colon = line.find(": ");
    if (colon == std::string::npos || colon < 3 || line.compare(0, 2, "# ") != 0) continue;  // prose
    const std::string key = line.substr(2, colon - 2), value = line.substr(colon + 2);
    if (!seen.insert(key).second) throw Error(where() + ": metadata key '" + key + "' given twice");
    if (key == "format") {
      if (value != kDemoFormat) {
        throw Error(where() + ": format \"" + value + "\" is not supported (expected \"" + kDemoFormat + "\")");
      }
    } else if (key == "scene") {
      if (value != scene.name) {
        throw Error(where() + ": the file was made for scene '" + value + "', expected '" + scene.name +
                    "' (pass the matching --scene)");
      }
      m.scene = value;
    } else if (key == "units") {
      if (value != kUnits) throw Error(where() + ": units \"" + value + "\", expected \"" + kUnits + "\"");
    } else if (key == "rows") {
      // Descriptive; the writer always writes the canonical text.
    } else if (key == "source") {
      m.source = value;
    } else if (key == "generator") {
      m.generator = value;
    } else if (key == "backend") {
      m.backend = value;
    } else if (key == "seed") {
      m.seed = value;
    } else {
      m.extra.emplace_back(key, value);
    }
  }
  for (const char* key : {"format", "scene", "source", "units"}) {
    if (!seen.count(key)) throw Error(source + ": missing metadata line '# " + std::string(key) + ": ...'");
  }
  if (!columns) throw Error(source + ": missing the column line \"" + std::string(kColumns) + "\"");

  std::optional<ParsedRow> previous;
  auto finish_episode = [&](const ParsedRow& last) {
    if (last.step.done) CheckTerminal(last, scene);
  };
  while (in.Next()) {
    if (in.comment()) in.Fail("expected a demonstration row, got a comment line (metadata goes before the column line)");
    ParsedRow r = ParseRow(in);
    CheckState(r, scene);
    const long next_episode = previous ? previous->episode + 1 : 0;
    if (previous && r.episode == previous->episode) {
      if (previous->step.done) {
        throw Error(previous->where + ": done = 1 on a row that is not its episode's last");
      }
      if (r.t != previous->t + 1) {
        throw Error(where() + ": t = " + std::to_string(r.t) + ", expected " + std::to_string(previous->t + 1));
      }
      CheckTransition(*previous, r, scene);
    } else {
      if (r.episode != next_episode) {
        throw Error(where() + ": episode " + std::to_string(r.episode) + ", expected " +
                    (previous ? std::to_string(previous->episode) + " or " : std::string()) +
                    std::to_string(next_episode) + " (episodes are numbered 0, 1, ... in order)");
      }
      if (r.t != 0) throw Error(where() + ": an episode starts at t = 0, got " + std::to_string(r.t));
      if (previous) finish_episode(*previous);
      demos.episodes.emplace_back();
    }
    demos.episodes.back().steps.push_back(r.step);
    previous = std::move(r);
  }
  if (previous) finish_episode(*previous);
  if (demos.episodes.empty()) throw Error(source + ": no demonstration rows after the column line");
  return demos;
}

DemoSet ReadDemoSet(const std::filesystem::path& path, const Scene& scene) {
  return ParseDemoSet(ReadFile(path), path.string(), scene);
}

Demonstrations ToDemonstrations(const DemoSet& demos) {
  Demonstrations out;
  out.observation_size = 12;
  out.branch_sizes = {3, 3, 3};
  out.episodes.reserve(demos.episodes.size());
  for (const RecordedEpisode& e : demos.episodes) {
    DemoEpisode p;
    for (const DemoStep& s : e.steps) {
      p.observations.emplace_back(s.state.begin(), s.state.end());
      p.actions.push_back({BranchIndexOfBeta(s.action[0]), BranchIndexOfBeta(s.action[1]),
                           BranchIndexOfBeta(s.action[2])});
      p.rewards.push_back(s.reward);
      p.done.push_back(s.done ? 1 : 0);
    }
    out.episodes.push_back(std::move(p));
  }
  return out;
}

Demonstrations LoadDemonstrations(const std::filesystem::path& path, const Scene& scene) {
  Demonstrations out = ToDemonstrations(ReadDemoSet(path, scene));
  // The file is in cm; the policy sees the scene's units. Lengths are the first 11 entries (g,
  // the last, is 0 or 1). Untouched in cm, so the default's demonstrations stay bit for bit.
  if (scene.task.observation_scale != kCm) {
    const double factor = scene.task.observation_scale / kCm;
    for (DemoEpisode& e : out.episodes) {
      for (std::vector<double>& o : e.observations) {
        for (size_t i = 0; i + 1 < o.size(); ++i) o[i] *= factor;
      }
    }
  }
  return out;
}

std::vector<GraspedStart> GraspedStartsOf(const DemoSet& demos) {
  std::vector<GraspedStart> starts;
  for (const RecordedEpisode& e : demos.episodes) {
    size_t first = 0;
    while (first < e.steps.size() && e.steps[first].state[11] == 0) ++first;
    if (first == e.steps.size()) continue;
    GraspedStart g;
    g.tip = Tip(e.steps[first].state);  // the file's cm, whatever the policy's units
    const size_t end = e.success() ? e.steps.size() - 1 : e.steps.size();
    for (size_t i = first; i < end; ++i) g.path.push_back(e.steps[i].action);
    starts.push_back(std::move(g));
  }
  return starts;
}

Demonstrations LoadDemonstrations(const std::filesystem::path& path, const Scene& scene, const NetworkIo& io) {
  Demonstrations out = LoadDemonstrations(path, scene);
  if (!io.split && !io.joint) return out;
  out.observation_size = io.observation_size();
  out.branch_sizes = io.branch_sizes();
  for (DemoEpisode& e : out.episodes) {
    for (std::vector<double>& o : e.observations) {
      TaskState s;
      std::copy(o.begin(), o.end(), s.begin());
      o = io.Observation(s);
    }
    for (std::vector<int>& a : e.actions) {
      a = io.Indices({BetaOfBranchIndex(a[0]), BetaOfBranchIndex(a[1]), BetaOfBranchIndex(a[2])});
    }
  }
  return out;
}

}  // namespace rb

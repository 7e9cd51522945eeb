#include "retractbench/demos/mlagents_import.h"

#include "retractbench/task/retraction_environment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "protobuf_wire.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/demos/replay.h"
#include "retractbench/common/validate.h"

namespace rb {

bool MlAgentsImportOptions::IsValid(std::string* why) const {
  return valid::Positive(why, "observation_units_per_m", observation_units_per_m, 1e6) &&
         valid::InRange(why, "q_tolerance", q_tolerance, 0.0, 1.0);
}
namespace {

using demos_detail::WireReader;

constexpr std::size_t kInitialPosition = 33;  // MetaDataBytes (32) + 1, DemonstrationWriter.cs

void ReadMeta(WireReader r, MlAgentsDemo& d) {
  int field, type;
  while (r.Next(&field, &type)) {
    if (field == 1 && type == demos_detail::kVarint) d.api_version = r.Int32();
    else if (field == 2 && type == demos_detail::kLengthDelimited) d.name = std::string(r.Bytes());
    else if (field == 3 && type == demos_detail::kVarint) d.number_steps = r.Int32();
    else if (field == 4 && type == demos_detail::kVarint) d.number_episodes = r.Int32();
    else if (field == 5 && type == demos_detail::kFixed32) d.mean_reward = r.Float();
    else r.Skip(type);
  }
}

void ReadBrain(WireReader r, MlAgentsDemo& d) {
  int field, type;
  while (r.Next(&field, &type)) {
    if (field == 3) r.Int32sInto(type, d.action_sizes);
    else if (field == 6 && type == demos_detail::kVarint) d.action_space_type = r.Int32();
    else if (field == 7 && type == demos_detail::kLengthDelimited) d.brain_name = std::string(r.Bytes());
    else r.Skip(type);
  }
}

void ReadObservation(WireReader r, MlAgentsPair& p) {
  std::vector<int> shape;
  std::vector<float> data;
  int field, type;
  while (r.Next(&field, &type)) {
    if (field == 1) {
      r.Int32sInto(type, shape);
    } else if (field == 3 && type == demos_detail::kLengthDelimited) {
      r.Bytes();
      p.compressed = true;
    } else if (field == 4 && type == demos_detail::kLengthDelimited) {
      WireReader floats = r.Sub("FloatData");
      int f2, t2;
      while (floats.Next(&f2, &t2)) {
        if (f2 == 1) floats.FloatsInto(t2, data);
        else floats.Skip(t2);
      }
    } else {
      r.Skip(type);
    }
  }
  p.observation_shapes.push_back(std::move(shape));
  p.observations.push_back(std::move(data));
}

void ReadAgentInfo(WireReader r, MlAgentsPair& p) {
  int field, type;
  while (r.Next(&field, &type)) {
    if (field == 7 && type == demos_detail::kFixed32) p.reward = r.Float();
    else if (field == 8 && type == demos_detail::kVarint) p.done = r.Bool();
    else if (field == 9 && type == demos_detail::kVarint) p.max_step_reached = r.Bool();
    else if (field == 10 && type == demos_detail::kVarint) p.agent_id = r.Int32();
    else if (field == 13 && type == demos_detail::kLengthDelimited) ReadObservation(r.Sub("ObservationProto"), p);
    else r.Skip(type);
  }
}

void ReadAction(WireReader r, MlAgentsPair& p) {
  int field, type;
  while (r.Next(&field, &type)) {
    if (field == 1) r.FloatsInto(type, p.actions);
    else r.Skip(type);
  }
}

MlAgentsPair ReadPair(WireReader r) {
  MlAgentsPair p;
  int field, type;
  while (r.Next(&field, &type)) {
    if (field == 1 && type == demos_detail::kLengthDelimited) ReadAgentInfo(r.Sub("AgentInfoProto"), p);
    else if (field == 2 && type == demos_detail::kLengthDelimited) ReadAction(r.Sub("AgentActionProto"), p);
    else r.Skip(type);
  }
  return p;
}

std::string Mm(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f) mm", p.x() * 1e3, p.y() * 1e3, p.z() * 1e3);
  return buf;
}

}  // namespace

MlAgentsDemo ParseMlAgentsDemo(const std::string& bytes, const std::string& source) {
  MlAgentsDemo d;
  WireReader file(bytes, source);
  ReadMeta(file.Sub("DemonstrationMetaProto"), d);
  if (d.api_version != 0 && d.api_version != 1) {
    throw Error(source + ": demonstration api_version " + std::to_string(d.api_version) +
                " (expected 0 or 1, the versions ML-Agents' loader accepts)");
  }
  if (file.position() > kInitialPosition) {
    throw Error(source + ": the metadata runs past byte " + std::to_string(kInitialPosition) +
                ", where the brain parameters must start");
  }
  if (bytes.size() <= kInitialPosition) throw Error(source + ": no brain parameters after the metadata");
  WireReader body(std::string_view(bytes).substr(kInitialPosition), source, kInitialPosition);
  ReadBrain(body.Sub("BrainParametersProto"), d);
  while (!body.AtEnd()) {
    d.pairs.push_back(ReadPair(body.Sub("AgentInfoActionPairProto #" + std::to_string(d.pairs.size()))));
    // As the loader: stop after the number of steps the metadata promises.
    if (d.number_steps > 0 && static_cast<int>(d.pairs.size()) == d.number_steps) break;
  }
  return d;
}

MlAgentsDemo ReadMlAgentsDemo(const std::filesystem::path& path) {
  return ParseMlAgentsDemo(ReadFile(path), path.string());
}

std::vector<MlAgentsEpisode> MlAgentsEpisodes(const MlAgentsDemo& d, const std::string& source) {
  if (d.action_space_type != 0) {
    throw Error(source + ": continuous action space; the retraction task needs discrete actions "
                "(3 branches of size 3)");
  }
  if (d.action_sizes != std::vector<int>{3, 3, 3}) {
    std::string got;
    for (int s : d.action_sizes) got += (got.empty() ? "" : ", ") + std::to_string(s);
    throw Error(source + ": action branches [" + got + "], expected 3 branches of size 3 [3, 3, 3]");
  }
  for (std::size_t i = 0; i < d.pairs.size(); ++i) {
    const MlAgentsPair& p = d.pairs[i];
    const std::string where = source + ": pair " + std::to_string(i);
    if (p.compressed) throw Error(where + ": compressed (visual) observation; expected 12 floats");
    if (p.observations.size() != 1 || p.observations[0].size() != 12) {
      std::size_t total = 0;
      for (const auto& o : p.observations) total += o.size();
      throw Error(where + ": " + std::to_string(p.observations.size()) + " observation(s) with " +
                  std::to_string(total) + " floats; expected one observation of size 12");
    }
    if (p.actions.size() != 3) {
      throw Error(where + ": " + std::to_string(p.actions.size()) + " action values; expected 3 branch indices");
    }
    for (float a : p.actions) {
      if (a != std::round(a) || a < 0 || a > 2) {
        throw Error(where + ": branch index " + std::to_string(a) + "; expected 0, 1 or 2");
      }
    }
  }
  std::vector<MlAgentsEpisode> episodes(1);
  for (std::size_t i = 0; i + 1 < d.pairs.size(); ++i) {
    const MlAgentsPair& cur = d.pairs[i];
    const MlAgentsPair& next = d.pairs[i + 1];
    if (cur.done) continue;  // the previous episode's terminal observation
    MlAgentsEpisode& e = episodes.back();
    e.observations.push_back(cur.observations[0]);
    e.actions.push_back({BetaOfBranchIndex(static_cast<int>(cur.actions[0])),
                         BetaOfBranchIndex(static_cast<int>(cur.actions[1])),
                         BetaOfBranchIndex(static_cast<int>(cur.actions[2]))});
    e.rewards.push_back(next.reward);
    if (next.done) {
      e.terminal = !next.max_step_reached;
      e.truncated = next.max_step_reached;
      // Keep the terminal observation for the replay's deviation check.
      e.observations.push_back(next.observations[0]);
      episodes.emplace_back();
    }
  }
  if (episodes.back().actions.empty()) episodes.pop_back();
  if (episodes.empty()) throw Error(source + ": no steps (a demo needs at least two pairs)");
  return episodes;
}

DemoSet ImportMlAgents(RetractionTask& task, const MlAgentsDemo& demo, const std::string& source,
                       const MlAgentsImportOptions& options, MlAgentsImportReport* report) {
  CheckValid(options, "demos import mlagents");
  const std::vector<MlAgentsEpisode> episodes = MlAgentsEpisodes(demo, source);
  const Scene& scene = task.scene();
  const double to_m = 1.0 / options.observation_units_per_m;
  DemoSet out;
  out.metadata = {scene.name, "mlagents", "retractbench demos import mlagents " + source,
                  task.tissue().name(), "", {}};
  if (!demo.name.empty()) out.metadata.extra.emplace_back("demonstration_name", demo.name);
  MlAgentsImportReport r;
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    const MlAgentsEpisode& ep = episodes[e];
    const auto& o0 = ep.observations.front();
    const Eigen::Vector3d q(o0[3] * to_m, o0[4] * to_m, o0[5] * to_m);
    if ((q - scene.tumour.centre).norm() > options.q_tolerance) {
      throw Error(source + ": episode " + std::to_string(e) + ": observed q " + Mm(q) + " is not scene '" +
                  scene.name + "''s tumour centre " + Mm(scene.tumour.centre) +
                  " (expected observations in the scene frame, " +
                  std::to_string(options.observation_units_per_m) + " units per m)");
    }
    const Eigen::Vector3d start(o0[0] * to_m, o0[1] * to_m, o0[2] * to_m);
    if (!task.Allowed(start)) {
      throw Error(source + ": episode " + std::to_string(e) + ": starts at " + Mm(start) +
                  ", outside the workspace or inside kidney or tumour");
    }
    std::vector<Eigen::Vector3d> tips;
    RecordedEpisode replayed = ReplayActions(task, start, ep.actions, &tips);
    for (std::size_t k = 0; k < tips.size() && k + 1 < ep.observations.size(); ++k) {
      const auto& o = ep.observations[k + 1];
      const Eigen::Vector3d recorded(o[0] * to_m, o[1] * to_m, o[2] * to_m);
      r.max_deviation = std::max(r.max_deviation, (tips[k] - recorded).norm());
    }
    for (std::size_t k = 0; k < replayed.steps.size(); ++k) {
      r.max_reward_difference = std::max(r.max_reward_difference, std::abs(replayed.steps[k].reward - ep.rewards[k]));
    }
    r.unused_actions += static_cast<int>(ep.actions.size() - replayed.steps.size());
    r.steps += static_cast<int>(replayed.steps.size());
    r.successes += replayed.success();
    out.episodes.push_back(std::move(replayed));
  }
  r.episodes = static_cast<int>(out.episodes.size());
  if (report) *report = r;
  return out;
}

nlohmann::json ToJson(const MlAgentsImportReport& r) {
  return {{"episodes", r.episodes},
          {"steps", r.steps},
          {"successes", r.successes},
          {"max_deviation_mm", r.max_deviation * 1e3},
          {"max_reward_difference", r.max_reward_difference},
          {"unused_actions", r.unused_actions}};
}

}  // namespace rb

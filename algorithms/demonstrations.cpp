#include "retractbench/algorithms/demonstrations.h"

#include <sstream>

#include "retractbench/algorithms/policy.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/csv.h"
#include "retractbench/common/error.h"

namespace rb {

std::int64_t Demonstrations::num_steps() const {
  std::int64_t n = 0;
  for (const auto& e : episodes) n += static_cast<std::int64_t>(e.observations.size());
  return n;
}

void Demonstrations::Validate(int obs_size, const std::vector<int>& branches) const {
  if (observation_size != obs_size)
    throw Error("demonstrations have observations of size " + std::to_string(observation_size) +
                ", the task has " + std::to_string(obs_size));
  if (branch_sizes != branches) throw Error("demonstrations have other action branches than the task");
  for (size_t i = 0; i < episodes.size(); ++i) {
    const DemoEpisode& e = episodes[i];
    const size_t n = e.observations.size();
    const std::string where = "demonstration episode " + std::to_string(i);
    if (e.actions.size() != n || e.rewards.size() != n || e.done.size() != n)
      throw Error(where + ": observations, actions, rewards and done differ in length");
    for (size_t t = 0; t < n; ++t) {
      if (static_cast<int>(e.observations[t].size()) != obs_size)
        throw Error(where + " step " + std::to_string(t) + ": wrong observation size");
      if (e.actions[t].size() != branches.size())
        throw Error(where + " step " + std::to_string(t) + ": wrong number of action branches");
      for (size_t b = 0; b < branches.size(); ++b)
        if (e.actions[t][b] < 0 || e.actions[t][b] >= branches[b])
          throw Error(where + " step " + std::to_string(t) + ": action out of range");
    }
  }
}

Demonstrations LoadDemonstrationsCsv(const std::filesystem::path& path,
                                     const std::vector<int>& branch_sizes) {
  CsvReader in(ReadFile(path), path.string());
  if (!in.Next()) throw Error(path.string() + ": empty file, expected a header");
  const std::vector<std::string> header = in.fields();
  const int nb = static_cast<int>(branch_sizes.size());
  const int cols = static_cast<int>(header.size());
  const int obs_size = cols - 3 - nb;
  if (in.comment() || obs_size < 1 || header[0] != "episode" || header[cols - 1] != "done")
    in.Fail("expected header episode,obs_0..,action_0..,reward,done");
  in.SetColumnNames(header);
  Demonstrations d;
  d.observation_size = obs_size;
  d.branch_sizes = branch_sizes;
  long current = -1;
  while (in.Next()) {
    if (in.comment()) in.Fail("expected a record, got a comment line (this file has none)");
    in.ExpectFields(cols);
    std::vector<double> v;
    for (int c = 0; c < cols; ++c) v.push_back(in.Number(c));
    const long ep = static_cast<long>(v[0]);
    if (ep != current) {
      d.episodes.emplace_back();
      current = ep;
    }
    DemoEpisode& e = d.episodes.back();
    e.observations.emplace_back(v.begin() + 1, v.begin() + 1 + obs_size);
    std::vector<int> a;
    for (int b = 0; b < nb; ++b) a.push_back(static_cast<int>(v[1 + obs_size + b]));
    e.actions.push_back(a);
    e.rewards.push_back(v[cols - 2]);
    e.done.push_back(v[cols - 1] != 0 ? 1 : 0);
  }
  d.Validate(obs_size, branch_sizes);
  return d;
}

void SaveDemonstrationsCsv(const Demonstrations& d, const std::filesystem::path& path) {
  std::ostringstream out;
  out.precision(17);
  out << "episode";
  for (int i = 0; i < d.observation_size; ++i) out << ",obs_" << i;
  for (size_t b = 0; b < d.branch_sizes.size(); ++b) out << ",action_" << b;
  out << ",reward,done\n";
  for (size_t i = 0; i < d.episodes.size(); ++i) {
    const DemoEpisode& e = d.episodes[i];
    for (size_t t = 0; t < e.observations.size(); ++t) {
      out << i;
      for (double x : e.observations[t]) out << ',' << x;
      for (int a : e.actions[t]) out << ',' << a;
      out << ',' << e.rewards[t] << ',' << int(e.done[t]) << '\n';
    }
  }
  WriteFileAtomic(path, out.str());
}

Demonstrations RecordDemonstrations(const Policy& policy, Environment& env, int episodes, Rng& rng,
                                    bool greedy) {
  Demonstrations d;
  d.observation_size = env.observation_size();
  d.branch_sizes = env.branch_sizes();
  for (int i = 0; i < episodes; ++i) {
    DemoEpisode e;
    std::vector<double> obs = env.Reset(rng);
    while (true) {
      const std::vector<int> a = policy.Act(obs, rng, greedy, env.ActionMask());
      StepResult r = env.Step(a);
      e.Append(obs, a, r);
      if (r.terminal || r.truncated) break;
      obs = std::move(r.observation);
    }
    d.episodes.push_back(std::move(e));
  }
  return d;
}

}  // namespace rb

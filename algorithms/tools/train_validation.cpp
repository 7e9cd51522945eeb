// rb_train_validation: reruns the validation figures of docs/VALIDATION.md and the throughput
// of docs/PERFORMANCE.md. One JSON object per line on stdout; progress on stderr.
//
//   rb_train_validation ppo   --task cartpole|acrobot [--seeds 0,1,2] [--steps N] [--out DIR]
//   rb_train_validation gail  [--seeds 0,1,2] [--steps 1000000] [--expert-steps 300000]
//                             [--demo-episodes 10] [--out DIR]
//   rb_train_validation bench --task cartpole --algo ppo|gail [--steps 200000]
//
// A run passes if the mean return of 20 consecutive episodes reaches the target within the
// step budget ("best_mean20"); the mean of the last 20 at the end is reported too.
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "retractbench/algorithms/bench.h"
#include "retractbench/algorithms/classic_control.h"
#include "retractbench/algorithms/policy.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/csv.h"
#include "retractbench/common/error.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::map<std::string, std::string> ParseFlags(int argc, char** argv) {
  std::map<std::string, std::string> f;
  for (int i = 2; i < argc; ++i) {
    std::string k = argv[i];
    if (k.rfind("--", 0) != 0 || i + 1 >= argc) throw rb::Error("bad argument '" + k + "'");
    f[k.substr(2)] = argv[++i];
  }
  return f;
}

std::vector<std::uint64_t> Seeds(const std::string& s) {
  std::vector<std::uint64_t> v;
  for (const std::string& x : rb::SplitCsvRecord(s, "--seeds"))
    v.push_back(static_cast<std::uint64_t>(rb::ParseCsvInteger(x, "--seeds", 0, INT64_MAX)));
  return v;
}

// Best rolling mean over 20 episodes, and the step where the target was first reached.
json Summarize(const fs::path& run_dir, double target) {
  const fs::path file = run_dir / "episodes.csv";
  rb::CsvReader in(rb::ReadFile(file), file.string());
  if (!in.Next()) in.Fail("empty file, expected the header step,episode,return,...");
  in.SetColumnNames(in.fields());
  const size_t columns = in.fields().size();
  std::deque<double> window;
  double best = -1e300, sum = 0;
  long long reached = -1;
  while (in.Next()) {
    in.ExpectFields(columns);
    window.push_back(in.Number(2));
    sum += window.back();
    if (window.size() > 20) {
      sum -= window.front();
      window.pop_front();
    }
    if (window.size() == 20) {
      best = std::max(best, sum / 20);
      if (reached < 0 && sum / 20 >= target) reached = in.Integer(0, 0, INT64_MAX);
    }
  }
  return {{"best_mean20", best}, {"target", target}, {"reached_at_step", reached},
          {"pass", reached >= 0}};
}

fs::path DataDir(const std::map<std::string, std::string>& f) {
  if (f.count("data")) return f.at("data");
  if (const char* s = std::getenv("RETRACTBENCH_SOURCE_DIR")) return fs::path(s) / "data";
  return "data";
}

json RunOne(const std::string& task, const std::string& algo, std::uint64_t seed,
            std::int64_t steps, const fs::path& out, const fs::path& data,
            const rb::Demonstrations* demos, double target) {
  rb::TrainOptions o = rb::LoadTrainOptions(rb::PresetPath(data, task, algo));
  o.seed = seed;
  if (steps > 0) o.max_steps = steps;
  auto env = rb::MakeValidationEnvironment(task);
  const fs::path dir = out / (task + "-" + algo + "-seed" + std::to_string(seed));
  std::cerr << "training " << dir << " for " << o.max_steps << " steps\n";
  const rb::TrainResult r = rb::Train(o, *env, demos, dir);
  json j = {{"task", task},         {"algo", algo},
            {"seed", seed},         {"steps", r.steps},
            {"final_mean_return", r.final_mean_return},
            {"env_steps_per_s", r.env_steps_per_s}, {"run_dir", dir.string()}};
  j.update(Summarize(dir, target));
  std::cout << j.dump() << std::endl;
  return j;
}

}  // namespace

int main(int argc, char** argv) try {
  rb::TuneMallocForTraining();
  if (argc < 2) throw rb::Error("usage: rb_train_validation ppo|gail|bench [--flags]");
  const std::string cmd = argv[1];
  const auto f = ParseFlags(argc, argv);
  auto get = [&](const std::string& k, const std::string& d) {
    return f.count(k) ? f.at(k) : d;
  };
  const fs::path out = get("out", "validation-runs");
  const fs::path data = DataDir(f);
  if (cmd == "ppo") {
    const std::string task = get("task", "cartpole");
    const double target = task == "cartpole" ? 475.0 : -100.0;
    const std::int64_t steps = std::stoll(get("steps", task == "cartpole" ? "300000" : "500000"));
    int passed = 0;
    const auto seeds = Seeds(get("seeds", "0,1,2"));
    for (auto s : seeds) passed += RunOne(task, "ppo", s, steps, out, data, nullptr, target)["pass"].get<bool>();
    std::cout << json{{"summary", "ppo-" + task}, {"passed", passed}, {"of", seeds.size()}}.dump()
              << std::endl;
  } else if (cmd == "gail") {
    // Expert: PPO on CartPole, then 10 greedy episodes recorded from it.
    const std::int64_t expert_steps = std::stoll(get("expert-steps", "300000"));
    const int n_demo = std::stoi(get("demo-episodes", "10"));
    RunOne("cartpole", "ppo", 1000, expert_steps, out / "expert", data, nullptr, 475.0);
    rb::Policy expert = rb::Policy::Load(out / "expert" / "cartpole-ppo-seed1000");
    rb::CartPole env;
    rb::Rng rng(2024);
    const rb::Demonstrations demos = rb::RecordDemonstrations(expert, env, n_demo, rng, true);
    double demo_return = 0;
    for (const auto& e : demos.episodes) demo_return += static_cast<double>(e.rewards.size());
    rb::SaveDemonstrationsCsv(demos, out / "expert" / "cartpole-demos.csv");
    std::cout << json{{"expert_demo_mean_return", demo_return / n_demo}, {"episodes", n_demo}}.dump()
              << std::endl;
    const std::int64_t steps = std::stoll(get("steps", "1000000"));
    int passed = 0;
    const auto seeds = Seeds(get("seeds", "0,1,2"));
    for (auto s : seeds) passed += RunOne("cartpole", "gail", s, steps, out, data, &demos, 450.0)["pass"].get<bool>();
    std::cout << json{{"summary", "gail-cartpole"}, {"passed", passed}, {"of", seeds.size()}}.dump()
              << std::endl;
  } else if (cmd == "bench") {
    const std::string task = get("task", "cartpole"), algo = get("algo", "ppo");
    rb::TrainOptions o = rb::LoadTrainOptions(rb::PresetPath(data, task, algo));
    const auto r = rb::BenchTrain(task, algo, o, std::stoll(get("steps", "200000")));
    std::cout << json{{"task", r.task}, {"algo", r.algo}, {"backend", "none"}, {"steps", r.steps},
                      {"seconds", r.seconds}, {"env_steps_per_s", r.env_steps_per_s}}
                     .dump()
              << std::endl;
  } else {
    throw rb::Error("unknown command '" + cmd + "' (expected ppo, gail or bench)");
  }
  return 0;
} catch (const std::exception& e) {
  std::cerr << "rb_train_validation: " << e.what() << "\n";
  return 1;
}

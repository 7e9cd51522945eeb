#include "retractbench/suite/train_benchmark.h"

#include <unistd.h>

#include <chrono>
#include <optional>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/suite/manifest.h"
#include "retractbench/common/validate.h"

namespace rb {

bool WarmStartDemoOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "episodes", episodes, 1, 1'000'000) &&
         valid::InRange(why, "hold_steps", hold_steps, 1, 1'000'000) &&
         valid::InRange(why, "action_noise", action_noise, 0.0, 1.0);
}

bool TrainBenchmarkOptions::IsValid(std::string* why) const {
  std::string inner;
  if (!warm_start_demos.IsValid(&inner)) {
    *why = "warm_start_demos." + inner;
    return false;
  }
  if (!clone.IsValid(&inner)) {
    *why = "clone." + inner;
    return false;
  }
  return valid::That(why, algo == "ppo" || algo == "gail", "algo", "ppo or gail, got '" + algo + "'") &&
         valid::InRange<std::int64_t>(why, "steps", steps, 1, 1'000'000'000'000);
}
namespace {

constexpr int kGraspWithin = 100;  // steps: the regime's definition (a policy past the approach)

// Forwards to the retraction environment and counts what the training did with the flap.
class GraspCounter final : public Environment {
 public:
  explicit GraspCounter(RetractionEnvironment& env) : env_(env) {}
  std::string name() const override { return env_.name(); }
  int observation_size() const override { return env_.observation_size(); }
  std::vector<int> branch_sizes() const override { return env_.branch_sizes(); }
  std::vector<double> Reset(Rng& rng) override {
    if (episode_steps_ > 0) CountEpisode();  // the previous episode ended
    return env_.Reset(rng);
  }
  StepResult Step(const std::vector<int>& actions) override {
    const bool held = env_.task().grasped();
    StepResult r = env_.Step(actions);
    ++episode_steps_;
    if (held) ++grasped_steps_;
    if (first_grasp_ == 0 && env_.task().grasped()) first_grasp_ = episode_steps_;
    return r;
  }
  // The episode in progress when training stopped counts if it is long enough to tell.
  void CountLastEpisode() {
    if (episode_steps_ >= kGraspWithin || first_grasp_ > 0) CountEpisode();
  }
  std::int64_t grasped_steps() const { return grasped_steps_; }
  std::int64_t counted() const { return counted_; }
  std::int64_t grasped_within() const { return grasped_within_; }

 private:
  void CountEpisode() {
    ++counted_;
    if (first_grasp_ > 0 && first_grasp_ <= kGraspWithin) ++grasped_within_;
    episode_steps_ = 0;
    first_grasp_ = 0;
  }

  RetractionEnvironment& env_;
  std::int64_t grasped_steps_ = 0, counted_ = 0, grasped_within_ = 0;
  int episode_steps_ = 0, first_grasp_ = 0;  // first_grasp_: step number of the grasp, 0: none
};

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double Share(double part, double whole) { return whole > 0 ? part / whole : 0.0; }

}  // namespace

Eigen::Vector3d ParkPoint(const Scene& scene) {
  const Eigen::Vector3d toward_q = (scene.tumour.centre - scene.target).normalized();
  return scene.target + 30e-3 * toward_q;
}

TaskAction ParkingExpert::Act(const RetractionTask& task) {
  const Scene& s = task.scene();
  if (task.grasped()) return TowardAction(task.tip(), ParkPoint(s), s.task.step);
  // All axes at once toward 1 mm above the fat's top over the tumour, where the gripper closes
  // (grasp distance 2 mm); from the farthest training start that is 90 steps of 0.5 mm in x.
  const Eigen::Vector3d above =
      s.tumour.centre + Eigen::Vector3d(0, 0, s.tumour.radius + s.fat.thickness + 1e-3);
  const TaskAction a = TowardAction(task.tip(), above, s.task.step);
  return a == TaskAction{0, 0, 0} ? TaskAction{0, 0, -1} : a;
}

Demonstrations WarmStartDemonstrations(RetractionEnvironment& env,
                                       const WarmStartDemoOptions& options, Rng& rng) {
  CheckValid(options, "warm start");
  ParkingExpert expert;
  Demonstrations d;
  d.observation_size = env.observation_size();
  d.branch_sizes = env.branch_sizes();
  for (int e = 0; e < options.episodes; ++e) {
    DemoEpisode ep;
    std::vector<double> obs = env.Reset(rng);
    int held = 0;
    while (held < options.hold_steps) {
      const TaskAction a = expert.Act(env.task());
      const std::vector<int> label = {BranchIndexOfBeta(a[0]), BranchIndexOfBeta(a[1]),
                                      BranchIndexOfBeta(a[2])};
      std::vector<int> executed = label;
      for (int& b : executed)
        if (rng.Uniform() < options.action_noise) b = static_cast<int>(rng.UniformInt(3));
      if (env.task().grasped() && a == TaskAction{0, 0, 0}) ++held;
      const StepResult r = env.Step(executed);
      ep.Append(obs, label, r);
      obs = r.observation;
      if (r.terminal || r.truncated) break;
    }
    d.episodes.push_back(std::move(ep));
  }
  return d;
}

TrainBenchmark BenchmarkTrain(const Scene& scene, const std::string& backend,
                              const TrainBenchmarkOptions& options) {
  CheckValid(options, "bench train");
  if (!options.run_dir.empty() && std::filesystem::exists(options.run_dir / "checkpoints")) {
    throw Error("bench train: " + options.run_dir.string() +
                " already holds a run; expected a new or empty folder");
  }
  TrainOptions train = LoadTrainOptions(options.hyperparameters.empty()
                                            ? PresetPath(DataDir(), "retraction", options.algo)
                                            : options.hyperparameters);
  train.max_steps = options.steps;
  train.seed = options.seed;

  const auto t0 = std::chrono::steady_clock::now();
  const auto made = MakeRetractionEnvironment(scene, backend);
  RetractionEnvironment& env = *made;
  std::optional<Demonstrations> demos, warm;
  if (train.gail.enabled) {  // throughput only: the plain scripted expert, 35 episodes
    ExpertPolicy expert;
    Rng rng(12345);
    demos = RecordTaskDemonstrations(env, expert, 35, rng);
  }
  WarmStart clone = options.clone;
  clone.demos = nullptr;
  if (options.warm_start) {
    Rng rng(options.seed ^ 0x5741524dULL);  // its own stream: the training's starts are untouched
    warm = WarmStartDemonstrations(env, options.warm_start_demos, rng);
    clone.demos = &*warm;
  }

  const bool scratch = options.run_dir.empty();
  const std::filesystem::path dir =
      scratch ? std::filesystem::temp_directory_path() /
                    ("rb-bench-train-" + std::to_string(::getpid()))
              : options.run_dir;
  if (scratch) std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  if (!scratch) {
    nlohmann::json manifest = MakeManifest({"bench train", "retraction", options.algo, backend,
                                            options.seed, static_cast<long long>(options.steps)});
    manifest["warm_start"] = options.warm_start;
    manifest["max_episode_steps"] = scene.task.max_steps;
    WriteFileAtomic(dir / "manifest.json", manifest.dump(2) + "\n");
  }
  GraspCounter counter(env);
  const TrainResult r = Train(train, counter, demos ? &*demos : nullptr, dir, clone);
  counter.CountLastEpisode();
  if (scratch) std::filesystem::remove_all(dir);
  const double total_s = Seconds(t0);

  TrainBenchmark b;
  b.algo = options.algo;
  b.backend = backend;
  b.warm_start = options.warm_start;
  b.warm_start_s = total_s - r.timing.seconds;
  b.warm_start_loss = r.warm_start_loss;
  b.steps = r.steps;
  b.episodes = r.episodes;
  b.updates = r.updates;
  b.grasped_steps = counter.grasped_steps();
  b.episodes_counted = counter.counted();
  b.episodes_grasped_within_100 = counter.grasped_within();
  b.timing = r.timing;
  b.env_steps_per_s = Share(static_cast<double>(r.steps), r.timing.seconds);
  b.env_steps_per_cpu_s = Share(static_cast<double>(r.steps), r.timing.cpu_seconds);
  return b;
}

nlohmann::json ToJson(const TrainBenchmark& b) {
  const TrainTiming& t = b.timing;
  return {{"task", "retraction"},
          {"algo", b.algo},
          {"backend", b.backend},
          {"warm_start", b.warm_start},
          {"warm_start_s", b.warm_start_s},
          {"warm_start_loss", b.warm_start_loss},
          {"steps", b.steps},
          {"episodes", b.episodes},
          {"updates", b.updates},
          {"grasped_step_fraction", Share(static_cast<double>(b.grasped_steps), static_cast<double>(b.steps))},
          {"episodes_counted", b.episodes_counted},
          {"grasped_within_100_fraction",
           Share(static_cast<double>(b.episodes_grasped_within_100), static_cast<double>(b.episodes_counted))},
          {"seconds", t.seconds},
          {"cpu_seconds", t.cpu_seconds},
          {"env_steps_per_s", b.env_steps_per_s},
          {"env_steps_per_cpu_s", b.env_steps_per_cpu_s},
          {"physics_share", Share(t.environment_s, t.seconds)},
          {"inference_share", Share(t.inference_s, t.seconds)},
          {"trajectory_share", Share(t.trajectory_s, t.seconds)},
          {"update_share", Share(t.update_s, t.seconds)},
          {"other_share", Share(t.other_s(), t.seconds)}};
}

}  // namespace rb

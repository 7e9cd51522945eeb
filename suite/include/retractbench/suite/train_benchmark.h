#pragma once
// End-to-end training throughput on the retraction task (`retractbench bench train`): the
// shipped PPO or GAIL preset trained on one backend, with the time split between physics,
// inference, trajectory processing and updates. Measurements only; nothing here is asserted
// by tests except that the warm start grasps and the shares add up.
//
// A policy trained from scratch mostly moves freely for its first 100k steps, and free steps do
// not step the tissue, so such a benchmark says nothing about the paper run, where the policies
// grasp within ~40 steps and hold the flap until the 2500-step truncation (docs/RESULTS.md).
// The warm start reproduces that regime: before the timed run, the actor is behaviour-cloned
// (a few seconds) from a scripted policy that heads straight for the fat over the tumour and
// grasps, then retracts to a point 30 mm short of p_T and holds there, as the paper run's PPO
// policies park 29-30 mm from p_T. The result reports the share of grasped steps and of
// episodes that grasped within 100 steps, so it checks itself.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "retractbench/algorithms/demonstrations.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/backends/scene.h"
#include "retractbench/task/policies.h"
#include "retractbench/task/retraction_environment.h"

namespace rb {

// Where the warm start's policy holds the flap: 30 mm from p_T on the segment from p_T to q.
Eigen::Vector3d ParkPoint(const Scene& scene);

// Straight for the fat above the tumour (all three axes at once, unlike the expert, which
// travels at its start height first, so it grasps within 100 steps from every training start);
// once grasped, toward ParkPoint() and then still. A function of the tip and gripper only.
class ParkingExpert final : public TaskPolicy {
 public:
  std::string name() const override { return "parking-expert"; }
  void Reset(const RetractionTask&, std::uint64_t) override {}
  TaskAction Act(const RetractionTask& task) override;
};

struct WarmStartDemoOptions {
  int episodes = 24;          // rollouts from training starts
  int hold_steps = 5;         // each rollout ends after this many steps parked (or at truncation)
  double action_noise = 0.2;  // per branch, the probability that the executed action is uniform
                              // random (the recorded one stays the expert's): states off the
                              // expert's path, where a sampling policy goes (DART, Laskey 2017)

  bool IsValid(std::string* why) const;
};

// ParkingExpert rollouts from training starts drawn from `rng`, labelled with its actions.
// Costs the grasped steps up to each park: about 1,600 grasped steps in all with the defaults.
Demonstrations WarmStartDemonstrations(RetractionEnvironment& env, const WarmStartDemoOptions& options,
                                       Rng& rng);

struct TrainBenchmarkOptions {
  std::string algo = "ppo";      // ppo | gail
  std::filesystem::path hyperparameters;  // empty: the shipped data/hyperparameters/retraction-<algo>.yaml
  std::int64_t steps = 100'000;  // environment steps timed
  std::uint64_t seed = 0;        // training seed
  bool warm_start = true;        // false: from scratch (the policy mostly moves freely)
  WarmStartDemoOptions warm_start_demos;
  WarmStart clone;               // cloning settings (its demos field is filled in)
  // Empty: train in a scratch folder, removed afterwards. Otherwise the run folder, kept with a
  // manifest (so `retractbench eval --run DIR` can time an evaluation of the warm policy).
  std::filesystem::path run_dir;

  bool IsValid(std::string* why) const;
};

struct TrainBenchmark {
  std::string algo, backend;
  bool warm_start = false;
  double warm_start_s = 0;     // wall time of the start-up: recording and cloning the warm start,
                               // GAIL's demonstrations, the run folder and the final checkpoint
  double warm_start_loss = 0;  // the cloning's last-epoch cross-entropy
  std::int64_t steps = 0, episodes = 0, updates = 0;
  std::int64_t grasped_steps = 0;  // steps that began with the flap held (they step the tissue)
  // Episodes that ended or ran 100 steps, and those of them that grasped within 100 steps.
  std::int64_t episodes_counted = 0, episodes_grasped_within_100 = 0;
  TrainTiming timing;          // the timed loop (train.h)
  double env_steps_per_s = 0;  // over timing.seconds
  double env_steps_per_cpu_s = 0;  // over timing.cpu_seconds: what one uncontended core does
};

TrainBenchmark BenchmarkTrain(const Scene& scene, const std::string& backend,
                              const TrainBenchmarkOptions& options);
// Rates, shares of the loop's wall time (physics_share, inference_share, trajectory_share,
// update_share, other_share) and the grasp checks (grasped_step_fraction,
// grasped_within_100_fraction).
nlohmann::json ToJson(const TrainBenchmark& b);

}  // namespace rb

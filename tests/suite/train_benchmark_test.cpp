#include "retractbench/suite/train_benchmark.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "retractbench/algorithms/ppo.h"
#include "retractbench/common/atomic_file.h"

namespace rb {
namespace {

class TrainBenchmarkTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = std::make_unique<Scene>(LoadScene(DefaultScenePath()));
    env_ = MakeRetractionEnvironment(*scene_, "xpbd");
  }
  static void TearDownTestSuite() {
    env_.reset();
    scene_.reset();
  }
  static std::unique_ptr<Scene> scene_;
  static std::unique_ptr<RetractionEnvironment> env_;
};
std::unique_ptr<Scene> TrainBenchmarkTest::scene_;
std::unique_ptr<RetractionEnvironment> TrainBenchmarkTest::env_;

TEST_F(TrainBenchmarkTest, ParkingExpertGraspsWithinOneHundredStepsAndParks) {
  ParkingExpert policy;
  Rng rng(3);
  for (int e = 0; e < 6; ++e) {
    env_->Reset(rng);
    RetractionTask& task = env_->task();
    int steps = 0;
    while (!task.grasped() && steps < 2500) task.Step(policy.Act(task)), ++steps;
    EXPECT_LE(steps, 100) << task.tip().transpose() * 1e3;
  }
  RetractionTask& task = env_->task();
  for (int i = 0; i < 120 && task.grasped(); ++i) task.Step(policy.Act(task));
  ASSERT_TRUE(task.grasped());
  EXPECT_LT((task.tip() - ParkPoint(*scene_)).norm(), 1e-3);
  EXPECT_NEAR((ParkPoint(*scene_) - scene_->target).norm(), 30e-3, 1e-12);
}

// The benchmark's premise: the cloned actor, sampling as in training, grasps within 100 steps
// from training starts drawn as training draws them.
TEST_F(TrainBenchmarkTest, WarmStartedActorGraspsWithinOneHundredSteps) {
  Rng demo_rng(11);
  const Demonstrations demos = WarmStartDemonstrations(*env_, {}, demo_rng);
  TrainOptions options = LoadTrainOptions(PresetPath(DataDir(), "retraction", "ppo"));
  PpoTrainer trainer(options, env_->observation_size(), env_->branch_sizes(), nullptr);
  const WarmStart w;
  const double loss = trainer.CloneBehavior(demos, w.epochs, w.batch_size, w.learning_rate);
  EXPECT_LT(loss, 0.3);
  for (int e = 0; e < 8; ++e) {
    std::vector<double> obs = env_->Reset(trainer.rng());
    const Eigen::Vector3d start = env_->task().tip();
    int steps = 0;
    while (!env_->task().grasped() && steps < 100) {
      double log_prob = 0;
      obs = env_->Step(trainer.Act(obs, {}, &log_prob)).observation;
      ++steps;
    }
    EXPECT_TRUE(env_->task().grasped()) << "from " << start.transpose() * 1e3 << " mm";
  }
}

TEST_F(TrainBenchmarkTest, TinyRunReportsSharesThatAddUp) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "rb-train-benchmark-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // The PPO preset with a small buffer, so the tiny run includes updates.
  std::string yaml = ReadFile(PresetPath(DataDir(), "retraction", "ppo"));
  for (const auto& [from, to] : {std::pair{"buffer_size: 10240", "buffer_size: 512"},
                                 std::pair{"batch_size: 1024", "batch_size: 128"}}) {
    const size_t at = yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    yaml.replace(at, std::string(from).size(), to);
  }
  WriteFileAtomic(dir / "small.yaml", yaml);
  TrainBenchmarkOptions o;
  o.hyperparameters = dir / "small.yaml";
  o.steps = 1200;
  o.warm_start_demos.episodes = 12;
  o.run_dir = dir / "run";
  const TrainBenchmark b = BenchmarkTrain(*scene_, "xpbd", o);
  EXPECT_EQ(b.steps, 1200);
  EXPECT_GE(b.updates, 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "manifest.json"));
  const nlohmann::json j = ToJson(b);
  double sum = 0;
  for (const char* key :
       {"physics_share", "inference_share", "trajectory_share", "update_share", "other_share"}) {
    const double v = j.at(key).get<double>();
    EXPECT_GE(v, 0.0) << key;
    EXPECT_LE(v, 1.0) << key;
    sum += v;
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  EXPECT_GT(j.at("update_share").get<double>(), 0.0);
  EXPECT_GT(j.at("physics_share").get<double>(), 0.0);
  EXPECT_GT(j.at("grasped_step_fraction").get<double>(), 0.9);
  EXPECT_EQ(j.at("grasped_within_100_fraction").get<double>(), 1.0);
  EXPECT_GT(b.timing.cpu_seconds, 0.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rb

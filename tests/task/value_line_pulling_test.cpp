// The diagnostics' computations: the value line (critic and policy on the line to p_T) and the
// straight pull from a grasp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "retractbench/algorithms/checkpoint.h"
#include "retractbench/algorithms/ppo.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/task/episode.h"
#include "retractbench/task/network_io.h"
#include "retractbench/task/pulling.h"
#include "retractbench/task/value_line.h"

namespace rb {
namespace {

namespace fs = std::filesystem;

// A fresh trainer's checkpoint (no training: the networks as initialised from `seed`).
fs::path Checkpoint(const std::string& name, int inputs, std::vector<int> branches, bool gail) {
  TrainOptions o;
  o.hidden_units = 16;
  o.seed = 5;
  Demonstrations demos;
  if (gail) {
    o.gail.enabled = true;
    o.extrinsic.strength = 0.2;
    demos.observation_size = inputs;
    demos.branch_sizes = branches;
    DemoEpisode e;
    e.observations = {std::vector<double>(inputs, 0.5)};
    e.actions = {std::vector<int>(branches.size(), 0)};
    e.rewards = {0};
    e.done = {0};
    demos.episodes = {e};
  }
  PpoTrainer t(o, inputs, branches, gail ? &demos : nullptr);
  CheckpointWriter w;
  t.Save(w);
  const fs::path p = fs::temp_directory_path() / ("rb_value_line_" + name + ".ckpt");
  w.WriteTo(p);
  return p;
}

TEST(ValueHeads, ReadTheCriticOfEachSignalBesideThePolicy) {
  const ValueHeads one = ValueHeads::Load(Checkpoint("one", 12, {3, 3, 3}, false));
  EXPECT_EQ(one.signal_names(), std::vector<std::string>{"extrinsic"});
  EXPECT_EQ(one.step(), 0);
  const ValueHeads two = ValueHeads::Load(Checkpoint("two", 12, {3, 3, 3}, true));
  EXPECT_EQ(two.signal_names(), (std::vector<std::string>{"extrinsic", "gail"}));
  const std::vector<double> v = two.Values(std::vector<double>(12, 0.25));
  ASSERT_EQ(v.size(), 2u);
  EXPECT_TRUE(std::isfinite(v[0]) && std::isfinite(v[1]));
  EXPECT_NE(v[0], v[1]);
  // The critic as the trainer built it: same spec and initialisation order (actor, then critic).
  Rng rng(5);
  Mlp actor(MlpSpec(12, 16, 2, 9, Activation::kSwish, Init::kVarianceScaling, 1.0, Init::kVarianceScaling, 0.01, false));
  Mlp critic(MlpSpec(12, 16, 2, 2, Activation::kSwish, Init::kVarianceScaling, 1.0, Init::kGlorotUniform, 1.0, true));
  actor.Initialize(rng);
  critic.Initialize(rng);
  const Eigen::MatrixXd expected = critic.Forward(Eigen::VectorXd::Constant(12, 0.25));
  EXPECT_EQ(v[0], expected(0, 0));
  EXPECT_EQ(v[1], expected(1, 0));
  EXPECT_THROW(two.Values(std::vector<double>(24, 0)), Error);
  // Not a checkpoint.
  const fs::path junk = fs::temp_directory_path() / "rb_value_line_junk.ckpt";
  WriteFileAtomic(junk, "RBCKPT\0\0 nothing");
  EXPECT_THROW(ValueHeads::Load(junk), Error);
}

TEST(ValueLine, RunsFromTheParkPointToTargetWithTheGripperClosed) {
  const Scene scene = LoadScene(DefaultScenePath());
  const ValueHeads heads = ValueHeads::Load(Checkpoint("line", 12, {3, 3, 3}, true));
  const Eigen::Vector3d park(-10e-3, 0, 37e-3);
  ValueLineOptions o;
  o.points = 11;
  const std::vector<ValueLinePoint> line = ComputeValueLine(heads, scene, park, o);
  ASSERT_EQ(line.size(), 11u);
  EXPECT_EQ(line.front().tip, park);
  EXPECT_NEAR((line.back().tip - scene.target).norm(), 0, 1e-15);
  EXPECT_NEAR(line.front().to_target * 1e3, (scene.target - park).norm() * 1e3, 1e-9);
  for (const ValueLinePoint& p : line) {
    const std::vector<double> obs = NetworkIo().Observation(TaskStateAt(scene, p.tip, true));
    EXPECT_EQ(p.values, heads.Values(obs));
    const std::vector<double> probs = heads.policy().Probabilities(obs);
    for (int i = 0; i < 9; ++i) EXPECT_EQ(p.axis_probabilities[i], probs[i]);
    EXPECT_NEAR(p.expected_move.x(), (probs[2] - probs[1]) * scene.task.step, 1e-18);
    EXPECT_TRUE(p.joint_probabilities.empty());
  }
  const std::string header = ValueLineCsvHeader(heads);
  EXPECT_EQ(header.rfind("checkpoint_step,fraction,x_mm,y_mm,z_mm,to_target_mm,V_extrinsic,V_gail,px_0,", 0), 0u);
  const std::string rows = ValueLineCsvRows(250000, line);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 11);
  EXPECT_EQ(rows.rfind("250000,0,-10,0,37,", 0), 0u) << rows.substr(0, 80);
  o.points = 1;
  EXPECT_THROW(ComputeValueLine(heads, scene, park, o), Error);
}

TEST(ValueLine, SplitAndJointPoliciesAreReadFromTheirSizes) {
  const Scene scene = LoadScene(DefaultScenePath());
  const ValueHeads heads = ValueHeads::Load(Checkpoint("joint", 24, {27}, false));
  const std::vector<ValueLinePoint> line = ComputeValueLine(heads, scene, {0, 0, 40e-3});
  const NetworkIo io{true, true};
  for (const ValueLinePoint& p : line) {
    ASSERT_EQ(p.joint_probabilities.size(), 27u);
    EXPECT_EQ(p.joint_probabilities, heads.policy().Probabilities(io.Observation(TaskStateAt(scene, p.tip, true))));
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(p.axis_probabilities[3 * a] + p.axis_probabilities[3 * a + 1] + p.axis_probabilities[3 * a + 2], 1, 1e-12);
    }
  }
  const std::string header = ValueLineCsvHeader(heads);
  EXPECT_NE(header.find(",pj_0,"), std::string::npos);
  EXPECT_NE(header.find(",pj_26,entropy,"), std::string::npos);
}

TEST(Pulling, TheExpertsPullIsItsOwnRetraction) {
  const Scene scene = LoadScene(DefaultScenePath());
  RetractionTask task(scene, MakeBackend("xpbd", scene));
  ExpertPolicy expert;
  const Eigen::Vector3d start(20e-3, 0, 50e-3);
  const EpisodeResult whole = RunEpisode(task, expert, start, 0);
  const PullOutcome pull = PullFromGrasp(task, expert, start, 0);
  ASSERT_TRUE(pull.grasped);
  EXPECT_TRUE(pull.reached);
  EXPECT_FALSE(pull.slipped);
  EXPECT_EQ(pull.grasp_step + pull.pull_steps, whole.steps);
  EXPECT_EQ(pull.peak_strain, whole.max_strain);
  EXPECT_EQ(pull.tear, whole.tear);
  EXPECT_EQ(pull.grasp_point, *whole.grasp_point);
  EXPECT_NEAR(pull.grasp_to_attachment, whole.grasp_to_attachment, 1e-15);
  const std::string row = PullCsvRow("expert", 3, pull);
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), 15);
  EXPECT_EQ(row.rfind("expert,3,20,0,50,1,", 0), 0u) << row;
  const std::string header = PullCsvHeader();
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 15);
}

TEST(Pulling, AGraspThatCannotHoldSlipsAndOneNeverMadeIsCounted) {
  Scene scene = LoadScene(DefaultScenePath());
  scene.task.tear_strain = 0.01;
  scene.task.slip_strain = 0.02;  // the first pull tears and slips
  RetractionTask task(scene, MakeBackend("xpbd", scene));
  ExpertPolicy expert;
  const PullOutcome pull = PullFromGrasp(task, expert, {20e-3, 0, 50e-3}, 0);
  ASSERT_TRUE(pull.grasped);
  EXPECT_TRUE(pull.slipped);
  EXPECT_TRUE(pull.tear);
  EXPECT_FALSE(pull.reached);
  EXPECT_GT(pull.peak_strain, 0.02);
  // A policy that never comes near the fat: no grasp in a short episode.
  scene.task.max_steps = 20;
  RetractionTask short_task(scene, MakeBackend("xpbd", scene));
  RandomPolicy random;
  const PullOutcome none = PullFromGrasp(short_task, random, {0, 0, 80e-3}, 1);
  EXPECT_FALSE(none.grasped);
  EXPECT_EQ(none.pull_steps, 0);
  const std::string row = PullCsvRow("policy", 0, none);
  EXPECT_NE(row.find(",0,,,,,,0,0,0,"), std::string::npos) << row;
  PullOptions bad;
  bad.max_pull_steps = 0;
  EXPECT_THROW(PullFromGrasp(task, expert, {20e-3, 0, 50e-3}, 0, bad), Error);
}

}  // namespace
}  // namespace rb

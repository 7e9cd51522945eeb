#include "retractbench/task/policy_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "retractbench/common/error.h"
#include "retractbench/task/retraction_task.h"

namespace rb {
namespace {

// A linear policy that ignores its input: branch logits are the biases. With `strong` logits of
// 10 it moves +x, holds y and moves -z with probability ~1 - 2e-4 per branch.
Policy BiasPolicy(int inputs, std::vector<double> biases, std::vector<int> branches = {3, 3, 3}) {
  const int out = static_cast<int>(biases.size());
  Mlp actor({LayerSpec{inputs, out, Activation::kIdentity, true, Init::kZero, 1.0}});
  actor.params().setZero();
  for (int i = 0; i < out; ++i) actor.params()[Eigen::Index(inputs) * out + i] = biases[i];
  return Policy(std::move(actor), std::move(branches), std::nullopt);
}

// Branch index order is {0, -1, +1} (retraction_environment.h).
const std::vector<double> kPlusXHoldYMinusZ = {0, 0, 10, 10, 0, 0, 0, 10, 0};

TEST(PolicyProbabilities, SumToOnePerBranchAndAgreeWithTheSampledLogProb) {
  Rng init(3);
  Mlp actor(MlpSpec(12, 16, 2, 9, Activation::kSwish, Init::kVarianceScaling, 1.0,
                    Init::kVarianceScaling, 1.0, true));
  actor.Initialize(init);
  const Policy policy(std::move(actor), {3, 3, 3}, std::nullopt);
  const Scene scene = LoadScene(DefaultScenePath());
  const TaskState s = TaskStateAt(scene, {5e-3, -3e-3, 40e-3}, true);
  const std::vector<double> obs(s.begin(), s.end());
  const std::vector<double> p = policy.Probabilities(obs);
  ASSERT_EQ(p.size(), 9u);
  for (int b = 0; b < 3; ++b) EXPECT_NEAR(p[3 * b] + p[3 * b + 1] + p[3 * b + 2], 1.0, 1e-12);
  Rng rng(9);
  for (int k = 0; k < 20; ++k) {
    double log_prob = 0;
    const std::vector<int> a = policy.Act(obs, rng, false, {}, &log_prob);
    // The log-prob is ML-Agents' (of the distribution smoothed once more by epsilon).
    const double eps = MultiCategorical::kEps;
    double expected = 1;
    for (int b = 0; b < 3; ++b) expected *= (p[3 * b + a[b]] + eps) / (1 + 3 * eps);
    EXPECT_NEAR(std::exp(log_prob), expected, 1e-12);
  }
  const std::vector<int> greedy = policy.Act(obs, rng, true);
  for (int b = 0; b < 3; ++b) {
    for (int i = 0; i < 3; ++i) EXPECT_GE(p[3 * b + greedy[b]], p[3 * b + i]);
  }
  EXPECT_THROW(policy.Probabilities({1.0, 2.0}), Error);
}

TEST(PolicyField, TaskStateAtIsWhatTheTaskObserves) {
  const Scene scene = LoadScene(DefaultScenePath());
  RetractionTask task(scene, MakeBackend("xpbd", scene));
  const Eigen::Vector3d start(12e-3, -7e-3, 48e-3);
  task.Reset(start);
  EXPECT_EQ(task.State(), TaskStateAt(scene, start, false));
}

TEST(PolicyField, CoversTheSliceOutsideKidneyAndTumourWithTheExpectedMoves) {
  const Scene scene = LoadScene(DefaultScenePath());
  const Policy policy = BiasPolicy(12, kPlusXHoldYMinusZ);
  PolicyFieldOptions o;
  o.spacing = 5e-3;
  const std::vector<PolicyFieldPoint> field = ComputePolicyField(policy, scene, o);
  // Count the free grid points independently: x -30..50 (17), z 20..70 (11) at y = 0.
  int free_points = 0;
  for (int iz = 0; iz <= 10; ++iz) {
    for (int ix = 0; ix <= 16; ++ix) {
      const Eigen::Vector3d p(-30e-3 + ix * 5e-3, 0, 20e-3 + iz * 5e-3);
      if (scene.kidney.Level(p) >= 1.0 && !scene.tumour.Contains(p)) ++free_points;
    }
  }
  ASSERT_GT(free_points, 100);
  ASSERT_LT(free_points, 17 * 11);  // the kidney's top and the tumour cut some out
  ASSERT_EQ(static_cast<int>(field.size()), 2 * free_points);
  // Probability of the favoured action: e^10 / (e^10 + 2), plus MultiCategorical's epsilon.
  const double e = std::exp(10.0), p = (e / (e + 2) + 1e-7) / (1 + 3e-7);
  const double q = (1 / (e + 2) + 1e-7) / (1 + 3e-7);
  const double step = scene.task.step;
  const double branch_entropy = -p * std::log(p) - 2 * q * std::log(q);
  for (const PolicyFieldPoint& f : field) {
    EXPECT_NEAR(f.expected_move.x(), (p - q) * step, 1e-15);
    EXPECT_NEAR(f.expected_move.y(), 0, 1e-15);
    EXPECT_NEAR(f.expected_move.z(), -(p - q) * step, 1e-15);
    EXPECT_NEAR(f.entropy, 3 * branch_entropy, 1e-12);
    const Eigen::Vector3d goal = (f.grasped ? scene.target : scene.tumour.centre) - f.tip;
    EXPECT_NEAR(f.cos_to_goal, Eigen::Vector3d(1, 0, -1).normalized().dot(goal.normalized()),
                1e-12);
  }
  // Open gripper first, then closed; the CSV has a header and one row per point.
  EXPECT_FALSE(field.front().grasped);
  EXPECT_TRUE(field.back().grasped);
  const std::string csv = PolicyFieldCsv(field);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x_mm,y_mm,z_mm,grasped,dx_mm,dy_mm,dz_mm,entropy,cos_to_goal");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, static_cast<int>(field.size()));
}

TEST(PolicyField, AStandingPolicyHasNoDirection) {
  const Scene scene = LoadScene(DefaultScenePath());
  const std::vector<PolicyFieldPoint> field =
      ComputePolicyField(BiasPolicy(12, {10, 0, 0, 10, 0, 0, 10, 0, 0}), scene);
  ASSERT_FALSE(field.empty());
  for (const PolicyFieldPoint& f : field) EXPECT_TRUE(std::isnan(f.cos_to_goal));
  EXPECT_NE(PolicyFieldCsv(field).find(",\n"), std::string::npos);  // an empty cell, not "nan"
}

TEST(PolicyField, RefusesOtherPoliciesAndBadOptions) {
  const Scene scene = LoadScene(DefaultScenePath());
  try {
    ComputePolicyField(BiasPolicy(4, {0, 0}, {2}), scene);  // a CartPole policy
    ADD_FAILURE() << "accepted a CartPole policy";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("expected a retraction policy"), std::string::npos)
        << e.what();
  }
  PolicyFieldOptions o;
  o.spacing = 0;
  EXPECT_THROW(ComputePolicyField(BiasPolicy(12, kPlusXHoldYMinusZ), scene, o), Error);
  o.spacing = 1e-3;
  o.x_max = o.x_min - 1e-3;
  EXPECT_THROW(ComputePolicyField(BiasPolicy(12, kPlusXHoldYMinusZ), scene, o), Error);
}

}  // namespace
}  // namespace rb

#include "retractbench/task/network_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "retractbench/common/error.h"
#include "retractbench/task/retraction_environment.h"

namespace rb {
namespace {

TEST(NetworkIo, JointIndexIsNineXPlusThreeYPlusZOfTheBranchIndices) {
  std::set<int> seen;
  for (int ix = 0; ix < 3; ++ix)
    for (int iy = 0; iy < 3; ++iy)
      for (int iz = 0; iz < 3; ++iz) {
        const int k = JointIndexOfBranchIndices(ix, iy, iz);
        EXPECT_EQ(k, 9 * ix + 3 * iy + iz);
        EXPECT_EQ(BranchIndicesOfJointIndex(k), (std::array<int, 3>{ix, iy, iz}));
        seen.insert(k);
      }
  EXPECT_EQ(seen.size(), 27u);
  const NetworkIo joint{false, true};
  EXPECT_EQ(joint.Action({0}), (TaskAction{0, 0, 0}));  // index 0 stands still, as branch index 0
  EXPECT_EQ(joint.Action({1}), (TaskAction{0, 0, -1}));
  EXPECT_EQ(joint.Action({2}), (TaskAction{0, 0, 1}));
  EXPECT_EQ(joint.Action({18}), (TaskAction{1, 0, 0}));
  EXPECT_EQ(joint.Action({26}), (TaskAction{1, 1, 1}));
  for (int k = 0; k < 27; ++k) EXPECT_EQ(joint.Indices(joint.Action({k})), std::vector<int>{k});
  EXPECT_THROW(joint.Action({27}), Error);
  EXPECT_THROW(joint.Action({0, 0, 0}), Error);
  EXPECT_THROW(NetworkIo().Action({0}), Error);
  EXPECT_THROW(JointIndexOfBranchIndices(3, 0, 0), Error);
}

TEST(NetworkIo, SplitObservationPutsTheStateInTheHalfOfItsGripperState) {
  TaskState s;
  for (int i = 0; i < 12; ++i) s[i] = i + 1.5;
  s[11] = 0;
  const NetworkIo split{true, false};
  std::vector<double> o = split.Observation(s);
  ASSERT_EQ(o.size(), 24u);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(o[i], s[i]);
    EXPECT_EQ(o[12 + i], 0.0);
  }
  s[11] = 1;
  o = split.Observation(s);
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(o[i], 0.0);
    EXPECT_EQ(o[12 + i], s[i]);
  }
  EXPECT_EQ(NetworkIo().Observation(s), std::vector<double>(s.begin(), s.end()));
}

TEST(NetworkIo, JointProbabilitiesMarginaliseToTheAxes) {
  std::vector<double> p(27);
  double sum = 0;
  for (int k = 0; k < 27; ++k) sum += p[k] = 1.0 + k * k;
  for (double& v : p) v /= sum;
  const NetworkIo joint{false, true};
  const std::array<double, 9> axis = joint.AxisProbabilities(p);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(axis[3 * a] + axis[3 * a + 1] + axis[3 * a + 2], 1.0, 1e-12);
  double x_plus = 0;  // ix = 2: indices 18..26
  for (int k = 18; k < 27; ++k) x_plus += p[k];
  EXPECT_NEAR(axis[2], x_plus, 1e-15);
  double h = 0;
  for (double v : p) h -= v * std::log(v);
  EXPECT_NEAR(joint.Entropy(p), h, 1e-12);
  EXPECT_THROW(joint.AxisProbabilities(std::vector<double>(9, 1.0 / 3)), Error);
  // Three branches: the probabilities are the axes', the entropy the sum of the branches'.
  const std::vector<double> uniform(9, 1.0 / 3);
  EXPECT_EQ(NetworkIo().AxisProbabilities(uniform)[4], 1.0 / 3);
  EXPECT_NEAR(NetworkIo().Entropy(uniform), 3 * std::log(3.0), 1e-12);
}

TEST(NetworkIo, ReadFromTheNetworkSizesOrRefused) {
  auto policy = [](int inputs, std::vector<int> branches) {
    int outputs = 0;
    for (int b : branches) outputs += b;
    Mlp actor(MlpSpec(inputs, 4, 1, outputs, Activation::kSwish, Init::kVarianceScaling, 1.0,
                      Init::kVarianceScaling, 0.01, false));
    return Policy(actor, branches, std::nullopt);
  };
  NetworkIo io = NetworkIo::Of(policy(12, {3, 3, 3}));
  EXPECT_FALSE(io.split);
  EXPECT_FALSE(io.joint);
  io = NetworkIo::Of(policy(24, {27}));
  EXPECT_TRUE(io.split);
  EXPECT_TRUE(io.joint);
  EXPECT_THROW(NetworkIo::Of(policy(4, {2})), Error);
  EXPECT_THROW(NetworkIo::Of(policy(12, {9, 3})), Error);
  EXPECT_THROW(NetworkIo::Of(policy(13, {3, 3, 3})), Error);
}

TEST(NetworkIo, EnvironmentFollowsItsLayout) {
  const Scene scene = LoadScene(DefaultScenePath());
  auto env = MakeRetractionEnvironment(scene, "xpbd");
  EXPECT_EQ(env->observation_size(), 12);
  EXPECT_EQ(env->branch_sizes(), (std::vector<int>{3, 3, 3}));
  env->set_network_io({true, true});
  EXPECT_EQ(env->observation_size(), 24);
  EXPECT_EQ(env->branch_sizes(), std::vector<int>{27});
  Rng rng(3);
  const std::vector<double> o = env->Reset(rng);
  ASSERT_EQ(o.size(), 24u);
  EXPECT_EQ(o[11], 0.0);
  const Eigen::Vector3d before = env->task().tip();
  const StepResult r = env->Step({JointIndexOfBranchIndices(2, 1, 0)});  // +x, -y, z still
  EXPECT_EQ(r.observation.size(), 24u);
  const Eigen::Vector3d moved = env->task().tip() - before;
  EXPECT_NEAR(moved.x(), scene.task.step, 1e-15);
  EXPECT_NEAR(moved.y(), -scene.task.step, 1e-15);
  EXPECT_EQ(moved.z(), 0.0);
  EXPECT_THROW(env->Step({0, 0, 0}), Error);
}

}  // namespace
}  // namespace rb

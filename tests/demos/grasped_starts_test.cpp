// Starts on the demonstrations' retraction paths (grasped_start_share) and demonstrations laid
// out for a split-observation or 27-way network.
#include <gtest/gtest.h>

#include "retractbench/common/error.h"
#include "retractbench/demos/demo_file.h"
#include "retractbench/task/retraction_environment.h"

namespace rb {
namespace {

std::filesystem::path Expert() { return DataDir() / "demos" / "expert-35.csv"; }

TEST(GraspedStarts, EachEpisodeGivesItsFirstGraspedTipAndItsPathShortOfTheLastStep) {
  const Scene scene = LoadScene(DefaultScenePath());
  const DemoSet set = ReadDemoSet(Expert(), scene);
  const std::vector<GraspedStart> starts = GraspedStartsOf(set);
  ASSERT_EQ(starts.size(), set.episodes.size());
  for (size_t e = 0; e < starts.size(); ++e) {
    const auto& steps = set.episodes[e].steps;
    size_t first = 0;
    while (steps[first].state[11] == 0) ++first;
    EXPECT_GT(first, 0u);
    EXPECT_EQ(steps[first - 1].state[11], 0);
    EXPECT_NEAR(starts[e].tip.z(), steps[first].state[2] / 100, 1e-12);
    EXPECT_EQ(starts[e].path.size(), steps.size() - 1 - first);
  }
}

TEST(GraspedStarts, ResetGraspedClosesTheGripperAndReplaysThePath) {
  const Scene scene = LoadScene(DefaultScenePath());
  const DemoSet set = ReadDemoSet(Expert(), scene);
  const std::vector<GraspedStart> starts = GraspedStartsOf(set);
  auto env = MakeRetractionEnvironment(scene, "xpbd");
  RetractionTask& task = env->task();
  const GraspedStart& g = starts[0];
  TaskState s = task.ResetGrasped(g.tip, {});
  EXPECT_TRUE(task.grasped());
  EXPECT_EQ(s[11], 1.0);
  EXPECT_EQ(task.steps(), 0);
  EXPECT_EQ(task.tip(), g.tip);
  // The whole path short of its last step: near p_T, still grasped, not a success, a fresh count.
  s = task.ResetGrasped(g.tip, g.path);
  EXPECT_TRUE(task.grasped());
  EXPECT_FALSE(task.success());
  EXPECT_EQ(task.steps(), 0);
  EXPECT_LT((task.tip() - scene.target).norm(), 3e-3);
  EXPECT_GT((task.tip() - scene.target).norm(), scene.task.success_distance);
  // One step more reaches p_T as the demonstration did.
  EXPECT_TRUE(task.Step(set.episodes[0].steps.back().action).terminal);
  // Far above the fat the gripper cannot close.
  EXPECT_THROW(task.ResetGrasped({0, 0, 60e-3}, {}), Error);
}

TEST(GraspedStarts, ShareDrawsFromTheTrainersRngAndIsDeterministic) {
  const Scene scene = LoadScene(DefaultScenePath());
  const std::vector<GraspedStart> starts = GraspedStartsOf(ReadDemoSet(Expert(), scene));
  auto env = MakeRetractionEnvironment(scene, "xpbd");
  EXPECT_THROW(env->set_grasped_starts(1.5, starts), Error);
  EXPECT_THROW(env->set_grasped_starts(0.5, {}), Error);
  env->set_grasped_starts(1.0, starts);
  Rng a(7), b(7);
  std::vector<std::vector<double>> first;
  for (int i = 0; i < 4; ++i) {
    const std::vector<double> o = env->Reset(a);
    EXPECT_EQ(o[11], 1.0) << i;  // share 1: every episode starts grasped
    first.push_back(o);
  }
  for (int i = 0; i < 4; ++i) EXPECT_EQ(env->Reset(b), first[i]) << i;
  // Share 0.5: some of each, and the open starts lie in the training box.
  env->set_grasped_starts(0.5, starts);
  Rng c(1);
  int grasped = 0;
  for (int i = 0; i < 40; ++i) {
    const std::vector<double> o = env->Reset(c);
    if (o[11] == 1.0) {
      ++grasped;
    } else {
      EXPECT_GE(o[2], scene.training_starts.min.z() * 100 - 1e-9);
    }
  }
  EXPECT_GT(grasped, 8);
  EXPECT_LT(grasped, 32);
}

TEST(GraspedStarts, DemonstrationsFollowTheNetworksLayout) {
  const Scene scene = LoadScene(DefaultScenePath());
  const Demonstrations plain = LoadDemonstrations(Expert(), scene);
  const Demonstrations same = LoadDemonstrations(Expert(), scene, NetworkIo{});
  EXPECT_EQ(same.episodes[3].observations, plain.episodes[3].observations);
  const NetworkIo io{true, true};
  const Demonstrations d = LoadDemonstrations(Expert(), scene, io);
  EXPECT_EQ(d.observation_size, 24);
  EXPECT_EQ(d.branch_sizes, std::vector<int>{27});
  d.Validate(24, {27});
  for (size_t e = 0; e < d.episodes.size(); ++e) {
    for (size_t t = 0; t < d.episodes[e].observations.size(); ++t) {
      const std::vector<double>& p = plain.episodes[e].observations[t];
      TaskState s;
      std::copy(p.begin(), p.end(), s.begin());
      ASSERT_EQ(d.episodes[e].observations[t], io.Observation(s));
      const std::vector<int>& a = plain.episodes[e].actions[t];
      ASSERT_EQ(d.episodes[e].actions[t], std::vector<int>{JointIndexOfBranchIndices(a[0], a[1], a[2])});
    }
  }
}

}  // namespace
}  // namespace rb

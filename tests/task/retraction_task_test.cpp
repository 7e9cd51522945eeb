#include "retractbench/task/retraction_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "retractbench/common/error.h"
#include "retractbench/task/policies.h"

namespace rb {
namespace {

// One settled xpbd flap shared by the tests of this file (settling takes ~0.3 s).
class TaskTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Scene scene = LoadScene(DefaultScenePath());
    task_ = std::make_unique<RetractionTask>(scene, MakeBackend("xpbd", scene));
  }
  static void TearDownTestSuite() { task_.reset(); }
  static std::unique_ptr<RetractionTask> task_;
  const Scene& scene() const { return task_->scene(); }

  // The height above (x, y) at which the tip is `d` from the fat's upper surface.
  double HeightAtDistance(double x, double y, double d) {
    // Bisect between the flap's upper surface (just above its highest node near (x, y)) and
    // 10 mm higher, where the distance grows with the height.
    task_->Reset({x, y, 60e-3});
    double lo = -1;
    for (const auto& p : task_->tissue().positions()) {
      if ((p.head<2>() - Eigen::Vector2d(x, y)).norm() < 4e-3) lo = std::max(lo, p.z());
    }
    lo += 0.5 * scene().fat.thickness;
    double hi = lo + 10e-3;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      const double dist = task_->DistanceToFat({x, y, mid});
      (std::isfinite(dist) && dist < d ? lo : hi) = mid;
    }
    return hi;
  }
};
std::unique_ptr<RetractionTask> TaskTest::task_;

constexpr double kDiagonalMm = 194.16487838947600;  // sqrt(140^2 + 100^2 + 90^2)

TEST_F(TaskTest, StateHasTheTwelvePaperValuesInCentimetres) {
  const TaskState s = task_->Reset({0, 0, 60e-3});
  const TaskState expected = {0, 0, 6.0, 1.5, 0, 2.6, -2.0, 0, 6.5,
                              std::sqrt(1.5 * 1.5 + 3.4 * 3.4), std::sqrt(4.0 + 0.25), 0};
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(s[i], expected[i], 1e-12) << i;
}

TEST_F(TaskTest, RewardBeforeGraspIsEquationTwo) {
  task_->Reset({0, 0, 60e-3});
  const TaskStep s = task_->Step({0, 0, 0});
  // |p - q| = sqrt(15^2 + 34^2) mm; k = 0.5 / diagonal.
  EXPECT_NEAR(s.reward, -std::sqrt(15.0 * 15 + 34 * 34) * 0.5 / kDiagonalMm - 0.5, 1e-12);
  EXPECT_NEAR(task_->k(), 0.5 / (kDiagonalMm * 1e-3), 1e-9);
  const TaskStep t = task_->Step({1, -1, 1});  // to (0.5, -0.5, 60.5) mm
  EXPECT_NEAR(t.reward,
              -std::sqrt(14.5 * 14.5 + 0.25 + 34.5 * 34.5) * 0.5 / kDiagonalMm - 0.5, 1e-12);
  EXPECT_LT(t.reward, -0.5);
  EXPECT_GT(t.reward, -1.0);
}

TEST_F(TaskTest, GraspTriggersAtTwoMillimetresNotAtTwoAndAHalf) {
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(15e-3, 0), Eigen::Vector2d(0, 5e-3),
                                   Eigen::Vector2d(-15e-3, -10e-3)}) {
    const double z20 = HeightAtDistance(xy.x(), xy.y(), 2.0e-3);
    EXPECT_NEAR(task_->DistanceToFat({xy.x(), xy.y(), z20 - 1e-6}), 2.0e-3, 1e-5);
    // Half a millimetre higher the tip is more than 2 mm away (the surface is nearly level).
    const double z25 = z20 + 0.5e-3;
    EXPECT_GT(task_->DistanceToFat({xy.x(), xy.y(), z25}), 2.1e-3);
    task_->Reset({xy.x(), xy.y(), z25});
    EXPECT_FALSE(task_->Step({0, 0, 0}).grasped_now);
    EXPECT_FALSE(task_->grasped());
    task_->Reset({xy.x(), xy.y(), z20 - 1e-6});
    const TaskStep s = task_->Step({0, 0, 0});
    EXPECT_TRUE(s.grasped_now);
    ASSERT_TRUE(task_->grasp_point().has_value());
    EXPECT_NEAR(task_->grasp_point()->head<2>().x(), xy.x(), 2e-3);
    EXPECT_EQ(s.state[11], 1.0);
    // After the grasp the reward is -|p - p_T| k.
    EXPECT_NEAR(s.reward, -(task_->tip() - scene().target).norm() * task_->k(), 1e-15);
    EXPECT_GT(s.reward, -0.5);
  }
}

TEST_F(TaskTest, WorkspaceClampAndNoEntryIntoKidneyOrTumour) {
  const Eigen::Vector3d corner = scene().workspace.max;
  task_->Reset(corner);
  task_->Step({1, 1, 1});
  EXPECT_EQ(task_->tip(), corner);
  task_->Step({-1, 0, 0});
  EXPECT_NEAR(task_->tip().x(), corner.x() - 0.5e-3, 1e-15);
  // Push sideways into the kidney below the fat's reach: the tip stops outside.
  task_->Reset({0, -45e-3, 5e-3});
  for (int i = 0; i < 80; ++i) task_->Step({0, 1, 0});
  EXPECT_GE(scene().kidney.Level(task_->tip()), 1.0);
  EXPECT_LT(task_->tip().y(), -29e-3);
  EXPECT_FALSE(task_->Allowed(scene().tumour.centre + Eigen::Vector3d(0, 0, 6e-3)));
  EXPECT_THROW(task_->Reset(scene().kidney.centre), Error);
  EXPECT_THROW(task_->Reset({1.0, 0, 0}), Error);
  EXPECT_THROW(task_->Step({2, 0, 0}), Error);
}

TEST_F(TaskTest, SuccessIsTerminalAndReleasesTheGrasp) {
  ExpertPolicy expert;
  task_->Reset({20e-3, 0, 50e-3});
  TaskStep s;
  do {
    s = task_->Step(expert.Act(*task_));
  } while (!s.terminal && !s.truncated);
  EXPECT_TRUE(s.terminal);
  EXPECT_FALSE(s.truncated);
  EXPECT_TRUE(task_->success());
  EXPECT_LE((task_->tip() - scene().target).norm(), 2e-3);
  EXPECT_TRUE(task_->tissue().grasped().empty());
  EXPECT_THROW(task_->Step({0, 0, 0}), Error);
}

TEST_F(TaskTest, TruncationAtTheStepLimitIsNotTerminal) {
  RandomPolicy random;
  const Eigen::Vector3d high(-50e-3, -40e-3, 85e-3);
  task_->Reset(high);
  random.Reset(*task_, 3);
  TaskStep s;
  int steps = 0;
  do {
    s = task_->Step(random.Act(*task_));
    ++steps;
  } while (!s.terminal && !s.truncated);
  EXPECT_TRUE(s.truncated);
  EXPECT_FALSE(s.terminal);
  EXPECT_EQ(steps, 2500);
  EXPECT_FALSE(task_->success());
}

TEST_F(TaskTest, ResetRestoresTheRestState) {
  ExpertPolicy expert;
  task_->Reset({20e-3, 0, 50e-3});
  while (!task_->grasped()) task_->Step(expert.Act(*task_));
  for (int i = 0; i < 20; ++i) task_->Step(expert.Act(*task_));
  EXPECT_NE(task_->tissue().positions(), task_->tissue().rest_state().x);
  task_->Reset({20e-3, 0, 50e-3});
  EXPECT_EQ(task_->tissue().positions(), task_->tissue().rest_state().x);
  EXPECT_FALSE(task_->grasped());
  EXPECT_EQ(task_->steps(), 0);
}

}  // namespace
}  // namespace rb

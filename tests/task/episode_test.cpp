#include "retractbench/task/episode.h"
#include "retractbench/task/exposure.h"

#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace rb {
namespace {

class EpisodeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = std::make_unique<Scene>(LoadScene(DefaultScenePath()));
    task_ = std::make_unique<RetractionTask>(*scene_, MakeBackend("xpbd", *scene_));
  }
  static void TearDownTestSuite() {
    task_.reset();
    scene_.reset();
  }
  static std::unique_ptr<Scene> scene_;
  static std::unique_ptr<RetractionTask> task_;
};
std::unique_ptr<Scene> EpisodeTest::scene_;
std::unique_ptr<RetractionTask> EpisodeTest::task_;

TEST_F(EpisodeTest, ExpertSucceedsFromAllFortyNineGridStarts) {
  ExpertPolicy expert;
  for (const Eigen::Vector3d& start : scene_->evaluation_grid.Points()) {
    const EpisodeResult r = RunEpisode(*task_, expert, start, 0);
    EXPECT_TRUE(r.success) << start.transpose() * 1e3;
    EXPECT_LT(r.grasp_to_tumour, 8e-3) << start.transpose() * 1e3;
    EXPECT_LT(r.steps, 400);
  }
}

TEST_F(EpisodeTest, ExpertFromTwentyZeroFiftyGraspsNearTheTumour) {
  ExpertPolicy expert;
  const EpisodeResult r = RunEpisode(*task_, expert, {20e-3, 0, 50e-3}, 0);
  EXPECT_TRUE(r.success);
  EXPECT_LT(r.grasp_to_tumour, 8e-3);
  EXPECT_GT(r.grasp_to_attachment, 30e-3);
  EXPECT_LT(r.episode_return, 0);
}

TEST_F(EpisodeTest, AttachmentPolicyGraspsNearTheAttachmentLine) {
  AttachmentPolicy attachment;
  const EpisodeResult r = RunEpisode(*task_, attachment, {-20e-3, 0, 50e-3}, 0);
  ASSERT_TRUE(r.grasped);
  EXPECT_LT(r.grasp_to_attachment, 10e-3);
  EXPECT_GT(r.grasp_to_tumour, 25e-3);
  // Retracting from there stretches the fat far more than the expert's retraction does.
  ExpertPolicy expert;
  const EpisodeResult e = RunEpisode(*task_, expert, {20e-3, 0, 50e-3}, 0);
  EXPECT_GT(r.max_strain, 2 * e.max_strain);
  EXPECT_TRUE(r.tear);
}

TEST_F(EpisodeTest, TheSameEpisodeTwiceGivesIdenticalJson) {
  ExpertPolicy expert;
  RandomPolicy random;
  const std::string a = ToJson(RunEpisode(*task_, expert, {30e-3, 10e-3, 55e-3}, 0)).dump();
  const std::string b = ToJson(RunEpisode(*task_, expert, {30e-3, 10e-3, 55e-3}, 0)).dump();
  EXPECT_EQ(a, b);
  // A fresh backend (new world, new settle) gives the same numbers too.
  RetractionTask fresh(*scene_, MakeBackend("xpbd", *scene_));
  EXPECT_EQ(ToJson(RunEpisode(fresh, expert, {30e-3, 10e-3, 55e-3}, 0)).dump(), a);
  const std::string r1 = ToJson(RunEpisode(*task_, random, {0, 0, 40e-3}, 11)).dump();
  const std::string r2 = ToJson(RunEpisode(*task_, random, {0, 0, 40e-3}, 11)).dump();
  EXPECT_EQ(r1, r2);
}

TEST_F(EpisodeTest, ExposureIsMeasuredAtSuccess) {
  Renderer renderer(*scene_);
  RetractionTask task(*scene_, MakeBackend("xpbd", *scene_));
  task.set_exposure_function(RasterExposure(renderer));
  ExpertPolicy expert;
  AttachmentPolicy attachment;
  const EpisodeResult e = RunEpisode(task, expert, {20e-3, 0, 50e-3}, 0);
  ASSERT_TRUE(e.success);
  EXPECT_GE(e.exposure, 0.8);
  const EpisodeResult a = RunEpisode(task, attachment, {-20e-3, 0, 50e-3}, 0);
  ASSERT_TRUE(a.success);
  EXPECT_LE(a.exposure, 0.3);
  // Without success there is nothing to measure.
  RandomPolicy random;
  EXPECT_TRUE(std::isnan(RunEpisode(task, random, {-50e-3, -40e-3, 85e-3}, 1).exposure));
}

TEST_F(EpisodeTest, JsonHasTheContractFields) {
  ExpertPolicy expert;
  const nlohmann::json j = ToJson(RunEpisode(*task_, expert, {20e-3, 0, 50e-3}, 0));
  for (const char* key : {"backend", "policy", "start_mm", "steps", "success", "grasped",
                          "grasp_point_mm", "grasp_to_tumour_mm", "grasp_to_attachment_mm",
                          "return", "max_strain", "tear", "exposure"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["backend"], "xpbd");
  EXPECT_NEAR(j["start_mm"][0].get<double>(), 20.0, 1e-12);
}

TEST_F(EpisodeTest, TraceHasOneRowPerStepAndItsRewardsSumToTheReturn) {
  ExpertPolicy expert;
  EpisodeTrace trace;
  const EpisodeResult r = RunEpisode(*task_, expert, {20e-3, 0, 50e-3}, 0, trace.Recorder());
  ASSERT_TRUE(r.success);
  ASSERT_EQ(trace.rows(), r.steps);
  std::istringstream in(trace.Csv());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "step,x_mm,y_mm,z_mm,grasped,reward,to_tumour_mm,to_target_mm,max_strain");
  double sum = 0;
  int rows = 0, last_step = 0, grasped = 0;
  std::vector<double> last;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) v.push_back(std::stod(c));
    ASSERT_EQ(v.size(), 9u) << line;
    EXPECT_EQ(int(v[0]), ++rows);
    EXPECT_GE(int(v[4]), grasped) << "the expert never lets go before success";
    grasped = int(v[4]);
    sum += v[5];
    last_step = int(v[0]);
    last = v;
  }
  EXPECT_EQ(last_step, r.steps);
  EXPECT_NEAR(sum, r.episode_return, 1e-6 * r.steps);  // rows print 9 significant digits
  // The last step is the terminal one: grasped (the release comes after the reward) and within
  // the success distance of p_T, at the largest strain of the episode.
  EXPECT_EQ(last[4], 1);
  EXPECT_LE(last[7], 2.0 + 1e-9);
  EXPECT_NEAR(last[8], r.max_strain, 1e-8 * r.max_strain);
}

}  // namespace
}  // namespace rb

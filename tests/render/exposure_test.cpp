#include "retractbench/render/exposure.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <string>

#include "test_states.h"

namespace rb {
namespace {

using testing::GraspAbove;
using testing::StepToward;

class ExposureTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    unsetenv("DISPLAY");
    scene_ = std::make_unique<Scene>(LoadScene(DefaultScenePath()));
    backend_ = MakeBackend("xpbd", *scene_);
    renderer_ = std::make_unique<Renderer>(*scene_);
  }
  static void TearDownTestSuite() {
    renderer_.reset();
    backend_.reset();
    scene_.reset();
  }
  void SetUp() override {
    backend_->Release();
    backend_->Restore(backend_->rest_state());
  }

  // Grasps above (x, y) mm and carries the tip to goal (mm); returns TE there.
  ExposureMeasurement RetractTo(double x_mm, double y_mm, const Eigen::Vector3d& goal_mm) {
    Eigen::Vector3d tip = GraspAbove(*backend_, *scene_, x_mm * 1e-3, y_mm * 1e-3);
    for (int k = 0; k < 2000 && !StepToward(*backend_, tip, goal_mm * 1e-3, scene_->task.step);) ++k;
    return MeasureExposure(*renderer_, FatSurfaceOf(*backend_));
  }

  static inline std::unique_ptr<Scene> scene_;
  static inline std::unique_ptr<TissueBackend> backend_;
  static inline std::unique_ptr<Renderer> renderer_;
};

TEST_F(ExposureTest, SettledFlapHidesTheTumour) {
  const ExposureMeasurement m = MeasureExposure(*renderer_, FatSurfaceOf(*backend_));
  std::printf("[ info ] rest: TE %.4f (%d/%d px)\n", m.te, m.visible_px, m.total_px);
  EXPECT_LE(m.te, 0.01);
  EXPECT_GT(m.total_px, 1000);  // the tumour is well inside the 256x256 view
}

TEST_F(ExposureTest, WithoutTheFatTheTumourIsFullyExposed) {
  ExposureImages images;
  const ExposureMeasurement m = MeasureExposure(*renderer_, FatSurface{}, &images);
  EXPECT_DOUBLE_EQ(m.te, 1.0);
  EXPECT_EQ(m.visible_px, m.total_px);
  EXPECT_EQ(cv::countNonZero(images.tumour_mask), m.visible_px);
  EXPECT_DOUBLE_EQ(MeasureExposureGeometric(*renderer_, FatSurface{}).te, 1.0);
  // The ROI sits on the projected tumour centre and holds the whole tumour.
  EXPECT_NEAR(m.roi_centre_px.x(), scene_->camera.width / 2.0, 0.5);  // the camera looks at q
  EXPECT_NEAR(m.roi_centre_px.y(), scene_->camera.height / 2.0, 0.5);
  EXPECT_EQ(m.roi_radius_px, scene_->exposure.roi_radius_px);
  EXPECT_EQ(cv::countNonZero(TumourHsvMask(images.colour, scene_->exposure)), m.total_px);
}

TEST_F(ExposureTest, RetractionNearTheTumourExposesIt) {
  // Grasps within ~8 mm of the tumour centre (15, 0) mm, carried to the target (the expert).
  const double grasps[][2] = {{20, 0}, {15, 6}, {22, -4}, {10, 0}};
  for (const auto& g : grasps) {
    SetUp();
    const ExposureMeasurement m = RetractTo(g[0], g[1], scene_->target * 1e3);
    std::printf("[ info ] grasp (%g, %g) mm -> target: TE %.4f (%d/%d px)\n", g[0], g[1], m.te,
                m.visible_px, m.total_px);
    EXPECT_GE(m.te, 0.8) << "grasp at (" << g[0] << ", " << g[1] << ") mm";
  }
}

TEST_F(ExposureTest, LiftingAtTheAttachmentLeavesTheTumourCovered) {
  const ExposureMeasurement m = RetractTo(-20, 0, Eigen::Vector3d(-20, 0, 65));
  std::printf("[ info ] grasp (-20, 0) mm lifted to z = 65 mm: TE %.4f (%d/%d px)\n", m.te,
              m.visible_px, m.total_px);
  EXPECT_LE(m.te, 0.3);
}

TEST_F(ExposureTest, RasterAndGeometricExposureAgree) {
  struct Path {
    double x, y;           // grasp, mm
    Eigen::Vector3d goal;  // mm
  };
  const Path paths[] = {{20, 0, scene_->target * 1e3},
                        {15, 6, scene_->target * 1e3},
                        {25, -8, scene_->target * 1e3},
                        {-20, 0, {-20, 0, 65}},
                        {35, 10, {35, 10, 60}},      // lift the free edge straight up
                        {25, -15, {0, -15, 60}}};
  // The fat as a 3 mm shell (the default) and as the bare mid-surface: both ways of drawing it
  // must be ray-cast the same way.
  RenderOptions bare;
  bare.fat_thickness = 0;
  Renderer bare_renderer(*scene_, bare);
  int states = 0, partial = 0;
  double worst = 0;
  auto check = [&](const std::string& name) {
    const FatSurface fat = FatSurfaceOf(*backend_);
    for (Renderer* r : {renderer_.get(), &bare_renderer}) {
      const double raster = MeasureExposure(*r, fat).te;
      const double geometric = MeasureExposureGeometric(*r, fat).te;
      std::printf("[ info ] %-22s %-6s raster %.4f geometric %.4f\n", name.c_str(),
                  r == &bare_renderer ? "bare" : "shell", raster, geometric);
      EXPECT_NEAR(raster, geometric, 0.05) << name;
      worst = std::max(worst, std::abs(raster - geometric));
      ++states;
      partial += raster > 0.02 && raster < 0.98;
    }
  };
  check("rest");
  for (const Path& p : paths) {
    SetUp();
    Eigen::Vector3d tip = GraspAbove(*backend_, *scene_, p.x * 1e-3, p.y * 1e-3);
    // Snapshots along the way: partly lifted states are where occlusion is most intricate.
    int step = 0;
    bool done = false;
    while (!done && step < 2000) {
      done = StepToward(*backend_, tip, p.goal * 1e-3, scene_->task.step);
      if (++step % 10 == 0 || done) {
        char name[64];
        std::snprintf(name, sizeof name, "(%g,%g) step %d", p.x, p.y, step);
        check(name);
      }
    }
  }
  std::printf("[ info ] %d states (%d partly exposed), largest |raster - geometric| %.4f\n",
              states, partial, worst);
  EXPECT_GE(states, 10);
  EXPECT_GE(partial, 10) << "too few partly exposed states to test the cross-check";
}

TEST(HsvMask, RedHueWrapsThroughZero) {
  cv::Mat img(1, 4, CV_8UC3);
  img.at<cv::Vec3b>(0, 0) = {0, 0, 230};    // red, H = 0
  img.at<cv::Vec3b>(0, 1) = {40, 0, 230};   // crimson, H ~ 175
  img.at<cv::Vec3b>(0, 2) = {0, 40, 230};   // red-orange, H ~ 5
  img.at<cv::Vec3b>(0, 3) = {0, 230, 0};    // green
  ExposureSettings red;
  red.hsv_lower = {170, 100, 60};
  red.hsv_upper = {10, 255, 255};
  const cv::Mat mask = TumourHsvMask(img, red);
  EXPECT_EQ(mask.at<unsigned char>(0, 0), 255);
  EXPECT_EQ(mask.at<unsigned char>(0, 1), 255);
  EXPECT_EQ(mask.at<unsigned char>(0, 2), 255);
  EXPECT_EQ(mask.at<unsigned char>(0, 3), 0);
  const cv::Mat green = TumourHsvMask(img, ExposureSettings{});
  EXPECT_EQ(cv::countNonZero(green), 1);
  EXPECT_EQ(green.at<unsigned char>(0, 3), 255);
}

TEST(RoiMask, IsADiscOfTheGivenRadius) {
  const cv::Mat roi = CircularRoiMask(256, 256, {128, 128}, 40);
  EXPECT_NEAR(cv::countNonZero(roi), M_PI * 40 * 40, 0.01 * M_PI * 40 * 40);
  EXPECT_EQ(roi.at<unsigned char>(128, 128), 255);
  EXPECT_EQ(roi.at<unsigned char>(128, 128 + 41), 0);
  // Clipped at the border, never out of bounds.
  EXPECT_GT(cv::countNonZero(CircularRoiMask(64, 64, {0, 0}, 100)), 0);
}

TEST_F(ExposureTest, SmallerRoiCountsOnlyTheTumourCore) {
  Scene small = *scene_;
  small.exposure.roi_radius_px = 10;
  Renderer r(small);
  const ExposureMeasurement m = MeasureExposure(r, FatSurface{});
  EXPECT_NEAR(m.total_px, M_PI * 10 * 10, 15);  // the ROI lies inside the tumour's image
  EXPECT_DOUBLE_EQ(m.te, 1.0);
}

}  // namespace
}  // namespace rb

#include "retractbench/backends/scene.h"

#include <gtest/gtest.h>

#include <regex>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

std::string Shipped() { return ReadFile(DefaultScenePath()); }

// Replaces the first line that starts with `key` (after indentation) by `replacement`.
std::string Edit(const std::string& key, const std::string& replacement) {
  const std::string text = Shipped();
  const std::regex line("(^|\n)( *)" + key + ":[^\n]*");
  if (!std::regex_search(text, line)) ADD_FAILURE() << "no key " << key;
  return std::regex_replace(text, line, "$1$2" + replacement,
                            std::regex_constants::format_first_only);
}

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseScene(yaml, "bad.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, ShippedPhantomHasTheDesignNumbers) {
  const Scene s = LoadScene(DefaultScenePath());
  EXPECT_EQ(s.name, "phantom-v1");
  EXPECT_TRUE(s.kidney.semi_axes.isApprox(Eigen::Vector3d(55e-3, 30e-3, 25e-3)));
  EXPECT_TRUE(s.tumour.centre.isApprox(Eigen::Vector3d(15e-3, 0, 26e-3)));
  EXPECT_DOUBLE_EQ(s.tumour.radius, 7e-3);
  EXPECT_DOUBLE_EQ(s.fat.x_min, -25e-3);
  EXPECT_DOUBLE_EQ(s.fat.x_max, 45e-3);
  EXPECT_DOUBLE_EQ(s.fat.y_min, -30e-3);
  EXPECT_DOUBLE_EQ(s.fat.y_max, 30e-3);
  EXPECT_EQ(s.fat.attachment, Edge::kXMin);
  EXPECT_TRUE(s.target.isApprox(Eigen::Vector3d(-20e-3, 0, 65e-3)));
  EXPECT_TRUE(s.camera.position.isApprox(Eigen::Vector3d(90e-3, 0, 70e-3)));
  EXPECT_EQ(s.camera.width, 256);
  EXPECT_EQ(s.task.max_steps, 2500);
  EXPECT_DOUBLE_EQ(s.task.step, 0.5e-3);
  EXPECT_DOUBLE_EQ(s.workspace.Diagonal(), std::sqrt(0.14 * 0.14 + 0.1 * 0.1 + 0.09 * 0.09));
}

TEST(Scene, EvaluationGridIsTheSevenBySevenOverTheFat) {
  const Scene s = LoadScene(DefaultScenePath());
  const auto pts = s.evaluation_grid.Points();
  ASSERT_EQ(pts.size(), 49u);
  EXPECT_NEAR(pts.front().x(), -25e-3, 1e-12);
  EXPECT_NEAR(pts.front().y(), -30e-3, 1e-12);
  EXPECT_NEAR(pts[1].x(), -25e-3 + 70e-3 / 6, 1e-12);  // x runs fastest
  EXPECT_NEAR(pts.back().x(), 45e-3, 1e-12);
  EXPECT_NEAR(pts.back().y(), 30e-3, 1e-12);
  for (const auto& p : pts) EXPECT_DOUBLE_EQ(p.z(), 50e-3);
}

TEST(Scene, AttachmentDistance) {
  const Scene s = LoadScene(DefaultScenePath());
  EXPECT_NEAR(s.fat.DistanceToAttachment(-20e-3, 7e-3), 5e-3, 1e-15);
  EXPECT_NEAR(s.fat.Mass(), 1070 * 3e-3 * 70e-3 * 60e-3, 1e-12);
}

TEST(Scene, BadValuesNameFileLineKeyAndExpectation) {
  EXPECT_EQ(ErrorOf(Edit("radius_mm", "radius_mm: -3")),
            "bad.yaml:12: key 'tumour.radius_mm': expected a number in [0.1, 100], got \"-3\"");
  EXPECT_EQ(ErrorOf(Edit("semi_axes_mm", "semi_axes_mm: [55, 30]")),
            "bad.yaml:8: key 'kidney.semi_axes_mm': expected a list of 3 numbers [x, y, z], got a list");
  EXPECT_NE(ErrorOf(Edit("x_range_mm", "x_range_mm: [45, -25]")).find("min < max"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit("attachment", "attachment: left")).find("expected one of x_min"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit("width_px", "width_px: 3")).find("camera.width_px"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit("max_steps", "max_steps: lots")).find("task.max_steps"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit("target_mm", "target_mm: [500, 0, 65]")).find("inside the workspace"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit("up", "up: [-75, 0, -44]")).find("camera.up"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit("slip_strain", "slip_strain: 0.2")).find(">= tear_strain"),
            std::string::npos);
}

// Lengths far beyond a workspace only break the engines (a 1e11 mm kidney crashed Bullet's
// sparse SDF while settling): every coordinate is bounded, sizes by the workspace's diagonal.
TEST(Scene, LengthsAreBoundedByTheWorkspace) {
  EXPECT_EQ(ErrorOf(Edit("semi_axes_mm", "semi_axes_mm: [1e11, 1e11, 1e11]")),
            "bad.yaml:8: key 'kidney.semi_axes_mm': expected values in [-1000, 1000] mm, got "
            "[1e+11, 1e+11, 1e+11] mm");
  EXPECT_NE(ErrorOf(Edit("semi_axes_mm", "semi_axes_mm: [1e10, 30, 25]")).find("[-1000, 1000] mm"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(Edit("semi_axes_mm", "semi_axes_mm: [500, 30, 25]")),
            "bad.yaml:8: key 'kidney.semi_axes_mm': expected semi-axes of at most 195 mm (the "
            "workspace's diagonal), got [500, 30, 25] mm");
  EXPECT_NE(ErrorOf(Edit("position_mm", "position_mm: [900, 0, 70]")).find("camera.position_mm"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit("x_range_mm", "x_range_mm: [-25, 1e300]")).find("fat.x_range_mm"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit("z_mm", "z_mm: 1e6")).find("evaluation_grid.z_mm"), std::string::npos);
  EXPECT_EQ(ErrorOf(Edit("semi_axes_mm", "semi_axes_mm: [194, 30, 25]")), "");
}

TEST(Scene, MissingUnknownAndMalformed) {
  EXPECT_NE(ErrorOf(Edit("thickness_mm", "thicknes_mm: 3")).find("missing key 'fat.thickness_mm'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Shipped() + "colour: red\n").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit("nx", "nx: 7\n  ny_: 3")).find("unknown key 'evaluation_grid.ny_'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("kidney: [1, 2\n").find("bad.yaml:"), std::string::npos);
  try {
    LoadScene("/nonexistent/scene.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace rb

// The renderer's and the image helpers' options, built in code, are checked by their consumer.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "retractbench/common/error.h"
#include "retractbench/render/exposure.h"
#include "retractbench/render/images.h"
#include "retractbench/render/renderer.h"
#include "retractbench/testing/expect_error.h"

namespace rb {
namespace {

using testing::ExpectError;

TEST(RenderOptionsIsValid, TheRendererRefusesABadFieldBeforeMakingAContext) {
  const Scene scene = LoadScene(DefaultScenePath());
  std::string why;
  EXPECT_TRUE(RenderOptions().IsValid(&why)) << why;
  const std::vector<std::pair<std::string, std::function<void(RenderOptions&)>>> table = {
      {"kidney_rgb", [](RenderOptions& o) { o.kidney_rgb.x() = 1.5f; }},
      {"tumour_rgb", [](RenderOptions& o) { o.tumour_rgb.y() = -0.1f; }},
      {"fat_rgb", [](RenderOptions& o) { o.fat_rgb.z() = std::nanf(""); }},
      {"tool_rgb", [](RenderOptions& o) { o.tool_rgb.x() = 2; }},
      {"background_rgb", [](RenderOptions& o) { o.background_rgb.y() = -1; }},
      {"ambient", [](RenderOptions& o) { o.ambient = 1.5f; }},
      {"tumour_ambient", [](RenderOptions& o) { o.tumour_ambient = -0.5f; }},
      {"fat_thickness", [](RenderOptions& o) { o.fat_thickness = 1; }},
      {"kidney_slices", [](RenderOptions& o) { o.kidney_slices = 2; }},
      {"kidney_stacks", [](RenderOptions& o) { o.kidney_stacks = 0; }},
      {"tumour_slices", [](RenderOptions& o) { o.tumour_slices = 100000; }},
      {"tumour_stacks", [](RenderOptions& o) { o.tumour_stacks = 1; }},
      {"tool_radius", [](RenderOptions& o) { o.tool_radius = 0; }},
  };
  for (const auto& [field, spoil] : table) {
    RenderOptions o;
    spoil(o);
    ExpectError([&] { Renderer r(scene, o); }, "render options: " + field + ": expected");
  }
}

TEST(RenderOptionsIsValid, ImageHelpersAndTheGeometricCheckRefuseBadFields) {
  ExposureImages images;
  images.colour = cv::Mat(4, 4, CV_8UC3, cv::Scalar(0, 0, 0));
  AnnotationOptions a;
  a.scale = 0;
  ExpectError([&] { AnnotateExposure(images, ExposureMeasurement{}, a); }, "AnnotateExposure: scale: expected");
  MontageOptions m;
  m.gap_px = -1;
  ExpectError([&] { Montage({images.colour}, {"a"}, m); }, "Montage: gap_px: expected");
  m = MontageOptions();
  m.label_height_px = -2;
  ExpectError([&] { Montage({images.colour}, {"a"}, m); }, "Montage: label_height_px: expected");

  const Scene scene = LoadScene(DefaultScenePath());
  const Renderer renderer(scene);
  GeometricExposureOptions g;
  g.samples = 0;
  ExpectError([&] { MeasureExposureGeometric(renderer, FatSurface{}, g); }, "geometric exposure: samples: expected");
}

}  // namespace
}  // namespace rb

// rb_render_bench: how long one tumour-exposure measurement takes (docs/PERFORMANCE.md), on the
// settled xpbd flap and after a scripted retraction near the tumour.
//   rb_render_bench [--iterations N] [--png DIR]
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "retractbench/backends/tissue.h"
#include "retractbench/render/exposure.h"
#include "retractbench/render/images.h"
#include "retractbench/render/renderer.h"

namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// Grasps the fat at the node nearest (x, y) in the top view and carries it to the scene target,
// 0.5 mm per axis per step, like the task's scripted expert.
void Retract(rb::TissueBackend& b, const rb::Scene& scene, double x, double y) {
  const auto& pos = b.positions();
  int best = -1;
  for (int i = 0; i < int(pos.size()); ++i) {
    if (b.lattice().is_pinned[i]) continue;
    const double d = std::hypot(pos[i].x() - x, pos[i].y() - y);
    if (best < 0 || d < std::hypot(pos[best].x() - x, pos[best].y() - y)) best = i;
  }
  Eigen::Vector3d tip = pos[best];
  std::vector<int> nodes;
  for (int i = 0; i < int(pos.size()); ++i) {
    if (!b.lattice().is_pinned[i] && (pos[i] - tip).norm() <= scene.task.capture_radius) nodes.push_back(i);
  }
  b.Grasp(nodes, tip);
  for (int k = 0; k < 10000 && (tip - scene.target).norm() > 1e-9; ++k) {
    const Eigen::Vector3d d = (scene.target - tip).cwiseMax(-scene.task.step).cwiseMin(scene.task.step);
    tip += d;
    b.Step(tip);
  }
}

// The paper's Fig. 3 for one scripted retraction: overview frames (approach, grasp, retract,
// exposure) with the camera view inset, and the annotated camera image at the end. This is the
// recipe `retractbench render` follows.
void WriteFigure3(rb::TissueBackend& b, const rb::Scene& scene, rb::Renderer& renderer,
                  const std::filesystem::path& dir) {
  b.Release();
  b.Restore(b.rest_state());
  const rb::Camera overview = rb::OverviewCamera(scene);
  auto frame = [&](const Eigen::Vector3d& tip) {
    const rb::FatSurface fat = rb::FatSurfaceOf(b);
    return rb::WithInset(renderer.Render(fat, {.tool_tip = tip, .camera = overview}),
                         renderer.Render(fat, {.tool_tip = tip}));
  };
  std::vector<cv::Mat> frames;
  frames.push_back(frame(Eigen::Vector3d(20e-3, 0, 50e-3)));  // approach: above the grasp point
  const auto& pos = b.positions();
  int best = 0;
  for (int i = 0; i < int(pos.size()); ++i) {
    if (std::hypot(pos[i].x() - 20e-3, pos[i].y()) < std::hypot(pos[best].x() - 20e-3, pos[best].y())) best = i;
  }
  frames.push_back(frame(pos[best]));  // grasp
  Retract(b, scene, 20e-3, 0);          // (re-finds the same node)
  frames.push_back(frame(scene.target));  // retract: at the target
  rb::ExposureImages images;
  const rb::ExposureMeasurement m = rb::MeasureExposure(renderer, rb::FatSurfaceOf(b), &images);
  cv::Mat annotated = rb::AnnotateExposure(images, m);
  frames.push_back(annotated);
  rb::WritePng(dir / "exposure.png", annotated);
  rb::WritePng(dir / "figure3.png", rb::Montage(frames, {"approach", "grasp", "retract", "exposure"}));
}

}  // namespace

int main(int argc, char** argv) {
  int iterations = 200;
  std::filesystem::path png_dir;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--iterations") && i + 1 < argc) {
      iterations = std::max(1, std::atoi(argv[++i]));
    } else if (!std::strcmp(argv[i], "--png") && i + 1 < argc) {
      png_dir = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--iterations N] [--png DIR]\n", argv[0]);
      return 2;
    }
  }
  try {
    const rb::Scene scene = rb::LoadScene(rb::DefaultScenePath());
    auto backend = rb::MakeBackend("xpbd", scene);
    const auto t0 = Clock::now();
    rb::Renderer renderer(scene);
    const auto t1 = Clock::now();
    renderer.Render(rb::FatSurfaceOf(*backend));  // first draw JITs the shaders
    const auto t2 = Clock::now();

    struct Case { const char* name; bool retract; };
    for (const Case c : {Case{"rest", false}, Case{"retracted", true}}) {
      backend->Restore(backend->rest_state());
      if (c.retract) Retract(*backend, scene, 20e-3, 0);
      const rb::FatSurface fat = rb::FatSurfaceOf(*backend);
      auto a = Clock::now();
      for (int i = 0; i < iterations; ++i) renderer.Render(fat);
      const double render_ms = Ms(a, Clock::now()) / iterations;
      rb::ExposureMeasurement m;
      a = Clock::now();
      // Process CPU time too (all threads, llvmpipe's included): wall time on a shared 2-core
      // machine mostly measures the neighbours.
      const std::clock_t c0 = std::clock();
      for (int i = 0; i < iterations; ++i) m = rb::MeasureExposure(renderer, fat);
      const double te_ms = Ms(a, Clock::now()) / iterations;
      const double te_cpu_ms = 1e3 * double(std::clock() - c0) / CLOCKS_PER_SEC / iterations;
      a = Clock::now();
      const int geo_n = std::max(1, iterations / 20);
      rb::GeometricExposure g;
      for (int i = 0; i < geo_n; ++i) g = rb::MeasureExposureGeometric(renderer, fat);
      const double geo_ms = Ms(a, Clock::now()) / geo_n;
      std::printf("{\"state\": \"%s\", \"te\": %.4f, \"visible_px\": %d, \"total_px\": %d, "
                  "\"geometric_te\": %.4f, \"render_ms\": %.3f, \"exposure_ms\": %.3f, "
                  "\"exposure_cpu_ms\": %.3f, "
                  "\"geometric_ms\": %.2f, \"context_ms\": %.1f, \"first_draw_ms\": %.1f, "
                  "\"iterations\": %d}\n",
                  c.name, m.te, m.visible_px, m.total_px, g.te, render_ms, te_ms, te_cpu_ms, geo_ms,
                  Ms(t0, t1), Ms(t1, t2), iterations);
      if (!png_dir.empty()) {
        rb::ExposureImages images;
        m = rb::MeasureExposure(renderer, fat, &images);
        std::filesystem::create_directories(png_dir);
        rb::WritePng(png_dir / (std::string(c.name) + ".png"), rb::AnnotateExposure(images, m));
      }
    }
    if (!png_dir.empty()) WriteFigure3(*backend, scene, renderer, png_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rb_render_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}

#pragma once
// Offscreen rendering of the scene from its camera: the kidney, the tumour, the current fat mesh
// of any backend and (optionally) the tool, drawn headless through OSMesa (Mesa's llvmpipe, GL
// 4.5 core; no display, no GPU). The image is what the exposure metric classifies and what the
// paper's Fig. 3 frames show. See docs/exposure.md.
//
//   rb::Renderer renderer(scene);                       // one per process; reuse it
//   cv::Mat bgr = renderer.Render(rb::FatSurfaceOf(*backend));
//
// A Renderer owns one OSMesa context (~30 ms to create and to JIT the shaders), so create it
// once and keep it; every Render() makes that context current, so several Renderers may coexist
// in one thread. A Renderer is not thread-safe: use it from one thread at a time.
#include <string>
#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "retractbench/backends/scene.h"
#include "retractbench/backends/tissue.h"

namespace rb {

// The fat as a triangle mesh over node positions (a backend's mid-surface). Views, not copies:
// the spans must outlive the call they are passed to. Empty spans mean "no fat".
struct FatSurface {
  std::span<const Eigen::Vector3d> nodes;            // m
  std::span<const std::array<int, 3>> triangles;     // node indices
};

// The current fat mesh of a backend (positions() and its lattice's triangles).
inline FatSurface FatSurfaceOf(const TissueBackend& backend) {
  return {backend.positions(), backend.lattice().triangles};
}

// Pinhole model of a scene camera, the same one the renderer uses, so that geometry (ROI
// centre, ray casting) and pixels agree. Pixel coordinates are (u, v) = (column, row) in the
// upright image, continuous, with pixel (r, c) covering [c, c+1) x [r, r+1).
class CameraModel {
 public:
  explicit CameraModel(const Camera& camera);

  // Pixel coordinates of a world point (m); only meaningful if Depth(p) > 0.
  Eigen::Vector2d Project(const Eigen::Vector3d& p) const;
  // Distance of p in front of the camera along the view axis, m.
  double Depth(const Eigen::Vector3d& p) const;
  // OpenGL clip-from-world matrix for depth range [near, far] (m).
  Eigen::Matrix4f ClipFromWorld(double near, double far) const;

  const Camera& camera() const { return camera_; }
  const Eigen::Vector3d& position() const { return camera_.position; }
  const Eigen::Vector3d& forward() const { return forward_; }
  double focal_px() const { return focal_px_; }  // vertical focal length, px

 private:
  Camera camera_;
  Eigen::Vector3d forward_, right_, up_;  // orthonormal camera axes
  double focal_px_;
};

struct RenderOptions {
  // Colours, linear RGB in [0, 1]. The tumour's must fall inside the scene's HSV bounds (a test
  // checks it); the others must stay out of them.
  Eigen::Vector3f kidney_rgb{0.62f, 0.26f, 0.22f};     // red-brown: H ~ 3
  Eigen::Vector3f tumour_rgb{0.20f, 0.85f, 0.25f};     // saturated green: H ~ 63
  Eigen::Vector3f fat_rgb{0.93f, 0.80f, 0.48f};        // pale yellow: H ~ 21
  Eigen::Vector3f tool_rgb{0.65f, 0.65f, 0.68f};       // grey: S ~ 10
  Eigen::Vector3f background_rgb{0.12f, 0.12f, 0.14f};
  // Share of a colour present without light (headlight Lambert shading on top). Shading only
  // scales RGB, which keeps hue and saturation; the tumour keeps a high floor so its value stays
  // well inside the HSV bounds and its edge pixels stay classifiable.
  float ambient = 0.35f;
  float tumour_ambient = 0.75f;
  // The fat is drawn as a closed shell of this thickness around the backend's mid-surface (m).
  // < 0: the scene's fat thickness; 0: the bare mid-surface. Seen edge-on, a bare sheet has no
  // area; a 3 mm slab still hides what is behind it.
  double fat_thickness = -1;
  // Tessellation (longitude x latitude). Triangle setup dominates llvmpipe's cost, but kidney and
  // tumour are drawn once per Renderer (then copied), so only other viewpoints pay for it.
  int kidney_slices = 96, kidney_stacks = 48;
  int tumour_slices = 64, tumour_stacks = 32;   // also the tool's
  double tool_radius = 2e-3;  // m, the tip sphere; the shaft above it is drawn too

  bool IsValid(std::string* why) const;  // render_options.cpp
};

// Extra content of one frame.
struct RenderExtras {
  std::optional<Eigen::Vector3d> tool_tip = std::nullopt;  // m; draws the end-effector when set
  std::optional<Camera> camera = std::nullopt;  // another viewpoint (an overview for Fig. 3)
};

class Renderer {
 public:
  // Creates the OSMesa context and uploads the static meshes. Throws rb::Error if OSMesa cannot
  // create a GL 3.3+ core context.
  explicit Renderer(const Scene& scene, const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  // Movable (the context moves with it); a moved-from Renderer may only be destroyed or
  // assigned to.
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  // The scene from its camera (or extras.camera): CV_8UC3, BGR, row 0 at the top.
  cv::Mat Render(const FatSurface& fat, const RenderExtras& extras = {});
  // Render({}) of the scene camera, computed once: kidney, tumour and camera are rigid and
  // fixed, so the fat-free view never changes (the exposure metric's denominator).
  const cv::Mat& RenderWithoutFat();

  const Scene& scene() const;
  const RenderOptions& options() const;
  const CameraModel& camera() const;  // the scene camera's model
  double fat_thickness() const;       // m, resolved from options and scene

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A viewpoint beside the scene (from -y, above, slightly toward +x) that shows the kidney, the
// fat, the tool and the target together: the simulator frames of the paper's Fig. 3. Pass it as
// RenderExtras::camera.
Camera OverviewCamera(const Scene& scene, int width = 512, int height = 384);

// The fat as drawn (and as ray-cast by the geometric cross-check): a closed shell of
// `thickness` (m) around the mid-surface, or the mid-surface itself when thickness is 0.
// Flat list of triangles, 3 vertices each, with per-vertex normals for shading.
struct FatMesh {
  std::vector<Eigen::Vector3f> vertices;  // m, 3 per triangle
  std::vector<Eigen::Vector3f> normals;
};
FatMesh BuildFatMesh(const FatSurface& fat, double thickness);

}  // namespace rb

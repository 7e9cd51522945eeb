#include "retractbench/task/frames.h"

#include "retractbench/render/exposure.h"
#include "retractbench/render/images.h"

namespace rb {

EpisodeResult WriteEpisodeFrames(RetractionTask& task, TaskPolicy& policy,
                                 const Eigen::Vector3d& start, std::uint64_t seed,
                                 Renderer& renderer, const std::filesystem::path& out) {
  const Camera overview = OverviewCamera(task.scene());
  auto frame = [&](const RetractionTask& t) {
    const FatSurface fat = FatSurfaceOf(t.tissue());
    return WithInset(renderer.Render(fat, {.tool_tip = t.tip(), .camera = overview}),
                     renderer.Render(fat, {.tool_tip = t.tip()}));
  };
  // Approach: the start; grasp: the step the gripper closed; retract: halfway from the grasp to
  // the end (frames are kept for every grasped step until the end is known).
  task.Reset(start);
  std::vector<cv::Mat> frames = {frame(task)};
  std::vector<std::string> labels = {"approach"};
  std::vector<cv::Mat> grasped;
  const EpisodeResult r = RunEpisode(task, policy, start, seed, [&](const RetractionTask& t) {
    if (t.grasp_point() && (grasped.empty() || t.grasped())) grasped.push_back(frame(t));
  });
  if (!grasped.empty()) {
    frames.push_back(grasped.front());
    frames.push_back(grasped[grasped.size() / 2]);
    labels.insert(labels.end(), {"grasp", "retract"});
  }
  ExposureImages images;
  const ExposureMeasurement m = MeasureExposure(renderer, FatSurfaceOf(task.tissue()), &images);
  frames.push_back(AnnotateExposure(images, m));
  labels.push_back("exposure");
  for (size_t i = 0; i < frames.size(); ++i) {
    WritePng(out / (std::to_string(i + 1) + "-" + labels[i] + ".png"), frames[i]);
  }
  WritePng(out / "montage.png", Montage(frames, labels));
  return r;
}

}  // namespace rb

#pragma once
// The paper's Fig. 3 for one episode: approach, grasp, retract and exposure frames (the overview
// camera with the scene camera's view inset; the last the annotated camera image) and a montage.
#include <filesystem>

#include "retractbench/render/renderer.h"
#include "retractbench/task/episode.h"

namespace rb {

// Runs the episode and writes 1-approach.png ... N-exposure.png and montage.png into `out_dir`.
// Returns the episode's result.
EpisodeResult WriteEpisodeFrames(RetractionTask& task, TaskPolicy& policy,
                                 const Eigen::Vector3d& start, std::uint64_t seed,
                                 Renderer& renderer, const std::filesystem::path& out_dir);

}  // namespace rb

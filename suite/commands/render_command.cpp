#include <filesystem>
#include <iostream>

#include "commands/commands.h"
#include "retractbench/task/episode.h"
#include "retractbench/task/exposure.h"
#include "retractbench/task/frames.h"

namespace rb {

// The paper's Fig. 3: approach, grasp, retract and exposure frames of one episode, each the
// overview with the scene camera's view inset, plus the annotated exposure image and a montage.
void AddRenderCommand(CLI::App& app) {
  struct Options {
    std::string backend = "xpbd", policy = "expert", start = "20,0,50", scene, params,
                out = "frames";
    std::uint64_t seed = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("render", "Write the frames of an episode (paper Fig. 3)");
  cmd->add_option("--backend", opt->backend, "Tissue backend")->capture_default_str();
  cmd->add_option("--policy", opt->policy, "expert | attachment | random | a trained run folder")->capture_default_str();
  cmd->add_option("--start", opt->start, "Start tip position x,y,z in mm")->capture_default_str();
  cmd->add_option("--scene", opt->scene, "Scene YAML");
  cmd->add_option("--parameters", opt->params, "Backend parameter YAML");
  cmd->add_option("--seed", opt->seed, "Seed of the random policy")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output folder")->capture_default_str()->check(WritableDirectory());
  cmd->callback([opt] {
    const Scene scene = SceneForPolicy(SceneFromOption(opt->scene), opt->policy);
    const Eigen::Vector3d start = ParseMillimetres(opt->start, "--start");
    auto policy = MakePolicyFromOption(opt->policy, false);
    RetractionTask task(scene, MakeBackend(opt->backend, scene,
                                           ParametersFromOption(opt->backend, opt->params)));
    Renderer renderer(scene);
    task.set_exposure_function(RasterExposure(renderer));
    const EpisodeResult r = WriteEpisodeFrames(task, *policy, start, opt->seed, renderer, opt->out);
    std::cerr << "wrote frames and montage.png to " << opt->out << " (success "
              << (r.success ? "yes" : "no") << ", TE " << r.exposure << ")\n";
  });
}

}  // namespace rb

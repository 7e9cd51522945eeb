#include <cstdio>
#include <iostream>
#include <sstream>

#include "commands/commands.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/csv.h"
#include "retractbench/common/error.h"
#include "retractbench/render/images.h"
#include "retractbench/suite/manifest.h"
#include "retractbench/task/episode.h"
#include "retractbench/task/exposure.h"
#include "retractbench/task/retraction_environment.h"

namespace rb {

Eigen::Vector3d ParseMillimetres(const std::string& text, const std::string& option) {
  const std::string expected = option + ": expected x,y,z in mm (three numbers), got \"" + text + "\"";
  std::vector<double> v;
  try {
    for (const std::string& part : SplitCsvRecord(text, option)) v.push_back(ParseCsvNumber(part, option));
  } catch (const Error&) {
    throw Error(expected);
  }
  if (v.size() != 3) throw Error(expected);
  return Eigen::Vector3d(v[0], v[1], v[2]) * 1e-3;
}

Scene SceneFromOption(const std::string& path) {
  return LoadScene(path.empty() ? DefaultScenePath() : std::filesystem::path(path));
}

Scene SceneForPolicy(Scene scene, const std::string& policy) {
  const std::filesystem::path manifest = std::filesystem::path(policy) / "manifest.json";
  if (!std::filesystem::is_directory(policy) || !std::filesystem::is_regular_file(manifest)) return scene;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadFile(manifest));
  } catch (const nlohmann::json::exception& e) {
    throw Error(manifest.string() + ": malformed JSON: " + e.what());
  }
  ApplyManifestTaskOptions(j, manifest.string(), &scene);
  return scene;
}

Parameters ParametersFromOption(const std::string& backend, const std::string& path) {
  return LoadBackendParameters(
      backend, path.empty() ? DefaultParametersPath(backend) : std::filesystem::path(path));
}

std::unique_ptr<TaskPolicy> MakePolicyFromOption(const std::string& policy, bool greedy) {
  if (std::filesystem::is_directory(policy)) {
    return std::make_unique<NetworkPolicy>(Policy::Load(policy), greedy);
  }
  return MakeScriptedPolicy(policy);
}

void AddEpisodeCommand(CLI::App& app) {
  struct Options {
    std::string backend = "xpbd", policy = "expert", start = "20,0,50", scene, params, render, trace;
    bool json = false, greedy = false;
    std::uint64_t seed = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("episode", "Run one episode of a policy and summarise it");
  cmd->add_option("--backend", opt->backend, "Tissue backend")->capture_default_str();
  cmd->add_option("--policy", opt->policy, "expert | attachment | random | a trained run folder")
      ->capture_default_str();
  cmd->add_flag("--greedy", opt->greedy, "A trained policy takes its most probable action");
  cmd->add_option("--start", opt->start, "Start tip position x,y,z in mm")->capture_default_str();
  cmd->add_option("--scene", opt->scene, "Scene YAML (default data/scenes/phantom-v1.yaml)");
  cmd->add_option("--parameters", opt->params, "Backend parameter YAML (default data/calibration/B.yaml)");
  cmd->add_option("--seed", opt->seed,
                  "Seed of a stochastic policy (random, or a trained one without --greedy)")
      ->capture_default_str();
  cmd->add_option("--render", opt->render,
                  "Write the camera image at the end (ROI and tumour mask outlined) to FILE.png")
      ->check(WritableFile());
  cmd->add_option("--trace", opt->trace,
                  "Write one CSV row per step (tip in mm, gripper, reward, distances, strain) to FILE.csv")
      ->check(WritableFile());
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
    const Scene scene = SceneForPolicy(SceneFromOption(opt->scene), opt->policy);
    const Eigen::Vector3d start = ParseMillimetres(opt->start, "--start");
    auto policy = MakePolicyFromOption(opt->policy, opt->greedy);
    const Parameters params = ParametersFromOption(opt->backend, opt->params);
    RetractionTask task(scene, MakeBackend(opt->backend, scene, params));
    Renderer renderer(scene);
    task.set_exposure_function(RasterExposure(renderer));
    EpisodeTrace trace;
    const EpisodeResult r = RunEpisode(task, *policy, start, opt->seed,
                                       opt->trace.empty() ? nullptr : trace.Recorder());
    if (!opt->trace.empty()) {
      WriteFileAtomic(opt->trace, trace.Csv());
      std::cerr << "wrote " << opt->trace << "\n";
    }
    const nlohmann::json j = ToJson(r);
    if (!opt->render.empty()) {
      // The image of the final state: at success, the state in which TE was measured.
      ExposureImages images;
      const ExposureMeasurement m = MeasureExposure(renderer, FatSurfaceOf(task.tissue()), &images);
      WritePng(opt->render, AnnotateExposure(images, m));
      std::cerr << "wrote " << opt->render << "\n";
    }
    if (opt->json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << j.dump(2) << "\n";
    }
  });
}

}  // namespace rb

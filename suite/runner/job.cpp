#include "retractbench/runner/job.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>

#include "retractbench/algorithms/policy.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/demos/demo_file.h"
#include "retractbench/suite/manifest.h"
#include "retractbench/suite/train_run.h"
#include "retractbench/task/evaluation.h"
#include "retractbench/task/exposure.h"
#include "retractbench/task/frames.h"
#include "retractbench/task/policy_field.h"
#include "retractbench/task/retraction_environment.h"
#include "retractbench/runner/evaluation_seeds.h"
#include "retractbench/common/validate.h"

namespace rb {

std::filesystem::path JobDir(const std::filesystem::path& runs_dir, const SuiteJob& job) {
  return runs_dir / job.name();
}

bool JobDone(const std::filesystem::path& runs_dir, const SuiteJob& job) {
  return std::filesystem::exists(JobDir(runs_dir, job) / "done.json");
}

JobTraining MakeJobTraining(const SuiteConfig& suite, const SuiteJob& job) {
  CheckValid(suite, suite.source.string());
  const SuiteAlgorithm& algo = suite.Algorithm(job.algo);
  JobTraining t;
  t.scene = suite.LoadSuiteScene(algo);
  t.options = algo.options;
  t.options.seed = job.seed;
  t.env = MakeRetractionEnvironment(t.scene, job.backend);
  const NetworkIo io = algo.task.network_io();
  t.env->set_network_io(io);
  if (UsesDemonstrations(t.options)) t.demos = LoadDemonstrations(algo.demos_path, t.scene, io);
  if (algo.task.grasped_start_share) {
    t.env->set_grasped_starts(*algo.task.grasped_start_share, GraspedStartsOf(ReadDemoSet(algo.demos_path, t.scene)));
  }
  return t;
}

namespace {

using EvaluateFn = std::function<void(const Scene&, const std::string&, EvaluationGrid,
                                      const std::filesystem::path&, const std::filesystem::path&,
                                      const nlohmann::json&)>;

std::string StepName(std::int64_t step) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%012lld", static_cast<long long>(step));
  return buf;
}

// evaluation: {select: best-validation} (docs/suite.md "Checkpoint selection"): the first
// checkpoint of each checkpoint_every interval and the final one on the validation starts (the final one's is validation-<backend>.json; the others'
// in selection/, same sampling seeds), the best by validation ATE (ties: the later) recorded in
// selection-<backend>.json, then evaluated on the grid on every evaluation backend as
// selected-evaluation-<backend>.json. Each file is skipped if it exists, so a killed job resumes.
void SelectCheckpoint(const SuiteConfig& suite, const SuiteJob& job, const Scene& scene,
                      const std::filesystem::path& dir, const std::vector<std::string>& on,
                      const EvaluateFn& evaluate) {
  namespace fs = std::filesystem;
  const fs::path final_checkpoint = LatestCheckpoint(dir);
  std::vector<fs::path> all;
  for (const auto& e : fs::directory_iterator(dir / "checkpoints")) {
    const std::string name = e.path().filename().string();
    if (name.rfind("step-", 0) == 0 && e.path().extension() == ".ckpt") all.push_back(e.path());
  }
  std::sort(all.begin(), all.end());
  // The candidates: the first checkpoint of each checkpoint_every-step interval (those the
  // training keeps for good) and the final one, however many others keep_checkpoints left.
  std::vector<fs::path> checkpoints;
  std::int64_t last_bucket = -1;
  for (const fs::path& c : all) {
    const std::int64_t bucket = std::stoll(c.stem().string().substr(5)) / suite.evaluation.checkpoint_every;
    if (bucket != last_bucket || c == final_checkpoint) checkpoints.push_back(c);
    last_bucket = bucket;
  }
  Scene validation = scene;
  validation.evaluation_grid = *scene.validation_grid;
  nlohmann::json candidates = nlohmann::json::array();
  fs::path best;
  std::int64_t best_step = -1;
  double best_ate = -1;
  for (const fs::path& checkpoint : checkpoints) {
    const std::int64_t step = std::stoll(checkpoint.stem().string().substr(5));
    const bool is_final = checkpoint == final_checkpoint;
    const fs::path file = is_final ? dir / ("validation-" + job.backend + ".json")
                                   : dir / "selection" / ("validation-" + job.backend + "-step-" + StepName(step) + ".json");
    evaluate(validation, job.backend, EvaluationGrid::kValidation, file, checkpoint,
             nlohmann::json{{"checkpoint_step", step}});
    const nlohmann::json v = nlohmann::json::parse(ReadFile(file));
    const double ate = v.at("ate").get<double>();
    candidates.push_back({{"step", step},
                          {"checkpoint", checkpoint.filename().string()},
                          {"validation_file", fs::relative(file, dir).generic_string()},
                          {"validation_ate", ate},
                          {"validation_success_rate", v.at("success_rate").get<double>()}});
    if (ate >= best_ate) {  // sorted by step: a tie goes to the later checkpoint
      best_ate = ate;
      best_step = step;
      best = checkpoint;
    }
  }
  if (best.empty()) throw Error(dir.string() + ": no checkpoint to select from");
  const std::int64_t final_step = std::stoll(final_checkpoint.stem().string().substr(5));
  const nlohmann::json selection = {{"rule", "best-validation"},
                                    {"train_backend", job.backend},
                                    {"checkpoint_every", suite.evaluation.checkpoint_every},
                                    {"candidates", candidates},
                                    {"selected_step", best_step},
                                    {"selected_checkpoint", best.filename().string()},
                                    {"selected_validation_ate", best_ate},
                                    {"final_step", final_step}};
  WriteFileAtomic(dir / ("selection-" + job.backend + ".json"), selection.dump(2) + "\n");
  for (const std::string& backend : on) {
    const fs::path file = dir / ("selected-evaluation-" + backend + ".json");
    if (best == final_checkpoint && !fs::exists(file)) {
      // The final policy, already evaluated with the same seeds: the same file, marked.
      nlohmann::json j = nlohmann::json::parse(ReadFile(dir / ("evaluation-" + backend + ".json")));
      j["checkpoint_step"] = best_step;
      WriteFileAtomic(file, j.dump(2) + "\n");
    }
    evaluate(scene, backend, EvaluationGrid::kTest, file, best, nlohmann::json{{"checkpoint_step", best_step}});
  }
}

}  // namespace

JobOutcome RunJob(const SuiteConfig& suite, const SuiteJob& job,
                  const std::filesystem::path& runs_dir) {
  CheckValid(suite, suite.source.string());
  JobOutcome out;
  if (JobDone(runs_dir, job)) {
    out.skipped = true;
    return out;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path dir = JobDir(runs_dir, job);
  const SuiteAlgorithm& algo = suite.Algorithm(job.algo);
  JobTraining training = MakeJobTraining(suite, job);
  const Scene& scene = training.scene;
  const TrainOptions& options = training.options;
  RetractionEnvironment* env = training.env.get();
  const NetworkIo io = env->network_io();
  std::optional<Demonstrations>& demos = training.demos;
  TrainRunOptions run;
  run.run_dir = dir;
  run.keep_existing_manifest = true;  // the manifest keeps its first start time across resumes
  run.end_time_key = "train_end_time";  // end_time and finished follow the evaluations
  run.record_finished = false;
  run.manifest = [&] {
    nlohmann::json manifest = MakeManifest({"suite", "retraction", algo.algorithm, job.backend,
                                            job.seed, static_cast<long long>(options.max_steps)});
    manifest["suite"] = suite.name;
    manifest["suite_file"] = suite.source.string();
    manifest["hyperparameters_file"] = algo.hyperparameters.string();
    manifest["demos"] = options.gail.enabled || algo.task.grasped_start_share ? algo.demos_path.string() : "";
    // Only a variant's manifest has these keys, so a baseline's is as it always was.
    if (algo.is_variant()) {
      manifest["variant"] = algo.name;
      manifest["variant_changes"] = algo.changes;
    }
    if (!algo.task.empty()) {
      manifest["task_options"] = TaskOptionsJson(scene, io);
      // Training only: evaluation starts where the suite says.
      if (algo.task.grasped_start_share) manifest["task_options"]["grasped_start_share"] = *algo.task.grasped_start_share;
    }
    // The episode cap (the suite's episode_steps or the scene's), so a report of copied run
    // folders normalises returns and tells successes from truncations without being told.
    manifest["max_episode_steps"] = scene.task.max_steps;
    return manifest;
  };
  TrainedRun trained = TrainRun(options, *env, demos ? &*demos : nullptr, run);
  out.final_mean_return = trained.result.final_mean_return;
  nlohmann::json& manifest = trained.manifest;
  const auto manifest_path = dir / "manifest.json";

  // Evaluation: one file per backend, so a killed job redoes only what is missing. It counts
  // successes within the protocol's radius: a variant's success_mm shapes training only, so its
  // ATE compares with its baseline's (docs/suite.md).
  Scene eval_scene = scene;
  eval_scene.task.success_distance = suite.LoadSuiteScene().task.success_distance;
  Renderer renderer(eval_scene);
  // `grid_scene`'s evaluation_grid holds the starts; sampling seeds: EvaluationSeed(.., `grid`, r).
  // `policy_path`: the run folder (its latest checkpoint, the final policy) or one checkpoint.
  auto evaluate = [&](const Scene& grid_scene, const std::string& backend, EvaluationGrid grid,
                      const std::filesystem::path& file, const std::filesystem::path& policy_path,
                      const nlohmann::json& extra) {
    if (std::filesystem::exists(file)) return;
    NetworkPolicy policy(Policy::Load(policy_path), suite.evaluation.greedy);
    RetractionTask task(grid_scene, MakeBackend(backend, grid_scene));
    task.set_exposure_function(RasterExposure(renderer));
    nlohmann::json reps = nlohmann::json::array();
    GridEvaluation first;
    for (int r = 0; r < suite.evaluation.repetitions; ++r) {
      const GridEvaluation e = EvaluateGrid(task, policy, EvaluationSeed(job.seed, grid, r));
      if (r == 0) first = e;
      if (r > 0) reps.push_back(ToJson(e));
    }
    nlohmann::json j = ToJson(first);
    j["train_backend"] = job.backend;
    j["algo"] = algo.algorithm;
    j["seed"] = job.seed;
    j["written_by"] = "suite";  // `eval` refuses to replace it without --force
    if (algo.is_variant()) j["variant"] = algo.name;
    if (!reps.empty()) j["repetitions"] = reps;
    for (const auto& [key, value] : extra.items()) j[key] = value;
    std::filesystem::create_directories(file.parent_path());
    WriteFileAtomic(file, j.dump(2) + "\n");
  };
  const nlohmann::json none = nlohmann::json::object();
  // Validation first, on the training backend only: variants are chosen on it
  // (docs/experiments.md).
  if (suite.evaluation.validation) {
    Scene validation = eval_scene;
    validation.evaluation_grid = *eval_scene.validation_grid;
    evaluate(validation, job.backend, EvaluationGrid::kValidation,
             dir / ("validation-" + job.backend + ".json"), dir, none);
  }
  const std::vector<std::string> on =
      suite.evaluation.On(job.backend, suite.backends);
  for (const std::string& backend : on) {
    evaluate(eval_scene, backend, EvaluationGrid::kTest, dir / ("evaluation-" + backend + ".json"), dir, none);
  }
  if (suite.evaluation.select == CheckpointSelect::kBestValidation) {
    SelectCheckpoint(suite, job, eval_scene, dir, on, evaluate);
  }
  // The paper's Fig. 3 for this policy, from the start the paper's figure suggests.
  if (!std::filesystem::exists(dir / "frames" / "montage.png")) {
    NetworkPolicy policy(Policy::Load(dir), suite.evaluation.greedy);
    RetractionTask task(eval_scene, MakeBackend(job.backend, eval_scene));
    task.set_exposure_function(RasterExposure(renderer));
    WriteEpisodeFrames(task, policy, {20e-3, 0, 50e-3}, EvaluationSeed(job.seed, EvaluationGrid::kFrames), renderer,
                       dir / "frames");
  }
  // Where the policy moves the tip, gripper open and closed (docs/formats.md, `policy-field`):
  // the report draws it and counts how much of the slice heads for the reward's goal.
  if (!std::filesystem::exists(dir / "policy_field.csv")) {
    WriteFileAtomic(dir / "policy_field.csv", PolicyFieldCsv(ComputePolicyField(Policy::Load(dir), eval_scene)));
  }
  manifest["end_time"] = UtcNow();
  manifest["finished"] = true;
  WriteFileAtomic(manifest_path, manifest.dump(2) + "\n");
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteFileAtomic(dir / "done.json",
                  nlohmann::json{{"job", job.name()}, {"final_mean_return", out.final_mean_return}}
                          .dump(2) + "\n");
  return out;
}

}  // namespace rb

#include "env_core.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "retractbench/backends/backend_names.h"
#include "retractbench/common/error.h"
#include "retractbench/render/exposure.h"

namespace rb::py {

bool EnvOptions::IsValid(std::string* why) const {
  if (!IsBackendName(backend)) {
    *why = "backend: unknown backend \"" + backend + "\" (expected one of " + BackendNamesText() + ")";
    return false;
  }
  if (max_episode_steps < 0 || max_episode_steps > 1000000) {
    *why = "max_episode_steps: expected 0 (the scene's) or 1..1000000, got " + std::to_string(max_episode_steps);
    return false;
  }
  return true;
}

EnvCore::EnvCore(const EnvOptions& options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error(why);
  scene_ = LoadScene(options_.scene.empty() ? DefaultScenePath() : std::filesystem::path(options_.scene));
  if (options_.max_episode_steps > 0) scene_.task.max_steps = options_.max_episode_steps;
  const Parameters params = LoadBackendParameters(
      options_.backend, options_.parameters.empty() ? DefaultParametersPath(options_.backend)
                                                    : std::filesystem::path(options_.parameters));
  env_ = MakeRetractionEnvironment(scene_, options_.backend, params);
  if (options_.measure_exposure) {
    task().set_exposure_function([this](const Scene&, const TissueBackend& tissue) {
      return MeasureExposure(renderer(), FatSurfaceOf(tissue)).te;
    });
  }
}

Renderer& EnvCore::renderer() {
  if (!renderer_) renderer_ = std::make_unique<Renderer>(scene_);
  return *renderer_;
}

StepOutcome EnvCore::Outcome(const TaskState& s) const {
  const RetractionTask& t = env_->task();
  StepOutcome o;
  o.observation = s;
  o.grasped = t.grasped();
  o.tear = t.tear();
  o.success = t.success();
  if (std::isfinite(t.exposure())) o.exposure = t.exposure();  // the task's NaN: not measured
  o.max_strain = t.max_strain();
  o.steps = t.steps();
  for (int i = 0; i < 3; ++i) o.tip_mm[i] = t.tip()[i] * 1e3;
  return o;
}

StepOutcome EnvCore::Reset(std::optional<std::uint64_t> seed, const std::optional<Eigen::Vector3d>& start) {
  if (seed) rng_ = Rng(*seed);
  TaskState s;
  if (start) {
    s = task().Reset(*start);
  } else {
    const std::vector<double> obs = env_->Reset(rng_);
    std::copy(obs.begin(), obs.end(), s.begin());
  }
  start_ = task().tip();
  actions_.clear();
  has_reset_ = true;
  needs_reset_ = false;
  return Outcome(s);
}

StepOutcome EnvCore::Step(const std::array<int, 3>& branches) {
  if (!has_reset_) throw std::logic_error("step() before reset(): call reset() first");
  if (needs_reset_) {
    throw std::logic_error("step() after the episode ended (terminated or truncated): call reset()");
  }
  TaskAction beta;
  for (int i = 0; i < 3; ++i) {
    if (branches[i] < 0 || branches[i] > 2) {
      throw Error("action: branch " + std::to_string(i) + ": expected 0, 1 or 2 (no motion, -1, +1), got " +
                  std::to_string(branches[i]));
    }
    beta[i] = BetaOfBranchIndex(branches[i]);
  }
  const TaskStep t = task().Step(beta);
  for (int b : branches) actions_ += static_cast<char>('0' + b);
  StepOutcome o = Outcome(t.state);
  o.reward = t.reward;
  o.terminated = t.terminal;
  o.truncated = t.truncated;
  o.grasped_now = t.grasped_now;
  o.slipped = t.slipped;
  needs_reset_ = t.terminal || t.truncated;
  return o;
}

cv::Mat EnvCore::RenderRgb() {
  const RetractionTask& t = env_->task();
  const cv::Mat bgr = renderer().Render(FatSurfaceOf(t.tissue()), {.tool_tip = t.tip()});
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

std::array<int, 3> EnvCore::ExpertAction() {
  const TaskAction a = expert_.Act(task());
  return {BranchIndexOfBeta(a[0]), BranchIndexOfBeta(a[1]), BranchIndexOfBeta(a[2])};
}

namespace {

nlohmann::json OptionsJson(const EnvOptions& o) {
  return {{"backend", o.backend},
          {"scene", o.scene},
          {"parameters", o.parameters},
          {"max_episode_steps", o.max_episode_steps},
          {"measure_exposure", o.measure_exposure}};
}

}  // namespace

std::string EnvCore::GetState() const {
  nlohmann::json j = {{"format", "retractbench-env-state/1"},
                      {"options", OptionsJson(options_)},
                      {"rng", rng_.State()},
                      {"has_reset", has_reset_},
                      {"start", {start_.x(), start_.y(), start_.z()}},
                      {"actions", actions_}};
  return j.dump();
}

void EnvCore::SetState(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  auto bad = [](const std::string& what) { return Error("set_state: " + what); };
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != "retractbench-env-state/1") {
    throw bad("expected a state from get_state() (format retractbench-env-state/1)");
  }
  if (!j.contains("options") || j["options"] != OptionsJson(options_)) {
    throw bad("the state is of an environment with other options " +
              (j.contains("options") ? j["options"].dump() : std::string("(none)")) + ", this one has " +
              OptionsJson(options_).dump());
  }
  try {
    const std::string actions = j.at("actions").get<std::string>();
    if (actions.size() % 3 != 0 || actions.find_first_not_of("012") != std::string::npos) {
      throw bad("key 'actions': expected digits 0-2, three per step");
    }
    const auto start = j.at("start").get<std::vector<double>>();
    if (start.size() != 3) throw bad("key 'start': expected [x, y, z]");
    const bool has_reset = j.at("has_reset").get<bool>();
    Rng rng;
    rng.SetState(j.at("rng").get<std::string>());
    if (has_reset) {
      Reset(std::nullopt, Eigen::Vector3d(start[0], start[1], start[2]));
      for (size_t i = 0; i < actions.size(); i += 3) {
        if (needs_reset_) throw bad("key 'actions': more steps than the episode had");
        Step({actions[i] - '0', actions[i + 1] - '0', actions[i + 2] - '0'});
      }
    } else {
      has_reset_ = false;
      needs_reset_ = true;
      actions_.clear();
    }
    rng_ = rng;
  } catch (const nlohmann::json::exception& e) {
    throw bad(std::string("malformed state: ") + e.what());
  }
}

std::array<std::array<double, 12>, 2> EnvCore::ObservationBounds(const Scene& scene) {
  const double scale = scene.task.observation_scale;
  const Eigen::Vector3d lo = scene.workspace.min * scale, hi = scene.workspace.max * scale;
  std::array<std::array<double, 12>, 2> b{};
  const TaskState fixed = TaskStateAt(scene, scene.workspace.min, false);
  for (int i = 0; i < 3; ++i) {
    b[0][i] = lo[i];
    b[1][i] = hi[i];
    for (int k : {3, 6}) {  // q and p_T: the observation's own doubles, so the box holds them
      b[0][k + i] = std::min(lo[i], fixed[k + i]);
      b[1][k + i] = std::max(hi[i], fixed[k + i]);
    }
  }
  // |p_t - q| and |p_t - p_T| with p_t in the workspace: at most the distance to its farthest
  // corner, computed as TaskStateAt computes the distances (rounding is monotone, so the bound
  // holds for the computed values too).
  const auto farthest = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3d corner;
    for (int i = 0; i < 3; ++i) {
      corner[i] = p[i] - scene.workspace.min[i] > scene.workspace.max[i] - p[i] ? scene.workspace.min[i]
                                                                                 : scene.workspace.max[i];
    }
    return (corner - p).norm() * scale;
  };
  b[0][9] = b[0][10] = 0;
  b[1][9] = farthest(scene.tumour.centre);
  b[1][10] = farthest(scene.target);
  b[0][11] = 0;
  b[1][11] = 1;
  return b;
}

}  // namespace rb::py

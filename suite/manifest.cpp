#include "retractbench/suite/manifest.h"

#include <unistd.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "retractbench/common/error.h"
#include "retractbench_build_info.h"  // generated: RETRACTBENCH_GIT_COMMIT, RETRACTBENCH_GIT_DIRTY

namespace rb {
namespace {

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

std::string BuildGitCommit() { return RETRACTBENCH_GIT_COMMIT; }
bool BuildGitDirty() { return RETRACTBENCH_GIT_DIRTY; }

nlohmann::json LibraryVersions() {
  nlohmann::json j;
  j["compiler"] = std::string("g++ ") + __VERSION__;
  nlohmann::json packages = nlohmann::json::object();
  // Debian's own record of what is installed: exact, and no per-library version macros needed.
  const char* cmd =
      "dpkg-query -W -f='${Package} ${Version}\\n' libeigen3-dev libbullet-dev libsimbody-dev "
      "libceres-dev libopencv-core-dev libosmesa6-dev libyaml-cpp-dev nlohmann-json3-dev "
      "libcli11-dev 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd, "r"), pclose);
  if (pipe) {
    std::array<char, 256> buf{};
    while (fgets(buf.data(), buf.size(), pipe.get())) {
      std::istringstream line(buf.data());
      std::string name, version;
      if (line >> name >> version) packages[name] = version;
    }
  }
  j["packages"] = packages;
  return j;
}

nlohmann::json MachineDescription() {
  nlohmann::json j;
  std::ifstream cpu("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpu, line)) {
    if (line.rfind("model name", 0) == 0) {
      j["cpu"] = Trim(line.substr(line.find(':') + 2));
      break;
    }
  }
  j["cores"] = std::thread::hardware_concurrency();
  std::ifstream mem("/proc/meminfo");
  std::string key;
  long kb = 0;
  if (mem >> key >> kb) j["memory_gib"] = kb / 1048576.0;
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size()) == 0) j["hostname"] = host.data();
  return j;
}

nlohmann::json MakeManifest(const ManifestInputs& in) {
  return {{"command", in.command},
          {"task", in.task},
          {"algo", in.algo},
          {"backend", in.backend},
          {"seed", in.seed},
          {"steps", in.steps},
          {"git_commit", BuildGitCommit()},
          {"git_dirty", BuildGitDirty()},
          {"libraries", LibraryVersions()},
          {"machine", MachineDescription()},
          {"start_time", UtcNow()}};
}

nlohmann::json TaskOptionsJson(const Scene& scene, const NetworkIo& io) {
  nlohmann::json j = {{"observation_scale", scene.task.observation_scale},
                      {"step_mm", scene.task.step * 1e3},
                      {"slip_strain", scene.task.slip_strain}};
  // Only a radius other than the shipped 2 mm is written, so the manifests of the variants
  // before the option existed keep their three keys. Training's only: evaluation counts
  // successes within the protocol's radius, so ApplyManifestTaskOptions leaves it.
  if (scene.task.success_distance != TaskConstants().success_distance) {
    j["training_success_mm"] = scene.task.success_distance * 1e3;
  }
  if (io.split) j["observation_split"] = true;
  if (io.joint) j["action_branches"] = "joint";
  return j;
}

void ApplyManifestTaskOptions(const nlohmann::json& manifest, const std::string& where, Scene* scene) {
  if (!manifest.is_object() || !manifest.contains("task_options")) return;
  const nlohmann::json& t = manifest["task_options"];
  auto number = [&](const char* key, double lo, double hi) {
    if (!t.is_object() || !t.contains(key) || !t[key].is_number() || !(t[key].get<double>() >= lo) ||
        !(t[key].get<double>() <= hi)) {
      throw Error(where + ": key 'task_options." + key + "': expected a number in [" +
                  std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return t[key].get<double>();
  };
  scene->task.observation_scale = number("observation_scale", 1, 1000);
  scene->task.step = number("step_mm", 0.01, 10) * 1e-3;
  scene->task.slip_strain = number("slip_strain", 0.01, 50);
  // Checked, not applied: the evaluation's radius is the protocol's (TaskOptionsJson).
  if (t.contains("training_success_mm")) number("training_success_mm", 0.1, 50);
}

}  // namespace rb

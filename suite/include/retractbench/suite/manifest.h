#pragma once
// The manifest every run folder records: what ran (config, seed), on which code (the git commit
// the binary was built from, and whether the build had uncommitted changes), with which
// libraries (Debian package versions, compiler), on which machine, and when.
#include <nlohmann/json.hpp>
#include <string>

#include "retractbench/backends/scene.h"
#include "retractbench/common/cpu_time.h"  // UtcNow
#include "retractbench/task/network_io.h"

namespace rb {

struct ManifestInputs {
  std::string command;  // e.g. "train"
  std::string task, algo, backend;
  std::uint64_t seed = 0;
  long long steps = 0;
};

// The git commit this binary was built from (recorded at build time by cmake/build_info.cmake),
// or "unknown" when built outside a git checkout; and whether tracked files differed from it.
std::string BuildGitCommit();
bool BuildGitDirty();
// {"compiler": ..., "packages": {"libbullet-dev": "3.24+dfsg-2", ...}}
nlohmann::json LibraryVersions();
// {"cpu": ..., "cores": ..., "memory_gib": ..., "hostname": ...}
nlohmann::json MachineDescription();
// All of the above plus the inputs and an ISO-8601 UTC start time.
nlohmann::json MakeManifest(const ManifestInputs& inputs);

// The task options a suite variant may change, as its manifest's "task_options" records them:
// {"observation_scale": state units per metre, "step_mm": ..., "slip_strain": ...}, and, only
// when they differ from the shipped task, "training_success_mm" (training's success radius;
// evaluations keep the protocol's), "observation_split": true and "action_branches": "joint"
// (the network's layout is also read from its checkpoint's sizes).
nlohmann::json TaskOptionsJson(const Scene& scene, const NetworkIo& io = {});
// Applies a manifest's "task_options", if it has them, so that a policy trained with them runs
// (eval, episode, policy-field) as it was trained; throws rb::Error naming `where` if malformed.
void ApplyManifestTaskOptions(const nlohmann::json& manifest, const std::string& where, Scene* scene);

}  // namespace rb

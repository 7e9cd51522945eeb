#include <functional>

#include "bullet/soft_body_tissue.h"
#include "xpbd/xpbd_tissue.h"
#include "simbody/simbody_tissue.h"
#include "retractbench/backends/backend_names.h"
#include "retractbench/backends/tissue.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

struct BackendEntry {
  const char* name;
  std::vector<ParameterSpec> (*specs)();
  std::unique_ptr<TissueBackend> (*make)(const Scene&, const Parameters&);
};

// The one list of backends. Adding a backend = one line here (docs/backends.md).
const BackendEntry kBackends[] = {
    {"xpbd", &XpbdParameterSpecs, &MakeXpbdTissue},
    {"simbody", &SimbodyParameterSpecs, &MakeSimbodyTissue},
    {"bullet", &BulletParameterSpecs, &MakeBulletTissue},
};

const BackendEntry& Find(const std::string& name) {
  for (const BackendEntry& e : kBackends) {
    if (name == e.name) return e;
  }
  throw Error("unknown backend '" + name + "' (expected one of: " + BackendNamesText() + ")");
}

}  // namespace

std::vector<std::string> BackendNames() {
  std::vector<std::string> names;
  for (const BackendEntry& e : kBackends) names.emplace_back(e.name);
  return names;
}

bool IsBackendName(const std::string& name) {
  for (const BackendEntry& e : kBackends) {
    if (name == e.name) return true;
  }
  return false;
}

std::string BackendNamesText() {
  std::string text;
  for (const BackendEntry& e : kBackends) text += (text.empty() ? "" : ", ") + std::string(e.name);
  return text;
}

std::vector<ParameterSpec> BackendParameterSpecs(const std::string& name) {
  return Find(name).specs();
}

std::filesystem::path DefaultParametersPath(const std::string& name) {
  Find(name);
  return DataDir() / "calibration" / (name + ".yaml");
}

Parameters LoadBackendParameters(const std::string& name, const std::filesystem::path& path) {
  return Parameters::Load(path, Find(name).specs(), name);
}

std::unique_ptr<TissueBackend> MakeBackend(const std::string& name, const Scene& scene,
                                           const Parameters& parameters) {
  auto backend = Find(name).make(scene, parameters);
  backend->Settle();
  return backend;
}

std::unique_ptr<TissueBackend> MakeBackend(const std::string& name, const Scene& scene) {
  return MakeBackend(name, scene, LoadBackendParameters(name, DefaultParametersPath(name)));
}

}  // namespace rb

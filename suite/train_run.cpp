#include "retractbench/suite/train_run.h"

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/cpu_time.h"
#include "retractbench/common/error.h"
#include "retractbench/common/json_file.h"

namespace rb {

bool UsesDemonstrations(const TrainOptions& options) {
  return options.gail.enabled || options.behavioral_cloning.enabled;
}

TrainedRun TrainRun(const TrainOptions& options, Environment& env, const Demonstrations* demos,
                    const TrainRunOptions& run) {
  if (run.run_dir.empty()) throw Error("train run: expected a run folder");
  if (!run.manifest) throw Error("train run: expected a manifest");
  const std::filesystem::path path = run.run_dir / "manifest.json";
  TrainedRun out;
  if (run.keep_existing_manifest && std::filesystem::exists(path)) {
    out.manifest = LoadJsonFile(path);
  } else {
    out.manifest = run.manifest();
    WriteFileAtomic(path, out.manifest.dump(2) + "\n");
  }
  out.result = Train(options, env, demos, run.run_dir);
  if (!out.manifest.contains(run.end_time_key)) {
    out.manifest[run.end_time_key] = UtcNow();
    if (run.record_finished) out.manifest["finished"] = out.result.finished;
    WriteFileAtomic(path, out.manifest.dump(2) + "\n");
  }
  return out;
}

}  // namespace rb

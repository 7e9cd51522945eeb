#include "retractbench/suite/train_run.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "retractbench/algorithms/environment.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/json_file.h"

namespace rb {
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("rb-train-run-test-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TrainOptions Quick() {
  TrainOptions o;
  o.batch_size = 32;
  o.buffer_size = 256;
  o.hidden_units = 16;
  o.max_steps = 600;
  o.checkpoint_interval = 300;
  o.seed = 3;
  return o;
}

TEST(TrainRun, WritesTheManifestBeforeTrainingAndStampsTheEnd) {
  const fs::path dir = Scratch("fresh");
  auto env = MakeValidationEnvironment("cartpole");
  TrainRunOptions run;
  run.run_dir = dir;
  int calls = 0;
  run.manifest = [&] {
    ++calls;
    return nlohmann::json{{"command", "test"}, {"start_time", "first"}};
  };
  const TrainedRun r = TrainRun(Quick(), *env, nullptr, run);
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(r.result.finished);
  EXPECT_EQ(r.result.steps, 600);
  const nlohmann::json m = LoadJsonFile(dir / "manifest.json");
  EXPECT_EQ(m, r.manifest);
  EXPECT_EQ(m["command"], "test");
  EXPECT_TRUE(m.contains("end_time"));
  EXPECT_EQ(m["finished"], true);
  EXPECT_TRUE(fs::exists(dir / "episodes.csv"));
}

TEST(TrainRun, AResumedTrainingReplacesTheManifestUnlessAskedToKeepIt) {
  for (const bool keep : {false, true}) {
    const fs::path dir = Scratch(keep ? "keep" : "replace");
    auto env = MakeValidationEnvironment("cartpole");
    TrainRunOptions run;
    run.run_dir = dir;
    run.keep_existing_manifest = keep;
    run.end_time_key = "train_end_time";
    run.record_finished = false;
    run.manifest = [] { return nlohmann::json{{"start_time", "first"}}; };
    const TrainedRun first = TrainRun(Quick(), *env, nullptr, run);
    EXPECT_TRUE(first.manifest.contains("train_end_time"));
    EXPECT_FALSE(first.manifest.contains("finished"));
    EXPECT_FALSE(first.manifest.contains("end_time"));
    // A marker the second session would overwrite if it stamped a kept manifest again.
    nlohmann::json kept = first.manifest;
    kept["train_end_time"] = "kept";
    WriteFileAtomic(dir / "manifest.json", kept.dump(2) + "\n");

    int calls = 0;
    run.manifest = [&] {
      ++calls;
      return nlohmann::json{{"start_time", "second"}};
    };
    const TrainedRun second = TrainRun(Quick(), *env, nullptr, run);
    EXPECT_TRUE(second.result.resumed);
    const nlohmann::json m = LoadJsonFile(dir / "manifest.json");
    EXPECT_EQ(m, second.manifest);
    EXPECT_EQ(calls, keep ? 0 : 1);
    EXPECT_EQ(m["start_time"], keep ? "first" : "second");
    if (keep) {
      EXPECT_EQ(m["train_end_time"], "kept");
    } else {
      EXPECT_NE(m["train_end_time"], "kept");
    }
  }
}

TEST(TrainRun, UsesDemonstrationsForGailOrCloning) {
  TrainOptions o;
  EXPECT_FALSE(UsesDemonstrations(o));
  o.gail.enabled = true;
  EXPECT_TRUE(UsesDemonstrations(o));
  o.gail.enabled = false;
  o.behavioral_cloning.enabled = true;
  EXPECT_TRUE(UsesDemonstrations(o));
}

}  // namespace
}  // namespace rb

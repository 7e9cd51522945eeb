// The suite's evaluation seeds (one rule), who wrote an evaluation file, the progress line after
// a resume, and the suite and executor options' checks.
#include "retractbench/runner/evaluation_seeds.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <set>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/runner/executor.h"
#include "retractbench/runner/job.h"
#include "retractbench/suite/suite_config.h"

namespace rb {
namespace {

namespace fs = std::filesystem;

TEST(EvaluationSeed, IsTheRuleTheCommittedRunsUsed) {
  // docs/suite.md and docs/experiments.md: 1000003 (s + 1) + 1000 r (+ 500000 for validation);
  // the frames episode one below the block.
  EXPECT_EQ(EvaluationSeed(0, EvaluationGrid::kTest), 1'000'003u);
  EXPECT_EQ(EvaluationSeed(2, EvaluationGrid::kTest, 3), 3'000'009u + 3000u);
  EXPECT_EQ(EvaluationSeed(1, EvaluationGrid::kValidation), 2'000'006u + 500'000u);
  EXPECT_EQ(EvaluationSeed(1, EvaluationGrid::kValidation, 2), 2'000'006u + 502'000u);
  EXPECT_EQ(EvaluationSeed(0, EvaluationGrid::kFrames), 1'000'002u);
  EXPECT_THROW(EvaluationSeed(0, EvaluationGrid::kTest, 100), Error);
  EXPECT_THROW(EvaluationSeed(0, EvaluationGrid::kFrames, 1), Error);
}

TEST(EvaluationSeed, NoTwoEvaluationsOfASuiteShareASeed) {
  // 49 starts, 3 repetitions, seeds 0..9: every episode's seed distinct, and none a training seed.
  std::set<std::uint64_t> seen;
  for (std::uint64_t s = 0; s < 10; ++s) {
    for (EvaluationGrid g : {EvaluationGrid::kTest, EvaluationGrid::kValidation}) {
      for (int r = 0; r < 3; ++r)
        for (int i = 0; i < 49; ++i) EXPECT_TRUE(seen.insert(EvaluationSeed(s, g, r) + i).second);
    }
    EXPECT_TRUE(seen.insert(EvaluationSeed(s, EvaluationGrid::kFrames)).second);
  }
  for (std::uint64_t s = 0; s < 10; ++s) EXPECT_FALSE(seen.count(s));
}

fs::path Folder(const std::string& name, const std::string& command) {
  const fs::path dir = fs::temp_directory_path() / ("rb_evaluation_seeds_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  if (!command.empty()) WriteFileAtomic(dir / "manifest.json", "{\"command\": \"" + command + "\"}\n");
  return dir;
}

TEST(WrittenBySuite, TheKeyDecidesAndFilesWithoutItGoByTheManifest) {
  const fs::path suite = Folder("suite", "suite");
  EXPECT_FALSE(WrittenBySuite(suite / "evaluation-xpbd.json"));  // none yet
  // A committed file of a suite run (no written_by key): the suite's.
  WriteFileAtomic(suite / "evaluation-xpbd.json", "{\"backend\": \"xpbd\"}\n");
  EXPECT_TRUE(WrittenBySuite(suite / "evaluation-xpbd.json"));
  WriteFileAtomic(suite / "evaluation-xpbd.json", "{\"backend\": \"xpbd\", \"written_by\": \"eval\"}\n");
  EXPECT_FALSE(WrittenBySuite(suite / "evaluation-xpbd.json"));
  const fs::path train = Folder("train", "train");
  WriteFileAtomic(train / "evaluation-xpbd.json", "{\"backend\": \"xpbd\"}\n");
  EXPECT_FALSE(WrittenBySuite(train / "evaluation-xpbd.json"));
  WriteFileAtomic(train / "evaluation-xpbd.json", "{\"written_by\": \"suite\"}\n");
  EXPECT_TRUE(WrittenBySuite(train / "evaluation-xpbd.json"));
  const fs::path bare = Folder("bare", "");
  WriteFileAtomic(bare / "evaluation-xpbd.json", "{}\n");
  EXPECT_FALSE(WrittenBySuite(bare / "evaluation-xpbd.json"));
}

SuiteConfig TinySuite() {
  SuiteConfig s = LoadSuite("tests/runner/tiny-suite.yaml");
  return s;
}

TEST(ProgressLine, NoNegativeRateWhileAResumedJobCutsBackToItsCheckpoint) {
  const SuiteConfig suite = TinySuite();
  const SuiteJob job{"xpbd", "ppo", 0};
  JobProgress p;
  p.step = 1200;  // cut back from the 1500 read at launch
  const std::string line = ProgressLine(suite, job, p, 1500, 10.0);
  EXPECT_EQ(line.find("-"), line.find("xpbd-ppo-seed0") + std::string("xpbd").size()) << line;  // only the name's dashes
  EXPECT_EQ(line.find(" -"), std::string::npos) << line;
  EXPECT_NE(line.find(" 0 steps/s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA      ? s"), std::string::npos) << line;  // not "nan"
  p.step = 2500;
  const std::string later = ProgressLine(suite, job, p, 1500, 10.0);
  EXPECT_NE(later.find(" 100 steps/s"), std::string::npos) << later;
  EXPECT_NE(later.find("ETA      5 s"), std::string::npos) << later;  // (3000 - 2500) / 100
}

TEST(SuiteIsValid, ABadSuiteBuiltInCodeIsRefusedByTheJobNamingTheField) {
  struct Bad {
    std::string field;
    std::function<void(SuiteConfig&)> spoil;
  };
  const std::vector<Bad> table = {
      {"name", [](SuiteConfig& s) { s.name = "../x"; }},
      {"steps", [](SuiteConfig& s) { s.steps = 10; }},
      {"episode_steps", [](SuiteConfig& s) { s.episode_steps = -1; }},
      {"backends", [](SuiteConfig& s) { s.backends = {"ode"}; }},
      {"backends", [](SuiteConfig& s) { s.backends = {"xpbd", "xpbd"}; }},
      {"seeds", [](SuiteConfig& s) { s.seeds.clear(); }},
      {"seeds", [](SuiteConfig& s) { s.seeds = {1, 1}; }},
      {"evaluation.repetitions", [](SuiteConfig& s) { s.evaluation.repetitions = 0; }},
      {"evaluation.grid", [](SuiteConfig& s) { s.evaluation.nx = 101; }},
      {"algorithms.ppo.batch_size", [](SuiteConfig& s) { s.algorithms[0].options.batch_size = 0; }},
      {"algorithms.ppo.reward_signals.gail.gamma", [](SuiteConfig& s) { s.algorithms[0].options.gail.gamma = 2; }},
      {"algorithms.ppo.algorithm", [](SuiteConfig& s) { s.algorithms[0].algorithm = "sac"; }},
      {"algorithms.ppo.task.step_mm", [](SuiteConfig& s) { s.algorithms[0].task.step = 1.0; }},
  };
  const fs::path runs = Folder("runs", "");
  std::string why;
  ASSERT_TRUE(TinySuite().IsValid(&why)) << why;
  for (const Bad& bad : table) {
    SuiteConfig s = TinySuite();
    bad.spoil(s);
    try {
      RunJob(s, {"xpbd", s.algorithms[0].name, 0}, runs);
      ADD_FAILURE() << bad.field << ": accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("tiny-suite.yaml: " + bad.field + ": expected"), std::string::npos)
          << bad.field << ": " << e.what();
    }
  }
  EXPECT_TRUE(fs::is_empty(runs));  // refused before any folder was made
}

TEST(ExecutorIsValid, TheLocalExecutorRefusesBadOptions) {
  ExecutorOptions o;
  o.jobs = -1;
  const fs::path runs = Folder("executor", "");
  EXPECT_THROW(
      {
        try {
          RunLocal(TinySuite(), runs, o);
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find("run: jobs: expected"), std::string::npos) << e.what();
          throw;
        }
      },
      Error);
  o = ExecutorOptions();
  o.progress_interval_s = 0;
  EXPECT_THROW(RunLocal(TinySuite(), runs, o), Error);
}

}  // namespace
}  // namespace rb

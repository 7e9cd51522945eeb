#include "retractbench/reports/runs.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/testing/fake_runs.h"
#include "test_dir.h"

namespace rb {
namespace {
namespace fs = std::filesystem;

// One small GAIL run on one backend.
fs::path OneRun(const fs::path& root) {
  FakeRunsOptions o;
  o.backends = {"xpbd"};
  o.algos = {"gail"};
  o.seeds = 1;
  o.steps = 50000;
  o.frames = false;
  WriteFakeRuns(root, o);
  return root / "xpbd-gail-seed1";
}

std::string ErrorOf(const fs::path& root) {
  try {
    LoadRuns(root, SceneOutline{});
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

void Replace(const fs::path& file, const std::string& from, const std::string& to) {
  std::string s = ReadFile(file);
  const size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  WriteFileAtomic(file, s);
}

TEST(Runs, ReadsAFakeRun) {
  TestDir d;
  OneRun(d.path());
  const std::vector<RunRecord> runs = LoadRuns(d.path(), SceneOutline{});
  ASSERT_EQ(runs.size(), 1u);
  const RunRecord& r = runs[0];
  EXPECT_EQ(r.algo, "gail");
  EXPECT_EQ(r.backend, "xpbd");
  EXPECT_EQ(r.seed, 1);
  EXPECT_DOUBLE_EQ(r.extrinsic_strength, 0.2);
  EXPECT_GE(r.episodes.size(), 20u);  // 50k steps of episodes of at most 2500
  EXPECT_EQ(r.evaluations.count("xpbd"), 1u);
  EXPECT_EQ(r.evaluations.at("xpbd").per_start.size(), 49u);
  for (const EpisodeRecord& e : r.episodes) {
    EXPECT_GT(r.NormalisedReward(e), -1);
    EXPECT_LE(r.NormalisedReward(e), 0);
  }
  ASSERT_TRUE(r.WallSeconds().has_value());
  EXPECT_GT(*r.WallSeconds(), 0);
  EXPECT_EQ(r.machine, "Fake CPU, 2 cores");
}

TEST(Runs, SceneOutlineFromThePhantom) {
  const SceneOutline o = LoadSceneOutline("data/scenes/phantom-v1.yaml");
  EXPECT_EQ(o.fat_x_mm[0], -25);
  EXPECT_EQ(o.fat_x_mm[1], 45);
  EXPECT_EQ(o.attachment, "x_min");
  EXPECT_EQ(o.nx, 7);
  EXPECT_EQ(o.ny, 7);
}

TEST(Runs, PolicyFieldIsReadAndSummarised) {
  TestDir d;
  const fs::path run = OneRun(d.path());
  const std::vector<RunRecord> runs = LoadRuns(d.path(), SceneOutline{});
  ASSERT_TRUE(runs[0].policy_field.has_value());
  EXPECT_EQ(runs[0].policy_field->points, 54);  // 9 x 6 per panel
  EXPECT_DOUBLE_EQ(runs[0].policy_field->open_toward_goal, 1.0);
  EXPECT_DOUBLE_EQ(runs[0].policy_field->grasped_toward_goal, 1.0);
  EXPECT_EQ(runs[0].policy_field->csv, ReadFile(run / "policy_field.csv"));
  EXPECT_EQ(runs[0].policy_field->x_min_mm, -30);  // the fake grid: x -30..50, z 20..70
  EXPECT_EQ(runs[0].policy_field->x_max_mm, 50);
  EXPECT_EQ(runs[0].policy_field->z_min_mm, 20);
  EXPECT_EQ(runs[0].policy_field->z_max_mm, 70);
}

TEST(Runs, TimingSumsTheTrainingSessionsWithoutTheGap) {
  TestDir d;
  const fs::path run = OneRun(d.path());
  WriteFileAtomic(run / "timing.csv",
                  "unix_time_s,step,event\n100.0,0,start\n110.0,500,checkpoint\n130.5,1000,checkpoint\n"
                  "900.0,1000,start\n940.0,3000,end\n");
  const std::vector<RunRecord> runs = LoadRuns(d.path(), SceneOutline{});
  ASSERT_TRUE(runs[0].active_seconds.has_value());
  EXPECT_DOUBLE_EQ(*runs[0].active_seconds, 30.5 + 40.0);
  EXPECT_EQ(runs[0].active_steps, 3000);
  EXPECT_TRUE(runs[0].timing_complete);
  // Only the last session (a resume by a binary that predates timing.csv): a rate, not a time.
  WriteFileAtomic(run / "timing.csv", "unix_time_s,step,event\n900.0,1000,start\n940.0,3000,end\n");
  EXPECT_FALSE(LoadRuns(d.path(), SceneOutline{})[0].timing_complete);
  // Killed and not resumed: no end.
  WriteFileAtomic(run / "timing.csv", "unix_time_s,step,event\n100.0,0,start\n110.0,500,checkpoint\n");
  EXPECT_FALSE(LoadRuns(d.path(), SceneOutline{})[0].timing_complete);
  WriteFileAtomic(run / "timing.csv", "unix_time_s,step,event\n100.0,0,begin\n");
  EXPECT_NE(ErrorOf(d.path()).find("timing.csv:2: column 'event'"), std::string::npos);
  WriteFileAtomic(run / "timing.csv", "unix_time_s,step,event\n100.0,10,checkpoint\n");
  EXPECT_NE(ErrorOf(d.path()).find("before any 'start'"), std::string::npos);
  WriteFileAtomic(run / "timing.csv", "unix_time_s,step,event\n100.0,10,start\n90.0,20,end\n");
  EXPECT_NE(ErrorOf(d.path()).find("decreases"), std::string::npos);
}

TEST(Runs, MalformedPolicyFieldIsRefusedWithTheLine) {
  TestDir d;
  const fs::path run = OneRun(d.path());
  const fs::path f = run / "policy_field.csv";
  const std::string good = ReadFile(f);
  auto error_with = [&](const std::string& from, const std::string& to) {
    WriteFileAtomic(f, good);
    Replace(f, from, to);
    return ErrorOf(d.path());
  };
  EXPECT_NE(error_with("cos_to_goal", "cos").find("policy_field.csv:1: expected the header"),
            std::string::npos);
  EXPECT_NE(error_with("\n-30,0,20,0,", "\n-30,0,20,2,").find("policy_field.csv:2: column 'grasped'"),
            std::string::npos);
  EXPECT_NE(error_with("\n-30,0,20,0,", "\n-30,0,x,0,").find("policy_field.csv:2: column 'z_mm': expected a finite number"),
            std::string::npos);
  EXPECT_NE(error_with(",1.5,1\n", ",1.5,1.5\n").find("column 'cos_to_goal': expected [-1, 1]"),
            std::string::npos);
  EXPECT_NE(error_with(",1.5,1\n", ",1.5\n").find("expected 9 columns"), std::string::npos);
  // A file that lost its closed-gripper half.
  WriteFileAtomic(f, good.substr(0, good.find("\n-30,0,20,1,") + 1));
  EXPECT_NE(ErrorOf(d.path()).find("the same, non-zero number of rows"), std::string::npos);
}

TEST(Runs, MissingFilesAreNamed) {
  TestDir d;
  const fs::path run = OneRun(d.path());
  fs::remove(run / "episodes.csv");
  EXPECT_NE(ErrorOf(d.path()).find("episodes.csv"), std::string::npos);
}

TEST(Runs, UpdatesCarryTheDiscriminatorOnlyForGail) {
  TestDir d;
  FakeRunsOptions o;
  o.backends = {"xpbd"};
  o.seeds = 1;
  o.steps = 50000;
  o.frames = false;
  WriteFakeRuns(d.path(), o);
  const std::vector<RunRecord> runs = LoadRuns(d.path(), SceneOutline{});
  ASSERT_EQ(runs.size(), 2u);
  const RunRecord& gail = runs[0].algo == "gail" ? runs[0] : runs[1];
  const RunRecord& ppo = runs[0].algo == "gail" ? runs[1] : runs[0];
  ASSERT_EQ(gail.updates.size(), 2u);  // fake updates every 20480 steps
  EXPECT_EQ(gail.updates[1].step, 40960);
  ASSERT_TRUE(gail.updates[0].d_accuracy_policy && gail.updates[0].d_accuracy_expert);
  EXPECT_DOUBLE_EQ(*gail.updates[0].d_accuracy_policy, 0.6);
  ASSERT_EQ(ppo.updates.size(), 2u);
  EXPECT_FALSE(ppo.updates[0].d_accuracy_policy || ppo.updates[0].d_accuracy_expert);
}

TEST(Runs, MalformedUpdatesAreRefusedWithTheLine) {
  TestDir d;
  const fs::path run = OneRun(d.path());
  Replace(run / "updates.csv", ",1.2,0.1,0.6,", ",1.2,0.1,1.6,");
  std::string e = ErrorOf(d.path());
  EXPECT_NE(e.find("updates.csv:2: column 'd_accuracy_policy': expected a value in [0, 1]"), std::string::npos) << e;
  Replace(run / "updates.csv", "step,update", "stop,update");
  e = ErrorOf(d.path());
  EXPECT_NE(e.find("updates.csv:1: missing column 'step'"), std::string::npos) << e;
  fs::remove(run / "updates.csv");
  e = ErrorOf(d.path());
  EXPECT_NE(e.find("updates.csv: missing"), std::string::npos) << e;
}

TEST(Runs, MalformedCsvNamesTheLineAndColumn) {
  TestDir d;
  const fs::path run = OneRun(d.path());
  Replace(run / "episodes.csv", "\n5000,2,", "\n5000x,2,");
  const std::string e = ErrorOf(d.path());
  EXPECT_NE(e.find("episodes.csv:3: column 'step'"), std::string::npos) << e;
}

TEST(Runs, MissingColumnIsNamed) {
  TestDir d;
  const fs::path run = OneRun(d.path());
  Replace(run / "episodes.csv", "reward_extrinsic", "reward_other");
  EXPECT_NE(ErrorOf(d.path()).find(":1: missing column 'reward_extrinsic'"), std::string::npos);
}

TEST(Runs, ManifestKeysAreChecked) {
  TestDir d;
  const fs::path run = OneRun(d.path());
  Replace(run / "manifest.json", "\"cores\": 2", "\"cores\": \"two\"");
  EXPECT_NE(ErrorOf(d.path()).find("manifest.json: key 'machine': key 'cores'"), std::string::npos);
  Replace(run / "manifest.json", "\"cores\": \"two\"", "\"cores\": 2");
  Replace(run / "manifest.json", "\"cpu\": \"Fake CPU\"", "\"gpu\": \"none\"");  // no CPU named
  EXPECT_EQ(LoadRuns(d.path(), SceneOutline{})[0].machine, "unknown CPU, 2 cores");
  Replace(run / "manifest.json", "\"seed\": 1", "\"seed\": \"one\"");
  EXPECT_NE(ErrorOf(d.path()).find("manifest.json: key 'seed'"), std::string::npos);
  Replace(run / "manifest.json", "{", "{{");
  EXPECT_NE(ErrorOf(d.path()).find("manifest.json: malformed JSON"), std::string::npos);
}

TEST(Runs, ConfigStrengthIsRequired) {
  TestDir d;
  const fs::path run = OneRun(d.path());
  Replace(run / "config.yaml", "strength: 0.2", "stren: 0.2");
  const std::string e = ErrorOf(d.path());
  EXPECT_NE(e.find("config.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("reward_signals.extrinsic.strength"), std::string::npos) << e;
}

TEST(Runs, GraspDistanceMustBeANumberOrNull) {
  TestDir d;
  const fs::path run = OneRun(d.path());
  Replace(run / "evaluation-xpbd.json", "\"grasp_to_tumour_mm\": 4.0", "\"grasp_to_tumour_mm\": \"near\"");
  const std::string e = ErrorOf(d.path());
  EXPECT_NE(e.find(".grasp_to_tumour_mm: expected a number >= 0 or null"), std::string::npos) << e;
}

TEST(Runs, EvaluationInAnotherOrderIsRefused) {
  TestDir d;
  const fs::path run = OneRun(d.path());
  // Swap x and y of the first start: no longer the grid's x-fastest order.
  nlohmann::json j = nlohmann::json::parse(ReadFile(run / "evaluation-xpbd.json"));
  std::swap(j["per_start"][1], j["per_start"][7]);
  WriteFileAtomic(run / "evaluation-xpbd.json", j.dump());
  const std::string e = ErrorOf(d.path());
  EXPECT_NE(e.find("evaluation-xpbd.json: per_start[1].start_mm"), std::string::npos) << e;
}

TEST(Runs, EmptyOrIncompleteRunsDirIsRefused) {
  TestDir d;
  EXPECT_NE(ErrorOf(d.path()).find("no run folders"), std::string::npos);
  fs::create_directories(d.path() / "xpbd-ppo-seed4");
  OneRun(d.path());
  EXPECT_NE(ErrorOf(d.path()).find("xpbd-ppo-seed4/manifest.json: missing"), std::string::npos);
  EXPECT_NE(ErrorOf(d.path() / "nope").find("not a directory"), std::string::npos);
}

}  // namespace
}  // namespace rb

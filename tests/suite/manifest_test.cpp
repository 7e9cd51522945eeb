#include "retractbench/suite/manifest.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <regex>

#include "retractbench/common/error.h"

namespace rb {
namespace {

std::string Command(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  if (!pipe) return out;
  std::array<char, 256> buf{};
  while (fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

TEST(Manifest, RecordsTheCommitTheBinaryWasBuiltFrom) {
  const std::string commit = BuildGitCommit();
  ASSERT_TRUE(commit == "unknown" || std::regex_match(commit, std::regex("[0-9a-f]{40}"))) << commit;
  // Tests run in the source tree: the built commit is HEAD, or an ancestor of it if commits were
  // made after the build.
  const std::string head = Command("git rev-parse HEAD 2>/dev/null");
  if (head.empty()) GTEST_SKIP() << "not a git checkout, or no git";
  ASSERT_NE(commit, "unknown") << "built in a git checkout, yet no commit was recorded";
  EXPECT_EQ(Command("git merge-base --is-ancestor " + commit + " HEAD && echo yes"), "yes")
      << commit << " is not HEAD (" << head << ") or an ancestor of it";
}

TEST(Manifest, HasTheContractFields) {
  const nlohmann::json m = MakeManifest({"train", "retraction", "ppo", "xpbd", 7, 1000});
  for (const char* key : {"command", "task", "algo", "backend", "seed", "steps", "git_commit",
                          "git_dirty", "libraries", "machine", "start_time"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  EXPECT_EQ(m["seed"], 7);
  EXPECT_TRUE(m["git_dirty"].is_boolean());
  EXPECT_TRUE(std::regex_match(m["start_time"].get<std::string>(),
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
  EXPECT_TRUE(m["libraries"]["packages"].contains("libbullet-dev"));
}

TEST(Manifest, TaskOptionsRoundTripAndOldManifestsKeepTheirKeys) {
  Scene trained = LoadScene(DefaultScenePath());
  trained.task.step = 1e-3;
  nlohmann::json m = {{"task_options", TaskOptionsJson(trained)}};
  // The shipped 2 mm success radius is not written: a variant's manifest is as before the option.
  EXPECT_EQ(m["task_options"].size(), 3u);
  EXPECT_FALSE(m["task_options"].contains("training_success_mm"));
  trained.task.success_distance = 10e-3;
  NetworkIo io;
  io.split = true;
  m = {{"task_options", TaskOptionsJson(trained, io)}};
  EXPECT_DOUBLE_EQ(m["task_options"]["training_success_mm"].get<double>(), 10.0);
  EXPECT_EQ(m["task_options"]["observation_split"], true);
  EXPECT_FALSE(m["task_options"].contains("action_branches"));
  // Applied for evaluation: the units and step, not training's success radius.
  Scene scene = LoadScene(DefaultScenePath());
  ApplyManifestTaskOptions(m, "manifest.json", &scene);
  EXPECT_DOUBLE_EQ(scene.task.step, 1e-3);
  EXPECT_DOUBLE_EQ(scene.task.success_distance, 2e-3);
  for (const nlohmann::json& bad : {nlohmann::json(0.01), nlohmann::json(100), nlohmann::json("10")}) {
    m["task_options"]["training_success_mm"] = bad;
    try {
      ApplyManifestTaskOptions(m, "manifest.json", &scene);
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("task_options.training_success_mm"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace rb

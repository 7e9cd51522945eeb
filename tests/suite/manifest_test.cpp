#include "retractbench/suite/manifest.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <regex>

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

}  // namespace
}  // namespace rb

// The human-like expert and the shipped default set data/demos/expert-35.csv.
#include <gtest/gtest.h>

#include "retractbench/common/atomic_file.h"
#include "retractbench/demos/generate.h"
#include "retractbench/demos/inspect.h"
#include "test_support.h"

namespace rb {
namespace {

using testing_support::TestScene;
using testing_support::TestTask;

constexpr char kShipped[] = "data/demos/expert-35.csv";
constexpr char kCommand[] = "retractbench demos generate --count 35 --seed 1 --backend xpbd";

TEST(ExpertSetTest, GeneratorReproducesTheShippedFileByteForByte) {
  GenerateOptions options;
  options.count = 35;
  options.seed = 1;
  GenerateReport report;
  const DemoSet demos = GenerateDemos(TestTask(), options, kCommand, &report);
  EXPECT_EQ(report.redrawn, 0);
  EXPECT_TRUE(FormatDemoSet(demos) == ReadFile(kShipped)) << "regenerate with: " << kCommand << " --out " << kShipped;
}

TEST(ExpertSetTest, ShippedSetMeetsTheDoneCriteria) {
  const DemoSet demos = ReadDemoSet(kShipped, TestScene());
  const DemoStats st = InspectDemos(demos, TestScene());
  EXPECT_EQ(st.episodes, 35);
  EXPECT_EQ(st.success_rate, 1.0);
  EXPECT_EQ(st.distinct_episodes, 35);
  EXPECT_EQ(st.grasped_episodes, 35);
  EXPECT_LT(st.grasp_to_tumour_mean, 8e-3);
  EXPECT_LT(st.grasp_to_tumour_max, 8e-3);
  EXPECT_LT(st.length_max, 2500);
}

TEST(ExpertSetTest, EpisodesShowATeleoperatorsImperfections) {
  const DemoSet demos = ReadDemoSet(kShipped, TestScene());
  int episodes_with_pause = 0, episodes_with_reversal = 0;
  for (const RecordedEpisode& e : demos.episodes) {
    // A pause: several zero actions in a row after the start; a reversal: an axis moving one way
    // and later the other before the grasp (overshoot and correction, or a curved path).
    int zeros = 0, longest = 0;
    bool reversal = false;
    std::array<int, 3> last{0, 0, 0};
    for (std::size_t t = 10; t < e.steps.size(); ++t) {
      const TaskAction& a = e.steps[t].action;
      zeros = (a == TaskAction{0, 0, 0}) ? zeros + 1 : 0;
      longest = std::max(longest, zeros);
      if (e.steps[t].state[11] == 0.0) {
        for (int i = 0; i < 2; ++i) {
          if (a[i] != 0 && last[i] != 0 && a[i] != last[i]) reversal = true;
          if (a[i] != 0) last[i] = a[i];
        }
      }
    }
    episodes_with_pause += longest >= 5;
    episodes_with_reversal += reversal;
  }
  EXPECT_GE(episodes_with_pause, 20);
  EXPECT_GE(episodes_with_reversal, 30);
}

TEST(ExpertSetTest, ExpertIsDeterministicPerSeedAndVariesAcrossSeeds) {
  RetractionTask& task = TestTask();
  HumanLikeExpert expert;
  const Eigen::Vector3d start(0.0, 0.01, 0.05);
  const RecordedEpisode a = RecordEpisode(task, expert, start, 3);
  const RecordedEpisode b = RecordEpisode(task, expert, start, 3);
  const RecordedEpisode c = RecordEpisode(task, expert, start, 4);
  EXPECT_TRUE(a.success());
  EXPECT_TRUE(c.success());
  EXPECT_EQ(FormatDemoSet({{}, {a}}), FormatDemoSet({{}, {b}}));
  EXPECT_NE(FormatDemoSet({{}, {a}}), FormatDemoSet({{}, {c}}));
}

TEST(ExpertSetTest, InspectJsonHasTheContractFields) {
  const DemoSet demos = ReadDemoSet(kShipped, TestScene());
  const nlohmann::json j = ToJson(InspectDemos(demos, TestScene()));
  for (const char* key : {"episodes", "steps", "success_rate", "distinct_episodes"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_TRUE(j["grasp_to_tumour_mm"].contains("mean"));
  EXPECT_TRUE(j["grasp_to_tumour_mm"].contains("max"));
  EXPECT_TRUE(j["length"].contains("min"));
  const auto png = std::filesystem::temp_directory_path() / "rb_expert_set_test.png";
  WriteTopViewPng(demos, TestScene(), png);
  const std::string bytes = ReadFile(png);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  std::filesystem::remove(png);
}

}  // namespace
}  // namespace rb

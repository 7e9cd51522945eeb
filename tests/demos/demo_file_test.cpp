#include "retractbench/demos/demo_file.h"
#include "retractbench/task/retraction_environment.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/demos/generate.h"
#include "test_support.h"

namespace rb {
namespace {

using testing_support::TestScene;
using testing_support::TestTask;

DemoSet SmallSet() {
  GenerateOptions options;
  options.count = 2;
  options.seed = 7;
  return GenerateDemos(TestTask(), options, "test");
}

// Replaces line `line_no` (1-based) of `text`.
std::string WithLine(const std::string& text, int line_no, const std::string& replacement) {
  std::size_t begin = 0;
  for (int i = 1; i < line_no; ++i) begin = text.find('\n', begin) + 1;
  const std::size_t end = text.find('\n', begin);
  return text.substr(0, begin) + replacement + text.substr(end);
}

std::string Line(const std::string& text, int line_no) {
  std::size_t begin = 0;
  for (int i = 1; i < line_no; ++i) begin = text.find('\n', begin) + 1;
  return text.substr(begin, text.find('\n', begin) - begin);
}

// Replaces column `column` (0-based) of a CSV line.
std::string WithColumn(const std::string& line, int column, const std::string& value) {
  std::size_t begin = 0;
  for (int i = 0; i < column; ++i) begin = line.find(',', begin) + 1;
  const std::size_t end = line.find(',', begin);
  return line.substr(0, begin) + value + (end == std::string::npos ? "" : line.substr(end));
}

constexpr int kFirstRow = 11;  // title, 8 metadata lines, the column line

std::string RefusedWith(const std::string& text) {
  try {
    ParseDemoSet(text, "bad.csv", TestScene());
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(DemoFileTest, RoundTripIsByteExactAndKeepsValues) {
  const DemoSet original = SmallSet();
  const std::string text = FormatDemoSet(original);
  const DemoSet read = ParseDemoSet(text, "mem.csv", TestScene());
  EXPECT_EQ(FormatDemoSet(read), text);
  ASSERT_EQ(read.episodes.size(), original.episodes.size());
  EXPECT_EQ(read.metadata.source, "scripted-human-like");
  EXPECT_EQ(read.metadata.seed, "7");
  for (std::size_t e = 0; e < read.episodes.size(); ++e) {
    ASSERT_EQ(read.episodes[e].steps.size(), original.episodes[e].steps.size());
    EXPECT_TRUE(read.episodes[e].success());
    for (std::size_t t = 0; t < read.episodes[e].steps.size(); ++t) {
      const DemoStep &a = read.episodes[e].steps[t], &b = original.episodes[e].steps[t];
      EXPECT_EQ(a.action, b.action);
      EXPECT_EQ(a.done, b.done);
      EXPECT_NEAR(a.reward, b.reward, 5e-10);
      for (int i = 0; i < 12; ++i) EXPECT_NEAR(a.state[i], b.state[i], 5e-7);
    }
  }
}

TEST(DemoFileTest, WriterIsAtomicAndReaderReadsTheFile) {
  const auto path = std::filesystem::temp_directory_path() / "rb_demo_file_test.csv";
  const DemoSet demos = SmallSet();
  WriteDemoSet(path, demos);
  EXPECT_EQ(ReadFile(path), FormatDemoSet(demos));
  EXPECT_EQ(ReadDemoSet(path, TestScene()).num_steps(), demos.num_steps());
  std::filesystem::remove(path);
}

TEST(DemoFileTest, ExtraMetadataSurvives) {
  DemoSet demos = SmallSet();
  demos.metadata.extra = {{"max_deviation_mm", "0.25"}};
  const DemoSet read = ParseDemoSet(FormatDemoSet(demos), "mem.csv", TestScene());
  ASSERT_EQ(read.metadata.extra.size(), 1u);
  EXPECT_EQ(read.metadata.extra[0].second, "0.25");
}

TEST(DemoFileTest, RefusesMalformedRowsWithFileAndLine) {
  const std::string text = FormatDemoSet(SmallSet());
  const int row = kFirstRow + 5;
  const std::string line = Line(text, row);
  const std::string at = "bad.csv:" + std::to_string(row) + ":";

  EXPECT_NE(RefusedWith(WithLine(text, row, line + ",0")).find(at + " expected 19"), std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 4, "abc"))).find(at + " column 'p_z': expected a finite number"),
            std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 14, "2"))).find(at + " column 'a_x': expected a whole number in [-1, 1]"),
            std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 15, "0.5"))).find(at), std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 18, "1"))).find("not its episode's last"),
            std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 1, "9"))).find(at + " t = 9"), std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 0, "3"))).find(at + " episode 3"), std::string::npos);
}

TEST(DemoFileTest, RefusesStatesThatDoNotMatchTheScene) {
  const std::string text = FormatDemoSet(SmallSet());
  const int row = kFirstRow + 3;
  const std::string line = Line(text, row);
  const std::string at = "bad.csv:" + std::to_string(row) + ":";
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 5, "1.600000"))).find(at + " q "), std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 10, "0.000000"))).find(at + " p_T "), std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 11, "9.000000"))).find(at + " d_q"), std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 12, "9.000000"))).find(at + " d_T"), std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 13, "0.500000"))).find(at + " g = "), std::string::npos);
  // A tip that jumps (positions and distances changed consistently) breaks the transition.
  const DemoSet demos = SmallSet();
  DemoSet jumped = demos;
  TaskState& s = jumped.episodes[0].steps[3].state;
  s[0] += 0.2;
  const Eigen::Vector3d p(s[0], s[1], s[2]), q(s[3], s[4], s[5]), pT(s[6], s[7], s[8]);
  s[9] = (p - q).norm();
  s[10] = (p - pT).norm();
  EXPECT_NE(RefusedWith(FormatDemoSet(jumped)).find("the tip moved"), std::string::npos);
  // A reward that is not eq. 2 of the next state.
  EXPECT_NE(RefusedWith(WithLine(text, row, WithColumn(line, 17, "-0.1"))).find(at + " reward"), std::string::npos);
}

TEST(DemoFileTest, RefusesBadHeaders) {
  const std::string text = FormatDemoSet(SmallSet());
  EXPECT_NE(RefusedWith(WithLine(text, 2, "# format: retractbench-demos 9")).find("bad.csv:2: format"),
            std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, 3, "# scene: other")).find("bad.csv:3: the file was made for scene 'other'"),
            std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, 2, "# nothing")).find("missing metadata line '# format"), std::string::npos);
  EXPECT_NE(RefusedWith(WithLine(text, 10, "episode,t")).find("bad.csv:10:"), std::string::npos);
  EXPECT_NE(RefusedWith(text.substr(0, text.find("0,0,"))).find("no demonstration rows"), std::string::npos);
}

TEST(DemoFileTest, DemonstrationsUseTheMlAgentsBranchMapping) {
  EXPECT_EQ(BranchIndexOfBeta(0), 0);
  EXPECT_EQ(BranchIndexOfBeta(-1), 1);
  EXPECT_EQ(BranchIndexOfBeta(1), 2);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(BranchIndexOfBeta(BetaOfBranchIndex(i)), i);
  EXPECT_THROW(BetaOfBranchIndex(3), Error);
  const DemoSet demos = SmallSet();
  const Demonstrations plain_set = ToDemonstrations(demos);
  const std::vector<DemoEpisode>& plain = plain_set.episodes;
  ASSERT_EQ(plain.size(), demos.episodes.size());
  const auto& e = demos.episodes[0];
  const auto& p = plain[0];
  ASSERT_EQ(p.observations.size(), e.steps.size());
  for (std::size_t t = 0; t < e.steps.size(); ++t) {
    ASSERT_EQ(p.observations[t].size(), 12u);
    EXPECT_EQ(p.observations[t][9], e.steps[t].state[9]);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(BetaOfBranchIndex(p.actions[t][i]), e.steps[t].action[i]);
    EXPECT_EQ(p.rewards[t], e.steps[t].reward);
    EXPECT_EQ(p.done[t], t + 1 == e.steps.size() ? 1 : 0);
  }
}

TEST(DemoFileTest, DemonstrationsComeInTheScenesObservationUnits) {
  Scene scene = LoadScene(DefaultScenePath());
  const auto path = std::filesystem::path("data/demos/expert-35-first10.csv");
  const Demonstrations cm = LoadDemonstrations(path, scene);
  scene.task.observation_scale = 1.0;  // metres
  const Demonstrations m = LoadDemonstrations(path, scene);
  ASSERT_EQ(cm.episodes.size(), 10u);
  ASSERT_EQ(m.episodes.size(), 10u);
  const auto& a = cm.episodes[3].observations[5];
  const auto& b = m.episodes[3].observations[5];
  for (int i = 0; i < 11; ++i) EXPECT_DOUBLE_EQ(b[i], a[i] / 100) << i;
  EXPECT_EQ(b[11], a[11]);  // g is not a length
  // In cm they are the file's values, and the states the task computes.
  EXPECT_NEAR(a[3], 1.5, 1e-9);  // q_x = 15 mm
}

}  // namespace
}  // namespace rb

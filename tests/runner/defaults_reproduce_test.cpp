// The shipped defaults must keep giving the numbers of the committed run folders: a job's first
// episodes and first update, trained as RunJob trains them, are compared byte for byte with the
// start of docs/results/*/runs/<job>/episodes.csv and updates.csv. Any change to the task, the
// physics, the trainer or the options' defaults that moves a number fails here.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "retractbench/algorithms/train.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/runner/job.h"

namespace rb {
namespace {

namespace fs = std::filesystem;

// The first `lines` lines of a file.
std::string Head(const fs::path& path, int lines) {
  std::istringstream in(ReadFile(path));
  std::string out, line;
  for (int i = 0; i < lines && std::getline(in, line); ++i) out += line + "\n";
  return out;
}

// Trains job `job` of the committed suite `results` (docs/results/<results>/) for `steps`
// environment steps (the run's own max_steps, so the schedules are the run's) and compares.
// The committed folders are named `bullet-*`: they were made when the xpbd backend was named
// bullet (docs/backends.md), so the suite's job of the same physics is `xpbd-*`.
void ExpectReproduces(const std::string& results, const std::string& suite_file, const std::string& committed_job,
                      long long steps, int episodes, int updates) {
  const fs::path committed = fs::path("docs/results") / results / "runs" / committed_job;
  ASSERT_EQ(committed_job.rfind("bullet-", 0), 0u) << committed_job;
  const std::string job = "xpbd-" + committed_job.substr(std::string("bullet-").size());
  ASSERT_TRUE(fs::exists(committed / "episodes.csv")) << committed;
  const SuiteConfig suite = LoadSuite(SuitePath(suite_file));
  const SuiteJob* found = nullptr;
  const std::vector<SuiteJob> jobs = suite.Jobs();
  for (const SuiteJob& j : jobs) {
    if (j.name() == job) found = &j;
  }
  ASSERT_NE(found, nullptr) << job;
  JobTraining t = MakeJobTraining(suite, *found);
  t.options.abort_after_steps = steps;
  const fs::path dir = fs::temp_directory_path() / ("rb_defaults_" + job);
  fs::remove_all(dir);
  Train(t.options, *t.env, t.demos ? &*t.demos : nullptr, dir);
  EXPECT_EQ(Head(dir / "episodes.csv", episodes + 1), Head(committed / "episodes.csv", episodes + 1)) << job;
  EXPECT_EQ(Head(dir / "updates.csv", updates + 1), Head(committed / "updates.csv", updates + 1)) << job;
  fs::remove_all(dir);
}

TEST(DefaultsReproduce, PaperProtocolPpoFirstEpisodesAndUpdate) {
  ExpectReproduces("paper-candidates", "data/suites/paper-candidates.yaml", "bullet-ppo-seed0", 12500, 5, 1);
}

TEST(DefaultsReproduce, PaperProtocolGailNormalizeFirstEpisodesAndUpdate) {
  ExpectReproduces("paper-candidates", "data/suites/paper-candidates.yaml", "bullet-gail-normalize-seed1", 12500, 5, 1);
}

TEST(DefaultsReproduce, ScreenVariantWithTaskOptionsFirstEpisodes) {
  ExpectReproduces("screen", "screen", "bullet-ppo-step-1mm-seed1", 5000, 2, 0);
}

}  // namespace
}  // namespace rb

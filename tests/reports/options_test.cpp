// The report's options, built in code, are checked by the function that takes them.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>

#include "retractbench/common/error.h"
#include "retractbench/reports/bootstrap.h"
#include "retractbench/testing/fake_runs.h"
#include "retractbench/reports/gnuplot.h"
#include "retractbench/reports/learning_curves.h"
#include "retractbench/reports/report.h"
#include "retractbench/testing/expect_error.h"

namespace rb {
namespace {

using testing::ExpectError;

TEST(ReportOptionsIsValid, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(ReportOptions().IsValid(&why)) << why;
  EXPECT_TRUE(FakeRunsOptions().IsValid(&why)) << why;
  EXPECT_TRUE(GnuplotOptions().IsValid(&why)) << why;
  EXPECT_TRUE(BootstrapOptions().IsValid(&why)) << why;
  EXPECT_TRUE(CurveOptions().IsValid(&why)) << why;
}

TEST(ReportOptionsIsValid, WriteReportRefusesABadFieldBeforeReadingRuns) {
  const std::vector<std::pair<std::string, std::function<void(ReportOptions&)>>> table = {
      {"grid_nx", [](ReportOptions& o) { o.grid_nx = 3; }},
      {"grid_nx", [](ReportOptions& o) { o.grid_nx = 101; o.grid_ny = 4; }},
      {"max_episode_steps", [](ReportOptions& o) { o.max_episode_steps = -1; }},
      {"curves.bins", [](ReportOptions& o) { o.curves.bins = 0; }},
      {"reward_levels", [](ReportOptions& o) { o.reward_levels = {-2}; }},
      {"baseline_algo", [](ReportOptions& o) { o.baseline_algo = "a b"; }},
      {"separation_margin", [](ReportOptions& o) { o.separation_margin = -0.1; }},
      {"bootstrap.resamples", [](ReportOptions& o) { o.bootstrap.resamples = 0; }},
      {"bootstrap.confidence", [](ReportOptions& o) { o.bootstrap.confidence = 1; }},
      {"paper_ate.ppo.real", [](ReportOptions& o) { o.paper_ate["ppo"].real = 1.5; }},
      {"gnuplot.width_px", [](ReportOptions& o) { o.gnuplot.width_px = 0; }},
      {"gnuplot.height_in", [](ReportOptions& o) { o.gnuplot.height_in = 0; }},
      {"gnuplot.executable", [](ReportOptions& o) { o.gnuplot.executable.clear(); }},
  };
  const auto out = std::filesystem::temp_directory_path() / "rb_report_options_test";
  for (const auto& [field, spoil] : table) {
    ReportOptions o;
    spoil(o);
    ExpectError([&] { WriteReport("/nonexistent-runs", out, o); }, "report: " + field + ": expected");
  }
}

TEST(ReportOptionsIsValid, FakeRunsCurvesBootstrapAndGnuplotRefuseBadFields) {
  const std::vector<std::pair<std::string, std::function<void(FakeRunsOptions&)>>> table = {
      {"backends", [](FakeRunsOptions& o) { o.backends = {"../x"}; }},
      {"algos", [](FakeRunsOptions& o) { o.algos.clear(); }},
      {"seeds", [](FakeRunsOptions& o) { o.seeds = 0; }},
      {"episode_length", [](FakeRunsOptions& o) { o.episode_length = 0; }},
      {"steps", [](FakeRunsOptions& o) { o.steps = o.episode_length - 1; }},
      {"gail_extrinsic_strength", [](FakeRunsOptions& o) { o.gail_extrinsic_strength = 0; }},
  };
  const auto dir = std::filesystem::temp_directory_path() / "rb_fake_runs_options_test";
  for (const auto& [field, spoil] : table) {
    FakeRunsOptions o;
    spoil(o);
    ExpectError([&] { WriteFakeRuns(dir, o); }, "fake runs: " + field + ": expected");
  }
  CurveOptions c;
  c.bins = -1;
  ExpectError([&] { BinSeed({{1, 0.5}}, 10, c, 10); }, "learning curves: bins: expected");
  ExpectError([&] { AggregateSeeds({{0.5}}, 10, c); }, "learning curves: bins: expected");
  BootstrapOptions b;
  b.confidence = 0;
  ExpectError([&] { BootstrapMean({{1, 2}}, b); }, "bootstrap: confidence: expected");
  GnuplotOptions g;
  g.width_in = 1000;
  ExpectError([&] { GnuplotScript(Figure{}, g); }, "gnuplot: width_in: expected");
}

}  // namespace
}  // namespace rb

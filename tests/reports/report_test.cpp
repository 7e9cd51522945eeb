#include "retractbench/reports/report.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/testing/fake_runs.h"
#include "retractbench/reports/tables.h"
#include "have_gnuplot.h"
#include "test_dir.h"

namespace rb {
namespace {
namespace fs = std::filesystem;

// Two backends, two algorithms, two seeds, short runs: the whole report in about a second.
void SmallRuns(const fs::path& dir) {
  FakeRunsOptions o;
  o.seeds = 2;
  o.steps = 200000;
  WriteFakeRuns(dir, o);
}

ReportOptions Options() {
  ReportOptions o;
  o.gnuplot.render = HaveGnuplot();
  o.bootstrap.resamples = 2000;  // the tests check structure, not interval precision
  return o;
}

TEST(Report, WritesEveryFigureTableAndThePage) {
  TestDir d;
  SmallRuns(d.path() / "runs");
  const ReportSummary s = WriteReport(d.path() / "runs", d.path() / "report", Options());
  EXPECT_EQ(s.runs, 8);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  const fs::path out = d.path() / "report";
  std::vector<std::string> expected = {"index.html"};
  for (const char* t : {"ate", "grasp", "evaluations", "sample_efficiency", "training", "transfer", "speed",
                        "suite_time", "runs", "policy_fields"}) {
    for (const char* ext : {".md", ".tex", ".csv"}) expected.push_back(std::string("tables/") + t + ext);
  }
  std::vector<std::string> figures = {"learning_curves", "exposure_heatmap-xpbd",
                                      "exposure_heatmap-simbody", "grasp_heatmap-xpbd",
                                      "grasp_heatmap-simbody", "target_exposure_heatmap-xpbd",
                                      "target_exposure_heatmap-simbody"};
  for (const char* b : {"xpbd", "simbody"}) {
    for (const char* a : {"ppo", "gail"}) {
      figures.push_back(std::string("policy_field-") + b + "-" + a);
      expected.push_back(std::string("figures/policy_field-") + b + "-" + a + ".csv");
    }
  }
  for (const std::string& f : figures) {
    expected.push_back("figures/" + f + ".gp");
    if (Options().gnuplot.render) {
      for (const char* ext : {".svg", ".png", ".pdf"}) expected.push_back("figures/" + f + ext);
    }
  }
  for (const char* b : {"xpbd", "simbody"}) {
    for (const char* a : {"ppo", "gail"}) {
      expected.push_back(std::string("figures/learning_curves-") + b + "-" + a + ".csv");
      expected.push_back(std::string("figures/exposure_heatmap-") + b + "-" + a + ".csv");
      expected.push_back(std::string("figures/grasp_heatmap-") + b + "-" + a + ".csv");
      expected.push_back(std::string("figures/target_exposure_heatmap-") + b + "-" + a + ".csv");
    }
  }
  expected.push_back("figures/learning_curves.csv");
  // The first run by name of each algorithm: simbody-* sorts before xpbd-*.
  expected.push_back("figures/frames-simbody-gail-seed1.png");
  expected.push_back("figures/frames-simbody-ppo-seed1.png");
  for (const std::string& f : expected) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
    EXPECT_NE(std::find(s.files.begin(), s.files.end(), f), s.files.end()) << f;
  }
  for (const std::string& f : s.files) EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;

  // The ATE table: one row per backend and algorithm, the paper's values beside ours.
  const Table ate = ParseCsv(ReadFile(out / "tables/ate.csv"), "ate.csv");
  ASSERT_EQ(ate.rows.size(), 4u);
  EXPECT_EQ(ate.rows[0][0], "simbody");  // backends by name
  EXPECT_EQ(ate.rows[2][0], "xpbd");
  EXPECT_EQ(ate.rows[0][1], "ppo");  // PPO first, as in the paper
  EXPECT_EQ(ate.rows[0][6], "0.33");
  EXPECT_EQ(ate.rows[0][7], "0.38");
  EXPECT_EQ(ate.rows[1][6], "0.84");
  EXPECT_EQ(ate.rows[1][7], "0.90");
  for (const auto& row : ate.rows) {
    EXPECT_LE(std::stod(row[4]), std::stod(row[3]));
    EXPECT_GE(std::stod(row[5]), std::stod(row[3]));
  }
  // TE at p_T and the episodes that reached it: ATE = TE at p_T x their share (each success has
  // a TE in the fake runs).
  ASSERT_EQ(ate.columns[10], "TE at p_T");
  ASSERT_EQ(ate.columns[11], "Episodes at p_T");
  for (const auto& row : ate.rows) {
    const std::string& n = row[11];
    const int reached = std::stoi(n.substr(0, n.find(' ')));
    const int episodes = std::stoi(n.substr(n.rfind(' ') + 1));
    EXPECT_EQ(episodes, 49 * std::stoi(row[2])) << row[1];
    EXPECT_NEAR(std::stod(row[8]), static_cast<double>(reached) / episodes, 5e-4) << row[1];
    if (reached > 0) EXPECT_NEAR(std::stod(row[10]) * reached / episodes, std::stod(row[3]), 2e-3) << row[1];
    else EXPECT_EQ(row[10], "") << row[1];
  }
  // The policy-field table: the fake PPO heads for p_T below z = 40 mm only (3 of 6 rows of the
  // closed panel), GAIL everywhere; both head for q with the gripper open.
  const Table fields = ParseCsv(ReadFile(out / "tables/policy_fields.csv"), "policy_fields.csv");
  ASSERT_EQ(fields.rows.size(), 4u);
  EXPECT_EQ(fields.rows[0][1], "ppo");
  EXPECT_EQ(fields.rows[0][3].substr(0, 4), "1.00");
  EXPECT_EQ(fields.rows[0][4].substr(0, 4), "0.50");
  EXPECT_EQ(fields.rows[1][4].substr(0, 4), "1.00");
  // The grasp table: the fake PPO grasps 35 mm from the tumour when started at x < -10 mm (two
  // of the three grid columns over the attachment third), 4 mm elsewhere; GAIL 4 mm everywhere.
  const Table grasp = ParseCsv(ReadFile(out / "tables/grasp.csv"), "grasp.csv");
  ASSERT_EQ(grasp.rows.size(), 4u);
  EXPECT_EQ(grasp.rows[0][1], "ppo");
  EXPECT_EQ(grasp.rows[0][3], "1.000");
  EXPECT_EQ(grasp.rows[0][5], "24.7");
  EXPECT_EQ(grasp.rows[0][6], "4.0");
  EXPECT_EQ(grasp.rows[1][5], "4.0");
  // The speed table: wall time includes the fake runs' hour between sessions; training time not.
  const Table speed = ParseCsv(ReadFile(out / "tables/speed.csv"), "speed.csv");
  ASSERT_EQ(speed.columns.size(), 8u);
  for (const auto& row : speed.rows) {
    EXPECT_NEAR(std::stod(row[4]) - std::stod(row[6]), 1.0, 0.011) << row[0] << " " << row[1];
    EXPECT_GT(std::stod(row[7]), std::stod(row[5]));
  }
  // One row per run and evaluation backend, agreeing with what each evaluation JSON says of itself.
  const Table evals = ParseCsv(ReadFile(out / "tables/evaluations.csv"), "evaluations.csv");
  ASSERT_EQ(evals.rows.size(), 16u);  // 8 runs x 2 backends
  for (const auto& row : evals.rows) {
    const auto j = nlohmann::json::parse(ReadFile(d.path() / "runs" / row[0] / ("evaluation-" + row[1] + ".json")));
    EXPECT_EQ(row[2], "49");
    EXPECT_NEAR(std::stod(row[3]), j.at("ate").get<double>(), 5e-4) << row[0];
    EXPECT_EQ(std::stoi(row[4]), std::lround(j.at("success_rate").get<double>() * 49)) << row[0];
    EXPECT_NEAR(std::stod(row[6]), j.at("tear_rate").get<double>(), 5e-4) << row[0];
  }
  // The whole suite: fake runs start a day apart (seed + 3 x backend), and each job's wall time is
  // its training (200k steps at about 1400 or 800 steps/s) plus the hour between its sessions.
  const Table suite = ParseCsv(ReadFile(out / "tables/suite_time.csv"), "suite_time.csv");
  ASSERT_EQ(suite.rows.size(), 1u);
  const auto& st = suite.rows[0];
  EXPECT_EQ(st[0], "8");
  EXPECT_EQ(st[1], "8");
  EXPECT_EQ(st[2], "1600000");
  EXPECT_EQ(st[3], "Fake CPU, 2 cores");
  EXPECT_EQ(st[4], "2026-01-02T00:00:00Z");  // seed 1 on xpbd
  EXPECT_EQ(st[5].substr(0, 14), "2026-01-06T01:");  // seed 2 on simbody, ~250 s + 1 h after its start
  const double span_h = std::stod(st[6]);
  EXPECT_NEAR(span_h, 96 + 1 + 250.0 / 3600, 0.02);
  EXPECT_NEAR(std::stod(st[7]), 1600000 / (span_h * 3600), 0.51);
  EXPECT_NEAR(std::stod(st[8]), 8 + (4 * 200000 / 1400.0 + 4 * 200000 / 800.0) / 3600, 0.02);
  // The transfer matrix has both evaluation backends for every training backend.
  const Table transfer = ParseCsv(ReadFile(out / "tables/transfer.csv"), "transfer.csv");
  EXPECT_EQ(transfer.columns.size(), 4u);
  EXPECT_EQ(transfer.rows.size(), 4u);
  const std::string index = ReadFile(out / "index.html");
  for (const std::string& f : expected) {
    if (f.starts_with("figures/") && (f.ends_with(".png") || f.ends_with(".csv"))) {
      EXPECT_NE(index.find("\"" + f + "\""), std::string::npos) << f;
    }
  }
}

TEST(Report, IsDeterministic) {
  TestDir d;
  SmallRuns(d.path() / "runs");
  const ReportSummary a = WriteReport(d.path() / "runs", d.path() / "a", Options());
  const ReportSummary b = WriteReport(d.path() / "runs", d.path() / "b", Options());
  ASSERT_EQ(a.files, b.files);
  for (const std::string& f : a.files) {
    if (f.ends_with(".png") && !f.starts_with("figures/frames")) continue;  // cairo metadata
    EXPECT_TRUE(ReadFile(d.path() / "a" / f) == ReadFile(d.path() / "b" / f)) << f;
  }
}

TEST(Report, CopiedRunsRegenerateTheSameReport) {
  TestDir d;
  SmallRuns(d.path() / "runs");
  ReportOptions o = Options();
  o.gnuplot.render = false;
  o.copy_runs = true;
  const ReportSummary a = WriteReport(d.path() / "runs", d.path() / "a", o);
  EXPECT_TRUE(fs::is_regular_file(d.path() / "a/runs/xpbd-gail-seed1/episodes.csv"));
  EXPECT_TRUE(fs::is_regular_file(d.path() / "a/runs/simbody-gail-seed1/frames/montage.png"));
  EXPECT_FALSE(fs::exists(d.path() / "a/runs/simbody-gail-seed2/frames"));  // its frames are not shown
  EXPECT_TRUE(fs::is_regular_file(d.path() / "a/runs/simbody-ppo-seed2/evaluation-xpbd.json"));
  for (const std::string& f : a.files) EXPECT_EQ(f.find("checkpoint"), std::string::npos) << f;
  // Reported again from the copies alone (and copied into itself, which is a no-op): every
  // table and every figure's data and script are byte-identical.
  const ReportSummary b = WriteReport(d.path() / "a/runs", d.path() / "a", o);
  o.copy_runs = false;
  const ReportSummary c = WriteReport(d.path() / "a/runs", d.path() / "b", o);
  EXPECT_EQ(a.files, b.files);
  int compared = 0;
  for (const std::string& f : c.files) {
    if (f == "index.html") continue;
    EXPECT_TRUE(ReadFile(d.path() / "a" / f) == ReadFile(d.path() / "b" / f)) << f;
    ++compared;
  }
  EXPECT_GT(compared, 30);
}

TEST(Report, UnfinishedRunsAndMissingEvaluationsAreWarnings) {
  TestDir d;
  SmallRuns(d.path() / "runs");
  const fs::path run = d.path() / "runs/xpbd-ppo-seed2";
  std::string manifest = ReadFile(run / "manifest.json");
  manifest.replace(manifest.find("\"finished\": true"), 16, "\"finished\": false");
  WriteFileAtomic(run / "manifest.json", manifest);
  fs::remove(run / "evaluation-xpbd.json");
  // A job still running has no end_time: the suite's span is unknown, not its last end so far.
  const fs::path running = d.path() / "runs/simbody-gail-seed1/manifest.json";
  manifest = ReadFile(running);
  const size_t at = manifest.find("  \"end_time\"");
  manifest.erase(at, manifest.find('\n', at) + 1 - at);
  WriteFileAtomic(running, manifest);
  ReportOptions o = Options();
  o.gnuplot.render = false;
  const ReportSummary s = WriteReport(d.path() / "runs", d.path() / "report", o);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_NE(s.warnings[0].find("xpbd-ppo-seed2: not finished"), std::string::npos);
  EXPECT_NE(s.warnings[1].find("no evaluation-xpbd.json"), std::string::npos);
  const Table ate = ParseCsv(ReadFile(d.path() / "report/tables/ate.csv"), "ate.csv");
  ASSERT_EQ(ate.rows[2][0] + "," + ate.rows[2][1], "xpbd,ppo");
  EXPECT_EQ(ate.rows[2][2], "1");  // xpbd ppo: one seed left with an evaluation
  EXPECT_NE(ReadFile(d.path() / "report/index.html").find("Warning: xpbd-ppo-seed2"),
            std::string::npos);
  const Table suite = ParseCsv(ReadFile(d.path() / "report/tables/suite_time.csv"), "suite_time.csv");
  EXPECT_EQ(suite.rows[0][1], "7");  // finished
  EXPECT_EQ(suite.rows[0][4], "2026-01-02T00:00:00Z");
  for (int col : {5, 6, 7, 8}) EXPECT_EQ(suite.rows[0][col], "") << suite.columns[col];
}

// One xpbd PPO run of a suite with 600-step episodes (its manifest does not say so).
void ShortEpisodeRun(const fs::path& runs) {
  FakeRunsOptions f;
  f.backends = {"xpbd"};
  f.algos = {"ppo"};
  f.seeds = 1;
  f.steps = 60000;
  f.episode_length = 600;  // a suite's episode_steps: 600
  WriteFakeRuns(runs, f);
}

TEST(Report, ASuitesShorterEpisodesSetTheNormalisation) {
  TestDir d;
  ShortEpisodeRun(d.path() / "runs");
  ReportOptions o = Options();
  o.gnuplot.render = false;
  // Against the scene's 2500 steps, the last bin's mean is a quarter of what it is against 600.
  const auto final_reward = [&](std::int64_t episode_steps) {
    o.max_episode_steps = episode_steps;
    WriteReport(d.path() / "runs", d.path() / "report", o);
    return std::stod(ParseCsv(ReadFile(d.path() / "report/tables/sample_efficiency.csv"), "se.csv").rows[0][5]);
  };
  const double own = final_reward(600), scene = final_reward(0);
  EXPECT_LT(own, 0);
  EXPECT_NEAR(scene, own * 600 / 2500, 0.002);
  // Episodes longer than the stated maximum are refused, naming the file and line.
  o.max_episode_steps = 500;
  try {
    WriteReport(d.path() / "runs", d.path() / "report", o);
    ADD_FAILURE() << "accepted 600-step episodes with a 500-step maximum";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("episodes.csv:2: column 'length': expected an integer in [1, 500]"),
              std::string::npos) << e.what();
  }
}

TEST(Report, TheManifestsEpisodeCapWinsOverTheScenes) {
  TestDir d;
  ShortEpisodeRun(d.path() / "runs");
  ReportOptions o = Options();
  o.gnuplot.render = false;
  o.max_episode_steps = 600;
  WriteReport(d.path() / "runs", d.path() / "told", o);
  // The same runs with the cap in the manifest and no option: the same tables, not the scene's
  // 2500 (which would count every 600-step truncation a success).
  const fs::path manifest = d.path() / "runs/xpbd-ppo-seed1/manifest.json";
  std::string m = ReadFile(manifest);
  m.replace(m.find('{'), 1, "{\"max_episode_steps\": 600, ");
  WriteFileAtomic(manifest, m);
  o.max_episode_steps = 0;
  WriteReport(d.path() / "runs", d.path() / "manifest", o);
  for (const char* t : {"tables/sample_efficiency.csv", "tables/training.csv"}) {
    EXPECT_EQ(ReadFile(d.path() / "told" / t), ReadFile(d.path() / "manifest" / t)) << t;
  }
  // Successes are the episodes shorter than 600 steps, not every one (all are under 2500).
  const Table episodes = ParseCsv(ReadFile(d.path() / "runs/xpbd-ppo-seed1/episodes.csv"), "episodes.csv");
  int shorter = 0;
  for (const auto& row : episodes.rows) shorter += std::stoi(row[3]) < 600;
  ASSERT_GT(shorter, 0);
  ASSERT_LT(shorter, static_cast<int>(episodes.rows.size()));
  const Table training = ParseCsv(ReadFile(d.path() / "manifest/tables/training.csv"), "training.csv");
  EXPECT_EQ(training.rows[0][1], std::to_string(shorter));
}

TEST(Report, TrainingTableCountsSuccessesAndTheLateDiscriminator) {
  TestDir d;
  FakeRunsOptions f;
  f.backends = {"xpbd"};
  f.seeds = 1;
  f.steps = 10000;
  f.frames = false;
  WriteFakeRuns(d.path() / "runs", f);
  // Episodes ending before the 2500-step cap succeeded: at 3000 and at 8400 steps (the last
  // quarter is after 7500: episodes at 8000 and 8400, one success).
  const std::string episodes =
      "step,episode,return,length,reward_extrinsic,reward_gail\n2500,1,-200,2500,-200,0\n"
      "3000,2,-10,500,-10,0\n5500,3,-200,2500,-200,0\n8000,4,-200,2500,-200,0\n8400,5,-5,400,-5,0\n";
  WriteFileAtomic(d.path() / "runs/xpbd-gail-seed1/episodes.csv", episodes);
  std::string updates = ReadFile(d.path() / "runs/xpbd-gail-seed1/updates.csv");
  updates = updates.substr(0, updates.find('\n') + 1);  // the header only
  for (const char* row : {"2000,1,2000,0,0,0,0,0,0,0,0,1,0,0.1,0.5,0,0,", "4000,2,2000,0,0,0,0,0,0,0,0,1,0,0.2,0.5,0,0,",
                          "8000,3,2000,0,0,0,0,0,0,0,0,1,0,0.9,0.8,0,0,", "9000,4,2000,0,0,0,0,0,0,0,0,1,0,0.7,0.6,0,0,"}) {
    updates += std::string(row) + "\n";
  }
  WriteFileAtomic(d.path() / "runs/xpbd-gail-seed1/updates.csv", updates);
  ReportOptions o = Options();
  o.gnuplot.render = false;
  WriteReport(d.path() / "runs", d.path() / "report", o);
  const Table t = ParseCsv(ReadFile(d.path() / "report/tables/training.csv"), "training.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0], (std::vector<std::string>{"xpbd-gail-seed1", "2", "3.0k", "0.500", "0.80 / 0.70"}));
  EXPECT_EQ(t.rows[1][0], "xpbd-ppo-seed1");
  EXPECT_EQ(t.rows[1][4], "");  // PPO has no discriminator
}

TEST(Report, BadInputIsRefused) {
  TestDir d;
  SmallRuns(d.path() / "runs");
  WriteFileAtomic(d.path() / "runs/simbody-ppo-seed2/evaluation-xpbd.json", "{\"backend\": 3}");
  try {
    WriteReport(d.path() / "runs", d.path() / "report", Options());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("simbody-ppo-seed2/evaluation-xpbd.json: key 'backend'"),
              std::string::npos)
        << e.what();
  }
  ReportOptions o = Options();
  o.scene = d.path() / "no-scene.yaml";
  EXPECT_THROW(WriteReport(d.path() / "runs", d.path() / "report", o), Error);
}

}  // namespace
}  // namespace rb

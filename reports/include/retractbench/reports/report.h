#pragma once
// `retractbench report RUNS_DIR --out DIR`: collects training run folders into a report that
// regenerates the paper's figures and tables (docs/reports.md describes every file).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "retractbench/reports/bootstrap.h"
#include "retractbench/reports/gnuplot.h"
#include "retractbench/reports/learning_curves.h"

namespace rb {

// The paper's average tumour exposure (Pore et al. 2021, Sec. V).
struct PaperAte {
  double simulation = 0, real = 0;
};

struct ReportOptions {
  // Scene file for the fat outline and the evaluation grid.
  std::filesystem::path scene = "data/scenes/phantom-v1.yaml";
  // The evaluation grid, if a suite overrode the scene's (0: the scene's nx x ny).
  int grid_nx = 0, grid_ny = 0;
  // The longest episode, if a suite overrode the scene's task.max_steps (0: the scene's), for
  // runs whose manifest does not record its own max_episode_steps (which wins); the learning
  // curves divide returns by it and the training table counts shorter episodes as successes.
  std::int64_t max_episode_steps = 0;
  CurveOptions curves;  // 50 bins over the training steps
  // Normalised-reward levels of the sample-efficiency table (docs/reports.md): -0.5, grasping
  // (an episode that never grasps scores below -0.5); -0.05, retracting (an episode that ends
  // at p_T, or grasps early and holds the tip within about 1 cm of it).
  std::vector<double> reward_levels = {-0.5, -0.05};
  // Separation steps are measured for every other algorithm against this one.
  std::string baseline_algo = "ppo";
  // ... when its mean curve exceeds the baseline's max over seeds by more than this (5 % of the
  // reward range): without a margin, two flat curves at the start of training "separate" as
  // soon as one is a hair above the other.
  double separation_margin = 0.05;
  BootstrapOptions bootstrap;  // 10,000 resamples, seed 2021, 95 %
  std::map<std::string, PaperAte> paper_ate = {{"ppo", {0.33, 0.38}}, {"gail", {0.84, 0.90}}};
  GnuplotOptions gnuplot;
  std::string title = "retractbench report";
  // Also copy every input the report read (manifest.json, config.yaml, episodes.csv,
  // updates.csv, evaluation-*.json, policy_field.csv, timing.csv, and frames/montage.png of the
  // runs whose frames the report shows; never checkpoints) to DIR/runs/<run>/, so the report can
  // be regenerated from itself and every number traced to a run's file.
  bool copy_runs = false;

  bool IsValid(std::string* why) const;
};

struct ReportSummary {
  int runs = 0;
  std::vector<std::string> files;     // in the output folder afterwards, relative, sorted
  std::vector<std::string> warnings;  // e.g. unfinished runs, missing evaluations
  std::filesystem::path index;        // DIR/index.html
};

// Reads every run folder of `runs_dir` and writes the report into `out_dir` (created if
// needed). Deterministic: the same runs give byte-identical files (PNG/PDF metadata aside).
// Throws rb::Error naming the file and line or key for missing or malformed input.
ReportSummary WriteReport(const std::filesystem::path& runs_dir,
                          const std::filesystem::path& out_dir, const ReportOptions& options);

}  // namespace rb

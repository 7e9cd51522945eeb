#include <iostream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "commands/commands.h"
#include "retractbench/reports/report.h"
#include "retractbench/task/evaluation.h"

namespace rb {

// `report RUNS_DIR --out DIR`: the paper's figures and tables from run folders
// (docs/reports.md). Reads files only, so it also works on runs copied from a cluster.
void AddReportCommand(CLI::App& app) {
  struct Options {
    std::string runs, out, scene, grid;
    int bins = 50, resamples = 10000, episode_steps = 0;
    std::uint64_t bootstrap_seed = 2021;
    bool json = false, no_render = false, copy_runs = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("report", "Write figures and tables from training run folders");
  cmd->add_option("RUNS_DIR", opt->runs, "Folder of run folders (<backend>-<algo>-seed<N>/)")
      ->required();
  cmd->add_option("--out", opt->out, "Report folder (created; files in it are replaced)")->required()->check(WritableDirectory());
  cmd->add_option("--scene", opt->scene, "Scene file for the fat outline (default: the shipped one)");
  cmd->add_option("--grid", opt->grid, "NXxNY evaluation grid, if not the scene's (e.g. 7x7)");
  cmd->add_option("--episode-steps", opt->episode_steps,
                  "Longest episode of runs whose manifest does not record max_episode_steps, if a suite overrode the scene's task.max_steps (0: the scene's)")
      ->capture_default_str()->check(CLI::Range(0, 1000000000));
  cmd->add_option("--bins", opt->bins, "Step bins of the learning curves")
      ->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_option("--resamples", opt->resamples, "Bootstrap resamples")
      ->capture_default_str()->check(CLI::Range(1, 10000000));
  cmd->add_option("--bootstrap-seed", opt->bootstrap_seed, "Bootstrap seed")->capture_default_str();
  cmd->add_flag("--no-render", opt->no_render, "Write data and gnuplot scripts, do not run gnuplot");
  cmd->add_flag("--copy-runs", opt->copy_runs, "Also copy the run files the report read (no checkpoints) to DIR/runs/");
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
    ReportOptions o;
    o.scene = opt->scene.empty() ? DefaultScenePath() : std::filesystem::path(opt->scene);
    o.curves.bins = opt->bins;
    o.max_episode_steps = opt->episode_steps;
    if (!opt->grid.empty()) std::tie(o.grid_nx, o.grid_ny) = ParseGridSize(opt->grid, "--grid");
    o.bootstrap.resamples = opt->resamples;
    o.bootstrap.seed = opt->bootstrap_seed;
    o.gnuplot.render = !opt->no_render;
    o.copy_runs = opt->copy_runs;
    const ReportSummary s = WriteReport(opt->runs, opt->out, o);
    for (const std::string& w : s.warnings) std::cerr << "retractbench report: warning: " << w << "\n";
    if (opt->json) {
      std::cout << nlohmann::json{{"runs", s.runs}, {"index", s.index.string()},
                                  {"files", s.files}, {"warnings", s.warnings}}
                       .dump()
                << "\n";
    } else {
      std::cout << "report of " << s.runs << " runs: " << s.index.string() << "\n";
    }
  });
}

}  // namespace rb

#include <filesystem>
#include <unistd.h>

#include <iostream>
#include <thread>

#include "commands/commands.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/dir_lock.h"
#include "retractbench/common/error.h"
#include "retractbench/demos/demo_file.h"
#include "retractbench/reports/report.h"
#include "retractbench/runner/executor.h"
#include "retractbench/runner/job.h"
#include "retractbench/suite/train_run.h"
#include "retractbench/task/retraction_environment.h"

namespace rb {
namespace {

// Env steps/s of a short PPO training on the suite's first backend: the basis of the wall-time
// estimate printed before a run. Early training moves freely more than late training grasps,
// so the estimate is optimistic; docs/PERFORMANCE.md records measured totals.
double MeasureThroughput(const SuiteConfig& suite) {
  const Scene scene = suite.LoadSuiteScene();
  const auto env = MakeRetractionEnvironment(scene, suite.backends[0]);
  TrainOptions o = suite.algorithms[0].options;
  o.max_steps = 20'000;
  o.gail.enabled = false;
  o.behavioral_cloning.enabled = false;
  o.extrinsic.enabled = true;
  const auto dir = std::filesystem::temp_directory_path() / ("rb-estimate-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  const double rate = Train(o, *env, nullptr, dir).env_steps_per_s;
  std::filesystem::remove_all(dir);
  return rate;
}

}  // namespace

void AddRunCommand(CLI::App& app) {
  struct Options {
    std::string preset = "quick", out = "runs/quick", executor = "local", partition;
    int jobs = 0;
    bool no_estimate = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("run", "Run a benchmark suite: train, evaluate, report");
  cmd->add_option("--preset", opt->preset, "quick | paper | a suite YAML file")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output folder (runs/ and report/ inside)")->capture_default_str()->check(WritableDirectory());
  cmd->add_option("--executor", opt->executor, "local | slurm")->capture_default_str();
  cmd->add_option("--jobs", opt->jobs, "Local workers (default: one per core)")->check(CLI::Range(0, 1024));
  cmd->add_option("--partition", opt->partition, "Slurm partition (default: the cluster's)");
  cmd->add_flag("--no-estimate", opt->no_estimate, "Skip the throughput measurement before the run");
  cmd->callback([opt] {
    if (opt->executor != "local" && opt->executor != "slurm") {
      throw Error("--executor: expected local or slurm, got '" + opt->executor + "'");
    }
    const SuiteConfig suite = LoadSuite(SuitePath(opt->preset));
    // The demonstrations are read now: a missing or bad file would otherwise fail only inside
    // the first GAIL job, after other jobs had run.
    for (const SuiteAlgorithm& a : suite.algorithms) {
      if (UsesDemonstrations(a.options)) {
        LoadDemonstrations(suite.demos_path, suite.LoadSuiteScene());
        break;
      }
    }
    // Grasped starts read their variant's demonstrations (the suite's or its own).
    for (const SuiteAlgorithm& a : suite.algorithms) {
      if (a.task.grasped_start_share && GraspedStartsOf(ReadDemoSet(a.demos_path, suite.LoadSuiteScene(a))).empty()) {
        throw Error(a.demos_path.string() + ": variant '" + a.name + "': task.grasped_start_share needs "
                    "demonstrations that grasp; no episode of the file does");
      }
    }
    const std::filesystem::path out = opt->out, runs = out / "runs";
    const DirLock lock(out);  // one `run` per output folder
    std::filesystem::create_directories(runs);
    WriteFileAtomic(out / "suite.yaml", ReadFile(suite.source));
    const size_t total = suite.Jobs().size();
    size_t done = 0;
    for (const SuiteJob& j : suite.Jobs()) done += JobDone(runs, j);
    const int workers = opt->jobs > 0 ? opt->jobs : std::max(1u, std::thread::hardware_concurrency());
    std::cerr << "run: suite '" << suite.name << "' (" << suite.source.string() << "): " << total
              << " jobs x " << suite.steps << " steps, " << done << " already done\n";
    if (!opt->no_estimate && done < total) {
      const double rate = MeasureThroughput(suite);
      std::cerr << "run: measured " << static_cast<long long>(rate)
                << " env steps/s per job; expected wall time about "
                << static_cast<long long>(ExpectedSeconds(suite, rate, workers) * (total - done) / total)
                << " s for training on " << workers << " workers (optimistic: grasped steps are slower)\n";
    }
    ExecutorOptions eo;
    eo.jobs = opt->jobs;
    eo.slurm_partition = opt->partition;
    if (opt->executor == "local") {
      RunLocal(suite, runs, eo);
      ReportOptions ro;
      ro.scene = suite.scene_path;
      ro.grid_nx = suite.evaluation.nx;
      ro.grid_ny = suite.evaluation.ny;
      ro.max_episode_steps = suite.episode_steps;
      const ReportSummary s = WriteReport(runs, out / "report", ro);
      for (const std::string& w : s.warnings) std::cerr << "run: report warning: " << w << "\n";
    } else {
      RunSlurm(suite, runs, eo,
               {"report", runs.string(), "--out", (out / "report").string(), "--scene",
                suite.scene_path.string(), "--grid",
                std::to_string(suite.evaluation.nx) + "x" + std::to_string(suite.evaluation.ny),
                "--episode-steps", std::to_string(suite.episode_steps)});
    }
    std::cerr << "run: all " << total << " jobs done in " << runs.string() << "; report: "
              << (out / "report" / "index.html").string() << "\n";
  });
}

}  // namespace rb

#include <iostream>

#include "commands/commands.h"
#include "retractbench/common/dir_lock.h"
#include "retractbench/common/error.h"
#include "retractbench/runner/job.h"

namespace rb {

// `job`: one suite job, as the executors start it (a process per job). Not for everyday use,
// but safe to run by hand: a finished job is skipped, a killed one resumes.
void AddJobCommand(CLI::App& app) {
  struct Options {
    std::string suite, job, runs;
    int index = -1;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("job", "Run one job of a suite (used by the executors)");
  cmd->add_option("--suite", opt->suite, "Suite YAML")->required();
  cmd->add_option("--job", opt->job, "Job name, e.g. xpbd-ppo-seed0");
  cmd->add_option("--index", opt->index, "Job index (a Slurm array task id)");
  cmd->add_option("--runs", opt->runs, "Folder of run folders")->required()->check(WritableDirectory());
  cmd->callback([opt] {
    const SuiteConfig suite = LoadSuite(opt->suite);
    const std::vector<SuiteJob> jobs = suite.Jobs();
    const SuiteJob* job = nullptr;
    if (opt->index >= 0) {
      if (opt->index >= static_cast<int>(jobs.size())) {
        throw Error("--index: expected 0.." + std::to_string(jobs.size() - 1) + ", got " +
                    std::to_string(opt->index));
      }
      job = &jobs[opt->index];
    } else {
      for (const SuiteJob& j : jobs) {
        if (j.name() == opt->job) job = &j;
      }
      if (!job) throw Error("--job: no job '" + opt->job + "' in " + opt->suite);
    }
    const DirLock lock(JobDir(opt->runs, *job));  // one process per job folder
    std::cerr << "job " << job->name() << ": start\n";
    const JobOutcome o = RunJob(suite, *job, opt->runs);
    std::cerr << "job " << job->name() << (o.skipped ? ": already done\n" : ": done\n");
  });
}

}  // namespace rb

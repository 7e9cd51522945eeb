#include <array>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/runner/executor.h"
#include "retractbench/runner/job.h"
#include "retractbench/common/validate.h"

namespace rb {
namespace {

// Runs a shell command and returns its stdout; throws with the command on failure.
std::string Capture(const std::string& cmd) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((cmd + " 2>&1").c_str(), "r"), pclose);
  if (!pipe) throw Error("cannot run: " + cmd);
  std::string out;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  const int status = pclose(pipe.release());
  if (status != 0) throw Error("slurm: '" + cmd + "' failed:\n" + out);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

void RunSlurm(const SuiteConfig& suite, const std::filesystem::path& runs_dir_in,
              const ExecutorOptions& options, const std::vector<std::string>& report_command) {
  CheckValid(suite, suite.source.string());
  CheckValid(options, "run");
  const std::filesystem::path runs_dir = std::filesystem::absolute(runs_dir_in);
  const std::filesystem::path exe =
      options.executable.empty() ? std::filesystem::read_symlink("/proc/self/exe") : options.executable;
  const std::vector<SuiteJob> jobs = suite.Jobs();
  const std::filesystem::path dir = runs_dir / "slurm";
  std::filesystem::create_directories(dir);
  const std::string partition =
      options.slurm_partition.empty() ? "" : "#SBATCH --partition=" + options.slurm_partition + "\n";

  // The scripts are kept in RUNS_DIR/slurm/ so that a user can read and resubmit them.
  // (Streams rather than string '+': GCC 12 warns falsely on long '+' chains, -Wrestrict.)
  const std::filesystem::path array = dir / "array.sh";
  std::ostringstream a;
  a << "#!/bin/sh\n"
    << "#SBATCH --job-name=retractbench-" << suite.name << "\n"
    << "#SBATCH --array=0-" << jobs.size() - 1 << "\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --output=" << (dir / "job-%a.log").string() << "\n"
    << partition << "exec " << Quote(exe.string()) << " job --suite "
    << Quote(std::filesystem::absolute(suite.source).string())
    << " --index \"$SLURM_ARRAY_TASK_ID\" --runs " << Quote(runs_dir.string()) << "\n";
  WriteFileAtomic(array, a.str());
  std::ostringstream r;
  r << "#!/bin/sh\n"
    << "#SBATCH --job-name=retractbench-" << suite.name << "-report\n"
    << "#SBATCH --output=" << (dir / "report.log").string() << "\n"
    << partition << "exec " << Quote(exe.string());
  for (const std::string& arg : report_command) r << " " << Quote(arg);
  r << "\n";
  const std::filesystem::path report = dir / "report.sh";
  WriteFileAtomic(report, r.str());

  const std::string array_id = Capture("sbatch --parsable " + Quote(array.string()));
  const std::string report_id =
      Capture("sbatch --parsable --dependency=afterany:" + array_id + " " + Quote(report.string()));
  std::cerr << "run: submitted array job " << array_id << " (" << jobs.size()
            << " tasks) and report job " << report_id << "\n";

  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  for (;;) {
    const std::string queued = Capture("squeue -h -o %i -j " + array_id + "," + report_id + " || true");
    if (queued.empty()) break;
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last).count() >= options.progress_interval_s) {
      last = now;
      size_t done = 0;
      for (const SuiteJob& j : jobs) done += JobDone(runs_dir, j);
      std::cerr << "run: " << done << "/" << jobs.size() << " done (slurm)\n";
      for (const SuiteJob& j : jobs) {
        const JobProgress p = ReadProgress(runs_dir, j);
        if (!p.done) {
          std::cerr << ProgressLine(suite, j, p, 0, std::chrono::duration<double>(now - t0).count())
                    << "\n";
        }
      }
    }
  }
  std::string failed;
  for (const SuiteJob& j : jobs) {
    if (!JobDone(runs_dir, j)) failed += "\n  " + j.name();
  }
  if (!failed.empty()) throw Error("slurm: jobs did not finish (logs in " + dir.string() + "):" + failed);
}

}  // namespace rb

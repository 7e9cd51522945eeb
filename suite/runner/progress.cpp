#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <sstream>

#include "retractbench/common/csv.h"
#include "retractbench/common/error.h"
#include "retractbench/runner/executor.h"
#include "retractbench/runner/job.h"

namespace rb {
namespace {

struct CsvTail {
  long long step = 0;
  double mean_return = NAN;  // of the last 20 episodes
};

// episodes.csv: step,episode,return,... — the last step and the mean of the last 20 returns.
CsvTail ReadTail(const std::filesystem::path& file) {
  CsvTail t;
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  CsvReader csv(text.str(), file.string());
  std::deque<double> last;
  try {
    if (!csv.Next()) return t;  // header (or nothing written yet)
    while (csv.Next()) {
      if (csv.fields().size() < 3) continue;  // a row being written
      try {
        t.step = csv.Integer(0, 0, INT64_MAX);
        last.push_back(csv.Number(2));
      } catch (const Error&) {
        continue;  // a row being written
      }
      if (last.size() > 20) last.pop_front();
    }
  } catch (const Error&) {
    // A row being written can cut a quoted field: the rows before it still count.
  }
  if (!last.empty()) {
    double sum = 0;
    for (double r : last) sum += r;
    t.mean_return = sum / last.size();
  }
  return t;
}

}  // namespace

JobProgress ReadProgress(const std::filesystem::path& runs_dir, const SuiteJob& job) {
  JobProgress p;
  p.done = JobDone(runs_dir, job);
  const CsvTail t = ReadTail(JobDir(runs_dir, job) / "episodes.csv");
  p.step = t.step;
  p.mean_return = t.mean_return;
  return p;
}

std::string ProgressLine(const SuiteConfig& suite, const SuiteJob& job, const JobProgress& t,
                         long long start_step, double elapsed_s) {
  char buf[256];
  if (t.done) {
    std::snprintf(buf, sizeof buf, "  %-28s done", job.name().c_str());
    return buf;
  }
  // A resumed job first cuts episodes.csv back to its checkpoint, below the start_step read at
  // launch: no rate (0, ETA unknown) until it is past start_step again.
  const long long since = t.step - start_step;
  const double rate = elapsed_s > 0 && since > 0 ? since / elapsed_s : 0;
  char eta[32] = "     ?";  // unknown until the job has a rate
  if (rate > 0) std::snprintf(eta, sizeof eta, "%6.0f", (suite.steps - t.step) / rate);
  std::snprintf(buf, sizeof buf, "  %-28s %9lld/%lld steps  %7.0f steps/s  ETA %s s  mean return %8.2f",
                job.name().c_str(), t.step, suite.steps, rate, eta, t.mean_return);
  return buf;
}

double ExpectedSeconds(const SuiteConfig& suite, double steps_per_s, int workers) {
  const double jobs = static_cast<double>(suite.Jobs().size());
  const double waves = std::ceil(jobs / std::max(1, workers));
  return waves * suite.steps / std::max(steps_per_s, 1e-9);
}

}  // namespace rb

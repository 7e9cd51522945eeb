// make_fake_runs RUNS_DIR [--steps N] [--seeds N] [--no-frames]: writes a synthetic RUNS_DIR
// with the suite's layout (tests/support/include/retractbench/testing/fake_runs.h), for looking at
// `retractbench report` output before real runs exist.
#include <cstring>
#include <iostream>
#include <string>

#include "retractbench/common/error.h"
#include "retractbench/testing/fake_runs.h"

int main(int argc, char** argv) {
  rb::FakeRunsOptions options;
  std::string dir;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--steps" && i + 1 < argc) {
        options.steps = std::stoll(argv[++i]);
      } else if (a == "--seeds" && i + 1 < argc) {
        options.seeds = std::stoi(argv[++i]);
      } else if (a == "--no-frames") {
        options.frames = false;
      } else if (dir.empty() && a[0] != '-') {
        dir = a;
      } else {
        throw rb::Error("unknown argument '" + a + "'");
      }
    }
    if (dir.empty()) throw rb::Error("usage: make_fake_runs RUNS_DIR [--steps N] [--seeds N] [--no-frames]");
    rb::WriteFakeRuns(dir, options);
  } catch (const std::exception& e) {
    std::cerr << "make_fake_runs: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

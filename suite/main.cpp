// retractbench: the command line. Thin by design: every command lives in commands/ and calls the
// libraries; errors from bad input end with a message and exit code 2, never a crash.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "commands/commands.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/common/error.h"

int main(int argc, char** argv) {
  rb::TuneMallocForTraining();  // training throughput depends on it (algorithms/train.h)
  CLI::App app{"retractbench: a benchmark for learning autonomous soft-tissue retraction"};
  app.require_subcommand(1);
  rb::AddEpisodeCommand(app);
  rb::AddBenchCommand(app);
  rb::AddRunCommand(app);
  rb::AddRenderCommand(app);
  rb::AddTrainCommand(app);
  rb::AddEvalCommand(app);
  rb::AddDemosCommand(app);
  rb::AddJobCommand(app);
  rb::AddCompareBackendsCommand(app);
  rb::AddReportCommand(app);
  rb::AddCalibrateCommand(app);
  rb::AddPolicyFieldCommand(app);
  rb::AddDiagnoseCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is a ParseError with code 0; every bad option is bad input, status 2 like the rest
    // (CLI11's own codes, 105 and up, would read as crashes to a caller).
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const rb::Error& e) {
    std::cerr << "retractbench: error: " << e.what() << "\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that cannot be read or written (its message names the path).
    std::cerr << "retractbench: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "retractbench: internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}

#pragma once
// Each subcommand of `retractbench` registers itself on the CLI11 app. Commands parse options,
// call the libraries and print; --json prints one JSON object on stdout, logs go to stderr.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <string>

#include "retractbench/backends/scene.h"
#include "retractbench/backends/tissue.h"
#include "retractbench/task/policies.h"

namespace rb {

void AddEpisodeCommand(CLI::App& app);
void AddBenchCommand(CLI::App& app);
void AddRunCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddTrainCommand(CLI::App& app);
void AddEvalCommand(CLI::App& app);
void AddDemosCommand(CLI::App& app);
void AddJobCommand(CLI::App& app);
void AddCompareBackendsCommand(CLI::App& app);
void AddReportCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);  // calibrate and phantom synthesize
void AddPolicyFieldCommand(CLI::App& app);  // a trained policy's expected motion
void AddDiagnoseCommand(CLI::App& app);     // diagnose value-line | pulling

// --scene / --parameters values; empty means the shipped default.
Scene SceneFromOption(const std::string& path);
Parameters ParametersFromOption(const std::string& backend, const std::string& path);

// `scene` with the task options (observation units, step, slip strain) a trained policy's run
// folder records in its manifest, if `policy` is one, so it runs as it was trained.
Scene SceneForPolicy(Scene scene, const std::string& policy);
// A scripted policy by name, or a trained policy from a run folder.
std::unique_ptr<TaskPolicy> MakePolicyFromOption(const std::string& policy, bool greedy);

// CLI11 checks of output options, run before any work (common/atomic_file.h): the folder is
// created and written to once; a failure is an option error (status 2).
CLI::Validator WritableDirectory();
CLI::Validator WritableFile();

// "x,y,z" in mm -> metres; throws rb::Error naming the option on bad input.
Eigen::Vector3d ParseMillimetres(const std::string& text, const std::string& option);

}  // namespace rb

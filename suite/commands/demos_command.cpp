// `retractbench demos generate|import|inspect`: demonstrations for GAIL (docs/formats.md,
// "Demonstrations").
#include <iostream>
#include <sstream>

#include "commands/commands.h"
#include "retractbench/common/error.h"
#include "retractbench/demos/dvrk_import.h"
#include "retractbench/demos/generate.h"
#include "retractbench/demos/inspect.h"
#include "retractbench/demos/mlagents_import.h"

namespace rb {
namespace {

void AddGenerate(CLI::App& demos) {
  struct Options {
    int count = 35;
    std::uint64_t seed = 1;
    std::string backend = "xpbd", out, scene, params;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = demos.add_subcommand("generate", "Record the human-like scripted expert");
  cmd->add_option("--count", opt->count, "Episodes")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed of starts and the expert's choices")->capture_default_str();
  cmd->add_option("--backend", opt->backend, "Tissue backend")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output demonstration CSV")->required()->check(WritableFile());
  cmd->add_option("--scene", opt->scene, "Scene YAML (default data/scenes/phantom-v1.yaml)");
  cmd->add_option("--parameters", opt->params, "Backend parameter YAML (default data/calibration/B.yaml)");
  cmd->callback([opt] {
    const Scene scene = SceneFromOption(opt->scene);
    RetractionTask task(scene, MakeBackend(opt->backend, scene, ParametersFromOption(opt->backend, opt->params)));
    GenerateOptions options;
    options.count = opt->count;
    options.seed = opt->seed;
    // The command that regenerates the file, without its output path (so copies compare equal).
    std::ostringstream generator;
    generator << "retractbench demos generate --count " << opt->count << " --seed " << opt->seed
              << " --backend " << opt->backend;
    if (!opt->scene.empty()) generator << " --scene " << opt->scene;
    if (!opt->params.empty()) generator << " --parameters " << opt->params;
    GenerateReport report;
    const DemoSet demos = GenerateDemos(task, options, generator.str(), &report);
    WriteDemoSet(opt->out, demos);
    std::cerr << "demos generate: " << demos.episodes.size() << " episodes, " << demos.num_steps()
              << " steps (" << report.redrawn << " redrawn) -> " << opt->out << "\n";
  });
}

void AddImport(CLI::App& demos) {
  CLI::App* import = demos.add_subcommand("import", "Import recorded demonstrations: dvrk | mlagents");
  import->require_subcommand(1);

  struct DvrkOptions {
    std::vector<std::string> csv;
    std::string registration, out, backend = "xpbd", scene, params;
    double step_s = 0;
    bool json = false;
  };
  auto d = std::make_shared<DvrkOptions>();
  CLI::App* dvrk = import->add_subcommand("dvrk", "dVRK PSM recordings (tip positions or joint values), one episode per CSV");
  dvrk->add_option("--csv", d->csv, "Recording CSV (repeat for more episodes)")->required();
  dvrk->add_option("--registration", d->registration, "Registration YAML (PSM base to scene frame)")->required();
  dvrk->add_option("--out", d->out, "Output demonstration CSV")->required()->check(WritableFile());
  dvrk->add_option("--backend", d->backend, "Tissue backend for the replay")->capture_default_str();
  dvrk->add_option("--step-s", d->step_s, "Recording time per task step, s (default: the backend's step)");
  dvrk->add_option("--scene", d->scene, "Scene YAML (default data/scenes/phantom-v1.yaml)");
  dvrk->add_option("--parameters", d->params, "Backend parameter YAML (default data/calibration/B.yaml)");
  dvrk->add_flag("--json", d->json, "Print one JSON object on stdout");
  dvrk->callback([d] {
    const Scene scene = SceneFromOption(d->scene);
    const Registration registration = LoadRegistration(d->registration);
    std::vector<DvrkRecording> recordings;  // all read first: a bad file writes nothing
    for (const std::string& f : d->csv) recordings.push_back(ReadDvrkCsv(f, registration));
    RetractionTask task(scene, MakeBackend(d->backend, scene, ParametersFromOption(d->backend, d->params)));
    DvrkImportOptions options;
    options.step_s = d->step_s;
    DemoSet demos;
    demos.metadata = {scene.name, "dvrk", "retractbench demos import dvrk", d->backend, "", {}};
    nlohmann::json j = {{"out", d->out}, {"episodes", nlohmann::json::array()}};
    double worst = 0;
    for (std::size_t i = 0; i < recordings.size(); ++i) {
      DvrkImportResult r = ImportDvrk(task, recordings[i], options);
      worst = std::max(worst, r.track.max_deviation);
      nlohmann::json e = ToJson(r);
      e["csv"] = d->csv[i];
      j["episodes"].push_back(e);
      demos.episodes.push_back(std::move(r.episode));
      demos.metadata.extra.emplace_back("recording_" + std::to_string(i), d->csv[i]);
    }
    j["max_deviation_mm"] = worst * 1e3;
    demos.metadata.extra.emplace_back("max_deviation_mm", std::to_string(worst * 1e3));
    WriteDemoSet(d->out, demos);
    std::cout << (d->json ? j.dump() : j.dump(2)) << "\n";
  });

  struct MlOptions {
    std::string file, out, backend = "xpbd", scene, params;
    double units_per_m = 100;
    bool json = false;
  };
  auto m = std::make_shared<MlOptions>();
  CLI::App* ml = import->add_subcommand("mlagents", "Unity ML-Agents .demo file (Demonstration Recorder)");
  ml->add_option("file", m->file, ".demo file")->required();
  ml->add_option("--out", m->out, "Output demonstration CSV")->required()->check(WritableFile());
  ml->add_option("--backend", m->backend, "Tissue backend for the replay")->capture_default_str();
  ml->add_option("--units-per-m", m->units_per_m, "Observation length units per metre (100: cm)")->capture_default_str();
  ml->add_option("--scene", m->scene, "Scene YAML (default data/scenes/phantom-v1.yaml)");
  ml->add_option("--parameters", m->params, "Backend parameter YAML (default data/calibration/B.yaml)");
  ml->add_flag("--json", m->json, "Print one JSON object on stdout");
  ml->callback([m] {
    const Scene scene = SceneFromOption(m->scene);
    const MlAgentsDemo demo = ReadMlAgentsDemo(m->file);
    RetractionTask task(scene, MakeBackend(m->backend, scene, ParametersFromOption(m->backend, m->params)));
    MlAgentsImportOptions options;
    options.observation_units_per_m = m->units_per_m;
    MlAgentsImportReport report;
    const DemoSet demos = ImportMlAgents(task, demo, m->file, options, &report);
    WriteDemoSet(m->out, demos);
    nlohmann::json j = ToJson(report);
    j["out"] = m->out;
    std::cout << (m->json ? j.dump() : j.dump(2)) << "\n";
  });
}

void AddInspect(CLI::App& demos) {
  struct Options {
    std::string file, scene, png;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = demos.add_subcommand("inspect", "Validate a demonstration file and summarise it");
  cmd->add_option("file", opt->file, "Demonstration CSV")->required();
  cmd->add_option("--scene", opt->scene, "Scene YAML (default data/scenes/phantom-v1.yaml)");
  cmd->add_option("--png", opt->png, "Also write a top-view PNG of the paths")->check(WritableFile());
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
    const Scene scene = SceneFromOption(opt->scene);
    const DemoSet demos = ReadDemoSet(opt->file, scene);
    nlohmann::json j = ToJson(InspectDemos(demos, scene));
    j["file"] = opt->file;
    j["source"] = demos.metadata.source;
    if (!opt->png.empty()) {
      WriteTopViewPng(demos, scene, opt->png);
      j["png"] = opt->png;
    }
    std::cout << (opt->json ? j.dump() : j.dump(2)) << "\n";
  });
}

}  // namespace

void AddDemosCommand(CLI::App& app) {
  CLI::App* demos = app.add_subcommand("demos", "Demonstrations: generate, import, inspect");
  demos->require_subcommand(1);
  AddGenerate(*demos);
  AddImport(*demos);
  AddInspect(*demos);
}

}  // namespace rb

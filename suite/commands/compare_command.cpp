#include <filesystem>
#include <iostream>

#include "commands/commands.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/suite/compare_backends.h"

namespace rb {

void AddCompareBackendsCommand(CLI::App& app) {
  struct Options {
    std::string out = "compare-backends", scene;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("compare-backends",
                                     "One fixed protocol on every backend, side by side");
  cmd->add_option("--out", opt->out, "Output folder (CSV and Markdown)")->capture_default_str()->check(WritableDirectory());
  cmd->add_option("--scene", opt->scene, "Scene YAML");
  cmd->add_flag("--json", opt->json, "Print the summary as one JSON object on stdout");
  cmd->callback([opt] {
    const Scene scene = SceneFromOption(opt->scene);
    const auto c = CompareBackends(scene, BackendNames());
    const std::filesystem::path out = opt->out;
    WriteFileAtomic(out / "compare-backends.csv", ToCsv(c));
    WriteFileAtomic(out / "compare-backends.md", ToMarkdown(c));
    const nlohmann::json j = ToJson(c);
    WriteFileAtomic(out / "compare-backends.json", j.dump(2) + "\n");
    if (opt->json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << ToMarkdown(c);
    }
    std::cerr << "wrote " << (out / "compare-backends.{csv,md,json}").string() << "\n";
  });
}

}  // namespace rb

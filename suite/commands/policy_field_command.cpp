#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands/commands.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/reports/csv.h"
#include "retractbench/reports/figures.h"
#include "retractbench/reports/runs.h"
#include "retractbench/task/policy_field.h"

namespace rb {

// `policy-field --run DIR --out DIR`: where a trained retraction policy moves the tip, gripper
// open and closed, on an x-z slice; CSV and a figure (e.g. whether a policy that has grasped
// heads for p_T from above the grasp, or falls back on its approach there).
void AddPolicyFieldCommand(CLI::App& app) {
  struct Options {
    std::string run, out, scene;
    double y_mm = 0, spacing_mm = 2.5;
    bool json = false, render = true;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "policy-field", "Map a trained policy's expected tip motion over an x-z slice (CSV + figure)");
  cmd->add_option("--run", opt->run, "Run folder (its latest checkpoint) or a checkpoint file")
      ->required();
  cmd->add_option("--out", opt->out, "Output folder: policy_field.csv and the figure")->required()->check(WritableDirectory());
  cmd->add_option("--y", opt->y_mm, "The slice's y, mm")->capture_default_str();
  cmd->add_option("--spacing", opt->spacing_mm, "Grid spacing, mm")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 50.0));
  cmd->add_option("--scene", opt->scene, "Scene YAML (default data/scenes/phantom-v1.yaml)");
  cmd->add_flag("!--no-render", opt->render, "Write the gnuplot script and data, do not run gnuplot");
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
    const Scene scene = SceneForPolicy(SceneFromOption(opt->scene), opt->run);
    const Policy policy = Policy::Load(opt->run);
    PolicyFieldOptions o;
    o.y = opt->y_mm * 1e-3;
    o.spacing = opt->spacing_mm * 1e-3;
    const std::vector<PolicyFieldPoint> field = ComputePolicyField(policy, scene, o);

    const std::filesystem::path out = opt->out;
    std::filesystem::create_directories(out);
    const std::string csv = PolicyFieldCsv(field);
    WriteFileAtomic(out / "policy_field.csv", csv);
    // The figure's outlines from the scene file, as the report draws them.
    FieldSlice slice = FieldSliceOf(LoadSceneOutline(scene.source), opt->y_mm);
    slice.x_min = o.x_min * 1e3;
    slice.x_max = o.x_max * 1e3;
    slice.z_min = o.z_min * 1e3;
    slice.z_max = o.z_max * 1e3;
    GnuplotOptions g;
    g.render = opt->render;
    const std::string title = "Policy field of " + opt->run + " at y = " + FormatNumber(opt->y_mm) + " mm";
    RenderFigure(PolicyFieldFigure("policy_field", title, csv, slice), out, g);

    // Summary as the report counts it: how often the expected motion heads for the goal.
    const PolicyFieldRecord summary = ReadPolicyField(out / "policy_field.csv");
    const nlohmann::json j = {{"run", opt->run},
                              {"out", out.string()},
                              {"points", summary.points},
                              {"open", {{"toward_goal_fraction", summary.open_toward_goal}}},
                              {"grasped", {{"toward_goal_fraction", summary.grasped_toward_goal}}}};
    if (opt->json) {
      std::cout << j.dump() << "\n";
    } else {
      std::cout << j.dump(2) << "\n";
    }
  });
}

}  // namespace rb

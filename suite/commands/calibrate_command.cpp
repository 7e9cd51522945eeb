// `retractbench calibrate` (fit a backend's parameters to phantom measurements) and
// `retractbench phantom synthesize` (make the measurements with the independent FEM reference) and
// `retractbench phantom equilibria` (is the reference's answer unique along the protocol?);
// docs/calibration.md.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "commands/commands.h"
#include "retractbench/calibrate/calibrate.h"
#include "retractbench/calibrate/equilibria.h"
#include "retractbench/calibrate/phantom.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {
namespace {

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void AddCalibrate(CLI::App& app) {
  struct Options {
    std::string backend, measurements, out, scene, params, replay_out;
    CalibrationOptions defaults;
    int max_iterations = defaults.max_iterations, hold_steps = defaults.replay.hold_steps,
        search_evaluations = defaults.search_evaluations, grid_levels = defaults.grid_levels,
        max_hold_steps = defaults.replay.max_hold_steps;
    double occlusion_mm = defaults.occlusion_mm, equilibrium_mm_s = defaults.replay.equilibrium_speed_mm_s,
           relative_step = defaults.relative_step, max_cpu_seconds = defaults.max_cpu_seconds;
    int seed_hold_steps = defaults.seed_hold_steps;
    bool seed_on_equilibria = !defaults.seed_on_fixed_hold;
    bool json = false, fixed_substeps = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Fit a backend's parameters to phantom measurements (Ceres)");
  cmd->add_option("--backend", opt->backend, "Tissue backend")->required();
  cmd->add_option("--measurements", opt->measurements, "Phantom measurement CSV")->required();
  cmd->add_option("--out", opt->out, "Output parameter YAML")->required()->check(WritableFile());
  cmd->add_option("--parameters", opt->params, "Start parameters (default data/calibration/B.yaml)");
  cmd->add_option("--scene", opt->scene, "Scene YAML (default data/scenes/phantom-v1.yaml)");
  cmd->add_option("--max-iterations", opt->max_iterations, "Levenberg-Marquardt iterations")->capture_default_str()->check(CLI::Range(0, 100000));
  cmd->add_option("--grid-levels", opt->grid_levels, "Values per parameter of the coarse grid before the local searches (< 2: none)")->capture_default_str()->check(CLI::Range(0, 9));
  cmd->add_option("--search-evaluations", opt->search_evaluations, "Simulations of the compass search before Levenberg-Marquardt (0: none)")->capture_default_str()->check(CLI::Range(0, 100000));
  cmd->add_option("--hold-steps", opt->hold_steps, "Env steps held at each displacement (the fewest, with an equilibrium hold)")->capture_default_str()->check(CLI::Range(0, 100000));
  cmd->add_option("--equilibrium-mm-s", opt->equilibrium_mm_s, "Hold each displacement until every node is slower than this, mm/s (0: a fixed hold of --hold-steps)")->capture_default_str()->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--max-hold-steps", opt->max_hold_steps, "Cap on an equilibrium hold, env steps")->capture_default_str()->check(CLI::Range(0, 1000000));
  cmd->add_option("--relative-step", opt->relative_step, "Ceres's relative step of the central differences on the log-scaled parameters")->capture_default_str()->check(CLI::Range(1e-6, 0.5));
  cmd->add_option("--seed-hold-steps", opt->seed_hold_steps, "Fixed hold of the seed stages (grid, compass), env steps")->capture_default_str()->check(CLI::Range(0, 100000));
  cmd->add_flag("--seed-on-equilibria", opt->seed_on_equilibria, "Run the seed stages on the equilibrium hold too (slower)");
  cmd->add_option("--max-cpu-seconds", opt->max_cpu_seconds, "Levenberg-Marquardt stops after the iteration that passes this CPU time since the start, s (0: no limit)")->capture_default_str()->check(CLI::Range(0.0, 1e7));
  cmd->add_option("--occlusion-mm", opt->occlusion_mm, "Markers this close to the grasp point are hidden under the jaws (left out), mm")->capture_default_str()->check(CLI::Range(0.0, 100.0));
  cmd->add_flag("--fixed-substeps", opt->fixed_substeps, "Never raise substeps for a stiffer fit (the fit stays within the start's stable range)");
  cmd->add_option("--replay-out", opt->replay_out, "Also write the fitted backend's markers in the measurement format")->check(WritableFile());
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
    const Scene scene = SceneFromOption(opt->scene);
    const Parameters start = ParametersFromOption(opt->backend, opt->params);
    const PhantomMeasurements m = ReadMeasurements(opt->measurements);
    CheckAgainstScene(m, scene);  // before the fit, not after its first simulation
    CalibrationOptions options;
    options.max_iterations = opt->max_iterations;
    options.replay.hold_steps = opt->hold_steps;
    options.replay.equilibrium_speed_mm_s = opt->equilibrium_mm_s;
    options.replay.max_hold_steps = opt->max_hold_steps;
    options.relative_step = opt->relative_step;
    options.seed_hold_steps = opt->seed_hold_steps;
    options.seed_on_fixed_hold = !opt->seed_on_equilibria;
    options.max_cpu_seconds = opt->max_cpu_seconds;
    options.occlusion_mm = opt->occlusion_mm;
    options.search_evaluations = opt->search_evaluations;
    options.grid_levels = opt->grid_levels;
    options.auto_substeps = !opt->fixed_substeps;
    CheckValid(options, "calibrate");  // before the first simulation
    Parameters fitted = start;
    std::cerr << "calibrate: fitting " << opt->backend << " to " << opt->measurements << " ("
              << m.num_positions() << " marker positions)\n";
    const CalibrationReport r = Calibrate(opt->backend, scene, start, m, options, &fitted);
    std::ostringstream provenance;
    provenance << "retractbench calibrate --backend " << opt->backend << " --measurements "
               << opt->measurements;
    if (!opt->params.empty()) provenance << " --parameters " << opt->params;
    provenance << " (" << DescribeReplay(options.replay) << ", occlusion " << Fixed(opt->occlusion_mm, 1)
               << " mm): " << CalibrationSummary(r);
    WriteFileAtomic(opt->out, fitted.ToYaml(opt->backend, provenance.str()));
    if (!opt->replay_out.empty()) {
      const MarkerPositions x = SimulateProtocol(opt->backend, scene, fitted, m, options.replay);
      WriteMeasurements(opt->replay_out, WithSimulatedMarkers(m, x, opt->backend));
    }

    nlohmann::json j = CalibrationReportJson(r);
    j["measurements"] = opt->measurements;
    j["out"] = opt->out;
    if (opt->json) {
      std::cout << j.dump() << "\n";
      return;
    }
    std::cout << "backend " << r.backend << ": marker RMSE " << Fixed(r.before.overall_mm, 3) << " -> "
              << Fixed(r.after.overall_mm, 3) << " mm (rest " << Fixed(r.before.rest_mm, 3) << " -> "
              << Fixed(r.after.rest_mm, 3) << " mm), " << r.iterations << " iterations, "
              << r.simulations << " simulations, " << Fixed(r.seconds, 1) << " s, substeps " << r.substeps << "\n";
    for (size_t g = 0; g < r.after.per_grasp_mm.size(); ++g)
      std::cout << "  grasp " << g << " (" << Fixed(m.grasps[g].point.x() * 1e3, 0) << ", "
                << Fixed(m.grasps[g].point.y() * 1e3, 0) << ") mm: " << Fixed(r.before.per_grasp_mm[g], 3)
                << " -> " << Fixed(r.after.per_grasp_mm[g], 3) << " mm\n";
    for (const StageReport& s : r.stages)
      std::cout << "  stage " << s.name << ": " << s.simulations << " simulations, cost " << Fixed(s.cost_before, 1)
                << " -> " << Fixed(s.cost_after, 1) << " (" << Fixed(100 * s.share, 0) << " % of the gain), RMSE "
                << Fixed(s.rmse_after_mm, 3) << " mm\n";
    for (const FittedParameter& p : r.parameters)
      std::cout << "  " << p.name << ": " << p.before << " -> " << p.after << " +- " << p.std_dev << " " << p.unit << "\n";
    std::cout << "  " << r.termination << "\n  -> " << opt->out << "\n";
  });
}

void AddPhantomEquilibria(CLI::App& phantom) {
  struct Options {
    std::string backend, scene, params;
    std::vector<int> grasps;
    double youngs_kpa = 27.04, poisson = 0.4287, element_mm = 2.5, occlusion_mm = 6.0;
    int hold_steps = 60;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = phantom.add_subcommand(
      "equilibria", "Re-solve the FEM reference from a backend's deformed shape at every protocol step: is its equilibrium unique?");
  cmd->add_option("--backend", opt->backend, "Tissue backend")->required();
  cmd->add_option("--parameters", opt->params, "Backend parameters (default data/calibration/B.yaml)");
  cmd->add_option("--scene", opt->scene, "Scene YAML (default data/scenes/phantom-v1.yaml)");
  cmd->add_option("--grasp", opt->grasps, "Protocol grasp indices to check (repeatable; default all)");
  cmd->add_option("--youngs-kpa", opt->youngs_kpa, "Reference Young's modulus, kPa")->capture_default_str()->check(CLI::Range(1.0, 10000.0));
  cmd->add_option("--poisson", opt->poisson, "Reference Poisson ratio")->capture_default_str()->check(CLI::Range(0.0, 0.495));
  cmd->add_option("--element-mm", opt->element_mm, "Reference grid spacing, mm")->capture_default_str()->check(CLI::Range(0.5, 10.0));
  cmd->add_option("--hold-steps", opt->hold_steps, "Env steps the backend holds each displacement")->capture_default_str()->check(CLI::Range(0, 100000));
  cmd->add_option("--occlusion-mm", opt->occlusion_mm, "Markers this close to the grasp point are left out, mm")->capture_default_str()->check(CLI::Range(0.0, 100.0));
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
    const auto t0 = std::chrono::steady_clock::now();
    const Scene scene = SceneFromOption(opt->scene);
    std::unique_ptr<TissueBackend> backend = MakeBackend(opt->backend, scene, ParametersFromOption(opt->backend, opt->params));
    EquilibriumCheckOptions options;
    options.phantom.material.youngs_modulus = opt->youngs_kpa * 1e3;
    options.phantom.material.poisson_ratio = opt->poisson;
    options.phantom.element_size = opt->element_mm * 1e-3;
    options.replay.hold_steps = opt->hold_steps;
    options.occlusion_mm = opt->occlusion_mm;
    options.grasps = opt->grasps;
    const PhantomProtocol protocol = DefaultPhantomProtocol(scene);
    const std::vector<EquilibriumComparison> rows = CompareEquilibria(scene, protocol, *backend, options);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (opt->json) {
      nlohmann::json j = {{"backend", opt->backend}, {"seconds", s}, {"steps", nlohmann::json::array()}};
      for (const EquilibriumComparison& r : rows) {
        const Eigen::Vector2d& p = protocol.grasp_points[r.grasp];
        j["steps"].push_back({{"grasp", r.grasp}, {"grasp_mm", {p.x() * 1e3, p.y() * 1e3}}, {"step", r.step + 1},
                              {"displacement_mm", r.displacement.norm() * 1e3},
                              {"continued_energy_j", r.continued_energy}, {"restarted_energy_j", r.restarted_energy},
                              {"restarted_iterations", r.restarted_iterations},
                              {"continued_vs_restarted_mm", r.continued_vs_restarted_mm},
                              {"backend_vs_continued_mm", r.backend_vs_continued_mm},
                              {"backend_vs_restarted_mm", r.backend_vs_restarted_mm}});
      }
      std::cout << j.dump() << "\n";
      return;
    }
    std::cout << "phantom equilibria: " << opt->backend << " against the FEM reference (" << Fixed(s, 0) << " s)\n"
              << "grasp (mm)   step  E continued (mJ)  E restarted (mJ)  continued-restarted  backend-continued  backend-restarted (marker RMS, mm)\n";
    for (const EquilibriumComparison& r : rows) {
      const Eigen::Vector2d& p = protocol.grasp_points[r.grasp];
      std::cout << "(" << Fixed(p.x() * 1e3, 0) << ", " << Fixed(p.y() * 1e3, 0) << ")\t" << r.step + 1 << "\t"
                << Fixed(r.continued_energy * 1e3, 4) << "\t" << Fixed(r.restarted_energy * 1e3, 4) << "\t"
                << Fixed(r.continued_vs_restarted_mm, 2) << "\t" << Fixed(r.backend_vs_continued_mm, 2) << "\t"
                << Fixed(r.backend_vs_restarted_mm, 2) << "\n";
    }
  });
}

void AddPhantom(CLI::App& app) {
  struct Options {
    std::string out = "data/phantom/phantom-v1.csv", scene;
    std::uint64_t seed = 1;
    double noise_mm = 0.5, youngs_kpa = 27.04, poisson = 0.4287, element_mm = 2.5;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* phantom = app.add_subcommand("phantom", "Synthetic phantom measurements");
  phantom->require_subcommand(1);
  AddPhantomEquilibria(*phantom);
  CLI::App* cmd = phantom->add_subcommand("synthesize", "Run the protocol on the independent shell FEM reference");
  cmd->add_option("--out", opt->out, "Output measurement CSV")->capture_default_str()->check(WritableFile());
  cmd->add_option("--seed", opt->seed, "Seed of the tracking noise")->capture_default_str();
  cmd->add_option("--noise-mm", opt->noise_mm, "Tracking noise sigma per axis, mm")->capture_default_str()->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--youngs-kpa", opt->youngs_kpa, "Young's modulus, kPa")->capture_default_str()->check(CLI::Range(1.0, 10000.0));
  cmd->add_option("--poisson", opt->poisson, "Poisson ratio")->capture_default_str()->check(CLI::Range(0.0, 0.495));
  cmd->add_option("--element-mm", opt->element_mm, "FEM grid spacing, mm")->capture_default_str()->check(CLI::Range(0.5, 10.0));
  cmd->add_option("--scene", opt->scene, "Scene YAML (default data/scenes/phantom-v1.yaml)");
  cmd->add_flag("--json", opt->json, "Print one JSON object on stdout");
  cmd->callback([opt] {
    const auto t0 = std::chrono::steady_clock::now();
    const Scene scene = SceneFromOption(opt->scene);
    PhantomOptions options;
    options.seed = opt->seed;
    options.noise_sigma = opt->noise_mm * 1e-3;
    options.material.youngs_modulus = opt->youngs_kpa * 1e3;
    options.material.poisson_ratio = opt->poisson;
    options.element_size = opt->element_mm * 1e-3;
    std::ostringstream generator;  // the command that regenerates the file, without --out
    generator << "retractbench phantom synthesize --seed " << opt->seed << " --noise-mm " << opt->noise_mm
              << " --youngs-kpa " << opt->youngs_kpa << " --poisson " << opt->poisson << " --element-mm "
              << opt->element_mm;
    if (!opt->scene.empty()) generator << " --scene " << opt->scene;
    const PhantomMeasurements m = SynthesizePhantom(scene, DefaultPhantomProtocol(scene), options, generator.str());
    WriteMeasurements(opt->out, m);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const nlohmann::json j = {{"out", opt->out}, {"grasps", m.grasps.size()}, {"markers", m.layout.size()},
                              {"positions", m.num_positions()}, {"seconds", s}, {"model", m.metadata.model}};
    if (opt->json) std::cout << j.dump() << "\n";
    else std::cerr << "phantom synthesize: " << m.num_positions() << " marker positions in " << Fixed(s, 1) << " s -> " << opt->out << "\n";
  });
}

}  // namespace

void AddCalibrateCommand(CLI::App& app) {
  AddCalibrate(app);
  AddPhantom(app);
}

}  // namespace rb

#include "retractbench/suite/suite_config.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <regex>

#include "retractbench/algorithms/options.h"
#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

// ctest runs each test as its own process, two at a time: each process writes its files in a
// folder of its own, or one test reads the suite another has just written.
std::filesystem::path ScratchDir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rb_suite_config_test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::string ErrorOf(const std::string& yaml) {
  const auto path = ScratchDir() / "rb_suite_test.yaml";
  WriteFileAtomic(path, yaml);
  try {
    LoadSuite(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string Quick() { return ReadFile(SuitePath("quick")); }

std::string Edit(const std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

TEST(SuiteConfig, PaperPresetIsThePapersProtocol) {
  const SuiteConfig s = LoadSuite(SuitePath("paper"));
  EXPECT_EQ(s.backends, (std::vector<std::string>{"xpbd"}));  // trained on the PBD backend
  EXPECT_EQ(s.evaluation.On("xpbd", s.backends), (std::vector<std::string>{"xpbd", "bullet", "simbody"}));
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{0, 1, 2}));
  EXPECT_EQ(s.steps, 4'000'000);
  ASSERT_EQ(s.algorithms.size(), 2u);
  const SuiteAlgorithm& gail = s.Algorithm("gail");
  EXPECT_DOUBLE_EQ(gail.options.extrinsic.strength, 0.2);
  EXPECT_DOUBLE_EQ(gail.options.gail.strength, 0.8);
  EXPECT_EQ(gail.options.max_steps, 4'000'000);
  EXPECT_DOUBLE_EQ(s.Algorithm("ppo").options.extrinsic.strength, 1.0);
  EXPECT_FALSE(s.Algorithm("ppo").options.gail.enabled);
  EXPECT_EQ(s.LoadSuiteScene().task.max_steps, 2500);
  EXPECT_EQ(s.evaluation.nx * s.evaluation.ny, 49);
  EXPECT_EQ(s.Jobs().size(), 6u);
  EXPECT_EQ(s.Jobs()[0].name(), "xpbd-ppo-seed0");
  EXPECT_EQ(s.Jobs()[5].name(), "xpbd-gail-seed2");
}

TEST(SuiteConfig, EvaluationBackendsAreAllTrainingOrAList) {
  const std::string q = Quick();
  const SuiteConfig s = LoadSuite(SuitePath("quick"));  // trains on xpbd, evaluates on all three
  EXPECT_EQ(s.evaluation.On("xpbd", s.backends), (std::vector<std::string>{"xpbd", "bullet", "simbody"}));
  SuiteEvaluation e;
  e.all_backends = true;
  EXPECT_EQ(e.On("simbody", {"xpbd", "simbody"}), (std::vector<std::string>{"xpbd", "simbody"}));
  e.all_backends = false;
  EXPECT_EQ(e.On("simbody", {"xpbd", "simbody"}), (std::vector<std::string>{"simbody"}));
  e.backends = {"bullet", "simbody"};  // the training backend first, listed once
  EXPECT_EQ(e.On("simbody", {"simbody"}), (std::vector<std::string>{"simbody", "bullet"}));
  const std::string list = "  backends: [xpbd, bullet, simbody]";
  EXPECT_NE(ErrorOf(Edit(q, list, "  backends: [xpbd, havok]")).find("unknown backend 'havok'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, list, "  backends: [xpbd, xpbd]")).find("'xpbd' listed twice"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, list, "  backends: []")).find("at least one backend"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, list, "  backends: some")).find("expected all, training or a list"), std::string::npos);
}

TEST(SuiteConfig, QuickPresetAppliesOverridesAndEpisodeLength) {
  const SuiteConfig s = LoadSuite(SuitePath("quick"));
  EXPECT_EQ(s.Algorithm("ppo").options.buffer_size, 2048);
  EXPECT_EQ(s.Algorithm("ppo").options.max_steps, s.steps);
  EXPECT_EQ(s.LoadSuiteScene().task.max_steps, s.episode_steps);
  EXPECT_TRUE(std::filesystem::exists(s.demos_path));
}

TEST(SuiteConfig, BadSuitesAreRefusedWithFileLineAndKey) {
  const std::string q = Quick();
  EXPECT_NE(ErrorOf(q + "colour: red\n").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, "backends: [xpbd]", "backends: [xpbd, havok]"))
                .find("unknown backend 'havok'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, "grid: [7, 7]", "grid: [7]")).find("evaluation.grid"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, "batch_size: 256", "batch_sise: 256")).find("unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, "batch_size: 256", "max_steps: 5")).find("top-level 'steps'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, "steps: 30000 ", "steps: 10 ")).find("key 'steps'"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, "  ppo:", "  sac:")).find("ppo or gail"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, "seeds: [0, 1]", "seeds: [-1]")).find("key 'seeds'"), std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, "scene: scenes/phantom-v1.yaml", "scene: scenes/none.yaml")).find("none.yaml"),
            std::string::npos);
  const std::string bad = ErrorOf(Edit(q, "greedy: false", "greedy: maybe"));
  EXPECT_NE(bad.find("rb_suite_test.yaml:"), std::string::npos) << bad;
  EXPECT_NE(bad.find("evaluation.greedy"), std::string::npos) << bad;
}


// The quick preset with a `variants:` section (and, optionally, validation) appended.
std::string WithVariants(const std::string& variants, bool validation = false) {
  std::string q = Quick();
  if (validation) q = Edit(q, "  repetitions: 1", "  repetitions: 1\n  validation: true");
  return q + "variants:\n" + variants;
}

SuiteConfig LoadText(const std::string& yaml) {
  const auto path = ScratchDir() / "rb_suite_variants_test.yaml";
  WriteFileAtomic(path, yaml);
  return LoadSuite(path);
}

TEST(SuiteVariants, EachVariantIsItsBaselinePlusItsChanges) {
  const SuiteConfig s = LoadText(WithVariants(
      "  gail-normalize: {algorithm: gail, overrides: {normalize: true}}\n"
      "  gail-gp-100: {algorithm: gail, overrides: {reward_signals: {gail: {gradient_penalty: 100}}}}\n"
      "  gail-d-lr-linear: {algorithm: gail, overrides: {reward_signals: {gail: {learning_rate_schedule: linear}}}}\n"
      "  ppo-units-m:\n"
      "    algorithm: ppo\n"
      "    task: {observation_units: m, step_mm: 1.0, slip_strain: 8}\n"
      "  ppo-gamma-0_995: {algorithm: ppo, overrides: {gamma: 0.995, learning_rate_schedule: constant}}\n"
      "  gail-demos-10: {algorithm: gail, demos: demos/expert-35-first10.csv}\n"
      "  ppo-success-10mm: {algorithm: ppo, task: {success_mm: 10}}\n"));
  ASSERT_EQ(s.algorithms.size(), 9u);
  const SuiteAlgorithm& base = s.Algorithm("gail");
  EXPECT_FALSE(base.is_variant());
  EXPECT_TRUE(base.changes.empty());

  const SuiteAlgorithm& n = s.Algorithm("gail-normalize");
  EXPECT_TRUE(n.is_variant());
  EXPECT_EQ(n.algorithm, "gail");
  EXPECT_TRUE(n.options.normalize);
  EXPECT_FALSE(base.options.normalize);
  EXPECT_EQ(n.options.buffer_size, 2048);  // the baseline's own overrides are kept
  EXPECT_EQ(n.options.max_steps, s.steps);
  EXPECT_EQ(n.changes, "overrides {normalize: true}");

  // A reward-signal override changes only what it names: extrinsic and the strengths stay.
  const SuiteAlgorithm& gp = s.Algorithm("gail-gp-100");
  EXPECT_DOUBLE_EQ(gp.options.gail.gradient_penalty, 100);
  EXPECT_DOUBLE_EQ(base.options.gail.gradient_penalty, 10);
  EXPECT_TRUE(gp.options.extrinsic.enabled);
  EXPECT_DOUBLE_EQ(gp.options.extrinsic.strength, 0.2);
  EXPECT_DOUBLE_EQ(gp.options.gail.strength, 0.8);
  EXPECT_TRUE(s.Algorithm("gail-d-lr-linear").options.gail.linear_schedule);
  EXPECT_FALSE(base.options.gail.linear_schedule);

  const SuiteAlgorithm& g = s.Algorithm("ppo-gamma-0_995");
  EXPECT_DOUBLE_EQ(g.options.extrinsic.gamma, 0.995);
  EXPECT_FALSE(g.options.linear_schedule);
  EXPECT_DOUBLE_EQ(s.Algorithm("ppo").options.extrinsic.gamma, 0.99);

  // Task options reach the variant's scene only.
  const Scene units = s.LoadSuiteScene(s.Algorithm("ppo-units-m"));
  EXPECT_DOUBLE_EQ(units.task.observation_scale, 1.0);
  EXPECT_DOUBLE_EQ(units.task.step, 1e-3);
  EXPECT_DOUBLE_EQ(units.task.slip_strain, 8);
  EXPECT_EQ(units.task.max_steps, s.episode_steps);
  const Scene plain = s.LoadSuiteScene(s.Algorithm("ppo"));
  EXPECT_DOUBLE_EQ(plain.task.observation_scale, 100.0);
  EXPECT_DOUBLE_EQ(plain.task.step, 0.5e-3);
  EXPECT_DOUBLE_EQ(plain.task.success_distance, 2e-3);
  EXPECT_DOUBLE_EQ(units.task.success_distance, 2e-3);
  const Scene wide = s.LoadSuiteScene(s.Algorithm("ppo-success-10mm"));
  EXPECT_DOUBLE_EQ(wide.task.success_distance, 10e-3);
  EXPECT_DOUBLE_EQ(wide.task.step, 0.5e-3);
  EXPECT_EQ(s.Algorithm("ppo-success-10mm").changes, "task {success_mm: 10}");

  EXPECT_EQ(s.Algorithm("gail-demos-10").demos_path.filename(), "expert-35-first10.csv");
  EXPECT_EQ(base.demos_path, s.demos_path);
}

TEST(SuiteVariants, MechanismOptionsReachTheVariantOnly) {
  const SuiteConfig s = LoadText(WithVariants(
      "  ppo-split: {algorithm: ppo, task: {observation_split: true}}\n"
      "  ppo-joint: {algorithm: ppo, task: {action_branches: joint}}\n"
      "  ppo-axes: {algorithm: ppo, task: {action_branches: axes, observation_split: false}}\n"
      "  ppo-grasped: {algorithm: ppo, task: {grasped_start_share: 0.25}}\n"
      "  ppo-grasped-near: {algorithm: ppo, demos: demos/expert-35-near.csv, task: {grasped_start_share: 1}}\n"
      "  gail-joint: {algorithm: gail, task: {action_branches: joint, observation_split: true}}\n"
      "  ppo-keep: {algorithm: ppo, overrides: {keep_checkpoints_at: [10000, 20000]}}\n"));
  const NetworkIo plain = s.Algorithm("ppo").task.network_io();
  EXPECT_FALSE(plain.split || plain.joint);
  EXPECT_TRUE(s.Algorithm("ppo-split").task.network_io().split);
  EXPECT_FALSE(s.Algorithm("ppo-split").task.network_io().joint);
  EXPECT_TRUE(s.Algorithm("ppo-joint").task.network_io().joint);
  EXPECT_FALSE(s.Algorithm("ppo-axes").task.network_io().joint);
  EXPECT_FALSE(s.Algorithm("ppo-axes").task.empty());
  EXPECT_TRUE(s.Algorithm("gail-joint").task.network_io().split);
  EXPECT_DOUBLE_EQ(*s.Algorithm("ppo-grasped").task.grasped_start_share, 0.25);
  EXPECT_TRUE(s.Algorithm("ppo-grasped").uses_demos());
  EXPECT_FALSE(s.Algorithm("ppo").uses_demos());
  EXPECT_EQ(s.Algorithm("ppo-grasped").demos_path, s.demos_path);
  EXPECT_EQ(s.Algorithm("ppo-grasped-near").demos_path.filename(), "expert-35-near.csv");
  EXPECT_EQ(s.Algorithm("ppo-grasped-near").changes, "demos demos/expert-35-near.csv; task {grasped_start_share: 1}");
  EXPECT_EQ(s.Algorithm("ppo-keep").options.keep_checkpoints_at, (std::vector<std::int64_t>{10000, 20000}));
  EXPECT_TRUE(s.Algorithm("ppo").options.keep_checkpoints_at.empty());
  // None of them touches the scene's constants.
  const Scene scene = s.LoadSuiteScene(s.Algorithm("gail-joint"));
  EXPECT_DOUBLE_EQ(scene.task.success_distance, 2e-3);
  EXPECT_DOUBLE_EQ(scene.task.observation_scale, 100);

  // Built in code, the options are checked by IsValid.
  SuiteTaskOptions t;
  std::string why;
  t.grasped_start_share = 0;
  EXPECT_FALSE(t.IsValid(&why));
  EXPECT_NE(why.find("grasped_start_share"), std::string::npos) << why;
  t.grasped_start_share = 1.5;
  EXPECT_FALSE(t.IsValid(&why));
  t = SuiteTaskOptions();
  t.success_distance = 0;
  EXPECT_FALSE(t.IsValid(&why));
  EXPECT_NE(why.find("success_mm"), std::string::npos) << why;
}

TEST(SuiteVariants, JobsKeepTheBaselinesIndicesAndNameFoldersByVariant) {
  const SuiteConfig plain = LoadSuite(SuitePath("quick"));
  const SuiteConfig s = LoadText(WithVariants("  ppo-normalize: {algorithm: ppo, overrides: {normalize: true}}\n"));
  // Backend-major, then the baselines and the variants, then seeds.
  std::vector<std::string> names;
  for (const SuiteJob& j : s.Jobs()) names.push_back(j.name());
  EXPECT_EQ(names, (std::vector<std::string>{
                       "xpbd-ppo-seed0", "xpbd-ppo-seed1", "xpbd-gail-seed0", "xpbd-gail-seed1",
                       "xpbd-ppo-normalize-seed0", "xpbd-ppo-normalize-seed1"}));
  EXPECT_EQ(plain.Jobs().size(), 4u);  // quick trains on xpbd alone
  EXPECT_EQ(plain.Jobs()[3].name(), "xpbd-gail-seed1");
}

TEST(SuiteVariants, BadVariantsAreRefusedWithTheirKey) {
  auto error = [](const std::string& variants, bool validation = false) {
    return ErrorOf(WithVariants(variants, validation));
  };
  for (const char* name : {"Gail-normalize", "-gail", "gail.normalize", "gail normalize", "gail/x"}) {
    const std::string e = error(std::string("  \"") + name + "\": {algorithm: gail, overrides: {normalize: true}}\n");
    EXPECT_NE(e.find("expected a variant name"), std::string::npos) << name << ": " << e;
  }
  EXPECT_NE(error("  " + std::string(41, 'a') + ": {algorithm: gail, overrides: {normalize: true}}\n")
                .find("at most 40"),
            std::string::npos);
  EXPECT_NE(error("  ppo: {algorithm: ppo, overrides: {normalize: true}}\n").find("an algorithm's name"),
            std::string::npos);
  EXPECT_NE(error("  sac-x: {algorithm: sac, overrides: {normalize: true}}\n").find("this suite's algorithms (ppo, gail)"),
            std::string::npos);
  EXPECT_NE(error("  gail-x: {overrides: {normalize: true}}\n").find("variants.gail-x.algorithm"),
            std::string::npos);
  EXPECT_NE(error("  gail-x: {algorithm: gail}\n").find("changes nothing"), std::string::npos);
  EXPECT_NE(error("  gail-x: {algorithm: gail, colour: red}\n").find("unknown key 'variants.gail-x.colour'"),
            std::string::npos);
  EXPECT_NE(error("  gail-x: {algorithm: gail, overrides: {max_steps: 5}}\n").find("top-level 'steps'"),
            std::string::npos);
  EXPECT_NE(error("  gail-x: {algorithm: gail, overrides: {normalise: true}}\n").find("unknown key"),
            std::string::npos);
  EXPECT_NE(error("  gail-x: {algorithm: gail, overrides: {beta: -1}}\n").find("beta"), std::string::npos);
  EXPECT_NE(error("  ppo-x: {algorithm: ppo, overrides: {reward_signals: {gail: {strength: 0.5}}}}\n")
                .find("cannot add a gail signal"),
            std::string::npos);
  EXPECT_NE(error("  gail-x: {algorithm: gail, overrides: {reward_signals: {gail: {learning_rate_schedule: cosine}}}}\n")
                .find("expected one of constant, linear"),
            std::string::npos);
  EXPECT_NE(error("  gail-x: {algorithm: gail, task: {observation_units: inch}}\n").find("expected m, cm or mm"),
            std::string::npos);
  EXPECT_NE(error("  gail-x: {algorithm: gail, task: {step_mm: 50}}\n").find("task.step_mm"), std::string::npos);
  EXPECT_NE(error("  gail-x: {algorithm: gail, task: {tip_speed: 2}}\n").find("unknown key"), std::string::npos);
  EXPECT_NE(error("  gail-x: {algorithm: gail, task: {}}\n").find("at least one of observation_units"),
            std::string::npos);
  for (const auto& [task, key] : std::vector<std::pair<std::string, std::string>>{
           {"{observation_split: 2}", "task.observation_split"},
           {"{observation_split: yes please}", "task.observation_split"},
           {"{action_branches: diagonal}", "expected axes or joint"},
           {"{action_branches: 27}", "expected axes or joint"},
           {"{grasped_start_share: 0}", "task.grasped_start_share"},
           {"{grasped_start_share: 1.5}", "task.grasped_start_share"},
           {"{grasped_start_share: -0.1}", "task.grasped_start_share"},
           {"{grasped_start_share: .nan}", "task.grasped_start_share"}}) {
    const std::string e = error("  ppo-x: {algorithm: ppo, task: " + task + "}\n");
    EXPECT_NE(e.find(key), std::string::npos) << task << ": " << e;
  }
  EXPECT_NE(error("  ppo-x: {algorithm: ppo, overrides: {keep_checkpoints_at: [5, 1]}}\n").find("keep_checkpoints_at"),
            std::string::npos);
  for (const char* radius : {"0", "0.05", "51", "-10", "ten", ".nan"}) {
    const std::string e = error(std::string("  ppo-x: {algorithm: ppo, task: {success_mm: ") + radius + "}}\n");
    EXPECT_NE(e.find("task.success_mm"), std::string::npos) << radius << ": " << e;
  }
  EXPECT_NE(error("  ppo-x: {algorithm: ppo, task: {slip_strain: 0.5}}\n").find("tear_strain"), std::string::npos);
  EXPECT_NE(error("  gail-x: {algorithm: gail, demos: demos/none.csv}\n").find("no such file"), std::string::npos);
  EXPECT_NE(error("  ppo-x: {algorithm: ppo, demos: demos/expert-35.csv}\n").find("uses no demonstrations"),
            std::string::npos);
  const std::string e = error("  gail-x: {algorithm: gail, overrides: {normalize: 3}}\n");
  EXPECT_NE(e.find("rb_suite_test.yaml:"), std::string::npos) << e;
}

TEST(SuiteVariants, ValidationNeedsAGridDisjointFromTheEvaluationGrid) {
  const SuiteConfig s = LoadText(WithVariants("  ppo-x: {algorithm: ppo, overrides: {normalize: true}}\n", true));
  EXPECT_TRUE(s.evaluation.validation);
  const Scene scene = s.LoadSuiteScene();
  ASSERT_TRUE(scene.validation_grid.has_value());
  EXPECT_EQ(scene.validation_grid->Points().size(), 36u);
  EXPECT_FALSE(LoadSuite(SuitePath("quick")).evaluation.validation);

  // A scene without a validation grid, and one whose grid shares a start with the evaluation's.
  const std::string scene_text = ReadFile(DefaultScenePath());
  const auto dir = ScratchDir();
  const std::string block = scene_text.substr(scene_text.find("validation_grid:"));
  const std::string without = Edit(scene_text, block.substr(0, block.find("\n\n") + 2), "");
  WriteFileAtomic(dir / "rb_no_validation.yaml", without);
  WriteFileAtomic(dir / "rb_overlapping_validation.yaml",
                  Edit(Edit(scene_text, "x_range_mm: [-19.1666667, 39.1666667]", "x_range_mm: [-25, 45]"),
                       "y_range_mm: [-25, 25]", "y_range_mm: [-30, 30]"));  // shares (-25, -30) mm
  const std::string q = WithVariants("  ppo-x: {algorithm: ppo, overrides: {normalize: true}}\n", true);
  EXPECT_NE(ErrorOf(Edit(q, "scene: scenes/phantom-v1.yaml", "scene: " + (dir / "rb_no_validation.yaml").string()))
                .find("needs a validation_grid"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit(q, "scene: scenes/phantom-v1.yaml",
                         "scene: " + (dir / "rb_overlapping_validation.yaml").string()))
                .find("expected disjoint sets"),
            std::string::npos);
  // Without validation, the same scene is fine.
  EXPECT_EQ(ErrorOf(Edit(Quick(), "scene: scenes/phantom-v1.yaml",
                         "scene: " + (dir / "rb_no_validation.yaml").string())),
            "");
}

TEST(SuiteConfig, CheckpointSelectionNeedsValidationAndKeepsCheckpointsOnly) {
  const std::string v = WithVariants("  ppo-x: {algorithm: ppo, overrides: {normalize: true}}\n", true);
  const SuiteConfig plain = LoadText(v);
  EXPECT_EQ(plain.evaluation.select, CheckpointSelect::kFinal);
  const SuiteConfig s =
      LoadText(Edit(v, "  validation: true", "  validation: true\n  select: best-validation\n  checkpoint_every: 100000"));
  EXPECT_EQ(s.evaluation.select, CheckpointSelect::kBestValidation);
  EXPECT_EQ(s.evaluation.checkpoint_every, 100000);
  ASSERT_EQ(s.algorithms.size(), plain.algorithms.size());
  for (size_t i = 0; i < s.algorithms.size(); ++i) {
    // Every job keeps its checkpoints; nothing else of the training changes.
    EXPECT_EQ(s.algorithms[i].options.keep_checkpoint_every, 100000) << s.algorithms[i].name;
    TrainOptions o = s.algorithms[i].options;
    o.keep_checkpoint_every = 0;
    EXPECT_EQ(TrainOptionsToYaml(o), TrainOptionsToYaml(plain.algorithms[i].options));
  }
  EXPECT_NE(ErrorOf(Edit(Quick(), "  repetitions: 1", "  repetitions: 1\n  select: best-validation"))
                .find("best-validation needs validation: true"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit(v, "  validation: true", "  validation: true\n  select: best"))
                .find("expected final or best-validation"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Edit(v, "  validation: true", "  validation: true\n  checkpoint_every: 12.5"))
                .find("checkpoint_every"),
            std::string::npos);
}

TEST(SuiteVariants, ScreenPresetIsOneBackendThreeSeedsWithValidation) {
  const SuiteConfig s = LoadSuite(SuitePath("screen"));
  EXPECT_EQ(s.backends, (std::vector<std::string>{"xpbd"}));
  EXPECT_EQ(s.seeds.size(), 3u);
  EXPECT_GE(s.steps, 1'500'000);
  EXPECT_LE(s.steps, 2'000'000);
  EXPECT_TRUE(s.evaluation.validation);
  EXPECT_FALSE(s.evaluation.all_backends);
  int variants = 0;
  for (const SuiteAlgorithm& a : s.algorithms) variants += a.is_variant();
  EXPECT_GE(variants, 10);
  EXPECT_EQ(s.Jobs().size(), 3 * s.algorithms.size());
  EXPECT_TRUE(s.Algorithm("gail-normalize").options.normalize);
  EXPECT_DOUBLE_EQ(s.LoadSuiteScene(s.Algorithm("gail-units-m")).task.observation_scale, 1.0);
}

// The screen's candidate at the paper's protocol: the paper preset's jobs plus the variant's.
// The rerun (2026-12-18) trained on both backends of that date, before the paper preset moved to
// training on xpbd alone: its xpbd jobs are the paper preset's, and it also has simbody's.
TEST(SuiteVariants, PaperCandidatesIsThePaperProtocolWithTheChosenVariant) {
  const SuiteConfig paper = LoadSuite(SuitePath("paper"));
  const SuiteConfig s = LoadSuite("data/suites/paper-candidates.yaml");
  EXPECT_EQ(s.backends, (std::vector<std::string>{"xpbd", "simbody"}));
  EXPECT_EQ(s.seeds, paper.seeds);
  EXPECT_EQ(s.steps, paper.steps);
  EXPECT_EQ(s.evaluation.nx, paper.evaluation.nx);
  EXPECT_EQ(s.evaluation.ny, paper.evaluation.ny);
  EXPECT_TRUE(s.evaluation.all_backends);
  EXPECT_TRUE(s.evaluation.validation);
  EXPECT_EQ(s.scene_path, paper.scene_path);
  EXPECT_EQ(s.demos_path, paper.demos_path);
  EXPECT_EQ(s.episode_steps, paper.episode_steps);
  // Every paper job is a job here with the very same training options and demonstrations, so
  // this run's ppo and gail jobs are the paper preset rerun (RESULTS.md section 9 relies on it).
  for (const SuiteJob& j : paper.Jobs()) {
    const SuiteAlgorithm& ours = s.Algorithm(j.algo);
    const SuiteAlgorithm& theirs = paper.Algorithm(j.algo);
    EXPECT_EQ(TrainOptionsToYaml(ours.options), TrainOptionsToYaml(theirs.options)) << j.name();
    EXPECT_EQ(ours.demos_path, theirs.demos_path) << j.name();
    EXPECT_FALSE(ours.options.normalize) << j.name();
  }
  // The variant differs from gail in normalize alone.
  TrainOptions candidate = s.Algorithm("gail-normalize").options;
  EXPECT_TRUE(candidate.normalize);
  candidate.normalize = false;
  EXPECT_EQ(TrainOptionsToYaml(candidate), TrainOptionsToYaml(paper.Algorithm("gail").options));
  EXPECT_EQ(s.Jobs().size(), 2 * (paper.Jobs().size() + 3));  // also trained on simbody, as then
}

}  // namespace
}  // namespace rb

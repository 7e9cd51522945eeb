// Options built in code get the checks options read from YAML get: every consumer calls
// IsValid (common/validate.h) and refuses a bad field by name.
#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <functional>

#include "retractbench/algorithms/adam.h"
#include "retractbench/algorithms/classic_control.h"
#include "retractbench/algorithms/gail.h"
#include "retractbench/algorithms/ppo.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/common/error.h"
#include "retractbench/common/yaml_map.h"
#include "retractbench/testing/expect_error.h"

namespace rb {
namespace {

using testing::ExpectError;

struct BadTrainOption {
  std::string field;  // as the message names it
  std::function<void(TrainOptions&)> spoil;
};

TEST(OptionsIsValid, TheDefaultsAndEveryPresetAreValid) {
  std::string why;
  EXPECT_TRUE(TrainOptions().IsValid(&why)) << why;
  EXPECT_TRUE(AdamOptions().IsValid(&why)) << why;
  EXPECT_TRUE(WarmStart().IsValid(&why)) << why;
  for (const auto& e : std::filesystem::directory_iterator("data/hyperparameters")) {
    EXPECT_TRUE(LoadTrainOptions(e.path()).IsValid(&why)) << e.path() << ": " << why;
  }
}

TEST(OptionsIsValid, TheTrainerRefusesABadFieldBuiltInCodeNamingIt) {
  const std::vector<BadTrainOption> table = {
      {"batch_size", [](TrainOptions& o) { o.batch_size = 0; }},
      {"batch_size", [](TrainOptions& o) { o.batch_size = o.buffer_size + 1; }},
      {"buffer_size", [](TrainOptions& o) { o.buffer_size = 2'000'000; }},
      {"learning_rate", [](TrainOptions& o) { o.learning_rate = -1e-3; }},
      {"learning_rate", [](TrainOptions& o) { o.learning_rate = std::nan(""); }},
      {"beta", [](TrainOptions& o) { o.beta = 11; }},
      {"epsilon", [](TrainOptions& o) { o.epsilon = -0.2; }},
      {"lambd", [](TrainOptions& o) { o.lambd = 1.5; }},
      {"num_epoch", [](TrainOptions& o) { o.num_epoch = 0; }},
      {"time_horizon", [](TrainOptions& o) { o.time_horizon = 0; }},
      {"hidden_units", [](TrainOptions& o) { o.hidden_units = 0; }},
      {"num_layers", [](TrainOptions& o) { o.num_layers = 17; }},
      {"hidden_units", [](TrainOptions& o) { o.hidden_units = 2048; o.num_layers = 16; }},
      {"max_steps", [](TrainOptions& o) { o.max_steps = 0; }},
      {"reward_signals.extrinsic.strength", [](TrainOptions& o) { o.extrinsic.strength = -1; }},
      {"reward_signals.extrinsic.gamma", [](TrainOptions& o) { o.extrinsic.gamma = 1.01; }},
      {"reward_signals.gail.strength", [](TrainOptions& o) { o.gail.strength = 1e4; }},
      {"reward_signals.gail.gamma", [](TrainOptions& o) { o.gail.gamma = -0.1; }},
      {"reward_signals.gail.learning_rate", [](TrainOptions& o) { o.gail.learning_rate = 20; }},
      {"reward_signals.gail.hidden_units", [](TrainOptions& o) { o.gail.hidden_units = -5; }},
      {"reward_signals.gail.num_layers", [](TrainOptions& o) { o.gail.num_layers = -1; }},
      {"reward_signals.gail.gradient_penalty", [](TrainOptions& o) { o.gail.gradient_penalty = -1; }},
      {"behavioral_cloning.strength", [](TrainOptions& o) { o.behavioral_cloning.strength = -1; }},
      {"behavioral_cloning.steps", [](TrainOptions& o) { o.behavioral_cloning.steps = -1; }},
      {"behavioral_cloning.samples_per_update", [](TrainOptions& o) { o.behavioral_cloning.samples_per_update = -1; }},
      {"behavioral_cloning.num_epoch", [](TrainOptions& o) { o.behavioral_cloning.num_epoch = 0; }},
      {"behavioral_cloning.batch_size", [](TrainOptions& o) { o.behavioral_cloning.batch_size = -1; }},
      {"reward_signals", [](TrainOptions& o) { o.extrinsic.enabled = false; }},
      {"activation", [](TrainOptions& o) { o.activation = "sigmoid"; }},
      {"max_grad_norm", [](TrainOptions& o) { o.max_grad_norm = -1; }},
      {"adam_epsilon", [](TrainOptions& o) { o.adam_epsilon = 2; }},
      {"value_loss_coef", [](TrainOptions& o) { o.value_loss_coef = -0.5; }},
      {"checkpoint_interval", [](TrainOptions& o) { o.checkpoint_interval = 0; }},
      {"keep_checkpoints", [](TrainOptions& o) { o.keep_checkpoints = 0; }},
      {"keep_checkpoints_at", [](TrainOptions& o) { o.keep_checkpoints_at = {0}; }},
      {"keep_checkpoints_at", [](TrainOptions& o) { o.keep_checkpoints_at = {2000, 1000}; }},
      {"keep_checkpoints_at", [](TrainOptions& o) { o.keep_checkpoints_at = std::vector<std::int64_t>(101, 1); }},
      {"abort_after_steps", [](TrainOptions& o) { o.abort_after_steps = -1; }},
  };
  for (const BadTrainOption& bad : table) {
    TrainOptions o;
    bad.spoil(o);
    std::string why;
    EXPECT_FALSE(o.IsValid(&why)) << bad.field;
    ExpectError([&] { PpoTrainer(o, 4, {2}, nullptr); }, {"hyperparameters: " + bad.field + ": expected"},
                bad.field);
  }
}

TEST(OptionsIsValid, TrainRefusesBadOptionsBeforeWritingTheRunFolder) {
  const auto dir = std::filesystem::temp_directory_path() / "rb_options_test_train";
  std::filesystem::remove_all(dir);
  auto env = MakeValidationEnvironment("cartpole");
  TrainOptions o;
  o.lambd = 2;
  ExpectError([&] { Train(o, *env, nullptr, dir); }, {"hyperparameters: lambd: expected", "got 2"}, "lambd");
  WarmStart w;
  w.batch_size = 0;
  ExpectError([&] { Train(TrainOptions(), *env, nullptr, dir, w); }, {"warm start: batch_size: expected"},
              "warm start");
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(OptionsIsValid, DiscriminatorAndAdamRefuseBadFields) {
  GailOptions g;
  g.hidden_units = 0;
  Rng rng(1);
  ExpectError([&] { Discriminator(g, 4, {2}, rng); }, {"reward_signals.gail: hidden_units: expected"}, "gail");
  AdamOptions a;
  a.beta2 = 1.0;
  ExpectError([&] { Adam(3, a); }, {"Adam: beta2: expected"}, "beta2");
  a = AdamOptions();
  a.epsilon = -1;
  ExpectError([&] { Adam(3, a); }, {"Adam: epsilon: expected"}, "epsilon");
}

TEST(OptionsIsValid, TheYamlPathKeepsItsFileAndLine) {
  ExpectError([] { ParseTrainOptions(YamlMap::Parse("beta: 0.1\nlambd: 3\n", "hp.yaml")); },
              {"hp.yaml:2", "lambd"}, "lambd");
  ExpectError([] { ParseTrainOptions(YamlMap::Parse("keep_checkpoints: 0\n", "hp.yaml")); },
              {"hp.yaml:1", "keep_checkpoints"}, "keep_checkpoints");
  for (const char* bad : {"[0]", "[1.5]", "[2000, 1000]", "[5, 5]", "[-3]", "[1e13]", "3", "[a]"}) {
    ExpectError([&] { ParseTrainOptions(YamlMap::Parse(std::string("beta: 0.1\nkeep_checkpoints_at: ") + bad + "\n", "hp.yaml")); },
                {"hp.yaml:2", "keep_checkpoints_at"}, bad);
  }
  // Read back from config.yaml as written.
  TrainOptions o;
  o.keep_checkpoints_at = {250000, 1000000, 4000000};
  EXPECT_EQ(ParseTrainOptions(YamlMap::Parse(TrainOptionsToYaml(o), "config.yaml")).keep_checkpoints_at,
            o.keep_checkpoints_at);
  EXPECT_EQ(TrainOptionsToYaml(TrainOptions()).find("keep_checkpoints_at"), std::string::npos);
}

TEST(OptionsIsValid, DemoPathIsWrittenAsAnEscapedScalarAndReadsBack) {
  TrainOptions o;
  o.gail.enabled = true;
  for (const std::string& path : {std::string("data/demos/expert-35.csv"), std::string("a \"quoted\" name.csv"),
                                 std::string("back\\slash: #not a comment"), std::string("line\nbreak\t.csv")}) {
    o.gail.demo_path = path;
    const std::string yaml = TrainOptionsToYaml(o);
    EXPECT_EQ(ParseTrainOptions(YamlMap::Parse(yaml, "config.yaml")).gail.demo_path, path) << yaml;
  }
  // A plain path is written as before: config.yaml of existing runs is unchanged.
  o.gail.demo_path = "data/demos/expert-35.csv";
  EXPECT_NE(TrainOptionsToYaml(o).find("    demo_path: \"data/demos/expert-35.csv\"\n"), std::string::npos);
}

}  // namespace
}  // namespace rb

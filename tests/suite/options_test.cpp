// The suite's options, built in code, are checked by the function that takes them.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "retractbench/backends/tissue.h"
#include "retractbench/common/error.h"
#include "retractbench/suite/benchmark.h"
#include "retractbench/suite/compare_backends.h"
#include "retractbench/task/policies.h"
#include "retractbench/task/policy_field.h"
#include "retractbench/task/retraction_environment.h"
#include "retractbench/suite/train_benchmark.h"
#include "retractbench/testing/expect_error.h"

namespace rb {
namespace {

using testing::ExpectError;

TEST(SuiteOptions, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(EnvBenchmarkOptions().IsValid(&why)) << why;
  EXPECT_TRUE(CompareOptions().IsValid(&why)) << why;
  EXPECT_TRUE(WarmStartDemoOptions().IsValid(&why)) << why;
  EXPECT_TRUE(TrainBenchmarkOptions().IsValid(&why)) << why;
  EXPECT_TRUE(ExpertOptions().IsValid(&why)) << why;
  EXPECT_TRUE(PolicyFieldOptions().IsValid(&why)) << why;
}

TEST(SuiteOptions, BenchmarksAndComparisonRefuseBadFieldsBeforeAnyWork) {
  const Scene scene = LoadScene(DefaultScenePath());
  EnvBenchmarkOptions e;
  e.grasped_steps = 0;
  ExpectError([&] { BenchmarkEnv(scene, "xpbd", LoadBackendParameters("xpbd", DefaultParametersPath("xpbd")), e); },
              "bench env: grasped_steps: expected");
  CompareOptions c;
  c.benchmark_grasped_steps = -5;
  ExpectError([&] { CompareBackends(scene, {"xpbd"}, c); }, "compare-backends: benchmark_grasped_steps: expected");
  const std::vector<std::pair<std::string, std::function<void(TrainBenchmarkOptions&)>>> table = {
      {"algo", [](TrainBenchmarkOptions& o) { o.algo = "sac"; }},
      {"steps", [](TrainBenchmarkOptions& o) { o.steps = 0; }},
      {"warm_start_demos.episodes", [](TrainBenchmarkOptions& o) { o.warm_start_demos.episodes = 0; }},
      {"warm_start_demos.hold_steps", [](TrainBenchmarkOptions& o) { o.warm_start_demos.hold_steps = 0; }},
      {"warm_start_demos.action_noise", [](TrainBenchmarkOptions& o) { o.warm_start_demos.action_noise = 1.5; }},
      {"clone.epochs", [](TrainBenchmarkOptions& o) { o.clone.epochs = 0; }},
      {"clone.learning_rate", [](TrainBenchmarkOptions& o) { o.clone.learning_rate = 0; }},
  };
  for (const auto& [field, spoil] : table) {
    TrainBenchmarkOptions o;
    spoil(o);
    ExpectError([&] { BenchmarkTrain(scene, "xpbd", o); }, "bench train: " + field + ": expected");
  }
}

TEST(SuiteOptions, PoliciesAndPolicyFieldRefuseBadFields) {
  const Scene scene = LoadScene(DefaultScenePath());
  ExpertOptions x;
  x.hover_clearance = -1e-3;
  ExpectError([&] { ExpertPolicy p(x); }, "expert: hover_clearance: expected");

  RetractionEnvironment env(std::make_unique<RetractionTask>(scene, MakeBackend("xpbd", scene)));
  WarmStartDemoOptions w;
  w.action_noise = -0.1;
  Rng rng(1);
  ExpectError([&] { WarmStartDemonstrations(env, w, rng); }, "warm start: action_noise: expected");

  Mlp actor({LayerSpec{12, 9, Activation::kIdentity, true, Init::kZero, 1.0}});
  const Policy policy(std::move(actor), {3, 3, 3}, std::nullopt);
  const std::vector<std::pair<std::string, std::function<void(PolicyFieldOptions&)>>> table = {
      {"spacing", [](PolicyFieldOptions& o) { o.spacing = 0; }},
      {"spacing", [](PolicyFieldOptions& o) { o.spacing = 1e-6; }},  // 10^9 points
      {"x_max", [](PolicyFieldOptions& o) { o.x_max = o.x_min - 1e-3; }},
      {"z_max", [](PolicyFieldOptions& o) { o.z_max = o.z_min - 1e-3; }},
      {"y", [](PolicyFieldOptions& o) { o.y = std::nan(""); }},
  };
  for (const auto& [field, spoil] : table) {
    PolicyFieldOptions o;
    spoil(o);
    ExpectError([&] { ComputePolicyField(policy, scene, o); }, "policy field: " + field + ": expected");
  }
}

}  // namespace
}  // namespace rb

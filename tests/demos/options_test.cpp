// The demonstration tools' options, built in code, are checked by the function that takes them.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "retractbench/common/error.h"
#include "retractbench/demos/dvrk_import.h"
#include "retractbench/demos/generate.h"
#include "retractbench/demos/human_like_expert.h"
#include "retractbench/demos/inspect.h"
#include "retractbench/demos/mlagents_import.h"
#include "retractbench/testing/expect_error.h"
#include "test_support.h"

namespace rb {
namespace {

using testing_support::TestScene;
using testing_support::TestTask;

using testing::ExpectError;

TEST(DemosOptions, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(GenerateOptions().IsValid(&why)) << why;
  EXPECT_TRUE(HumanLikeExpertOptions().IsValid(&why)) << why;
  EXPECT_TRUE(DvrkImportOptions().IsValid(&why)) << why;
  EXPECT_TRUE(MlAgentsImportOptions().IsValid(&why)) << why;
  EXPECT_TRUE(TopViewOptions().IsValid(&why)) << why;
}

TEST(DemosOptions, GenerateRefusesABadFieldNamingIt) {
  const std::vector<std::pair<std::string, std::function<void(GenerateOptions&)>>> table = {
      {"count", [](GenerateOptions& o) { o.count = 0; }},
      {"attempts", [](GenerateOptions& o) { o.attempts = -1; }},
      {"expert.grasp_radius", [](GenerateOptions& o) { o.expert.grasp_radius = -1e-3; }},
      {"expert.hover_max", [](GenerateOptions& o) { o.expert.hover_max = o.expert.hover_min / 2; }},
      {"expert.speed_min", [](GenerateOptions& o) { o.expert.speed_min = 0; }},
      {"expert.speed_max", [](GenerateOptions& o) { o.expert.speed_max = 1; }},
      {"expert.descent_speed_max", [](GenerateOptions& o) { o.expert.descent_speed_max = 0.1e-3; }},
      {"expert.bend", [](GenerateOptions& o) { o.expert.bend = std::nan(""); }},
      {"expert.overshoot_max", [](GenerateOptions& o) { o.expert.overshoot_max = 0; }},
      {"expert.tremor", [](GenerateOptions& o) { o.expert.tremor = -1; }},
      {"expert.tremor_steps", [](GenerateOptions& o) { o.expert.tremor_steps = 0; }},
      {"expert.hesitation_rate", [](GenerateOptions& o) { o.expert.hesitation_rate = 1.5; }},
      {"expert.hesitation_max_steps", [](GenerateOptions& o) { o.expert.hesitation_max_steps = 1; }},
      {"expert.fallback_after_steps", [](GenerateOptions& o) { o.expert.fallback_after_steps = -1; }},
  };
  for (const auto& [field, spoil] : table) {
    GenerateOptions o;
    spoil(o);
    ExpectError([&] { GenerateDemos(TestTask(), o, "test", nullptr); }, "demos generate: " + field + ": expected");
  }
  HumanLikeExpertOptions e;
  e.tremor_steps = -3;
  ExpectError([&] { HumanLikeExpert expert(e); }, "human-like expert: tremor_steps: expected");
}

TEST(DemosOptions, ImportersAndTheTopViewRefuseBadFields) {
  DvrkImportOptions d;
  d.step_s = -0.01;
  ExpectError([&] { ImportDvrk(TestTask(), DvrkRecording{}, d); }, "dVRK import: step_s: expected");
  MlAgentsImportOptions m;
  m.observation_units_per_m = 0;
  ExpectError([&] { ImportMlAgents(TestTask(), MlAgentsDemo{}, "x.demo", m); },
              "demos import mlagents: observation_units_per_m: expected");
  m = MlAgentsImportOptions();
  m.q_tolerance = -1;
  ExpectError([&] { ImportMlAgents(TestTask(), MlAgentsDemo{}, "x.demo", m); },
              "demos import mlagents: q_tolerance: expected");
  TopViewOptions t;
  t.pixels_per_mm = 0;
  ExpectError([&] { WriteTopViewPng(DemoSet{}, TestScene(), "/tmp/rb_unused.png", t); },
              "top view: pixels_per_mm: expected");
}

}  // namespace
}  // namespace rb

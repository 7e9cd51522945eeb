// The one list of algorithm names, of backend names, and the one grid-size parser.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "retractbench/algorithms/algorithm_names.h"
#include "retractbench/backends/backend_names.h"
#include "retractbench/backends/tissue.h"
#include "retractbench/common/error.h"
#include "retractbench/task/evaluation.h"

namespace rb {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Names, AlgorithmsAreOneList) {
  EXPECT_TRUE(IsAlgorithmName("ppo"));
  EXPECT_TRUE(IsAlgorithmName("gail"));
  EXPECT_FALSE(IsAlgorithmName("sac"));
  EXPECT_FALSE(IsAlgorithmName("PPO"));
  EXPECT_EQ(AlgorithmNamesText(), "ppo or gail");
  EXPECT_NO_THROW(CheckAlgorithmName("gail", "--algo"));
  EXPECT_EQ(ErrorOf([] { CheckAlgorithmName("sac", "--algo"); }),
            "--algo: expected ppo or gail, got 'sac'");
}

TEST(Names, BackendsAreTheRegistrysList) {
  for (const std::string& b : BackendNames()) EXPECT_TRUE(IsBackendName(b)) << b;
  EXPECT_FALSE(IsBackendName("havok"));
  EXPECT_EQ(BackendNamesText(), "xpbd, simbody, bullet");
  EXPECT_NE(ErrorOf([] { BackendParameterSpecs("havok"); })
                .find("unknown backend 'havok' (expected one of: xpbd, simbody, bullet)"),
            std::string::npos);
}

TEST(Names, GridSizes) {
  EXPECT_EQ(ParseGridSize("7x7", "--grid"), std::make_pair(7, 7));
  EXPECT_EQ(ParseGridSize("2x100", "--grid"), std::make_pair(2, 100));
  for (const char* bad : {"7", "7x", "x7", "7y7", "0x7", "7x101", "7x7x", "7x7 junk", ""}) {
    EXPECT_NE(ErrorOf([&] { ParseGridSize(bad, "--grid"); }).find("--grid: expected NXxNY"),
              std::string::npos)
        << bad;
  }
  Scene scene;
  SetEvaluationGrid(scene, "3x4", "grid");
  EXPECT_EQ(scene.evaluation_grid.nx, 3);
  EXPECT_EQ(scene.evaluation_grid.ny, 4);
}

}  // namespace
}  // namespace rb

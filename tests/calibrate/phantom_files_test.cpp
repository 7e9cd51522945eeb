// The shipped phantom measurement files: every one loads, matches the scene and the protocol, and
// says how it was made; the v2 files (1.25 mm grid) repeat the v1 files' protocol, seeds and noise.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <string>

#include "retractbench/backends/scene.h"
#include "retractbench/calibrate/measurements.h"
#include "retractbench/calibrate/phantom.h"

namespace rb {
namespace {

struct ShippedPhantom {
  std::string file;
  std::string seed;
  std::string youngs_kpa;  // as the generator line spells it
  std::string element_mm;
  std::string grid;        // the model line's "grid NU x NV"
};

void PrintTo(const ShippedPhantom& p, std::ostream* os) { *os << p.file; }

class ShippedPhantomFile : public ::testing::TestWithParam<ShippedPhantom> {};

TEST_P(ShippedPhantomFile, LoadsWithTheProtocolAndItsProvenance) {
  const ShippedPhantom& p = GetParam();
  const Scene scene = LoadScene(DefaultScenePath());
  const PhantomMeasurements m = ReadMeasurements(DataDir() / "phantom" / p.file);
  EXPECT_NO_THROW(CheckAgainstScene(m, scene));
  const PhantomProtocol protocol = DefaultPhantomProtocol(scene);
  ASSERT_EQ(m.layout.size(), protocol.markers.size());
  for (size_t i = 0; i < m.layout.size(); ++i) EXPECT_LT((m.layout[i] - protocol.markers[i]).norm(), 1e-9);
  EXPECT_EQ(m.rest.size(), protocol.markers.size());
  ASSERT_EQ(m.grasps.size(), protocol.grasp_points.size());
  for (size_t g = 0; g < m.grasps.size(); ++g) {
    EXPECT_LT((m.grasps[g].point - protocol.grasp_points[g]).norm(), 1e-9);
    ASSERT_EQ(m.grasps[g].displacement.size(), static_cast<size_t>(protocol.steps));
    for (int k = 0; k < protocol.steps; ++k) {
      // Each step 5 mm further along one straight line towards the scene's target.
      EXPECT_NEAR(m.grasps[g].displacement[k].norm(), (k + 1) * protocol.step_length, 1e-7);
      const Eigen::Vector3d along = m.grasps[g].displacement[k].normalized();
      const Eigen::Vector2d& q = protocol.grasp_points[g];
      const Eigen::Vector3d cast(q.x(), q.y(), CastHeight(scene, q.x(), q.y()));
      EXPECT_GT(along.dot((scene.target - cast).normalized()), 0.99) << "towards the target";
      EXPECT_LT((along - m.grasps[g].displacement[0].normalized()).norm(), 1e-4);  // 1e-4 mm digits
      EXPECT_EQ(m.grasps[g].markers[k].size(), protocol.markers.size());
    }
  }
  EXPECT_EQ(m.metadata.scene, scene.name);
  EXPECT_EQ(m.metadata.seed, p.seed);
  EXPECT_DOUBLE_EQ(m.metadata.noise_sigma_mm, 0.5);
  EXPECT_NE(m.metadata.generator.find("--seed " + p.seed + " --noise-mm 0.5 --youngs-kpa " + p.youngs_kpa +
                                      " --poisson 0.4287 --element-mm " + p.element_mm),
            std::string::npos)
      << m.metadata.generator;
  EXPECT_NE(m.metadata.model.find(p.grid), std::string::npos) << m.metadata.model;
}

INSTANTIATE_TEST_SUITE_P(
    Phantom, ShippedPhantomFile,
    ::testing::Values(ShippedPhantom{"phantom-v1.csv", "1", "27.04", "2.5", "grid 29 x 25"},
                      ShippedPhantom{"phantom-40kpa-seed2.csv", "2", "40", "2.5", "grid 29 x 25"},
                      ShippedPhantom{"phantom-120kpa-seed3.csv", "3", "120", "2.5", "grid 29 x 25"},
                      ShippedPhantom{"phantom-v2.csv", "1", "27.04", "1.25", "grid 57 x 49"},
                      ShippedPhantom{"phantom-v2-40kpa-seed2.csv", "2", "40", "1.25", "grid 57 x 49"},
                      ShippedPhantom{"phantom-v2-120kpa-seed3.csv", "3", "120", "1.25", "grid 57 x 49"}),
    [](const ::testing::TestParamInfo<ShippedPhantom>& info) {
      std::string name = info.param.file.substr(0, info.param.file.size() - 4);
      for (char& c : name)
        if (c == '-') c = '_';
      return name;
    });

TEST(ShippedPhantomFiles, TheV2FilesRepeatTheV1ProtocolOnTheFinerGrid) {
  // Same grasp points, markers and step lengths; the directions differ only as much as the grasp
  // point's rest position (the start of the line to the target) differs between the two grids.
  const PhantomMeasurements v1 = ReadMeasurements(DataDir() / "phantom" / "phantom-v1.csv");
  const PhantomMeasurements v2 = ReadMeasurements(DataDir() / "phantom" / "phantom-v2.csv");
  ASSERT_EQ(v1.grasps.size(), v2.grasps.size());
  for (size_t g = 0; g < v1.grasps.size(); ++g) {
    EXPECT_EQ(v1.grasps[g].point, v2.grasps[g].point);
    const double cosine = v1.grasps[g].displacement[0].normalized().dot(v2.grasps[g].displacement[0].normalized());
    EXPECT_GT(cosine, std::cos(2.0 * M_PI / 180)) << "grasp " << g << ": directions within 2 degrees";
  }
}

}  // namespace
}  // namespace rb

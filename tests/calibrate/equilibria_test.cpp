#include "retractbench/calibrate/equilibria.h"

#include <gtest/gtest.h>

#include "retractbench/common/error.h"

namespace rb {
namespace {

// A coarse reference (5 mm grid) and two 5 mm steps of the grasp over the tumour keep this at a
// few seconds; the shipped phantom's two equilibria at the corner grasp need its 2.5 mm grid
// (docs/calibration.md) and are measured by `phantom equilibria`, not here.
EquilibriumCheckOptions Coarse() {
  EquilibriumCheckOptions o;
  o.phantom.element_size = 5e-3;
  o.grasps = {0};
  return o;
}

TEST(CompareEquilibria, RestartFromTheBackendShapeReturnsToTheReferenceWhereItIsUnique) {
  const Scene scene = LoadScene(DefaultScenePath());
  PhantomProtocol protocol = DefaultPhantomProtocol(scene);
  protocol.steps = 2;
  std::unique_ptr<TissueBackend> xpbd = MakeBackend("xpbd", scene);
  const std::vector<EquilibriumComparison> rows = CompareEquilibria(scene, protocol, *xpbd, Coarse());
  ASSERT_EQ(rows.size(), 2u);
  for (const EquilibriumComparison& r : rows) {
    SCOPED_TRACE("step " + std::to_string(r.step + 1));
    EXPECT_EQ(r.grasp, 0);
    EXPECT_NEAR(r.displacement.norm(), (r.step + 1) * 5e-3, 1e-12);
    // The restart really starts from the backend's shape (about a millimetre away from the
    // reference's): Newton needs several iterations, where from the reference's own equilibrium
    // it would stop at once.
    EXPECT_GT(r.backend_vs_continued_mm, 0.3);
    EXPECT_GT(r.restarted_iterations, 3);
    // ... and here comes back to the same equilibrium: same energy, same markers.
    EXPECT_NEAR(r.restarted_energy, r.continued_energy, 1e-6 * r.continued_energy);
    EXPECT_LT(r.continued_vs_restarted_mm, 1e-3);
    EXPECT_NEAR(r.backend_vs_restarted_mm, r.backend_vs_continued_mm, 1e-3);
  }
}

TEST(CompareEquilibria, RefusesAGraspOutsideTheProtocol) {
  const Scene scene = LoadScene(DefaultScenePath());
  std::unique_ptr<TissueBackend> xpbd = MakeBackend("xpbd", scene);
  EquilibriumCheckOptions o = Coarse();
  o.grasps = {4};
  try {
    CompareEquilibria(scene, DefaultPhantomProtocol(scene), *xpbd, o);
    FAIL() << "expected rb::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("grasp 4 out of range (the protocol has 4 grasp points)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rb

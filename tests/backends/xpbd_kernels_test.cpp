// The xpbd backend's SIMD paths (XpbdKernels, backends/xpbd/xpbd_sheet.h) must give the same
// bits: the same grasped episode, from settling through a drag, release and relaxation, run with
// the dispatch forced to each path this CPU supports, must end with identical node positions and
// velocities. (Paths the CPU lacks are skipped by name, not faked.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "xpbd/xpbd_tissue.h"
#include "xpbd/xpbd_sheet.h"
#include "retractbench/backends/tissue.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

struct Episode {
  SettleReport settle;
  TissueState end;
};

Episode RunEpisode(const Scene& scene, const Parameters& params, XpbdKernels kernels) {
  XpbdOptions options;
  options.kernels = kernels;
  std::unique_ptr<TissueBackend> b = MakeXpbdTissue(scene, params, options);
  Episode e;
  e.settle = b->Settle();
  const FlapLattice& L = b->lattice();
  const std::vector<int> nodes = {L.Index(L.nx / 2, L.ny - 2), L.Index(L.nx / 2 + 1, L.ny - 2)};
  Eigen::Vector3d tip = b->positions()[nodes[0]] + Eigen::Vector3d(0, 0, 1e-3);
  b->Grasp(nodes, tip);
  for (int k = 0; k < 60; ++k) {  // lift and drag back, then forth (contacts, strain, folding)
    tip += k < 40 ? Eigen::Vector3d(0, -0.6e-3, 0.5e-3) : Eigen::Vector3d(0.3e-3, 0.4e-3, -0.2e-3);
    b->Step(tip);
  }
  b->Release();
  for (int k = 0; k < 20; ++k) b->Step(tip);
  e.end = b->Save();
  return e;
}

TEST(XpbdKernels, EveryPathGivesTheSameBitsAsScalar) {
  const Scene scene = LoadScene(DefaultScenePath());
  const Parameters params = LoadBackendParameters("xpbd", DefaultParametersPath("xpbd"));
  const Episode scalar = RunEpisode(scene, params, XpbdKernels::kScalar);
  double moved = 0;
  for (size_t i = 0; i < scalar.end.x.size(); ++i) moved = std::max(moved, scalar.end.v[i].norm());
  EXPECT_GT(moved, 1e-4) << "the episode must end with the flap still moving (m/s)";
  int compared = 0;
  for (XpbdKernels k : {XpbdKernels::kSse2, XpbdKernels::kAvx2, XpbdKernels::kAvx512, XpbdKernels::kAuto}) {
    if (!XpbdKernelsSupported(k)) {
      std::printf("[ SKIPPED  ] %s: not supported on this CPU\n", XpbdKernelsName(k).c_str());
      continue;
    }
    const Episode e = RunEpisode(scene, params, k);
    EXPECT_EQ(e.settle.steps, scalar.settle.steps) << XpbdKernelsName(k);
    EXPECT_EQ(e.settle.kinetic_energy, scalar.settle.kinetic_energy) << XpbdKernelsName(k);
    ASSERT_EQ(e.end.x.size(), scalar.end.x.size());
    for (size_t i = 0; i < e.end.x.size(); ++i) {
      // Exact equality of doubles: the paths must agree bit for bit, not nearly.
      ASSERT_EQ(e.end.x[i], scalar.end.x[i]) << XpbdKernelsName(k) << ", node " << i;
      ASSERT_EQ(e.end.v[i], scalar.end.v[i]) << XpbdKernelsName(k) << ", node " << i;
    }
    ++compared;
  }
  EXPECT_GE(compared, 1);
}

TEST(XpbdKernels, AutoTakesASupportedPathAndUnsupportedOnesAreRefused) {
  const Scene scene = LoadScene(DefaultScenePath());
  const FlapLattice L = MakeFlapLattice(scene, 5, 5);
  const XpbdSheet sheet(MakeSheetSprings(L, 60, 15), MakeBendingHinges(L), L.size(), 7e-5);
  EXPECT_NE(sheet.kernels(), XpbdKernels::kAuto);
  EXPECT_TRUE(XpbdKernelsSupported(sheet.kernels()));
  for (XpbdKernels k : {XpbdKernels::kAvx2, XpbdKernels::kAvx512}) {
    if (XpbdKernelsSupported(k)) continue;
    EXPECT_THROW(XpbdSheet(MakeSheetSprings(L, 60, 15), MakeBendingHinges(L), L.size(), 7e-5, k), Error);
  }
}

}  // namespace
}  // namespace rb

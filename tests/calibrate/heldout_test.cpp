// The calibration holds on phantoms it was not tuned on, on every backend with fits: the fits committed for
// phantoms of other stiffnesses (data/phantom/phantom-40kpa-seed2.csv, phantom-120kpa-seed3.csv,
// made by `retractbench phantom synthesize --youngs-kpa 40 --seed 2` and `--youngs-kpa 120 --seed
// 3`; the fits in data/calibration/heldout/, each written by `retractbench calibrate` from the
// hand-set start, command in its provenance) and the shipped fit on the shipped phantom replay
// under 2.0 mm marker RMSE, and to the RMSE their provenance reports (they were written exactly),
// each replayed with the hold its provenance names (a fixed 60 steps, or an equilibrium hold).
#include <gtest/gtest.h>

#include <cstdio>
#include <regex>

#include "retractbench/calibrate/calibrate.h"
#include "retractbench/common/yaml_map.h"

namespace rb {
namespace {

// The replay a fit was made with, from its provenance ("hold 60 steps" or "equilibrium hold:
// nodes < S mm/s for Q steps, A-B steps"), so each fit is replayed as it was measured.
ReplayOptions ReplayOf(const std::string& provenance) {
  ReplayOptions r;
  std::smatch m;
  if (std::regex_search(provenance, m, std::regex("equilibrium hold: nodes < ([0-9.e+-]+) mm/s for ([0-9]+) steps, ([0-9]+)-([0-9]+) steps"))) {
    r.equilibrium_speed_mm_s = std::stod(m[1]);
    r.quiet_steps = std::stoi(m[2]);
    r.hold_steps = std::stoi(m[3]);
    r.max_hold_steps = std::stoi(m[4]);
  } else if (std::regex_search(provenance, m, std::regex("hold ([0-9]+) steps"))) {
    r.hold_steps = std::stoi(m[1]);
  } else {
    ADD_FAILURE() << "no replay in the provenance: " << provenance;
  }
  return r;
}

struct Fit {
  std::string backend, phantom, parameters;  // under the data directory
};

class HeldOut : public ::testing::TestWithParam<Fit> {};

TEST_P(HeldOut, FitReplaysUnderTwoMillimetresAndAsReported) {
  const Fit& f = GetParam();
  const Scene scene = LoadScene(DefaultScenePath());
  const PhantomMeasurements m = ReadMeasurements(DataDir() / f.phantom);
  const Parameters p = LoadBackendParameters(f.backend, DataDir() / f.parameters);
  const std::string provenance = YamlMap::LoadFile(DataDir() / f.parameters).String("provenance");
  const MarkerErrors e =
      CompareMarkers(m, SimulateProtocol(f.backend, scene, p, m, ReplayOf(provenance)), VisibleMarkers(m, 6.0));
  EXPECT_LE(e.overall_mm, 2.0) << f.parameters << " on " << f.phantom;
  // "marker RMSE A -> B mm" in the provenance: B is what the fit measured on the set it wrote.
  std::smatch match;
  ASSERT_TRUE(std::regex_search(provenance, match, std::regex("-> ([0-9.]+) mm"))) << provenance;
  EXPECT_NEAR(e.overall_mm, std::stod(match[1]), 0.005) << f.parameters;
  std::printf("%s on %s: %.3f mm\n", f.parameters.c_str(), f.phantom.c_str(), e.overall_mm);
}

INSTANTIATE_TEST_SUITE_P(
    Xpbd, HeldOut,
    ::testing::Values(Fit{"xpbd", "phantom/phantom-v1.csv", "calibration/xpbd.yaml"},
                      Fit{"xpbd", "phantom/phantom-40kpa-seed2.csv", "calibration/heldout/xpbd-40kpa.yaml"},
                      Fit{"xpbd", "phantom/phantom-120kpa-seed3.csv", "calibration/heldout/xpbd-120kpa.yaml"}));

// The Simbody engine backend's fits (2026-12-22), each from the hand-set start on equilibria.
INSTANTIATE_TEST_SUITE_P(
    Simbody, HeldOut,
    ::testing::Values(Fit{"simbody", "phantom/phantom-v1.csv", "calibration/simbody.yaml"},
                      Fit{"simbody", "phantom/phantom-40kpa-seed2.csv", "calibration/heldout/simbody-40kpa.yaml"},
                      Fit{"simbody", "phantom/phantom-120kpa-seed3.csv", "calibration/heldout/simbody-120kpa.yaml"}));

// The refits made on quasi-static equilibria with Ceres's LM (docs/calibration.md, "Fits on
// equilibria"), replayed with the equilibrium hold their provenance names. Not shipped: the
// shipped sets stay what the committed results were made with.
INSTANTIATE_TEST_SUITE_P(
    Refits, HeldOut,
    ::testing::Values(Fit{"xpbd", "phantom/phantom-v1.csv", "calibration/refits/xpbd.yaml"},
                      Fit{"xpbd", "phantom/phantom-40kpa-seed2.csv", "calibration/refits/xpbd-40kpa.yaml"},
                      Fit{"xpbd", "phantom/phantom-120kpa-seed3.csv", "calibration/refits/xpbd-120kpa.yaml"}));
// (The simbody refits of the same day were of the former simbody backend, whose parameters the
// Simbody engine backend no longer reads; they were removed, docs/calibration.md.)

}  // namespace
}  // namespace rb

// The phantom measurement CSV: round trip and refusal of malformed files naming file and line.
#include <gtest/gtest.h>

#include <cmath>

#include "retractbench/calibrate/calibrate.h"
#include "retractbench/calibrate/measurements.h"
#include "retractbench/calibrate/replay.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

PhantomMeasurements Small() {
  PhantomMeasurements m;
  m.metadata = {"phantom-v1", "test", "3", "hand-made", 0.5};
  m.layout = {{-0.02, 0.01}, {0.03, -0.02}};
  m.rest = {{-0.02, 0.01, 0.02}, {0.03, -0.02, 0.025}};
  for (int g = 0; g < 2; ++g) {
    GraspTrial t;
    t.point = {0.01 * g, 0.005};
    for (int k = 0; k < 3; ++k) {
      t.displacement.emplace_back(-0.001 * (k + 1), 0, 0.002 * (k + 1));
      t.markers.push_back({{0.001 * k, 0.002 * g, 0.03}, {0.004, 0.005, 0.006 + 0.001 * k}});
    }
    m.grasps.push_back(t);
  }
  return m;
}

std::string ExpectError(const std::string& text) {
  try {
    ParseMeasurements(text, "bad.csv");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(PhantomMeasurements, RoundTripsThroughTheCsv) {
  const PhantomMeasurements m = Small();
  const PhantomMeasurements r = ParseMeasurements(FormatMeasurements(m), "mem.csv");
  EXPECT_EQ(r.metadata.seed, "3");
  EXPECT_DOUBLE_EQ(r.metadata.noise_sigma_mm, 0.5);
  ASSERT_EQ(r.layout.size(), 2u);
  ASSERT_EQ(r.grasps.size(), 2u);
  ASSERT_EQ(r.grasps[1].markers.size(), 3u);
  EXPECT_EQ(r.num_positions(), m.num_positions());
  EXPECT_NEAR((r.grasps[1].markers[2][1] - m.grasps[1].markers[2][1]).norm(), 0, 1e-9);
  EXPECT_NEAR((r.grasps[1].displacement[2] - m.grasps[1].displacement[2]).norm(), 0, 1e-9);
  EXPECT_NEAR((r.grasps[1].point - m.grasps[1].point).norm(), 0, 1e-9);
  EXPECT_EQ(FormatMeasurements(r), FormatMeasurements(m));
}

TEST(PhantomMeasurements, RefusesMalformedFilesNamingFileAndLine) {
  const std::string good = FormatMeasurements(Small());
  // Line 12 is the first rest row, line 14 the first grasp row (10 metadata lines, 1 header).
  EXPECT_NE(ExpectError(Replace(good, "# units: mm", "# units: cm")).find("bad.csv:4: metadata 'units'"), std::string::npos);
  EXPECT_NE(ExpectError(Replace(good, "# frame: scene\n", "")).find("missing metadata '# frame"), std::string::npos);
  EXPECT_NE(ExpectError(Replace(good, "rest,,,,,,,0,-20.0000", "rest,,,,,,,0,abc")).find("bad.csv:12: column 'marker_x_mm'"), std::string::npos);
  EXPECT_NE(ExpectError(Replace(good, "rest,,,,,,,1,", "rest,,,,,,,2,")).find("bad.csv:13: column 'marker'"), std::string::npos);
  EXPECT_NE(ExpectError(Replace(good, "0,0.0000,5.0000,0,", "0,0.0000,5.0000,1,")).find("bad.csv:14: column 'step'"), std::string::npos);
  EXPECT_NE(ExpectError(Replace(good, "0,0.0000,5.0000,0,-1.0000,0.0000,2.0000,0,", "1,0.0000,5.0000,0,-1.0000,0.0000,2.0000,0,")).find("bad.csv:14: column 'grasp'"), std::string::npos);
  EXPECT_NE(ExpectError(good.substr(0, good.rfind("\n", good.size() - 2) + 1)).find("the last step is missing markers"), std::string::npos);
  EXPECT_NE(ExpectError(Replace(good, "grasp,grasp_x_mm", "grasp;grasp_x_mm")).find("bad.csv:11: expected the column header"), std::string::npos);
  EXPECT_NE(ExpectError(good + "1,10.0000,5.0000,3\n").find("expected 13 columns"), std::string::npos);
  EXPECT_NE(ExpectError("").find("no column header"), std::string::npos);
  EXPECT_THROW(ReadMeasurements("/nonexistent/phantom.csv"), Error);
}

TEST(PhantomMeasurements, ReplayReplacesEveryMarkerInTheProtocolsOrder) {
  const PhantomMeasurements m = Small();
  MarkerPositions x;
  for (int i = 0; i < m.num_positions(); ++i) x.emplace_back(0.001 * i, 0, 0);
  const PhantomMeasurements r = WithSimulatedMarkers(m, x, "xpbd");
  EXPECT_EQ(MeasuredPositions(r), x);
  EXPECT_EQ(r.layout, m.layout);
  EXPECT_EQ(r.grasps[1].displacement, m.grasps[1].displacement);
  EXPECT_EQ(r.metadata.model, "xpbd backend");
  EXPECT_EQ(r.metadata.noise_sigma_mm, 0);
  EXPECT_TRUE(r.metadata.seed.empty());
  x.pop_back();
  EXPECT_THROW(WithSimulatedMarkers(m, x, "xpbd"), Error);
}

TEST(CalibrationReport, JsonHoldsTheFitAndNullForAnUnknownDeviation) {
  CalibrationReport r;
  r.backend = "simbody";
  r.before.overall_mm = 2;
  r.after.overall_mm = 0.5;
  r.after.per_grasp_mm = {0.4, 0.6};
  r.parameters = {{"youngs_modulus", "kPa", 40, 55, 1.5}, {"damping", "", 1, 2, NAN}};
  const nlohmann::json j = CalibrationReportJson(r);
  EXPECT_EQ(j["backend"], "simbody");
  EXPECT_EQ(j["rmse_after_mm"], 0.5);
  EXPECT_EQ(j["per_grasp_rmse_after_mm"], nlohmann::json({0.4, 0.6}));
  EXPECT_EQ(j["parameters"]["youngs_modulus"], 55);
  EXPECT_EQ(j["parameters_before"]["youngs_modulus"], 40);
  EXPECT_EQ(j["std_dev"]["youngs_modulus"], 1.5);
  EXPECT_TRUE(j["std_dev"]["damping"].is_null());
}

}  // namespace
}  // namespace rb

#include "retractbench/demos/dvrk_import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "retractbench/common/error.h"
#include "retractbench/common/random.h"
#include "retractbench/demos/psm_kinematics.h"
#include "test_support.h"

namespace rb {
namespace {

using testing_support::TestScene;
using testing_support::TestTask;

// The registration used below: the PSM base rotated 90 degrees about z from the scene, offset.
constexpr char kRegistration[] =
    "rotation: [0, -1, 0, 1, 0, 0, 0, 0, 1]\n"
    "translation_mm: [10, -5, 20]\n"
    "position_units: mm\n";

Registration TestRegistration() { return ParseRegistration(kRegistration, "reg.yaml"); }

// A recorded retraction in the scene frame (m): over the tumour, down to the fat, up to p_T,
// along smooth curves at about 30 mm/s; returned as CSV of PSM-frame positions in mm.
std::string RecordingCsv(const Registration& reg, double* duration) {
  const Scene& s = TestScene();
  const Eigen::Vector3d a(0.035, 0.015, 0.055), b(0.017, 0.002, 0.045), c(0.017, 0.002, 0.036);
  const Eigen::Vector3d d = s.target;
  std::string csv = "# a synthetic recording\ntime,x,y,z,jaw\n";
  const double rate = 100;  // Hz: slower than the task's 240 Hz steps, so resampling interpolates
  int n = 0;
  auto emit = [&](const Eigen::Vector3d& p_scene, double jaw) {
    const Eigen::Vector3d p = reg.rotation.transpose() * (p_scene - reg.translation) / reg.position_scale;
    char line[160];
    std::snprintf(line, sizeof line, "%.4f,%.6f,%.6f,%.6f,%.3f\n", n / rate, p.x(), p.y(), p.z(), jaw);
    csv += line;
    ++n;
  };
  auto segment = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to, double seconds, double jaw) {
    const int m = static_cast<int>(seconds * rate);
    for (int i = 0; i < m; ++i) {
      const double u = 0.5 - 0.5 * std::cos(M_PI * i / m);  // smooth start and stop
      emit(from + u * (to - from) + Eigen::Vector3d(0, 0.002 * std::sin(M_PI * u), 0), jaw);
    }
  };
  segment(a, b, 1.0, 0.8);
  segment(b, c, 1.0, 0.8);
  segment(c, d, 2.5, 0.0);
  emit(d, 0.0);
  *duration = (n - 1) / rate;
  return csv;
}

TEST(DvrkImportTest, RegistrationIsValidated) {
  const Registration r = TestRegistration();
  EXPECT_DOUBLE_EQ(r.position_scale, 1e-3);
  EXPECT_LT((r.translation - Eigen::Vector3d(0.010, -0.005, 0.020)).norm(), 1e-15);
  EXPECT_THROW(ParseRegistration("rotation: [1, 0, 0, 0, 1, 0, 0, 0, 2]\ntranslation_mm: [0, 0, 0]\nposition_units: m\n", "r"), Error);
  EXPECT_THROW(ParseRegistration("rotation: [1, 0, 0, 0, 1, 0, 0, 0, -1]\ntranslation_mm: [0, 0, 0]\nposition_units: m\n", "r"), Error);
  EXPECT_THROW(ParseRegistration("rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1]\ntranslation_mm: [0, 0, 0]\nposition_units: ft\n", "r"), Error);
}

// The quantiser alone: while the goal moves at most one step per axis per step, tracking the
// absolute goal keeps the tip within half a step of it per axis (no drift).
TEST(DvrkImportTest, QuantiserErrorIsAtMostHalfAStepPerAxis) {
  Rng rng(MixSeed(5));
  const double step = 0.5e-3;
  Eigen::Vector3d goal(0.01, -0.02, 0.05), tip = goal;
  double worst = 0;
  for (int k = 0; k < 20000; ++k) {
    for (int i = 0; i < 3; ++i) goal[i] += rng.Uniform(-step, step);
    const TaskAction a = QuantisedAction(tip, goal, step);
    for (int i = 0; i < 3; ++i) tip[i] += a[i] * step;
    worst = std::max(worst, (tip - goal).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 0.5 * step + 1e-12);
  EXPECT_GT(worst, 0.4 * step);  // the bound is tight
}

TEST(DvrkImportTest, TipRecordingImportsWithinTheBoundAndSucceeds) {
  const Registration reg = TestRegistration();
  double duration = 0;
  const DvrkRecording rec = ParseDvrkCsv(RecordingCsv(reg, &duration), "rec.csv", reg);
  EXPECT_FALSE(rec.joints);
  EXPECT_LT((rec.tip.front() - Eigen::Vector3d(0.035, 0.015, 0.055)).norm(), 1e-8);
  EXPECT_NEAR(rec.time.back() - rec.time.front(), duration, 1e-9);
  const DvrkImportResult r = ImportDvrk(TestTask(), rec);
  EXPECT_TRUE(r.track.success);
  EXPECT_TRUE(r.episode.success());
  EXPECT_GE(r.track.first_grasp_step, 0);
  EXPECT_LE(r.track.max_axis_speed, 0.5e-3);  // slow enough for the bound below
  // Discretisation bound: half a step (0.25 mm) per axis; the tissue never blocks the tip.
  EXPECT_LE(r.track.max_axis_deviation, 0.25e-3 + 1e-9);
  EXPECT_GT(r.jaw_close_s, 0);
  // The replayed episode is a valid demonstration of the scene.
  const DemoSet demos{{TestScene().name, "dvrk", "test", "xpbd", "", {}}, {r.episode}};
  EXPECT_NO_THROW(ParseDemoSet(FormatDemoSet(demos), "mem.csv", TestScene()));
}

TEST(DvrkImportTest, JointRecordingGoesThroughTheForwardKinematics) {
  const Registration reg = TestRegistration();
  const std::string csv =
      "time,q1,q2,q3,q4,q5,q6,jaw\n"
      "0.00,0.2,-0.1,0.12,0,0,0,0.5\n"
      "0.01,0.2,-0.1,0.121,0,0,0,0.5\n";
  const DvrkRecording rec = ParseDvrkCsv(csv, "joints.csv", reg);
  EXPECT_TRUE(rec.joints);
  const Eigen::Vector3d expected = reg.rotation * PsmForwardKinematics({0.2, -0.1, 0.121, 0, 0, 0}).translation() + reg.translation;
  EXPECT_LT((rec.tip[1] - expected).norm(), 1e-15);
}

TEST(DvrkImportTest, ResamplingInterpolatesAtTheStep) {
  DvrkRecording rec;
  rec.time = {0, 1};
  rec.tip = {Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 3)};
  rec.jaw = {0, 0};
  const std::vector<Eigen::Vector3d> r = Resample(rec, 0.25);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_LT((r[1] - Eigen::Vector3d(0.25, 0.5, 0.75)).norm(), 1e-15);
  EXPECT_LT((r[4] - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
}

std::string RefusedWith(const std::string& csv) {
  try {
    ParseDvrkCsv(csv, "bad.csv", TestRegistration());
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(DvrkImportTest, BadCsvIsRefusedWithTheLine) {
  EXPECT_NE(RefusedWith("time,x,y\n0,1,2\n").find("bad.csv:1: expected the header"), std::string::npos);
  EXPECT_NE(RefusedWith("# c\ntime,x,y,z,jaw\n0,1,2,3,0\n0.1,1,2,x,0\n").find("bad.csv:4: column 'z'"), std::string::npos);
  EXPECT_NE(RefusedWith("time,x,y,z,jaw\n0,1,2,3,0\n0.1,1,2,3\n").find("bad.csv:3: expected 5 columns"), std::string::npos);
  EXPECT_NE(RefusedWith("time,x,y,z,jaw\n0,1,2,3,0\n0,1,2,3,0\n").find("bad.csv:3: time"), std::string::npos);
  EXPECT_NE(RefusedWith("time,x,y,z,jaw\n0,1,2,3,0\n").find("at least two samples"), std::string::npos);
}

TEST(DvrkImportTest, StartOutsideTheSceneIsRefused) {
  DvrkRecording rec;
  rec.time = {0, 1};
  rec.tip = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // the kidney centre
  rec.jaw = {0, 0};
  EXPECT_THROW(ImportDvrk(TestTask(), rec), Error);
}

}  // namespace
}  // namespace rb

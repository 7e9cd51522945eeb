// value_line.csv as the report reads and draws it.
#include <gtest/gtest.h>

#include <filesystem>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/reports/figures.h"
#include "retractbench/reports/runs.h"

namespace rb {
namespace {

namespace fs = std::filesystem;

const char* kHeader =
    "checkpoint_step,fraction,x_mm,y_mm,z_mm,to_target_mm,V_extrinsic,V_gail,px_0,px_m,px_p,py_0,py_m,py_p,"
    "pz_0,pz_m,pz_p,entropy,dx_mm,dy_mm,dz_mm,cos_to_target\n";

std::string Row(long long step, double fraction, double to_target, const std::string& cos) {
  return std::to_string(step) + "," + std::to_string(fraction) + ",-10,0,37," + std::to_string(to_target) +
         ",-3.5,1.25,0.4,0.3,0.3,0.4,0.3,0.3,0.4,0.3,0.3,3.1,0.01,0,0.02," + cos + "\n";
}

fs::path Write(const std::string& text) {
  const fs::path p = fs::temp_directory_path() / "rb_value_line_test.csv";
  WriteFileAtomic(p, text);
  return p;
}

TEST(ValueLineReport, RegroupsRowsPerCheckpointForTheFigure) {
  const std::string csv = std::string(kHeader) + Row(250000, 0, 30, "0.5") + Row(250000, 1, 0, "") +
                          Row(1000000, 0, 30, "-0.25") + Row(1000000, 1, 0, "1");
  const ValueLineRecord r = ReadValueLine(Write(csv));
  EXPECT_EQ(r.signals, (std::vector<std::string>{"extrinsic", "gail"}));
  ASSERT_EQ(r.by_checkpoint.size(), 2u);
  EXPECT_EQ(r.by_checkpoint[0].first, 250000);
  EXPECT_EQ(r.by_checkpoint[0].second,
            "to_target_mm,V_extrinsic,V_gail,cos_to_target,entropy\n30.000000,-3.5,1.25,0.5,3.1\n0.000000,-3.5,1.25,,3.1\n");
  const Figure f = ValueLineFigure("value_line-x", "title", r);
  EXPECT_EQ(f.data.size(), 2u);
  EXPECT_TRUE(f.data.count("value_line-x-1000000.csv"));
  EXPECT_NE(f.body.find("layout 1,3"), std::string::npos);
}

TEST(ValueLineReport, HostileFilesAreRefusedWithFileAndLine) {
  for (const std::string& bad : {std::string("step,fraction\n1,0\n"),
                                 std::string(kHeader),
                                 std::string(kHeader) + Row(-5, 0, 30, "0.5"),
                                 std::string(kHeader) + Row(5, 0, 30, "2"),
                                 std::string(kHeader) + "5,0,-10,0,37,30,nan,1,0.4,0.3,0.3,0.4,0.3,0.3,0.4,0.3,0.3,3.1,0,0,0,\n",
                                 std::string(kHeader) + "5,0,1\n",
                                 std::string(kHeader) + "# comment\n"}) {
    try {
      ReadValueLine(Write(bad));
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("rb_value_line_test.csv"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace rb

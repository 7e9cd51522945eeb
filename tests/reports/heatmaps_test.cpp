#include "retractbench/reports/heatmaps.h"

#include <gtest/gtest.h>

#include "retractbench/common/error.h"
#include "retractbench/reports/figures.h"
#include "retractbench/reports/tables.h"
#include "test_dir.h"

namespace rb {
namespace {

EvaluationRecord Eval(double base) {
  EvaluationRecord e;
  e.backend = "xpbd";
  for (int i = 0; i < 49; ++i) {
    StartRecord s;
    s.success = i != 48;  // the last start fails: counts 0 whatever its exposure
    s.exposure = base + i / 100.0;
    e.per_start.push_back(s);
  }
  return e;
}

TEST(Heatmaps, CellsAreInGridOrderXFastestWithSceneCoordinates) {
  const SceneOutline o;
  const EvaluationRecord a = Eval(0.0), b = Eval(0.2);
  const std::vector<HeatmapCell> cells = ExposureGrid({&a, &b}, o);
  ASSERT_EQ(cells.size(), 49u);
  EXPECT_EQ(cells[0].ix, 0);
  EXPECT_EQ(cells[0].iy, 0);
  EXPECT_DOUBLE_EQ(cells[0].x_mm, -25);
  EXPECT_DOUBLE_EQ(cells[0].y_mm, -30);
  EXPECT_EQ(cells[1].ix, 1);
  EXPECT_EQ(cells[1].iy, 0);
  EXPECT_NEAR(cells[1].x_mm, -25 + 70.0 / 6, 1e-12);
  EXPECT_EQ(cells[7].ix, 0);
  EXPECT_EQ(cells[7].iy, 1);
  EXPECT_DOUBLE_EQ(cells[7].y_mm, -20);
  EXPECT_DOUBLE_EQ(cells[48].x_mm, 45);
  EXPECT_DOUBLE_EQ(cells[48].y_mm, 30);
  EXPECT_NEAR(cells[10].exposure, (0.10 + 0.30) / 2, 1e-12);  // mean over the two seeds
  EXPECT_DOUBLE_EQ(cells[48].exposure, 0);                     // unsuccessful counts 0
  EXPECT_DOUBLE_EQ(cells[48].success_rate, 0);
}

TEST(Heatmaps, CsvRowsFollowTheGrid) {
  const SceneOutline o;
  const EvaluationRecord a = Eval(0.0);
  const Table t = ParseCsv(HeatmapCsv(ExposureGrid({&a}, o)), "heatmap.csv");
  ASSERT_EQ(t.rows.size(), 49u);
  EXPECT_EQ(t.columns[0], "ix");
  EXPECT_EQ(t.columns[4], "exposure");
  EXPECT_EQ(t.rows[8][0], "1");  // index 8 = (ix 1, iy 1)
  EXPECT_EQ(t.rows[8][1], "1");
  EXPECT_EQ(t.rows[8][4], "0.08");
}

TEST(Heatmaps, GraspDistanceIsTheMeanOverTheSeedsThatGrasped) {
  const SceneOutline o;
  EvaluationRecord a = Eval(0.0), b = Eval(0.0);
  a.per_start[3].grasp_to_tumour_mm = 10.0;
  b.per_start[3].grasp_to_tumour_mm = 20.0;
  a.per_start[4].grasp_to_tumour_mm = 6.0;  // b never grasped from start 4
  const std::vector<HeatmapCell> cells = ExposureGrid({&a, &b}, o);
  EXPECT_DOUBLE_EQ(cells[3].grasp_to_tumour_mm, 15.0);
  EXPECT_DOUBLE_EQ(cells[3].grasp_rate, 1.0);
  EXPECT_DOUBLE_EQ(cells[4].grasp_to_tumour_mm, 6.0);
  EXPECT_DOUBLE_EQ(cells[4].grasp_rate, 0.5);
  EXPECT_TRUE(std::isnan(cells[5].grasp_to_tumour_mm));
  EXPECT_DOUBLE_EQ(cells[5].grasp_rate, 0.0);
  const Table t = ParseCsv(HeatmapCsv(cells), "heatmap.csv");
  EXPECT_EQ(t.columns[7], "grasp_rate");
  EXPECT_EQ(t.columns[8], "grasp_to_tumour_mm");
  EXPECT_EQ(t.rows[3][8], "15");
  EXPECT_EQ(t.rows[5][8], "");  // never grasped: an empty cell
  // The figure colours by that column, bright near the tumour. gnuplot skips a row with an empty
  // value, and `with image` then infers a wrong grid or fails ("Unexpected line of data in
  // matrix"), so a panel with an empty cell draws boxes, one per cell, and leaves it blank.
  const Figure f = GraspHeatmapFigure("xpbd", {{"ppo", cells}}, o);
  EXPECT_EQ(f.name, "grasp_heatmap-xpbd");
  EXPECT_EQ(f.body.find("with image"), std::string::npos) << f.body;
  EXPECT_NE(f.body.find("using 3:4:(5.83333):(5):9 with boxxyerror fc palette"), std::string::npos) << f.body;
  EXPECT_NE(f.body.find("set cbrange [0:40]"), std::string::npos) << f.body;
  EXPECT_NE(f.body.find("0 \"#fde725\""), std::string::npos) << f.body;
  TestDir dir;
  EXPECT_EQ(RenderFigure(f, dir.path(), GnuplotOptions()), "");  // gnuplot draws it, no warnings
  // Without an empty cell the panel is an image, as it always was.
  std::vector<HeatmapCell> full = cells;
  for (HeatmapCell& c : full) {
    if (std::isnan(c.grasp_to_tumour_mm)) c.grasp_to_tumour_mm = 30;
  }
  const Figure g = GraspHeatmapFigure("xpbd", {{"ppo", full}}, o);
  EXPECT_NE(g.body.find("using 3:4:9 with image"), std::string::npos) << g.body;
  EXPECT_EQ(g.body.find("boxxyerror"), std::string::npos) << g.body;
}

TEST(Heatmaps, TeAtTargetIsTheMeanOverTheSeedsThatReachedItWithTheirCount) {
  const SceneOutline o;
  EvaluationRecord a = Eval(0.0), b = Eval(0.2);
  b.per_start[10].success = false;  // only a reached p_T from start 10
  const std::vector<HeatmapCell> cells = ExposureGrid({&a, &b}, o);
  EXPECT_NEAR(cells[11].exposure_at_target, (0.11 + 0.31) / 2, 1e-12);
  EXPECT_EQ(cells[11].reached_target, 2);
  EXPECT_NEAR(cells[10].exposure_at_target, 0.10, 1e-12);  // a's alone, where ATE counts b's 0
  EXPECT_NEAR(cells[10].exposure, 0.05, 1e-12);
  EXPECT_EQ(cells[10].reached_target, 1);
  EXPECT_TRUE(std::isnan(cells[48].exposure_at_target));  // neither did
  EXPECT_EQ(cells[48].reached_target, 0);
  const Table t = ParseCsv(HeatmapCsv(cells), "heatmap.csv");
  EXPECT_EQ(t.columns[9], "exposure_at_target");
  EXPECT_EQ(t.columns[10], "reached_target");
  EXPECT_EQ(t.rows[10][9], "0.1");
  EXPECT_EQ(t.rows[10][10], "1");
  EXPECT_EQ(t.rows[48][9], "");
  const Figure f = TargetExposureHeatmapFigure("bullet", {{"gail", cells}}, o);
  EXPECT_EQ(f.name, "target_exposure_heatmap-bullet");
  EXPECT_NE(f.body.find("using 3:4:(5.83333):(5):10 with boxxyerror"), std::string::npos) << f.body;
  EXPECT_NE(f.body.find("(valid(10) ? sprintf(\"%.2f/%d\", $10, $11) : \"\")"), std::string::npos) << f.body;
  TestDir dir;
  EXPECT_EQ(RenderFigure(f, dir.path(), GnuplotOptions()), "");
  // A policy that never reaches p_T (PPO here) has no value anywhere: the panel stays blank and
  // gnuplot still draws the figure.
  std::vector<HeatmapCell> none = cells;
  for (HeatmapCell& c : none) {
    c.exposure_at_target = NAN;
    c.reached_target = 0;
  }
  const Figure g = TargetExposureHeatmapFigure("bullet", {{"ppo", none}, {"gail", cells}}, o);
  EXPECT_EQ(RenderFigure(g, dir.path(), GnuplotOptions()), "");
}

TEST(Heatmaps, MoreThanFourPanelsWrapIntoRowsOfFourThatKeepThePanelSize) {
  const SceneOutline o;
  const EvaluationRecord e = Eval(0.0);
  const std::vector<HeatmapCell> cells = ExposureGrid({&e}, o);
  struct Expected {
    int panels;
    std::string layout;
    double width, height;  // Figure's scales
  };
  // Up to 4: one row as always (0.75 of the default width per panel, 1.1 high); then rows of 4
  // panels, the figure 1.06 higher per row and 0.04 for the title.
  const Expected expected[] = {{1, "1,1", 1.0, 1.1},  {2, "1,2", 1.5, 1.1},  {3, "1,3", 2.25, 1.1},
                               {4, "1,4", 3.0, 1.1},  {5, "2,4", 3.0, 2.16}, {8, "2,4", 3.0, 2.16},
                               {9, "3,4", 3.0, 3.22}, {27, "7,4", 3.0, 7.46}};
  for (const Expected& x : expected) {
    std::map<std::string, std::vector<HeatmapCell>, AlgoOrder> by_algo;
    for (int i = 0; i < x.panels; ++i) by_algo[std::string("v") + char('a' + i / 10) + char('0' + i % 10)] = cells;
    for (const Figure& f : {HeatmapFigure("xpbd", by_algo, o), GraspHeatmapFigure("xpbd", by_algo, o)}) {
      EXPECT_NE(f.body.find("set multiplot layout " + x.layout + " title"), std::string::npos) << x.panels;
      EXPECT_EQ(f.width_scale, x.width) << x.panels;  // exactly: the scripts of up to 4 are unchanged
      EXPECT_NEAR(f.height_scale, x.height, 1e-12) << x.panels;
      if (x.panels <= 4) {
        EXPECT_EQ(f.height_scale, 1.1);
      }
      EXPECT_EQ(f.body.find("noenhanced"), std::string::npos);  // no '_' in these names
    }
  }
  // Panels are lettered a to z, then aa, ab...
  std::map<std::string, std::vector<HeatmapCell>, AlgoOrder> many;
  for (int i = 0; i < 28; ++i) many[std::string("v") + char('a' + i / 10) + char('0' + i % 10)] = cells;
  const Figure f = HeatmapFigure("xpbd", many, o);
  EXPECT_NE(f.body.find("set title '(z) VC5'\n"), std::string::npos) << f.body;
  EXPECT_NE(f.body.find("set title '(aa) VC6'\n"), std::string::npos) << f.body;
  EXPECT_NE(f.body.find("set title '(ab) VC7'\n"), std::string::npos) << f.body;
}

TEST(Heatmaps, RefusesAWrongNumberOfStarts) {
  const SceneOutline o;
  EvaluationRecord e = Eval(0.0);
  e.per_start.pop_back();
  EXPECT_THROW(ExposureGrid({&e}, o), Error);
}

TEST(PolicyFieldFigure, DrawsBothGripperStatesFromItsDataAndRenders) {
  const std::string csv =
      "x_mm,y_mm,z_mm,grasped,dx_mm,dy_mm,dz_mm,entropy,cos_to_goal\n"
      "0,0,40,0,0.5,0,-0.5,0.1,0.9\n"
      "0,0,40,1,-0.5,0,0.5,0.1,\n";
  FieldSlice slice;
  slice.kidney_semi_x = 55;
  slice.kidney_semi_z = 25;
  slice.tumour_x = 15;
  slice.tumour_z = 26;
  slice.tumour_radius = 7;
  slice.target_x = -20;
  slice.target_z = 65;
  const Figure f = PolicyFieldFigure("policy_field", "A field", csv, slice);
  ASSERT_EQ(f.data.count("policy_field.csv"), 1u);
  EXPECT_EQ(f.data.at("policy_field.csv"), csv);
  EXPECT_NE(f.body.find("($4 == 0 ? $1 : 1/0)"), std::string::npos) << f.body;
  EXPECT_NE(f.body.find("($4 == 1 ? $1 : 1/0)"), std::string::npos) << f.body;
  EXPECT_NE(f.body.find("ellipse center 0,0 size 110,50"), std::string::npos) << f.body;
  EXPECT_NE(f.body.find("circle center 15,26 size 7"), std::string::npos) << f.body;
  TestDir dir;
  GnuplotOptions g;
  EXPECT_EQ(RenderFigure(f, dir.path(), g), "");  // gnuplot accepts the script without warnings
  for (const char* ext : {".svg", ".png", ".pdf", ".gp", ".csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / ("policy_field" + std::string(ext)))) << ext;
  }
}

}  // namespace
}  // namespace rb

// The report's handling of suite variants: run folders named by variant, validation files,
// the variants table and its choice rule (docs/experiments.md).
#include <algorithm>
#include <cstdlib>
#include <set>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/testing/fake_runs.h"
#include "retractbench/reports/figures.h"
#include "retractbench/reports/report.h"
#include "retractbench/reports/tables.h"
#include "have_gnuplot.h"
#include "test_dir.h"

namespace rb {
namespace {
namespace fs = std::filesystem;

// A validation-<backend>.json over phantom-v1's 6 x 6 validation grid, every start with TE `te`
// (0: no success).
std::string ValidationJson(const std::string& backend, double te) {
  nlohmann::json per = nlohmann::json::array();
  for (int iy = 0; iy < 6; ++iy) {
    for (int ix = 0; ix < 6; ++ix) {
      const double x = -19.1666667 + ix * (39.1666667 + 19.1666667) / 5, y = -25 + iy * 10.0;
      per.push_back({{"start_mm", {x, y, 50}}, {"success", te > 0}, {"tear", false}, {"steps", 100},
                     {"grasp_to_tumour_mm", nullptr},
                     {"exposure", te > 0 ? nlohmann::json(te) : nlohmann::json(nullptr)}});
    }
  }
  return nlohmann::json{{"backend", backend}, {"success_rate", te > 0 ? 1.0 : 0.0}, {"tear_rate", 0.0},
                        {"per_start", per}}
             .dump(2);
}

// Copies each seed of <backend>-<algo> to <backend>-<variant>, marked as a variant in its manifest.
void AddVariant(const fs::path& runs, const std::string& backend, const std::string& algo,
                const std::string& variant, int seeds,
                const std::string& changes = "overrides {normalize: true}") {
  for (int seed = 1; seed <= seeds; ++seed) {
    const std::string suffix = "-seed" + std::to_string(seed);
    const fs::path to = runs / (backend + "-" + variant + suffix);
    fs::copy(runs / (backend + "-" + algo + suffix), to, fs::copy_options::recursive);
    nlohmann::json m = nlohmann::json::parse(ReadFile(to / "manifest.json"));
    m["variant"] = variant;
    m["variant_changes"] = changes;
    WriteFileAtomic(to / "manifest.json", m.dump(2));
  }
}

// Sets every episode's length (2500: never succeeded; less: succeeded) of a run.
void SetEpisodeLengths(const fs::path& run, int length) {
  std::string out = "step,episode,return,length,reward_extrinsic,reward_gail\n";
  for (int i = 1; i <= 40; ++i) {
    out += std::to_string(i * 5000) + "," + std::to_string(i) + ",-100," + std::to_string(length) + ",-100,0\n";
  }
  WriteFileAtomic(run / "episodes.csv", out);
}

struct Fixture {
  TestDir dir;
  fs::path runs;
  explicit Fixture(std::vector<std::string> backends = {"xpbd"}) : runs(dir.path() / "runs") {
    FakeRunsOptions f;
    f.backends = std::move(backends);
    f.seeds = 2;
    f.steps = 200000;
    f.frames = false;
    f.policy_fields = false;
    WriteFakeRuns(runs, f);
  }
  Table Report(ReportOptions o = {}) const {
    o.gnuplot.render = false;
    o.bootstrap.resamples = 2000;
    o.copy_runs = true;
    WriteReport(runs, dir.path() / "report", o);
    return ParseCsv(ReadFile(dir.path() / "report/tables/variants.csv"), "variants.csv");
  }
};

TEST(VariantsReport, VariantsSitBesideTheirBaselineAndTheRuleChoosesOnValidation) {
  Fixture f;
  AddVariant(f.runs, "xpbd", "gail", "gail-better", 2);
  AddVariant(f.runs, "xpbd", "gail", "gail-same", 2);
  for (int seed = 1; seed <= 2; ++seed) {
    const std::string s = "-seed" + std::to_string(seed);
    WriteFileAtomic(f.runs / ("xpbd-gail" + s) / "validation-xpbd.json", ValidationJson("xpbd", 0.2));
    WriteFileAtomic(f.runs / ("xpbd-gail-same" + s) / "validation-xpbd.json", ValidationJson("xpbd", 0.2));
    WriteFileAtomic(f.runs / ("xpbd-gail-better" + s) / "validation-xpbd.json", ValidationJson("xpbd", 0.8));
  }
  const Table t = f.Report();
  ASSERT_EQ(t.columns.size(), 13u);
  EXPECT_EQ(t.columns[5], "Validation ATE [95% CI]");
  // PPO has no variants: no rows. GAIL, then its variants by name.
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][1], "gail");
  EXPECT_EQ(t.rows[0][2], "");
  EXPECT_EQ(t.rows[0][5], "0.200 [0.200, 0.200]");
  EXPECT_EQ(t.rows[0][6], "");
  EXPECT_EQ(t.rows[1][1], "gail-better");
  EXPECT_EQ(t.rows[1][2], "gail");
  EXPECT_EQ(t.rows[1][3], "overrides {normalize: true}");
  EXPECT_EQ(t.rows[1][4], "2");
  EXPECT_EQ(t.rows[1][5], "0.800 [0.800, 0.800]");
  EXPECT_EQ(t.rows[1][6], "0.600 [0.600, 0.600]");
  // The same evaluation files as the baseline: the ATE is the baseline's, the difference 0.
  EXPECT_EQ(t.rows[1][7], t.rows[0][7]);
  EXPECT_EQ(t.rows[1][8].substr(0, 5), "0.000");
  EXPECT_EQ(t.rows[1][12], "chosen (validation)");
  EXPECT_EQ(t.rows[2][1], "gail-same");
  EXPECT_EQ(t.rows[2][6], "0.000 [0.000, 0.000]");
  EXPECT_EQ(t.rows[2][12], "");
  EXPECT_EQ(t.rows[0][12], "");

  // The other tables carry the variants as algorithms of their own; the curves are in their figure.
  const fs::path out = f.dir.path() / "report";
  EXPECT_FALSE(fs::exists(out / "figures/learning_curves-xpbd-gail-better.csv"));
  EXPECT_TRUE(fs::is_regular_file(out / "figures/variant_curves-xpbd-gail-better.csv"));
  const Table runs = ParseCsv(ReadFile(out / "tables/runs.csv"), "runs.csv");
  EXPECT_EQ(runs.rows.size(), 8u);
  const Table ate = ParseCsv(ReadFile(out / "tables/ate.csv"), "ate.csv");
  ASSERT_EQ(ate.rows.size(), 4u);
  EXPECT_EQ(ate.rows[0][1], "ppo");
  EXPECT_EQ(ate.rows[3][1], "gail-same");
  EXPECT_EQ(ate.rows[3][6], "");  // no paper value for a variant
  EXPECT_NE(ReadFile(out / "index.html").find("id=\"variants\""), std::string::npos);
  // --copy-runs copies the validation files, and the copy rebuilds the same table.
  EXPECT_TRUE(fs::is_regular_file(out / "runs/xpbd-gail-better-seed1/validation-xpbd.json"));
  ReportOptions o;
  o.gnuplot.render = false;
  o.bootstrap.resamples = 2000;
  WriteReport(out / "runs", f.dir.path() / "again", o);
  EXPECT_EQ(ReadFile(f.dir.path() / "again/tables/variants.csv"), ReadFile(out / "tables/variants.csv"));
}

TEST(VariantsReport, WithoutAValidationWinnerTrainingDecidesOrTheBaselineIsKept) {
  Fixture f;
  AddVariant(f.runs, "xpbd", "ppo", "ppo-succeeds", 2);
  AddVariant(f.runs, "xpbd", "ppo", "ppo-same", 2);
  for (int seed = 1; seed <= 2; ++seed) {
    const std::string s = "-seed" + std::to_string(seed);
    for (const char* run : {"xpbd-ppo", "xpbd-ppo-succeeds", "xpbd-ppo-same"}) {
      WriteFileAtomic(f.runs / (run + s) / "validation-xpbd.json", ValidationJson("xpbd", 0));
      SetEpisodeLengths(f.runs / (run + s), std::string(run) == "xpbd-ppo-succeeds" ? 300 : 2500);
    }
  }
  Table t = f.Report();
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0][1], "ppo");
  EXPECT_EQ(t.rows[0][9], "0.000 (0.00, 0.00)");
  EXPECT_EQ(t.rows[1][1], "ppo-same");
  EXPECT_EQ(t.rows[1][12], "");
  EXPECT_EQ(t.rows[2][1], "ppo-succeeds");
  EXPECT_EQ(t.rows[2][6], "0.000 [0.000, 0.000]");
  EXPECT_EQ(t.rows[2][9], "1.000 (1.00, 1.00)");
  EXPECT_EQ(t.rows[2][12], "chosen (training)");

  // Without the succeeding variant nothing beats the baseline: it is kept.
  fs::remove_all(f.runs / "xpbd-ppo-succeeds-seed1");
  fs::remove_all(f.runs / "xpbd-ppo-succeeds-seed2");
  fs::remove_all(f.dir.path() / "report");
  t = f.Report();
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][12], "kept");
  EXPECT_EQ(t.rows[1][12], "");
}

TEST(VariantsReport, NoVariantsNoTableAndBadValidationFilesAreRefused) {
  Fixture f;
  ReportOptions o;
  o.gnuplot.render = false;
  o.bootstrap.resamples = 200;
  WriteReport(f.runs, f.dir.path() / "plain", o);
  EXPECT_FALSE(fs::exists(f.dir.path() / "plain/tables/variants.csv"));
  EXPECT_EQ(ReadFile(f.dir.path() / "plain/index.html").find("Variants"), std::string::npos);
  // No variant figure either, and the learning curves name none.
  for (const auto& e : fs::directory_iterator(f.dir.path() / "plain/figures")) {
    EXPECT_FALSE(e.path().filename().string().starts_with("variant_curves")) << e.path();
  }
  EXPECT_EQ(ReadFile(f.dir.path() / "plain/index.html").find("variant_curves"), std::string::npos);

  // A run folder named like a variant's run but without a manifest is an error, as for any run.
  fs::create_directories(f.runs / "xpbd-gail-x-seed1");
  EXPECT_THROW(WriteReport(f.runs, f.dir.path() / "r", o), Error);
  fs::remove_all(f.runs / "xpbd-gail-x-seed1");

  // A validation file with the evaluation grid's starts, not the validation grid's.
  const fs::path run = f.runs / "xpbd-gail-seed1";
  WriteFileAtomic(run / "validation-xpbd.json", ReadFile(run / "evaluation-xpbd.json"));
  try {
    WriteReport(f.runs, f.dir.path() / "r", o);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("validation-xpbd.json: key 'per_start': expected an array of 36"),
              std::string::npos)
        << e.what();
  }
  // ... and one against a scene without a validation grid.
  WriteFileAtomic(run / "validation-xpbd.json", ValidationJson("xpbd", 0.5));
  std::string scene = ReadFile("data/scenes/phantom-v1.yaml");
  scene = scene.substr(0, scene.find("validation_grid:")) + scene.substr(scene.find("workspace:"));
  WriteFileAtomic(f.dir.path() / "scene.yaml", scene);
  o.scene = f.dir.path() / "scene.yaml";
  try {
    WriteReport(f.runs, f.dir.path() / "r", o);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no validation_grid"), std::string::npos) << e.what();
  }
}

// The panels of a variant_curves script: each "set title" line and the plot command after it.
std::vector<std::string> Panels(const std::string& script) {
  std::vector<std::string> panels;
  for (size_t at = script.find("  set title "); at != std::string::npos;) {
    const size_t next = script.find("  set title ", at + 1);
    panels.push_back(script.substr(at, next == std::string::npos ? std::string::npos : next - at));
    at = next;
  }
  return panels;
}

bool Has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(VariantCurves, OnePanelPerVariantAgainstItsBaselineFromTheLearningCurves) {
  Fixture f({"xpbd", "simbody"});
  AddVariant(f.runs, "xpbd", "gail", "gail-same", 2);
  AddVariant(f.runs, "xpbd", "gail", "gail-d-lr", 2,
             "overrides {reward_signals: {gail: {learning_rate_schedule: linear}}}");
  AddVariant(f.runs, "xpbd", "ppo", "ppo-flat", 2, "overrides {beta: 0.01}");
  // Every episode of ppo-flat returns -100: -100 / 2500 = -0.04 from its first episode (5000 steps) on.
  for (int seed = 1; seed <= 2; ++seed) SetEpisodeLengths(f.runs / ("xpbd-ppo-flat-seed" + std::to_string(seed)), 2500);
  const Table variants = f.Report();
  const fs::path figures = f.dir.path() / "report/figures";

  // One figure, for the backend with variants; one panel per variant, grouped by baseline in
  // display order (PPO first), in a grid of up to 4 columns.
  EXPECT_FALSE(fs::exists(figures / "variant_curves-simbody.gp"));
  const std::string script = ReadFile(figures / "variant_curves-xpbd.gp");
  EXPECT_TRUE(Has(script, "set multiplot layout 1,3 ")) << script;
  EXPECT_TRUE(Has(script, "set termoption noenhanced\n")) << script;  // '_' and '}' drawn as they are
  const std::vector<std::string> panels = Panels(script);
  ASSERT_EQ(panels.size(), 3u) << script;
  struct Expected {
    std::string variant, baseline, colour, changes;
  };
  const Expected expected[] = {
      {"ppo-flat", "ppo", "#1f77b4", "overrides {beta: 0.01}"},
      {"gail-d-lr", "gail", "#d95f02", "overrides \xe2\x80\xa6 {learning_rate_schedule: linear}}}"},
      {"gail-same", "gail", "#d95f02", "overrides {normalize: true}"},
  };
  for (size_t i = 0; i < 3; ++i) {
    const Expected& e = expected[i];
    const std::string& p = panels[i];
    EXPECT_TRUE(Has(p, "set title '" + e.variant + "'.\"\\n\".'" + e.changes + "'\n")) << p;
    EXPECT_TRUE(Has(p, "'variant_curves-xpbd-" + e.baseline + ".csv' skip 1 using ($1/1e3):2 with lines lc rgb '" +
                           e.colour + "'")) << p;
    EXPECT_TRUE(Has(p, "'variant_curves-xpbd-" + e.variant + ".csv' skip 1 using ($1/1e3):2 with lines lc rgb "
                       "'#7b3294'")) << p;
    EXPECT_TRUE(Has(p, "-0.05 with lines dt 3")) << p;  // the sample-efficiency levels
  }

  // The baselines' data are the learning curves' own files; a variant's are its curve: gail-same
  // copies gail's runs, and ppo-flat is -0.04 in every bin but the first (no episode yet).
  EXPECT_EQ(ReadFile(figures / "variant_curves-xpbd-ppo.csv"), ReadFile(figures / "learning_curves-xpbd-ppo.csv"));
  EXPECT_EQ(ReadFile(figures / "variant_curves-xpbd-gail.csv"), ReadFile(figures / "learning_curves-xpbd-gail.csv"));
  EXPECT_EQ(ReadFile(figures / "variant_curves-xpbd-gail-same.csv"),
            ReadFile(figures / "learning_curves-xpbd-gail.csv"));
  const Table flat = ParseCsv(ReadFile(figures / "variant_curves-xpbd-ppo-flat.csv"), "ppo-flat");
  ASSERT_EQ(flat.rows.size(), 50u);
  EXPECT_EQ(flat.rows[0], (std::vector<std::string>{"2000", "", "", ""}));
  for (size_t b = 1; b < 50; ++b) {
    EXPECT_EQ(flat.rows[b], (std::vector<std::string>{std::to_string(4000 * b + 2000), "-0.04", "-0.04", "-0.04"}));
  }
  ASSERT_EQ(variants.rows.size(), 5u);  // ppo, ppo-flat, gail, gail-d-lr, gail-same
  EXPECT_EQ(variants.rows[1][1], "ppo-flat");
  EXPECT_EQ(variants.rows[1][11], "-0.040");  // the variants table's final reward, the same curve

  // The learning curves keep the baselines and say where the variants are.
  const Table tidy = ParseCsv(ReadFile(figures / "learning_curves.csv"), "learning_curves.csv");
  std::set<std::string> algos;
  for (const auto& row : tidy.rows) algos.insert(row[1]);
  EXPECT_EQ(algos, (std::set<std::string>{"gail", "ppo"}));
  for (const char* v : {"ppo-flat", "gail-same", "gail-d-lr"}) {
    EXPECT_FALSE(fs::exists(figures / ("learning_curves-xpbd-" + std::string(v) + ".csv"))) << v;
    EXPECT_FALSE(Has(ReadFile(figures / "learning_curves.gp"), v)) << v;
  }
  const std::string index = ReadFile(f.dir.path() / "report/index.html");
  EXPECT_TRUE(Has(index, "each is drawn against its baseline in variant_curves-xpbd.")) << index;
  // The figure sits in the Variants section, before its table.
  const size_t figure = index.find("<figure id=\"variant_curves-xpbd\">");
  ASSERT_NE(figure, std::string::npos);
  EXPECT_LT(index.find("<h2>Variants</h2>"), figure);
  EXPECT_LT(figure, index.find("id=\"variants\""));

  // gnuplot draws it without a word: the titles' '_' and unbalanced '}' are plain text.
  if (!HaveGnuplot()) return;
  ReportOptions o;
  o.bootstrap.resamples = 200;
  const ReportSummary rendered = WriteReport(f.runs, f.dir.path() / "rendered", o);
  for (const std::string& w : rendered.warnings) EXPECT_EQ(w.find("variant_curves"), std::string::npos) << w;
  for (const char* format : {".svg", ".png", ".pdf"}) {
    EXPECT_GT(fs::file_size(f.dir.path() / "rendered/figures" / ("variant_curves-xpbd" + std::string(format))), 0u);
  }
}

// One panel's image as gnuplot's SVG places it, px.
struct PanelBox {
  double x = 0, width = 0, height = 0;
};

// Draws a figure's script as SVG in its folder; returns where each panel's image is across and
// its size, and how often `text` is written (a colour box's label; gnuplot's SVG leaves out text
// beyond its edges).
std::pair<std::vector<PanelBox>, size_t> RenderedPanels(const fs::path& figures, const std::string& name,
                                                        const std::string& text) {
  const std::string command = "cd '" + figures.string() + "' && gnuplot -e 'formats=\"svg\"' " + name + ".gp 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  const std::string svg = ReadFile(figures / (name + ".svg"));
  auto attribute = [&](size_t at, const std::string& key) {
    return std::stod(svg.substr(svg.find(" " + key + "='", at) + key.size() + 3));
  };
  std::vector<PanelBox> panels;
  for (size_t at = svg.find("<image "); at != std::string::npos; at = svg.find("<image ", at + 1)) {
    panels.push_back({attribute(at, "x"), attribute(at, "width"), attribute(at, "height")});
  }
  size_t labels = 0;
  for (const std::string& form : {">" + text + "</text>", ">" + text + "</tspan>"}) {
    for (size_t at = svg.find(form); at != std::string::npos; at = svg.find(form, at + 1)) ++labels;
  }
  return {panels, labels};
}

TEST(VariantsReport, HeatmapsOfManyVariantsWrapIntoRowsOfFourPanelsOfTheSameSize) {
  // The screening suite's variants (data/suites/screen.yaml), as `variant` of their baseline.
  const std::pair<const char*, const char*> variants[] = {
      {"ppo", "ppo-normalize"},     {"gail", "gail-normalize"},   {"gail", "gail-units-m"},
      {"gail", "gail-units-mm"},    {"gail", "gail-d-lr-linear"}, {"gail", "gail-gp-100"},
      {"gail", "gail-demos-10"},    {"ppo", "ppo-lr-constant"},   {"ppo", "ppo-beta-0_01"},
      {"ppo", "ppo-gamma-0_995"},   {"ppo", "ppo-step-1mm"},      {"gail", "gail-demos-near"}};
  Fixture f;
  const fs::path figures = f.dir.path() / "report/figures";
  // Four algorithms: one row, the figure as it has always been (3 x 0.75 wide, 1.1 high).
  for (size_t i = 0; i < 2; ++i) AddVariant(f.runs, "xpbd", variants[i].first, variants[i].second, 2);
  f.Report();
  for (const char* figure : {"exposure_heatmap-xpbd.gp", "grasp_heatmap-xpbd.gp"}) {
    const std::string script = ReadFile(figures / figure);
    EXPECT_TRUE(Has(script, "  set multiplot layout 1,4 title ")) << script;
    EXPECT_TRUE(Has(script, "set terminal svg size 2700,572 ")) << script;
    EXPECT_TRUE(Has(script, "set terminal pngcairo size 5400,1144 ")) << script;
    EXPECT_TRUE(Has(script, "set terminal pdfcairo size 21in,4.4in ")) << script;
    EXPECT_FALSE(Has(script, "noenhanced")) << script;
    EXPECT_EQ(Panels(script).size(), 4u) << script;
  }
  std::pair<std::vector<PanelBox>, size_t> row;  // one row of four as drawn
  if (HaveGnuplot()) {
    row = RenderedPanels(figures, "exposure_heatmap-xpbd", "TE");
    ASSERT_EQ(row.first.size(), 4u);
  }

  // Fourteen: rows of 4, in display order; the figure grows by a panel's height per row
  // (1.06 of the default 520 px; 0.04 for the title once) and stays 4 panels wide.
  for (size_t i = 2; i < std::size(variants); ++i) {
    AddVariant(f.runs, "xpbd", variants[i].first, variants[i].second, 2);
  }
  fs::remove_all(f.dir.path() / "report");
  f.Report();
  const std::vector<std::string> order = {
      "PPO", "PPO-BETA-0_01", "PPO-GAMMA-0_995", "PPO-LR-CONSTANT", "PPO-NORMALIZE", "PPO-STEP-1MM",
      "GAIL", "GAIL-D-LR-LINEAR", "GAIL-DEMOS-10", "GAIL-DEMOS-NEAR", "GAIL-GP-100", "GAIL-NORMALIZE",
      "GAIL-UNITS-M", "GAIL-UNITS-MM"};
  for (const char* name : {"exposure_heatmap-xpbd", "grasp_heatmap-xpbd"}) {
    const std::string script = ReadFile(figures / (std::string(name) + ".gp"));
    EXPECT_TRUE(Has(script, "  set multiplot layout 4,4 title ")) << script;
    EXPECT_TRUE(Has(script, "set terminal svg size 2700,2226 ")) << script;
    EXPECT_TRUE(Has(script, "set terminal pngcairo size 5400,4452 ")) << script;
    EXPECT_TRUE(Has(script, "set terminal pdfcairo size 21in,17.12in ")) << script;
    // "0_01" is no subscript: the titles are plain text.
    EXPECT_LT(script.find("  set termoption noenhanced\n"), script.find("set multiplot")) << script;
    const std::vector<std::string> panels = Panels(script);
    ASSERT_EQ(panels.size(), order.size()) << script;
    for (size_t i = 0; i < order.size(); ++i) {
      const std::string letter(1, static_cast<char>('a' + i));
      EXPECT_TRUE(Has(panels[i], "set title '(" + letter + ") " + order[i] + "'\n")) << panels[i];
    }
    EXPECT_TRUE(fs::is_regular_file(figures / (std::string(name) + "-ppo-beta-0_01.csv")));
  }
  // Drawn, each row is the row of four again: every panel the same size at the same place
  // across, and with it its colour box and the box's label where the row of four has one.
  if (!HaveGnuplot()) return;
  const auto [panels, labels] = RenderedPanels(figures, "exposure_heatmap-xpbd", "TE");
  ASSERT_EQ(panels.size(), order.size());
  for (size_t i = 0; i < panels.size(); ++i) {
    const PanelBox& one_row = row.first[i % 4];
    EXPECT_NEAR(panels[i].x, one_row.x, 0.05) << i;  // SVG coordinates are written to 0.01 px
    EXPECT_NEAR(panels[i].width, one_row.width, 0.05) << i;
    EXPECT_NEAR(panels[i].height, one_row.height, 0.05) << i;
  }
  EXPECT_EQ(labels, 3 * row.second + std::min<size_t>(row.second, 2));  // 3 full rows and 2 panels
  EXPECT_GE(labels, 3 * 3u + 2);
}

TEST(VariantCurves, LongChangesKeepTheirFirstAndLastWords) {
  EXPECT_EQ(ShortChanges("overrides {normalize: true}"), "overrides {normalize: true}");
  EXPECT_EQ(ShortChanges("overrides {reward_signals: {gail: {learning_rate_schedule: linear}}}"),
            "overrides \xe2\x80\xa6 {learning_rate_schedule: linear}}}");
  EXPECT_EQ(ShortChanges("demos demos/a.csv; task {step_mm: 1.0}; overrides {beta: 0.01}", 40),
            "demos demos/a.csv; \xe2\x80\xa6 {beta: 0.01}");
  // One word too long: cut, never inside a UTF-8 character (\xc3\xa9 is one).
  EXPECT_EQ(ShortChanges("demos/" + std::string(10, 'a') + "\xc3\xa9" + std::string(10, 'b'), 17),
            "demos/aaaaaaaaaa\xe2\x80\xa6");
  EXPECT_EQ(ShortChanges("demos/" + std::string(10, 'a') + "\xc3\xa9" + std::string(10, 'b'), 18),
            "demos/aaaaaaaaaa\xc3\xa9\xe2\x80\xa6");
}

}  // namespace
}  // namespace rb

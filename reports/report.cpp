#include "retractbench/reports/report.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/reports/csv.h"
#include "retractbench/reports/figures.h"
#include "retractbench/reports/heatmaps.h"
#include "retractbench/reports/html.h"
#include "retractbench/reports/runs.h"
#include "retractbench/reports/tables.h"
#include "report_tables.h"
#include "retractbench/common/validate.h"
#include "retractbench/common/names.h"

namespace rb {

bool ReportOptions::IsValid(std::string* why) const {
  std::string inner;
  auto nested = [&](const char* section, bool ok) {
    if (!ok) *why = section + ("." + inner);
    return ok;
  };
  if (!nested("curves", curves.IsValid(&inner)) || !nested("bootstrap", bootstrap.IsValid(&inner)) ||
      !nested("gnuplot", gnuplot.IsValid(&inner))) {
    return false;
  }
  for (double level : reward_levels)
    if (!valid::InRange(why, "reward_levels", level, -1.0, 1.0)) return false;
  for (const auto& [algo, ate] : paper_ate)
    if (!valid::InRange(why, "paper_ate." + algo + ".simulation", ate.simulation, 0.0, 1.0) ||
        !valid::InRange(why, "paper_ate." + algo + ".real", ate.real, 0.0, 1.0))
      return false;
  return valid::That(why, (grid_nx == 0) == (grid_ny == 0), "grid_nx",
                     "grid_nx and grid_ny both 0 (the scene's) or both set, got " +
                         std::to_string(grid_nx) + " x " + std::to_string(grid_ny)) &&
         valid::InRange(why, "grid_nx", grid_nx, 0, 100) && valid::InRange(why, "grid_ny", grid_ny, 0, 100) &&
         valid::InRange<std::int64_t>(why, "max_episode_steps", max_episode_steps, 0, 1'000'000'000'000) &&
         valid::That(why, IsValidName(baseline_algo), "baseline_algo", "an algorithm's name") &&
         valid::InRange(why, "separation_margin", separation_margin, 0.0, 1.0);
}
namespace fs = std::filesystem;
namespace {

std::string Paragraph(const std::string& text) { return "<p>" + HtmlEscape(text) + "</p>\n"; }


Context LoadContext(const fs::path& runs_dir, const ReportOptions& options) {
  CheckValid(options, "report");
  Context c{options, LoadSceneOutline(options.scene), {}, {}, 0, {}, {}};
  if (options.grid_nx > 0 && options.grid_ny > 0) {  // a suite's own grid over the same area
    c.outline.nx = options.grid_nx;
    c.outline.ny = options.grid_ny;
  }
  if (options.max_episode_steps > 0) c.outline.max_episode_steps = options.max_episode_steps;
  c.runs = LoadRuns(runs_dir, c.outline);
  for (const RunRecord& r : c.runs) {
    c.groups[r.backend][r.algo].push_back(&r);
    c.total_steps = std::max(c.total_steps, r.steps);
    for (const auto& [b, e] : r.evaluations) c.eval_backends.insert(b);
    if (!r.finished) c.warnings.push_back(r.name + ": not finished (manifest 'finished' is not true)");
    if (r.episodes.empty() && !r.external) c.warnings.push_back(r.name + ": no episodes in episodes.csv");
    if (!r.evaluations.count(r.backend)) {
      c.warnings.push_back(r.name + ": no evaluation-" + r.backend +
                           ".json (left out of ATE and heatmaps)");
    }
  }
  for (auto& [backend, by_algo] : c.groups) {
    for (auto& [algo, runs] : by_algo) {
      std::stable_sort(runs.begin(), runs.end(),
                       [](const RunRecord* a, const RunRecord* b) { return a->seed < b->seed; });
    }
  }
  return c;
}

Curves LearningCurves(const Context& c) {
  Curves curves;
  for (const auto& [backend, by_algo] : c.groups) {
    for (const auto& [algo, runs] : by_algo) {
      std::vector<std::vector<double>> per_seed;
      for (const RunRecord* r : runs) {
        if (r->episodes.empty()) continue;
        std::vector<std::pair<std::int64_t, double>> points;
        for (const EpisodeRecord& e : r->episodes) points.emplace_back(e.step, r->NormalisedReward(e));
        // An unfinished run covers only the steps of its last logged episode.
        const std::int64_t covered = r->finished ? c.total_steps : r->episodes.back().step;
        per_seed.push_back(BinSeed(points, c.total_steps, c.options.curves, covered));
      }
      if (!per_seed.empty()) {
        curves[backend][algo] = AggregateSeeds(per_seed, c.total_steps, c.options.curves);
      }
    }
  }
  return curves;
}

// separations[backend][algo]: where each algorithm separates from the baseline, if it does.
std::map<std::string, std::map<std::string, double>> Separations(const Context& c,
                                                                 const Curves& curves) {
  std::map<std::string, std::map<std::string, double>> separations;
  for (const auto& [backend, by_algo] : curves) {
    auto base = by_algo.find(c.options.baseline_algo);
    if (base == by_algo.end()) continue;
    for (const auto& [algo, curve] : by_algo) {
      if (algo == c.options.baseline_algo) continue;
      if (auto s = SeparationStep(curve, base->second, c.options.separation_margin)) {
        separations[backend][algo] = *s;
      }
    }
  }
  return separations;
}

// Each suite variant with a curve and its baseline, per training backend: grouped by baseline
// (in display order), as the variants table lists them.
std::map<std::string, std::vector<VariantPanel>> VariantPanels(const Context& c, const Curves& curves) {
  std::map<std::string, std::vector<VariantPanel>> panels;
  for (const auto& [backend, by_algo] : c.groups) {
    std::vector<VariantPanel> p;
    for (const auto& [algo, runs] : by_algo) {
      const auto drawn = curves.find(backend);
      if (runs.front()->variant_of.empty() || drawn == curves.end() || !drawn->second.count(algo)) continue;
      p.push_back({algo, runs.front()->variant_of, runs.front()->variant_changes});
    }
    std::stable_sort(p.begin(), p.end(), [](const VariantPanel& a, const VariantPanel& b) {
      return AlgoOrder()(a.baseline, b.baseline);
    });
    if (!p.empty()) panels[backend] = std::move(p);
  }
  return panels;
}

// The curves of the algorithms that are not suite variants (the learning-curves figure's).
Curves BaselineCurves(const Context& c, const Curves& curves) {
  Curves out;
  for (const auto& [backend, by_algo] : curves) {
    for (const auto& [algo, curve] : by_algo) {
      if (c.groups.at(backend).at(algo).front()->variant_of.empty()) out[backend][algo] = curve;
    }
  }
  return out;
}

// Three figures per training backend (exposure, exposure at p_T, grasp distance), from the
// evaluations on it.
std::vector<Figure> HeatmapFigures(const Context& c) {
  std::vector<Figure> heatmaps;
  for (const auto& [backend, by_algo] : c.groups) {
    std::map<std::string, std::vector<HeatmapCell>, AlgoOrder> cells;
    for (const auto& [algo, runs] : by_algo) {
      std::vector<const EvaluationRecord*> evals;
      for (const RunRecord* r : runs) {
        auto it = r->evaluations.find(backend);
        if (it != r->evaluations.end()) evals.push_back(&it->second);
      }
      if (!evals.empty()) cells[algo] = ExposureGrid(evals, c.outline);
    }
    if (!cells.empty()) {
      heatmaps.push_back(HeatmapFigure(backend, cells, c.outline));
      heatmaps.push_back(TargetExposureHeatmapFigure(backend, cells, c.outline));
      heatmaps.push_back(GraspHeatmapFigure(backend, cells, c.outline));
    }
  }
  return heatmaps;
}

// One policy-field figure per (training backend, algorithm): its lowest seed's field.
std::vector<Figure> PolicyFieldFigures(const Context& c, const FieldSlice& slice) {
  std::vector<Figure> figures;
  for (const auto& [backend, by_algo] : c.groups) {
    for (const auto& [algo, runs] : by_algo) {
      for (const RunRecord* r : runs) {
        if (!r->policy_field) continue;
        FieldSlice extent = slice;  // the scene's shapes, drawn over the file's own grid
        extent.x_min = r->policy_field->x_min_mm;
        extent.x_max = r->policy_field->x_max_mm;
        extent.z_min = r->policy_field->z_min_mm;
        extent.z_max = r->policy_field->z_max_mm;
        Figure f = PolicyFieldFigure("policy_field-" + backend + "-" + algo,
                                     "Policy field, " + r->name + " (y = 0 mm)", r->policy_field->csv,
                                     extent);
        figures.push_back(std::move(f));
        break;
      }
    }
  }
  return figures;
}

// One value-line figure per run that has value_line.csv (`retractbench diagnose value-line`).
std::vector<Figure> ValueLineFigures(const Context& c) {
  std::vector<Figure> figures;
  for (const RunRecord& r : c.runs) {
    if (!r.value_line) continue;
    figures.push_back(ValueLineFigure("value_line-" + r.name, "Critic and policy on the line to p_T, " + r.name,
                                      *r.value_line));
  }
  return figures;
}

// Episode frames (Fig. 3): copies the montage of the first run (by name) of each algorithm
// that has one; returns their HTML.
std::string CopyFrames(const Context& c, const fs::path& figures) {
  std::string html;
  std::set<std::string> framed;
  for (const RunRecord& r : c.runs) {
    if (!r.montage || framed.count(r.algo)) continue;
    framed.insert(r.algo);
    const std::string file = "frames-" + r.name + ".png";
    WriteFileAtomic(figures / file, ReadFile(*r.montage));
    html += "<figure><a href=\"figures/" + HtmlEscape(file) + "\"><img src=\"figures/" +
            HtmlEscape(file) + "\" alt=\"frames of " + HtmlEscape(r.name) +
            "\"></a><figcaption>Episode frames of " + HtmlEscape(r.name) +
            " (its frames/montage.png).</figcaption></figure>\n";
  }
  return html;
}

// The files of each run that LoadRun reads, copied to out_dir/runs/<run>/. Of the episode
// frames only the montages the report shows (CopyFrames: the first run of each algorithm that
// has one), so a report of the copies picks the same ones; the others are ~250 KB each.
void CopyRunInputs(const Context& c, const fs::path& out_dir) {
  std::set<std::string> framed;
  for (const RunRecord& r : c.runs) {
    const fs::path to = out_dir / "runs" / r.name;
    if (fs::exists(to) && fs::equivalent(to, r.dir)) continue;  // reporting a copy into itself
    std::vector<fs::path> files = {"manifest.json", "config.yaml", "episodes.csv", "updates.csv"};
    for (const auto& [backend, e] : r.evaluations) files.push_back("evaluation-" + backend + ".json");
    for (const auto& [backend, e] : r.validations) files.push_back("validation-" + backend + ".json");
    if (r.policy_field) files.push_back("policy_field.csv");
    if (r.value_line) files.push_back("value_line.csv");
    if (fs::is_regular_file(r.dir / "timing.csv")) files.push_back("timing.csv");
    // The per-update diagnostics and checkpoint selection's files, where a run has them (the
    // selection table reads the latter; docs/suite.md "Checkpoint selection").
    if (fs::is_regular_file(r.dir / "diagnostics.csv")) files.push_back("diagnostics.csv");
    for (const auto& [backend, e] : r.selected_evaluations) files.push_back("selected-evaluation-" + backend + ".json");
    if (fs::is_regular_file(r.dir / ("selection-" + r.backend + ".json"))) files.push_back("selection-" + r.backend + ".json");
    if (r.montage && framed.insert(r.algo).second) files.push_back(fs::path("frames") / "montage.png");
    for (const fs::path& f : files) {
      fs::create_directories((to / f).parent_path());
      WriteFileAtomic(to / f, ReadFile(r.dir / f));
    }
  }
}

}  // namespace

ReportSummary WriteReport(const fs::path& runs_dir, const fs::path& out_dir,
                          const ReportOptions& options) {
  const Context c = LoadContext(runs_dir, options);
  ReportSummary summary;
  summary.runs = static_cast<int>(c.runs.size());
  const fs::path figures = out_dir / "figures", tables = out_dir / "tables";
  fs::create_directories(figures);
  fs::create_directories(tables);
  for (const fs::path& d : {out_dir, figures, tables}) RemoveStaleTemporaries(d);  // a killed report's

  const Curves curves = LearningCurves(c);
  // With suite variants the learning curves show the baselines only, and each backend's
  // variants get a figure of their own, each against its baseline; without, all as before.
  const auto variant_panels = VariantPanels(c, curves);
  const Curves baseline_curves = variant_panels.empty() ? curves : BaselineCurves(c, curves);
  std::vector<Figure> curve_figures, variant_figures;  // one, or none without episodes; per backend
  if (!baseline_curves.empty()) {
    Figure f = LearningCurvesFigure(baseline_curves, c.total_steps, options.reward_levels, options.curves,
                                    Separations(c, baseline_curves));
    if (!variant_panels.empty()) {
      std::string names;
      for (const auto& [backend, p] : variant_panels) {
        names += (names.empty() ? "variant_curves-" : ", variant_curves-") + backend;
      }
      f.caption += " Suite variants are left out here; each is drawn against its baseline in " + names + ".";
    }
    curve_figures.push_back(std::move(f));
  }
  for (const auto& [backend, p] : variant_panels) {
    variant_figures.push_back(VariantCurvesFigure(backend, curves.at(backend), p, c.total_steps,
                                                  options.reward_levels, options.curves));
  }
  const std::vector<Figure> heatmaps = HeatmapFigures(c);
  for (const Figure& f : curve_figures) summary.warnings.push_back(RenderFigure(f, figures, options.gnuplot));
  for (const Figure& f : variant_figures) {
    summary.warnings.push_back(RenderFigure(f, figures, options.gnuplot));
  }
  for (const Figure& f : heatmaps) summary.warnings.push_back(RenderFigure(f, figures, options.gnuplot));
  std::erase(summary.warnings, std::string());
  const std::string frames_html = CopyFrames(c, figures);
  if (options.copy_runs) CopyRunInputs(c, out_dir);
  const std::vector<Figure> fields = PolicyFieldFigures(c, FieldSliceOf(c.outline, 0));
  for (const Figure& f : fields) {
    const std::string w = RenderFigure(f, figures, options.gnuplot);
    if (!w.empty()) summary.warnings.push_back(w);
  }
  // Only runs with the diagnostic's file have these: every other report is as it was.
  const std::vector<Figure> value_lines = ValueLineFigures(c);
  for (const Figure& f : value_lines) {
    const std::string w = RenderFigure(f, figures, options.gnuplot);
    if (!w.empty()) summary.warnings.push_back(w);
  }

  const Table efficiency = SampleEfficiencyTable(c, curves), ate = AteTable(c),
              transfer = TransferTable(c), speed = SpeedTable(c), suite_time = SuiteTimeTable(c),
              runs_table = RunsTable(c),
              field_table = PolicyFieldTable(c), grasp = GraspTable(c), training = TrainingTable(c),
              evaluations = EvaluationsTable(c);
  for (const Table* t : {&ate, &grasp, &evaluations, &efficiency, &training, &transfer, &speed, &suite_time,
                         &runs_table}) {
    WriteTable(*t, tables);
  }
  if (!field_table.rows.empty()) WriteTable(field_table, tables);
  // Only a suite with variants has this table: every other report is as it was.
  const Table variants = VariantsTable(c, curves);
  if (!variants.rows.empty()) WriteTable(variants, tables);
  // Only runs with checkpoint selection have this one.
  const Table selection = SelectionTable(c);
  if (!selection.rows.empty()) WriteTable(selection, tables);

  // index.html. No absolute paths in it: the same runs give the same page wherever they are.
  std::vector<HtmlSection> sections;
  std::string overview = Paragraph(
      std::to_string(c.runs.size()) + " runs (listed below), scene " +
      options.scene.filename().string() + ". Figures: SVG (linked), PNG (shown) and PDF, each "
      "with its gnuplot script and CSV data in figures/; tables as Markdown, LaTeX and CSV in "
      "tables/." + std::string(options.copy_runs ? " The run files it was made from are in runs/." : ""));
  for (const std::string& w : c.warnings) overview += Paragraph("Warning: " + w);
  sections.push_back({"Runs", overview + TableHtml(runs_table, "tables/")});
  std::string lc, hm;
  for (const Figure& f : curve_figures) lc += FigureHtml(f, "figures/");
  for (const Figure& f : heatmaps) hm += FigureHtml(f, "figures/");
  sections.push_back({"Learning curves", lc + TableHtml(efficiency, "tables/") + TableHtml(training, "tables/")});
  sections.push_back({"Tumour exposure", hm + TableHtml(ate, "tables/") +
                                                (selection.rows.empty() ? "" : TableHtml(selection, "tables/")) +
                                                TableHtml(grasp, "tables/") + TableHtml(evaluations, "tables/")});
  if (!variants.rows.empty() || !variant_figures.empty()) {
    std::string v;
    for (const Figure& f : variant_figures) v += FigureHtml(f, "figures/");
    if (!variants.rows.empty()) v += TableHtml(variants, "tables/");
    sections.push_back({"Variants", v});
  }
  sections.push_back({"Backend comparison",
                      TableHtml(transfer, "tables/") + TableHtml(speed, "tables/") +
                          TableHtml(suite_time, "tables/")});
  if (!fields.empty()) {
    std::string pf;
    for (const Figure& f : fields) pf += FigureHtml(f, "figures/");
    sections.push_back({"Policy fields", pf + TableHtml(field_table, "tables/")});
  }
  if (!value_lines.empty()) {
    std::string d = Paragraph("From value_line.csv in the run folders (retractbench diagnose value-line).");
    for (const Figure& f : value_lines) d += FigureHtml(f, "figures/");
    sections.push_back({"Diagnostics", d});
  }
  sections.push_back({"Episode frames", frames_html.empty()
                                            ? Paragraph("No run has frames/montage.png.")
                                            : frames_html});
  summary.index = out_dir / "index.html";
  WriteFileAtomic(summary.index, IndexPage(options.title, sections));

  summary.warnings.insert(summary.warnings.begin(), c.warnings.begin(), c.warnings.end());
  for (const auto& e : fs::recursive_directory_iterator(out_dir)) {
    if (e.is_regular_file()) summary.files.push_back(fs::relative(e.path(), out_dir).string());
  }
  std::sort(summary.files.begin(), summary.files.end());
  return summary;
}

}  // namespace rb

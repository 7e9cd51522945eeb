// The variants table: each suite variant beside its baseline, on the training backend, with the
// outcome of the choice rule of docs/experiments.md (validation and training numbers only).
#include <algorithm>
#include <cmath>

#include "report_tables.h"
#include "retractbench/reports/bootstrap.h"
#include "retractbench/reports/csv.h"

namespace rb {
namespace {

// Each seed's counted exposures on `backend`: its evaluation-<backend>.json, or its
// validation-<backend>.json.
std::vector<std::vector<double>> Exposures(const std::vector<const RunRecord*>& runs,
                                           const std::string& backend, bool validation) {
  std::vector<std::vector<double>> groups;
  for (const RunRecord* r : runs) {
    const auto& files = validation ? r->validations : r->evaluations;
    auto it = files.find(backend);
    if (it == files.end()) continue;
    std::vector<double> v;
    for (const StartRecord& s : it->second.per_start) v.push_back(s.CountedExposure());
    groups.push_back(std::move(v));
  }
  return groups;
}

std::string IntervalCell(const std::optional<Interval>& i) {
  if (!i) return "";
  return FormatFixed(i->estimate, 3) + " [" + FormatFixed(i->low, 3) + ", " + FormatFixed(i->high, 3) + "]";
}

struct Row {
  std::string label, of, changes;
  int seeds = 0;
  std::optional<Interval> validation, validation_difference, ate, ate_difference;
  std::vector<double> late;  // each seed's last-quarter training success share
  std::string choice;
};

Row MakeRow(const Context& c, const std::string& backend, const std::string& label,
            const std::vector<const RunRecord*>& runs) {
  Row row;
  row.label = label;
  row.of = runs.front()->variant_of;
  row.changes = runs.front()->variant_changes;
  row.seeds = static_cast<int>(runs.size());
  const auto validation = Exposures(runs, backend, true), evaluation = Exposures(runs, backend, false);
  if (!validation.empty()) row.validation = BootstrapMean(validation, c.options.bootstrap);
  if (!evaluation.empty()) row.ate = BootstrapMean(evaluation, c.options.bootstrap);
  for (const RunRecord* r : runs) {
    if (const auto share = LateSuccessShare(*r)) row.late.push_back(*share);
  }
  return row;
}

// The choice rule (docs/experiments.md), among one baseline's variants; rows[0] is the baseline.
void Choose(std::vector<Row>& rows) {
  const auto rounded = [](double x) { return std::round(x * 1000); };
  Row* chosen = nullptr;
  // 1. On validation: the variant's validation-ATE difference to the baseline has its whole
  //    interval above 0; the highest validation ATE of those, then the higher training success.
  for (size_t i = 1; i < rows.size(); ++i) {
    Row& r = rows[i];
    if (!r.validation_difference || !(r.validation_difference->low > 0)) continue;
    if (!chosen || rounded(r.validation->estimate) > rounded(chosen->validation->estimate) ||
        (rounded(r.validation->estimate) == rounded(chosen->validation->estimate) &&
         MeanOf(r.late) > MeanOf(chosen->late))) {
      chosen = &r;
    }
  }
  if (chosen) {
    chosen->choice = "chosen (validation)";
    return;
  }
  // 2. On training alone: its mean last-quarter training success share beats the baseline's
  //    best seed by more than 0.1.
  if (!rows[0].late.empty()) {
    const double best = *std::max_element(rows[0].late.begin(), rows[0].late.end());
    for (size_t i = 1; i < rows.size(); ++i) {
      Row& r = rows[i];
      if (r.late.empty() || !(MeanOf(r.late) > best + 0.1)) continue;
      if (!chosen || MeanOf(r.late) > MeanOf(chosen->late)) chosen = &r;
    }
  }
  if (chosen) {
    chosen->choice = "chosen (training)";
  } else {
    rows[0].choice = "kept";
  }
}

}  // namespace

Table VariantsTable(const Context& c, const Curves& curves) {
  Table t;
  t.name = "variants";
  t.caption = "Suite variants beside their baselines, trained and evaluated on each backend";
  const double level = c.options.reward_levels.empty() ? -0.05 : c.options.reward_levels.back();
  t.columns = {"Backend", "Variant", "Of", "Changes", "Seeds", "Validation ATE [95% CI]",
               "Validation difference [95% CI]", "ATE [95% CI]", "ATE difference [95% CI]",
               "Training success, last quarter", "Steps to " + FormatNumber(level), "Final reward",
               "Choice"};
  for (const auto& [backend, by_algo] : c.groups) {
    // Each baseline with variants, in display order, followed by its variants.
    for (const auto& [base, base_runs] : by_algo) {
      if (!base_runs.front()->variant_of.empty()) continue;
      std::vector<Row> rows = {MakeRow(c, backend, base, base_runs)};
      for (const auto& [label, runs] : by_algo) {
        if (runs.front()->variant_of != base) continue;
        Row r = MakeRow(c, backend, label, runs);
        const auto v = Exposures(runs, backend, true), bv = Exposures(base_runs, backend, true);
        if (!v.empty() && !bv.empty()) r.validation_difference = BootstrapDifference(v, bv, c.options.bootstrap);
        const auto e = Exposures(runs, backend, false), be = Exposures(base_runs, backend, false);
        if (!e.empty() && !be.empty()) r.ate_difference = BootstrapDifference(e, be, c.options.bootstrap);
        rows.push_back(std::move(r));
      }
      if (rows.size() == 1) continue;
      Choose(rows);
      for (const Row& r : rows) {
        std::string late;
        if (!r.late.empty()) {
          std::string each;
          for (double x : r.late) each += (each.empty() ? "" : ", ") + FormatFixed(x, 2);
          late = FormatFixed(MeanOf(r.late), 3) + " (" + each + ")";
        }
        std::string steps, final_reward;
        if (auto b = curves.find(backend); b != curves.end()) {
          if (auto curve = b->second.find(r.label); curve != b->second.end()) {
            steps = StepsCell(FirstReach(curve->second, level), c.total_steps);
            if (!curve->second.mean.empty()) final_reward = FormatFixed(curve->second.mean.back(), 3);
          }
        }
        t.rows.push_back({backend, r.label, r.of, r.changes, std::to_string(r.seeds),
                          IntervalCell(r.validation), IntervalCell(r.validation_difference),
                          IntervalCell(r.ate), IntervalCell(r.ate_difference), late, steps,
                          final_reward, r.choice});
      }
    }
  }
  t.notes =
      "Rows: each baseline with suite variants, then its variants (manifest variant, "
      "variant_changes). Validation ATE: on the scene's validation_grid (validation-BACKEND.json), "
      "disjoint from the evaluation grid; ATE: on the evaluation grid; both on the training "
      "backend, intervals as in the ATE table. A difference is the variant's minus its "
      "baseline's, with a 95% two-level bootstrap interval resampling the two independently. "
      "Training success, last quarter: the mean over seeds (each seed's) of the training "
      "table's last-quarter success share. Steps to a level and the final reward: as in the "
      "sample-efficiency table. Choice (docs/experiments.md, fixed before any evaluation-grid "
      "result): the variant whose validation difference lies wholly above 0, the highest "
      "validation ATE of those (then the higher training success); if none, the variant whose "
      "mean last-quarter training success beats the baseline's best seed by more than 0.1; "
      "else the baseline is kept. The ATE columns never enter the choice.";
  return t;
}

}  // namespace rb

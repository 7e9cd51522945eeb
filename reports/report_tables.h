#pragma once
// The report's tables, built from the loaded runs and curves. Private to rb_reports: the
// public entry point is WriteReport (retractbench/reports/report.h).
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "retractbench/reports/algo_order.h"
#include "retractbench/reports/learning_curves.h"
#include "retractbench/reports/report.h"
#include "retractbench/reports/runs.h"
#include "retractbench/reports/tables.h"

namespace rb {

// Runs of one (training backend, algorithm), sorted by seed.
using Groups =
    std::map<std::string, std::map<std::string, std::vector<const RunRecord*>, AlgoOrder>>;
using Curves = std::map<std::string, std::map<std::string, Curve, AlgoOrder>>;

// Everything WriteReport loads before writing, shared by the tables and the page.
struct Context {
  const ReportOptions& options;
  SceneOutline outline;
  std::vector<RunRecord> runs;
  Groups groups;
  std::int64_t total_steps = 0;
  std::set<std::string> eval_backends;
  std::vector<std::string> warnings;
};

Table AteTable(const Context& c);
Table SampleEfficiencyTable(const Context& c, const Curves& curves);
Table TransferTable(const Context& c);
Table SpeedTable(const Context& c);
Table SuiteTimeTable(const Context& c);  // one row: the whole suite's span and throughput
Table RunsTable(const Context& c);
Table TrainingTable(const Context& c);  // one row per run: training successes, discriminator
Table GraspTable(const Context& c);
Table EvaluationsTable(const Context& c);  // one row per run and evaluation backend
Table PolicyFieldTable(const Context& c);  // empty rows when no run has policy_field.csv
// Variants side by side with their baselines, and the choice rule's outcome (docs/experiments.md);
// empty rows when no run is a suite variant.
Table VariantsTable(const Context& c, const Curves& curves);

// The final policy's ATE beside that of the checkpoint chosen on the validation starts
// (evaluation: {select: best-validation}); empty rows when no run has selected evaluations.
Table SelectionTable(const Context& c);

// Cell helpers shared by the tables: steps in millions ("1.24M") or thousands ("19.8k") for runs
// under a million steps, "not reached" for none; the mean (NaN for no values).
std::string StepsCell(std::optional<double> steps, std::int64_t total);
double MeanOf(const std::vector<double>& v);
// The share of a run's training episodes after 3/4 of its steps that succeeded (the training
// table's "last quarter"); nullopt if it has none there.
std::optional<double> LateSuccessShare(const RunRecord& r);

}  // namespace rb

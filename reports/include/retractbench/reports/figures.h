#pragma once
// The report's figures as gnuplot Figures (data + script), built from computed results.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "retractbench/reports/algo_order.h"
#include "retractbench/reports/gnuplot.h"
#include "retractbench/reports/heatmaps.h"
#include "retractbench/reports/learning_curves.h"
#include "retractbench/reports/runs.h"

namespace rb {

// curves[backend][algo]: one panel per backend, mean line and min-max band per algorithm,
// dotted horizontal lines at the reward levels of the sample-efficiency table and a dashed
// vertical line where an algorithm separates from the baseline (separations[backend][algo]).
Figure LearningCurvesFigure(
    const std::map<std::string, std::map<std::string, Curve, AlgoOrder>>& curves,
    std::int64_t total_steps, const std::vector<double>& levels, const CurveOptions& options,
    const std::map<std::string, std::map<std::string, double>>& separations = {});

// One panel of the variant curves: a suite variant and the algorithm it is a variant of.
struct VariantPanel {
  std::string variant;   // the report's label of the variant's runs (manifest variant)
  std::string baseline;  // its algorithm (manifest algo)
  std::string changes;   // what it changes (manifest variant_changes)
};

// variant_curves-<backend>: small multiples in a grid of up to 4 columns, one panel per entry of
// `panels` in that order, each the baseline's curve (its colour) against the variant's (one
// fixed colour), mean line and min-max band, titled with the variant and ShortChanges(changes).
// `curves` are the backend's learning curves (curves[algo], the same as LearningCurvesFigure
// draws); data: variant_curves-<backend>-<algo>.csv per series drawn.
Figure VariantCurvesFigure(const std::string& backend, const std::map<std::string, Curve, AlgoOrder>& curves,
                           const std::vector<VariantPanel>& panels, std::int64_t total_steps,
                           const std::vector<double>& levels, const CurveOptions& options);

// A variant's changes for a panel title: as is if at most `max_chars` bytes, else about that
// many characters: its first and last words around an ellipsis, so a long override keeps both
// what it sets and its value (a single word too long is cut).
std::string ShortChanges(const std::string& changes, size_t max_chars = 48);

// cells[algo] for one backend: one panel per algorithm, the fat boundary dashed and the
// attachment solid (both red, as in the paper). Up to 4 panels in one row, more in rows of 4
// (a suite's variants), the figure growing so each panel keeps its size.
Figure HeatmapFigure(const std::string& backend,
                     const std::map<std::string, std::vector<HeatmapCell>, AlgoOrder>& cells,
                     const SceneOutline& outline);

// The x-z slice a policy field lies in, mm: the kidney's ellipse, the tumour's circle (as cut
// by the slice), the tumour centre q and the target p_T.
struct FieldSlice {
  double x_min = -30, x_max = 50, z_min = 20, z_max = 70;  // the plotted extent
  double kidney_x = 0, kidney_z = 0, kidney_semi_x = 0, kidney_semi_z = 0;
  double tumour_x = 0, tumour_z = 0, tumour_radius = 0;
  double target_x = 0, target_z = 0;
};

// The scene's shapes as cut by the plane y = y_mm (the ellipse and circle shrink off-centre).
FieldSlice FieldSliceOf(const SceneOutline& scene, double y_mm);

// A policy field (`retractbench policy-field`, CSV columns x_mm,y_mm,z_mm,grasped,dx_mm,dy_mm,
// dz_mm,entropy,cos_to_goal): two panels, gripper open and closed, an arrow per grid point for
// the expected x-z motion (drawn 4x), coloured by its cosine to the reward's goal.
Figure PolicyFieldFigure(const std::string& name, const std::string& title,
                         const std::string& field_csv, const FieldSlice& slice);

// Like HeatmapFigure, coloured by TE at p_T: the mean TE over the seeds that reached p_T from
// each start (blank where none did), labelled with that mean and their count.
Figure TargetExposureHeatmapFigure(const std::string& backend,
                                   const std::map<std::string, std::vector<HeatmapCell>, AlgoOrder>& cells,
                                   const SceneOutline& o);
// Like HeatmapFigure, coloured by the mean horizontal distance from the grasp to the tumour
// (0-40 mm, bright near); cells no seed grasped from are blank.
Figure GraspHeatmapFigure(const std::string& backend,
                          const std::map<std::string, std::vector<HeatmapCell>, AlgoOrder>& cells,
                          const SceneOutline& outline);

// The value-line diagnostic of one run (value_line.csv): three panels against the distance to
// p_T, one line per checkpoint: each signal's V, the policy's cosine to p_T, its entropy. Data:
// NAME-<step>.csv per checkpoint.
Figure ValueLineFigure(const std::string& name, const std::string& title, const ValueLineRecord& record);

// The CSV of one heatmap panel (grid order), shared by the figure and the tests.
std::string HeatmapCsv(const std::vector<HeatmapCell>& cells);

}  // namespace rb

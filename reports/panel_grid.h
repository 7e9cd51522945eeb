#pragma once
// The grid of a multiplot of small panels and the figure size that keeps each panel's size
// whatever their number, shared by the figures that draw one panel per algorithm or variant.
// Private to rb_reports.

namespace rb {

// What a figure lays out: sizes are fractions of the default figure (GnuplotOptions width_px x
// height_px, width_in x height_in).
struct PanelGridOptions {
  int max_columns = 4;        // panels per row; more panels start another row
  double panel_width = 0.5;   // of the default width, per column
  double panel_height = 0.6;  // of the default height, per row
  double title_height = 0.15; // of the default height, once: the multiplot title above the rows
};

// `set multiplot layout rows,columns` and Figure's width_scale and height_scale.
struct PanelGrid {
  int rows = 1, columns = 1;
  double width_scale = 1, height_scale = 1;  // never below 1: a figure is at least the default size
};

// `panels` panels (at least one row of one), filled row by row.
PanelGrid PanelGridOf(int panels, const PanelGridOptions& options);

}  // namespace rb

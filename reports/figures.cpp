#include "retractbench/reports/figures.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "retractbench/reports/csv.h"
#include "figure_style.h"
#include "panel_grid.h"

namespace rb {

std::string HeatmapCsv(const std::vector<HeatmapCell>& cells) {
  std::string out =
      "ix,iy,x_mm,y_mm,exposure,success_rate,tear_rate,grasp_rate,grasp_to_tumour_mm,"
      "exposure_at_target,reached_target\n";
  for (const HeatmapCell& c : cells) {
    out += CsvLine({std::to_string(c.ix), std::to_string(c.iy), FormatNumber(c.x_mm),
                    FormatNumber(c.y_mm), FormatNumber(c.exposure), FormatNumber(c.success_rate),
                    FormatNumber(c.tear_rate), FormatNumber(c.grasp_rate),
                    FormatNumber(c.grasp_to_tumour_mm), FormatNumber(c.exposure_at_target),
                    std::to_string(c.reached_target)});
  }
  return out;
}

namespace {

// What one kind of grid heatmap shows: a column of HeatmapCsv, its colour range and labels.
struct GridMetric {
  std::string name, title, caption, heading, cblabel;
  int column = 5;           // 1-based column of HeatmapCsv
  double HeatmapCell::*value = &HeatmapCell::exposure;  // the same value in the cell
  double lo = 0, hi = 1;    // colour range
  bool bright_is_low = false;  // palette reversed: low values bright (e.g. near the tumour)
  std::string format;       // printf format of the cell labels
  std::string label;        // a gnuplot expression for the labels instead (empty: format)
  std::string empty_note = "no value";  // written on a panel whose every cell is empty
};

// A panel's letter: a to z, then aa, ab, ... (a suite may have more than 26 algorithms).
std::string PanelLetter(int i) {
  std::string out(1, static_cast<char>('a' + i % 26));
  for (i /= 26; i > 0; i = (i - 1) / 26) out.insert(out.begin(), static_cast<char>('a' + (i - 1) % 26));
  return out;
}

Figure GridHeatmap(const GridMetric& m, const std::string& backend,
                   const std::map<std::string, std::vector<HeatmapCell>, AlgoOrder>& cells,
                   const SceneOutline& o) {
  Figure f;
  f.name = m.name + "-" + backend;
  f.title = m.title;
  f.caption = m.caption;
  // One row of up to 4 panels, then more rows of 4: the figure grows so each panel keeps the
  // size it has in one row (and its own colour box), however many variants a suite has.
  const PanelGrid layout = PanelGridOf(static_cast<int>(cells.size()),
                                     {.max_columns = 4, .panel_width = 0.75, .panel_height = 1.06, .title_height = 0.04});
  f.width_scale = layout.width_scale;
  f.height_scale = layout.height_scale;
  // Cells are centred on the starts, so the image reaches half a cell beyond the grid.
  const double dx = o.nx > 1 ? (o.grid_x_mm[1] - o.grid_x_mm[0]) / (o.nx - 1) : 10.0;
  const double dy = o.ny > 1 ? (o.grid_y_mm[1] - o.grid_y_mm[0]) / (o.ny - 1) : 10.0;
  double ax0 = o.fat_x_mm[0], ax1 = o.fat_x_mm[0], ay0 = o.fat_y_mm[0], ay1 = o.fat_y_mm[1];
  if (o.attachment == "x_max") ax0 = ax1 = o.fat_x_mm[1];
  if (o.attachment == "y_min" || o.attachment == "y_max") {
    ax0 = o.fat_x_mm[0];
    ax1 = o.fat_x_mm[1];
    ay0 = ay1 = o.attachment == "y_min" ? o.fat_y_mm[0] : o.fat_y_mm[1];
  }
  // Viridis; labels dark on the bright 40% of the range, light elsewhere.
  const char* viridis[5] = {"#440154", "#3b528b", "#21918c", "#5ec962", "#fde725"};
  std::string palette = "set palette defined (";
  for (int i = 0; i < 5; ++i) {
    palette += (i ? ", " : "") + FormatNumber(0.25 * i) + " \"" + viridis[m.bright_is_low ? 4 - i : i] + "\"";
  }
  palette += ")\n";
  const double split = m.bright_is_low ? m.lo + 0.4 * (m.hi - m.lo) : m.lo + 0.6 * (m.hi - m.lo);
  const std::string col = "$" + std::to_string(m.column);
  const std::string dark_cells = m.bright_is_low ? col + " > " + FormatNumber(split) : col + " < " + FormatNumber(split);
  std::ostringstream b;
  // A '_' in a variant's name is a subscript in enhanced text: draw the titles as they are.
  if (std::any_of(cells.begin(), cells.end(), [](const auto& c) { return c.first.find('_') != std::string::npos; })) {
    b << "set termoption noenhanced\n";
  }
  b << "set multiplot layout " << layout.rows << "," << layout.columns << " title " << GnuplotQuote(m.heading + ", " + backend)
    << "\n"
    << "set size ratio -1\n"
    << "set xrange [" << FormatNumber(std::min(o.grid_x_mm[0] - dx / 2, o.fat_x_mm[0] - 1)) << ":"
    << FormatNumber(std::max(o.grid_x_mm[1] + dx / 2, o.fat_x_mm[1] + 1)) << "]\n"
    << "set yrange [" << FormatNumber(std::min(o.grid_y_mm[0] - dy / 2, o.fat_y_mm[0] - 1)) << ":"
    << FormatNumber(std::max(o.grid_y_mm[1] + dy / 2, o.fat_y_mm[1] + 1)) << "]\n"
    << "set xlabel \"x (mm)\"\n"
    << "set ylabel \"y (mm)\"\n"
    << "set cbrange [" << FormatNumber(m.lo) << ":" << FormatNumber(m.hi) << "]\n"
    << "set cblabel " << GnuplotQuote(m.cblabel) << "\n"
    << palette
    << "set tics out\n"
    << "# The fat boundary (dashed) and its attachment (solid), from the scene file.\n"
    << "set object 1 rectangle from " << FormatNumber(o.fat_x_mm[0]) << ","
    << FormatNumber(o.fat_y_mm[0]) << " to " << FormatNumber(o.fat_x_mm[1]) << ","
    << FormatNumber(o.fat_y_mm[1])
    << " front fillstyle empty border lc rgb \"red\" dashtype 2 linewidth 2\n"
    << "set arrow 1 from " << FormatNumber(ax0) << "," << FormatNumber(ay0) << " to "
    << FormatNumber(ax1) << "," << FormatNumber(ay1)
    << " nohead front lc rgb \"red\" dashtype 1 linewidth 4\n";
  int panel = 0;
  for (const auto& [algo, grid] : cells) {
    const std::string file = m.name + "-" + backend + "-" + algo + ".csv";
    f.data[file] = HeatmapCsv(grid);
    const std::string q = GnuplotQuote(file);
    const std::string label = m.label.empty() ? "sprintf(\"" + m.format + "\", " + col + ")" : m.label;
    // gnuplot skips a row with an empty value (a start from which no seed grasped has no grasp
    // distance), and `with image` then infers a wrong grid or fails: such a panel draws its cells
    // as boxes instead, leaving the empty ones blank.
    std::ostringstream image;  // (a stream: GCC 12 warns falsely on long '+' chains, -Wrestrict)
    if (std::any_of(grid.begin(), grid.end(), [&](const HeatmapCell& c) { return std::isnan(c.*m.value); })) {
      image << "using 3:4:(" << FormatNumber(dx / 2) << "):(" << FormatNumber(dy / 2) << "):" << m.column
            << " with boxxyerror fc palette fs solid 1.0 noborder notitle";
    } else {
      image << "using 3:4:" << m.column << " with image notitle";
    }
    std::ostringstream title;  // a stream, not '+': GCC 12's false -Wrestrict (bug 105651)
    title << "(" << PanelLetter(panel++) << ") " << AlgoLabel(algo);
    if (std::all_of(grid.begin(), grid.end(), [&](const HeatmapCell& c) { return std::isnan(c.*m.value); })) {
      // Nothing to colour (gnuplot would skip the file with a warning): the starts as grey
      // points and a note.
      b << "set title " << GnuplotQuote(title.str()) << "\n"
        << "set label 99 " << GnuplotQuote(m.empty_note) << " at graph 0.5, graph 0.5 center front\n"
        << "plot " << q << " skip 1 using 3:4 with points pt 1 ps 0.4 lc rgb \"gray\" notitle\n"
        << "unset label 99\n";
      continue;
    }
    b << "set title " << GnuplotQuote(title.str()) << "\n"
      << "plot " << q << " skip 1 " << image.str() << ", \\\n"
      << "     " << q << " skip 1 using 3:4:(" << dark_cells << " ? " << label << " : \"\") "
      << "with labels left offset 0.3,-0.6 font \",8\" tc rgb \"white\" notitle, \\\n"
      << "     " << q << " skip 1 using 3:4:(" << dark_cells << " ? \"\" : " << label << ") "
      << "with labels left offset 0.3,-0.6 font \",8\" tc rgb \"black\" notitle\n";
  }
  b << "unset multiplot\n";
  f.body = b.str();
  return f;
}

}  // namespace

Figure HeatmapFigure(const std::string& backend,
                     const std::map<std::string, std::vector<HeatmapCell>, AlgoOrder>& cells,
                     const SceneOutline& o) {
  GridMetric m;
  m.name = "exposure_heatmap";
  m.title = "Tumour exposure over the start grid, " + backend + " (Fig. 5)";
  m.caption = "TE from each of the " + std::to_string(o.nx * o.ny) +
              " grid starts (unsuccessful episodes count 0), mean over seeds, policies trained "
              "and evaluated on " + backend + "; the fat boundary dashed red, the attachment solid "
              "red. Each cell's value is written below and right of its start.";
  m.heading = "Tumour exposure (TE) by start position";
  m.cblabel = "TE";
  m.column = 5;
  m.format = "%.2f";
  return GridHeatmap(m, backend, cells, o);
}

Figure TargetExposureHeatmapFigure(const std::string& backend,
                                   const std::map<std::string, std::vector<HeatmapCell>, AlgoOrder>& cells,
                                   const SceneOutline& o) {
  GridMetric m;
  m.name = "target_exposure_heatmap";
  m.title = "Tumour exposure at p_T over the start grid, " + backend;
  m.caption = "TE from each of the " + std::to_string(o.nx * o.ny) +
              " grid starts, mean over the seeds whose episode reached p_T (blank: none did; the "
              "paper evaluates TE each time the end effector reaches p_T), policies trained and "
              "evaluated on " + backend + ". Each cell's label is that mean and, after the slash, "
              "how many seeds reached p_T from the start.";
  m.heading = "TE at p_T by start position";
  m.cblabel = "TE at p_T";
  m.column = 10;
  m.value = &HeatmapCell::exposure_at_target;
  m.format = "%.2f";
  m.label = "(valid(10) ? sprintf(\"%.2f/%d\", $10, $11) : \"\")";  // blank cells unlabelled
  m.empty_note = "no seed reached p_T";
  return GridHeatmap(m, backend, cells, o);
}

Figure GraspHeatmapFigure(const std::string& backend,
                          const std::map<std::string, std::vector<HeatmapCell>, AlgoOrder>& cells,
                          const SceneOutline& o) {
  GridMetric m;
  m.name = "grasp_heatmap";
  m.title = "Where the policies grasp, by start, " + backend;
  m.caption = "Horizontal distance from the first grasp to the tumour centre (mm) from each of the " +
              std::to_string(o.nx * o.ny) + " grid starts, mean over the seeds that grasped (blank: "
              "none did), policies trained and evaluated on " + backend + ". Bright: near the "
              "tumour; dark: far from it, towards the attachment (solid red). The paper explains "
              "Fig. 5 by this: PPO started above the attachment grasps near it, GAIL near the tumour.";
  m.heading = "Grasp distance to the tumour by start position";
  m.cblabel = "grasp to tumour (mm)";
  m.column = 9;
  m.value = &HeatmapCell::grasp_to_tumour_mm;
  m.lo = 0;
  m.hi = 40;
  m.bright_is_low = true;
  m.format = "%.0f";
  return GridHeatmap(m, backend, cells, o);
}

FieldSlice FieldSliceOf(const SceneOutline& o, double y_mm) {
  FieldSlice s;
  const double dy = (y_mm - o.kidney_centre_mm[1]) / o.kidney_semi_axes_mm[1];
  const double shrink = std::sqrt(std::max(0.0, 1 - dy * dy));
  s.kidney_x = o.kidney_centre_mm[0];
  s.kidney_z = o.kidney_centre_mm[2];
  s.kidney_semi_x = o.kidney_semi_axes_mm[0] * shrink;
  s.kidney_semi_z = o.kidney_semi_axes_mm[2] * shrink;
  const double ty = y_mm - o.tumour_centre_mm[1];
  s.tumour_x = o.tumour_centre_mm[0];
  s.tumour_z = o.tumour_centre_mm[2];
  s.tumour_radius = std::sqrt(std::max(0.0, o.tumour_radius_mm * o.tumour_radius_mm - ty * ty));
  s.target_x = o.target_mm[0];
  s.target_z = o.target_mm[2];
  return s;
}

Figure PolicyFieldFigure(const std::string& name, const std::string& title,
                         const std::string& field_csv, const FieldSlice& o) {
  Figure f;
  f.name = name;
  f.title = title;
  f.caption = "The policy's expected tip motion per step in the x-z plane (arrows drawn 4x), "
              "with the gripper open (left) and closed (right); colour: cosine between the motion "
              "and the direction to the reward's goal (q open, p_T closed). Kidney and tumour "
              "outlined; q and p_T marked.";
  f.width_scale = 1.6;
  f.height_scale = 1.0;
  const std::string file = name + ".csv";
  f.data[file] = field_csv;
  const std::string q = GnuplotQuote(file);
  std::ostringstream b;
  b << "set multiplot layout 1,2 title " << GnuplotQuote(title) << "\n"
    << "set size ratio -1\n"
    << "set xrange [" << FormatNumber(o.x_min - 2) << ":" << FormatNumber(o.x_max + 2) << "]\n"
    << "set yrange [" << FormatNumber(o.z_min - 2) << ":" << FormatNumber(o.z_max + 2) << "]\n"
    << "set xlabel \"x (mm)\"\n"
    << "set ylabel \"z (mm)\"\n"
    << "set datafile separator \",\"\n"
    << "set cbrange [-1:1]\n"
    << "set cblabel \"cos to goal\"\n"
    << "set palette defined (-1 \"#d7191c\", 0 \"#bdbdbd\", 1 \"#1a9641\")\n"
    << "set object 1 ellipse center " << FormatNumber(o.kidney_x) << "," << FormatNumber(o.kidney_z)
    << " size " << FormatNumber(2 * o.kidney_semi_x) << "," << FormatNumber(2 * o.kidney_semi_z)
    << " front fillstyle empty border lc rgb \"#7f3b08\" linewidth 2\n"
    << "set object 2 circle center " << FormatNumber(o.tumour_x) << "," << FormatNumber(o.tumour_z)
    << " size " << FormatNumber(o.tumour_radius)
    << " front fillstyle empty border lc rgb \"#1a9641\" linewidth 2\n"
    << "set label 1 \"q\" at " << FormatNumber(o.tumour_x) << "," << FormatNumber(o.tumour_z)
    << " center front\n"
    << "set label 2 \"p_T\" at " << FormatNumber(o.target_x) << "," << FormatNumber(o.target_z)
    << " point pt 7 ps 1 offset 0.6,0.6 front\n";
  const char* panels[2][2] = {{"0", "(a) gripper open: approach"}, {"1", "(b) gripper closed: retraction"}};
  for (const auto& panel : panels) {
    b << "set title " << GnuplotQuote(panel[1]) << "\n"
      << "plot " << q << " skip 1 using ($4 == " << panel[0]
      << " ? $1 : 1/0):3:(4*$5):(4*$7):9 with vectors head size 0.8,20 filled lc palette "
         "notitle\n";
  }
  b << "unset multiplot\n";
  f.body = b.str();
  return f;
}

}  // namespace rb

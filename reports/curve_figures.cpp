// The learning-curve figures: all algorithms per backend (Fig. 4), and each suite variant against
// its baseline. Both draw the same Curves from the same series CSV format.
#include <algorithm>
#include <sstream>

#include "figure_style.h"
#include "panel_grid.h"
#include "retractbench/reports/csv.h"
#include "retractbench/reports/figures.h"

namespace rb {
namespace {

// A variant is drawn in this colour beside its baseline's; none of AlgoColour's.
constexpr const char* kVariantColour = "#7b3294";

std::string CurveCsv(const Curve& c) {
  std::string out = "step,mean,min,max\n";
  for (size_t b = 0; b < c.step.size(); ++b) {
    out += CsvLine({FormatNumber(c.step[b], 10), FormatNumber(c.mean[b]), FormatNumber(c.min[b]),
                    FormatNumber(c.max[b])});
  }
  return out;
}

// Steps in millions, or thousands for short runs (the quick preset).
struct StepAxis {
  bool millions;
  std::string unit;  // the divisor as the script writes it
  double scale;
  explicit StepAxis(std::int64_t total_steps)
      : millions(total_steps >= 1'000'000), unit(millions ? "1e6" : "1e3"), scale(millions ? 1e6 : 1e3) {}
};

// The axes of every curve panel: environment steps against the normalised reward in [-1, 0].
std::string CurveAxes(const StepAxis& axis, std::int64_t total_steps) {
  std::ostringstream b;
  b << "set xlabel \"Environment steps (" << (axis.millions ? "millions" : "thousands") << ")\"\n"
    << "set ylabel \"Normalised cumulative reward\"\n"
    << "set xrange [0:" << FormatNumber(total_steps / axis.scale, 10) << "]\n"
    << "set yrange [-1:0]\n"
    << "set format x \"%g\"\n"
    << "set grid lc rgb \"#dddddd\"\n";
  return b.str();
}

// One curve from its series CSV: the min-max band, then the mean line with `key` (a title clause).
void AddSeries(std::vector<std::string>& items, const std::string& csv, const std::string& colour,
               const std::string& key, const StepAxis& axis) {
  const std::string file = GnuplotQuote(csv), rgb = GnuplotQuote(colour);
  items.push_back(file + " skip 1 using ($1/" + axis.unit + "):3:4 with filledcurves fc rgb " + rgb +
                  " notitle");
  items.push_back(file + " skip 1 using ($1/" + axis.unit + "):2 with lines lc rgb " + rgb + " lw 2 " + key);
}

// The plot command of a panel: its series and a dotted line at each sample-efficiency level.
std::string PlotCommand(std::vector<std::string> items, const std::vector<double>& levels) {
  for (double level : levels) {
    items.push_back(FormatNumber(level) + " with lines dt 3 lc rgb \"#777777\" notitle");
  }
  std::string out = "plot ";
  for (size_t i = 0; i < items.size(); ++i) out += (i ? ", \\\n     " : "") + items[i];
  return out + "\n";
}

}  // namespace

Figure LearningCurvesFigure(
    const std::map<std::string, std::map<std::string, Curve, AlgoOrder>>& curves,
    std::int64_t total_steps, const std::vector<double>& levels, const CurveOptions& options,
    const std::map<std::string, std::map<std::string, double>>& separations) {
  Figure f;
  f.name = "learning_curves";
  f.title = "Learning curves (Fig. 4)";
  f.caption = "Normalised cumulative reward (raw extrinsic episode return / the task's maximum "
              "episode length, in [-1, 0]; an episode ending early at p_T scores near 0) "
              "against environment steps, mean over seeds in " + std::to_string(options.bins) +
              " equal step bins with the min-max band across seeds; dotted lines mark the "
              "sample-efficiency levels, dashed lines where an algorithm separates from PPO.";
  const int panels = static_cast<int>(curves.size());
  f.width_scale = panels > 1 ? 0.8 * panels : 1.0;
  std::string tidy = "backend,algo,step,mean,min,max,seeds\n";
  for (const auto& [backend, by_algo] : curves) {
    for (const auto& [algo, c] : by_algo) {
      f.data["learning_curves-" + backend + "-" + algo + ".csv"] = CurveCsv(c);
      for (size_t b = 0; b < c.step.size(); ++b) {
        tidy += CsvLine({backend, algo, FormatNumber(c.step[b], 10), FormatNumber(c.mean[b]),
                         FormatNumber(c.min[b]), FormatNumber(c.max[b]), std::to_string(c.seeds)});
      }
    }
  }
  f.data["learning_curves.csv"] = tidy;
  const StepAxis axis(total_steps);
  std::ostringstream b;
  b << "set multiplot layout 1," << std::max(panels, 1) << " title "
    << GnuplotQuote("Normalised cumulative reward, mean and min-max over seeds") << "\n"
    << CurveAxes(axis, total_steps)
    << "set key bottom right\n"
    << "set style fill transparent solid 0.25 noborder\n";
  for (const auto& [backend, by_algo] : curves) {
    b << "set title " << GnuplotQuote(backend) << "\n"
      << "unset arrow\n"
      << "unset label\n";
    if (auto it = separations.find(backend); it != separations.end()) {
      int n = 1;
      for (const auto& [algo, step] : it->second) {
        const std::string x = FormatNumber(step / axis.scale, 10), colour = GnuplotQuote(AlgoColour(algo));
        b << "set arrow " << n << " from " << x << ", graph 0 to " << x
          << ", graph 1 nohead dt 2 lc rgb " << colour << "\n"
          << "set label " << n << " " << GnuplotQuote(AlgoLabel(algo) + " separates") << " at " << x
          << ", graph 0.96 offset 0.5,0 font \",9\" tc rgb " << colour << "\n";
        ++n;
      }
    }
    std::vector<std::string> items;
    for (const auto& [algo, c] : by_algo) {
      AddSeries(items, "learning_curves-" + backend + "-" + algo + ".csv", AlgoColour(algo),
                "title " + GnuplotQuote(AlgoLabel(algo)), axis);
    }
    b << PlotCommand(items, levels);
  }
  b << "unset multiplot\n";
  f.body = b.str();
  return f;
}

std::string ShortChanges(const std::string& changes, size_t max_chars) {
  if (changes.size() <= max_chars) return changes;
  const std::string gap = " \xe2\x80\xa6 ";  // " … ", 3 characters on the page
  std::vector<std::string> words;
  std::istringstream in(changes);
  for (std::string w; in >> w;) words.push_back(w);
  // Leading words up to half the room, then trailing words in the rest (at least one of each).
  const size_t room = max_chars > 3 ? max_chars - 3 : 0;
  std::string head, tail;
  size_t i = 0, j = words.size();
  while (i < j && (head.empty() || head.size() + 1 + words[i].size() <= room / 2)) {
    head += (head.empty() ? "" : " ") + words[i++];
  }
  const size_t left = head.size() < room ? room - head.size() : 0;
  while (j > i && (tail.empty() || words[j - 1].size() + 1 + tail.size() <= left)) {
    tail = words[--j] + (tail.empty() ? "" : " ") + tail;
  }
  // Words i to j - 1 are left out; none if only runs of spaces made the text long.
  const bool elided = j > i;
  const std::string out = elided ? head + gap + tail : head + (tail.empty() ? "" : " " + tail);
  if (out.size() - (elided ? 2 : 0) > max_chars) {  // a word too long: cut, not inside a UTF-8 character
    size_t cut = max_chars;
    while (cut > 0 && (static_cast<unsigned char>(changes[cut]) & 0xC0) == 0x80) --cut;
    return changes.substr(0, cut) + "\xe2\x80\xa6";
  }
  return out;
}

Figure VariantCurvesFigure(const std::string& backend, const std::map<std::string, Curve, AlgoOrder>& curves,
                           const std::vector<VariantPanel>& panels, std::int64_t total_steps,
                           const std::vector<double>& levels, const CurveOptions& options) {
  Figure f;
  f.name = "variant_curves-" + backend;
  f.title = "Learning curves of the suite variants against their baselines, " + backend;
  f.caption = "One panel per suite variant trained on " + backend + ": its baseline (the "
              "algorithm it is a variant of, in that algorithm's colour) and the variant "
              "(purple), each the mean normalised cumulative reward over seeds with the min-max "
              "band, in the same " + std::to_string(options.bins) + " step bins as the learning "
              "curves (Fig. 4). Each panel is titled with the variant and what it changes "
              "(manifest variant_changes, shortened if long); dotted lines mark the "
              "sample-efficiency levels.";
  // A grid of up to 4 columns; each panel about half the size of a learning-curves panel.
  const PanelGrid grid = PanelGridOf(static_cast<int>(panels.size()),
                                     {.max_columns = 4, .panel_width = 0.5, .panel_height = 0.6, .title_height = 0.15});
  f.width_scale = grid.width_scale;
  f.height_scale = grid.height_scale;
  const StepAxis axis(total_steps);
  std::ostringstream b;
  // Names and changes are data: no enhanced-text markup (an '_' is no subscript, a '}' no error).
  b << "set termoption noenhanced\n"
    << "set multiplot layout " << grid.rows << "," << grid.columns << " title "
    << GnuplotQuote("Suite variants against their baselines, " + backend +
                    ": normalised cumulative reward, mean and min-max over seeds")
    << "\n"
    << CurveAxes(axis, total_steps)
    << "set key bottom right font \",10\"\n"
    << "set style fill transparent solid 0.25 noborder\n";
  for (const VariantPanel& p : panels) {
    b << "set title " << GnuplotQuote(p.variant) << ".\"\\n\"." << GnuplotQuote(ShortChanges(p.changes)) << "\n";
    std::vector<std::string> items;
    for (const std::string& algo : {p.baseline, p.variant}) {
      const auto it = curves.find(algo);
      if (it == curves.end()) continue;  // a baseline not trained on this backend
      const std::string file = f.name + "-" + algo + ".csv";
      f.data[file] = CurveCsv(it->second);
      const bool variant = algo == p.variant;
      AddSeries(items, file, variant ? kVariantColour : AlgoColour(algo),
                "title " + GnuplotQuote(variant ? "variant" : AlgoLabel(algo)), axis);
    }
    b << PlotCommand(items, levels);
  }
  b << "unset multiplot\n";
  f.body = b.str();
  return f;
}

}  // namespace rb

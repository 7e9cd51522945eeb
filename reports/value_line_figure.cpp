// The value-line diagnostic (`retractbench diagnose value-line`, value_line.csv in a run folder):
// its reader and its figure.
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/error.h"
#include "retractbench/reports/csv.h"
#include "retractbench/reports/figures.h"
#include "retractbench/reports/runs.h"

namespace rb {
namespace {

constexpr const char* kLead = "checkpoint_step,fraction,x_mm,y_mm,z_mm,to_target_mm";
// One colour per checkpoint, early (light) to late (dark).
constexpr const char* kShades[] = {"#9ecae1", "#4292c6", "#08519c", "#08306b", "#fd8d3c", "#d94801", "#7f2704"};

}  // namespace

ValueLineRecord ReadValueLine(const std::filesystem::path& path) {
  ValueLineRecord r;
  CsvReader in(ReadFile(path), path.string());
  if (!in.Next() || in.line() != 1 || in.text().rfind(kLead, 0) != 0) {
    throw Error(path.string() + ":1: expected a header starting " + std::string(kLead));
  }
  const std::vector<std::string> names = in.fields();
  in.SetColumnNames(names);
  size_t cos = 0, entropy = 0;
  std::vector<size_t> values;
  for (size_t i = 6; i < names.size(); ++i) {
    if (names[i].rfind("V_", 0) == 0) {
      values.push_back(i);
      r.signals.push_back(names[i].substr(2));
    }
    if (names[i] == "cos_to_target") cos = i;
    if (names[i] == "entropy") entropy = i;
  }
  if (values.empty() || cos == 0 || entropy == 0) {
    throw Error(path.string() + ":1: expected V_<signal>, entropy and cos_to_target columns");
  }
  std::map<std::int64_t, std::string> rows;
  while (in.Next()) {
    if (in.comment()) in.Fail("expected a record, got a comment line (this file has none)");
    in.ExpectFields(names.size());
    const std::int64_t step = in.Integer(0, 0, 1'000'000'000'000);
    for (size_t i = 1; i < names.size(); ++i) {
      if (i != cos) in.Number(i);  // every cell a finite number (cos is empty where the policy stands)
    }
    const std::string c = in.fields()[cos];
    if (!c.empty()) {
      const double v = ParseCsvNumber(c, in.Where() + ": column 'cos_to_target'");
      if (v < -1 - 1e-9 || v > 1 + 1e-9) in.FailColumn(cos, "a cosine in [-1, 1]");
    }
    std::string row = in.fields()[5];
    for (size_t v : values) row += "," + in.fields()[v];
    row += "," + c + "," + in.fields()[entropy];
    rows[step] += row + "\n";
  }
  if (rows.empty()) throw Error(path.string() + ": no rows");
  std::string header = "to_target_mm";
  for (const std::string& s : r.signals) header += ",V_" + s;
  header += ",cos_to_target,entropy\n";
  for (const auto& [step, text] : rows) r.by_checkpoint.emplace_back(step, header + text);
  return r;
}

Figure ValueLineFigure(const std::string& name, const std::string& title, const ValueLineRecord& r) {
  Figure f;
  f.name = name;
  f.title = title;
  f.caption = "Along the straight line from the park point (right) to p_T (0 mm), gripper closed: "
              "(a) the critic's value of each reward signal (extrinsic solid, GAIL dashed), (b) the cosine "
              "between the policy's expected move and the direction to p_T, (c) the policy's entropy; "
              "one line per kept checkpoint, light to dark with training.";
  f.width_scale = 1.9;
  f.height_scale = 1.0;
  std::ostringstream b;
  b << "set multiplot layout 1,3 title " << GnuplotQuote(title) << "\n"
    << "set datafile separator \",\"\n"
    << "set xlabel \"distance to p_T (mm)\"\n"
    << "set grid lc rgb \"#dddddd\"\n"
    << "set key top left font \",9\"\n";
  const int n = static_cast<int>(r.signals.size());
  auto plot = [&](const std::string& panel, const std::string& ylabel, const std::string& range,
                  const std::function<std::vector<std::string>(const std::string&, const std::string&, const std::string&)>& series) {
    b << "set title " << GnuplotQuote(panel) << "\nset ylabel " << GnuplotQuote(ylabel) << "\n"
      << "set yrange " << range << "\n";
    std::vector<std::string> items;
    for (size_t k = 0; k < r.by_checkpoint.size(); ++k) {
      const std::string file = GnuplotQuote(name + "-" + std::to_string(r.by_checkpoint[k].first) + ".csv");
      const std::string colour = GnuplotQuote(kShades[k % (sizeof kShades / sizeof *kShades)]);
      const std::string label = GnuplotQuote(FormatNumber(r.by_checkpoint[k].first / 1e6, 4) + "M steps");
      for (const std::string& s : series(file, colour, label)) items.push_back(s);
    }
    b << "plot ";
    for (size_t i = 0; i < items.size(); ++i) b << (i ? ", \\\n     " : "") << items[i];
    b << "\n";
  };
  plot("(a) value", "V", "[*:*]", [&](const std::string& file, const std::string& colour, const std::string& label) {
    std::vector<std::string> s;
    for (int i = 0; i < n; ++i) {
      s.push_back(file + " skip 1 using 1:" + std::to_string(2 + i) + " with lines lw 2 dt " + (i ? "2" : "1") +
                  " lc rgb " + colour + (i ? " notitle" : " title " + label));
    }
    return s;
  });
  plot("(b) policy towards p_T", "cos(expected move, p_T - tip)", "[-1:1]",
       [&](const std::string& file, const std::string& colour, const std::string&) {
         return std::vector<std::string>{file + " skip 1 using 1:" + std::to_string(2 + n) +
                                         " with lines lw 2 lc rgb " + colour + " notitle"};
       });
  plot("(c) policy entropy", "entropy (nats)", "[0:*]",
       [&](const std::string& file, const std::string& colour, const std::string&) {
         return std::vector<std::string>{file + " skip 1 using 1:" + std::to_string(3 + n) +
                                         " with lines lw 2 lc rgb " + colour + " notitle"};
       });
  b << "unset multiplot\n";
  f.body = b.str();
  for (const auto& [step, csv] : r.by_checkpoint) f.data[name + "-" + std::to_string(step) + ".csv"] = csv;
  return f;
}

}  // namespace rb

#include "retractbench/calibrate/measurements.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/csv.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

constexpr const char* kFormat = "retractbench-phantom 1";
constexpr const char* kUnits = "mm";
constexpr const char* kFrame = "scene";
constexpr const char* kLayout = "flat-sheet";
constexpr const char* kColumns =
    "grasp,grasp_x_mm,grasp_y_mm,step,disp_x_mm,disp_y_mm,disp_z_mm,marker,marker_x_mm,"
    "marker_y_mm,x_mm,y_mm,z_mm";
constexpr int kNumColumns = 13;

std::string Mm(double metres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", metres * 1e3);  // 0.1 um: far below tracking noise
  return buf;
}

}  // namespace

int PhantomMeasurements::num_positions() const {
  int n = static_cast<int>(rest.size());
  for (const GraspTrial& g : grasps) n += static_cast<int>(g.markers.size() * layout.size());
  return n;
}

std::string FormatMeasurements(const PhantomMeasurements& m) {
  const size_t nm = m.layout.size();
  if (nm == 0 || m.rest.size() != nm) throw Error("phantom measurements: rest positions do not match the marker layout");
  std::ostringstream out;
  out << "# retractbench phantom measurements\n"
      << "# format: " << kFormat << "\n"
      << "# scene: " << m.metadata.scene << "\n"
      << "# units: " << kUnits << "\n"
      << "# frame: " << kFrame << "\n"
      << "# marker_layout: " << kLayout << "\n"
      << "# noise_sigma_mm: " << m.metadata.noise_sigma_mm << "\n"
      << "# generator: " << m.metadata.generator << "\n"
      << "# seed: " << m.metadata.seed << "\n"
      << "# model: " << m.metadata.model << "\n"
      << kColumns << "\n";
  for (size_t i = 0; i < nm; ++i) {
    out << "rest,,,,,,," << i << "," << Mm(m.layout[i].x()) << "," << Mm(m.layout[i].y()) << ","
        << Mm(m.rest[i].x()) << "," << Mm(m.rest[i].y()) << "," << Mm(m.rest[i].z()) << "\n";
  }
  for (size_t g = 0; g < m.grasps.size(); ++g) {
    const GraspTrial& t = m.grasps[g];
    if (t.markers.size() != t.displacement.size() || t.displacement.empty())
      throw Error("phantom measurements: grasp " + std::to_string(g) + " has no or mismatched steps");
    for (size_t k = 0; k < t.displacement.size(); ++k) {
      if (t.markers[k].size() != nm) throw Error("phantom measurements: grasp " + std::to_string(g) + " step " + std::to_string(k) + " has the wrong number of markers");
      for (size_t i = 0; i < nm; ++i) {
        const Eigen::Vector3d& d = t.displacement[k];
        const Eigen::Vector3d& x = t.markers[k][i];
        out << g << "," << Mm(t.point.x()) << "," << Mm(t.point.y()) << "," << k << "," << Mm(d.x())
            << "," << Mm(d.y()) << "," << Mm(d.z()) << "," << i << "," << Mm(m.layout[i].x()) << ","
            << Mm(m.layout[i].y()) << "," << Mm(x.x()) << "," << Mm(x.y()) << "," << Mm(x.z()) << "\n";
      }
    }
  }
  return out.str();
}

void WriteMeasurements(const std::filesystem::path& path, const PhantomMeasurements& m) {
  WriteFileAtomic(path, FormatMeasurements(m));
}

PhantomMeasurements ReadMeasurements(const std::filesystem::path& path) {
  return ParseMeasurements(ReadFile(path), path.string());
}

PhantomMeasurements ParseMeasurements(const std::string& text, const std::string& source) {
  PhantomMeasurements m;
  m.source = source;
  std::map<std::string, std::string> meta;
  CsvReader in(text, source);
  bool header = false;
  auto fail = [&](const std::string& what) -> void { in.Fail(what); };
  auto number = [&](const std::string& field, const char* column) {
    const double v = ParseCsvNumber(field, in.Where() + ": column '" + column + "'");
    // Lengths as in scene files: within a metre of the origin (CheckAgainstScene bounds them
    // further by the scene's workspace).
    if (std::abs(v) > 1000) fail(std::string("column '") + column + "': expected a value in [-1000, 1000] mm, got \"" + field + "\"");
    return v;
  };
  auto integer = [&](const std::string& field, const char* column, int expected) {
    if (field != std::to_string(expected))
      fail(std::string("column '") + column + "': expected " + std::to_string(expected) + ", got \"" + field + "\"");
  };
  int grasp = -1, step = -1, marker = 0;
  bool in_rest = true;
  while (in.Next()) {
    const std::string& line = in.text();
    if (in.comment()) {
      if (header) fail("metadata after the column header");
      const size_t colon = line.find(':');
      if (colon == std::string::npos) continue;  // the title line and free comments
      std::string key = line.substr(1, colon - 1), value = line.substr(colon + 1);
      auto trim = [](std::string& s) {
        s.erase(0, s.find_first_not_of(' '));
        s.erase(s.find_last_not_of(' ') + 1);
      };
      trim(key);
      trim(value);
      meta[key] = value;
      auto expect = [&](const char* k, const char* v) {
        if (key == k && value != v) fail(std::string("metadata '") + k + "': expected \"" + v + "\", got \"" + value + "\"");
      };
      expect("format", kFormat);
      expect("units", kUnits);
      expect("frame", kFrame);
      expect("marker_layout", kLayout);
      continue;
    }
    if (!header) {
      for (const char* k : {"format", "scene", "units", "frame", "marker_layout", "noise_sigma_mm"})
        if (!meta.count(k)) fail(std::string("missing metadata '# ") + k + ": ...' before the column header");
      if (line != kColumns) fail(std::string("expected the column header \"") + kColumns + "\"");
      header = true;
      m.metadata.scene = meta["scene"];
      m.metadata.generator = meta["generator"];
      m.metadata.seed = meta["seed"];
      m.metadata.model = meta["model"];
      m.metadata.noise_sigma_mm = number(meta["noise_sigma_mm"], "noise_sigma_mm");
      if (m.metadata.noise_sigma_mm < 0 || m.metadata.noise_sigma_mm > 100)
        fail("metadata 'noise_sigma_mm': expected a value in [0, 100] mm");
      continue;
    }
    in.ExpectFields(kNumColumns);
    const std::vector<std::string>& f = in.fields();
    const Eigen::Vector2d uv(number(f[8], "marker_x_mm") * 1e-3, number(f[9], "marker_y_mm") * 1e-3);
    const Eigen::Vector3d x(number(f[10], "x_mm") * 1e-3, number(f[11], "y_mm") * 1e-3,
                            number(f[12], "z_mm") * 1e-3);
    if (f[0] == "rest") {
      if (!in_rest) fail("rest rows must come before every grasp row");
      for (int c = 1; c < 7; ++c)
        if (!f[c].empty()) fail("rest rows leave the grasp, step and displacement columns empty");
      integer(f[7], "marker", static_cast<int>(m.layout.size()));
      m.layout.push_back(uv);
      m.rest.push_back(x);
      continue;
    }
    if (m.layout.empty()) fail("expected the rest rows (grasp = rest) first");
    in_rest = false;
    const int nm = static_cast<int>(m.layout.size());
    // Rows run grasp by grasp, step by step, marker by marker, each index contiguous from 0.
    if (marker == 0 || marker == nm) {
      marker = 0;
      const bool same = grasp >= 0 && f[0] == std::to_string(grasp);
      if (same) {
        ++step;
      } else {
        integer(f[0], "grasp", grasp + 1);
        ++grasp;
        step = 0;
        m.grasps.emplace_back();
        m.grasps.back().point = {number(f[1], "grasp_x_mm") * 1e-3, number(f[2], "grasp_y_mm") * 1e-3};
      }
      integer(f[3], "step", step);
      GraspTrial& t = m.grasps.back();
      t.displacement.emplace_back(number(f[4], "disp_x_mm") * 1e-3, number(f[5], "disp_y_mm") * 1e-3,
                                  number(f[6], "disp_z_mm") * 1e-3);
      t.markers.emplace_back();
    } else {
      integer(f[0], "grasp", grasp);
      integer(f[3], "step", step);
    }
    GraspTrial& t = m.grasps.back();
    if (std::abs(number(f[1], "grasp_x_mm") * 1e-3 - t.point.x()) > 1e-9 ||
        std::abs(number(f[2], "grasp_y_mm") * 1e-3 - t.point.y()) > 1e-9)
      fail("grasp point differs from the grasp's first row");
    const Eigen::Vector3d d(number(f[4], "disp_x_mm") * 1e-3, number(f[5], "disp_y_mm") * 1e-3,
                            number(f[6], "disp_z_mm") * 1e-3);
    if ((d - t.displacement.back()).norm() > 1e-9) fail("displacement differs from the step's first row");
    integer(f[7], "marker", marker);
    if ((uv - m.layout[marker]).norm() > 1e-9) fail("marker flat-sheet coordinates differ from its rest row");
    t.markers.back().push_back(x);
    ++marker;
  }
  if (!header) {
    throw Error(source + ":" + std::to_string(std::max(in.line(), 1)) +
                ": no column header: not a phantom measurement file");
  }
  if (m.layout.empty()) fail("no rest rows");
  if (m.grasps.empty()) fail("no grasp rows");
  if (marker != static_cast<int>(m.layout.size())) fail("the last step is missing markers");
  return m;
}

void CheckAgainstScene(const PhantomMeasurements& m, const Scene& scene) {
  const std::string source = m.source.empty() ? "phantom measurements" : m.source;
  if (m.metadata.scene != scene.name) {
    throw Error(source + ": metadata 'scene': the measurements were made for scene '" + m.metadata.scene +
                "', expected '" + scene.name + "' (pass the matching --scene)");
  }
  const double d = (scene.workspace.max - scene.workspace.min).norm();
  const Box near{(scene.workspace.min.array() - d).matrix(), (scene.workspace.max.array() + d).matrix()};
  const std::string dmm = std::to_string(static_cast<long long>(std::ceil(d * 1e3)));
  const double slack = 1e-6;  // m: rounding of the file's 0.1 um
  auto on_fat = [&](const Eigen::Vector2d& p) {
    return p.x() >= scene.fat.x_min - slack && p.x() <= scene.fat.x_max + slack &&
           p.y() >= scene.fat.y_min - slack && p.y() <= scene.fat.y_max + slack;
  };
  auto mm = [](const Eigen::Vector2d& p) { return "(" + Mm(p.x()) + ", " + Mm(p.y()) + ") mm"; };
  for (size_t i = 0; i < m.layout.size(); ++i) {
    if (!on_fat(m.layout[i])) {
      throw Error(source + ": marker " + std::to_string(i) + ": columns 'marker_x_mm', 'marker_y_mm': " +
                  mm(m.layout[i]) + " is off the scene's fat (expected a point of its x and y ranges)");
    }
  }
  auto check_position = [&](const Eigen::Vector3d& x, const std::string& where) {
    if (!near.Contains(x)) {
      throw Error(source + ": " + where + ": columns 'x_mm', 'y_mm', 'z_mm': expected a position within " +
                  dmm + " mm (the workspace's diagonal) of the scene's workspace");
    }
  };
  for (size_t i = 0; i < m.rest.size(); ++i) check_position(m.rest[i], "rest marker " + std::to_string(i));
  for (size_t g = 0; g < m.grasps.size(); ++g) {
    const GraspTrial& t = m.grasps[g];
    const std::string grasp = "grasp " + std::to_string(g);
    if (!on_fat(t.point)) {
      throw Error(source + ": " + grasp + ": columns 'grasp_x_mm', 'grasp_y_mm': " + mm(t.point) +
                  " is off the scene's fat (expected a point of its x and y ranges)");
    }
    for (size_t k = 0; k < t.displacement.size(); ++k) {
      const std::string step = grasp + " step " + std::to_string(k);
      if (t.displacement[k].norm() > d) {
        throw Error(source + ": " + step + ": columns 'disp_x_mm', 'disp_y_mm', 'disp_z_mm': a displacement of " +
                    Mm(t.displacement[k].norm()) + " mm, expected at most " + dmm +
                    " mm (the scene's workspace diagonal)");
      }
      if (k >= t.markers.size()) continue;  // a protocol to replay carries no markers yet
      for (size_t i = 0; i < t.markers[k].size(); ++i) check_position(t.markers[k][i], step + " marker " + std::to_string(i));
    }
  }
}

}  // namespace rb

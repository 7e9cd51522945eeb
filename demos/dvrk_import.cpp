#include "retractbench/demos/dvrk_import.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "retractbench/common/atomic_file.h"
#include "retractbench/common/csv.h"
#include "retractbench/common/error.h"
#include "retractbench/common/yaml_map.h"
#include "retractbench/demos/psm_kinematics.h"
#include "retractbench/common/validate.h"

namespace rb {

bool DvrkImportOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "step_s", step_s, 0.0, 10.0) &&
         valid::InRange(why, "jaw_closed", jaw_closed, -6.3, 6.3);
}
namespace {

std::string Mm(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f) mm", p.x() * 1e3, p.y() * 1e3, p.z() * 1e3);
  return buf;
}

}  // namespace

Registration ParseRegistration(const std::string& yaml_text, const std::string& source) {
  const YamlMap y = YamlMap::Parse(yaml_text, source);
  Registration r;
  const std::vector<double> m = y.Numbers("rotation");
  if (m.size() != 9) {
    throw Error(y.Where("rotation") + ": expected 9 numbers (a 3x3 rotation, row-major), got " +
                std::to_string(m.size()));
  }
  for (int i = 0; i < 9; ++i) r.rotation(i / 3, i % 3) = m[i];
  const double orthonormality = (r.rotation.transpose() * r.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality > 1e-6 || r.rotation.determinant() < 0) {
    throw Error(y.Where("rotation") + ": expected a proper rotation (orthonormal rows, determinant +1)");
  }
  r.translation = y.Vector3("translation_mm") * 1e-3;
  const std::string units = y.String("position_units");
  if (units == "m") {
    r.position_scale = 1;
  } else if (units == "mm") {
    r.position_scale = 1e-3;
  } else {
    throw Error(y.Where("position_units") + ": expected m or mm, got \"" + units + "\"");
  }
  y.RejectUnknownKeys();
  return r;
}

Registration LoadRegistration(const std::filesystem::path& path) {
  return ParseRegistration(ReadFile(path), path.string());
}

DvrkRecording ParseDvrkCsv(const std::string& text, const std::string& source,
                           const Registration& registration) {
  static const std::vector<std::string> kTip = {"time", "x", "y", "z", "jaw"};
  static const std::vector<std::string> kJoints = {"time", "q1", "q2", "q3", "q4", "q5", "q6", "jaw"};
  DvrkRecording rec;
  CsvReader in(text, source);
  const std::vector<std::string>* header = nullptr;
  while (in.Next()) {
    if (in.comment()) continue;
    const std::string where = in.Where();
    const std::vector<std::string>& f = in.fields();
    if (!header) {
      if (f == kTip) {
        header = &kTip;
      } else if (f == kJoints) {
        header = &kJoints;
        rec.joints = true;
      } else {
        throw Error(where + ": expected the header \"time,x,y,z,jaw\" (tip positions) or "
                    "\"time,q1,q2,q3,q4,q5,q6,jaw\" (joint values), got \"" + in.text() + "\"");
      }
      in.SetColumnNames(*header);
      continue;
    }
    in.ExpectFields(header->size());
    std::vector<double> v;
    for (std::size_t i = 0; i < f.size(); ++i) v.push_back(in.Number(i));
    if (!rec.time.empty() && !(v[0] > rec.time.back())) {
      throw Error(where + ": time " + f[0] + " s does not increase (previous " +
                  std::to_string(rec.time.back()) + " s)");
    }
    Eigen::Vector3d p_base;
    if (rec.joints) {
      const PsmJoints q = {v[1], v[2], v[3], v[4], v[5], v[6]};
      p_base = PsmForwardKinematics(q).translation();
    } else {
      p_base = Eigen::Vector3d(v[1], v[2], v[3]) * registration.position_scale;
    }
    rec.time.push_back(v[0]);
    rec.tip.push_back(registration.rotation * p_base + registration.translation);
    rec.jaw.push_back(v.back());
  }
  if (!header) throw Error(source + ": empty (expected a header line and samples)");
  if (rec.time.size() < 2) throw Error(source + ": expected at least two samples");
  return rec;
}

DvrkRecording ReadDvrkCsv(const std::filesystem::path& path, const Registration& registration) {
  return ParseDvrkCsv(ReadFile(path), path.string(), registration);
}

std::vector<Eigen::Vector3d> Resample(const DvrkRecording& rec, double dt) {
  if (!(dt > 0)) throw Error("resampling: the step must be > 0 s");
  std::vector<Eigen::Vector3d> out;
  std::size_t i = 0;
  const double t0 = rec.time.front();
  for (long k = 0;; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    if (t > rec.time.back()) break;
    while (i + 2 < rec.time.size() && rec.time[i + 1] < t) ++i;
    const double span = rec.time[i + 1] - rec.time[i];
    const double w = std::clamp((t - rec.time[i]) / span, 0.0, 1.0);
    out.push_back((1 - w) * rec.tip[i] + w * rec.tip[i + 1]);
  }
  return out;
}

DvrkImportResult ImportDvrk(RetractionTask& task, const DvrkRecording& rec, const DvrkImportOptions& options) {
  CheckValid(options, "dVRK import");
  DvrkImportResult r;
  r.samples = static_cast<int>(rec.time.size());
  r.duration_s = rec.time.back() - rec.time.front();
  r.step_s = options.step_s > 0 ? options.step_s : task.tissue().step_duration();
  if (!task.Allowed(rec.tip.front())) {
    throw Error("dVRK import: the recording starts at " + Mm(rec.tip.front()) + " in the scene frame, " +
                "outside the workspace or inside kidney or tumour (check the registration)");
  }
  for (std::size_t i = 0; i < rec.jaw.size(); ++i) {
    if (rec.jaw[i] < options.jaw_closed) {
      r.jaw_close_s = rec.time[i] - rec.time.front();
      break;
    }
  }
  r.episode = TrackTrajectory(task, Resample(rec, r.step_s), &r.track);
  if (r.track.first_grasp_step >= 0) r.grasp_s = r.track.first_grasp_step * r.step_s;
  return r;
}

nlohmann::json ToJson(const DvrkImportResult& r) {
  auto or_null = [](double v) { return v >= 0 ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"samples", r.samples},
          {"duration_s", r.duration_s},
          {"step_s", r.step_s},
          {"steps", r.track.steps},
          {"success", r.track.success},
          {"truncated", r.track.truncated},
          {"unused_samples", r.track.unused_samples},
          {"max_deviation_mm", r.track.max_deviation * 1e3},
          {"max_axis_deviation_mm", r.track.max_axis_deviation * 1e3},
          {"max_axis_speed_mm_per_step", r.track.max_axis_speed * 1e3},
          {"jaw_close_s", or_null(r.jaw_close_s)},
          {"grasp_s", or_null(r.grasp_s)}};
}

}  // namespace rb

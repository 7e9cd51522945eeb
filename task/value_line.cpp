#include "retractbench/task/value_line.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"
#include "retractbench/task/network_io.h"
#include "retractbench/task/retraction_environment.h"

namespace rb {

bool ValueLineOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "points", points, 2, 10000);
}

std::vector<ValueLinePoint> ComputeValueLine(const ValueHeads& heads, const Scene& scene,
                                             const Eigen::Vector3d& from, const ValueLineOptions& o) {
  CheckValid(o, "value line");
  NetworkIo io;
  try {
    io = NetworkIo::Of(heads.policy());
  } catch (const Error& e) {
    throw Error(std::string("value line: ") + e.what());
  }
  const double step = scene.task.step;
  std::vector<ValueLinePoint> line;
  for (int i = 0; i < o.points; ++i) {
    ValueLinePoint p;
    p.fraction = static_cast<double>(i) / (o.points - 1);
    p.tip = from + p.fraction * (scene.target - from);
    p.to_target = (scene.target - p.tip).norm();
    const std::vector<double> obs = io.Observation(TaskStateAt(scene, p.tip, true));
    p.values = heads.Values(obs);
    const std::vector<double> probs = heads.policy().Probabilities(obs);
    p.axis_probabilities = io.AxisProbabilities(probs);
    if (io.joint) p.joint_probabilities = probs;
    p.entropy = io.Entropy(probs);
    for (int b = 0; b < 3; ++b) {
      for (int k = 0; k < 3; ++k) p.expected_move[b] += p.axis_probabilities[3 * b + k] * BetaOfBranchIndex(k) * step;
    }
    const Eigen::Vector3d goal = scene.target - p.tip;
    const double norm = p.expected_move.norm() * goal.norm();
    p.cos_to_target = p.expected_move.norm() > 0.01 * step && norm > 0 ? p.expected_move.dot(goal) / norm
                                                                       : std::numeric_limits<double>::quiet_NaN();
    line.push_back(std::move(p));
  }
  return line;
}

std::string ValueLineCsvHeader(const ValueHeads& heads) {
  std::string h = "checkpoint_step,fraction,x_mm,y_mm,z_mm,to_target_mm";
  for (const std::string& s : heads.signal_names()) h += ",V_" + s;
  for (const char* axis : {"x", "y", "z"}) {
    for (const char* beta : {"0", "m", "p"}) h += std::string(",p") + axis + "_" + beta;
  }
  if (NetworkIo::Of(heads.policy()).joint) {
    for (int k = 0; k < 27; ++k) h += ",pj_" + std::to_string(k);
  }
  return h + ",entropy,dx_mm,dy_mm,dz_mm,cos_to_target\n";
}

std::string ValueLineCsvRows(std::int64_t step, const std::vector<ValueLinePoint>& line) {
  std::ostringstream out;
  out.precision(9);
  for (const ValueLinePoint& p : line) {
    const Eigen::Vector3d x = p.tip * 1e3, d = p.expected_move * 1e3;
    out << step << ',' << p.fraction << ',' << x.x() << ',' << x.y() << ',' << x.z() << ','
        << p.to_target * 1e3;
    for (double v : p.values) out << ',' << v;
    for (double v : p.axis_probabilities) out << ',' << v;
    for (double v : p.joint_probabilities) out << ',' << v;
    out << ',' << p.entropy << ',' << d.x() << ',' << d.y() << ',' << d.z() << ',';
    if (std::isfinite(p.cos_to_target)) out << p.cos_to_target;
    out << '\n';
  }
  return out.str();
}

}  // namespace rb

#include <cmath>
#include <cstdio>
#include <sstream>

#include "retractbench/calibrate/calibrate.h"

namespace rb {

nlohmann::json CalibrationReportJson(const CalibrationReport& r) {
  nlohmann::json j = {{"backend", r.backend},
                      {"rmse_before_mm", r.before.overall_mm},
                      {"rmse_after_mm", r.after.overall_mm},
                      {"rest_rmse_before_mm", r.before.rest_mm},
                      {"rest_rmse_after_mm", r.after.rest_mm},
                      {"per_grasp_rmse_before_mm", r.before.per_grasp_mm},
                      {"per_grasp_rmse_after_mm", r.after.per_grasp_mm},
                      {"iterations", r.iterations},
                      {"simulations", r.simulations},
                      {"grid_evaluations", r.grid_evaluations},
                      {"search_evaluations", r.search_evaluations},
                      {"seconds", r.seconds},
                      {"termination", r.termination},
                      {"substeps", r.substeps}};
  nlohmann::json params = nlohmann::json::object(), before = nlohmann::json::object(),
                 sd = nlohmann::json::object();
  for (const FittedParameter& p : r.parameters) {
    params[p.name] = p.after;
    before[p.name] = p.before;
    sd[p.name] = std::isfinite(p.std_dev) ? nlohmann::json(p.std_dev) : nlohmann::json(nullptr);
  }
  nlohmann::json stages = nlohmann::json::array();
  for (const StageReport& s : r.stages)
    stages.push_back({{"name", s.name}, {"simulations", s.simulations}, {"cost_before", s.cost_before},
                      {"cost_after", s.cost_after}, {"rmse_after_mm", s.rmse_after_mm}, {"share_of_gain", s.share}});
  j["stages"] = stages;
  j["start_cost"] = r.start_cost;
  j["fitted_cost"] = r.fitted_cost;
  j["ceres"] = {{"iterations", r.iterations},
                {"successful_steps", r.lm_successful_steps},
                {"unsuccessful_steps", r.lm_unsuccessful_steps},
                {"initial_cost", r.lm_initial_cost},
                {"final_cost", r.lm_final_cost},
                {"termination", r.termination}};
  nlohmann::json names = nlohmann::json::array();
  for (const FittedParameter& p : r.parameters) names.push_back(p.name);
  j["covariance"] = {{"of", "ln(value)"}, {"names", names},
                     {"matrix", r.covariance.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.covariance)}};
  j["replay"] = {{"hold_steps", r.replay.hold_steps},
                 {"equilibrium_speed_mm_s", r.replay.equilibrium_speed_mm_s},
                 {"quiet_steps", r.replay.quiet_steps},
                 {"max_hold_steps", r.replay.max_hold_steps}};
  j["hold"] = {{"readings", r.hold.readings},
               {"capped", r.hold.capped},
               {"held_steps", r.hold.held_steps},
               {"max_final_speed_mm_s", r.hold.max_final_speed_mm_s}};
  j["parameters"] = params;
  j["parameters_before"] = before;
  j["std_dev"] = sd;
  return j;
}

namespace {

std::string Num(double v, const char* format) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

std::string DescribeReplay(const ReplayOptions& r) {
  if (!r.equilibrium()) return "hold " + std::to_string(r.hold_steps) + " steps";
  return "equilibrium hold: nodes < " + Num(r.equilibrium_speed_mm_s, "%g") + " mm/s for " +
         std::to_string(r.quiet_steps) + " steps, " + std::to_string(r.hold_steps) + "-" +
         std::to_string(r.max_hold_steps) + " steps";
}

std::string CalibrationSummary(const CalibrationReport& r) {
  std::ostringstream o;
  o << "marker RMSE " << Num(r.before.overall_mm, "%.2f") << " -> " << Num(r.after.overall_mm, "%.2f")
    << " mm; cost " << Num(r.start_cost, "%.1f") << " -> " << Num(r.fitted_cost, "%.1f");
  if (r.replay.equilibrium())
    o << " (" << r.hold.capped << " of " << r.hold.readings << " holds capped)";
  for (const StageReport& s : r.stages) {
    o << "; " << (s.name == "levenberg-marquardt" ? "Ceres LM " + std::to_string(r.iterations) + " iterations (" +
                                                        std::to_string(r.lm_successful_steps) + " successful), "
                                                  : s.name + " ")
      << s.simulations << " simulations, cost " << Num(s.cost_before, "%.1f") << " -> " << Num(s.cost_after, "%.1f")
      << " (" << Num(100 * s.share, "%.0f") << " % of the gain)";
  }
  o << "; " << r.termination;
  // Standard deviations and correlations of ln(value) from ceres::Covariance.
  if (r.covariance.empty()) {
    o << "; covariance rank deficient";
  } else {
    o << "; sd of ln(value):";
    for (size_t i = 0; i < r.parameters.size(); ++i)
      o << (i ? ", " : " ") << r.parameters[i].name << " " << Num(std::sqrt(r.covariance[i][i]), "%.3g");
    o << "; correlations:";
    for (size_t i = 0; i < r.parameters.size(); ++i)
      for (size_t k = i + 1; k < r.parameters.size(); ++k) {
        const double d = std::sqrt(r.covariance[i][i] * r.covariance[k][k]);
        o << " " << r.parameters[i].name << "/" << r.parameters[k].name << " "
          << Num(d > 0 ? r.covariance[i][k] / d : 0.0, "%.2f");
      }
  }
  return o.str();
}

}  // namespace rb

#include <cmath>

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
  j["parameters"] = params;
  j["parameters_before"] = before;
  j["std_dev"] = sd;
  return j;
}

}  // namespace rb

#include "retractbench/calibrate/calibrate.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

ReplayOptions EquilibriumReplay() {
  ReplayOptions r;
  r.hold_steps = 60;
  r.equilibrium_speed_mm_s = 0.01;
  r.quiet_steps = 3;
  r.max_hold_steps = 3000;
  return r;
}

bool CalibrationOptions::IsValid(std::string* why) const {
  std::string inner;
  if (!replay.IsValid(&inner)) {
    *why = "replay." + inner;
    return false;
  }
  return valid::That(why, relative_step > 0 && relative_step < 1, "relative_step",
                     "a number in (0, 1), got " + valid::Shown(relative_step)) &&
         valid::Positive(why, "huber_mm", huber_mm, 1000.0) &&
         valid::InRange(why, "occlusion_mm", occlusion_mm, 0.0, 1000.0) &&
         valid::InRange(why, "grid_levels", grid_levels, 0, 20) &&
         valid::That(why, grid_spacing > 1 && grid_spacing <= 1000, "grid_spacing",
                     "a factor in (1, 1000], got " + valid::Shown(grid_spacing)) &&
         valid::That(why, search_min_step > 1 && search_min_step <= search_step && search_step <= 1000,
                     "search_min_step", "1 < search_min_step <= search_step <= 1000, got " +
                         valid::Shown(search_min_step) + " and " + valid::Shown(search_step)) &&
         valid::InRange(why, "search_evaluations", search_evaluations, 0, 1'000'000) &&
         valid::InRange(why, "seed_hold_steps", seed_hold_steps, 0, 100000) &&
         valid::InRange(why, "max_cpu_seconds", max_cpu_seconds, 0.0, 1e7) &&
         valid::InRange(why, "max_iterations", max_iterations, 0, 1'000'000) &&
         valid::Positive(why, "function_tolerance", function_tolerance, 1.0) &&
         valid::That(why, fit_floor > 0 && fit_floor < 1, "fit_floor",
                     "a number in (0, 1), got " + valid::Shown(fit_floor));
}
namespace {

// The log-scaled coordinate of each fitted parameter: p = 1 + ln(value / lo), value in [lo, hi].
struct Scaling {
  std::vector<std::string> names;
  std::vector<double> lo, hi;
  double Value(int i, double p) const {
    return std::clamp(lo[i] * std::exp(p - 1), lo[i], hi[i]);  // FD steps may leave the bounds
  }
  double Coordinate(int i, double v) const { return 1 + std::log(std::clamp(v, lo[i], hi[i]) / lo[i]); }
};

// The substeps a backend's refusal asks for ("... expected substeps >= N", the Simbody stability
// check), or 0 if the error is about something else.
int SubstepsNeeded(const Error& e) {
  const std::string what = e.what();
  const std::string key = "expected substeps >= ";
  const size_t at = what.find(key);
  return at == std::string::npos ? 0 : std::stoi(what.substr(at + key.size()));
}

// One simulation per distinct parameter vector: every marker's residual block asks for the same
// points (x, and x +- h e_j for its Jacobian), so results are cached by the exact bits of p.
class ProtocolSimulator {
 public:
  ProtocolSimulator(std::string backend, const Scene& scene, Parameters base, Scaling scaling,
                    const PhantomMeasurements& m, ReplayOptions replay)
      : backend_(std::move(backend)), scene_(scene), base_(std::move(base)),
        scaling_(std::move(scaling)), m_(m), replay_(replay) {}

  // nullptr if the backend refuses these values (e.g. too few substeps for a stiffness).
  const MarkerPositions* Positions(const double* p) {
    std::vector<double> key(p, p + scaling_.names.size());
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second.get();
    // One LM iteration needs 2n + 2 points; keeping several lets the covariance at the end reuse
    // the last accepted point's difference points.
    if (cache_.size() > 256) cache_.clear();
    Parameters params = base_;
    for (size_t i = 0; i < key.size(); ++i) params.Set(scaling_.names[i], scaling_.Value(i, key[i]));
    std::unique_ptr<MarkerPositions> result;
    for (int attempt = 0; attempt < 2 && !result; ++attempt) {
      try {
        result = std::make_unique<MarkerPositions>(SimulateProtocol(backend_, scene_, params, m_, replay_));
      } catch (const Error& e) {
        // A backend that refuses too few substeps for a stiffness says how many it needs.
        const int needed = SubstepsNeeded(e);
        if (!auto_substeps_ || needed == 0) break;
        params.Set("substeps", needed);
        max_substeps_ = std::max(max_substeps_, needed);
      }
    }
    ++simulations_;
    return (cache_[key] = std::move(result)).get();
  }
  int simulations() const { return simulations_; }
  void set_auto_substeps(bool on) { auto_substeps_ = on; }
  int max_substeps() const { return max_substeps_; }

 private:
  std::string backend_;
  const Scene& scene_;
  Parameters base_;
  Scaling scaling_;
  const PhantomMeasurements& m_;
  ReplayOptions replay_;
  std::map<std::vector<double>, std::unique_ptr<MarkerPositions>> cache_;
  int simulations_ = 0;
  bool auto_substeps_ = false;
  int max_substeps_ = 0;
};

struct MarkerResidual {
  ProtocolSimulator* simulator;
  int index;                 // into MarkerPositions
  Eigen::Vector3d measured;  // m
  bool operator()(double const* const* p, double* r) const {
    const MarkerPositions* x = simulator->Positions(p[0]);
    if (!x) return false;
    const Eigen::Vector3d e = ((*x)[index] - measured) * 1e3;  // mm
    for (int c = 0; c < 3; ++c) r[c] = e[c];
    return true;
  }
};

bool HasParameter(const Parameters& p, const std::string& name) {
  return std::any_of(p.specs().begin(), p.specs().end(), [&](const ParameterSpec& s) { return s.name == name; });
}

// Stops Levenberg-Marquardt (keeping its best point) once the process has used `limit` seconds
// of CPU time: the fit's budget, whatever the machine's load.
class CpuBudget : public ceres::IterationCallback {
 public:
  explicit CpuBudget(double limit) : limit_(limit) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    if (limit_ > 0 && CpuSeconds() > limit_) {
      hit_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  static double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
  bool hit() const { return hit_; }

 private:
  double limit_;
  bool hit_ = false;
};

// The robust cost Ceres minimises, 1/2 sum_i rho(|e_i|^2), of a simulation (+inf if it failed).
double Cost(const MarkerPositions* x, const MarkerPositions& measured, const std::vector<char>& visible,
            const ceres::LossFunction& loss) {
  if (!x) return std::numeric_limits<double>::infinity();
  double cost = 0;
  for (size_t i = 0; i < measured.size(); ++i) {
    if (!visible[i]) continue;
    double rho[3];
    loss.Evaluate(((*x)[i] - measured[i]).squaredNorm() * 1e6, rho);  // mm^2
    cost += 0.5 * rho[0];
  }
  return cost;
}

// Compass (coordinate pattern) search on the log coordinates within [lower, upper]: try +-step
// along each coordinate in turn, move on improvement, halve the step when none improves, stop
// below min_step. Derivative-free, so it crosses the kinks a position-based or penalty-contact
// rollout puts in the cost, where Levenberg-Marquardt's central differences see a wall; it
// brings LM into the basin it then polishes. Returns the evaluations made.
int CompassSearch(const std::function<double(const std::vector<double>&)>& cost,
                  const std::vector<double>& lower, const std::vector<double>& upper,
                  double step, double min_step, int max_evaluations, std::vector<double>* p,
                  double* best) {
  int evaluations = 0;
  *best = cost(*p);
  ++evaluations;
  while (step >= min_step && evaluations < max_evaluations) {
    bool improved = false;
    for (size_t i = 0; i < p->size() && evaluations < max_evaluations; ++i) {
      for (double sign : {+1.0, -1.0}) {
        std::vector<double> trial = *p;
        trial[i] = std::clamp(trial[i] + sign * step, lower[i], upper[i]);
        if (trial[i] == (*p)[i]) continue;
        const double c = cost(trial);
        ++evaluations;
        if (c < *best) {
          *best = c;
          *p = trial;
          improved = true;
          break;
        }
      }
    }
    if (!improved) step *= 0.5;
  }
  return evaluations;
}

// A coarse grid on the log coordinates: `levels` points per parameter, `spacing` apart and
// centred on *p (clamped to the bounds), every combination evaluated in a fixed order; *p becomes
// the best. The calibration cost has several basins (a different membrane / bending balance can
// fit nearly as well); the grid picks the one the local searches then refine.
int GridSearch(const std::function<double(const std::vector<double>&)>& cost,
               const std::vector<double>& lower, const std::vector<double>& upper, int levels,
               double spacing, std::vector<double>* p, double* best) {
  const std::vector<double> centre = *p;
  const size_t n = centre.size();
  size_t combinations = 1;
  for (size_t i = 0; i < n; ++i) combinations *= levels;
  *best = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < combinations; ++k) {
    std::vector<double> q(n);
    size_t rest = k;
    for (size_t i = 0; i < n; ++i) {
      const int level = static_cast<int>(rest % levels);
      rest /= levels;
      q[i] = std::clamp(centre[i] + (level - 0.5 * (levels - 1)) * spacing, lower[i], upper[i]);
    }
    const double c = cost(q);
    if (c < *best) {
      *best = c;
      *p = q;
    }
  }
  return static_cast<int>(combinations);
}

}  // namespace

MarkerPositions SimulateProtocol(const std::string& backend, const Scene& scene,
                                 const Parameters& parameters, const PhantomMeasurements& protocol,
                                 const ReplayOptions& options, HoldStats* stats) {
  std::unique_ptr<TissueBackend> tissue = MakeBackend(backend, scene, parameters);
  return ReplayProtocol(*tissue, scene, protocol, options, nullptr, stats);
}

CalibrationReport Calibrate(const std::string& backend, const Scene& scene, const Parameters& start,
                            const PhantomMeasurements& m, const CalibrationOptions& options,
                            Parameters* fitted) {
  CheckValid(options, "calibrate");
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = CpuBudget::CpuSeconds();
  Scaling scaling;
  for (const ParameterSpec& s : start.specs())
    if (options.names.empty() ? s.calibrated
                              : std::find(options.names.begin(), options.names.end(), s.name) != options.names.end()) {
      if (s.integer) throw Error("calibrate: parameter '" + s.name + "' is an integer and cannot be fitted");
      // Fitted on a log scale: the spec must bound it within [0, upper], upper > 0.
      if (!(s.lower >= 0 && s.upper > 0 && s.upper > s.lower && std::isfinite(s.upper)))
        throw Error("calibrate: parameter '" + s.name + "' of backend '" + backend + "' has bounds [" +
                    valid::Shown(s.lower) + ", " + valid::Shown(s.upper) +
                    "]; expected 0 <= lower < upper (finite) to fit it on a log scale");
      scaling.names.push_back(s.name);
      scaling.lo.push_back(s.lower > 0 ? s.lower : options.fit_floor * s.upper);
      scaling.hi.push_back(s.upper);
    }
  if (scaling.names.empty()) throw Error("calibrate: backend '" + backend + "' has no parameter to fit");
  const int n = static_cast<int>(scaling.names.size());
  std::vector<double> p(n);
  for (int i = 0; i < n; ++i) p[i] = scaling.Coordinate(i, start.Get(scaling.names[i]));

  ProtocolSimulator simulator(backend, scene, start, scaling, m, options.replay);
  simulator.set_auto_substeps(options.auto_substeps);
  const MarkerPositions measured = MeasuredPositions(m);
  const std::vector<char> visible = VisibleMarkers(m, options.occlusion_mm);
  CalibrationReport report;
  report.backend = backend;
  const MarkerPositions* first = simulator.Positions(p.data());
  if (!first) {
    SimulateProtocol(backend, scene, start, m, options.replay);  // rethrows the backend's reason
    throw Error("calibrate: the start parameters cannot be simulated");
  }
  report.before = CompareMarkers(m, *first, visible);
  const std::string source = m.source.empty() ? "the measurements" : m.source;
  if (!std::isfinite(report.before.overall_mm)) {
    throw Error("calibrate: the marker RMSE of the start parameters against " + source +
                " is not finite (expected finite marker positions)");
  }

  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // one shared loss
  ceres::Problem problem(problem_options);
  ceres::HuberLoss huber(options.huber_mm);
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = options.relative_step;
  int residual_blocks = 0;
  for (size_t i = 0; i < measured.size(); ++i) {
    if (!visible[i]) continue;
    ++residual_blocks;
    // Ceres's API: the problem takes ownership of cost functions created with `new`, and the cost
    // function of its functor (TAKE_OWNERSHIP).
    auto* cost = new ceres::DynamicNumericDiffCostFunction<MarkerResidual, ceres::CENTRAL>(
        new MarkerResidual{&simulator, static_cast<int>(i), measured[i]}, ceres::TAKE_OWNERSHIP, nd);
    cost->AddParameterBlock(n);
    cost->SetNumResiduals(3);
    problem.AddResidualBlock(cost, &huber, p.data());
  }
  std::vector<double> lower(n), upper(n);
  for (int i = 0; i < n; ++i) {
    // Keep the central-difference points inside the bounds: p +- relative_step * p.
    lower[i] = 1.0 / (1 - options.relative_step);
    upper[i] = scaling.Coordinate(i, scaling.hi[i]) / (1 + options.relative_step);
    problem.SetParameterLowerBound(p.data(), i, lower[i]);
    problem.SetParameterUpperBound(p.data(), i, upper[i]);
    p[i] = std::clamp(p[i], lower[i], upper[i]);
  }
  const auto cost = [&](const std::vector<double>& q) {
    return Cost(simulator.Positions(q.data()), measured, visible, huber);
  };
  const auto rmse = [&](const std::vector<double>& q) {
    const MarkerPositions* x = simulator.Positions(q.data());
    return x ? CompareMarkers(m, *x, visible).overall_mm : std::numeric_limits<double>::infinity();
  };
  report.start_cost = cost(p);
  // The seed stages may run on a cheaper replay (seed_replay); each stage's gain is measured on
  // the fit's own cost, so the gains add up to the whole fit's.
  const bool same_replay = !options.seed_on_fixed_hold || !options.replay.equilibrium();
  ReplayOptions seed_replay = options.replay;
  if (!same_replay) {
    seed_replay.equilibrium_speed_mm_s = 0;
    seed_replay.hold_steps = options.seed_hold_steps;
  }
  ProtocolSimulator seed_simulator(backend, scene, start, scaling, m, seed_replay);
  seed_simulator.set_auto_substeps(options.auto_substeps);
  ProtocolSimulator& seeder = same_replay ? simulator : seed_simulator;
  const auto seed_cost = [&](const std::vector<double>& q) {
    return Cost(seeder.Positions(q.data()), measured, visible, huber);
  };
  const auto simulations = [&] { return simulator.simulations() + (same_replay ? 0 : seed_simulator.simulations()); };
  auto stage = [&](const std::string& name, int simulations_before, double before, const std::vector<double>& from) {
    // A seed chosen on the cheaper replay that is worse on the fit's cost is not taken.
    if (!(cost(p) <= before)) p = from;
    report.stages.push_back({name, simulations() - simulations_before, before, cost(p), rmse(p), 0});
  };
  if (options.grid_levels > 1) {
    const double before = cost(p);
    const std::vector<double> from = p;
    const int sims = simulations();
    double best = 0;
    report.grid_evaluations = GridSearch(seed_cost, lower, upper, options.grid_levels,
                                         std::log(options.grid_spacing), &p, &best);
    stage("grid", sims, before, from);
  }
  if (options.search_evaluations > 0) {
    const double before = cost(p);
    const std::vector<double> from = p;
    const int sims = simulations();
    double best = 0;
    report.search_evaluations = CompassSearch(seed_cost, lower, upper, std::log(options.search_step),
                                              std::log(options.search_min_step),
                                              options.search_evaluations, &p, &best);
    stage("compass", sims, before, from);
  }
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;  // bounds need a trust-region minimiser
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.num_threads = 1;  // the residual blocks share one cached simulator
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.parameter_tolerance = 1e-4;
  // No projected line search along LM's step (Ceres runs one whenever a problem has bounds): it
  // evaluates the full Jacobian at every trial, 2n simulations each, and tripled the cost of a
  // fit's LM stage. Without it Ceres's Plus clips the step to the bounds.
  so.max_num_line_search_step_size_iterations = 0;
  CpuBudget budget(options.max_cpu_seconds > 0 ? cpu0 + options.max_cpu_seconds : 0);
  so.callbacks.push_back(&budget);
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  const int before_lm = simulations();
  const double lm_before = cost(p);
  if (options.max_iterations > 0) {
    ceres::Solve(so, &problem, &summary);
    report.iterations = static_cast<int>(summary.iterations.size()) - 1;
    report.termination = budget.hit() ? "CPU budget of " + std::to_string(static_cast<int>(options.max_cpu_seconds)) +
                                            " s reached after " + std::to_string(summary.iterations.size() - 1) +
                                            " iterations (" + summary.message + ")"
                                      : summary.message;
    report.lm_initial_cost = summary.initial_cost;
    report.lm_final_cost = summary.final_cost;
    report.lm_successful_steps = summary.num_successful_steps;
    report.lm_unsuccessful_steps = summary.num_unsuccessful_steps;
    report.stages.push_back({"levenberg-marquardt", simulations() - before_lm, lm_before, cost(p), rmse(p), 0});
  } else {
    report.termination = "Levenberg-Marquardt skipped (max_iterations 0)";
    report.lm_initial_cost = report.lm_final_cost = lm_before;
  }

  *fitted = start;
  for (int i = 0; i < n; ++i) fitted->Set(scaling.names[i], scaling.Value(i, p[i]));
  if (!simulator.Positions(p.data())) throw Error("calibrate: the fitted parameters cannot be simulated");
  if (options.auto_substeps && HasParameter(*fitted, "substeps")) {
    // The fewest substeps the fitted stiffness is stable with: ask the backend with one, and
    // take the count its refusal names (a softer fit than the start needs fewer, a stiffer more).
    fitted->Set("substeps", 1);
    try {
      MakeBackend(backend, scene, *fitted);
    } catch (const Error& e) {
      const int needed = SubstepsNeeded(e);
      if (needed == 0) throw;
      fitted->Set("substeps", needed);
    }
  }
  report.substeps = HasParameter(*fitted, "substeps") ? fitted->GetInt("substeps") : 0;
  report.replay = options.replay;
  // "After" is the fitted set exactly as written (with its own substeps), simulated once more.
  const MarkerPositions after = SimulateProtocol(backend, scene, *fitted, m, options.replay, &report.hold);
  report.after = CompareMarkers(m, after, visible);
  report.fitted_cost = Cost(&after, measured, visible, huber);
  ++report.simulations;
  if (!std::isfinite(report.after.overall_mm) || !std::isfinite(report.fitted_cost)) {
    throw Error("calibrate: the fit against " + source + " ended with a non-finite marker RMSE or cost "
                "(no parameters written)");
  }
  const double gain = report.start_cost - report.fitted_cost;
  for (StageReport& st : report.stages)
    st.share = gain > 0 ? (st.cost_before - st.cost_after) / gain : 0;

  // Standard deviations: Ceres's covariance (J^T J)^-1 of p at the solution, scaled by the
  // residual variance (the residuals are in mm, not normalised by the noise), then mapped to
  // the value by the delta method (d value / d p = value). p = 1 + ln(value / lo), so the
  // covariance of p is that of ln(value).
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  co.min_reciprocal_condition_number = 1e-12;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{p.data(), p.data()}};
  std::vector<double> cov(n * n, std::numeric_limits<double>::quiet_NaN());
  const int dof = 3 * residual_blocks - n;
  const double variance = dof > 0 ? 2 * report.lm_final_cost / dof : 0;
  const bool have_cov = covariance.Compute(blocks, &problem) &&
                        covariance.GetCovarianceBlock(p.data(), p.data(), cov.data());
  if (have_cov) {
    report.covariance.assign(n, std::vector<double>(n));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) report.covariance[i][j] = cov[i * n + j] * variance;
  }
  for (int i = 0; i < n; ++i) {
    const double value = fitted->Get(scaling.names[i]);
    const double sd = have_cov ? value * std::sqrt(std::max(0.0, report.covariance[i][i]))
                               : std::numeric_limits<double>::quiet_NaN();
    report.parameters.push_back({scaling.names[i], start.Spec(scaling.names[i]).unit,
                                 start.Get(scaling.names[i]), value, sd});
  }
  report.simulations += simulations();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace rb

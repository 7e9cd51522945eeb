#include "retractbench/reports/learning_curves.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool CurveOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "bins", bins, 1, 100'000);
}
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> BinSeed(const std::vector<std::pair<std::int64_t, double>>& points,
                            std::int64_t total_steps, const CurveOptions& options,
                            std::int64_t covered_steps) {
  CheckValid(options, "learning curves");
  if (total_steps < 1) throw Error("learning curves: total steps must be >= 1");
  const int bins = options.bins;
  std::vector<double> sum(bins, 0.0);
  std::vector<int> count(bins, 0);
  for (const auto& [step, value] : points) {
    // Bin b holds steps in (b, b + 1] * total / bins: an episode ending exactly at the end of
    // training belongs to the last bin. Steps beyond the total (a run longer than planned)
    // go to the last bin too.
    std::int64_t b = step <= 0 ? 0 : (step * bins - 1) / total_steps;
    b = std::clamp<std::int64_t>(b, 0, bins - 1);
    sum[b] += value;
    ++count[b];
  }
  if (covered_steps < 0) covered_steps = total_steps;
  std::vector<double> out(bins, kNaN);
  for (int b = 0; b < bins; ++b) {
    if (static_cast<double>(b) * total_steps / bins >= static_cast<double>(covered_steps)) break;
    if (count[b] > 0) {
      out[b] = sum[b] / count[b];
    } else if (b > 0) {
      out[b] = out[b - 1];
    }
  }
  return out;
}

Curve AggregateSeeds(const std::vector<std::vector<double>>& per_seed, std::int64_t total_steps,
                     const CurveOptions& options) {
  CheckValid(options, "learning curves");
  Curve c;
  c.seeds = static_cast<int>(per_seed.size());
  const int bins = options.bins;
  for (const auto& s : per_seed) {
    if (static_cast<int>(s.size()) != bins) throw Error("learning curves: seed curves differ in length");
  }
  for (int b = 0; b < bins; ++b) {
    c.step.push_back((b + 0.5) * static_cast<double>(total_steps) / bins);
    double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    bool defined = !per_seed.empty();
    for (const auto& s : per_seed) {
      if (std::isnan(s[b])) defined = false;
      sum += s[b];
      lo = std::min(lo, s[b]);
      hi = std::max(hi, s[b]);
    }
    c.mean.push_back(defined ? sum / per_seed.size() : kNaN);
    c.min.push_back(defined ? lo : kNaN);
    c.max.push_back(defined ? hi : kNaN);
  }
  return c;
}

std::optional<double> FirstReach(const Curve& curve, double level) {
  for (size_t b = 0; b < curve.mean.size(); ++b) {
    if (curve.mean[b] >= level) return curve.step[b];  // NaN compares false
  }
  return std::nullopt;
}

std::optional<double> SeparationStep(const Curve& candidate, const Curve& baseline,
                                     double margin) {
  const size_t n = std::min(candidate.mean.size(), baseline.max.size());
  std::optional<double> since;
  for (size_t b = 0; b < n; ++b) {
    if (std::isnan(candidate.mean[b]) || std::isnan(baseline.max[b])) continue;
    if (candidate.mean[b] > baseline.max[b] + margin) {
      if (!since) since = candidate.step[b];
    } else {
      since.reset();
    }
  }
  return since;
}

}  // namespace rb

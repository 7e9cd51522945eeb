#include "retractbench/reports/bootstrap.h"

#include <algorithm>
#include <cmath>

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"
#include "retractbench/common/random.h"

namespace rb {

bool BootstrapOptions::IsValid(std::string* why) const {
  return valid::InRange(why, "resamples", resamples, 1, 100'000'000) &&
         valid::That(why, confidence > 0 && confidence < 1, "confidence",
                     "a number in (0, 1), got " + valid::Shown(confidence));
}
namespace {

// Type-7 quantile (linear interpolation between order statistics) of sorted values.
double Quantile(const std::vector<double>& sorted, double q) {
  const double h = (sorted.size() - 1) * q;
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - lo) * (sorted[hi] - sorted[lo]);
}

void Check(const std::vector<std::vector<double>>& groups, const BootstrapOptions& options) {
  if (groups.empty()) throw Error("bootstrap: no groups");
  CheckValid(options, "bootstrap");
  for (const auto& g : groups) {
    if (g.empty()) throw Error("bootstrap: empty group");
  }
}

double MeanOfAll(const std::vector<std::vector<double>>& groups) {
  double sum = 0;
  size_t count = 0;
  for (const auto& g : groups) {
    for (double v : g) sum += v;
    count += g.size();
  }
  return sum / count;
}

// One two-level resample's mean: groups with replacement, then values within each.
double ResampledMean(const std::vector<std::vector<double>>& groups, SplitMix64& rng) {
  double s = 0;
  size_t n = 0;
  for (size_t i = 0; i < groups.size(); ++i) {
    const std::vector<double>& g = groups[rng.Below(groups.size())];
    for (size_t j = 0; j < g.size(); ++j) s += g[rng.Below(g.size())];
    n += g.size();
  }
  return s / n;
}

Interval FromResamples(double estimate, std::vector<double> values, const BootstrapOptions& options) {
  std::sort(values.begin(), values.end());
  return {estimate, Quantile(values, (1 - options.confidence) / 2),
          Quantile(values, (1 + options.confidence) / 2)};
}

}  // namespace

Interval BootstrapMean(const std::vector<std::vector<double>>& groups,
                       const BootstrapOptions& options) {
  Check(groups, options);
  SplitMix64 rng(options.seed);
  std::vector<double> means(options.resamples);
  for (int r = 0; r < options.resamples; ++r) means[r] = ResampledMean(groups, rng);
  return FromResamples(MeanOfAll(groups), std::move(means), options);
}

Interval BootstrapDifference(const std::vector<std::vector<double>>& a,
                             const std::vector<std::vector<double>>& b,
                             const BootstrapOptions& options) {
  Check(a, options);
  Check(b, options);
  SplitMix64 rng(options.seed);
  std::vector<double> differences(options.resamples);
  for (int r = 0; r < options.resamples; ++r) {
    const double ma = ResampledMean(a, rng);
    differences[r] = ma - ResampledMean(b, rng);
  }
  return FromResamples(MeanOfAll(a) - MeanOfAll(b), std::move(differences), options);
}

}  // namespace rb

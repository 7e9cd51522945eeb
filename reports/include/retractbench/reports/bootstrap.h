#pragma once
// Percentile bootstrap for a mean over a two-level sample (seeds, then starts within a seed).
#include <string>
#include <cstdint>
#include <vector>

namespace rb {

struct BootstrapOptions {
  int resamples = 10000;
  std::uint64_t seed = 2021;  // fixed: the same data give the same interval on every machine
  double confidence = 0.95;

  bool IsValid(std::string* why) const;
};

struct Interval {
  double estimate = 0;  // mean of all values (every group weighted by its size)
  double low = 0, high = 0;
};

// Each resample draws groups (seeds) with replacement, then values (starts) with replacement
// within each drawn group, and takes the mean of everything drawn; the interval is the
// (1-c)/2 and (1+c)/2 quantiles (linear interpolation) of the resampled means. Deterministic:
// uses its own SplitMix64 and rejection sampling, not <random>'s distributions, whose output
// differs between standard libraries. Throws rb::Error for no groups or an empty group.
Interval BootstrapMean(const std::vector<std::vector<double>>& groups,
                       const BootstrapOptions& options);
// The same for the difference of two such means, mean(a) - mean(b) (a variant against its
// baseline): each resample draws a and b independently as above (they are separate trainings)
// and takes the difference; the interval is its quantiles. Throws as BootstrapMean.
Interval BootstrapDifference(const std::vector<std::vector<double>>& a,
                             const std::vector<std::vector<double>>& b,
                             const BootstrapOptions& options);

}  // namespace rb

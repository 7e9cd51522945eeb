#pragma once
// Learning curves (paper Fig. 4): each seed's normalised episode rewards averaged in equal bins
// of environment steps, then the mean, min and max across seeds per bin.
#include <string>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace rb {

struct CurveOptions {
  // Bins over [0, total steps]; 50 bins of a 4M-step run are 80k steps (32 episodes of 2500).
  int bins = 50;

  bool IsValid(std::string* why) const;
};

// One seed: the mean of the values of the episodes ending in each bin, (step, value) pairs in
// any order. A bin without episodes repeats the previous bin (the policy did not change its
// level, it just had longer episodes); bins before the first episode are NaN, and so are bins
// starting at or after `covered_steps` (default: all), the steps an unfinished run has
// reached, so a stopped seed is not drawn as if it had stayed at its last level.
std::vector<double> BinSeed(const std::vector<std::pair<std::int64_t, double>>& points,
                            std::int64_t total_steps, const CurveOptions& options,
                            std::int64_t covered_steps = -1);

struct Curve {
  std::vector<double> step;            // bin centres, (b + 0.5) * total / bins
  std::vector<double> mean, min, max;  // across seeds; NaN where any seed is NaN
  int seeds = 0;
};
// Aggregates equal-length BinSeed outputs.
Curve AggregateSeeds(const std::vector<std::vector<double>>& per_seed, std::int64_t total_steps,
                     const CurveOptions& options);

// The first bin centre at which the mean curve is >= level; nullopt if never.
std::optional<double> FirstReach(const Curve& curve, double level);

// The step at which `candidate` separates from `baseline`: the first bin centre s such that in
// every bin from s to the end (where both are defined) candidate's mean exceeds baseline's max
// across seeds by more than `margin`, i.e. the candidate's average clearly beats the baseline's
// best seed for the rest of training. nullopt if that does not hold even in the last bin.
std::optional<double> SeparationStep(const Curve& candidate, const Curve& baseline,
                                     double margin = 0);

}  // namespace rb

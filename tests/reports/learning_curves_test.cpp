#include "retractbench/reports/learning_curves.h"

#include <gtest/gtest.h>

#include <cmath>

#include "retractbench/reports/runs.h"

namespace rb {
namespace {

TEST(Normalisation, DividesByStrengthAndTheLongestEpisode) {
  RunRecord run;
  run.extrinsic_strength = 0.2;
  run.max_episode_steps = 2500;
  // A GAIL run logs the extrinsic sum times 0.2: raw return -1000 over 2500 steps -> -0.4.
  EXPECT_DOUBLE_EQ(run.NormalisedReward({2500, 2500, -200.0}), -0.4);
  run.extrinsic_strength = 1.0;
  // An episode that ends at step 1000 with return -900 scores -0.36: it stopped collecting
  // negative rewards, as the paper's cumulative reward counts it. (Per step it would be -0.9.)
  EXPECT_DOUBLE_EQ(run.NormalisedReward({5000, 1000, -900.0}), -0.36);
  // The paper's task: a success after 110 steps (60 approaching at about -0.56, 50 retracting)
  // beats holding the flap 30 mm from p_T for the whole episode.
  const double success = -(60 * 0.56 + 50 * 0.04), hold = -(100 * 0.56 + 2400 * 0.077);
  EXPECT_GT(run.NormalisedReward({0, 110, success}), run.NormalisedReward({0, 2500, hold}));
}

TEST(LearningCurves, BinsByStepAndCarriesEmptyBinsForward) {
  CurveOptions o;
  o.bins = 4;  // bins (0,25], (25,50], (50,75], (75,100]
  const std::vector<double> b = BinSeed({{30, -0.8}, {50, -0.6}, {100, -0.2}}, 100, o);
  ASSERT_EQ(b.size(), 4u);
  EXPECT_TRUE(std::isnan(b[0]));    // before the first episode
  EXPECT_DOUBLE_EQ(b[1], -0.7);     // mean of the two episodes ending in (25, 50]
  EXPECT_DOUBLE_EQ(b[2], -0.7);     // no episode: the previous bin
  EXPECT_DOUBLE_EQ(b[3], -0.2);     // the episode ending at the last step
}

TEST(LearningCurves, AnUnfinishedSeedStopsAtItsLastEpisode) {
  CurveOptions o;
  o.bins = 4;
  const std::vector<double> b = BinSeed({{10, -0.8}, {40, -0.6}}, 100, o, 40);
  EXPECT_DOUBLE_EQ(b[0], -0.8);
  EXPECT_DOUBLE_EQ(b[1], -0.6);
  EXPECT_TRUE(std::isnan(b[2]));  // (50, 75] starts after the run's last step
  EXPECT_TRUE(std::isnan(b[3]));
}

TEST(LearningCurves, AggregatesMeanMinMaxAcrossSeeds) {
  CurveOptions o;
  o.bins = 2;
  const Curve c = AggregateSeeds({{-0.9, -0.5}, {-0.7, -0.3}, {std::nan(""), -0.4}}, 1000, o);
  EXPECT_EQ(c.seeds, 3);
  EXPECT_DOUBLE_EQ(c.step[0], 250);
  EXPECT_DOUBLE_EQ(c.step[1], 750);
  EXPECT_TRUE(std::isnan(c.mean[0]));  // a seed without data: undefined, not a biased mean
  EXPECT_DOUBLE_EQ(c.mean[1], -0.4);
  EXPECT_DOUBLE_EQ(c.min[1], -0.5);
  EXPECT_DOUBLE_EQ(c.max[1], -0.3);
}

Curve Make(std::vector<double> mean, std::vector<double> max) {
  Curve c;
  for (size_t i = 0; i < mean.size(); ++i) c.step.push_back(100.0 * i + 50);
  c.mean = mean;
  c.min = mean;
  c.max = max;
  return c;
}

TEST(LearningCurves, FirstReachIsTheFirstBinAtOrAboveTheLevel) {
  const Curve c = Make({std::nan(""), -0.8, -0.5, -0.6, -0.2}, {-0.7, -0.7, -0.4, -0.5, -0.1});
  EXPECT_EQ(FirstReach(c, -0.5), 250.0);
  EXPECT_EQ(FirstReach(c, -0.3), 450.0);
  EXPECT_FALSE(FirstReach(c, -0.1).has_value());
}

TEST(LearningCurves, SeparationIsWhereTheMeanStaysAboveTheBaselineMax) {
  const Curve ppo = Make({-0.9, -0.85, -0.8, -0.7, -0.6, -0.5}, {-0.8, -0.8, -0.7, -0.6, -0.5, -0.4});
  // Above PPO's max at bin 1, falls back at bin 2, above from bin 3 on: separation at bin 3.
  const Curve gail = Make({-0.9, -0.7, -0.75, -0.5, -0.4, -0.3}, {});
  EXPECT_EQ(SeparationStep(gail, ppo), 350.0);
  // Touching the max is not above it.
  const Curve equal = Make({-0.9, -0.8, -0.7, -0.6, -0.5, -0.4}, {});
  EXPECT_FALSE(SeparationStep(equal, ppo).has_value());
  // Above until the last bin, then not: never separated for the rest of training.
  const Curve late = Make({-0.5, -0.5, -0.5, -0.5, -0.5, -0.45}, {});
  EXPECT_FALSE(SeparationStep(late, ppo).has_value());
  // Above from the start.
  const Curve always = Make({-0.1, -0.1, -0.1, -0.1, -0.1, -0.1}, {});
  EXPECT_EQ(SeparationStep(always, ppo), 50.0);
  // A margin asks for a clear lead: 0.05 still holds from bin 3 on, 0.15 never does.
  EXPECT_EQ(SeparationStep(gail, ppo, 0.05), 350.0);
  EXPECT_FALSE(SeparationStep(gail, ppo, 0.15).has_value());
}

}  // namespace
}  // namespace rb

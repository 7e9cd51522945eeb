#include <gtest/gtest.h>

#include <filesystem>

#include "retractbench/algorithms/bench.h"
#include "retractbench/algorithms/ppo.h"
#include "retractbench/algorithms/train.h"
#include "retractbench/common/error.h"
#include "retractbench/common/yaml_map.h"

namespace rb {
namespace {

using Eigen::VectorXd;

TEST(Gae, HandComputedTrajectory) {
  VectorXd r(3), v(3), a, g;
  r << 1, 0, 2;
  v << 0.5, 0.2, -0.1;
  // gamma 0.9, lambda 0.8, bootstrap 0.3:
  //   d2 = 2 + 0.9*0.3 + 0.1 = 2.37, d1 = 0 - 0.09 - 0.2 = -0.29, d0 = 1 + 0.18 - 0.5 = 0.68
  //   A2 = 2.37, A1 = -0.29 + 0.72*2.37 = 1.4164, A0 = 0.68 + 0.72*1.4164 = 1.699808
  ComputeGae(r, v, 0.3, 0.9, 0.8, a, g);
  EXPECT_NEAR(a(2), 2.37, 1e-14);
  EXPECT_NEAR(a(1), 1.4164, 1e-14);
  EXPECT_NEAR(a(0), 1.699808, 1e-14);
  EXPECT_NEAR(g(0), 1.699808 + 0.5, 1e-14);
  // lambda = 1: returns are the bootstrapped discounted returns 2.8387, 2.043, 2.27.
  ComputeGae(r, v, 0.3, 0.9, 1.0, a, g);
  EXPECT_NEAR(g(0), 2.8387, 1e-14);
  EXPECT_NEAR(g(1), 2.043, 1e-14);
  EXPECT_NEAR(g(2), 2.27, 1e-14);
  // A terminal for a signal that uses terminals means bootstrap 0: G2 = 2.
  ComputeGae(r, v, 0.0, 0.9, 1.0, a, g);
  EXPECT_NEAR(g(2), 2.0, 1e-14);
  EXPECT_NEAR(g(0), 1 + 0.9 * (0 + 0.9 * 2), 1e-14);
}

Trajectory MakeTrajectory(int n, bool terminal) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    for (double v : {0.01 * i, 0.0, -0.01 * i, 0.02}) t.observations.push_back(v);
    t.actions.push_back(i % 2);
    t.log_probs.push_back(std::log(0.5));
    t.rewards.push_back(1.0);
  }
  t.next_observation = {0.1, 0.0, 0.0, 0.0};
  t.terminal = terminal;
  return t;
}

TrainOptions Small() {
  TrainOptions o;
  o.batch_size = 8;
  o.buffer_size = 16;
  o.hidden_units = 8;
  o.max_steps = 1000;
  return o;
}

TEST(PpoTrainer, UpdatesWhenTheBufferHoldsMoreThanBufferSize) {
  PpoTrainer t(Small(), 4, {2}, nullptr);
  t.ProcessTrajectory(MakeTrajectory(16, false));
  EXPECT_FALSE(t.ReadyToUpdate());  // strictly greater (docs/algorithms.md §1.2)
  t.ProcessTrajectory(MakeTrajectory(1, true));
  EXPECT_TRUE(t.ReadyToUpdate());
  EXPECT_EQ(t.step(), 17);
  const UpdateStats u = t.Update();
  EXPECT_EQ(u.buffer, 17);
  EXPECT_FALSE(t.ReadyToUpdate());
  // Linear schedules at step 17 of 1000.
  EXPECT_NEAR(u.learning_rate, (3e-4 - 1e-10) * (1 - 0.017) + 1e-10, 1e-18);
  EXPECT_NEAR(u.epsilon, 0.1 * (1 - 0.017) + 0.1, 1e-15);
  EXPECT_NEAR(u.beta, (5e-3 - 1e-5) * (1 - 0.017) + 1e-5, 1e-15);
  EXPECT_GT(u.entropy, 0.69);  // near-uniform start: log 2
}

TEST(PpoTrainer, SignalRewardsAreScaledAndGailWaitsForItsFirstUpdate) {
  Rng rng(1);
  const Demonstrations demos = ScriptedCartPoleDemos(2, rng);
  TrainOptions o = Small();
  o.extrinsic.strength = 0.2;
  o.gail.enabled = true;
  o.gail.strength = 0.8;
  o.gail.hidden_units = 8;
  PpoTrainer t(o, 4, {2}, &demos);
  ASSERT_EQ(t.signal_names(), (std::vector<std::string>{"extrinsic", "gail"}));
  std::vector<double> s = t.ProcessTrajectory(MakeTrajectory(17, false));
  EXPECT_NEAR(s[0], 0.2 * 17, 1e-12);
  EXPECT_EQ(s[1], 0.0);  // has_updated gate (TF)
  const UpdateStats u = t.Update();
  EXPECT_TRUE(u.has_gail);
  s = t.ProcessTrajectory(MakeTrajectory(5, false));
  EXPECT_GT(s[1], 0.0);  // -log(1 - D) > 0
}

TEST(PpoTrainer, ALinearDiscriminatorScheduleDecaysItsLearningRate) {
  Rng rng(1);
  const Demonstrations demos = ScriptedCartPoleDemos(2, rng);
  // The GAIL reward of one trajectory after one update, with the policy's schedule constant so
  // that only the discriminator's rate differs.
  auto reward_after_update = [&](bool linear, std::int64_t max_steps) {
    TrainOptions o = Small();
    o.linear_schedule = false;
    o.max_steps = max_steps;
    o.gail.enabled = true;
    o.gail.hidden_units = 8;
    o.gail.linear_schedule = linear;
    PpoTrainer t(o, 4, {2}, &demos);
    t.ProcessTrajectory(MakeTrajectory(17, false));
    t.Update();
    return t.ProcessTrajectory(MakeTrajectory(5, false))[1];
  };
  const double constant = reward_after_update(false, 17);
  // At max_steps the linear rate has decayed to 1e-10: the update barely moves the discriminator.
  const double decayed = reward_after_update(true, 17);
  // Early in a long run it is still almost the constant rate.
  const double early = reward_after_update(true, 1'000'000'000);
  EXPECT_GT(std::abs(decayed - constant), 1e-4);
  EXPECT_NEAR(early, constant, 1e-6 * std::abs(constant));
  EXPECT_EQ(reward_after_update(false, 1'000'000'000), constant);  // constant: max_steps is irrelevant
}

TEST(Options, PresetsLoad) {
  const std::filesystem::path data = std::filesystem::path("data");
  for (const char* p : {"cartpole-ppo", "acrobot-ppo", "cartpole-gail"}) {
    const TrainOptions o = LoadTrainOptions(data / "hyperparameters" / (std::string(p) + ".yaml"));
    EXPECT_GT(o.max_steps, 0) << p;
  }
  const TrainOptions g = LoadTrainOptions(PresetPath(data, "cartpole", "gail"));
  EXPECT_TRUE(g.gail.enabled);
  EXPECT_FALSE(g.extrinsic.enabled);
}

TEST(Options, DefaultsAreMlAgents) {
  const TrainOptions o = ParseTrainOptions(YamlMap::Parse("{}", "<test>"));
  EXPECT_EQ(o.batch_size, 1024);
  EXPECT_EQ(o.buffer_size, 10240);
  EXPECT_EQ(o.time_horizon, 64);
  EXPECT_EQ(o.num_epoch, 3);
  EXPECT_EQ(o.hidden_units, 128);
  EXPECT_DOUBLE_EQ(o.beta, 5e-3);
  EXPECT_TRUE(o.extrinsic.enabled);
  EXPECT_FALSE(o.gail.enabled);
}

TEST(Options, PaperMixParses) {
  const TrainOptions o = ParseTrainOptions(YamlMap::Parse(
      "max_steps: 4e6\nreward_signals:\n  extrinsic: {strength: 0.2, gamma: 0.99}\n"
      "  gail: {strength: 0.8, gamma: 0.99, demo_path: demos.csv, use_actions: false,"
      " learning_rate: 3.0e-4}\n",
      "<test>"));
  EXPECT_EQ(o.max_steps, 4000000);
  EXPECT_DOUBLE_EQ(o.extrinsic.strength, 0.2);
  EXPECT_DOUBLE_EQ(o.gail.strength, 0.8);
  EXPECT_EQ(o.gail.demo_path, "demos.csv");
}

void ExpectRefused(const std::string& yaml, const std::string& needle) {
  try {
    ParseTrainOptions(YamlMap::Parse(yaml, "hp.yaml"));
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Options, BadYamlIsRefusedWithTheKey) {
  ExpectRefused("batch_sise: 64\n", "batch_sise");
  ExpectRefused("lambd: 1.5\n", "lambd");
  ExpectRefused("num_epoch: -1\n", "num_epoch");
  ExpectRefused("learning_rate: fast\n", "learning_rate");
  ExpectRefused("reward_signals:\n  gail:\n    strenght: 1\n", "strenght");
  ExpectRefused("reward_signals:\n  curiosity: {strength: 1}\n", "curiosity");
  ExpectRefused("batch_size: 100\nbuffer_size: 50\n", "batch_size");
  ExpectRefused("advantage_normalization: sometimes\n", "advantage_normalization");
  ExpectRefused("max_steps: 1.5\n", "max_steps");
}

TEST(Options, DiscriminatorScheduleIsConstantByDefaultAndWrittenOnlyWhenLinear) {
  const std::string mix = "reward_signals:\n  extrinsic: {strength: 0.2}\n  gail: {strength: 0.8}\n";
  const TrainOptions constant = ParseTrainOptions(YamlMap::Parse(mix, "<test>"));
  EXPECT_FALSE(constant.gail.linear_schedule);
  // The config.yaml of a run with ML-Agents' constant rate has no such key, as before it existed.
  EXPECT_EQ(TrainOptionsToYaml(constant).find("    learning_rate_schedule"), std::string::npos);
  const TrainOptions linear = ParseTrainOptions(YamlMap::Parse(
      "reward_signals:\n  extrinsic: {strength: 0.2}\n  gail: {strength: 0.8, learning_rate_schedule: linear}\n",
      "<test>"));
  EXPECT_TRUE(linear.gail.linear_schedule);
  const std::string yaml = TrainOptionsToYaml(linear);
  EXPECT_NE(yaml.find("    learning_rate_schedule: linear\n"), std::string::npos);
  // What is written reads back the same.
  EXPECT_EQ(TrainOptionsToYaml(ParseTrainOptions(YamlMap::Parse(yaml, "config.yaml"))), yaml);
  ExpectRefused("reward_signals:\n  gail: {learning_rate_schedule: cosine}\n", "expected one of constant, linear");
}

TEST(Options, PenaltyModeAndRewardDefaultToMlAgentsAndAreWrittenOnlyWhenChanged) {
  const std::string mix = "reward_signals:\n  extrinsic: {strength: 0.2}\n  gail: {strength: 0.8}\n";
  const TrainOptions d = ParseTrainOptions(YamlMap::Parse(mix, "<test>"));
  EXPECT_EQ(d.gail.gradient_penalty_mode, GradientPenaltyMode::kOneCentred);
  EXPECT_EQ(d.gail.reward, GailReward::kMlAgents);
  const std::string yaml_default = TrainOptionsToYaml(d);
  EXPECT_EQ(yaml_default.find("gradient_penalty_mode"), std::string::npos);
  EXPECT_EQ(yaml_default.find("    reward:"), std::string::npos);
  for (const char* mode : {"zero-centred", "r1"}) {
    const TrainOptions o = ParseTrainOverrides(
        YamlMap::Parse(std::string("reward_signals: {gail: {gradient_penalty_mode: ") + mode +
                           ", reward: logit}}\n", "<override>"),
        d);
    EXPECT_EQ(GradientPenaltyModeName(o.gail.gradient_penalty_mode), mode);
    EXPECT_EQ(o.gail.reward, GailReward::kLogit);
    EXPECT_DOUBLE_EQ(o.gail.strength, 0.8);  // merged: the rest as it was
    const std::string yaml = TrainOptionsToYaml(o);
    EXPECT_NE(yaml.find(std::string("    gradient_penalty_mode: ") + mode + "\n"), std::string::npos);
    EXPECT_NE(yaml.find("    reward: logit\n"), std::string::npos);
    EXPECT_EQ(TrainOptionsToYaml(ParseTrainOptions(YamlMap::Parse(yaml, "config.yaml"))), yaml);
  }
  ExpectRefused("reward_signals:\n  gail: {gradient_penalty_mode: two-centred}\n",
                "expected one of one-centred, zero-centred, r1");
  ExpectRefused("reward_signals:\n  gail: {reward: airl}\n", "expected one of mlagents, logit");
}

TEST(PpoTrainer, TheLogitRewardIsTheDiscriminatorsLogitAndCanBeNegative) {
  Rng rng(1);
  const Demonstrations demos = ScriptedCartPoleDemos(2, rng);
  auto gail_rewards = [&](GailReward reward) {
    TrainOptions o = Small();
    o.gail.enabled = true;
    o.gail.hidden_units = 8;
    o.gail.reward = reward;
    PpoTrainer t(o, 4, {2}, &demos);
    t.ProcessTrajectory(MakeTrajectory(17, false));
    t.Update();
    return t.ProcessTrajectory(MakeTrajectory(5, false))[1];  // 5 steps of strength 1
  };
  const double mlagents = gail_rewards(GailReward::kMlAgents), logit = gail_rewards(GailReward::kLogit);
  // The same discriminator (same seed, same update) gives sum -log(1 - D + 1e-7) and
  // sum log D - log(1 - D), which is smaller by -sum log D > 0.
  EXPECT_GT(mlagents, 0.0);
  EXPECT_LT(logit, mlagents - 1e-3);
}

TEST(PpoTrainer, DiagnosticsDescribeTheBufferAndTheUpdate) {
  Rng rng(1);
  const Demonstrations demos = ScriptedCartPoleDemos(2, rng);
  TrainOptions o = Small();
  o.extrinsic.strength = 0.2;
  o.gail.enabled = true;
  o.gail.hidden_units = 8;
  PpoTrainer t(o, 4, {2}, &demos);
  t.ProcessTrajectory(MakeTrajectory(12, false));
  t.ProcessTrajectory(MakeTrajectory(5, true));
  const UpdateStats u = t.Update();
  const UpdateDiagnostics& d = u.diagnostics;
  ASSERT_EQ(d.signals.size(), 2u);
  // The first policy is nearly uniform over 2 actions, and the update moves it a little.
  EXPECT_NEAR(d.entropy_before, std::log(2.0), 1e-3);
  EXPECT_GT(d.kl_before_after, 0.0);
  EXPECT_LT(d.kl_before_after, 0.1);
  EXPECT_NEAR(d.entropy_after, d.entropy_before, 0.05);
  // Extrinsic rewards are all 0.2 and GAIL's 0 (gated before the first update): the GAIL
  // stream's returns are its bootstrapped values only, the extrinsic's are larger.
  EXPECT_GT(d.signals[0].return_mean, d.signals[1].return_mean);
  EXPECT_GE(d.signals[0].adv_abs_mean, std::abs(d.signals[0].adv_mean));
  EXPECT_GE(d.adv_positive, 0.0);
  EXPECT_LE(d.adv_positive, 1.0);
  for (const SignalDiagnostics& s : d.signals) {
    EXPECT_GE(s.value_clipped, 0.0);
    EXPECT_LE(s.value_clipped, 1.0);
    EXPECT_GE(s.value_loss, s.value_squared_error - 1e-15);  // max(a, b) >= a
  }
  // The two heads' clipped losses average to the logged value loss (both are minibatch means).
  EXPECT_NEAR(0.5 * (d.signals[0].value_loss + d.signals[1].value_loss), u.value_loss, 1e-12);
  // Without the buffer normalisation the streams' drives add up to the whole.
  o.advantage_normalization = AdvantageNormalization::kNone;
  PpoTrainer raw(o, 4, {2}, &demos);
  raw.ProcessTrajectory(MakeTrajectory(12, false));
  raw.ProcessTrajectory(MakeTrajectory(5, true));
  const UpdateDiagnostics r = raw.Update().diagnostics;
  EXPECT_GT(std::abs(r.entropy_drive), 0.0);
  EXPECT_NEAR(r.entropy_drive, r.signals[0].entropy_drive + r.signals[1].entropy_drive,
              1e-12 + 1e-9 * std::abs(r.entropy_drive));
}

TEST(Options, OverridesMergeRewardSignalsAHyperparameterFileReplacesThem) {
  const TrainOptions base = ParseTrainOptions(YamlMap::Parse(
      "reward_signals:\n  extrinsic: {strength: 0.2, gamma: 0.99}\n  gail: {strength: 0.8, gamma: 0.9}\n", "<base>"));
  const YamlMap gp = YamlMap::Parse("reward_signals:\n  gail: {gradient_penalty: 100}\n", "<override>");
  const TrainOptions merged = ParseTrainOverrides(gp, base);
  EXPECT_DOUBLE_EQ(merged.gail.gradient_penalty, 100);
  EXPECT_TRUE(merged.extrinsic.enabled);
  EXPECT_DOUBLE_EQ(merged.extrinsic.strength, 0.2);
  EXPECT_DOUBLE_EQ(merged.gail.strength, 0.8);
  EXPECT_DOUBLE_EQ(merged.gail.gamma, 0.9);  // no gamma given: each signal keeps its own
  const TrainOptions replaced = ParseTrainOptions(YamlMap::Parse("reward_signals:\n  gail: {gradient_penalty: 100}\n", "<f>"), base);
  EXPECT_FALSE(replaced.extrinsic.enabled);
  // A top-level gamma sets every signal's, merging or not.
  const TrainOptions gamma = ParseTrainOverrides(YamlMap::Parse("gamma: 0.995\n", "<override>"), base);
  EXPECT_DOUBLE_EQ(gamma.extrinsic.gamma, 0.995);
  EXPECT_DOUBLE_EQ(gamma.gail.gamma, 0.995);
  // A plain override without signals or gamma changes only its key.
  const TrainOptions n = ParseTrainOverrides(YamlMap::Parse("normalize: true\n", "<override>"), base);
  EXPECT_TRUE(n.normalize);
  EXPECT_EQ(TrainOptionsToYaml(ParseTrainOverrides(YamlMap::Parse("normalize: false\n", "<o>"), base)),
            TrainOptionsToYaml(base));
}

}  // namespace
}  // namespace rb

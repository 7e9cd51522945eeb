#pragma once
// Hyperparameters, with ML-Agents' names (flat, as the 0.x trainer_config.yaml) and ML-Agents'
// TF-era defaults (release_7 settings.py; docs/algorithms.md §1.1, §2.1). Options beyond
// ML-Agents (the CleanRL variants, checkpointing) are named and default to ML-Agents behaviour.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rb {

class YamlMap;

struct ExtrinsicOptions {
  bool enabled = true;    // present in reward_signals (ML-Agents keeps a listed signal even at
                          // strength 0: it still has a value head and enters the mean advantage)
  double strength = 1.0;  // reward multiplier (the paper's GAIL runs: 0.2)
  double gamma = 0.99;    // discount of this signal's value head

  bool IsValid(std::string* why) const;  // fields named as in the YAML (strength, gamma)
};

// The GAIL reward from D = P(expert | s): ML-Agents' -log(1 - D + 1e-7) (never negative: a
// survival bonus), or the logit log D - log(1 - D) (AIRL's form, Fu et al. 2018, arXiv
// 1710.11248; negative where the discriminator calls a state the policy's).
enum class GailReward { kMlAgents, kLogit };
// The discriminator's gradient penalty, on g = dD/dx: ML-Agents' one-centred WGAN-GP form
// (sqrt(|g|^2 + 1e-7) - 1)^2 at elementwise interpolates of expert and policy samples
// (Gulrajani et al. 2017); zero-centred |g|^2 at the same interpolates (Thanh-Tung et al. 2019,
// arXiv 1902.03984); or R1, |g|^2 at the expert samples (Mescheder et al. 2018, arXiv
// 1801.04406). Every mode draws the same interpolation weights, so the random stream is shared.
enum class GradientPenaltyMode { kOneCentred, kZeroCentred, kR1 };

struct GailOptions {
  bool enabled = false;         // present in reward_signals
  double strength = 1.0;        // GAIL reward multiplier, [0, 1000] (the paper: 0.8)
  double gamma = 0.99;          // discount of the GAIL value head, [0, 1]
  std::string demo_path;        // kept for the CLI; Train() takes Demonstrations in memory
  bool use_actions = false;     // discriminator input obs (+ one-hot actions + done)
  double learning_rate = 3e-4;  // discriminator Adam step size, [0, 10]
  // Not in ML-Agents (its discriminator learning rate is constant): linear decays it like the
  // policy's, from learning_rate to 1e-10 over max_steps, a weaker discriminator late in training.
  bool linear_schedule = false;  // learning_rate_schedule: constant (ML-Agents) | linear
  int hidden_units = 128;       // TF discriminator: 2 x 128 Swish (gail/model.py h_size), [1, 2048]
  int num_layers = 2;           // discriminator hidden layers, [0, 16]
  double gradient_penalty = 10.0;  // WGAN-GP weight, hard-coded in ML-Agents, [0, 1e6]
  // gradient_penalty_mode: one-centred (ML-Agents) | zero-centred | r1; the weight above applies.
  GradientPenaltyMode gradient_penalty_mode = GradientPenaltyMode::kOneCentred;
  GailReward reward = GailReward::kMlAgents;  // reward: mlagents (ML-Agents) | logit
  // TF / <= release_14: at a true terminal the GAIL stream still bootstraps with V_gail(s').
  // false = release_15+ (#4971): zero bootstrap at terminals like the extrinsic stream.
  bool bootstrap_terminal = true;
  // TF: the GAIL reward is 0 until the discriminator has been updated once (has_updated).
  bool gate_until_updated = true;

  bool IsValid(std::string* why) const;
};

struct BehavioralCloningOptions {
  bool enabled = false;         // the behavioral_cloning section is present
  double strength = 1.0;        // BC lr = learning_rate * strength, [0, 1000]
  std::int64_t steps = 0;       // anneal BC lr to 0 over this many [env steps]; 0 = constant
  int samples_per_update = 0;   // [samples], 0 = the whole demonstration set per epoch
  int num_epoch = 3;            // passes over the samples per update, [1, 10000]
  int batch_size = 0;           // [samples], 0 = the trainer's batch_size

  bool IsValid(std::string* why) const;
};

enum class AdvantageNormalization { kBuffer, kMinibatch, kNone };
enum class InitScheme { kMlAgents, kOrthogonal };

struct TrainOptions {
  // --- ML-Agents hyperparameters ---
  int batch_size = 1024;         // PPO minibatch [experiences]
  int buffer_size = 10240;       // update when the buffer holds more than this
  double learning_rate = 3e-4;   // Adam step size of actor and critic, [0, 10]
  bool linear_schedule = true;   // learning_rate_schedule: linear (to 1e-10) | constant
  double beta = 5e-3;            // entropy coefficient, decays to 1e-5
  double epsilon = 0.2;          // PPO clip (policy and value), decays to 0.1
  double lambd = 0.95;           // GAE lambda
  int num_epoch = 3;             // passes over the buffer per update, [1, 10000]
  int time_horizon = 64;         // trajectory chunk length before bootstrapping [steps]
  int hidden_units = 128;        // units per hidden layer of actor and critic, [1, 2048]
  int num_layers = 2;            // hidden layers, [0, 16]; hidden_units^2 * num_layers <= 2^24
  bool normalize = false;        // running observation normalisation (+-5 clip)
  std::int64_t max_steps = 500000;  // [env steps]; also the end of the linear schedules
  ExtrinsicOptions extrinsic;
  GailOptions gail;
  BehavioralCloningOptions behavioral_cloning;

  // --- named variants (CleanRL / "37 details"); defaults are ML-Agents ---
  std::string activation = "swish";     // hidden activation: swish | tanh | relu
  AdvantageNormalization advantage_normalization = AdvantageNormalization::kBuffer;
  double max_grad_norm = 0.0;           // global gradient clipping; 0 = off (ML-Agents)
  InitScheme init = InitScheme::kMlAgents;
  double adam_epsilon = 1e-8;           // TF default; CleanRL 1e-5
  double value_loss_coef = 0.5;         // ML-Agents 0.5; CleanRL 0.5 * 0.5 = 0.25

  // --- run control (not ML-Agents) ---
  std::uint64_t seed = 0;                    // of the trainer's RNG (environment resets included)
  std::int64_t checkpoint_interval = 50000;  // [env steps]; taken at the next episode end
  int keep_checkpoints = 3;                  // newest checkpoints kept on disk, [1, 1000]
  // Also kept, beside the newest: for each of these steps the first checkpoint taken at or after
  // it (e.g. {250000, 1000000, 4000000} for diagnostics of the critic over training). Which files
  // stay on disk only; the training numbers do not depend on it. Empty (the default): none.
  // At most 100 steps, each in [1, 1e12], ascending.
  std::vector<std::int64_t> keep_checkpoints_at;
  // Also keep, for good, the first checkpoint at or past each multiple of this many env steps
  // (e.g. 250000: those near 0.05M, 0.25M, 0.5M, ...), for choosing among them afterwards
  // (the suite's evaluation: {select: best-validation}). 0 = off. No effect on training.
  std::int64_t keep_checkpoint_every = 0;
  // Testing aid: stop abruptly (no final checkpoint, as if killed) after this many env steps
  // of the whole run. 0 = never.
  std::int64_t abort_after_steps = 0;

  // The ranges of docs/formats.md "Hyperparameters" (those ParseTrainOptions checks per key)
  // and batch_size <= buffer_size; fields named by their YAML keys.
  bool IsValid(std::string* why) const;
};

// The YAML names of the enums above ("one-centred", "zero-centred", "r1"; "mlagents", "logit").
std::string GradientPenaltyModeName(GradientPenaltyMode mode);
GradientPenaltyMode ParseGradientPenaltyMode(const std::string& name);  // throws rb::Error
std::string GailRewardName(GailReward reward);

// Reads a hyperparameter YAML (see data/hyperparameters/). Every key is checked; unknown keys
// and out-of-range values throw rb::Error naming file, line and key. Keys absent from the file
// keep `defaults`.
TrainOptions ParseTrainOptions(const YamlMap& yaml, const TrainOptions& defaults);
TrainOptions ParseTrainOptions(const YamlMap& yaml);
// How a `reward_signals` map combines with the options it is parsed over. kReplace (a
// hyperparameter file): the listed signals are the set, an absent one is off, a listed one starts
// from ML-Agents' strength 1. kMerge (a suite's overrides): a listed signal's keys change the
// base's, e.g. {gail: {gradient_penalty: 100}} keeps extrinsic and GAIL's strength as they were.
enum class SignalMerge { kReplace, kMerge };
TrainOptions ParseTrainOptions(const YamlMap& yaml, const TrainOptions& defaults, SignalMerge merge);
// Overrides of a suite file over its preset: ParseTrainOptions(yaml, base, SignalMerge::kMerge).
TrainOptions ParseTrainOverrides(const YamlMap& yaml, const TrainOptions& base);
TrainOptions LoadTrainOptions(const std::filesystem::path& path, const TrainOptions& defaults);
TrainOptions LoadTrainOptions(const std::filesystem::path& path);
// The resolved options as YAML in the same layout (written into run folders).
std::string TrainOptionsToYaml(const TrainOptions& options);

}  // namespace rb

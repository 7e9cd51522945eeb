#include "retractbench/algorithms/options.h"

#include <cstdio>
#include <sstream>

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"
#include "retractbench/common/yaml_map.h"

namespace rb {
namespace {

// Bounds well past any ML-Agents configuration but short of what cannot be allocated or
// summed without overflow (docs/formats.md "Hyperparameters"): a buffer of a million steps,
// networks of at most 16 layers of 2048 units and 2^24 weights, reward strengths up to 1000.
constexpr int kMaxBuffer = 1'000'000;
constexpr int kMaxUnits = 2048, kMaxLayers = 16;
constexpr double kMaxWeights = 16'777'216;
constexpr double kMaxStrength = 1000, kMaxCoefficient = 1e6;
constexpr double kMaxSteps = 1e12;

// hidden_units^2 * num_layers, the hidden layers' weights, at most kMaxWeights.
void CheckNetworkSize(const YamlMap& y, int units, int layers) {
  if (static_cast<double>(units) * units * layers > kMaxWeights) {
    throw Error(y.Where("hidden_units") + ": hidden_units^2 * num_layers = " +
                std::to_string(static_cast<long long>(units) * units * layers) +
                ", expected at most 16777216 (e.g. 2048 units in 4 layers)");
  }
}

std::int64_t Steps(const YamlMap& y, const std::string& key, std::int64_t lo,
                   std::int64_t fallback) {
  if (!y.Has(key)) return fallback;
  // Accept 3e5 as well as 300000; must be integral.
  const double v = y.Number(key, static_cast<double>(lo), kMaxSteps);
  if (v != static_cast<double>(static_cast<std::int64_t>(v)))
    throw Error(y.Where(key) + ": expected an integer, got " + std::to_string(v));
  return static_cast<std::int64_t>(v);
}

std::string Choice(const YamlMap& y, const std::string& key, const std::string& fallback,
                   std::initializer_list<const char*> allowed) {
  const std::string v = y.String(key, fallback);
  std::string list;
  for (const char* a : allowed) {
    if (v == a) return v;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  throw Error(y.Where(key) + ": expected one of " + list + ", got '" + v + "'");
}

using valid::InRange;
using valid::That;

bool NetworkFits(std::string* why, const std::string& field, int units, int layers) {
  return That(why, static_cast<double>(units) * units * layers <= kMaxWeights, field,
              "hidden_units^2 * num_layers at most 16777216, got " +
                  std::to_string(static_cast<long long>(units) * units * layers));
}

// Field `field` of a nested section: its message prefixed with the section's key.
bool Nested(std::string* why, const std::string& section, bool ok, const std::string& inner) {
  if (!ok) *why = section + "." + inner;
  return ok;
}

bool KeepAtValid(std::string* why, const std::vector<std::int64_t>& steps) {
  if (!That(why, steps.size() <= 100, "keep_checkpoints_at", "at most 100 steps, got " + std::to_string(steps.size()))) {
    return false;
  }
  for (size_t i = 0; i < steps.size(); ++i) {
    if (!InRange<std::int64_t>(why, "keep_checkpoints_at", steps[i], 1, static_cast<std::int64_t>(kMaxSteps)) ||
        !That(why, i == 0 || steps[i] > steps[i - 1], "keep_checkpoints_at",
              "ascending steps, got " + std::to_string(steps[i]) + " after " + std::to_string(i ? steps[i - 1] : 0))) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::string GradientPenaltyModeName(GradientPenaltyMode m) {
  switch (m) {
    case GradientPenaltyMode::kOneCentred: return "one-centred";
    case GradientPenaltyMode::kZeroCentred: return "zero-centred";
    case GradientPenaltyMode::kR1: return "r1";
  }
  return "?";
}

GradientPenaltyMode ParseGradientPenaltyMode(const std::string& name) {
  if (name == "one-centred") return GradientPenaltyMode::kOneCentred;
  if (name == "zero-centred") return GradientPenaltyMode::kZeroCentred;
  if (name == "r1") return GradientPenaltyMode::kR1;
  throw Error("gradient_penalty_mode: expected one of one-centred, zero-centred, r1, got '" + name + "'");
}

std::string GailRewardName(GailReward r) { return r == GailReward::kLogit ? "logit" : "mlagents"; }

bool ExtrinsicOptions::IsValid(std::string* why) const {
  return InRange(why, "strength", strength, 0.0, kMaxStrength) &&
         InRange(why, "gamma", gamma, 0.0, 1.0);
}

bool GailOptions::IsValid(std::string* why) const {
  return InRange(why, "strength", strength, 0.0, kMaxStrength) &&
         InRange(why, "gamma", gamma, 0.0, 1.0) &&
         InRange(why, "learning_rate", learning_rate, 0.0, 10.0) &&
         InRange(why, "hidden_units", hidden_units, 1, kMaxUnits) &&
         InRange(why, "num_layers", num_layers, 0, kMaxLayers) &&
         NetworkFits(why, "hidden_units", hidden_units, num_layers) &&
         InRange(why, "gradient_penalty", gradient_penalty, 0.0, kMaxCoefficient);
}

bool BehavioralCloningOptions::IsValid(std::string* why) const {
  return InRange(why, "strength", strength, 0.0, kMaxStrength) &&
         InRange<std::int64_t>(why, "steps", steps, 0, static_cast<std::int64_t>(kMaxSteps)) &&
         InRange(why, "samples_per_update", samples_per_update, 0, kMaxBuffer) &&
         InRange(why, "num_epoch", num_epoch, 1, 10000) &&
         InRange(why, "batch_size", batch_size, 0, kMaxBuffer);
}

bool TrainOptions::IsValid(std::string* why) const {
  std::string inner;
  const auto max_steps_ = static_cast<std::int64_t>(kMaxSteps);
  return InRange(why, "batch_size", batch_size, 1, kMaxBuffer) &&
         InRange(why, "buffer_size", buffer_size, 1, kMaxBuffer) &&
         That(why, batch_size <= buffer_size, "batch_size",
              "at most buffer_size (" + std::to_string(buffer_size) + "), got " + std::to_string(batch_size)) &&
         InRange(why, "learning_rate", learning_rate, 0.0, 10.0) &&
         InRange(why, "beta", beta, 0.0, 10.0) && InRange(why, "epsilon", epsilon, 0.0, 10.0) &&
         InRange(why, "lambd", lambd, 0.0, 1.0) && InRange(why, "num_epoch", num_epoch, 1, 10000) &&
         InRange(why, "time_horizon", time_horizon, 1, kMaxBuffer) &&
         InRange(why, "hidden_units", hidden_units, 1, kMaxUnits) &&
         InRange(why, "num_layers", num_layers, 0, kMaxLayers) &&
         NetworkFits(why, "hidden_units", hidden_units, num_layers) &&
         InRange<std::int64_t>(why, "max_steps", max_steps, 1, max_steps_) &&
         Nested(why, "reward_signals.extrinsic", extrinsic.IsValid(&inner), inner) &&
         Nested(why, "reward_signals.gail", gail.IsValid(&inner), inner) &&
         Nested(why, "behavioral_cloning", behavioral_cloning.IsValid(&inner), inner) &&
         That(why, extrinsic.enabled || gail.enabled, "reward_signals",
              "at least one of extrinsic, gail enabled") &&
         That(why, activation == "swish" || activation == "tanh" || activation == "relu",
              "activation", "one of swish, tanh, relu, got '" + activation + "'") &&
         InRange(why, "max_grad_norm", max_grad_norm, 0.0, kMaxCoefficient) &&
         InRange(why, "adam_epsilon", adam_epsilon, 0.0, 1.0) &&
         InRange(why, "value_loss_coef", value_loss_coef, 0.0, kMaxCoefficient) &&
         InRange<std::int64_t>(why, "checkpoint_interval", checkpoint_interval, 1, max_steps_) &&
         InRange(why, "keep_checkpoints", keep_checkpoints, 1, 1000) &&
         KeepAtValid(why, keep_checkpoints_at) &&
         InRange<std::int64_t>(why, "keep_checkpoint_every", keep_checkpoint_every, 0, max_steps_) &&
         InRange<std::int64_t>(why, "abort_after_steps", abort_after_steps, 0, max_steps_);
}

TrainOptions ParseTrainOptions(const YamlMap& y) { return ParseTrainOptions(y, TrainOptions()); }

TrainOptions LoadTrainOptions(const std::filesystem::path& path) {
  return ParseTrainOptions(YamlMap::LoadFile(path), TrainOptions());
}

TrainOptions ParseTrainOptions(const YamlMap& y, const TrainOptions& defaults) {
  return ParseTrainOptions(y, defaults, SignalMerge::kReplace);
}

TrainOptions ParseTrainOverrides(const YamlMap& y, const TrainOptions& base) {
  return ParseTrainOptions(y, base, SignalMerge::kMerge);
}

TrainOptions ParseTrainOptions(const YamlMap& y, const TrainOptions& defaults, SignalMerge merge) {
  const bool replace = merge == SignalMerge::kReplace;
  TrainOptions o = defaults;
  o.batch_size = y.Integer("batch_size", 1, kMaxBuffer, o.batch_size);
  o.buffer_size = y.Integer("buffer_size", 1, kMaxBuffer, o.buffer_size);
  o.learning_rate = y.Number("learning_rate", 0.0, 10.0, o.learning_rate);
  o.linear_schedule = Choice(y, "learning_rate_schedule", o.linear_schedule ? "linear" : "constant",
                             {"linear", "constant"}) == "linear";
  o.beta = y.Number("beta", 0.0, 10.0, o.beta);
  o.epsilon = y.Number("epsilon", 0.0, 10.0, o.epsilon);
  o.lambd = y.Number("lambd", 0.0, 1.0, o.lambd);
  o.num_epoch = y.Integer("num_epoch", 1, 10000, o.num_epoch);
  o.time_horizon = y.Integer("time_horizon", 1, kMaxBuffer, o.time_horizon);
  o.hidden_units = y.Integer("hidden_units", 1, kMaxUnits, o.hidden_units);
  o.num_layers = y.Integer("num_layers", 0, kMaxLayers, o.num_layers);
  CheckNetworkSize(y, o.hidden_units, o.num_layers);
  o.normalize = y.Boolean("normalize", o.normalize);
  o.max_steps = Steps(y, "max_steps", 1, o.max_steps);
  // A top-level gamma (0.x layout) is the default of every signal's gamma.
  // Merging, a signal's gamma changes only if a gamma is given (the base's may differ).
  if (replace || y.Has("gamma")) {
    const double gamma = y.Number("gamma", 0.0, 1.0, o.extrinsic.gamma);
    o.extrinsic.gamma = gamma;
    o.gail.gamma = gamma;
  }
  if (auto signals = y.OptionalMap("reward_signals")) {
    // Replacing, listing reward_signals replaces the default set: a signal absent here is off.
    // Merging, a listed signal's keys change the base's (enabling it), an absent one is kept.
    bool any = false;
    if (replace) o.extrinsic.enabled = false;
    if (auto ext = signals->OptionalMap("extrinsic")) {
      any = true;
      o.extrinsic.enabled = true;
      o.extrinsic.strength = ext->Number("strength", 0.0, kMaxStrength, replace ? 1.0 : o.extrinsic.strength);
      o.extrinsic.gamma = ext->Number("gamma", 0.0, 1.0, o.extrinsic.gamma);
      ext->RejectUnknownKeys();
    }
    if (replace) o.gail.enabled = false;
    if (auto g = signals->OptionalMap("gail")) {
      any = true;
      o.gail.enabled = true;
      o.gail.strength = g->Number("strength", 0.0, kMaxStrength, o.gail.strength);
      o.gail.gamma = g->Number("gamma", 0.0, 1.0, o.gail.gamma);
      o.gail.demo_path = g->String("demo_path", o.gail.demo_path);
      o.gail.use_actions = g->Boolean("use_actions", o.gail.use_actions);
      o.gail.learning_rate = g->Number("learning_rate", 0.0, 10.0, o.gail.learning_rate);
      o.gail.linear_schedule =
          Choice(*g, "learning_rate_schedule", o.gail.linear_schedule ? "linear" : "constant",
                 {"constant", "linear"}) == "linear";
      o.gail.hidden_units = g->Integer("hidden_units", 1, kMaxUnits, o.gail.hidden_units);
      o.gail.num_layers = g->Integer("num_layers", 0, kMaxLayers, o.gail.num_layers);
      CheckNetworkSize(*g, o.gail.hidden_units, o.gail.num_layers);
      o.gail.gradient_penalty = g->Number("gradient_penalty", 0.0, kMaxCoefficient, o.gail.gradient_penalty);
      o.gail.gradient_penalty_mode = ParseGradientPenaltyMode(
          Choice(*g, "gradient_penalty_mode", GradientPenaltyModeName(o.gail.gradient_penalty_mode),
                 {"one-centred", "zero-centred", "r1"}));
      o.gail.reward = Choice(*g, "reward", GailRewardName(o.gail.reward), {"mlagents", "logit"}) == "logit"
                          ? GailReward::kLogit
                          : GailReward::kMlAgents;
      o.gail.bootstrap_terminal = g->Boolean("bootstrap_terminal", o.gail.bootstrap_terminal);
      o.gail.gate_until_updated = g->Boolean("gate_until_updated", o.gail.gate_until_updated);
      g->RejectUnknownKeys();
    }
    signals->RejectUnknownKeys();
    if (!any) throw Error(y.Where("reward_signals") + ": expected at least one of extrinsic, gail");
  }
  if (auto bc = y.OptionalMap("behavioral_cloning")) {
    auto& b = o.behavioral_cloning;
    b.enabled = true;
    b.strength = bc->Number("strength", 0.0, kMaxStrength, b.strength);
    b.steps = Steps(*bc, "steps", 0, b.steps);
    b.samples_per_update = bc->Integer("samples_per_update", 0, kMaxBuffer, b.samples_per_update);
    b.num_epoch = bc->Integer("num_epoch", 1, 10000, b.num_epoch);
    b.batch_size = bc->Integer("batch_size", 0, kMaxBuffer, b.batch_size);
    bc->String("demo_path", "");  // accepted for ML-Agents compatibility; demos come in memory
    bc->RejectUnknownKeys();
  }
  o.activation = Choice(y, "activation", o.activation, {"swish", "tanh", "relu"});
  {
    const char* cur = o.advantage_normalization == AdvantageNormalization::kBuffer      ? "buffer"
                      : o.advantage_normalization == AdvantageNormalization::kMinibatch ? "minibatch"
                                                                                        : "none";
    const std::string v = Choice(y, "advantage_normalization", cur, {"buffer", "minibatch", "none"});
    o.advantage_normalization = v == "buffer"      ? AdvantageNormalization::kBuffer
                                : v == "minibatch" ? AdvantageNormalization::kMinibatch
                                                   : AdvantageNormalization::kNone;
  }
  o.max_grad_norm = y.Number("max_grad_norm", 0.0, kMaxCoefficient, o.max_grad_norm);
  o.init = Choice(y, "init", o.init == InitScheme::kMlAgents ? "mlagents" : "orthogonal",
                  {"mlagents", "orthogonal"}) == "mlagents"
               ? InitScheme::kMlAgents
               : InitScheme::kOrthogonal;
  o.adam_epsilon = y.Number("adam_epsilon", 0.0, 1.0, o.adam_epsilon);
  o.value_loss_coef = y.Number("value_loss_coef", 0.0, kMaxCoefficient, o.value_loss_coef);
  o.checkpoint_interval = Steps(y, "checkpoint_interval", 1, o.checkpoint_interval);
  o.keep_checkpoints = y.Integer("keep_checkpoints", 1, 1000, o.keep_checkpoints);
  if (y.Has("keep_checkpoints_at")) {
    o.keep_checkpoints_at.clear();
    for (double v : y.Numbers("keep_checkpoints_at")) {
      if (!(v >= 1 && v <= kMaxSteps) || v != static_cast<double>(static_cast<std::int64_t>(v))) {
        throw Error(y.Where("keep_checkpoints_at") + ": expected whole steps in [1, 1e12], got " + std::to_string(v));
      }
      if (!o.keep_checkpoints_at.empty() && v <= static_cast<double>(o.keep_checkpoints_at.back())) {
        throw Error(y.Where("keep_checkpoints_at") + ": expected ascending steps");
      }
      o.keep_checkpoints_at.push_back(static_cast<std::int64_t>(v));
    }
    if (o.keep_checkpoints_at.size() > 100) throw Error(y.Where("keep_checkpoints_at") + ": expected at most 100 steps");
  }
  o.keep_checkpoint_every = Steps(y, "keep_checkpoint_every", 0, o.keep_checkpoint_every);
  if (y.Has("seed")) o.seed = static_cast<std::uint64_t>(Steps(y, "seed", 0, 0));
  y.RejectUnknownKeys();
  if (o.batch_size > o.buffer_size)
    throw Error(y.Where("batch_size") + ": must not exceed buffer_size (" +
                std::to_string(o.buffer_size) + ")");
  // Every key was checked above with its line; this catches what spans keys.
  return CheckValid(o, y.source());
}

TrainOptions LoadTrainOptions(const std::filesystem::path& path, const TrainOptions& defaults) {
  return ParseTrainOptions(YamlMap::LoadFile(path), defaults);
}

namespace {

// `text` as a double-quoted YAML scalar, escaped by yaml-cpp's emitter (quotes, backslashes,
// control characters), so any path reads back as itself.
std::string QuotedScalar(const std::string& text) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << text;
  return e.c_str();
}

}  // namespace

std::string TrainOptionsToYaml(const TrainOptions& o) {
  std::ostringstream s;
  s.precision(17);
  const char* adv = o.advantage_normalization == AdvantageNormalization::kBuffer      ? "buffer"
                    : o.advantage_normalization == AdvantageNormalization::kMinibatch ? "minibatch"
                                                                                      : "none";
  s << "batch_size: " << o.batch_size << "\nbuffer_size: " << o.buffer_size
    << "\nlearning_rate: " << o.learning_rate
    << "\nlearning_rate_schedule: " << (o.linear_schedule ? "linear" : "constant")
    << "\nbeta: " << o.beta << "\nepsilon: " << o.epsilon << "\nlambd: " << o.lambd
    << "\nnum_epoch: " << o.num_epoch << "\ntime_horizon: " << o.time_horizon
    << "\nhidden_units: " << o.hidden_units << "\nnum_layers: " << o.num_layers
    << "\nnormalize: " << (o.normalize ? "true" : "false") << "\nmax_steps: " << o.max_steps
    << "\nreward_signals:\n";
  if (o.extrinsic.enabled)
    s << "  extrinsic:\n    strength: " << o.extrinsic.strength
      << "\n    gamma: " << o.extrinsic.gamma << "\n";
  if (o.gail.enabled)
    s << "  gail:\n    strength: " << o.gail.strength << "\n    gamma: " << o.gail.gamma
      << "\n    demo_path: " << QuotedScalar(o.gail.demo_path) << "\n    use_actions: "
      << (o.gail.use_actions ? "true" : "false") << "\n    learning_rate: " << o.gail.learning_rate
      << "\n    hidden_units: " << o.gail.hidden_units << "\n    num_layers: " << o.gail.num_layers
      << "\n    gradient_penalty: " << o.gail.gradient_penalty
      << "\n    bootstrap_terminal: " << (o.gail.bootstrap_terminal ? "true" : "false")
      << "\n    gate_until_updated: " << (o.gail.gate_until_updated ? "true" : "false") << "\n";
  // Written only when set, so the config.yaml of every run with ML-Agents' constant rate stays
  // as it was before the option existed.
  if (o.gail.enabled && o.gail.linear_schedule) s << "    learning_rate_schedule: linear\n";
  if (o.gail.enabled && o.gail.gradient_penalty_mode != GradientPenaltyMode::kOneCentred)
    s << "    gradient_penalty_mode: " << GradientPenaltyModeName(o.gail.gradient_penalty_mode) << "\n";
  if (o.gail.enabled && o.gail.reward != GailReward::kMlAgents)
    s << "    reward: " << GailRewardName(o.gail.reward) << "\n";
  if (o.behavioral_cloning.enabled) {
    const auto& b = o.behavioral_cloning;
    s << "behavioral_cloning:\n  strength: " << b.strength << "\n  steps: " << b.steps
      << "\n  samples_per_update: " << b.samples_per_update << "\n  num_epoch: " << b.num_epoch
      << "\n  batch_size: " << b.batch_size << "\n";
  }
  s << "activation: " << o.activation << "\nadvantage_normalization: " << adv
    << "\nmax_grad_norm: " << o.max_grad_norm
    << "\ninit: " << (o.init == InitScheme::kMlAgents ? "mlagents" : "orthogonal")
    << "\nadam_epsilon: " << o.adam_epsilon << "\nvalue_loss_coef: " << o.value_loss_coef
    << "\ncheckpoint_interval: " << o.checkpoint_interval
    << "\nkeep_checkpoints: " << o.keep_checkpoints << "\nseed: " << o.seed << "\n";
  // Written only when set, so every config.yaml without it stays as it was.
  if (!o.keep_checkpoints_at.empty()) {
    s << "keep_checkpoints_at: [";
    for (size_t i = 0; i < o.keep_checkpoints_at.size(); ++i) s << (i ? ", " : "") << o.keep_checkpoints_at[i];
    s << "]\n";
  }
  // Only when set, so every earlier run's config.yaml stays as it was.
  if (o.keep_checkpoint_every > 0) s << "keep_checkpoint_every: " << o.keep_checkpoint_every << "\n";
  return s.str();
}

}  // namespace rb

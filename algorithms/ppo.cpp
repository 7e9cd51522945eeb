// PPO with ML-Agents' TF-era semantics, top to bottom: acting, trajectory processing (values,
// reward signals, GAE), and the update (clipped surrogate + 0.5 clipped value loss - beta
// entropy, one discriminator step per minibatch, optional BC). Section numbers (§) refer to
// docs/algorithms.md.
#include "retractbench/algorithms/ppo.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "retractbench/algorithms/checkpoint.h"
#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Column-gather of a flat column-major array with `rows` rows.
template <typename T>
Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> Gather(const std::vector<T>& flat, int rows,
                                                        const std::vector<int>& idx, int begin,
                                                        int count) {
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> m(rows, count);
  for (int j = 0; j < count; ++j)
    for (int i = 0; i < rows; ++i)
      m(i, j) = flat[static_cast<size_t>(idx[begin + j]) * rows + i];
  return m;
}

// Fisher-Yates with our own generator (std::shuffle is implementation-defined).
void Shuffle(std::vector<int>& v, Rng& rng) {
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.UniformInt(i)]);
}

// Demonstration steps as columns: raw observations, branch actions and done flags.
void DemoMatrices(const Demonstrations& d, int obs_size, int branches, MatrixXd& obs,
                  ActionMatrix& actions, VectorXd& done) {
  const auto n = static_cast<Eigen::Index>(d.num_steps());
  obs.resize(obs_size, n);
  actions.resize(branches, n);
  done.resize(n);
  Eigen::Index j = 0;
  for (const DemoEpisode& e : d.episodes)
    for (size_t t = 0; t < e.observations.size(); ++t, ++j) {
      obs.col(j) = Eigen::Map<const VectorXd>(e.observations[t].data(), obs_size);
      for (int b = 0; b < branches; ++b) actions(b, j) = e.actions[t][b];
      done(j) = e.done[t];
    }
}

void NormalizeAdvantages(VectorXd& a, double eps) {
  const double mean = a.mean();
  const double std = std::sqrt((a.array() - mean).square().mean());  // population, as np.std
  a = (a.array() - mean) / (std + eps);
}

}  // namespace

void ComputeGae(const VectorXd& rewards, const VectorXd& values, double bootstrap, double gamma,
                double lambda, VectorXd& advantages, VectorXd& returns) {
  const Eigen::Index n = rewards.size();
  advantages.resize(n);
  double a = 0.0;
  for (Eigen::Index t = n - 1; t >= 0; --t) {
    const double v_next = (t == n - 1) ? bootstrap : values(t + 1);
    const double delta = rewards(t) + gamma * v_next - values(t);
    a = delta + gamma * lambda * a;
    advantages(t) = a;
  }
  returns = advantages + values;
}

void Trajectory::clear() {
  observations.clear();
  actions.clear();
  masks.clear();
  log_probs.clear();
  rewards.clear();
  next_observation.clear();
  terminal = false;
}

PpoTrainer::PpoTrainer(const TrainOptions& options, int observation_size,
                       std::vector<int> branch_sizes, const Demonstrations* demos)
    : options_(CheckValid(options, "hyperparameters")), obs_size_(observation_size), dist_(std::move(branch_sizes)),
      demos_(demos), rng_(options.seed) {
  if (options_.extrinsic.enabled) {
    signals_.push_back({options_.extrinsic.strength, options_.extrinsic.gamma, true});
    signal_names_.push_back("extrinsic");
  }
  if (options_.gail.enabled) {
    gail_index_ = static_cast<int>(signals_.size());
    signals_.push_back({options_.gail.strength, options_.gail.gamma,
                        !options_.gail.bootstrap_terminal});
    signal_names_.push_back("gail");
  }
  if (signals_.empty()) throw Error("training needs at least one reward signal");
  const bool need_demos = options_.gail.enabled || options_.behavioral_cloning.enabled;
  if (need_demos) {
    if (demos_ == nullptr || demos_->num_steps() == 0)
      throw Error("GAIL and behavioral cloning need demonstrations (none were given)");
    demos_->Validate(obs_size_, dist_.branch_sizes());
  }

  // Networks: separate actor and critic (TF PPO, §1.5).
  const Activation act = ParseActivation(options_.activation);
  const bool orth = options_.init == InitScheme::kOrthogonal;
  const Init hidden_init = orth ? Init::kOrthogonal : Init::kVarianceScaling;
  const double hidden_scale = orth ? std::sqrt(2.0) : 1.0;
  actor_ = Mlp(MlpSpec(obs_size_, options_.hidden_units, options_.num_layers, dist_.total(), act,
                       hidden_init, hidden_scale, orth ? Init::kOrthogonal : Init::kVarianceScaling,
                       0.01, /*out_bias=*/orth));
  critic_ = Mlp(MlpSpec(obs_size_, options_.hidden_units, options_.num_layers,
                        static_cast<int>(signals_.size()), act, hidden_init, hidden_scale,
                        orth ? Init::kOrthogonal : Init::kGlorotUniform, 1.0, true));
  actor_.Initialize(rng_);
  critic_.Initialize(rng_);
  const AdamOptions adam{0.9, 0.999, options_.adam_epsilon};
  actor_adam_ = Adam(actor_.num_params(), adam);
  critic_adam_ = Adam(critic_.num_params(), adam);
  bc_adam_ = Adam(actor_.num_params(), AdamOptions{});
  normalizer_ = Normalizer(obs_size_);
  if (options_.gail.enabled)
    discriminator_ =
        std::make_unique<Discriminator>(options_.gail, obs_size_, dist_.branch_sizes(), rng_);

  if (need_demos)
    DemoMatrices(*demos_, obs_size_, dist_.num_branches(), expert_obs_, expert_actions_,
                 expert_done_);
}

MatrixXd PpoTrainer::Normalized(const MatrixXd& obs) const {
  return options_.normalize ? normalizer_.Apply(obs) : obs;
}

double PpoTrainer::Schedule(double initial, double final_value) const {
  // tf.train.polynomial_decay(power=1) over max_steps, then constant (§1.4).
  return options_.linear_schedule ? LinearDecay(initial, final_value) : initial;
}

double PpoTrainer::LinearDecay(double initial, double final_value) const {
  const double frac =
      std::min<double>(static_cast<double>(step_), static_cast<double>(options_.max_steps)) /
      static_cast<double>(options_.max_steps);
  return (initial - final_value) * (1.0 - frac) + final_value;
}

std::vector<int> PpoTrainer::Act(const std::vector<double>& observation,
                                 const std::vector<std::uint8_t>& mask, double* log_prob) {
  MatrixXd x = Eigen::Map<const VectorXd>(observation.data(), obs_size_);
  const MatrixXd logits = actor_.Forward(Normalized(x));
  std::vector<int> actions(dist_.num_branches());
  const std::uint8_t* m = mask.empty() ? nullptr : mask.data();
  dist_.Sample(logits.data(), m, rng_, /*greedy=*/false, actions.data());
  *log_prob = dist_.LogProb(logits.data(), m, actions.data());
  return actions;
}

std::vector<double> PpoTrainer::ProcessTrajectory(const Trajectory& tr) {
  const int n = tr.size();
  if (n == 0) return std::vector<double>(signals_.size(), 0.0);
  const int nb = dist_.num_branches();
  const auto obs = Eigen::Map<const MatrixXd>(tr.observations.data(), obs_size_, n);
  const auto next = Eigen::Map<const MatrixXd>(tr.next_observation.data(), obs_size_, 1);
  // Normaliser first, then value estimates with the critic as it is now (§1.2, §1.7).
  if (options_.normalize) normalizer_.Update(obs);
  MatrixXd all(obs_size_, n + 1);
  all << obs, next;
  const MatrixXd all_n = Normalized(all);
  const MatrixXd values = critic_.Forward(all_n);  // signals x (n + 1)

  // Rewards per signal, scaled by strength (§2.5, §2.6).
  const size_t ns = signals_.size();
  MatrixXd rewards(ns, n);
  std::vector<double> sums(ns, 0.0);
  for (size_t k = 0; k < ns; ++k) {
    if (static_cast<int>(k) == gail_index_) {
      const ActionMatrix acts = Eigen::Map<const ActionMatrix>(tr.actions.data(), nb, n);
      VectorXd done = VectorXd::Zero(n);
      if (tr.terminal) done(n - 1) = 1.0;
      const bool gate = options_.gail.gate_until_updated && !discriminator_->has_updated();
      rewards.row(k) = gate ? VectorXd::Zero(n)
                            : VectorXd(signals_[k].strength *
                                       discriminator_->Reward(discriminator_->Input(
                                           all_n.leftCols(n), acts, done)));
    } else {
      rewards.row(k) = signals_[k].strength * Eigen::Map<const VectorXd>(tr.rewards.data(), n);
    }
    sums[k] = rewards.row(k).sum();
  }

  // GAE per signal; the bootstrap is V(next) except at a terminal for signals that use
  // terminal states (§1.2, §1.3).
  MatrixXd adv(ns, n), ret(ns, n);
  for (size_t k = 0; k < ns; ++k) {
    const Signal& s = signals_[k];
    const double bootstrap = (tr.terminal && s.zero_bootstrap_at_terminal) ? 0.0 : values(k, n);
    VectorXd a, g;
    ComputeGae(rewards.row(k).transpose(), values.row(k).head(n).transpose(), bootstrap, s.gamma,
               options_.lambd, a, g);
    adv.row(k) = a.transpose();
    ret.row(k) = g.transpose();
  }
  const VectorXd global_adv = adv.colwise().mean().transpose();  // mean over signals, not sum

  buf_obs_.insert(buf_obs_.end(), tr.observations.begin(), tr.observations.end());
  buf_actions_.insert(buf_actions_.end(), tr.actions.begin(), tr.actions.end());
  if (!tr.masks.empty() || buf_masked_) {
    if (!buf_masked_) {  // first masked chunk: earlier experiences had everything allowed
      buf_masks_.assign(static_cast<size_t>(buffer_count_) * dist_.total(), 1);
      buf_masked_ = true;
    }
    if (tr.masks.empty()) buf_masks_.insert(buf_masks_.end(), size_t(n) * dist_.total(), 1);
    else buf_masks_.insert(buf_masks_.end(), tr.masks.begin(), tr.masks.end());
  }
  buf_logp_.insert(buf_logp_.end(), tr.log_probs.begin(), tr.log_probs.end());
  for (int t = 0; t < n; ++t) {
    for (size_t k = 0; k < ns; ++k) {
      buf_values_.push_back(values(k, t));
      buf_returns_.push_back(ret(k, t));
    }
    buf_adv_.push_back(global_adv(t));
    buf_done_.push_back(tr.terminal && t == n - 1 ? 1.0 : 0.0);
  }
  buffer_count_ += n;
  step_ += n;
  return sums;
}

MatrixXd PpoTrainer::DiagnoseBefore(const MatrixXd& obs_n, const VectorXd& adv,
                                    UpdateDiagnostics& d) const {
  const int n = buffer_count_;
  const int ns = static_cast<int>(signals_.size());
  const double inv_n = 1.0 / n;
  const VectorXd mixed = Eigen::Map<const VectorXd>(buf_adv_.data(), n);
  d.adv_mean = mixed.mean();
  d.adv_std = std::sqrt((mixed.array() - d.adv_mean).square().mean());
  d.adv_positive = (mixed.array() > 0.0).cast<double>().mean();
  // The surrogate's advantage is the mixed one times `scale` (plus a shift): the buffer
  // normalisation's 1 / (std + 1e-10), or 1.
  const double scale =
      options_.advantage_normalization == AdvantageNormalization::kBuffer ? 1.0 / (d.adv_std + 1e-10) : 1.0;
  const MatrixXd logits = actor_.Forward(obs_n);
  VectorXd centred_logp(n);  // log pi_old(a|s) + H_old(s)
  double entropy = 0;
  for (int j = 0; j < n; ++j) {
    const double h = dist_.Entropy(logits.col(j).data());
    entropy += h;
    centred_logp(j) = buf_logp_[j] + h;
  }
  d.entropy_before = entropy * inv_n;
  d.entropy_drive = -(adv.array() * centred_logp.array()).mean();
  const auto values = Eigen::Map<const MatrixXd>(buf_values_.data(), ns, n);
  const auto returns = Eigen::Map<const MatrixXd>(buf_returns_.data(), ns, n);
  d.signals.assign(ns, SignalDiagnostics{});
  for (int k = 0; k < ns; ++k) {
    SignalDiagnostics& s = d.signals[k];
    const Eigen::ArrayXd a = (returns.row(k) - values.row(k)).transpose().array();  // G = A + V
    s.adv_mean = a.mean();
    s.adv_std = std::sqrt((a - s.adv_mean).square().mean());
    s.adv_abs_mean = a.abs().mean();
    s.return_mean = returns.row(k).mean();
    s.value_mean = values.row(k).mean();
    s.entropy_drive = -(a * (scale / ns) * centred_logp.array()).mean();
  }
  return logits;
}

void PpoTrainer::DiagnoseAfter(const MatrixXd& obs_n, const MatrixXd& logits_before,
                               UpdateDiagnostics& d) const {
  const MatrixXd logits = actor_.Forward(obs_n);
  double entropy = 0, kl = 0;
  for (Eigen::Index j = 0; j < logits.cols(); ++j) {
    entropy += dist_.Entropy(logits.col(j).data());
    kl += dist_.Kl(logits_before.col(j).data(), logits.col(j).data());
  }
  d.entropy_after = entropy / static_cast<double>(logits.cols());
  d.kl_before_after = kl / static_cast<double>(logits.cols());
}

UpdateStats PpoTrainer::Update() {
  const int n = buffer_count_;
  const int nb = dist_.num_branches(), total = dist_.total();
  const int ns = static_cast<int>(signals_.size());
  const int batch = options_.batch_size;
  UpdateStats st;
  st.step = step_;
  st.buffer = n;
  st.learning_rate = Schedule(options_.learning_rate, 1e-10);
  st.epsilon = Schedule(options_.epsilon, 0.1);
  st.beta = Schedule(options_.beta, 1e-5);
  st.has_gail = discriminator_ != nullptr;
  const double d_learning_rate = options_.gail.linear_schedule
                                     ? LinearDecay(options_.gail.learning_rate, 1e-10)
                                     : options_.gail.learning_rate;

  // Buffer-wide advantage normalisation, once per update (§1.3).
  VectorXd adv = Eigen::Map<const VectorXd>(buf_adv_.data(), n);
  if (options_.advantage_normalization == AdvantageNormalization::kBuffer)
    NormalizeAdvantages(adv, 1e-10);
  const MatrixXd obs_n = Normalized(Eigen::Map<const MatrixXd>(buf_obs_.data(), obs_size_, n));
  const MatrixXd expert_n = discriminator_ ? Normalized(expert_obs_) : MatrixXd();
  UpdateDiagnostics& dg = st.diagnostics;
  const MatrixXd logits_before = DiagnoseBefore(obs_n, adv, dg);
  std::vector<ValueHeadStats> heads;

  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  int minibatches = 0;
  VectorXd g_actor(actor_.num_params()), g_critic(critic_.num_params());
  Mlp::Cache actor_cache, critic_cache;
  for (int epoch = 0; epoch < options_.num_epoch; ++epoch) {
    Shuffle(order, rng_);
    for (int begin = 0; begin + batch <= n; begin += batch) {  // the remainder is dropped
      MatrixXd x(obs_size_, batch);
      VectorXd mb_adv(batch), old_logp(batch);
      for (int j = 0; j < batch; ++j) {
        const int i = order[begin + j];
        x.col(j) = obs_n.col(i);
        mb_adv(j) = adv(i);
        old_logp(j) = buf_logp_[i];
      }
      if (options_.advantage_normalization == AdvantageNormalization::kMinibatch)
        NormalizeAdvantages(mb_adv, 1e-8);  // CleanRL
      const ActionMatrix acts = Gather(buf_actions_, nb, order, begin, batch);
      const MaskMatrix masks = buf_masked_ ? Gather(buf_masks_, total, order, begin, batch)
                                           : MaskMatrix();
      const MatrixXd old_values = Gather(buf_values_, ns, order, begin, batch);
      const MatrixXd returns = Gather(buf_returns_, ns, order, begin, batch);

      // Policy: clipped surrogate - beta entropy.
      PolicyLossStats ps;
      MatrixXd dlogits, dvalues;
      const MatrixXd& logits = actor_.Forward(x, actor_cache);
      PolicyLoss(dist_, logits, acts, masks, old_logp, mb_adv, st.epsilon, st.beta, dlogits, &ps);
      // Critic: value_loss_coef x mean over heads of the clipped value loss.
      const MatrixXd& values = critic_.Forward(x, critic_cache);
      const double vl = ValueLoss(values, old_values, returns, st.epsilon, dvalues, &heads);
      for (int k = 0; k < ns; ++k) {
        dg.signals[k].value_squared_error += heads[k].squared_error;
        dg.signals[k].value_loss += heads[k].loss;
        dg.signals[k].value_clipped += heads[k].zeroed;
      }
      g_actor.setZero();
      g_critic.setZero();
      actor_.Backward(actor_cache, dlogits, g_actor);
      critic_.Backward(critic_cache, options_.value_loss_coef * dvalues, g_critic);
      if (options_.max_grad_norm > 0) ClipGlobalNorm(g_actor, g_critic, options_.max_grad_norm);
      actor_adam_.Step(actor_.params(), g_actor, st.learning_rate);
      critic_adam_.Step(critic_.params(), g_critic, st.learning_rate);

      st.policy_loss += ps.policy_loss;
      st.value_loss += vl;
      st.entropy += ps.entropy;
      st.approx_kl += ps.approx_kl;
      st.clip_fraction += ps.clip_fraction;

      // One discriminator step on this minibatch and as many expert samples drawn with
      // replacement (§2.4).
      if (discriminator_) {
        std::vector<int> e_idx(batch);
        for (int& e : e_idx) e = static_cast<int>(rng_.UniformInt(expert_n.cols()));
        MatrixXd e_obs(obs_size_, batch);
        ActionMatrix e_act(nb, batch);
        VectorXd e_done(batch), p_done(batch);
        for (int j = 0; j < batch; ++j) {
          e_obs.col(j) = expert_n.col(e_idx[j]);
          e_act.col(j) = expert_actions_.col(e_idx[j]);
          e_done(j) = expert_done_(e_idx[j]);
          p_done(j) = buf_done_[order[begin + j]];
        }
        const DiscriminatorStats ds = discriminator_->Update(
            discriminator_->Input(e_obs, e_act, e_done), discriminator_->Input(x, acts, p_done),
            rng_, d_learning_rate);
        st.discriminator.loss += ds.loss;
        st.discriminator.gradient_penalty += ds.gradient_penalty;
        st.discriminator.accuracy_policy += ds.accuracy_policy;
        st.discriminator.accuracy_expert += ds.accuracy_expert;
        st.discriminator.mean_d_policy += ds.mean_d_policy;
        st.discriminator.mean_d_expert += ds.mean_d_expert;
      }
      ++minibatches;
    }
  }
  if (minibatches > 0) {
    const double inv = 1.0 / minibatches;
    st.policy_loss *= inv;
    st.value_loss *= inv;
    st.entropy *= inv;
    st.approx_kl *= inv;
    st.clip_fraction *= inv;
    st.discriminator.loss *= inv;
    st.discriminator.gradient_penalty *= inv;
    st.discriminator.accuracy_policy *= inv;
    st.discriminator.accuracy_expert *= inv;
    st.discriminator.mean_d_policy *= inv;
    st.discriminator.mean_d_expert *= inv;
    for (SignalDiagnostics& s : dg.signals) {
      s.value_squared_error *= inv;
      s.value_loss *= inv;
      s.value_clipped *= inv;
    }
  }
  if (options_.behavioral_cloning.enabled) UpdateBehavioralCloning(st);
  DiagnoseAfter(obs_n, logits_before, dg);  // after BC too: the policy the next buffer acts with

  buffer_count_ = 0;
  buf_obs_.clear();
  buf_actions_.clear();
  buf_masks_.clear();
  buf_masked_ = false;
  buf_logp_.clear();
  buf_values_.clear();
  buf_returns_.clear();
  buf_adv_.clear();
  buf_done_.clear();
  return st;
}

// ML-Agents BCModule.update (components/bc/module.py), run after each PPO update (§2.7).
void PpoTrainer::UpdateBehavioralCloning(UpdateStats& st) {
  const auto& bc = options_.behavioral_cloning;
  double lr = options_.learning_rate * bc.strength;
  if (bc.steps > 0)
    lr *= std::max(0.0, 1.0 - static_cast<double>(step_) / static_cast<double>(bc.steps));
  if (lr <= 0) return;
  const int batch = bc.batch_size > 0 ? bc.batch_size : options_.batch_size;
  const int n = static_cast<int>(expert_obs_.cols());
  int batches = n / batch;
  if (bc.samples_per_update > 0) batches = std::min(batches, bc.samples_per_update / batch);
  const MatrixXd expert_n = Normalized(expert_obs_);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  double loss = 0;
  int count = 0;
  for (int epoch = 0; epoch < bc.num_epoch; ++epoch)
    BcEpoch(expert_n, expert_actions_, order, batches, batch, lr, bc_adam_, loss, count);
  st.has_bc = true;
  st.bc_loss = count > 0 ? loss / count : 0.0;
}

void PpoTrainer::BcEpoch(const MatrixXd& obs_n, const ActionMatrix& actions,
                         std::vector<int>& order, int batches, int batch, double lr, Adam& adam,
                         double& loss, int& count) {
  Shuffle(order, rng_);
  VectorXd grad(actor_.num_params());
  Mlp::Cache cache;
  for (int i = 0; i < batches; ++i) {
    MatrixXd x(obs_size_, batch);
    ActionMatrix acts(dist_.num_branches(), batch);
    for (int j = 0; j < batch; ++j) {
      x.col(j) = obs_n.col(order[i * batch + j]);
      acts.col(j) = actions.col(order[i * batch + j]);
    }
    MatrixXd dlogits;
    loss += BcLoss(dist_, actor_.Forward(x, cache), acts, dlogits);
    grad.setZero();
    actor_.Backward(cache, dlogits, grad);
    adam.Step(actor_.params(), grad, lr);
    ++count;
  }
}

double PpoTrainer::CloneBehavior(const Demonstrations& demos, int epochs, int batch_size,
                                 double learning_rate) {
  demos.Validate(obs_size_, dist_.branch_sizes());
  if (epochs < 1 || batch_size < 1 || !(learning_rate > 0))
    throw Error("warm start: expected epochs >= 1, batch_size >= 1 and learning_rate > 0");
  MatrixXd obs;
  ActionMatrix actions;
  VectorXd done;
  DemoMatrices(demos, obs_size_, dist_.num_branches(), obs, actions, done);
  const int batches = static_cast<int>(obs.cols()) / batch_size;
  if (batches == 0)
    throw Error("warm start: " + std::to_string(obs.cols()) +
                " demonstration steps, fewer than one batch of " + std::to_string(batch_size));
  const MatrixXd obs_n = Normalized(obs);
  Adam adam(actor_.num_params(), AdamOptions{});
  std::vector<int> order(obs.cols());
  std::iota(order.begin(), order.end(), 0);
  double loss = 0;
  for (int epoch = 0; epoch < epochs; ++epoch) {
    loss = 0;
    int count = 0;
    BcEpoch(obs_n, actions, order, batches, batch_size, learning_rate, adam, loss, count);
    loss /= count;
  }
  return loss;
}

Policy PpoTrainer::MakePolicy() const {
  return Policy(actor_, dist_.branch_sizes(),
                options_.normalize ? std::optional<Normalizer>(normalizer_) : std::nullopt);
}

void PpoTrainer::Save(CheckpointWriter& w) const {
  MakePolicy().Write(w);  // first, so Policy::Load needs nothing else
  w.Tag("trainer");
  w.String(TrainOptionsToYaml(options_));
  w.I64(obs_size_);
  w.Ints(dist_.branch_sizes());
  w.Ints({static_cast<int>(signals_.size()), gail_index_});
  w.I64(step_);
  w.String(rng_.State());
  WriteMlp(w, actor_);
  WriteMlp(w, critic_);
  auto& self = const_cast<PpoTrainer&>(*this);  // the Write* helpers take mutable refs
  WriteAdam(w, self.actor_adam_);
  WriteAdam(w, self.critic_adam_);
  WriteAdam(w, self.bc_adam_);
  WriteNormalizer(w, self.normalizer_);
  w.Bool(discriminator_ != nullptr);
  if (discriminator_) {
    WriteMlp(w, discriminator_->net());
    WriteAdam(w, discriminator_->adam());
    w.Bool(discriminator_->has_updated());
  }
  w.Tag("buffer");
  w.I64(buffer_count_);
  w.Doubles(buf_obs_);
  w.Ints(buf_actions_);
  w.Bool(buf_masked_);
  w.Bytes(buf_masks_);
  w.Doubles(buf_logp_);
  w.Doubles(buf_values_);
  w.Doubles(buf_returns_);
  w.Doubles(buf_adv_);
  w.Doubles(buf_done_);
}

void PpoTrainer::Load(CheckpointReader& r) {
  Policy::Read(r);  // checked through the trainer's own copy below
  r.ExpectTag("trainer");
  r.String();  // options used to write it, for people reading the checkpoint
  if (r.I64() != obs_size_) r.Fail("observation size differs from this task's");
  if (r.Ints() != dist_.branch_sizes()) r.Fail("action branches differ from this task's");
  if (r.Ints() != std::vector<int>{static_cast<int>(signals_.size()), gail_index_})
    r.Fail("reward signals differ from this configuration's");
  step_ = r.I64In(0, 1'000'000'000'000, "trainer step");
  try {
    rng_.SetState(r.String());
  } catch (const Error& e) {
    r.Fail(e.what());
  }
  ReadMlpInto(r, actor_, "actor");
  ReadMlpInto(r, critic_, "critic");
  ReadAdamInto(r, actor_adam_, actor_.num_params(), "actor");
  ReadAdamInto(r, critic_adam_, critic_.num_params(), "critic");
  ReadAdamInto(r, bc_adam_, actor_.num_params(), "behavioral cloning");
  ReadNormalizerInto(r, normalizer_, "observation normaliser");
  if (r.Bool() != (discriminator_ != nullptr)) r.Fail("GAIL presence differs");
  if (discriminator_) {
    ReadMlpInto(r, discriminator_->net(), "discriminator");
    ReadAdamInto(r, discriminator_->adam(), discriminator_->net().num_params(), "discriminator");
    discriminator_->set_has_updated(r.Bool());
  }
  r.ExpectTag("buffer");
  buffer_count_ = static_cast<int>(r.I64In(0, options_.buffer_size + options_.time_horizon, "update buffer count"));
  buf_obs_ = r.Doubles();
  buf_actions_ = r.Ints();
  buf_masked_ = r.Bool();
  buf_masks_ = r.Bytes();
  buf_logp_ = r.Doubles();
  buf_values_ = r.Doubles();
  buf_returns_ = r.Doubles();
  buf_adv_ = r.Doubles();
  buf_done_ = r.Doubles();
  const size_t n = buffer_count_;
  if (buf_obs_.size() != n * obs_size_ || buf_logp_.size() != n || buf_adv_.size() != n ||
      buf_values_.size() != n * signals_.size())
    r.Fail("update buffer is inconsistent");
  for (const std::vector<double>* v : {&buf_obs_, &buf_logp_, &buf_values_, &buf_returns_, &buf_adv_, &buf_done_})
    r.RequireFinite(v->data(), v->size(), "update buffer");
  const std::vector<int>& branches = dist_.branch_sizes();
  if (buf_actions_.size() != n * branches.size()) r.Fail("update buffer's actions are inconsistent");
  for (size_t i = 0; i < buf_actions_.size(); ++i) {
    const int size = branches[i % branches.size()];
    if (buf_actions_[i] < 0 || buf_actions_[i] >= size)
      r.Fail("update buffer's action " + std::to_string(i) + " is " + std::to_string(buf_actions_[i]) +
             ", expected 0.." + std::to_string(size - 1));
  }
}

}  // namespace rb

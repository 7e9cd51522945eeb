#pragma once
// PPO with reward signals, as ML-Agents' TF PPO trainer (release_7; docs/algorithms.md §1,
// §2). The trainer does not step environments: the training loop (train.h) feeds it
// trajectory chunks and asks for updates, as ML-Agents' AgentProcessor feeds its trainer.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "retractbench/algorithms/adam.h"
#include "retractbench/algorithms/demonstrations.h"
#include "retractbench/algorithms/gail.h"
#include "retractbench/algorithms/losses.h"
#include "retractbench/algorithms/networks.h"
#include "retractbench/algorithms/options.h"
#include "retractbench/algorithms/policy.h"

namespace rb {

class CheckpointReader;
class CheckpointWriter;

// Consecutive steps of one episode, at most time_horizon long.
struct Trajectory {
  std::vector<double> observations;     // decision-time observations, obs_size per step
  std::vector<int> actions;             // branches per step
  std::vector<std::uint8_t> masks;      // total actions per step, or empty (no masks)
  std::vector<double> log_probs;        // joint log-prob at action time
  std::vector<double> rewards;          // environment reward
  std::vector<double> next_observation; // observation after the last step (for the bootstrap)
  bool terminal = false;                // the last step ended the MDP
  int size() const { return static_cast<int>(rewards.size()); }
  void clear();
};

// Per-update diagnostics (train.h's diagnostics.csv): what the update was fed and what it did,
// to tell why a policy's entropy moves. Computing them changes no training number: they use no
// random numbers and touch no parameters.
struct SignalDiagnostics {
  // The signal's GAE advantage over the buffer, G - V_old, before the mean over signals and the
  // normalisation: mean, population std, mean of |A|.
  double adv_mean = 0, adv_std = 0, adv_abs_mean = 0;
  double return_mean = 0, value_mean = 0;  // G and V_old over the buffer
  // Means over the update's minibatches: (G - V)^2 with the critic before its step, the head's
  // clipped value loss, and the share of samples whose value gradient the clip zeroed.
  double value_squared_error = 0, value_loss = 0, value_clipped = 0;
  // This signal's part of entropy_drive: its advantage / number of signals, scaled as the
  // buffer normalisation scales the mixed advantage (the parts sum to entropy_drive up to the
  // normalisation's mean shift).
  double entropy_drive = 0;
};

struct UpdateDiagnostics {
  double adv_mean = 0, adv_std = 0;  // the mixed advantage (mean over signals), before normalisation
  double adv_positive = 0;           // share of experiences whose advantage is > 0
  // Mean joint entropy of the unmasked policy over the buffer's states, before the update (the
  // acting policy) and after it; mean KL(before || after) over the same states.
  double entropy_before = 0, entropy_after = 0, kl_before_after = 0;
  // -mean(A (log pi_old(a|s) + H_old(s))), A the advantage the surrogate sees: the first-order
  // change of entropy a policy-gradient step makes (a softmax policy's entropy falls when
  // likely actions have positive advantage). > 0: the surrogate alone pushes entropy up.
  double entropy_drive = 0;
  std::vector<SignalDiagnostics> signals;  // order of signal_names()
};

struct UpdateStats {
  std::int64_t step = 0;  // trainer step (experiences processed) at the update
  int buffer = 0;         // experiences in the buffer
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double learning_rate = 0, epsilon = 0, beta = 0;
  bool has_gail = false;
  DiscriminatorStats discriminator;  // averaged over the update's discriminator steps
  bool has_bc = false;
  double bc_loss = 0;
  UpdateDiagnostics diagnostics;
};

// GAE as ML-Agents get_gae: delta_t = r_t + gamma V_{t+1} - V_t with V_n = bootstrap,
// A = discounted sum of delta with gamma * lambda; returns G = A + V.
void ComputeGae(const Eigen::VectorXd& rewards, const Eigen::VectorXd& values, double bootstrap,
                double gamma, double lambda, Eigen::VectorXd& advantages,
                Eigen::VectorXd& returns);

class PpoTrainer {
 public:
  // `demos` is required when GAIL or BC is enabled and must outlive the trainer.
  PpoTrainer(const TrainOptions& options, int observation_size, std::vector<int> branch_sizes,
             const Demonstrations* demos);

  // Samples an action with the current policy; `log_prob` receives its joint log-prob.
  std::vector<int> Act(const std::vector<double>& observation,
                       const std::vector<std::uint8_t>& mask, double* log_prob);
  // ML-Agents' _process_trajectory: update the normaliser, evaluate values and reward signals,
  // GAE per signal, append to the update buffer, advance the step counter. Returns the
  // chunk's scaled reward sum per signal (order of signal_names()).
  std::vector<double> ProcessTrajectory(const Trajectory& trajectory);
  bool ReadyToUpdate() const { return buffer_count_ > options_.buffer_size; }
  UpdateStats Update();
  // Supervised warm start of the actor (train.h's WarmStart): `epochs` passes of minibatch
  // cross-entropy toward `demos`' actions with a fresh Adam at `learning_rate`, shuffled with
  // the trainer's RNG. Returns the last epoch's mean loss.
  double CloneBehavior(const Demonstrations& demos, int epochs, int batch_size,
                       double learning_rate);

  std::int64_t step() const { return step_; }
  const std::vector<std::string>& signal_names() const { return signal_names_; }
  Rng& rng() { return rng_; }
  Policy MakePolicy() const;
  double Schedule(double initial, double final_value) const;  // linear decay by step()
  double LinearDecay(double initial, double final_value) const;  // Schedule's, unconditionally

  // Everything needed to continue bit-identically, including the partly filled buffer.
  void Save(CheckpointWriter& w) const;
  void Load(CheckpointReader& r);

 private:
  struct Signal {
    double strength, gamma;
    bool zero_bootstrap_at_terminal;
  };
  Eigen::MatrixXd Normalized(const Eigen::MatrixXd& obs) const;
  // UpdateDiagnostics from the buffer before the update (advantages, values, the acting
  // policy; `adv`: the advantages the surrogate will see). Returns the policy's logits on
  // `obs_n`, for DiagnoseAfter.
  Eigen::MatrixXd DiagnoseBefore(const Eigen::MatrixXd& obs_n, const Eigen::VectorXd& adv,
                                 UpdateDiagnostics& d) const;
  // entropy_after and kl_before_after, once the epochs are done.
  void DiagnoseAfter(const Eigen::MatrixXd& obs_n, const Eigen::MatrixXd& logits_before,
                     UpdateDiagnostics& d) const;
  void UpdateBehavioralCloning(UpdateStats& stats);
  // One epoch of BC minibatches: shuffles `order` (kept across epochs) and takes `batches`
  // minibatches of `batch` columns of obs_n / actions in it, each an Adam step of the actor;
  // adds each minibatch's loss to `loss` and counts it.
  void BcEpoch(const Eigen::MatrixXd& obs_n, const ActionMatrix& actions, std::vector<int>& order,
               int batches, int batch, double learning_rate, Adam& adam, double& loss,
               int& count);

  TrainOptions options_;
  int obs_size_;
  MultiCategorical dist_;
  const Demonstrations* demos_;
  std::vector<Signal> signals_;
  std::vector<std::string> signal_names_;
  int gail_index_ = -1;

  Rng rng_;
  Mlp actor_, critic_;
  Adam actor_adam_, critic_adam_, bc_adam_;
  Normalizer normalizer_;
  std::unique_ptr<Discriminator> discriminator_;
  std::int64_t step_ = 0;

  // Expert data as matrices (raw observations), for GAIL and BC.
  Eigen::MatrixXd expert_obs_;
  ActionMatrix expert_actions_;
  Eigen::VectorXd expert_done_;

  // The update buffer, column per experience, appended by ProcessTrajectory.
  int buffer_count_ = 0;
  std::vector<double> buf_obs_, buf_logp_, buf_values_, buf_returns_, buf_adv_, buf_done_;
  std::vector<int> buf_actions_;
  std::vector<std::uint8_t> buf_masks_;
  bool buf_masked_ = false;
};

}  // namespace rb

#pragma once
// The GAIL discriminator of ML-Agents' TF trainer (components/reward_signals/gail): an MLP on
// the observation (optionally + one-hot action + done) ending in a sigmoid, D = P(expert),
// trained with binary cross-entropy plus a WGAN-GP gradient penalty, and giving the reward
// -log(1 - D(s) + 1e-7).
#include <Eigen/Core>

#include "retractbench/algorithms/adam.h"
#include "retractbench/algorithms/losses.h"
#include "retractbench/algorithms/networks.h"
#include "retractbench/algorithms/options.h"

namespace rb {

struct DiscriminatorStats {
  double loss = 0;               // BCE + penalty
  double gradient_penalty = 0;   // GP before its weight
  double accuracy_policy = 0;    // fraction of policy samples with D < 0.5
  double accuracy_expert = 0;    // fraction of expert samples with D > 0.5
  double mean_d_policy = 0;
  double mean_d_expert = 0;
};

class Discriminator {
 public:
  static constexpr double kEps = 1e-7;

  Discriminator() = default;
  Discriminator(const GailOptions& options, int observation_size,
                const std::vector<int>& branch_sizes, Rng& rng);

  // Network input: obs (already normalised if the trainer normalises), and if use_actions the
  // one-hot actions and the done flag, stacked per column.
  Eigen::MatrixXd Input(const Eigen::MatrixXd& obs, const ActionMatrix& actions,
                        const Eigen::VectorXd& done) const;
  Eigen::VectorXd Probability(const Eigen::MatrixXd& input) const;  // D
  // -log(1 - D + 1e-7), or with `reward: logit` log D - log(1 - D) (the pre-sigmoid output).
  Eigen::VectorXd Reward(const Eigen::MatrixXd& input) const;

  // L = -mean(log(D(e) + eps) + log(1 - D(p) + eps)) + w * GP, with g = dD/dx and
  //   one-centred:  GP = mean((sqrt(|g(x_hat)|^2 + eps) - 1)^2), x_hat = alpha e + (1 - alpha) p
  //                 elementwise (ML-Agents);
  //   zero-centred: GP = mean(|g(x_hat)|^2);   r1: GP = mean(|g(e)|^2) (alpha unused).
  // Adds dL/dparams to `grad` if given.
  double Loss(const Eigen::MatrixXd& expert, const Eigen::MatrixXd& policy,
              const Eigen::MatrixXd& alpha, Eigen::VectorXd* grad,
              DiscriminatorStats* stats) const;
  // One Adam step at `learning_rate` (the trainer applies the options' schedule); alpha ~ U(0, 1)
  // per element from `rng`.
  DiscriminatorStats Update(const Eigen::MatrixXd& expert, const Eigen::MatrixXd& policy,
                            Rng& rng, double learning_rate);

  bool has_updated() const { return has_updated_; }
  void set_has_updated(bool v) { has_updated_ = v; }
  Mlp& net() { return net_; }
  const Mlp& net() const { return net_; }
  Adam& adam() { return adam_; }

 private:
  GailOptions options_;
  MultiCategorical dist_;
  Mlp net_;
  Adam adam_;
  bool has_updated_ = false;
};

}  // namespace rb

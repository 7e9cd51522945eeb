#include "retractbench/algorithms/gail.h"

#include <cmath>

#include "retractbench/common/validate.h"

namespace rb {

Discriminator::Discriminator(const GailOptions& options, int observation_size,
                             const std::vector<int>& branch_sizes, Rng& rng)
    : options_(CheckValid(options, "reward_signals.gail")), dist_(branch_sizes) {
  const int in = observation_size + (options.use_actions ? dist_.total() + 1 : 0);
  // TF tf.layers.dense without an initializer: Glorot uniform, zero bias.
  net_ = Mlp(MlpSpec(in, options.hidden_units, options.num_layers, 1, Activation::kSwish,
                     Init::kGlorotUniform, 1.0, Init::kGlorotUniform, 1.0, true,
                     Activation::kSigmoid));
  net_.Initialize(rng);
  adam_ = Adam(net_.num_params(), AdamOptions{});
}

Eigen::MatrixXd Discriminator::Input(const Eigen::MatrixXd& obs, const ActionMatrix& actions,
                                     const Eigen::VectorXd& done) const {
  if (!options_.use_actions) return obs;
  const Eigen::Index b = obs.cols();
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(net_.input_size(), b);
  x.topRows(obs.rows()) = obs;
  for (Eigen::Index j = 0; j < b; ++j) {
    int o = static_cast<int>(obs.rows());
    for (int k = 0; k < dist_.num_branches(); ++k) {
      x(o + actions(k, j), j) = 1.0;
      o += dist_.branch_sizes()[k];
    }
    x(o, j) = done(j);
  }
  return x;
}

Eigen::VectorXd Discriminator::Probability(const Eigen::MatrixXd& input) const {
  return net_.Forward(input).row(0).transpose();
}

Eigen::VectorXd Discriminator::Reward(const Eigen::MatrixXd& input) const {
  if (options_.reward == GailReward::kLogit) {
    // log D - log(1 - D) is the sigmoid's argument: read it before the sigmoid, exact where D
    // rounds to 0 or 1.
    Mlp::Cache cache;
    net_.Forward(input, cache);
    return cache.z.back().row(0).transpose();
  }
  return -(1.0 - Probability(input).array() + kEps).log();
}

double Discriminator::Loss(const Eigen::MatrixXd& expert, const Eigen::MatrixXd& policy,
                           const Eigen::MatrixXd& alpha, Eigen::VectorXd* grad,
                           DiscriminatorStats* stats) const {
  const Eigen::Index b = expert.cols();
  const double inv_b = 1.0 / static_cast<double>(b);
  Mlp::Cache ce, cp, ci;
  const Eigen::ArrayXd de = net_.Forward(expert, ce).row(0).transpose().array();
  const Eigen::ArrayXd dp = net_.Forward(policy, cp).row(0).transpose().array();
  const double bce = -inv_b * ((de + kEps).log() + (1.0 - dp + kEps).log()).sum();

  // Gradient penalty on g = dD/dx: at the elementwise interpolation, or (R1) at the expert
  // samples, whose forward pass is already in `ce`.
  const bool r1 = options_.gradient_penalty_mode == GradientPenaltyMode::kR1;
  if (!r1) {
    const Eigen::MatrixXd x_hat =
        (alpha.array() * expert.array() + (1.0 - alpha.array()) * policy.array()).matrix();
    net_.Forward(x_hat, ci);
  }
  const Mlp::Cache& at = r1 ? ce : ci;
  Mlp::InputGradCache ig;
  const Eigen::MatrixXd g = net_.InputGradient(at, ig);
  const double w = options_.gradient_penalty;
  double gp = 0;
  Eigen::RowVectorXd coef;  // d GP / d g_j = coef_j g_j
  if (options_.gradient_penalty_mode == GradientPenaltyMode::kOneCentred) {
    const Eigen::ArrayXd norm = (g.colwise().squaredNorm().array() + kEps).sqrt().transpose();
    gp = inv_b * (norm - 1.0).square().sum();
    // d GP / d g_j = (2 / B) (n_j - 1) / n_j * g_j
    if (grad != nullptr) coef = (w * 2.0 * inv_b * (norm - 1.0) / norm).matrix().transpose();
  } else {
    gp = inv_b * g.colwise().squaredNorm().sum();  // mean |g_j|^2
    if (grad != nullptr) coef = Eigen::RowVectorXd::Constant(g.cols(), w * 2.0 * inv_b);
  }

  if (grad != nullptr) {
    net_.Backward(ce, (-inv_b / (de + kEps)).matrix().transpose(), *grad);
    net_.Backward(cp, (inv_b / (1.0 - dp + kEps)).matrix().transpose(), *grad);
    const Eigen::MatrixXd g_bar = g.array().rowwise() * coef.array();
    net_.BackwardInputGradient(at, ig, g_bar, *grad);
  }
  if (stats != nullptr) {
    stats->loss = bce + w * gp;
    stats->gradient_penalty = gp;
    stats->accuracy_expert = (de > 0.5).cast<double>().mean();
    stats->accuracy_policy = (dp < 0.5).cast<double>().mean();
    stats->mean_d_expert = de.mean();
    stats->mean_d_policy = dp.mean();
  }
  return bce + w * gp;
}

DiscriminatorStats Discriminator::Update(const Eigen::MatrixXd& expert,
                                         const Eigen::MatrixXd& policy, Rng& rng,
                                         double learning_rate) {
  Eigen::MatrixXd alpha(expert.rows(), expert.cols());
  for (Eigen::Index j = 0; j < alpha.cols(); ++j)
    for (Eigen::Index i = 0; i < alpha.rows(); ++i) alpha(i, j) = rng.Uniform();
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(net_.num_params());
  DiscriminatorStats stats;
  Loss(expert, policy, alpha, &grad, &stats);
  adam_.Step(net_.params(), grad, learning_rate);
  has_updated_ = true;
  return stats;
}

}  // namespace rb

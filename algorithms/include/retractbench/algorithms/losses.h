#pragma once
// The multi-discrete action distribution and the PPO / BC losses, each with its gradient with
// respect to the network outputs (logits, values). Network backprop takes it from there.
//
// Layout: logits are (total x B), branches stacked in order; actions are (branches x B) ints;
// masks are (total x B) bytes (1 = allowed) or empty (all allowed).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "retractbench/common/random.h"

namespace rb {

using ActionMatrix = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic>;
using MaskMatrix = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>;

// One categorical per branch with ML-Agents' TF masking (tf/models.py
// create_discrete_action_masking_layer): p = softmax(l) + 1e-7, p *= mask, p /= sum(p), and
// log-probabilities log(p + 1e-7) renormalised. Joint log-prob and entropy are sums over
// branches; the entropy is that of the unmasked softmax, as in TF's _create_entropy.
class MultiCategorical {
 public:
  static constexpr double kEps = 1e-7;

  MultiCategorical() = default;
  explicit MultiCategorical(std::vector<int> branch_sizes);
  const std::vector<int>& branch_sizes() const { return sizes_; }
  int num_branches() const { return static_cast<int>(sizes_.size()); }
  int total() const { return total_; }

  // Masked, renormalised probabilities of one sample (`mask` may be null).
  void Probs(const double* logits, const std::uint8_t* mask, double* probs) const;
  double LogProb(const double* logits, const std::uint8_t* mask, const int* actions) const;
  double Entropy(const double* logits) const;
  // Samples each branch from its masked probabilities (never a masked action), or takes the
  // most probable action if `greedy`.
  void Sample(const double* logits, const std::uint8_t* mask, Rng& rng, bool greedy,
              int* actions) const;
  // dlogits += scale * d LogProb / d logits, and dlogits += scale * d Entropy / d logits.
  void LogProbGrad(const double* logits, const std::uint8_t* mask, const int* actions,
                   double scale, double* dlogits) const;
  void EntropyGrad(const double* logits, double scale, double* dlogits) const;
  // KL(p || q) of the unmasked softmaxes of two logit vectors, summed over branches (the
  // diagnostics' measure of how far an update moved the policy).
  double Kl(const double* p_logits, const double* q_logits) const;

 private:
  std::vector<int> sizes_, offsets_;
  int total_ = 0;
};

struct PolicyLossStats {
  double policy_loss = 0;  // clipped surrogate, without the entropy term
  double entropy = 0;      // mean joint entropy
  double approx_kl = 0;    // mean((r - 1) - log r), CleanRL's estimator
  double clip_fraction = 0;
};

// L = -mean(min(r A, clip(r, 1-eps, 1+eps) A)) - beta mean(H), r = exp(logp - old_logp).
// Writes dL/dlogits into `dlogits` (resized). Returns L.
double PolicyLoss(const MultiCategorical& dist, const Eigen::MatrixXd& logits,
                  const ActionMatrix& actions, const MaskMatrix& masks,
                  const Eigen::VectorXd& old_log_probs, const Eigen::VectorXd& advantages,
                  double epsilon, double beta, Eigen::MatrixXd& dlogits, PolicyLossStats* stats);

// One value head's share of ValueLoss, means over the batch (diagnostics only).
struct ValueHeadStats {
  double loss = 0;           // max((G - V)^2, (G - V_clip)^2): the head's clipped loss
  double squared_error = 0;  // (G - V)^2, the critic's error before the step
  double zeroed = 0;         // share of samples whose gradient the clip zeroed (V_clip taken,
                             // |V - V_old| > eps)
};

// L_V = mean over heads and samples of max((G - V)^2, (G - V_clip)^2),
// V_clip = V_old + clip(V - V_old, -eps, eps). Values are (heads x B). Writes dL_V/dV. If
// `heads` is given it receives one ValueHeadStats per head (the returned loss is unchanged).
double ValueLoss(const Eigen::MatrixXd& values, const Eigen::MatrixXd& old_values,
                 const Eigen::MatrixXd& returns, double epsilon, Eigen::MatrixXd& dvalues,
                 std::vector<ValueHeadStats>* heads = nullptr);

// ML-Agents behavioural cloning (bc/model.py, discrete): mean over samples and all logits of
// -log(softmax_branch(l) + 1e-7) * onehot(expert action), masks forced to ones.
double BcLoss(const MultiCategorical& dist, const Eigen::MatrixXd& logits,
              const ActionMatrix& actions, Eigen::MatrixXd& dlogits);

}  // namespace rb

#include "retractbench/algorithms/losses.h"

#include <algorithm>
#include <cmath>

#include "retractbench/common/error.h"

namespace rb {
namespace {

// Stable softmax of n logits.
void Softmax(const double* l, int n, double* p) {
  double m = l[0];
  for (int i = 1; i < n; ++i) m = std::max(m, l[i]);
  double s = 0;
  for (int i = 0; i < n; ++i) s += (p[i] = std::exp(l[i] - m));
  for (int i = 0; i < n; ++i) p[i] /= s;
}

// Backprop through softmax: given c = dL/dp, dL/dl_i = p_i (c_i - sum_j c_j p_j).
void SoftmaxBackward(const double* p, const double* c, int n, double scale, double* dl) {
  double cp = 0;
  for (int j = 0; j < n; ++j) cp += c[j] * p[j];
  for (int i = 0; i < n; ++i) dl[i] += scale * p[i] * (c[i] - cp);
}

constexpr int kMaxBranch = 64;

}  // namespace

MultiCategorical::MultiCategorical(std::vector<int> branch_sizes) : sizes_(std::move(branch_sizes)) {
  for (int s : sizes_) {
    if (s < 1 || s > kMaxBranch) throw Error("action branch sizes must be in [1, 64]");
    offsets_.push_back(total_);
    total_ += s;
  }
}

void MultiCategorical::Probs(const double* logits, const std::uint8_t* mask, double* probs) const {
  for (size_t b = 0; b < sizes_.size(); ++b) {
    const int n = sizes_[b], o = offsets_[b];
    Softmax(logits + o, n, probs + o);
    double s = 0;
    for (int i = 0; i < n; ++i) {
      probs[o + i] = (probs[o + i] + kEps) * (mask ? mask[o + i] : 1);
      s += probs[o + i];
    }
    if (!std::isfinite(s)) {
      throw Error("policy: the action probabilities are not finite (NaN or inf in the network's output; "
                  "a diverged training or a damaged checkpoint)");
    }
    if (s <= 0) throw Error("action mask disallows every action of a branch");
    for (int i = 0; i < n; ++i) probs[o + i] /= s;
  }
}

double MultiCategorical::LogProb(const double* logits, const std::uint8_t* mask,
                                 const int* actions) const {
  double p[kMaxBranch * 8];
  std::vector<double> big;
  double* probs = p;
  if (total_ > kMaxBranch * 8) {
    big.resize(total_);
    probs = big.data();
  }
  Probs(logits, mask, probs);
  double lp = 0;
  for (size_t b = 0; b < sizes_.size(); ++b) {
    // TF takes log_softmax of log(p + eps); sum(p + eps) = 1 + n eps, hence the constant.
    lp += std::log(probs[offsets_[b] + actions[b]] + kEps) - std::log1p(sizes_[b] * kEps);
  }
  return lp;
}

double MultiCategorical::Entropy(const double* logits) const {
  double h = 0;
  double p[kMaxBranch];
  for (size_t b = 0; b < sizes_.size(); ++b) {
    const int n = sizes_[b];
    Softmax(logits + offsets_[b], n, p);
    for (int i = 0; i < n; ++i)
      if (p[i] > 0) h -= p[i] * std::log(p[i]);
  }
  return h;
}

void MultiCategorical::Sample(const double* logits, const std::uint8_t* mask, Rng& rng,
                              bool greedy, int* actions) const {
  double p[kMaxBranch];
  for (size_t b = 0; b < sizes_.size(); ++b) {
    const int n = sizes_[b], o = offsets_[b];
    Softmax(logits + o, n, p);
    double s = 0;
    for (int i = 0; i < n; ++i) s += (p[i] = (p[i] + kEps) * (mask ? mask[o + i] : 1));
    if (!std::isfinite(s)) {
      throw Error("policy: the action probabilities are not finite (NaN or inf in the network's output; "
                  "a diverged training or a damaged checkpoint)");
    }
    if (s <= 0) throw Error("action mask disallows every action of a branch");
    int a = 0;
    if (greedy) {
      for (int i = 1; i < n; ++i)
        if (p[i] > p[a]) a = i;
    } else {
      const double u = rng.Uniform() * s;
      double c = 0;
      a = -1;
      for (int i = 0; i < n; ++i) {
        c += p[i];
        if (p[i] > 0) a = i;  // the last allowed action absorbs rounding at the top
        if (u < c && p[i] > 0) break;
      }
    }
    actions[b] = a;
  }
}

void MultiCategorical::LogProbGrad(const double* logits, const std::uint8_t* mask,
                                   const int* actions, double scale, double* dlogits) const {
  double p[kMaxBranch], c[kMaxBranch];
  for (size_t b = 0; b < sizes_.size(); ++b) {
    const int n = sizes_[b], o = offsets_[b], a = actions[b];
    Softmax(logits + o, n, p);
    // p_hat = (p + eps) m, S = sum p_hat, p~ = p_hat / S; d log(p~_a + eps) / dp_j:
    //   c_j = (m_a delta_aj / S - p_hat_a m_j / S^2) / (p~_a + eps)
    double s = 0;
    for (int i = 0; i < n; ++i) s += (p[i] + kEps) * (mask ? mask[o + i] : 1);
    const double ma = mask ? mask[o + a] : 1;
    const double p_hat_a = (p[a] + kEps) * ma;
    const double inv = 1.0 / (p_hat_a / s + kEps);
    for (int j = 0; j < n; ++j) {
      const double mj = mask ? mask[o + j] : 1;
      c[j] = inv * ((j == a ? ma / s : 0.0) - p_hat_a * mj / (s * s));
    }
    SoftmaxBackward(p, c, n, scale, dlogits + o);
  }
}

void MultiCategorical::EntropyGrad(const double* logits, double scale, double* dlogits) const {
  double p[kMaxBranch];
  for (size_t b = 0; b < sizes_.size(); ++b) {
    const int n = sizes_[b], o = offsets_[b];
    Softmax(logits + o, n, p);
    double h = 0;
    for (int i = 0; i < n; ++i)
      if (p[i] > 0) h -= p[i] * std::log(p[i]);
    // dH/dl_i = -p_i (log p_i + H)
    for (int i = 0; i < n; ++i)
      if (p[i] > 0) dlogits[o + i] += scale * -p[i] * (std::log(p[i]) + h);
  }
}

double MultiCategorical::Kl(const double* p_logits, const double* q_logits) const {
  double p[kMaxBranch], q[kMaxBranch];
  double kl = 0;
  for (size_t b = 0; b < sizes_.size(); ++b) {
    const int n = sizes_[b], o = offsets_[b];
    Softmax(p_logits + o, n, p);
    Softmax(q_logits + o, n, q);
    for (int i = 0; i < n; ++i)
      if (p[i] > 0) kl += p[i] * (std::log(p[i]) - std::log(q[i]));
  }
  return kl;
}

double PolicyLoss(const MultiCategorical& dist, const Eigen::MatrixXd& logits,
                  const ActionMatrix& actions, const MaskMatrix& masks,
                  const Eigen::VectorXd& old_log_probs, const Eigen::VectorXd& advantages,
                  double epsilon, double beta, Eigen::MatrixXd& dlogits, PolicyLossStats* stats) {
  const Eigen::Index batch = logits.cols();
  dlogits = Eigen::MatrixXd::Zero(logits.rows(), batch);
  const bool masked = masks.size() > 0;
  double surrogate = 0, entropy = 0, kl = 0, clipped = 0;
  const double inv_b = 1.0 / static_cast<double>(batch);
  for (Eigen::Index j = 0; j < batch; ++j) {
    const double* l = logits.col(j).data();
    const std::uint8_t* m = masked ? masks.col(j).data() : nullptr;
    const int* a = actions.col(j).data();
    const double log_ratio = dist.LogProb(l, m, a) - old_log_probs(j);
    const double r = std::exp(log_ratio);
    const double adv = advantages(j);
    const double unclipped = r * adv;
    const double clipped_term = std::clamp(r, 1.0 - epsilon, 1.0 + epsilon) * adv;
    // tf.minimum passes the gradient to its first argument on ties.
    if (unclipped <= clipped_term) {
      surrogate += unclipped;
      dist.LogProbGrad(l, m, a, -inv_b * unclipped, dlogits.col(j).data());  // d(rA)/dlogp = rA
    } else {
      surrogate += clipped_term;  // constant in the parameters
    }
    const double h = dist.Entropy(l);
    entropy += h;
    dist.EntropyGrad(l, -beta * inv_b, dlogits.col(j).data());
    kl += (r - 1.0) - log_ratio;
    if (std::abs(r - 1.0) > epsilon) clipped += 1;
  }
  const double policy_loss = -surrogate * inv_b;
  if (stats) {
    stats->policy_loss = policy_loss;
    stats->entropy = entropy * inv_b;
    stats->approx_kl = kl * inv_b;
    stats->clip_fraction = clipped * inv_b;
  }
  return policy_loss - beta * entropy * inv_b;
}

double ValueLoss(const Eigen::MatrixXd& values, const Eigen::MatrixXd& old_values,
                 const Eigen::MatrixXd& returns, double epsilon, Eigen::MatrixXd& dvalues,
                 std::vector<ValueHeadStats>* head_stats) {
  const Eigen::Index heads = values.rows(), batch = values.cols();
  dvalues.resize(heads, batch);
  const double scale = 1.0 / static_cast<double>(heads * batch);
  double loss = 0;
  if (head_stats != nullptr) head_stats->assign(static_cast<size_t>(heads), ValueHeadStats{});
  for (Eigen::Index j = 0; j < batch; ++j) {
    for (Eigen::Index k = 0; k < heads; ++k) {
      const double v = values(k, j), v_old = old_values(k, j), g = returns(k, j);
      const double dv = v - v_old;
      const double v_clip = v_old + std::clamp(dv, -epsilon, epsilon);
      const double a = (g - v) * (g - v), b = (g - v_clip) * (g - v_clip);
      // tf.maximum passes the gradient to its first argument on ties.
      bool zeroed = false;
      if (a >= b) {
        loss += a;
        dvalues(k, j) = scale * 2.0 * (v - g);
      } else {
        loss += b;
        const bool inside = dv >= -epsilon && dv <= epsilon;
        dvalues(k, j) = inside ? scale * 2.0 * (v_clip - g) : 0.0;
        zeroed = !inside;
      }
      if (head_stats != nullptr) {
        ValueHeadStats& h = (*head_stats)[static_cast<size_t>(k)];
        h.loss += std::max(a, b);
        h.squared_error += a;
        h.zeroed += zeroed ? 1.0 : 0.0;
      }
    }
  }
  if (head_stats != nullptr)
    for (ValueHeadStats& h : *head_stats) {
      h.loss /= static_cast<double>(batch);
      h.squared_error /= static_cast<double>(batch);
      h.zeroed /= static_cast<double>(batch);
    }
  return loss * scale;
}

double BcLoss(const MultiCategorical& dist, const Eigen::MatrixXd& logits,
              const ActionMatrix& actions, Eigen::MatrixXd& dlogits) {
  const Eigen::Index batch = logits.cols();
  dlogits = Eigen::MatrixXd::Zero(logits.rows(), batch);
  const double scale = 1.0 / static_cast<double>(batch * dist.total());
  double loss = 0;
  double p[kMaxBranch], c[kMaxBranch];
  int o = 0;
  for (int b = 0; b < dist.num_branches(); ++b) {
    const int n = dist.branch_sizes()[b];
    for (Eigen::Index j = 0; j < batch; ++j) {
      Softmax(logits.col(j).data() + o, n, p);
      const int a = actions(b, j);
      loss -= std::log(p[a] + MultiCategorical::kEps);
      for (int i = 0; i < n; ++i) c[i] = (i == a) ? -1.0 / (p[a] + MultiCategorical::kEps) : 0.0;
      SoftmaxBackward(p, c, n, scale, dlogits.col(j).data() + o);
    }
    o += n;
  }
  return loss * scale;
}

}  // namespace rb

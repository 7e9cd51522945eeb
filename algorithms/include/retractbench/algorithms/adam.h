#pragma once
// Adam as TensorFlow 1 implements it (the optimiser of ML-Agents' TF trainer):
//   m = b1 m + (1-b1) g,  v = b2 v + (1-b2) g^2,
//   lr_t = lr sqrt(1 - b2^t) / (1 - b1^t),   theta -= lr_t m / (sqrt(v) + eps).
// (PyTorch adds eps to the bias-corrected sqrt(v) instead; the difference only matters while
// sqrt(v) is comparable to eps.)
#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace rb {

struct AdamOptions {
  double beta1 = 0.9;     // decay of the first-moment average, [0, 1)
  double beta2 = 0.999;   // decay of the second-moment average, [0, 1)
  double epsilon = 1e-8;  // added to sqrt(v), [0, 1]; TF default, CleanRL uses 1e-5

  bool IsValid(std::string* why) const;
};

class Adam {
 public:
  Adam() = default;
  Adam(Eigen::Index size, AdamOptions options);
  void Step(Eigen::VectorXd& params, const Eigen::VectorXd& grad, double learning_rate);

  // State, for checkpoints.
  Eigen::VectorXd& m() { return m_; }
  Eigen::VectorXd& v() { return v_; }
  std::int64_t& t() { return t_; }

 private:
  AdamOptions options_;
  Eigen::VectorXd m_, v_;
  std::int64_t t_ = 0;
};

// Scales the gradients so that their joint L2 norm is at most max_norm (CleanRL's
// clip_grad_norm_ over all parameters). Returns the norm before clipping.
double ClipGlobalNorm(Eigen::VectorXd& a, Eigen::VectorXd& b, double max_norm);

}  // namespace rb

#include "retractbench/algorithms/adam.h"

#include <cmath>

#include "retractbench/common/error.h"
#include "retractbench/common/validate.h"

namespace rb {

bool AdamOptions::IsValid(std::string* why) const {
  return valid::That(why, beta1 >= 0 && beta1 < 1, "beta1", "a number in [0, 1), got " + valid::Shown(beta1)) &&
         valid::That(why, beta2 >= 0 && beta2 < 1, "beta2", "a number in [0, 1), got " + valid::Shown(beta2)) &&
         valid::InRange(why, "epsilon", epsilon, 0.0, 1.0);
}

Adam::Adam(Eigen::Index size, AdamOptions options)
    : options_(CheckValid(options, "Adam")), m_(Eigen::VectorXd::Zero(size)), v_(Eigen::VectorXd::Zero(size)) {}

void Adam::Step(Eigen::VectorXd& params, const Eigen::VectorXd& grad, double learning_rate) {
  if (params.size() != m_.size() || grad.size() != m_.size())
    throw Error("Adam::Step: parameter size mismatch");
  ++t_;
  const double b1 = options_.beta1, b2 = options_.beta2;
  m_ = b1 * m_ + (1.0 - b1) * grad;
  v_ = b2 * v_ + (1.0 - b2) * grad.cwiseAbs2();
  const double td = static_cast<double>(t_);
  const double lr_t = learning_rate * std::sqrt(1.0 - std::pow(b2, td)) / (1.0 - std::pow(b1, td));
  params.array() -= lr_t * m_.array() / (v_.array().sqrt() + options_.epsilon);
}

double ClipGlobalNorm(Eigen::VectorXd& a, Eigen::VectorXd& b, double max_norm) {
  const double norm = std::sqrt(a.squaredNorm() + b.squaredNorm());
  if (max_norm > 0 && norm > max_norm) {
    // torch.nn.utils.clip_grad_norm_ uses max_norm / (norm + 1e-6).
    const double scale = max_norm / (norm + 1e-6);
    a *= scale;
    b *= scale;
  }
  return norm;
}

}  // namespace rb

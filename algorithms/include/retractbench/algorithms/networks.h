#pragma once
// Multi-layer perceptrons on Eigen with hand-derived backpropagation.
//
// Samples are columns: an input batch is (input_size x B), an output batch (output_size x B).
// All parameters of a network live in one contiguous vector (per layer: W column-major, then
// b), so Adam, checkpoints and finite-difference tests treat a network as one flat vector.
//
// Besides the usual backward pass, Mlp computes the gradient of a scalar output with respect
// to the input, g = dy/dx, and backpropagates a loss on g to the weights (the second-order
// terms the discriminator's gradient penalty needs; WGAN-GP, ML-Agents GAIL).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "retractbench/common/random.h"

namespace rb {

enum class Activation { kIdentity, kSwish, kTanh, kRelu, kSigmoid };
// "identity", "swish", "tanh", "relu", "sigmoid"; throws rb::Error otherwise.
Activation ParseActivation(const std::string& name);
std::string ActivationName(Activation a);

enum class Init {
  kVarianceScaling,  // TF1 variance_scaling(scale), fan_in, truncated normal (ML-Agents hidden
                     // layers scale 1.0, policy heads scale 0.01)
  kGlorotUniform,    // TF's default for tf.layers.dense (ML-Agents value heads, discriminator)
  kOrthogonal,       // CleanRL: orthogonal with gain `scale` (sqrt(2) hidden, 0.01, 1.0)
  kZero,
};

struct LayerSpec {
  int in = 0;
  int out = 0;
  Activation activation = Activation::kIdentity;
  bool bias = true;  // biases always start at zero
  Init init = Init::kVarianceScaling;
  double scale = 1.0;  // variance-scaling scale or orthogonal gain
};

// `num_layers` hidden layers of `hidden` units with `activation`, then a linear output layer.
std::vector<LayerSpec> MlpSpec(int in, int hidden, int num_layers, int out, Activation activation,
                               Init hidden_init, double hidden_scale, Init out_init,
                               double out_scale, bool out_bias,
                               Activation out_activation = Activation::kIdentity);

class Mlp {
 public:
  // Intermediate values of a forward pass: z[k] = W_k h[k] + b_k, h[k+1] = act_k(z[k]);
  // sig[k] = sigmoid(z[k]) for Swish layers (empty otherwise).
  struct Cache {
    std::vector<Eigen::MatrixXd> z, h, sig;
  };
  // Intermediate values of the input-gradient pass (see networks.cpp).
  struct InputGradCache {
    std::vector<Eigen::MatrixXd> u, v;
  };

  Mlp() = default;
  explicit Mlp(std::vector<LayerSpec> layers);

  void Initialize(Rng& rng);  // weights by each layer's Init, biases zero

  int input_size() const { return layers_.front().in; }
  int output_size() const { return layers_.back().out; }
  const std::vector<LayerSpec>& layers() const { return layers_; }
  // Batch products through the AVX2 kernel where it applies (products.h), the same bits as
  // Eigen's; false: Eigen's everywhere (for the tests that compare the two).
  void set_fast_products(bool fast) { fast_products_ = fast; }
  Eigen::VectorXd& params() { return params_; }
  const Eigen::VectorXd& params() const { return params_; }
  Eigen::Index num_params() const { return params_.size(); }

  // Forward pass; fills `cache` and returns the output (a reference into the cache).
  const Eigen::MatrixXd& Forward(const Eigen::MatrixXd& x, Cache& cache) const;
  Eigen::MatrixXd Forward(const Eigen::MatrixXd& x) const;

  // Adds dL/dparams to `grad` (size num_params()) given dL/dy (output_size x B). If `dx` is
  // given, it receives dL/dx.
  void Backward(const Cache& cache, const Eigen::MatrixXd& dy, Eigen::VectorXd& grad,
                Eigen::MatrixXd* dx = nullptr) const;

  // For a network with one output: column j of the result is d y_j / d x_j (input_size x B).
  Eigen::MatrixXd InputGradient(const Cache& cache, InputGradCache& ig) const;
  // Given dL/dg for g = InputGradient(...), adds dL/dparams to `grad`, where L depends on the
  // parameters through g (both through the weights in the gradient pass and through the
  // forward activations).
  void BackwardInputGradient(const Cache& cache, const InputGradCache& ig,
                             const Eigen::MatrixXd& g_bar, Eigen::VectorXd& grad) const;

 private:
  Eigen::Map<const Eigen::MatrixXd> W(size_t k) const;
  Eigen::Map<const Eigen::VectorXd> b(size_t k) const;
  // Backward pass with extra gradients injected at the pre-activations (z_bar may be null).
  void BackwardImpl(const Cache& cache, const Eigen::MatrixXd* dy,
                    const std::vector<Eigen::MatrixXd>* z_bar, Eigen::VectorXd& grad,
                    Eigen::MatrixXd* dx) const;

  // out = W_k x, out = W_k^T y, grad's W_k += a b^T.
  void Product(size_t k, const Eigen::MatrixXd& x, Eigen::MatrixXd& out) const;
  void TransposedProduct(size_t k, const Eigen::MatrixXd& y, Eigen::MatrixXd& out) const;
  void AddOuter(size_t k, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::VectorXd& grad) const;

  std::vector<LayerSpec> layers_;
  std::vector<Eigen::Index> offset_;  // start of W_k in params_; b_k follows it
  bool fast_products_ = true;
  Eigen::VectorXd params_;
};

// Running observation statistics as ML-Agents' TF normaliser: batched Welford updates, the
// first batch initialises mean and variance, and normalised values are clipped to +-5.
class Normalizer {
 public:
  Normalizer() = default;
  explicit Normalizer(int size);
  void Update(const Eigen::MatrixXd& x);  // columns are samples
  Eigen::MatrixXd Apply(const Eigen::MatrixXd& x) const;
  int size() const { return static_cast<int>(mean_.size()); }
  double steps() const { return steps_; }
  // For checkpoints.
  Eigen::VectorXd& mean() { return mean_; }
  Eigen::VectorXd& m2() { return m2_; }
  double& steps_ref() { return steps_; }

 private:
  Eigen::VectorXd mean_, m2_;
  double steps_ = 0.0;
};

}  // namespace rb

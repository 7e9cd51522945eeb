#include "retractbench/algorithms/networks.h"

#include <Eigen/QR>
#include <cmath>

#include "products.h"
#include "retractbench/common/error.h"

namespace rb {
namespace {

using Eigen::ArrayXXd;
using Eigen::MatrixXd;

ArrayXXd Sigmoid(const ArrayXXd& z) { return (1.0 + (-z).exp()).inverse(); }

// Activation values. For Swish the sigmoid of z is kept in `sig` (needed again by the
// derivatives; exp dominates the cost of these small networks).
void Apply(Activation a, const MatrixXd& z, MatrixXd& h, MatrixXd& sig) {
  switch (a) {
    case Activation::kIdentity: h = z; return;
    case Activation::kSwish:
      sig = Sigmoid(z.array()).matrix();
      h = (z.array() * sig.array()).matrix();
      return;
    case Activation::kTanh: h = z.array().tanh().matrix(); return;
    case Activation::kRelu: h = z.array().max(0.0).matrix(); return;
    case Activation::kSigmoid: h = Sigmoid(z.array()).matrix(); return;
  }
}

// First derivative a'(z), from z, h = a(z) and (Swish) sig = sigmoid(z).
ArrayXXd Derivative(Activation a, const MatrixXd& z, const MatrixXd& h, const MatrixXd& sig) {
  switch (a) {
    case Activation::kIdentity: return ArrayXXd::Ones(z.rows(), z.cols());
    case Activation::kSwish: return sig.array() * (1.0 + z.array() * (1.0 - sig.array()));
    case Activation::kTanh: return 1.0 - h.array().square();
    case Activation::kRelu: return (z.array() > 0.0).cast<double>();
    case Activation::kSigmoid: return h.array() * (1.0 - h.array());
  }
  return ArrayXXd::Ones(z.rows(), z.cols());
}

// Second derivative a''(z) (zero for the piecewise-linear ones).
ArrayXXd SecondDerivative(Activation a, const MatrixXd& z, const MatrixXd& h, const MatrixXd& sig) {
  switch (a) {
    case Activation::kIdentity:
    case Activation::kRelu: return ArrayXXd::Zero(z.rows(), z.cols());
    case Activation::kSwish: {
      // swish = z s;  swish'' = s(1-s)(2 + z(1-2s)).
      const auto s = sig.array();
      return s * (1.0 - s) * (2.0 + z.array() * (1.0 - 2.0 * s));
    }
    case Activation::kTanh: return -2.0 * h.array() * (1.0 - h.array().square());
    case Activation::kSigmoid:
      return h.array() * (1.0 - h.array()) * (1.0 - 2.0 * h.array());
  }
  return ArrayXXd::Zero(z.rows(), z.cols());
}

}  // namespace

Activation ParseActivation(const std::string& name) {
  if (name == "identity") return Activation::kIdentity;
  if (name == "swish") return Activation::kSwish;
  if (name == "tanh") return Activation::kTanh;
  if (name == "relu") return Activation::kRelu;
  if (name == "sigmoid") return Activation::kSigmoid;
  throw Error("unknown activation '" + name + "' (expected swish, tanh, relu, identity, sigmoid)");
}

std::string ActivationName(Activation a) {
  switch (a) {
    case Activation::kIdentity: return "identity";
    case Activation::kSwish: return "swish";
    case Activation::kTanh: return "tanh";
    case Activation::kRelu: return "relu";
    case Activation::kSigmoid: return "sigmoid";
  }
  return "?";
}

std::vector<LayerSpec> MlpSpec(int in, int hidden, int num_layers, int out, Activation activation,
                               Init hidden_init, double hidden_scale, Init out_init,
                               double out_scale, bool out_bias, Activation out_activation) {
  std::vector<LayerSpec> layers;
  int width = in;
  for (int i = 0; i < num_layers; ++i) {
    layers.push_back({width, hidden, activation, true, hidden_init, hidden_scale});
    width = hidden;
  }
  layers.push_back({width, out, out_activation, out_bias, out_init, out_scale});
  return layers;
}

Mlp::Mlp(std::vector<LayerSpec> layers) : layers_(std::move(layers)) {
  if (layers_.empty()) throw Error("Mlp needs at least one layer");
  Eigen::Index n = 0;
  for (size_t k = 0; k < layers_.size(); ++k) {
    if (k > 0 && layers_[k].in != layers_[k - 1].out)
      throw Error("Mlp: layer sizes do not chain");
    offset_.push_back(n);
    n += Eigen::Index(layers_[k].in) * layers_[k].out + layers_[k].out;  // b stored even if unused
  }
  params_ = Eigen::VectorXd::Zero(n);
}

Eigen::Map<const MatrixXd> Mlp::W(size_t k) const {
  return {params_.data() + offset_[k], layers_[k].out, layers_[k].in};
}
Eigen::Map<const Eigen::VectorXd> Mlp::b(size_t k) const {
  return {params_.data() + offset_[k] + Eigen::Index(layers_[k].in) * layers_[k].out,
          layers_[k].out};
}

void Mlp::Initialize(Rng& rng) {
  params_.setZero();
  for (size_t k = 0; k < layers_.size(); ++k) {
    const LayerSpec& l = layers_[k];
    Eigen::Map<MatrixXd> w(params_.data() + offset_[k], l.out, l.in);
    switch (l.init) {
      case Init::kVarianceScaling: {
        // TF1 VarianceScaling(mode=fan_in, distribution=truncated_normal): the constant is the
        // standard deviation of a unit normal truncated to +-2.
        const double stddev = std::sqrt(l.scale / l.in) / 0.87962566103423978;
        for (Eigen::Index j = 0; j < w.cols(); ++j)
          for (Eigen::Index i = 0; i < w.rows(); ++i) w(i, j) = stddev * rng.TruncatedNormal();
        break;
      }
      case Init::kGlorotUniform: {
        const double limit = std::sqrt(6.0 / (l.in + l.out));
        for (Eigen::Index j = 0; j < w.cols(); ++j)
          for (Eigen::Index i = 0; i < w.rows(); ++i) w(i, j) = rng.Uniform(-limit, limit);
        break;
      }
      case Init::kOrthogonal: {
        // As torch.nn.init.orthogonal_: QR of a normal matrix with the tall side first, signs
        // fixed by diag(R) so the distribution is uniform (Haar).
        const bool tall = l.out >= l.in;
        MatrixXd a(tall ? l.out : l.in, tall ? l.in : l.out);
        for (Eigen::Index j = 0; j < a.cols(); ++j)
          for (Eigen::Index i = 0; i < a.rows(); ++i) a(i, j) = rng.Normal();
        Eigen::HouseholderQR<MatrixXd> qr(a);
        MatrixXd q = qr.householderQ() * MatrixXd::Identity(a.rows(), a.cols());
        const MatrixXd r = qr.matrixQR().topRows(a.cols()).triangularView<Eigen::Upper>();
        for (Eigen::Index j = 0; j < q.cols(); ++j)
          if (r(j, j) < 0) q.col(j) *= -1.0;
        w = l.scale * (tall ? q : MatrixXd(q.transpose()));
        break;
      }
      case Init::kZero: w.setZero(); break;
    }
  }
}

const MatrixXd& Mlp::Forward(const MatrixXd& x, Cache& cache) const {
  if (x.rows() != input_size()) throw Error("Mlp::Forward: input size mismatch");
  const size_t n = layers_.size();
  cache.z.resize(n);
  cache.h.resize(n + 1);
  cache.sig.resize(n);
  cache.h[0] = x;
  for (size_t k = 0; k < n; ++k) {
    Product(k, cache.h[k], cache.z[k]);
    if (layers_[k].bias) cache.z[k].colwise() += b(k);
    Apply(layers_[k].activation, cache.z[k], cache.h[k + 1], cache.sig[k]);
  }
  return cache.h[n];
}

MatrixXd Mlp::Forward(const MatrixXd& x) const {
  Cache cache;
  return Forward(x, cache);
}

void Mlp::Backward(const Cache& cache, const MatrixXd& dy, Eigen::VectorXd& grad,
                   MatrixXd* dx) const {
  BackwardImpl(cache, &dy, nullptr, grad, dx);
}

void Mlp::BackwardImpl(const Cache& cache, const MatrixXd* dy, const std::vector<MatrixXd>* z_bar,
                       Eigen::VectorXd& grad, MatrixXd* dx) const {
  const size_t n = layers_.size();
  MatrixXd h_bar;  // dL/dh[k+1] coming from above
  for (size_t k = n; k-- > 0;) {
    const LayerSpec& l = layers_[k];
    MatrixXd dz;
    const bool have_h_bar = (k + 1 < n) || dy != nullptr;
    if (have_h_bar) {
      const MatrixXd& hb = (k + 1 < n) ? h_bar : *dy;
      dz = (Derivative(l.activation, cache.z[k], cache.h[k + 1], cache.sig[k]) * hb.array()).matrix();
    } else {
      dz = MatrixXd::Zero(cache.z[k].rows(), cache.z[k].cols());
    }
    if (z_bar != nullptr) dz += (*z_bar)[k];
    AddOuter(k, dz, cache.h[k], grad);
    if (l.bias)
      grad.segment(offset_[k] + Eigen::Index(l.in) * l.out, l.out) += dz.rowwise().sum();
    if (k > 0 || dx != nullptr) {
      MatrixXd next;
      TransposedProduct(k, dz, next);
      if (k > 0) h_bar = std::move(next);
      else *dx = std::move(next);
    }
  }
}

// Input-gradient pass, a reverse sweep seeded with dy/dy = 1 (layers numbered 0..n-1):
//   v[n] = 1,   u[k] = a_k'(z[k]) * v[k+1],   v[k] = W_k^T u[k],   g = v[0].
MatrixXd Mlp::InputGradient(const Cache& cache, InputGradCache& ig) const {
  if (output_size() != 1) throw Error("Mlp::InputGradient needs a network with one output");
  const size_t n = layers_.size();
  const Eigen::Index batch = cache.h[0].cols();
  ig.u.resize(n);
  ig.v.resize(n + 1);
  ig.v[n] = MatrixXd::Ones(1, batch);
  for (size_t k = n; k-- > 0;) {
    ig.u[k] = (Derivative(layers_[k].activation, cache.z[k], cache.h[k + 1], cache.sig[k]) * ig.v[k + 1].array())
                  .matrix();
    TransposedProduct(k, ig.u[k], ig.v[k]);
  }
  return ig.v[0];
}

// Reverse mode through the input-gradient pass, given v_bar[0] = dL/dg:
//   v[k] = W_k^T u[k]          ->  dL/dW_k += u[k] v_bar[k]^T,   u_bar[k] = W_k v_bar[k]
//   u[k] = a_k'(z[k]) v[k+1]   ->  z_bar[k] = a_k''(z[k]) v[k+1] u_bar[k],
//                                  v_bar[k+1] = a_k'(z[k]) u_bar[k]   (v[n] = 1 is a constant)
// and the z_bar then flow back through the forward pass like any other gradient.
void Mlp::BackwardInputGradient(const Cache& cache, const InputGradCache& ig, const MatrixXd& g_bar,
                                Eigen::VectorXd& grad) const {
  const size_t n = layers_.size();
  std::vector<MatrixXd> z_bar(n);
  MatrixXd v_bar = g_bar;
  for (size_t k = 0; k < n; ++k) {
    const LayerSpec& l = layers_[k];
    AddOuter(k, ig.u[k], v_bar, grad);
    MatrixXd u_bar;
    Product(k, v_bar, u_bar);
    z_bar[k] = (SecondDerivative(l.activation, cache.z[k], cache.h[k + 1], cache.sig[k]) *
                ig.v[k + 1].array() * u_bar.array())
                   .matrix();
    if (k + 1 < n)
      v_bar = (Derivative(l.activation, cache.z[k], cache.h[k + 1], cache.sig[k]) * u_bar.array()).matrix();
  }
  BackwardImpl(cache, nullptr, &z_bar, grad, nullptr);
}

// The batch products, through products.h where it applies (the same bits), else Eigen's.
void Mlp::Product(size_t k, const MatrixXd& x, MatrixXd& out) const {
  const LayerSpec& l = layers_[k];
  if (!products::Fast(l.out, x.cols(), l.in, fast_products_)) {
    out.noalias() = W(k) * x;
    return;
  }
  out.resize(l.out, x.cols());
  products::Multiply(params_.data() + offset_[k], l.out, l.out, x.data(), 1, l.in, l.in, x.cols(),
                     out.data(), l.out, false);
}

void Mlp::TransposedProduct(size_t k, const MatrixXd& y, MatrixXd& out) const {
  const LayerSpec& l = layers_[k];
  if (!products::Fast(l.in, y.cols(), l.out, fast_products_)) {
    out.noalias() = W(k).transpose() * y;
    return;
  }
  const MatrixXd wt = W(k).transpose();  // the kernel reads columns: W^T's, contiguous
  out.resize(l.in, y.cols());
  products::Multiply(wt.data(), l.in, l.in, y.data(), 1, l.out, l.out, y.cols(), out.data(), l.in, false);
}

void Mlp::AddOuter(size_t k, const MatrixXd& a, const MatrixXd& b, Eigen::VectorXd& grad) const {
  const LayerSpec& l = layers_[k];
  Eigen::Map<MatrixXd> gw(grad.data() + offset_[k], l.out, l.in);
  if (!products::Fast(l.out, l.in, a.cols(), fast_products_)) {
    gw.noalias() += a * b.transpose();
    return;
  }
  // B = b^T: B(p, j) = b(j, p) = b[j + p * in].
  products::Multiply(a.data(), l.out, l.out, b.data(), l.in, 1, a.cols(), l.in, gw.data(), l.out, true);
}

Normalizer::Normalizer(int size)
    : mean_(Eigen::VectorXd::Zero(size)), m2_(Eigen::VectorXd::Ones(size)), steps_(0.0) {}

void Normalizer::Update(const MatrixXd& x) {
  const double n = static_cast<double>(x.cols());
  if (n == 0) return;
  if (steps_ == 0.0) {
    // ML-Agents >= 1.3 (#4299): the first batch sets the statistics, avoiding a NaN start.
    mean_ = x.rowwise().mean();
    const Eigen::VectorXd var = (x.colwise() - mean_).array().square().rowwise().mean();
    m2_ = (var.array() + 1e-7) * n;
    steps_ = n;
    return;
  }
  const double total = steps_ + n;
  const Eigen::VectorXd old_mean = mean_;
  mean_ = old_mean + (x.colwise() - old_mean).rowwise().sum() / total;
  m2_ += ((x.colwise() - mean_).array() * (x.colwise() - old_mean).array()).rowwise().sum().matrix();
  steps_ = total;
}

MatrixXd Normalizer::Apply(const MatrixXd& x) const {
  // TF ML-Agents divides M2 by steps + 1.
  const Eigen::ArrayXd std = (m2_.array() / (steps_ + 1.0)).sqrt();
  return ((x.colwise() - mean_).array().colwise() / std).max(-5.0).min(5.0).matrix();
}

}  // namespace rb

#include <gtest/gtest.h>

#include <cstring>
#include <tuple>

#include "fd.h"
#include "retractbench/algorithms/adam.h"
#include "retractbench/algorithms/networks.h"

namespace rb {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd RandomMatrix(int r, int c, Rng& rng) {
  MatrixXd m(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) m(i, j) = rng.Uniform(-1.5, 1.5);
  return m;
}

Mlp MakeNet(Activation hidden, Activation out, bool out_bias, int out_size, Rng& rng) {
  Mlp net(MlpSpec(3, 5, 2, out_size, hidden, Init::kVarianceScaling, 1.0, Init::kGlorotUniform,
                  1.0, out_bias, out));
  net.Initialize(rng);
  // Non-zero biases so every parameter's gradient is exercised.
  for (Eigen::Index i = 0; i < net.num_params(); ++i)
    if (net.params()(i) == 0) net.params()(i) = rng.Uniform(-0.3, 0.3);
  return net;
}

class ActivationTest : public ::testing::TestWithParam<Activation> {};

// L = sum(C .* y) for a fixed random C: dL/dy = C.
TEST_P(ActivationTest, BackwardMatchesFiniteDifferences) {
  Rng rng(1);
  for (bool bias : {true, false}) {
    Mlp net = MakeNet(GetParam(), GetParam(), bias, 4, rng);
    const MatrixXd x = RandomMatrix(3, 6, rng);
    const MatrixXd c = RandomMatrix(4, 6, rng);
    auto loss = [&](const VectorXd& p) {
      Mlp n = net;
      n.params() = p;
      return (n.Forward(x).array() * c.array()).sum();
    };
    Mlp::Cache cache;
    net.Forward(x, cache);
    VectorXd grad = VectorXd::Zero(net.num_params());
    MatrixXd dx;
    net.Backward(cache, c, grad, &dx);
    // Parameters the network does not use (an output bias that is off) have zero gradient
    // both ways.
    EXPECT_LT(test::RelativeError(grad, test::NumericGradient(loss, net.params())), 1e-5);
    // Input gradient.
    auto loss_x = [&](const VectorXd& xv) {
      return (net.Forward(Eigen::Map<const MatrixXd>(xv.data(), 3, 6)).array() * c.array()).sum();
    };
    const VectorXd xv = Eigen::Map<const VectorXd>(x.data(), x.size());
    EXPECT_LT(test::RelativeError(Eigen::Map<const VectorXd>(dx.data(), dx.size()),
                                  test::NumericGradient(loss_x, xv)),
              1e-5);
  }
}

// dy/dx of a scalar-output network, then the second-order pass: L = sum(C .* g(x)).
TEST_P(ActivationTest, InputGradientAndItsParameterGradient) {
  if (GetParam() == Activation::kRelu) GTEST_SKIP() << "ReLU's second derivative is zero a.e.; "
                                                       "covered by the Swish/tanh cases";
  Rng rng(2);
  Mlp net = MakeNet(GetParam(), Activation::kSigmoid, true, 1, rng);
  const MatrixXd x = RandomMatrix(3, 5, rng);
  Mlp::Cache cache;
  net.Forward(x, cache);
  Mlp::InputGradCache ig;
  const MatrixXd g = net.InputGradient(cache, ig);
  for (int j = 0; j < 5; ++j) {
    auto f = [&](const VectorXd& xj) { return net.Forward(MatrixXd(xj))(0, 0); };
    EXPECT_LT(test::RelativeError(g.col(j), test::NumericGradient(f, x.col(j))), 1e-6);
  }
  const MatrixXd c = RandomMatrix(3, 5, rng);
  auto loss = [&](const VectorXd& p) {
    Mlp n = net;
    n.params() = p;
    Mlp::Cache cc;
    n.Forward(x, cc);
    Mlp::InputGradCache ii;
    return (n.InputGradient(cc, ii).array() * c.array()).sum();
  };
  VectorXd grad = VectorXd::Zero(net.num_params());
  net.BackwardInputGradient(cache, ig, c, grad);
  EXPECT_LT(test::RelativeError(grad, test::NumericGradient(loss, net.params())), 1e-5);
}

INSTANTIATE_TEST_SUITE_P(All, ActivationTest,
                         ::testing::Values(Activation::kSwish, Activation::kTanh,
                                           Activation::kRelu, Activation::kIdentity,
                                           Activation::kSigmoid),
                         [](const auto& info) { return ActivationName(info.param); });

bool SameBits(const MatrixXd& a, const MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// The AVX2 batch products (algorithms/products.h) give Eigen's bits in every pass, at the
// training shapes (12 -> 128 -> 128 -> 9 actor, -> 1 sigmoid discriminator, minibatch 1024,
// the diagnostics' whole buffer 10,250) and at ragged ones (columns not a multiple of 4, rows
// not of 8). Without AVX2 both sides are Eigen's and the test holds trivially.
TEST(Networks, FastProductsGiveEigensBitsInEveryPass) {
  for (const auto& [in, hidden, out, batch, act] :
       {std::tuple{12, 128, 9, 1024, Activation::kIdentity}, std::tuple{12, 128, 1, 1024, Activation::kSigmoid},
        std::tuple{12, 128, 2, 10250, Activation::kIdentity}, std::tuple{40, 72, 13, 1027, Activation::kSigmoid}}) {
    SCOPED_TRACE("in " + std::to_string(in) + " hidden " + std::to_string(hidden) + " out " +
                 std::to_string(out) + " batch " + std::to_string(batch));
    Rng rng(11);
    Mlp fast(MlpSpec(in, hidden, 2, out, Activation::kSwish, Init::kVarianceScaling, 1.0,
                     Init::kGlorotUniform, 1.0, true, act));
    fast.Initialize(rng);
    Mlp eigen = fast;
    eigen.set_fast_products(false);
    const MatrixXd x = RandomMatrix(in, batch, rng), dy = RandomMatrix(out, batch, rng);
    Mlp::Cache cf, ce;
    ASSERT_TRUE(SameBits(fast.Forward(x, cf), eigen.Forward(x, ce)));
    VectorXd gf = VectorXd::Zero(fast.num_params()), ge = gf;
    MatrixXd dxf, dxe;
    fast.Backward(cf, dy, gf, &dxf);
    eigen.Backward(ce, dy, ge, &dxe);
    EXPECT_TRUE(SameBits(gf, ge));
    EXPECT_TRUE(SameBits(dxf, dxe));
    if (out == 1) {
      Mlp::InputGradCache igf, ige;
      const MatrixXd g = fast.InputGradient(cf, igf);
      ASSERT_TRUE(SameBits(g, eigen.InputGradient(ce, ige)));
      const MatrixXd g_bar = RandomMatrix(in, batch, rng);
      fast.BackwardInputGradient(cf, igf, g_bar, gf);
      eigen.BackwardInputGradient(ce, ige, g_bar, ge);
      EXPECT_TRUE(SameBits(gf, ge));
    }
  }
}

TEST(Networks, VarianceScalingInitHasTheRightSpread) {
  Rng rng(3);
  Mlp net({{200, 300, Activation::kSwish, true, Init::kVarianceScaling, 1.0}});
  net.Initialize(rng);
  const VectorXd w = net.params().head(200 * 300);
  const double std = std::sqrt((w.array() - w.mean()).square().mean());
  EXPECT_NEAR(std, std::sqrt(1.0 / 200), 0.002);   // truncation rescaled back to sqrt(scale/fan_in)
  EXPECT_LE(w.cwiseAbs().maxCoeff(), 2 * std::sqrt(1.0 / 200) / 0.87962566103423978 + 1e-12);
  EXPECT_EQ(net.params().tail(300).norm(), 0.0);  // zero biases
}

TEST(Networks, OrthogonalInitIsOrthogonal) {
  Rng rng(4);
  Mlp net({{8, 16, Activation::kTanh, true, Init::kOrthogonal, std::sqrt(2.0)}});
  net.Initialize(rng);
  const Eigen::Map<const MatrixXd> w(net.params().data(), 16, 8);
  EXPECT_LT((w.transpose() * w - 2.0 * MatrixXd::Identity(8, 8)).norm(), 1e-12);
}

TEST(Adam, FirstStepsMatchHandComputation) {
  Adam adam(2, AdamOptions{});
  VectorXd p(2), g(2);
  p << 1.0, -2.0;
  g << 0.5, -0.25;
  adam.Step(p, g, 0.1);
  // t = 1: m = 0.1 g, v = 0.001 g^2, lr_t = 0.1 sqrt(0.001) / 0.1 -> step = lr * g / (|g| + eps')
  const double lr_t = 0.1 * std::sqrt(1 - 0.999) / (1 - 0.9);
  EXPECT_NEAR(p(0), 1.0 - lr_t * 0.05 / (std::sqrt(0.001 * 0.25) + 1e-8), 1e-15);
  EXPECT_NEAR(p(1), -2.0 + lr_t * 0.025 / (std::sqrt(0.001 * 0.0625) + 1e-8), 1e-15);
}

TEST(Normalizer, WelfordMatchesBatchStatistics) {
  Rng rng(5);
  const MatrixXd a = RandomMatrix(2, 10, rng), b = RandomMatrix(2, 7, rng);
  Normalizer n(2);
  n.Update(a);
  n.Update(b);
  MatrixXd all(2, 17);
  all << a, b;
  const VectorXd mean = all.rowwise().mean();
  const VectorXd m2 = (all.colwise() - mean).array().square().rowwise().sum();
  EXPECT_LT((n.mean() - mean).norm(), 1e-14);
  // M2 of the first batch carries the +1e-7 * n initialisation.
  EXPECT_LT((n.m2() - m2).norm(), 1e-5);
  const MatrixXd y = n.Apply(all);
  EXPECT_LE(y.cwiseAbs().maxCoeff(), 5.0);
}

}  // namespace
}  // namespace rb

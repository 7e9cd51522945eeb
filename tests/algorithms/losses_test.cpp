#include <gtest/gtest.h>

#include "fd.h"
#include "retractbench/algorithms/gail.h"
#include "retractbench/algorithms/losses.h"

namespace rb {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Batch {
  MultiCategorical dist{std::vector<int>{3, 2, 4}};
  MatrixXd logits;
  ActionMatrix actions;
  MaskMatrix masks;
  VectorXd old_logp, adv;
};

Batch MakeBatch(int b, bool masked, Rng& rng) {
  Batch x;
  x.logits.resize(x.dist.total(), b);
  for (Eigen::Index i = 0; i < x.logits.size(); ++i) x.logits(i) = rng.Uniform(-2, 2);
  x.actions.resize(3, b);
  x.masks = MaskMatrix::Ones(x.dist.total(), b);
  x.old_logp.resize(b);
  x.adv.resize(b);
  for (int j = 0; j < b; ++j) {
    if (masked) x.masks(1 + (j % 2), j) = 0;  // branch 0: action 1 or 2 masked
    x.actions(0, j) = (j % 2 == 0) ? 2 : 0;    // never the masked one
    x.actions(1, j) = j % 2;
    x.actions(2, j) = j % 4;
    // Old log-probs near the current ones so some ratios clip and some do not.
    x.old_logp(j) = x.dist.LogProb(x.logits.col(j).data(), masked ? x.masks.col(j).data() : nullptr,
                                   x.actions.col(j).data()) + rng.Uniform(-0.4, 0.4);
    x.adv(j) = rng.Uniform(-1, 1);
  }
  if (!masked) x.masks.resize(0, 0);
  return x;
}

TEST(MultiCategorical, ProbabilitiesFollowTfMasking) {
  MultiCategorical d({3});
  const double l[3] = {0.1, -0.4, 0.7};
  const std::uint8_t m[3] = {1, 0, 1};
  double p[3];
  d.Probs(l, m, p);
  const double e[3] = {std::exp(0.1), std::exp(-0.4), std::exp(0.7)};
  const double s = e[0] + e[1] + e[2];
  const double a = e[0] / s + 1e-7, c = e[2] / s + 1e-7;
  EXPECT_NEAR(p[0], a / (a + c), 1e-15);
  EXPECT_EQ(p[1], 0.0);
  EXPECT_NEAR(p[2], c / (a + c), 1e-15);
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    int act;
    d.Sample(l, m, rng, false, &act);
    EXPECT_NE(act, 1);
  }
  int greedy;
  d.Sample(l, m, rng, true, &greedy);
  EXPECT_EQ(greedy, 2);
}

TEST(MultiCategorical, LogProbAndEntropyGradients) {
  Rng rng(2);
  Batch x = MakeBatch(1, true, rng);
  const std::uint8_t* m = x.masks.col(0).data();
  const int* a = x.actions.col(0).data();
  const VectorXd l = x.logits.col(0);
  VectorXd g = VectorXd::Zero(l.size()), h = VectorXd::Zero(l.size());
  x.dist.LogProbGrad(l.data(), m, a, 1.0, g.data());
  x.dist.EntropyGrad(l.data(), 1.0, h.data());
  auto lp = [&](const VectorXd& v) { return x.dist.LogProb(v.data(), m, a); };
  auto en = [&](const VectorXd& v) { return x.dist.Entropy(v.data()); };
  EXPECT_LT(test::RelativeError(g, test::NumericGradient(lp, l)), 1e-6);
  EXPECT_LT(test::RelativeError(h, test::NumericGradient(en, l)), 1e-6);
}

TEST(Losses, PolicyLossGradient) {
  for (bool masked : {false, true}) {
    Rng rng(3);
    Batch x = MakeBatch(16, masked, rng);
    MatrixXd dl;
    PolicyLossStats st;
    PolicyLoss(x.dist, x.logits, x.actions, x.masks, x.old_logp, x.adv, 0.2, 0.01, dl, &st);
    EXPECT_GT(st.clip_fraction, 0.0);  // both branches of the min are exercised
    EXPECT_LT(st.clip_fraction, 1.0);
    auto f = [&](const VectorXd& v) {
      MatrixXd d;
      return PolicyLoss(x.dist, Eigen::Map<const MatrixXd>(v.data(), x.logits.rows(), 16),
                        x.actions, x.masks, x.old_logp, x.adv, 0.2, 0.01, d, nullptr);
    };
    const VectorXd lv = Eigen::Map<const VectorXd>(x.logits.data(), x.logits.size());
    EXPECT_LT(test::RelativeError(Eigen::Map<const VectorXd>(dl.data(), dl.size()),
                                  test::NumericGradient(f, lv)),
              1e-5);
  }
}

TEST(Losses, ValueLossGradient) {
  Rng rng(4);
  MatrixXd v(2, 20), old(2, 20), ret(2, 20);
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    old(i) = rng.Uniform(-1, 1);
    v(i) = old(i) + rng.Uniform(-0.5, 0.5);  // some inside the clip range, some outside
    ret(i) = rng.Uniform(-1, 1);
  }
  MatrixXd dv;
  ValueLoss(v, old, ret, 0.2, dv);
  auto f = [&](const VectorXd& x) {
    MatrixXd d;
    return ValueLoss(Eigen::Map<const MatrixXd>(x.data(), 2, 20), old, ret, 0.2, d);
  };
  EXPECT_LT(test::RelativeError(Eigen::Map<const VectorXd>(dv.data(), dv.size()),
                                test::NumericGradient(f, Eigen::Map<const VectorXd>(v.data(), v.size()))),
            1e-5);
  // Hand value: one head, one sample, unclipped branch wins.
  MatrixXd d1;
  EXPECT_NEAR(ValueLoss(MatrixXd::Constant(1, 1, 0.5), MatrixXd::Constant(1, 1, 0.4),
                        MatrixXd::Constant(1, 1, 1.0), 0.2, d1),
              0.25, 1e-15);
}

TEST(Losses, BcLossGradient) {
  Rng rng(5);
  Batch x = MakeBatch(8, false, rng);
  MatrixXd dl;
  BcLoss(x.dist, x.logits, x.actions, dl);
  auto f = [&](const VectorXd& v) {
    MatrixXd d;
    return BcLoss(x.dist, Eigen::Map<const MatrixXd>(v.data(), x.logits.rows(), 8), x.actions, d);
  };
  const VectorXd lv = Eigen::Map<const VectorXd>(x.logits.data(), x.logits.size());
  EXPECT_LT(test::RelativeError(Eigen::Map<const VectorXd>(dl.data(), dl.size()),
                                test::NumericGradient(f, lv)),
            1e-5);
}

TEST(Losses, ValueHeadStatsSplitTheValueLoss) {
  MatrixXd v(2, 3), v_old(2, 3), g(2, 3), dv;
  v << 1.0, 0.5, -0.2,  0.0, 2.0, 1.0;
  v_old << 0.9, 0.0, -0.2,  0.0, 1.0, 1.1;
  g << 2.0, 0.0, 0.3,  0.0, 0.0, 1.05;
  std::vector<ValueHeadStats> h;
  const double loss = ValueLoss(v, v_old, g, 0.2, dv, &h);
  MatrixXd dv_plain;
  EXPECT_EQ(loss, ValueLoss(v, v_old, g, 0.2, dv_plain));
  EXPECT_TRUE(dv == dv_plain);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_NEAR(0.5 * (h[0].loss + h[1].loss), loss, 1e-15);
  // Head 0: squared errors 1, 0.25, 0.25 (sample 1 moved 0.5 past the clip, but its
  // unclipped error is the larger, so its gradient stays).
  EXPECT_NEAR(h[0].squared_error, (1.0 + 0.25 + 0.25) / 3, 1e-15);
  EXPECT_EQ(h[0].zeroed, 0.0);
  EXPECT_EQ(h[1].zeroed, 0.0);
  // One sample moved past the clip on the side where the clipped error is the larger:
  // (G - V)^2 = 0 < (G - V_clip)^2 = 0.64, so the clipped term is taken and its gradient is 0.
  MatrixXd v1(1, 1), o1(1, 1), g1(1, 1);
  v1 << 1.0;
  o1 << 0.0;
  g1 << 1.0;
  ValueLoss(v1, o1, g1, 0.2, dv, &h);
  EXPECT_EQ(h[0].zeroed, 1.0);
  EXPECT_EQ(dv(0, 0), 0.0);
  EXPECT_NEAR(h[0].loss, 0.64, 1e-15);
}

TEST(Losses, KlOfTheUnmaskedPolicies) {
  const MultiCategorical dist({2, 3});
  const double a[5] = {0.0, 0.0, 1.0, 0.0, -1.0}, b[5] = {1.0, 0.0, 1.0, 0.0, -1.0};
  EXPECT_EQ(dist.Kl(a, a), 0.0);
  // Branch 0: p = (1/2, 1/2), q = softmax(1, 0); branch 1 identical.
  const double q0 = std::exp(1.0) / (std::exp(1.0) + 1), q1 = 1 - q0;
  EXPECT_NEAR(dist.Kl(a, b), 0.5 * std::log(0.5 / q0) + 0.5 * std::log(0.5 / q1), 1e-15);
}

// BCE + 10 x gradient penalty, including the second-order terms, against finite differences,
// for each penalty mode (ML-Agents' one-centred, zero-centred, R1) and reward.
TEST(Losses, DiscriminatorLossWithGradientPenalty) {
  for (const GradientPenaltyMode mode :
       {GradientPenaltyMode::kOneCentred, GradientPenaltyMode::kZeroCentred, GradientPenaltyMode::kR1})
  for (bool use_actions : {false, true}) {
    SCOPED_TRACE(GradientPenaltyModeName(mode) + (use_actions ? ", use_actions" : ""));
    Rng rng(6);
    GailOptions o;
    o.hidden_units = 6;
    o.use_actions = use_actions;
    o.gradient_penalty_mode = mode;
    o.reward = use_actions ? GailReward::kLogit : GailReward::kMlAgents;
    Discriminator d(o, 4, {3}, rng);
    MatrixXd eo(4, 7), po(4, 7);
    ActionMatrix ea(1, 7), pa(1, 7);
    VectorXd ed = VectorXd::Zero(7), pd = VectorXd::Zero(7);
    for (Eigen::Index i = 0; i < eo.size(); ++i) {
      eo(i) = rng.Uniform(-1, 1);
      po(i) = rng.Uniform(-1, 1) + 0.3;
    }
    for (int j = 0; j < 7; ++j) {
      ea(0, j) = j % 3;
      pa(0, j) = (j + 1) % 3;
    }
    ed(6) = 1;
    const MatrixXd e = d.Input(eo, ea, ed), p = d.Input(po, pa, pd);
    MatrixXd alpha(e.rows(), e.cols());
    for (Eigen::Index i = 0; i < alpha.size(); ++i) alpha(i) = rng.Uniform();
    VectorXd grad = VectorXd::Zero(d.net().num_params());
    DiscriminatorStats st;
    d.Loss(e, p, alpha, &grad, &st);
    EXPECT_GT(st.gradient_penalty, 0.0);
    auto f = [&](const VectorXd& params) {
      Discriminator copy = d;
      copy.net().params() = params;
      return copy.Loss(e, p, alpha, nullptr, nullptr);
    };
    EXPECT_LT(test::RelativeError(grad, test::NumericGradient(f, d.net().params())), 1e-5);
    // The penalty as its definition, from an input gradient taken by finite differences.
    double gp = 0;
    for (int j = 0; j < 7; ++j) {
      const VectorXd x = mode == GradientPenaltyMode::kR1
                             ? VectorXd(e.col(j))
                             : VectorXd(alpha.col(j).array() * e.col(j).array() +
                                        (1 - alpha.col(j).array()) * p.col(j).array());
      auto dj = [&](const VectorXd& xi) { return d.Probability(MatrixXd(xi))(0); };
      const double n2 = test::NumericGradient(dj, x).squaredNorm();
      gp += mode == GradientPenaltyMode::kOneCentred ? std::pow(std::sqrt(n2 + 1e-7) - 1, 2) : n2;
    }
    EXPECT_NEAR(st.gradient_penalty, gp / 7, 1e-8);
    const VectorXd r = d.Reward(p);
    const VectorXd prob = d.Probability(p);
    for (int j = 0; j < 7; ++j) {
      if (o.reward == GailReward::kLogit) EXPECT_NEAR(r(j), std::log(prob(j)) - std::log(1 - prob(j)), 1e-10);
      else EXPECT_NEAR(r(j), -std::log(1 - prob(j) + 1e-7), 1e-12);
    }
  }
}

}  // namespace
}  // namespace rb

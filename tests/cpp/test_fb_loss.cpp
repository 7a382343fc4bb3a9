// The FB loss's hand-written gradients against central finite differences, in double, for
// every parameter of every online network, with greedy and Boltzmann targets and both twin
// reductions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include <Eigen/QR>

#include "core/fb/fb_loss.h"
#include "core/util/random.h"

namespace mofb::core {
namespace {

struct LossSetup {
  FbArchitecture arch;
  FbNetworks<double> online, target;
  FbBatch<double> batch;
};

LossSetup make_loss_setup(std::uint64_t seed, bool at_variant = false) {
  LossSetup s;
  s.arch.layer_norm = s.arch.normalize_b = s.arch.twin_heads = !at_variant;
  s.arch.encoding = ObsEncoding::raw;
  s.arch.obs_dim = 3;
  s.arch.num_actions = 3;
  s.arch.z_dim = 4;
  s.arch.f_hidden = 7;
  s.arch.b_hidden = 6;
  s.online = FbNetworks<double>(3, s.arch);
  s.online.initialize(seed);
  s.target = FbNetworks<double>(3, s.arch);
  s.target.initialize(seed + 1);
  RandomStream stream(seed, 99);
  const int n = 6;
  s.batch.obs.resize(n, 3);
  s.batch.next_obs.resize(n, 3);
  s.batch.z.resize(n, 4);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) {
      s.batch.obs(i, j) = stream.normal();
      s.batch.next_obs(i, j) = stream.normal();
    }
    double norm = 0;
    for (int c = 0; c < 4; ++c) {
      s.batch.z(i, c) = stream.normal();
      norm += s.batch.z(i, c) * s.batch.z(i, c);
    }
    s.batch.z.row(i) *= 2.0 / std::sqrt(norm);
    s.batch.actions.push_back(static_cast<int>(stream.below(3)));
    s.batch.discount.push_back(i == 2 ? 0.0 : 0.9);  // one terminal transition
  }
  return s;
}

// make_loss_setup() with multi-step targets: rows 0, 1 and 4 continue 2, 1 and 3 steps (positives
// weighted gamma^k), every row bootstraps from a state of its own with gamma^{n_i}.
void add_multistep(LossSetup& s) {
  RandomStream stream(1234, 99);
  const int n = static_cast<int>(s.batch.obs.rows());
  const std::vector<std::pair<int, int>> continued = {{0, 2}, {1, 1}, {4, 3}};
  std::vector<int> extra(static_cast<std::size_t>(n), 0);
  for (const auto& [row, steps] : continued) {
    extra[static_cast<std::size_t>(row)] = steps;
    for (int k = 1; k <= steps; ++k) {
      s.batch.later_rows.push_back(row);
      s.batch.later_weights.push_back(std::pow(0.9, k));
    }
  }
  s.batch.later_obs.resize(static_cast<Eigen::Index>(s.batch.later_rows.size()), 3);
  for (Eigen::Index l = 0; l < s.batch.later_obs.rows(); ++l)
    for (int j = 0; j < 3; ++j) s.batch.later_obs(l, j) = stream.normal();
  s.batch.bootstrap_obs.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) s.batch.bootstrap_obs(i, j) = stream.normal();
    if (s.batch.discount[static_cast<std::size_t>(i)] != 0)
      s.batch.discount[static_cast<std::size_t>(i)] = std::pow(0.9, 1 + extra[i]);
  }
}

double loss_value(LossSetup& s, const FbLossOptions& options) {
  FbLoss<double> loss;
  FbGradients<double> grads;
  grads.resize_like(s.online);
  grads.set_zero();
  return loss.compute(s.online, s.target, s.batch, s.arch.num_actions, options, grads).total();
}

// Max relative error over every parameter of one network.
double check_network(LossSetup& s, nn::Mlp<double>& net, const std::vector<double>& analytic,
                     const FbLossOptions& options) {
  double worst = 0.0;
  const double h = 1e-5;  // balances truncation (h^2) and round-off (eps / h) error
  for (std::size_t p = 0; p < net.num_parameters(); ++p) {
    double& value = net.parameters()[p];
    const double saved = value;
    value = saved + h;
    const double up = loss_value(s, options);
    value = saved - h;
    const double down = loss_value(s, options);
    value = saved;
    const double numeric = (up - down) / (2 * h);
    const double error =
        std::abs(numeric - analytic[p]) / std::max(1e-4, std::abs(numeric) + std::abs(analytic[p]));
    worst = std::max(worst, error);
  }
  return worst;
}

// check_b false: B is left out, for the Q-loss, whose target depends on B with no gradient by
// design (finite differences would see that dependence).
void check_gradients(const FbLossOptions& options, const std::string& label, bool check_b = true,
                     bool at_variant = false, bool multistep = false) {
  LossSetup s = make_loss_setup(7, at_variant);
  if (multistep) add_multistep(s);
  FbLoss<double> loss;
  FbGradients<double> grads;
  grads.resize_like(s.online);
  grads.set_zero();
  const FbLossTerms terms =
      loss.compute(s.online, s.target, s.batch, s.arch.num_actions, options, grads);
  ASSERT_TRUE(std::isfinite(terms.total()));
  const double trunk = check_network(s, s.online.f_trunk, grads.f_trunk, options);
  const double head0 = check_network(s, s.online.f_heads[0], grads.f_head0, options);
  const double head1 = check_network(s, s.online.f_heads[1], grads.f_head1, options);
  const double b = check_b ? check_network(s, s.online.b, grads.b, options) : 0.0;
  std::cout << "[ gradcheck ] " << label << ": max relative error trunk " << trunk << ", head0 "
            << head0 << ", head1 " << head1 << ", B " << b << '\n';
  EXPECT_LT(trunk, 1e-6);
  EXPECT_LT(head0, 1e-6);
  EXPECT_LT(head1, 1e-6);
  EXPECT_LT(b, 1e-6);
}

TEST(FbLossGradients, GreedyMeanTarget) {
  FbLossOptions options;
  options.target_reduction = TwinReduction::mean;
  check_gradients(options, "greedy, mean");
}

TEST(FbLossGradients, MultiStepTargets) {
  FbLossOptions options;
  check_gradients(options, "multi-step, greedy mean target", true, false, true);
  options.target_reduction = TwinReduction::min;
  check_gradients(options, "multi-step, greedy min target", true, false, true);
}

TEST(FbLossGradients, MultiStepTargetsWithQLoss) {
  FbLossOptions options;
  options.q_loss_coef = 0.1;
  check_gradients(options, "multi-step, Q-loss", false, false, true);
  options.double_target = true;
  check_gradients(options, "multi-step, double target, Q-loss", false, false, true);
}

// Multi-step fields that say "one step" (no later positives, bootstrap at s') give the
// one-step loss and gradients exactly; later positives change both.
TEST(FbLoss, MultiStepWithoutLaterStepsIsTheOneStepLoss) {
  LossSetup one = make_loss_setup(11);
  LossSetup same = make_loss_setup(11);
  same.batch.bootstrap_obs = same.batch.next_obs;
  ASSERT_TRUE(same.batch.multistep());
  LossSetup more = make_loss_setup(11);
  add_multistep(more);
  FbLossOptions options;
  options.q_loss_coef = 0.3;
  auto run = [&](LossSetup& s, FbGradients<double>& grads) {
    FbLoss<double> loss;
    grads.resize_like(s.online);
    grads.set_zero();
    return loss.compute(s.online, s.target, s.batch, s.arch.num_actions, options, grads);
  };
  FbGradients<double> g_one, g_same, g_more;
  const FbLossTerms t_one = run(one, g_one), t_same = run(same, g_same), t_more = run(more, g_more);
  EXPECT_EQ(t_one.total(), t_same.total());
  EXPECT_EQ(g_one.f_trunk, g_same.f_trunk);
  EXPECT_EQ(g_one.b, g_same.b);
  EXPECT_NE(t_one.fb_diag, t_more.fb_diag);
  EXPECT_NE(g_one.b, g_more.b);
}

TEST(FbLossGradients, GreedyMinTarget) {
  FbLossOptions options;
  options.target_reduction = TwinReduction::min;
  check_gradients(options, "greedy, min");
}

TEST(FbLossGradients, BoltzmannTargetWithStrongOrthonormality) {
  FbLossOptions options;
  options.boltzmann_temperature = 0.5;
  options.ortho_coef = 3.0;
  check_gradients(options, "boltzmann T=0.5, ortho 3");
}

TEST(FbLossGradients, WithoutOrthonormality) {
  FbLossOptions options;
  options.ortho_coef = 0.0;
  check_gradients(options, "no ortho");
}

TEST(FbLossGradients, DoubleTargetWithQLoss) {
  FbLossOptions options;
  options.double_target = true;
  options.q_loss_coef = 0.1;
  check_gradients(options, "double target, Q-loss 0.1", /*check_b=*/false);
  options.q_loss_coef = 0;
  check_gradients(options, "double target");
}

TEST(FbLoss, DoubleTargetLetsTheOnlineNetworksChooseTheNextAction) {
  // With identical online and target networks the choice is the same; with different ones
  // the target term changes (the online networks choose).
  LossSetup s = make_loss_setup(13);
  FbLossOptions plain, with_double;
  with_double.double_target = true;
  FbLoss<double> loss;
  FbGradients<double> g;
  g.resize_like(s.online);
  g.set_zero();
  const double a = loss.compute(s.online, s.target, s.batch, 3, plain, g).fb_offdiag;
  const double b = loss.compute(s.online, s.target, s.batch, 3, with_double, g).fb_offdiag;
  EXPECT_NE(a, b);
  const double c = loss.compute(s.target, s.target, s.batch, 3, plain, g).fb_offdiag;
  const double d = loss.compute(s.target, s.target, s.batch, 3, with_double, g).fb_offdiag;
  EXPECT_EQ(c, d);
}

TEST(FbLossGradients, AtVariantWithoutLayerNormOrNormalisedB) {
  FbLossOptions options;
  check_gradients(options, "[AT] variant", /*check_b=*/true, /*at_variant=*/true);
}

TEST(FbLossGradients, QLossOnTheImpliedReward) {
  for (const TwinReduction reduction : {TwinReduction::mean, TwinReduction::min}) {
    FbLossOptions options;
    options.q_loss_coef = 0.1;
    options.target_reduction = reduction;
    check_gradients(options,
                    reduction == TwinReduction::mean ? "Q-loss 0.1, mean" : "Q-loss 0.1, min",
                    /*check_b=*/false);
  }
}

TEST(FbLoss, QLossLeavesTheGradientOfBUnchangedAndMatchesADirectComputation) {
  LossSetup s = make_loss_setup(5);
  FbLossOptions plain, with_q;
  with_q.q_loss_coef = 0.3;
  FbLoss<double> loss;
  FbGradients<double> g_plain, g_q;
  g_plain.resize_like(s.online);
  g_q.resize_like(s.online);
  g_plain.set_zero();
  g_q.set_zero();
  const FbLossTerms t_plain = loss.compute(s.online, s.target, s.batch, 3, plain, g_plain);
  const FbLossTerms t_q = loss.compute(s.online, s.target, s.batch, 3, with_q, g_q);
  EXPECT_EQ(g_plain.b, g_q.b);
  EXPECT_DOUBLE_EQ(t_plain.fb_offdiag, t_q.fb_offdiag);
  EXPECT_EQ(t_plain.q_loss, 0.0);
  // The Q-loss by brute force: Sigma^+ from the online B(s'), the target's greedy action.
  FbQueryCache<double> cache, target_cache;
  const int n = static_cast<int>(s.batch.obs.rows());
  Mat<double> b;
  embed(s.online, s.batch.next_obs, b, cache);
  const Eigen::MatrixXd sigma_inverse =
      (b.transpose() * b / n).completeOrthogonalDecomposition().pseudoInverse();
  const auto target_heads = forward_heads(s.target, s.batch.next_obs, s.batch.z, target_cache);
  Mat<double> target_q;
  q_values(target_heads, s.batch.z, 3, TwinReduction::mean, target_q);
  const auto heads = forward_heads(s.online, s.batch.obs, s.batch.z, cache);
  double expected = 0;
  for (int i = 0; i < n; ++i) {
    const double reward = b.row(i).dot(sigma_inverse * s.batch.z.row(i).transpose());
    Eigen::Index best = 0;
    target_q.row(i).maxCoeff(&best);
    const double target =
        reward + s.batch.discount[static_cast<std::size_t>(i)] * target_q(i, best);
    for (int k = 0; k < 2; ++k) {
      double q = 0;
      for (int c = 0; c < 4; ++c) q += (*heads[k])(i, c * 3 + s.batch.actions[i]) * s.batch.z(i, c);
      expected += (q - target) * (q - target) / n;
    }
  }
  EXPECT_NEAR(t_q.q_loss, 0.3 * expected, 1e-8 * std::max(1.0, expected));
}

TEST(FbLoss, TermsMatchADirectComputation) {
  LossSetup s = make_loss_setup(11);
  FbLossOptions options;
  options.target_reduction = TwinReduction::min;
  FbLoss<double> loss;
  FbGradients<double> grads;
  grads.resize_like(s.online);
  grads.set_zero();
  const FbLossTerms terms = loss.compute(s.online, s.target, s.batch, 3, options, grads);
  // Recompute the diagonal term by brute force from the networks' outputs.
  FbQueryCache<double> cache;
  const auto heads = forward_heads(s.online, s.batch.obs, s.batch.z, cache);
  Mat<double> b;
  embed(s.online, s.batch.next_obs, b, cache);
  const int n = static_cast<int>(s.batch.obs.rows());
  double diag = 0;
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 4; ++c) diag += (*heads[k])(i, c * 3 + s.batch.actions[i]) * b(i, c);
    }
  }
  EXPECT_NEAR(terms.fb_diag, -diag / n, 1e-12);
  // B rows have norm sqrt(d) = 2, so C_ii = 4 and the ortho term is mean C_ij^2 - 8.
  double off = 0;
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(b.row(i).norm(), 2.0, 1e-12);
    for (int j = 0; j < n; ++j) {
      if (i != j) off += std::pow(b.row(i).dot(b.row(j)), 2);
    }
  }
  EXPECT_NEAR(terms.ortho, off / (n * (n - 1)) - 8.0, 1e-10);
}

}  // namespace
}  // namespace mofb::core

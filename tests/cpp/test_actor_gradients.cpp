// The continuous agent's hand-written gradients against central finite differences, in double:
// the FB loss with the action among F's inputs, B over the outcome x' (another width) and the
// target at given next actions; the actor's loss through F; and Mlp::backward_input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>

#include "core/actor/actor_networks.h"
#include "core/fb/fb_loss.h"
#include "core/util/error.h"
#include "core/util/random.h"

namespace mofb::core {
namespace {

constexpr std::size_t kObs = 3, kActionDims = 2, kFeatures = 1, kLatent = 4;
constexpr int kRows = 6;

ActorArchitecture small_architecture() {
  ActorArchitecture arch;
  arch.obs_dim = kObs;
  arch.action_dim = kActionDims;
  arch.action_low = {-1, -2};
  arch.action_high = {1, 2};
  arch.feature_dim = kFeatures;
  arch.z_dim = kLatent;
  arch.f_hidden = 7;
  arch.b_hidden = 6;
  arch.actor_hidden = 5;
  return arch;
}

Mat<double> gaussian(RandomStream& stream, Eigen::Index rows, Eigen::Index cols, double scale) {
  Mat<double> m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = scale * stream.normal();
  return m;
}

Mat<double> sphere_rows(RandomStream& stream, Eigen::Index rows, Eigen::Index d) {
  Mat<double> z = gaussian(stream, rows, d, 1.0);
  for (Eigen::Index i = 0; i < rows; ++i) z.row(i) *= std::sqrt(double(d)) / z.row(i).norm();
  return z;
}

// Max relative error of `analytic` against central differences of `loss` over every parameter.
double worst_error(nn::Mlp<double>& net, const std::vector<double>& analytic,
                   const std::function<double()>& loss) {
  double worst = 0.0;
  const double h = 1e-5;
  for (std::size_t p = 0; p < net.num_parameters(); ++p) {
    double& value = net.parameters()[p];
    const double saved = value;
    value = saved + h;
    const double up = loss();
    value = saved - h;
    const double down = loss();
    value = saved;
    const double numeric = (up - down) / (2 * h);
    worst = std::max(worst, std::abs(numeric - analytic[p]) /
                                std::max(1e-4, std::abs(numeric) + std::abs(analytic[p])));
  }
  return worst;
}

struct ContinuousSetup {
  ActorArchitecture arch = small_architecture();
  ActorFbNetworks<double> online{arch};
  FbNetworks<double> target{f_input_dim(arch), outcome_dim(arch), fb_part(arch)};
  FbBatch<double> batch;
  Mat<double> obs;  // the batch's s, the actor's input
};

ContinuousSetup make_actor_setup(std::uint64_t seed) {
  ContinuousSetup s;
  s.online.initialize(seed);
  FbNetworks<double> other(f_input_dim(s.arch), outcome_dim(s.arch), fb_part(s.arch));
  other.initialize(seed + 1);
  s.target.copy_parameters_from(other);
  RandomStream stream(seed, 99);
  s.obs = gaussian(stream, kRows, kObs, 1.0);
  s.batch.obs.resize(kRows, kObs + kActionDims);
  s.batch.obs.leftCols(kObs) = s.obs;
  s.batch.obs.rightCols(kActionDims) =
      gaussian(stream, kRows, kActionDims, 0.5).array().tanh().matrix();
  s.batch.next_obs = gaussian(stream, kRows, outcome_dim(s.arch), 1.0);
  s.batch.bootstrap_obs = gaussian(stream, kRows, kObs + kActionDims, 1.0);
  s.batch.z = sphere_rows(stream, kRows, kLatent);
  s.batch.actions.assign(kRows, 0);
  for (int i = 0; i < kRows; ++i) s.batch.discount.push_back(i == 3 ? 0.0 : 0.98);
  return s;
}

TEST(ActorGradients, FbLossWithActionInputsAndOutcomeB) {
  for (const TwinReduction reduction : {TwinReduction::min, TwinReduction::mean}) {
    ContinuousSetup s = make_actor_setup(3);
    FbLossOptions options;
    options.target_reduction = reduction;
    const auto loss = [&] {
      FbLoss<double> fb_loss;
      FbGradients<double> g;
      g.resize_like(s.online.fb);
      g.set_zero();
      return fb_loss.compute(s.online.fb, s.target, s.batch, 1, options, g).total();
    };
    FbLoss<double> fb_loss;
    FbGradients<double> grads;
    grads.resize_like(s.online.fb);
    grads.set_zero();
    fb_loss.compute(s.online.fb, s.target, s.batch, 1, options, grads);
    const double trunk = worst_error(s.online.fb.f_trunk, grads.f_trunk, loss);
    const double head0 = worst_error(s.online.fb.f_heads[0], grads.f_head0, loss);
    const double head1 = worst_error(s.online.fb.f_heads[1], grads.f_head1, loss);
    const double b = worst_error(s.online.fb.b, grads.b, loss);
    std::cout << "[ gradcheck ] continuous FB loss: trunk " << trunk << ", heads " << head0 << ", "
              << head1 << ", B " << b << '\n';
    EXPECT_LT(trunk, 1e-6);
    EXPECT_LT(head0, 1e-6);
    EXPECT_LT(head1, 1e-6);
    EXPECT_LT(b, 1e-6);
    EXPECT_EQ(s.online.fb.b.in_features(), int(kObs + kActionDims + kFeatures));
  }
}

TEST(ActorGradients, ActorLossThroughF) {
  for (const TwinReduction reduction : {TwinReduction::min, TwinReduction::mean}) {
    ContinuousSetup s = make_actor_setup(5);
    const auto loss = [&] {
      ActorLoss<double> actor_loss;
      std::vector<double> g(s.online.actor.num_parameters(), 0.0);
      return actor_loss.compute(s.online.fb, s.online.actor, s.obs, s.batch.z, reduction, g.data());
    };
    ActorLoss<double> actor_loss;
    std::vector<double> grad(s.online.actor.num_parameters(), 0.0);
    const double value =
        actor_loss.compute(s.online.fb, s.online.actor, s.obs, s.batch.z, reduction, grad.data());
    ASSERT_TRUE(std::isfinite(value));
    const double actor = worst_error(s.online.actor, grad, loss);
    std::cout << "[ gradcheck ] actor loss (" << (reduction == TwinReduction::min ? "min" : "mean")
              << "): " << actor << '\n';
    EXPECT_LT(actor, 1e-6);
    // The gradient is not trivially zero.
    double norm = 0;
    for (const double g : grad) norm += g * g;
    EXPECT_GT(norm, 1e-8);
  }
}

TEST(ActorGradients, ActorLossIsMinusTheReducedQOfThePolicysActions) {
  ContinuousSetup s = make_actor_setup(8);
  ActorLoss<double> actor_loss;
  std::vector<double> grad(s.online.actor.num_parameters(), 0.0);
  const double value = actor_loss.compute(s.online.fb, s.online.actor, s.obs, s.batch.z,
                                          TwinReduction::min, grad.data());
  ActorCache<double> cache;
  const Mat<double> u = policy_infer(s.online.actor, s.obs, s.batch.z, kRows, cache);
  EXPECT_LE(u.cwiseAbs().maxCoeff(), 1.0);
  Mat<double> obs_action(kRows, kObs + kActionDims);
  obs_action << s.obs, u;
  FbQueryCache<double> f_cache;
  Eigen::VectorXd q;
  reduced_q(s.online.fb, obs_action, s.batch.z, kRows, TwinReduction::min, f_cache, q);
  EXPECT_NEAR(value, -q.mean(), 1e-12);
}

TEST(MlpBackwardInput, EqualsBackwardsInputGradientAndLeavesNoParameterGradient) {
  nn::Mlp<double> net(4, {{nn::LayerKind::linear, 5},
                          {nn::LayerKind::layer_norm},
                          {nn::LayerKind::tanh},
                          {nn::LayerKind::linear, 3},
                          {nn::LayerKind::relu}});
  RandomStream stream(1, 2);
  net.initialize(stream);
  const Mat<double> x = gaussian(stream, 7, 4, 1.0), dy = gaussian(stream, 7, 3, 1.0);
  nn::MlpCache<double> cache;
  net.forward(x, cache);
  std::vector<double> grad(net.num_parameters(), 0.0);
  Mat<double> dx_full, dx_only;
  net.backward(cache, dy, grad.data(), &dx_full);
  net.backward_input(cache, dy, dx_only);
  EXPECT_EQ(dx_full, dx_only);
  EXPECT_THROW(net.backward_input(cache, gaussian(stream, 7, 2, 1.0), dx_only), Error);
}

}  // namespace
}  // namespace mofb::core

#include "core/actor/actor_networks.h"

#include <cmath>

#include "core/util/error.h"
#include "core/util/random.h"

namespace mofb::core {
namespace {

std::vector<nn::LayerSpec> actor_layers(int hidden, int actions) {
  using nn::LayerKind;
  return {{LayerKind::linear, hidden},
          {LayerKind::layer_norm},
          {LayerKind::tanh},
          {LayerKind::linear, hidden},
          {LayerKind::relu},
          {LayerKind::linear, actions},
          {LayerKind::tanh}};
}

// The actor's input [s, z / sqrt(d)] for the first `rows` rows (z scaled as F's, fb_networks.cpp).
template <typename Scalar>
void fill_policy_input(const Mat<Scalar>& obs, const Mat<Scalar>& z, Eigen::Index rows,
                       Mat<Scalar>& input) {
  nn::grow_rows(input, rows, obs.cols() + z.cols());
  auto top = input.topRows(rows);
  top.leftCols(obs.cols()) = obs.topRows(rows);
  top.rightCols(z.cols()) = z.topRows(rows) / std::sqrt(static_cast<Scalar>(z.cols()));
}

}  // namespace

template <typename Scalar>
ActorFbNetworks<Scalar>::ActorFbNetworks(const ActorArchitecture& arch)
    : fb(f_input_dim(arch), outcome_dim(arch), fb_part(arch)),
      actor(static_cast<int>(arch.obs_dim + arch.z_dim),
            actor_layers(static_cast<int>(arch.actor_hidden), static_cast<int>(arch.action_dim))) {}

template <typename Scalar>
void ActorFbNetworks<Scalar>::initialize(std::uint64_t seed) {
  fb.initialize(seed);
  RandomStream stream(seed, kPurposeNetworkInit, 4);
  actor.initialize(stream);
}

template <typename Scalar>
const Mat<Scalar>& policy_forward(const nn::Mlp<Scalar>& actor, const Mat<Scalar>& obs,
                                  const Mat<Scalar>& z, ActorCache<Scalar>& cache) {
  cache.input.resize(obs.rows(), obs.cols() + z.cols());
  fill_policy_input(obs, z, obs.rows(), cache.input);
  return actor.forward(cache.input, cache.mlp);
}

template <typename Scalar>
const Mat<Scalar>& policy_infer(const nn::Mlp<Scalar>& actor, const Mat<Scalar>& obs,
                                const Mat<Scalar>& z, Eigen::Index rows,
                                ActorCache<Scalar>& cache) {
  fill_policy_input(obs, z, rows, cache.input);
  return actor.infer(cache.input, rows, cache.mlp);
}

template <typename Scalar>
void reduced_q(const FbNetworks<Scalar>& fb, const Mat<Scalar>& obs_action, const Mat<Scalar>& z,
               Eigen::Index rows, TwinReduction reduction, FbQueryCache<Scalar>& cache,
               Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& out) {
  const auto heads = infer_heads(fb, obs_action, z, rows, cache);
  out.resize(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const Scalar q0 = heads[0]->row(i).dot(z.row(i));
    const Scalar q1 = heads[1]->row(i).dot(z.row(i));
    out(i) = reduction == TwinReduction::min ? std::min(q0, q1) : (q0 + q1) / Scalar(2);
  }
}

template <typename Scalar>
double ActorLoss<Scalar>::compute(const FbNetworks<Scalar>& fb, const nn::Mlp<Scalar>& actor,
                                  const Mat<Scalar>& obs, const Mat<Scalar>& z,
                                  TwinReduction reduction, Scalar* actor_grad) {
  const Eigen::Index n = obs.rows(), obs_dim = obs.cols();
  require(n >= 1 && z.rows() == n, ErrorKind::out_of_range,
          "ActorLoss: obs and z need the same number of rows (at least one)");
  const Mat<Scalar>& u = policy_forward(actor, obs, z, actor_cache_);
  const Eigen::Index actions = u.cols();
  obs_action_.resize(n, obs_dim + actions);
  obs_action_.leftCols(obs_dim) = obs;
  obs_action_.rightCols(actions) = u;
  const auto heads = forward_heads(fb, obs_action_, z, f_cache_);
  // dL/dF_k(i) = -c_k(i) z_i / N: c = 1 for the lower head (min), 1/2 for both (mean).
  for (auto& d : d_heads_) d.setZero(n, z.cols());
  double loss = 0;
  const Scalar inverse_n = Scalar(1) / static_cast<Scalar>(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Scalar q0 = heads[0]->row(i).dot(z.row(i));
    const Scalar q1 = heads[1]->row(i).dot(z.row(i));
    if (reduction == TwinReduction::min) {
      const int lower = q1 < q0 ? 1 : 0;
      loss -= static_cast<double>(std::min(q0, q1));
      d_heads_[lower].row(i) = -inverse_n * z.row(i);
    } else {
      loss -= 0.5 * (static_cast<double>(q0) + static_cast<double>(q1));
      d_heads_[0].row(i) = (Scalar(-0.5) * inverse_n) * z.row(i);
      d_heads_[1].row(i) = d_heads_[0].row(i);
    }
  }
  for (int k = 0; k < 2; ++k) {
    fb.f_heads[k].backward_input(f_cache_.head[k], d_heads_[k], d_features_[k]);
  }
  d_features_sum_ = d_features_[0] + d_features_[1];
  fb.f_trunk.backward_input(f_cache_.trunk, d_features_sum_, d_input_);
  d_action_ = d_input_.middleCols(obs_dim, actions);
  actor.backward(actor_cache_.mlp, d_action_, actor_grad, nullptr);
  return loss / static_cast<double>(n);
}

#define MOFB_INSTANTIATE(S)                                                                    \
  template struct ActorFbNetworks<S>;                                                          \
  template class ActorLoss<S>;                                                                 \
  template const Mat<S>& policy_forward<S>(const nn::Mlp<S>&, const Mat<S>&, const Mat<S>&,    \
                                           ActorCache<S>&);                                    \
  template const Mat<S>& policy_infer<S>(const nn::Mlp<S>&, const Mat<S>&, const Mat<S>&,      \
                                         Eigen::Index, ActorCache<S>&);                        \
  template void reduced_q<S>(const FbNetworks<S>&, const Mat<S>&, const Mat<S>&, Eigen::Index, \
                             TwinReduction, FbQueryCache<S>&,                                  \
                             Eigen::Matrix<S, Eigen::Dynamic, 1>&);
MOFB_INSTANTIATE(float)
MOFB_INSTANTIATE(double)
#undef MOFB_INSTANTIATE

}  // namespace mofb::core

// The networks of the Forward-Backward agent for continuous actions: F and B (FbNetworks with
// one output block, F reading [s, a] and z, B reading the outcome x') and the actor pi(s, z).
//
// Actions enter the networks rescaled to [-1, 1] (u = 2 (a - low) / (high - low) - 1), which is
// also the range of the actor's tanh output. The actor has [CA]'s layout at one width:
// Linear, LayerNorm, tanh, Linear, ReLU, Linear to A, tanh, over [s, z / sqrt(d)].
#pragma once

#include <cstdint>

#include "core/actor/actor_config.h"
#include "core/fb/fb_networks.h"

namespace mofb::core {

template <typename Scalar>
struct ActorFbNetworks {
  FbNetworks<Scalar> fb;
  nn::Mlp<Scalar> actor;

  ActorFbNetworks() = default;
  explicit ActorFbNetworks(const ActorArchitecture& arch);
  // F and B as FbNetworks::initialize(seed), the actor from (seed, kPurposeNetworkInit, 4).
  void initialize(std::uint64_t seed);
};

// The actor's workspace (one per concurrent caller).
template <typename Scalar>
struct ActorCache {
  Mat<Scalar> input;
  nn::MlpCache<Scalar> mlp;
};

// pi(s, z) for a batch (rows of obs and z): N x A in [-1, 1], recorded for backward in `cache`.
template <typename Scalar>
const Mat<Scalar>& policy_forward(const nn::Mlp<Scalar>& actor, const Mat<Scalar>& obs,
                                  const Mat<Scalar>& z, ActorCache<Scalar>& cache);
// The same for the first `rows` rows, for queries (Mlp::infer: the same bits, a cache that
// only grows).
template <typename Scalar>
const Mat<Scalar>& policy_infer(const nn::Mlp<Scalar>& actor, const Mat<Scalar>& obs,
                                const Mat<Scalar>& z, Eigen::Index rows, ActorCache<Scalar>& cache);

// The twin F heads' Q_k = F_k(s, u, z)^T z reduced (min or mean) for the first `rows` rows of
// obs_action = [s, u]: out(i).
template <typename Scalar>
void reduced_q(const FbNetworks<Scalar>& fb, const Mat<Scalar>& obs_action, const Mat<Scalar>& z,
               Eigen::Index rows, TwinReduction reduction, FbQueryCache<Scalar>& cache,
               Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& out);

// The actor's loss and its gradient:
//   L = - mean_i reduce_k F_k(s_i, pi(s_i, z_i), z_i)^T z_i,
// back through F to its action input only (F's weights are not trained by it), then through
// the actor. With the minimum, each row's gradient goes to its lower head (ties: head 0).
template <typename Scalar>
class ActorLoss {
 public:
  // ADDS dL/dtheta of the actor into actor_grad (actor.num_parameters() values) and returns L.
  double compute(const FbNetworks<Scalar>& fb, const nn::Mlp<Scalar>& actor, const Mat<Scalar>& obs,
                 const Mat<Scalar>& z, TwinReduction reduction, Scalar* actor_grad);

 private:
  ActorCache<Scalar> actor_cache_;
  FbQueryCache<Scalar> f_cache_;
  Mat<Scalar> obs_action_, d_heads_[2], d_features_[2], d_features_sum_, d_input_, d_action_;
};

extern template struct ActorFbNetworks<float>;
extern template struct ActorFbNetworks<double>;
extern template class ActorLoss<float>;
extern template class ActorLoss<double>;

}  // namespace mofb::core

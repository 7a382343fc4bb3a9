// The networks of a Forward-Backward agent and their batched forward queries.
//
// F(s, z) in R^{d x A} has a shared trunk over [encode(s); z / sqrt(d)] and two heads (twin F);
// each head outputs d*A values read as a d x A matrix in row-major order: element (c, a) is
// column c*A + a. B(s) in R^d is rescaled to norm sqrt(d). See docs/fb-training.md, "Networks".
#pragma once

#include <array>
#include <cstddef>

#include "core/fb/config.h"
#include "core/nn/mlp.h"

namespace mofb::core {

template <typename Scalar>
using Mat = nn::Matrix<Scalar>;

template <typename Scalar>
struct FbNetworks {
  nn::Mlp<Scalar> f_trunk;
  std::array<nn::Mlp<Scalar>, 2> f_heads;
  nn::Mlp<Scalar> b;
  bool normalize_b = true;  // B rescaled to norm sqrt(d) (FbArchitecture::normalize_b)
  bool twin_heads = true;

  FbNetworks() = default;
  FbNetworks(std::size_t input_dim, const FbArchitecture& arch)
      : FbNetworks(input_dim, input_dim, arch) {}
  // F reads f_input_dim features (and z), B reads b_input_dim: the continuous agent's F takes
  // the action among its inputs and its B the transition outcome (core/actor/actor_config.h).
  FbNetworks(std::size_t f_input_dim, std::size_t b_input_dim, const FbArchitecture& arch);

  // Orthogonal initialisation from (seed, kPurposeNetworkInit, network index).
  void initialize(std::uint64_t seed);
  void copy_parameters_from(const FbNetworks& other);
  // target <- (1 - tau) target + tau online for every network.
  void polyak_from(const FbNetworks& online, double tau);
};

// Workspace of the batched queries below (one per concurrent caller).
template <typename Scalar>
struct FbQueryCache {
  Mat<Scalar> trunk_input;
  nn::MlpCache<Scalar> trunk, head[2], b;
};

// rows of `out` <- sqrt(d) * rows of `in` / max(norm, 1e-12). Returns nothing; `norms`
// receives the row norms (before the max) when not null.
template <typename Scalar>
void normalize_rows_to_sqrt_d(const Mat<Scalar>& in, Mat<Scalar>& out,
                              Eigen::Matrix<Scalar, Eigen::Dynamic, 1>* norms = nullptr);

// Both heads' outputs for a batch: heads[k] is N x (d*A). `encoded_obs` is N x input_dim and
// `z` is N x d. The references point into `cache`.
template <typename Scalar>
std::array<const Mat<Scalar>*, 2> forward_heads(const FbNetworks<Scalar>& net,
                                                const Mat<Scalar>& encoded_obs,
                                                const Mat<Scalar>& z, FbQueryCache<Scalar>& cache);

// forward_heads() for inference on the first `rows` rows of encoded_obs and z (Mlp::infer):
// the heads' first `rows` rows, bit for bit the same, with a cache that only grows.
template <typename Scalar>
std::array<const Mat<Scalar>*, 2> infer_heads(const FbNetworks<Scalar>& net,
                                              const Mat<Scalar>& encoded_obs, const Mat<Scalar>& z,
                                              Eigen::Index rows, FbQueryCache<Scalar>& cache);

// Q(s, a, z) = reduce_k F_k(s, a, z)^T z for every row and action: N x A.
template <typename Scalar>
void q_values(const std::array<const Mat<Scalar>*, 2>& heads, const Mat<Scalar>& z,
              std::size_t num_actions, TwinReduction reduction, Mat<Scalar>& q);
// The same for the first `rows` rows, bit for bit, into the first `rows` rows and num_actions
// columns of q, which only grows (it holds 2 x num_actions columns: the second head's values
// are accumulated beside the first's, column by column).
template <typename Scalar>
void q_values_of_rows(const std::array<const Mat<Scalar>*, 2>& heads, const Mat<Scalar>& z,
                      Eigen::Index rows, std::size_t num_actions, TwinReduction reduction,
                      Mat<Scalar>& q);
// Both heads' values, unreduced, for the first `rows` rows: F_0's in the first num_actions
// columns of q, F_1's in the next num_actions (q only grows), the same bits as q_values_of_rows
// before its reduction.
template <typename Scalar>
void twin_q_values_of_rows(const std::array<const Mat<Scalar>*, 2>& heads, const Mat<Scalar>& z,
                           Eigen::Index rows, std::size_t num_actions, Mat<Scalar>& q);

// Index of the largest entry of each row (of the first `rows` rows and `columns` columns, if
// given); ties go to the lowest action.
template <typename Scalar>
void argmax_rows(const Mat<Scalar>& q, std::vector<int>& actions);
template <typename Scalar>
void argmax_rows(const Mat<Scalar>& q, Eigen::Index rows, Eigen::Index columns,
                 std::vector<int>& actions);

// B(obs), rescaled to norm sqrt(d) unless the networks leave B unnormalised: N x d.
template <typename Scalar>
void embed(const FbNetworks<Scalar>& net, const Mat<Scalar>& encoded_obs, Mat<Scalar>& out,
           FbQueryCache<Scalar>& cache);

}  // namespace mofb::core

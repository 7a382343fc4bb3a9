#include "core/fb/fb_networks.h"

#include <cmath>

#include "core/util/random.h"

namespace mofb::core {
namespace {

using nn::LayerKind;
using nn::LayerSpec;

// docs/fb-training.md, "Networks": trunk Linear, LayerNorm, tanh, Linear, ReLU, Linear, ReLU;
// without LayerNorm ([AT]) the first activation is a ReLU too.
std::vector<LayerSpec> trunk_layers(int hidden, bool layer_norm) {
  if (!layer_norm) {
    return {{LayerKind::linear, hidden}, {LayerKind::relu},           {LayerKind::linear, hidden},
            {LayerKind::relu},           {LayerKind::linear, hidden}, {LayerKind::relu}};
  }
  return {{LayerKind::linear, hidden},
          {LayerKind::layer_norm},
          {LayerKind::tanh},
          {LayerKind::linear, hidden},
          {LayerKind::relu},
          {LayerKind::linear, hidden},
          {LayerKind::relu}};
}

// Each head: Linear, ReLU, Linear to d * A.
std::vector<LayerSpec> head_layers(int hidden, int outputs) {
  return {{LayerKind::linear, hidden}, {LayerKind::relu}, {LayerKind::linear, outputs}};
}

// B: Linear, LayerNorm, tanh, Linear, ReLU, Linear to d (without LayerNorm: ReLU first).
std::vector<LayerSpec> backward_layers(int hidden, int z_dim, bool layer_norm) {
  if (!layer_norm) {
    return {{LayerKind::linear, hidden},
            {LayerKind::relu},
            {LayerKind::linear, hidden},
            {LayerKind::relu},
            {LayerKind::linear, z_dim}};
  }
  return {{LayerKind::linear, hidden}, {LayerKind::layer_norm}, {LayerKind::tanh},
          {LayerKind::linear, hidden}, {LayerKind::relu},       {LayerKind::linear, z_dim}};
}

}  // namespace

template <typename Scalar>
FbNetworks<Scalar>::FbNetworks(std::size_t f_input_dim, std::size_t b_input_dim,
                               const FbArchitecture& arch) {
  const int in = static_cast<int>(f_input_dim);
  const int d = static_cast<int>(arch.z_dim);
  const int fh = static_cast<int>(arch.f_hidden);
  const int bh = static_cast<int>(arch.b_hidden);
  const int outputs = d * static_cast<int>(arch.num_actions);
  f_trunk = nn::Mlp<Scalar>(in + d, trunk_layers(fh, arch.layer_norm));
  for (auto& head : f_heads) head = nn::Mlp<Scalar>(fh, head_layers(fh, outputs));
  b = nn::Mlp<Scalar>(static_cast<int>(b_input_dim), backward_layers(bh, d, arch.layer_norm));
  normalize_b = arch.normalize_b;
  twin_heads = arch.twin_heads;
}

template <typename Scalar>
void FbNetworks<Scalar>::initialize(std::uint64_t seed) {
  RandomStream trunk_stream(seed, kPurposeNetworkInit, 0);
  RandomStream head0_stream(seed, kPurposeNetworkInit, 1);
  RandomStream head1_stream(seed, kPurposeNetworkInit, 2);
  RandomStream b_stream(seed, kPurposeNetworkInit, 3);
  f_trunk.initialize(trunk_stream);
  f_heads[0].initialize(head0_stream);
  f_heads[1].initialize(head1_stream);
  // One head: head 1 starts equal to head 0 and, with the same gradients, stays equal.
  if (!twin_heads) f_heads[1].copy_parameters_from(f_heads[0]);
  b.initialize(b_stream);
}

template <typename Scalar>
void FbNetworks<Scalar>::copy_parameters_from(const FbNetworks& other) {
  f_trunk.copy_parameters_from(other.f_trunk);
  for (int k = 0; k < 2; ++k) f_heads[k].copy_parameters_from(other.f_heads[k]);
  b.copy_parameters_from(other.b);
}

template <typename Scalar>
void FbNetworks<Scalar>::polyak_from(const FbNetworks& online, double tau) {
  nn::polyak_update(f_trunk.parameters(), online.f_trunk.parameters(), f_trunk.num_parameters(),
                    tau);
  for (int k = 0; k < 2; ++k) {
    nn::polyak_update(f_heads[k].parameters(), online.f_heads[k].parameters(),
                      f_heads[k].num_parameters(), tau);
  }
  nn::polyak_update(b.parameters(), online.b.parameters(), b.num_parameters(), tau);
}

template <typename Scalar>
void normalize_rows_to_sqrt_d(const Mat<Scalar>& in, Mat<Scalar>& out,
                              Eigen::Matrix<Scalar, Eigen::Dynamic, 1>* norms) {
  const Scalar scale = std::sqrt(static_cast<Scalar>(in.cols()));
  out.resize(in.rows(), in.cols());
  if (norms != nullptr) norms->resize(in.rows());
  for (Eigen::Index i = 0; i < in.rows(); ++i) {
    const Scalar norm = in.row(i).norm();
    if (norms != nullptr) (*norms)(i) = norm;
    out.row(i) = in.row(i) * (scale / std::max(norm, static_cast<Scalar>(1e-12)));
  }
}

template <typename Scalar>
std::array<const Mat<Scalar>*, 2> forward_heads(const FbNetworks<Scalar>& net,
                                                const Mat<Scalar>& encoded_obs,
                                                const Mat<Scalar>& z, FbQueryCache<Scalar>& cache) {
  const Eigen::Index n = encoded_obs.rows();
  cache.trunk_input.resize(n, encoded_obs.cols() + z.cols());
  cache.trunk_input.leftCols(encoded_obs.cols()) = encoded_obs;
  // z lies on the sphere of radius sqrt(d) while an encoded observation has norm about 1: fed
  // raw, z would dominate the first layer. Like [AT]'s squashing of z, F sees z / sqrt(d);
  // measured on DST with perfect data, it converged faster and reached more goals
  // (docs/fb-training.md, "Networks" and the Appendix).
  cache.trunk_input.rightCols(z.cols()) = z / std::sqrt(static_cast<Scalar>(z.cols()));
  const Mat<Scalar>& features = net.f_trunk.forward(cache.trunk_input, cache.trunk);
  return {&net.f_heads[0].forward(features, cache.head[0]),
          &net.f_heads[1].forward(features, cache.head[1])};
}

template <typename Scalar>
std::array<const Mat<Scalar>*, 2> infer_heads(const FbNetworks<Scalar>& net,
                                              const Mat<Scalar>& encoded_obs, const Mat<Scalar>& z,
                                              Eigen::Index rows, FbQueryCache<Scalar>& cache) {
  nn::grow_rows(cache.trunk_input, rows, encoded_obs.cols() + z.cols());
  auto input = cache.trunk_input.topRows(rows);
  input.leftCols(encoded_obs.cols()) = encoded_obs.topRows(rows);
  input.rightCols(z.cols()) =
      z.topRows(rows) / std::sqrt(static_cast<Scalar>(z.cols()));  // as forward_heads
  const Mat<Scalar>& features = net.f_trunk.infer(cache.trunk_input, rows, cache.trunk);
  return {&net.f_heads[0].infer(features, rows, cache.head[0]),
          &net.f_heads[1].infer(features, rows, cache.head[1])};
}

template <typename Scalar>
void twin_q_values_of_rows(const std::array<const Mat<Scalar>*, 2>& heads, const Mat<Scalar>& z,
                           Eigen::Index rows, std::size_t num_actions, Mat<Scalar>& q) {
  const Eigen::Index d = z.cols();
  const auto actions = static_cast<Eigen::Index>(num_actions);
  nn::grow_rows(q, rows, 2 * actions);  // head 0's values in the first A columns, head 1's next
  // Column by column, so that every access runs down contiguous rows; each (row, action) still
  // sums its d products in the order c = 0, 1, ..., as the row-by-row loop did.
  auto q0 = q.topRows(rows).leftCols(actions);
  auto q1 = q.topRows(rows).rightCols(actions);
  q0.setZero();
  q1.setZero();
  for (Eigen::Index c = 0; c < d; ++c) {
    const auto zc = z.col(c).head(rows).array();
    for (Eigen::Index a = 0; a < actions; ++a) {
      q0.col(a).array() += heads[0]->col(c * actions + a).head(rows).array() * zc;
      q1.col(a).array() += heads[1]->col(c * actions + a).head(rows).array() * zc;
    }
  }
}

template <typename Scalar>
void q_values_of_rows(const std::array<const Mat<Scalar>*, 2>& heads, const Mat<Scalar>& z,
                      Eigen::Index rows, std::size_t num_actions, TwinReduction reduction,
                      Mat<Scalar>& q) {
  twin_q_values_of_rows(heads, z, rows, num_actions, q);
  const auto actions = static_cast<Eigen::Index>(num_actions);
  auto q0 = q.topRows(rows).leftCols(actions);
  auto q1 = q.topRows(rows).rightCols(actions);
  if (reduction == TwinReduction::min) {
    q0 = q0.cwiseMin(q1);
  } else {
    q0 = (q0 + q1) / Scalar(2);
  }
}

template <typename Scalar>
void q_values(const std::array<const Mat<Scalar>*, 2>& heads, const Mat<Scalar>& z,
              std::size_t num_actions, TwinReduction reduction, Mat<Scalar>& q) {
  const Eigen::Index n = z.rows(), d = z.cols();
  const auto actions = static_cast<Eigen::Index>(num_actions);
  q.resize(n, actions);
  // Column by column, as q_values_of_rows (each entry sums its d products in the order
  // c = 0, 1, ..., the same bits as a row-by-row loop, without striding along rows).
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> second(n);
  for (Eigen::Index a = 0; a < actions; ++a) {
    auto first = q.col(a);
    first.setZero();
    second.setZero();
    for (Eigen::Index c = 0; c < d; ++c) {
      first.array() += heads[0]->col(c * actions + a).array() * z.col(c).array();
      second.array() += heads[1]->col(c * actions + a).array() * z.col(c).array();
    }
    if (reduction == TwinReduction::min) {
      first = first.cwiseMin(second);
    } else {
      first = (first + second) / Scalar(2);
    }
  }
}

template <typename Scalar>
void argmax_rows(const Mat<Scalar>& q, Eigen::Index rows, Eigen::Index columns,
                 std::vector<int>& actions) {
  actions.resize(static_cast<std::size_t>(rows));
  for (Eigen::Index i = 0; i < rows; ++i) {
    Eigen::Index best = 0;
    for (Eigen::Index a = 1; a < columns; ++a) {
      if (q(i, a) > q(i, best)) best = a;
    }
    actions[static_cast<std::size_t>(i)] = static_cast<int>(best);
  }
}

template <typename Scalar>
void argmax_rows(const Mat<Scalar>& q, std::vector<int>& actions) {
  argmax_rows(q, q.rows(), q.cols(), actions);
}

template <typename Scalar>
void embed(const FbNetworks<Scalar>& net, const Mat<Scalar>& encoded_obs, Mat<Scalar>& out,
           FbQueryCache<Scalar>& cache) {
  const Mat<Scalar>& raw = net.b.forward(encoded_obs, cache.b);
  if (net.normalize_b) {
    normalize_rows_to_sqrt_d(raw, out);
  } else {
    out = raw;
  }
}

#define MOFB_INSTANTIATE(S)                                                                   \
  template struct FbNetworks<S>;                                                              \
  template void normalize_rows_to_sqrt_d<S>(const Mat<S>&, Mat<S>&,                           \
                                            Eigen::Matrix<S, Eigen::Dynamic, 1>*);            \
  template std::array<const Mat<S>*, 2> forward_heads<S>(const FbNetworks<S>&, const Mat<S>&, \
                                                         const Mat<S>&, FbQueryCache<S>&);    \
  template void q_values<S>(const std::array<const Mat<S>*, 2>&, const Mat<S>&, std::size_t,  \
                            TwinReduction, Mat<S>&);                                          \
  template void q_values_of_rows<S>(const std::array<const Mat<S>*, 2>&, const Mat<S>&,       \
                                    Eigen::Index, std::size_t, TwinReduction, Mat<S>&);       \
  template void twin_q_values_of_rows<S>(const std::array<const Mat<S>*, 2>&, const Mat<S>&,  \
                                         Eigen::Index, std::size_t, Mat<S>&);                 \
  template std::array<const Mat<S>*, 2> infer_heads<S>(                                       \
      const FbNetworks<S>&, const Mat<S>&, const Mat<S>&, Eigen::Index, FbQueryCache<S>&);    \
  template void argmax_rows<S>(const Mat<S>&, std::vector<int>&);                             \
  template void argmax_rows<S>(const Mat<S>&, Eigen::Index, Eigen::Index, std::vector<int>&); \
  template void embed<S>(const FbNetworks<S>&, const Mat<S>&, Mat<S>&, FbQueryCache<S>&);
MOFB_INSTANTIATE(float)
MOFB_INSTANTIATE(double)
#undef MOFB_INSTANTIATE

}  // namespace mofb::core

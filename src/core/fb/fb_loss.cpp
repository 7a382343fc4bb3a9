#include "core/fb/fb_loss.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <Eigen/Eigenvalues>

#include "core/nn/gemm.h"
#include "core/nn/kernels.h"
#include "core/util/error.h"
#include "core/util/parallel.h"

namespace mofb::core {

using nn::product_by_rows;

template <typename Scalar>
void FbGradients<Scalar>::resize_like(const FbNetworks<Scalar>& net) {
  f_trunk.resize(net.f_trunk.num_parameters());
  f_head0.resize(net.f_heads[0].num_parameters());
  f_head1.resize(net.f_heads[1].num_parameters());
  b.resize(net.b.num_parameters());
}

template <typename Scalar>
void FbGradients<Scalar>::set_zero() {
  for (auto* v : {&f_trunk, &f_head0, &f_head1, &b}) std::fill(v->begin(), v->end(), Scalar(0));
}

namespace {

// Column a of a head's d x A block for every row: out(i, c) = heads(i, c*A + a_i).
template <typename Scalar>
void gather_action_columns(const Mat<Scalar>& heads, const std::vector<int>& actions,
                           std::size_t num_actions, Mat<Scalar>& out) {
  const Eigen::Index n = heads.rows();
  const auto a_count = static_cast<Eigen::Index>(num_actions);
  const Eigen::Index d = heads.cols() / a_count;
  out.resize(n, d);
  // Column by column (both matrices are column-major): out's column c reads row i of column
  // c*A + a_i, so every access walks down a column instead of striding along a row.
  for (Eigen::Index c = 0; c < d; ++c) {
    const Scalar* group = heads.col(c * a_count).data();
    const Eigen::Index stride = heads.outerStride();
    Scalar* column = out.col(c).data();
    for (Eigen::Index i = 0; i < n; ++i) {
      column[i] = group[actions[static_cast<std::size_t>(i)] * stride + i];
    }
  }
}

// The inverse of gather: d_heads(i, c*A + a_i) = d_f(i, c), zero elsewhere.
template <typename Scalar>
void scatter_action_columns(const Mat<Scalar>& d_f, const std::vector<int>& actions,
                            std::size_t num_actions, Mat<Scalar>& d_heads) {
  const Eigen::Index n = d_f.rows(), d = d_f.cols();
  const auto a_count = static_cast<Eigen::Index>(num_actions);
  d_heads.setZero(n, d * a_count);
  // Column by column, as gather_action_columns.
  for (Eigen::Index c = 0; c < d; ++c) {
    Scalar* group = d_heads.col(c * a_count).data();
    const Eigen::Index stride = d_heads.outerStride();
    const Scalar* column = d_f.col(c).data();
    for (Eigen::Index i = 0; i < n; ++i) {
      group[actions[static_cast<std::size_t>(i)] * stride + i] = column[i];
    }
  }
}

// f_bar(i, c) = sum_a pi(i, a) heads(i, c*A + a) with pi = softmax(q / temperature) per row.
template <typename Scalar>
void boltzmann_columns(const Mat<Scalar>& heads, const Mat<Scalar>& q, double temperature,
                       std::size_t num_actions, Mat<Scalar>& out) {
  const Eigen::Index n = heads.rows();
  const auto a_count = static_cast<Eigen::Index>(num_actions);
  const Eigen::Index d = heads.cols() / a_count;
  out.setZero(n, d);
  std::vector<Scalar> pi(num_actions);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Scalar top = q.row(i).maxCoeff();
    Scalar total = 0;
    for (Eigen::Index a = 0; a < a_count; ++a) {
      pi[a] = std::exp((q(i, a) - top) / static_cast<Scalar>(temperature));
      total += pi[a];
    }
    for (Eigen::Index a = 0; a < a_count; ++a) {
      const Scalar p = pi[a] / total;
      for (Eigen::Index c = 0; c < d; ++c) out(i, c) += p * heads(i, c * a_count + a);
    }
  }
}

}  // namespace

template <typename Scalar>
void FbLoss<Scalar>::target_columns(const FbNetworks<Scalar>& online,
                                    const FbNetworks<Scalar>& target, const FbBatch<Scalar>& batch,
                                    std::size_t num_actions, const FbLossOptions& options) {
  // The state each row's target bootstraps from: s'_i, or s_{t+n_i} with multi-step targets.
  const Mat<Scalar>& from = batch.multistep() ? batch.bootstrap_obs : batch.next_obs;
  const auto heads = forward_heads(target, from, batch.z, target_cache_);
  q_values(heads, batch.z, num_actions, options.target_reduction, q_);
  if (options.double_target) {
    // The online networks choose, the target networks evaluate (q_ is then the online Q).
    q_values(forward_heads(online, from, batch.z, chooser_cache_), batch.z, num_actions,
             options.target_reduction, q_chooser_);
  }
  const Mat<Scalar>& chooser = options.double_target ? q_chooser_ : q_;
  if (options.boltzmann_temperature > 0) {
    for (int k = 0; k < 2; ++k) {
      boltzmann_columns(*heads[k], chooser, options.boltzmann_temperature, num_actions, f_bar_[k]);
    }
  } else {
    argmax_rows(chooser, next_actions_);
    for (int k = 0; k < 2; ++k)
      gather_action_columns(*heads[k], next_actions_, num_actions, f_bar_[k]);
  }
  if (options.q_loss_coef != 0) {
    // Vbar_i = reduce_k Fbar_k(s'_i, a*_i, z_i)^T z_i, before the heads are merged below.
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> v0 =
        (f_bar_[0].array() * batch.z.array()).rowwise().sum();
    const Eigen::Matrix<Scalar, Eigen::Dynamic, 1> v1 =
        (f_bar_[1].array() * batch.z.array()).rowwise().sum();
    if (options.target_reduction == TwinReduction::mean) {
      v_bar_ = (v0 + v1) * Scalar(0.5);
    } else {
      v_bar_ = v0.cwiseMin(v1);
    }
  }
}

template <typename Scalar>
void FbLoss<Scalar>::target_matrix(const FbBatch<Scalar>& batch, const FbLossOptions& options) {
  if (options.target_reduction == TwinReduction::mean) {
    f_bar_[0] = (f_bar_[0] + f_bar_[1]) * Scalar(0.5);
    t_.resize(f_bar_[0].rows(), b_bar_.rows());
    product_by_rows(t_, f_bar_[0], b_bar_.transpose(), false);
  } else {
    for (int k = 0; k < 2; ++k) {
      t_heads_[k].resize(f_bar_[k].rows(), b_bar_.rows());
      product_by_rows(t_heads_[k], f_bar_[k], b_bar_.transpose(), false);
    }
    t_ = t_heads_[0].cwiseMin(t_heads_[1]);
  }
  // Row i of the target is discounted by gamma_i (zero after a true terminal): column by column,
  // since t_ is column-major (row by row strided through N x N values and cost 4 % of an update).
  const Eigen::Map<const Eigen::Array<Scalar, Eigen::Dynamic, 1>> discount(batch.discount.data(),
                                                                           t_.rows());
  t_.array().colwise() *= discount;
}

template <typename Scalar>
void FbLoss<Scalar>::q_targets(const FbBatch<Scalar>& batch) {
  const Eigen::Index n = b_.rows();
  // Sigma^+ by eigendecomposition in double: Sigma is d x d, positive semi-definite, and of
  // rank at most the number of distinct next states in the batch. Eigenvalues below 1e-6 of
  // the largest count as zero (noise directions would otherwise blow the reward up).
  const Eigen::MatrixXd sigma =
      (b_.transpose() * b_).template cast<double>() / static_cast<double>(n);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(sigma);
  const Eigen::VectorXd& values = eigen.eigenvalues();
  const double cutoff = 1e-6 * std::max(values.maxCoeff(), 1e-30);
  Eigen::VectorXd inverted(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i)
    inverted(i) = values(i) > cutoff ? 1.0 / values(i) : 0.0;
  sigma_inverse_ = (eigen.eigenvectors() * inverted.asDiagonal() * eigen.eigenvectors().transpose())
                       .template cast<Scalar>();
  // r_i = B(s'_i)^T Sigma^+ z_i.
  implied_.resize(n, b_.cols());
  product_by_rows(implied_, b_, sigma_inverse_, false);
  q_target_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    q_target_(i) = implied_.row(i).dot(batch.z.row(i)) +
                   batch.discount[static_cast<std::size_t>(i)] * v_bar_(i);
  }
  // Multi-step: the implied rewards of the later steps, discounted.
  if (batch.later_rows.empty()) return;
  Mat<Scalar> implied_later(b_later_.rows(), b_later_.cols());
  product_by_rows(implied_later, b_later_, sigma_inverse_, false);
  for (std::size_t l = 0; l < batch.later_rows.size(); ++l) {
    const Eigen::Index i = batch.later_rows[l];
    q_target_(i) += batch.later_weights[l] *
                    implied_later.row(static_cast<Eigen::Index>(l)).dot(batch.z.row(i));
  }
}

template <typename Scalar>
FbLossTerms FbLoss<Scalar>::compute(const FbNetworks<Scalar>& online,
                                    const FbNetworks<Scalar>& target, const FbBatch<Scalar>& batch,
                                    std::size_t num_actions, const FbLossOptions& options,
                                    FbGradients<Scalar>& grads) {
  const Eigen::Index n = batch.obs.rows();
  require(n >= 2, ErrorKind::invalid_argument, "an FB batch needs at least 2 transitions");
  const Scalar off_count = static_cast<Scalar>(n) * static_cast<Scalar>(n - 1);

  // The update runs as independent tasks, each on one thread (nn::run_tasks): on two threads
  // the small networks of the defaults, whose products are too small to split (util/parallel.h),
  // still use both cores. Every task writes its own buffers and every sum keeps its order, so
  // the bits are those of running the tasks one after another.
  const std::array<const Mat<Scalar>*, 2> b_raw =
      forward_passes(online, target, batch, num_actions, options);
  target_matrix(batch, options);
  if (options.q_loss_coef != 0) q_targets(batch);
  FbLossTerms terms = head_losses(online, batch, num_actions, options, off_count, grads);
  nn::run_tasks({
      [&] { backward_trunk(online, n, grads); },
      [&] { b_gradient(online, batch, options, off_count, b_raw, terms, grads); },
  });
  return terms;
}

// (Ordered so that with two threads both F passes go to different threads.)
template <typename Scalar>
std::array<const Mat<Scalar>*, 2> FbLoss<Scalar>::forward_passes(const FbNetworks<Scalar>& online,
                                                                 const FbNetworks<Scalar>& target,
                                                                 const FbBatch<Scalar>& batch,
                                                                 std::size_t num_actions,
                                                                 const FbLossOptions& options) {
  const auto later = static_cast<Eigen::Index>(batch.later_rows.size());
  std::array<const Mat<Scalar>*, 2> heads{};
  const Mat<Scalar>* b_raw = nullptr;
  const Mat<Scalar>* b_later_raw = nullptr;
  nn::run_tasks({
      [&] { target_columns(online, target, batch, num_actions, options); },
      [&] {
        heads = forward_heads(online, batch.obs, batch.z, online_cache_);
        for (int k = 0; k < 2; ++k)
          gather_action_columns(*heads[k], batch.actions, num_actions, f_[k]);
      },
      [&] { embed(target, batch.next_obs, b_bar_, target_cache_); },
      [&] {
        // Normalised B(s'), and for multi-step positives B of the later states, with gradient.
        b_raw = &online.b.forward(batch.next_obs, online_cache_.b);
        if (online.normalize_b) {
          normalize_rows_to_sqrt_d(*b_raw, b_, &b_norms_);
        } else {
          b_ = *b_raw;
        }
        if (later != 0) {
          b_later_raw = &online.b.forward(batch.later_obs, later_cache_);
          if (online.normalize_b) {
            normalize_rows_to_sqrt_d(*b_later_raw, b_later_, &b_later_norms_);
          } else {
            b_later_ = *b_later_raw;
          }
        }
      },
  });
  return {b_raw, b_later_raw};
}

template <typename Scalar>
FbLossTerms FbLoss<Scalar>::head_losses(const FbNetworks<Scalar>& online,
                                        const FbBatch<Scalar>& batch, std::size_t num_actions,
                                        const FbLossOptions& options, Scalar off_count,
                                        FbGradients<Scalar>& grads) {
  const Eigen::Index n = batch.obs.rows();
  const auto later = static_cast<Eigen::Index>(batch.later_rows.size());
  std::array<HeadTerms, 2> head_terms{};
  nn::run_tasks({[&] {
                   head_gradient(0, online, batch, num_actions, options, off_count,
                                 grads.f_head0.data(), head_terms[0]);
                 },
                 [&] {
                   head_gradient(1, online, batch, num_actions, options, off_count,
                                 grads.f_head1.data(), head_terms[1]);
                 }});
  FbLossTerms terms;
  terms.later_steps = static_cast<double>(later) / static_cast<double>(n);
  for (const HeadTerms& h : head_terms) {  // in the order of one head after the other
    terms.fb_offdiag += h.offdiag;
    terms.fb_diag -= h.trace / static_cast<double>(n);
    terms.fb_diag -= h.positives;
    terms.q_loss += h.q_loss;
  }
  return terms;
}

template <typename Scalar>
void FbLoss<Scalar>::backward_trunk(const FbNetworks<Scalar>& online, Eigen::Index n,
                                    FbGradients<Scalar>& grads) {
  d_trunk_.setZero(n, online.f_trunk.out_features());
  for (int k = 0; k < 2; ++k) d_trunk_ += d_trunk_part_[k];
  online.f_trunk.backward(online_cache_.trunk, d_trunk_, grads.f_trunk.data(), nullptr);
}

template <typename Scalar>
void FbLoss<Scalar>::b_gradient(const FbNetworks<Scalar>& online, const FbBatch<Scalar>& batch,
                                const FbLossOptions& options, Scalar off_count,
                                const std::array<const Mat<Scalar>*, 2>& b_raw, FbLossTerms& terms,
                                FbGradients<Scalar>& grads) {
  const Eigen::Index n = batch.obs.rows();
  const auto later = static_cast<Eigen::Index>(batch.later_rows.size());
  d_b_.setZero(n, b_.cols());
  if (later != 0) d_b_later_.setZero(later, b_.cols());
  const Scalar inverse_n = Scalar(1) / static_cast<Scalar>(n);
  for (int k = 0; k < 2; ++k) {
    product_by_rows(d_b_, g_[k].transpose(), f_[k], true);
    // Multi-step positives: - w_l F_k(i_l)^T B(x_l) / N each.
    for (Eigen::Index l = 0; l < later; ++l) {
      const Eigen::Index i = batch.later_rows[static_cast<std::size_t>(l)];
      const Scalar w = batch.later_weights[static_cast<std::size_t>(l)] * inverse_n;
      d_b_later_.row(l) -= w * f_[k].row(i);
    }
  }
  if (options.ortho_coef != 0) add_orthonormality(options.ortho_coef, off_count, terms);
  // Through the GEMM seam into a kept buffer (an Eigen product here went to OpenBLAS and
  // allocated its result at every update).
  const Eigen::Index d = b_.cols();
  covariance_.resize(d, d);
  product_by_rows(covariance_, b_.transpose(), b_, false);
  covariance_ /= static_cast<Scalar>(n);
  covariance_.diagonal().array() -= Scalar(1);
  terms.ortho_error = static_cast<double>(covariance_.norm()) / std::sqrt(static_cast<double>(d));
  backward_b(online, online_cache_.b, *b_raw[0], d_b_, b_norms_, grads);
  if (later != 0) backward_b(online, later_cache_, *b_raw[1], d_b_later_, b_later_norms_, grads);
}

template <typename Scalar>
void FbLoss<Scalar>::head_gradient(int k, const FbNetworks<Scalar>& online,
                                   const FbBatch<Scalar>& batch, std::size_t num_actions,
                                   const FbLossOptions& options, Scalar off_count,
                                   Scalar* head_grad, HeadTerms& out) {
  const Eigen::Index n = batch.obs.rows();
  Mat<Scalar>& m = m_[k];
  Mat<Scalar>& g = g_[k];
  Mat<Scalar>& d_f = d_f_[k];
  m.resize(n, n);
  product_by_rows(m, f_[k], b_.transpose(), false);
  // g = dL/dM: the off-diagonal TD error over N(N-1), and -1/N on the diagonal.
  if constexpr (std::is_same_v<Scalar, float>) {
    // One fused pass over the N x N values in this CPU's kernels (nn/kernels.h).
    g.resize(n, n);
    double trace = 0;
    const double squares =
        nn::kernels().td_gradient(m.data(), t_.data(), n, 0, n, off_count,
                                  Scalar(-1) / static_cast<Scalar>(n), g.data(), &trace);
    out.offdiag = 0.5 * squares / static_cast<double>(off_count);
    out.trace = trace;
  } else {
    g = m - t_;
    g.diagonal().setZero();
    out.offdiag = 0.5 * static_cast<double>(g.squaredNorm()) / static_cast<double>(off_count);
    out.trace = static_cast<double>(m.trace());
    g /= off_count;
    g.diagonal().setConstant(Scalar(-1) / static_cast<Scalar>(n));
  }
  d_f.resize(n, b_.cols());
  product_by_rows(d_f, g, b_, false);
  // Multi-step positives: - w_l F_k(i_l)^T B(x_l) / N each (B's share in compute()).
  const Scalar inverse_n = Scalar(1) / static_cast<Scalar>(n);
  double positives = 0;
  for (std::size_t l = 0; l < batch.later_rows.size(); ++l) {
    const Eigen::Index i = batch.later_rows[l];
    const Scalar w = batch.later_weights[l] * inverse_n;
    const auto b_l = b_later_.row(static_cast<Eigen::Index>(l));
    positives += static_cast<double>(w * f_[k].row(i).dot(b_l));
    d_f.row(i) -= w * b_l;
  }
  out.positives = positives;
  if (options.q_loss_coef != 0) {
    // dL_Q/dF_k(i) = 2 coef (Q_k(i) - target_i) z_i / N.
    const Scalar coef = static_cast<Scalar>(options.q_loss_coef);
    double squares = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Scalar error = f_[k].row(i).dot(batch.z.row(i)) - q_target_(i);
      squares += static_cast<double>(error) * static_cast<double>(error);
      d_f.row(i) += (Scalar(2) * coef * error / static_cast<Scalar>(n)) * batch.z.row(i);
    }
    out.q_loss = options.q_loss_coef * squares / static_cast<double>(n);
  }
  scatter_action_columns(d_f, batch.actions, num_actions, d_heads_[k]);
  online.f_heads[k].backward(online_cache_.head[k], d_heads_[k], head_grad, &d_trunk_part_[k]);
}

// Orthonormality: lambda (mean_{i!=j} C_ij^2 - 2 mean_i C_ii), dL/dB = 2 H B.
template <typename Scalar>
void FbLoss<Scalar>::add_orthonormality(double coef, Scalar off_count, FbLossTerms& terms) {
  const Eigen::Index n = b_.rows();
  const Scalar lambda = static_cast<Scalar>(coef);
  c_.resize(n, n);
  product_by_rows(c_, b_, b_.transpose(), false);
  const Scalar trace = c_.trace();
  h_ = c_;
  h_.diagonal().setZero();
  terms.ortho = static_cast<double>(lambda) *
                (static_cast<double>(h_.squaredNorm()) / static_cast<double>(off_count) -
                 2.0 * static_cast<double>(trace) / static_cast<double>(n));
  // H carries the factor 2 of dL/dB = 2 H B.
  h_ *= Scalar(4) * lambda / off_count;
  h_.diagonal().setConstant(Scalar(-4) * lambda / static_cast<Scalar>(n));
  product_by_rows(d_b_, h_, b_, true);
}

// Back through y = sqrt(d) x / |x|: dx = (sqrt(d) / |x|) (g - (g.u) u), u = x / |x|.
template <typename Scalar>
void FbLoss<Scalar>::backward_b(const FbNetworks<Scalar>& online, const nn::MlpCache<Scalar>& cache,
                                const Mat<Scalar>& b_raw, const Mat<Scalar>& d_b,
                                const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b_norms,
                                FbGradients<Scalar>& grads) {
  const Eigen::Index n = d_b.rows();
  const Scalar scale = std::sqrt(static_cast<Scalar>(d_b.cols()));
  d_b_raw_.resize(n, d_b.cols());
  if (!online.normalize_b) d_b_raw_ = d_b;
  for (Eigen::Index i = 0; online.normalize_b && i < n; ++i) {
    const Scalar norm = std::max(b_norms(i), static_cast<Scalar>(1e-12));
    const auto u = b_raw.row(i) / norm;
    const Scalar along = d_b.row(i).dot(u);
    d_b_raw_.row(i) = (d_b.row(i) - along * u) * (scale / norm);
  }
  online.b.backward(cache, d_b_raw_, grads.b.data(), nullptr);
}

template struct FbGradients<float>;
template struct FbGradients<double>;
template class FbLoss<float>;
template class FbLoss<double>;

}  // namespace mofb::core

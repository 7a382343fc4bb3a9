// The Forward-Backward loss of one batch and its gradients (docs/fb-training.md, "Loss",
// "Orthonormality" and "Gradients", which say why each term is there).
//
//   L = sum_k [ 1/2 mean_{i!=j} (M_k[i,j] - g_i T[i,j])^2 - mean_i M_k[i,i] ]
//       + lambda (mean_{i!=j} C[i,j]^2 - 2 mean_i C[i,i])
//
// with M_k = F_k(s_i, a_i, z_i)^T B(s'_j), T = reduce_k Fbar_k(s'_i, a*_i, z_i)^T Bbar(s'_j)
// (target networks, no gradient), C = B B^T and g_i = gamma * (1 - terminal_i). The measure
// counts next states: a transition's own next state is the positive (diagonal) sample.
//
// Multi-step targets (docs/fb-training.md, "Multi-step targets") add, for a row whose
// trajectory continues n_i - 1 steps s_{t+2} .. s_{t+n_i}, the positives
// - sum_{k=1}^{n_i - 1} gamma^k F_k(s_i, a_i, z_i)^T B(s_{t+k+1}) / N to each head's sum (with
// their gradient into B), and bootstrap the target from s_{t+n_i} instead of s'_i, with
// g_i = gamma^{n_i} (zero after a true terminal):
//
//   T[i, j] = reduce_k Fbar_k(s_{t+n_i}, a*_i, z_i)^T Bbar(s'_j).
//
// Optionally (q_loss_coef > 0; docs/fb-training.md, "Auxiliary Q-loss") the auxiliary Q-loss
// on the implied reward trains the quantity the policy acts on, Q_k(s, a, z) = F_k(s, a, z)^T z,
// directly:
//
//   L_Q = q_loss_coef * sum_k mean_i (F_k(s_i, a_i, z_i)^T z_i - r_i - g_i Vbar_i)^2
//
// with r_i = B(s'_i)^T Sigma^+ z_i, Sigma = B^T B / N over the batch's online B(s') (no
// gradient; the pseudo-inverse, because the batch's B has rank at most its distinct next
// states), and Vbar_i = reduce_k Fbar_k(s'_i, a*_i, z_i)^T z_i. With multi-step targets r_i
// adds gamma^k B(s_{t+k+1})^T Sigma^+ z_i for the row's later positives, and Vbar_i is taken at
// s_{t+n_i}.
#pragma once

#include <array>
#include <vector>

#include "core/fb/fb_networks.h"

namespace mofb::core {

template <typename Scalar>
struct FbBatch {
  Mat<Scalar> obs;       // N x input_dim (encoded)
  Mat<Scalar> next_obs;  // N x input_dim (encoded)
  std::vector<int> actions;
  std::vector<Scalar> discount;  // gamma * (1 - terminal), per row (gamma^{n_i} multi-step)
  Mat<Scalar> z;                 // N x d, each on the sphere of radius sqrt(d)
  // Multi-step targets; all empty for one-step targets. Row l of later_obs (encoded) is a
  // later positive s_{t+k+1}, k >= 1, of batch row later_rows[l], weighted later_weights[l] =
  // gamma^k. bootstrap_obs (N x input_dim) holds the state each row's target starts from.
  Mat<Scalar> later_obs;
  std::vector<int> later_rows;
  std::vector<Scalar> later_weights;
  Mat<Scalar> bootstrap_obs;
  bool multistep() const { return bootstrap_obs.rows() != 0; }
};

struct FbLossOptions {
  double ortho_coef = 1.0;
  double boltzmann_temperature = 0.0;  // 0 = greedy
  TwinReduction target_reduction = TwinReduction::mean;
  double q_loss_coef = 0.0;  // 0 = no Q-loss
  // Double-Q target: the next action a* is the online networks' greedy action at s' (no
  // gradient), evaluated by the target networks. Decouples the choice from the target's own
  // noise, whose maximum over actions otherwise overestimates self-loops (moves into walls).
  bool double_target = false;
};

struct FbLossTerms {
  double fb_offdiag = 0;   // 1/2 mean off-diagonal squared TD error, summed over heads
  double fb_diag = 0;      // - mean diagonal of M, summed over heads
  double ortho = 0;        // the orthonormality term, times its coefficient
  double q_loss = 0;       // the Q-loss term, times its coefficient
  double ortho_error = 0;  // ||B^T B / N - I||_F / sqrt(d): a diagnostic, not part of the loss
  // Multi-step targets: the later positives kept per row (0 with one-step targets); a
  // diagnostic of how far the traces reach before their first non-greedy action.
  double later_steps = 0;
  double total() const { return fb_offdiag + fb_diag + ortho + q_loss; }
};

// Gradients of the online networks, flat, in each network's parameter layout.
template <typename Scalar>
struct FbGradients {
  std::vector<Scalar> f_trunk, f_head0, f_head1, b;
  void resize_like(const FbNetworks<Scalar>& net);
  void set_zero();
};

// Computes the loss of `batch` and ADDS its gradients with respect to the online networks
// into `grads` (call grads.set_zero() first). Holds the workspaces, so reuse one instance.
template <typename Scalar>
class FbLoss {
 public:
  FbLossTerms compute(const FbNetworks<Scalar>& online, const FbNetworks<Scalar>& target,
                      const FbBatch<Scalar>& batch, std::size_t num_actions,
                      const FbLossOptions& options, FbGradients<Scalar>& grads);

 private:
  // compute()'s stages, each running its independent tasks on threads (nn::run_tasks).
  // 1. The forward passes: the target's F columns and its B, the online F columns and B;
  //    returns B's raw (unnormalised) outputs for the next states and the later states (null
  //    without multi-step positives).
  std::array<const Mat<Scalar>*, 2> forward_passes(const FbNetworks<Scalar>& online,
                                                   const FbNetworks<Scalar>& target,
                                                   const FbBatch<Scalar>& batch,
                                                   std::size_t num_actions,
                                                   const FbLossOptions& options);
  // 2. Each head's TD error, its gradient and its backward pass; the loss terms they give.
  FbLossTerms head_losses(const FbNetworks<Scalar>& online, const FbBatch<Scalar>& batch,
                          std::size_t num_actions, const FbLossOptions& options, Scalar off_count,
                          FbGradients<Scalar>& grads);
  // 3. Back through F's trunk, and B's gradient (both heads' share, orthonormality) through B.
  void backward_trunk(const FbNetworks<Scalar>& online, Eigen::Index n, FbGradients<Scalar>& grads);
  void b_gradient(const FbNetworks<Scalar>& online, const FbBatch<Scalar>& batch,
                  const FbLossOptions& options, Scalar off_count,
                  const std::array<const Mat<Scalar>*, 2>& b_raw, FbLossTerms& terms,
                  FbGradients<Scalar>& grads);
  // The target's F columns at each row's bootstrap state and next action (f_bar_, and v_bar_
  // for the Q-loss); then, with the target's B(s') in b_bar_, the discounted target t_.
  void target_columns(const FbNetworks<Scalar>& online, const FbNetworks<Scalar>& target,
                      const FbBatch<Scalar>& batch, std::size_t num_actions,
                      const FbLossOptions& options);
  void target_matrix(const FbBatch<Scalar>& batch, const FbLossOptions& options);
  // Head k's share of the loss: M_k = F_k B^T, its TD gradient g_[k], dL/dF_k and the head's
  // backward pass (its weights' gradient into head_grad, its input's into d_trunk_part_[k]).
  struct HeadTerms {
    double offdiag = 0, trace = 0, positives = 0, q_loss = 0;
  };
  void head_gradient(int k, const FbNetworks<Scalar>& online, const FbBatch<Scalar>& batch,
                     std::size_t num_actions, const FbLossOptions& options, Scalar off_count,
                     Scalar* head_grad, HeadTerms& out);
  // The Q-loss targets r_i + g_i Vbar_i from b_ (online B(s')) and v_bar_.
  void q_targets(const FbBatch<Scalar>& batch);
  // The orthonormality penalty's value into terms and its gradient into d_b_; off_count =
  // N(N - 1).
  void add_orthonormality(double coef, Scalar off_count, FbLossTerms& terms);
  // d_b back through B's row normalisation (when the networks normalise B: b_norms are the
  // raw rows' norms) into B's weights, for the pass recorded in `cache`.
  void backward_b(const FbNetworks<Scalar>& online, const nn::MlpCache<Scalar>& cache,
                  const Mat<Scalar>& b_raw, const Mat<Scalar>& d_b,
                  const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b_norms,
                  FbGradients<Scalar>& grads);

  FbQueryCache<Scalar> target_cache_, online_cache_, chooser_cache_;
  // Multi-step positives: B of the later states, its gradient and its forward pass.
  nn::MlpCache<Scalar> later_cache_;
  Mat<Scalar> b_later_, d_b_later_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> b_later_norms_;
  Mat<Scalar> q_, q_chooser_, f_bar_[2], b_bar_, t_heads_[2], t_;
  Mat<Scalar> f_[2], b_, m_[2], g_[2], c_, h_, d_f_[2], d_b_, d_heads_[2], d_trunk_,
      d_trunk_part_[2], d_b_raw_;
  Mat<Scalar> covariance_;  // B^T B / N - I, the ortho_error diagnostic
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> b_norms_, v_bar_, q_target_;
  Mat<Scalar> sigma_inverse_, implied_;
  std::vector<int> next_actions_;
};

extern template class FbLoss<float>;
extern template class FbLoss<double>;

}  // namespace mofb::core

/*
 * Binding helpers: the few public functions whose arrays are not (pointer, length) pairs,
 * re-declared with an explicit length for every array, so that each target language needs
 * only two array conversions (an input array and an output array of a given length).
 *
 * A helper validates the lengths it adds and then calls the public function, which validates
 * everything else. A helper's own failure is recorded as the thread's last error with
 * mofb_error_set(), so that mofb_last_error() describes every failure alike. Uses only the
 * public C API.
 */
#ifndef MOFB_BINDINGS_HELPERS_H
#define MOFB_BINDINGS_HELPERS_H

#include <mofb.h>

#ifndef SWIG
#include <string>

namespace mofb_bind {

inline mofb_status fail(mofb_status status, const std::string& message) {
  return mofb_error_set(status, message.c_str());
}

// Rows of a row-major array of `len` values with `dim` columns; false (and a message) when
// `len` is not a whole number of rows.
inline bool rows_of(size_t* rows, size_t len, size_t dim, const char* name) {
  if (dim == 0) {
    fail(MOFB_ERANGE, "dim is 0");
    return false;
  }
  if (len % dim != 0) {
    fail(MOFB_ERANGE, std::string(name) + " holds " + std::to_string(len) +
                          " values, not a whole number of rows of " + std::to_string(dim));
    return false;
  }
  *rows = len / dim;
  return true;
}

inline bool same_length(size_t a_len, const char* a, size_t b_len, const char* b) {
  if (a_len == b_len) return true;
  fail(MOFB_ERANGE, std::string(b) + " holds " + std::to_string(b_len) + " values, " + a +
                        " holds " + std::to_string(a_len));
  return false;
}

// Calls a distance indicator of (front, reference) with row counts derived from lengths.
template <typename Indicator>
mofb_status front_against_reference(Indicator indicator, double* out, const double* front,
                                    size_t front_len, const double* reference, size_t reference_len,
                                    size_t dim);

}  // namespace mofb_bind
#endif /* SWIG */

/* --- Pareto toolkit: point sets as (values, values_len, dim) ------------------------------- */

#ifndef SWIG
template <typename Indicator>
mofb_status mofb_bind::front_against_reference(Indicator indicator, double* out,
                                               const double* front, size_t front_len,
                                               const double* reference, size_t reference_len,
                                               size_t dim) {
  mofb_clear_error();
  size_t nf = 0, nr = 0;
  if (!rows_of(&nf, front_len, dim, "front") || !rows_of(&nr, reference_len, dim, "reference")) {
    return MOFB_ERANGE;
  }
  return indicator(out, front, nf, reference, nr, dim);
}
#endif /* SWIG */

inline mofb_status mofb_bind_pareto_filter(double* out, size_t out_len, size_t* num_out,
                                           const double* points, size_t points_len, size_t dim) {
  mofb_clear_error();
  size_t n = 0;
  if (!mofb_bind::rows_of(&n, points_len, dim, "points")) return MOFB_ERANGE;
  return mofb_pareto_filter(out, out_len, num_out, points, n, dim);
}

inline mofb_status mofb_bind_pareto_hypervolume(double* out, const double* points,
                                                size_t points_len, size_t dim, const double* ref,
                                                size_t ref_len) {
  mofb_clear_error();
  size_t n = 0;
  if (!mofb_bind::rows_of(&n, points_len, dim, "points")) return MOFB_ERANGE;
  return mofb_pareto_hypervolume(out, points, n, dim, ref, ref_len);
}

inline mofb_status mofb_bind_pareto_igd(double* out, const double* front, size_t front_len,
                                        const double* reference, size_t reference_len, size_t dim) {
  return mofb_bind::front_against_reference(mofb_pareto_igd, out, front, front_len, reference,
                                            reference_len, dim);
}

inline mofb_status mofb_bind_pareto_igd_plus(double* out, const double* front, size_t front_len,
                                             const double* reference, size_t reference_len,
                                             size_t dim) {
  return mofb_bind::front_against_reference(mofb_pareto_igd_plus, out, front, front_len, reference,
                                            reference_len, dim);
}

inline mofb_status mofb_bind_pareto_eum(double* out, const double* front, size_t front_len,
                                        const double* weights, size_t weights_len, size_t dim) {
  mofb_clear_error();
  size_t nf = 0, nw = 0;
  if (!mofb_bind::rows_of(&nf, front_len, dim, "front") ||
      !mofb_bind::rows_of(&nw, weights_len, dim, "weights")) {
    return MOFB_ERANGE;
  }
  return mofb_pareto_eum(out, front, nf, weights, nw, dim);
}

inline mofb_status mofb_bind_pareto_mul(double* out, const double* front, size_t front_len,
                                        const double* reference, size_t reference_len,
                                        const double* weights, size_t weights_len, size_t dim) {
  mofb_clear_error();
  size_t nf = 0, nr = 0, nw = 0;
  if (!mofb_bind::rows_of(&nf, front_len, dim, "front") ||
      !mofb_bind::rows_of(&nr, reference_len, dim, "reference") ||
      !mofb_bind::rows_of(&nw, weights_len, dim, "weights")) {
    return MOFB_ERANGE;
  }
  return mofb_pareto_mul(out, front, nf, reference, nr, weights, nw, dim);
}

/* mofb_front_metrics_json into a string the binding copies out: `out` points into a
 * thread-local buffer, valid until the thread's next call. */
inline mofb_status mofb_bind_front_metrics_json(const char** out,
                                                const mofb_front_metrics* metrics) {
  mofb_clear_error();
  static thread_local std::string text;
  size_t length = 0;
  mofb_status status = mofb_front_metrics_json(NULL, 0, &length, metrics);
  if (status != MOFB_OK) return status;
  text.assign(length + 1, '\0');
  status = mofb_front_metrics_json(&text[0], text.size(), &length, metrics);
  if (status != MOFB_OK) return status;
  text.resize(length);
  *out = text.c_str();
  return MOFB_OK;
}

inline mofb_status mofb_bind_pareto_sparsity(double* out, const double* points, size_t points_len,
                                             size_t dim) {
  mofb_clear_error();
  size_t n = 0;
  if (!mofb_bind::rows_of(&n, points_len, dim, "points")) return MOFB_ERANGE;
  return mofb_pareto_sparsity(out, points, n, dim);
}

inline mofb_status mofb_bind_pareto_cardinality(size_t* out, const double* points,
                                                size_t points_len, size_t dim) {
  mofb_clear_error();
  size_t n = 0;
  if (!mofb_bind::rows_of(&n, points_len, dim, "points")) return MOFB_ERANGE;
  return mofb_pareto_cardinality(out, points, n, dim);
}

inline mofb_status mofb_bind_pareto_recovered(size_t* out, const double* front, size_t front_len,
                                              const double* reference, size_t reference_len,
                                              size_t dim, double tolerance) {
  mofb_clear_error();
  size_t nf = 0, nr = 0;
  if (!mofb_bind::rows_of(&nf, front_len, dim, "front") ||
      !mofb_bind::rows_of(&nr, reference_len, dim, "reference")) {
    return MOFB_ERANGE;
  }
  return mofb_pareto_recovered(out, front, nf, reference, nr, dim, tolerance);
}

/* --- Environments and agents ---------------------------------------------------------------- */

inline mofb_status mofb_bind_env_obs_bounds(double* low_out, size_t low_len, double* high_out,
                                            size_t high_len, const mofb_env* env) {
  mofb_clear_error();
  if (!mofb_bind::same_length(low_len, "low_out", high_len, "high_out")) return MOFB_ERANGE;
  return mofb_env_obs_bounds(low_out, high_out, low_len, env);
}

inline mofb_status mofb_bind_env_reward_bounds(double* low_out, size_t low_len, double* high_out,
                                               size_t high_len, const mofb_env* env) {
  mofb_clear_error();
  if (!mofb_bind::same_length(low_len, "low_out", high_len, "high_out")) return MOFB_ERANGE;
  return mofb_env_reward_bounds(low_out, high_out, low_len, env);
}

inline mofb_status mofb_bind_env_action_bounds(double* low_out, size_t low_len, double* high_out,
                                               size_t high_len, const mofb_env* env) {
  mofb_clear_error();
  if (!mofb_bind::same_length(low_len, "low_out", high_len, "high_out")) return MOFB_ERANGE;
  return mofb_env_action_bounds(low_out, high_out, low_len, env);
}

inline mofb_status mofb_bind_agent_create_for_spaces(mofb_agent** out, uint32_t obs_dim,
                                                     uint32_t num_actions, const double* obs_low,
                                                     size_t low_len, const double* obs_high,
                                                     size_t high_len,
                                                     const mofb_agent_options* opts) {
  mofb_clear_error();
  if (!mofb_bind::same_length(low_len, "obs_low", high_len, "obs_high")) return MOFB_ERANGE;
  return mofb_agent_create_for_spaces(out, obs_dim, num_actions, obs_low, obs_high, low_len, opts);
}

inline mofb_status mofb_bind_agent_add_transitions(mofb_agent* agent, const double* obs,
                                                   size_t obs_len, const int32_t* actions,
                                                   size_t actions_len, const double* next_obs,
                                                   size_t next_obs_len, const int32_t* terminals,
                                                   size_t terminals_len) {
  mofb_clear_error();
  if (!mofb_bind::same_length(actions_len, "actions", terminals_len, "terminals")) {
    return MOFB_ERANGE;
  }
  return mofb_agent_add_transitions(agent, obs, obs_len, actions, next_obs, next_obs_len, terminals,
                                    actions_len);
}

/* mofb_job_start without callbacks: a binding runs its own callbacks only on threads its
 * language runtime knows, so background runs report progress by mofb_job_get_progress. */
inline mofb_status mofb_bind_job_start(mofb_job* job) {
  mofb_clear_error();
  return mofb_job_start(job, NULL, NULL);
}

#endif /* MOFB_BINDINGS_HELPERS_H */

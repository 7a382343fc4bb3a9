/*
 * libmofb — user-defined environments (the "systems" API).
 *
 * A user-defined environment is a table of C callbacks plus a user_data pointer. The table is
 * copied on creation, so it may live on the caller's stack. Every callback takes user_data
 * first and returns 0 on success; any other value aborts the libmofb call that invoked it with
 * MOFB_ECALLBACK and a message naming the callback and the returned code, followed by the
 * callback's own message if it recorded one with mofb_error_set() (below). libmofb never
 * interprets the code further, so a language binding can round-trip its own error.
 *
 * libmofb keeps the episode bookkeeping for the callbacks: it refuses to step before reset or
 * after the episode ended, validates actions against num_actions (or, for continuous actions,
 * against action_dim and the declared action bounds), enforces spec->max_steps
 * (truncation), and rejects observations or rewards that are NaN or infinite
 * (MOFB_ECALLBACK) so that they never reach training.
 *
 * Threads: the callbacks of one environment (one user_data) never run two at once. They run
 * on the thread that calls into libmofb with that environment, or on an extraction job's
 * threads: a job's background thread after mofb_job_start, and its rollout threads, each of
 * which steps its own clone (so callbacks of different clones may run concurrently, and any
 * state the clones share must be synchronised by the callbacks; see extract.h).
 */
#ifndef MOFB_SYS_ENV_IMPL_H
#define MOFB_SYS_ENV_IMPL_H

#include "../common.h"
#include "../env.h"
#include "../errors.h"

MOFB_BEGIN_DECL

typedef struct mofb_env_callbacks {
  uint32_t struct_size; /* sizeof(mofb_env_callbacks) as compiled by the caller */

  /* Required. Starts an episode and writes obs_len (= obs_dim) values into obs_out. */
  int MOFB_CALLBACK(reset)(void *user_data, uint64_t seed, double *obs_out, size_t obs_len);

  /* Required for discrete actions (NULL for continuous ones: step_continuous below). Applies
   * action and writes the next observation, the reward vector and the
   * terminated / truncated flags (0 or non-zero). The reward vector and both flags are pre-set
   * to 0, so a step may write only the objectives it pays. */
  int MOFB_CALLBACK(step)(void *user_data, int32_t action, double *obs_out, size_t obs_len,
                          double *reward_out, size_t reward_len, int32_t *terminated_out,
                          int32_t *truncated_out);

  /* Optional (may be NULL). Creates independent user data for a copy of the environment in
   * its initial state, stored in *clone_out. Needed by mofb_env_clone(). A clone callback that
   * fails must release whatever it allocated: libmofb does not destroy *clone_out then. */
  int MOFB_CALLBACK(clone)(void *user_data, void **clone_out);

  /* Optional (may be NULL). Releases user_data; called exactly once per user_data: when the
   * environment is destroyed, or immediately if mofb_env_create_custom() fails. */
  void MOFB_CALLBACK(destroy)(void *user_data);

  /* --- since 1.1 --- */
  /* Optional (may be NULL; must be NULL for continuous actions). Steps `count` copies of the
   * environment at once: copy i is the one whose user data is user_data[i] (this environment's, or
   * a clone's), and it takes actions[i]; obs_out receives count rows of obs_dim values (obs_len =
   * count * obs_dim), reward_out count rows of reward_dim values (pre-set to 0), terminated_out and
   * truncated_out count flags (pre-set to 0). libmofb calls it instead of `step` when it
   * steps several copies together (an extraction job's chunks, a training agent's
   * collection_envs lanes, mofb_env_step_batch), with the checks of a step applied to every
   * row; a non-zero return fails all of them. */
  int MOFB_CALLBACK(step_batch)(void *const *user_data, size_t count, const int32_t *actions,
                                double *obs_out, size_t obs_len, double *reward_out,
                                size_t reward_len, int32_t *terminated_out, int32_t *truncated_out);

  /* Optional (may be NULL). Resets `count` copies at once: copy i (user data user_data[i])
   * with seeds[i]; obs_out receives count rows of obs_dim values. Used as step_batch is. */
  int MOFB_CALLBACK(reset_batch)(void *const *user_data, size_t count, const uint64_t *seeds,
                                 double *obs_out, size_t obs_len);

  /* --- since 1.2 --- */
  /* Required for a continuous environment (spec->action_dim >= 1, whose `step` must then be
   * NULL), NULL otherwise. As `step`, with the action given as action_len (= action_dim)
   * values, each already checked to be finite and within the declared bounds. */
  int MOFB_CALLBACK(step_continuous)(void *user_data, const double *action, size_t action_len,
                                     double *obs_out, size_t obs_len, double *reward_out,
                                     size_t reward_len, int32_t *terminated_out,
                                     int32_t *truncated_out);

  /* Optional (may be NULL) for a continuous environment: step_batch with continuous actions,
   * row i of `actions` (actions_len = count * action_dim values) for copy i. */
  int MOFB_CALLBACK(step_batch_continuous)(void *const *user_data, size_t count,
                                           const double *actions, size_t actions_len,
                                           double *obs_out, size_t obs_len, double *reward_out,
                                           size_t reward_len, int32_t *terminated_out,
                                           int32_t *truncated_out);

  /* Required when spec->feature_dim >= 1, NULL otherwise. Writes the outcome features of the
   * step just taken by `step`, `step_continuous` or a batch callback for this copy (features_len
   * = feature_dim finite values). libmofb calls it after a step, before that copy's next step
   * or reset, whenever it reads the step's features (a continuous agent's collection does at
   * every step). */
  int MOFB_CALLBACK(outcome_features)(void *user_data, double *features_out, size_t features_len);
} mofb_env_callbacks;

#define MOFB_ENV_CALLBACKS_INIT \
  { (uint32_t)sizeof(mofb_env_callbacks), NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL }

/* Fills `callbacks` with NULL members. */
MOFB_API mofb_status mofb_env_callbacks_init(mofb_env_callbacks *callbacks, size_t struct_size);

/*
 * Creates an environment backed by `callbacks` and `user_data`. spec gives the dimensions
 * (obs_dim and num_actions from 1 to 2^20, reward_dim from 1 to 1024; else MOFB_EINVAL or
 * MOFB_ERANGE; or, for continuous actions, num_actions 0 and action_dim from 1 to 4096 with
 * both action bound arrays, and the step_continuous callback instead of step), the step limit (0 =
 * none) and optional names and bounds, which are copied. The environment takes ownership of
 * user_data: callbacks->destroy (if set) is called once, at mofb_env_destroy() (or, if an
 * extraction job still uses the environment in place because it has no clone callback, when that
 * job is destroyed) or right away when this call fails. The one exception: when callbacks is NULL
 * or its struct_size is unsupported, destroy cannot be read and is not called (MOFB_EINVAL /
 * MOFB_EVERSION); the caller still owns user_data then.
 */
MOFB_API mofb_status mofb_env_create_custom(mofb_env **out, const mofb_env_spec *spec,
                                            const mofb_env_callbacks *callbacks, void *user_data);

/*
 * Records `status` and a copy of `message` as the calling thread's last error, as a failing
 * libmofb call does (mofb_last_status(), mofb_last_error()), and returns `status`. For the
 * authors of callbacks and of language bindings, whose failures should read like libmofb's:
 *  - a callback that fails (an environment's reset, step or clone, a mofb_reward_fn) calls it
 *    just before returning its non-zero code; the libmofb call that invoked the callback then
 *    fails with MOFB_ECALLBACK and a message ending in the callback's ("callback 'step' of
 *    environment 'grid' failed with code 2: sensor offline");
 *  - a binding's own argument check reports through mofb_last_error() like libmofb's checks.
 * `status` MOFB_OK or outside mofb_status is recorded as MOFB_EINVAL; a NULL `message` records
 * mofb_status_str(status). Each thread has its own last error. Since 1.1.
 */
MOFB_API mofb_status mofb_error_set(mofb_status status, const char *message);

MOFB_END_DECL

#endif /* MOFB_SYS_ENV_IMPL_H */

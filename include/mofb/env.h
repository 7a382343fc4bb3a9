/*
 * libmofb — multi-objective environments.
 *
 * A mofb_env is one episodic environment with a continuous observation vector, a discrete
 * action set and a vector reward. libmofb ships the Deep Sea Treasure, Fruit Tree Navigation,
 * Four-Room, Resource Gathering and Mountain Car benchmarks (MO-Gymnasium 1.3.2 semantics) and
 * procedural multi-objective mazes with exact Pareto fronts (docs/environments.md); users add their
 * own through the callback table in <mofb/sys/env_impl.h>, and such an environment works everywhere
 * a built-in one does.
 *
 * Episodes: mofb_env_reset() starts one; mofb_env_step() advances it. An episode ends when a
 * step reports terminated (a true terminal state) or truncated (the step limit was reached);
 * stepping again before the next reset fails with MOFB_ESTATE.
 *
 * Ownership: a mofb_env returned through `out` belongs to the caller, who releases it with
 * mofb_env_destroy(). Strings returned as `const char *` are owned by the environment (or are
 * static) and stay valid until the environment is destroyed.
 *
 * Thread-safety: an environment is not internally synchronised. Use each one from one thread at
 * a time; different environments may be used concurrently from different threads. The
 * functions that take no environment (listing ids, options init) are always thread-safe.
 */
#ifndef MOFB_ENV_H
#define MOFB_ENV_H

#include "common.h"
#include "errors.h"

MOFB_BEGIN_DECL

/* An environment instance (opaque). */
typedef struct mofb_env mofb_env;

/* How built-in environments encode observations. */
typedef enum mofb_obs_mode {
  /* Raw grid coordinates, e.g. DST [row, col] and Fruit Tree [row, position]. */
  MOFB_OBS_RAW = 0,
  /* Coordinates scaled to about [0, 1]: DST [row, col] * 0.1 (MO-Gymnasium's float_state, so
   * the mirrored map's column reaches 1.9); Fruit Tree [row / depth, position / (2^depth - 1)];
   * four-room and mazes [row / (rows - 1), col / (cols - 1)] and resource-gathering [row / 4,
   * col / 4] (their flags stay 0/1); mo-mountaincar its box mapped onto [0, 1]^2;
   * minecart-deterministic [x, y, speed, (sin + 1) / 2, (cos + 1) / 2, content / 1.5]. */
  MOFB_OBS_SCALED = 1
} mofb_obs_mode;

/* Options for creating a built-in environment. Initialise with MOFB_ENV_OPTIONS_INIT or
 * mofb_env_options_init(); fields are only ever appended. */
typedef struct mofb_env_options {
  uint32_t struct_size; /* sizeof(mofb_env_options) as compiled by the caller           */
  int32_t obs_mode;     /* a mofb_obs_mode; default MOFB_OBS_RAW                          */
  uint32_t max_steps;   /* episode step limit; 0 = the registered one (DST 100, FTN none,
                         * four-room 200, resource-gathering 100, mo-mountaincar 200,
                         * minecart-deterministic 1000, mazes their h)                   */
} mofb_env_options;

#define MOFB_ENV_OPTIONS_INIT \
  { (uint32_t)sizeof(mofb_env_options), MOFB_OBS_RAW, 0u }

/* Fills `opts` with the defaults. struct_size must be the caller's sizeof(mofb_env_options);
 * older (smaller) published sizes are accepted. */
MOFB_API mofb_status mofb_env_options_init(mofb_env_options *opts, size_t struct_size);

/* The shape of an environment. Returned by mofb_env_get_spec() and used to declare a
 * user-defined environment (see <mofb/sys/env_impl.h>). Fields are only ever appended. */
typedef struct mofb_env_spec {
  uint32_t struct_size; /* sizeof(mofb_env_spec) as compiled by the caller                  */
  uint32_t obs_dim;     /* length of an observation vector (>= 1)                           */
  uint32_t num_actions; /* discrete actions 0 .. num_actions - 1; 0 for continuous actions  */
  uint32_t reward_dim;  /* number of objectives (>= 1)                                      */
  uint32_t max_steps;   /* step limit after which an episode is truncated; 0 = no limit     */
  const char *name;     /* environment id; may be NULL for a user-defined one ("custom")    */
  /* reward_dim objective names; may be NULL for a user-defined one ("objective_0", ...).
   * Copied by mofb_env_create_custom(); borrowed from the environment in mofb_env_get_spec(). */
  const char *const *objective_names;
  /* --- since 1.1 --- */
  /* The box of what the environment emits: obs_dim values each in obs_low and obs_high,
   * reward_dim values each in reward_low and reward_high (low <= high, no NaN; +-infinity for
   * an unbounded coordinate). A user-defined environment may declare either pair or neither
   * (NULL: unbounded): declared observation bounds let scaled and one-hot agents use it (one-hot
   * needs finite integer bounds), and every observation and reward it then returns is checked
   * against them (MOFB_ECALLBACK naming the coordinate). Copied by mofb_env_create_custom();
   * borrowed from the environment in mofb_env_get_spec() (never NULL there). */
  const double *obs_low;
  const double *obs_high;
  const double *reward_low;
  const double *reward_high;
  /* --- since 1.2 --- */
  /* Continuous actions: an action is a vector of action_dim values, value j in
   * [action_low[j], action_high[j]] (finite, low <= high). action_dim is 0 for discrete actions;
   * a continuous environment has num_actions 0 and declares both bound arrays. Stepped with
   * mofb_env_step_continuous(); mofb_env_step() refuses it, as the reverse refuses a discrete
   * one (MOFB_EINVAL). Copied by mofb_env_create_custom(); borrowed from the environment in
   * mofb_env_get_spec() (NULL there for a discrete one). */
  uint32_t action_dim;
  const double *action_low;
  const double *action_high;
  /* Outcome features: feature_dim values the environment reports after each step
   * (mofb_env_outcome_features), quantities its objectives depend on that the observation
   * leaves out, such as MO-MuJoCo's forward velocity. A continuous agent's B reads them with the
   * next observation and the action (agent.h). 0 = none; at most 4096. feature_names (may be
   * NULL: "feature_0", ...) has feature_dim entries. A user-defined environment that declares
   * features provides the `outcome_features` callback. Copied by mofb_env_create_custom();
   * borrowed in mofb_env_get_spec(). */
  uint32_t feature_dim;
  const char *const *feature_names;
} mofb_env_spec;

#define MOFB_ENV_SPEC_INIT                                                                         \
  {                                                                                                \
    (uint32_t)sizeof(mofb_env_spec), 0u, 0u, 0u, 0u, NULL, NULL, NULL, NULL, NULL, NULL, 0u, NULL, \
        NULL, 0u, NULL                                                                             \
  }

/* Fills `spec` with zero dimensions and NULL names and bounds. */
MOFB_API mofb_status mofb_env_spec_init(mofb_env_spec *spec, size_t struct_size);

/* --- Built-in environments --------------------------------------------------------------- */

/* Number of built-in environment ids with discrete actions ("dst-convex", "dst-concave",
 * "dst-mirrored", "ftn-5", "ftn-6", "ftn-7", "four-room", "resource-gathering",
 * "mo-mountaincar", "minecart-deterministic"; later versions may append more). Every one has
 * num_actions >= 1, as 1.0 and 1.1 callers expect; mofb_env_builtin_count_all() also counts
 * those with continuous actions. Thread-safe. */
MOFB_API size_t mofb_env_builtin_count(void);

/* The index-th built-in id with discrete actions, in the order above. *out is static storage.
 * Fails with MOFB_ERANGE when index >= mofb_env_builtin_count(). Thread-safe. */
MOFB_API mofb_status mofb_env_builtin_id(const char **out, size_t index);

/* Since 1.2: every built-in id, those with discrete actions first (the same ids in the same
 * order as mofb_env_builtin_id), then those with continuous actions ("mo-mountaincarcontinuous";
 * later versions may append more of either kind, each to its part). As the pair above:
 * static storage, MOFB_ERANGE for an index >= mofb_env_builtin_count_all(), thread-safe. */
MOFB_API size_t mofb_env_builtin_count_all(void);
MOFB_API mofb_status mofb_env_builtin_id_all(const char **out, size_t index);

/* The procedural mazes are a family of ids, listed by neither (see mofb_env_create). */

/* --- Registered environments (since 1.2) ------------------------------------------------- */

/* Creates the environment a registered id stands for, with `opts` (NULL for the defaults),
 * into *out. Returns MOFB_OK, or a status describing the failure (mofb_error_set() records a
 * message for it). */
typedef mofb_status MOFB_CALLBACK(mofb_env_factory_fn)(mofb_env **out, const mofb_env_options *opts,
                                                       void *factory_data);

/* Registers `id` (1 to 255 printable characters, copied) so that mofb_env_create(id) calls
 * `factory` with `factory_data`, which must stay valid for the life of the process. An id that
 * is already built in, a maze id or already registered fails with MOFB_EINVAL. This is how
 * plugins provide environments (mofb/sys/plugin.h). Thread-safe. */
MOFB_API mofb_status mofb_env_register(const char *id, mofb_env_factory_fn factory,
                                       void *factory_data);

/* The registered ids, in the order of registration, after loading the plugins found (as
 * mofb_env_create does for an id it does not know). *out is valid for the life of the
 * process; MOFB_ERANGE for an index >= mofb_env_registered_count(). Thread-safe. */
MOFB_API size_t mofb_env_registered_count(void);
MOFB_API mofb_status mofb_env_registered_id(const char **out, size_t index);

/* Creates a built-in environment by id. The MO-Gymnasium ids are accepted as aliases:
 * "deep-sea-treasure-v0" (dst-convex), "deep-sea-treasure-concave-v0",
 * "deep-sea-treasure-mirrored-v0", "fruit-tree-v0" (ftn-6), "four-room-v0",
 * "resource-gathering-v0", "mo-mountaincar-v0", "minecart-deterministic-v0" and
 * "mo-mountaincarcontinuous-v0".
 *
 * Procedural mazes are created from ids of the form
 * "maze-<rows>x<cols>-k<objectives>[-n<treasures>][-w<wall %>][-h<horizon>]-s<seed>", e.g.
 * "maze-16x16-k3-s7": rows and cols in [3, 128], 2 to 6 objectives (k - 1 treasure objectives
 * and time), 1 to 32 treasures (default min(10, the farthest walking distance)), walls 0 to 70 %
 * (default 20), a step limit in [1, 100000] (default 2 * (rows + cols)), any 64-bit seed. The
 * same id always gives the same maze. A malformed maze id fails with MOFB_EINVAL, a parameter
 * out of range with MOFB_ERANGE, and a seed whose layouts cannot hold the treasures with
 * MOFB_EINVAL; each message names the parameter.
 *
 * Any other id is looked up among the registered ones (mofb_env_register); the first time an
 * id is neither built in nor registered, the plugins are loaded (mofb/sys/plugin.h) and the id
 * is looked up again.
 *
 * `opts` may be NULL for the defaults. Unknown ids fail with MOFB_ENOTFOUND, whose message also
 * names every plugin that could not be loaded and why (e.g. the MuJoCo plugin without
 * libmujoco). On failure *out is set to NULL. */
MOFB_API mofb_status mofb_env_create(mofb_env **out, const char *id, const mofb_env_options *opts);

/* Creates an independent copy of `env` in its initial (not yet reset) state. A user-defined
 * environment can be cloned only when it provides the `clone` callback (else MOFB_ENOTSUP). */
MOFB_API mofb_status mofb_env_clone(mofb_env **out, const mofb_env *env);

/* Destroys an environment. NULL is a no-op. */
MOFB_API void mofb_env_destroy(mofb_env *env);

/* --- Description ------------------------------------------------------------------------- */

/* Writes the environment's dimensions, names and bounds into *out. The `name`,
 * `objective_names` and bounds pointers are borrowed from `env`. out->struct_size must be set by
 * the caller (use MOFB_ENV_SPEC_INIT); only the fields that fit in it are written. */
MOFB_API mofb_status mofb_env_get_spec(mofb_env_spec *out, const mofb_env *env);

/* Writes the name of objective `index` (0-based, < reward_dim) into *out (borrowed). */
MOFB_API mofb_status mofb_env_objective_name(const char **out, const mofb_env *env, size_t index);

/* Writes the observation box bounds: obs_dim values into each of low_out and high_out
 * (len must equal obs_dim). Unbounded coordinates are -/+ infinity (a user-defined
 * environment's are, unless its spec declares bounds). */
MOFB_API mofb_status mofb_env_obs_bounds(double *low_out, double *high_out, size_t len,
                                         const mofb_env *env);

/* Writes the per-step reward bounds: reward_dim values into each of low_out and high_out. */
MOFB_API mofb_status mofb_env_reward_bounds(double *low_out, double *high_out, size_t len,
                                            const mofb_env *env);

/* Writes the box of a continuous environment's actions: action_dim values into each of low_out
 * and high_out (len must equal action_dim). A discrete environment has none: MOFB_EINVAL.
 * Since 1.2. */
MOFB_API mofb_status mofb_env_action_bounds(double *low_out, double *high_out, size_t len,
                                            const mofb_env *env);

/* --- Episodes ---------------------------------------------------------------------------- */

/* Starts an episode and writes the first observation (obs_len must equal obs_dim). The seed
 * is passed to a user-defined environment's reset; the built-ins are deterministic. */
MOFB_API mofb_status mofb_env_reset(double *obs_out, size_t obs_len, mofb_env *env, uint64_t seed);

/* Applies `action` (0 .. num_actions - 1) of a discrete environment (a continuous one refuses
 * it with MOFB_EINVAL: see mofb_env_step_continuous) and writes the next observation (obs_len ==
 * obs_dim), the vector reward (reward_len == reward_dim), and whether the episode terminated
 * or was truncated (0 or 1; either pointer may be NULL). As in Gymnasium's TimeLimit, the step
 * that reaches max_steps reports truncated = 1 even when it also terminates.
 * Fails with MOFB_ESTATE before the first reset and after the episode ended. */
MOFB_API mofb_status mofb_env_step(double *obs_out, size_t obs_len, double *reward_out,
                                   size_t reward_len, int32_t *terminated_out,
                                   int32_t *truncated_out, mofb_env *env, int32_t action);

/* mofb_env_step() for a continuous environment: `action` holds action_len (= action_dim)
 * values, each finite (else MOFB_EINVAL) and within the declared bounds (else MOFB_ERANGE),
 * the message naming the coordinate; nothing changes then. A discrete environment refuses it
 * (MOFB_EINVAL). Since 1.2. */
MOFB_API mofb_status mofb_env_step_continuous(double *obs_out, size_t obs_len, double *reward_out,
                                              size_t reward_len, int32_t *terminated_out,
                                              int32_t *truncated_out, mofb_env *env,
                                              const double *action, size_t action_len);

/* The outcome features (mofb_env_spec.feature_dim values; features_len must equal it) of the
 * step just taken, by either kind of step. MOFB_ESTATE before the first step of an episode,
 * MOFB_EINVAL for an environment that declares no features. Since 1.2. */
MOFB_API mofb_status mofb_env_outcome_features(double *features_out, size_t features_len,
                                               const mofb_env *env);

/* Resets num_envs environments with the same dimensions (else MOFB_EINVAL); environment i
 * gets seed `seed + i` and writes its observation at obs_out[i * obs_dim]. obs_len must equal
 * num_envs * obs_dim. Arguments are validated before any environment is reset; if a reset
 * then fails, the earlier environments have already been reset. */
MOFB_API mofb_status mofb_env_reset_batch(double *obs_out, size_t obs_len, mofb_env *const *envs,
                                          size_t num_envs, uint64_t seed);

/* Steps num_envs environments with the same dimensions (else MOFB_EINVAL), each listed once
 * and each with a running episode, environment i with actions[i]. Outputs are
 * laid out row by row: obs_out holds num_envs * obs_dim values, reward_out num_envs *
 * reward_dim, and terminated_out / truncated_out (each may be NULL) flags_len == num_envs
 * flags. All arguments are validated before any environment is stepped; if an environment
 * then fails, the earlier ones have already advanced. Copies of a user-defined environment
 * with a step_batch callback (<mofb/sys/env_impl.h>) are stepped by one call to it, whose
 * failure ends all of their episodes. */
MOFB_API mofb_status mofb_env_step_batch(double *obs_out, size_t obs_len, double *reward_out,
                                         size_t reward_len, int32_t *terminated_out,
                                         int32_t *truncated_out, size_t flags_len,
                                         mofb_env *const *envs, size_t num_envs,
                                         const int32_t *actions, size_t actions_len);

/* mofb_env_step_batch() for continuous environments: row i of `actions` (actions_len =
 * num_envs * action_dim values) is environment i's action, every value checked as
 * mofb_env_step_continuous() checks it before any environment is stepped; a batch of discrete
 * environments is refused (MOFB_EINVAL), as mofb_env_step_batch() refuses continuous ones.
 * Copies of a user-defined environment with a step_batch_continuous callback are stepped by
 * one call to it, whose failure ends all of their episodes. Since 1.2. */
MOFB_API mofb_status mofb_env_step_batch_continuous(double *obs_out, size_t obs_len,
                                                    double *reward_out, size_t reward_len,
                                                    int32_t *terminated_out, int32_t *truncated_out,
                                                    size_t flags_len, mofb_env *const *envs,
                                                    size_t num_envs, const double *actions,
                                                    size_t actions_len);

/* Number of steps taken in the current episode (0 right after reset). */
MOFB_API mofb_status mofb_env_episode_steps(uint64_t *out, const mofb_env *env);

/* --- Reference Pareto fronts ------------------------------------------------------------- */

/* Flags for mofb_env_reference_front(). */
#define MOFB_FRONT_NONDOMINATED 0x1u /* keep only the non-dominated points (duplicates removed) */

/*
 * The environment's known Pareto front of expected returns, as MO-Gymnasium's
 * pareto_front(gamma) gives it: gamma = 1 is undiscounted; any gamma in (0, 1] discounts each
 * point as the return of its shortest path would be discounted.
 *
 * objectives / num_objectives select and order a subset of reward indices (each < reward_dim,
 * no repeats); NULL and 0 mean all objectives in order. With MOFB_FRONT_NONDOMINATED in
 * `flags` the projected points are filtered to their non-dominated set (the first occurrence
 * of each point is kept, in order); otherwise every reference point is returned in the stored
 * order.
 *
 * Output: *num_points_out receives the number of points; points_out receives them row by row
 * (num_points * dim values, dim = num_objectives or reward_dim). Pass points_out = NULL and
 * points_len = 0 to query the count only; a too-small points_len fails with MOFB_ERANGE and
 * still sets *num_points_out. A user-defined environment has no reference front
 * (MOFB_ENOTSUP).
 */
MOFB_API mofb_status mofb_env_reference_front(double *points_out, size_t points_len,
                                              size_t *num_points_out, const mofb_env *env,
                                              double gamma, const uint32_t *objectives,
                                              size_t num_objectives, uint32_t flags);

MOFB_END_DECL

#endif /* MOFB_ENV_H */

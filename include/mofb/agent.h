/*
 * libmofb — Forward-Backward agents: reward-free pretraining and frozen-policy queries.
 *
 * An agent learns, without rewards, a forward map F(s, z) and a backward map B(s) whose
 * policies pi_z(s) = argmax_a F(s, a, z)^T z cover the trade-offs later extraction needs. It
 * trains online from an environment (mofb_agent_train) or offline from a reward-free dataset
 * (mofb_agent_add_transitions + mofb_agent_train_offline), and is saved to and loaded from a
 * checkpoint file (docs/checkpoint-format.md).
 *
 * Latents z are arrays of z_dim doubles; the policy family is defined for z on the sphere of
 * radius sqrt(z_dim) (mofb_agent_embed and the latent functions return such vectors).
 *
 * Two kinds of agent (since 1.2; mofb_agent_get_kind): an agent for an environment with discrete
 * actions chooses pi_z(s) = argmax_a F(s, a, z)^T z; one for continuous actions
 * (mofb_env_spec.action_dim >= 1) has an actor pi(s, z) trained to maximise F(s, a, z)^T z, and
 * a B that reads the transition outcome x' = (next observation, action, the environment's
 * outcome features) instead of the next observation alone (docs/fb-training.md, "Continuous
 * actions"). mofb_agent_create makes the kind the environment needs. The functions that take
 * or return actions or observations of one kind refuse the other with MOFB_EINVAL naming the
 * function to call instead: mofb_agent_act, mofb_agent_q_values, mofb_agent_embed,
 * mofb_agent_add_transitions and mofb_agent_create_for_spaces are for discrete agents;
 * mofb_agent_act_continuous, mofb_agent_q_values_continuous and mofb_agent_embed_outcomes for
 * continuous ones. Everything else takes either.
 *
 * Ownership: an agent returned through `out` belongs to the caller (mofb_agent_destroy). An
 * agent never keeps a pointer to an environment passed to it. Extraction jobs share the agent
 * they were created for: it lives until its handle and all of them are destroyed, and while any
 * of them exists, mofb_agent_train, mofb_agent_train_offline, mofb_agent_add_transitions and
 * mofb_agent_set_param fail with MOFB_ESTATE (the jobs' cached results depend on it).
 *
 * Thread-safety: training and set_param need exclusive use of the agent. The query functions
 * (act, q_values, embed, *_latent, save, get_info) only read it: any number of threads may
 * query one agent concurrently while nobody trains it. Training runs on the calling thread
 * (its matrix products single-threaded, so that results never depend on a thread count).
 */
#ifndef MOFB_AGENT_H
#define MOFB_AGENT_H

#include "common.h"
#include "env.h"
#include "errors.h"

MOFB_BEGIN_DECL

/* A Forward-Backward agent (opaque). */
typedef struct mofb_agent mofb_agent;

/* The kind of an agent (since 1.2). */
typedef enum mofb_agent_kind {
  MOFB_AGENT_DISCRETE = 0,  /* argmax over F(s, ., z)^T z: environments with num_actions >= 1 */
  MOFB_AGENT_CONTINUOUS = 1 /* an actor pi(s, z): environments with action_dim >= 1           */
} mofb_agent_kind;

/* How observations become network inputs. */
typedef enum mofb_obs_encoding {
  MOFB_ENCODING_RAW = 0,    /* the observation as it is                                      */
  MOFB_ENCODING_SCALED = 1, /* (obs - low) / (high - low) with the training env's bounds      */
  MOFB_ENCODING_ONE_HOT = 2 /* integer grid cells within the bounds, one-hot (fixed layouts)  */
} mofb_obs_encoding;

/* What is fixed when an agent is created. Initialise with MOFB_AGENT_OPTIONS_INIT or
 * mofb_agent_options_init(); fields are only ever appended. */
typedef struct mofb_agent_options {
  uint32_t struct_size; /* sizeof(mofb_agent_options) as compiled by the caller        */
  int32_t encoding;     /* a mofb_obs_encoding; default MOFB_ENCODING_ONE_HOT           */
  uint32_t z_dim;       /* latent dimension d; default 100                              */
  uint32_t f_hidden;    /* width of F's layers; default 128                             */
  uint32_t b_hidden;    /* width of B's layers; default 128                             */
  uint64_t seed;        /* every random choice derives from it; default 0               */
  uint32_t num_threads; /* threads for training and queries; 0 = one per online CPU;   *
                         * default 1. Results are bit-identical for any value.         */
  /* --- since 1.2 --- (from offset 40: the 1.0 struct's tail padding, which 1.0 and 1.1 callers
   * pass as part of their struct_size, is never read) */
  uint64_t actor_hidden; /* width of the actor's layers (continuous agents), 1 to 16384; default
                          * 256. A continuous agent normalises its inputs with running
                          * statistics and ignores `encoding`. */
} mofb_agent_options;

#define MOFB_AGENT_OPTIONS_INIT \
  { (uint32_t)sizeof(mofb_agent_options), MOFB_ENCODING_ONE_HOT, 100u, 128u, 128u, 0u, 1u, 256u }

MOFB_API mofb_status mofb_agent_options_init(mofb_agent_options *opts, size_t struct_size);

/* Creates an untrained agent for environments with env's observation and action spaces (and
 * reward dimension, kept for reward inference): a discrete agent for discrete actions, a
 * continuous one for continuous actions (since 1.2; 1.0 and 1.1 failed with MOFB_ENOTSUP).
 * `opts` may be NULL for the defaults. The scaled and one-hot encodings need finite observation
 * bounds. */
MOFB_API mofb_status mofb_agent_create(mofb_agent **out, const mofb_env *env,
                                       const mofb_agent_options *opts);

/* Creates an untrained agent from explicit spaces, for offline training without an
 * environment: obs_dim, num_actions, and obs_low / obs_high (bounds_len == obs_dim; both may
 * be NULL with bounds_len 0 for the raw encoding). */
MOFB_API mofb_status mofb_agent_create_for_spaces(mofb_agent **out, uint32_t obs_dim,
                                                  uint32_t num_actions, const double *obs_low,
                                                  const double *obs_high, size_t bounds_len,
                                                  const mofb_agent_options *opts);

/* Destroys an agent. NULL is a no-op. */
MOFB_API void mofb_agent_destroy(mofb_agent *agent);

/* The agent's kind (a mofb_agent_kind) into *out. Since 1.2. */
MOFB_API mofb_status mofb_agent_get_kind(int32_t *out, const mofb_agent *agent);

/* Sets the threads the agent computes with (as mofb_agent_options.num_threads: 0 = one per
 * online CPU), e.g. for an agent loaded from a checkpoint. Results do not depend on it. Not
 * thread-safe: no other call may use the agent meanwhile. */
MOFB_API mofb_status mofb_agent_set_threads(mofb_agent *agent, uint32_t num_threads);

/* --- Hyperparameters ------------------------------------------------------------------ */

/* A named hyperparameter, its default and its inclusive bounds. */
typedef struct mofb_param_info {
  uint32_t struct_size; /* sizeof(mofb_param_info) as compiled by the caller */
  const char *name;     /* static storage                                    */
  double default_value;
  double min_value;
  double max_value;
  int32_t integer;         /* 1 if the value must be a whole number             */
  const char *description; /* static storage                                    */
} mofb_param_info;

#define MOFB_PARAM_INFO_INIT \
  { (uint32_t)sizeof(mofb_param_info), NULL, 0.0, 0.0, 0.0, 0, NULL }

/* Number of named hyperparameters of discrete agents. Thread-safe. */
MOFB_API size_t mofb_agent_param_count(void);

/* The index-th hyperparameter of discrete agents (index < mofb_agent_param_count()).
 * out->struct_size must be set (MOFB_PARAM_INFO_INIT). Thread-safe. */
MOFB_API mofb_status mofb_agent_param_info(mofb_param_info *out, size_t index);

/* The same two for either kind (a mofb_agent_kind; MOFB_EINVAL for another value): the count
 * into *out, and the index-th entry. Continuous agents have their own table (learning rates of
 * F, B and the actor, TD3's policy_noise and noise_clip, exploration_noise, ...). Thread-safe.
 * Since 1.2. */
MOFB_API mofb_status mofb_agent_kind_param_count(size_t *out, int32_t kind);
MOFB_API mofb_status mofb_agent_kind_param_info(mofb_param_info *out, int32_t kind, size_t index);

/* Reads a hyperparameter of the agent's kind by name (MOFB_ENOTFOUND for an unknown name). */
MOFB_API mofb_status mofb_agent_get_param(double *out, const mofb_agent *agent, const char *name);

/* Sets a hyperparameter by name; out-of-bounds values fail with MOFB_ERANGE, NaN or a
 * fraction for a whole-number parameter with MOFB_EINVAL. Takes effect at the next update. */
MOFB_API mofb_status mofb_agent_set_param(mofb_agent *agent, const char *name, double value);

/* --- Training --------------------------------------------------------------------------- */

/* Progress of a training call, passed to the progress callback. */
typedef struct mofb_train_progress {
  uint32_t struct_size;   /* sizeof(mofb_train_progress) of the library            */
  uint64_t env_steps;     /* environment steps over the agent's life               */
  uint64_t updates;       /* gradient updates over the agent's life                */
  uint64_t episodes;      /* finished collection episodes over the agent's life    */
  uint64_t done;          /* steps (online) or updates (offline) done in this call */
  uint64_t total;         /* steps or updates asked for in this call               */
  double elapsed_seconds; /* wall time of this call so far                         */
  double loss_fb_offdiag; /* mean loss terms over the updates since the last report */
  double loss_fb_diag;
  double loss_ortho;
  double ortho_error; /* ||B^T B / N - I||_F / sqrt(d), mean since the last report */
  /* --- since 1.2 --- */
  double loss_actor; /* continuous agents: - mean Q of the actor's actions since the last
                      * report (0 for discrete agents) */
} mofb_train_progress;

/* Called during training; return 0 to continue, non-zero to stop early (the training call
 * then returns MOFB_ECANCELED after the current step, with the agent consistent). */
typedef int MOFB_CALLBACK(mofb_progress_fn)(const mofb_train_progress *progress, void *user_data);

/* Collects `env_steps` steps from `env` (discrete agents: epsilon-greedy on F(s, ., z)^T z;
 * continuous ones: pi(s, z) plus Gaussian exploration_noise; z resampled every episode and
 * every z_resample_every steps) and trains as it goes (one update every update_every steps).
 * Calling again continues where the previous call stopped. `env` must have the agent's spaces (and,
 * for the one-hot encoding, observations inside its layout: else MOFB_EINVAL, with nothing stored);
 * a user-defined environment's callbacks run on this thread. `progress` (may be NULL) is called
 * about every `report_every` steps (0 = only at the end).
 */
MOFB_API mofb_status mofb_agent_train(mofb_agent *agent, mofb_env *env, uint64_t env_steps,
                                      uint64_t report_every, mofb_progress_fn progress,
                                      void *user_data);

/* Appends num_transitions reward-free transitions to the agent's dataset: obs and next_obs
 * hold num_transitions * obs_dim values (row by row), actions and terminals num_transitions
 * values (terminals 0 or 1: 1 only at a true terminal state, not at a time limit). A
 * transition continues the episode of the one stored just before it (in this call or an
 * earlier one) when that one is not terminal and its next_obs equals this obs exactly: give
 * each episode's transitions in order, so that hindsight goal latents (the hyperparameter
 * hindsight_ratio) can follow them. */
MOFB_API mofb_status mofb_agent_add_transitions(mofb_agent *agent, const double *obs,
                                                size_t obs_len, const int32_t *actions,
                                                const double *next_obs, size_t next_obs_len,
                                                const int32_t *terminals, size_t num_transitions);

/* Takes `updates` gradient updates on the agent's dataset (MOFB_ESTATE if it is empty). An
 * agent made with mofb_agent_create stores reward vectors: reward-free transitions go to an
 * agent made with mofb_agent_create_for_spaces. */
MOFB_API mofb_status mofb_agent_train_offline(mofb_agent *agent, uint64_t updates,
                                              uint64_t report_every, mofb_progress_fn progress,
                                              void *user_data);

/* --- Queries ------------------------------------------------------------------------------ */

/* The greedy actions of pi_z for `count` (observation, latent) pairs: obs holds count *
 * obs_dim values, z count * z_dim values, actions_out count values. Discrete agents. */
MOFB_API mofb_status mofb_agent_act(int32_t *actions_out, size_t count, const mofb_agent *agent,
                                    const double *obs, size_t obs_len, const double *z,
                                    size_t z_len);

/* The actions of pi(s, z) (the actor's mean, in the environment's action box) for `count`
 * (observation, latent) pairs: actions_out holds count * action_dim values (actions_len),
 * obs count * obs_dim, z count * z_dim. Continuous agents. Since 1.2. */
MOFB_API mofb_status mofb_agent_act_continuous(double *actions_out, size_t actions_len,
                                               const mofb_agent *agent, const double *obs,
                                               size_t obs_len, const double *z, size_t z_len,
                                               size_t count);

/* Q(s, a, z) = F(s, a, z)^T z (the twin heads reduced as in training) for `count` triples:
 * actions holds count * action_dim values inside the action box, q_out count values.
 * Continuous agents. Since 1.2. */
MOFB_API mofb_status mofb_agent_q_values_continuous(double *q_out, size_t count,
                                                    const mofb_agent *agent, const double *obs,
                                                    size_t obs_len, const double *actions,
                                                    size_t actions_len, const double *z,
                                                    size_t z_len);

/* B(x') rescaled to norm sqrt(z_dim) for `count` transition outcomes x' = (next observation,
 * action, outcome features): next_obs holds count * obs_dim values, actions count * action_dim
 * (inside the box), features count * feature_dim (NULL with features_len 0 when the
 * environment declares none); z_out count * z_dim. Continuous agents. Since 1.2. */
MOFB_API mofb_status mofb_agent_embed_outcomes(double *z_out, size_t z_len, const mofb_agent *agent,
                                               const double *next_obs, size_t next_obs_len,
                                               const double *actions, size_t actions_len,
                                               const double *features, size_t features_len,
                                               size_t count);

/* Q(s, a, z) = F(s, a, z)^T z for `count` pairs: q_out holds count * num_actions values. */
MOFB_API mofb_status mofb_agent_q_values(double *q_out, size_t q_len, const mofb_agent *agent,
                                         const double *obs, size_t obs_len, const double *z,
                                         size_t z_len, size_t count);

/* B(obs) rescaled to norm sqrt(z_dim) for `count` observations: z_out holds count * z_dim
 * values. The goal latent of an observation g is mofb_agent_embed of g. */
MOFB_API mofb_status mofb_agent_embed(double *z_out, size_t z_len, const mofb_agent *agent,
                                      const double *obs, size_t obs_len, size_t count);

/* The reward latent z_r = sqrt(d) normalise(mean_i r(s'_i) B(s'_i)) over the agent's stored
 * transitions, for the linear reward r = weights . (reward vector of the transition)
 * (num_weights == reward_dim; needs transitions collected from an environment). */
MOFB_API mofb_status mofb_agent_reward_latent(double *z_out, size_t z_len, const mofb_agent *agent,
                                              const double *weights, size_t num_weights);

/* Computes the reward of one next observation: writes *reward_out, returns 0 on success. */
typedef int MOFB_CALLBACK(mofb_reward_fn)(double *reward_out, const double *next_obs,
                                          size_t obs_len, void *user_data);

/* The reward latent for a reward given as a function of the next observation. */
MOFB_API mofb_status mofb_agent_reward_latent_fn(double *z_out, size_t z_len,
                                                 const mofb_agent *agent, mofb_reward_fn reward,
                                                 void *user_data);

/* --- Checkpoints ----------------------------------------------------------------------- */

/* Saves the agent to `path` (docs/checkpoint-format.md): its networks, configuration,
 * hyperparameters, counters, the environment it was trained on, the library version and up
 * to 10,000 stored transitions for reward inference. The write is atomic: a temporary file
 * in the same directory is renamed over `path` only once complete, so a crash or a full disk
 * (MOFB_EIO) leaves any previous file intact. */
MOFB_API mofb_status mofb_agent_save(const mofb_agent *agent, const char *path);

/* Loads an agent saved by mofb_agent_save. A truncated, corrupted or foreign file fails
 * with MOFB_EIO naming the problem; a checkpoint of an unsupported format version with
 * MOFB_EVERSION. The loaded agent acts bit-identically to the saved one. Training it further
 * works but starts a fresh optimiser state and replay history (the saved sample). */
MOFB_API mofb_status mofb_agent_load(mofb_agent **out, const char *path);

/* What an agent is. */
typedef struct mofb_agent_info {
  uint32_t struct_size; /* set by the caller (MOFB_AGENT_INFO_INIT) */
  uint32_t obs_dim;
  uint32_t num_actions;
  uint32_t reward_dim; /* of the stored transitions; 0 for a reward-free dataset */
  uint32_t z_dim;
  uint32_t f_hidden;
  uint32_t b_hidden;
  int32_t encoding;
  uint64_t seed;
  uint64_t env_steps;
  uint64_t updates;
  uint64_t episodes;
  uint64_t transitions; /* transitions stored for training and reward inference */
  /* --- since 1.2 --- */
  int32_t kind;          /* a mofb_agent_kind (num_actions is 0 for a continuous agent) */
  uint32_t action_dim;   /* continuous agents: the action dimension, else 0 */
  uint32_t feature_dim;  /* continuous agents: the outcome features B reads, else 0 */
  uint32_t actor_hidden; /* continuous agents: the actor's width, else 0 */
} mofb_agent_info;

#define MOFB_AGENT_INFO_INIT                                                                     \
  {                                                                                              \
    (uint32_t)sizeof(mofb_agent_info), 0u, 0u, 0u, 0u, 0u, 0u, 0, 0u, 0u, 0u, 0u, 0u, 0, 0u, 0u, \
        0u                                                                                       \
  }

MOFB_API mofb_status mofb_agent_get_info(mofb_agent_info *out, const mofb_agent *agent);

MOFB_END_DECL

#endif /* MOFB_AGENT_H */

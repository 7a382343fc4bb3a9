/*
 * Zero-shot Pareto extraction jobs: from one frozen FB agent and an environment with the
 * agent's observation and action spaces (the training layout or another one), an
 * approximation of the Pareto front for any set of preferences, with no learning.
 *
 * A job (docs/extraction.md):
 *  (i)   builds candidate latents: B(o) of observations o that reward-free rollouts in the
 *        job's environment visit, optionally normalised Gaussian latents, optionally the
 *        reward embedding z_r of each weight;
 *  (ii)  estimates every candidate's vector return (over all of the environment's objectives)
 *        by rollouts of its greedy policy, optionally in two stages (a short prescore, then
 *        full rollouts of each weight's top k);
 *  (iii) selects for each weight the candidate of highest utility and evaluates it with fresh
 *        episodes (on a deterministic environment, the estimate is already exact);
 *  (iv)  reports the *selected* front (non-dominated per-weight selections) and the *archive*
 *        front (non-dominated over every evaluated candidate), with metrics against the
 *        environment's reference front when it has one.
 *
 * Late binding: candidates' returns are cached in the job. After a run, new weights, a new
 * objective subset, a new utility or a new hypervolume reference point take effect on the next
 * mofb_job_run(), which then performs no environment step (mofb_job_info.last_run_env_steps
 * says so) unless it needs new candidates or evaluations: reward embeddings of new weights
 * (the embedding strategies), top-k refinements of new weights (two-stage prescoring), or fresh
 * evaluation episodes of newly selected candidates on a stochastic environment.
 *
 * Ownership and threads: the job shares the agent and keeps it alive, so the caller may destroy
 * the agent's handle before the job; while the job exists, the calls that change the agent
 * (training, adding transitions, set_param) fail with MOFB_ESTATE. The environment is cloned at
 * creation when it can be; a user-defined environment without a clone callback is used in
 * place and kept alive by the job (the caller may destroy its handle at once, but must not use
 * it while the job runs). Candidate
 * rollouts run on the job's threads, each on its own environment copy: a user-defined
 * environment's callbacks may then run on several threads at once, on different copies.
 * Results are bit-identical for any thread count. Progress and utility callbacks run on the
 * thread that runs the job (the caller's for mofb_job_run, a background thread after
 * mofb_job_start). While a job runs in the background, only mofb_job_wait, mofb_job_cancel,
 * mofb_job_get_progress, mofb_job_get_info and mofb_job_destroy may be called on it; other
 * calls fail with MOFB_ESTATE.
 */
#ifndef MOFB_EXTRACT_H
#define MOFB_EXTRACT_H

#include "mofb/agent.h"
#include "mofb/common.h"
#include "mofb/env.h"
#include "mofb/errors.h"

MOFB_BEGIN_DECL

typedef struct mofb_job mofb_job;

/* Where candidate latents come from. */
typedef enum mofb_candidate_strategy {
  MOFB_CANDIDATES_POOL_ONLY = 0,           /* B(o) of visited observations                */
  MOFB_CANDIDATES_POOL_PLUS_GAUSSIAN = 1,  /* ... plus gaussian_count Gaussian latents     */
  MOFB_CANDIDATES_POOL_PLUS_EMBEDDING = 2, /* ... plus z_r of each weight                  */
  MOFB_CANDIDATES_EMBEDDING_ONLY = 3,      /* z_r of each weight: plain FB reward inference */
  /* Since 1.1: the pool and gaussian_count Gaussian latents, then an adaptive search that
   * draws new latents around each weight's best candidates so far, generation after
   * generation, until the run has taken search_budget environment steps (docs/extraction.md).
   * Does not combine with subset_size or prescore_horizon. */
  MOFB_CANDIDATES_ADAPTIVE = 4
} mofb_candidate_strategy;

typedef struct mofb_job_options {
  uint32_t struct_size;            /* sizeof(mofb_job_options) as compiled by the caller       */
  int32_t strategy;                /* a mofb_candidate_strategy; default POOL_PLUS_GAUSSIAN    */
  uint32_t pool_size;              /* distinct visited observations embedded; default 256      */
  uint32_t pool_episodes;          /* reward-free rollouts that visit them; default 64         */
  uint32_t pool_z_every;           /* they resample z every k steps; 0 (default) = per episode */
  double pool_epsilon;             /* their random-action rate; default 0.2                    */
  uint32_t gaussian_count;         /* Gaussian candidates; default 256                         */
  uint32_t episodes_per_candidate; /* estimation episodes; default 1 (always 1 when the
                                    * environment is deterministic)                            */
  uint64_t horizon;                /* step limit per episode; 0 (default) = the environment's
                                    * max_steps, or 1000 if it has none                        */
  uint64_t prescore_horizon;       /* > 0 and < horizon: two-stage estimation; default 0       */
  uint32_t top_k;                  /* candidates refined per weight when two-stage; default 8  */
  uint32_t eval_episodes;          /* fresh evaluation episodes per selection; default 1       */
  uint32_t num_threads;            /* 0 = one per online CPU; default 1                        */
  uint64_t seed;                   /* every random choice derives from it; default 0           */
  double gamma;                    /* discount of the returns behind hypervolumes; default 0.99 */
  double match_tolerance;          /* per-coordinate tolerance of a recovered reference point
                                    * (undiscounted returns); default 1e-4                     */
  /* --- since 1.1 --- */
  uint64_t flags;                  /* mofb_job_flag bits, OR-ed; default 0                     */
  uint32_t subset_size;            /* > 0: each weight chooses from its own seeded random subset
                                    * of this many candidates (the seed paper's protocol,
                                    * docs/extraction.md: 96, with the linear utility);
                                    * 0 (default) = from all of them                           */
  uint32_t search_parents;         /* adaptive: best distinct candidates per weight that
                                    * parent each generation; 0 = the default, 2               */
  uint64_t search_budget;          /* adaptive: environment steps of the first run, pool
                                    * included; default 100000; 0 = no search                  */
  uint32_t search_children;        /* adaptive: new latents per parent per generation;
                                    * 0 = the default, 8                                       */
  uint32_t search_max_generations; /* adaptive: 0 = the default, 200                           */
  double search_initial_step;      /* adaptive: a parent's first step, about the angle (radians)
                                    * between parent and child; 0 = the default, 1.0           */
  double search_min_step;          /* adaptive: a parent whose step falls below it has
                                    * converged; 0 = the default, 0.02                         */
  /* --- since 1.2 (docs/extraction.md, "Waypoints") --- */
  double pool_restart_ratio; /* share of the pool rollouts that first return to a rarely
                              * entered observation by replaying the shortest action path
                              * to it, then explore from there: the pool reaches cells the
                              * agent's own rollouts do not. In [0, 1]; deterministic
                              * environments only (MOFB_ENOTSUP otherwise); default 0    */
  double waypoint_max_hop;   /* > 0: composite candidates toward every pool observation
                              * that no single goal policy reaches, through other pool
                              * observations in hops of at most this many steps as the
                              * learned measure estimates them (mofb_job_get_route);
                              * 0 (default) = none                                      */
  double waypoint_radius;    /* a waypoint is entered within this Euclidean distance of
                              * it; 0 (default) = equal observations (discrete spaces)   */
  uint32_t waypoint_checks;  /* rounds of route checking: reward-free rollouts of the
                              * routes drop the hops they miss, then the routes are planned
                              * again (pool-phase env steps); default 6, 0 = none         */
} mofb_job_options;

/* Bits of mofb_job_options.flags (since 1.1). */
typedef enum mofb_job_flag {
  /* Accept an agent that never took a gradient update: its networks are the initial random
   * ones of its architecture and seed. This is the untrained-network control that every
   * quality figure is compared with (docs/RESULTS.md): the same candidates, weights and seeds
   * through a network that learned nothing. Without this bit such an agent is refused with
   * MOFB_ESTATE, because extracting before pretraining is usually a mistake. */
  MOFB_JOB_ALLOW_UNTRAINED = 1,
  /* Normalise the automatic Chebyshev utility (no reference point given) over every
   * candidate's estimated return, as libmofb 1.0 did. By default (without this bit) its utopia
   * point and scales come from the ideal and nadir of the non-dominated candidates: dominated
   * candidates, such as policies that never reach a goal, would otherwise stretch the scales
   * and leave points of the archive unselected at sparse weights (docs/extraction.md). */
  MOFB_JOB_NORMALISE_OVER_ALL_CANDIDATES = 2,
  /* Since 1.2: select (and search, and normalise the automatic Chebyshev utility) on each
   * candidate's estimated return discounted by opts->gamma instead of its undiscounted one: the
   * quantity the hypervolume and the continuous-control protocols (morl-baselines, gamma 0.99)
   * score, so each weight gets the candidate best for what is reported. Fronts and recovery
   * stay as documented (mofb_job_get_front). */
  MOFB_JOB_SELECT_DISCOUNTED = 4
} mofb_job_flag;

#define MOFB_JOB_OPTIONS_INIT                                                                     \
  {                                                                                               \
    (uint32_t)sizeof(mofb_job_options), MOFB_CANDIDATES_POOL_PLUS_GAUSSIAN, 256u, 64u, 0u, 0.2,   \
        256u, 1u, 0u, 0u, 8u, 1u, 1u, 0u, 0.99, 1e-4, 0u, 0u, 0u, 100000u, 0u, 0u, 0.0, 0.0, 0.0, \
        0.0, 0.0, 6u                                                                              \
  }

MOFB_API mofb_status mofb_job_options_init(mofb_job_options *opts, size_t struct_size);

/* Selection protocols (since 1.2): presets of the options a published protocol fixes. */
typedef enum mofb_job_protocol {
  /* Every weight chooses from every candidate; one estimation episode per candidate and one
   * evaluation episode per selection (the defaults). */
  MOFB_PROTOCOL_WHOLE_POOL = 0,
  /* The seed paper's (docs/extraction.md): each weight chooses from its own seeded random
   * subset of 96 candidates; 3 estimation episodes per candidate and 20 evaluation episodes
   * per selection (episodes only matter on a stochastic environment). Its utility is the
   * linear one, the default (mofb_job_set_utility). */
  MOFB_PROTOCOL_PAPER = 1
} mofb_job_protocol;

/* Sets the options `protocol` fixes (subset_size, episodes_per_candidate, eval_episodes) in
 * opts (initialised by mofb_job_options_init or MOFB_JOB_OPTIONS_INIT) and leaves every other
 * field. To let options given explicitly win, apply the protocol first and set them after.
 * MOFB_EINVAL for a NULL opts or an unknown protocol. Thread-safe. Since 1.2. */
MOFB_API mofb_status mofb_job_options_apply_protocol(mofb_job_options *opts, int32_t protocol);

/* What the automatic Chebyshev utility is normalised over: the names of the two settings of
 * MOFB_JOB_NORMALISE_OVER_ALL_CANDIDATES (mofb_enum_name with MOFB_ENUM_NORMALISATION). */
typedef enum mofb_normalisation {
  MOFB_NORMALISATION_ARCHIVE = 0,       /* the flag clear: the non-dominated candidates */
  MOFB_NORMALISATION_ALL_CANDIDATES = 1 /* the flag set: every candidate                */
} mofb_normalisation;

/* Creates a job for `agent` on `env` (opts NULL for the defaults). MOFB_EINVAL if env's
 * observation or action space differs from the agent's, or (one-hot agents) if env's
 * observations leave the agent's layout; MOFB_ESTATE if the agent is untrained (no gradient
 * update yet) and opts->flags lacks MOFB_JOB_ALLOW_UNTRAINED. The objectives start as all of env's,
 * the weights as their default (11 evenly spaced for 2 objectives; the simplex lattice with 4
 * divisions for more; weight (1) for one), the utility as linear. */
MOFB_API mofb_status mofb_job_create(mofb_job **out, const mofb_agent *agent, mofb_env *env,
                                     const mofb_job_options *opts);

/* Cancels a running job, waits for it, and frees it. NULL is a no-op. */
MOFB_API void mofb_job_destroy(mofb_job *job);

/* --- Preferences (late-bound) ------------------------------------------------------------- */

/* The objectives (reward indices) that weights, utilities and fronts refer to, in this order;
 * count 0 (indices may be NULL) selects all. Each index < reward_dim, no repeats. If the
 * number of objectives changes, the weights are reset to the default for the new number. */
MOFB_API mofb_status mofb_job_set_objectives(mofb_job *job, const uint32_t *indices, size_t count);

/* The caller's weights: num_weights rows of num_objectives values, row-major
 * (weights_len == num_weights * num_objectives). Finite, >= 0, no row all zero; they need not
 * sum to 1. */
MOFB_API mofb_status mofb_job_set_weights(mofb_job *job, const double *weights, size_t weights_len,
                                          size_t num_weights);

typedef enum mofb_weight_scheme {
  MOFB_WEIGHTS_EVENLY_SPACED = 0,   /* `count` weights; 2 objectives only                 */
  MOFB_WEIGHTS_SIMPLEX_LATTICE = 1, /* the lattice with `count` divisions per objective   */
  MOFB_WEIGHTS_RANDOM = 2           /* `count` Dirichlet(1) weights from `seed`            */
} mofb_weight_scheme;

/* Generates the weights (as the mofb_weights_* functions of <mofb/pareto.h>). */
MOFB_API mofb_status mofb_job_generate_weights(mofb_job *job, int32_t scheme, uint32_t count,
                                               uint64_t seed);

typedef enum mofb_utility_kind {
  MOFB_UTILITY_LINEAR = 0,   /* w . R                                                     */
  MOFB_UTILITY_CHEBYSHEV = 1 /* -max_i w_i |z*_i - R_i| with the reference point z*        */
} mofb_utility_kind;

/* A built-in utility: linear (reference NULL, reference_len 0) or Chebyshev with a reference
 * point of num_objectives finite values (a utopia point). With reference_len 0 the Chebyshev
 * utility is normalised automatically over the candidates' estimated returns R:
 * -max_i w_i (z*_i - R_i) / range_i, with range_i = max R_i - min R_i and the utopia point
 * z*_i = max R_i + 0.01 range_i, so that weights trade objectives in proportion to their
 * spread, whatever their units. */
MOFB_API mofb_status mofb_job_set_utility(mofb_job *job, int32_t kind, const double *reference,
                                          size_t reference_len);

/* The caller's utility of a vector return under a weight (both num_objectives values); it
 * must return a finite value (else the run fails with MOFB_ECALLBACK) and must not call into
 * this job. */
typedef double MOFB_CALLBACK(mofb_utility_fn)(const double *returns, const double *weight,
                                              size_t num_objectives, void *user_data);
MOFB_API mofb_status mofb_job_set_utility_fn(mofb_job *job, mofb_utility_fn fn, void *user_data);

/* The adaptive strategy's search budget for the next run (since 1.1): the environment steps
 * it may take, counted from the run's start, drawing new latents around the current weights'
 * best candidates. The first run's budget is opts->search_budget; every successful run resets
 * it to 0, so that a later run with new preferences selects from the cache with no environment
 * step unless this is called again (a refinement run). MOFB_EINVAL for the other strategies;
 * MOFB_ESTATE while the job runs. */
MOFB_API mofb_status mofb_job_set_search_budget(mofb_job *job, uint64_t env_steps);

/* The hypervolume reference point (num_objectives finite values); len 0 (ref may be NULL)
 * restores the default: the environment's (DST (0, -25), Fruit Tree 0, projected onto the
 * objectives), else just below every evaluated return. */
MOFB_API mofb_status mofb_job_set_hv_reference(mofb_job *job, const double *ref, size_t len);

/* --- Running -------------------------------------------------------------------------------- */

typedef enum mofb_job_phase {
  MOFB_PHASE_IDLE = 0,
  MOFB_PHASE_POOL = 1,     /* reward-free pool rollouts                    */
  MOFB_PHASE_PRESCORE = 2, /* short rollouts of every candidate (two-stage) */
  MOFB_PHASE_ESTIMATE = 3, /* candidate rollouts                           */
  MOFB_PHASE_EVALUATE = 4, /* fresh episodes of the selections             */
  MOFB_PHASE_DONE = 5,
  MOFB_PHASE_SEARCH = 6 /* since 1.1: the adaptive strategy's search; done and total count
                         * the current generation's candidates          */
} mofb_job_phase;

typedef enum mofb_job_state {
  MOFB_JOB_IDLE = 0, /* never run                                    */
  MOFB_JOB_RUNNING = 1,
  MOFB_JOB_SUCCEEDED = 2, /* results are available                        */
  MOFB_JOB_FAILED = 3,    /* mofb_job_error() says why                    */
  MOFB_JOB_CANCELED = 4
} mofb_job_state;

typedef struct mofb_job_progress {
  uint32_t struct_size; /* sizeof(mofb_job_progress) as compiled by the caller / library */
  int32_t phase;        /* a mofb_job_phase                                     */
  uint64_t done;        /* candidates (or pool episodes) done in this phase     */
  uint64_t total;
  uint64_t env_steps; /* environment steps of this run so far                 */
  double elapsed_seconds;
} mofb_job_progress;

#define MOFB_JOB_PROGRESS_INIT \
  { (uint32_t)sizeof(mofb_job_progress), 0, 0u, 0u, 0u, 0.0 }

/* Called between batches of rollouts; return 0 to continue, non-zero to cancel. */
typedef int MOFB_CALLBACK(mofb_job_progress_fn)(const mofb_job_progress *progress, void *user_data);

/* Runs the job on the calling thread (progress may be NULL). MOFB_ECANCELED if cancelled; the
 * job keeps every candidate return it computed, and can run again. */
MOFB_API mofb_status mofb_job_run(mofb_job *job, mofb_job_progress_fn progress, void *user_data);

/* Runs the job on a background thread and returns at once. MOFB_ESTATE if it is running. */
MOFB_API mofb_status mofb_job_start(mofb_job *job, mofb_job_progress_fn progress, void *user_data);

/* Waits for a background run and returns its status (MOFB_OK if none was started); a failure's
 * message is both mofb_job_error(job) and this thread's mofb_last_error(). */
MOFB_API mofb_status mofb_job_wait(mofb_job *job);

/* Asks a running job to stop (it ends with MOFB_ECANCELED); a no-op otherwise, and safe to
 * call twice or from any thread. */
MOFB_API mofb_status mofb_job_cancel(mofb_job *job);

/* A snapshot of the current (or last) run's progress; callable from any thread.
 * out->struct_size must be set by the caller. */
MOFB_API mofb_status mofb_job_get_progress(mofb_job_progress *out, const mofb_job *job);

/* The job's own error message of its last failed or cancelled run ("" if none). Owned by the
 * job; valid until the next run starts or the job is destroyed. */
MOFB_API const char *mofb_job_error(const mofb_job *job);

typedef struct mofb_job_info {
  uint32_t struct_size;    /* set by the caller                                     */
  int32_t state;           /* a mofb_job_state                                      */
  uint32_t reward_dim;     /* objectives of the environment                         */
  uint32_t num_objectives; /* objectives selected                                   */
  uint64_t num_weights;
  uint32_t z_dim;
  uint64_t num_candidates;     /* in the cache                                          */
  uint64_t pool_observations;  /* distinct observations the pool rollouts visited       */
  uint64_t total_env_steps;    /* over the job's life                                   */
  uint64_t last_run_env_steps; /* of the last successful run                            */
  double last_run_seconds;
  /* --- since 1.2 --- */
  uint64_t route_candidates; /* composite candidates through waypoints in the cache        */
  uint32_t obs_dim;          /* the environment's observation size (route waypoints)      */
} mofb_job_info;

#define MOFB_JOB_INFO_INIT \
  { (uint32_t)sizeof(mofb_job_info), 0, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0.0, 0u, 0u }

MOFB_API mofb_status mofb_job_get_info(mofb_job_info *out, const mofb_job *job);

/* --- Sharding (since 1.1; docs/scaling.md) ------------------------------------------------- *
 *
 * A run's first estimation stage — the rollouts of every candidate the weights choose from,
 * or under two-stage prescoring the prescores — can be split over processes (MPI ranks, a job
 * queue, a Python pool) and merged back into one job:
 *
 *   every process: create the job with the same agent, environment, options and preferences;
 *                  mofb_job_plan; mofb_job_shard_range(rank, ranks); mofb_job_evaluate_range;
 *                  mofb_job_export_range of its range, sent to the merging process;
 *   the merging process: mofb_job_import_range of every other range; mofb_job_run.
 *
 * The run then finds every planned return in its cache and gives the results one process
 * would give alone, bit for bit on the same kind of CPU (fronts, selections, metrics, env
 * steps; only the seconds differ); its later stages (two-stage refinement, the adaptive
 * search, fresh evaluations on a stochastic environment) run in the merging process. All of
 * these fail with MOFB_ESTATE while the job runs, and the range functions also before
 * mofb_job_plan or after the preferences or a run changed what the plan lists. Not
 * thread-safe (like every call on one job but cancel/progress). */

/* Prepares the next run's first estimation stage: builds the pool (its rollouts, on the first
 * call), the candidates and the reward embeddings of the weights, as the run would, and lists
 * the candidates the stage rolls out (the same list in every process that made the same job).
 * Outputs, each optional (NULL): the number of planned candidates, the chunk size (candidates
 * that step in lockstep; a range must consist of whole chunks) and the doubles per candidate
 * in an exported range (2 * reward_dim + 1). After a merge, planning again lists what is
 * still missing (nothing). progress reports the pool's rollouts. Since 1.1. */
MOFB_API mofb_status mofb_job_plan(uint64_t *num_candidates_out, uint64_t *chunk_size_out,
                                   uint64_t *values_per_candidate_out, mofb_job *job,
                                   mofb_job_progress_fn progress, void *user_data);

/* Shard `shard` of `num_shards` of the plan: whole chunks, the ranges in shard order covering
 * the plan, their lengths within one chunk of each other (a shard may be empty when there are
 * more shards than chunks). MOFB_ERANGE unless shard < num_shards; MOFB_EINVAL for
 * num_shards 0. Since 1.1. */
MOFB_API mofb_status mofb_job_shard_range(uint64_t *first_out, uint64_t *count_out,
                                          const mofb_job *job, uint64_t shard, uint64_t num_shards);

/* Rolls out the planned candidates [first, first + count) on the job's threads and keeps
 * their returns. first must be a multiple of the chunk size and count whole chunks, or reach
 * the plan's end (MOFB_ERANGE otherwise: another grouping could round the batched network
 * passes differently). progress reports the rollouts; a cancelled call keeps nothing of
 * its range. Since 1.1. */
MOFB_API mofb_status mofb_job_evaluate_range(mofb_job *job, uint64_t first, uint64_t count,
                                             mofb_job_progress_fn progress, void *user_data);

/* The values of the planned candidates [first, first + count), which this job must hold
 * (rolled out or imported; MOFB_ESTATE otherwise): per candidate, its reward_dim undiscounted
 * mean returns, its reward_dim discounted ones (zeros for a prescoring stage) and the env
 * steps its rollouts took. values_len must be count * values_per_candidate. Since 1.1. */
MOFB_API mofb_status mofb_job_export_range(double *values_out, size_t values_len,
                                           const mofb_job *job, uint64_t first, uint64_t count);

/* Stores values exported by another process for the planned candidates [first, first +
 * count). Every value is checked before anything changes (finite; the steps a whole number):
 * MOFB_EINVAL naming values[i]. A candidate this job already holds must be given exactly its
 * values (MOFB_EINVAL otherwise: the processes do not run the same extraction). The imported
 * steps count in the next run's env steps. Since 1.1. */
MOFB_API mofb_status mofb_job_import_range(mofb_job *job, uint64_t first, uint64_t count,
                                           const double *values, size_t values_len);

/* The latents of the planned candidates [first, first + count): z_len = count * z_dim.
 * Since 1.1. */
MOFB_API mofb_status mofb_job_get_plan_latents(double *z_out, size_t z_len, const mofb_job *job,
                                               uint64_t first, uint64_t count);

/* --- Results of the last successful run (MOFB_ESTATE before one, or while running) ---------- */

/* The objectives (num_objectives values) and weights (num_weights * num_objectives). */
MOFB_API mofb_status mofb_job_get_objectives(uint32_t *out, size_t out_len, const mofb_job *job);
MOFB_API mofb_status mofb_job_get_weights(double *out, size_t out_len, const mofb_job *job);

/* Per weight, row-major: the selected latent (num_weights * z_dim), its estimated and its
 * evaluated undiscounted vector return over *all* reward_dim objectives
 * (num_weights * reward_dim each). Any output may be NULL with length 0. */
MOFB_API mofb_status mofb_job_get_selection(double *latents_out, size_t latents_len,
                                            double *estimated_out, size_t estimated_len,
                                            double *evaluated_out, size_t evaluated_len,
                                            const mofb_job *job);

/* Since 1.2. The route of weight `weight`'s selection (docs/extraction.md, "Waypoints"). A
 * composite candidate follows the greedy policy of latents[0] until it enters waypoints[0]
 * (within opts->waypoint_radius) or has taken budgets[0] steps, then the next hop's, and after
 * the last hop the selected latent of mofb_job_get_selection, to the episode's end; each
 * episode starts on the first hop. *num_hops receives the number of hops before the last (0:
 * the selection is that latent's policy alone). Each output may be NULL with length 0 (ask
 * for num_hops first); else its length must be exactly num_hops * z_dim (latents_out),
 * num_hops * obs_dim (waypoints_out) or num_hops (budgets_out), MOFB_ERANGE otherwise, with
 * *num_hops set. MOFB_ERANGE if weight is not below the number of weights. */
MOFB_API mofb_status mofb_job_get_route(uint64_t *num_hops, double *latents_out, size_t latents_len,
                                        double *waypoints_out, size_t waypoints_len,
                                        uint64_t *budgets_out, size_t budgets_len,
                                        const mofb_job *job, uint64_t weight);

typedef enum mofb_front_kind {
  MOFB_FRONT_SELECTED = 0, /* non-dominated per-weight selections (the seed paper's
                            * front, docs/extraction.md)                              */
  MOFB_FRONT_ARCHIVE = 1   /* non-dominated over every evaluated candidate            */
} mofb_front_kind;

/* A front's points (undiscounted returns over the objectives): *num_points receives their
 * count; out may be NULL with out_len 0 to ask for it, else out_len must be at least
 * *num_points * num_objectives (MOFB_ERANGE otherwise, with *num_points set). */
MOFB_API mofb_status mofb_job_get_front(double *out, size_t out_len, size_t *num_points,
                                        const mofb_job *job, int32_t which);

typedef struct mofb_front_metrics {
  uint32_t struct_size;    /* set by the caller                                         */
  uint64_t points;         /* the front's cardinality                                   */
  int32_t has_reference;   /* 1 if the environment has a reference front                */
  uint64_t reference_size; /* its non-dominated points over the objectives              */
  uint64_t recovered;      /* reference points matched within match_tolerance           */
  double hypervolume;      /* of the gamma-discounted front, w.r.t. the reference point */
  double igd, igd_plus;    /* against the reference front (NaN without one)              */
  double eum;              /* mean over the weights of max over the front of w . R      */
  double mul;              /* maximum utility loss against the reference (NaN without)  */
  double sparsity;
} mofb_front_metrics;

#define MOFB_FRONT_METRICS_INIT \
  { (uint32_t)sizeof(mofb_front_metrics), 0u, 0, 0u, 0u, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 }

MOFB_API mofb_status mofb_job_get_metrics(mofb_front_metrics *out, const mofb_job *job,
                                          int32_t which);

/* One front's metrics as a JSON object, the serialisation reports use: every field of
 * mofb_front_metrics but struct_size by its name, null for a value without meaning (NaN: no
 * reference front). Writes the text and a NUL into out when out_len exceeds its length, and
 * its length (without the NUL) to *length_out; out NULL with out_len 0 asks for the length.
 * MOFB_ERANGE (with *length_out set) if out_len is too small, MOFB_EINVAL for NULL metrics or
 * length_out. Thread-safe. Since 1.2. */
MOFB_API mofb_status mofb_front_metrics_json(char *out, size_t out_len, size_t *length_out,
                                             const mofb_front_metrics *metrics);

/* The hypervolume reference point the last run used (num_objectives values). */
MOFB_API mofb_status mofb_job_get_hv_reference(double *out, size_t out_len, const mofb_job *job);

typedef enum mofb_export_format {
  MOFB_EXPORT_JSON = 0, /* everything: options, preferences, selections, fronts, metrics */
  MOFB_EXPORT_CSV = 1,  /* one row per weight                                            */
  /* The front explorer (docs/explorer.md): one self-contained HTML page (no network) with
   * the fronts, every weight's choice, preference controls that re-select from the embedded
   * candidate estimates with the library's rule, and each selectable candidate's traced
   * episode (its path on a grid or tree world, its returns over time). Tracing rolls out up
   * to 256 candidates once on a copy of the environment; the job and its caches are
   * unchanged. MOFB_ERANGE when more than 50,000 non-dominated distinct estimates would have
   * to be embedded. Since 1.2. */
  MOFB_EXPORT_HTML = 2
} mofb_export_format;

/* Writes the last run's results to `path`, atomically (a temporary file renamed over it: a
 * crash leaves any previous file intact). */
MOFB_API mofb_status mofb_job_export(const mofb_job *job, const char *path, int32_t format);

MOFB_END_DECL

#endif /* MOFB_EXTRACT_H */

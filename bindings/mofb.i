/*
 * The language-neutral SWIG description of libmofb's public C API.
 *
 * A target language's interface file (bindings/<language>/) first defines the conversions
 * named below, then %includes this file. This file says, for every function, which parameters
 * are arrays, outputs, handles or callbacks; the language file says how its values become
 * them. Only the public headers (<mofb.h>) and bindings/helpers.h are used.
 *
 * Conversions a language file provides (as typemaps):
 *   (const T *MOFB_IN, size_t MOFB_IN_LEN)   an input array, length taken from the value   T in
 *   (T *MOFB_OUT, size_t MOFB_OUT_LEN)       an output array of the length the caller gives  double,
 *                                                                                           int32_t,
 *                                                                                           uint32_t
 *   MOFB_OUT_HANDLE(type)                    `type **out` returned as an owned handle
 *   MOFB_OUT_STRUCT(type, init)              `type *out` returned as a new struct, pre-set with init
 *   const char **out                         a returned string (owned by the library)
 *   mofb_status (return)                     MOFB_OK, or the language's error with
 *                                            mofb_last_error()
 *   (mofb_progress_fn, void *), (mofb_job_progress_fn, void *), (mofb_reward_fn, void *),
 *   (mofb_utility_fn, void *)                the language's callables
 * plus its own way to create a user-defined environment (the callback table is not wrapped).
 *
 * Handles own their object: the language's garbage collector destroys it (mofb_*_destroy are
 * the destructors, not separate functions). Options structs are constructed with their
 * defaults (the *_INIT macros), so the *_init functions are not wrapped.
 */

%{
#include <mofb.h>
#include "helpers.h"
%}

%include <stdint.i>
%include <typemaps.i>

/* --- Handles: opaque, owned, destroyed by their destructor ---------------------------------- */

%define MOFB_HANDLE(type, destroy)
%nodefaultctor type;
%nodefaultdtor type;
struct type {};
%extend type {
  ~type() { destroy($self); }
}
%ignore destroy;
MOFB_OUT_HANDLE(type)
%enddef

MOFB_HANDLE(mofb_env, mofb_env_destroy)
MOFB_HANDLE(mofb_agent, mofb_agent_destroy)
MOFB_HANDLE(mofb_job, mofb_job_destroy)

/* --- Options structs: constructed with their defaults --------------------------------------- */

%define MOFB_OPTIONS_STRUCT(type, init, init_fn)
%extend type {
  type() {
    const type defaults = init;
    return new type(defaults);
  }
}
%ignore init_fn;
%ignore type::struct_size;
%enddef

MOFB_OPTIONS_STRUCT(mofb_env_options, MOFB_ENV_OPTIONS_INIT, mofb_env_options_init)
MOFB_OPTIONS_STRUCT(mofb_agent_options, MOFB_AGENT_OPTIONS_INIT, mofb_agent_options_init)
MOFB_OPTIONS_STRUCT(mofb_job_options, MOFB_JOB_OPTIONS_INIT, mofb_job_options_init)

/* --- Result structs: returned by value, read-only ------------------------------------------- */

%define MOFB_RESULT_STRUCT(type, init)
%nodefaultctor type;
%ignore type::struct_size;
MOFB_OUT_STRUCT(type, init)
%enddef

MOFB_RESULT_STRUCT(mofb_env_spec, MOFB_ENV_SPEC_INIT)
MOFB_RESULT_STRUCT(mofb_param_info, MOFB_PARAM_INFO_INIT)
MOFB_RESULT_STRUCT(mofb_agent_info, MOFB_AGENT_INFO_INIT)
MOFB_RESULT_STRUCT(mofb_job_progress, MOFB_JOB_PROGRESS_INIT)
MOFB_RESULT_STRUCT(mofb_job_info, MOFB_JOB_INFO_INIT)
MOFB_RESULT_STRUCT(mofb_front_metrics, MOFB_FRONT_METRICS_INIT)
%ignore mofb_env_spec_init;
/* Static or handle-owned strings: read-only. */
%immutable mofb_env_spec::name;
%immutable mofb_param_info::name;
%immutable mofb_param_info::description;
/* Bounds are read as arrays with mofb_env_obs_bounds, mofb_env_action_bounds, ... */
%ignore mofb_env_spec::action_low;
%ignore mofb_env_spec::action_high;
/* Names are read one by one with mofb_env_objective_name. */
%ignore mofb_env_spec::objective_names;
%ignore mofb_env_spec::feature_names;
/* Only seen inside training progress callbacks, which convert it. */
%ignore mofb_train_progress;

/* --- Arrays ----------------------------------------------------------------------------------- */

%apply (const double *MOFB_IN, size_t MOFB_IN_LEN) {
  (const double *obs, size_t obs_len), (const double *z, size_t z_len),
  (const double *next_obs, size_t next_obs_len), (const double *weights, size_t num_weights),
  (const double *weights, size_t weights_len), (const double *reference, size_t reference_len),
  (const double *ref, size_t ref_len), (const double *ref, size_t len),
  (const double *points, size_t points_len), (const double *front, size_t front_len),
  (const double *obs_low, size_t low_len), (const double *obs_high, size_t high_len),
  (const double *values, size_t values_len), (const double *action, size_t action_len),
  (const double *actions, size_t actions_len), (const double *features, size_t features_len)
}
%apply (const int32_t *MOFB_IN, size_t MOFB_IN_LEN) {
  (const int32_t *actions, size_t actions_len), (const int32_t *terminals, size_t terminals_len)
}
%apply (const uint32_t *MOFB_IN, size_t MOFB_IN_LEN) {
  (const uint32_t *objectives, size_t num_objectives), (const uint32_t *indices, size_t count)
}
%apply (double *MOFB_OUT, size_t MOFB_OUT_LEN) {
  (double *obs_out, size_t obs_len), (double *reward_out, size_t reward_len),
  (double *points_out, size_t points_len), (double *out, size_t out_len),
  (double *q_out, size_t q_len), (double *z_out, size_t z_len),
  (double *latents_out, size_t latents_len), (double *estimated_out, size_t estimated_len),
  (double *evaluated_out, size_t evaluated_len), (double *low_out, size_t low_len),
  (double *high_out, size_t high_len), (double *values_out, size_t values_len),
  (double *waypoints_out, size_t waypoints_len), (double *actions_out, size_t actions_len),
  (double *q_out, size_t count), (double *features_out, size_t features_len)
}
%apply (uint64_t *MOFB_OUT, size_t MOFB_OUT_LEN) { (uint64_t *budgets_out, size_t budgets_len) }
%apply (int32_t *MOFB_OUT, size_t MOFB_OUT_LEN) { (int32_t *actions_out, size_t count) }
%apply (uint32_t *MOFB_OUT, size_t MOFB_OUT_LEN) { (uint32_t *out, size_t out_len) }

/* --- Scalar outputs ------------------------------------------------------------------------- */

%apply double *OUTPUT { double *out };
%apply size_t *OUTPUT { size_t *out, size_t *num_out, size_t *num_points_out, size_t *num_points };
%apply uint64_t *OUTPUT {
  uint64_t *out, uint64_t *num_candidates_out, uint64_t *chunk_size_out,
  uint64_t *values_per_candidate_out, uint64_t *first_out, uint64_t *count_out,
  uint64_t *num_hops
};
%apply int32_t *OUTPUT { int32_t *terminated_out, int32_t *truncated_out, int32_t *out,
                         int32_t *value_out };
%apply const char **out { const char **name_out };

/* --- Functions re-declared with explicit lengths (bindings/helpers.h) ----------------------- */

/* Each helper mofb_bind_<name> replaces mofb_<name>. */
%ignore mofb_front_metrics_json;   %rename(mofb_front_metrics_json) mofb_bind_front_metrics_json;
%ignore mofb_pareto_filter;        %rename(mofb_pareto_filter) mofb_bind_pareto_filter;
%ignore mofb_pareto_hypervolume;   %rename(mofb_pareto_hypervolume) mofb_bind_pareto_hypervolume;
%ignore mofb_pareto_igd;           %rename(mofb_pareto_igd) mofb_bind_pareto_igd;
%ignore mofb_pareto_igd_plus;      %rename(mofb_pareto_igd_plus) mofb_bind_pareto_igd_plus;
%ignore mofb_pareto_eum;           %rename(mofb_pareto_eum) mofb_bind_pareto_eum;
%ignore mofb_pareto_mul;           %rename(mofb_pareto_mul) mofb_bind_pareto_mul;
%ignore mofb_pareto_sparsity;      %rename(mofb_pareto_sparsity) mofb_bind_pareto_sparsity;
%ignore mofb_pareto_cardinality;   %rename(mofb_pareto_cardinality) mofb_bind_pareto_cardinality;
%ignore mofb_pareto_recovered;     %rename(mofb_pareto_recovered) mofb_bind_pareto_recovered;
%ignore mofb_env_obs_bounds;       %rename(mofb_env_obs_bounds) mofb_bind_env_obs_bounds;
%ignore mofb_env_reward_bounds;    %rename(mofb_env_reward_bounds) mofb_bind_env_reward_bounds;
%ignore mofb_env_action_bounds;    %rename(mofb_env_action_bounds) mofb_bind_env_action_bounds;
%ignore mofb_agent_create_for_spaces;
%rename(mofb_agent_create_for_spaces) mofb_bind_agent_create_for_spaces;
%ignore mofb_agent_add_transitions;
%rename(mofb_agent_add_transitions) mofb_bind_agent_add_transitions;
%ignore mofb_job_start;            %rename(mofb_job_start) mofb_bind_job_start;

/* --- Not wrapped ------------------------------------------------------------------------------ */

/* Arrays of handles: a binding steps its environments one by one (the batched functions save
 * per-call overhead that a C caller pays, not a binding's). */
%ignore mofb_env_reset_batch;
%ignore mofb_env_step_batch;
%ignore mofb_env_step_batch_continuous;
/* Function-pointer tables: each language file creates user-defined environments its own way. */
%ignore mofb_env_callbacks;
%ignore mofb_env_callbacks_init;
%ignore mofb_env_create_custom;
/* C factories: plugins register environments in C (mofb/sys/plugin.h); a binding creates
 * user-defined environments its own way and reaches registered ones by id. */
%ignore mofb_env_register;
%ignore mofb_env_factory_fn;
/* The status of the last failure is carried by the language's error. */
%ignore mofb_last_status;
%ignore mofb_clear_error;

%include "mofb/common.h"
%include "mofb/version.h"
%include "mofb/errors.h"
%include "mofb/env.h"
%include "mofb/pareto.h"
%include "mofb/agent.h"
%include "mofb/extract.h"
%include "mofb/names.h"

%include "helpers.h"

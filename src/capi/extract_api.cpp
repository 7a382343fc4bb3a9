// The C API of extraction jobs: options, creation, preferences, running and state. Their
// results and export are in extract_results_api.cpp.
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "capi/agent_handle.h"
#include "capi/env_handle.h"
#include "capi/job_access.h"
#include "capi/marshal.h"
#include "core/pareto/weights.h"

using mofb::capi::checked_product;
using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::job_ref;
using mofb::capi::progress_function;
using mofb::capi::require_arg;
using mofb::capi::require_array;
using mofb::core::ExtractionJob;

namespace {

// The 1.0 sizes (mofb_job_options': everything before the 1.1 field `flags`).
constexpr std::size_t kJobOptionsSize10 = mofb::capi::abi10::kJobOptions;
constexpr std::size_t kJobProgressSize10 = mofb::capi::abi10::kJobProgress;
constexpr std::size_t kJobInfoSize10 = mofb::capi::abi10::kJobInfo;

// Guards against requests that would thrash the machine rather than fail: beyond these the
// job refuses at once (MOFB_ERANGE) instead of allocating or stepping for hours.
constexpr std::uint64_t kMaxCandidates = 1u << 22;  // pool + Gaussian latents
constexpr std::uint64_t kMaxEpisodes = 1u << 20;    // per candidate, per pool, per evaluation
constexpr std::uint64_t kMaxHorizon = 100000000;    // steps per episode
constexpr std::uint64_t kMaxWaypointChecks = 1000;  // rounds, each rolling out every route

void require_at_most(std::uint64_t value, std::uint64_t limit, const char* name) {
  if (value > limit) {
    fail(MOFB_ERANGE, std::string(name) + " is " + std::to_string(value) + ", above the limit " +
                          std::to_string(limit));
  }
}
// The mofb_candidate_strategy of the options as the core's.
mofb::core::CandidateStrategy candidate_strategy(int32_t strategy) {
  switch (strategy) {
    case MOFB_CANDIDATES_POOL_ONLY:
      return mofb::core::CandidateStrategy::pool_only;
    case MOFB_CANDIDATES_POOL_PLUS_GAUSSIAN:
      return mofb::core::CandidateStrategy::pool_plus_gaussian;
    case MOFB_CANDIDATES_POOL_PLUS_EMBEDDING:
      return mofb::core::CandidateStrategy::pool_plus_embedding;
    case MOFB_CANDIDATES_EMBEDDING_ONLY:
      return mofb::core::CandidateStrategy::embedding_only;
    case MOFB_CANDIDATES_ADAPTIVE:
      return mofb::core::CandidateStrategy::adaptive;
    default:
      fail(MOFB_EINVAL,
           "opts->strategy " + std::to_string(strategy) + " is not a mofb_candidate_strategy");
  }
}

mofb::core::ExtractionConfig config_from(const mofb_job_options& o) {
  mofb::core::ExtractionConfig c;
  c.strategy = candidate_strategy(o.strategy);
  // Limits only: what the values mean is the core's to check (core/extract/job_config.h).
  require_at_most(static_cast<std::uint64_t>(o.pool_size) + o.gaussian_count, kMaxCandidates,
                  "opts->pool_size + opts->gaussian_count");
  require_at_most(o.pool_episodes, kMaxEpisodes, "opts->pool_episodes");
  require_at_most(o.episodes_per_candidate, kMaxEpisodes, "opts->episodes_per_candidate");
  require_at_most(o.eval_episodes, kMaxEpisodes, "opts->eval_episodes");
  require_at_most(o.horizon, kMaxHorizon, "opts->horizon");
  require_at_most(o.prescore_horizon, kMaxHorizon, "opts->prescore_horizon");
  c.pool.pool_size = o.pool_size;
  c.pool.episodes = o.pool_episodes;
  c.pool.z_every = o.pool_z_every;
  c.pool.epsilon = o.pool_epsilon;
  c.gaussian_count = o.gaussian_count;
  c.episodes_per_candidate = o.episodes_per_candidate;
  c.horizon = o.horizon;
  c.prescore_horizon = o.prescore_horizon;
  c.top_k = o.top_k;
  c.eval_episodes = o.eval_episodes;
  c.seed = o.seed;
  c.threads = mofb::capi::thread_count(o.num_threads, "opts->num_threads");
  c.gamma = o.gamma;
  c.tolerance = o.match_tolerance;
  c.subset_size = o.subset_size;
  // The search's zero fields take the defaults, so that a zero-filled struct means "defaults";
  // the core checks what the values mean (validate(ExtractionConfig)).
  require_at_most(o.search_children, kMaxCandidates, "opts->search_children");
  require_at_most(o.search_parents, kMaxCandidates, "opts->search_parents");
  c.search.budget = o.search_budget;
  if (o.search_parents != 0) c.search.parents = o.search_parents;
  if (o.search_children != 0) c.search.children = o.search_children;
  if (o.search_max_generations != 0) c.search.max_generations = o.search_max_generations;
  if (o.search_initial_step != 0.0) c.search.initial_step = o.search_initial_step;
  if (o.search_min_step != 0.0) c.search.min_step = o.search_min_step;
  // The core checks the waypoint settings too, by the same names.
  c.pool.restart_ratio = o.pool_restart_ratio;
  c.waypoints.max_hop = o.waypoint_max_hop;
  c.waypoints.radius = o.waypoint_radius;
  require_at_most(o.waypoint_checks, kMaxWaypointChecks, "opts->waypoint_checks");
  c.waypoints.checks = o.waypoint_checks;
  return c;
}

}  // namespace

extern "C" {

mofb_status mofb_job_options_init(mofb_job_options* opts, size_t struct_size) {
  return guarded(__func__, [&] {
    static const mofb_job_options defaults = MOFB_JOB_OPTIONS_INIT;
    mofb::capi::init_versioned(opts, struct_size, defaults, kJobOptionsSize10, "opts");
    return MOFB_OK;
  });
}

mofb_status mofb_job_create(mofb_job** out, const mofb_agent* agent, mofb_env* env,
                            const mofb_job_options* opts) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = nullptr;
    require_arg(agent, "agent");
    require_arg(env, "env");
    mofb_job_options o = MOFB_JOB_OPTIONS_INIT;
    mofb::capi::read_versioned(o, opts, kJobOptionsSize10, "opts");
    mofb::core::ExtractionConfig config = config_from(o);
    if (o.flags & MOFB_JOB_NORMALISE_OVER_ALL_CANDIDATES) {
      config.normalisation = mofb::core::ChebyshevNormalisation::all_candidates;
    }
    config.select_discounted = (o.flags & MOFB_JOB_SELECT_DISCOUNTED) != 0;
    config.allow_untrained = (o.flags & MOFB_JOB_ALLOW_UNTRAINED) != 0;
    const std::uint64_t known = MOFB_JOB_ALLOW_UNTRAINED | MOFB_JOB_NORMALISE_OVER_ALL_CANDIDATES |
                                MOFB_JOB_SELECT_DISCOUNTED;
    if ((o.flags & ~known) != 0) {
      fail(MOFB_EINVAL, "opts->flags has unknown bits (" + std::to_string(o.flags & ~known) + ")");
    }
    auto job = std::make_unique<mofb_job>();
    if (agent->continuous()) {
      job->agent = agent->actor;
      job->impl = std::make_unique<ExtractionJob>(*agent->actor, *env->impl, config);
    } else {
      job->agent = agent->impl;
      job->impl = std::make_unique<ExtractionJob>(*agent->impl, *env->impl, config);
    }
    if (job->impl->uses_env_in_place()) job->env_in_place = env->impl;
    *out = job.release();
    return MOFB_OK;
  });
}

void mofb_job_destroy(mofb_job* job) { delete job; }

mofb_status mofb_job_set_objectives(mofb_job* job, const uint32_t* indices, size_t count) {
  return guarded(__func__, [&] {
    ExtractionJob& j = job_ref(job);
    if (count != 0) require_arg(indices, "indices");
    // More than reward_dim indices must repeat one: refuse before reading them.
    if (count > j.reward_dim()) {
      fail(MOFB_ERANGE, "count is " + std::to_string(count) + ", the environment has " +
                            std::to_string(j.reward_dim()) + " objectives");
    }
    j.set_objectives(std::vector<std::size_t>(indices, indices + count));
    return MOFB_OK;
  });
}

mofb_status mofb_job_set_weights(mofb_job* job, const double* weights, size_t weights_len,
                                 size_t num_weights) {
  return guarded(__func__, [&] {
    ExtractionJob& j = job_ref(job);
    if (num_weights == 0) fail(MOFB_ERANGE, "num_weights is 0");  // a length
    require_at_most(num_weights, mofb::core::kMaxWeights, "num_weights");
    const std::size_t dim = j.num_objectives();
    require_array(weights, weights_len,
                  checked_product(num_weights, dim, "num_weights * num_objectives"), "weights",
                  "weights_len");
    j.set_weights(mofb::core::PointSet(dim, std::vector<double>(weights, weights + weights_len)));
    return MOFB_OK;
  });
}

mofb_status mofb_job_generate_weights(mofb_job* job, int32_t scheme, uint32_t count,
                                      uint64_t seed) {
  return guarded(__func__, [&] {
    ExtractionJob& j = job_ref(job);
    mofb::core::WeightScheme s{};
    switch (scheme) {
      case MOFB_WEIGHTS_EVENLY_SPACED:
        s = mofb::core::WeightScheme::evenly_spaced;
        break;
      case MOFB_WEIGHTS_SIMPLEX_LATTICE:
        s = mofb::core::WeightScheme::simplex_lattice;
        break;
      case MOFB_WEIGHTS_RANDOM:
        s = mofb::core::WeightScheme::random;
        break;
      default:
        fail(MOFB_EINVAL, "scheme " + std::to_string(scheme) + " is not a mofb_weight_scheme");
    }
    // A lattice's count is its divisions; the core refuses one of more than kMaxWeights points.
    if (s != mofb::core::WeightScheme::simplex_lattice)
      require_at_most(count, mofb::core::kMaxWeights, "count");
    j.set_weights(mofb::core::generate_weights(s, j.num_objectives(), count, seed));
    return MOFB_OK;
  });
}

mofb_status mofb_job_set_utility(mofb_job* job, int32_t kind, const double* reference,
                                 size_t reference_len) {
  return guarded(__func__, [&] {
    ExtractionJob& j = job_ref(job);
    switch (kind) {
      case MOFB_UTILITY_LINEAR:
        if (reference_len != 0) fail(MOFB_EINVAL, "reference_len must be 0 for the linear utility");
        j.set_utility(mofb::core::Utility::linear());
        break;
      case MOFB_UTILITY_CHEBYSHEV:
        if (reference_len == 0) {  // the automatic reference point
          j.set_utility(mofb::core::Utility::chebyshev({}));
          break;
        }
        require_array(reference, reference_len, j.num_objectives(), "reference", "reference_len");
        j.set_utility(mofb::core::Utility::chebyshev(
            std::vector<double>(reference, reference + reference_len)));
        break;
      default:
        fail(MOFB_EINVAL, "kind " + std::to_string(kind) + " is not a mofb_utility_kind");
    }
    return MOFB_OK;
  });
}

mofb_status mofb_job_set_utility_fn(mofb_job* job, mofb_utility_fn fn, void* user_data) {
  return guarded(__func__, [&] {
    ExtractionJob& j = job_ref(job);
    require_arg(reinterpret_cast<const void*>(fn), "fn");
    j.set_utility(mofb::core::Utility::callback(
        [fn, user_data](const double* returns, const double* weight, std::size_t dim) {
          return fn(returns, weight, dim, user_data);
        }));
    return MOFB_OK;
  });
}

mofb_status mofb_job_set_search_budget(mofb_job* job, uint64_t env_steps) {
  return guarded(__func__, [&] {
    job_ref(job).set_search_budget(env_steps);
    return MOFB_OK;
  });
}

mofb_status mofb_job_set_hv_reference(mofb_job* job, const double* ref, size_t len) {
  return guarded(__func__, [&] {
    ExtractionJob& j = job_ref(job);
    if (len == 0) {
      j.set_hv_reference({});
      return MOFB_OK;
    }
    require_array(ref, len, j.num_objectives(), "ref", "len");
    j.set_hv_reference(std::vector<double>(ref, ref + len));
    return MOFB_OK;
  });
}

mofb_status mofb_job_run(mofb_job* job, mofb_job_progress_fn progress, void* user_data) {
  return guarded(__func__, [&] {
    ExtractionJob& j = job_ref(job);
    j.run(progress_function(progress, user_data));
    return MOFB_OK;
  });
}

mofb_status mofb_job_start(mofb_job* job, mofb_job_progress_fn progress, void* user_data) {
  return guarded(__func__, [&] {
    ExtractionJob& j = job_ref(job);
    j.start(progress_function(progress, user_data));
    return MOFB_OK;
  });
}

mofb_status mofb_job_wait(mofb_job* job) {
  return guarded(__func__, [&] {
    ExtractionJob& j = job_ref(job);
    j.wait();
    return MOFB_OK;
  });
}

mofb_status mofb_job_cancel(mofb_job* job) {
  return guarded(__func__, [&] {
    job_ref(job).cancel();
    return MOFB_OK;
  });
}

mofb_status mofb_job_get_progress(mofb_job_progress* out, const mofb_job* job) {
  return guarded(__func__, [&] {
    const ExtractionJob& j = job_ref(job);
    const mofb::core::JobProgress p = j.progress();
    mofb_job_progress c;
    std::memset(&c, 0, sizeof c);
    c.phase = static_cast<int32_t>(p.phase);
    c.done = p.done;
    c.total = p.total;
    c.env_steps = p.env_steps;
    c.elapsed_seconds = p.elapsed_seconds;
    mofb::capi::write_versioned(out, c, kJobProgressSize10, "MOFB_JOB_PROGRESS_INIT");
    return MOFB_OK;
  });
}

const char* mofb_job_error(const mofb_job* job) {
  if (job == nullptr) return "";
  try {
    const mofb::core::JobState s = job->impl->state();
    job->error_text = s == mofb::core::JobState::failed || s == mofb::core::JobState::canceled
                          ? job->impl->error_message()
                          : std::string();
  } catch (...) {
    job->error_text.clear();
  }
  return job->error_text.c_str();
}

mofb_status mofb_job_get_info(mofb_job_info* out, const mofb_job* job) {
  return guarded(__func__, [&] {
    const ExtractionJob& j = job_ref(job);
    mofb_job_info info;
    std::memset(&info, 0, sizeof info);
    info.state = static_cast<int32_t>(j.state());
    info.reward_dim = static_cast<uint32_t>(j.reward_dim());
    info.z_dim = static_cast<uint32_t>(j.z_dim());
    info.obs_dim = static_cast<uint32_t>(j.environment_spec().obs_dim);
    const bool running = j.state() == mofb::core::JobState::running;
    if (!running) {
      info.num_objectives = static_cast<uint32_t>(j.num_objectives());
      info.num_weights = j.weights().size();
      info.num_candidates = j.num_candidates();
      info.pool_observations = j.num_pool_observations();
      info.route_candidates = j.num_route_candidates();
      info.total_env_steps = j.total_env_steps();
      if (j.state() == mofb::core::JobState::succeeded) {
        info.last_run_env_steps = j.results().env_steps;
        info.last_run_seconds = j.results().seconds;
      }
    }
    mofb::capi::write_versioned(out, info, kJobInfoSize10, "MOFB_JOB_INFO_INIT");
    return MOFB_OK;
  });
}

}  // extern "C"

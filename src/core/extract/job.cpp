#include "core/extract/job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/extract/job_constants.h"

namespace mofb::core {

using job_detail::kDefaultHorizon;
using job_detail::now_seconds;

ExtractionJob::ExtractionJob(const FbAgent& agent, Environment& env, const ExtractionConfig& config)
    : ExtractionJob(policies_of(agent), env, config) {}

ExtractionJob::ExtractionJob(const ActorFbAgent& agent, Environment& env,
                             const ExtractionConfig& config)
    : ExtractionJob(policies_of(agent), env, config) {
  require(config_.waypoints.max_hop == 0, ErrorKind::not_supported,
          "waypoint candidates follow a discrete agent's learned measure per action; an agent "
          "with continuous actions cannot use them (waypoint_max_hop must be 0)");
  require(config_.pool.restart_ratio == 0, ErrorKind::not_supported,
          "pool restarts replay discrete action paths; an agent with continuous actions cannot "
          "use them (pool_restart_ratio must be 0)");
}

ExtractionJob::ExtractionJob(std::unique_ptr<LatentPolicies> policies, Environment& env,
                             const ExtractionConfig& config)
    : policies_(std::move(policies)),
      env_(&env),
      config_(config),
      reward_dim_(env.spec().reward_dim),
      cache_(policies_->z_dim(), reward_dim_, config.select_discounted) {
  validate(config_);
  const EnvSpec& spec = env.spec();
  policies_->check_env(spec);
  require(config_.allow_untrained || policies_->summary().updates > 0, ErrorKind::bad_state,
          "the agent is untrained (0 gradient updates): pretrain it or load a checkpoint first, "
          "or allow the untrained-network control explicitly (allow_untrained; "
          "MOFB_JOB_ALLOW_UNTRAINED in the C API's opts->flags)");
  try {
    owned_env_ = env.clone();
    env_ = owned_env_.get();
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::not_supported) throw;
  }
  horizon_ = config_.horizon != 0  ? config_.horizon
             : spec.max_steps != 0 ? spec.max_steps
                                   : kDefaultHorizon;
  config_.pool.horizon = horizon_;
  config_.pool.seed = config_.seed;
  if (env_->deterministic()) config_.episodes_per_candidate = 1;
  // (validate() has checked the options' meaning; what depends on the environment is here.)
  require(config_.pool.restart_ratio == 0.0 || env_->deterministic(), ErrorKind::not_supported,
          "pool_restart_ratio > 0 returns to observations by replaying action paths, which needs "
          "a deterministic environment; '" +
              spec.name + "' is not");
  if (config_.strategy == CandidateStrategy::adaptive) search_budget_ = config_.search.budget;
  set_objectives({});
}

ExtractionJob::~ExtractionJob() {
  cancel();
  std::thread worker;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    worker = std::move(worker_);
  }
  if (worker.joinable()) worker.join();
}

void ExtractionJob::require_not_running(const char* what) const {
  if (state_.load() == JobState::running) {
    throw Error(ErrorKind::bad_state, std::string(what) + ": the job is running");
  }
}

void ExtractionJob::set_objectives(std::vector<std::size_t> objectives) {
  require_not_running("set_objectives");
  objectives = checked_objectives(std::move(objectives), reward_dim_);
  plan_valid_ = false;
  const bool same_count = objectives.size() == prefs_.objectives.size();
  prefs_.objectives = std::move(objectives);
  if (!same_count || prefs_.weights.dim != prefs_.objectives.size())
    prefs_.weights = default_weights(prefs_.objectives.size());
}

void ExtractionJob::set_weights(PointSet weights) {
  require_not_running("set_weights");
  plan_valid_ = false;
  check_weights(weights, prefs_.objectives.size());
  prefs_.weights = std::move(weights);
}

void ExtractionJob::set_utility(Utility utility) {
  require_not_running("set_utility");
  prefs_.utility = std::move(utility);
}

void ExtractionJob::set_hv_reference(std::vector<double> ref) {
  require_not_running("set_hv_reference");
  check_hv_reference(ref);
  prefs_.hv_reference = std::move(ref);
}

void ExtractionJob::set_search_budget(std::uint64_t env_steps) {
  require_not_running("set_search_budget");
  require(config_.strategy == CandidateStrategy::adaptive, ErrorKind::invalid_argument,
          "a search budget needs the adaptive strategy");
  search_budget_ = env_steps;
}

JobProgress ExtractionJob::progress() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return progress_;
}

ErrorKind ExtractionJob::error_kind() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return error_kind_;
}

std::string ExtractionJob::error_message() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return error_message_;
}

const ExtractionJob::Results& ExtractionJob::results() const {
  require_not_running("results");
  require(has_results_, ErrorKind::bad_state,
          state_.load() == JobState::idle ? "the job has not run yet"
                                          : "the job's last run did not succeed");
  return results_;
}

void ExtractionJob::cancel() { cancel_.store(true); }

void ExtractionJob::report(const ProgressFn& progress, JobPhase phase, std::size_t done,
                           std::size_t total, std::uint64_t steps, double start) {
  JobProgress p;
  p.phase = phase;
  p.done = done;
  p.total = total;
  p.env_steps = steps;
  p.elapsed_seconds = now_seconds() - start;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    progress_ = p;
  }
  if (cancel_.load()) throw Error(ErrorKind::canceled, "the extraction job was cancelled");
  if (progress && !progress(p)) {
    throw Error(ErrorKind::canceled, "the extraction job was cancelled by its progress callback");
  }
}

PhaseContext ExtractionJob::context(const ProgressFn& progress, double start) {
  return PhaseContext{*policies_,
                      *env_,
                      config_,
                      horizon_,
                      &cancel_,
                      [this, &progress, start](JobPhase phase, std::size_t done, std::size_t total,
                                               std::uint64_t steps) {
                        report(progress, phase, done, total, steps, start);
                      }};
}

void ExtractionJob::run(const ProgressFn& progress) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    JobState expected = state_.load();
    require(expected != JobState::running, ErrorKind::bad_state, "run: the job is already running");
    if (worker_.joinable() && worker_.get_id() != std::this_thread::get_id()) worker_.join();
    state_.store(JobState::running);
    cancel_.store(false);
    error_message_.clear();
  }
  execute(progress);
}

void ExtractionJob::start(ProgressFn progress) {
  const std::lock_guard<std::mutex> lock(mutex_);
  require(state_.load() != JobState::running, ErrorKind::bad_state,
          "start: the job is already running");
  if (worker_.joinable()) worker_.join();
  state_.store(JobState::running);
  cancel_.store(false);
  error_message_.clear();
  worker_ = std::thread([this, progress = std::move(progress)] {
    try {
      execute(progress);
    } catch (...) {
      // execute() records the failure; wait() reports it.
    }
  });
}

void ExtractionJob::wait() {
  std::thread worker;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    worker = std::move(worker_);
  }
  if (worker.joinable()) worker.join();
  const JobState s = state_.load();
  if (s == JobState::failed || s == JobState::canceled) {
    throw Error(error_kind(), error_message());
  }
}

// The runner: one run of the pipeline below, with every failure recorded (kind and message)
// for error_kind()/error_message() and rethrown as an Error of that kind, so that run() and
// start() + wait() report the same failure the same way.
void ExtractionJob::execute(const ProgressFn& progress) {
  try {
    const double start = now_seconds();
    PhaseContext ctx = context(progress, start);
    ctx.steps = pending_steps_;  // what plan / evaluate / import took for this run
    has_results_ = false;
    PipelineOutcome outcome = run_pipeline(ctx, cache_, prefs_, search_budget_, search_);
    active_utility_ = std::move(outcome.resolved_utility);
    results_ = std::move(outcome.results);
    results_.env_steps = ctx.steps;
    results_.seconds = now_seconds() - start + pending_seconds_;
    has_results_ = true;
    search_budget_ = 0;
    pending_steps_ = 0;
    pending_seconds_ = 0.0;
    plan_valid_ = false;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      progress_.phase = JobPhase::done;
      progress_.env_steps = ctx.steps;
      progress_.elapsed_seconds = results_.seconds;
    }
    state_.store(JobState::succeeded);
  } catch (const Error& e) {
    record_failure(e.kind(), e.what());
    throw;
  } catch (const std::bad_alloc&) {
    record_failure(ErrorKind::out_of_memory, "out of memory");
    throw Error(ErrorKind::out_of_memory, "out of memory");
  } catch (const std::exception& e) {
    record_failure(ErrorKind::internal, e.what());
    throw Error(ErrorKind::internal, e.what());
  }
}

void ExtractionJob::record_failure(ErrorKind kind, const std::string& message) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    error_kind_ = kind;
    error_message_ = message;
  }
  state_.store(kind == ErrorKind::canceled ? JobState::canceled : JobState::failed);
}

std::vector<EpisodeTrace> ExtractionJob::trace_candidates(const std::vector<std::size_t>& which,
                                                          std::uint64_t& steps) const {
  require_not_running("trace candidates");
  for (std::size_t i : which) {
    require(i < num_candidates(), ErrorKind::out_of_range,
            [&] { return "candidate " + std::to_string(i) + " does not exist"; });
  }
  require(!uses_env_in_place(), ErrorKind::not_supported,
          "the environment cannot be cloned, so its episodes cannot be traced apart from the job");
  if (which.empty()) return {};
  std::vector<double> z;
  std::vector<const CandidateRoute*> routes;
  const bool composite = cache_.gather(which, z, routes);
  const std::unique_ptr<Environment> env = env_->clone();
  PhaseContext ctx{*policies_, *env, config_, horizon_, nullptr, nullptr};
  RolloutSpec spec = rollout_spec(ctx, 1, horizon_, kEvaluationSeeds);
  spec.record = true;
  const RolloutEngine engine(*policies_, *env, config_.threads, nullptr);
  RolloutReturns out =
      engine.evaluate(z.data(), which.size(), spec, nullptr, composite ? &routes : nullptr);
  steps += out.env_steps;
  return std::move(out.traces);
}

}  // namespace mofb::core

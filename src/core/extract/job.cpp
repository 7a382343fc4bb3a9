#include "core/extract/job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/env/reference_front.h"
#include "core/extract/job_constants.h"
#include "core/pareto/dominance.h"
#include "core/pareto/hypervolume.h"
#include "core/pareto/indicators.h"
#include "core/pareto/weights.h"
#include "core/util/random.h"

namespace mofb::core {
namespace {

using job_detail::kDefaultHorizon;
using job_detail::kEstimationSeeds;
using job_detail::kEvaluationSeeds;
using job_detail::kNone;
using job_detail::kPrescoreSeeds;
using job_detail::now_seconds;

// The default preferences for a number of objectives: 11 evenly spaced weights for two, the
// simplex lattice with 4 divisions otherwise.
PointSet default_weights(std::size_t dim) {
  if (dim == 1) return PointSet(1, {1.0});
  if (dim == 2) return evenly_spaced_weights(11);
  return simplex_lattice(dim, 4);
}

}  // namespace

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
      reward_dim_(env.spec().reward_dim) {
  validate(config_);
  const EnvSpec& spec = env.spec();
  policies_->check_env(spec);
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
  plan_valid_ = false;
  if (objectives.empty()) {
    for (std::size_t j = 0; j < reward_dim_; ++j) objectives.push_back(j);
  }
  for (std::size_t k = 0; k < objectives.size(); ++k) {
    require(objectives[k] < reward_dim_, ErrorKind::out_of_range,
            "objective index " + std::to_string(objectives[k]) + " (position " + std::to_string(k) +
                ") is not below the environment's " + std::to_string(reward_dim_) + " objectives");
    for (std::size_t m = 0; m < k; ++m) {
      require(objectives[m] != objectives[k], ErrorKind::invalid_argument,
              "objective index " + std::to_string(objectives[k]) + " is repeated");
    }
  }
  const bool same_count = objectives.size() == objectives_.size();
  objectives_ = std::move(objectives);
  if (!same_count || weights_.dim != objectives_.size())
    weights_ = default_weights(objectives_.size());
}

void ExtractionJob::set_weights(PointSet weights) {
  require_not_running("set_weights");
  plan_valid_ = false;
  require(weights.dim == objectives_.size(), ErrorKind::out_of_range,
          "the weights have " + std::to_string(weights.dim) + " columns for " +
              std::to_string(objectives_.size()) + " objectives");
  require(!weights.empty(), ErrorKind::out_of_range, "no weights");
  for (std::size_t i = 0; i < weights.size(); ++i) {
    double sum = 0.0;
    for (std::size_t k = 0; k < weights.dim; ++k) {
      const double w = weights.point(i)[k];
      if (!std::isfinite(w) || w < 0.0) {
        throw Error(ErrorKind::invalid_argument,
                    "weights[" + std::to_string(i * weights.dim + k) + "] is " +
                        (std::isfinite(w) ? "negative" : "not finite") + " (weight " +
                        std::to_string(i) + ", objective " + std::to_string(k) + ")");
      }
      sum += w;
    }
    require(sum > 0.0, ErrorKind::invalid_argument,
            "weight " + std::to_string(i) + " is all zeros");
  }
  weights_ = std::move(weights);
}

void ExtractionJob::set_utility(Utility utility) {
  require_not_running("set_utility");
  utility_ = std::move(utility);
}

void ExtractionJob::set_hv_reference(std::vector<double> ref) {
  require_not_running("set_hv_reference");
  for (std::size_t i = 0; i < ref.size(); ++i) {
    require(std::isfinite(ref[i]), ErrorKind::invalid_argument,
            "ref[" + std::to_string(i) + "] is not finite (the hypervolume reference point)");
  }
  hv_reference_ = std::move(ref);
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
    RunContext run{progress, now_seconds()};
    run.steps = pending_steps_;  // what plan / evaluate / import took for this run
    has_results_ = false;
    run_pipeline(run);
    pending_steps_ = 0;
    pending_seconds_ = 0.0;
    plan_valid_ = false;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      progress_.phase = JobPhase::done;
      progress_.env_steps = run.steps;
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

// The pipeline: candidates -> estimates -> selection -> evaluation -> fronts and metrics.
void ExtractionJob::run_pipeline(RunContext& run) {
  utility_.check(objectives_.size());
  require(!weights_.empty(), ErrorKind::bad_state, "no weights");
  const std::vector<std::size_t> embedding_of = build_candidates(run);
  CandidateLists choose_from = estimate_candidates(run, embedding_of);
  // Candidates with equal returns are interchangeable for every weight: a shared list is
  // reduced to one candidate per distinct return (the lowest index, as the tie rule picks).
  if (choose_from.shared) choose_from.lists[0] = distinct_candidates(choose_from.lists[0].size());
  resolve_utility(choose_from.lists, /*prescores=*/false);
  std::vector<std::size_t> selected = select(choose_from);
  evaluate_selected(run, selected);
  results_ = assemble_results(choose_from, std::move(selected));
  if (choose_from.shared) results_.shared_choices = choose_from.lists[0];
  results_.env_steps = run.steps;
  results_.seconds = now_seconds() - run.start + pending_seconds_;
  has_results_ = true;
  search_budget_ = 0;
}

// (i) Candidates: the pool's, the Gaussians and the adaptive search's seeds on the first run;
// the reward embeddings of new weights on every run. Returns each weight's embedding
// candidate (kNone without one).
std::vector<std::size_t> ExtractionJob::build_candidates(RunContext& run) {
  const bool uses_pool = config_.strategy != CandidateStrategy::embedding_only;
  const bool uses_embedding = config_.strategy == CandidateStrategy::pool_plus_embedding ||
                              config_.strategy == CandidateStrategy::embedding_only;
  const bool adaptive = config_.strategy == CandidateStrategy::adaptive;
  if (!pool_built_) {
    report(run.progress, JobPhase::pool, 0, config_.pool.episodes, run.steps, run.start);
    pool_ = collect_pool(*policies_, *env_, config_.pool);
    run.steps += pool_.env_steps;
    total_env_steps_ += pool_.env_steps;
    if (uses_embedding) pool_embeddings_ = embed_transitions(*policies_, pool_);
    if (uses_pool) {
      add_candidates(pool_latents(*policies_, pool_, config_.pool));
      num_pool_candidates_ = num_candidates();
      if (config_.waypoints.max_hop > 0) add_waypoint_candidates(run);
    }
    if (config_.strategy == CandidateStrategy::pool_plus_gaussian || adaptive) {
      add_candidates(gaussian_latents(config_.gaussian_count, policies_->z_dim(), config_.seed));
    }
    pool_built_ = true;
    report(run.progress, JobPhase::pool, config_.pool.episodes, config_.pool.episodes, run.steps,
           run.start);
  }
  std::vector<std::size_t> embedding_of(weights_.size(), kNone);
  if (uses_embedding) ensure_embedding_candidates(embedding_of);
  for (std::size_t w = 0; w < weights_.size(); ++w) {
    require(uses_pool || embedding_of[w] != kNone, ErrorKind::bad_state,
            "weight " + std::to_string(w) +
                " has no candidate: its weighted reward is zero on "
                "every pool transition, so its reward embedding is undefined");
  }
  require(num_candidates() > 0, ErrorKind::bad_state, "the candidate pool is empty");
  return embedding_of;
}

// (ii) Estimates of the candidates the weights choose from (optionally two-stage: every
// candidate prescored at a short horizon, each weight's top k estimated in full), then the
// adaptive search. Returns the lists the selection chooses from.
ExtractionJob::CandidateLists ExtractionJob::estimate_candidates(
    RunContext& run, const std::vector<std::size_t>& embedding_of) {
  CandidateLists choose_from = initial_lists(embedding_of);
  bool prescore = false;
  std::vector<std::size_t> need = first_stage(choose_from, prescore);
  if (prescore) {
    estimate(need, config_.prescore_horizon, true, run.steps, run.progress, JobPhase::prescore,
             run.start);
    choose_from = top_k_by_prescore(choose_from);
    std::vector<bool> wanted(num_candidates(), false);
    for (const auto& c : choose_from.lists) {
      for (std::size_t i : c) wanted[i] = true;
    }
    need.clear();
    for (std::size_t i = 0; i < num_candidates(); ++i) {
      if (wanted[i] && !estimates_[i].full) need.push_back(i);
    }
  }
  estimate(need, horizon_, false, run.steps, run.progress, JobPhase::estimate, run.start);
  // The adaptive search adds candidates around the weights' best; every weight then chooses
  // from all of them.
  if (config_.strategy == CandidateStrategy::adaptive && search_budget_ > run.steps) {
    search(run.steps, run.progress, run.start);
    choose_from = candidate_lists(num_candidates(), embedding_of);
  }
  return choose_from;
}

ExtractionJob::CandidateLists ExtractionJob::initial_lists(
    const std::vector<std::size_t>& embedding_of) const {
  const bool uses_pool = config_.strategy != CandidateStrategy::embedding_only;
  const std::size_t base = uses_pool ? num_candidates() - embedding_candidate_.size() : 0;
  return candidate_lists(base, embedding_of);
}

bool ExtractionJob::two_stage() const {
  return config_.prescore_horizon > 0 && config_.prescore_horizon < horizon_;
}

std::vector<std::size_t> ExtractionJob::first_stage(const CandidateLists& lists,
                                                    bool& prescore) const {
  prescore = two_stage();
  std::vector<bool> wanted(num_candidates(), prescore);
  if (!prescore) {
    for (const auto& c : lists.lists) {
      for (std::size_t i : c) wanted[i] = true;
    }
  }
  std::vector<std::size_t> need;
  for (std::size_t i = 0; i < num_candidates(); ++i) {
    const bool done = prescore ? estimates_[i].prescored : estimates_[i].full;
    if (wanted[i] && !done) need.push_back(i);
  }
  return need;
}

// Each weight's top_k candidates by prescore utility (ties to the lower index), ascending.
ExtractionJob::CandidateLists ExtractionJob::top_k_by_prescore(const CandidateLists& lists) {
  std::vector<std::size_t> all(num_candidates());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  resolve_utility({all}, /*prescores=*/true);
  CandidateLists top;
  top.lists.resize(weights_.size());
  for (std::size_t w = 0; w < weights_.size(); ++w) {
    const std::vector<std::size_t>& c = lists.of(w);
    std::vector<double> score(c.size());
    for (std::size_t k = 0; k < c.size(); ++k) score[k] = utility_of(estimates_[c[k]].prescore, w);
    std::vector<std::size_t> order(c.size());
    for (std::size_t k = 0; k < c.size(); ++k) order[k] = k;
    const std::size_t keep = std::min(config_.top_k, c.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep), order.end(),
                      [&](std::size_t a, std::size_t b) {
                        return score[a] > score[b] || (score[a] == score[b] && c[a] < c[b]);
                      });
    for (std::size_t k = 0; k < keep; ++k) top.lists[w].push_back(c[order[k]]);
    std::sort(top.lists[w].begin(), top.lists[w].end());
  }
  return top;
}

// (iii) Evaluation of the selected candidates with fresh episodes. On a deterministic
// environment a fresh episode of a greedy policy repeats its estimate exactly, so the
// estimate is reused.
void ExtractionJob::evaluate_selected(RunContext& run, const std::vector<std::size_t>& selected) {
  std::vector<std::size_t> need;
  for (std::size_t i : selected) {
    if (!estimates_[i].evaluated && std::find(need.begin(), need.end(), i) == need.end()) {
      need.push_back(i);
    }
  }
  std::sort(need.begin(), need.end());
  if (env_->deterministic()) {
    for (std::size_t i : need) {
      estimates_[i].eval = estimates_[i].undiscounted;
      estimates_[i].eval_discounted = estimates_[i].discounted;
      estimates_[i].evaluated = true;
    }
    return;
  }
  if (need.empty()) return;
  report(run.progress, JobPhase::evaluate, 0, need.size(), run.steps, run.start);
  const RolloutReturns out =
      roll_out(need, config_.eval_episodes, horizon_, kEvaluationSeeds, nullptr, run.steps);
  const auto row = [&](const std::vector<double>& v, std::size_t k) {
    return std::vector<double>(v.begin() + k * reward_dim_, v.begin() + (k + 1) * reward_dim_);
  };
  for (std::size_t k = 0; k < need.size(); ++k) {
    Estimate& e = estimates_[need[k]];
    e.eval = row(out.undiscounted, k);
    e.eval_discounted = row(out.discounted, k);
    e.evaluated = true;
  }
  report(run.progress, JobPhase::evaluate, need.size(), need.size(), run.steps, run.start);
}

// (iv) Fronts and metrics: the selected candidates' evaluations, the archive of every
// estimated candidate, the hypervolume reference and the environment's reference front.
ExtractionJob::Results ExtractionJob::assemble_results(const CandidateLists& choose_from,
                                                       std::vector<std::size_t> selected) const {
  const std::size_t d = policies_->z_dim(), k = objectives_.size();
  Results r;
  r.weights = weights_;
  r.objectives = objectives_;
  r.selected = std::move(selected);
  PointSet selected_all(k), selected_discounted(k);
  for (std::size_t i : r.selected) {
    const Estimate& e = estimates_[i];
    r.latents.insert(r.latents.end(), candidates_.begin() + i * d,
                     candidates_.begin() + (i + 1) * d);
    r.routes.push_back(routes_[i]);
    r.estimated.insert(r.estimated.end(), e.undiscounted.begin(), e.undiscounted.end());
    r.evaluated.insert(r.evaluated.end(), e.eval.begin(), e.eval.end());
    r.evaluated_discounted.insert(r.evaluated_discounted.end(), e.eval_discounted.begin(),
                                  e.eval_discounted.end());
    selected_all.push_back(project(e.eval, objectives_).data());
    selected_discounted.push_back(project(e.eval_discounted, objectives_).data());
  }
  PointSet archive_all(k), archive_discounted(k);
  // With a shared list every candidate is estimated, and its distinct returns are the archive's.
  std::vector<std::size_t> every;
  if (!choose_from.shared) {
    every.resize(num_candidates());
    for (std::size_t i = 0; i < every.size(); ++i) every[i] = i;
  }
  for (std::size_t i : choose_from.shared ? choose_from.lists[0] : every) {
    if (!estimates_[i].full) continue;
    archive_all.push_back(project(estimates_[i].undiscounted, objectives_).data());
    archive_discounted.push_back(project(estimates_[i].discounted, objectives_).data());
  }
  r.hv_reference = hv_reference_for(archive_discounted);
  if (env_->has_reference_front())
    r.reference_front = reference_front(*env_, 1.0, objectives_, true);
  r.selected_front = nondominated(selected_all);
  r.archive_front = nondominated(archive_all);
  r.selected_metrics = metrics(r.selected_front, nondominated(selected_discounted), r);
  r.archive_metrics = metrics(r.archive_front, nondominated(archive_discounted), r);
  return r;
}

// The hypervolume reference point: the caller's, else the environment's, else just below
// every (discounted) archive return.
std::vector<double> ExtractionJob::hv_reference_for(const PointSet& archive_discounted) const {
  std::vector<double> ref = hv_reference_;
  if (ref.empty()) {
    const std::vector<double> env_ref = env_->hypervolume_reference();
    if (env_ref.size() == reward_dim_) {
      ref = project(env_ref, objectives_);
    } else {
      ref.assign(objectives_.size(), std::numeric_limits<double>::infinity());
      for (std::size_t i = 0; i < archive_discounted.size(); ++i) {
        for (std::size_t k = 0; k < objectives_.size(); ++k) {
          ref[k] = std::min(ref[k], archive_discounted.point(i)[k] - 1.0);
        }
      }
    }
  }
  require(ref.size() == objectives_.size(), ErrorKind::out_of_range,
          "the hypervolume reference point has " + std::to_string(ref.size()) + " values for " +
              std::to_string(objectives_.size()) + " objectives");
  return ref;
}

std::size_t ExtractionJob::add_candidates(const std::vector<double>& z,
                                          std::vector<CandidateRoute> routes) {
  const std::size_t first = num_candidates();
  candidates_.insert(candidates_.end(), z.begin(), z.end());
  estimates_.resize(num_candidates());
  routes_.resize(first);
  if (routes.empty()) {
    routes_.resize(num_candidates());
  } else {
    require(routes.size() == num_candidates() - first, ErrorKind::internal,
            "one route per added candidate");
    for (auto& r : routes) routes_.push_back(std::move(r));
  }
  return first;
}

void ExtractionJob::ensure_embedding_candidates(std::vector<std::size_t>& per_weight) {
  const std::size_t d = policies_->z_dim();
  std::vector<double> z(d);
  for (std::size_t w = 0; w < weights_.size(); ++w) {
    // Keyed by the objective indices and the weight, which decide z_r.
    std::vector<double> key(objectives_.begin(), objectives_.end());
    key.insert(key.end(), weights_.point(w), weights_.point(w) + weights_.dim);
    const auto it = embedding_candidate_.find(key);
    if (it != embedding_candidate_.end()) {
      per_weight[w] = it->second;
      continue;
    }
    if (!reward_embedding(pool_, pool_embeddings_, d, objectives_, weights_.point(w), z.data()))
      continue;
    per_weight[w] = add_candidates(z);
    embedding_candidate_.emplace(std::move(key), per_weight[w]);
  }
}

ExtractionJob::CandidateLists ExtractionJob::candidate_lists(
    std::size_t base, const std::vector<std::size_t>& embedding_of) const {
  const bool uses_pool = config_.strategy != CandidateStrategy::embedding_only;
  CandidateLists out;
  std::vector<std::size_t> all;
  if (uses_pool) {
    all.resize(base);
    for (std::size_t i = 0; i < base; ++i) all[i] = i;
  }
  const bool per_weight_embedding = std::any_of(embedding_of.begin(), embedding_of.end(),
                                                [](std::size_t i) { return i != kNone; });
  if (!per_weight_embedding && (config_.subset_size == 0 || all.size() <= config_.subset_size)) {
    out.shared = true;
    out.lists.push_back(std::move(all));
    return out;
  }
  out.lists.resize(weights_.size());
  for (std::size_t w = 0; w < weights_.size(); ++w) {
    std::vector<std::size_t>& c = out.lists[w];
    c = all;
    if (embedding_of[w] != kNone) c.push_back(embedding_of[w]);
    if (config_.subset_size == 0 || c.size() <= config_.subset_size) continue;
    // A partial Fisher-Yates shuffle: the first subset_size entries become a uniform subset.
    RandomStream stream(config_.seed, kPurposeSelectionSubset, w);
    for (std::size_t k = 0; k < config_.subset_size; ++k) {
      std::swap(c[k], c[k + stream.below(c.size() - k)]);
    }
    c.resize(config_.subset_size);
    std::sort(c.begin(), c.end());
  }
  return out;
}

const std::vector<std::size_t>& ExtractionJob::distinct_candidates(std::size_t n) {
  DistinctCache& cache = distinct_cache_;
  if (cache.objectives == objectives_ && cache.candidates == n) return cache.representatives;
  const std::size_t dim = objectives_.size();
  auto value = [&](std::size_t i, std::size_t k) {
    return k < dim ? estimates_[i].undiscounted[objectives_[k]]
                   : estimates_[i].discounted[objectives_[k - dim]];
  };
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n; ++i) {
    if (estimates_[i].full) order.push_back(i);
  }
  auto same = [&](std::size_t a, std::size_t b) {
    for (std::size_t k = 0; k < 2 * dim; ++k) {
      if (value(a, k) != value(b, k)) return false;
    }
    return true;
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    for (std::size_t k = 0; k < 2 * dim; ++k) {
      const double x = value(a, k), y = value(b, k);
      if (x != y) return x < y;
    }
    return a < b;  // the lowest index first within a group
  });
  cache.representatives.clear();
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k == 0 || !same(order[k - 1], order[k])) cache.representatives.push_back(order[k]);
  }
  std::sort(cache.representatives.begin(), cache.representatives.end());
  cache.objectives = objectives_;
  cache.candidates = n;
  return cache.representatives;
}

std::vector<std::size_t> ExtractionJob::select(const CandidateLists& choose_from) const {
  // Near ties: utilities within this fraction of the best (or of 1, if the best is smaller)
  // are ties, so that rounding in a utility's arithmetic does not pick a dominated candidate.
  constexpr double kTieTolerance = 1e-9;
  const std::size_t dim = objectives_.size();
  // The archive's non-dominated returns, built on the first tie.
  bool have_front = false;
  PointSet front(dim);
  auto nondominated_candidate = [&](std::size_t i) {
    if (!have_front) {
      PointSet all(dim);
      for (std::size_t c = 0; c < num_candidates(); ++c) {
        if (estimates_[c].full) all.push_back(project(selection_returns(c), objectives_).data());
      }
      front = nondominated(all);
      have_front = true;
    }
    const std::vector<double> p = project(selection_returns(i), objectives_);
    for (std::size_t f = 0; f < front.size(); ++f) {
      if (dominates(front.point(f), p.data(), dim)) return false;
    }
    return true;
  };
  std::vector<std::size_t> selected;
  std::vector<double> value;
  for (std::size_t w = 0; w < weights_.size(); ++w) {
    const std::vector<std::size_t>& c = choose_from.of(w);
    value.resize(c.size());
    double best_value = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < c.size(); ++k) {
      value[k] = utility_of(selection_returns(c[k]), w);
      best_value = std::max(best_value, value[k]);
    }
    const double tie = best_value - kTieTolerance * std::max(1.0, std::abs(best_value));
    std::size_t best = kNone, ties = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (value[k] < tie) continue;
      if (best == kNone) best = c[k];
      ++ties;
    }
    if (ties > 1) {
      for (std::size_t k = 0; k < c.size(); ++k) {
        if (value[k] >= tie && nondominated_candidate(c[k])) {
          best = c[k];
          break;
        }
      }
    }
    selected.push_back(best);
  }
  return selected;
}

RolloutReturns ExtractionJob::roll_out(const std::vector<std::size_t>& which, std::size_t episodes,
                                       std::uint64_t horizon, std::uint64_t seeds,
                                       const RolloutProgressFn& progress, std::uint64_t& steps,
                                       std::size_t chunk_size) {
  std::vector<double> z;
  std::vector<const CandidateRoute*> routes;
  const bool composite = gather_candidates(which, z, routes);
  const RolloutEngine engine(*policies_, *env_, config_.threads, &cancel_, chunk_size);
  RolloutReturns out =
      engine.evaluate(z.data(), which.size(), rollout_spec(episodes, horizon, seeds), progress,
                      composite ? &routes : nullptr);
  steps += out.env_steps;
  total_env_steps_ += out.env_steps;
  return out;
}

bool ExtractionJob::gather_candidates(const std::vector<std::size_t>& which, std::vector<double>& z,
                                      std::vector<const CandidateRoute*>& routes) const {
  const std::size_t d = policies_->z_dim();
  z.resize(which.size() * d);
  routes.assign(which.size(), nullptr);
  bool composite = false;
  for (std::size_t k = 0; k < which.size(); ++k) {
    std::copy_n(candidates_.data() + which[k] * d, d, z.data() + k * d);
    if (routes_[which[k]].empty()) continue;
    routes[k] = &routes_[which[k]];
    composite = true;
  }
  return composite;
}

RolloutSpec ExtractionJob::rollout_spec(std::size_t episodes, std::uint64_t horizon,
                                        std::uint64_t seeds) const {
  RolloutSpec spec;
  spec.episodes = episodes;
  spec.horizon = horizon;
  spec.gamma = config_.gamma;
  spec.seed = config_.seed;
  spec.seed_purpose_index = seeds;
  spec.waypoint_radius = config_.waypoints.radius;
  return spec;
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
  const bool composite = gather_candidates(which, z, routes);
  const std::unique_ptr<Environment> env = env_->clone();
  RolloutSpec spec = rollout_spec(1, horizon_, kEvaluationSeeds);
  spec.record = true;
  const RolloutEngine engine(*policies_, *env, config_.threads, nullptr);
  RolloutReturns out =
      engine.evaluate(z.data(), which.size(), spec, nullptr, composite ? &routes : nullptr);
  steps += out.env_steps;
  return std::move(out.traces);
}

void ExtractionJob::estimate(const std::vector<std::size_t>& which, std::uint64_t horizon,
                             bool prescore, std::uint64_t& steps, const ProgressFn& progress,
                             JobPhase phase, double start, std::size_t chunk_size) {
  if (which.empty()) return;
  report(progress, phase, 0, which.size(), steps, start);
  const std::uint64_t before = steps;
  const RolloutReturns out = roll_out(
      which, config_.episodes_per_candidate, horizon, prescore ? kPrescoreSeeds : kEstimationSeeds,
      [&](std::size_t done, std::uint64_t so_far) {
        report(progress, phase, done, which.size(), before + so_far, start);
        return true;
      },
      steps, chunk_size);
  for (std::size_t k = 0; k < which.size(); ++k) {
    store_estimate(which[k], prescore, out.undiscounted.data() + k * reward_dim_,
                   out.discounted.data() + k * reward_dim_, out.candidate_steps[k]);
  }
}

void ExtractionJob::store_estimate(std::size_t i, bool prescore, const double* undiscounted,
                                   const double* discounted, std::uint64_t steps) {
  Estimate& e = estimates_[i];
  if (prescore) {
    e.prescore.assign(undiscounted, undiscounted + reward_dim_);
    e.prescore_steps = steps;
    e.prescored = true;
  } else {
    e.undiscounted.assign(undiscounted, undiscounted + reward_dim_);
    e.discounted.assign(discounted, discounted + reward_dim_);
    e.steps = steps;
    e.full = true;
  }
}

// A Chebyshev utility without a reference point is normalised over the candidates the weights
// choose from (Utility::resolved): by default over the non-dominated ones among their distinct
// estimates, so that dominated candidates (a policy that never reaches a treasure, a long
// detour) do not stretch the scales and shift every weight's direction; with
// ChebyshevNormalisation::all_candidates over all of them.
void ExtractionJob::resolve_utility(const std::vector<std::vector<std::size_t>>& choose_from,
                                    bool prescores) {
  const std::size_t dim = objectives_.size();
  // Every weight usually chooses from the same pool: each candidate counts once.
  std::vector<char> chosen(num_candidates(), 0);
  for (const auto& c : choose_from) {
    for (std::size_t i : c) chosen[i] = 1;
  }
  PointSet returns(dim);
  std::vector<double> p(dim);
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    if (!chosen[i]) continue;
    const std::vector<double>& r = prescores ? estimates_[i].prescore : selection_returns(i);
    for (std::size_t k = 0; k < dim; ++k) p[k] = r[objectives_[k]];
    returns.push_back(p.data());
  }
  std::vector<double> best, worst;
  normalisation_bounds(returns, config_.normalisation, best, worst);
  active_utility_ = utility_.resolved(best, worst);
}

double ExtractionJob::utility_of(const std::vector<double>& returns, std::size_t weight) const {
  double projected[64];
  std::vector<double> heap;
  double* p = projected;
  if (objectives_.size() > 64) {
    heap.resize(objectives_.size());
    p = heap.data();
  }
  for (std::size_t k = 0; k < objectives_.size(); ++k) p[k] = returns[objectives_[k]];
  return active_utility_(p, weights_.point(weight), objectives_.size());
}

FrontMetrics ExtractionJob::metrics(const PointSet& front, const PointSet& discounted,
                                    const Results& r) const {
  FrontMetrics m;
  m.points = front.size();
  m.hypervolume = hypervolume(discounted, r.hv_reference);
  m.eum = front.empty() ? 0.0 : expected_utility(front, weights_);
  m.sparsity = sparsity(front);
  m.igd = m.igd_plus = m.mul = std::numeric_limits<double>::quiet_NaN();
  if (env_->has_reference_front()) {
    const PointSet& reference = r.reference_front;
    m.has_reference = true;
    m.reference_size = reference.size();
    m.recovered = recovered_count(front, reference, config_.tolerance);
    m.igd = igd(front, reference);
    m.igd_plus = igd_plus(front, reference);
    if (!front.empty()) m.mul = maximum_utility_loss(front, reference, weights_);
  }
  return m;
}

}  // namespace mofb::core

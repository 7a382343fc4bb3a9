// Sharding of an extraction job (docs/scaling.md): the first estimation stage planned so that
// processes can split it, roll out their ranges, and merge the returns into one cache.
//
// Bit-identical merges rest on two facts. A candidate's rollouts depend only on its latent,
// the agent, the environment and the stage's seeds (common random numbers: every candidate's
// episode e starts from the same reset seed), never on which process runs it. And the batched
// products round the same only for the same chunks, so ranges are made of the chunks a single
// process would step: the plan's chunk size comes from the whole plan's length.
#include <cmath>
#include <string>

#include "core/extract/job.h"
#include "core/extract/job_constants.h"

namespace mofb::core {
namespace {

// The largest count of env steps a double holds exactly.
constexpr double kMaxExactSteps = 9007199254740992.0;  // 2^53

std::string range_text(std::size_t first, std::size_t count) {
  return "[" + std::to_string(first) + ", " + std::to_string(first + count) + ")";
}

}  // namespace

const ExtractionJob::ShardPlan& ExtractionJob::plan(const ProgressFn& progress) {
  require_not_running("plan");
  prefs_.utility.check(prefs_.objectives.size());
  require(!prefs_.weights.empty(), ErrorKind::bad_state, "no weights");
  const double start = job_detail::now_seconds();
  PhaseContext ctx = context(progress, start);
  const std::vector<std::size_t> embedding_of = build_candidates(ctx, cache_, prefs_);
  pending_steps_ += ctx.steps;
  ShardPlan next;
  next.candidates = first_stage(cache_, initial_lists(cache_, prefs_, config_, embedding_of),
                                two_stage(config_, horizon_), next.prescore);
  next.horizon = next.prescore ? config_.prescore_horizon : horizon_;
  const RolloutEngine engine(*policies_, *env_, config_.threads, &cancel_);
  next.chunk_size = engine.chunk_size(next.candidates.size());
  plan_ = std::move(next);
  plan_valid_ = true;
  pending_seconds_ += job_detail::now_seconds() - start;
  return plan_;
}

std::pair<std::size_t, std::size_t> ExtractionJob::shard_range(std::size_t shard,
                                                               std::size_t num_shards) const {
  require(plan_valid_, ErrorKind::bad_state,
          "no plan: call plan() after the last change of preferences and run");
  require(num_shards >= 1, ErrorKind::invalid_argument, "num_shards must be at least 1");
  require(
      shard < num_shards, ErrorKind::out_of_range,
      "shard " + std::to_string(shard) + " is not below num_shards " + std::to_string(num_shards));
  const std::size_t n = plan_.candidates.size(), size = plan_.chunk_size;
  const std::size_t chunks = (n + size - 1) / size;
  // The first chunks % num_shards shards get one chunk more.
  const std::size_t base = chunks / num_shards, extra = chunks % num_shards;
  const std::size_t first_chunk = shard * base + std::min(shard, extra);
  const std::size_t own_chunks = base + (shard < extra ? 1 : 0);
  const std::size_t first = std::min(n, first_chunk * size);
  const std::size_t end = std::min(n, (first_chunk + own_chunks) * size);
  return {first, end - first};
}

void ExtractionJob::require_plan(std::size_t first, std::size_t count, const char* what) const {
  require(plan_valid_, ErrorKind::bad_state,
          std::string(what) +
              " needs a plan: call plan() after the last change of preferences and run");
  const std::size_t n = plan_.candidates.size();
  require(first <= n && count <= n - first, ErrorKind::out_of_range,
          "the range " + range_text(first, count) + " is outside the plan's " + std::to_string(n) +
              " candidates");
}

void ExtractionJob::evaluate_planned(std::size_t first, std::size_t count,
                                     const ProgressFn& progress) {
  require_not_running("evaluate_planned");
  require_plan(first, count, "evaluate_planned");
  const std::size_t n = plan_.candidates.size(), size = plan_.chunk_size;
  require(first % size == 0 && (count % size == 0 || first + count == n), ErrorKind::out_of_range,
          "the range " + range_text(first, count) + " does not consist of whole chunks of " +
              std::to_string(size) +
              " candidates (or end at the plan's end): its returns could round differently "
              "from one process's (use shard_range)");
  const std::vector<std::size_t> which(
      plan_.candidates.begin() + static_cast<std::ptrdiff_t>(first),
      plan_.candidates.begin() + static_cast<std::ptrdiff_t>(first + count));
  if (which.empty()) return;
  cancel_.store(false);
  const double start = job_detail::now_seconds();
  // The single process's rollouts of these candidates, in its chunks; the steps count in the
  // next run.
  PhaseContext ctx = context(progress, start);
  ctx.steps = pending_steps_;
  estimate(ctx, cache_, which, plan_.horizon, plan_.prescore,
           plan_.prescore ? JobPhase::prescore : JobPhase::estimate, size);
  pending_steps_ = ctx.steps;
  pending_seconds_ += job_detail::now_seconds() - start;
}

void ExtractionJob::planned_latents(std::size_t first, std::size_t count, double* out) const {
  require_not_running("planned_latents");
  require_plan(first, count, "planned_latents");
  const std::size_t d = cache_.z_dim();
  for (std::size_t r = 0; r < count; ++r) {
    std::copy_n(cache_.latent(plan_.candidates[first + r]), d, out + r * d);
  }
}

void ExtractionJob::export_planned(std::size_t first, std::size_t count, double* out) const {
  require_not_running("export_planned");
  require_plan(first, count, "export_planned");
  const std::size_t k = reward_dim_, stride = values_per_candidate();
  for (std::size_t r = 0; r < count; ++r) {
    const std::size_t i = plan_.candidates[first + r];
    const CandidateEstimate& e = cache_.estimate(i);
    const bool has = plan_.prescore ? e.prescored : e.full;
    require(has, ErrorKind::bad_state,
            "planned candidate " + std::to_string(first + r) + " (job candidate " +
                std::to_string(i) + ") has not been evaluated or imported here");
    double* row = out + r * stride;
    if (plan_.prescore) {
      std::copy(e.prescore.begin(), e.prescore.end(), row);
      std::fill(row + k, row + 2 * k, 0.0);
    } else {
      std::copy(e.undiscounted.begin(), e.undiscounted.end(), row);
      std::copy(e.discounted.begin(), e.discounted.end(), row + k);
    }
    row[2 * k] = static_cast<double>(plan_.prescore ? e.prescore_steps : e.steps);
  }
}

void ExtractionJob::import_planned(std::size_t first, std::size_t count, const double* values) {
  require_not_running("import_planned");
  require_plan(first, count, "import_planned");
  const std::size_t k = reward_dim_, stride = values_per_candidate();
  // Every value first, so that a bad array changes nothing.
  for (std::size_t v = 0; v < count * stride; ++v) {
    require(std::isfinite(values[v]), ErrorKind::invalid_argument,
            "values[" + std::to_string(v) + "] is not finite");
    if (v % stride == 2 * k) {
      require(values[v] >= 0 && values[v] <= kMaxExactSteps && values[v] == std::floor(values[v]),
              ErrorKind::invalid_argument,
              "values[" + std::to_string(v) + "] = " + std::to_string(values[v]) +
                  " is not a count of env steps");
    }
  }
  std::vector<double> mine(stride);
  for (std::size_t r = 0; r < count; ++r) {
    const std::size_t i = plan_.candidates[first + r];
    const CandidateEstimate& e = cache_.estimate(i);
    if (!(plan_.prescore ? e.prescored : e.full)) continue;
    export_planned(first + r, 1, mine.data());
    require(std::equal(mine.begin(), mine.end(), values + r * stride), ErrorKind::invalid_argument,
            "the values of planned candidate " + std::to_string(first + r) +
                " differ from this job's own: the processes do not run the same extraction "
                "(agent, environment, options, preferences) on the same kind of CPU");
  }
  for (std::size_t r = 0; r < count; ++r) {
    const std::size_t i = plan_.candidates[first + r];
    const CandidateEstimate& e = cache_.estimate(i);
    if (plan_.prescore ? e.prescored : e.full) continue;
    const double* row = values + r * stride;
    const auto steps = static_cast<std::uint64_t>(row[2 * k]);
    cache_.store_estimate(i, plan_.prescore, row, row + k, steps);
    pending_steps_ += steps;
    cache_.count_env_steps(steps);
  }
}

}  // namespace mofb::core

#include "core/extract/rollouts.h"

#include <algorithm>
#include <memory>

#include "core/util/error.h"
#include "core/util/parallel.h"
#include "core/util/random.h"

namespace mofb::core {
namespace {

// Chunks per wave: how often progress is reported and cancellation asked for.
constexpr std::size_t kChunksPerWave = 8;

}  // namespace

std::size_t chunk_size_for(std::size_t count) {
  return std::clamp<std::size_t>((count + 7) / 8, 32, 256);
}

RolloutEngine::RolloutEngine(const LatentPolicies& policies, Environment& prototype, int threads,
                             const std::atomic<bool>* cancel, std::size_t chunk_size)
    : policies_(policies),
      prototype_(prototype),
      threads_(threads < 1 ? 1 : threads),
      cancel_(cancel),
      chunk_size_(chunk_size) {
  try {
    (void)prototype_.clone();
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::not_supported) throw;
    clonable_ = false;
  }
}

void RolloutEngine::run_chunk(const double* z, const std::vector<const CandidateRoute*>* routes,
                              std::size_t first, std::size_t count, const RolloutSpec& spec,
                              const std::vector<std::uint64_t>& episode_seeds, RolloutReturns& out,
                              std::uint64_t& steps) const {
  const EnvSpec& env_spec = prototype_.spec();
  const std::size_t obs_dim = env_spec.obs_dim, reward_dim = env_spec.reward_dim;
  const std::size_t d = policies_.z_dim(), action_dim = policies_.action_dim();
  std::vector<std::unique_ptr<Environment>> copies;
  std::vector<Environment*> envs(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (clonable_) {
      copies.push_back(prototype_.clone());
      envs[i] = copies.back().get();
    } else {
      envs[i] = &prototype_;  // count == 1 here
    }
  }
  std::vector<double> obs(count * obs_dim), latents(count * d);
  std::vector<double> sum(count * reward_dim, 0.0), discounted_sum(count * reward_dim, 0.0);
  std::vector<std::size_t> active;
  std::vector<int> actions(count);
  std::vector<double> continuous_actions(count * action_dim);
  const std::unique_ptr<LatentPolicies::Workspace> work = policies_.workspace();
  std::vector<double> batch_obs(count * obs_dim), batch_z(count * d);
  // The active environments of a step, stepped in one call (a user environment's batched
  // callback when it has one): their actions, next observations, rewards and outcomes.
  std::vector<Environment*> stepping(count);
  std::vector<std::int32_t> step_actions(count);
  std::vector<double> step_rewards(count * reward_dim);
  std::vector<StepOutcome> outcomes(count);
  std::vector<std::uint64_t> seeds(count);
  // Composite candidates: each one's route, the hop it is on and the steps taken on it.
  std::vector<const CandidateRoute*> route(count, nullptr);
  for (std::size_t i = 0; routes != nullptr && i < count; ++i) {
    const CandidateRoute* r = (*routes)[first + i];
    if (r != nullptr && !r->empty()) route[i] = r;
  }
  std::vector<std::size_t> hop(count, 0);
  std::vector<std::uint64_t> hop_steps(count, 0);
  for (std::size_t i = 0; i < count; ++i)
    out.missed_hop[first + i] = route[i] != nullptr ? route[i]->hops() : 0;
  // The first episode's first hop that ended without entering its waypoint.
  auto missed = [&](std::size_t i, std::size_t e) {
    if (e == 0) out.missed_hop[first + i] = std::min(out.missed_hop[first + i], hop[i]);
  };
  auto latent_of = [&](std::size_t i) {
    const CandidateRoute* r = route[i];
    return r != nullptr && hop[i] < r->hops() ? r->latents.data() + hop[i] * d
                                              : z + (first + i) * d;
  };
  // The first episode's trace of candidate i, with spec.record.
  auto trace_position = [&](std::size_t i) {
    int row = 0, col = 0;
    if (envs[i]->layout_position(row, col)) {
      out.traces[first + i].positions.push_back(row);
      out.traces[first + i].positions.push_back(col);
    }
  };
  for (std::size_t e = 0; e < spec.episodes; ++e) {
    active.clear();
    std::fill(hop.begin(), hop.end(), 0);
    std::fill(hop_steps.begin(), hop_steps.end(), 0);
    std::fill(seeds.begin(), seeds.end(), episode_seeds[e]);
    Environment::reset_many(envs.data(), count, seeds.data(), obs.data());
    for (std::size_t i = 0; i < count; ++i) active.push_back(i);
    const bool record = spec.record && e == 0;
    for (std::size_t i = 0; record && i < count; ++i) trace_position(i);
    double discount = 1.0;
    for (std::uint64_t t = 0; t < spec.horizon && !active.empty(); ++t) {
      if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) {
        throw Error(ErrorKind::canceled, "the extraction job was cancelled");
      }
      const std::size_t k = active.size();
      for (std::size_t r = 0; r < k; ++r) {
        const std::size_t i = active[r];
        std::copy_n(obs.data() + i * obs_dim, obs_dim, batch_obs.data() + r * obs_dim);
        std::copy_n(latent_of(i), d, batch_z.data() + r * d);
      }
      policies_.act(batch_obs.data(), batch_z.data(), k, actions.data(), continuous_actions.data(),
                    *work);
      for (std::size_t r = 0; r < k; ++r) {
        stepping[r] = envs[active[r]];
        step_actions[r] = actions[r];
      }
      // batch_obs is free again: it receives the next observations, row r for active[r].
      if (action_dim != 0) {
        Environment::step_many_continuous(stepping.data(), k, continuous_actions.data(),
                                          batch_obs.data(), step_rewards.data(), outcomes.data());
      } else {
        Environment::step_many(stepping.data(), k, step_actions.data(), batch_obs.data(),
                               step_rewards.data(), outcomes.data());
      }
      std::size_t kept = 0;
      for (std::size_t r = 0; r < k; ++r) {
        const std::size_t i = active[r];
        std::copy_n(batch_obs.data() + r * obs_dim, obs_dim, obs.data() + i * obs_dim);
        const double* reward = step_rewards.data() + r * reward_dim;
        for (std::size_t j = 0; j < reward_dim; ++j) {
          sum[i * reward_dim + j] += reward[j];
          discounted_sum[i * reward_dim + j] += discount * reward[j];
        }
        ++out.candidate_steps[first + i];
        if (record) {
          out.traces[first + i].rewards.insert(out.traces[first + i].rewards.end(), reward,
                                               reward + reward_dim);
          trace_position(i);
        }
        if (const CandidateRoute* route_i = route[i];
            route_i != nullptr && hop[i] < route_i->hops()) {
          // The hop ends on entering its waypoint or when its budget is spent.
          ++hop_steps[i];
          const bool entered = enters_waypoint(obs.data() + i * obs_dim,
                                               route_i->waypoints.data() + hop[i] * obs_dim,
                                               obs_dim, spec.waypoint_radius);
          if (entered || hop_steps[i] >= route_i->budgets[hop[i]]) {
            if (!entered) missed(i, e);
            ++hop[i];
            hop_steps[i] = 0;
          }
        }
        if (!(outcomes[r].terminated || outcomes[r].truncated)) {
          active[kept++] = i;
        } else if (route[i] != nullptr && hop[i] < route[i]->hops()) {
          missed(i, e);  // the episode ended on the way to a waypoint
        }
      }
      steps += k;
      active.resize(kept);
      discount *= spec.gamma;
    }
    for (std::size_t i : active)  // the horizon came first
      if (route[i] != nullptr && hop[i] < route[i]->hops()) missed(i, e);
  }
  const double scale = 1.0 / static_cast<double>(spec.episodes);
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t j = 0; j < reward_dim; ++j) {
      out.undiscounted[(first + i) * reward_dim + j] = sum[i * reward_dim + j] * scale;
      out.discounted[(first + i) * reward_dim + j] = discounted_sum[i * reward_dim + j] * scale;
    }
  }
}

std::size_t RolloutEngine::chunk_size(std::size_t count) const {
  return !clonable_ ? 1 : chunk_size_ != 0 ? chunk_size_ : chunk_size_for(count);
}

RolloutReturns RolloutEngine::evaluate(const double* z, std::size_t count, const RolloutSpec& spec,
                                       const RolloutProgressFn& progress,
                                       const std::vector<const CandidateRoute*>* routes) const {
  require(spec.episodes >= 1 && spec.horizon >= 1, ErrorKind::invalid_argument,
          "rollouts need at least one episode and a horizon of at least one step");
  require(routes == nullptr || routes->size() == count, ErrorKind::invalid_argument,
          "rollouts need one route entry per candidate");
  RolloutReturns out;
  out.reward_dim = prototype_.spec().reward_dim;
  out.undiscounted.assign(count * out.reward_dim, 0.0);
  out.discounted.assign(count * out.reward_dim, 0.0);
  out.candidate_steps.assign(count, 0);
  out.missed_hop.assign(count, 0);
  if (spec.record) out.traces.resize(count);
  std::vector<std::uint64_t> episode_seeds(spec.episodes);
  RandomStream seeds(spec.seed, kPurposeEpisodeSeed, spec.seed_purpose_index);
  for (auto& s : episode_seeds) s = seeds.next_u64();

  const std::size_t per_chunk = chunk_size(count);
  const std::size_t chunks = (count + per_chunk - 1) / per_chunk;
  std::vector<std::uint64_t> chunk_steps(chunks, 0);
  const ScopedParallelism parallel(clonable_ ? threads_ : 1);
  for (std::size_t wave = 0; wave < chunks; wave += kChunksPerWave) {
    const std::size_t wave_chunks = std::min(kChunksPerWave, chunks - wave);
    run_chunks(static_cast<int>(wave_chunks), [&](int c) {
      const std::size_t chunk = wave + static_cast<std::size_t>(c);
      const std::size_t first = chunk * per_chunk;
      run_chunk(z, routes, first, std::min(per_chunk, count - first), spec, episode_seeds, out,
                chunk_steps[chunk]);
    });
    const std::size_t done = std::min(count, (wave + wave_chunks) * per_chunk);
    std::uint64_t steps_so_far = 0;
    for (std::size_t c = 0; c < wave + wave_chunks; ++c) steps_so_far += chunk_steps[c];
    if (progress && !progress(done, steps_so_far)) {
      throw Error(ErrorKind::canceled, "the extraction job was cancelled by its progress callback");
    }
  }
  for (std::uint64_t s : chunk_steps) out.env_steps += s;
  return out;
}

}  // namespace mofb::core

#include "core/extract/rollout_chunk.h"

#include <algorithm>

#include "core/util/error.h"

namespace mofb::core {

ChunkRollout::ChunkRollout(const LatentPolicies& policies, Environment& prototype, bool clonable,
                           const double* z, const std::vector<const CandidateRoute*>* routes,
                           std::size_t first, std::size_t count, const RolloutSpec& spec,
                           RolloutReturns& out)
    : policies_(policies),
      spec_(spec),
      out_(out),
      z_(z),
      first_(first),
      count_(count),
      obs_dim_(prototype.spec().obs_dim),
      reward_dim_(prototype.spec().reward_dim),
      d_(policies.z_dim()),
      action_dim_(policies.action_dim()),
      envs_(count),
      obs_(count * obs_dim_),
      sum_(count * reward_dim_, 0.0),
      discounted_sum_(count * reward_dim_, 0.0),
      work_(policies.workspace()),
      batch_obs_(count * obs_dim_),
      batch_z_(count * d_),
      continuous_actions_(count * action_dim_),
      step_rewards_(count * reward_dim_),
      actions_(count),
      stepping_(count),
      step_actions_(count),
      outcomes_(count),
      route_(count, nullptr),
      hop_(count, 0),
      hop_steps_(count, 0) {
  for (std::size_t i = 0; i < count; ++i) {
    if (clonable) {
      copies_.push_back(prototype.clone());
      envs_[i] = copies_.back().get();
    } else {
      envs_[i] = &prototype;  // count == 1 here
    }
  }
  for (std::size_t i = 0; routes != nullptr && i < count; ++i) {
    const CandidateRoute* r = (*routes)[first + i];
    if (r != nullptr && !r->empty()) route_[i] = r;
  }
  for (std::size_t i = 0; i < count; ++i)
    out_.missed_hop[first + i] = route_[i] != nullptr ? route_[i]->hops() : 0;
}

void ChunkRollout::missed(std::size_t i, std::size_t e) {
  if (e == 0) out_.missed_hop[first_ + i] = std::min(out_.missed_hop[first_ + i], hop_[i]);
}

const double* ChunkRollout::latent_of(std::size_t i) const {
  return on_route(i) ? route_[i]->latents.data() + hop_[i] * d_ : z_ + (first_ + i) * d_;
}

void ChunkRollout::trace_position(std::size_t i) {
  int row = 0, col = 0;
  if (envs_[i]->layout_position(row, col)) {
    out_.traces[first_ + i].positions.push_back(row);
    out_.traces[first_ + i].positions.push_back(col);
  }
}

void ChunkRollout::start_episode(std::uint64_t seed, bool record) {
  active_.clear();
  std::fill(hop_.begin(), hop_.end(), 0);
  std::fill(hop_steps_.begin(), hop_steps_.end(), 0);
  const std::vector<std::uint64_t> seeds(count_, seed);
  Environment::reset_many(envs_.data(), count_, seeds.data(), obs_.data());
  for (std::size_t i = 0; i < count_; ++i) active_.push_back(i);
  for (std::size_t i = 0; record && i < count_; ++i) trace_position(i);
}

void ChunkRollout::run_episode(std::size_t e, std::uint64_t seed, const std::atomic<bool>* cancel,
                               std::uint64_t& steps) {
  const bool record = spec_.record && e == 0;
  start_episode(seed, record);
  double discount = 1.0;
  for (std::uint64_t t = 0; t < spec_.horizon && !active_.empty(); ++t) {
    if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
      throw Error(ErrorKind::canceled, "the extraction job was cancelled");
    }
    const std::size_t k = active_.size();
    step_active(e, record, discount);
    steps += k;
    discount *= spec_.gamma;
  }
  for (std::size_t i : active_)  // the horizon came first
    if (on_route(i)) missed(i, e);
}

void ChunkRollout::step_active(std::size_t e, bool record, double discount) {
  const std::size_t k = active_.size();
  for (std::size_t r = 0; r < k; ++r) {
    const std::size_t i = active_[r];
    std::copy_n(obs_.data() + i * obs_dim_, obs_dim_, batch_obs_.data() + r * obs_dim_);
    std::copy_n(latent_of(i), d_, batch_z_.data() + r * d_);
  }
  policies_.act(batch_obs_.data(), batch_z_.data(), k, actions_.data(), continuous_actions_.data(),
                *work_);
  for (std::size_t r = 0; r < k; ++r) {
    stepping_[r] = envs_[active_[r]];
    step_actions_[r] = actions_[r];
  }
  // batch_obs_ is free again: it receives the next observations, row r for active_[r].
  if (action_dim_ != 0) {
    Environment::step_many_continuous(stepping_.data(), k, continuous_actions_.data(),
                                      batch_obs_.data(), step_rewards_.data(), outcomes_.data());
  } else {
    Environment::step_many(stepping_.data(), k, step_actions_.data(), batch_obs_.data(),
                           step_rewards_.data(), outcomes_.data());
  }
  std::size_t kept = 0;
  for (std::size_t r = 0; r < k; ++r) {
    const std::size_t i = active_[r];
    std::copy_n(batch_obs_.data() + r * obs_dim_, obs_dim_, obs_.data() + i * obs_dim_);
    const double* reward = step_rewards_.data() + r * reward_dim_;
    for (std::size_t j = 0; j < reward_dim_; ++j) {
      sum_[i * reward_dim_ + j] += reward[j];
      discounted_sum_[i * reward_dim_ + j] += discount * reward[j];
    }
    ++out_.candidate_steps[first_ + i];
    if (record) {
      std::vector<double>& rewards = out_.traces[first_ + i].rewards;
      rewards.insert(rewards.end(), reward, reward + reward_dim_);
      trace_position(i);
    }
    if (on_route(i)) follow_route(i, e);
    if (!(outcomes_[r].terminated || outcomes_[r].truncated)) {
      active_[kept++] = i;
    } else if (on_route(i)) {
      missed(i, e);  // the episode ended on the way to a waypoint
    }
  }
  active_.resize(kept);
}

void ChunkRollout::follow_route(std::size_t i, std::size_t e) {
  const CandidateRoute& route = *route_[i];
  ++hop_steps_[i];
  const bool entered =
      enters_waypoint(obs_.data() + i * obs_dim_, route.waypoints.data() + hop_[i] * obs_dim_,
                      obs_dim_, spec_.waypoint_radius);
  if (entered || hop_steps_[i] >= route.budgets[hop_[i]]) {
    if (!entered) missed(i, e);
    ++hop_[i];
    hop_steps_[i] = 0;
  }
}

void ChunkRollout::write_means(std::size_t episodes) {
  const double scale = 1.0 / static_cast<double>(episodes);
  for (std::size_t i = 0; i < count_; ++i) {
    for (std::size_t j = 0; j < reward_dim_; ++j) {
      out_.undiscounted[(first_ + i) * reward_dim_ + j] = sum_[i * reward_dim_ + j] * scale;
      out_.discounted[(first_ + i) * reward_dim_ + j] =
          discounted_sum_[i * reward_dim_ + j] * scale;
    }
  }
}

}  // namespace mofb::core

// Online data collection: the agent acting in an environment (alone, or in lanes of copies
// stepped in lockstep) and feeding its replay buffer, with the updates collection is due.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "core/fb/fb_agent.h"
#include "core/fb/training_support.h"
#include "core/util/error.h"

namespace mofb::core {

using detail::ComputeScope;
using detail::LossMean;
using detail::ProgressReporter;

void FbAgent::remember_distinct(const double* obs) {
  // Bounded so that continuous observation spaces (every observation distinct) cannot grow
  // it without limit; past the bound the set stays a sample of the early observations.
  constexpr std::size_t kMaxDistinct = 1 << 18;
  std::string key(reinterpret_cast<const char*>(obs), arch_.obs_dim * sizeof(double));
  const auto found = distinct_index_.find(key);
  if (found != distinct_index_.end()) {
    ++distinct_visits_[found->second];
    return;
  }
  if (distinct_index_.size() >= kMaxDistinct) return;
  distinct_index_.emplace(std::move(key), distinct_visits_.size());
  distinct_obs_.insert(distinct_obs_.end(), obs, obs + arch_.obs_dim);
  distinct_visits_.push_back(1);
}

void FbAgent::resample_collection_latent(const double* obs, double* z_out) {
  const std::size_t candidates = hp_.collection_disagreement;
  // During the warm-up actions are random and the heads untrained: one draw, as without it.
  if (candidates <= 1 || env_steps_ < hp_.random_steps) {
    draw_collection_latent(z_out);
    return;
  }
  const std::size_t zd = arch_.z_dim;
  disputed_z_.resize(candidates * zd);
  for (std::size_t k = 0; k < candidates; ++k) draw_collection_latent(disputed_z_.data() + k * zd);
  const std::size_t chosen = most_disputed_latent(obs, disputed_z_.data(), candidates);
  std::copy_n(disputed_z_.data() + chosen * zd, zd, z_out);
}

std::size_t FbAgent::most_disputed_latent(const double* obs, const double* z, std::size_t count) {
  require(count > 0, ErrorKind::invalid_argument, "most_disputed_latent needs a latent");
  const std::size_t od = arch_.obs_dim;
  disputed_obs_.resize(count * od);
  for (std::size_t k = 0; k < count; ++k) std::copy_n(obs, od, disputed_obs_.data() + k * od);
  const ComputeScope compute(threads_);
  twin_q_values_of_rows(forward_f(disputed_obs_.data(), z, count, collection_work_),
                        collection_work_.latents, static_cast<Eigen::Index>(count),
                        arch_.num_actions, collection_work_.q);
  const auto actions = static_cast<Eigen::Index>(arch_.num_actions);
  std::size_t chosen = 0;
  float widest = -1.0f;
  for (std::size_t k = 0; k < count; ++k) {
    const auto row = collection_work_.q.row(static_cast<Eigen::Index>(k));
    const float gap = (row.head(actions) - row.segment(actions, actions)).cwiseAbs().maxCoeff();
    if (gap > widest) {  // ties keep the first
      widest = gap;
      chosen = k;
    }
  }
  return chosen;
}

void FbAgent::draw_collection_latent(double* z_out) {
  const std::size_t distinct = distinct_obs_.size() / arch_.obs_dim;
  const bool goal = collection_stream_.uniform() < hp_.collection_goal_ratio;
  if (goal && distinct != 0) {
    std::size_t k = 0;
    if (hp_.collection_goal_rarity > 0) {
      // Weight visits^-rarity: the least-visited observations (the frontier) are targeted most.
      double total = 0;
      for (std::uint64_t v : distinct_visits_)
        total += std::pow(static_cast<double>(v), -hp_.collection_goal_rarity);
      double pick = collection_stream_.uniform() * total;
      for (k = 0; k + 1 < distinct; ++k) {
        pick -= std::pow(static_cast<double>(distinct_visits_[k]), -hp_.collection_goal_rarity);
        if (pick < 0) break;
      }
    } else {
      k = static_cast<std::size_t>(collection_stream_.below(distinct));
    }
    embed(distinct_obs_.data() + k * arch_.obs_dim, 1, z_out);
    return;
  }
  Eigen::Map<Eigen::VectorXd> z(z_out, static_cast<Eigen::Index>(arch_.z_dim));
  double norm = 0.0;
  while (norm == 0.0) {
    for (Eigen::Index c = 0; c < z.size(); ++c) z(c) = collection_stream_.normal();
    norm = z.norm();
  }
  z *= std::sqrt(static_cast<double>(arch_.z_dim)) / norm;
}

void FbAgent::plan_restart(std::uint64_t episode, std::uint64_t& seed, std::vector<int>& replay) {
  replay.clear();
  if (hp_.restart_ratio <= 0) return;
  RandomStream stream(arch_.seed, kPurposeRestart, episode);
  if (stream.uniform() >= hp_.restart_ratio) return;
  const std::size_t target = paths_.choose(stream);
  if (target == ExplorationPaths::kNone) return;
  seed = paths_.path(target, replay);
}

int FbAgent::exploratory_action(std::uint64_t step_index) {
  const bool warming_up = step_index < hp_.random_steps;
  const double explore = collection_stream_.uniform();
  const int random_action = static_cast<int>(collection_stream_.below(arch_.num_actions));
  return warming_up || explore < hp_.epsilon ? random_action : -1;
}

int FbAgent::collection_action(const double* obs) {
  const int random_action = exploratory_action(env_steps_);
  if (random_action >= 0) return random_action;
  // The collection workspace is kept, so acting allocates nothing once warmed up.
  compute_q(obs, collection_z_.data(), 1, collection_work_);
  argmax_rows(collection_work_.q, 1, static_cast<Eigen::Index>(arch_.num_actions),
              collection_work_.best);
  return collection_work_.best[0];
}

bool FbAgent::record_transition(const double* obs, int action, const double* next_obs,
                                const double* reward, StepOutcome outcome, std::uint64_t& previous,
                                LossMean& losses) {
  // Nothing that cannot be encoded enters the buffer: it would break every later update.
  encoder_.check(next_obs, 1, "the environment's observation");
  const EpisodeEnd end = outcome.terminated  ? EpisodeEnd::terminal
                         : outcome.truncated ? EpisodeEnd::truncated
                                             : EpisodeEnd::none;
  const std::uint64_t serial = buffer_.add(obs, action, next_obs, end,
                                           buffer_.reward_dim() != 0 ? reward : nullptr, previous);
  remember_distinct(next_obs);
  ++env_steps_;
  const bool ended = end != EpisodeEnd::none;
  previous = ended ? ReplayBuffer::kNoPrevious : serial;
  if (ended) ++episodes_;
  if (env_steps_ >= hp_.random_steps && env_steps_ % hp_.update_every == 0 &&
      buffer_.size() >= hp_.batch_size) {
    for (std::uint64_t r = 0; r < hp_.update_repeats; ++r) losses.add(update());
  }
  return ended;
}

void FbAgent::check_collection_env(const EnvSpec& spec) const {
  check_env_fits(arch_, spec);
  require(buffer_.reward_dim() == 0 || buffer_.reward_dim() == spec.reward_dim,
          ErrorKind::invalid_argument,
          "environment '" + spec.name + "' has a different reward_dim");
  if (!encoder_.covers(spec.obs_low, spec.obs_high)) {
    throw Error(ErrorKind::invalid_argument,
                "environment '" + spec.name +
                    "' has observations outside the one-hot layout the agent "
                    "was created for (use the scaled or raw encoding to move between layouts)");
  }
}

void FbAgent::train_online(Environment& env, std::uint64_t steps, const ProgressFn& progress,
                           std::uint64_t report_every) {
  check_collection_env(env.spec());
  require(hp_.restart_ratio == 0 || env.deterministic(), ErrorKind::not_supported,
          "restart_ratio > 0 returns to observations by replaying action paths, which needs a "
          "deterministic environment; '" +
              env.spec().name + "' is not");
  const ComputeScope compute(threads_);
  if (hp_.collection_envs > 1) {
    // The clones first: an environment that cannot be cloned changes nothing.
    prepare_lanes(env);
  } else {
    lanes_.clear();
  }
  if (environment_name_.empty()) set_environment_info(env.spec().name, env.spec().objective_names);
  if (hp_.collection_envs > 1) {
    collect_in_lanes(steps, progress, report_every);
  } else {
    collect_alone(env, steps, progress, report_every);
  }
}

void FbAgent::collect_alone(Environment& env, std::uint64_t steps, const ProgressFn& progress,
                            std::uint64_t report_every) {
  const EnvSpec& spec = env.spec();
  if (env.serial() != collecting_env_serial_) {
    episode_running_ = false;
    paths_ = ExplorationPaths(arch_.obs_dim);  // another environment: its own paths
  }
  collecting_env_serial_ = env.serial();
  obs_.resize(spec.obs_dim);
  next_obs_.resize(spec.obs_dim);
  reward_.resize(spec.reward_dim);
  LossMean losses;
  ProgressReporter reporter(progress, report_every, steps);
  for (std::uint64_t done = 0; done < steps; ++done) {
    if (!episode_running_) {
      const std::uint64_t episode = episode_index_++;
      std::uint64_t seed = arch_.seed + episode;
      plan_restart(episode, seed, replay_actions_);
      replay_next_ = 0;
      env.reset(seed, obs_.data());
      if (hp_.restart_ratio > 0) path_node_ = paths_.root(obs_.data(), seed);
      resample_collection_latent(obs_.data(), collection_z_.data());
      episode_running_ = true;
      episode_previous_ = ReplayBuffer::kNoPrevious;
    } else if (env_steps_ % hp_.z_resample_every == 0) {
      resample_collection_latent(obs_.data(), collection_z_.data());
    }
    const bool replaying = replay_next_ < replay_actions_.size();
    const int action = replaying ? replay_actions_[replay_next_++] : collection_action(obs_.data());
    const StepOutcome outcome = env.step(action, next_obs_.data(), reward_.data());
    if (hp_.restart_ratio > 0) path_node_ = paths_.step(path_node_, action, next_obs_.data());
    if (record_transition(obs_.data(), action, next_obs_.data(), reward_.data(), outcome,
                          episode_previous_, losses)) {
      episode_running_ = false;
    } else if (replaying && replay_next_ == replay_actions_.size()) {
      // Arrived: explore from here with a latent of its own.
      resample_collection_latent(next_obs_.data(), collection_z_.data());
    }
    obs_.swap(next_obs_);
    if (!reporter.after(done, done + 1, *this, losses)) return;
  }
  reporter.finish(*this, losses);
}

void FbAgent::prepare_lanes(Environment& env) {
  const std::size_t n = hp_.collection_envs;
  if (env.serial() != collecting_env_serial_ || lanes_.size() != n) {
    std::vector<CollectionLane> lanes(n);
    for (std::size_t i = 1; i < n; ++i) {
      try {
        lanes[i].copy = env.clone();
      } catch (const Error& e) {
        throw Error(e.kind(), "collection_envs = " + std::to_string(n) + " steps " +
                                  std::to_string(n) + " copies of environment '" + env.spec().name +
                                  "' at once: " + e.what());
      }
      lanes[i].env = lanes[i].copy.get();
    }
    lanes_ = std::move(lanes);
    if (env.serial() != collecting_env_serial_) paths_ = ExplorationPaths(arch_.obs_dim);
    collecting_env_serial_ = env.serial();
    episode_running_ = false;  // the lone collection's episode does not carry over
  }
  lanes_[0].env = &env;
  const std::size_t d = arch_.obs_dim, k = env.spec().reward_dim;
  lane_obs_.resize(n * d);
  lane_next_obs_.resize(n * d);
  lane_z_.resize(n * arch_.z_dim);
  lane_rewards_.resize(n * k);
  lane_actions_.resize(n);
  lane_outcomes_.resize(n);
}

void FbAgent::collect_in_lanes(std::uint64_t steps, const ProgressFn& progress,
                               std::uint64_t report_every) {
  LossMean losses;
  ProgressReporter reporter(progress, report_every, steps);
  for (std::uint64_t done = 0; done < steps;) {
    const auto count =
        static_cast<std::size_t>(std::min<std::uint64_t>(lanes_.size(), steps - done));
    collect_round(count, losses);
    const std::uint64_t before = done;
    done += count;
    if (!reporter.after(before, done, *this, losses)) return;
  }
  reporter.finish(*this, losses);
}

void FbAgent::collect_round(std::size_t count, LossMean& losses) {
  start_lane_episodes(count);
  choose_lane_actions(count);
  step_lanes(count, losses);
}

// Lanes whose episode ended start a new one, in lane order (their seeds in that order).
void FbAgent::start_lane_episodes(std::size_t count) {
  const std::size_t d = arch_.obs_dim;
  round_envs_.clear();
  round_seeds_.clear();
  round_rows_.clear();
  for (std::size_t i = 0; i < count; ++i) {
    CollectionLane& lane = lanes_[i];
    if (lane.running) continue;
    const std::uint64_t episode = episode_index_++;
    std::uint64_t seed = arch_.seed + episode;
    plan_restart(episode, seed, lane.replay);
    lane.replay_next = 0;
    round_envs_.push_back(lane.env);
    round_seeds_.push_back(seed);
    round_rows_.push_back(i);
  }
  if (round_envs_.empty()) return;
  greedy_obs_.resize(round_envs_.size() * d);
  Environment::reset_many(round_envs_.data(), round_envs_.size(), round_seeds_.data(),
                          greedy_obs_.data());
  for (std::size_t r = 0; r < round_rows_.size(); ++r) {
    std::copy_n(greedy_obs_.data() + r * d, d, lane_obs_.data() + round_rows_[r] * d);
    CollectionLane& lane = lanes_[round_rows_[r]];
    lane.running = true;
    lane.previous = ReplayBuffer::kNoPrevious;
    lane.latent_steps = hp_.z_resample_every;  // a new episode, a new z
    if (hp_.restart_ratio > 0)
      lane.path_node = paths_.root(lane_obs_.data() + round_rows_[r] * d, round_seeds_[r]);
  }
}

void FbAgent::choose_lane_actions(std::size_t count) {
  const std::size_t d = arch_.obs_dim, zd = arch_.z_dim;
  // The collection stream's draws lane by lane: each lane's latent, then its exploration.
  round_rows_.clear();
  for (std::size_t i = 0; i < count; ++i) {
    CollectionLane& lane = lanes_[i];
    if (lane.latent_steps >= hp_.z_resample_every) {
      resample_collection_latent(lane_obs_.data() + i * d, lane_z_.data() + i * zd);
      lane.latent_steps = 0;
    }
    if (lane.replay_next < lane.replay.size()) {
      lane_actions_[i] = lane.replay[lane.replay_next++];
      continue;
    }
    lane_actions_[i] = exploratory_action(env_steps_ + i);
    if (lane_actions_[i] < 0) round_rows_.push_back(i);
  }
  // One network pass for every greedy lane.
  if (round_rows_.empty()) return;
  const std::size_t g = round_rows_.size();
  greedy_obs_.resize(g * d);
  greedy_z_.resize(g * zd);
  for (std::size_t r = 0; r < g; ++r) {
    std::copy_n(lane_obs_.data() + round_rows_[r] * d, d, greedy_obs_.data() + r * d);
    std::copy_n(lane_z_.data() + round_rows_[r] * zd, zd, greedy_z_.data() + r * zd);
  }
  compute_q(greedy_obs_.data(), greedy_z_.data(), g, collection_work_);
  argmax_rows(collection_work_.q, static_cast<Eigen::Index>(g),
              static_cast<Eigen::Index>(arch_.num_actions), collection_work_.best);
  for (std::size_t r = 0; r < g; ++r) lane_actions_[round_rows_[r]] = collection_work_.best[r];
}

void FbAgent::step_lanes(std::size_t count, LossMean& losses) {
  const std::size_t d = arch_.obs_dim;
  round_envs_.clear();
  for (std::size_t i = 0; i < count; ++i) round_envs_.push_back(lanes_[i].env);
  Environment::step_many(round_envs_.data(), count, lane_actions_.data(), lane_next_obs_.data(),
                         lane_rewards_.data(), lane_outcomes_.data());
  const std::size_t k = lanes_[0].env->spec().reward_dim;
  for (std::size_t i = 0; i < count; ++i) {
    CollectionLane& lane = lanes_[i];
    const double* next = lane_next_obs_.data() + i * d;
    if (hp_.restart_ratio > 0) lane.path_node = paths_.step(lane.path_node, lane_actions_[i], next);
    if (record_transition(lane_obs_.data() + i * d, lane_actions_[i], next,
                          lane_rewards_.data() + i * k, lane_outcomes_[i], lane.previous, losses)) {
      lane.running = false;
    } else if (!lane.replay.empty() && lane.replay_next == lane.replay.size()) {
      // Arrived: explore from here with a latent of its own.
      lane.replay.clear();
      lane.latent_steps = hp_.z_resample_every;
    }
    std::copy_n(next, d, lane_obs_.data() + i * d);
    ++lane.latent_steps;
  }
}

}  // namespace mofb::core

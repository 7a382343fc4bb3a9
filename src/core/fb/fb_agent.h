// A Forward-Backward agent: networks, training (online from an environment, or offline from
// a dataset) and the frozen-policy queries that extraction uses.
//
// Determinism: every random choice comes from a RandomStream keyed by the architecture's seed
// (network initialisation, replay sampling and training latents per update index, and one
// collection stream), so the same seed and the same calls give bit-identical networks.
// Training runs OpenBLAS on one thread: its multi-threaded products round differently from
// its single-threaded ones (measured: tests/cpp/test_fb_checkpoint.cpp), which would make the
// result depend on the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/env/environment.h"
#include "core/fb/config.h"
#include "core/fb/encoder.h"
#include "core/fb/exploration_paths.h"
#include "core/fb/fb_loss.h"
#include "core/fb/fb_networks.h"
#include "core/fb/replay_buffer.h"
#include "core/fb/train_progress.h"
#include "core/util/random.h"

namespace mofb::core {
namespace detail {
struct LossMean;  // training_support.h
}

class FbAgent {
 public:
  FbAgent(const FbArchitecture& arch, const FbHyperparameters& hp, std::size_t reward_dim);

  const FbArchitecture& architecture() const { return arch_; }
  FbHyperparameters& hyperparameters() { return hp_; }
  const FbHyperparameters& hyperparameters() const { return hp_; }
  // Sets one hyperparameter by name (hyperparameters.h): an unknown name or a value out of its
  // range throws Error naming it and changes nothing. replay_capacity rebuilds the (empty)
  // buffer, and cannot change once it holds transitions (Error bad_state).
  void set_param(const std::string& name, double value);
  const ReplayBuffer& buffer() const { return buffer_; }
  ReplayBuffer& buffer() { return buffer_; }
  std::uint64_t env_steps() const { return env_steps_; }
  std::uint64_t updates() const { return updates_; }
  std::uint64_t episodes() const { return episodes_; }
  // The discount the next update trains with: gamma, or on its way to gamma_final
  // (FbHyperparameters::gamma_anneal_updates). The learned measure is that of this discount.
  double training_gamma() const;
  std::size_t z_dim() const { return arch_.z_dim; }

  // Collects `steps` environment steps (epsilon-greedy on F(s, ., z)^T z, z resampled every
  // episode and every z_resample_every steps, uniform random actions for the first
  // random_steps) and takes one gradient update every update_every steps once the buffer
  // holds a batch. Resumes the running episode of the previous call on the same env.
  //
  // With collection_envs = N > 1 the steps are taken in rounds of N, one in each of N
  // episodes: `env` and N - 1 clones of it (Error not_supported, naming collection_envs, if it
  // has none), kept by the agent between calls on the same env so that their episodes resume
  // too; a call whose steps are not a multiple of N ends with a partial round (its first
  // lanes), and the next call starts a new round. The clones are released when the agent
  // trains on another environment, collection_envs changes, or the agent is destroyed.
  void train_online(Environment& env, std::uint64_t steps, const ProgressFn& progress,
                    std::uint64_t report_every);

  // Takes `updates` gradient updates on the buffer (e.g. a user's dataset).
  void train_offline(std::uint64_t updates, const ProgressFn& progress, std::uint64_t report_every);

  // One gradient update on a batch sampled from the buffer.
  FbLossTerms update();
  // The batch the last update trained on (encoded inputs, latents, multi-step rows): for
  // diagnostics and tests.
  const FbBatch<float>& last_batch() const { return batch_; }

  // --- Frozen-policy queries (const; each call uses its own workspace: thread-safe) ---
  // Threads for training and queries (>= 1; default 1). Results do not depend on it. Not to
  // be changed while another thread uses the agent.
  void set_threads(int threads) { threads_ = threads < 1 ? 1 : threads; }
  int threads() const { return threads_; }

  void greedy_actions(const double* obs, const double* z, std::size_t count, int* actions) const;
  // Buffers of one query, reused across calls by a caller that keeps them (one per thread).
  struct QueryWorkspace {
    Mat<float> input, latents, q;
    FbQueryCache<float> cache;
    std::vector<int> best;
  };
  // greedy_actions() with the caller's workspace: no allocation once warmed up.
  void greedy_actions(const double* obs, const double* z, std::size_t count, int* actions,
                      QueryWorkspace& work) const;
  void q_values(const double* obs, const double* z, std::size_t count, double* q) const;
  // Of `count` latents z (rows of z_dim), the index of the one whose twin F heads disagree most
  // at the observation obs, max_a |F_0(obs, a, z)^T z - F_1(obs, a, z)^T z| (ties: the first).
  // Collection's choice with collection_disagreement > 1; uses the collection workspace.
  std::size_t most_disputed_latent(const double* obs, const double* z, std::size_t count);
  void embed(const double* obs, std::size_t count, double* z_out) const;
  // F(s, ., z) averaged over the twin heads: count rows of d * A values, element (c, a) of a
  // row at c * A + a. F(s, a, z)^T B(s+) rho(s+) is the learned successor measure.
  void forward_measure(const double* obs, const double* z, std::size_t count, double* f_out) const;
  // The training distribution over the buffer's transitions (buffer().size() weights summing
  // to 1): uniform over transitions, mixed with uniform over distinct next observations by
  // replay_balance, as update() samples them. rho(s+) sums it over next observations.
  std::vector<double> transition_weights() const;
  // z_r = sqrt(d) normalise(mean_i r_i B(s'_i)) over every transition i of the buffer, with
  // rewards[i] the reward of transition i (buffer().size() values).
  void reward_latent(const double* rewards, double* z_out) const;

  // Checked entry points for callers outside the library's hot paths (the C API): every rule
  // about the values of the arguments is checked here, before anything changes, with an Error
  // naming the argument (fb_agent_inputs.cpp).
  //
  // Observations (count rows) the agent can encode: finite, and inside the one-hot layout.
  void check_observations(const double* obs, std::size_t count, const char* name) const;
  // Latents (count rows of z_dim values): finite.
  void check_latents(const double* z, std::size_t count, const char* name) const;
  // Appends reward-free transitions (an agent created for spaces, not for an environment with
  // rewards): finite observations the encoding covers, actions in range, terminals 0 or 1.
  void add_transitions(const double* obs, const std::int32_t* actions, const double* next_obs,
                       const std::int32_t* terminals, std::size_t count);
  // reward_latent() for the linear reward weights . r of the buffer's reward vectors
  // (reward_dim() finite weights, not all zero).
  void reward_latent_for_weights(const double* weights, double* z_out) const;

  // Parameters, for checkpoints.
  FbNetworks<float>& online() { return online_; }
  const FbNetworks<float>& online() const { return online_; }
  FbNetworks<float>& target() { return target_; }
  const ObsEncoder& encoder() const { return encoder_; }
  void set_counters(std::uint64_t env_steps, std::uint64_t updates, std::uint64_t episodes);

  // The environment the agent was trained on (set by train_online; kept in checkpoints).
  const std::string& environment_name() const { return environment_name_; }
  const std::vector<std::string>& objective_names() const { return objective_names_; }
  void set_environment_info(std::string name, std::vector<std::string> objective_names);

 private:
  void sample_batch();
  void sample_latents(std::uint64_t update_index);
  // Multi-step targets (hp_.multistep > 1): each row's later positives, bootstrap state and
  // discount from its episode, cut at the first action that is not its latent's greedy one.
  void assemble_multistep();
  // Its steps: each row's candidate later steps (chain_slots_ from chain_begin_), the greedy
  // action at each (chain_greedy_, with multistep_cut), how many of them each row keeps
  // (chain_kept_; returns their total), and the later positives, bootstraps and discounts.
  void gather_chains();
  void choose_chain_actions();
  std::size_t cut_chains();
  void write_later_positives(std::size_t kept);
  // Online collection (fb_collection.cpp).
  void check_collection_env(const EnvSpec& spec) const;
  void collect_alone(Environment& env, std::uint64_t steps, const ProgressFn& progress,
                     std::uint64_t report_every);
  // Makes `env` lane 0 and (re)creates the clones if needed (before anything else changes).
  void prepare_lanes(Environment& env);
  void collect_in_lanes(std::uint64_t steps, const ProgressFn& progress,
                        std::uint64_t report_every);
  // One round: a step in each of the first `count` lanes; the updates it takes add their loss
  // terms to `losses`.
  void collect_round(std::size_t count, detail::LossMean& losses);
  // Its steps: new episodes in the lanes whose episode ended, each lane's action (replayed,
  // exploratory or greedy), then one step of every lane, recorded.
  void start_lane_episodes(std::size_t count);
  void choose_lane_actions(std::size_t count);
  void step_lanes(std::size_t count, detail::LossMean& losses);
  // A new collection latent for a lane at observation obs: one draw, or with
  // collection_disagreement > 1 (after the warm-up) the most disputed of that many.
  void resample_collection_latent(const double* obs, double* z);
  void draw_collection_latent(double* z);
  // Go-Explore restarts (restart_ratio > 0), at the start of episode `episode`: whether it
  // returns to a rarely entered observation; if so its path's actions go to `replay` and its
  // reset seed to `seed` (else `replay` is emptied and `seed` kept).
  void plan_restart(std::uint64_t episode, std::uint64_t& seed, std::vector<int>& replay);
  void remember_distinct(const double* obs);
  // The exploration draws of one step (warm-up, epsilon): the random action to take, or -1
  // for the greedy one.
  int exploratory_action(std::uint64_t step_index);
  int collection_action(const double* obs);
  // Stores a collected transition after `previous` (the serial of its episode's step before,
  // updated to its own, or to ReplayBuffer::kNoPrevious when the episode ends), counts it, and
  // takes the update it is due; returns true if the episode ended.
  bool record_transition(const double* obs, int action, const double* next_obs,
                         const double* reward, StepOutcome outcome, std::uint64_t& previous,
                         detail::LossMean& losses);
  // Both online F heads for `count` (observation, latent) pairs, into `work`.
  std::array<const Mat<float>*, 2> forward_f(const double* obs, const double* z, std::size_t count,
                                             QueryWorkspace& work) const;
  // Q(s, ., z) of the online networks for `count` pairs.
  void compute_q(const double* obs, const double* z, std::size_t count, QueryWorkspace& work) const;

  FbArchitecture arch_;
  FbHyperparameters hp_;
  ObsEncoder encoder_;
  FbNetworks<float> online_, target_;
  std::array<nn::Adam<float>, 4> optimizers_;  // trunk, head 0, head 1, B
  FbLoss<float> loss_;
  FbGradients<float> grads_;
  FbBatch<float> batch_;
  // sample_latents() workspace, kept so that an update allocates nothing once warmed up.
  std::vector<Eigen::Index> mixed_rows_, hindsight_rows_;
  // sample_batch()'s transition per row, and whether the row is its absorbing self-loop.
  std::vector<std::size_t> batch_slots_;
  std::vector<unsigned char> batch_self_loops_;
  // assemble_multistep() workspace: each row's candidate later steps (slots, from
  // chain_begin_[i]), their inputs, latents and greedy actions.
  std::vector<std::size_t> chain_slots_, chain_begin_, chain_kept_;
  Mat<float> chain_input_, chain_z_, chain_q_;
  FbQueryCache<float> chain_cache_;
  std::vector<int> chain_greedy_;
  Mat<float> mixed_goals_, mixed_embedded_;
  FbQueryCache<float> mixed_cache_;
  ReplayBuffer buffer_;
  std::uint64_t env_steps_ = 0, updates_ = 0, episodes_ = 0;
  int threads_ = 1;
  std::string environment_name_;
  std::vector<std::string> objective_names_;

  // Online collection state (kept between train_online calls).
  RandomStream collection_stream_;
  std::uint64_t collecting_env_serial_ = 0;
  bool episode_running_ = false;
  std::uint64_t episode_previous_ = ReplayBuffer::kNoPrevious;  // the last step's serial
  // Restarts: the paths found so far, and the lone collection's replay and position.
  ExplorationPaths paths_;
  std::vector<int> replay_actions_;
  std::size_t replay_next_ = 0;
  std::size_t path_node_ = ExplorationPaths::kNone;
  std::vector<double> obs_, next_obs_, reward_;
  std::vector<double> collection_z_;
  std::uint64_t episode_index_ = 0;
  // Distinct observations seen during collection, for goal-directed exploration.
  std::unordered_map<std::string, std::size_t> distinct_index_;
  std::vector<double> distinct_obs_;
  std::vector<std::uint64_t> distinct_visits_;  // collection steps that entered each one
  QueryWorkspace collection_work_;
  std::vector<double> disputed_obs_, disputed_z_;  // resample_collection_latent()'s candidates
  // Collection with collection_envs > 1: lane 0 is the caller's environment (its pointer set
  // for the call), lanes 1.. are clones the agent owns.
  struct CollectionLane {
    std::unique_ptr<Environment> copy;
    Environment* env = nullptr;
    bool running = false;
    std::uint64_t previous = ReplayBuffer::kNoPrevious;  // its episode's last step's serial
    std::vector<int> replay;  // a restart's actions still to replay (from replay_next)
    std::size_t replay_next = 0;
    std::size_t path_node = ExplorationPaths::kNone;
    std::uint64_t latent_steps = 0;  // steps since its latent was drawn
  };
  std::vector<CollectionLane> lanes_;
  // Row i of each belongs to lane i (observations, latents, what a round's step returned).
  std::vector<double> lane_obs_, lane_z_, lane_next_obs_, lane_rewards_;
  std::vector<double> greedy_obs_, greedy_z_;
  std::vector<std::int32_t> lane_actions_;
  std::vector<StepOutcome> lane_outcomes_;
  std::vector<Environment*> round_envs_;
  std::vector<std::uint64_t> round_seeds_;
  std::vector<std::size_t> round_rows_;
};

}  // namespace mofb::core

// One chunk of a RolloutEngine's candidates (rollouts.h): an environment copy per candidate,
// stepped in lockstep, every active candidate's action from one batched forward pass, for each
// of the spec's episodes. Internal to the extract module.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/env/environment.h"
#include "core/extract/latent_policies.h"
#include "core/extract/rollouts.h"
#include "core/extract/waypoints.h"

namespace mofb::core {

class ChunkRollout {
 public:
  // Candidates [first, first + count) of z (rows of d) and of routes (nullptr: all plain);
  // their returns, steps, missed hops and traces go to those rows of `out`. Without clonable,
  // count must be 1 and the prototype itself is stepped.
  ChunkRollout(const LatentPolicies& policies, Environment& prototype, bool clonable,
               const double* z, const std::vector<const CandidateRoute*>* routes, std::size_t first,
               std::size_t count, const RolloutSpec& spec, RolloutReturns& out);

  // Episode e from reset seed `seed`, to the horizon or until every candidate's episode ends;
  // adds the env steps to `steps`. `cancel`, if given, is polled before each step.
  void run_episode(std::size_t e, std::uint64_t seed, const std::atomic<bool>* cancel,
                   std::uint64_t& steps);
  // The mean returns over the episodes run, into `out`.
  void write_means(std::size_t episodes);

 private:
  const LatentPolicies& policies_;
  const RolloutSpec& spec_;
  RolloutReturns& out_;
  const double* z_;
  std::size_t first_, count_, obs_dim_, reward_dim_, d_, action_dim_;
  std::vector<std::unique_ptr<Environment>> copies_;
  std::vector<Environment*> envs_;
  std::vector<double> obs_, sum_, discounted_sum_;
  std::vector<std::size_t> active_;  // candidates whose episode runs
  std::unique_ptr<LatentPolicies::Workspace> work_;
  // One lockstep step's batch: observations (then next observations) and latents of the
  // active candidates, their actions, environments, rewards and outcomes.
  std::vector<double> batch_obs_, batch_z_, continuous_actions_, step_rewards_;
  std::vector<int> actions_;
  std::vector<Environment*> stepping_;
  std::vector<std::int32_t> step_actions_;
  std::vector<StepOutcome> outcomes_;
  // Composite candidates: each one's route (nullptr: plain), the hop it is on and the steps
  // taken on it.
  std::vector<const CandidateRoute*> route_;
  std::vector<std::size_t> hop_;
  std::vector<std::uint64_t> hop_steps_;

  void start_episode(std::uint64_t seed, bool record);
  // One step of every active candidate; drops those whose episode ended.
  void step_active(std::size_t e, bool record, double discount);
  // Candidate i's hop ends on entering its waypoint or when its budget is spent.
  void follow_route(std::size_t i, std::size_t e);
  bool on_route(std::size_t i) const { return route_[i] != nullptr && hop_[i] < route_[i]->hops(); }
  // The first episode's first hop that ended without entering its waypoint.
  void missed(std::size_t i, std::size_t e);
  const double* latent_of(std::size_t i) const;
  void trace_position(std::size_t i);
};

}  // namespace mofb::core

// What extraction needs of a frozen agent, for either kind: the policies pi_z (greedy discrete
// actions, or the actor's mean), B of transition outcomes for goal latents and reward
// embeddings, and the latent dimension. The job, its rollouts and its pool see agents only
// through this, so one pipeline serves discrete and continuous agents (docs/extraction.md,
// "Continuous actions").
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

namespace mofb::core {

class FbAgent;
class ActorFbAgent;
struct EnvSpec;

// Where a set of policies came from, for reports: the agent's kind, training counters and a
// fingerprint of its online parameters (64-bit FNV-1a over their float bytes: two pages or
// reports with the same fingerprint came from the same weights).
struct AgentSummary {
  const char* kind = "";  // "discrete" or "continuous"
  std::uint64_t env_steps = 0, updates = 0, episodes = 0;
  std::uint64_t fingerprint = 0;
};

class LatentPolicies {
 public:
  virtual ~LatentPolicies() = default;

  virtual AgentSummary summary() const = 0;

  virtual std::size_t z_dim() const = 0;
  // 0 for discrete actions, else the action dimension.
  virtual std::size_t action_dim() const = 0;
  bool continuous() const { return action_dim() != 0; }
  // The discount the agent trained with (waypoint step estimates).
  virtual double training_gamma() const = 0;
  // The discrete agent, for what only it has (waypoints' learned measures); null otherwise.
  virtual const FbAgent* discrete_agent() const { return nullptr; }

  // A caller's workspace for act(): one per thread, reused across calls.
  struct Workspace {
    virtual ~Workspace() = default;
  };
  virtual std::unique_ptr<Workspace> workspace() const = 0;
  // The policies' actions for `count` (observation, latent) rows: into `discrete` (count
  // values) for discrete actions, into `continuous` (count x action_dim) for continuous ones;
  // the other pointer is not used.
  virtual void act(const double* obs, const double* z, std::size_t count, int* discrete,
                   double* continuous, Workspace& work) const = 0;
  // B of `count` transition outcomes into z (count x z_dim): the next observations, plus for
  // continuous agents the actions (count x action_dim) and features (count x feature_dim,
  // null when there are none). A discrete agent's B reads the next observation alone.
  virtual void embed_outcomes(const double* next_obs, const double* actions, const double* features,
                              std::size_t count, double* z) const = 0;

  // Error(invalid_argument / not_supported) unless `spec` is an environment these policies can
  // act in (the agent's spaces, and for one-hot agents observations inside their layout).
  virtual void check_env(const EnvSpec& spec) const = 0;
};

// Views of an agent (which must outlive them).
std::unique_ptr<LatentPolicies> policies_of(const FbAgent& agent);
std::unique_ptr<LatentPolicies> policies_of(const ActorFbAgent& agent);

}  // namespace mofb::core

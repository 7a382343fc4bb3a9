#include "core/extract/latent_policies.h"

#include "core/actor/actor_agent.h"
#include "core/fb/fb_agent.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

class DiscretePolicies final : public LatentPolicies {
 public:
  explicit DiscretePolicies(const FbAgent& agent) : agent_(agent) {}

  std::size_t z_dim() const override { return agent_.z_dim(); }
  std::size_t action_dim() const override { return 0; }
  double training_gamma() const override { return agent_.training_gamma(); }
  const FbAgent* discrete_agent() const override { return &agent_; }

  struct Work final : Workspace {
    FbAgent::QueryWorkspace query;
  };
  std::unique_ptr<Workspace> workspace() const override { return std::make_unique<Work>(); }
  void act(const double* obs, const double* z, std::size_t count, int* discrete, double*,
           Workspace& work) const override {
    agent_.greedy_actions(obs, z, count, discrete, static_cast<Work&>(work).query);
  }
  void embed_outcomes(const double* next_obs, const double*, const double*, std::size_t count,
                      double* z) const override {
    agent_.embed(next_obs, count, z);
  }
  void check_env(const EnvSpec& spec) const override {
    check_env_fits(agent_.architecture(), spec);
    require(agent_.encoder().covers(spec.obs_low, spec.obs_high), ErrorKind::invalid_argument,
            "environment '" + spec.name +
                "' has observations outside the one-hot layout the agent "
                "was trained on (agents for other layouts need the scaled or raw encoding)");
  }

 private:
  const FbAgent& agent_;
};

class ContinuousPolicies final : public LatentPolicies {
 public:
  explicit ContinuousPolicies(const ActorFbAgent& agent) : agent_(agent) {}

  std::size_t z_dim() const override { return agent_.z_dim(); }
  std::size_t action_dim() const override { return agent_.architecture().action_dim; }
  double training_gamma() const override { return agent_.hyperparameters().gamma; }

  struct Work final : Workspace {
    ActorFbAgent::QueryWorkspace query;
  };
  std::unique_ptr<Workspace> workspace() const override { return std::make_unique<Work>(); }
  void act(const double* obs, const double* z, std::size_t count, int*, double* continuous,
           Workspace& work) const override {
    agent_.act(obs, z, count, continuous, static_cast<Work&>(work).query);
  }
  void embed_outcomes(const double* next_obs, const double* actions, const double* features,
                      std::size_t count, double* z) const override {
    agent_.embed(next_obs, actions, features, count, z);
  }
  void check_env(const EnvSpec& spec) const override {
    check_env_fits(agent_.architecture(), spec);
  }

 private:
  const ActorFbAgent& agent_;
};

}  // namespace

std::unique_ptr<LatentPolicies> policies_of(const FbAgent& agent) {
  return std::make_unique<DiscretePolicies>(agent);
}

std::unique_ptr<LatentPolicies> policies_of(const ActorFbAgent& agent) {
  return std::make_unique<ContinuousPolicies>(agent);
}

}  // namespace mofb::core

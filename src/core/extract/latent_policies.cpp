#include "core/extract/latent_policies.h"

#include "core/actor/actor_agent.h"
#include "core/fb/fb_agent.h"
#include "core/util/error.h"

namespace mofb::core {
namespace {

// 64-bit FNV-1a over the bytes of networks' parameters, in order.
class Fingerprint {
 public:
  void add(const nn::Mlp<float>& net) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(net.parameters());
    for (std::size_t i = 0; i < net.num_parameters() * sizeof(float); ++i) {
      hash_ = (hash_ ^ bytes[i]) * 0x100000001b3ull;
    }
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

// The fingerprint covers F, B and, for an agent with one, the actor (agents with the same F and
// B but other policies differ).
template <typename Agent>
AgentSummary summary_of(const Agent& agent, const char* kind, const FbNetworks<float>& fb,
                        const nn::Mlp<float>* actor = nullptr) {
  AgentSummary s;
  s.kind = kind;
  s.env_steps = agent.env_steps();
  s.updates = agent.updates();
  s.episodes = agent.episodes();
  Fingerprint print;
  print.add(fb.f_trunk);
  for (const auto& head : fb.f_heads) print.add(head);
  print.add(fb.b);
  if (actor != nullptr) print.add(*actor);
  s.fingerprint = print.value();
  return s;
}

class DiscretePolicies final : public LatentPolicies {
 public:
  explicit DiscretePolicies(const FbAgent& agent) : agent_(agent) {}

  std::size_t z_dim() const override { return agent_.z_dim(); }
  std::size_t action_dim() const override { return 0; }
  AgentSummary summary() const override { return summary_of(agent_, "discrete", agent_.online()); }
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
  AgentSummary summary() const override {
    return summary_of(agent_, "continuous", agent_.online().fb, &agent_.online().actor);
  }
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

// Correctness beyond the loss curve: on a small deterministic MDP trained offline from
// uniform data, the learned successor measure F(s,a,z)^T B(s+) rho(s+) of the agent's own
// greedy policy pi_z must match the exact one, P_a (I - gamma P_pi)^-1 (the measure counts
// next states, as the loss does).
//
// The MDP is a 7-state chain with actions left / stay / right, so that every goal latent has
// a unique optimal policy: on a grid, many states have two equally short paths to a goal, the
// learned F then averages over near-tied actions while the exact measure follows one of them,
// and the comparison measures the tie-breaking rather than the model (a 3x3 grid gave 0.2
// relative error for that reason alone; this chain gives about 0.07).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "core/analysis/fb_ground_truth.h"
#include "core/analysis/tabular_model.h"
#include "core/fb/fb_agent.h"
#include "corridor_env.h"

namespace mofb::core {
namespace {

constexpr int kStates = 7;
constexpr int kTabularActions = 3;  // left, stay, right

int next_state(int s, int a) {
  if (a == 0 && s > 0) return s - 1;
  if (a == 2 && s < kStates - 1) return s + 1;
  return s;
}

FbAgent train_on_uniform_data(double gamma) {
  FbArchitecture arch;
  arch.encoding = ObsEncoding::one_hot;
  arch.obs_dim = 2;
  arch.num_actions = kTabularActions;
  arch.obs_low = {0, 0};
  arch.obs_high = {1, kStates - 1};
  arch.z_dim = 16;
  arch.f_hidden = 64;
  arch.b_hidden = 64;
  arch.seed = 3;
  FbHyperparameters hp;
  hp.gamma = gamma;
  hp.batch_size = 128;
  hp.learning_rate_f = 1e-3;
  hp.learning_rate_b = 1e-3;
  hp.tau = 0.02;
  FbAgent agent(arch, hp, 0);
  for (int repeat = 0; repeat < 20; ++repeat) {
    for (int s = 0; s < kStates; ++s) {
      for (int a = 0; a < kTabularActions; ++a) {
        const int t = next_state(s, a);
        const double obs[2] = {0.0, static_cast<double>(s)};
        const double next[2] = {0.0, static_cast<double>(t)};
        agent.buffer().add(obs, a, next, false, nullptr);
      }
    }
  }
  agent.train_offline(3000, nullptr, 0);
  return agent;
}

// Both tests are quality tests of 3,000 and 2 x 2,500 updates: the sanitizer runs skip them
// (MOFB_TEST_QUICK), where they were the longest core tests (24 s and 41 s under ASan); shorter
// tests run the same code there (offline training, absorbing terminals: test_fb_hindsight.cpp,
// test_fb_checkpoint.cpp).
bool quick_run() { return std::getenv("MOFB_TEST_QUICK") != nullptr; }

TEST(FbTabular, LearnedSuccessorMeasureMatchesTheExactOne) {
  if (quick_run()) GTEST_SKIP() << "MOFB_TEST_QUICK is set";
  const double gamma = 0.8;
  FbAgent agent = train_on_uniform_data(gamma);
  // rho: the next-state distribution of the (uniform over (s, a)) dataset.
  Eigen::VectorXd rho = Eigen::VectorXd::Zero(kStates);
  for (int s = 0; s < kStates; ++s) {
    for (int a = 0; a < kTabularActions; ++a)
      rho(next_state(s, a)) += 1.0 / (kStates * kTabularActions);
  }
  std::vector<double> all_obs;
  for (int s = 0; s < kStates; ++s) {
    all_obs.push_back(0);
    all_obs.push_back(s);
  }
  std::vector<double> goal_latents(kStates * 16);
  agent.embed(all_obs.data(), kStates, goal_latents.data());
  Eigen::MatrixXd b =
      Eigen::Map<Eigen::Matrix<double, kStates, 16, Eigen::RowMajor>>(goal_latents.data());

  double worst = 0;
  double total_error = 0, total_norm = 0;
  for (int goal = 0; goal < kStates; ++goal) {
    const double* z = goal_latents.data() + goal * 16;
    std::vector<double> zs;
    for (int s = 0; s < kStates; ++s) zs.insert(zs.end(), z, z + 16);
    std::vector<int> policy(kStates);
    agent.greedy_actions(all_obs.data(), zs.data(), kStates, policy.data());
    Eigen::MatrixXd p_pi = Eigen::MatrixXd::Zero(kStates, kStates);
    for (int s = 0; s < kStates; ++s) p_pi(s, next_state(s, policy[s])) = 1.0;
    const Eigen::MatrixXd resolvent =
        (Eigen::MatrixXd::Identity(kStates, kStates) - gamma * p_pi).inverse();
    // Learned: F(s, a, z)^T B(s+) rho(s+). Recover F(s, a, z)^T B(s+) from Q-values against
    // each B(s+): Q(s, a, z') with z' = B(s+) would change the policy, so compute the
    // products directly from the heads instead.
    FbQueryCache<float> cache;
    Mat<float> input(kStates, agent.encoder().output_dim());
    agent.encoder().encode(all_obs.data(), kStates, input);
    Mat<float> zm(kStates, 16);
    for (int s = 0; s < kStates; ++s) {
      for (int c = 0; c < 16; ++c) zm(s, c) = static_cast<float>(z[c]);
    }
    const auto heads = forward_heads(agent.online(), input, zm, cache);
    for (int s = 0; s < kStates; ++s) {
      for (int a = 0; a < kTabularActions; ++a) {
        const Eigen::VectorXd exact = resolvent.row(next_state(s, a)).transpose();
        Eigen::VectorXd learned(kStates);
        for (int target = 0; target < kStates; ++target) {
          double m = 0;
          for (int c = 0; c < 16; ++c) {
            const double f = 0.5 * ((*heads[0])(s, c * kTabularActions + a) +
                                    (*heads[1])(s, c * kTabularActions + a));
            m += f * b(target, c);
          }
          learned(target) = m * rho(target);
        }
        total_error += (learned - exact).squaredNorm();
        total_norm += exact.squaredNorm();
        worst = std::max(worst, (learned - exact).cwiseAbs().maxCoeff());
      }
    }
  }
  const double relative = std::sqrt(total_error / total_norm);
  std::cout << "[ tabular ] successor measure, 7-state chain, gamma " << gamma
            << ": relative Frobenius error " << relative << ", max abs error " << worst
            << " (entries up to " << 1.0 / (1 - gamma) << ")\n";
  EXPECT_LT(relative, 0.12);
}

// Terminal states: on a corridor whose last cell ends the episode, the learned measure must be
// the exact one under the agent's semantics, absorbing or not (analysis/tabular_model.h): the
// goal latent of the terminal cell must see 1/(1 - gamma) from its neighbour when terminals
// absorb, and 1 when they end the sum.
double corridor_measure_error(bool absorbing, double* terminal_goal_from_neighbour) {
  const double gamma = 0.8;
  const int cells = 6;
  Corridor env(cells);
  TabularModel model = tabulate(env);
  FbArchitecture arch;
  arch.encoding = ObsEncoding::one_hot;
  arch.obs_dim = 1;
  arch.num_actions = 2;
  arch.obs_low = {0};
  arch.obs_high = {cells - 1.0};
  arch.z_dim = 16;
  arch.f_hidden = arch.b_hidden = 64;
  arch.seed = 5;
  FbHyperparameters hp;
  hp.gamma = gamma;
  hp.tau = 0.02;
  hp.absorbing_terminals = absorbing;
  FbAgent agent(arch, hp, 1);
  for (int repeat = 0; repeat < 20; ++repeat) {
    for (std::size_t s = 0; s < model.num_states(); ++s) {
      if (model.terminal[s]) continue;
      for (std::size_t a = 0; a < 2; ++a) {
        const std::size_t i = s * 2 + a;
        agent.buffer().add(model.observations[s].data(), static_cast<int>(a),
                           model.observations[model.next[i]].data(), model.ends[i] != 0,
                           &model.reward[i]);
      }
    }
  }
  agent.train_offline(2500, nullptr, 0);
  model.absorbing = absorbing;
  const std::vector<double> rho = replay_state_distribution(agent, model);
  const std::size_t S = model.num_states(), d = arch.z_dim;
  std::vector<double> all_obs;
  for (const auto& o : model.observations) all_obs.push_back(o[0]);
  std::vector<double> b(S * d), f(S * d * 2), latents(S * d);
  agent.embed(all_obs.data(), S, b.data());
  double error = 0, norm = 0;
  for (std::size_t g = 0; g < S; ++g) {
    for (std::size_t s = 0; s < S; ++s) std::copy_n(b.data() + g * d, d, latents.data() + s * d);
    std::vector<int> policy(S);
    agent.greedy_actions(all_obs.data(), latents.data(), S, policy.data());
    agent.forward_measure(all_obs.data(), latents.data(), S, f.data());
    const Eigen::MatrixXd exact = successor_measure(model, policy, gamma);
    for (std::size_t s = 0; s < S; ++s) {
      if (model.terminal[s]) continue;
      for (std::size_t a = 0; a < 2; ++a) {
        for (std::size_t t = 0; t < S; ++t) {
          double m = 0;
          for (std::size_t c = 0; c < d; ++c) m += f[s * d * 2 + c * 2 + a] * b[t * d + c];
          const double learned = m * rho[t];
          const double want =
              exact(static_cast<Eigen::Index>(s * 2 + a), static_cast<Eigen::Index>(t));
          error += (learned - want) * (learned - want);
          norm += want * want;
          if (g == S - 1 && t == g && s == S - 2 && a == 1) *terminal_goal_from_neighbour = learned;
        }
      }
    }
  }
  return std::sqrt(error / norm);
}

TEST(FbTabular, TerminalStatesEndOrAbsorbTheLearnedMeasure) {
  if (quick_run()) GTEST_SKIP() << "MOFB_TEST_QUICK is set";
  for (const bool absorbing : {false, true}) {
    double from_neighbour = 0;
    const double relative = corridor_measure_error(absorbing, &from_neighbour);
    std::cout << "[ tabular ] corridor of 6, gamma 0.8, absorbing " << absorbing
              << ": relative Frobenius error " << relative << ", learned M(4, right, 5) "
              << from_neighbour << " (exact " << (absorbing ? 5.0 : 1.0) << ")\n";
    // The whole measure, every goal latent: measured 0.31 (ending) and 0.25 (absorbing) at
    // 4000 updates; the terminal goal's own entry is what absorbing changes.
    EXPECT_LT(relative, 0.45);
    EXPECT_NEAR(from_neighbour, absorbing ? 5.0 : 1.0, absorbing ? 1.0 : 0.2);
  }
}

}  // namespace
}  // namespace mofb::core

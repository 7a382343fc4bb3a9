#include "core/analysis/fb_ground_truth.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/util/error.h"

namespace mofb::core {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Steps the policy takes from `from` to `goal`, or -1.
int steps_to(const TabularModel& model, const std::vector<int>& policy, std::size_t from,
             std::size_t goal) {
  const std::vector<std::size_t> visited = follow(model, policy, from, 4 * model.num_states());
  const auto it = std::find(visited.begin(), visited.end(), goal);
  return it == visited.end() ? -1 : static_cast<int>(it - visited.begin()) + 1;
}

// Actions within 1e-9 (relative) of the best Mstar(s, ., g).
bool is_optimal(const Eigen::MatrixXd& mstar, std::size_t s, std::size_t a, std::size_t g,
                std::size_t num_actions) {
  double best = 0;
  for (std::size_t b = 0; b < num_actions; ++b) {
    best = std::max(best, mstar(static_cast<Eigen::Index>(s * num_actions + b), static_cast<Eigen::Index>(g)));
  }
  return mstar(static_cast<Eigen::Index>(s * num_actions + a), static_cast<Eigen::Index>(g)) >=
         best - 1e-9 * std::max(1.0, best);
}

// The pseudo-inverse of a symmetric positive semi-definite matrix (eigenvalues below
// 1e-8 of the largest are dropped: B's covariance has rank at most the number of states).
Eigen::MatrixXd pseudo_inverse_psd(const Eigen::MatrixXd& sigma) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(sigma);
  const Eigen::VectorXd& values = eigen.eigenvalues();
  const double cutoff = 1e-8 * std::max(values.maxCoeff(), 1e-300);
  Eigen::VectorXd inverted(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i) inverted(i) = values(i) > cutoff ? 1.0 / values(i) : 0.0;
  return eigen.eigenvectors() * inverted.asDiagonal() * eigen.eigenvectors().transpose();
}

}  // namespace

std::vector<double> replay_state_distribution(const FbAgent& agent, const TabularModel& model) {
  const std::size_t S = model.num_states();
  std::vector<double> rho(S, 0.0);
  const ReplayBuffer& buffer = agent.buffer();
  if (buffer.size() == 0) {
    for (std::size_t s = 0; s < S; ++s) rho[s] = s == model.start || S == 1 ? 0.0 : 1.0 / static_cast<double>(S - 1);
    if (S == 1) rho[0] = 1.0;
    return rho;
  }
  const std::vector<double> weight = agent.transition_weights();
  for (std::size_t i = 0; i < buffer.size(); ++i) {
    if (const auto s = model.find(buffer.next_obs(i))) rho[*s] += weight[i];
  }
  return rho;
}

GroundTruthReport diagnose_goal_latents(const FbAgent& agent, const TabularModel& environment,
                                        const std::vector<std::size_t>& goals,
                                        const std::vector<double>& rho) {
  // The exact measures under the agent's own semantics of terminal states.
  TabularModel model = environment;
  model.absorbing = agent.hyperparameters().absorbing_terminals;
  const std::size_t S = model.num_states(), A = model.num_actions, d = agent.z_dim();
  require(model.obs_dim == agent.architecture().obs_dim && A == agent.architecture().num_actions,
          ErrorKind::invalid_argument, "the model's spaces differ from the agent's");
  require(rho.size() == S, ErrorKind::out_of_range, "rho must have one value per state");
  for (std::size_t g : goals) require(g < S, ErrorKind::out_of_range, "a goal is not a state of the model");
  GroundTruthReport report;
  report.gamma = agent.hyperparameters().gamma;
  const double gamma = report.gamma;

  std::vector<double> all_obs;
  for (const auto& o : model.observations) all_obs.insert(all_obs.end(), o.begin(), o.end());
  RowMatrix b(static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(d));
  agent.embed(all_obs.data(), S, b.data());
  Eigen::MatrixXd sigma = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(d));
  for (std::size_t s = 0; s < S; ++s) {
    sigma += rho[s] * b.row(static_cast<Eigen::Index>(s)).transpose() * b.row(static_cast<Eigen::Index>(s));
  }
  const Eigen::MatrixXd sigma_inverse = pseudo_inverse_psd(sigma);
  const Eigen::MatrixXd mstar = optimal_goal_measure(model, gamma);
  const std::vector<std::vector<int>> distance = shortest_distances(model);

  struct Sums {
    std::size_t pairs = 0, optimal_actions = 0, entries = 0;
    double optimal = 0, learned = 0, exact = 0, sq_exact = 0, sq_optimal = 0, gap = 0, other = 0;
  };
  std::map<int, Sums> sums;
  RowMatrix f(static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(d * A));
  RowMatrix latents(static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(d));
  std::vector<int> policy(S);
  // other[h](s, a * S + g) is not stored: per goal h, F(s, ., z_h) for every state, kept to
  // form F(s, a, z_h)^T B(g) for the other goals g.
  std::vector<RowMatrix> f_of_goal;
  for (std::size_t h : goals) {
    latents.rowwise() = b.row(static_cast<Eigen::Index>(h));
    agent.forward_measure(all_obs.data(), latents.data(), S, f.data());
    f_of_goal.push_back(f);
  }
  auto measure_with = [&](const RowMatrix& fh, std::size_t s, std::size_t a, std::size_t g) {
    double m = 0;
    for (std::size_t c = 0; c < d; ++c) {
      m += fh(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(c * A + a)) * b(static_cast<Eigen::Index>(g), static_cast<Eigen::Index>(c));
    }
    return m * rho[g];
  };
  for (std::size_t gi = 0; gi < goals.size(); ++gi) {
    const std::size_t g = goals[gi];
    const Eigen::VectorXd z = b.row(static_cast<Eigen::Index>(g)).transpose();
    latents.rowwise() = z.transpose();
    agent.greedy_actions(all_obs.data(), latents.data(), S, policy.data());
    agent.forward_measure(all_obs.data(), latents.data(), S, f.data());
    const Eigen::MatrixXd exact = successor_measure(model, policy, gamma);
    // learned(s, a) = F(s, a, z_g)^T B(g) rho(g)
    Eigen::MatrixXd learned(static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(A));
    for (std::size_t s = 0; s < S; ++s) {
      for (std::size_t a = 0; a < A; ++a) {
        double m = 0;
        for (std::size_t c = 0; c < d; ++c) m += f(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(c * A + a)) * z(static_cast<Eigen::Index>(c));
        learned(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(a)) = m * rho[g];
      }
    }

    GoalDiagnosis goal;
    goal.goal = g;
    goal.distance = distance[model.start][g];
    goal.rho = rho[g];
    goal.steps = steps_to(model, policy, model.start, g);
    goal.shortest = goal.distance > 0 && goal.steps == goal.distance;

    // Exact planning on the implied reward r(s, a) = B(next(s, a))^T Sigma^+ z_g.
    const Eigen::VectorXd reward_weights = sigma_inverse * z;
    Eigen::MatrixXd reward(static_cast<Eigen::Index>(S * A), 1);
    for (std::size_t s = 0; s < S; ++s) {
      for (std::size_t a = 0; a < A; ++a) {
        reward(static_cast<Eigen::Index>(s * A + a), 0) =
            !model.acts(s) ? 0.0 : b.row(static_cast<Eigen::Index>(model.successor(s, a))).dot(reward_weights);
      }
    }
    const std::vector<int> planned = greedy_policy(model, optimal_q(model, reward, gamma), 0);
    goal.planning_shortest = goal.distance > 0 && steps_to(model, planned, model.start, g) == goal.distance;

    for (std::size_t n = 0; n < S; ++n) {
      if (n == g || model.terminal[n]) continue;
      bool neighbour = false;
      for (std::size_t a = 0; a < A; ++a) neighbour = neighbour || model.successor(n, a) == g;
      if (!neighbour) continue;
      const auto bn = b.row(static_cast<Eigen::Index>(n)), bg = b.row(static_cast<Eigen::Index>(g));
      const double cosine = bn.dot(bg) / std::max(bn.norm() * bg.norm(), 1e-300);
      goal.bleed = std::max(goal.bleed, cosine);
    }

    std::size_t reachable = 0, correct = 0;
    for (std::size_t s = 0; s < S; ++s) {
      const int k = distance[s][g];
      if (model.terminal[s] || s == g || k <= 0) continue;
      ++reachable;
      const bool right = is_optimal(mstar, s, static_cast<std::size_t>(policy[s]), g, A);
      correct += right;
      std::size_t best = 0;
      double first = -1, second = 0;
      for (std::size_t a = 0; a < A; ++a) {
        const double m = mstar(static_cast<Eigen::Index>(s * A + a), static_cast<Eigen::Index>(g));
        if (m > first) {
          second = std::max(second, first);
          first = m;
          best = a;
        } else {
          second = std::max(second, m);
        }
      }
      const auto row = static_cast<Eigen::Index>(s * A + best);
      Sums& sum = sums[k];
      ++sum.pairs;
      sum.optimal_actions += right;
      sum.optimal += mstar(row, static_cast<Eigen::Index>(g));
      sum.learned += learned(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(best));
      sum.exact += exact(row, static_cast<Eigen::Index>(g));
      sum.gap += first - second;
      if (goals.size() > 1) {
        double other = 0;
        for (std::size_t hi = 0; hi < goals.size(); ++hi) {
          if (hi != gi) other += measure_with(f_of_goal[hi], s, best, g);
        }
        sum.other += other / static_cast<double>(goals.size() - 1);
      }
      for (std::size_t a = 0; a < A; ++a) {
        const auto r = static_cast<Eigen::Index>(s * A + a);
        const double l = learned(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(a));
        sum.sq_exact += (l - exact(r, static_cast<Eigen::Index>(g))) * (l - exact(r, static_cast<Eigen::Index>(g)));
        sum.sq_optimal += (l - mstar(r, static_cast<Eigen::Index>(g))) * (l - mstar(r, static_cast<Eigen::Index>(g)));
        ++sum.entries;
      }
      if (s == model.start) {
        goal.start_learned = learned(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(best));
        goal.start_exact = exact(row, static_cast<Eigen::Index>(g));
        goal.start_optimal = mstar(row, static_cast<Eigen::Index>(g));
      }
    }
    goal.policy_accuracy = reachable == 0 ? 0.0 : static_cast<double>(correct) / static_cast<double>(reachable);
    report.shortest += goal.shortest;
    report.planning_shortest += goal.planning_shortest;
    report.goals.push_back(goal);
  }
  for (const auto& [k, sum] : sums) {
    DistanceDiagnosis row;
    row.distance = k;
    row.pairs = sum.pairs;
    const double pairs = static_cast<double>(sum.pairs);
    row.policy_accuracy = static_cast<double>(sum.optimal_actions) / pairs;
    row.optimal = sum.optimal / pairs;
    row.learned = sum.learned / pairs;
    row.exact = sum.exact / pairs;
    row.learned_other_latents = sum.other / pairs;
    row.optimal_gap = sum.gap / pairs;
    row.rms_vs_exact = std::sqrt(sum.sq_exact / static_cast<double>(sum.entries));
    row.rms_vs_optimal = std::sqrt(sum.sq_optimal / static_cast<double>(sum.entries));
    report.by_distance.push_back(row);
  }
  return report;
}

}  // namespace mofb::core

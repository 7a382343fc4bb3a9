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
    best = std::max(
        best, mstar(static_cast<Eigen::Index>(s * num_actions + b), static_cast<Eigen::Index>(g)));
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
  for (Eigen::Index i = 0; i < values.size(); ++i)
    inverted(i) = values(i) > cutoff ? 1.0 / values(i) : 0.0;
  return eigen.eigenvectors() * inverted.asDiagonal() * eigen.eigenvectors().transpose();
}

}  // namespace

std::vector<double> replay_state_distribution(const FbAgent& agent, const TabularModel& model) {
  const std::size_t S = model.num_states();
  std::vector<double> rho(S, 0.0);
  const ReplayBuffer& buffer = agent.buffer();
  if (buffer.size() == 0) {
    for (std::size_t s = 0; s < S; ++s)
      rho[s] = s == model.start || S == 1 ? 0.0 : 1.0 / static_cast<double>(S - 1);
    if (S == 1) rho[0] = 1.0;
    return rho;
  }
  const std::vector<double> weight = agent.transition_weights();
  for (std::size_t i = 0; i < buffer.size(); ++i) {
    if (const auto s = model.find(buffer.next_obs(i))) rho[*s] += weight[i];
  }
  return rho;
}

namespace {

// Sums over the (state, goal) pairs at one shortest distance, averaged into a
// DistanceDiagnosis at the end.
struct DistanceSums {
  std::size_t pairs = 0, optimal_actions = 0, entries = 0;
  double optimal = 0, learned = 0, exact = 0, sq_exact = 0, sq_optimal = 0, gap = 0, other = 0;
};

// What every goal's diagnosis reads: the model, B of every state, the exact optimal goal
// measure and the shortest distances, and F of every state under each goal's latent.
struct GoalContext {
  const FbAgent& agent;
  const TabularModel& model;
  const std::vector<double>& rho;
  std::size_t S, A, d;
  double gamma;
  std::vector<double> all_obs;
  RowMatrix b;                    // B(s), S x d
  Eigen::MatrixXd sigma_inverse;  // (E_rho B B^T)^+
  Eigen::MatrixXd mstar;          // optimal goal measure, S*A x S
  std::vector<std::vector<int>> distance;
  std::vector<RowMatrix> f_of_goal;  // per goal h: F(s, ., z_h) of every state, S x d*A

  // F(s, a, z_h)^T B(g) rho(g) with goal h's F.
  double measure_with(const RowMatrix& fh, std::size_t s, std::size_t a, std::size_t g) const {
    double m = 0;
    for (std::size_t c = 0; c < d; ++c) {
      m += fh(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(c * A + a)) *
           b(static_cast<Eigen::Index>(g), static_cast<Eigen::Index>(c));
    }
    return m * rho[g];
  }
};

GoalContext goal_context(const FbAgent& agent, const TabularModel& model,
                         const std::vector<std::size_t>& goals, const std::vector<double>& rho) {
  GoalContext c{agent,
                model,
                rho,
                model.num_states(),
                model.num_actions,
                agent.z_dim(),
                agent.training_gamma(),
                {},
                {},
                {},
                {},
                {},
                {}};
  for (const auto& o : model.observations) c.all_obs.insert(c.all_obs.end(), o.begin(), o.end());
  c.b.resize(static_cast<Eigen::Index>(c.S), static_cast<Eigen::Index>(c.d));
  agent.embed(c.all_obs.data(), c.S, c.b.data());
  Eigen::MatrixXd sigma =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(c.d), static_cast<Eigen::Index>(c.d));
  for (std::size_t s = 0; s < c.S; ++s) {
    const auto bs = c.b.row(static_cast<Eigen::Index>(s));
    sigma += rho[s] * bs.transpose() * bs;
  }
  c.sigma_inverse = pseudo_inverse_psd(sigma);
  c.mstar = optimal_goal_measure(model, c.gamma);
  c.distance = shortest_distances(model);
  RowMatrix f(static_cast<Eigen::Index>(c.S), static_cast<Eigen::Index>(c.d * c.A));
  RowMatrix latents(static_cast<Eigen::Index>(c.S), static_cast<Eigen::Index>(c.d));
  for (std::size_t h : goals) {
    latents.rowwise() = c.b.row(static_cast<Eigen::Index>(h));
    agent.forward_measure(c.all_obs.data(), latents.data(), c.S, f.data());
    c.f_of_goal.push_back(f);
  }
  return c;
}

// Whether exact planning on the reward that z implies, r(s, a) = B(next(s, a))^T Sigma^+ z,
// reaches g from the start by a shortest path.
bool planning_reaches_by_shortest_path(const GoalContext& c, const Eigen::VectorXd& z,
                                       std::size_t g, int distance) {
  const Eigen::VectorXd reward_weights = c.sigma_inverse * z;
  Eigen::MatrixXd reward(static_cast<Eigen::Index>(c.S * c.A), 1);
  for (std::size_t s = 0; s < c.S; ++s) {
    for (std::size_t a = 0; a < c.A; ++a) {
      reward(static_cast<Eigen::Index>(s * c.A + a), 0) =
          !c.model.acts(s)
              ? 0.0
              : c.b.row(static_cast<Eigen::Index>(c.model.successor(s, a))).dot(reward_weights);
    }
  }
  const std::vector<int> planned = greedy_policy(c.model, optimal_q(c.model, reward, c.gamma), 0);
  return distance > 0 && steps_to(c.model, planned, c.model.start, g) == distance;
}

// The largest cosine between B(g) and B of a non-terminal state one step from g.
double bleed_into_neighbours(const GoalContext& c, std::size_t g) {
  double bleed = 0;
  for (std::size_t n = 0; n < c.S; ++n) {
    if (n == g || c.model.terminal[n]) continue;
    bool neighbour = false;
    for (std::size_t a = 0; a < c.A; ++a) neighbour = neighbour || c.model.successor(n, a) == g;
    if (!neighbour) continue;
    const auto bn = c.b.row(static_cast<Eigen::Index>(n)),
               bg = c.b.row(static_cast<Eigen::Index>(g));
    bleed = std::max(bleed, bn.dot(bg) / std::max(bn.norm() * bg.norm(), 1e-300));
  }
  return bleed;
}

// Adds goal gi's pairs (s, g) to the per-distance sums and fills the goal's policy accuracy
// and start-state measures. learned(s, a) = F(s, a, z_g)^T B(g) rho(g); exact = the exact
// measure of the agent's policy pi_g.
void accumulate_goal(const GoalContext& c, const std::vector<std::size_t>& goals, std::size_t gi,
                     const std::vector<int>& policy, const Eigen::MatrixXd& learned,
                     const Eigen::MatrixXd& exact, GoalDiagnosis& goal,
                     std::map<int, DistanceSums>& sums) {
  const std::size_t g = goals[gi];
  const auto G = static_cast<Eigen::Index>(g);
  std::size_t reachable = 0, correct = 0;
  for (std::size_t s = 0; s < c.S; ++s) {
    const int k = c.distance[s][g];
    if (c.model.terminal[s] || s == g || k <= 0) continue;
    ++reachable;
    const bool right = is_optimal(c.mstar, s, static_cast<std::size_t>(policy[s]), g, c.A);
    correct += right;
    std::size_t best = 0;
    double first = -1, second = 0;
    for (std::size_t a = 0; a < c.A; ++a) {
      const double m = c.mstar(static_cast<Eigen::Index>(s * c.A + a), G);
      if (m > first) {
        second = std::max(second, first);
        first = m;
        best = a;
      } else {
        second = std::max(second, m);
      }
    }
    const auto row = static_cast<Eigen::Index>(s * c.A + best);
    const auto S_ = static_cast<Eigen::Index>(s);
    DistanceSums& sum = sums[k];
    ++sum.pairs;
    sum.optimal_actions += right;
    sum.optimal += c.mstar(row, G);
    sum.learned += learned(S_, static_cast<Eigen::Index>(best));
    sum.exact += exact(row, G);
    sum.gap += first - second;
    if (goals.size() > 1) {
      double other = 0;
      for (std::size_t hi = 0; hi < goals.size(); ++hi) {
        if (hi != gi) other += c.measure_with(c.f_of_goal[hi], s, best, g);
      }
      sum.other += other / static_cast<double>(goals.size() - 1);
    }
    for (std::size_t a = 0; a < c.A; ++a) {
      const auto r = static_cast<Eigen::Index>(s * c.A + a);
      const double l = learned(S_, static_cast<Eigen::Index>(a));
      sum.sq_exact += (l - exact(r, G)) * (l - exact(r, G));
      sum.sq_optimal += (l - c.mstar(r, G)) * (l - c.mstar(r, G));
      ++sum.entries;
    }
    if (s == c.model.start) {
      goal.start_learned = learned(S_, static_cast<Eigen::Index>(best));
      goal.start_exact = exact(row, G);
      goal.start_optimal = c.mstar(row, G);
    }
  }
  goal.policy_accuracy =
      reachable == 0 ? 0.0 : static_cast<double>(correct) / static_cast<double>(reachable);
}

// Goal gi's diagnosis, its pairs added to the per-distance sums.
GoalDiagnosis diagnose_goal(const GoalContext& c, const std::vector<std::size_t>& goals,
                            std::size_t gi, std::map<int, DistanceSums>& sums) {
  const std::size_t g = goals[gi];
  const Eigen::VectorXd z = c.b.row(static_cast<Eigen::Index>(g)).transpose();
  RowMatrix latents(static_cast<Eigen::Index>(c.S), static_cast<Eigen::Index>(c.d));
  latents.rowwise() = z.transpose();
  std::vector<int> policy(c.S);
  c.agent.greedy_actions(c.all_obs.data(), latents.data(), c.S, policy.data());
  const RowMatrix& f = c.f_of_goal[gi];  // F(s, ., z_g): the same latents
  const Eigen::MatrixXd exact = successor_measure(c.model, policy, c.gamma);
  Eigen::MatrixXd learned(static_cast<Eigen::Index>(c.S), static_cast<Eigen::Index>(c.A));
  for (std::size_t s = 0; s < c.S; ++s) {
    for (std::size_t a = 0; a < c.A; ++a) {
      learned(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(a)) =
          c.measure_with(f, s, a, g);
    }
  }
  GoalDiagnosis goal;
  goal.goal = g;
  goal.distance = c.distance[c.model.start][g];
  goal.rho = c.rho[g];
  goal.steps = steps_to(c.model, policy, c.model.start, g);
  goal.shortest = goal.distance > 0 && goal.steps == goal.distance;
  goal.planning_shortest = planning_reaches_by_shortest_path(c, z, g, goal.distance);
  goal.bleed = bleed_into_neighbours(c, g);
  accumulate_goal(c, goals, gi, policy, learned, exact, goal, sums);
  return goal;
}

DistanceDiagnosis distance_row(int k, const DistanceSums& sum) {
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
  return row;
}

}  // namespace

GroundTruthReport diagnose_goal_latents(const FbAgent& agent, const TabularModel& environment,
                                        const std::vector<std::size_t>& goals,
                                        const std::vector<double>& rho) {
  // The exact measures under the agent's own semantics of terminal states.
  TabularModel model = environment;
  model.absorbing = agent.hyperparameters().absorbing_terminals;
  const std::size_t S = model.num_states();
  require(model.obs_dim == agent.architecture().obs_dim &&
              model.num_actions == agent.architecture().num_actions,
          ErrorKind::invalid_argument, "the model's spaces differ from the agent's");
  require(rho.size() == S, ErrorKind::out_of_range, "rho must have one value per state");
  for (std::size_t g : goals)
    require(g < S, ErrorKind::out_of_range, "a goal is not a state of the model");
  const GoalContext context = goal_context(agent, model, goals, rho);
  GroundTruthReport report;
  report.gamma = context.gamma;
  std::map<int, DistanceSums> sums;
  for (std::size_t gi = 0; gi < goals.size(); ++gi) {
    GoalDiagnosis goal = diagnose_goal(context, goals, gi, sums);
    report.shortest += goal.shortest;
    report.planning_shortest += goal.planning_shortest;
    report.goals.push_back(goal);
  }
  for (const auto& [k, sum] : sums) report.by_distance.push_back(distance_row(k, sum));
  return report;
}

}  // namespace mofb::core

#include "core/analysis/tabular_model.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>

#include "core/util/error.h"

namespace mofb::core {
namespace {

std::string key_of(const double* obs, std::size_t dim) {
  return std::string(reinterpret_cast<const char*>(obs), dim * sizeof(double));
}

// Breadth-first search of the states reachable from reset(0). The action path from reset to
// each state is kept: replaying it on a fresh clone restores the state, which needs nothing
// from the environment but determinism.
class Tabulation {
 public:
  Tabulation(const Environment& env, std::size_t max_states)
      : env_(env),
        spec_(env.spec()),
        max_states_(max_states),
        A_(spec_.num_actions),
        obs_(spec_.obs_dim),
        reward_(spec_.reward_dim) {
    model_.obs_dim = spec_.obs_dim;
    model_.num_actions = spec_.num_actions;
    model_.reward_dim = spec_.reward_dim;
  }

  TabularModel run() {
    {
      std::unique_ptr<Environment> e = env_.clone();
      e->reset(0, obs_.data());
      model_.start = add_state(obs_, {});
    }
    std::deque<std::size_t> frontier{model_.start};
    while (!frontier.empty()) {
      const std::size_t s = frontier.front();
      frontier.pop_front();
      if (model_.terminal[s]) continue;
      for (std::size_t a = 0; a < A_; ++a) expand(s, a, frontier);
    }
    return std::move(model_);
  }

 private:
  std::size_t add_state(const std::vector<double>& o, std::vector<int> p) {
    require(model_.num_states() < max_states_, ErrorKind::out_of_range,
            "environment '" + spec_.name + "' has more than " + std::to_string(max_states_) +
                " reachable states");
    const std::size_t s = model_.num_states();
    model_.index.emplace(key_of(o.data(), o.size()), s);
    model_.observations.push_back(o);
    path_.push_back(std::move(p));
    model_.terminal.push_back(0);
    model_.next.resize(model_.next.size() + A_, s);
    model_.ends.resize(model_.ends.size() + A_, 1);
    model_.reward.resize(model_.reward.size() + A_ * spec_.reward_dim, 0.0);
    return s;
  }

  // Action a from state s, on a fresh clone: the observation and reward land in obs_, reward_.
  StepOutcome step_from(std::size_t s, std::size_t a) {
    std::unique_ptr<Environment> e = env_.clone();
    e->reset(0, obs_.data());
    StepOutcome outcome;
    for (int step : path_[s]) {
      outcome = e->step(step, obs_.data(), reward_.data());
      require(!outcome.truncated, ErrorKind::out_of_range,
              "environment '" + spec_.name + "': a shortest path meets the step limit");
    }
    outcome = e->step(static_cast<std::int64_t>(a), obs_.data(), reward_.data());
    require(!outcome.truncated || outcome.terminated, ErrorKind::out_of_range,
            "environment '" + spec_.name + "': a shortest path meets the step limit");
    return outcome;
  }

  // Records the step (s, a), adding the state it reaches when that one is new.
  void expand(std::size_t s, std::size_t a, std::deque<std::size_t>& frontier) {
    const StepOutcome outcome = step_from(s, a);
    std::size_t t = 0;
    if (const auto known = model_.find(obs_.data())) {
      t = *known;
    } else {
      std::vector<int> p = path_[s];
      p.push_back(static_cast<int>(a));
      t = add_state(obs_, std::move(p));
      if (outcome.terminated) {
        model_.terminal[t] = 1;
      } else {
        frontier.push_back(t);
      }
    }
    model_.next[s * A_ + a] = t;
    model_.ends[s * A_ + a] = outcome.terminated ? 1 : 0;
    std::copy(reward_.begin(), reward_.end(),
              model_.reward.begin() + static_cast<std::ptrdiff_t>((s * A_ + a) * spec_.reward_dim));
  }

  const Environment& env_;
  const EnvSpec& spec_;
  const std::size_t max_states_;
  const std::size_t A_;
  TabularModel model_;
  std::vector<std::vector<int>> path_;
  std::vector<double> obs_, reward_;
};

}  // namespace

std::optional<std::size_t> TabularModel::find(const double* obs) const {
  const auto it = index.find(key_of(obs, obs_dim));
  if (it == index.end()) return std::nullopt;
  return it->second;
}

TabularModel tabulate(const Environment& env, std::size_t max_states) {
  const EnvSpec& spec = env.spec();
  require(
      env.deterministic(), ErrorKind::not_supported,
      "environment '" + spec.name + "' is not deterministic: it has no exact tabular model here");
  return Tabulation(env, max_states).run();
}

Eigen::MatrixXd successor_measure(const TabularModel& model, const std::vector<int>& policy,
                                  double gamma) {
  const std::size_t S = model.num_states(), A = model.num_actions;
  require(policy.size() == S, ErrorKind::out_of_range,
          "policy has " + std::to_string(policy.size()) + " actions; the model has " +
              std::to_string(S) + " states");
  // m(s, .) = M(s, pi(s), .) solves m = P_pi + gamma K_pi m, where P_pi moves to the next state
  // and K_pi continues only from steps that did not end the episode.
  Eigen::MatrixXd p_pi =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(S));
  Eigen::MatrixXd system =
      Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(S));
  for (std::size_t s = 0; s < S; ++s) {
    if (!model.acts(s)) continue;
    const int a = model.terminal[s] ? 0 : policy[s];
    require(a >= 0 && static_cast<std::size_t>(a) < A, ErrorKind::out_of_range,
            "policy[" + std::to_string(s) + "] is not an action");
    const std::size_t t = model.successor(s, static_cast<std::size_t>(a));
    p_pi(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(t)) = 1.0;
    if (!model.step_ends(s, static_cast<std::size_t>(a))) {
      system(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(t)) -= gamma;
    }
  }
  const Eigen::MatrixXd m = system.partialPivLu().solve(p_pi);
  Eigen::MatrixXd out =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(S * A), static_cast<Eigen::Index>(S));
  for (std::size_t s = 0; s < S; ++s) {
    if (!model.acts(s)) continue;
    for (std::size_t a = 0; a < A; ++a) {
      const auto row = static_cast<Eigen::Index>(s * A + a);
      const auto t = static_cast<Eigen::Index>(model.successor(s, a));
      out(row, t) += 1.0;
      if (!model.step_ends(s, a)) out.row(row) += gamma * m.row(t);
    }
  }
  return out;
}

Eigen::MatrixXd optimal_q(const TabularModel& model, const Eigen::MatrixXd& rewards, double gamma) {
  const std::size_t S = model.num_states(), A = model.num_actions;
  const auto rows = static_cast<Eigen::Index>(S * A);
  require(rewards.rows() == rows, ErrorKind::out_of_range,
          "rewards has " + std::to_string(rewards.rows()) + " rows; the model has " +
              std::to_string(S * A) + " (state, action) pairs");
  require(gamma >= 0 && gamma < 1, ErrorKind::out_of_range, "gamma must be in [0, 1)");
  const Eigen::Index k = rewards.cols();
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(rows, k);
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(S), k);  // max_a q(s, a)
  Eigen::MatrixXd updated(rows, k);
  for (int iteration = 0; iteration < 1000000; ++iteration) {
    for (std::size_t s = 0; s < S; ++s) {
      for (std::size_t a = 0; a < A; ++a) {
        const auto row = static_cast<Eigen::Index>(s * A + a);
        updated.row(row) = rewards.row(row);
        if (!model.acts(s)) {
          updated.row(row).setZero();
        } else if (!model.step_ends(s, a)) {
          updated.row(row) += gamma * v.row(static_cast<Eigen::Index>(model.successor(s, a)));
        }
      }
    }
    const double change = (updated - q).cwiseAbs().maxCoeff();
    q.swap(updated);
    for (std::size_t s = 0; s < S; ++s) {
      const auto row = static_cast<Eigen::Index>(s * A);
      v.row(static_cast<Eigen::Index>(s)) = q.row(row);
      for (std::size_t a = 1; a < A; ++a) {
        v.row(static_cast<Eigen::Index>(s)) =
            v.row(static_cast<Eigen::Index>(s)).cwiseMax(q.row(row + static_cast<Eigen::Index>(a)));
      }
    }
    // The distance to the fixed point is at most change * gamma / (1 - gamma).
    if (change * gamma < 1e-12 * (1 - gamma) * std::max(1.0, q.cwiseAbs().maxCoeff())) return q;
  }
  throw Error(ErrorKind::internal, "value iteration did not converge");
}

Eigen::MatrixXd optimal_goal_measure(const TabularModel& model, double gamma) {
  const std::size_t S = model.num_states(), A = model.num_actions;
  Eigen::MatrixXd entered =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(S * A), static_cast<Eigen::Index>(S));
  for (std::size_t s = 0; s < S; ++s) {
    if (!model.acts(s)) continue;
    for (std::size_t a = 0; a < A; ++a) {
      entered(static_cast<Eigen::Index>(s * A + a),
              static_cast<Eigen::Index>(model.successor(s, a))) = 1.0;
    }
  }
  return optimal_q(model, entered, gamma);
}

std::vector<int> greedy_policy(const TabularModel& model, const Eigen::MatrixXd& q,
                               Eigen::Index column) {
  const std::size_t S = model.num_states(), A = model.num_actions;
  std::vector<int> policy(S, 0);
  for (std::size_t s = 0; s < S; ++s) {
    if (model.terminal[s]) continue;
    std::size_t best = 0;
    for (std::size_t a = 1; a < A; ++a) {
      if (q(static_cast<Eigen::Index>(s * A + a), column) >
          q(static_cast<Eigen::Index>(s * A + best), column))
        best = a;
    }
    policy[s] = static_cast<int>(best);
  }
  return policy;
}

std::vector<std::size_t> follow(const TabularModel& model, const std::vector<int>& policy,
                                std::size_t from, std::size_t max_steps) {
  std::vector<std::size_t> visited;
  std::vector<unsigned char> seen(model.num_states(), 0);
  seen[from] = 1;
  std::size_t s = from;
  while (visited.size() < max_steps && !model.terminal[s]) {
    const auto a = static_cast<std::size_t>(policy[s]);
    const std::size_t t = model.successor(s, a);
    visited.push_back(t);
    if (model.step_ends(s, a) || seen[t]) break;
    seen[t] = 1;
    s = t;
  }
  return visited;
}

std::vector<std::vector<int>> shortest_distances(const TabularModel& model) {
  const std::size_t S = model.num_states(), A = model.num_actions;
  std::vector<std::vector<int>> distance(S, std::vector<int>(S, -1));
  for (std::size_t s = 0; s < S; ++s) {
    distance[s][s] = 0;
    std::deque<std::size_t> frontier{s};
    while (!frontier.empty()) {
      const std::size_t u = frontier.front();
      frontier.pop_front();
      if (model.terminal[u]) continue;
      for (std::size_t a = 0; a < A; ++a) {
        const std::size_t t = model.successor(u, a);
        if (distance[s][t] < 0) {
          distance[s][t] = distance[s][u] + 1;
          frontier.push_back(t);
        }
      }
    }
  }
  return distance;
}

}  // namespace mofb::core

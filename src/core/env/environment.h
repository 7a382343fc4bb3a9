// The environment interface of the libmofb core.
//
// Environment is an episodic MDP with a real observation vector, actions that are either
// discrete (0 .. num_actions - 1) or continuous (vectors of action_dim values in a declared
// box), and a vector reward. The public reset()/step()/step_continuous() enforce the episode
// protocol for every implementation (non-virtual interface): no step before reset or after the
// episode ended, actions of the environment's kind and in range, the step limit (truncation,
// as Gymnasium's TimeLimit reports it) and finite outputs. Implementations supply only the
// dynamics in do_reset() and do_step() (discrete) or do_step_continuous() (continuous).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/pareto/point_set.h"

namespace mofb::core {

struct EnvSpec {
  std::string name;
  std::size_t obs_dim = 0;
  std::size_t num_actions = 0;  // discrete actions; 0 for a continuous environment
  std::size_t reward_dim = 0;
  std::uint32_t max_steps = 0;  // 0 = no step limit
  std::vector<std::string> objective_names;
  std::vector<double> obs_low, obs_high;        // obs_dim each
  std::vector<double> reward_low, reward_high;  // reward_dim each
  // Continuous actions: vectors of action_dim values, each in [action_low, action_high]
  // (finite). action_dim is 0 for a discrete environment.
  std::size_t action_dim = 0;
  std::vector<double> action_low, action_high;  // action_dim each
  // Outcome features: feature_dim values an environment reports after each step
  // (Environment::outcome_features), quantities its objectives depend on that the observation
  // leaves out, such as MO-MuJoCo's forward velocity. The continuous FB agent's B reads them
  // (core/actor/actor_config.h). 0 = none; feature names default to "feature_<i>".
  std::size_t feature_dim = 0;
  std::vector<std::string> feature_names;

  bool continuous_actions() const { return action_dim != 0; }
};

// Fills the observation and reward bounds with -inf/+inf and the objective names with
// "objective_<i>" where missing, and checks the dimensions (each >= 1) and the action space:
// either num_actions >= 1 and no action_dim (discrete), or action_dim >= 1, num_actions 0 and
// finite action bounds low <= high (continuous). Throws Error on an invalid spec.
void complete_spec(EnvSpec& spec);

struct StepOutcome {
  bool terminated = false;  // a true terminal state: no future reward
  bool truncated = false;   // the step limit was reached
};

// How built-in environments encode observations.
enum class ObsMode { raw, scaled };

struct BuiltinOptions {
  ObsMode obs_mode = ObsMode::raw;
  std::uint32_t max_steps = 0;  // 0 = the environment's registered limit
};

// A picture of a world for reports (the front explorer draws a policy's path on it): a grid
// of cells, or a full binary tree whose row r holds 2^r nodes.
struct EnvLayout {
  enum class Kind { none, grid, tree };
  struct Mark {
    int row = 0, col = 0;
    std::string label;      // e.g. a treasure's value
    bool terminal = false;  // entering it ends the episode
  };
  Kind kind = Kind::none;
  int rows = 0, cols = 0;           // grid cells; a tree's depth + 1 rows, 2^depth leaves
  std::vector<std::uint8_t> walls;  // grid: rows * cols, row-major, 1 = wall or rock
  std::vector<Mark> marks;
};

class Environment {
 public:
  explicit Environment(EnvSpec spec);
  virtual ~Environment() = default;
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;

  const EnvSpec& spec() const { return spec_; }

  // Starts an episode; obs receives obs_dim values.
  void reset(std::uint64_t seed, double* obs);

  // Advances the episode of a discrete environment; obs receives obs_dim values and reward
  // reward_dim values.
  StepOutcome step(std::int64_t action, double* obs, double* reward);

  // Advances the episode of a continuous environment with action_dim values, each finite
  // (Error invalid_argument) and in its declared bounds (Error out_of_range), naming the
  // coordinate otherwise.
  StepOutcome step_continuous(const double* action, double* obs, double* reward);

  // Error invalid_argument for a non-finite value of action[0 .. action_dim), out_of_range for
  // one outside the declared bounds; the message names action_name[first + j].
  void check_continuous_action(const double* action, const char* action_name,
                               std::size_t first = 0) const;

  // reset() and step() of n distinct environments of the same dimensions at once: envs[i]
  // gets seeds[i] or actions[i], and row i of obs (n x obs_dim) and rewards (n x reward_dim).
  // When every one batches_with(envs[0]) they go through one do_reset_many / do_step_many
  // call (a user environment's batched callbacks), with step()'s protocol checked for all
  // before it and applied to each row after it; else they are reset or stepped one by one.
  static void reset_many(Environment* const* envs, std::size_t n, const std::uint64_t* seeds,
                         double* obs);
  static void step_many(Environment* const* envs, std::size_t n, const std::int32_t* actions,
                        double* obs, double* rewards, StepOutcome* outcomes);
  // step_many for continuous environments: row i of actions (n x action_dim) is envs[i]'s.
  static void step_many_continuous(Environment* const* envs, std::size_t n, const double* actions,
                                   double* obs, double* rewards, StepOutcome* outcomes);

  // The spec's feature_dim outcome features of the step just taken (nothing when it declares
  // none): read after a step, before the next step or reset.
  virtual void outcome_features(double* features) const;
  std::uint64_t episode_steps() const { return steps_; }

  // A number no other Environment of this process has had: lets a trainer tell whether it is
  // given the same environment again without keeping a pointer that could dangle or be reused.
  std::uint64_t serial() const { return serial_; }
  bool episode_running() const { return state_ == State::running; }

  // A new, independent environment of the same kind in its initial (not yet reset) state.
  virtual std::unique_ptr<Environment> clone() const = 0;

  // The known Pareto front of expected returns, discounted by gamma in (0, 1] the way
  // MO-Gymnasium's pareto_front(gamma) does. Throws Error(not_supported) if there is none.
  virtual bool has_reference_front() const { return false; }
  virtual PointSet reference_front(double gamma) const;

  // True if reset and step ignore randomness entirely (the same actions always give the same
  // episode): then one rollout of a greedy policy is its exact expected return.
  virtual bool deterministic() const { return false; }

  // The hypervolume reference point the MORL literature uses for this environment (the
  // morl-baselines points for the built-ins), or empty if there is none.
  virtual std::vector<double> hypervolume_reference() const { return {}; }

  // The world's picture (Kind::none for most), and where the running episode is on it (row,
  // col: a grid cell, or a tree node's depth and position); false without a layout.
  virtual EnvLayout layout() const { return {}; }
  virtual bool layout_position(int& row, int& col) const {
    (void)row;
    (void)col;
    return false;
  }

 protected:
  virtual void do_reset(std::uint64_t seed, double* obs) = 0;
  // The dynamics of the environment's kind of action; the other one is never called (the
  // protocol refuses the wrong kind first), and by default throws Error(internal).
  virtual StepOutcome do_step(int action, double* obs, double* reward);
  virtual StepOutcome do_step_continuous(const double* action, double* obs, double* reward);

  // Whether `other` can share one do_step_many / do_reset_many call with this environment
  // (the same batched dynamics). By default none can.
  virtual bool batches_with(const Environment& other) const;
  // The dynamics of envs[0..n) at once; envs[0] is this environment and every other one
  // batches_with it. By default each environment's do_reset / do_step in turn.
  virtual void do_reset_many(Environment* const* envs, std::size_t n, const std::uint64_t* seeds,
                             double* obs);
  virtual void do_step_many(Environment* const* envs, std::size_t n, const std::int32_t* actions,
                            double* obs, double* rewards, StepOutcome* outcomes);
  virtual void do_step_many_continuous(Environment* const* envs, std::size_t n,
                                       const double* actions, double* obs, double* rewards,
                                       StepOutcome* outcomes);

 private:
  enum class State { fresh, running, ended };
  void check_finite(const double* values, std::size_t n, const char* what) const;
  // step()'s protocol around the dynamics: what must hold before (nothing changes if not),
  // and the checks, counters and state after.
  void check_running() const;
  void check_can_step(std::int64_t action) const;
  void check_can_step_continuous(const double* action) const;
  void finish_step(const double* obs, const double* reward, StepOutcome& outcome);
  void finish_reset(const double* obs);
  // True if n >= 2 and envs[1..n) all batch with envs[0].
  static bool one_batch(Environment* const* envs, std::size_t n);

  EnvSpec spec_;
  State state_ = State::fresh;
  std::uint64_t serial_;
  std::uint64_t steps_ = 0;
};

}  // namespace mofb::core

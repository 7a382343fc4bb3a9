// A corridor of `cells` cells 0 .. cells-1 for the core tests: actions left (0) and right (1),
// start at 0, a move into the wall at 0 stays, entering the last cell ends the episode with
// reward 1. Small enough to solve by hand; deterministic unless told otherwise.
#pragma once

#include <algorithm>
#include <memory>

#include "core/env/environment.h"

namespace mofb::core {

class Corridor final : public Environment {
 public:
  explicit Corridor(int cells = 4, bool deterministic = true)
      : Environment(spec(cells)), cells_(cells), deterministic_(deterministic) {}
  static EnvSpec spec(int cells) {
    EnvSpec s;
    s.name = "corridor";
    s.obs_dim = 1;
    s.num_actions = 2;
    s.reward_dim = 1;
    s.obs_low = {0};
    s.obs_high = {static_cast<double>(cells - 1)};
    complete_spec(s);
    return s;
  }
  std::unique_ptr<Environment> clone() const override {
    return std::make_unique<Corridor>(cells_, deterministic_);
  }
  bool deterministic() const override { return deterministic_; }

 protected:
  void do_reset(std::uint64_t, double* obs) override {
    cell_ = 0;
    obs[0] = 0;
  }
  StepOutcome do_step(int action, double* obs, double* reward) override {
    cell_ = action == 0 ? std::max(0, cell_ - 1) : cell_ + 1;
    obs[0] = cell_;
    reward[0] = cell_ == cells_ - 1 ? 1.0 : 0.0;
    return {cell_ == cells_ - 1, false};
  }

 private:
  int cells_;
  bool deterministic_;
  int cell_ = 0;
};

}  // namespace mofb::core

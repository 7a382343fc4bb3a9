// Transitions for FB training: (s, a, s', terminal), plus the reward vector of s' when the
// data came from an environment (used only for reward inference, never for training).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace mofb::core {

class ReplayBuffer {
 public:
  ReplayBuffer() = default;
  // reward_dim may be 0 for reward-free datasets.
  ReplayBuffer(std::size_t capacity, std::size_t obs_dim, std::size_t reward_dim);

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t obs_dim() const { return obs_dim_; }
  std::size_t reward_dim() const { return reward_dim_; }

  // Appends one transition, overwriting the oldest once full. `reward` may be null when
  // reward_dim is 0.
  void add(const double* obs, int action, const double* next_obs, bool terminal,
           const double* reward);

  // The i-th stored transition, 0 <= i < size() (oldest first is not guaranteed).
  const double* obs(std::size_t i) const { return obs_.data() + i * obs_dim_; }
  const double* next_obs(std::size_t i) const { return next_obs_.data() + i * obs_dim_; }
  const double* reward(std::size_t i) const { return rewards_.data() + i * reward_dim_; }
  int action(std::size_t i) const { return actions_[i]; }
  bool terminal(std::size_t i) const { return terminals_[i] != 0; }

  // Transitions grouped by their (exactly equal) next observation, so that training can
  // sample next states uniformly over the distinct states seen instead of by visit count.
  std::size_t num_groups() const { return groups_.size(); }
  const std::vector<std::size_t>& group(std::size_t g) const { return groups_[g]; }

 private:
  std::size_t capacity_ = 0, obs_dim_ = 0, reward_dim_ = 0;
  std::size_t size_ = 0, next_ = 0;
  std::vector<double> obs_, next_obs_, rewards_;
  std::vector<int> actions_;
  std::vector<unsigned char> terminals_;

  void join_group(std::size_t slot);
  void leave_group(std::size_t slot);
  std::string key_of(std::size_t slot) const;
  std::vector<std::vector<std::size_t>> groups_;
  std::unordered_map<std::string, std::size_t> group_of_key_;
  std::vector<std::size_t> group_of_slot_;
};

}  // namespace mofb::core

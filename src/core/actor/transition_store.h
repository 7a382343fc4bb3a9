// The continuous agent's replay buffer: (s, a, s', features, reward, terminal) in a ring of
// fixed capacity (the oldest transition is overwritten first). Rewards are kept only for
// reward inference at extraction time, never for training.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mofb::core {

class TransitionStore {
 public:
  TransitionStore() = default;
  TransitionStore(std::size_t capacity, std::size_t obs_dim, std::size_t action_dim,
                  std::size_t feature_dim, std::size_t reward_dim);

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t obs_dim() const { return obs_dim_; }
  std::size_t action_dim() const { return action_dim_; }
  std::size_t feature_dim() const { return feature_dim_; }
  std::size_t reward_dim() const { return reward_dim_; }
  std::uint64_t added() const { return added_; }

  // `features` may be null when feature_dim is 0, `reward` when reward_dim is 0.
  void add(const double* obs, const double* action, const double* next_obs, const double* features,
           const double* reward, bool terminal);

  // Slot i, 0 <= i < size(): the order of slots is the order of adding until the ring wraps.
  const double* obs(std::size_t i) const { return obs_.data() + i * obs_dim_; }
  const double* action(std::size_t i) const { return actions_.data() + i * action_dim_; }
  const double* next_obs(std::size_t i) const { return next_obs_.data() + i * obs_dim_; }
  const double* features(std::size_t i) const { return features_.data() + i * feature_dim_; }
  const double* reward(std::size_t i) const { return rewards_.data() + i * reward_dim_; }
  bool terminal(std::size_t i) const { return terminals_[i] != 0; }

 private:
  std::size_t capacity_ = 0, obs_dim_ = 0, action_dim_ = 0, feature_dim_ = 0, reward_dim_ = 0;
  std::size_t size_ = 0, next_ = 0;
  std::uint64_t added_ = 0;
  std::vector<double> obs_, actions_, next_obs_, features_, rewards_;
  std::vector<unsigned char> terminals_;
};

}  // namespace mofb::core

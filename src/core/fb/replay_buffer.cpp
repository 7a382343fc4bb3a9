#include "core/fb/replay_buffer.h"

#include <algorithm>

#include "core/util/error.h"

namespace mofb::core {

ReplayBuffer::ReplayBuffer(std::size_t capacity, std::size_t obs_dim, std::size_t reward_dim)
    : capacity_(capacity), obs_dim_(obs_dim), reward_dim_(reward_dim) {
  require(capacity >= 1, ErrorKind::invalid_argument, "replay capacity must be >= 1");
  // Storage grows with use (up to capacity), so a large capacity costs nothing until filled.
}

void ReplayBuffer::add(const double* obs, int action, const double* next_obs, bool terminal,
                       const double* reward) {
  if (size_ < capacity_) {
    obs_.insert(obs_.end(), obs, obs + obs_dim_);
    next_obs_.insert(next_obs_.end(), next_obs, next_obs + obs_dim_);
    if (reward_dim_ != 0) rewards_.insert(rewards_.end(), reward, reward + reward_dim_);
    actions_.push_back(action);
    terminals_.push_back(terminal ? 1 : 0);
    ++size_;
  } else {
    std::copy(obs, obs + obs_dim_, obs_.begin() + next_ * obs_dim_);
    std::copy(next_obs, next_obs + obs_dim_, next_obs_.begin() + next_ * obs_dim_);
    if (reward_dim_ != 0) std::copy(reward, reward + reward_dim_, rewards_.begin() + next_ * reward_dim_);
    actions_[next_] = action;
    terminals_[next_] = terminal ? 1 : 0;
  }
  next_ = (next_ + 1) % capacity_;
  ++total_added_;
}

}  // namespace mofb::core

#include "core/actor/transition_store.h"

#include <algorithm>

#include "core/util/error.h"

namespace mofb::core {

TransitionStore::TransitionStore(std::size_t capacity, std::size_t obs_dim, std::size_t action_dim,
                                 std::size_t feature_dim, std::size_t reward_dim)
    : capacity_(capacity),
      obs_dim_(obs_dim),
      action_dim_(action_dim),
      feature_dim_(feature_dim),
      reward_dim_(reward_dim) {
  require(capacity >= 1, ErrorKind::invalid_argument, "replay capacity must be >= 1");
}

void TransitionStore::add(const double* obs, const double* action, const double* next_obs,
                          const double* features, const double* reward, bool terminal) {
  // The storage grows with the data up to the capacity (a 1M capacity would otherwise reserve
  // gigabytes for a short run).
  if (size_ < capacity_) {
    obs_.resize((size_ + 1) * obs_dim_);
    actions_.resize((size_ + 1) * action_dim_);
    next_obs_.resize((size_ + 1) * obs_dim_);
    features_.resize((size_ + 1) * feature_dim_);
    rewards_.resize((size_ + 1) * reward_dim_);
    terminals_.resize(size_ + 1);
    ++size_;
  }
  const std::size_t slot = next_;
  std::copy_n(obs, obs_dim_, obs_.data() + slot * obs_dim_);
  std::copy_n(action, action_dim_, actions_.data() + slot * action_dim_);
  std::copy_n(next_obs, obs_dim_, next_obs_.data() + slot * obs_dim_);
  if (feature_dim_ != 0)
    std::copy_n(features, feature_dim_, features_.data() + slot * feature_dim_);
  if (reward_dim_ != 0) std::copy_n(reward, reward_dim_, rewards_.data() + slot * reward_dim_);
  terminals_[slot] = terminal ? 1 : 0;
  next_ = (next_ + 1) % capacity_;
  ++added_;
}

}  // namespace mofb::core

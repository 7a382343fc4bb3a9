#include "core/fb/replay_buffer.h"

#include <algorithm>
#include <cstring>

#include "core/util/error.h"

namespace mofb::core {

ReplayBuffer::ReplayBuffer(std::size_t capacity, std::size_t obs_dim, std::size_t reward_dim)
    : capacity_(capacity), obs_dim_(obs_dim), reward_dim_(reward_dim) {
  require(capacity >= 1, ErrorKind::invalid_argument, "replay capacity must be >= 1");
  // Storage grows with use (up to capacity), so a large capacity costs nothing until filled.
}

std::string ReplayBuffer::key_of(std::size_t slot) const {
  return std::string(reinterpret_cast<const char*>(next_obs(slot)), obs_dim_ * sizeof(double));
}

void ReplayBuffer::join_group(std::size_t slot) {
  const auto [it, inserted] = group_of_key_.try_emplace(key_of(slot), groups_.size());
  if (inserted) groups_.emplace_back();
  groups_[it->second].push_back(slot);
  if (group_of_slot_.size() <= slot) group_of_slot_.resize(slot + 1);
  group_of_slot_[slot] = it->second;
}

void ReplayBuffer::leave_group(std::size_t slot) {
  const std::size_t g = group_of_slot_[slot];
  std::vector<std::size_t>& members = groups_[g];
  members.erase(std::find(members.begin(), members.end(), slot));
  if (!members.empty()) return;
  // Remove the empty group by moving the last group into its place.
  group_of_key_.erase(key_of(slot));
  const std::size_t last = groups_.size() - 1;
  if (g != last) {
    groups_[g] = std::move(groups_[last]);
    for (std::size_t member : groups_[g]) group_of_slot_[member] = g;
    group_of_key_[key_of(groups_[g].front())] = g;
  }
  groups_.pop_back();
}

std::size_t ReplayBuffer::slot_of(std::uint64_t serial) const {
  if (serial == kNoPrevious || serial >= added_) return kNoSlot;
  const auto slot = static_cast<std::size_t>(serial % capacity_);
  return slot < size_ && serials_[slot] == serial ? slot : kNoSlot;
}

std::uint64_t ReplayBuffer::add(const double* obs, int action, const double* next_obs,
                                EpisodeEnd end, const double* reward, std::uint64_t previous) {
  if (size_ == capacity_) leave_group(next_);
  const std::uint64_t serial = added_++;
  if (size_ < capacity_) {
    obs_.insert(obs_.end(), obs, obs + obs_dim_);
    next_obs_.insert(next_obs_.end(), next_obs, next_obs + obs_dim_);
    if (reward_dim_ != 0) rewards_.insert(rewards_.end(), reward, reward + reward_dim_);
    actions_.push_back(action);
    ends_.push_back(end);
    serials_.push_back(serial);
    successors_.push_back(kNoPrevious);
    ++size_;
  } else {
    std::copy(obs, obs + obs_dim_, obs_.begin() + next_ * obs_dim_);
    std::copy(next_obs, next_obs + obs_dim_, next_obs_.begin() + next_ * obs_dim_);
    if (reward_dim_ != 0)
      std::copy(reward, reward + reward_dim_, rewards_.begin() + next_ * reward_dim_);
    actions_[next_] = action;
    ends_[next_] = end;
    serials_[next_] = serial;
    successors_[next_] = kNoPrevious;
  }
  const std::size_t before = slot_of(previous);
  if (before != kNoSlot && before != next_ && ends_[before] == EpisodeEnd::none) {
    successors_[before] = serial;
  }
  join_group(next_);
  next_ = (next_ + 1) % capacity_;
  return serial;
}

std::uint64_t ReplayBuffer::continued_by(const double* obs) const {
  if (size_ == 0) return kNoPrevious;
  const std::uint64_t last = added_ - 1;
  const std::size_t slot = slot_of(last);
  if (slot == kNoSlot || ends_[slot] != EpisodeEnd::none) return kNoPrevious;
  return std::memcmp(next_obs(slot), obs, obs_dim_ * sizeof(double)) == 0 ? last : kNoPrevious;
}

std::size_t ReplayBuffer::next_in_episode(std::size_t i) const { return slot_of(successors_[i]); }

std::size_t ReplayBuffer::later_in_episode(std::size_t i, std::uint64_t offset) const {
  for (std::uint64_t step = 1; step < offset; ++step) {
    const std::size_t next = next_in_episode(i);
    if (next == kNoSlot) break;
    i = next;
  }
  return i;
}

}  // namespace mofb::core

// Transitions for FB training: (s, a, s', how the episode ends), plus the reward vector of s'
// when the data came from an environment (used only for reward inference, never for training).
//
// The buffer also keeps each transition's place in its episode: which stored transition
// follows it, and whether it ends the episode by a terminal state or by truncation. Hindsight
// goal latents (FbHyperparameters::hindsight_ratio) follow these links to a later state of the
// same episode.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

namespace mofb::core {

// How a stored transition ends its episode, if it does.
enum class EpisodeEnd : unsigned char {
  none = 0,       // the episode goes on (or its end was not recorded)
  terminal = 1,   // s' is a terminal state
  truncated = 2,  // the episode was cut after this step (a step limit), s' is not terminal
};

class ReplayBuffer {
 public:
  // add()'s `previous` for a transition that starts an episode, or whose predecessor is not
  // known (a dataset without episodes).
  static constexpr std::uint64_t kNoPrevious = std::numeric_limits<std::uint64_t>::max();
  // next_in_episode()'s answer when there is no stored successor.
  static constexpr std::size_t kNoSlot = std::numeric_limits<std::size_t>::max();

  ReplayBuffer() = default;
  // reward_dim may be 0 for reward-free datasets.
  ReplayBuffer(std::size_t capacity, std::size_t obs_dim, std::size_t reward_dim);

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t obs_dim() const { return obs_dim_; }
  std::size_t reward_dim() const { return reward_dim_; }

  // Appends one transition, overwriting the oldest once full, and returns its serial (the
  // number of transitions added before it). `reward` may be null when reward_dim is 0.
  // `previous` is the serial add() returned for the step before it in the same episode: the
  // two are linked if that one is still stored and did not end its episode.
  std::uint64_t add(const double* obs, int action, const double* next_obs, EpisodeEnd end,
                    const double* reward, std::uint64_t previous = kNoPrevious);
  // The same with the end given as a terminal flag (no truncation, no episode link).
  void add(const double* obs, int action, const double* next_obs, bool terminal,
           const double* reward) {
    add(obs, action, next_obs, terminal ? EpisodeEnd::terminal : EpisodeEnd::none, reward);
  }

  // The i-th stored transition, 0 <= i < size() (oldest first is not guaranteed).
  const double* obs(std::size_t i) const { return obs_.data() + i * obs_dim_; }
  const double* next_obs(std::size_t i) const { return next_obs_.data() + i * obs_dim_; }
  const double* reward(std::size_t i) const { return rewards_.data() + i * reward_dim_; }
  int action(std::size_t i) const { return actions_[i]; }
  bool terminal(std::size_t i) const { return ends_[i] == EpisodeEnd::terminal; }
  EpisodeEnd end(std::size_t i) const { return ends_[i]; }

  // The serial of the most recent transition if it continues into `obs` (it did not end its
  // episode and its next observation is exactly `obs`), else kNoPrevious: how a dataset given
  // without episode boundaries is cut into episodes.
  std::uint64_t continued_by(const double* obs) const;
  // The slot of the transition that follows slot i in its episode, or kNoSlot.
  std::size_t next_in_episode(std::size_t i) const;
  // The slot whose next observation is the state `offset` >= 1 steps after obs(i) in the same
  // episode (offset 1: slot i itself), or the episode's last stored one if it ends sooner.
  std::size_t later_in_episode(std::size_t i, std::uint64_t offset) const;

  // Transitions grouped by their (exactly equal) next observation, so that training can
  // sample next states uniformly over the distinct states seen instead of by visit count.
  std::size_t num_groups() const { return groups_.size(); }
  const std::vector<std::size_t>& group(std::size_t g) const { return groups_[g]; }

 private:
  std::size_t capacity_ = 0, obs_dim_ = 0, reward_dim_ = 0;
  std::size_t size_ = 0, next_ = 0;
  std::uint64_t added_ = 0;  // transitions ever added: the next serial
  std::vector<double> obs_, next_obs_, rewards_;
  std::vector<int> actions_;
  std::vector<EpisodeEnd> ends_;
  // Per slot: the serial of its transition, and that of its successor in the episode (or
  // kNoPrevious). Slots are reused oldest first, so a successor (added later) outlives its
  // predecessor: a link from a stored transition always leads to a stored one.
  std::vector<std::uint64_t> serials_, successors_;

  std::size_t slot_of(std::uint64_t serial) const;  // kNoSlot if no longer stored
  void join_group(std::size_t slot);
  void leave_group(std::size_t slot);
  std::string key_of(std::size_t slot) const;
  std::vector<std::vector<std::size_t>> groups_;
  std::unordered_map<std::string, std::size_t> group_of_key_;
  std::vector<std::size_t> group_of_slot_;
};

}  // namespace mofb::core

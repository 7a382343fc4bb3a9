// A training batch: its transitions (replay sampling, absorbing self-loops), its latents
// (sphere, B of next observations, hindsight goals) and its multi-step targets, at the
// discount the update trains with. FbAgent::update() assembles one per update
// (docs/fb-training.md, "Latents", "Replay", "Multi-step targets").
#include <algorithm>
#include <cmath>

#include "core/fb/fb_agent.h"
#include "core/fb/sphere.h"

namespace mofb::core {

void FbAgent::sample_batch() {
  const std::size_t n = hp_.batch_size;
  const auto in = static_cast<Eigen::Index>(encoder_.output_dim());
  batch_.obs.resize(static_cast<Eigen::Index>(n), in);
  batch_.next_obs.resize(static_cast<Eigen::Index>(n), in);
  batch_.actions.resize(n);
  batch_.discount.resize(n);
  batch_slots_.resize(n);
  batch_self_loops_.resize(n);
  RandomStream stream(arch_.seed, kPurposeReplaySample, updates_);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t k = 0;
    if (stream.uniform() < hp_.replay_balance) {
      const auto& group =
          buffer_.group(static_cast<std::size_t>(stream.below(buffer_.num_groups())));
      k = group[static_cast<std::size_t>(stream.below(group.size()))];
    } else {
      k = static_cast<std::size_t>(stream.below(buffer_.size()));
    }
    const bool terminal = buffer_.terminal(k);
    // Absorbing terminals: half of the rows drawn from a terminal transition (s, a, g) become
    // the self-loop (g, random action, g); both continue with gamma. The next observation is
    // g either way, so rho is unchanged.
    const bool self_loop = terminal && hp_.absorbing_terminals && stream.uniform() < 0.5;
    batch_slots_[i] = k;
    batch_self_loops_[i] = self_loop ? 1 : 0;
    encoder_.encode(self_loop ? buffer_.next_obs(k) : buffer_.obs(k), 1, batch_.obs, i);
    encoder_.encode(buffer_.next_obs(k), 1, batch_.next_obs, i);
    batch_.actions[i] =
        self_loop ? static_cast<int>(stream.below(arch_.num_actions)) : buffer_.action(k);
    batch_.discount[i] =
        terminal && !hp_.absorbing_terminals ? 0.0f : static_cast<float>(training_gamma());
  }
}

double FbAgent::training_gamma() const {
  if (hp_.gamma_anneal_updates == 0) return hp_.gamma;
  // Linear in the horizon 1 / (1 - gamma), so that it grows evenly toward long ones.
  const double progress =
      std::min(1.0, static_cast<double>(updates_) / static_cast<double>(hp_.gamma_anneal_updates));
  const double first = 1.0 / (1.0 - hp_.gamma), last = 1.0 / (1.0 - hp_.gamma_final);
  return 1.0 - 1.0 / (first + (last - first) * progress);
}

void FbAgent::assemble_multistep() {
  FbBatch<float>& b = batch_;
  const auto in = b.obs.cols();
  b.later_rows.clear();
  b.later_weights.clear();
  if (hp_.multistep <= 1) {
    b.later_obs.resize(0, in);
    b.bootstrap_obs.resize(0, in);
    return;
  }
  gather_chains();
  choose_chain_actions();
  write_later_positives(cut_chains());
}

// 1. Each row's candidate continuation: up to multistep - 1 later steps of its episode,
// stopping after a step that ends it (a terminal is included, then absorbs or ends).
void FbAgent::gather_chains() {
  const auto n = static_cast<std::size_t>(batch_.obs.rows());
  chain_slots_.clear();
  chain_begin_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    chain_begin_[i] = chain_slots_.size();
    if (batch_self_loops_[i]) continue;  // an absorbing self-loop stays where it is
    std::size_t slot = batch_slots_[i];
    for (std::size_t k = 1; k < hp_.multistep; ++k) {
      if (buffer_.end(slot) != EpisodeEnd::none) break;
      const std::size_t next = buffer_.next_in_episode(slot);
      if (next == ReplayBuffer::kNoSlot) break;
      chain_slots_.push_back(next);
      slot = next;
    }
  }
  chain_begin_[n] = chain_slots_.size();
}

// 2. The greedy action of each row's latent at each candidate step's state: one pass of the
// online networks, as acting would choose.
void FbAgent::choose_chain_actions() {
  const FbBatch<float>& b = batch_;
  const auto n = static_cast<std::size_t>(b.obs.rows());
  const auto in = b.obs.cols();
  const auto total = static_cast<Eigen::Index>(chain_slots_.size());
  if (total != 0 && hp_.multistep_cut) {
    nn::grow_rows(chain_input_, total, in);
    nn::grow_rows(chain_z_, total, b.z.cols());
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c = chain_begin_[i]; c < chain_begin_[i + 1]; ++c) {
        encoder_.encode(buffer_.obs(chain_slots_[c]), 1, chain_input_, c);
        chain_z_.row(static_cast<Eigen::Index>(c)) = b.z.row(static_cast<Eigen::Index>(i));
      }
    }
    const auto heads = infer_heads(online_, chain_input_, chain_z_, total, chain_cache_);
    q_values_of_rows(heads, chain_z_, total, arch_.num_actions, hp_.target_reduction, chain_q_);
    argmax_rows(chain_q_, total, static_cast<Eigen::Index>(arch_.num_actions), chain_greedy_);
  }
}

// 3. Cut each chain at the first step whose stored action is not the greedy one; the kept
// steps' next states are the later positives, the last one's next state the bootstrap.
std::size_t FbAgent::cut_chains() {
  const auto n = static_cast<std::size_t>(batch_.obs.rows());
  chain_kept_.assign(n, 0);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t c = chain_begin_[i];
    while (c < chain_begin_[i + 1] &&
           (!hp_.multistep_cut || buffer_.action(chain_slots_[c]) == chain_greedy_[c]))
      ++c;
    chain_kept_[i] = c - chain_begin_[i];
    kept += chain_kept_[i];
  }
  return kept;
}

void FbAgent::write_later_positives(std::size_t kept) {
  FbBatch<float>& b = batch_;
  const auto n = static_cast<std::size_t>(b.obs.rows());
  const auto in = b.obs.cols();
  b.later_obs.resize(static_cast<Eigen::Index>(kept), in);
  b.bootstrap_obs = b.next_obs;
  const double gamma = training_gamma();
  std::size_t later = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double weight = 1.0;  // gamma^k of the k-th later positive
    for (std::size_t k = 1; k <= chain_kept_[i]; ++k) {
      weight *= gamma;
      const std::size_t slot = chain_slots_[chain_begin_[i] + k - 1];
      encoder_.encode(buffer_.next_obs(slot), 1, b.later_obs, later++);
      b.later_rows.push_back(static_cast<int>(i));
      b.later_weights.push_back(static_cast<float>(weight));
    }
    if (chain_kept_[i] == 0) continue;
    const std::size_t last = chain_slots_[chain_begin_[i] + chain_kept_[i] - 1];
    encoder_.encode(buffer_.next_obs(last), 1, b.bootstrap_obs, i);
    b.discount[i] = buffer_.terminal(last) && !hp_.absorbing_terminals
                        ? 0.0f
                        : static_cast<float>(weight * gamma);
  }
}

namespace {

// j >= 1 with P(j) = (1 - gamma) gamma^(j - 1): the offset of a state drawn from the
// discounted future of a transition (j = 1 is its own next state).
std::uint64_t geometric_offset(RandomStream& stream, double gamma) {
  if (gamma <= 0) return 1;
  const double u = 1.0 - stream.uniform();  // in (0, 1]
  const double j = 1.0 + std::floor(std::log(u) / std::log(gamma));
  return j < 1e12 ? static_cast<std::uint64_t>(j) : std::uint64_t{1000000000000};
}

}  // namespace

void FbAgent::sample_latents(std::uint64_t update_index) {
  const auto n = batch_.obs.rows();
  const auto d = static_cast<Eigen::Index>(arch_.z_dim);
  batch_.z.resize(n, d);
  RandomStream stream(arch_.seed, kPurposeTrainingLatent, update_index);
  // Hindsight rows have a stream of their own, so that hindsight_ratio 0 draws exactly what
  // the library drew before it existed.
  RandomStream hindsight(arch_.seed, kPurposeHindsightGoal, update_index);
  const bool use_hindsight = hp_.hindsight_ratio > 0;
  // Rows mixed with B of next observations drawn at random from the batch: [MM]'s choice,
  // more stable than [CA]'s current observations (docs/fb-training.md, "Latents").
  std::vector<Eigen::Index>& mixed = mixed_rows_;
  mixed.clear();
  hindsight_rows_.clear();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (use_hindsight && hindsight.uniform() < hp_.hindsight_ratio) {
      hindsight_rows_.push_back(i);
    } else if (stream.uniform() < hp_.mix_ratio) {
      mixed.push_back(i);
    } else {
      sample_sphere(stream, batch_.z.row(i));
    }
  }
  const std::size_t goals = mixed.size() + hindsight_rows_.size();
  if (goals == 0) return;
  mixed_goals_.resize(static_cast<Eigen::Index>(goals), batch_.next_obs.cols());
  for (std::size_t m = 0; m < mixed.size(); ++m) {
    mixed_goals_.row(static_cast<Eigen::Index>(m)) =
        batch_.next_obs.row(static_cast<Eigen::Index>(stream.below(n)));
  }
  for (std::size_t h = 0; h < hindsight_rows_.size(); ++h) {
    const auto row = static_cast<std::size_t>(hindsight_rows_[h]);
    const auto m = static_cast<Eigen::Index>(mixed.size() + h);
    if (batch_self_loops_[row]) {
      // The absorbing self-loop at g stays at g: its future is g itself.
      mixed_goals_.row(m) = batch_.next_obs.row(static_cast<Eigen::Index>(row));
      continue;
    }
    const std::size_t later =
        buffer_.later_in_episode(batch_slots_[row], geometric_offset(hindsight, training_gamma()));
    encoder_.encode(buffer_.next_obs(later), 1, mixed_goals_, static_cast<std::size_t>(m));
  }
  core::embed(online_, mixed_goals_, mixed_embedded_, mixed_cache_);
  for (std::size_t m = 0; m < mixed.size(); ++m) {
    batch_.z.row(mixed[m]) = mixed_embedded_.row(static_cast<Eigen::Index>(m));
  }
  for (std::size_t h = 0; h < hindsight_rows_.size(); ++h) {
    batch_.z.row(hindsight_rows_[h]) =
        mixed_embedded_.row(static_cast<Eigen::Index>(mixed.size() + h));
  }
}

}  // namespace mofb::core

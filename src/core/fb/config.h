// Configuration of a Forward-Backward agent.
//
// FbArchitecture is fixed when the agent is created (it decides the shapes of the networks
// and what a checkpoint holds); FbHyperparameters can change between training chunks. The
// defaults start from the [CA] reference and depart from it only where a measurement said
// so: docs/fb-training.md, "Where the defaults came from", lists each choice and its origin.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mofb::core {

// How observations are turned into network inputs.
enum class ObsEncoding {
  raw,     // the observation as it is
  scaled,  // (obs - low) / (high - low) per coordinate, with the training environment's bounds
  one_hot  // integer grid coordinates within the bounds -> one-hot cell index (fixed layouts)
};
// The encoding's one spelling ("raw", "scaled", "one_hot"): checkpoints, reports, the C API's
// names (mofb_enum_name) and every front end use it.
const char* encoding_name(ObsEncoding e);

// What reduces the two F heads in the target and when acting.
enum class TwinReduction { min, mean };

struct FbArchitecture {
  ObsEncoding encoding = ObsEncoding::one_hot;
  std::size_t obs_dim = 0;  // raw observation length
  std::size_t num_actions = 0;
  std::vector<double> obs_low;  // bounds used by the scaled and one-hot encodings
  std::vector<double> obs_high;
  std::size_t z_dim = 100;
  // Measured on DST and Fruit Tree (docs/fb-training.md): width 128 trains as well as 256 there,
  // at about 3x the updates per second.
  std::size_t f_hidden = 128;
  std::size_t b_hidden = 128;
  std::uint64_t seed = 0;
  // The network variant (docs/fb-training.md, "Networks"). The default ([CA]) has LayerNorm
  // after the first layer of F's trunk and of B, B rescaled to norm sqrt(d), and twin F heads.
  // The [AT] variant turns all three off; with twin_heads false, head 1 starts as a copy of
  // head 0 and, getting the same gradients, stays equal to it: one head. Core-only (measured in
  // docs/fb-training.md); the C API creates the default variant.
  bool layer_norm = true;
  bool normalize_b = true;
  bool twin_heads = true;
};

struct FbHyperparameters {
  // The measured defaults of docs/fb-training.md (DST, Fruit Tree): a larger learning rate and
  // a smaller gamma than the [CA] reference's 1e-4 and 0.99, which drifted in the PyTorch
  // anchor (docs/fb-training.md, "Where the defaults came from").
  double learning_rate_f = 1e-3;
  double learning_rate_b = 1e-3;
  double gamma = 0.9;
  double tau = 0.01;  // Polyak step of the target networks
  double ortho_coef = 1.0;
  double mix_ratio = 0.8;  // share of training latents taken from B(next obs)
  // Share of training rows whose latent is a hindsight goal: z = B(s_{t+j}), a state j steps
  // later in the row's own episode, j ~ Geometric(1 - gamma) (stopped at the episode's last
  // stored state). Every such pair (s, goal) is reachable within the horizon, where goals
  // drawn from the whole buffer are mostly far; the other rows keep mix_ratio's split
  // (docs/fb-training.md, "Hindsight goals"). 0 = off, the 1.1 behaviour.
  double hindsight_ratio = 0.0;
  // Multi-step targets (docs/fb-training.md, "Multi-step targets"): a row's positives are the
  // next states of up to `multistep` steps of its own episode, s_{t+1} .. s_{t+n}, weighted
  // gamma^k, and its target bootstraps from s_{t+n} with gamma^n. The trace is cut at the first
  // later step whose stored action is not the greedy action of the row's latent (so the sum
  // stays the measure of that latent's policy), at an episode's end, and at a terminal state
  // (which it includes). 1 = one-step targets, the 1.1 behaviour.
  std::size_t multistep = 1;
  // 1 = cut each multi-step trace at the first later action that is not the latent's greedy
  // one; 0 = keep the stored actions whatever they are (the uncorrected n-step return of the
  // data's policy, as uncorrected Peng's Q(lambda): biased toward it, but reaching further).
  bool multistep_cut = true;
  // A horizon that grows: with gamma_anneal_updates > 0 the discount moves from `gamma` to
  // gamma_final over that many updates, linearly in the horizon 1 / (1 - gamma), and stays
  // there (FbAgent::training_gamma()). 0 = gamma throughout.
  std::uint64_t gamma_anneal_updates = 0;
  double gamma_final = 0.98;
  // Gradient updates taken each time one is due: the update-to-data ratio is
  // update_repeats / update_every.
  std::uint64_t update_repeats = 1;
  double boltzmann_temperature = 0;  // 0 = greedy next action in the target
  // Weight of the auxiliary Q-loss on the implied reward (fb_loss.h); 0 = off.
  double q_loss_coef = 0.0;
  // Model terminal states as absorbing: a terminal transition (s, a, g) is bootstrapped like any
  // other, and half of the batch rows drawn from terminal transitions become the self-loop
  // (g, random action, g). The next-state distribution rho is unchanged. The learned measure of
  // a goal g then accumulates 1/(1 - gamma) once g is reached instead of at most 1, so goal
  // latents B(g) of terminal goals carry a signal F can resolve (docs/fb-training.md).
  bool absorbing_terminals = true;
  // Both learning rates decay as 2^(-updates / learning_rate_half_life), down to a tenth of
  // their value; 0 = constant. By the update count, so a run split into chunks decays alike.
  std::uint64_t learning_rate_half_life = 20000;
  // The target's next action chosen by the online networks (fb_loss.h, double_target).
  bool double_target = false;
  TwinReduction target_reduction = TwinReduction::mean;
  std::size_t batch_size = 128;
  // Online data collection.
  double epsilon = 0.2;               // epsilon-greedy exploration after the warm-up
  std::uint64_t random_steps = 4000;  // uniform random actions first
  std::uint64_t update_every = 2;     // environment steps per gradient update
  std::uint64_t z_resample_every = 300;
  // Share of collection latents that are goal latents B(g) of a distinct observation g seen
  // so far (uniform over distinct observations, not over visits, so rarely visited frontier
  // states are targeted as often as common ones); the rest are uniform on the sphere.
  double collection_goal_ratio = 0.5;
  // How goal latents of collection pick their observation: uniformly over the distinct ones (0),
  // or with weight visits^-rarity, so that rarely entered states are targeted more (1: in
  // inverse proportion to their visits).
  double collection_goal_rarity = 0.0;
  // Go-Explore restarts, for deterministic environments only: the share of episodes that first
  // return to a rarely entered observation by replaying the shortest action path from a reset
  // collection has found to it (replayed steps are real steps: stored and counted), then
  // explore from there with a fresh latent. 0 = off (docs/fb-training.md, "Collection").
  double restart_ratio = 0.0;
  // Collection latents chosen by the twin F heads' disagreement (0 or 1 = off): each resample
  // after the warm-up draws this many candidates (goal and sphere latents as above) and keeps
  // the one whose heads disagree most at the current observation, max_a |F_0(s, a, z)^T z -
  // F_1(s, a, z)^T z| — the policy whose value the agent knows least (docs/fb-training.md).
  std::size_t collection_disagreement = 0;
  // BF16 training (bench/README.md, "BF16 products"): the update's matrix products take their
  // operands rounded to bfloat16 and accumulate in FP32 into FP32 results; weights, Adam's
  // moments and everything element-wise stay FP32. Queries and extraction always run FP32.
  bool bf16_products = false;
  // Copies of the environment that collection steps in lockstep (1 = the environment alone).
  // With N > 1 each round takes one step in each of N episodes — the given environment and
  // N - 1 clones the agent keeps between calls — with one batched network pass for their
  // greedy actions and one step_many call (a user environment's batched callbacks, a
  // vectorised Python environment's lanes). The data differ from N = 1's (N episodes run at
  // once), so the same seed with another N gives another agent.
  std::size_t collection_envs = 1;
  // Share of each batch whose transitions are drawn by first picking a distinct next
  // observation uniformly (then one of its transitions): it flattens the replay distribution
  // rho over states, so rarely visited states are not drowned by common ones. Reward
  // inference averages over the same mixture, as z_r = E_rho[r B] requires.
  double replay_balance = 1.0;
  std::size_t replay_capacity = 1000000;
};

// Number of network input features of an encoding.
std::size_t encoded_dim(const FbArchitecture& arch);

// Throws Error(invalid_argument / out_of_range) naming the first bad field.
void validate(const FbArchitecture& arch);
// The part of validate(arch) that sizes everything else, for callers that check it before
// reading arrays of obs_dim values: obs_dim >= 1 (invalid_argument) and <= 2^20, num_actions
// >= 1 (invalid_argument) and <= 4096 (out_of_range).
void validate_spaces(std::size_t obs_dim, std::size_t num_actions);

struct EnvSpec;
// Error(not_supported) for an environment with continuous actions: this agent's F has one
// output block per discrete action, so it has no action to give such an environment.
void require_discrete_actions(const EnvSpec& spec);
// The environment has the architecture's spaces: discrete actions, obs_dim and num_actions
// (Error invalid_argument naming both sides otherwise).
void check_env_fits(const FbArchitecture& arch, const EnvSpec& spec);
void validate(const FbHyperparameters& hp);

}  // namespace mofb::core

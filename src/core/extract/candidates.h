// Candidate latents for extraction (docs/extraction.md, "The steps", step i): goal latents
// B(o) of observations visited by reward-free rollouts in the target environment, optionally
// normalised Gaussian samples, and optionally the reward embedding z_r of each weight.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/env/environment.h"
#include "core/extract/latent_policies.h"
#include "core/util/random.h"

namespace mofb::core {

enum class CandidateStrategy {
  pool_only,            // B(o) for visited observations o
  pool_plus_gaussian,   // ... plus normalised Gaussian latents
  pool_plus_embedding,  // ... plus z_r for each weight
  embedding_only,       // z_r for each weight: plain FB reward inference (the baseline)
  adaptive              // pool plus Gaussian latents, then a search around each weight's best
};

struct PoolSpec {
  std::size_t pool_size = 256;   // distinct observations embedded (a seeded subset if more)
  std::size_t episodes = 64;     // reward-free rollouts that visit them
  std::uint64_t z_every = 0;     // resample z every k steps within an episode; 0 = never
  double epsilon = 0.2;          // random-action rate of those rollouts
  std::uint64_t horizon = 1000;  // step limit per rollout
  std::uint64_t seed = 0;
  // Share of the rollouts that first return to a rarely entered observation, by replaying the
  // shortest action path to it found so far, then explore from there (Go-Explore, as
  // FbHyperparameters::restart_ratio): the pool then reaches cells the agent's own rollouts
  // do not, which waypoint candidates need. Deterministic environments only.
  double restart_ratio = 0.0;
};

// What the reward-free pool rollouts saw.
struct PoolData {
  std::size_t obs_dim = 0, reward_dim = 0;
  std::vector<double> distinct_obs;  // in order of first visit
  std::vector<char> terminal;        // per distinct observation: a step into it ended an episode
  std::vector<double> start_obs;     // the first rollout's reset observation
  std::vector<double> next_obs;      // every transition's next observation ...
  std::vector<double> rewards;       // ... and reward vector, for reward inference
  // Continuous actions: every transition's action (action_dim values) and outcome features
  // (feature_dim), the rest of the outcome a continuous agent's B reads. Empty otherwise.
  std::size_t action_dim = 0, feature_dim = 0;
  std::vector<double> actions, features;
  std::uint64_t env_steps = 0;
};

// Runs spec.episodes rollouts of pi_z, z uniform on the sphere (per episode and every z_every
// steps), epsilon-greedy, on `env` (which it resets and steps); with spec.restart_ratio, a
// share of them first replays the path to a rarely entered observation (Error not_supported
// on an environment that is not deterministic).
// With continuous actions, a random action is uniform in the box and the others are the
// actor's mean; restarts (which replay discrete action paths) are not supported there.
PoolData collect_pool(const LatentPolicies& policies, Environment& env, const PoolSpec& spec);
// The number of transitions the pool holds.
std::size_t pool_transitions(const PoolData& pool);

// Which distinct observations become candidates: up to spec.pool_size of them (all if fewer;
// otherwise a seeded uniform subset), as indices in order of first visit.
std::vector<std::size_t> pool_choice(const PoolData& pool, const PoolSpec& spec);

// The chosen observations (pool_choice), rows of a count x obs_dim matrix.
std::vector<double> pool_observations(const PoolData& pool, const std::vector<std::size_t>& chosen);

// B(o) of the chosen observations: rows of a count x d matrix. A continuous agent's B reads
// transition outcomes, so its candidates are B(x') of up to pool_size transitions instead (a
// seeded subset, in order of collection): every observation of a continuous task is distinct.
std::vector<double> pool_latents(const LatentPolicies& policies, const PoolData& pool,
                                 const PoolSpec& spec);

// `count` latents sqrt(d) g / |g|, g ~ N(0, I), from the stream (seed, Gaussian candidates).
std::vector<double> gaussian_latents(std::size_t count, std::size_t d, std::uint64_t seed);

// A latent near `parent` (both d values on the sphere of radius sqrt(d)): the direction of
// parent/sqrt(d) + step * g/sqrt(d), g ~ N(0, I) from `stream`, scaled back to radius sqrt(d).
// `step` is roughly the angle (in radians) between parent and child.
void perturbed_latent(const double* parent, std::size_t d, double step, RandomStream& stream,
                      double* child);

// B(s') of every pool transition (transitions x d), computed once and kept by a job so that
// reward embeddings of new weights cost no environment steps.
std::vector<double> embed_transitions(const LatentPolicies& policies, const PoolData& pool);

// z_r = sqrt(d) normalise(mean_t (w . r_t[objectives]) B(s'_t)) for one weight. Returns false
// (and leaves z untouched) when the weighted reward is zero on every transition.
bool reward_embedding(const PoolData& pool, const std::vector<double>& embedded, std::size_t d,
                      const std::vector<std::size_t>& objectives, const double* weight, double* z);

}  // namespace mofb::core

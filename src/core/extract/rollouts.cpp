#include "core/extract/rollouts.h"

#include <algorithm>
#include <memory>

#include "core/extract/rollout_chunk.h"
#include "core/util/error.h"
#include "core/util/parallel.h"
#include "core/util/random.h"

namespace mofb::core {
namespace {

// Chunks per wave: how often progress is reported and cancellation asked for.
constexpr std::size_t kChunksPerWave = 8;

}  // namespace

std::size_t chunk_size_for(std::size_t count) {
  return std::clamp<std::size_t>((count + 7) / 8, 32, 256);
}

RolloutEngine::RolloutEngine(const LatentPolicies& policies, Environment& prototype, int threads,
                             const std::atomic<bool>* cancel, std::size_t chunk_size)
    : policies_(policies),
      prototype_(prototype),
      threads_(threads < 1 ? 1 : threads),
      cancel_(cancel),
      chunk_size_(chunk_size) {
  try {
    (void)prototype_.clone();
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::not_supported) throw;
    clonable_ = false;
  }
}

std::size_t RolloutEngine::chunk_size(std::size_t count) const {
  return !clonable_ ? 1 : chunk_size_ != 0 ? chunk_size_ : chunk_size_for(count);
}

RolloutReturns RolloutEngine::evaluate(const double* z, std::size_t count, const RolloutSpec& spec,
                                       const RolloutProgressFn& progress,
                                       const std::vector<const CandidateRoute*>* routes) const {
  require(spec.episodes >= 1 && spec.horizon >= 1, ErrorKind::invalid_argument,
          "rollouts need at least one episode and a horizon of at least one step");
  require(routes == nullptr || routes->size() == count, ErrorKind::invalid_argument,
          "rollouts need one route entry per candidate");
  RolloutReturns out;
  out.reward_dim = prototype_.spec().reward_dim;
  out.undiscounted.assign(count * out.reward_dim, 0.0);
  out.discounted.assign(count * out.reward_dim, 0.0);
  out.candidate_steps.assign(count, 0);
  out.missed_hop.assign(count, 0);
  if (spec.record) out.traces.resize(count);
  std::vector<std::uint64_t> episode_seeds(spec.episodes);
  RandomStream seeds(spec.seed, kPurposeEpisodeSeed, spec.seed_purpose_index);
  for (auto& s : episode_seeds) s = seeds.next_u64();

  const std::size_t per_chunk = chunk_size(count);
  const std::size_t chunks = (count + per_chunk - 1) / per_chunk;
  std::vector<std::uint64_t> chunk_steps(chunks, 0);
  const ScopedParallelism parallel(clonable_ ? threads_ : 1);
  for (std::size_t wave = 0; wave < chunks; wave += kChunksPerWave) {
    const std::size_t wave_chunks = std::min(kChunksPerWave, chunks - wave);
    run_chunks(static_cast<int>(wave_chunks), [&](int c) {
      const std::size_t chunk = wave + static_cast<std::size_t>(c);
      const std::size_t first = chunk * per_chunk;
      ChunkRollout rollout(policies_, prototype_, clonable_, z, routes, first,
                           std::min(per_chunk, count - first), spec, out);
      for (std::size_t e = 0; e < spec.episodes; ++e)
        rollout.run_episode(e, episode_seeds[e], cancel_, chunk_steps[chunk]);
      rollout.write_means(spec.episodes);
    });
    const std::size_t done = std::min(count, (wave + wave_chunks) * per_chunk);
    std::uint64_t steps_so_far = 0;
    for (std::size_t c = 0; c < wave + wave_chunks; ++c) steps_so_far += chunk_steps[c];
    if (progress && !progress(done, steps_so_far)) {
      throw Error(ErrorKind::canceled, "the extraction job was cancelled by its progress callback");
    }
  }
  for (std::uint64_t s : chunk_steps) out.env_steps += s;
  return out;
}

}  // namespace mofb::core

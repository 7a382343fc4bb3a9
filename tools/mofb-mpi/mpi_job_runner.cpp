#include "mpi_job_runner.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace mofb_mpi {
namespace {

// FNV-1a over the bytes of the plan's shape and latents: ranks that built different jobs (a
// different checkpoint, option or CPU) must not merge their returns. The latents are read in
// blocks, so that a plan of a million candidates needs no copy of all of them.
std::uint64_t fingerprint(const mofb::Job& job, const mofb::Job::Plan& plan) {
  constexpr std::uint64_t kBlock = 4096;  // candidates per read
  std::uint64_t hash = 1469598103934665603ull;
  auto add = [&](const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  };
  add(&plan.candidates, sizeof plan.candidates);
  add(&plan.chunk_size, sizeof plan.chunk_size);
  for (std::uint64_t first = 0; first < plan.candidates; first += kBlock) {
    const std::uint64_t count = std::min(kBlock, plan.candidates - first);
    const mofb::Points latents = job.plan_latents({first, count});
    add(latents.values.data(), latents.values.size() * sizeof(double));
  }
  return hash;
}

void check_same_plan_everywhere(const Rank& rank, const mofb::Job& job,
                                const mofb::Job::Plan& plan) {
  const std::uint64_t mine = fingerprint(job, plan);
  std::uint64_t low = 0, high = 0;
  MPI_Allreduce(&mine, &low, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&mine, &high, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
  if (low != high) {
    rank.fail(
        "the ranks planned different candidates (different checkpoints, options or CPUs): "
        "every rank must run the same extraction");
  }
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// With MOFB_MPI_TIMINGS set, rank 0 prints one JSON line per job to stderr: the seconds of
// each phase, for the scaling model (bench/mpi_scaling.py, docs/scaling.md).
void print_timings(const Rank& rank, const double* seconds, std::uint64_t candidates,
                   std::uint64_t plan_steps, std::uint64_t bytes) {
  if (!rank.is_root() || std::getenv("MOFB_MPI_TIMINGS") == nullptr) return;
  std::fprintf(rank.log(),
               "{\"ranks\": %d, \"candidates\": %llu, \"plan\": %.6f, \"shard\": %.6f, "
               "\"exchange\": %.6f, \"import\": %.6f, \"run\": %.6f, \"plan_env_steps\": "
               "%llu, \"gathered_bytes\": %llu}\n",
               rank.world_size(), static_cast<unsigned long long>(candidates), seconds[0],
               seconds[1], seconds[2], seconds[3], seconds[4],
               static_cast<unsigned long long>(plan_steps), static_cast<unsigned long long>(bytes));
  std::fflush(rank.log());
}

}  // namespace

void run_job_on_all_ranks(const Rank& rank, mofb::Job& job, const mofb::JobProgressFn& progress) {
  const int me = rank.world_rank(), ranks = rank.world_size();
  double seconds[5] = {0, 0, 0, 0, 0};  // plan, own shard, exchange, import, merged run
  auto phase = std::chrono::steady_clock::now();
  auto next_phase = [&](int index) {
    seconds[index] = seconds_since(phase);
    phase = std::chrono::steady_clock::now();
  };
  const std::uint64_t steps_before = job.info().total_env_steps;
  const mofb::Job::Plan plan = job.plan(progress);
  const std::uint64_t plan_steps = job.info().total_env_steps - steps_before;  // the pool's
  check_same_plan_everywhere(rank, job, plan);
  const mofb::Job::Range mine =
      job.shard_range(static_cast<std::uint64_t>(me), static_cast<std::uint64_t>(ranks));
  next_phase(0);
  job.evaluate_range(mine, progress);
  const std::vector<double> own = job.export_range(mine);
  next_phase(1);
  // Every rank knows every shard's range, so the counts need no exchange of their own.
  const std::uint64_t width = plan.values_per_candidate;
  std::vector<int> counts(static_cast<std::size_t>(ranks)), offsets(counts.size());
  std::vector<mofb::Job::Range> ranges(counts.size());
  for (int r = 0; r < ranks; ++r) {
    ranges[r] = job.shard_range(static_cast<std::uint64_t>(r), static_cast<std::uint64_t>(ranks));
    counts[r] = static_cast<int>(ranges[r].count * width);
    offsets[r] = static_cast<int>(ranges[r].first * width);
  }
  std::vector<double> all(static_cast<std::size_t>(plan.candidates * width));
  MPI_Allgatherv(own.data(), static_cast<int>(own.size()), MPI_DOUBLE, all.data(), counts.data(),
                 offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  next_phase(2);
  for (int r = 0; r < ranks; ++r) {
    if (r == me || ranges[r].count == 0) continue;
    job.import_range(ranges[r], mofb::span<const double>(all.data() + offsets[r],
                                                         static_cast<std::size_t>(counts[r])));
  }
  next_phase(3);
  job.run(progress);
  next_phase(4);
  print_timings(rank, seconds, plan.candidates, plan_steps, all.size() * sizeof(double));
}

}  // namespace mofb_mpi

#include "mpi_tasks.h"

#include <mpi.h>

#include <cstdint>
#include <cstdio>
#include <vector>

namespace mofb_mpi {
namespace {

MPI_Win& as_window(void*& storage) { return *static_cast<MPI_Win*>(storage); }

}  // namespace

MpiTaskScheduler::MpiTaskScheduler(const Rank& rank) : rank_(rank) {
  window_ = new MPI_Win;
  const MPI_Aint size = rank_.is_root() ? sizeof(std::uint64_t) : 0;
  MPI_Win_allocate(size, sizeof(std::uint64_t), MPI_INFO_NULL, MPI_COMM_WORLD, &counter_,
                   &as_window(window_));
  if (rank_.is_root()) *static_cast<std::uint64_t*>(counter_) = 0;
  MPI_Barrier(MPI_COMM_WORLD);  // the counter is 0 before anyone claims
  MPI_Win_lock_all(0, as_window(window_));
  claimed_ = claim();
}

MpiTaskScheduler::~MpiTaskScheduler() { delete static_cast<MPI_Win*>(window_); }

std::size_t MpiTaskScheduler::claim() {
  const std::uint64_t one = 1;
  std::uint64_t got = 0;
  MPI_Fetch_and_op(&one, &got, MPI_UINT64_T, 0, 0, MPI_SUM, as_window(window_));
  MPI_Win_flush(0, as_window(window_));
  return static_cast<std::size_t>(got);
}

mofb_reproduce::TaskMode MpiTaskScheduler::begin_task(std::size_t index, const std::string&) {
  if (replaying_) return mofb_reproduce::TaskMode::replay;
  if (index != claimed_) return mofb_reproduce::TaskMode::skip;
  task_start_ = MPI_Wtime();
  return mofb_reproduce::TaskMode::run;
}

void MpiTaskScheduler::end_task(std::size_t index, const std::string& label,
                                mofb_reproduce::TaskRecord record) {
  records_[index] = std::move(record);
  std::fprintf(rank_.log(), "mofb-mpi: rank %d: task %zu (%s) done in %.1f s\n", rank_.world_rank(),
               index, label.c_str(), MPI_Wtime() - task_start_);
  std::fflush(rank_.log());
  claimed_ = claim();
}

const mofb_reproduce::TaskRecord* MpiTaskScheduler::replayed(std::size_t index) const {
  const auto found = records_.find(index);
  return found == records_.end() ? nullptr : &found->second;
}

void MpiTaskScheduler::gather_records() {
  MPI_Win_unlock_all(as_window(window_));
  MPI_Win_free(&as_window(window_));
  nlohmann::json mine = nlohmann::json::object();
  for (const auto& [index, record] : records_) {
    mine[std::to_string(index)] = mofb_reproduce::task_record_json(record);
  }
  const std::string text = mine.dump();
  const int length = static_cast<int>(text.size()), ranks = rank_.world_size();
  std::vector<int> lengths(static_cast<std::size_t>(ranks)), offsets(lengths.size());
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<char> all;
  if (rank_.is_root()) {
    int total = 0;
    for (int r = 0; r < ranks; ++r) {
      offsets[r] = total;
      total += lengths[r];
    }
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR,
              0, MPI_COMM_WORLD);
  if (!rank_.is_root()) return;
  for (int r = 0; r < ranks; ++r) {
    const nlohmann::json theirs =
        nlohmann::json::parse(all.begin() + offsets[r], all.begin() + offsets[r] + lengths[r]);
    for (const auto& [index, record] : theirs.items()) {
      records_[std::stoul(index)] = mofb_reproduce::task_record_from_json(record);
    }
  }
  replaying_ = true;
}

}  // namespace mofb_mpi

// One extraction's outcome: what the result tables of `mofb-reproduce discrete` are made of,
// and what a task records for a replay (task_scheduler.h).
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace mofb_reproduce {

struct Outcome {
  uint64_t recovered = 0, archive_recovered = 0, reference_size = 0, candidates = 0;
  double hypervolume = 0, archive_hypervolume = 0, seconds = 0;
  uint64_t env_steps = 0;
  std::vector<double> hv_reference;           // the job's hypervolume reference point
  Outcome& operator+=(const Outcome& other);  // sums (objective pairs of one job)
};

// The outcome as the result files write it (without the reference point).
nlohmann::json outcome_json(const Outcome& o);

}  // namespace mofb_reproduce

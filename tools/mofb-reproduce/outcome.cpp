#include "outcome.h"

#include <algorithm>

namespace mofb_reproduce {

Outcome& Outcome::operator+=(const Outcome& other) {
  recovered += other.recovered;
  archive_recovered += other.archive_recovered;
  reference_size += other.reference_size;
  candidates = std::max(candidates, other.candidates);
  hypervolume += other.hypervolume;
  archive_hypervolume += other.archive_hypervolume;
  seconds += other.seconds;
  env_steps += other.env_steps;
  return *this;
}

nlohmann::json outcome_json(const Outcome& o) {
  return {{"recovered", o.recovered},           {"archive_recovered", o.archive_recovered},
          {"reference_size", o.reference_size}, {"candidates", o.candidates},
          {"hypervolume", o.hypervolume},       {"archive_hypervolume", o.archive_hypervolume},
          {"env_steps", o.env_steps},           {"seconds", o.seconds}};
}

}  // namespace mofb_reproduce

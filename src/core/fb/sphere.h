// Training latents on the sphere of radius sqrt(d), shared by both agents' batches.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "core/util/random.h"

namespace mofb::core {

// A point uniformly distributed on the sphere of radius sqrt(d), into a float row of d values.
template <typename Row>
void sample_sphere(RandomStream& stream, Row&& row) {
  const Eigen::Index d = row.size();
  double norm = 0.0;
  while (norm == 0.0) {
    for (Eigen::Index c = 0; c < d; ++c) row(c) = static_cast<float>(stream.normal());
    norm = static_cast<double>(row.norm());
  }
  row *= static_cast<float>(std::sqrt(static_cast<double>(d)) / norm);
}

}  // namespace mofb::core

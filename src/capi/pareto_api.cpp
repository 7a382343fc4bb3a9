// The C API of the Pareto toolkit: validation and conversion around src/core/pareto.
#include <algorithm>
#include <limits>
#include <string>

#include "capi/marshal.h"
#include "core/pareto/dominance.h"
#include "core/pareto/hypervolume.h"
#include "core/pareto/indicators.h"
#include "core/pareto/weights.h"

using mofb::capi::fail;
using mofb::capi::guarded;
using mofb::capi::require_arg;
using mofb::core::PointSet;

namespace {

// Copies a caller's (data, count, dim) point set after validating it.
PointSet read_points(const double* data, std::size_t count, std::size_t dim, const char* name,
                     bool allow_empty) {
  if (dim == 0) fail(MOFB_EINVAL, "dim must be >= 1");
  if (count == 0 && !allow_empty) fail(MOFB_ERANGE, std::string(name) + " is empty");
  const std::size_t n = mofb::capi::checked_product(count, dim, name);
  if (n != 0) require_arg(data, name);
  mofb::capi::require_finite(data, n, name);
  return PointSet(dim, std::vector<double>(data, data + n));
}

// A point set to a caller's buffer (out, out_len), its count to *num_out (capi/marshal.h).
void write_points(double* out, std::size_t out_len, std::size_t* num_out, const PointSet& points) {
  mofb::capi::write_points(out, out_len, num_out, points.values, points.dim, "out", "out_len");
}

void require_weights_valid(const PointSet& weights) {
  for (double v : weights.values) {
    if (v < 0.0) fail(MOFB_EINVAL, "weights has a negative value");
  }
}

void write_weights(double* out, std::size_t out_len, const PointSet& weights) {
  mofb::capi::require_array(out, out_len, weights.values.size(), "out", "out_len");
  std::copy(weights.values.begin(), weights.values.end(), out);
}

// IGD and IGD+: a possibly empty front against a non-empty reference front.
mofb_status distance_indicator(const char* function,
                               double (*indicator)(const PointSet&, const PointSet&), double* out,
                               const double* front, std::size_t num_front, const double* reference,
                               std::size_t num_reference, std::size_t dim) {
  return guarded(function, [&] {
    require_arg(out, "out");
    const PointSet f = read_points(front, num_front, dim, "front", true);
    const PointSet r = read_points(reference, num_reference, dim, "reference", false);
    *out = indicator(f, r);
    return MOFB_OK;
  });
}

}  // namespace

extern "C" {

mofb_status mofb_pareto_filter(double* out, size_t out_len, size_t* num_out, const double* points,
                               size_t num_points, size_t dim) {
  return guarded(__func__, [&] {
    require_arg(num_out, "num_out");
    *num_out = 0;
    const PointSet input = read_points(points, num_points, dim, "points", true);
    write_points(out, out_len, num_out, mofb::core::nondominated(input));
    return MOFB_OK;
  });
}

mofb_status mofb_pareto_hypervolume(double* out, const double* points, size_t num_points,
                                    size_t dim, const double* ref, size_t ref_len) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    const PointSet input = read_points(points, num_points, dim, "points", true);
    mofb::capi::require_array(ref, ref_len, dim, "ref", "ref_len");
    mofb::capi::require_finite(ref, ref_len, "ref");
    *out = mofb::core::hypervolume(input, std::vector<double>(ref, ref + ref_len));
    return MOFB_OK;
  });
}

mofb_status mofb_pareto_igd(double* out, const double* front, size_t num_front,
                            const double* reference, size_t num_reference, size_t dim) {
  return distance_indicator(__func__, mofb::core::igd, out, front, num_front, reference,
                            num_reference, dim);
}

mofb_status mofb_pareto_igd_plus(double* out, const double* front, size_t num_front,
                                 const double* reference, size_t num_reference, size_t dim) {
  return distance_indicator(__func__, mofb::core::igd_plus, out, front, num_front, reference,
                            num_reference, dim);
}

mofb_status mofb_pareto_eum(double* out, const double* front, size_t num_front,
                            const double* weights, size_t num_weights, size_t dim) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    const PointSet f = read_points(front, num_front, dim, "front", false);
    const PointSet w = read_points(weights, num_weights, dim, "weights", false);
    require_weights_valid(w);
    *out = mofb::core::expected_utility(f, w);
    return MOFB_OK;
  });
}

mofb_status mofb_pareto_mul(double* out, const double* front, size_t num_front,
                            const double* reference, size_t num_reference, const double* weights,
                            size_t num_weights, size_t dim) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    const PointSet f = read_points(front, num_front, dim, "front", false);
    const PointSet r = read_points(reference, num_reference, dim, "reference", false);
    const PointSet w = read_points(weights, num_weights, dim, "weights", false);
    require_weights_valid(w);
    *out = mofb::core::maximum_utility_loss(f, r, w);
    return MOFB_OK;
  });
}

mofb_status mofb_pareto_sparsity(double* out, const double* points, size_t num_points, size_t dim) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = mofb::core::sparsity(read_points(points, num_points, dim, "points", true));
    return MOFB_OK;
  });
}

mofb_status mofb_pareto_cardinality(size_t* out, const double* points, size_t num_points,
                                    size_t dim) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = mofb::core::cardinality(read_points(points, num_points, dim, "points", true));
    return MOFB_OK;
  });
}

mofb_status mofb_pareto_recovered(size_t* out, const double* front, size_t num_front,
                                  const double* reference, size_t num_reference, size_t dim,
                                  double tolerance) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) {
      fail(MOFB_EINVAL, "tolerance must be finite and >= 0");
    }
    const PointSet f = read_points(front, num_front, dim, "front", true);
    const PointSet r = read_points(reference, num_reference, dim, "reference", true);
    *out = mofb::core::recovered_count(f, r, tolerance);
    return MOFB_OK;
  });
}

mofb_status mofb_weights_evenly_spaced(double* out, size_t out_len, size_t num_weights) {
  return guarded(__func__, [&] {
    if (num_weights < 2) fail(MOFB_EINVAL, "num_weights must be >= 2");
    if (num_weights > mofb::core::kMaxWeights) {
      fail(MOFB_ERANGE, "num_weights exceeds " + std::to_string(mofb::core::kMaxWeights));
    }
    mofb::capi::require_array(out, out_len, mofb::capi::checked_product(num_weights, 2, "out_len"),
                              "out", "out_len");
    write_weights(out, out_len, mofb::core::evenly_spaced_weights(num_weights));
    return MOFB_OK;
  });
}

mofb_status mofb_weights_simplex_lattice_count(size_t* out, size_t dim, uint32_t divisions) {
  return guarded(__func__, [&] {
    require_arg(out, "out");
    *out = 0;
    if (dim == 0) fail(MOFB_EINVAL, "dim must be >= 1");
    if (divisions == 0 && dim > 1) fail(MOFB_EINVAL, "divisions must be >= 1");
    *out = mofb::core::simplex_lattice_count(dim, divisions);
    return MOFB_OK;
  });
}

mofb_status mofb_weights_simplex_lattice(double* out, size_t out_len, size_t dim,
                                         uint32_t divisions) {
  return guarded(__func__, [&] {
    if (dim == 0) fail(MOFB_EINVAL, "dim must be >= 1");
    if (divisions == 0 && dim > 1) fail(MOFB_EINVAL, "divisions must be >= 1");
    const std::size_t count = mofb::core::simplex_lattice_count(dim, divisions);
    mofb::capi::require_array(out, out_len, mofb::capi::checked_product(count, dim, "out_len"),
                              "out", "out_len");
    write_weights(out, out_len, mofb::core::simplex_lattice(dim, divisions));
    return MOFB_OK;
  });
}

mofb_status mofb_weights_random(double* out, size_t out_len, size_t num_weights, size_t dim,
                                uint64_t seed) {
  return guarded(__func__, [&] {
    if (dim == 0) fail(MOFB_EINVAL, "dim must be >= 1");
    if (num_weights == 0) fail(MOFB_EINVAL, "num_weights must be >= 1");
    if (num_weights > mofb::core::kMaxWeights) {
      fail(MOFB_ERANGE, "num_weights exceeds " + std::to_string(mofb::core::kMaxWeights));
    }
    mofb::capi::require_array(
        out, out_len, mofb::capi::checked_product(num_weights, dim, "out_len"), "out", "out_len");
    write_weights(out, out_len, mofb::core::random_weights(num_weights, dim, seed));
    return MOFB_OK;
  });
}

}  // extern "C"

// A set of points in objective space, stored row by row.
#pragma once

#include <cstddef>
#include <vector>

namespace mofb::core {

struct PointSet {
  std::size_t dim = 0;
  std::vector<double> values;  // size() * dim values, row-major

  PointSet() = default;
  explicit PointSet(std::size_t dimension) : dim(dimension) {}
  PointSet(std::size_t dimension, std::vector<double> row_major)
      : dim(dimension), values(std::move(row_major)) {}

  std::size_t size() const { return dim == 0 ? 0 : values.size() / dim; }
  bool empty() const { return size() == 0; }
  const double* point(std::size_t i) const { return values.data() + i * dim; }
  double* point(std::size_t i) { return values.data() + i * dim; }
  void push_back(const double* p) { values.insert(values.end(), p, p + dim); }
};

}  // namespace mofb::core

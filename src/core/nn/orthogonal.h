// Orthogonal weight initialisation (Saxe, McClelland & Ganguli, ICLR 2014), following
// torch.nn.init.orthogonal_ step by step so that a weight drawn here is the one PyTorch would
// produce from the same Gaussian matrix.
#pragma once

#include "core/util/random.h"

namespace mofb::core::nn {

// Fills the rows x cols matrix `weight` (row-major, rows * cols values) with `gain` times a
// matrix with orthonormal columns (rows >= cols) or orthonormal rows (rows < cols). Consumes
// exactly rows * cols values of stream.normal(), in row-major order of the weight.
// rows, cols >= 1.
template <typename Scalar>
void fill_orthogonal(RandomStream& stream, int rows, int cols, double gain, Scalar* weight);

extern template void fill_orthogonal<float>(RandomStream&, int, int, double, float*);
extern template void fill_orthogonal<double>(RandomStream&, int, int, double, double*);

}  // namespace mofb::core::nn

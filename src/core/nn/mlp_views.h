// The Eigen views through which the MLP's forward and backward passes (mlp_forward.cpp,
// mlp_backward.cpp) read and write without copying, and the allocation discipline they keep.
#pragma once

#include <Eigen/Core>

#include "core/nn/mlp.h"

// Allocation discipline. Every matrix a pass writes lives in the MlpCache (or in the caller's
// dx) and is assigned from an expression of its own size, so Eigen keeps the storage and
// reallocates only when the batch size (or the network) changes; backward's gradients share
// two workspace buffers sized for the widest layer, so layers of different widths do not
// resize them either. Products go through product_by_rows() (util/parallel.h: fixed row
// blocks, so any thread count gives the same bits), each block `dst.noalias() += a * b`, which
// evaluates straight into dst, and error messages are built only when an error is thrown (a
// std::string per call would allocate). What remains is inside the GEMM: Eigen's own GEMM packs its
// operands on the stack below 128 KiB and on the heap above (two allocations per 1024 x 1024
// product), while with EIGEN_USE_BLAS OpenBLAS packs into a pool it allocates once - but its
// multi-threaded driver allocates once per ?gemm_ call. Measured with a malloc-counting harness
// (OpenBLAS 0.3.21): 0 allocations per warmed-up forward + backward with EIGEN_USE_BLAS and one
// OpenBLAS thread. MlpCache.KeepsItsBuffersForTheSameBatchSize checks that the buffers stay put.

namespace mofb::core::nn::detail {

template <typename Scalar>
using RowMajorMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename Scalar>
using ConstVectorMap = Eigen::Map<const Vector<Scalar>>;
template <typename Scalar>
using VectorMap = Eigen::Map<Vector<Scalar>>;
// Backward reads and writes gradients that live in the caller's matrices or in the cache's
// flat workspace; Refs take both without copying.
template <typename Scalar>
using ConstMatrixRef = Eigen::Ref<const Matrix<Scalar>>;
template <typename Scalar>
using MatrixRef = Eigen::Ref<Matrix<Scalar>>;

// A matrix's storage as a flat array, for element-wise passes cut into blocks.
template <typename Scalar>
using FlatMap = Eigen::Map<Eigen::Array<Scalar, Eigen::Dynamic, 1>>;
template <typename Scalar>
using ConstFlatMap = Eigen::Map<const Eigen::Array<Scalar, Eigen::Dynamic, 1>>;

}  // namespace mofb::core::nn::detail

#include "core/nn/orthogonal.h"

#include <Eigen/Core>
#include <Eigen/QR>

#include "core/util/error.h"

namespace mofb::core::nn {
namespace {

using MatrixD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;
using RowMajorMatrixD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// torch.nn.init.orthogonal_ fills a contiguous (row-major) rows x cols tensor with N(0, 1).
RowMajorMatrixD draw_gaussian(RandomStream& stream, int rows, int cols) {
  RowMajorMatrixD gaussian(rows, cols);
  double* value = gaussian.data();
  for (Eigen::Index i = 0; i < gaussian.size(); ++i) value[i] = stream.normal();
  return gaussian;
}

// The Q factor of the thin QR decomposition of a tall matrix (rows >= cols), with each column
// multiplied by the sign of the matching diagonal entry of R. Householder QR leaves those
// signs arbitrary; fixing them makes Q = A R^-1 with diag(R) > 0, the unique factor, so Q is
// Haar-distributed (Mezzadri 2007) and equal to PyTorch's up to rounding. A zero diagonal entry
// (probability zero) keeps its column as is rather than zeroing it as torch.sign(0) would.
MatrixD sign_fixed_thin_q(const MatrixD& tall) {
  const Eigen::HouseholderQR<MatrixD> qr(tall);
  MatrixD q = qr.householderQ() * MatrixD::Identity(tall.rows(), tall.cols());
  const auto r_diagonal = qr.matrixQR().diagonal();
  for (Eigen::Index j = 0; j < q.cols(); ++j) {
    if (r_diagonal(j) < 0.0) q.col(j) = -q.col(j);
  }
  return q;
}

}  // namespace

template <typename Scalar>
void fill_orthogonal(RandomStream& stream, int rows, int cols, double gain, Scalar* weight) {
  require(rows >= 1 && cols >= 1, ErrorKind::invalid_argument,
          "fill_orthogonal: the weight must have at least one row and one column");
  require(weight != nullptr, ErrorKind::invalid_argument, "fill_orthogonal: weight is null");
  const RowMajorMatrixD gaussian = draw_gaussian(stream, rows, cols);
  // QR needs a tall matrix: a wide weight is the transpose of a tall one with orthonormal
  // columns, i.e. it gets orthonormal rows.
  const bool wide = rows < cols;
  const MatrixD q = wide ? sign_fixed_thin_q(gaussian.transpose()) : sign_fixed_thin_q(gaussian);
  Eigen::Map<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> out(
      weight, rows, cols);
  if (wide) {
    out = (gain * q.transpose()).template cast<Scalar>();
  } else {
    out = (gain * q).template cast<Scalar>();
  }
}

template void fill_orthogonal<float>(RandomStream&, int, int, double, float*);
template void fill_orthogonal<double>(RandomStream&, int, int, double, double*);

}  // namespace mofb::core::nn

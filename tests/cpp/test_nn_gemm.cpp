// The GEMM seam (core/nn/gemm.h): every backend this build contains computes every operand
// layout the library issues, and gives the same bits on any thread count.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <string>

#include "core/nn/gemm.h"
#include "core/nn/kernels.h"
#include "core/util/error.h"
#include "core/util/parallel.h"

namespace {

using mofb::core::ScopedParallelism;
using mofb::core::nn::gemm_backend;
using mofb::core::nn::gemm_backend_name;
using mofb::core::nn::gemm_backends_compiled;
using mofb::core::nn::GemmBackend;
using mofb::core::nn::GemmPrecision;
using mofb::core::nn::kernels;
using mofb::core::nn::product_by_rows;
using mofb::core::nn::ScopedGemmPrecision;
using mofb::core::nn::set_gemm_backend;

using ColMajor = Eigen::MatrixXf;
using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Puts a backend in use for one test and restores the previous one.
class UsingBackend {
 public:
  explicit UsingBackend(GemmBackend backend) : previous_(set_gemm_backend(backend)) {}
  ~UsingBackend() { set_gemm_backend(previous_); }

 private:
  GemmBackend previous_;
};

// The largest |difference| allowed between a float product of depth k and its double value.
double tolerance(Eigen::Index k) { return 1e-5 * static_cast<double>(k) + 1e-6; }

template <typename Dst, typename Lhs, typename Rhs>
void expect_product(Dst&& dst, const Lhs& lhs, const Rhs& rhs, bool accumulate,
                    const std::string& what) {
  const Eigen::MatrixXd before = dst.template cast<double>();
  const Eigen::MatrixXd expected =
      (accumulate ? before : Eigen::MatrixXd::Zero(dst.rows(), dst.cols())) +
      lhs.template cast<double>() * rhs.template cast<double>();
  product_by_rows(dst, lhs, rhs, accumulate);
  const double error = (dst.template cast<double>() - expected).cwiseAbs().maxCoeff();
  EXPECT_LE(error, tolerance(lhs.cols())) << what;
}

TEST(GemmSeam, EveryBackendComputesEveryLayoutTheLibraryIssues) {
  for (const GemmBackend backend : gemm_backends_compiled()) {
    const UsingBackend using_backend(backend);
    const std::string name = gemm_backend_name(backend);
    ASSERT_EQ(gemm_backend(), backend);
    // Odd sizes, large enough to be cut into row blocks on two threads.
    const Eigen::Index m = 133, n = 71, k = 157;
    for (const int threads : {1, 2}) {
      const ScopedParallelism parallelism(threads);
      for (const bool accumulate : {false, true}) {
        const std::string what = name + ", " + std::to_string(threads) + " thread(s)" +
                                 (accumulate ? ", accumulating" : "");
        const ColMajor x = ColMajor::Random(m, k);
        const RowMajor w = RowMajor::Random(n, k);  // {out, in}, as linear layers store it
        // The linear layer's forward: y = x W^T, y column-major.
        ColMajor y = ColMajor::Random(m, n);
        expect_product(y, x, w.transpose(), accumulate, what + ": x W^T");
        // The weight gradient: dW (row-major) += dy^T x.
        const ColMajor dy = ColMajor::Random(m, n);
        RowMajor dw = RowMajor::Random(n, k);
        expect_product(dw, dy.transpose(), x, accumulate, what + ": dy^T x into row-major");
        // The input gradient: dx = dy W.
        ColMajor dx = ColMajor::Random(m, k);
        expect_product(dx, dy, w, accumulate, what + ": dy W");
        // A block of rows of a taller matrix (Mlp::infer): the outer stride exceeds the rows.
        ColMajor tall_x = ColMajor::Random(m + 40, k);
        ColMajor tall_y = ColMajor::Random(m + 40, n);
        const ColMajor below = tall_y.bottomRows(40);
        expect_product(tall_y.topRows(m), tall_x.topRows(m), w.transpose(), accumulate,
                       what + ": the first rows of taller matrices");
        EXPECT_EQ(tall_y.bottomRows(40), below) << what << ": rows below the block changed";
        // Both operands transposed.
        const ColMajor a = ColMajor::Random(k, m), b = ColMajor::Random(n, k);
        ColMajor c = ColMajor::Random(m, n);
        expect_product(c, a.transpose(), b.transpose(), accumulate, what + ": A^T B^T");
      }
    }
  }
}

TEST(GemmSeam, ADepthOfZeroGivesZerosOrLeavesTheAccumulatorAlone) {
  for (const GemmBackend backend : gemm_backends_compiled()) {
    const UsingBackend using_backend(backend);
    const ColMajor x(9, 0);
    const RowMajor w(5, 0);
    ColMajor y = ColMajor::Constant(9, 5, 3.0f);
    product_by_rows(y, x, w.transpose(), true);
    EXPECT_EQ(y, ColMajor::Constant(9, 5, 3.0f)) << gemm_backend_name(backend);
    product_by_rows(y, x, w.transpose(), false);
    EXPECT_EQ(y, ColMajor::Zero(9, 5)) << gemm_backend_name(backend);
  }
}

// The row blocks depend on the shape only, and each block is one single-threaded backend call:
// 1, 2 and 3 threads give the same bits with every backend.
TEST(GemmSeam, EveryBackendGivesTheSameBitsOnOneTwoAndThreeThreads) {
  for (const GemmBackend backend : gemm_backends_compiled()) {
    const UsingBackend using_backend(backend);
    const ColMajor x = ColMajor::Random(512, 300);
    const RowMajor w = RowMajor::Random(256, 300);
    ColMajor reference(512, 256);
    {
      const ScopedParallelism one(1);
      product_by_rows(reference, x, w.transpose(), false);
    }
    for (const int threads : {2, 3}) {
      const ScopedParallelism parallelism(threads);
      ColMajor y(512, 256);
      product_by_rows(y, x, w.transpose(), false);
      EXPECT_EQ(y, reference) << gemm_backend_name(backend) << ", " << threads << " threads";
    }
  }
}

// BF16 products: both operands rounded to bfloat16, accumulated in FP32. On every backend the
// result is the FP32 product of the rounded operands (to FP32 rounding), which differs from the
// FP32 product of the originals by about 2^-8 relative, and is the same on 1 and 2 threads.
TEST(GemmSeam, Bf16ProductsMultiplyTheRoundedOperandsInFp32) {
  const Eigen::Index m = 96, n = 80, k = 300;
  const ColMajor x = ColMajor::Random(m, k);
  const RowMajor w = RowMajor::Random(n, k);
  ColMajor x16(m, k);
  RowMajor w16(n, k);
  kernels().round_to_bf16(x.data(), x16.data(), static_cast<std::size_t>(x.size()));
  kernels().round_to_bf16(w.data(), w16.data(), static_cast<std::size_t>(w.size()));
  EXPECT_NE(x16, x);
  const Eigen::MatrixXd exact16 = x16.cast<double>() * w16.transpose().cast<double>();
  const Eigen::MatrixXd exact = x.cast<double>() * w.transpose().cast<double>();
  for (const GemmBackend backend : gemm_backends_compiled()) {
    const UsingBackend using_backend(backend);
    const ScopedGemmPrecision bf16(GemmPrecision::bf16);
    ColMajor one(m, n), two(m, n);
    {
      const ScopedParallelism parallelism(1);
      product_by_rows(one, x, w.transpose(), false);
    }
    {
      const ScopedParallelism parallelism(2);
      product_by_rows(two, x, w.transpose(), false);
    }
    EXPECT_EQ(one, two) << gemm_backend_name(backend);
    EXPECT_LE((one.cast<double>() - exact16).cwiseAbs().maxCoeff(), tolerance(k))
        << gemm_backend_name(backend);
    EXPECT_GT((one.cast<double>() - exact).cwiseAbs().maxCoeff(), 10 * tolerance(k))
        << gemm_backend_name(backend) << ": the operands were not rounded";
    // Accumulating adds onto what is there.
    ColMajor acc = ColMajor::Constant(m, n, 1.0f);
    product_by_rows(acc, x, w.transpose(), true);
    EXPECT_LE((acc.cast<double>() - exact16 - Eigen::MatrixXd::Ones(m, n)).cwiseAbs().maxCoeff(),
              tolerance(k));
  }
  // Without the scope, products are FP32 again.
  ColMajor y(m, n);
  product_by_rows(y, x, w.transpose(), false);
  EXPECT_LE((y.cast<double>() - exact).cwiseAbs().maxCoeff(), tolerance(k));
}

TEST(GemmSeam, BothBackendsAreNamedAndTheOpenBlasPathIsAlwaysBuilt) {
  ASSERT_FALSE(gemm_backends_compiled().empty());
  EXPECT_STREQ(gemm_backend_name(GemmBackend::openblas), "openblas");
  EXPECT_STREQ(gemm_backend_name(GemmBackend::onednn), "onednn");
  bool has_openblas = false;
  for (const GemmBackend b : gemm_backends_compiled()) has_openblas |= b == GemmBackend::openblas;
  EXPECT_TRUE(has_openblas) << "the 1.x path is always built";
  if (gemm_backends_compiled().size() == 1) {
    EXPECT_THROW(set_gemm_backend(GemmBackend::onednn), mofb::core::Error);
  }
}

}  // namespace

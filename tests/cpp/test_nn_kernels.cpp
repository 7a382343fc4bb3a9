// The element-wise kernels (core/nn/kernels.h): right against double references, and the same
// bits on every ISA this CPU has (so that switching ISA changes only the GEMMs).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "core/nn/kernels.h"

namespace {

using mofb::core::nn::cpu_isa_name;
using mofb::core::nn::cpu_isa_supported;
using mofb::core::nn::CpuIsa;
using mofb::core::nn::ElementwiseKernels;
using mofb::core::nn::kernels;
using mofb::core::nn::kernels_for;
using mofb::core::nn::kernels_isa;

std::vector<float> random_values(std::size_t n, float scale, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> u(-scale, scale);
  std::vector<float> v(n);
  for (float& x : v) x = u(gen);
  return v;
}

std::vector<const ElementwiseKernels*> every_isa() {
  std::vector<const ElementwiseKernels*> tables;
  for (const CpuIsa isa : {CpuIsa::baseline, CpuIsa::avx2, CpuIsa::avx512}) {
    if (const ElementwiseKernels* k = kernels_for(isa)) tables.push_back(k);
  }
  return tables;
}

TEST(ElementwiseKernels, TheChosenIsaIsSupportedAndTheBaselineAlwaysExists) {
  EXPECT_LE(kernels_isa(), cpu_isa_supported());
  ASSERT_NE(kernels_for(CpuIsa::baseline), nullptr);
  EXPECT_EQ(&kernels(), kernels_for(kernels_isa())) << cpu_isa_name(kernels_isa());
  if (const char* cap = std::getenv("MOFB_CPU_ISA")) {
    if (std::string(cap) == "baseline") {
      EXPECT_EQ(kernels_isa(), CpuIsa::baseline);
    }
    if (std::string(cap) == "avx2") {
      EXPECT_LE(kernels_isa(), CpuIsa::avx2);
    }
  }
}

TEST(ElementwiseKernels, TanhIsWithinThreeUlpOfTheDoubleValueOverItsWholeRange) {
  // Dense near 0 (the polynomial), across the switch at 1/4, and out to saturation.
  std::vector<float> x;
  for (float v = -12.0f; v <= 12.0f; v += 0.00137f) x.push_back(v);
  for (float v = -0.3f; v <= 0.3f; v += 1.1e-5f) x.push_back(v);
  x.push_back(0.0f);
  x.push_back(-0.0f);
  x.push_back(1e-30f);
  for (const ElementwiseKernels* k : every_isa()) {
    std::vector<float> y(x.size());
    k->tanh(x.data(), y.data(), x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double exact = std::tanh(static_cast<double>(x[i]));
      const double ulp = std::max(std::abs(exact), 1e-30) * std::ldexp(1.0, -23);
      ASSERT_LE(std::abs(static_cast<double>(y[i]) - exact), 3 * ulp) << "tanh(" << x[i] << ")";
    }
  }
}

TEST(ElementwiseKernels, EveryIsaGivesTheBitsOfTheBaseline) {
  const ElementwiseKernels& base = *kernels_for(CpuIsa::baseline);
  const std::size_t n = 1000 + 7;  // not a multiple of any vector width
  const std::vector<float> a = random_values(n, 4.0f, 1), b = random_values(n, 1.0f, 2);
  for (const ElementwiseKernels* k : every_isa()) {
    auto same = [&](auto run) {
      std::vector<float> expected(n), got(n);
      run(base, expected);
      run(*k, got);
      return expected == got;
    };
    EXPECT_TRUE(same([&](const ElementwiseKernels& t, std::vector<float>& out) {
      t.tanh(a.data(), out.data(), n);
    }));
    EXPECT_TRUE(same([&](const ElementwiseKernels& t, std::vector<float>& out) {
      t.relu(a.data(), out.data(), n);
    }));
    EXPECT_TRUE(same([&](const ElementwiseKernels& t, std::vector<float>& out) {
      t.tanh_gradient(b.data(), a.data(), out.data(), n);
    }));
    EXPECT_TRUE(same([&](const ElementwiseKernels& t, std::vector<float>& out) {
      t.relu_gradient(a.data(), b.data(), out.data(), n);
    }));
    EXPECT_TRUE(same([&](const ElementwiseKernels& t, std::vector<float>& out) {
      out = a;
      std::vector<float> m = b, v(n, 0.25f);
      t.adam(out.data(), b.data(), m.data(), v.data(), n, 0.9f, 0.999f, 0.1f, 0.001f, 1e-3f, 0.5f,
             1e-8f);
    }));
    EXPECT_TRUE(same([&](const ElementwiseKernels& t, std::vector<float>& out) {
      out = a;
      t.polyak(out.data(), b.data(), n, 0.99f, 0.01f);
    }));
    // LayerNorm of a 37 x 27 block inside a 40-row matrix, and its gradient.
    const std::ptrdiff_t rows = 37, cols = 27, ld = 40;
    const std::vector<float> x = random_values(ld * cols, 4.0f, 3),
                             dy = random_values(ld * cols, 1.0f, 4);
    EXPECT_TRUE(same([&](const ElementwiseKernels& t, std::vector<float>& out) {
      std::vector<float> x_hat(ld * cols), inv_std(rows), y(ld * cols);
      t.layer_norm(x.data(), ld, rows, cols, b.data(), b.data() + cols, 1e-5f, x_hat.data(), ld,
                   inv_std.data(), y.data(), ld);
      std::vector<float> dx(ld * cols), ma(rows), mb(rows);
      t.layer_norm_gradient(dy.data(), ld, x_hat.data(), ld, inv_std.data(), a.data(), rows, cols,
                            dx.data(), ld, ma.data(), mb.data());
      out.assign(y.begin(), y.end());
      out.insert(out.end(), dx.begin(), dx.end());
      out.insert(out.end(), inv_std.begin(), inv_std.end());
      out.resize(n);
    }));
  }
}

TEST(ElementwiseKernels, LayerNormMatchesItsDefinitionInDouble) {
  const std::ptrdiff_t rows = 19, cols = 50, ld = 23;
  std::vector<float> x = random_values(ld * cols, 3.0f, 5);
  for (std::ptrdiff_t j = 0; j < cols; ++j) x[3 + j * ld] = 1000.0f + 0.01f * j;  // |mean| >> sigma
  for (std::ptrdiff_t j = 0; j < cols; ++j) x[4 + j * ld] = 2.5f;                 // constant row
  const std::vector<float> gain = random_values(cols, 2.0f, 6),
                           offset = random_values(cols, 1.0f, 7);
  std::vector<float> x_hat(ld * cols), inv_std(rows), y(ld * cols);
  kernels().layer_norm(x.data(), ld, rows, cols, gain.data(), offset.data(), 1e-5f, x_hat.data(),
                       ld, inv_std.data(), y.data(), ld);
  for (std::ptrdiff_t i = 0; i < rows; ++i) {
    double mean = 0, var = 0;
    for (std::ptrdiff_t j = 0; j < cols; ++j) mean += x[i + j * ld];
    mean /= cols;
    for (std::ptrdiff_t j = 0; j < cols; ++j)
      var += (x[i + j * ld] - mean) * (x[i + j * ld] - mean);
    var /= cols;
    const double inv = 1 / std::sqrt(var + 1e-5);
    EXPECT_NEAR(inv_std[i], inv, 1e-4 * inv) << "row " << i;
    for (std::ptrdiff_t j = 0; j < cols; ++j) {
      const double expected = (x[i + j * ld] - mean) * inv * gain[j] + offset[j];
      ASSERT_NEAR(y[i + j * ld], expected, 2e-3) << "row " << i << " col " << j;
      ASSERT_TRUE(std::isfinite(y[i + j * ld]));
    }
  }
}

TEST(ElementwiseKernels, TdGradientIsTheScaledOffDiagonalErrorWithItsSumsInDouble) {
  const std::ptrdiff_t n = 45;
  const std::vector<float> m = random_values(n * n, 1.0f, 8), t = random_values(n * n, 1.0f, 9);
  std::vector<float> g(n * n, 7.0f);
  const float off = static_cast<float>(n * (n - 1));
  double trace = 0, squares = 0;
  // In two column blocks, as a caller splitting the work would.
  squares += kernels().td_gradient(m.data(), t.data(), n, 0, 20, off, -1.0f / n, g.data(), &trace);
  squares +=
      kernels().td_gradient(m.data(), t.data(), n, 20, n - 20, off, -1.0f / n, g.data(), &trace);
  double expected_squares = 0, expected_trace = 0;
  for (std::ptrdiff_t j = 0; j < n; ++j) {
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      const double d = static_cast<double>(m[i + j * n]) - t[i + j * n];
      if (i == j) {
        expected_trace += m[i + j * n];
        EXPECT_EQ(g[i + j * n], -1.0f / n);
      } else {
        expected_squares += d * d;
        EXPECT_NEAR(g[i + j * n], d / off, 1e-9);
      }
    }
  }
  EXPECT_NEAR(squares, expected_squares, 1e-5 * expected_squares);
  EXPECT_NEAR(trace, expected_trace, 1e-5);
}

}  // namespace

// Tests of the Adam optimiser and Polyak averaging in core/nn.
#include <gtest/gtest.h>

#include "core_errors.h"

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "core/nn/mlp.h"
#include "core/util/error.h"

namespace mofb::core::nn {
namespace {

Adam<double>::Config hand_config() {
  Adam<double>::Config config;
  config.learning_rate = 0.1;
  return config;  // beta1 0.9, beta2 0.999, epsilon 1e-8
}

const std::vector<double> kStartParams = {1.0, -2.0, 0.5};
// The third parameter's first gradient is 0: m = v = 0, so its update is 0 / (0 + eps) = 0.
const std::vector<std::vector<double>> kHandGradients = {
    {0.5, -1.0, 0.0}, {0.3, 0.2, 1e-3}, {-0.4, 0.1, 2.0}};

// The textbook form of Kingma & Ba, written independently of adam.cpp's arrangement.
std::vector<std::vector<double>> reference_trajectory() {
  const Adam<double>::Config config = hand_config();
  std::vector<double> p = kStartParams, m(3, 0.0), v(3, 0.0);
  std::vector<std::vector<double>> trajectory;
  for (std::size_t t = 1; t <= kHandGradients.size(); ++t) {
    for (std::size_t i = 0; i < 3; ++i) {
      const double g = kHandGradients[t - 1][i];
      m[i] = config.beta1 * m[i] + (1.0 - config.beta1) * g;
      v[i] = config.beta2 * v[i] + (1.0 - config.beta2) * g * g;
      const double m_hat = m[i] / (1.0 - std::pow(config.beta1, static_cast<double>(t)));
      const double v_hat = v[i] / (1.0 - std::pow(config.beta2, static_cast<double>(t)));
      p[i] -= config.learning_rate * m_hat / (std::sqrt(v_hat) + config.epsilon);
    }
    trajectory.push_back(p);
  }
  return trajectory;
}

// The same three steps worked out separately (Python, double precision).
const std::vector<std::vector<double>> kHandTrajectory = {
    {0.900000002, -1.900000001, 0.5},
    {0.8042509867088761, -1.8488973939904947, 0.4255873697336899},
    {0.7793923040411518, -1.815824099722949, 0.36167727171583935}};

TEST(Adam, ReferenceTrajectoryMatchesTheHandComputedNumbers) {
  const auto trajectory = reference_trajectory();
  for (std::size_t t = 0; t < trajectory.size(); ++t) {
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(trajectory[t][i], kHandTrajectory[t][i], 1e-15);
  }
}

TEST(Adam, DoubleFollowsTheHandComputedSteps) {
  std::vector<double> params = kStartParams;
  Adam<double> adam(3, hand_config());
  for (std::size_t t = 0; t < kHandGradients.size(); ++t) {
    adam.step(params.data(), kHandGradients[t].data());
    EXPECT_EQ(adam.steps(), t + 1);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(params[i], kHandTrajectory[t][i], 1e-14) << "step " << t + 1 << " param " << i;
    }
  }
  EXPECT_NEAR(adam.first_moment()[0], 0.0275, 1e-15);
  EXPECT_NEAR(adam.second_moment()[2], 0.004000000999, 1e-15);
}

TEST(Adam, FloatFollowsTheHandComputedSteps) {
  Adam<float>::Config config;
  config.learning_rate = 0.1;
  std::vector<float> params(kStartParams.begin(), kStartParams.end());
  Adam<float> adam(3, config);
  for (std::size_t t = 0; t < kHandGradients.size(); ++t) {
    const std::vector<float> grad(kHandGradients[t].begin(), kHandGradients[t].end());
    adam.step(params.data(), grad.data());
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(params[i], kHandTrajectory[t][i], 1e-6) << "step " << t + 1 << " param " << i;
    }
  }
}

// f(p) = sum_i a_i (p_i - c_i)^2 / 2, badly conditioned (a spans two decades).
template <typename Scalar>
void expect_minimises_quadratic(double tolerance) {
  const std::vector<double> a = {1.0, 10.0, 0.1}, c = {0.5, -1.5, 2.0};
  typename Adam<Scalar>::Config config;
  config.learning_rate = 0.01;
  Adam<Scalar> adam(3, config);
  std::vector<Scalar> p(3, Scalar(0)), grad(3);
  for (int step = 0; step < 2000; ++step) {
    for (std::size_t i = 0; i < 3; ++i) grad[i] = static_cast<Scalar>(a[i] * (p[i] - c[i]));
    adam.step(p.data(), grad.data());
  }
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(p[i], c[i], tolerance) << i;
}

TEST(Adam, MinimisesAQuadratic) {
  expect_minimises_quadratic<double>(1e-9);
  expect_minimises_quadratic<float>(1e-4);
}

// A checkpoint is the moments and the step count: an optimiser restored from them continues
// exactly as the original.
TEST(Adam, ResumesFromItsState) {
  std::vector<double> params = kStartParams;
  Adam<double> original(3, hand_config());
  original.step(params.data(), kHandGradients[0].data());
  original.step(params.data(), kHandGradients[1].data());
  std::vector<double> restored_params = params;
  Adam<double> restored(3, hand_config());
  restored.first_moment() = original.first_moment();
  restored.second_moment() = original.second_moment();
  restored.set_steps(original.steps());
  original.step(params.data(), kHandGradients[2].data());
  restored.step(restored_params.data(), kHandGradients[2].data());
  EXPECT_EQ(restored_params, params);
}

TEST(Adam, InvalidArguments) {
  const auto with = [](double lr, double beta1, double beta2, double eps) {
    return [=] {
      Adam<float>::Config config;
      config.learning_rate = lr;
      config.beta1 = beta1;
      config.beta2 = beta2;
      config.epsilon = eps;
      Adam<float> adam(4, config);
    };
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_error(ErrorKind::invalid_argument, with(-1e-3, 0.9, 0.999, 1e-8));
  expect_error(ErrorKind::invalid_argument, with(nan, 0.9, 0.999, 1e-8));
  expect_error(ErrorKind::invalid_argument, with(1e-3, 1.0, 0.999, 1e-8));
  expect_error(ErrorKind::invalid_argument, with(1e-3, 0.9, -0.1, 1e-8));
  expect_error(ErrorKind::invalid_argument, with(1e-3, 0.9, nan, 1e-8));
  expect_error(ErrorKind::invalid_argument, with(1e-3, 0.9, 0.999, -1.0));
  EXPECT_NO_THROW(with(0.0, 0.0, 0.0, 0.0)());

  Adam<float> adam(2, Adam<float>::Config{});
  std::vector<float> values(2, 1.0f);
  expect_error(ErrorKind::invalid_argument, [&] { adam.step(nullptr, values.data()); });
  expect_error(ErrorKind::invalid_argument, [&] { adam.step(values.data(), nullptr); });
  adam.second_moment().resize(3);
  expect_error(ErrorKind::out_of_range, [&] { adam.step(values.data(), values.data()); });
}

// --- Polyak averaging -----------------------------------------------------------------------

template <typename Scalar>
void expect_polyak_semantics() {
  const std::vector<Scalar> online = {Scalar(1.5), Scalar(-3), Scalar(0.125), Scalar(1e6)};
  const std::vector<Scalar> start = {Scalar(-2), Scalar(7), Scalar(0.1), Scalar(-1e-3)};

  std::vector<Scalar> target = start;
  polyak_update(target.data(), online.data(), target.size(), 0.0);
  EXPECT_EQ(target, start);
  polyak_update(target.data(), online.data(), target.size(), 1.0);
  EXPECT_EQ(target, online);

  target = start;
  polyak_update(target.data(), online.data(), target.size(), 0.01);
  for (std::size_t i = 0; i < target.size(); ++i) {
    const double expected =
        0.99 * static_cast<double>(start[i]) + 0.01 * static_cast<double>(online[i]);
    EXPECT_NEAR(
        static_cast<double>(target[i]), expected,
        std::numeric_limits<Scalar>::epsilon() * 4 *
            (std::abs(static_cast<double>(start[i])) + std::abs(static_cast<double>(online[i]))))
        << i;
  }
}

TEST(PolyakUpdate, KeepsCopiesAndMixes) {
  expect_polyak_semantics<float>();
  expect_polyak_semantics<double>();
}

TEST(PolyakUpdate, InvalidArguments) {
  std::vector<double> target(3, 0.0), online(3, 1.0);
  for (const double tau : {-0.01, 1.01, std::numeric_limits<double>::quiet_NaN()}) {
    expect_error(ErrorKind::invalid_argument,
                 [&] { polyak_update(target.data(), online.data(), 3, tau); });
  }
  expect_error(ErrorKind::invalid_argument,
               [&] { polyak_update<double>(nullptr, online.data(), 3, 0.5); });
  EXPECT_NO_THROW(polyak_update<float>(nullptr, nullptr, 0, 0.5));
}

}  // namespace
}  // namespace mofb::core::nn

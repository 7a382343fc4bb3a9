// Adam and Polyak averaging over flat parameter arrays: in float, the kernels of this CPU's ISA
// (kernels.h); in double (the gradient checks), Eigen array expressions over Maps.
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <type_traits>

#include "core/nn/kernels.h"
#include "core/nn/mlp.h"
#include "core/util/error.h"
#include "core/util/parallel.h"

namespace mofb::core::nn {
namespace {

template <typename Scalar>
using ArrayMap = Eigen::Map<Eigen::Array<Scalar, Eigen::Dynamic, 1>>;
template <typename Scalar>
using ConstArrayMap = Eigen::Map<const Eigen::Array<Scalar, Eigen::Dynamic, 1>>;

template <typename Config>
void validate(const Config& config) {
  const auto in_unit_interval = [](double beta) { return beta >= 0.0 && beta < 1.0; };
  if (!(std::isfinite(config.learning_rate) && config.learning_rate >= 0.0)) {
    throw Error(ErrorKind::invalid_argument, "Adam: learning_rate is " +
                                                 std::to_string(config.learning_rate) +
                                                 ", expected a finite value >= 0");
  }
  if (!in_unit_interval(config.beta1) || !in_unit_interval(config.beta2)) {
    throw Error(ErrorKind::invalid_argument,
                "Adam: beta1 and beta2 are " + std::to_string(config.beta1) + " and " +
                    std::to_string(config.beta2) + ", expected both in [0, 1)");
  }
  if (!(std::isfinite(config.epsilon) && config.epsilon >= 0.0)) {
    throw Error(ErrorKind::invalid_argument, "Adam: epsilon is " + std::to_string(config.epsilon) +
                                                 ", expected a finite value >= 0");
  }
}

}  // namespace

template <typename Scalar>
Adam<Scalar>::Adam(std::size_t num_parameters, const Config& config)
    : config_(config), m_(num_parameters, Scalar(0)), v_(num_parameters, Scalar(0)) {
  validate(config);
}

template <typename Scalar>
void Adam<Scalar>::step(Scalar* params, const Scalar* grad) {
  if (m_.size() != v_.size()) {
    throw Error(ErrorKind::out_of_range, "Adam::step: the first and second moments differ in size");
  }
  const auto n = static_cast<Eigen::Index>(m_.size());
  if (n > 0 && (params == nullptr || grad == nullptr)) {
    throw Error(ErrorKind::invalid_argument, "Adam::step: params or grad is null");
  }
  ++steps_;
  // In double: in float, 1 - 0.999^t keeps only about three significant digits for small t.
  const double t = static_cast<double>(steps_);
  const double bias_correction1 = 1.0 - std::pow(config_.beta1, t);
  const double bias_correction2 = 1.0 - std::pow(config_.beta2, t);
  const auto beta1 = static_cast<Scalar>(config_.beta1);
  const auto beta2 = static_cast<Scalar>(config_.beta2);
  const auto one_minus_beta1 = static_cast<Scalar>(1.0 - config_.beta1);
  const auto one_minus_beta2 = static_cast<Scalar>(1.0 - config_.beta2);
  // PyTorch's arrangement of lr * m_hat / (sqrt(v_hat) + eps): the bias corrections fold into
  // a step size and a divisor of sqrt(v).
  const auto step_size = static_cast<Scalar>(config_.learning_rate / bias_correction1);
  const auto sqrt_bias_correction2 = static_cast<Scalar>(std::sqrt(bias_correction2));
  const auto epsilon = static_cast<Scalar>(config_.epsilon);
  if (n == 0) return;

  for_each_block(n, [&](Eigen::Index begin, Eigen::Index count) {
    if constexpr (std::is_same_v<Scalar, float>) {
      kernels().adam(params + begin, grad + begin, m_.data() + begin, v_.data() + begin,
                     static_cast<std::size_t>(count), beta1, beta2, one_minus_beta1,
                     one_minus_beta2, step_size, sqrt_bias_correction2, epsilon);
      return;
    }
    ArrayMap<Scalar> m(m_.data() + begin, count);
    ArrayMap<Scalar> v(v_.data() + begin, count);
    ArrayMap<Scalar> p(params + begin, count);
    const ConstArrayMap<Scalar> g(grad + begin, count);
    m = beta1 * m + one_minus_beta1 * g;
    v = beta2 * v + one_minus_beta2 * g.square();
    p -= step_size * (m / (v.sqrt() / sqrt_bias_correction2 + epsilon));
  });
}

template <typename Scalar>
void polyak_update(Scalar* target, const Scalar* online, std::size_t n, double tau) {
  if (!(tau >= 0.0 && tau <= 1.0)) {
    throw Error(ErrorKind::invalid_argument,
                "polyak_update: tau is " + std::to_string(tau) + ", expected 0 <= tau <= 1");
  }
  if (n == 0) return;
  if (target == nullptr || online == nullptr) {
    throw Error(ErrorKind::invalid_argument, "polyak_update: target or online is null");
  }
  const auto keep = static_cast<Scalar>(1.0 - tau);
  const auto take = static_cast<Scalar>(tau);
  for_each_block(static_cast<Eigen::Index>(n), [&](Eigen::Index begin, Eigen::Index count) {
    if constexpr (std::is_same_v<Scalar, float>) {
      kernels().polyak(target + begin, online + begin, static_cast<std::size_t>(count), keep, take);
      return;
    }
    ArrayMap<Scalar> t(target + begin, count);
    const ConstArrayMap<Scalar> o(online + begin, count);
    // With tau = 0 this is 1 * t + 0 * o and with tau = 1 it is 0 * t + 1 * o: exact.
    t = keep * t + take * o;
  });
}

template class Adam<float>;
template class Adam<double>;
template void polyak_update<float>(float*, const float*, std::size_t, double);
template void polyak_update<double>(double*, const double*, std::size_t, double);

}  // namespace mofb::core::nn

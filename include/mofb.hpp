/*
 * libmofb — the C++17 layer over the C API of <mofb.h>. Header-only.
 *
 * Everything here is inline and calls only the public C functions, so it adds no symbol to
 * libmofb.so.1 and no ABI: it compiles into the program that includes it, against whatever
 * libmofb.so.1 (1.1 or later) that program runs with.
 *
 *  - Handles: mofb::Env, mofb::Agent and mofb::Job own their C handle the way std::unique_ptr
 *    owns a pointer: movable, not copyable (Env::clone copies explicitly), destroyed with the
 *    object. get() lends the C handle to a C call; release() hands it back to the caller.
 *  - Errors: a failing call throws mofb::Error, which carries the mofb_status and the library's
 *    message (mofb_last_error() of that call).
 *  - Arrays go in as mofb::span<const T> (a pointer and a length, from a std::vector, a
 *    std::array, a C array or a braced list) and come out as std::vector or mofb::Points.
 *  - Callbacks are std::function or, for environments, any class with reset() and step().
 *    No exception crosses libmofb: one thrown by a progress, utility or reward callback is
 *    caught at the C boundary, the call is cancelled, and the same exception is rethrown to the
 *    caller of the call that ran the callback; one thrown by an environment becomes the message
 *    of the MOFB_ECALLBACK error (environment callbacks may run on a job's worker threads).
 *
 * Thread-safety and ownership are the C API's (the headers under include/mofb/): one thread at
 * a time per handle unless extract.h says otherwise; a Job shares its Agent and keeps it alive.
 */
#ifndef MOFB_HPP
#define MOFB_HPP

#include <mofb.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace mofb {

/* --- Errors ------------------------------------------------------------------------------ */

/* A failed libmofb call: its status and the library's message, which names the argument. */
class Error : public std::runtime_error {
 public:
  Error(mofb_status status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  mofb_status status() const noexcept { return status_; }

 private:
  mofb_status status_;
};

/* Throws Error with this thread's mofb_last_error() unless status is MOFB_OK. */
inline void check(mofb_status status) {
  if (status != MOFB_OK) throw Error(status, mofb_last_error());
}

/* The C options structs with their defaults (what the C *_INIT macros give), to adjust and
 * pass on: auto options = mofb::agent_options(); options.z_dim = 32; */
inline mofb_env_options env_options() {
  mofb_env_options options{};
  check(mofb_env_options_init(&options, sizeof options));
  return options;
}
inline mofb_agent_options agent_options() {
  mofb_agent_options options{};
  check(mofb_agent_options_init(&options, sizeof options));
  return options;
}
inline mofb_job_options job_options() {
  mofb_job_options options{};
  check(mofb_job_options_init(&options, sizeof options));
  return options;
}
/* The defaults with a selection protocol's presets (mofb_job_options_apply_protocol); set the
 * options given explicitly after, so that they win. */
inline mofb_job_options job_options(mofb_job_protocol protocol) {
  mofb_job_options options = job_options();
  check(mofb_job_options_apply_protocol(&options, protocol));
  return options;
}

/* One front's metrics as a JSON object, the serialisation reports use (mofb_front_metrics_json). */
inline std::string metrics_json(const mofb_front_metrics& metrics) {
  std::size_t length = 0;
  check(mofb_front_metrics_json(nullptr, 0, &length, &metrics));
  std::string text(length + 1, '\0');
  check(mofb_front_metrics_json(&text[0], text.size(), &length, &metrics));
  text.resize(length);
  return text;
}

namespace detail {

/* An output struct of the C API, zeroed, with its struct_size set (the C *_INIT macros, whose C
 * casts would warn under -Wold-style-cast). */
template <class Struct>
Struct sized() {
  Struct value{};
  value.struct_size = static_cast<std::uint32_t>(sizeof(Struct));
  return value;
}

}  // namespace detail

/* --- Arrays ------------------------------------------------------------------------------ */

/* A non-owning view of `size` contiguous T: the C++20 std::span this C++17 layer cannot use. */
template <class T>
class span {
 public:
  using element_type = T;
  using value_type = std::remove_cv_t<T>;

  constexpr span() noexcept = default;
  constexpr span(T* data, std::size_t size) noexcept : data_(data), size_(size) {}
  template <std::size_t N>
  constexpr span(T (&array)[N]) noexcept : data_(array), size_(N) {}
  template <class Container, class = std::enable_if_t<std::is_convertible_v<
                                 decltype(std::data(std::declval<Container&>())), T*>>>
  constexpr span(Container& c) noexcept : data_(std::data(c)), size_(std::size(c)) {}
  /* Views of const elements also bind to temporaries and braced lists: valid for the call
   * they are passed to, like any temporary. */
  template <class Container, class U = T,
            class = std::enable_if_t<
                std::is_const_v<U> &&
                std::is_convertible_v<decltype(std::data(std::declval<const Container&>())), T*>>>
  constexpr span(const Container& c) noexcept : data_(std::data(c)), size_(std::size(c)) {}
#if defined(__GNUC__) && !defined(__clang__)
  // A span made from a braced list in a call's argument lives no longer than the list (the
  // full expression), which is what GCC's warning is about; storing one is the caller's bug.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Winit-list-lifetime"
#endif
  template <class U = T, class = std::enable_if_t<std::is_const_v<U>>>
  constexpr span(std::initializer_list<value_type> list) noexcept
      : data_(list.begin()), size_(list.size()) {}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

  constexpr T* data() const noexcept { return data_; }
  constexpr std::size_t size() const noexcept { return size_; }
  constexpr bool empty() const noexcept { return size_ == 0; }
  constexpr T& operator[](std::size_t i) const noexcept { return data_[i]; }
  constexpr T* begin() const noexcept { return data_; }
  constexpr T* end() const noexcept { return data_ + size_; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

/* A set of points (returns, weights, latents): size() rows of `dim` values, row-major. */
struct Points {
  std::size_t dim = 0;
  std::vector<double> values;

  std::size_t size() const noexcept { return dim == 0 ? 0 : values.size() / dim; }
  bool empty() const noexcept { return size() == 0; }
  span<const double> operator[](std::size_t row) const noexcept {
    return {values.data() + row * dim, dim};
  }
};

namespace detail {

/* Asks a C function with a "NULL buffer returns the count" output for its count, then for the
 * points: query(out, out_len, &count) is called once or twice. */
template <class Query>
Points query_points(std::size_t dim, Query query) {
  Points points;
  points.dim = dim;
  std::size_t count = 0;
  check(query(nullptr, std::size_t{0}, &count));
  points.values.resize(count * dim);
  if (!points.values.empty()) check(query(points.values.data(), points.values.size(), &count));
  return points;
}

/* Points of the same dimension, for the functions that compare two sets. */
inline std::size_t common_dim(const char* function, const Points& a, const Points& b) {
  if (a.dim != b.dim) {
    throw Error(MOFB_ERANGE, std::string(function) + ": the point sets have " +
                                 std::to_string(a.dim) + " and " + std::to_string(b.dim) +
                                 " objectives");
  }
  return a.dim;
}

/* An indicator of two point sets of the same dimension, c_function(out, a, |a|, b, |b|, dim). */
template <class CFunction>
double indicator(const char* function, CFunction c_function, const Points& a, const Points& b) {
  const std::size_t dim = common_dim(function, a, b);
  double out = 0.0;
  check(c_function(&out, a.values.data(), a.size(), b.values.data(), b.size(), dim));
  return out;
}

/* The exception a callback threw, kept until the C call that ran it returns. */
struct CallbackError {
  std::exception_ptr error;

  template <class Body>
  int guard(Body body) noexcept {
    try {
      return body() ? 0 : 1;
    } catch (...) {
      error = std::current_exception();
      return 1;
    }
  }
  /* Rethrows the callback's exception if there was one, else checks the status. */
  void finish(mofb_status status) {
    if (error) std::rethrow_exception(std::exchange(error, nullptr));
    check(status);
  }
};

}  // namespace detail

/* --- Library ------------------------------------------------------------------------------ */

/* The version of the libmofb.so the program runs with ("1.1.0"). */
inline std::string version_string() { return mofb_version_string(); }

/* The library's names of an enum's values (mofb_enum_kind, <mofb/names.h>): the value of a
 * name (mofb::Error MOFB_ENOTFOUND listing the known ones), the name of a value, and every
 * name in value order. */
inline std::int32_t enum_value(mofb_enum_kind kind, const std::string& name) {
  std::int32_t value = 0;
  check(mofb_enum_value(&value, kind, name.c_str()));
  return value;
}
inline std::string enum_name(mofb_enum_kind kind, std::int32_t value) {
  const char* name = nullptr;
  check(mofb_enum_name(&name, kind, value));
  return name;
}
inline std::vector<std::string> enum_names(mofb_enum_kind kind) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < mofb_enum_count(kind); ++i) {
    std::int32_t value = 0;
    const char* name = nullptr;
    check(mofb_enum_entry(&value, &name, kind, i));
    names.emplace_back(name);
  }
  return names;
}

/* --- Environments -------------------------------------------------------------------------- */

/* The shape of an environment (mofb_env_spec with owned strings). */
struct EnvSpec {
  std::uint32_t obs_dim = 0;
  std::uint32_t num_actions = 0;
  std::uint32_t reward_dim = 0;
  std::uint32_t max_steps = 0;              /* 0 = no step limit */
  std::string name;                         /* empty for a user environment: "custom" */
  std::vector<std::string> objective_names; /* empty: "objective_0", ... */
  /* The box of what the environment emits (since 1.1): obs_dim values each in obs_low and
   * obs_high, reward_dim in reward_low and reward_high. spec() fills them (+-infinity where
   * unbounded); for Env::custom each pair is optional (both empty: unbounded), and a declared
   * box lets scaled and one-hot agents use the environment. */
  std::vector<double> obs_low, obs_high;
  std::vector<double> reward_low, reward_high;
  /* Continuous actions (since 1.2): vectors of action_dim values in [action_low, action_high]
   * (both required, finite); num_actions is then 0. action_dim 0: discrete actions. */
  std::uint32_t action_dim = 0;
  std::vector<double> action_low, action_high;
  /* Outcome features (since 1.2): feature_dim values the environment reports after each step
   * (Env::outcome_features), e.g. a forward velocity the observation leaves out; a continuous
   * agent's B reads them. Names optional (empty: "feature_0", ...). For Env::custom the class
   * then provides outcome_features (see there). */
  std::uint32_t feature_dim = 0;
  std::vector<std::string> feature_names;
};

/* The flags a step returns. */
struct StepFlags {
  bool terminated = false;
  bool truncated = false;
};

/* One step's outcome. */
struct Step {
  std::vector<double> obs;
  std::vector<double> reward;
  bool terminated = false;
  bool truncated = false;
};

/* A box: low and high, one value per coordinate (+/- infinity where unbounded). */
struct Bounds {
  std::vector<double> low;
  std::vector<double> high;
};

namespace detail {

struct EnvDeleter {
  void operator()(mofb_env* env) const noexcept { mofb_env_destroy(env); }
};

/* A declared pair of bounds: both empty, or both `dim` values (the library checks the values). */
inline void check_box(const char* what, const std::vector<double>& low,
                      const std::vector<double>& high, std::uint32_t dim) {
  if ((low.empty() && high.empty()) || (low.size() == dim && high.size() == dim)) return;
  throw Error(MOFB_ERANGE, std::string("mofb::Env::custom: ") + what + "_low and " + what +
                               "_high have " + std::to_string(low.size()) + " and " +
                               std::to_string(high.size()) + " values; expected both " +
                               std::to_string(dim) + " or both none");
}

/* Whether a C++ environment class steps or resets many copies at once (see Env::custom). */
template <class Impl, class = void>
struct HasStepBatch : std::false_type {};
template <class Impl>
struct HasStepBatch<Impl,
                    std::void_t<decltype(Impl::step_batch(
                        std::declval<span<Impl* const>>(), std::declval<span<const std::int32_t>>(),
                        std::declval<span<double>>(), std::declval<span<double>>(),
                        std::declval<span<StepFlags>>()))>> : std::true_type {};
template <class Impl, class = void>
struct HasStepBatchContinuous : std::false_type {};
template <class Impl>
struct HasStepBatchContinuous<Impl,
                              std::void_t<decltype(Impl::step_batch(
                                  std::declval<span<Impl* const>>(),
                                  std::declval<span<const double>>(), std::declval<span<double>>(),
                                  std::declval<span<double>>(), std::declval<span<StepFlags>>()))>>
    : std::true_type {};
/* Whether a C++ environment class steps with an action index, or with an action vector. */
template <class Impl, class = void>
struct HasDiscreteStep : std::false_type {};
template <class Impl>
struct HasDiscreteStep<
    Impl, std::void_t<decltype(std::declval<Impl&>().step(
              std::int32_t{}, std::declval<span<double>>(), std::declval<span<double>>()))>>
    : std::true_type {};
template <class Impl, class = void>
struct HasContinuousStep : std::false_type {};
template <class Impl>
struct HasContinuousStep<Impl, std::void_t<decltype(std::declval<Impl&>().step(
                                   std::declval<span<const double>>(), std::declval<span<double>>(),
                                   std::declval<span<double>>()))>> : std::true_type {};
template <class Impl, class = void>
struct HasOutcomeFeatures : std::false_type {};
template <class Impl>
struct HasOutcomeFeatures<Impl, std::void_t<decltype(std::declval<const Impl&>().outcome_features(
                                    std::declval<span<double>>()))>> : std::true_type {};
template <class Impl, class = void>
struct HasResetBatch : std::false_type {};
template <class Impl>
struct HasResetBatch<Impl,
                     std::void_t<decltype(Impl::reset_batch(
                         std::declval<span<Impl* const>>(),
                         std::declval<span<const std::uint64_t>>(), std::declval<span<double>>()))>>
    : std::true_type {};

/* The C callback table of a C++ environment class (see Env::custom). */
template <class Impl>
struct CustomEnvCallbacks {
  static int fail(const char* what) noexcept {
    mofb_error_set(MOFB_ECALLBACK, what);
    return 1;
  }
  template <class Body>
  static int guard(Body body) noexcept {
    try {
      body();
      return 0;
    } catch (const std::exception& e) {
      return fail(e.what());
    } catch (...) {
      return fail("a C++ exception that is not a std::exception");
    }
  }
  static int reset(void* self, std::uint64_t seed, double* obs, std::size_t obs_len) {
    return guard([&] { static_cast<Impl*>(self)->reset(seed, span<double>(obs, obs_len)); });
  }
  static int step(void* self, std::int32_t action, double* obs, std::size_t obs_len, double* reward,
                  std::size_t reward_len, std::int32_t* terminated, std::int32_t* truncated) {
    return guard([&] {
      const StepFlags flags = static_cast<Impl*>(self)->step(action, span<double>(obs, obs_len),
                                                             span<double>(reward, reward_len));
      *terminated = flags.terminated ? 1 : 0;
      *truncated = flags.truncated ? 1 : 0;
    });
  }
  static int step_continuous(void* self, const double* action, std::size_t action_len, double* obs,
                             std::size_t obs_len, double* reward, std::size_t reward_len,
                             std::int32_t* terminated, std::int32_t* truncated) {
    return guard([&] {
      const StepFlags flags = static_cast<Impl*>(self)->step(span<const double>(action, action_len),
                                                             span<double>(obs, obs_len),
                                                             span<double>(reward, reward_len));
      *terminated = flags.terminated ? 1 : 0;
      *truncated = flags.truncated ? 1 : 0;
    });
  }
  static int outcome_features(void* self, double* features, std::size_t features_len) {
    return guard([&] {
      if constexpr (HasOutcomeFeatures<Impl>::value) {
        static_cast<const Impl*>(self)->outcome_features(span<double>(features, features_len));
      }
    });
  }
  static int clone(void* self, void** out) {
    return guard([&] { *out = new Impl(*static_cast<const Impl*>(self)); });
  }
  /* The copies of a batched call as objects of the class (one buffer per thread: a job's
   * threads step their chunks concurrently). */
  static span<Impl* const> copies(void* const* user_data, std::size_t count) {
    thread_local std::vector<Impl*> objects;
    objects.resize(count);
    for (std::size_t i = 0; i < count; ++i) objects[i] = static_cast<Impl*>(user_data[i]);
    return span<Impl* const>(objects.data(), count);
  }
  static int step_batch(void* const* user_data, std::size_t count, const std::int32_t* actions,
                        double* obs, std::size_t obs_len, double* reward, std::size_t reward_len,
                        std::int32_t* terminated, std::int32_t* truncated) {
    return guard([&] {
      thread_local std::vector<StepFlags> flags;
      flags.assign(count, StepFlags{});
      Impl::step_batch(copies(user_data, count), span<const std::int32_t>(actions, count),
                       span<double>(obs, obs_len), span<double>(reward, reward_len),
                       span<StepFlags>(flags.data(), count));
      for (std::size_t i = 0; i < count; ++i) {
        terminated[i] = flags[i].terminated ? 1 : 0;
        truncated[i] = flags[i].truncated ? 1 : 0;
      }
    });
  }
  static int step_batch_continuous(void* const* user_data, std::size_t count, const double* actions,
                                   std::size_t actions_len, double* obs, std::size_t obs_len,
                                   double* reward, std::size_t reward_len, std::int32_t* terminated,
                                   std::int32_t* truncated) {
    return guard([&] {
      thread_local std::vector<StepFlags> flags;
      flags.assign(count, StepFlags{});
      Impl::step_batch(copies(user_data, count), span<const double>(actions, actions_len),
                       span<double>(obs, obs_len), span<double>(reward, reward_len),
                       span<StepFlags>(flags.data(), count));
      for (std::size_t i = 0; i < count; ++i) {
        terminated[i] = flags[i].terminated ? 1 : 0;
        truncated[i] = flags[i].truncated ? 1 : 0;
      }
    });
  }
  static int reset_batch(void* const* user_data, std::size_t count, const std::uint64_t* seeds,
                         double* obs, std::size_t obs_len) {
    return guard([&] {
      Impl::reset_batch(copies(user_data, count), span<const std::uint64_t>(seeds, count),
                        span<double>(obs, obs_len));
    });
  }
  static void destroy(void* self) { delete static_cast<Impl*>(self); }
};

}  // namespace detail

/* An environment: a built-in one by id, or a C++ class of the caller's. */
class Env {
 public:
  /* Adopts a C handle (NULL makes an empty Env). */
  explicit Env(mofb_env* handle = nullptr) noexcept : handle_(handle) {}

  /* A built-in environment by id (`mofb envs` lists them), with mofb::env_options()'s
   * defaults unless `options` says otherwise. */
  explicit Env(const std::string& id, const mofb_env_options& options = env_options()) {
    mofb_env* env = nullptr;
    check(mofb_env_create(&env, id.c_str(), &options));
    handle_.reset(env);
  }

  /* Every built-in id, continuous-action ones included, in the library's order. */
  static std::vector<std::string> builtin_ids() {
    std::vector<std::string> ids;
    for (std::size_t i = 0; i < mofb_env_builtin_count_all(); ++i) {
      const char* id = nullptr;
      check(mofb_env_builtin_id_all(&id, i));
      ids.emplace_back(id);
    }
    return ids;
  }

  /* Since 1.2: the ids registered by plugins (such as the MuJoCo environments, when the
   * mofb-plugin-mujoco package is installed) or by mofb_env_register, in registration order. */
  static std::vector<std::string> registered_ids() {
    std::vector<std::string> ids;
    for (std::size_t i = 0; i < mofb_env_registered_count(); ++i) {
      const char* id = nullptr;
      check(mofb_env_registered_id(&id, i));
      ids.emplace_back(id);
    }
    return ids;
  }

  /*
   * An environment backed by `impl`, an object of a class with
   *     void reset(uint64_t seed, mofb::span<double> obs);
   *     mofb::StepFlags step(int32_t action, mofb::span<double> obs, mofb::span<double> reward);
   * (obs has spec.obs_dim values, reward spec.reward_dim, already zero). A copy-constructible
   * class is cloned by copying, so extraction jobs run it on several threads at once, one copy
   * per thread; any other is used in place. An exception thrown by reset or step fails the
   * library call that stepped the environment with MOFB_ECALLBACK and the exception's what().
   *
   * A class may also step (and reset) many copies at once, as the C table's step_batch and
   * reset_batch do, with static members
   *     static void step_batch(mofb::span<Impl* const> copies, mofb::span<const int32_t> actions,
   *                            mofb::span<double> obs, mofb::span<double> rewards,
   *                            mofb::span<mofb::StepFlags> flags);
   *     static void reset_batch(mofb::span<Impl* const> copies,
   *                             mofb::span<const uint64_t> seeds, mofb::span<double> obs);
   * (row i of obs and rewards, and flags[i], belong to copies[i]); extraction chunks and
   * training lanes (collection_envs) then make one call per step for all their copies.
   *
   * For continuous actions (spec.action_dim >= 1, with its action bounds; since 1.2) the class
   * steps with an action vector instead,
   *     mofb::StepFlags step(mofb::span<const double> action, mofb::span<double> obs,
   *                          mofb::span<double> reward);
   * (already checked against the bounds), and batches with step_batch taking
   * mofb::span<const double> actions (row i for copies[i]). A spec with feature_dim >= 1 needs
   *     void outcome_features(mofb::span<double> features) const;
   * which writes the features of the step just taken.
   */
  template <class Impl>
  static Env custom(const EnvSpec& spec, Impl impl) {
    using Callbacks = detail::CustomEnvCallbacks<Impl>;
    if (!spec.objective_names.empty() && spec.objective_names.size() != spec.reward_dim) {
      throw Error(MOFB_ERANGE, "mofb::Env::custom: " + std::to_string(spec.objective_names.size()) +
                                   " objective names for reward_dim " +
                                   std::to_string(spec.reward_dim));
    }
    detail::check_box("obs", spec.obs_low, spec.obs_high, spec.obs_dim);
    detail::check_box("reward", spec.reward_low, spec.reward_high, spec.reward_dim);
    detail::check_box("action", spec.action_low, spec.action_high, spec.action_dim);
    std::vector<const char*> names;
    for (const std::string& name : spec.objective_names) names.push_back(name.c_str());
    mofb_env_spec c_spec = detail::sized<mofb_env_spec>();
    c_spec.obs_dim = spec.obs_dim;
    c_spec.num_actions = spec.num_actions;
    c_spec.reward_dim = spec.reward_dim;
    c_spec.max_steps = spec.max_steps;
    c_spec.name = spec.name.empty() ? nullptr : spec.name.c_str();
    c_spec.objective_names = names.empty() ? nullptr : names.data();
    c_spec.obs_low = spec.obs_low.empty() ? nullptr : spec.obs_low.data();
    c_spec.obs_high = spec.obs_high.empty() ? nullptr : spec.obs_high.data();
    c_spec.reward_low = spec.reward_low.empty() ? nullptr : spec.reward_low.data();
    c_spec.reward_high = spec.reward_high.empty() ? nullptr : spec.reward_high.data();
    c_spec.action_dim = spec.action_dim;
    c_spec.action_low = spec.action_low.empty() ? nullptr : spec.action_low.data();
    c_spec.action_high = spec.action_high.empty() ? nullptr : spec.action_high.data();
    if (!spec.feature_names.empty() && spec.feature_names.size() != spec.feature_dim) {
      throw Error(MOFB_ERANGE, "mofb::Env::custom: " + std::to_string(spec.feature_names.size()) +
                                   " feature names for feature_dim " +
                                   std::to_string(spec.feature_dim));
    }
    std::vector<const char*> feature_names;
    for (const std::string& name : spec.feature_names) feature_names.push_back(name.c_str());
    c_spec.feature_dim = spec.feature_dim;
    c_spec.feature_names = feature_names.empty() ? nullptr : feature_names.data();
    static_assert(detail::HasDiscreteStep<Impl>::value || detail::HasContinuousStep<Impl>::value,
                  "an environment class needs step(int32_t, obs, reward) or "
                  "step(span<const double> action, obs, reward)");
    mofb_env_callbacks callbacks = detail::sized<mofb_env_callbacks>();
    callbacks.reset = &Callbacks::reset;
    // The step of the spec's kind of action (the library refuses a class without it).
    const bool continuous = spec.action_dim != 0;
    if constexpr (detail::HasDiscreteStep<Impl>::value) {
      if (!continuous) callbacks.step = &Callbacks::step;
    }
    if constexpr (detail::HasContinuousStep<Impl>::value) {
      if (continuous) callbacks.step_continuous = &Callbacks::step_continuous;
    }
    if constexpr (std::is_copy_constructible_v<Impl>) callbacks.clone = &Callbacks::clone;
    if constexpr (detail::HasStepBatch<Impl>::value) {
      if (!continuous) callbacks.step_batch = &Callbacks::step_batch;
    }
    if constexpr (detail::HasStepBatchContinuous<Impl>::value) {
      if (continuous) callbacks.step_batch_continuous = &Callbacks::step_batch_continuous;
    }
    if constexpr (detail::HasResetBatch<Impl>::value) {
      callbacks.reset_batch = &Callbacks::reset_batch;
    }
    if constexpr (detail::HasOutcomeFeatures<Impl>::value) {
      if (spec.feature_dim != 0) callbacks.outcome_features = &Callbacks::outcome_features;
    }
    callbacks.destroy = &Callbacks::destroy;
    mofb_env* env = nullptr;
    // The library owns the copy from here on: it calls destroy, even when creation fails.
    check(mofb_env_create_custom(&env, &c_spec, &callbacks, new Impl(std::move(impl))));
    return Env(env);
  }

  mofb_env* get() const noexcept { return handle_.get(); }
  mofb_env* release() noexcept { return handle_.release(); }
  explicit operator bool() const noexcept { return handle_ != nullptr; }

  /* An independent copy in its initial state (MOFB_ENOTSUP for a user environment that
   * cannot be cloned). */
  Env clone() const {
    mofb_env* copy = nullptr;
    check(mofb_env_clone(&copy, get()));
    return Env(copy);
  }

  EnvSpec spec() const {
    mofb_env_spec c_spec = detail::sized<mofb_env_spec>();
    check(mofb_env_get_spec(&c_spec, get()));
    EnvSpec spec;
    spec.obs_dim = c_spec.obs_dim;
    spec.num_actions = c_spec.num_actions;
    spec.reward_dim = c_spec.reward_dim;
    spec.max_steps = c_spec.max_steps;
    if (c_spec.name != nullptr) spec.name = c_spec.name;
    for (std::uint32_t i = 0; i < c_spec.reward_dim && c_spec.objective_names != nullptr; ++i) {
      spec.objective_names.emplace_back(c_spec.objective_names[i]);
    }
    const auto copy = [](const double* values, std::uint32_t n) {
      return values == nullptr ? std::vector<double>() : std::vector<double>(values, values + n);
    };
    spec.obs_low = copy(c_spec.obs_low, c_spec.obs_dim);
    spec.obs_high = copy(c_spec.obs_high, c_spec.obs_dim);
    spec.reward_low = copy(c_spec.reward_low, c_spec.reward_dim);
    spec.reward_high = copy(c_spec.reward_high, c_spec.reward_dim);
    spec.action_dim = c_spec.action_dim;
    spec.action_low = copy(c_spec.action_low, c_spec.action_dim);
    spec.action_high = copy(c_spec.action_high, c_spec.action_dim);
    spec.feature_dim = c_spec.feature_dim;
    for (std::uint32_t i = 0; i < c_spec.feature_dim && c_spec.feature_names != nullptr; ++i) {
      spec.feature_names.emplace_back(c_spec.feature_names[i]);
    }
    return spec;
  }

  /* Since 1.2: the outcome features of the step just taken (spec().feature_dim values). */
  std::vector<double> outcome_features() const {
    std::vector<double> features(spec().feature_dim);
    check(mofb_env_outcome_features(features.data(), features.size(), get()));
    return features;
  }

  Bounds obs_bounds() const {
    Bounds bounds;
    bounds.low.resize(spec().obs_dim);
    bounds.high.resize(bounds.low.size());
    check(mofb_env_obs_bounds(bounds.low.data(), bounds.high.data(), bounds.low.size(), get()));
    return bounds;
  }

  Bounds reward_bounds() const {
    Bounds bounds;
    bounds.low.resize(spec().reward_dim);
    bounds.high.resize(bounds.low.size());
    check(mofb_env_reward_bounds(bounds.low.data(), bounds.high.data(), bounds.low.size(), get()));
    return bounds;
  }

  /* The box of a continuous environment's actions (MOFB_EINVAL for discrete actions). */
  Bounds action_bounds() const {
    Bounds bounds;
    bounds.low.resize(spec().action_dim);
    bounds.high.resize(bounds.low.size());
    check(mofb_env_action_bounds(bounds.low.data(), bounds.high.data(), bounds.low.size(), get()));
    return bounds;
  }

  /* Starts an episode; returns the first observation. */
  std::vector<double> reset(std::uint64_t seed) {
    std::vector<double> obs(spec().obs_dim);
    check(mofb_env_reset(obs.data(), obs.size(), get(), seed));
    return obs;
  }

  Step step(std::int32_t action) {
    return step_with([&](Step& out, std::int32_t* terminated, std::int32_t* truncated) {
      return mofb_env_step(out.obs.data(), out.obs.size(), out.reward.data(), out.reward.size(),
                           terminated, truncated, get(), action);
    });
  }

  /* A step of a continuous environment: action_dim values within action_bounds(). */
  Step step_continuous(span<const double> action) {
    return step_with([&](Step& out, std::int32_t* terminated, std::int32_t* truncated) {
      return mofb_env_step_continuous(out.obs.data(), out.obs.size(), out.reward.data(),
                                      out.reward.size(), terminated, truncated, get(),
                                      action.data(), action.size());
    });
  }

  std::uint64_t episode_steps() const {
    std::uint64_t steps = 0;
    check(mofb_env_episode_steps(&steps, get()));
    return steps;
  }

  /* The reference Pareto front of gamma-discounted returns over `objectives` (all when
   * empty); MOFB_ENOTSUP for a user environment. */
  Points reference_front(double gamma = 1.0, span<const std::uint32_t> objectives = {},
                         std::uint32_t flags = MOFB_FRONT_NONDOMINATED) const {
    const std::size_t dim = objectives.empty() ? spec().reward_dim : objectives.size();
    return detail::query_points(dim, [&](double* out, std::size_t len, std::size_t* count) {
      return mofb_env_reference_front(out, len, count, get(), gamma, objectives.data(),
                                      objectives.size(), flags);
    });
  }

 private:
  // A step through `call` (a C step function) into a Step sized by the spec.
  template <class Call>
  Step step_with(const Call& call) {
    const EnvSpec s = spec();
    Step out;
    out.obs.resize(s.obs_dim);
    out.reward.resize(s.reward_dim);
    std::int32_t terminated = 0, truncated = 0;
    check(call(out, &terminated, &truncated));
    out.terminated = terminated != 0;
    out.truncated = truncated != 0;
    return out;
  }

  std::unique_ptr<mofb_env, detail::EnvDeleter> handle_;
};

/* --- Agents -------------------------------------------------------------------------------- */

/* Called during training; return false to stop (the call then throws MOFB_ECANCELED). */
using TrainProgressFn = std::function<bool(const mofb_train_progress&)>;

/* A reward given as a function of the next observation. */
using RewardFn = std::function<double(span<const double> next_obs)>;

namespace detail {

struct AgentDeleter {
  void operator()(mofb_agent* agent) const noexcept { mofb_agent_destroy(agent); }
};

struct TrainProgress : CallbackError {
  const TrainProgressFn* fn = nullptr;
  static int call(const mofb_train_progress* progress, void* self) {
    auto* state = static_cast<TrainProgress*>(self);
    return state->guard([&] { return (*state->fn)(*progress); });
  }
  mofb_progress_fn callback() const { return fn != nullptr && *fn ? &call : nullptr; }
};

}  // namespace detail

/* A Forward-Backward agent. */
class Agent {
 public:
  /* Adopts a C handle (NULL makes an empty Agent). */
  explicit Agent(mofb_agent* handle = nullptr) noexcept : handle_(handle) {}

  /* An untrained agent for environments with env's spaces. */
  explicit Agent(const Env& env, const mofb_agent_options& options = agent_options()) {
    mofb_agent* agent = nullptr;
    check(mofb_agent_create(&agent, env.get(), &options));
    handle_.reset(agent);
  }

  /* An untrained agent from explicit spaces, for offline training (bounds: obs_dim values
   * each, or both empty). */
  static Agent for_spaces(std::uint32_t obs_dim, std::uint32_t num_actions,
                          span<const double> obs_low = {}, span<const double> obs_high = {},
                          const mofb_agent_options& options = agent_options()) {
    if (obs_low.size() != obs_high.size()) {
      throw Error(MOFB_ERANGE, "mofb::Agent::for_spaces: obs_low has " +
                                   std::to_string(obs_low.size()) + " values, obs_high " +
                                   std::to_string(obs_high.size()));
    }
    mofb_agent* agent = nullptr;
    check(mofb_agent_create_for_spaces(&agent, obs_dim, num_actions, obs_low.data(),
                                       obs_high.data(), obs_low.size(), &options));
    return Agent(agent);
  }

  /* An agent saved by save(). */
  static Agent load(const std::string& path) {
    mofb_agent* agent = nullptr;
    check(mofb_agent_load(&agent, path.c_str()));
    return Agent(agent);
  }

  /* The named hyperparameters of a kind of agent (a mofb_agent_kind; discrete by default),
   * their defaults and bounds (static strings). */
  static std::vector<mofb_param_info> params(std::int32_t kind = MOFB_AGENT_DISCRETE) {
    std::size_t count = 0;
    check(mofb_agent_kind_param_count(&count, kind));
    std::vector<mofb_param_info> infos;
    for (std::size_t i = 0; i < count; ++i) {
      mofb_param_info info = detail::sized<mofb_param_info>();
      check(mofb_agent_kind_param_info(&info, kind, i));
      infos.push_back(info);
    }
    return infos;
  }

  /* Since 1.2: MOFB_AGENT_DISCRETE or MOFB_AGENT_CONTINUOUS (an actor, for continuous
   * actions). */
  std::int32_t kind() const {
    std::int32_t k = 0;
    check(mofb_agent_get_kind(&k, get()));
    return k;
  }
  bool continuous() const { return kind() == MOFB_AGENT_CONTINUOUS; }

  mofb_agent* get() const noexcept { return handle_.get(); }
  mofb_agent* release() noexcept { return handle_.release(); }
  explicit operator bool() const noexcept { return handle_ != nullptr; }

  /* Saves atomically: a crash mid-write leaves any previous file intact. */
  void save(const std::string& path) const { check(mofb_agent_save(get(), path.c_str())); }

  mofb_agent_info info() const {
    mofb_agent_info info = detail::sized<mofb_agent_info>();
    check(mofb_agent_get_info(&info, get()));
    return info;
  }

  void set_threads(std::uint32_t num_threads) { check(mofb_agent_set_threads(get(), num_threads)); }
  double param(const std::string& name) const {
    double value = 0.0;
    check(mofb_agent_get_param(&value, get(), name.c_str()));
    return value;
  }
  void set_param(const std::string& name, double value) {
    check(mofb_agent_set_param(get(), name.c_str(), value));
  }

  /* Collects env_steps steps from env and trains as it goes; `progress` (may be empty) is
   * called about every report_every steps (0 = only at the end). */
  void train(Env& env, std::uint64_t env_steps, std::uint64_t report_every = 0,
             const TrainProgressFn& progress = {}) {
    detail::TrainProgress state;
    state.fn = &progress;
    state.finish(
        mofb_agent_train(get(), env.get(), env_steps, report_every, state.callback(), &state));
  }

  /* Appends reward-free transitions: obs and next_obs hold actions.size() rows of obs_dim
   * values; terminals one 0/1 per transition. */
  void add_transitions(span<const double> obs, span<const std::int32_t> actions,
                       span<const double> next_obs, span<const std::int32_t> terminals) {
    if (terminals.size() != actions.size()) {
      throw Error(MOFB_ERANGE, "mofb::Agent::add_transitions: " + std::to_string(actions.size()) +
                                   " actions but " + std::to_string(terminals.size()) +
                                   " terminals");
    }
    check(mofb_agent_add_transitions(get(), obs.data(), obs.size(), actions.data(), next_obs.data(),
                                     next_obs.size(), terminals.data(), actions.size()));
  }

  void train_offline(std::uint64_t updates, std::uint64_t report_every = 0,
                     const TrainProgressFn& progress = {}) {
    detail::TrainProgress state;
    state.fn = &progress;
    state.finish(mofb_agent_train_offline(get(), updates, report_every, state.callback(), &state));
  }

  /* The greedy actions of pi_z for `count` (observation, latent) rows. */
  std::vector<std::int32_t> act(span<const double> obs, span<const double> z,
                                std::size_t count = 1) const {
    std::vector<std::int32_t> actions(count);
    check(mofb_agent_act(actions.data(), count, get(), obs.data(), obs.size(), z.data(), z.size()));
    return actions;
  }

  /* Since 1.2, continuous agents: the actor's mean actions for `count` (observation, latent)
   * rows, count * action_dim values in the action box. */
  std::vector<double> act_continuous(span<const double> obs, span<const double> z,
                                     std::size_t count = 1) const {
    std::vector<double> actions(count * info().action_dim);
    check(mofb_agent_act_continuous(actions.data(), actions.size(), get(), obs.data(), obs.size(),
                                    z.data(), z.size(), count));
    return actions;
  }

  /* Since 1.2, continuous agents: Q(s, a, z) for `count` (observation, action, latent) rows. */
  std::vector<double> q_values_continuous(span<const double> obs, span<const double> actions,
                                          span<const double> z, std::size_t count = 1) const {
    std::vector<double> q(count);
    check(mofb_agent_q_values_continuous(q.data(), count, get(), obs.data(), obs.size(),
                                         actions.data(), actions.size(), z.data(), z.size()));
    return q;
  }

  /* Since 1.2, continuous agents: B(x') of `count` transition outcomes (next observations,
   * actions and the environment's outcome features), count * z_dim values. */
  std::vector<double> embed_outcomes(span<const double> next_obs, span<const double> actions,
                                     span<const double> features, std::size_t count = 1) const {
    std::vector<double> z(count * info().z_dim);
    check(mofb_agent_embed_outcomes(
        z.data(), z.size(), get(), next_obs.data(), next_obs.size(), actions.data(), actions.size(),
        features.size() == 0 ? nullptr : features.data(), features.size(), count));
    return z;
  }

  /* Q(s, ., z) for `count` rows: count * num_actions values. */
  std::vector<double> q_values(span<const double> obs, span<const double> z,
                               std::size_t count = 1) const {
    std::vector<double> q(count * info().num_actions);
    check(mofb_agent_q_values(q.data(), q.size(), get(), obs.data(), obs.size(), z.data(), z.size(),
                              count));
    return q;
  }

  /* B(obs) rescaled to norm sqrt(z_dim) for `count` observations: count * z_dim values. */
  std::vector<double> embed(span<const double> obs, std::size_t count = 1) const {
    std::vector<double> z(count * info().z_dim);
    check(mofb_agent_embed(z.data(), z.size(), get(), obs.data(), obs.size(), count));
    return z;
  }

  /* The reward latent of the linear reward weights . r over the stored transitions. */
  std::vector<double> reward_latent(span<const double> weights) const {
    std::vector<double> z(info().z_dim);
    check(mofb_agent_reward_latent(z.data(), z.size(), get(), weights.data(), weights.size()));
    return z;
  }

  /* The reward latent of a reward given as a function of the next observation. */
  std::vector<double> reward_latent(const RewardFn& reward) const {
    struct State : detail::CallbackError {
      const RewardFn* fn;
      static int call(double* out, const double* next_obs, std::size_t obs_len, void* self) {
        auto* state = static_cast<State*>(self);
        return state->guard([&] {
          *out = (*state->fn)(span<const double>(next_obs, obs_len));
          return true;
        });
      }
    } state;
    state.fn = &reward;
    std::vector<double> z(info().z_dim);
    state.finish(mofb_agent_reward_latent_fn(z.data(), z.size(), get(), &State::call, &state));
    return z;
  }

 private:
  std::unique_ptr<mofb_agent, detail::AgentDeleter> handle_;
};

/* --- Extraction jobs ----------------------------------------------------------------------- */

/* Called between batches of rollouts; return false to cancel (MOFB_ECANCELED). */
using JobProgressFn = std::function<bool(const mofb_job_progress&)>;

/* A utility of a vector return under a weight (both num_objectives values); must be finite. */
using UtilityFn = std::function<double(span<const double> returns, span<const double> weight)>;

/* Per weight: the selected latent and its estimated and evaluated returns (all objectives). */
struct Selection {
  Points latents;
  Points estimated;
  Points evaluated;
};

/* Since 1.2: the hops a selection follows before its latent (Job::route; empty: none). */
struct Route {
  Points latents;                     /* hops x z_dim */
  Points waypoints;                   /* hops x obs_dim */
  std::vector<std::uint64_t> budgets; /* hops */
  std::size_t hops() const { return budgets.size(); }
};

namespace detail {

struct JobDeleter {
  void operator()(mofb_job* job) const noexcept { mofb_job_destroy(job); }
};

/* What a job's callbacks need for as long as the job may call them: held at a fixed address,
 * so that a Job can move while its C job keeps the pointer. */
struct JobCallbacks : CallbackError {
  JobProgressFn progress;
  UtilityFn utility;

  static int call_progress(const mofb_job_progress* p, void* self) {
    auto* state = static_cast<JobCallbacks*>(self);
    return state->guard([&] { return state->progress(*p); });
  }
  static double call_utility(const double* returns, const double* weight, std::size_t dim,
                             void* self) {
    auto* state = static_cast<JobCallbacks*>(self);
    double value = NAN;  // a non-finite utility fails the run, which then rethrows
    state->guard([&] {
      value = state->utility(span<const double>(returns, dim), span<const double>(weight, dim));
      return true;
    });
    return value;
  }
  mofb_job_progress_fn progress_callback() const { return progress ? &call_progress : nullptr; }
};

}  // namespace detail

/* An extraction job: one frozen agent, one environment, late-bound preferences. */
class Job {
 public:
  Job() = default;

  /* A job for `agent` on `env` (docs/extraction.md). The job shares the agent; env is cloned
   * when it can be (else used in place and kept alive by the job). */
  Job(const Agent& agent, Env& env, const mofb_job_options& options = job_options())
      : callbacks_(std::make_unique<detail::JobCallbacks>()) {
    mofb_job* job = nullptr;
    check(mofb_job_create(&job, agent.get(), env.get(), &options));
    handle_.reset(job);
  }

  mofb_job* get() const noexcept { return handle_.get(); }
  explicit operator bool() const noexcept { return handle_ != nullptr; }

  /* --- Preferences --- */
  void set_objectives(span<const std::uint32_t> indices) {
    check(mofb_job_set_objectives(get(), indices.data(), indices.size()));
  }
  /* num_weights rows of num_objectives values, row-major. */
  void set_weights(span<const double> weights, std::size_t num_weights) {
    check(mofb_job_set_weights(get(), weights.data(), weights.size(), num_weights));
  }
  void set_weights(const Points& weights) { set_weights(weights.values, weights.size()); }
  void generate_weights(mofb_weight_scheme scheme, std::uint32_t count, std::uint64_t seed = 0) {
    check(mofb_job_generate_weights(get(), scheme, count, seed));
  }
  /* A built-in utility; Chebyshev with an empty reference is normalised automatically. */
  void set_utility(mofb_utility_kind kind, span<const double> reference = {}) {
    check(mofb_job_set_utility(get(), kind, reference.data(), reference.size()));
  }
  /* The caller's utility; it runs on the thread that runs the job. */
  void set_utility(UtilityFn utility) {
    callbacks()->utility = std::move(utility);
    check(mofb_job_set_utility_fn(get(), &detail::JobCallbacks::call_utility, callbacks()));
  }
  void set_search_budget(std::uint64_t env_steps) {
    check(mofb_job_set_search_budget(get(), env_steps));
  }
  /* Empty restores the default reference point. */
  void set_hv_reference(span<const double> ref) {
    check(mofb_job_set_hv_reference(get(), ref.data(), ref.size()));
  }

  /* --- Running --- */
  /* Runs on this thread. A cancelled run throws Error(MOFB_ECANCELED); the job keeps what it
   * computed and can run again. */
  void run(JobProgressFn progress = {}) {
    callbacks()->progress = std::move(progress);
    callbacks()->finish(mofb_job_run(get(), callbacks()->progress_callback(), callbacks()));
  }
  /* Runs on a background thread (progress and utility callbacks run there); wait() returns
   * its outcome. */
  void start(JobProgressFn progress = {}) {
    callbacks()->progress = std::move(progress);
    check(mofb_job_start(get(), callbacks()->progress_callback(), callbacks()));
  }
  void wait() { callbacks()->finish(mofb_job_wait(get())); }
  void cancel() { check(mofb_job_cancel(get())); }

  /* --- Sharding (<mofb/extract.h>, "Sharding"; docs/scaling.md) --- */
  struct Plan {
    std::uint64_t candidates = 0;
    std::uint64_t chunk_size = 0;
    std::uint64_t values_per_candidate = 0;
  };
  struct Range {
    std::uint64_t first = 0;
    std::uint64_t count = 0;
  };
  Plan plan(JobProgressFn progress = {}) {
    Plan p;
    callbacks()->progress = std::move(progress);
    callbacks()->finish(mofb_job_plan(&p.candidates, &p.chunk_size, &p.values_per_candidate, get(),
                                      callbacks()->progress_callback(), callbacks()));
    return p;
  }
  Range shard_range(std::uint64_t shard, std::uint64_t num_shards) const {
    Range r;
    check(mofb_job_shard_range(&r.first, &r.count, get(), shard, num_shards));
    return r;
  }
  void evaluate_range(Range range, JobProgressFn progress = {}) {
    callbacks()->progress = std::move(progress);
    callbacks()->finish(mofb_job_evaluate_range(get(), range.first, range.count,
                                                callbacks()->progress_callback(), callbacks()));
  }
  /* range.count rows of values_per_candidate values, row-major. */
  std::vector<double> export_range(Range range) const {
    std::vector<double> values(static_cast<std::size_t>(range.count) *
                               (2 * std::size_t{info().reward_dim} + 1));
    check(mofb_job_export_range(values.data(), values.size(), get(), range.first, range.count));
    return values;
  }
  void import_range(Range range, span<const double> values) {
    check(mofb_job_import_range(get(), range.first, range.count, values.data(), values.size()));
  }
  Points plan_latents(Range range) const {
    const std::size_t d = info().z_dim;
    Points out{d, std::vector<double>(static_cast<std::size_t>(range.count) * d)};
    check(mofb_job_get_plan_latents(out.values.data(), out.values.size(), get(), range.first,
                                    range.count));
    return out;
  }

  mofb_job_progress progress() const {
    mofb_job_progress progress = detail::sized<mofb_job_progress>();
    check(mofb_job_get_progress(&progress, get()));
    return progress;
  }
  mofb_job_info info() const {
    mofb_job_info info = detail::sized<mofb_job_info>();
    check(mofb_job_get_info(&info, get()));
    return info;
  }

  /* --- Results of the last successful run --- */
  std::vector<std::uint32_t> objectives() const {
    std::vector<std::uint32_t> out(info().num_objectives);
    check(mofb_job_get_objectives(out.data(), out.size(), get()));
    return out;
  }
  Points weights() const {
    const mofb_job_info i = info();
    Points out{i.num_objectives, std::vector<double>(i.num_weights * i.num_objectives)};
    check(mofb_job_get_weights(out.values.data(), out.values.size(), get()));
    return out;
  }
  Selection selection() const {
    const mofb_job_info i = info();
    Selection s{{i.z_dim, std::vector<double>(i.num_weights * i.z_dim)},
                {i.reward_dim, std::vector<double>(i.num_weights * i.reward_dim)},
                {i.reward_dim, std::vector<double>(i.num_weights * i.reward_dim)}};
    check(mofb_job_get_selection(s.latents.values.data(), s.latents.values.size(),
                                 s.estimated.values.data(), s.estimated.values.size(),
                                 s.evaluated.values.data(), s.evaluated.values.size(), get()));
    return s;
  }
  /* Since 1.2: the route of weight w's selection (mofb_job_get_route). */
  Route route(std::uint64_t w) const {
    std::uint64_t hops = 0;
    check(mofb_job_get_route(&hops, nullptr, 0, nullptr, 0, nullptr, 0, get(), w));
    const mofb_job_info i = info();
    const std::size_t d = i.z_dim, obs_dim = i.obs_dim, n = static_cast<std::size_t>(hops);
    Route r{{d, std::vector<double>(n * d)},
            {obs_dim, std::vector<double>(n * obs_dim)},
            std::vector<std::uint64_t>(n)};
    check(mofb_job_get_route(&hops, r.latents.values.data(), r.latents.values.size(),
                             r.waypoints.values.data(), r.waypoints.values.size(), r.budgets.data(),
                             r.budgets.size(), get(), w));
    return r;
  }
  Points front(mofb_front_kind which = MOFB_FRONT_SELECTED) const {
    return detail::query_points(info().num_objectives,
                                [&](double* out, std::size_t len, std::size_t* count) {
                                  return mofb_job_get_front(out, len, count, get(), which);
                                });
  }
  mofb_front_metrics metrics(mofb_front_kind which = MOFB_FRONT_SELECTED) const {
    mofb_front_metrics metrics = detail::sized<mofb_front_metrics>();
    check(mofb_job_get_metrics(&metrics, get(), which));
    return metrics;
  }
  std::vector<double> hv_reference() const {
    std::vector<double> ref(info().num_objectives);
    check(mofb_job_get_hv_reference(ref.data(), ref.size(), get()));
    return ref;
  }
  /* Writes the last run's results atomically (MOFB_EXPORT_JSON, MOFB_EXPORT_CSV, or
   * MOFB_EXPORT_HTML: the front explorer page, docs/explorer.md). */
  void export_to(const std::string& path, mofb_export_format format) const {
    check(mofb_job_export(get(), path.c_str(), format));
  }

 private:
  detail::JobCallbacks* callbacks() const {
    if (!callbacks_)
      throw Error(MOFB_ESTATE, "mofb::Job: an empty job (default-constructed or moved from)");
    return callbacks_.get();
  }

  // Declared before the handle so that it outlives it: destroying the C job (which cancels
  // and joins a background run) happens first.
  std::unique_ptr<detail::JobCallbacks> callbacks_;
  std::unique_ptr<mofb_job, detail::JobDeleter> handle_;
};

/* --- The Pareto toolkit (<mofb/pareto.h>; every objective maximised) ----------------------- */
namespace pareto {

/* The non-dominated subset, duplicates removed, in input order. */
inline Points filter(const Points& points) {
  return detail::query_points(points.dim, [&](double* out, std::size_t len, std::size_t* count) {
    return mofb_pareto_filter(out, len, count, points.values.data(), points.size(), points.dim);
  });
}

inline double hypervolume(const Points& points, span<const double> ref) {
  double out = 0.0;
  check(mofb_pareto_hypervolume(&out, points.values.data(), points.size(), points.dim, ref.data(),
                                ref.size()));
  return out;
}

inline double igd(const Points& front, const Points& reference) {
  return detail::indicator("mofb::pareto::igd", mofb_pareto_igd, front, reference);
}

inline double igd_plus(const Points& front, const Points& reference) {
  return detail::indicator("mofb::pareto::igd_plus", mofb_pareto_igd_plus, front, reference);
}

inline double eum(const Points& front, const Points& weights) {
  return detail::indicator("mofb::pareto::eum", mofb_pareto_eum, front, weights);
}

inline double mul(const Points& front, const Points& reference, const Points& weights) {
  const std::size_t dim = detail::common_dim("mofb::pareto::mul", front, reference);
  detail::common_dim("mofb::pareto::mul", front, weights);
  double out = 0.0;
  check(mofb_pareto_mul(&out, front.values.data(), front.size(), reference.values.data(),
                        reference.size(), weights.values.data(), weights.size(), dim));
  return out;
}

inline double sparsity(const Points& points) {
  double out = 0.0;
  check(mofb_pareto_sparsity(&out, points.values.data(), points.size(), points.dim));
  return out;
}

inline std::size_t cardinality(const Points& points) {
  std::size_t out = 0;
  check(mofb_pareto_cardinality(&out, points.values.data(), points.size(), points.dim));
  return out;
}

/* Reference points matched by a front point within `tolerance` in every objective. */
inline std::size_t recovered(const Points& front, const Points& reference,
                             double tolerance = 1e-4) {
  const std::size_t dim = detail::common_dim("mofb::pareto::recovered", front, reference);
  std::size_t out = 0;
  check(mofb_pareto_recovered(&out, front.values.data(), front.size(), reference.values.data(),
                              reference.size(), dim, tolerance));
  return out;
}

}  // namespace pareto

/* --- Weight generators --------------------------------------------------------------------- */
namespace weights {

inline Points evenly_spaced(std::size_t num_weights) {
  Points out{2, std::vector<double>(2 * num_weights)};
  check(mofb_weights_evenly_spaced(out.values.data(), out.values.size(), num_weights));
  return out;
}

inline Points simplex_lattice(std::size_t dim, std::uint32_t divisions) {
  std::size_t count = 0;
  check(mofb_weights_simplex_lattice_count(&count, dim, divisions));
  Points out{dim, std::vector<double>(count * dim)};
  check(mofb_weights_simplex_lattice(out.values.data(), out.values.size(), dim, divisions));
  return out;
}

inline Points random(std::size_t num_weights, std::size_t dim, std::uint64_t seed) {
  Points out{dim, std::vector<double>(num_weights * dim)};
  check(mofb_weights_random(out.values.data(), out.values.size(), num_weights, dim, seed));
  return out;
}

}  // namespace weights

}  // namespace mofb

#endif /* MOFB_HPP */

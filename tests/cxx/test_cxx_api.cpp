// The C++ layer (include/mofb.hpp) as a C++ user sees it: it links only the shared library and
// includes only <mofb.hpp>. Each test checks what the layer adds to the C API: ownership,
// errors as exceptions with the library's status and message, spans and vectors, callbacks
// whose exceptions come back to the caller, and C++ classes as environments.
#include <mofb.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// A corridor of kLength cells: action 1 walks right (reward (0, -1)), action 0 stops and is
// paid the cell's index as treasure (reward (cell, 0)); the episode ends there or at the far
// end. Copyable, so mofb::Env::custom clones it for the job's threads.
struct Corridor {
  static constexpr int kLength = 6;
  int cell = 0;
  int resets = 0;

  void reset(std::uint64_t, mofb::span<double> obs) {
    cell = 0;
    ++resets;
    obs[0] = cell;
  }
  mofb::StepFlags step(std::int32_t action, mofb::span<double> obs, mofb::span<double> reward) {
    mofb::StepFlags flags;
    if (action == 1 && cell + 1 < kLength) {
      ++cell;
      reward[1] = -1.0;
    } else {
      reward[0] = cell;
      flags.terminated = true;
    }
    obs[0] = cell;
    return flags;
  }
};

// The same corridor, but not copyable: the library must use it in place.
struct CorridorInPlace : Corridor {
  CorridorInPlace() = default;
  CorridorInPlace(const CorridorInPlace&) = delete;
  CorridorInPlace(CorridorInPlace&&) = default;
};

// The corridor stepping all its copies in one call; counts the calls and their rows.
struct BatchedCorridor : Corridor {
  static inline std::atomic<int> step_calls{0}, reset_calls{0}, widest{0};
  static void step_batch(mofb::span<BatchedCorridor* const> copies,
                         mofb::span<const std::int32_t> actions, mofb::span<double> obs,
                         mofb::span<double> rewards, mofb::span<mofb::StepFlags> flags) {
    ++step_calls;
    if (static_cast<int>(copies.size()) > widest) widest = static_cast<int>(copies.size());
    for (std::size_t i = 0; i < copies.size(); ++i) {
      flags[i] = copies[i]->step(actions[i], mofb::span<double>(obs.data() + i, 1),
                                 mofb::span<double>(rewards.data() + 2 * i, 2));
    }
  }
  static void reset_batch(mofb::span<BatchedCorridor* const> copies,
                          mofb::span<const std::uint64_t> seeds, mofb::span<double> obs) {
    ++reset_calls;
    for (std::size_t i = 0; i < copies.size(); ++i) {
      copies[i]->reset(seeds[i], mofb::span<double>(obs.data() + i, 1));
    }
  }
};

// A corridor whose step throws.
struct BrokenSensor : Corridor {
  mofb::StepFlags step(std::int32_t, mofb::span<double>, mofb::span<double>) {
    throw std::runtime_error("sensor offline");
  }
};

mofb::EnvSpec corridor_spec() {
  mofb::EnvSpec spec;
  spec.obs_dim = 1;
  spec.num_actions = 2;
  spec.reward_dim = 2;
  spec.max_steps = 20;
  spec.name = "corridor";
  spec.objective_names = {"treasure", "time"};
  return spec;
}

mofb_agent_options small_agent(mofb_obs_encoding encoding) {
  mofb_agent_options options = MOFB_AGENT_OPTIONS_INIT;
  options.encoding = encoding;
  options.z_dim = 8;
  options.f_hidden = 32;
  options.b_hidden = 32;
  return options;
}

mofb_job_options small_job(std::uint32_t threads) {
  mofb_job_options options = MOFB_JOB_OPTIONS_INIT;
  options.flags |= MOFB_JOB_ALLOW_UNTRAINED;
  options.pool_episodes = 16;
  options.pool_size = 32;
  options.gaussian_count = 64;
  options.num_threads = threads;
  return options;
}

// A distinct exception type, to check that the caller gets back the very exception thrown.
struct StopRequested : std::exception {
  const char* what() const noexcept override { return "stop requested"; }
};

TEST(CxxErrors, AFailedCallThrowsTheStatusAndTheLibrarysMessage) {
  try {
    mofb::Env env("no-such-environment");
    FAIL() << "no exception";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_ENOTFOUND);
    EXPECT_NE(std::string(e.what()).find("no-such-environment"), std::string::npos) << e.what();
  }
}

TEST(CxxErrors, AnEmptyHandleIsRefusedByTheLibraryNotDereferenced) {
  mofb::Env empty;
  EXPECT_FALSE(empty);
  try {
    empty.spec();
    FAIL() << "no exception";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_EINVAL);
  }
  mofb::Job job;
  EXPECT_THROW(job.run(), mofb::Error);
}

TEST(CxxEnv, BuiltinStepsMatchTheCApi) {
  mofb::Env env("dst-convex");
  const mofb::EnvSpec spec = env.spec();
  EXPECT_EQ(spec.name, "dst-convex");
  ASSERT_EQ(spec.objective_names.size(), 2u);
  const std::vector<double> first = env.reset(0);
  ASSERT_EQ(first.size(), spec.obs_dim);

  mofb_env* c_env = nullptr;
  ASSERT_EQ(mofb_env_create(&c_env, "dst-convex", nullptr), MOFB_OK);
  std::vector<double> obs(spec.obs_dim), reward(spec.reward_dim);
  ASSERT_EQ(mofb_env_reset(obs.data(), obs.size(), c_env, 0), MOFB_OK);
  EXPECT_EQ(obs, first);
  for (const std::int32_t action : {3, 3, 1}) {  // right, right, down: no treasure yet
    const mofb::Step step = env.step(action);
    std::int32_t terminated = 0, truncated = 0;
    ASSERT_EQ(mofb_env_step(obs.data(), obs.size(), reward.data(), reward.size(), &terminated,
                            &truncated, c_env, action),
              MOFB_OK);
    EXPECT_EQ(step.obs, obs);
    EXPECT_EQ(step.reward, reward);
    EXPECT_EQ(step.terminated, terminated != 0);
  }
  EXPECT_EQ(env.episode_steps(), 3u);
  mofb_env_destroy(c_env);
}

TEST(CxxEnv, HandlesMoveAndReleaseLikeUniquePtr) {
  mofb::Env env("dst-convex");
  mofb_env* raw = env.get();
  mofb::Env moved = std::move(env);
  EXPECT_FALSE(env);  // NOLINT(bugprone-use-after-move): the moved-from state is the test
  EXPECT_EQ(moved.get(), raw);
  mofb_env* released = moved.release();
  EXPECT_FALSE(moved);
  EXPECT_EQ(released, raw);
  mofb::Env adopted(released);
  EXPECT_EQ(adopted.spec().reward_dim, 2u);
  EXPECT_NE(adopted.clone().get(), adopted.get());
}

TEST(CxxEnv, ReferenceFrontOfASubsetAndTheParetoToolkitAgree) {
  const mofb::Env env("ftn-5");
  const mofb::Points all = env.reference_front();
  EXPECT_EQ(all.dim, 6u);
  EXPECT_FALSE(all.empty());
  const mofb::Points pair = env.reference_front(1.0, {0, 1});
  EXPECT_EQ(pair.dim, 2u);
  EXPECT_EQ(mofb::pareto::filter(pair).size(), pair.size());
  EXPECT_EQ(mofb::pareto::recovered(pair, pair), pair.size());
  EXPECT_EQ(mofb::pareto::cardinality(pair), pair.size());
  EXPECT_GT(mofb::pareto::hypervolume(pair, {0.0, 0.0}), 0.0);
  EXPECT_DOUBLE_EQ(mofb::pareto::igd(pair, pair), 0.0);
  try {
    mofb::pareto::igd(all, pair);
    FAIL() << "no exception";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_ERANGE);
  }
}

TEST(CxxWeights, GeneratorsReturnRowsOfTheirDimension) {
  const mofb::Points even = mofb::weights::evenly_spaced(5);
  EXPECT_EQ(even.size(), 5u);
  EXPECT_DOUBLE_EQ(even[4][0], 1.0);
  const mofb::Points lattice = mofb::weights::simplex_lattice(3, 4);
  EXPECT_EQ(lattice.size(), 15u);
  EXPECT_EQ(mofb::weights::random(7, 4, 1).values.size(), 28u);
  EXPECT_THROW(mofb::weights::evenly_spaced(1), mofb::Error);
}

TEST(CxxAgent, TrainingReportsProgressAndAProgressExceptionComesBackToTheCaller) {
  mofb::Env env("dst-convex");
  mofb::Agent agent(env, small_agent(MOFB_ENCODING_ONE_HOT));
  agent.set_param("random_steps", 100);
  EXPECT_EQ(agent.param("random_steps"), 100.0);
  int reports = 0;
  agent.train(env, 400, 100, [&](const mofb_train_progress& p) {
    ++reports;
    EXPECT_LE(p.done, p.total);
    return true;
  });
  EXPECT_GE(reports, 4);
  EXPECT_EQ(agent.info().env_steps, 400u);

  try {
    agent.train(env, 400, 100, [](const mofb_train_progress&) { return false; });
    FAIL() << "no exception";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_ECANCELED);
  }
  EXPECT_THROW(
      agent.train(env, 400, 100, [](const mofb_train_progress&) -> bool { throw StopRequested(); }),
      StopRequested);
  // The agent stays usable after both.
  const std::vector<double> obs = env.reset(0);
  const std::vector<double> z = agent.embed(obs);
  EXPECT_EQ(z.size(), 8u);
  EXPECT_EQ(agent.act(obs, z).size(), 1u);
  EXPECT_EQ(agent.q_values(obs, z).size(), 4u);
  EXPECT_EQ(agent.reward_latent({1.0, 0.0}).size(), 8u);
  EXPECT_EQ(
      agent.reward_latent([](mofb::span<const double> next_obs) { return next_obs[0]; }).size(),
      8u);
  EXPECT_THROW(
      agent.reward_latent([](mofb::span<const double>) -> double { throw StopRequested(); }),
      StopRequested);
}

TEST(CxxAgent, SaveAndLoadRoundTrip) {
  mofb::Env env("dst-convex");
  const mofb::Agent agent(env, small_agent(MOFB_ENCODING_ONE_HOT));
  const std::string path = ::testing::TempDir() + "cxx_roundtrip.mofb";
  agent.save(path);
  const mofb::Agent loaded = mofb::Agent::load(path);
  const std::vector<double> obs = env.reset(0);
  EXPECT_EQ(loaded.embed(obs), agent.embed(obs));
  EXPECT_EQ(mofb::Agent::params().size(), mofb_agent_param_count());
  try {
    mofb::Agent::load(path + ".missing");
    FAIL() << "no exception";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_EIO);
  }
}

TEST(CxxAgent, OfflineTrainingOnTransitionsOfTheCallers) {
  EXPECT_THROW(mofb::Agent::for_spaces(1, 2, {0.0}, {}), mofb::Error);
  mofb::Agent agent = mofb::Agent::for_spaces(1, 2, {}, {}, small_agent(MOFB_ENCODING_RAW));
  const std::vector<double> obs = {0, 1, 2, 3}, next = {1, 2, 3, 3};
  const std::vector<std::int32_t> actions = {1, 1, 1, 0}, terminals = {0, 0, 0, 1};
  try {
    agent.train_offline(1);
    FAIL() << "no exception";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_ESTATE);  // no transitions yet
  }
  agent.add_transitions(obs, actions, next, terminals);
  EXPECT_EQ(agent.info().transitions, 4u);
  EXPECT_THROW(agent.add_transitions(obs, actions, next, {0, 0}), mofb::Error);
  agent.train_offline(20);
  EXPECT_EQ(agent.info().updates, 20u);
}

TEST(CxxCustomEnv, ACopyableClassIsClonedAndMatchesTheSameClassInPlace) {
  mofb::Env cloned = mofb::Env::custom(corridor_spec(), Corridor{});
  mofb::Env in_place = mofb::Env::custom(corridor_spec(), CorridorInPlace{});
  EXPECT_NO_THROW(cloned.clone());
  try {
    in_place.clone();
    FAIL() << "no exception";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_ENOTSUP);
  }
  EXPECT_EQ(cloned.spec().objective_names, corridor_spec().objective_names);

  const mofb::Agent agent(cloned, small_agent(MOFB_ENCODING_RAW));
  mofb::Job threaded(agent, cloned, small_job(2));
  mofb::Job single(agent, in_place, small_job(1));
  threaded.run();
  single.run();
  const mofb::Points a = threaded.front(MOFB_FRONT_ARCHIVE);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a.values, single.front(MOFB_FRONT_ARCHIVE).values);
  EXPECT_EQ(threaded.selection().evaluated.values, single.selection().evaluated.values);
}

TEST(CxxCustomEnv, BatchedMembersStepAChunkInOneCallWithTheSameResults) {
  mofb::Env batched = mofb::Env::custom(corridor_spec(), BatchedCorridor{});
  mofb::Env plain = mofb::Env::custom(corridor_spec(), Corridor{});
  const mofb::Agent agent(plain, small_agent(MOFB_ENCODING_RAW));
  mofb_job_options options = small_job(2);
  options.gaussian_count = 256;
  mofb::Job a(agent, batched, options), b(agent, plain, options);
  a.run();
  b.run();
  EXPECT_EQ(a.front(MOFB_FRONT_ARCHIVE).values, b.front(MOFB_FRONT_ARCHIVE).values);
  EXPECT_EQ(a.selection().estimated.values, b.selection().estimated.values);
  EXPECT_GT(BatchedCorridor::step_calls.load(), 0);
  EXPECT_GT(BatchedCorridor::reset_calls.load(), 0);
  EXPECT_GE(BatchedCorridor::widest.load(), 32);  // a whole chunk per call
}

TEST(CxxCustomEnv, AnExceptionInStepBecomesTheCallbackErrorsMessage) {
  mofb::Env env = mofb::Env::custom(corridor_spec(), BrokenSensor{});
  env.reset(0);
  try {
    env.step(1);
    FAIL() << "no exception";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_ECALLBACK);
    EXPECT_NE(std::string(e.what()).find("sensor offline"), std::string::npos) << e.what();
  }
  mofb::EnvSpec bad = corridor_spec();
  bad.objective_names.pop_back();
  EXPECT_THROW(mofb::Env::custom(bad, Corridor{}), mofb::Error);
}

TEST(CxxCustomEnv, DeclaredBoundsGiveAOneHotAgentAndAreEnforced) {
  mofb::EnvSpec spec = corridor_spec();
  spec.obs_low = {0.0};
  spec.obs_high = {Corridor::kLength - 1.0};
  mofb::Env env = mofb::Env::custom(spec, Corridor{});
  EXPECT_EQ(env.spec().obs_high, spec.obs_high);
  EXPECT_TRUE(std::isinf(env.spec().reward_low[0]));  // undeclared: unbounded
  mofb::Agent agent(env, small_agent(MOFB_ENCODING_ONE_HOT));
  agent.set_param("random_steps", 100);
  agent.train(env, 300);
  EXPECT_GT(agent.info().updates, 0u);

  spec.obs_high = {2.0};  // the corridor walks past it
  mofb::Env narrow = mofb::Env::custom(spec, Corridor{});
  narrow.reset(0);
  narrow.step(1);
  narrow.step(1);
  try {
    narrow.step(1);
    FAIL() << "no exception";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_ECALLBACK);
    EXPECT_NE(std::string(e.what()).find("outside its declared bounds"), std::string::npos);
  }
  spec.obs_high = {};
  EXPECT_THROW(mofb::Env::custom(spec, Corridor{}), mofb::Error);  // half a pair
}

// A slider on [0, 10] pushed by a force in [-1, 1]: continuous actions (since 1.2), reward
// (position, -force^2); batched, counting its calls.
struct Slider {
  static inline std::atomic<int> batch_calls{0};
  double x = 0.0;
  void reset(std::uint64_t, mofb::span<double> obs) { obs[0] = x = 0.0; }
  mofb::StepFlags step(mofb::span<const double> action, mofb::span<double> obs,
                       mofb::span<double> reward) {
    x = std::min(10.0, std::max(0.0, x + action[0]));
    obs[0] = x;
    reward[0] = x;
    reward[1] = -action[0] * action[0];
    mofb::StepFlags flags;
    flags.terminated = x >= 10.0;
    return flags;
  }
  static void step_batch(mofb::span<Slider* const> copies, mofb::span<const double> actions,
                         mofb::span<double> obs, mofb::span<double> rewards,
                         mofb::span<mofb::StepFlags> flags) {
    ++batch_calls;
    for (std::size_t i = 0; i < copies.size(); ++i) {
      flags[i] = copies[i]->step(mofb::span<const double>(actions.data() + i, 1),
                                 mofb::span<double>(obs.data() + i, 1),
                                 mofb::span<double>(rewards.data() + 2 * i, 2));
    }
  }
};

TEST(CxxContinuousEnv, ABuiltinAndAClassStepWithActionVectors) {
  mofb::Env car("mo-mountaincarcontinuous");
  const mofb::EnvSpec spec = car.spec();
  EXPECT_EQ(spec.action_dim, 1u);
  EXPECT_EQ(spec.num_actions, 0u);
  EXPECT_EQ(car.action_bounds().high, std::vector<double>{1.0});
  car.reset(0);
  const mofb::Step step = car.step_continuous({0.5});
  EXPECT_EQ(step.reward, (std::vector<double>{-1.0, -0.25}));
  try {
    car.step(0);
    FAIL() << "a discrete step of a continuous environment was accepted";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_EINVAL);
    EXPECT_NE(std::string(e.what()).find("continuous actions"), std::string::npos);
  }
  EXPECT_THROW(mofb::Env("dst-convex").action_bounds(), mofb::Error);

  mofb::EnvSpec slider_spec;
  slider_spec.obs_dim = 1;
  slider_spec.reward_dim = 2;
  slider_spec.action_dim = 1;
  slider_spec.action_low = {-1.0};
  slider_spec.action_high = {1.0};
  mofb::Env slider = mofb::Env::custom(slider_spec, Slider{});
  EXPECT_EQ(slider.spec().action_dim, 1u);
  slider.reset(0);
  EXPECT_EQ(slider.step_continuous({0.75}).obs, std::vector<double>{0.75});
  try {
    slider.step_continuous({1.5});
    FAIL() << "an action outside the box was accepted";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_ERANGE);
  }
  // The batched member steps clones together through the C batch call.
  mofb::Env copy = slider.clone();
  mofb_env* envs[2] = {slider.get(), copy.get()};
  double obs[2], rewards[4];
  const double actions[2] = {0.5, 1.0};
  ASSERT_EQ(mofb_env_reset_batch(obs, 2, envs, 2, 0), MOFB_OK);
  ASSERT_EQ(
      mofb_env_step_batch_continuous(obs, 2, rewards, 4, nullptr, nullptr, 0, envs, 2, actions, 2),
      MOFB_OK);
  EXPECT_EQ(Slider::batch_calls.load(), 1);
  EXPECT_EQ(obs[1], 1.0);
  EXPECT_EQ(rewards[3], -1.0);
}

// The slider reporting its last push as an outcome feature (since 1.2).
struct FeatureSlider : Slider {
  double push = 0.0;
  mofb::StepFlags step(mofb::span<const double> action, mofb::span<double> obs,
                       mofb::span<double> reward) {
    push = action[0];
    return Slider::step(action, obs, reward);
  }
  void outcome_features(mofb::span<double> features) const { features[0] = push; }
};

TEST(CxxContinuousAgent, TrainsActsEmbedsOutcomesAndExtracts) {
  mofb::EnvSpec spec;
  spec.obs_dim = 1;
  spec.reward_dim = 2;
  spec.max_steps = 40;
  spec.action_dim = 1;
  spec.action_low = {-1.0};
  spec.action_high = {1.0};
  spec.feature_dim = 1;
  spec.feature_names = {"push"};
  mofb::Env env = mofb::Env::custom(spec, FeatureSlider{});
  EXPECT_EQ(env.spec().feature_names, std::vector<std::string>{"push"});
  env.reset(0);
  env.step_continuous({0.25});
  EXPECT_EQ(env.outcome_features(), std::vector<double>{0.25});

  mofb_agent_options options = mofb::agent_options();
  options.z_dim = 4;
  options.f_hidden = options.b_hidden = 16;
  options.actor_hidden = 16;
  mofb::Agent agent(env, options);
  EXPECT_TRUE(agent.continuous());
  EXPECT_EQ(mofb::Agent::params(MOFB_AGENT_CONTINUOUS).size(), 18u);  // the actor's table
  agent.set_param("batch_size", 16);
  agent.set_param("random_steps", 40);
  agent.train(env, 160);
  const std::vector<double> z = {2.0, 0.0, 0.0, 0.0};
  const std::vector<double> action = agent.act_continuous({3.0}, z);
  ASSERT_EQ(action.size(), 1u);
  EXPECT_LE(std::abs(action[0]), 1.0);
  EXPECT_EQ(agent.q_values_continuous({3.0}, action, z).size(), 1u);
  EXPECT_NE(agent.embed_outcomes({3.0}, {0.5}, {0.5}), agent.embed_outcomes({3.0}, {0.5}, {-0.5}));
  try {
    agent.act({3.0}, z);
    FAIL() << "a discrete query of a continuous agent was accepted";
  } catch (const mofb::Error& e) {
    EXPECT_NE(std::string(e.what()).find("mofb_agent_act_continuous"), std::string::npos);
  }
  mofb::Job job(agent, env, small_job(2));
  job.set_weights({1.0, 0.0, 0.0, 1.0}, 2);
  job.run();
  EXPECT_EQ(job.selection().evaluated.size(), 2u);
}

TEST(CxxJob, PreferencesResultsAndCallbacks) {
  mofb::Env env = mofb::Env::custom(corridor_spec(), Corridor{});
  const mofb::Agent agent(env, small_agent(MOFB_ENCODING_RAW));
  mofb::Job job(agent, env, small_job(2));
  job.set_weights({1.0, 0.0, 0.5, 0.5, 0.0, 1.0}, 3);
  int progress_calls = 0;
  job.run([&](const mofb_job_progress&) {
    ++progress_calls;
    return true;
  });
  EXPECT_GT(progress_calls, 0);
  EXPECT_EQ(job.weights().size(), 3u);
  EXPECT_EQ(job.objectives(), (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(job.selection().latents.dim, 8u);
  EXPECT_EQ(job.hv_reference().size(), 2u);
  const mofb_front_metrics m = job.metrics(MOFB_FRONT_ARCHIVE);
  EXPECT_EQ(m.points, job.front(MOFB_FRONT_ARCHIVE).size());

  // A utility of the caller's, and the exception it throws coming back from run().
  int utility_calls = 0;
  job.set_utility([&](mofb::span<const double> returns, mofb::span<const double> weight) {
    ++utility_calls;
    return returns[0] * weight[0] + returns[1] * weight[1];
  });
  job.run();
  EXPECT_GT(utility_calls, 0);
  job.set_utility(
      [](mofb::span<const double>, mofb::span<const double>) -> double { throw StopRequested(); });
  EXPECT_THROW(job.run(), StopRequested);
  job.set_utility(MOFB_UTILITY_LINEAR);
  job.run();

  // In the background: a progress callback that cancels, then one that throws.
  job.set_objectives({1, 0});
  EXPECT_THROW(job.set_search_budget(0), mofb::Error);  // only the adaptive strategy has one
  mofb::Job fresh(agent, env, small_job(1));
  fresh.start([](const mofb_job_progress&) { return false; });
  try {
    fresh.wait();
    FAIL() << "no exception";
  } catch (const mofb::Error& e) {
    EXPECT_EQ(e.status(), MOFB_ECANCELED);
  }
  fresh.start([](const mofb_job_progress&) -> bool { throw StopRequested(); });
  EXPECT_THROW(fresh.wait(), StopRequested);
  fresh.start();
  fresh.wait();
  EXPECT_EQ(fresh.info().state, MOFB_JOB_SUCCEEDED);

  const std::string path = ::testing::TempDir() + "cxx_job.json";
  fresh.export_to(path, MOFB_EXPORT_JSON);
  // The front explorer page, through the same call.
  const std::string page = ::testing::TempDir() + "cxx_job.html";
  fresh.export_to(page, MOFB_EXPORT_HTML);
  std::ifstream in(page);
  std::string first_line;
  std::getline(in, first_line);
  EXPECT_EQ(first_line, "<!DOCTYPE html>");
  mofb::Job moved = std::move(fresh);
  EXPECT_FALSE(fresh);  // NOLINT(bugprone-use-after-move)
  EXPECT_EQ(moved.front().dim, 2u);
}

TEST(CxxJob, RoutesOfWaypointSelections) {
  mofb::Env env("maze-8x8-k2-s1");
  mofb::Agent agent(env, small_agent(MOFB_ENCODING_ONE_HOT));
  agent.set_param("random_steps", 500);
  agent.train(env, 3000);
  mofb_job_options options = small_job(1);
  options.strategy = MOFB_CANDIDATES_POOL_ONLY;
  options.pool_restart_ratio = 0.5;
  options.waypoint_max_hop = 2.0;
  mofb::Job job(agent, env, options);
  job.generate_weights(MOFB_WEIGHTS_EVENLY_SPACED, 11);
  job.run();
  const mofb_job_info info = job.info();
  EXPECT_GT(info.route_candidates, 0u);
  EXPECT_EQ(info.obs_dim, env.spec().obs_dim);
  for (std::uint64_t w = 0; w < info.num_weights; ++w) {
    const mofb::Route route = job.route(w);
    EXPECT_EQ(route.latents.values.size(), route.hops() * info.z_dim);
    EXPECT_EQ(route.waypoints.values.size(), route.hops() * info.obs_dim);
  }
  EXPECT_THROW(job.route(info.num_weights), mofb::Error);
}

TEST(CxxJob, ShardsMergeIntoTheResultsOfOneJob) {
  mofb::Env env("dst-convex");
  const mofb::Agent agent(env, small_agent(MOFB_ENCODING_RAW));
  mofb_job_options options = small_job(1);
  options.gaussian_count = 300;
  mofb::Job alone(agent, env, options), first(agent, env, options), second(agent, env, options);
  alone.run();
  const mofb::Job::Plan plan = first.plan();
  EXPECT_EQ(second.plan().candidates, plan.candidates);
  EXPECT_EQ(plan.values_per_candidate, 5u);
  EXPECT_EQ(first.plan_latents({0, 3}).values, second.plan_latents({0, 3}).values);
  const mofb::Job::Range a = first.shard_range(0, 2), b = second.shard_range(1, 2);
  EXPECT_EQ(a.first + a.count, b.first);
  first.evaluate_range(a);
  second.evaluate_range(b);
  first.import_range(b, second.export_range(b));
  EXPECT_THROW(first.evaluate_range({1, plan.chunk_size}), mofb::Error);  // not whole chunks
  first.run();
  EXPECT_EQ(first.front(MOFB_FRONT_ARCHIVE).values, alone.front(MOFB_FRONT_ARCHIVE).values);
  EXPECT_EQ(first.selection().estimated.values, alone.selection().estimated.values);
  EXPECT_EQ(first.info().last_run_env_steps, alone.info().last_run_env_steps);
}

}  // namespace

// FB agent checkpoints (a loaded agent acts bit-identically; bad files give clear errors) and
// determinism (the same seed gives bit-identical checkpoints with 1 and with 2 threads).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "checkpoint_bytes.h"
#include "core/env/registry.h"
#include "core/fb/checkpoint.h"
#include "core/io/atomic_file.h"
#include "core/nn/gemm.h"
#include "core/util/blas_threads.h"
#include "core/util/error.h"
#include "core_errors.h"
#include "env_architecture.h"

namespace mofb::core {
namespace {

// `threads` is the host's BLAS thread setting, `agent_threads` the agent's own thread count.
std::unique_ptr<FbAgent> train_small_agent(std::uint64_t seed, int threads,
                                           std::uint64_t steps = 600, std::size_t width = 32,
                                           int agent_threads = 1) {
  auto env = make_builtin("dst-convex", {});
  const FbArchitecture arch = architecture_for(*env, 16, width, seed);
  FbHyperparameters hp;
  hp.batch_size = width;
  hp.random_steps = 100;
  auto agent = std::make_unique<FbAgent>(arch, hp, 2);
  agent->set_threads(agent_threads);
  // The process-wide BLAS thread count a host application might have set.
  const int before = host_blas_threads();
  set_host_blas_threads(threads);
  agent->train_online(*env, steps, nullptr, 0);
  EXPECT_EQ(host_blas_threads(), threads) << "training must restore the host's BLAS setting";
  set_host_blas_threads(before);
  return agent;
}

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "mofb_" + std::to_string(::getpid()) + "_" + name;
}

ErrorKind load_error(const std::string& path) {
  try {
    load_agent(path);
  } catch (const Error& e) {
    return e.kind();
  }
  ADD_FAILURE() << "loading " << path << " succeeded";
  return ErrorKind::internal;
}

TEST(FbCheckpoint, LoadedAgentActsBitIdentically) {
  const auto agent = train_small_agent(5, 1);
  ASSERT_GT(agent->updates(), 0u);
  const std::string path = temp_path("roundtrip.mofb");
  save_agent(path, *agent, "test");
  const auto loaded = load_agent(path);
  EXPECT_EQ(loaded->env_steps(), agent->env_steps());
  EXPECT_EQ(loaded->updates(), agent->updates());
  EXPECT_EQ(loaded->environment_name(), "dst-convex");
  EXPECT_EQ(checkpoint_bytes(*loaded), checkpoint_bytes(*agent));
  // Every sea cell, with several latents: the same actions, Q-values and embeddings.
  std::vector<double> obs;
  for (int r = 0; r <= 10; ++r) {
    for (int c = 0; c <= 10; ++c) {
      obs.push_back(r);
      obs.push_back(c);
    }
  }
  const std::size_t n = obs.size() / 2;
  std::vector<double> z_a(n * 16), z_b(n * 16);
  agent->embed(obs.data(), n, z_a.data());
  loaded->embed(obs.data(), n, z_b.data());
  EXPECT_EQ(z_a, z_b);
  for (std::size_t goal = 0; goal < n; goal += 17) {
    std::vector<double> z;
    for (std::size_t i = 0; i < n; ++i)
      z.insert(z.end(), z_a.begin() + goal * 16, z_a.begin() + goal * 16 + 16);
    std::vector<int> actions_a(n), actions_b(n);
    std::vector<double> q_a(n * 4), q_b(n * 4);
    agent->greedy_actions(obs.data(), z.data(), n, actions_a.data());
    loaded->greedy_actions(obs.data(), z.data(), n, actions_b.data());
    agent->q_values(obs.data(), z.data(), n, q_a.data());
    loaded->q_values(obs.data(), z.data(), n, q_b.data());
    EXPECT_EQ(actions_a, actions_b);
    EXPECT_EQ(q_a, q_b);
  }
  std::remove(path.c_str());
}

TEST(FbCheckpoint, TruncatedAndCorruptedFilesAreRefused) {
  const auto agent = train_small_agent(6, 1, 300);
  const std::string bytes = checkpoint_bytes(*agent);
  const std::string path = temp_path("bad.mofb");
  for (std::size_t length :
       {std::size_t{0}, std::size_t{7}, std::size_t{64}, bytes.size() / 2, bytes.size() - 1}) {
    io::write_file_atomically(path, bytes.substr(0, length));
    EXPECT_EQ(load_error(path), ErrorKind::io) << "truncated to " << length;
  }
  for (std::size_t offset : {std::size_t{3}, std::size_t{40}, bytes.size() / 3, bytes.size() - 5}) {
    std::string corrupted = bytes;
    corrupted[offset] = static_cast<char>(corrupted[offset] ^ 0x5a);
    io::write_file_atomically(path, corrupted);
    EXPECT_EQ(load_error(path), ErrorKind::io) << "byte " << offset << " flipped";
  }
  EXPECT_EQ(load_error(temp_path("missing.mofb")), ErrorKind::io);
  std::remove(path.c_str());
}

// A checkpoint written before a hyperparameter existed keeps the behaviour of the library that
// wrote it: the 1.1 additions load as "off", not as today's defaults (absorbing terminals on).
TEST(FbCheckpoint, HyperparametersAddedAfter10LoadAsOffFromOlderCheckpoints) {
  const auto agent = train_small_agent(8, 1, 300);
  ASSERT_TRUE(agent->hyperparameters().absorbing_terminals);  // today's default
  io::TensorFile file = agent_to_tensors(*agent, "1.0.0");
  std::string& config_text = file.metadata.at("mofb.agent");
  nlohmann::json config = nlohmann::json::parse(config_text);
  for (const char* name : {"q_loss_coef", "absorbing_terminals", "learning_rate_half_life",
                           "double_target", "collection_goal_rarity"}) {
    ASSERT_EQ(config.at("hyperparameters").erase(name), 1u) << name;
  }
  config_text = config.dump();
  const auto old = agent_from_tensors(file, "a 1.0 checkpoint");
  EXPECT_FALSE(old->hyperparameters().absorbing_terminals);
  EXPECT_EQ(old->hyperparameters().learning_rate_half_life, 0u);
  EXPECT_EQ(old->hyperparameters().q_loss_coef, 0.0);
  EXPECT_FALSE(old->hyperparameters().double_target);
  // Names the file has keep their stored values.
  EXPECT_EQ(old->hyperparameters().mix_ratio, agent->hyperparameters().mix_ratio);
  // And a current checkpoint round-trips every one of them.
  const auto same = agent_from_tensors(agent_to_tensors(*agent, "1.1.0"), "a 1.1 checkpoint");
  EXPECT_TRUE(same->hyperparameters().absorbing_terminals);
  EXPECT_EQ(same->hyperparameters().learning_rate_half_life,
            agent->hyperparameters().learning_rate_half_life);
}

TEST(FbCheckpoint, NewerFormatVersionIsAVersionError) {
  const auto agent = train_small_agent(6, 1, 300);
  std::string bytes = checkpoint_bytes(*agent);
  const std::string marker = "\"mofb.format_version\":\"1\"";
  const auto at = bytes.find(marker);
  ASSERT_NE(at, std::string::npos);
  bytes[at + marker.size() - 2] = '7';
  const std::string path = temp_path("v7.mofb");
  io::write_file_atomically(path, bytes);
  EXPECT_EQ(load_error(path), ErrorKind::version);
  std::remove(path.c_str());
}

TEST(FbDeterminism, SameSeedGivesBitIdenticalCheckpointsWithOneAndTwoThreads) {
  const auto one = train_small_agent(9, 1);
  const auto two = train_small_agent(9, 2);
  const auto again = train_small_agent(9, 1);
  EXPECT_EQ(checkpoint_bytes(*one), checkpoint_bytes(*two));
  EXPECT_EQ(checkpoint_bytes(*one), checkpoint_bytes(*again));
  const auto other = train_small_agent(10, 1);
  EXPECT_NE(checkpoint_bytes(*one), checkpoint_bytes(*other));
}

// Large enough that a two-threaded OpenBLAS really splits its products (and, measured, rounds
// differently): the agent must shield training from the host's BLAS thread setting.
TEST(FbDeterminism, SameSeedGivesBitIdenticalCheckpointsWithOneAndTwoThreadsAtWidth256) {
  const auto one = train_small_agent(4, 1, 400, 256);
  const auto two = train_small_agent(4, 2, 400, 256);
  ASSERT_GT(one->updates(), 50u);
  EXPECT_EQ(checkpoint_bytes(*one), checkpoint_bytes(*two));
}

// The agent's own threads run fixed chunks of every large product: 1, 2 and 3 threads (more
// than this machine's cores) must give the same bits, at a width where the chunks are used.
TEST(FbDeterminism, SameSeedGivesBitIdenticalCheckpointsWithOneTwoAndThreeAgentThreads) {
  const auto one = train_small_agent(7, 1, 400, 256, 1);
  const auto two = train_small_agent(7, 1, 400, 256, 2);
  const auto three = train_small_agent(7, 2, 400, 256, 3);
  ASSERT_GT(one->updates(), 50u);
  EXPECT_EQ(checkpoint_bytes(*one), checkpoint_bytes(*two));
  EXPECT_EQ(checkpoint_bytes(*one), checkpoint_bytes(*three));
  // Queries too: Q-values of a batch large enough to be chunked.
  const std::size_t n = 512;
  std::vector<double> obs(2 * n), z(16 * n), q1(4 * n), q2(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    obs[2 * i] = static_cast<double>(i % 11);
    obs[2 * i + 1] = static_cast<double>((i / 11) % 11);
  }
  one->embed(obs.data(), n, z.data());
  one->q_values(obs.data(), z.data(), n, q1.data());
  one->set_threads(2);
  one->q_values(obs.data(), z.data(), n, q2.data());
  EXPECT_EQ(q1, q2);
}

// The same with each GEMM backend the build contains (core/nn/gemm.h); different backends
// round differently, so their checkpoints differ from each other.
TEST(FbDeterminism, EveryGemmBackendTrainsBitIdenticallyOnOneAndTwoThreads) {
  std::vector<std::string> per_backend;
  for (const nn::GemmBackend backend : nn::gemm_backends_compiled()) {
    const nn::GemmBackend previous = nn::set_gemm_backend(backend);
    const auto one = train_small_agent(5, 1, 300, 256, 1);
    const auto two = train_small_agent(5, 1, 300, 256, 2);
    nn::set_gemm_backend(previous);
    ASSERT_GT(one->updates(), 20u);
    EXPECT_EQ(checkpoint_bytes(*one), checkpoint_bytes(*two)) << nn::gemm_backend_name(backend);
    per_backend.push_back(checkpoint_bytes(*one));
  }
  if (per_backend.size() == 2) {
    EXPECT_NE(per_backend[0], per_backend[1]);
  }
}

// BF16 products (FbHyperparameters::bf16_products) are deterministic too, on every backend,
// and train a different agent from FP32's.
TEST(FbDeterminism, Bf16ProductsTrainBitIdenticallyOnOneAndTwoThreads) {
  for (const nn::GemmBackend backend : nn::gemm_backends_compiled()) {
    const nn::GemmBackend previous = nn::set_gemm_backend(backend);
    std::string bytes[3];
    for (int run = 0; run < 3; ++run) {
      auto env = make_builtin("dst-convex", {});
      FbHyperparameters hp;
      hp.batch_size = 256;
      hp.random_steps = 100;
      hp.bf16_products = run < 2;
      FbAgent agent(architecture_for(*env, 16, 256, 5), hp, 2);
      agent.set_threads(run == 1 ? 2 : 1);
      agent.train_online(*env, 300, nullptr, 0);
      bytes[run] = checkpoint_bytes(agent);
    }
    nn::set_gemm_backend(previous);
    EXPECT_EQ(bytes[0], bytes[1]) << nn::gemm_backend_name(backend);
    EXPECT_NE(bytes[0], bytes[2]) << nn::gemm_backend_name(backend);
  }
}

TEST(FbDeterminism, ChunkedTrainingEqualsOneCall) {
  auto env_a = make_builtin("dst-convex", {});
  auto env_b = make_builtin("dst-convex", {});
  auto a = train_small_agent(12, 1, 0);
  auto b = train_small_agent(12, 1, 0);
  a->train_online(*env_a, 700, nullptr, 0);
  for (int chunk = 0; chunk < 7; ++chunk) b->train_online(*env_b, 100, nullptr, 0);
  EXPECT_EQ(checkpoint_bytes(*a), checkpoint_bytes(*b));
}

}  // namespace
// set_param validates before it changes anything, and refuses a new replay capacity once the
// buffer holds transitions (the rules the C API's mofb_agent_set_param relies on).
TEST(FbAgentParams, SetParamValidatesAndGuardsTheReplayCapacity) {
  auto env = make_builtin("dst-convex", {});
  FbAgent agent(architecture_for(*env, 16, 32, 1), FbHyperparameters{}, 2);
  const double gamma = agent.hyperparameters().gamma;
  EXPECT_NE(
      error_message(ErrorKind::out_of_range, [&] { agent.set_param("gamma", 1.5); }).find("gamma"),
      std::string::npos);
  EXPECT_EQ(agent.hyperparameters().gamma, gamma);
  expect_error(ErrorKind::not_found, [&] { agent.set_param("no_such_param", 1.0); });
  agent.set_param("replay_capacity", 5000);
  EXPECT_EQ(agent.buffer().capacity(), 5000u);
  agent.set_param("random_steps", 50);
  agent.train_online(*env, 60, nullptr, 0);
  EXPECT_NE(error_message(ErrorKind::bad_state, [&] { agent.set_param("replay_capacity", 6000); })
                .find("replay_capacity"),
            std::string::npos);
  EXPECT_EQ(agent.buffer().capacity(), 5000u);
}

}  // namespace mofb::core

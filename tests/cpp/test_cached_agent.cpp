// The agents that tests share through cached_agent.h are loaded from checkpoints: a loaded agent
// must extract exactly as the agent it was saved from (the pool's rollouts follow its policies,
// the embedding's z_r come from its transitions), or those tests would check another agent.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core/fb/checkpoint.h"
#include "core/pareto/weights.h"
#include "extract_fixture.h"

namespace mofb::core {
namespace {

TEST(CachedAgent, ExtractsAsTheAgentItWasSavedFrom) {
  const auto trained = train_dst_agent();
  const std::string path = ::testing::TempDir() + "cached_agent_test.mofb";
  save_agent(path, *trained, "tests");
  const auto loaded = load_agent(path);
  std::remove(path.c_str());
  auto env = make_builtin("dst-convex", {});
  ExtractionConfig c = small_config(2);
  c.strategy = CandidateStrategy::pool_plus_embedding;
  ExtractionJob a(*trained, *env, c);
  ExtractionJob b(*loaded, *env, c);
  for (ExtractionJob* job : {&a, &b}) {
    job->set_weights(evenly_spaced_weights(11));
    job->run(nullptr);
  }
  EXPECT_EQ(a.num_candidates(), b.num_candidates());
  EXPECT_EQ(a.results().latents, b.results().latents);
  EXPECT_EQ(a.results().selected, b.results().selected);
  EXPECT_EQ(a.results().estimated, b.results().estimated);
  EXPECT_EQ(a.results().evaluated, b.results().evaluated);
  EXPECT_EQ(a.results().archive_front.values, b.results().archive_front.values);
  EXPECT_EQ(a.results().env_steps, b.results().env_steps);
}

}  // namespace
}  // namespace mofb::core

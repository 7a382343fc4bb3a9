// The front explorer's page (core/extract/explorer.h): its data, caps and escaping. The page's
// behaviour in a browser is tests/browser/test_explorer.py's.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "core/extract/explorer.h"
#include "core/pareto/dominance.h"
#include "core/pareto/weights.h"
#include "core/util/error.h"
#include "extract_fixture.h"

namespace mofb::core {
namespace {

nlohmann::json page_data(const std::string& page) {
  const std::string open = "id=\"mofb-data\">";
  const std::size_t begin = page.find(open) + open.size();
  return nlohmann::json::parse(page.substr(begin, page.find("</script>", begin) - begin));
}

TEST(ExplorerPage, CarriesTheChoicesTracesAndProvenanceOfTheLastRun) {
  auto env = make_builtin("dst-convex", {});
  ExtractionJob job(dst_agent(), *env, small_config());
  ExplorerOptions options;
  options.library_version = "9.9.9";
  std::uint64_t steps = 0;
  EXPECT_THROW(results_to_html(job, options, steps), Error);  // not run yet
  job.set_weights(evenly_spaced_weights(11));
  job.run(nullptr);
  const std::uint64_t job_steps = job.total_env_steps();
  const std::string page = results_to_html(job, options, steps);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(page.find("@MOFB_"), std::string::npos);  // every slot filled
  const nlohmann::json data = page_data(page);
  EXPECT_EQ(data["library_version"], "9.9.9");
  EXPECT_EQ(data["agent"]["env_steps"], 3000);
  EXPECT_EQ(data["agent"]["fingerprint"].get<std::string>().size(), 16u);
  // One entry per distinct estimate of the shared list, in its order, with the selections.
  const auto& groups = data["selection"]["groups"];
  EXPECT_TRUE(data["selection"]["exact"].get<bool>());
  ASSERT_EQ(groups.size(), job.results().shared_choices.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    EXPECT_EQ(groups[g]["first"], job.results().shared_choices[g]);
  }
  // Every selection is traced: a path on the grid that starts at the surface.
  for (std::size_t i : job.results().selected) {
    const auto& trace = data["traces"][std::to_string(i)];
    ASSERT_FALSE(trace.is_null()) << i;
    EXPECT_EQ(trace["positions"][0], 0);
    EXPECT_EQ(trace["positions"].size(), 2 * (trace["steps"].get<std::size_t>() + 1));
  }
  EXPECT_EQ(data["layout"]["kind"], "grid");
  EXPECT_EQ(data["layout"]["marks"].size(), 10u);  // the treasures
  // Tracing took steps of its own and left the job's counters alone.
  EXPECT_GT(steps, 0u);
  EXPECT_EQ(job.total_env_steps(), job_steps);
}

TEST(ExplorerPage, KeepsTheNondominatedChoicesBeyondItsCapAndRefusesBeyondThat) {
  auto env = make_builtin("dst-convex", {});
  ExtractionConfig c = small_config();
  c.gaussian_count = 512;
  ExtractionJob job(dst_agent(), *env, c);
  job.set_weights(evenly_spaced_weights(11));
  job.run(nullptr);
  std::uint64_t steps = 0;
  ExplorerOptions options;
  const nlohmann::json all = page_data(results_to_html(job, options, steps));
  const std::size_t distinct = all["selection"]["groups"].size();
  PointSet values(2);
  for (const auto& g : all["selection"]["groups"]) {
    values.push_back(g["returns"].get<std::vector<double>>().data());
  }
  const std::size_t kept = nondominated_indices(values).size();
  ASSERT_LT(kept, distinct);  // the test needs dominated estimates
  options.max_choices = distinct - 1;
  const nlohmann::json capped = page_data(results_to_html(job, options, steps));
  EXPECT_FALSE(capped["selection"]["complete"].get<bool>());
  EXPECT_EQ(capped["selection"]["groups"].size(), kept);
  EXPECT_EQ(capped["selection"]["distinct_total"], distinct);
  options.max_choices = kept - 1;
  try {
    results_to_html(job, options, steps);
    FAIL() << "a page over its cap was written";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::out_of_range);
    EXPECT_NE(std::string(e.what()).find("cap of " + std::to_string(kept - 1)), std::string::npos);
  }
}

}  // namespace
}  // namespace mofb::core

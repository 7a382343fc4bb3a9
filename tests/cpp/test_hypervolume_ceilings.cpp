// The hypervolume ceilings of docs/metrics.md ("Hypervolume ceilings of the true fronts", with
// the sources of each convention): the hypervolume of each true front under the conventions
// peers use, computed with the library's own fronts and hypervolume. The table gives two
// decimals, so values must agree to within 0.005.
#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "core/env/reference_front.h"
#include "core/env/registry.h"
#include "core/pareto/hypervolume.h"

namespace mofb::core {
namespace {

struct Ceiling {
  const char* env;
  double gamma;
  std::vector<double> ref;
  double hypervolume;
};

// gtest prints parameters in test listings; without this it dumps the struct's bytes.
void PrintTo(const Ceiling& c, std::ostream* os) { *os << c.env << " gamma " << c.gamma; }

std::vector<double> filled(double value) { return std::vector<double>(6, value); }

const Ceiling kCeilings[] = {
    {"dst-convex", 0.99, {0, -50}, 854.85},   {"dst-convex", 0.99, {0, -25}, 360.40},
    {"dst-convex", 0.99, {0, -19}, 241.73},   {"dst-convex", 1.0, {0, -50}, 994.30},
    {"dst-convex", 1.0, {0, -25}, 401.80},    {"dst-concave", 0.99, {0, -50}, 3688.38},
    {"dst-concave", 0.99, {0, -25}, 1101.38}, {"dst-concave", 1.0, {0, -50}, 4255.00},
    {"dst-concave", 1.0, {0, -25}, 1155.00},  {"dst-mirrored", 0.99, {0, -50}, 3688.38},
    {"dst-mirrored", 1.0, {0, -25}, 1155.00}, {"ftn-6", 0.99, filled(-1), 46034.80},
    {"ftn-5", 0.99, filled(0), 6920.58},      {"ftn-6", 0.99, filled(0), 9302.38},
    {"ftn-7", 0.99, filled(0), 12302.34},     {"ftn-5", 1.0, filled(0), 8808.42},
    {"ftn-6", 1.0, filled(0), 12575.87},      {"ftn-7", 1.0, filled(0), 17665.28},
    {"ftn-5", 0.99, filled(-1), 36815.95},    {"ftn-7", 0.99, filled(-1), 56718.68},
};

class CeilingTest : public ::testing::TestWithParam<Ceiling> {};

TEST_P(CeilingTest, MatchesThePublishedTable) {
  const Ceiling& c = GetParam();
  auto env = make_builtin(c.env, {});
  const double hv = hypervolume(env->reference_front(c.gamma), c.ref);
  EXPECT_NEAR(hv, c.hypervolume, 0.005) << c.env << " gamma " << c.gamma;
  RecordProperty("hypervolume", std::to_string(hv));
}

// Names like dst_convex_gamma_0_99_ref_0_m50, stable from run to run.
std::string ceiling_name(const ::testing::TestParamInfo<Ceiling>& info) {
  const Ceiling& c = info.param;
  std::string name = std::string(c.env) + "_gamma_" + std::to_string(c.gamma).substr(0, 4) + "_ref";
  for (double r : {c.ref.front(), c.ref.back()}) {
    name += "_" + std::string(r < 0 ? "m" : "") + std::to_string(static_cast<int>(r < 0 ? -r : r));
  }
  for (char& ch : name) {
    if (ch == '-' || ch == '.') ch = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Metrics, CeilingTest, ::testing::ValuesIn(kCeilings), ceiling_name);

// The linear-scalarisation ceilings: only the convex-coverage-set points.
TEST(CeilingTest, ConcaveDstWithOnlyItsTwoSupportedPoints) {
  auto env = make_builtin("dst-concave", {});
  const PointSet front = env->reference_front(0.99);
  PointSet ccs(2);
  ccs.push_back(front.point(0));
  ccs.push_back(front.point(9));
  EXPECT_NEAR(hypervolume(ccs, {0, -50}), 3391.57, 0.005);
  EXPECT_NEAR(hypervolume(ccs, {0, -25}), 804.57, 0.005);
}

TEST(CeilingTest, ConvexDstWithoutTheTiePoint) {
  auto env = make_builtin("dst-convex", {});
  const PointSet front = env->reference_front(1.0);
  PointSet supported(2);
  for (std::size_t i = 0; i < front.size(); ++i) {
    if (i != 7) supported.push_back(front.point(i));  // (20.3, -14) is optimal only at a tie
  }
  EXPECT_NEAR(hypervolume(supported, {0, -50}), 992.20, 0.005);
  EXPECT_NEAR(hypervolume(supported, {0, -25}), 399.70, 0.005);
}

}  // namespace
}  // namespace mofb::core

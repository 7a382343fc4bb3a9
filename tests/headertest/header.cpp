// Compiles the C++ layer on its own with strict C++17 flags (see CMakeLists.txt). Its
// templates are instantiated here so that their bodies are checked too.
#include <mofb.hpp>

namespace {

struct Grid {
  void reset(std::uint64_t, mofb::span<double> obs) { obs[0] = 0.0; }
  mofb::StepFlags step(std::int32_t, mofb::span<double>, mofb::span<double>) { return {}; }
};

}  // namespace

int main() {
  const std::vector<double> values = {1.0, 2.0};
  const mofb::span<const double> view = values;
  const double array[2] = {3.0, 4.0};
  const mofb::span<const double> from_array = array;
  mofb::EnvSpec spec;
  spec.obs_dim = spec.num_actions = spec.reward_dim = 1;
  auto make = [&spec] { return mofb::Env::custom(spec, Grid{}); };
  (void)make;
  return view.size() == from_array.size() ? 0 : 1;
}

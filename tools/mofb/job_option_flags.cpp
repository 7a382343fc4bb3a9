#include "job_option_flags.h"

namespace mofb_cli {

template <typename Field>
void JobOptionFlags::add(CLI::App& cmd, mofb_job_options& parsed, const char* flag,
                         Field mofb_job_options::*field, const char* help, bool show_default) {
  CLI::Option* option = cmd.add_option(flag, parsed.*field, help);
  if (show_default) option->capture_default_str();
  given_.push_back({option, [field](mofb_job_options& to, const mofb_job_options& from) {
                      to.*field = from.*field;
                    }});
}

JobOptionFlags::JobOptionFlags(CLI::App& cmd, mofb_job_options& parsed) {
  add(cmd, parsed, "--subset-size", &mofb_job_options::subset_size,
      "Each weight chooses from its own random subset of this many candidates (0 = all)");
  add(cmd, parsed, "--episodes", &mofb_job_options::episodes_per_candidate,
      "Estimation episodes per candidate (stochastic environments)");
  add(cmd, parsed, "--search-budget", &mofb_job_options::search_budget,
      "adaptive: environment steps of the run, pool included (0 = no search)");
  add(cmd, parsed, "--search-parents", &mofb_job_options::search_parents,
      "adaptive: best distinct candidates per weight that parent a generation (0 = 2)", false);
  add(cmd, parsed, "--search-children", &mofb_job_options::search_children,
      "adaptive: new latents per parent per generation (0 = 8)", false);
  add(cmd, parsed, "--search-step", &mofb_job_options::search_initial_step,
      "adaptive: first step size, about the angle in radians between parent and child (0 = 1.0)",
      false);
  add(cmd, parsed, "--pool-size", &mofb_job_options::pool_size,
      "Distinct visited observations embedded");
  add(cmd, parsed, "--pool-episodes", &mofb_job_options::pool_episodes,
      "Reward-free pool rollouts");
  add(cmd, parsed, "--pool-epsilon", &mofb_job_options::pool_epsilon,
      "Random-action rate of the pool rollouts");
  add(cmd, parsed, "--pool-z-every", &mofb_job_options::pool_z_every,
      "Pool rollouts resample z every k steps (0 = per episode)");
  add(cmd, parsed, "--pool-restarts", &mofb_job_options::pool_restart_ratio,
      "Share of the pool rollouts that first return to a rarely entered observation by "
      "replaying its action path (deterministic environments)");
  add(cmd, parsed, "--waypoint-hop", &mofb_job_options::waypoint_max_hop,
      "> 0: composite candidates toward far pool observations through others, in hops of at "
      "most this many estimated steps (0 = none)");
  add(cmd, parsed, "--waypoint-checks", &mofb_job_options::waypoint_checks,
      "Rounds of route checking: rollouts drop the hops they miss, then routes are planned "
      "again (0 = none)");
  add(cmd, parsed, "--waypoint-radius", &mofb_job_options::waypoint_radius,
      "A waypoint is entered within this distance (0 = equal observations)");
  add(cmd, parsed, "--gaussians", &mofb_job_options::gaussian_count, "Gaussian candidates");
  add(cmd, parsed, "--horizon", &mofb_job_options::horizon,
      "Steps per episode, 0 = the environment's limit");
  add(cmd, parsed, "--prescore-horizon", &mofb_job_options::prescore_horizon,
      "Two-stage: prescore horizon (0 = off)");
  add(cmd, parsed, "--top-k", &mofb_job_options::top_k, "Two-stage: candidates refined per weight");
  add(cmd, parsed, "--eval-episodes", &mofb_job_options::eval_episodes,
      "Fresh evaluation episodes per selection");
  add(cmd, parsed, "--gamma", &mofb_job_options::gamma,
      "Discount of the returns behind hypervolumes");
  add(cmd, parsed, "--seed", &mofb_job_options::seed, "Seed of every random choice");
  add(cmd, parsed, "--threads", &mofb_job_options::num_threads,
      "Rollout threads, 0 = one per CPU (results do not depend on it)");
}

mofb_job_options JobOptionFlags::given_over(mofb_job_options base,
                                            const mofb_job_options& parsed) const {
  for (const Given& g : given_) {
    if (g.option->count() > 0) g.copy(base, parsed);
  }
  return base;
}

}  // namespace mofb_cli

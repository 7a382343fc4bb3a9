// `mofb-reproduce discrete`: its options and which experiment they select: the seed paper's
// protocol by default, --budget-curve or --harder.
#include <memory>
#include <string>

#include "experiments.h"
#include "reproduce_commands.h"
#include "reproduce_options.h"

namespace mofb_reproduce {
namespace {

void run_discrete(const ReproduceOptions& o, ReproduceContext& context) {
  if (o.harder) {
    run_harder(o, context);
  } else if (o.budget_curve) {
    run_budget_curve(o, context);
  } else {
    run_seed_paper(o, context);
  }
}

}  // namespace

void add_discrete_command(CLI::App& app, ReproduceContext& context) {
  auto* cmd = app.add_subcommand(
      "discrete",
      "The seed paper's DST and Fruit Tree protocol end to end (or its budget curve, or the harder "
      "benchmarks), pretrained against the untrained control");
  auto o = std::make_shared<ReproduceOptions>();
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  cmd->add_option("--seeds", o->seeds, "Pretraining seeds (0 .. N-1)")->capture_default_str();
  cmd->add_option("--dst-steps", o->dst_steps,
                  "DST pretraining env steps per seed; several (increasing, e.g. "
                  "100000,200000,500000,1000000) add the recovery against pretraining steps, one "
                  "pretraining per seed with a checkpoint at each (the tables show the last)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--ftn-steps", o->ftn_steps,
                  "Fruit Tree pretraining env steps per seed (one, or several as --dst-steps)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--gaussians", o->gaussians, "Gaussian candidates per job")
      ->capture_default_str();
  cmd->add_option("--pool-episodes", o->pool_episodes, "Pool rollouts per job")
      ->capture_default_str();
  cmd->add_option("--pool-size", o->pool_size, "Distinct pool observations embedded per job")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "Threads, 0 = one per CPU (results do not depend on it)")
      ->capture_default_str();
  cmd->add_option("--only", o->only, "Parts: dst, ftn")->delimiter(',')->capture_default_str();
  cmd->add_flag(
      "!--no-control", o->control,
      "Skip the untrained-network control (same architecture, seed, candidates, weights)");
  cmd->add_flag(
      "--budget-curve", o->budget_curve,
      "Recovery and hypervolume against the number of candidates (pool only, then + each of "
      "--budgets Gaussian latents), pretrained against control; writes budget_curve.{md,json,png}");
  cmd->add_flag(
      "--harder", o->harder,
      "The harder benchmarks instead: --harder-envs (Four-Room and a ladder of procedural mazes), "
      "pretrained against control at each of --budgets, hypervolume as a fraction of the exact "
      "front's; writes results_harder.{md,json,png}");
  cmd->add_option("--harder-envs", o->harder_envs,
                  "Environments of --harder (any ids, e.g. maze-24x24-k3-s2)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--harder-steps", o->harder_steps, "Pretraining env steps per seed of --harder")
      ->capture_default_str();
  cmd->add_option("--harder-episodes", o->harder_episodes,
                  "Estimation episodes per candidate of --harder on stochastic environments (each "
                  "selection is then evaluated on " +
                      std::to_string(kHarderEvalEpisodes) + " fresh ones)")
      ->check(CLI::Range(1u, 1024u))
      ->capture_default_str();
  cmd->add_option("--budgets", o->budgets,
                  "Gaussian latents added to the pool at each point of the budget curve")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--curve-pool-episodes", o->curve_pool_episodes,
                  "Pool rollouts of the budget curve's jobs")
      ->capture_default_str();
  cmd->add_option("--curve-pool-size", o->curve_pool_size,
                  "Pool observations of the budget curve's jobs")
      ->capture_default_str();
  cmd->add_option("--pool-restarts", o->pool_restarts,
                  "--harder: share of pool rollouts that first return to a rarely entered "
                  "observation (deterministic environments only)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--waypoint-hop", o->waypoint_hop,
                  "--harder: > 0 adds composite candidates through waypoints, hops of at most "
                  "this many estimated steps (0 = none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--waypoint-checks", o->waypoint_checks,
                  "--harder: rounds of route checking of the waypoint candidates (0 = none)")
      ->capture_default_str();
  cmd->add_option(
         "--protocol", o->protocol,
         "Extraction: whole-pool (Chebyshev over the pool and --gaussians, every weight choosing "
         "from "
         "every candidate), paper (per-weight random subsets of 96, linear utility, pool only and "
         "pool + Gaussians, the better reported) or adaptive (the adaptive search); writes "
         "results.{md,json}, results_paper.* or results_adaptive.*")
      ->capture_default_str();
  cmd->add_option("--search-budget", o->search_budget, "adaptive: env steps per DST job")
      ->capture_default_str();
  cmd->add_option("--ftn-search-budget", o->ftn_search_budget,
                  "adaptive: env steps per Fruit Tree job")
      ->capture_default_str();
  cmd->add_option(
      "--set", o->agent_params,
      "Hyperparameters name=value for every pretraining and its control, e.g. gamma=0.98 "
      "(see `mofb pretrain --help`)");
  cmd->add_flag("--reuse-agents", o->reuse_agents,
                "Load each seed's checkpoints from --out when a previous run left them (same "
                "budget and --set)");
  cmd->add_flag("-q,--quiet", o->quiet, "No per-seed log");
  cmd->add_flag("!--no-plots", o->plots, "Do not draw the PNG plots");
  cmd->add_flag("!--no-explorer", o->explorer,
                "Do not write the front explorer pages (NAME.html beside each extraction's JSON, "
                "about as large, and index.html)");
  cmd->callback([o, &context] { run_discrete(*o, context); });
}

}  // namespace mofb_reproduce

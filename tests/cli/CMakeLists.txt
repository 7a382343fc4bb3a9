# Smoke tests of the command-line tools, mofb and mofb-reproduce: their output, their JSON, and
# their errors. mofb_cli_test(NAME REGEX ARGS...) runs `mofb ARGS` as test cli_NAME;
# mofb_reproduce_test(NAME REGEX ARGS...) runs `mofb-reproduce ARGS` as cli_reproduce_NAME.
function(mofb_tool_test tool name regex)
  add_test(NAME cli_${name} COMMAND ${tool} ${ARGN})
  set_tests_properties(cli_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
function(mofb_cli_test name regex)
  mofb_tool_test(mofb_cli ${name} "${regex}" ${ARGN})
endfunction()
function(mofb_reproduce_test name regex)
  mofb_tool_test(mofb_reproduce reproduce_${name} "${regex}" ${ARGN})
endfunction()

mofb_cli_test(version "libmofb ${PROJECT_VERSION} \\(headers ${PROJECT_VERSION}, ABI ${MOFB_SOVERSION}\\)" version)
mofb_cli_test(version_json "\"library\": \"${PROJECT_VERSION}\"" version --json)
mofb_cli_test(envs "dst-mirrored +Box\\[0,10\\]x\\[0,19\\] +Discrete\\(4\\) +100 +treasure,time" envs)
mofb_cli_test(envs_json "\"id\": \"ftn-7\"" envs --json)
mofb_cli_test(envs_four_room "four-room +Box\\[0,12\\]x\\[0,12\\]x\\[0,1\\]\\^12 +Discrete\\(4\\) +200" envs)
mofb_cli_test(envs_maze "maze-16x16-k3-s7 +Box\\[0,15\\]x\\[0,15\\] +Discrete\\(4\\) +64 +treasure_1,treasure_2,time"
  envs maze-16x16-k3-s7)
mofb_cli_test(envs_continuous "mo-mountaincarcontinuous +Box\\[-1.200000048,0.6000000238\\]x\\[-0.0700000003,0.0700000003\\] +Box\\[-1,1\\] +999 +time,fuel" envs)
mofb_cli_test(front_four_room "four-room-v0: 1 reference points, gamma = 1" front four-room-v0)
mofb_cli_test(front_maze "maze-12x10-k2-n6-s3: [1-6] reference points" front maze-12x10-k2-n6-s3 --gamma 0.99)
mofb_cli_test(front_dst_concave "dst-concave: 10 reference points.*9  124 +-19" front dst-concave)
mofb_cli_test(front_ftn6_pair "ftn-6: 10 reference points.*#  Fats +Vitamins" front ftn-6 --objectives 2,3)
mofb_cli_test(front_alias_gamma_hv "hypervolume: 854.85" front deep-sea-treasure-v0 --gamma 0.99 --ref 0,-50)
mofb_cli_test(front_json "\"num_points\": 64" front ftn-6 --json)
mofb_cli_test(help "Print an environment's reference Pareto front" --help)
mofb_cli_test(front_help "--objectives" front --help)

# Errors: a clear message from the library and a non-zero exit status (cli_error_NAME and
# cli_error_NAME_message; mofb_reproduce_error_test: cli_error_reproduce_NAME...).
function(mofb_tool_error_test tool name regex)
  add_test(NAME cli_error_${name} COMMAND ${tool} ${ARGN})
  set_tests_properties(cli_error_${name} PROPERTIES WILL_FAIL TRUE)
  add_test(NAME cli_error_${name}_message COMMAND ${tool} ${ARGN})
  set_tests_properties(cli_error_${name}_message PROPERTIES PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
function(mofb_cli_error_test name regex)
  mofb_tool_error_test(mofb_cli ${name} "${regex}" ${ARGN})
endfunction()
function(mofb_reproduce_error_test name regex)
  mofb_tool_error_test(mofb_reproduce reproduce_${name} "${regex}" ${ARGN})
endfunction()
mofb_cli_error_test(unknown_env "unknown environment id 'nope'" front nope)
mofb_cli_error_test(bad_maze "maze id 'maze-16x16-k9-s1': k \\(objectives\\) must be in \\[2, 6\\], got 9"
  front maze-16x16-k9-s1)
mofb_cli_error_test(unproducible_maze "seed 0 cannot produce a connected 3x3 maze" front maze-3x3-k2-n8-s0)
mofb_cli_error_test(bad_gamma "gamma must be in \\(0, 1\\]" front ftn-5 --gamma 1.5)
mofb_cli_error_test(bad_objective "objectives: index 9 is out of range" front dst-convex --objectives 9)
mofb_cli_error_test(bad_ref "ref_len is 1, expected 2" front dst-convex --ref 0)

# Pretraining writes a checkpoint that `mofb info` reads back.
set(MOFB_CLI_CHECKPOINT ${CMAKE_CURRENT_BINARY_DIR}/cli_test_agent.mofb)
mofb_cli_test(pretrain "saved .*cli_test_agent.mofb: 2000 env steps, [0-9]+ updates"
  pretrain --env dst-convex --steps 2000 --seed 3 -o ${MOFB_CLI_CHECKPOINT} --z-dim 16
  --f-hidden 32 --b-hidden 32 --set batch_size=32 --set random_steps=500 --quiet)
mofb_cli_test(info "env_steps +2000.*z_dim +16.*batch_size +32" info ${MOFB_CLI_CHECKPOINT})
set_tests_properties(cli_info PROPERTIES DEPENDS cli_pretrain)
mofb_cli_test(info_json "\"seed\": 3" info ${MOFB_CLI_CHECKPOINT} --json)
set_tests_properties(cli_info_json PROPERTIES DEPENDS cli_pretrain)
mofb_cli_test(pretrain_help "learning_rate_f = 0.001 in" pretrain --help)
mofb_cli_error_test(bad_param "unknown hyperparameter 'nope'"
  pretrain --env dst-convex --steps 10 -o ${CMAKE_CURRENT_BINARY_DIR}/x.mofb --set nope=1)
mofb_cli_error_test(param_out_of_range "hyperparameter 'gamma' = 2.000000 is outside"
  pretrain --env dst-convex --steps 10 -o ${CMAKE_CURRENT_BINARY_DIR}/x.mofb --set gamma=2)
mofb_cli_error_test(missing_checkpoint "cannot|No such file" info ${CMAKE_CURRENT_BINARY_DIR}/missing.mofb)

# mofb extract on the checkpoint above: the recovery table, JSON output, and its errors.
set(MOFB_CLI_FRONTS ${CMAKE_CURRENT_BINARY_DIR}/cli_fronts.json)
mofb_cli_test(extract "dst-convex +selected +[0-9]+ +[0-9]+/10.*dst-concave +archive +[0-9]+ +[0-9]+/10"
  extract --agent ${MOFB_CLI_CHECKPOINT} --env dst-convex,dst-concave --weights 21 --pool-episodes 8
  --gaussians 64 --quiet --json ${MOFB_CLI_FRONTS})
set_tests_properties(cli_extract PROPERTIES DEPENDS cli_pretrain)
mofb_cli_test(extract_json "\"recovered\": [0-9]+"
  extract --agent ${MOFB_CLI_CHECKPOINT} --env dst-convex --weights 5 --pool-episodes 4 --gaussians 8
  --utility chebyshev --objectives 0,1 --print-json --quiet)
set_tests_properties(cli_extract_json PROPERTIES DEPENDS cli_pretrain)
mofb_cli_test(extract_help "--strategy" extract --help)
mofb_reproduce_test(help "--dst-steps" discrete --help)
mofb_reproduce_test(tool_help "discrete.*continuous" --help)
# `mofb reproduce` moved to mofb-reproduce: the old commands fail with status 2 and the new one.
mofb_cli_error_test(reproduce_moved "mofb reproduce moved to mofb-reproduce: run `mofb-reproduce discrete"
  reproduce --seeds 1 --quiet)
mofb_cli_error_test(reproduce_continuous_moved "run `mofb-reproduce continuous"
  reproduce-continuous --help)
add_test(NAME cli_error_reproduce_moved_status
  COMMAND sh -c "\"$0\" reproduce --out x\ntest $? -eq 2" $<TARGET_FILE:mofb_cli>)
mofb_cli_error_test(extract_wrong_spaces "obs_dim 2 and 2 actions; the agent expects 2 and 4"
  extract --agent ${MOFB_CLI_CHECKPOINT} --env ftn-5 --quiet)
mofb_cli_error_test(extract_bad_objective "objective index 7"
  extract --agent ${MOFB_CLI_CHECKPOINT} --env dst-convex --objectives 7 --quiet)
mofb_cli_error_test(extract_bad_strategy "--strategy must be"
  extract --agent ${MOFB_CLI_CHECKPOINT} --env dst-convex --strategy nope --quiet)
mofb_cli_error_test(extract_bad_normalisation "--normalisation must be one of archive, all_candidates"
  extract --agent ${MOFB_CLI_CHECKPOINT} --env dst-convex --normalisation pareto --quiet)
mofb_cli_test(extract_normalisation_all "dst-convex +selected"
  extract --agent ${MOFB_CLI_CHECKPOINT} --env dst-convex --utility chebyshev --normalisation all
  --weights 11 --pool-episodes 4 --gaussians 16 --quiet)
mofb_cli_test(extract_adaptive "dst-convex +selected"
  extract --agent ${MOFB_CLI_CHECKPOINT} --env dst-convex --strategy adaptive --search-budget 3000
  --utility chebyshev --weights 11 --pool-episodes 4 --gaussians 8 --quiet)
set_tests_properties(cli_extract_adaptive PROPERTIES DEPENDS cli_pretrain)
mofb_cli_test(extract_paper_protocol "dst-convex +selected"
  extract --agent ${MOFB_CLI_CHECKPOINT} --env dst-convex --protocol paper --weights 11
  --pool-episodes 4 --gaussians 200 --quiet)
set_tests_properties(cli_extract_paper_protocol PROPERTIES DEPENDS cli_pretrain)
mofb_cli_error_test(extract_bad_protocol "--protocol must be one of whole_pool, paper"
  extract --agent ${MOFB_CLI_CHECKPOINT} --env dst-convex --protocol fast --quiet)
mofb_cli_error_test(extract_adaptive_with_subsets "subset_size .* does not combine with the adaptive"
  extract --agent ${MOFB_CLI_CHECKPOINT} --env dst-convex --strategy adaptive --protocol paper --quiet)
# mofb-reproduce discrete (the seed paper's protocol) at a toy budget: its table and files (the
# figures are in docs/RESULTS.md).
mofb_reproduce_test(tiny "DST convex, 121 weights.*FTN-6, all 6 objectives at once.*front explorer: .*/index.html links [0-9]+ pages"
  discrete --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_tiny --seeds 1 --dst-steps 300 --ftn-steps 300
  --gaussians 16 --pool-episodes 2 --no-plots --quiet)
mofb_reproduce_test(budget_curve_tiny "dst-mirrored, 41 weights \\| pool \\+ 16.*ftn-6, all six objectives \\| pool only"
  discrete --budget-curve --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_curve_tiny --seeds 1 --dst-steps 300
  --ftn-steps 300 --budgets 0,16 --curve-pool-episodes 2 --no-plots --quiet)
# The harder benchmarks, tiny: Four-Room, Minecart and a small maze, one seed, pool only and
# + 16, pools of 32 observations (Minecart's 163 were two thirds of the run's time under ASan).
mofb_reproduce_test(harder_tiny "steps per seed \\(gamma=0.95\\).*four-room \\| pool \\+ 16 .*minecart-deterministic \\| pool only .*maze-6x6-k2-s1 \\| pool only \\([0-9]+\\) \\| [01]\\.[0-9]+ ± 0\\.000"
  discrete --harder --harder-envs four-room,minecart-deterministic,maze-6x6-k2-s1
  --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_harder_tiny --set gamma=0.95
  --seeds 1 --harder-steps 300 --budgets 0,16 --curve-pool-episodes 2 --curve-pool-size 32
  --no-plots --quiet)
mofb_reproduce_error_test(harder_bad_param "unknown hyperparameter 'nope'"
  discrete --harder --harder-envs maze-6x6-k2-s1 --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_harder_bad --seeds 1
  --harder-steps 300 --set nope=1 --no-plots --quiet)
mofb_reproduce_error_test(harder_bad_episodes "--harder-episodes: Value 0 not in range 1 to 1024"
  discrete --harder --harder-envs resource-gathering --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_harder_bad
  --seeds 1 --harder-steps 300 --harder-episodes 0 --no-plots --quiet)
mofb_reproduce_error_test(harder_bad_env "maze id 'maze-6x6-k9-s1': k \\(objectives\\)"
  discrete --harder --harder-envs maze-6x6-k9-s1 --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_harder_bad --seeds 1
  --harder-steps 300 --no-plots --quiet)
# The other protocols on reproduce_tiny's checkpoints (--reuse-agents: no second pretraining),
# without explorer pages (reproduce_tiny has them; under ASan, writing and indexing them was
# 40 % of these runs' time).
mofb_reproduce_test(paper_tiny "pretrained, better.*DST concave, 121 weights.*FTN-6, all 6 objectives"
  discrete --protocol paper --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_tiny --reuse-agents --seeds 1
  --dst-steps 300 --ftn-steps 300 --gaussians 16 --pool-episodes 2 --no-plots --no-explorer --quiet)
mofb_reproduce_test(adaptive_tiny "DST mirrored, 121 weights.*FTN-6, all 6 objectives"
  discrete --protocol adaptive --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_tiny --reuse-agents --seeds 1
  --dst-steps 300 --ftn-steps 300 --curve-pool-episodes 2 --search-budget 2000 --ftn-search-budget 500
  --no-plots --no-explorer --quiet)
set_tests_properties(cli_reproduce_paper_tiny cli_reproduce_adaptive_tiny PROPERTIES DEPENDS cli_reproduce_tiny)
# Several pretraining budgets: one pretraining per seed through both, a checkpoint at each, and
# the recovery against pretraining steps. The checkpoint at 300 steps is byte for byte
# reproduce_tiny's (chunked training continues exactly).
mofb_reproduce_test(steps_tiny "DST: recovery against pretraining env steps.*\\| 300 steps \\| 600 steps \\|.*FTN-6: recovery against pretraining env steps"
  discrete --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_steps_tiny --seeds 1 --dst-steps 300,600
  --ftn-steps 300,600 --gaussians 16 --pool-episodes 2 --no-plots --no-explorer --quiet)
# --no-explorer: the results and checkpoints, no page and no index (in a directory emptied first,
# so that an earlier build's pages do not count).
add_test(NAME cli_reproduce_steps_tiny_empty_out
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_CURRENT_BINARY_DIR}/reproduce_steps_tiny)
set_tests_properties(cli_reproduce_steps_tiny_empty_out PROPERTIES FIXTURES_SETUP steps_tiny_out)
set_tests_properties(cli_reproduce_steps_tiny PROPERTIES FIXTURES_REQUIRED steps_tiny_out)
add_test(NAME cli_reproduce_no_explorer_writes_no_page
  COMMAND sh -c "test -f \"$0/results.json\" && test -z \"$(find \"$0\" -name '*.html')\""
          ${CMAKE_CURRENT_BINARY_DIR}/reproduce_steps_tiny)
set_tests_properties(cli_reproduce_no_explorer_writes_no_page PROPERTIES DEPENDS cli_reproduce_steps_tiny)
add_test(NAME cli_reproduce_steps_checkpoint_is_the_single_budgets
  COMMAND ${CMAKE_COMMAND} -E compare_files ${CMAKE_CURRENT_BINARY_DIR}/reproduce_tiny/dst/seed0/agent.mofb
  ${CMAKE_CURRENT_BINARY_DIR}/reproduce_steps_tiny/dst/seed0/steps300/agent.mofb)
set_tests_properties(cli_reproduce_steps_checkpoint_is_the_single_budgets PROPERTIES
  DEPENDS "cli_reproduce_tiny;cli_reproduce_steps_tiny")
mofb_reproduce_error_test(steps_not_increasing "--dst-steps must list budgets in increasing order, not 600 then 300"
  discrete --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_bad --dst-steps 600,300 --quiet)
mofb_reproduce_error_test(budget_curve_one_budget "--budget-curve takes one --dst-steps"
  discrete --budget-curve --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_bad --dst-steps 300,600 --quiet)
mofb_reproduce_error_test(bad_protocol "--protocol must be whole-pool, paper or adaptive"
  discrete --protocol fast --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_bad --quiet)

# Continuous actions (issue 30): pretraining, info and extraction of an agent with an actor on
# the built-in mo-mountaincarcontinuous, and mofb-reproduce continuous's protocol on it (a tiny
# budget: the MO-MuJoCo runs are bench figures, docs/RESULTS.md).
set(MOFB_CLI_CONTINUOUS ${CMAKE_CURRENT_BINARY_DIR}/cli_test_continuous.mofb)
mofb_cli_test(pretrain_continuous "saved .*cli_test_continuous.mofb: 600 env steps, [0-9]+ updates"
  pretrain --env mo-mountaincarcontinuous --steps 600 -o ${MOFB_CLI_CONTINUOUS} --z-dim 8
  --f-hidden 32 --b-hidden 32 --actor-hidden 32 --set batch_size=32 --set random_steps=200 -q)
mofb_cli_test(info_continuous "action_dim +1.*kind +continuous.*policy_noise +0.2"
  info ${MOFB_CLI_CONTINUOUS})
set_tests_properties(cli_info_continuous PROPERTIES DEPENDS cli_pretrain_continuous)
mofb_cli_test(extract_continuous "mo-mountaincarcontinuous +selected +[0-9]+ +- +[0-9.]+"
  extract --agent ${MOFB_CLI_CONTINUOUS} --env mo-mountaincarcontinuous --weights 3 --pool-size 8
  --pool-episodes 2 --gaussians 4 --horizon 50)
set_tests_properties(cli_extract_continuous PROPERTIES DEPENDS cli_pretrain_continuous)
mofb_reproduce_test(continuous_tiny
  "## mo-mountaincarcontinuous.*FB, pretrained \\(2 seeds\\).*untrained control"
  continuous --env mo-mountaincarcontinuous --seeds 2 --steps 400 --weights 4
  --eval-episodes 1 --pool-size 8 --pool-episodes 1 --gaussians 4 --z-dim 8 --f-hidden 32
  --b-hidden 32
  --actor-hidden 32 --set batch_size=32 --set random_steps=200 -q
  --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_continuous_tiny)
mofb_reproduce_error_test(continuous_discrete "'dst-convex' has discrete actions"
  continuous --env dst-convex --seeds 1 --steps 10
  --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_continuous_discrete)

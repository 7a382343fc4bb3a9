# GoogleTest suite for the C++ core. It links the core's object files directly, so internals
# hidden from the shared library stay testable.
find_package(GTest REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)

add_executable(mofb_core_tests
  refdata.cpp
  test_deep_sea_treasure.cpp
  test_fruit_tree.cpp
  test_four_room.cpp
  test_maze.cpp
  test_minecart.cpp
  test_mountain_car.cpp
  test_resource_gathering.cpp
  test_grid_front.cpp
  test_environment.cpp
  test_reference_front.cpp
  test_hypervolume_ceilings.cpp
  test_dominance.cpp
  test_hypervolume.cpp
  test_indicators.cpp
  test_weights.cpp
  test_nn_layers.cpp
  test_nn_adam.cpp
  test_nn_gemm.cpp
  test_nn_kernels.cpp
  test_fb_loss.cpp
  test_actor_gradients.cpp
  test_actor_agent.cpp
  test_fb_tabular.cpp
  test_tabular_model.cpp
  test_atomic_file.cpp
  test_safetensors.cpp
  test_fb_checkpoint.cpp
  test_fb_collection_lanes.cpp
  test_fb_hindsight.cpp
  test_fb_restarts.cpp
  test_fb_disagreement.cpp
  test_waypoints.cpp
  test_waypoint_candidates.cpp
  test_fb_goal_reaching.cpp
  test_extract_job.cpp
  test_candidate_cache.cpp
  test_explorer_page.cpp
  test_extract_search.cpp
  test_extract_shard.cpp
  test_versioned_structs.cpp
  test_cached_agent.cpp
)
target_link_libraries(mofb_core_tests PRIVATE mofb_core GTest::gtest_main nlohmann_json::nlohmann_json)
# The agents that several tests share, trained by the first test that needs each and loaded by
# the others (cached_agent.h); emptied whenever the binary is linked again, since a changed core
# would train them differently.
set(MOFB_TEST_AGENT_DIR ${CMAKE_CURRENT_BINARY_DIR}/agents)
target_compile_definitions(mofb_core_tests PRIVATE
  MOFB_REFDATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/refdata"
  MOFB_TEST_AGENT_DIR="${MOFB_TEST_AGENT_DIR}")
add_custom_command(TARGET mofb_core_tests POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${MOFB_TEST_AGENT_DIR}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MOFB_TEST_AGENT_DIR}
  VERBATIM)
target_compile_options(mofb_core_tests PRIVATE -Wall -Wextra)
mofb_unity_batches(mofb_core_tests)
# test_versioned_structs.cpp tests the C shims' struct_size rules (capi/marshal.h), which use
# the public header's status codes.
target_include_directories(mofb_core_tests PRIVATE ${PROJECT_SOURCE_DIR}/include
                           ${PROJECT_BINARY_DIR}/include)
include(GoogleTest)
gtest_discover_tests(mofb_core_tests TEST_PREFIX "core.")
# The longest tests start first under `ctest --parallel` (ctest orders by COST when a fresh
# build has no timing history, otherwise they would start halfway through the list and finish
# alone): the discovered tests exist only once the discovery file has run, so their COST is set
# by a file that ctest includes after it. Costs: seconds on a loaded 2-core VM (CTestCostData).
set(MOFB_LONG_CORE_TESTS_FILE ${CMAKE_CURRENT_BINARY_DIR}/long_core_tests.cmake)
file(WRITE ${MOFB_LONG_CORE_TESTS_FILE} [=[
set_tests_properties(
  "core.FbGoalReaching.SmallBudgetOnDstReachesTreasuresByShortestPathsWhereTheControlReachesNone"
  PROPERTIES COST 390)
set_tests_properties(
  "core.FbDeterminism.SameSeedGivesBitIdenticalCheckpointsWithOneTwoAndThreeAgentThreads"
  PROPERTIES COST 55)
set_tests_properties(core.Minecart.SearchedFrontHoldsPointsTheSourceFrontMisses PROPERTIES COST 11)
]=])
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${MOFB_LONG_CORE_TESTS_FILE})

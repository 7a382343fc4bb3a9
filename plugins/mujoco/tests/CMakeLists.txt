# GoogleTest suite for the MuJoCo tasks. It links the task library itself, so the tests can read
# each task's mjData and recompute what the task reports.
find_package(GTest REQUIRED)

add_executable(mofb_mujoco_task_tests test_tasks.cpp)
target_link_libraries(mofb_mujoco_task_tests PRIVATE mofb_mujoco_tasks GTest::gtest_main)
target_compile_options(mofb_mujoco_task_tests PRIVATE -Wall -Wextra)
include(GoogleTest)
gtest_discover_tests(mofb_mujoco_task_tests TEST_PREFIX "mujoco.")

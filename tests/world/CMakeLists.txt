# Tests of gaitgen::world, one file per unit of the library. The walker tests simulate whole
# walks (about 15 s of CPU in Release in total).
add_executable(world_tests
  robot_model_test.cpp
  multibody_test.cpp
  leg_kinematics_test.cpp
  leg_stepper_test.cpp
  gait_monitor_test.cpp
  trace_csv_test.cpp
  world_json_test.cpp
  walker_test.cpp
  walker_input_test.cpp
  replay_test.cpp
  leg_loss_test.cpp
  accuracy_test.cpp
  servo_row_test.cpp
  world_solver_test.cpp)
target_link_libraries(world_tests PRIVATE gaitgen::world GTest::gtest_main fmt::fmt gaitgen_warnings)
# servo_row_test and world_solver_test reach the world's private servo rows and solver.
target_include_directories(world_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/world/src)
target_compile_definitions(world_tests PRIVATE
  GAITGEN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GAITGEN_TEST_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
gtest_discover_tests(world_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS world)

# Separate binary: it replaces the global operator new and hooks Bullet's allocator to count
# allocations while walking.
add_executable(world_allocation_tests allocation_test.cpp)
target_link_libraries(world_allocation_tests PRIVATE gaitgen::world gaitgen_test_allocation_counter GTest::gtest_main gaitgen_warnings)
target_compile_definitions(world_allocation_tests PRIVATE GAITGEN_TEST_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
# Labelled apart from "world": ci/test builds only world_tests for its sanitizer pass.
gtest_discover_tests(world_allocation_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS world-allocation)

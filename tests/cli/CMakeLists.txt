# End-to-end tests of the `gaitgen` command line: exit codes, messages, JSON and CSV outputs.
add_executable(cli_tests learn_cli_test.cpp legs_cli_test.cpp output_cli_test.cpp numbers_cli_test.cpp parameters_cli_test.cpp
                         walk_loss_cli_test.cpp review_cli_test.cpp)
# parameters_cli_test.cpp compares the command line's messages and JSON with the registry's and
# the suite parser's.
target_link_libraries(cli_tests PRIVATE gaitgen::core gaitgen::io gaitgen::robustness GTest::gtest_main nlohmann_json::nlohmann_json
                      gaitgen_test_spawn gaitgen_warnings)
target_compile_definitions(cli_tests PRIVATE GAITGEN_BINARY="$<TARGET_FILE:gaitgen>"
                           GAITGEN_CLI_HAS_WALK=$<BOOL:${GAITGEN_BUILD_WORLD}>
                           GAITGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests gaitgen)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)

# GoogleTest suites, one executable per layer, discovered into ctest with a label per layer.
add_executable(oracle_tests
  oracle/cube_test.cpp
  oracle/vector_test.cpp
  oracle/acceptance_test.cpp
  oracle/cli_test.cpp)
target_link_libraries(oracle_tests PRIVATE envmap_oracles fmt::fmt GTest::gtest_main)
target_compile_definitions(oracle_tests PRIVATE
  ENVMAP_CLI="$<TARGET_FILE:envmap-conform>"
  ENVMAP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/oracle/data")
add_dependencies(oracle_tests envmap-conform)
gtest_discover_tests(oracle_tests PROPERTIES LABELS oracle)

# The sanitizer configuration's own check (ci/test --sanitize): driver libraries' leaks are
# named and suppressed, a leak planted in the suite's code fails, and every command ends with
# its own status on every driver. Built only with ENVMAP_SANITIZE.
add_executable(leak_probe leak_probe.cpp)
target_link_libraries(leak_probe PRIVATE envmap_drivers)

add_executable(sanitizer_tests leak_test.cpp)
target_link_libraries(sanitizer_tests PRIVATE envmap_test_paths fmt::fmt nlohmann_json::nlohmann_json
  GTest::gtest_main)
target_include_directories(sanitizer_tests PRIVATE ..)
# (The leak probe's path stays a definition: it compiles this one file again in a fresh clone.)
target_compile_definitions(sanitizer_tests PRIVATE ENVMAP_LEAK_PROBE="$<TARGET_FILE:leak_probe>")
add_dependencies(sanitizer_tests envmap-conform leak_probe)
gtest_discover_tests(sanitizer_tests PROPERTIES LABELS sanitizer)

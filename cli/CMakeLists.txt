add_subdirectory(report)

# The envmap-conform command line, built as build/envmap-conform.
add_executable(envmap-conform main.cpp input.cpp oracle_command.cpp probe_command.cpp bench_command.cpp
  run_command.cpp expectations.cpp baseline_command.cpp)
target_link_libraries(envmap-conform PRIVATE envmap_drivers envmap_results envmap_harness envmap_oracles CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json PkgConfig::RE2)
set_target_properties(envmap-conform PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(envmap-conform envmap-conform-report)  # run, compare and merge render with it

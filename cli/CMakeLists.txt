add_subdirectory(report)

# What the command line reads (input lines, expectations and flakes), a library of its own so
# that the fuzz targets (suites/fuzz/) test the same code.
add_library(envmap_cli_inputs STATIC input.cpp expectations.cpp readbacks.cpp exits.cpp)
target_include_directories(envmap_cli_inputs PUBLIC .)
target_link_libraries(envmap_cli_inputs PUBLIC envmap_drivers envmap_harness PkgConfig::RE2 CLI11::CLI11
  PRIVATE fmt::fmt)

# The envmap-conform command line, built as build/envmap-conform.
add_executable(envmap-conform main.cpp oracle_command.cpp probe_command.cpp bench_command.cpp
  run_command.cpp baseline_command.cpp judge_command.cpp scene_command.cpp scene_study.cpp
  map_command.cpp map_reader.cpp
  run/plan.cpp run/worker.cpp run/child.cpp run/supervisor.cpp)
target_include_directories(envmap-conform PRIVATE . run)
target_link_libraries(envmap-conform PRIVATE envmap_cli_inputs envmap_drivers envmap_results
  envmap_harness envmap_oracles CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
set_target_properties(envmap-conform PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(envmap-conform envmap-conform-report)  # run, compare and merge render with it
if(TARGET bare_lookup)
  add_dependencies(envmap-conform bare_lookup)  # bench's bare-program column
endif()

# Every case x stage of one driver as a GoogleTest test, for runners of GoogleTest programs.
add_executable(envmap-conform-gtest gtest_main.cpp)
target_link_libraries(envmap-conform-gtest PRIVATE envmap_results envmap_harness envmap_drivers
  GTest::gtest fmt::fmt)
set_target_properties(envmap-conform-gtest PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# envmap-conform-maps: the map files' program (OpenImageIO), run by `envmap-conform map`.
add_executable(envmap-conform-maps maps_main.cpp)
target_link_libraries(envmap-conform-maps PRIVATE envmap_maps envmap_cli_inputs CLI11::CLI11
  fmt::fmt)
set_target_properties(envmap-conform-maps PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_dependencies(envmap-conform envmap-conform-maps)

# GoogleTest suites, one executable per layer, discovered into ctest with a label per layer.
add_subdirectory(harness)

# The paths the tests run and read (test_paths.hpp), in one generated file: the other test
# objects' compile lines hold no path of the checkout, so the compiler cache serves any clone.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp CONTENT
"#include \"test_paths.hpp\"
namespace envmap::test::paths {
const char* const cli = \"$<TARGET_FILE:envmap-conform>\";
const char* const oracleTests = \"$<TARGET_FILE:oracle_tests>\";
const char* const goldens = \"${PROJECT_SOURCE_DIR}/goldens\";
const char* const testData = \"${CMAKE_CURRENT_SOURCE_DIR}/oracle/data\";
}  // namespace envmap::test::paths
")
add_library(envmap_test_paths STATIC ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp)
target_include_directories(envmap_test_paths PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Every suite's main (test_main.cpp): GoogleTest's, after asking for huge pages.
add_library(envmap_test_main OBJECT test_main.cpp)
target_link_libraries(envmap_test_main PUBLIC envmap_drivers GTest::gtest)

add_executable(oracle_tests
  oracle/cube_test.cpp
  oracle/vector_test.cpp
  oracle/acceptance_test.cpp
  oracle/cli_test.cpp
  oracle/harness_test.cpp
  oracle/fast_path_test.cpp
  oracle/fast_path_sampler_test.cpp
  oracle/fast_path_filter_test.cpp
  oracle/linear_test.cpp
  oracle/lod_test.cpp
  oracle/gather_test.cpp
  oracle/compare_test.cpp
  oracle/array_test.cpp
  oracle/format_test.cpp
  oracle/block_test.cpp
  oracle/wrap_test.cpp
  oracle/parameterization_test.cpp
  oracle/picture_layout_test.cpp
  oracle/colour_test.cpp
  oracle/scene_test.cpp
  oracle/scene_mip_test.cpp
  oracle/position_test.cpp
  oracle/outcome_test.cpp)
target_link_libraries(oracle_tests PRIVATE envmap_harness envmap_results envmap_test_paths
  fmt::fmt envmap_test_main)
target_include_directories(oracle_tests PRIVATE .)
add_dependencies(oracle_tests envmap-conform)
gtest_discover_tests(oracle_tests PROPERTIES LABELS oracle)

# Map files (OpenImageIO): a program of their own, so that only it loads OpenImageIO's plugins.
add_executable(map_tests oracle/map_file_test.cpp)
target_link_libraries(map_tests PRIVATE envmap_maps envmap_test_paths fmt::fmt PkgConfig::OIIO
  envmap_test_main)
target_include_directories(map_tests PRIVATE .)
add_dependencies(map_tests envmap-conform)
gtest_discover_tests(map_tests PROPERTIES LABELS oracle)

# The driver suites: the same TEST_P table, one executable (and ctest label) per driver:
# gl (gl-osmesa), egl (gl-egl: the first EGL device), gles (gles-egl: OpenGL ES 3.2 on it),
# vulkan (the first Vulkan device).
foreach(driver gl egl gles vulkan)
  set(name gl-osmesa)
  if(driver STREQUAL vulkan)
    set(name vulkan)
  elseif(driver STREQUAL egl)
    set(name gl-egl)
  elseif(driver STREQUAL gles)
    set(name gles-egl)
  endif()
  add_executable(${driver}_tests drivers/driver_test.cpp drivers/probe_cli_test.cpp
    drivers/hard_case_test.cpp drivers/scene_test.cpp drivers/render_test.cpp
    drivers/texgen_test.cpp)
  if(driver STREQUAL vulkan)
    target_sources(${driver}_tests PRIVATE drivers/vulkan_loader_test.cpp)
  endif()
  target_link_libraries(${driver}_tests PRIVATE envmap_drivers envmap_harness envmap_test_paths
    fmt::fmt nlohmann_json::nlohmann_json envmap_test_main)
  target_include_directories(${driver}_tests PRIVATE .)
  target_compile_definitions(${driver}_tests PRIVATE ENVMAP_DRIVERS="${name}")
  add_dependencies(${driver}_tests envmap-conform)
  gtest_discover_tests(${driver}_tests PROPERTIES LABELS ${driver} DISCOVERY_TIMEOUT 60)
endforeach()

# Throughput of the oracle kernels and of judging (Google Benchmark); not a ctest test.
add_executable(oracle_benchmark bench/oracle_benchmark.cpp)
target_link_libraries(oracle_benchmark PRIVATE envmap_harness benchmark::benchmark)

# The bare program `bench` measures the suite's driver path against: raw API, no harness.
if(TARGET envmap_gl_egl AND TARGET envmap_vulkan)
  # Its GLSL goes through the Vulkan backend's compiler (glsl_to_spirv.cpp, built once there).
  add_executable(bare_lookup bench/bare_lookup.cpp)
  target_include_directories(bare_lookup PRIVATE ${PROJECT_SOURCE_DIR}/drivers/vulkan)
  target_link_libraries(bare_lookup PRIVATE envmap_vulkan fmt::fmt PkgConfig::EGL Vulkan::Vulkan)
  target_compile_options(bare_lookup PRIVATE -Wno-missing-field-initializers)
  # Beside envmap-conform, whose `bench` runs it.
  set_target_properties(bare_lookup PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# The main job end to end: `run` on both drivers, its outputs, and the report in Chromium.
add_executable(report_tests report/run_test.cpp report/regression_mechanics_test.cpp
  report/trust_test.cpp report/hostile_input_test.cpp report/hostile_files_test.cpp report/hostile.cpp report/signals_test.cpp report/outputs_test.cpp)
target_link_libraries(report_tests PRIVATE envmap_test_paths fmt::fmt nlohmann_json::nlohmann_json
  envmap_test_main)
target_include_directories(report_tests PRIVATE .)
add_dependencies(report_tests envmap-conform envmap-conform-gtest oracle_tests)
# The hostile tests' seeds (a small real run and scene study) are made once, by HostileSeeds, as a
# ctest fixture every other report test reads from, instead of once per test process.
set(hostile_seeds ENVIRONMENT ENVMAP_HOSTILE_SEEDS=${CMAKE_CURRENT_BINARY_DIR}/hostile-seeds)
gtest_discover_tests(report_tests TEST_FILTER "HostileSeeds.*"
  PROPERTIES LABELS report FIXTURES_SETUP hostile_seeds ${hostile_seeds})
gtest_discover_tests(report_tests TEST_FILTER "-HostileSeeds.*"
  PROPERTIES LABELS report FIXTURES_REQUIRED hostile_seeds ${hostile_seeds})

# Suites that run envmap-conform on this machine's drivers, with the committed goldens.
function(envmap_driver_cli_suite name label source cost)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE envmap_drivers envmap_test_paths fmt::fmt
    nlohmann_json::nlohmann_json envmap_test_main)
  target_include_directories(${name} PRIVATE .)
  add_dependencies(${name} envmap-conform)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} COST ${cost})
endfunction()
# This machine's drivers against the committed goldens. The last argument is each test's rough
# seconds (ctest's COST): the longest start first, so that none is left running alone at the end.
envmap_driver_cli_suite(regression_tests regression regression/golden_test.cpp 15)
# Every probe x stage on every Vulkan device under the Khronos validation layer.
envmap_driver_cli_suite(validation_tests validation validation/validation_test.cpp 5)

# libFuzzer targets: only with clang in the sanitizer configuration (ci/test --sanitize).
if(ENVMAP_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_subdirectory(fuzz)
endif()
# The sanitizer configuration's leak check: only there.
if(ENVMAP_SANITIZE)
  add_subdirectory(sanitizer)
endif()

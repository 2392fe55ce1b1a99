# Results (results.json, JUnit, baselines and comparisons) for the command line, and the
# report renderer, its own program: report.html with PLplot charts and OpenImageIO heat maps.
add_library(envmap_results STATIC results.cpp json_io.cpp disk.cpp outcome.cpp case_run.cpp junit.cpp compare.cpp
  render.cpp)
target_include_directories(envmap_results PUBLIC .)
target_link_libraries(envmap_results PUBLIC envmap_harness nlohmann_json::nlohmann_json PRIVATE fmt::fmt)

add_executable(envmap-conform-report render_main.cpp html.cpp first_screen.cpp charts.cpp heat.cpp)
target_link_libraries(envmap-conform-report PRIVATE envmap_results fmt::fmt PkgConfig::PLPLOT PkgConfig::OIIO)
set_target_properties(envmap-conform-report PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

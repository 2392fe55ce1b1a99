# The report: results.json, junit.xml and report.html with PLplot charts and OpenImageIO heat
# maps.
add_library(envmap_report STATIC results.cpp junit.cpp charts.cpp heat.cpp html.cpp)
target_include_directories(envmap_report PUBLIC .)
target_link_libraries(envmap_report PUBLIC envmap_harness nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt PkgConfig::PLPLOT PkgConfig::OIIO)

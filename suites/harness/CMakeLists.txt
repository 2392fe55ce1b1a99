# The harness: case generators and the judging of readbacks, shared by the suites and the CLI.
add_library(envmap_harness STATIC generators.cpp judge.cpp)
target_include_directories(envmap_harness PUBLIC .)
target_link_libraries(envmap_harness PUBLIC envmap_driver_core envmap_oracles PRIVATE fmt::fmt)

# The harness: case generators and the judging of readbacks, shared by the suites and the CLI.
add_library(envmap_harness STATIC generators.cpp judge.cpp judge_options.cpp probe_judges.cpp quick_blocks.cpp map_judge.cpp lod_query_judge.cpp mip_judge.cpp mip_cases.cpp
  array_judge.cpp array_cases.cpp block_judge.cpp format_cases.cpp gather_judge.cpp gather_cases.cpp compare_judge.cpp compare_cases.cpp wrap_cases.cpp upload_cases.cpp render_cases.cpp texgen_cases.cpp stream.cpp cases.cpp hard_cases.cpp hard_inputs.cpp
  methods.cpp scenes.cpp scene_levels.cpp scene_setups.cpp scene_viewer.cpp cube_picture.cpp)
target_include_directories(envmap_harness PUBLIC .)
target_link_libraries(envmap_harness PUBLIC envmap_driver_core envmap_oracles Threads::Threads PRIVATE fmt::fmt)
# Generation is written for the vectorizer, like the oracle's batch kernels.
set_source_files_properties(generators.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)

# Map files (OpenImageIO), a library of their own: only the programs that read or write maps
# load OpenImageIO and what its plugins pull in (envmap-conform-maps, the tests).
add_library(envmap_maps STATIC map_file.cpp map_check.cpp map_content.cpp)
target_link_libraries(envmap_maps PUBLIC envmap_harness PRIVATE fmt::fmt PkgConfig::OIIO)

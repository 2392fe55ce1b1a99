# libFuzzer targets, in the sanitizer configuration with clang: the input-line parser, the
# expectations and flakes loader, the results and baseline readers, judge's CSV reader and
# scene's options. Each ctest (label fuzz) fuzzes for ENVMAP_FUZZ_SECONDS from its committed
# seeds (corpus/<target>/, written by hand) and from what earlier fuzzing found (found/<target>
# .tar.gz, libFuzzer's -merge=1 of its finds: the fewest inputs that keep every feature), so a
# run starts where the earlier ones reached instead of finding it again: 10 s from there
# reaches more coverage than 20 s from the seeds did. What a run finds goes to a scratch
# folder in the build tree, never into the committed files. To keep a run's finds:
#   fuzz_<target> -merge=1 NEW <scratch folder> && tar -czf found/<target>.tar.gz -C NEW .
set(ENVMAP_FUZZ_SECONDS 10 CACHE STRING "seconds each fuzz test runs")
foreach(target input_lines expectations results baseline readbacks scene_options)
  add_executable(fuzz_${target} ${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${target} PRIVATE envmap_cli_inputs envmap_results
    nlohmann_json::nlohmann_json CLI11::CLI11 fmt::fmt)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/found_${target})
  add_test(NAME fuzz.${target}
    COMMAND sh -c "mkdir -p '${scratch}' && \
tar -xzf '${CMAKE_CURRENT_SOURCE_DIR}/found/${target}.tar.gz' -C '${scratch}' && \
exec '$<TARGET_FILE:fuzz_${target}>' \
-max_total_time=${ENVMAP_FUZZ_SECONDS} -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
-print_final_stats=1 '${scratch}' '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}'")
  # COST: ctest starts the longest tests first, so that none is left running alone at the end.
  set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz COST ${ENVMAP_FUZZ_SECONDS})
endforeach()

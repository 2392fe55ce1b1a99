# The GPU-free oracle library: exact references and precision-aware acceptance sets.
add_library(envmap_oracles STATIC
  src/batch.cpp
  src/batch_filter.cpp
  src/batch_mip.cpp
  src/batch_depth.cpp
  src/block.cpp
  src/cube.cpp
  src/linear.cpp
  src/gather.cpp
  src/colour.cpp
  src/compare.cpp
  src/lod.cpp
  src/picture_layout.cpp
  src/materials.cpp
  src/parameterization.cpp
  src/scene.cpp
  src/scene_quad.cpp
  src/vector_acceptance.cpp
  src/verdict.cpp
  src/wrap.cpp)
target_include_directories(envmap_oracles PUBLIC include)
target_link_libraries(envmap_oracles PUBLIC glm::glm)
# The batch kernels are written for the vectorizer: without trapping math it may turn
# comparisons into selects (results are the same; the suite reads no floating-point flags).
# Without contraction, their AVX-512 build (which has fused multiply-adds) computes the same
# doubles as the AVX2 and baseline builds (batch_kernel.hpp).
set_source_files_properties(src/batch.cpp src/batch_filter.cpp src/batch_mip.cpp src/batch_depth.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off")

# The GPU-free oracle library: exact references and precision-aware acceptance sets.
add_library(envmap_oracles STATIC
  src/cube.cpp
  src/materials.cpp
  src/vector_acceptance.cpp
  src/verdict.cpp)
target_include_directories(envmap_oracles PUBLIC include)
target_link_libraries(envmap_oracles PUBLIC glm::glm)

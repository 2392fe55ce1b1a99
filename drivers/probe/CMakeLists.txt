# The probe vocabulary, the layer between the oracles and the drivers: probe kinds, methods,
# stages, formats, layouts and their names (probe.hpp, texel_format.hpp, one table row a kind and
# a method), and the cubes the probes upload, their texel ids, packed formats and compressed
# blocks encoded here, apart from the oracle's decoding, so that a mistake in either shows as a
# failure instead of cancelling out. It knows the oracles' types (faces, texels, compare
# functions, parameterizations), nothing of drivers.
add_library(envmap_probe STATIC src/probe.cpp src/probe_formats.cpp src/probe_images.cpp
  src/blocks.cpp)
target_include_directories(envmap_probe PUBLIC include)
target_link_libraries(envmap_probe PUBLIC envmap_oracles PRIVATE fmt::fmt)

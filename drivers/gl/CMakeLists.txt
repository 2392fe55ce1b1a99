# The GL backend shared by the context providers (gl_osmesa/, gl_egl/): OpenGL 4.5 core,
# its functions loaded from the provider's library (gl_functions.hpp).
add_library(envmap_gl STATIC gl_driver.cpp gl_cubes.cpp gl_texgen.cpp)
target_include_directories(envmap_gl PUBLIC .)
target_link_libraries(envmap_gl PUBLIC envmap_driver_core PRIVATE fmt::fmt)

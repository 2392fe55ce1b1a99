# OpenGL 4.5 core through OSMesa (llvmpipe), rendering into an FBO: no window.
add_library(envmap_gl_osmesa STATIC osmesa_context.cpp)
target_link_libraries(envmap_gl_osmesa PUBLIC envmap_gl PRIVATE fmt::fmt PkgConfig::OSMESA)
target_include_directories(envmap_gl_osmesa PRIVATE ../src)

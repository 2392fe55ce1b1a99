# OpenGL 4.5 core through EGL, headless (device platform, else surfaceless): no window, no
# config, no surface. The same GL backend as gl-osmesa (drivers/gl/).
add_library(envmap_gl_egl STATIC egl_context.cpp)
target_link_libraries(envmap_gl_egl PUBLIC envmap_gl PRIVATE fmt::fmt PkgConfig::EGL)
target_include_directories(envmap_gl_egl PRIVATE ../src)

# Drivers: the shared core (probe layouts, cube maps, shader sources), one library per backend
# (built only when its dependency is found), and the factory that knows them all.

# drivers/shaders/*.glsl, embedded as C strings; editing one re-runs the configure step.
set(ENVMAP_SHADERS probe.glsl fullscreen.vert.glsl probe.frag.glsl probe.comp.glsl)
set(embedded "namespace envmap {\n")
foreach(shader ${ENVMAP_SHADERS})
  file(READ shaders/${shader} text)
  string(MAKE_C_IDENTIFIER ${shader} id)
  string(APPEND embedded "extern const char* const ${id} = R\"glsl(${text})glsl\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS shaders/${shader})
endforeach()
string(APPEND embedded "}  // namespace envmap\n")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shader_text.cpp CONTENT "${embedded}" @ONLY)

add_library(envmap_driver_core STATIC src/probe.cpp src/driver_core.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shader_text.cpp)
target_include_directories(envmap_driver_core PUBLIC include)
target_link_libraries(envmap_driver_core PUBLIC envmap_oracles PRIVATE fmt::fmt)

add_library(envmap_drivers STATIC src/driver.cpp)
target_link_libraries(envmap_drivers PUBLIC envmap_driver_core PRIVATE fmt::fmt)

if(OSMESA_FOUND OR EGL_FOUND)
  add_subdirectory(gl)
endif()
if(OSMESA_FOUND)
  add_subdirectory(gl_osmesa)
  target_link_libraries(envmap_drivers PRIVATE envmap_gl_osmesa)
  target_compile_definitions(envmap_drivers PRIVATE ENVMAP_HAVE_GL_OSMESA)
else()
  message(STATUS "gl-osmesa driver: not built (pkg-config osmesa not found)")
endif()

if(EGL_FOUND)
  add_subdirectory(gl_egl)
  target_link_libraries(envmap_drivers PRIVATE envmap_gl_egl)
  target_compile_definitions(envmap_drivers PRIVATE ENVMAP_HAVE_GL_EGL)
else()
  message(STATUS "gl-egl driver: not built (pkg-config egl not found)")
endif()

if(Vulkan_FOUND AND glslang_FOUND)
  add_subdirectory(vulkan)
  target_link_libraries(envmap_drivers PRIVATE envmap_vulkan)
  target_compile_definitions(envmap_drivers PRIVATE ENVMAP_HAVE_VULKAN)
else()
  message(STATUS "vulkan driver: not built (needs the Vulkan loader and glslang)")
endif()

# Drivers: the probe vocabulary (probe/, the layer below them), the shared core (the driver
# interface's support policy and chunking, shader sources), one library per backend
# (built only when its dependency is found), and the factory that knows them all.

# drivers/shaders/*.glsl, embedded as C strings; editing one re-runs the configure step.
set(ENVMAP_SHADERS probe.glsl fullscreen.vert.glsl probe.frag.glsl probe.comp.glsl
  scene.vert.glsl scene.frag.glsl render.vert.glsl render.geom.glsl render.frag.glsl)
set(embedded "namespace envmap {\n")
foreach(shader ${ENVMAP_SHADERS})
  file(READ shaders/${shader} text)
  string(MAKE_C_IDENTIFIER ${shader} id)
  string(APPEND embedded "extern const char* const ${id} = R\"glsl(${text})glsl\";\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS shaders/${shader})
endforeach()
string(APPEND embedded "}  // namespace envmap\n")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shader_text.cpp CONTENT "${embedded}" @ONLY)

add_subdirectory(probe)

add_library(envmap_driver_core STATIC src/driver_core.cpp ${CMAKE_CURRENT_BINARY_DIR}/shader_text.cpp)
target_include_directories(envmap_driver_core PUBLIC include)
target_link_libraries(envmap_driver_core PUBLIC envmap_probe PRIVATE fmt::fmt)

add_library(envmap_drivers STATIC src/driver.cpp src/huge_pages.cpp)
target_link_libraries(envmap_drivers PUBLIC envmap_driver_core PRIVATE fmt::fmt)

if(OSMESA_FOUND OR EGL_FOUND)
  add_subdirectory(gl)
endif()
# A backend in subfolder `dir`, library `lib`, known to the factory by ENVMAP_HAVE_<define>,
# built when `found` is true; else a line says why not.
function(envmap_backend found dir lib define why)
  if(${found})
    add_subdirectory(${dir})
    target_link_libraries(envmap_drivers PRIVATE ${lib})
    target_compile_definitions(envmap_drivers PRIVATE ENVMAP_HAVE_${define})
  else()
    message(STATUS "${why}")
  endif()
endfunction()
set(ENVMAP_VULKAN_FOUND OFF)
if(Vulkan_FOUND AND glslang_FOUND)
  set(ENVMAP_VULKAN_FOUND ON)
endif()
envmap_backend(OSMESA_FOUND gl_osmesa envmap_gl_osmesa GL_OSMESA
  "gl-osmesa driver: not built (pkg-config osmesa not found)")
envmap_backend(EGL_FOUND gl_egl envmap_gl_egl GL_EGL
  "gl-egl and gles-egl drivers: not built (pkg-config egl not found)")
envmap_backend(ENVMAP_VULKAN_FOUND vulkan envmap_vulkan VULKAN
  "vulkan driver: not built (needs the Vulkan loader and glslang)")

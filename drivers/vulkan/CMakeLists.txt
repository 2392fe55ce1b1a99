# Any Vulkan ICD through the loader (lavapipe here); GLSL compiled to SPIR-V at run time.
add_library(envmap_vulkan STATIC vulkan_driver.cpp vulkan_runs.cpp vulkan_cubes.cpp vulkan_devices.cpp glsl_to_spirv.cpp)
target_link_libraries(envmap_vulkan PUBLIC envmap_driver_core PRIVATE fmt::fmt Vulkan::Vulkan
  glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits)
target_include_directories(envmap_vulkan PRIVATE ../src)
target_compile_options(envmap_vulkan PRIVATE -Wno-missing-field-initializers)  # Vk structs: {sType} then fields
# glslang is built without RTTI: UBSan's vptr check cannot see its classes' types.
if(ENVMAP_SANITIZE)
  set_source_files_properties(glsl_to_spirv.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()

// GLSL 4.50 to SPIR-V with the glslang library, at run time, so probe variants can be
// generated. Vulkan GLSL (GL_KHR_vulkan_glsl): the VULKAN macro is defined.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace envmap {

enum class GlslStage { Vertex, Fragment, Compute };

// SPIR-V 1.0 words, or DriverError with glslang's log.
std::vector<uint32_t> glslToSpirv(const std::string& source, GlslStage stage);

}  // namespace envmap

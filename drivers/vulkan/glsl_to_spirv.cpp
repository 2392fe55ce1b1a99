#include "glsl_to_spirv.hpp"

#include <mutex>

#include <fmt/format.h>
#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>

#include "envmap/driver.hpp"

namespace envmap {

std::vector<uint32_t> glslToSpirv(const std::string& source, GlslStage stage) {
  static std::once_flag init;
  std::call_once(init, [] { glslang::InitializeProcess(); });
  const EShLanguage lang = stage == GlslStage::Vertex     ? EShLangVertex
                           : stage == GlslStage::Fragment ? EShLangFragment
                                                          : EShLangCompute;
  glslang::TShader shader(lang);
  const char* text = source.c_str();
  shader.setStrings(&text, 1);
  shader.setEnvInput(glslang::EShSourceGlsl, lang, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_0);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_0);
  const auto messages = EShMessages(EShMsgSpvRules | EShMsgVulkanRules);
  if (!shader.parse(GetDefaultResources(), 450, false, messages))
    throw DriverError(fmt::format("GLSL compile failed: {}", shader.getInfoLog()));
  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(messages))
    throw DriverError(fmt::format("GLSL link failed: {}", program.getInfoLog()));
  std::vector<uint32_t> spirv;
  glslang::GlslangToSpv(*program.getIntermediate(lang), spirv);
  return spirv;
}

}  // namespace envmap

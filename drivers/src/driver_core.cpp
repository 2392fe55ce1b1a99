#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "envmap/driver.hpp"
#include "envmap/layer.hpp"

namespace envmap {

// Generated from drivers/shaders/*.glsl at configure time (drivers/CMakeLists.txt).
extern const char* const probe_glsl;
extern const char* const fullscreen_vert_glsl;
extern const char* const probe_frag_glsl;
extern const char* const probe_comp_glsl;
extern const char* const scene_vert_glsl;
extern const char* const scene_frag_glsl;
extern const char* const render_vert_glsl;
extern const char* const render_geom_glsl;
extern const char* const render_frag_glsl;

DriverTimings Driver::run(const ProbeSetup& setup, std::span<const glm::vec4> inputs,
                          std::span<glm::vec4> outputs) {
  const size_t in = inputVec4s(setup.kind), out = outputVec4s(setup.kind);
  const size_t samples = inputs.size() / in;
  if (inputs.size() != samples * in || outputs.size() != samples * out)
    throw DriverError("run: inputs and outputs do not match the probe's layout");
  const auto start = std::chrono::steady_clock::now();
  prepare(setup, uint32_t(std::min<size_t>(samples, kChunkSamples)));
  DriverTimings t;
  t.setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (size_t first = 0; first < samples; first += kChunkSamples) {
    const uint32_t n = uint32_t(std::min<size_t>(kChunkSamples, samples - first));
    runChunk(setup, n, inputs.subspan(first * in, n * in), outputs.subspan(first * out, n * out),
             t);
  }
  return t;
}

std::optional<std::string> Driver::unsupported(const ProbeSetup& setup) const {
  if (setup.faceSize < 1 || setup.faceSize > caps_.maxCubeSize)
    return fmt::format("face size {} outside 1..{}", setup.faceSize, caps_.maxCubeSize);
  if (auto why = unsupportedMethod(setup)) return why;
  if (fixedFunction(setup.method) && caps_.noTexgen) return caps_.noTexgen;
  if (const auto& why = caps_.noFormat[int(setup.format)]) return why;
  if (setup.method == Method::Float16 && caps_.noFloat16) return caps_.noFloat16;
  if (const auto& why = caps_.noUpload[int(setup.upload)]) return why;
  if (const auto& why = caps_.noRender[int(setup.render)]; why && setup.kind == ProbeKind::Render)
    return why;
  if (setup.content && (!kindTakes(setup.kind, kTakesPicture) || setup.cubeLayers > 0 ||
                        setup.content->size != setup.faceSize ||
                        setup.content->levels != (mipmapped(setup.kind) ? setup.mip.levels : 1) ||
                        !packsColours(setup.format)))
    return fmt::format(
        "a picture's colours are uploaded only to a lookup, linear or mip cube of their size "
        "(a mip cube: with every level) in rgba32f, rgba16f, rgba8 or rgb10a2, not {} {} {}",
        probeName(setup.kind), setup.faceSize, formatName(setup.format));
  if (setup.cubeLayers > 0 && caps_.noCubeArray) return caps_.noCubeArray;
  if (setup.cubeLayers > 0 && int64_t(kFaceCount) * setup.cubeLayers > caps_.maxArrayLayers)
    return fmt::format("{} cubes are {} layer-faces, beyond {} {}", setup.cubeLayers,
                       kFaceCount * setup.cubeLayers, caps_.maxArrayLayersName,
                       caps_.maxArrayLayers);
  if (setup.method == Method::Mediump && caps_.noMediump) return caps_.noMediump;
  if (const auto map = parameterizationOf(setup.method))
    if (const MapLayout m = mapLayout(*map, setup.faceSize);
        std::max(m.width, m.height) > caps_.max2dSize)
      return fmt::format("a {} x {} image is beyond {} {}", m.width, m.height, caps_.max2dName,
                         caps_.max2dSize);
  if (mipmapped(setup.kind)) {
    if (setup.mip.bias != 0.0f && caps_.noSamplerLodBias) return caps_.noSamplerLodBias;
    if (!(std::fabs(setup.mip.bias) <= caps_.maxLodBias))
      return fmt::format("a sampler LOD bias of {} is beyond {} {}", setup.mip.bias,
                         caps_.maxLodBiasName, caps_.maxLodBias);
    if (setup.method == Method::QueryLod && caps_.noQueryLod) return caps_.noQueryLod;
  }
  if (!seamlessMatters(setup)) return std::nullopt;
  if (filtersLinear(setup) && setup.format == TexelFormat::Rgba32f && caps_.noLinearFloat)
    return caps_.noLinearFloat;
  if (const auto& why = caps_.noLinearFormat[int(setup.format)]; filtersLinear(setup) && why)
    return why;
  if (!setup.seamless && caps_.noNonSeamless) return caps_.noNonSeamless;
  return std::nullopt;
}

std::optional<std::string> Driver::unsupportedScene(const SceneDraw& draw) const {
  const int w = int(kTargetWidth);
  if (draw.width < 1 || draw.width > w || draw.height < 1 || draw.height > w)
    return fmt::format("a {} x {} frame is outside 1..{} each way", draw.width, draw.height, w);
  if (draw.lookup.stage != Stage::Fragment)
    return std::string("a scene samples its cube map in the fragment stage");
  if (!kindTakes(draw.lookup.kind, kTakesScene))
    return fmt::format("a scene samples the lookup, linear, faces or mip cube, not {}",
                       probeName(draw.lookup.kind));
  if (draw.lookup.method != Method::Builtin)
    return std::string("a scene samples its cube map with the builtin texture()");
  if (auto why = unsupported(draw.lookup)) return why;
  return sceneUnsupported();
}

DriverTimings Driver::renderScene(const SceneDraw& draw, std::span<glm::vec4> pixels) {
  if (auto why = unsupportedScene(draw)) throw DriverError("scene: " + *why);
  if (pixels.size() != size_t(draw.width) * draw.height * 2 || draw.vertices.size() % 6 != 0 ||
      draw.vertices.size() / 2 > kChunkSamples)
    throw DriverError("renderScene: the pixels or the vertices do not match the draw");
  std::vector<glm::vec4> buffer;
  buffer.reserve(kSceneHeaderVec4s + draw.vertices.size());
  for (const glm::mat4* m : {&draw.modelView, &draw.projection})
    for (int c = 0; c < 4; ++c) buffer.push_back((*m)[c]);
  buffer.push_back({draw.eta, 0.0f, 0.0f, 0.0f});
  buffer.insert(buffer.end(), draw.vertices.begin(), draw.vertices.end());
  const auto start = std::chrono::steady_clock::now();
  // The render targets hold at least `height` rows of kTargetWidth.
  prepare(draw.lookup, uint32_t(draw.height) * kTargetWidth);
  DriverTimings t;
  t.setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  drawScene(draw, buffer, pixels, t);
  return t;
}

uint32_t targetRows(uint32_t samples) {
  uint32_t rows = 1;
  while (rows * kTargetWidth < samples) rows *= 2;
  return rows;
}

std::optional<std::string> unsupportedMethod(const ProbeSetup& setup) {
  if (!methodApplies(setup.kind, setup.method))
    return fmt::format("{} is not a way of writing {}", methodName(setup.method),
                       probeName(setup.kind));
  if (compares(setup.kind) != isDepthFormat(setup.format))
    return compares(setup.kind)
               ? fmt::format("{} samples a depth cube: d32f or d16, not {}", probeName(setup.kind),
                             formatName(setup.format))
               : fmt::format("{} is a depth format: the compare probes' alone, not {}'s",
                             formatName(setup.format), probeName(setup.kind));
  const bool wideInteger =
      setup.format == TexelFormat::Rgba32ui || setup.format == TexelFormat::Rgba32i;
  if (setup.format != TexelFormat::Rgba32f && !compares(setup.kind)) {
    const bool linear = setup.kind == ProbeKind::Linear;
    const bool pictureChain = mipmapped(setup.kind) && setup.content && setup.content->colours;
    if ((!kindTakes(setup.kind, kTakesFormats) &&
         !(setup.kind == ProbeKind::Gather && wideInteger) && !pictureChain) ||
        parameterizationOf(setup.method))
      return fmt::format(
          "only the cube lookup, linear (and gather, of rgba32ui or rgba32i; a mip chain of a "
          "picture's colours) take a texel format other than rgba32f, not {}",
          probeName(setup.kind));
    if (linear && isIntegerFormat(setup.format))
      return fmt::format(
          "{} is an integer format: integer textures do not filter (GL 4.6 §8.17 makes LINEAR "
          "of one incomplete; Vulkan offers no SAMPLED_IMAGE_FILTER_LINEAR for them)",
          formatName(setup.format));

    if (setup.format > TexelFormat::D16 && setup.method == Method::ManualFace)
      return fmt::format(
          "manual-face samples the cube's layers as RGBA32F, RGBA16F, RGB10A2 or "
          "RGBA8, not {}",
          formatName(setup.format));
    if (isCompressedFormat(setup.format) && setup.faceSize % 4 != 0)
      return fmt::format("{} faces are whole 4 x 4 blocks: a multiple of 4, not {}",
                         formatName(setup.format), setup.faceSize);
    if (setup.faceSize > formatMaxSize(setup.format))
      return fmt::format("{} holds texel ids of faces up to {}, not {}", formatName(setup.format),
                         formatMaxSize(setup.format), setup.faceSize);
  }
  if (fixedFunction(setup.method)) {
    if (setup.stage == Stage::Compute)
      return std::string(
          "texture coordinate generation is fixed-function vertex processing: no compute stage");
    if (setup.format != TexelFormat::Rgba32f || setup.cubeLayers ||
        setup.wrap != Wrap::ClampToEdge || setup.upload != Upload::Storage || setup.content)
      return std::string("texgen samples the RGBA32F texel-id cube as it is, nothing else");
  }
  if (setup.method == Method::Lod && setup.stage == Stage::Compute && !mipmapped(setup.kind))
    return std::string(
        "compute shaders have no implicit derivatives: textureLod is their only form");
  if (implicitDerivatives(setup.kind, setup.method) && setup.stage == Stage::Compute)
    return fmt::format("compute shaders have no implicit derivatives: {} chooses no level there",
                       setup.method == Method::QueryLod ? "textureQueryLod"
                       : setup.method == Method::Bias   ? "texture() with a bias"
                                                        : "texture()");
  if (setup.wrap != Wrap::ClampToEdge) {
    if (!kindTakes(setup.kind, kTakesWrap) ||
        (setup.method != Method::Builtin && setup.method != Method::Lod))
      return std::string(
          "wrap modes are set on the cube's sampler: lookup and linear, sampling "
          "the cube");
  }
  if (setup.cubeLayers != 0) {
    if (!kindTakes(setup.kind, kTakesArray) ||
        (setup.format != TexelFormat::Rgba32f && !compares(setup.kind)) ||
        (!mipmapped(setup.kind) && setup.method != Method::Builtin && setup.method != Method::Lod &&
         setup.method != Method::BlueAlpha && setup.method != Method::Gather))
      return std::string(
          "cube map arrays are sampled by lookup, linear, gather (builtin, lod, blue-alpha; "
          "RGBA32F), the compare probes (builtin, gather) and mip (RGBA32F)");
    if (compares(setup.kind) || mipmapped(setup.kind)) {  // the case's layer coordinate
      const LayerRange l = selectLayers(setup.arrayLayer, std::max(1, setup.cubeLayers));
      if (l.lo != l.hi)
        return fmt::format("a {} cube array's layer coordinate selects one layer, not {}",
                           compares(setup.kind) ? "shadow" : "mipmapped", setup.arrayLayer);
      if (compares(setup.kind) && setup.stage == Stage::Compute && setup.method != Method::Gather)
        return std::string(
            "GLSL has no textureLod or textureGrad of samplerCubeArrayShadow (EXT_texture_"
            "shadow_lod adds them) and compute shaders no implicit derivatives");
    }
    if (setup.cubeLayers < 0 || setup.cubeLayers > maxCubeLayers(setup.kind, setup.faceSize))
      return fmt::format("a cube map array of {} x {} faces holds 1 .. {} cubes here, not {}",
                         setup.faceSize, setup.faceSize, maxCubeLayers(setup.kind, setup.faceSize),
                         setup.cubeLayers);
    // A border texel (0, 0, 0, 0) names no layer (cubeArrayTexels' alpha 1 + l).
    if (setup.wrap == Wrap::ClampToBorder)
      return std::string("CLAMP_TO_BORDER is judged on plain cubes: its border names no layer");
  }
  if (setup.kind == ProbeKind::Render && setup.upload != Upload::Storage)
    return std::string("the render probe draws its cube: it uploads none");
  if (setup.kind != ProbeKind::Render && (setup.cameras || setup.render != RenderPath::PerFace))
    return std::string("cameras and render paths are the render probe's");
  if (setup.upload != Upload::Storage &&
      (setup.cubeLayers != 0 || isCompressedFormat(setup.format) ||
       parameterizationOf(setup.method)))
    return fmt::format(
        "the {} upload is a plain cube's: not a cube map array's, a compressed cube's or a 2D "
        "map's",
        uploadName(setup.upload));
  if (compares(setup.kind) && setup.faceSize > kCompareMaxSize)
    return fmt::format("the compare cube's depths differ texel to texel for faces up to {}, not {}",
                       kCompareMaxSize, setup.faceSize);
  if (setup.kind == ProbeKind::Gather && setup.faceSize > kGatherMaxSize)
    return fmt::format("the gather cube's packed ids are exact for faces up to {}, not {}",
                       kGatherMaxSize, setup.faceSize);
  if (mipmapped(setup.kind)) {
    const MipChain& m = setup.mip;
    if (m.levels < 1 || m.levels > fullChain(setup.faceSize) || m.base < 0 || m.base > m.top())
      return fmt::format("levels {}, base {}, max {} are no mip chain of a {} x {} face", m.levels,
                         m.base, m.max, setup.faceSize, setup.faceSize);
    if (!(m.minLod <= m.maxLod))
      return fmt::format("min LOD {} is above max LOD {}: the spec leaves that undefined", m.minLod,
                         m.maxLod);
  }
  return std::nullopt;
}

namespace {
// GLSL 4.50, or GLSL ES 3.20 with highp defaults (probeShaderSource says why).
const char* versionLines(bool es) {
  return es ? "#version 320 es\nprecision highp float;\nprecision highp int;\n"
              "precision highp samplerCube;\nprecision highp sampler2DArray;\n"
              "precision highp samplerCubeShadow;\nprecision highp samplerCubeArray;\n"
              "precision highp samplerCubeArrayShadow;\nprecision highp usamplerCube;\n"
              "precision highp isamplerCube;\n"
            : "#version 450\n";
}
// The method's define in probe.glsl: METHOD_ and its name in capitals, '-' as '_' ("seed-
// precise": METHOD_SEED_PRECISE). texgen-*: drawn without a shader (gl_texgen.hpp); their probe
// shader is the lookup's.
std::string methodDefine(Method m) {
  std::string define = "METHOD_";
  for (const char c : methodName(m))
    define += c == '-' ? '_' : char(std::toupper(static_cast<unsigned char>(c)));
  return define;
}

}  // namespace

std::string probeShaderSource(const ProbeSetup& setup, bool vertex, bool es) {
  const char* version = versionLines(es);
  if (vertex) return std::string(version) + fullscreen_vert_glsl;
  static constexpr const char* kSamplers[] = {"", "#define CUBE_ARRAY\n", "#define SAMPLER_UINT\n",
                                              "#define SAMPLER_INT\n"};
  const bool fragment = setup.stage == Stage::Fragment;
  return fmt::format("{}#define {}\n#define {}\n#define {}\n#define OUT_VEC4S {}\n{}{}\n{}",
                     version, probeKindRow(setup.kind).shaderDefine, methodDefine(setup.method),
                     fragment ? "STAGE_FRAGMENT" : "STAGE_COMPUTE", outputVec4s(setup.kind),
                     kSamplers[int(samplerType(setup))], probe_glsl,
                     fragment ? probe_frag_glsl : probe_comp_glsl);
}

std::string renderShaderSource(RenderStage stage, bool layered, bool multiview, bool es) {
  if (stage == RenderStage::Geometry) return std::string(versionLines(es)) + render_geom_glsl;
  if (stage == RenderStage::Fragment) return std::string(versionLines(es)) + render_frag_glsl;
  return fmt::format("{}{}{}{}", versionLines(es), layered ? "#define LAYERED\n" : "",
                     multiview ? "#define MULTIVIEW\n" : "", render_vert_glsl);
}

std::string sceneShaderSource(const SceneDraw& draw, bool vertex, bool es) {
  return fmt::format("{}#define {}\n#define {}\n{}", versionLines(es),
                     draw.perVertex ? "PER_VERTEX" : "PER_FRAGMENT",
                     draw.refract ? "REFRACT" : "REFLECT",
                     vertex ? scene_vert_glsl : scene_frag_glsl);
}

}  // namespace envmap

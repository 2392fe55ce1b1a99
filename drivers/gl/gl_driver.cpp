// The GL backend: OpenGL 4.5 core, or OpenGL ES 3.2, on a context from any provider
// (gl_context.hpp). It renders into its own FBO of RGBA32F textures (fragment stage) or writes
// an SSBO (compute stage, GL 4.3 / ES 3.1). Where ES differs, the code says so and cites it.
#include <algorithm>
#include <bit>
#include <chrono>
#include <cstring>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "gl_context.hpp"
#include "gl_functions.hpp"
#include "gl_texgen.hpp"

namespace envmap {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

class GlDriver final : public Driver, private GlFunctions {
 public:
  GlDriver(std::unique_ptr<GlContext> context, std::string name)
      : context_(std::move(context)), es_(context_->es()) {
    context_->makeCurrent();
    if (const std::string missing = load([&](const char* f) { return context_->proc(f); });
        !missing.empty())
      throw DriverError(fmt::format("{} has no {}", context_->platform(), missing));
    auto str = [&](GLenum e) {
      const auto* s = reinterpret_cast<const char*>(glGetString(e));
      return std::string(s ? s : "");
    };
    // "4.5 (Core Profile) Mesa 22.3.6", "OpenGL ES 3.2 Mesa 22.3.6"
    std::string version = str(GL_VERSION);
    if (es_ && version.rfind("OpenGL ES ", 0) == 0) version = version.substr(10);
    const auto mesa = version.find("Mesa");
    id_ = {std::move(name),
           (es_ ? "OpenGL ES " : "OpenGL ") + version.substr(0, version.find(' ')) +
               (es_ ? "" : " core"),
           str(GL_RENDERER), mesa == std::string::npos ? version : version.substr(mesa), 0};
    // ES 3.2 §8.17 (texture completeness): RGBA32F is not filterable without this extension.
    linearFloat_ = !es_ || hasExtension("GL_OES_texture_float_linear");
    glGetIntegerv(GL_MAX_CUBE_MAP_TEXTURE_SIZE, &caps_.maxCubeSize);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &caps_.max2dSize);
    caps_.max2dName = "GL_MAX_TEXTURE_SIZE";
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &caps_.maxArrayLayers);  // cube map arrays: GL
    caps_.maxArrayLayersName = "GL_MAX_ARRAY_TEXTURE_LAYERS";           // 4.0, ES 3.2 core
    caps_.noFloat16 =
        "GLSL for OpenGL and OpenGL ES has no explicit 16-bit float arithmetic outside vendor "
        "extensions";
    if (!es_)
      caps_.noMediump =
          "desktop GLSL has no relaxed precision: its precision qualifiers do nothing";
    if (!linearFloat_)
      caps_.noLinearFloat = "RGBA32F is not filterable without GL_OES_texture_float_linear";
    if (es_) {
      caps_.noSamplerLodBias =
          "OpenGL ES has no TEXTURE_LOD_BIAS (ES 3.2 §8.14.1 adds the shader's bias only)";
      caps_.noQueryLod = "GLSL ES 3.20 has no textureQueryLod";
    } else {
      glGetFloatv(GL_MAX_TEXTURE_LOD_BIAS, &caps_.maxLodBias);
    }
    caps_.maxLodBiasName = "GL_MAX_TEXTURE_LOD_BIAS";
    compressedSupport();
    if (es_)
      caps_.noNonSeamless =
          "OpenGL ES cube maps are always seamless (ES 3.2 §8.13.1): there is no non-seamless "
          "filtering to test";
    glGetIntegerv(GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS, &vertexBlocks_);
    glGenVertexArrays(1, &vao_);
    glGenBuffers(1, &inputs_);
    glGenBuffers(1, &params_);
    glGenBuffers(1, &outputs_);
    glGenFramebuffers(1, &fbo_);
    check("driver setup");
    if (es_) {
      caps_.noTexgen =
          "OpenGL ES has no texture coordinate generation: it is the compatibility profile's";
    } else {
      try {  // the fixed-function methods' context, on the same device
        texgen_ = std::make_unique<GlTexgen>(context_->compatibility());
      } catch (const DriverError& e) {
        caps_.noTexgen = e.what();
      }
      context_->makeCurrent();
    }
  }

  ~GlDriver() override {
    texgen_.reset();
    context_->makeCurrent();
    for (auto& [key, program] : programs_) glDeleteProgram(program);
    for (auto& [key, program] : scenePrograms_) glDeleteProgram(program);
    for (auto& [key, program] : renderPrograms_) glDeleteProgram(program);
    releaseCaseState();
    glDeleteTextures(2, targets_);
    glDeleteFramebuffers(1, &fbo_);
    const GLuint buffers[] = {inputs_, params_, outputs_};
    glDeleteBuffers(3, buffers);
    glDeleteVertexArrays(1, &vao_);
  }

 private:
  // The compressed formats where the context offers them: S3TC (BC1, BC3) by
  // EXT_texture_compression_s3tc; BPTC (BC7) core since GL 4.2, on ES by
  // EXT_texture_compression_bptc; ETC2 core since GL 4.3 and ES 3.0.
  void compressedSupport() {
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    const int version = major * 10 + minor;
    const bool s3tc = hasExtension("GL_EXT_texture_compression_s3tc");
    const bool bptc = es_ ? hasExtension("GL_EXT_texture_compression_bptc")
                          : version >= 42 || hasExtension("GL_ARB_texture_compression_bptc");
    const bool etc2 = es_ || version >= 43 || hasExtension("GL_ARB_ES3_compatibility");
    for (TexelFormat f : {TexelFormat::Bc1, TexelFormat::Bc3})
      if (!s3tc) caps_.noFormat[int(f)] = "BC1 and BC3 need GL_EXT_texture_compression_s3tc";
    if (!bptc)
      caps_.noFormat[int(TexelFormat::Bc7)] =
          es_ ? "BC7 needs GL_EXT_texture_compression_bptc"
              : "BC7 needs GL 4.2 or ARB_texture_compression_bptc";
    if (!etc2)
      caps_.noFormat[int(TexelFormat::Etc2Rgba8)] = "ETC2 needs GL 4.3 or ARB_ES3_compatibility";
    // TextureSubImage3D is direct state access: GL 4.5 (or ARB_direct_state_access), not ES.
    if (es_)
      caps_.noUpload[int(Upload::AllFaces)] =
          "OpenGL ES 3.2 has no TextureSubImage3D (direct state access is desktop GL 4.5's)";
    else if (version < 45 && !hasExtension("GL_ARB_direct_state_access"))
      caps_.noUpload[int(Upload::AllFaces)] =
          "TextureSubImage3D needs GL 4.5 or ARB_direct_state_access";
  }

  bool hasExtension(const char* name) {
    GLint n = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    auto getStringi = reinterpret_cast<PFNGLGETSTRINGIPROC>(context_->proc("glGetStringi"));
    for (GLint k = 0; getStringi && k < n; ++k)
      if (std::string_view(reinterpret_cast<const char*>(getStringi(GL_EXTENSIONS, k))) == name)
        return true;
    return false;
  }

  void check(const char* what) {
    if (const GLenum e = glGetError(); e != GL_NO_ERROR)
      throw DriverError(fmt::format("{}: GL error 0x{:04x}", what, e));
  }

  GLuint compile(GLenum type, const std::string& source) {
    const GLuint s = glCreateShader(type);
    const char* text = source.c_str();
    glShaderSource(s, 1, &text, nullptr);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[4096] = {};
      glGetShaderInfoLog(s, sizeof log, nullptr, log);
      glDeleteShader(s);
      throw DriverError(fmt::format("shader compile failed: {}", log));
    }
    return s;
  }

  GLuint link(std::initializer_list<GLuint> shaders) {
    const GLuint p = glCreateProgram();
    for (GLuint s : shaders) glAttachShader(p, s);
    glLinkProgram(p);
    for (GLuint s : shaders) glDeleteShader(s);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[4096] = {};
      glGetProgramInfoLog(p, sizeof log, nullptr, log);
      glDeleteProgram(p);
      throw DriverError(fmt::format("program link failed: {}", log));
    }
    return p;
  }

  // RGBA32F render targets for chunks of `samples`, rebuilt larger when a run needs more.
  void ensureTargets(uint32_t samples) {
    const uint32_t rows = targetRows(samples);
    if (rows <= rows_) return;
    rows_ = rows;
    glDeleteTextures(2, targets_);
    glGenTextures(2, targets_);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    for (int a = 0; a < 2; ++a) {
      glBindTexture(GL_TEXTURE_2D, targets_[a]);
      glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, kTargetWidth, rows);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + a, GL_TEXTURE_2D, targets_[a],
                             0);
    }
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw DriverError("RGBA32F framebuffer is not complete");
  }

  void releaseCaseState() override {
    if (texgen_) texgen_->release();
    context_->makeCurrent();
    for (auto& [key, c] : cubes_) {
      glDeleteTextures(1, &c.layers);
      glDeleteTextures(1, &c.cube);
    }
    cubes_.clear();
  }

  void prepare(const ProbeSetup& setup, uint32_t chunkSamples) override {
    if (fixedFunction(setup.method)) return texgen_->prepare(setup, chunkSamples);
    context_->makeCurrent();  // another driver of this process may have made its own current
    if (setup.stage == Stage::Fragment) ensureTargets(chunkSamples);
    // Context state in GL: on for seamless cases where it matters (LINEAR, gather, wrap modes),
    // off (GL's default) otherwise. ES has no such state: its cube maps are always seamless (ES
    // 3.2 §8.13.1).
    if (!es_ && setup.seamless && seamlessMatters(setup))
      glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    else if (!es_)
      glDisable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    const Cube& c = cube(setup);  // first: the render probe's draws use programs of their own
    glUseProgram(program(setup));
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(c.target, c.cube);
    glActiveTexture(GL_TEXTURE4);
    glBindTexture(GL_TEXTURE_2D_ARRAY, c.layers);
  }

  void runChunk(const ProbeSetup& setup, uint32_t n, std::span<const glm::vec4> in,
                std::span<glm::vec4> out, DriverTimings& t) override {
    if (fixedFunction(setup.method)) return texgen_->run(setup, n, in, out, t);
    const size_t outVec4s = outputVec4s(setup.kind);
    auto start = Clock::now();
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, inputs_);
    fill(inputsBytes_, in.size_bytes(), in.data(), GL_STREAM_DRAW);
    const uint32_t params[4] = {n, kTargetWidth, std::bit_cast<uint32_t>(setup.arrayLayer), 0};
    glBindBufferBase(GL_UNIFORM_BUFFER, 1, params_);
    glBufferData(GL_UNIFORM_BUFFER, sizeof params, params, GL_STREAM_DRAW);
    glFinish();
    t.upload += since(start);

    start = Clock::now();
    const GLsizei rows = GLsizei((n + kTargetWidth - 1) / kTargetWidth);
    if (setup.stage == Stage::Fragment) {
      glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
      const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
      glDrawBuffers(GLsizei(outVec4s), bufs);
      glViewport(0, 0, kTargetWidth, rows);
      glBindVertexArray(vao_);
      glDrawArrays(GL_TRIANGLES, 0, 3);
    } else {
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, outputs_);
      fill(outputsBytes_, out.size_bytes(), nullptr, GL_STREAM_READ);
      glDispatchCompute((n + 63) / 64, 1, 1);
      glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    }
    glFinish();
    t.execute += since(start);

    start = Clock::now();
    if (setup.stage == Stage::Fragment && outVec4s == 1) {
      // One output: whole rows straight into `out`, the last partial row through staging.
      const GLsizei full = GLsizei(n / kTargetWidth);
      const uint32_t rest = n % kTargetWidth;
      glPixelStorei(GL_PACK_ALIGNMENT, 4);
      glReadBuffer(GL_COLOR_ATTACHMENT0);
      if (full > 0) glReadPixels(0, 0, kTargetWidth, full, GL_RGBA, GL_FLOAT, out.data());
      if (rest > 0) {
        staging_.resize(kTargetWidth);
        glReadPixels(0, full, kTargetWidth, 1, GL_RGBA, GL_FLOAT, staging_.data());
        std::copy_n(staging_.begin(), rest, out.begin() + size_t(full) * kTargetWidth);
      }
    } else if (setup.stage == Stage::Fragment) {
      staging_.resize(size_t(rows) * kTargetWidth);
      glPixelStorei(GL_PACK_ALIGNMENT, 4);
      for (size_t a = 0; a < outVec4s; ++a) {
        glReadBuffer(GLenum(GL_COLOR_ATTACHMENT0 + a));
        glReadPixels(0, 0, kTargetWidth, rows, GL_RGBA, GL_FLOAT, staging_.data());
        for (uint32_t s = 0; s < n; ++s) out[s * outVec4s + a] = staging_[s];
      }
    } else {
      // Mapped, not glGetBufferSubData, which ES does not have.
      const void* mapped = glMapBufferRange(GL_SHADER_STORAGE_BUFFER, 0,
                                            GLsizeiptr(out.size_bytes()), GL_MAP_READ_BIT);
      if (!mapped) throw DriverError("glMapBufferRange of the outputs failed");
      std::memcpy(out.data(), mapped, out.size_bytes());
      glUnmapBuffer(GL_SHADER_STORAGE_BUFFER);
    }
    t.readback += since(start);
    check("run");
  }

  // GL 4.6's and ES 3.2's tables of implementation-dependent limits let
  // GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS be 0.
  std::optional<std::string> sceneUnsupported() const override {
    if (vertexBlocks_ < 1)
      return std::string(
          "GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS is 0: the scene's vertex shader "
          "reads its vertices from a storage buffer");
    return std::nullopt;
  }

  void drawScene(const SceneDraw& draw, std::span<const glm::vec4> buffer,
                 std::span<glm::vec4> pixels, DriverTimings& t) override {
    auto start = Clock::now();
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, inputs_);
    fill(inputsBytes_, buffer.size_bytes(), buffer.data(), GL_STREAM_DRAW);
    glFinish();
    t.upload += since(start);

    start = Clock::now();
    const auto key = std::make_pair(draw.perVertex, draw.refract);
    GLuint& program = scenePrograms_[key];
    if (!program)
      program = link({compile(GL_VERTEX_SHADER, sceneShaderSource(draw, true, es_)),
                      compile(GL_FRAGMENT_SHADER, sceneShaderSource(draw, false, es_))});
    glUseProgram(program);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, bufs);
    const float clear[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (GLint a = 0; a < 2; ++a) glClearBufferfv(GL_COLOR, a, clear);
    glViewport(0, 0, draw.width, draw.height);
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(draw.vertices.size() / 2));
    glFinish();
    t.execute += since(start);

    start = Clock::now();
    const size_t n = size_t(draw.width) * draw.height;
    staging_.resize(n);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    for (size_t a = 0; a < 2; ++a) {
      glReadBuffer(GLenum(GL_COLOR_ATTACHMENT0 + a));
      glReadPixels(0, 0, draw.width, draw.height, GL_RGBA, GL_FLOAT, staging_.data());
      for (size_t p = 0; p < n; ++p) pixels[p * 2 + a] = staging_[p];
    }
    t.readback += since(start);
    check("scene");
  }

  // The bound shader storage buffer holding `size` bytes (`data`, or what the shader writes):
  // storage made only when it must grow, so chunks after the first reuse it (a new allocation
  // per chunk costs its page faults again).
  void fill(size_t& capacity, size_t size, const void* data, GLenum usage) {
    if (size > capacity) {
      glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(size), data, usage);
      capacity = size;
    } else if (data) {
      glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(size), data);
    }
  }

  GLuint program(const ProbeSetup& setup) {
    const auto key = std::make_tuple(setup.kind, setup.stage, setup.method, samplerType(setup));
    if (auto it = programs_.find(key); it != programs_.end()) return it->second;
    const GLuint p = setup.stage == Stage::Fragment
                         ? link({compile(GL_VERTEX_SHADER, probeShaderSource(setup, true, es_)),
                                 compile(GL_FRAGMENT_SHADER, probeShaderSource(setup, false, es_))})
                         : link({compile(GL_COMPUTE_SHADER, probeShaderSource(setup, false, es_))});
    return programs_[key] = p;
  }

  // The probe's cube map and, over the same storage, a 2D array view of its six layers (for
  // the manual-face method). NEAREST (LINEAR for the linear probes), clamp to edge, base level
  // only. GL's cube maps are not seamless unless GL_TEXTURE_CUBE_MAP_SEAMLESS is enabled.
  struct Cube {
    GLuint cube = 0, layers = 0;
    GLenum target = GL_TEXTURE_CUBE_MAP;  // or GL_TEXTURE_CUBE_MAP_ARRAY
  };

  void sampling(GLenum target, GLint filter, Wrap mode = Wrap::ClampToEdge) {
    static constexpr GLint kModes[kWrapCount] = {GL_CLAMP_TO_EDGE, GL_REPEAT, GL_MIRRORED_REPEAT,
                                                 GL_CLAMP_TO_BORDER};
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, filter);
    glTexParameteri(target, GL_TEXTURE_MAG_FILTER, filter);
    glTexParameteri(target, GL_TEXTURE_MAX_LEVEL, 0);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      glTexParameteri(target, wrap, kModes[int(mode)]);
    // TEXTURE_BORDER_COLOR stays (0, 0, 0, 0), a fresh texture's (GL 4.6 Table 23.14): what a
    // non-seamless face's CLAMP_TO_BORDER reads beyond its edge (wrap.hpp).
  }

  // GL 4.6 §8.14.3 (ES 3.2 §8.14.3): levels base .. max, lambda biased (§8.14.1) and clamped
  // to the min and max LOD, NEAREST or LINEAR within a level (the magnification filter the
  // same) and NEAREST or LINEAR between levels.
  void mipSampling(const MipChain& m, GLenum target = GL_TEXTURE_CUBE_MAP) {
    const GLenum filters[2][2] = {{GL_NEAREST_MIPMAP_NEAREST, GL_NEAREST_MIPMAP_LINEAR},
                                  {GL_LINEAR_MIPMAP_NEAREST, GL_LINEAR_MIPMAP_LINEAR}};
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, filters[m.bilinear][m.linear]);
    glTexParameteri(target, GL_TEXTURE_BASE_LEVEL, m.base);
    glTexParameteri(target, GL_TEXTURE_MAX_LEVEL, m.max);
    glTexParameterf(target, GL_TEXTURE_MIN_LOD, m.minLod);
    glTexParameterf(target, GL_TEXTURE_MAX_LOD, m.maxLod);
    if (!es_) glTexParameterf(target, GL_TEXTURE_LOD_BIAS, m.bias);  // §8.14.1's bias_texobj
  }

  // A cube map array (GL 4.6 §8.5.3: layer-face 6 l + f) of RGBA32F or a depth format
  // (compared, as the depth cube), every layer-face of a level in one sub-image (the mip
  // probe's chain level after level); no view of its layers.
  Cube cubeArray(const ProbeSetup& setup, const CubeImage& img) {
    const std::vector<float> texels = cubeArrayTexels(img, setup.kind, setup.cubeLayers);
    std::vector<uint8_t> packed;
    const std::span<const uint8_t> bytes = texelBytes(texels, setup.format, packed);
    Cube c;
    c.target = GL_TEXTURE_CUBE_MAP_ARRAY;
    glGenTextures(1, &c.cube);
    glBindTexture(c.target, c.cube);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const GLsizei layerFaces = GLsizei(kFaceCount * setup.cubeLayers);
    const int levels = mipmapped(setup.kind) ? setup.mip.levels : 1;
    glTexStorage3D(c.target, levels, kInternal[int(setup.format)], img.size, img.size, layerFaces);
    const size_t texelBytes = bytes.size() / (texels.size() / 4);
    for (int l = 0; l < levels; ++l)
      glTexSubImage3D(c.target, l, 0, 0, 0, img.levelSize(l), img.levelSize(l), layerFaces,
                      kLayout[int(setup.format)], kType[int(setup.format)],
                      bytes.data() + img.levelOffset(l) / 4 * setup.cubeLayers * texelBytes);
    sampling(c.target, filtersLinear(setup) ? GL_LINEAR : GL_NEAREST, setup.wrap);
    if (mipmapped(setup.kind)) mipSampling(setup.mip, c.target);
    if (isDepthFormat(setup.format)) compareSampling(c.target, setup.compare);
    check("cube map array upload");
    return c;
  }

  // A block-compressed cube (texelBytes: its blocks, face after face), one level, each face by
  // CompressedTexSubImage2D (GL 4.6 §8.7); no view of its layers (manual-face takes none).
  Cube compressedCube(const ProbeSetup& setup, const CubeImage& img) {
    std::vector<uint8_t> packed;
    const std::span<const uint8_t> bytes = texelBytes(img.rgba32f, setup.format, packed);
    const GLenum internal = kInternal[int(setup.format)];
    Cube c;
    glGenTextures(1, &c.cube);
    glBindTexture(GL_TEXTURE_CUBE_MAP, c.cube);
    glTexStorage2D(GL_TEXTURE_CUBE_MAP, 1, internal, img.size, img.size);
    const size_t face = bytes.size() / kFaceCount;
    for (int f = 0; f < kFaceCount; ++f)
      glCompressedTexSubImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, 0, 0, img.size, img.size,
                                internal, GLsizei(face), bytes.data() + f * face);
    sampling(GL_TEXTURE_CUBE_MAP, filtersLinear(setup) ? GL_LINEAR : GL_NEAREST, setup.wrap);
    check("compressed cube map upload");
    return c;
  }

  // The plain cube's first `levels` levels from `bytes` (laid out as the host image's levels,
  // face after face) by the upload path (probe.hpp's Upload), the cube bound. Immutable storage
  // but for per-face, the seed's TexImage2D.
  void uploadCube(Upload path, GLuint cube, GLenum internal, GLenum layout, GLenum type,
                  std::span<const uint8_t> bytes, const CubeImage& img, int levels) {
    const size_t texelBytes = bytes.size() / (img.levelOffset(img.levels) / 4);
    auto offset = [&](int l, int f) {
      const size_t n = size_t(img.levelSize(l));
      return img.levelOffset(l) / 4 * texelBytes + size_t(f) * n * n * texelBytes;
    };
    if (path != Upload::PerFace)
      glTexStorage2D(GL_TEXTURE_CUBE_MAP, levels, internal, img.size, img.size);
    GLuint unpack = 0;
    const uint8_t* base = bytes.data();
    if (path == Upload::PixelBuffer) {  // the data pointers become offsets into the buffer
      glGenBuffers(1, &unpack);
      glBindBuffer(GL_PIXEL_UNPACK_BUFFER, unpack);
      glBufferData(GL_PIXEL_UNPACK_BUFFER, GLsizeiptr(bytes.size()), bytes.data(), GL_STATIC_DRAW);
      base = nullptr;
    }
    for (int l = 0; l < levels; ++l) {
      const int n = img.levelSize(l);
      if (path == Upload::AllFaces) {
        glTextureSubImage3D(cube, l, 0, 0, 0, n, n, kFaceCount, layout, type, base + offset(l, 0));
        continue;
      }
      for (int f = 0; f < kFaceCount; ++f) {
        const GLenum face = GL_TEXTURE_CUBE_MAP_POSITIVE_X + f;
        if (path == Upload::PerFace)
          glTexImage2D(face, l, GLint(internal), n, n, 0, layout, type, base + offset(l, f));
        else
          glTexSubImage2D(face, l, 0, 0, n, n, layout, type, base + offset(l, f));
      }
    }
    if (unpack) {
      glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
      glDeleteBuffers(1, &unpack);
    }
  }

  // The render probe's cube (probe.hpp's RenderPath), RGBA32F, drawn through the cameras: a
  // framebuffer with each face attached in turn (GL 4.6 §9.2.8, FramebufferTexture2D with the
  // face's target), the cube attached whole and each layer written by the geometry shader
  // (§9.8, gl_Layer), or a 2D texture drawn and copied into each face (§8.6,
  // CopyTexSubImage2D). The cameras in a uniform block, the face in uniform location 0.
  Cube renderedCube(const ProbeSetup& setup) {
    const int n = setup.faceSize;
    const std::array<glm::mat4, kFaceCount> cameras =
        setup.cameras ? *setup.cameras : cubeCameras();
    Cube c;
    glGenTextures(1, &c.cube);
    glBindTexture(GL_TEXTURE_CUBE_MAP, c.cube);
    glTexStorage2D(GL_TEXTURE_CUBE_MAP, 1, GL_RGBA32F, n, n);
    sampling(GL_TEXTURE_CUBE_MAP, GL_NEAREST, setup.wrap);
    const bool layered = setup.render == RenderPath::Layered;
    GLuint& program = renderPrograms_[layered];
    if (!program) {
      auto stage = [&](GLenum type, RenderStage s) {
        return compile(type, renderShaderSource(s, layered, false, es_));
      };
      program = layered ? link({stage(GL_VERTEX_SHADER, RenderStage::Vertex),
                                stage(GL_GEOMETRY_SHADER, RenderStage::Geometry),
                                stage(GL_FRAGMENT_SHADER, RenderStage::Fragment)})
                        : link({stage(GL_VERTEX_SHADER, RenderStage::Vertex),
                                stage(GL_FRAGMENT_SHADER, RenderStage::Fragment)});
    }
    GLuint block = 0, fb = 0, flat = 0;  // the cameras' block; for copy, the 2D image
    glGenBuffers(1, &block);
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, block);
    glBufferData(GL_UNIFORM_BUFFER, sizeof cameras, cameras.data(), GL_STATIC_DRAW);
    glGenFramebuffers(1, &fb);
    glBindFramebuffer(GL_FRAMEBUFFER, fb);
    glViewport(0, 0, n, n);
    glBindVertexArray(vao_);
    glUseProgram(program);
    if (setup.render == RenderPath::Copy) {
      glGenTextures(1, &flat);
      glBindTexture(GL_TEXTURE_2D, flat);
      glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, n, n);
      glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, flat, 0);
      glBindTexture(GL_TEXTURE_CUBE_MAP, c.cube);
    }
    if (layered) {
      glFramebufferTexture(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, c.cube, 0);
      glDrawArrays(GL_TRIANGLES, 0, 3);
    } else {
      for (int f = 0; f < kFaceCount; ++f) {
        const GLenum face = GL_TEXTURE_CUBE_MAP_POSITIVE_X + f;
        if (setup.render == RenderPath::PerFace)
          glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, face, c.cube, 0);
        glUniform1i(0, f);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        if (setup.render == RenderPath::Copy) glCopyTexSubImage2D(face, 0, 0, 0, 0, 0, n, n);
      }
    }
    const bool complete = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fb);
    glDeleteBuffers(1, &block);
    if (flat) glDeleteTextures(1, &flat);
    if (!complete) throw DriverError("render: the cube's framebuffer is not complete");
    check("render into the cube");
    return c;
  }

  // GL 4.6 §8.23.1: compared with the reference.
  void compareSampling(GLenum target, CompareOp op) {
    static constexpr GLenum kFuncs[kCompareOpCount] = {
        GL_NEVER, GL_LESS, GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
    glTexParameteri(target, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(target, GL_TEXTURE_COMPARE_FUNC, kFuncs[int(op)]);
  }

  // The internal format, the client layout and the client type of each texel format's texels
  // (texelBytes; packed types with R in the high bits unless _REV).
  static constexpr GLenum kInternal[kTexelFormatCount] = {
      GL_RGBA32F,
      GL_RGBA16F,
      GL_RGB10_A2,
      GL_RGBA8,
      GL_DEPTH_COMPONENT32F,
      GL_DEPTH_COMPONENT16,
      GL_RGBA8_SNORM,
      GL_RGB565,
      GL_RGBA4,
      GL_RGB5_A1,
      GL_SRGB8_ALPHA8,
      GL_RGB9_E5,
      GL_R11F_G11F_B10F,
      GL_RGBA8UI,
      GL_RGBA8I,
      GL_RGBA32UI,
      GL_RGBA32I,
      0x83F0,  // GL_COMPRESSED_RGB_S3TC_DXT1_EXT
      0x83F3,  // GL_COMPRESSED_RGBA_S3TC_DXT5_EXT
      GL_COMPRESSED_RGBA_BPTC_UNORM,
      GL_COMPRESSED_RGBA8_ETC2_EAC};
  static constexpr GLenum kLayout[kTexelFormatCount] = {GL_RGBA,
                                                        GL_RGBA,
                                                        GL_RGBA,
                                                        GL_RGBA,
                                                        GL_DEPTH_COMPONENT,
                                                        GL_DEPTH_COMPONENT,
                                                        GL_RGBA,
                                                        GL_RGB,
                                                        GL_RGBA,
                                                        GL_RGBA,
                                                        GL_RGBA,
                                                        GL_RGB,
                                                        GL_RGB,
                                                        GL_RGBA_INTEGER,
                                                        GL_RGBA_INTEGER,
                                                        GL_RGBA_INTEGER,
                                                        GL_RGBA_INTEGER,
                                                        0,
                                                        0,
                                                        0,
                                                        0};  // compressed: no client layout
  static constexpr GLenum kType[kTexelFormatCount] = {GL_FLOAT,
                                                      GL_HALF_FLOAT,
                                                      GL_UNSIGNED_INT_2_10_10_10_REV,
                                                      GL_UNSIGNED_BYTE,
                                                      GL_FLOAT,
                                                      GL_UNSIGNED_SHORT,
                                                      GL_BYTE,
                                                      GL_UNSIGNED_SHORT_5_6_5,
                                                      GL_UNSIGNED_SHORT_4_4_4_4,
                                                      GL_UNSIGNED_SHORT_5_5_5_1,
                                                      GL_UNSIGNED_BYTE,
                                                      GL_UNSIGNED_INT_5_9_9_9_REV,
                                                      GL_UNSIGNED_INT_10F_11F_11F_REV,
                                                      GL_UNSIGNED_BYTE,
                                                      GL_BYTE,
                                                      GL_UNSIGNED_INT,
                                                      GL_INT,
                                                      0,
                                                      0,
                                                      0,
                                                      0};

  const Cube& cube(const ProbeSetup& setup) {
    const std::optional<Parameterization> map = parameterizationOf(setup.method);
    const auto key =
        std::make_tuple(setup.kind, cubeSize(setup.kind, setup.faceSize), map ? int(*map) : -1,
                        setup.format, setup.mip, setup.wrap, setup.compare, setup.cubeLayers,
                        setup.upload, setup.render, sourceKey(setup));
    if (auto it = cubes_.find(key); it != cubes_.end()) return it->second;
    if (setup.kind == ProbeKind::Render) return cubes_[key] = renderedCube(setup);
    const std::shared_ptr<const CubeImage> host = cubeTexels(setup);
    const CubeImage& img = *host;
    if (setup.cubeLayers > 0) return cubes_[key] = cubeArray(setup, img);
    if (isCompressedFormat(setup.format)) return cubes_[key] = compressedCube(setup, img);
    // The seed's 8-bit RGB as the seed uploads it, else the texel format's own bytes.
    const bool rgb8 = img.format == CubeImage::Format::Rgb8;
    const bool depth = isDepthFormat(setup.format);
    const GLenum internal = rgb8 ? GL_RGB8 : kInternal[int(setup.format)];
    const GLenum layout = rgb8 ? GL_RGB : kLayout[int(setup.format)];
    const GLenum type = rgb8 ? GL_UNSIGNED_BYTE : kType[int(setup.format)];
    std::vector<uint8_t> packed;
    const std::span<const uint8_t> bytes =
        rgb8 ? std::span<const uint8_t>(img.rgb8) : cubeBytes(img, setup.format, packed);
    Cube c;
    glGenTextures(1, &c.cube);
    glBindTexture(GL_TEXTURE_CUBE_MAP, c.cube);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    uploadCube(setup.upload, c.cube, internal, layout, type, bytes, img,
               mipmapped(setup.kind) ? setup.mip.levels : 1);
    const GLint filter = filtersLinear(setup) ? GL_LINEAR : GL_NEAREST;
    sampling(GL_TEXTURE_CUBE_MAP, filter, setup.wrap);
    if (mipmapped(setup.kind)) mipSampling(setup.mip);
    if (depth) {  // compared with the reference, no view of its layers
      compareSampling(GL_TEXTURE_CUBE_MAP, setup.compare);
      check("depth cube map upload");
      return cubes_[key] = c;
    }
    glGenTextures(1, &c.layers);
    if (map) {  // a parameterization's own image in place of the cube's layers
      const MapImage m = mapImageFor(*map, setup.faceSize);
      glBindTexture(GL_TEXTURE_2D_ARRAY, c.layers);
      glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_RGBA32F, m.layout.width, m.layout.height,
                     m.layout.layers);
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, 0, m.layout.width, m.layout.height,
                      m.layout.layers, GL_RGBA, GL_FLOAT, m.rgba32f.data());
    } else if (!es_ && setup.upload != Upload::PerFace) {  // a view needs immutable storage
      glTextureView(c.layers, GL_TEXTURE_2D_ARRAY, c.cube, internal, 0, 1, 0, 6);
      glBindTexture(GL_TEXTURE_2D_ARRAY, c.layers);
    } else {  // ES 3.2 has no texture views (nor has a mutable cube): the six layers once more
      glBindTexture(GL_TEXTURE_2D_ARRAY, c.layers);
      glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, internal, img.size, img.size, 6);
      glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, 0, img.size, img.size, 6, layout, type,
                      bytes.data());
    }
    sampling(GL_TEXTURE_2D_ARRAY, filter);
    check("cube map upload");
    return cubes_[key] = c;
  }

  std::unique_ptr<GlContext> context_;
  std::unique_ptr<GlTexgen> texgen_;  // the compatibility context's fixed-function methods
  bool es_;                           // an OpenGL ES 3.2 context
  bool linearFloat_ = true;           // RGBA32F can be filtered
  GLint vertexBlocks_ = 0;
  GLuint vao_ = 0, inputs_ = 0, params_ = 0, outputs_ = 0, fbo_ = 0, targets_[2] = {};
  uint32_t rows_ = 0;                          // rows of the render targets now
  size_t inputsBytes_ = 0, outputsBytes_ = 0;  // the storage buffers' sizes now
  std::map<std::tuple<ProbeKind, Stage, Method, SamplerType>, GLuint> programs_;
  std::map<std::pair<bool, bool>, GLuint> scenePrograms_;  // per vertex?, refract?
  // kind, size, parameterization (-1: none), texel format, chain, wrap mode, compare function,
  // cube layers (0: no array), upload path, render path and where the texels come from (sourceKey)
  std::map<std::tuple<ProbeKind, int, int, TexelFormat, MipChain, Wrap, CompareOp, int, Upload,
                      RenderPath, uint64_t>,
           Cube>
      cubes_;
  std::map<bool, GLuint> renderPrograms_;  // layered?
  std::vector<glm::vec4> staging_;
};

}  // namespace

std::unique_ptr<Driver> createGlDriver(std::unique_ptr<GlContext> context, std::string name) {
  return std::make_unique<GlDriver>(std::move(context), std::move(name));
}

}  // namespace envmap

// The GL backend: OpenGL 4.5 core, or OpenGL ES 3.2, on a context from any provider
// (gl_context.hpp). It renders into its own FBO of RGBA32F textures (fragment stage) or writes
// an SSBO (compute stage, GL 4.3 / ES 3.1). Where ES differs, the code says so and cites it.
#include "gl_driver.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

#include <fmt/format.h>

namespace envmap {
GlDriver::GlDriver(std::unique_ptr<GlContext> context, std::string name)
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
    caps_.noMediump = "desktop GLSL has no relaxed precision: its precision qualifiers do nothing";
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

GlDriver::~GlDriver() {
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

void GlDriver::compressedSupport() {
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

bool GlDriver::hasExtension(const char* name) {
  GLint n = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  auto getStringi = reinterpret_cast<PFNGLGETSTRINGIPROC>(context_->proc("glGetStringi"));
  for (GLint k = 0; getStringi && k < n; ++k)
    if (std::string_view(reinterpret_cast<const char*>(getStringi(GL_EXTENSIONS, k))) == name)
      return true;
  return false;
}

void GlDriver::check(const char* what) {
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw DriverError(fmt::format("{}: GL error 0x{:04x}", what, e));
}

GLuint GlDriver::compile(GLenum type, const std::string& source) {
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

GLuint GlDriver::link(std::initializer_list<GLuint> shaders) {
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

void GlDriver::ensureTargets(uint32_t samples) {
  const uint32_t rows = targetRows(samples);
  if (rows <= rows_) return;
  rows_ = rows;
  glDeleteTextures(2, targets_);
  glGenTextures(2, targets_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  for (int a = 0; a < 2; ++a) {
    glBindTexture(GL_TEXTURE_2D, targets_[a]);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA32F, kTargetWidth, rows);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + a, GL_TEXTURE_2D, targets_[a], 0);
  }
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw DriverError("RGBA32F framebuffer is not complete");
}

void GlDriver::releaseCaseState() {
  if (texgen_) texgen_->release();
  context_->makeCurrent();
  for (auto& [key, c] : cubes_) {
    glDeleteTextures(1, &c.layers);
    glDeleteTextures(1, &c.cube);
  }
  cubes_.clear();
}

void GlDriver::prepare(const ProbeSetup& setup, uint32_t chunkSamples) {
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

void GlDriver::runChunk(const ProbeSetup& setup, uint32_t n, std::span<const glm::vec4> in,
                        std::span<glm::vec4> out, DriverTimings& t) {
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
    const void* mapped = glMapBufferRange(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(out.size_bytes()),
                                          GL_MAP_READ_BIT);
    if (!mapped) throw DriverError("glMapBufferRange of the outputs failed");
    std::memcpy(out.data(), mapped, out.size_bytes());
    glUnmapBuffer(GL_SHADER_STORAGE_BUFFER);
  }
  t.readback += since(start);
  check("run");
}

std::optional<std::string> GlDriver::sceneUnsupported() const {
  if (vertexBlocks_ < 1)
    return std::string(
        "GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS is 0: the scene's vertex shader "
        "reads its vertices from a storage buffer");
  return std::nullopt;
}

void GlDriver::drawScene(const SceneDraw& draw, std::span<const glm::vec4> buffer,
                         std::span<glm::vec4> pixels, DriverTimings& t) {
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

void GlDriver::fill(size_t& capacity, size_t size, const void* data, GLenum usage) {
  if (size > capacity) {
    glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(size), data, usage);
    capacity = size;
  } else if (data) {
    glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, GLsizeiptr(size), data);
  }
}

GLuint GlDriver::program(const ProbeSetup& setup) {
  const auto key = std::make_tuple(setup.kind, setup.stage, setup.method, samplerType(setup));
  if (auto it = programs_.find(key); it != programs_.end()) return it->second;
  const GLuint p = setup.stage == Stage::Fragment
                       ? link({compile(GL_VERTEX_SHADER, probeShaderSource(setup, true, es_)),
                               compile(GL_FRAGMENT_SHADER, probeShaderSource(setup, false, es_))})
                       : link({compile(GL_COMPUTE_SHADER, probeShaderSource(setup, false, es_))});
  return programs_[key] = p;
}

void GlDriver::uploadCube(Upload path, GLuint cube, GLenum internal, GLenum layout, GLenum type,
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

std::unique_ptr<Driver> createGlDriver(std::unique_ptr<GlContext> context, std::string name) {
  return std::make_unique<GlDriver>(std::move(context), std::move(name));
}

}  // namespace envmap

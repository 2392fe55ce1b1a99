// The GL backend's driver (gl_driver.cpp: set-up, programs, runs; gl_cubes.cpp: the cube
// maps and their samplers), private to the backend: createGlDriver (gl_context.hpp) makes it.
#pragma once

#include <chrono>
#include <map>
#include <tuple>

#include "gl_context.hpp"
#include "gl_functions.hpp"
#include "gl_texgen.hpp"

namespace envmap {

class GlDriver final : public Driver, private GlFunctions {
 public:
  GlDriver(std::unique_ptr<GlContext> context, std::string name);

  ~GlDriver() override;

 private:
  // The compressed formats where the context offers them: S3TC (BC1, BC3) by
  // EXT_texture_compression_s3tc; BPTC (BC7) core since GL 4.2, on ES by
  // EXT_texture_compression_bptc; ETC2 core since GL 4.3 and ES 3.0.
  void compressedSupport();

  bool hasExtension(const char* name);

  void check(const char* what);

  GLuint compile(GLenum type, const std::string& source);

  GLuint link(std::initializer_list<GLuint> shaders);

  // RGBA32F render targets for chunks of `samples`, rebuilt larger when a run needs more.
  void ensureTargets(uint32_t samples);

  void releaseCaseState() override;

  void prepare(const ProbeSetup& setup, uint32_t chunkSamples) override;

  void runChunk(const ProbeSetup& setup, uint32_t n, std::span<const glm::vec4> in,
                std::span<glm::vec4> out, DriverTimings& t) override;

  // GL 4.6's and ES 3.2's tables of implementation-dependent limits let
  // GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS be 0.
  std::optional<std::string> sceneUnsupported() const override;

  void drawScene(const SceneDraw& draw, std::span<const glm::vec4> buffer,
                 std::span<glm::vec4> pixels, DriverTimings& t) override;

  // The bound shader storage buffer holding `size` bytes (`data`, or what the shader writes):
  // storage made only when it must grow, so chunks after the first reuse it (a new allocation
  // per chunk costs its page faults again).
  void fill(size_t& capacity, size_t size, const void* data, GLenum usage);

  GLuint program(const ProbeSetup& setup);

  // The probe's cube map and, over the same storage, a 2D array view of its six layers (for
  // the manual-face method). NEAREST (LINEAR for the linear probes), clamp to edge, base level
  // only. GL's cube maps are not seamless unless GL_TEXTURE_CUBE_MAP_SEAMLESS is enabled.
  struct Cube {
    GLuint cube = 0, layers = 0;
    GLenum target = GL_TEXTURE_CUBE_MAP;  // or GL_TEXTURE_CUBE_MAP_ARRAY
  };

  void sampling(GLenum target, GLint filter, Wrap mode = Wrap::ClampToEdge);

  // GL 4.6 §8.14.3 (ES 3.2 §8.14.3): levels base .. max, lambda biased (§8.14.1) and clamped
  // to the min and max LOD, NEAREST or LINEAR within a level (the magnification filter the
  // same) and NEAREST or LINEAR between levels.
  void mipSampling(const MipChain& m, GLenum target = GL_TEXTURE_CUBE_MAP);

  // A cube map array (GL 4.6 §8.5.3: layer-face 6 l + f) of RGBA32F or a depth format
  // (compared, as the depth cube), every layer-face of a level in one sub-image (the mip
  // probe's chain level after level); no view of its layers.
  Cube cubeArray(const ProbeSetup& setup, const CubeImage& img);

  // A block-compressed cube (texelBytes: its blocks, face after face), one level, each face by
  // CompressedTexSubImage2D (GL 4.6 §8.7); no view of its layers (manual-face takes none).
  Cube compressedCube(const ProbeSetup& setup, const CubeImage& img);

  // The plain cube's first `levels` levels from `bytes` (laid out as the host image's levels,
  // face after face) by the upload path (probe.hpp's Upload), the cube bound. Immutable storage
  // but for per-face, the seed's TexImage2D.
  void uploadCube(Upload path, GLuint cube, GLenum internal, GLenum layout, GLenum type,
                  std::span<const uint8_t> bytes, const CubeImage& img, int levels);

  // The render probe's cube (probe.hpp's RenderPath), RGBA32F, drawn through the cameras: a
  // framebuffer with each face attached in turn (GL 4.6 §9.2.8, FramebufferTexture2D with the
  // face's target), the cube attached whole and each layer written by the geometry shader
  // (§9.8, gl_Layer), or a 2D texture drawn and copied into each face (§8.6,
  // CopyTexSubImage2D). The cameras in a uniform block, the face in uniform location 0.
  Cube renderedCube(const ProbeSetup& setup);

  // GL 4.6 §8.23.1: compared with the reference.
  void compareSampling(GLenum target, CompareOp op);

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

  const Cube& cube(const ProbeSetup& setup);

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

}  // namespace envmap

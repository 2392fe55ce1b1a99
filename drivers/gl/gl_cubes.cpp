// The GL backend's cube maps (gl_driver.hpp): made fresh for each case's setup, uploaded by the
// case's path, and the samplers' state set on them.
#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "gl_driver.hpp"

namespace envmap {

void GlDriver::sampling(GLenum target, GLint filter, Wrap mode) {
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

void GlDriver::mipSampling(const MipChain& m, GLenum target) {
  const GLenum filters[2][2] = {{GL_NEAREST_MIPMAP_NEAREST, GL_NEAREST_MIPMAP_LINEAR},
                                {GL_LINEAR_MIPMAP_NEAREST, GL_LINEAR_MIPMAP_LINEAR}};
  glTexParameteri(target, GL_TEXTURE_MIN_FILTER, filters[m.bilinear][m.linear]);
  glTexParameteri(target, GL_TEXTURE_BASE_LEVEL, m.base);
  glTexParameteri(target, GL_TEXTURE_MAX_LEVEL, m.max);
  glTexParameterf(target, GL_TEXTURE_MIN_LOD, m.minLod);
  glTexParameterf(target, GL_TEXTURE_MAX_LOD, m.maxLod);
  if (!es_) glTexParameterf(target, GL_TEXTURE_LOD_BIAS, m.bias);  // §8.14.1's bias_texobj
}

GlDriver::Cube GlDriver::cubeArray(const ProbeSetup& setup, const CubeImage& img) {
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

GlDriver::Cube GlDriver::compressedCube(const ProbeSetup& setup, const CubeImage& img) {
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

GlDriver::Cube GlDriver::renderedCube(const ProbeSetup& setup) {
  const int n = setup.faceSize;
  const std::array<glm::mat4, kFaceCount> cameras = setup.cameras ? *setup.cameras : cubeCameras();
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

void GlDriver::compareSampling(GLenum target, CompareOp op) {
  static constexpr GLenum kFuncs[kCompareOpCount] = {GL_NEVER,   GL_LESS,     GL_EQUAL,  GL_LEQUAL,
                                                     GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
  glTexParameteri(target, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(target, GL_TEXTURE_COMPARE_FUNC, kFuncs[int(op)]);
}

const GlDriver::Cube& GlDriver::cube(const ProbeSetup& setup) {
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

}  // namespace envmap

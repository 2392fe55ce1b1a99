// The fixed-function methods (texgen-normal-map, texgen-reflection-map: probe.hpp) on a
// compatibility-profile context of the GL backend's device: no shader, the texel-id cube
// sampled with the texture coordinates the compatibility profile generates (GL 4.6
// compatibility §12.1.3), one point a sample.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include <glm/vec4.hpp>

#include "gl_context.hpp"
#include "gl_functions.hpp"

namespace envmap {

class GlTexgen : private GlFunctions {
 public:
  // DriverError (the reason) where the context lacks what the methods need.
  explicit GlTexgen(std::unique_ptr<GlContext> compat);
  ~GlTexgen();
  // The case's cube (fresh: release() drops it) and a target for chunkSamples; the
  // compatibility context is current after.
  void prepare(const ProbeSetup& setup, uint32_t chunkSamples);
  // n lookups of `in`'s directions, each sample's texel into `out`.
  void run(const ProbeSetup& setup, uint32_t n, std::span<const glm::vec4> in,
           std::span<glm::vec4> out, DriverTimings& t);
  void release();

 private:
  using Begin = void(APIENTRYP)(GLenum);
  using End = void(APIENTRYP)();
  using Vec3f = void(APIENTRYP)(GLfloat, GLfloat, GLfloat);
  using TexGeni = void(APIENTRYP)(GLenum, GLenum, GLint);
  using MatrixMode = void(APIENTRYP)(GLenum);
  using LoadIdentity = void(APIENTRYP)();
  using LoadMatrixf = void(APIENTRYP)(const GLfloat*);
  using TexEnvi = void(APIENTRYP)(GLenum, GLenum, GLint);
  std::unique_ptr<GlContext> context_;
  Begin glBegin_ = nullptr;
  End glEnd_ = nullptr;
  Vec3f glVertex3f_ = nullptr, glNormal3f_ = nullptr;
  TexGeni glTexGeni_ = nullptr;
  MatrixMode glMatrixMode_ = nullptr;
  LoadIdentity glLoadIdentity_ = nullptr;
  LoadMatrixf glLoadMatrixf_ = nullptr;
  TexEnvi glTexEnvi_ = nullptr;
  GLuint cube_ = 0, fbo_ = 0, target_ = 0;
  uint32_t rows_ = 0;
  std::vector<glm::vec4> staging_;
};

}  // namespace envmap

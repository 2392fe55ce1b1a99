#include "gl_texgen.hpp"

#include <chrono>

#include <fmt/format.h>

namespace envmap {
namespace {

// The compatibility profile's names (glcorearb.h has only the core profile's).
constexpr GLenum kPoints = 0x0000, kModelview = 0x1700, kProjection = 0x1701;
constexpr GLenum kS = 0x2000, kT = 0x2001, kR = 0x2002, kTextureGenMode = 0x2500;
constexpr GLenum kTextureGenS = 0x0C60, kTextureGenT = 0x0C61, kTextureGenR = 0x0C62;
constexpr GLenum kNormalMap = 0x8511, kReflectionMap = 0x8512, kSphereMap = 0x2402;
constexpr GLenum kTextureEnv = 0x2300, kTextureEnvMode = 0x2200, kReplace = 0x1E01;

}  // namespace

GlTexgen::GlTexgen(std::unique_ptr<GlContext> compat) : context_(std::move(compat)) {
  context_->makeCurrent();
  auto proc = [&](const char* f) { return context_->proc(f); };
  if (const std::string missing = load(proc); !missing.empty())
    throw DriverError(fmt::format("the compatibility context has no {}", missing));
  auto need = [&](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(proc(name));
    if (!fn) throw DriverError(fmt::format("the compatibility context has no {}", name));
  };
  need(glBegin_, "glBegin");
  need(glEnd_, "glEnd");
  need(glVertex3f_, "glVertex3f");
  need(glNormal3f_, "glNormal3f");
  need(glTexGeni_, "glTexGeni");
  need(glMatrixMode_, "glMatrixMode");
  need(glLoadIdentity_, "glLoadIdentity");
  need(glLoadMatrixf_, "glLoadMatrixf");
  need(glTexEnvi_, "glTexEnvi");
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  // 3.0: framebuffer objects and RGBA32F, which the probe writes its texel ids into.
  if (!v || std::atof(v) < 3.0)
    throw DriverError(
        fmt::format("the compatibility context is OpenGL {}, 3.0 needed", v ? v : "?"));
  glGenFramebuffers(1, &fbo_);
  if (glGetError() != GL_NO_ERROR) throw DriverError("the compatibility context's set-up failed");
}

GlTexgen::~GlTexgen() {
  try {
    context_->makeCurrent();
    release();
    glDeleteFramebuffers(1, &fbo_);
    glDeleteTextures(1, &target_);
  } catch (const DriverError&) {  // the context went with its device: nothing to free
  }
}

void GlTexgen::release() {
  if (!cube_) return;
  context_->makeCurrent();
  glDeleteTextures(1, &cube_);
  cube_ = 0;
}

void GlTexgen::prepare(const ProbeSetup& setup, uint32_t chunkSamples) {
  context_->makeCurrent();
  const uint32_t rows = targetRows(chunkSamples);
  if (rows > rows_) {  // the RGBA32F target the points are drawn into
    glDeleteTextures(1, &target_);
    glGenTextures(1, &target_);
    glBindTexture(GL_TEXTURE_2D, target_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, kTargetWidth, GLsizei(rows), 0, GL_RGBA, GL_FLOAT,
                 nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, target_, 0);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw DriverError("the compatibility context's RGBA32F framebuffer is not complete");
    rows_ = rows;
  }
  const bool sphere = setup.method == Method::TexgenSphereMap;
  const GLenum target = sphere ? GL_TEXTURE_2D : GL_TEXTURE_CUBE_MAP;
  if (!cube_) {
    glGenTextures(1, &cube_);
    glBindTexture(target, cube_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (sphere) {  // the sphere-map method's own image (its one layer), RGBA32F texel ids
      const MapImage m = mapImageFor(Parameterization::Sphere, setup.faceSize);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, m.layout.width, m.layout.height, 0, GL_RGBA,
                   GL_FLOAT, m.rgba32f.data());
    } else {  // the seed's glTexImage2D per face, the texel ids as RGBA32F
      const std::shared_ptr<const CubeImage> img = cubeTexels(setup);
      const int n = img->size;
      for (int f = 0; f < kFaceCount; ++f)
        glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), 0, GL_RGBA32F, n, n, 0, GL_RGBA,
                     GL_FLOAT, img->rgba32f.data() + size_t(f) * n * n * 4);
    }
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(target, GL_TEXTURE_MAX_LEVEL, 0);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      glTexParameteri(target, w, GL_CLAMP_TO_EDGE);
  }
  // No program: the fixed-function stages. Eye space is object space (the identity modelview),
  // the texture environment REPLACE (the fragment is the texel), coordinates from texgen.
  glUseProgram(0);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glBindTexture(target, cube_);
  glDisable(sphere ? GL_TEXTURE_CUBE_MAP : GL_TEXTURE_2D);  // the cube map would take precedence
  glEnable(target);
  glTexEnvi_(kTextureEnv, kTextureEnvMode, kReplace);
  const GLint mode = sphere                                    ? kSphereMap
                     : setup.method == Method::TexgenNormalMap ? kNormalMap
                                                               : kReflectionMap;
  for (GLenum c : {kS, kT, kR})
    glTexGeni_(c, kTextureGenMode, sphere && c == kR ? kNormalMap : mode);
  for (GLenum g : {kTextureGenS, kTextureGenT, kTextureGenR}) glEnable(g);
  if (sphere) glDisable(kTextureGenR);  // SPHERE_MAP generates s and t only
  glMatrixMode_(kModelview);
  glLoadIdentity_();
  if (glGetError() != GL_NO_ERROR)
    throw DriverError("texture coordinate generation's set-up failed");
}

void GlTexgen::run(const ProbeSetup& setup, uint32_t n, std::span<const glm::vec4> in,
                   std::span<glm::vec4> out, DriverTimings& t) {
  const auto start = Clock::now();
  const GLsizei rows = GLsizei((n + kTargetWidth - 1) / kTargetWidth);
  glViewport(0, 0, kTargetWidth, rows);
  const float clear[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 0, clear);
  // Sample k is a point at the centre of pixel (k % width, k / width): NDC x = (2 i + 1) / W - 1.
  auto ndc = [&](uint32_t k) {
    return std::pair{float((2.0 * (k % kTargetWidth) + 1.0) / kTargetWidth - 1.0),
                     float((2.0 * (k / kTargetWidth) + 1.0) / rows - 1.0)};
  };
  glMatrixMode_(kProjection);
  if (setup.method == Method::TexgenNormalMap) {
    // (s, t, r) = the eye-space normal: the sample's direction as the normal, the point where
    // its pixel is (the identity projection).
    glLoadIdentity_();
    glBegin_(kPoints);
    for (uint32_t k = 0; k < n; ++k) {
      const auto [x, y] = ndc(k);
      glNormal3f_(in[k].x, in[k].y, in[k].z);
      glVertex3f_(x, y, 0.0f);
    }
    glEnd_();
  } else {
    // r = u - 2 n (n . u) (SPHERE_MAP's r too), u the vertex's direction from the eye: with n
    // an axis e_a the reflection only negates u's component a, so the vertex is the sample's
    // direction d with component a negated (the reflection brings d back), and a projection of its
    // own puts the point on the sample's pixel whatever the vertex: clip = (x, y, 0, 1) (column 3).
    for (uint32_t k = 0; k < n; ++k) {
      const auto [x, y] = ndc(k);
      const float m[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, x, y, 0, 1};
      glLoadMatrixf_(m);
      glm::vec3 u(in[k]), axis(0.0f);
      const int a = int(k % 3);
      u[a] = -u[a];
      axis[a] = 1.0f;
      glBegin_(kPoints);
      glNormal3f_(axis.x, axis.y, axis.z);
      glVertex3f_(u.x, u.y, u.z);
      glEnd_();
    }
  }
  glFinish();
  t.execute += since(start);
  const auto read = Clock::now();
  staging_.resize(size_t(rows) * kTargetWidth);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, kTargetWidth, rows, GL_RGBA, GL_FLOAT, staging_.data());
  std::copy_n(staging_.begin(), n, out.begin());
  if (glGetError() != GL_NO_ERROR) throw DriverError("texture coordinate generation's draw failed");
  t.readback += since(read);
}

}  // namespace envmap

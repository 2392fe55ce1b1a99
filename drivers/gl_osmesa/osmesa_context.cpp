// gl-osmesa: an OpenGL 4.5 core context from OSMesa (llvmpipe), with a 1x1 default
// framebuffer it needs; the GL backend renders into its own FBO.
#include <GL/osmesa.h>

#include <fmt/format.h>

#include "backends.hpp"
#include "gl_context.hpp"

namespace envmap {
namespace {

OSMesaContext coreContext(int major, int minor, int profile = OSMESA_CORE_PROFILE) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_PROFILE,
                         profile,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         major,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         minor,
                         0};
  return OSMesaCreateContextAttribs(attribs, nullptr);
}

// Why no 4.5 core context: what OSMesa does offer, from the newest core version it creates.
std::string offered() {
  for (const auto& [major, minor] :
       {std::pair{4, 4}, {4, 3}, {4, 2}, {4, 1}, {4, 0}, {3, 3}, {3, 2}, {3, 1}})
    if (OSMesaContext ctx = coreContext(major, minor)) {
      uint32_t pixel = 0;
      std::string renderer = "?";
      if (OSMesaMakeCurrent(ctx, &pixel, GL_UNSIGNED_BYTE, 1, 1))
        renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
      OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
      OSMesaDestroyContext(ctx);
      return fmt::format("OSMesa ({}) offers OpenGL {}.{} core, 4.5 core needed", renderer, major,
                         minor);
    }
  return "OSMesa could not create an OpenGL core context (4.5 core needed)";
}

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() : ctx_(coreContext(4, 5)) {
    if (!ctx_) throw DriverError(offered());
  }
  explicit OsmesaContext(OSMesaContext ctx) : ctx_(ctx) {}
  ~OsmesaContext() override {
    if (OSMesaGetCurrentContext() == ctx_)
      OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(ctx_);
  }
  void makeCurrent() override {
    if (OSMesaGetCurrentContext() == ctx_) return;
    if (!OSMesaMakeCurrent(ctx_, &pixel_, GL_UNSIGNED_BYTE, 1, 1))
      throw DriverError("OSMesaMakeCurrent failed");
  }
  void* proc(const char* name) const override {
    return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  }
  std::string platform() const override { return "OSMesa"; }
  std::unique_ptr<GlContext> compatibility() override {  // 3.0: framebuffer objects, RGBA32F
    OSMesaContext ctx = coreContext(3, 0, OSMESA_COMPAT_PROFILE);
    if (!ctx) throw DriverError("OSMesa could not create an OpenGL 3.0 compatibility context");
    return std::make_unique<OsmesaContext>(ctx);
  }

 private:
  OSMesaContext ctx_;
  uint32_t pixel_ = 0;  // the 1x1 default framebuffer OSMesa needs
};

}  // namespace

std::unique_ptr<Driver> createGlOsmesaDriver(const DriverOptions&) {
  return createGlDriver(std::make_unique<OsmesaContext>(), "gl-osmesa");
}

}  // namespace envmap

// gl-egl and gles-egl: an OpenGL 4.5 core or an OpenGL ES 3.2 context through EGL, headless: each
// device of EGL_EXT_platform_device (EGL_MESA_device_software is llvmpipe; a GPU's driver lists its
// own), or, where no device is listed, EGL_MESA_platform_surfaceless. No config
// (EGL_KHR_no_config_context) and no surface (EGL_KHR_surfaceless_context): the GL backend
// renders into its own FBO. The GL functions come from eglGetProcAddress
// (EGL_KHR_get_all_proc_addresses).
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>

#include <cctype>
#include <map>

#include <fmt/format.h>

#include "backends.hpp"
#include "gl_context.hpp"

namespace envmap {
namespace {

template <typename F>
F eglProc(const char* name) {
  return reinterpret_cast<F>(eglGetProcAddress(name));
}

std::string eglError(const char* what) {
  return fmt::format("{} failed: EGL error 0x{:04x}", what, eglGetError());
}

// A display to make contexts on: a device's, or the surfaceless platform's.
struct EglDisplay {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string platform;  // "EGL device 0", "EGL surfaceless"
};

// Every display EGL offers: one per device, else the surfaceless one.
std::vector<EglDisplay> eglDisplays(std::string& why) {
  std::vector<EglDisplay> out;
  const char* clientExts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!clientExts) {
    why = "EGL has no client extensions (no EGL_EXT_platform_base)";
    return out;
  }
  const std::string exts = clientExts;
  auto getDisplay = eglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!getDisplay) {
    why = "EGL has no eglGetPlatformDisplayEXT";
    return out;
  }
  auto queryDevices = eglProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  if (exts.find("EGL_EXT_platform_device") != std::string::npos && queryDevices) {
    EGLDeviceEXT devices[16];
    EGLint n = 0;
    if (queryDevices(16, devices, &n))
      for (EGLint k = 0; k < n; ++k)
        if (EGLDisplay d = getDisplay(EGL_PLATFORM_DEVICE_EXT, devices[k], nullptr))
          out.push_back({d, fmt::format("EGL device {}", k)});
  }
  if (out.empty() && exts.find("EGL_MESA_platform_surfaceless") != std::string::npos)
    if (EGLDisplay d = getDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr))
      out.push_back({d, "EGL surfaceless"});
  if (out.empty()) why = "EGL offers no device and no surfaceless platform";
  return out;
}

class EglContext final : public GlContext {
 public:
  // compat: a compatibility-profile context on a display another context initialized (and
  // terminates).
  EglContext(const EglDisplay& d, bool es, bool compat = false)
      : display_(d.display), platform_(d.platform), es_(es) {
    if (compat) {
      if (!eglBindAPI(EGL_OPENGL_API)) throw DriverError(eglError("eglBindAPI"));
      const EGLint attribs[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
      context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
      if (context_ == EGL_NO_CONTEXT)
        throw DriverError(fmt::format("{}: no OpenGL compatibility-profile context ({})", platform_,
                                      eglError("eglCreateContext")));
      return;
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display_, &major, &minor)) throw DriverError(eglError("eglInitialize"));
    initialized_ = true;
    const std::string exts = eglQueryString(display_, EGL_EXTENSIONS);
    for (const char* need : {"EGL_KHR_no_config_context", "EGL_KHR_surfaceless_context"})
      if (exts.find(need) == std::string::npos)
        throw DriverError(fmt::format("{} has no {}", platform_, need));
    if (!eglBindAPI(api())) throw DriverError(eglError("eglBindAPI"));
    const EGLint gl[] = {EGL_CONTEXT_MAJOR_VERSION,
                         4,
                         EGL_CONTEXT_MINOR_VERSION,
                         5,
                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                         EGL_NONE};
    const EGLint gles[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2, EGL_NONE};
    context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, es_ ? gles : gl);
    if (context_ == EGL_NO_CONTEXT)
      throw DriverError(fmt::format("{}: no {} context ({})", platform_,
                                    es_ ? "OpenGL ES 3.2" : "OpenGL 4.5 core",
                                    eglError("eglCreateContext")));
  }
  ~EglContext() override {
    if (context_ != EGL_NO_CONTEXT) {
      if (eglGetCurrentContext() == context_)
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
    }
    if (initialized_) eglTerminate(display_);
  }
  void makeCurrent() override {
    if (eglGetCurrentContext() == context_ && eglQueryAPI() == api()) return;
    eglBindAPI(api());
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw DriverError(eglError("eglMakeCurrent"));
  }
  void* proc(const char* name) const override {
    return reinterpret_cast<void*>(eglGetProcAddress(name));
  }
  std::string platform() const override { return platform_; }
  bool es() const override { return es_; }
  std::unique_ptr<GlContext> compatibility() override {
    if (es_) throw DriverError("OpenGL ES has no compatibility profile");
    return std::make_unique<EglContext>(EglDisplay{display_, platform_}, false, true);
  }
  EGLenum api() const { return es_ ? EGL_OPENGL_ES_API : EGL_OPENGL_API; }

  // The renderer's name, as the suite's name for the device: "llvmpipe", "nvidia", ...
  std::string slug() {
    makeCurrent();
    auto getString = eglProc<PFNGLGETSTRINGPROC>("glGetString");
    const auto* r = getString ? reinterpret_cast<const char*>(getString(GL_RENDERER)) : nullptr;
    std::string slug;
    for (const char* c = r ? r : ""; *c && !std::isspace(static_cast<unsigned char>(*c)); ++c)
      if (std::isalnum(static_cast<unsigned char>(*c))) slug += char(std::tolower(*c));
    return slug.empty() ? "device" : slug;
  }

 private:
  EGLDisplay display_;
  std::string platform_;
  bool es_;
  bool initialized_ = false;
  EGLContext context_ = EGL_NO_CONTEXT;
};

// (slug, display) for every display with the context wanted; `why` when there is none.
std::vector<std::pair<std::string, EglDisplay>> eglDevices(bool es, std::string& why) {
  std::vector<std::pair<std::string, EglDisplay>> out;
  std::vector<std::string> tried;
  for (const EglDisplay& d : eglDisplays(why)) try {
      out.emplace_back(EglContext(d, es).slug(), d);
    } catch (const DriverError& e) {
      tried.push_back(e.what());
    }
  std::map<std::string, int> uses, next;  // two of one kind: "nvidia-0", "nvidia-1"
  for (const auto& [slug, d] : out) ++uses[slug];
  for (auto& [slug, d] : out)
    if (uses[slug] > 1) slug += fmt::format("-{}", next[slug]++);
  if (out.empty() && !tried.empty()) why = fmt::format("{}", fmt::join(tried, "; "));
  return out;
}

}  // namespace

std::unique_ptr<Driver> createEglDriver(const DriverOptions& options, std::string_view slug,
                                        bool es) {
  const std::string backend = es ? "gles-egl" : "gl-egl";
  std::string why;
  std::vector<std::string> names;
  for (const auto& [name, d] : eglDevices(es, why)) {
    const bool wanted =
        !slug.empty() ? name == slug : options.device.empty() || name == options.device;
    if (wanted) return createGlDriver(std::make_unique<EglContext>(d, es), backend + "/" + name);
    names.push_back(backend + "/" + name);
  }
  if (names.empty()) throw DriverError(why);
  throw DriverError(
      fmt::format("no EGL device {} '{}' (devices: {})", slug.empty() ? "named" : "is",
                  slug.empty() ? options.device : std::string(slug), fmt::join(names, "; ")));
}

std::vector<std::pair<std::string, std::string>> eglDriverNames(bool es) {
  std::string why;
  std::vector<std::pair<std::string, std::string>> names;
  for (const auto& [name, d] : eglDevices(es, why))
    names.emplace_back((es ? "gles-egl/" : "gl-egl/") + name, d.platform);
  if (names.empty()) throw DriverError(why);
  return names;
}

}  // namespace envmap

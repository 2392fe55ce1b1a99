#include "envmap/driver.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "backends.hpp"

namespace envmap {

namespace {

// The backends, one row each: its name, whether it names devices ("vulkan/<device>"), and
// either why it is missing from this build or how it starts and what it offers here.
struct Backend {
  std::string_view name;
  bool devices;         // full names are "<name>/<device>"; else the name alone
  const char* missing;  // not compiled in: why; else null
  std::unique_ptr<Driver> (*create)(const DriverOptions&, std::string_view device);
  std::vector<DriverOffer> (*offers)();
};

[[maybe_unused]] std::vector<DriverOffer> eglOffers(bool es) {
  std::vector<DriverOffer> offers;
  for (const auto& [name, device] : eglDriverNames(es)) offers.push_back({name, device, "", ""});
  return offers;
}

const std::vector<Backend>& backends() {
  static const std::vector<Backend> table = {
#ifdef ENVMAP_HAVE_GL_OSMESA
      {"gl-osmesa", false, nullptr,
       [](const DriverOptions& o, std::string_view) { return createGlOsmesaDriver(o); },
       [] {
         return std::vector<DriverOffer>{{"gl-osmesa", "", "", ""}};
       }},
#else
      {"gl-osmesa", false, "not compiled in (OSMesa was not found at build time)", nullptr,
       nullptr},
#endif
#ifdef ENVMAP_HAVE_GL_EGL
      {"gl-egl", true, nullptr,
       [](const DriverOptions& o, std::string_view d) { return createEglDriver(o, d, false); },
       [] { return eglOffers(false); }},
      {"gles-egl", true, nullptr,
       [](const DriverOptions& o, std::string_view d) { return createEglDriver(o, d, true); },
       [] { return eglOffers(true); }},
#else
      {"gl-egl", true, "not compiled in (EGL was not found at build time)", nullptr, nullptr},
      {"gles-egl", true, "not compiled in (EGL was not found at build time)", nullptr, nullptr},
#endif
#ifdef ENVMAP_HAVE_VULKAN
      {"vulkan", true, nullptr,
       [](const DriverOptions& o, std::string_view d) { return createVulkanDriver(o, d); },
       [] { return vulkanDriverNames(); }},
#else
      {"vulkan", true, "not compiled in (Vulkan or glslang was not found at build time)", nullptr,
       nullptr},
#endif
  };
  return table;
}

const Backend* backendOf(std::string_view name) {
  const std::string_view backend = name.substr(0, name.find('/'));
  for (const Backend& b : backends())
    if (b.name == backend)
      return (b.devices ? name.size() != backend.size() + 1 : name == backend) ? &b : nullptr;
  return nullptr;
}

// Drivers started so far in this process (a variant must be the first).
int driversStarted = 0;

// zink's start probes for a Wayland display, and libwayland prints "XDG_RUNTIME_DIR is invalid
// or not set" to stderr where the variable is unset (a CI job, a container). An empty runtime
// folder of this process's own (mode 0700, as the XDG base directory specification asks) keeps
// stderr for what the driver itself says; the probe finds no display either way. The folder is
// removed once the driver has started (returned: the folder made, to remove then).
std::string giveRuntimeDir() {
  if (const char* d = std::getenv("XDG_RUNTIME_DIR"); d && *d) return "";
  std::string dir = (std::filesystem::temp_directory_path() / "envmap-conform-XXXXXX").string();
  if (!mkdtemp(dir.data())) return "";  // then the message stays: harmless
  setenv("XDG_RUNTIME_DIR", dir.c_str(), 1);
  return dir;
}

}  // namespace

const std::vector<DriverVariant>& driverVariants() {
  // Mesa reads these as its libraries load: zink's loader override (Mesa's "zink" page),
  // softpipe's driver choice and the version override it needs (GALLIUM_DRIVER,
  // MESA_GL_VERSION_OVERRIDE in Mesa's environment variables list), and gallivm's performance
  // switches (GALLIVM_PERF there).
  static const std::vector<std::string> kMip = {
      "lod/*", "grad/*", "mip/*", "bias/*", "query-lod/*", "methods/mip/*", "upload/*-mip-*"};
  // softpipe's: the cube sampler without the mip chain (its level of detail, methods and scenes
  // not yet triaged; so the arrays' mip chains neither).
  static const std::vector<std::string> kSampler = {
      "lookup/*",     "linear/*",      "linear-corners/*",  "gather/*",         "compare/*",
      "wrap/*",       "array/layer-*", "array/linear-*",    "array/lookup-*",   "array/gather-*",
      "array/wrap-*", "format/*",      "upload/*-lookup-*", "upload/*-rgba8-*", "upload/*-faces",
      "render/*",     "texgen/*"};
  static const std::vector<DriverVariant> table = {
      {"gl-egl/zink",
       "gl-egl/zink",
       {"gl-egl/llvmpipe", "vulkan/lavapipe"},
       {{"MESA_LOADER_DRIVER_OVERRIDE", "zink"}, {"LIBGL_ALWAYS_SOFTWARE", "1"}},
       "zink: OpenGL 4.6 over lavapipe's Vulkan, through EGL",
       {}},
      {"gles-egl/zink",
       "gles-egl/zink",
       {"gles-egl/llvmpipe", "vulkan/lavapipe"},
       {{"MESA_LOADER_DRIVER_OVERRIDE", "zink"}, {"LIBGL_ALWAYS_SOFTWARE", "1"}},
       "zink: OpenGL ES 3.2 over lavapipe's Vulkan, through EGL",
       {}},
      {"gl-egl/softpipe",
       "gl-egl/softpipe",
       {"gl-egl/llvmpipe"},
       {{"GALLIUM_DRIVER", "softpipe"},
        {"LIBGL_ALWAYS_SOFTWARE", "1"},
        {"MESA_GL_VERSION_OVERRIDE", "4.5"},
        {"MESA_GLSL_VERSION_OVERRIDE", "450"}},
       "softpipe: Mesa's reference rasterizer through EGL, its OpenGL version raised to 4.5 core "
       "by MESA_GL_VERSION_OVERRIDE (it offers no 4.5 core context alone); the cube sampler's "
       "cases",
       kSampler},
      {"vulkan/lavapipe+brilinear",
       "vulkan/lavapipe",
       {"vulkan/lavapipe"},
       {{"GALLIVM_PERF", "brilinear"}},
       "lavapipe with GALLIVM_PERF=brilinear: between levels, LINEAR only near the middle",
       kMip},
      {"vulkan/lavapipe+rho-approx",
       "vulkan/lavapipe",
       {"vulkan/lavapipe"},
       {{"GALLIVM_PERF", "rho_approx"}},
       "lavapipe with GALLIVM_PERF=rho_approx: a cheaper scale factor",
       kMip},
      {"vulkan/lavapipe+no-quad-lod",
       "vulkan/lavapipe",
       {"vulkan/lavapipe"},
       {{"GALLIVM_PERF", "no_quad_lod"}},
       "lavapipe with GALLIVM_PERF=no_quad_lod: lambda per pixel, not per quad",
       kMip},
  };
  return table;
}

const DriverVariant* variantOf(std::string_view name) {
  for (const DriverVariant& v : driverVariants())
    if (v.name == name) return &v;
  return nullptr;
}

std::vector<std::string> driverNames() {
  std::vector<std::string> names;
  for (const Backend& b : backends()) names.emplace_back(b.name);
  return names;
}

bool knownDriverName(std::string_view name) {
  return backendOf(name) != nullptr;
}

namespace {

DriverStart startBackend(std::string_view name, const DriverOptions& options) {
  ++driversStarted;
  const Backend* b = backendOf(name);
  if (!b)
    return {nullptr,
            fmt::format("unknown driver '{}' (known: {})", name, fmt::join(driverNames(), ", "))};
  if (b->missing) return {nullptr, b->missing};
  try {
    return {b->create(options, name == b->name ? "" : name.substr(b->name.size() + 1)), ""};
  } catch (const DriverError& e) {
    return {nullptr, fmt::format("not available here: {}", e.what())};
  }
}

}  // namespace

DriverStart createDriver(std::string_view name, const DriverOptions& options) {
  if (const DriverVariant* v = variantOf(name)) {
    if (driversStarted > 0)
      return {nullptr,
              fmt::format("not available here: {} needs a process that has started no driver "
                          "before (its settings are read as the driver loads)",
                          v->name)};
    std::string runtimeDir;
    for (const auto& [key, value] : v->env) {
      setenv(key.c_str(), value.c_str(), 1);
      if (key == "MESA_LOADER_DRIVER_OVERRIDE" && value == "zink") runtimeDir = giveRuntimeDir();
    }
    DriverStart start = startBackend(v->start, options);
    if (!runtimeDir.empty()) std::filesystem::remove(runtimeDir);
    if (start.driver && start.driver->identity().name != v->start)
      return {nullptr, fmt::format("not available here: {} started as {}", v->name,
                                   start.driver->identity().name)};
    std::string note;  // a version the suite raised, not the driver's own
    for (const auto& [key, value] : v->env)
      if (key == "MESA_GL_VERSION_OVERRIDE") note = "raised by " + key + "=" + value;
    if (start.driver) start.driver->answerAs(v->name, note);
    return start;
  }
  return startBackend(name, options);
}

std::vector<DriverOffer> offeredDrivers() {
  std::vector<DriverOffer> offers;
  for (const Backend& b : backends()) {
    if (b.missing) {
      offers.push_back({std::string(b.name), "", b.missing, ""});
      continue;
    }
    try {
      for (DriverOffer& o : b.offers()) offers.push_back(std::move(o));
    } catch (const DriverError& e) {
      offers.push_back(
          {std::string(b.name), "", fmt::format("not available here: {}", e.what()), ""});
    }
  }
  // Each variant where everything it runs on is offered (else nothing of it exists here).
  for (const DriverVariant& v : driverVariants()) {
    auto offered = [&](const std::string& need) {
      return std::find_if(offers.begin(), offers.end(),
                          [&](const DriverOffer& o) { return o.name == need && o.reason.empty(); });
    };
    if (!std::all_of(v.needs.begin(), v.needs.end(),
                     [&](const std::string& n) { return offered(n) != offers.end(); }))
      continue;
    const std::string icd = offered(v.needs.back())->icd;
    offers.push_back({v.name, v.what, "", icd});
  }
  return offers;
}

std::optional<std::string> resolveDriver(std::string_view requested, const DriverOptions& options,
                                         const std::vector<DriverOffer>& offers,
                                         std::string& reason) {
  const std::string_view backend = requested.substr(0, requested.find('/'));
  std::vector<std::string> offered;
  for (const DriverOffer& o : offers) {
    if (o.name.substr(0, o.name.find('/')) != backend) continue;
    if (!o.reason.empty()) {
      reason = o.reason;
      return std::nullopt;
    }
    const std::string_view slug =
        o.name.size() > backend.size() ? std::string_view(o.name).substr(backend.size() + 1) : "";
    const bool fits = requested != backend ? o.name == requested
                                           : options.device.empty() || slug == options.device ||
                                                 o.device.find(options.device) != std::string::npos;
    if (fits) return o.name;
    offered.push_back(o.device.empty() ? o.name : fmt::format("{} ({})", o.name, o.device));
  }
  if (offered.empty())
    reason =
        fmt::format("unknown driver '{}' (known: {})", requested, fmt::join(driverNames(), ", "));
  else if (requested == backend)
    reason = fmt::format("no {} device named or containing '{}' (offered: {})", backend,
                         options.device, fmt::join(offered, "; "));
  else
    reason = fmt::format("no driver {} here (offered: {})", requested, fmt::join(offered, "; "));
  return std::nullopt;
}

std::string driverFileStem(std::string_view name) {
  std::string stem(name);
  for (char& c : stem)
    if (c == '/') c = '-';
  return stem;
}

}  // namespace envmap

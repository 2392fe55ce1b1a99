#include "envmap/driver.hpp"

#include <fmt/format.h>

#include "backends.hpp"

namespace envmap {

std::vector<std::string> driverNames() {
  return {"gl-osmesa", "vulkan"};
}

DriverStart createDriver(std::string_view name, const DriverOptions& options) {
  try {
    if (name == "gl-osmesa") {
#ifdef ENVMAP_HAVE_GL_OSMESA
      return {createGlOsmesaDriver(options), ""};
#else
      return {nullptr, "not compiled in (OSMesa was not found at build time)"};
#endif
    }
    if (name == "vulkan") {
#ifdef ENVMAP_HAVE_VULKAN
      return {createVulkanDriver(options), ""};
#else
      return {nullptr, "not compiled in (Vulkan or glslang was not found at build time)"};
#endif
    }
  } catch (const DriverError& e) {
    return {nullptr, fmt::format("not available here: {}", e.what())};
  }
  return {nullptr,
          fmt::format("unknown driver '{}' (known: {})", name, fmt::join(driverNames(), ", "))};
}

}  // namespace envmap

// The backends' entry points, for the factory only. Each throws DriverError with the reason
// when its API cannot start here.
#pragma once

#include <memory>

#include "envmap/driver.hpp"

namespace envmap {

std::unique_ptr<Driver> createGlOsmesaDriver(const DriverOptions& options);
std::unique_ptr<Driver> createVulkanDriver(const DriverOptions& options);

}  // namespace envmap

// Which Vulkan devices this machine can reach, and a name for each. The loader's own ICDs come
// first (it honours VK_ICD_FILENAMES / VK_DRIVER_FILES), then ICDs it does not search by
// default: each JSON manifest named in ENVMAP_VULKAN_ICDS (colon-separated), then SwiftShader
// as Debian's chromium package ships it (unless VK_ICD_FILENAMES or VK_DRIVER_FILES is set:
// then the user chose). A device reached twice (same device and driver UUIDs)
// is listed once.
#pragma once

#include <vulkan/vulkan.h>

#include <string>
#include <vector>

namespace envmap {

struct VulkanDevice {
  std::string slug;    // "lavapipe", "swiftshader", "nvidia", ...: the driver's name in the suite
  std::string name;    // VkPhysicalDeviceProperties::deviceName
  std::string icd;     // the manifest to load it from; empty: the loader's own search
  uint32_t index = 0;  // among the physical devices that search enumerates
};

// Every device; throws DriverError when no ICD yields one, with what was tried.
std::vector<VulkanDevice> vulkanDevices();

// While alive, the loader searches only `icd` (when not empty): VK_ICD_FILENAMES and
// VK_DRIVER_FILES point at it, VK_ADD_DRIVER_FILES is unset; all three are restored after.
class IcdOverride {
 public:
  explicit IcdOverride(const std::string& icd);
  ~IcdOverride();
  IcdOverride(const IcdOverride&) = delete;
  IcdOverride& operator=(const IcdOverride&) = delete;

 private:
  struct Saved {
    const char* name;
    bool set;
    std::string value;
  };
  std::vector<Saved> saved_;
};

// An instance for enumerating and running devices (Vulkan 1.2 where the loader has it), and
// the API version it was created with. With `validation`, the Khronos validation layer with
// synchronization validation and VK_EXT_debug_utils (DriverError when the layer is missing).
VkInstance createVulkanInstance(uint32_t& apiVersion, bool validation = false);

// ENVMAP_VULKAN_VALIDATION=1: drivers run under the Khronos validation layer, and any error it
// reports fails the run that caused it (vulkan_driver.cpp).
bool validationRequested();

}  // namespace envmap

#include "vulkan_devices.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include <fmt/format.h>

#include "envmap/driver.hpp"

namespace envmap {
namespace {

// Manifests the loader does not search by default; chromium's folder holds SwiftShader's.
std::vector<std::string> extraIcds() {
  std::vector<std::string> icds;
  if (const char* list = std::getenv("ENVMAP_VULKAN_ICDS"))
    for (std::string rest = list; !rest.empty();) {
      const size_t colon = rest.find(':');
      if (const std::string one = rest.substr(0, colon); !one.empty()) icds.push_back(one);
      rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
    }
  // Where the user chose the loader's ICDs, those and ENVMAP_VULKAN_ICDS are all.
  if (std::getenv("VK_ICD_FILENAMES") || std::getenv("VK_DRIVER_FILES")) return icds;
  for (const char* known : {"/usr/lib/chromium/vk_swiftshader_icd.json"})
    if (std::filesystem::exists(known)) icds.emplace_back(known);
  return icds;
}

// The suite's name for a driver: the common name of its VkDriverId, else the device's name.
std::string slugOf(VkDriverId id, const char* deviceName) {
  static const std::map<VkDriverId, const char*> known = {
      {VK_DRIVER_ID_MESA_LLVMPIPE, "lavapipe"},
      {VK_DRIVER_ID_GOOGLE_SWIFTSHADER, "swiftshader"},
      {VK_DRIVER_ID_NVIDIA_PROPRIETARY, "nvidia"},
      {VK_DRIVER_ID_MESA_NVK, "nvk"},
      {VK_DRIVER_ID_MESA_RADV, "radv"},
      {VK_DRIVER_ID_AMD_PROPRIETARY, "amd"},
      {VK_DRIVER_ID_AMD_OPEN_SOURCE, "amdvlk"},
      {VK_DRIVER_ID_INTEL_OPEN_SOURCE_MESA, "anv"},
      {VK_DRIVER_ID_INTEL_PROPRIETARY_WINDOWS, "intel"},
      {VK_DRIVER_ID_MESA_TURNIP, "turnip"},
      {VK_DRIVER_ID_QUALCOMM_PROPRIETARY, "qualcomm"},
      {VK_DRIVER_ID_ARM_PROPRIETARY, "mali"},
      {VK_DRIVER_ID_MESA_PANVK, "panvk"},
      {VK_DRIVER_ID_BROADCOM_PROPRIETARY, "broadcom"},
      {VK_DRIVER_ID_MESA_V3DV, "v3dv"},
      {VK_DRIVER_ID_MESA_VENUS, "venus"},
      {VK_DRIVER_ID_MESA_DOZEN, "dozen"},
      {VK_DRIVER_ID_MOLTENVK, "moltenvk"},
      {VK_DRIVER_ID_IMAGINATION_PROPRIETARY, "powervr"},
  };
  if (auto it = known.find(id); it != known.end()) return it->second;
  std::string slug;
  for (const char* c = deviceName; *c; ++c) {
    const unsigned char ch = static_cast<unsigned char>(*c);
    if (std::isalnum(ch))
      slug += char(std::tolower(ch));
    else if (!slug.empty() && slug.back() != '-')
      slug += '-';
  }
  while (!slug.empty() && slug.back() == '-') slug.pop_back();
  return slug.empty() ? "device" : slug;
}

}  // namespace

IcdOverride::IcdOverride(const std::string& icd) {
  if (icd.empty()) return;
  for (const char* name : {"VK_ICD_FILENAMES", "VK_DRIVER_FILES", "VK_ADD_DRIVER_FILES"}) {
    const char* v = std::getenv(name);
    saved_.push_back({name, v != nullptr, v ? v : ""});
  }
  setenv("VK_ICD_FILENAMES", icd.c_str(), 1);
  setenv("VK_DRIVER_FILES", icd.c_str(), 1);
  unsetenv("VK_ADD_DRIVER_FILES");
}

IcdOverride::~IcdOverride() {
  for (const Saved& s : saved_)
    if (s.set)
      setenv(s.name, s.value.c_str(), 1);
    else
      unsetenv(s.name);
}

bool validationRequested() {
  const char* v = std::getenv("ENVMAP_VULKAN_VALIDATION");
  return v && std::string_view(v) == "1";
}

VkInstance createVulkanInstance(uint32_t& apiVersion, bool validation) {
  uint32_t loaderVersion = VK_API_VERSION_1_0;
  if (auto enumerate = reinterpret_cast<PFN_vkEnumerateInstanceVersion>(
          vkGetInstanceProcAddr(nullptr, "vkEnumerateInstanceVersion")))
    enumerate(&loaderVersion);
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "envmap-conform";
  app.apiVersion = std::min<uint32_t>(loaderVersion, VK_API_VERSION_1_2);
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;
  const char* layer = "VK_LAYER_KHRONOS_validation";
  const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
  const VkValidationFeatureEnableEXT enables[] = {
      VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;
  if (validation) {
    uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    if (std::none_of(layers.begin(), layers.end(), [&](const VkLayerProperties& l) {
          return std::string_view(l.layerName) == layer;
        }))
      throw DriverError("validation requested, but VK_LAYER_KHRONOS_validation is not installed");
    info.enabledLayerCount = 1;
    info.ppEnabledLayerNames = &layer;
    info.enabledExtensionCount = 1;
    info.ppEnabledExtensionNames = &extension;
    info.pNext = &features;
  }
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&info, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw DriverError("no Vulkan ICD found (install one, or point VK_ICD_FILENAMES at its JSON)");
  if (r != VK_SUCCESS)
    throw DriverError(fmt::format("vkCreateInstance failed: VkResult {}", int(r)));
  apiVersion = app.apiVersion;
  return instance;
}

std::vector<VulkanDevice> vulkanDevices() {
  std::vector<VulkanDevice> devices;
  std::set<std::string> seen;  // device UUID + driver UUID
  std::vector<std::string> tried;
  std::vector<std::string> sources = {""};
  for (const std::string& icd : extraIcds()) sources.push_back(icd);
  for (const std::string& icd : sources) {
    const std::string what = icd.empty() ? "the loader's ICDs" : icd;
    VkInstance instance = VK_NULL_HANDLE;
    uint32_t api = 0;
    try {
      IcdOverride use(icd);
      instance = createVulkanInstance(api);
    } catch (const DriverError& e) {
      tried.push_back(fmt::format("{}: {}", what, e.what()));
      continue;
    }
    uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> physical(count);
    if (count) vkEnumeratePhysicalDevices(instance, &count, physical.data());
    if (physical.empty()) tried.push_back(fmt::format("{}: no physical device", what));
    for (uint32_t k = 0; k < physical.size(); ++k) {
      VkPhysicalDeviceProperties p;
      vkGetPhysicalDeviceProperties(physical[k], &p);
      VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
      VkPhysicalDeviceIDProperties ids{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ID_PROPERTIES};
      VkDriverId driverId = VkDriverId(0);
      std::string uuid(reinterpret_cast<const char*>(p.pipelineCacheUUID), VK_UUID_SIZE);
      uuid += p.deviceName;
      if (api >= VK_API_VERSION_1_2 && p.apiVersion >= VK_API_VERSION_1_2) {
        ids.pNext = &driver;
        VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
        p2.pNext = &ids;
        vkGetPhysicalDeviceProperties2(physical[k], &p2);
        driverId = driver.driverID;
        uuid = std::string(reinterpret_cast<const char*>(ids.deviceUUID), VK_UUID_SIZE) +
               std::string(reinterpret_cast<const char*>(ids.driverUUID), VK_UUID_SIZE);
      }
      if (!seen.insert(uuid).second) continue;
      devices.push_back({slugOf(driverId, p.deviceName), p.deviceName, icd, k});
    }
    vkDestroyInstance(instance, nullptr);
  }
  // Two devices of one driver (two GPUs): "nvidia-0", "nvidia-1".
  std::map<std::string, int> uses;
  for (const VulkanDevice& d : devices) ++uses[d.slug];
  std::map<std::string, int> next;
  for (VulkanDevice& d : devices)
    if (uses[d.slug] > 1) d.slug += fmt::format("-{}", next[d.slug]++);
  if (devices.empty())
    throw DriverError(fmt::format("no Vulkan device ({})", fmt::join(tried, "; ")));
  return devices;
}

}  // namespace envmap

// vulkan: any Vulkan ICD through the loader (which honours VK_ICD_FILENAMES / VK_DRIVER_FILES).
// Fragment stage: a full-screen triangle into RGBA32F colour attachments, copied to a host
// buffer. Compute stage: a storage buffer. Every submission is waited for before the next, so
// one descriptor set and one command buffer serve all runs.
#include <vulkan/vulkan.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstring>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "backends.hpp"
#include "glsl_to_spirv.hpp"
#include "vulkan_devices.hpp"

namespace envmap {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void vk(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw DriverError(fmt::format("{} failed: VkResult {}", what, int(r)));
}

std::string versionString(uint32_t v) {
  return fmt::format("{}.{}.{}", VK_API_VERSION_MAJOR(v), VK_API_VERSION_MINOR(v),
                     VK_API_VERSION_PATCH(v));
}

constexpr VkFormat kTargetFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkDeviceSize kVec4 = sizeof(glm::vec4);

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;
  VkDeviceSize size = 0;
};

struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;                      // 2D, or CUBE for a cube-compatible image
  VkImageView layers = VK_NULL_HANDLE;                    // a cube's six layers as a 2D array
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;  // DEPTH for a depth format
};

// Each texel format's Vulkan format.
constexpr VkFormat kFormats[kTexelFormatCount] = {VK_FORMAT_R32G32B32A32_SFLOAT,
                                                  VK_FORMAT_R16G16B16A16_SFLOAT,
                                                  VK_FORMAT_A2B10G10R10_UNORM_PACK32,
                                                  VK_FORMAT_R8G8B8A8_UNORM,
                                                  VK_FORMAT_D32_SFLOAT,
                                                  VK_FORMAT_D16_UNORM,
                                                  VK_FORMAT_R8G8B8A8_SNORM,
                                                  VK_FORMAT_R5G6B5_UNORM_PACK16,
                                                  VK_FORMAT_R4G4B4A4_UNORM_PACK16,
                                                  VK_FORMAT_R5G5B5A1_UNORM_PACK16,
                                                  VK_FORMAT_R8G8B8A8_SRGB,
                                                  VK_FORMAT_E5B9G9R9_UFLOAT_PACK32,
                                                  VK_FORMAT_B10G11R11_UFLOAT_PACK32,
                                                  VK_FORMAT_R8G8B8A8_UINT,
                                                  VK_FORMAT_R8G8B8A8_SINT,
                                                  VK_FORMAT_R32G32B32A32_UINT,
                                                  VK_FORMAT_R32G32B32A32_SINT,
                                                  VK_FORMAT_BC1_RGB_UNORM_BLOCK,
                                                  VK_FORMAT_BC3_UNORM_BLOCK,
                                                  VK_FORMAT_BC7_UNORM_BLOCK,
                                                  VK_FORMAT_ETC2_R8G8B8A8_UNORM_BLOCK};
static_assert(kFormats[kTexelFormatCount - 1] != VK_FORMAT_UNDEFINED, "a format for each");
// Their names, for a reason the device gives none.
constexpr const char* kFormatNames[kTexelFormatCount] = {
    "R32G32B32A32_SFLOAT",     "R16G16B16A16_SFLOAT", "A2B10G10R10_UNORM_PACK32",
    "R8G8B8A8_UNORM",          "D32_SFLOAT",          "D16_UNORM",
    "R8G8B8A8_SNORM",          "R5G6B5_UNORM_PACK16", "R4G4B4A4_UNORM_PACK16",
    "R5G5B5A1_UNORM_PACK16",   "R8G8B8A8_SRGB",       "E5B9G9R9_UFLOAT_PACK32",
    "B10G11R11_UFLOAT_PACK32", "R8G8B8A8_UINT",       "R8G8B8A8_SINT",
    "R32G32B32A32_UINT",       "R32G32B32A32_SINT",   "BC1_RGB_UNORM_BLOCK",
    "BC3_UNORM_BLOCK",         "BC7_UNORM_BLOCK",     "ETC2_R8G8B8A8_UNORM_BLOCK"};

class VulkanDriver final : public Driver {
 public:
  explicit VulkanDriver(const VulkanDevice& device) {
    try {
      {
        IcdOverride use(device.icd);
        instance_ = createVulkanInstance(instanceVersion_, validationRequested());
      }
      if (validationRequested()) createMessenger();
      pickDevice(device);
      createDevice();
      createSharedObjects();
      checkValidation("starting the device");
    } catch (...) {
      release();
      throw;
    }
  }

  ~VulkanDriver() override { release(); }

 private:
  // --- start-up and shut-down -------------------------------------------------------------

  // Destroys whatever exists; null handles are no-ops, so a half-built driver is released too.
  void release() {
    if (!device_) {
      destroyMessenger();
      if (instance_) vkDestroyInstance(instance_, nullptr);
      return;
    }
    vkDeviceWaitIdle(device_);
    for (auto& [key, p] : pipelines_) vkDestroyPipeline(device_, p, nullptr);
    for (auto& [key, p] : scenePipelines_) vkDestroyPipeline(device_, p, nullptr);
    for (auto& [key, p] : renderPipelines_) vkDestroyPipeline(device_, p, nullptr);
    vkDestroyRenderPass(device_, multiviewPass_, nullptr);
    for (auto& [key, c] : cubes_) destroy(c);
    for (auto& [key, m] : maps_) destroy(m);
    for (int a = 0; a < 2; ++a) {
      vkDestroyFramebuffer(device_, framebuffers_[a], nullptr);
      vkDestroyRenderPass(device_, renderPasses_[a], nullptr);
      destroy(targets_[a]);
    }
    for (Buffer* b : {&inputs_, &params_, &outputs_, &readback_, &staging_}) destroy(*b);
    for (auto& [key, sampler] : samplers_) vkDestroySampler(device_, sampler, nullptr);
    vkDestroyDescriptorPool(device_, descriptorPool_, nullptr);
    vkDestroyPipelineLayout(device_, pipelineLayout_, nullptr);
    vkDestroyDescriptorSetLayout(device_, setLayout_, nullptr);
    vkDestroyPipelineLayout(device_, renderLayout_, nullptr);
    vkDestroyDescriptorSetLayout(device_, renderSetLayout_, nullptr);
    vkDestroyFence(device_, fence_, nullptr);
    vkDestroyCommandPool(device_, commandPool_, nullptr);
    vkDestroyDevice(device_, nullptr);
    destroyMessenger();
    vkDestroyInstance(instance_, nullptr);
  }

  void pickDevice(const VulkanDevice& device) {
    uint32_t count = 0;
    vk(vkEnumeratePhysicalDevices(instance_, &count, nullptr), "vkEnumeratePhysicalDevices");
    std::vector<VkPhysicalDevice> devices(count);
    vk(vkEnumeratePhysicalDevices(instance_, &count, devices.data()), "vkEnumeratePhysicalDevices");
    if (device.index < devices.size()) {
      physical_ = devices[device.index];
      vkGetPhysicalDeviceProperties(physical_, &properties_);
    }
    if (!physical_ || device.name != properties_.deviceName)
      throw DriverError(fmt::format("Vulkan device '{}' is gone", device.name));
    limits_ = properties_.limits;

    uint32_t families = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &families, nullptr);
    std::vector<VkQueueFamilyProperties> props(families);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &families, props.data());
    const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    for (family_ = 0; family_ < families && (props[family_].queueFlags & need) != need;) ++family_;
    if (family_ == families)
      throw DriverError(fmt::format("{} has no graphics+compute queue", properties_.deviceName));

    std::string driverVersion = fmt::format("driverVersion 0x{:08x}", properties_.driverVersion);
    if (VK_API_VERSION_MINOR(properties_.apiVersion) >= 2 &&
        instanceVersion_ >= VK_API_VERSION_1_2) {
      VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
      VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
      p2.pNext = &driver;
      vkGetPhysicalDeviceProperties2(physical_, &p2);
      driverVersion = driver.driverInfo[0] ? driver.driverInfo : driver.driverName;
    }
    id_ = {"vulkan/" + device.slug,
           "Vulkan " + versionString(properties_.apiVersion),
           properties_.deviceName,
           driverVersion,
           int(limits_.subTexelPrecisionBits),
           int(limits_.mipmapPrecisionBits)};
  }

  // --- validation (ENVMAP_VULKAN_VALIDATION=1) ---------------------------------------------

  static VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                  VkDebugUtilsMessageTypeFlagsEXT,
                                                  const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                  void* self) {
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT)
      static_cast<VulkanDriver*>(self)->validationErrors_.emplace_back(
          data->pMessage ? data->pMessage : "(no message)");
    return VK_FALSE;
  }

  // A messenger for the layer's errors, checked to work: a message submitted to it arrives.
  void createMessenger() {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    auto submit = reinterpret_cast<PFN_vkSubmitDebugUtilsMessageEXT>(
        vkGetInstanceProcAddr(instance_, "vkSubmitDebugUtilsMessageEXT"));
    if (!create || !submit) throw DriverError("validation: VK_EXT_debug_utils is missing");
    VkDebugUtilsMessengerCreateInfoEXT info{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = onMessage;
    info.pUserData = this;
    vk(create(instance_, &info, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
    VkDebugUtilsMessengerCallbackDataEXT probe{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CALLBACK_DATA_EXT};
    probe.pMessage = "envmap-conform: the messenger works";
    submit(instance_, VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT,
           VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT, &probe);
    if (validationErrors_.size() != 1 || validationErrors_[0] != probe.pMessage)
      throw DriverError("validation: the debug messenger does not deliver messages");
    validationErrors_.clear();
  }

  void destroyMessenger() {
    if (!messenger_) return;
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
    messenger_ = VK_NULL_HANDLE;
  }

  // Any error the layer reported since the last check fails the run that caused it.
  void checkValidation(const char* where) {
    if (validationErrors_.empty()) return;
    const std::string first = validationErrors_.front();
    const size_t n = validationErrors_.size();
    validationErrors_.clear();
    throw DriverError(fmt::format("validation: {} error(s) in {}; the first: {}", n, where,
                                  first.substr(0, 600)));
  }

  // VK_EXT_non_seamless_cube_map where the device exposes it and its feature, for the
  // non-seamless LINEAR cases; shaderFloat16 (Vulkan 1.2) where the device has it, for the
  // float16 method; multiview (Vulkan 1.1) where the device has it, for the render probe's
  // layered draw; nothing else beyond Vulkan 1.0.
  void createDevice() {
    uint32_t count = 0;
    vkEnumerateDeviceExtensionProperties(physical_, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> exts(count);
    vkEnumerateDeviceExtensionProperties(physical_, nullptr, &count, exts.data());
    VkPhysicalDeviceNonSeamlessCubeMapFeaturesEXT nonSeamless{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_NON_SEAMLESS_CUBE_MAP_FEATURES_EXT};
    for (const VkExtensionProperties& e : exts)
      if (std::string_view(e.extensionName) == VK_EXT_NON_SEAMLESS_CUBE_MAP_EXTENSION_NAME &&
          instanceVersion_ >= VK_API_VERSION_1_1) {
        VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
        f2.pNext = &nonSeamless;
        vkGetPhysicalDeviceFeatures2(physical_, &f2);
        nonSeamless_ = nonSeamless.nonSeamlessCubeMap;
      }
    VkPhysicalDeviceMultiviewFeatures multiview{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MULTIVIEW_FEATURES};
    if (VK_API_VERSION_MINOR(properties_.apiVersion) >= 1 &&
        instanceVersion_ >= VK_API_VERSION_1_1) {
      VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
      f2.pNext = &multiview;
      vkGetPhysicalDeviceFeatures2(physical_, &f2);
      multiview_ = multiview.multiview;
    }
    VkPhysicalDeviceShaderFloat16Int8Features float16{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_FLOAT16_INT8_FEATURES};
    if (VK_API_VERSION_MINOR(properties_.apiVersion) >= 2 &&
        instanceVersion_ >= VK_API_VERSION_1_2) {
      VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
      f2.pNext = &float16;
      vkGetPhysicalDeviceFeatures2(physical_, &f2);
      float16_ = float16.shaderFloat16;
    }
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(physical_, kTargetFormat, &props);
    linearFloat_ = props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    caps_.maxCubeSize = int(std::min<uint32_t>(limits_.maxImageDimensionCube, INT32_MAX));
    caps_.max2dSize = int(std::min<uint32_t>(limits_.maxImageDimension2D, INT32_MAX));
    caps_.max2dName = "maxImageDimension2D";
    caps_.maxLodBias = limits_.maxSamplerLodBias;
    caps_.maxLodBiasName = "maxSamplerLodBias";
    VkPhysicalDeviceFeatures features{};
    vkGetPhysicalDeviceFeatures(physical_, &features);
    cubeArray_ = features.imageCubeArray;
    compressionBc_ = features.textureCompressionBC;
    compressionEtc2_ = features.textureCompressionETC2;
    caps_.maxArrayLayers = int(std::min<uint32_t>(limits_.maxImageArrayLayers, INT32_MAX));
    caps_.maxArrayLayersName = "maxImageArrayLayers";
    if (!cubeArray_) caps_.noCubeArray = "the device has no imageCubeArray (cube map arrays)";
    caps_.noTexgen =
        "Vulkan has no fixed-function vertex processing: texture coordinate generation is "
        "OpenGL's compatibility profile's";
    if (!multiview_)
      caps_.noRender[int(RenderPath::Layered)] =
          "the device has no multiview (Vulkan 1.1), the layered draw's way";
    caps_.noUpload[int(Upload::PixelBuffer)] =
        "Vulkan has no pixel buffer objects: every image is filled by a copy from a buffer (the "
        "storage and per-face paths)";
    caps_.noUpload[int(Upload::AllFaces)] =
        "Vulkan's storage path is the all-faces upload: one copy region with the six faces";
    if (!float16_)
      caps_.noFloat16 = "the device has no shaderFloat16 (Vulkan 1.2 16-bit float arithmetic)";
    if (!linearFloat_)
      caps_.noLinearFloat = "R32G32B32A32_SFLOAT has no SAMPLED_IMAGE_FILTER_LINEAR on this device";
    if (!nonSeamless_)
      caps_.noNonSeamless = "non-seamless cube maps need VK_EXT_non_seamless_cube_map";
    for (int k = int(TexelFormat::D16) + 1; k < kTexelFormatCount; ++k) {  // some optional
      vkGetPhysicalDeviceFormatProperties(physical_, kFormats[k], &props);
      if (!(props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT))
        caps_.noFormat[size_t(k)] =
            fmt::format("{} has no SAMPLED_IMAGE on this device", kFormatNames[k]);
    }
    // LINEAR of the colour formats (RGBA16F, RGB10A2, RGBA8 are required to filter; others
    // optional: "Required Format Support").
    for (int k = 1; k < kTexelFormatCount; ++k) {
      if (isDepthFormat(TexelFormat(k))) continue;
      vkGetPhysicalDeviceFormatProperties(physical_, kFormats[k], &props);
      if (!(props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT))
        caps_.noLinearFormat[size_t(k)] =
            fmt::format("{} has no SAMPLED_IMAGE_FILTER_LINEAR on this device", kFormatNames[k]);
    }
    for (TexelFormat f : {TexelFormat::D32f, TexelFormat::D16}) {  // optional for sampling
      vkGetPhysicalDeviceFormatProperties(physical_, kFormats[int(f)], &props);
      const VkFormatFeatureFlags have = props.optimalTilingFeatures;
      const char* name = kFormatNames[int(f)];
      // Vulkan 1.3 reports whether the sampler may compare the format (compareEnable).
      bool comparable = true;
      if (VK_API_VERSION_MINOR(properties_.apiVersion) >= 3 &&
          instanceVersion_ >= VK_API_VERSION_1_3) {
        VkFormatProperties3 p3{VK_STRUCTURE_TYPE_FORMAT_PROPERTIES_3};
        VkFormatProperties2 p2{VK_STRUCTURE_TYPE_FORMAT_PROPERTIES_2, &p3};
        vkGetPhysicalDeviceFormatProperties2(physical_, kFormats[int(f)], &p2);
        comparable =
            p3.optimalTilingFeatures & VK_FORMAT_FEATURE_2_SAMPLED_IMAGE_DEPTH_COMPARISON_BIT;
      }
      if (!(have & VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT))
        caps_.noFormat[int(f)] = fmt::format("{} has no SAMPLED_IMAGE on this device", name);
      else if (!comparable)
        caps_.noFormat[int(f)] =
            fmt::format("{} has no SAMPLED_IMAGE_DEPTH_COMPARISON on this device", name);
      if (!(have & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT))
        caps_.noLinearFormat[int(f)] =
            fmt::format("{} has no SAMPLED_IMAGE_FILTER_LINEAR on this device", name);
    }

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue.queueFamilyIndex = family_;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;
    const char* extension = VK_EXT_NON_SEAMLESS_CUBE_MAP_EXTENSION_NAME;
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queue;
    VkPhysicalDeviceFeatures enabled{};  // the one core feature asked for
    enabled.imageCubeArray = cubeArray_;
    enabled.textureCompressionBC = compressionBc_;      // the compressed formats' features, where
    enabled.textureCompressionETC2 = compressionEtc2_;  // the device has them
    info.pEnabledFeatures = &enabled;
    const void* chain = nullptr;
    if (float16_) {  // only the feature asked for: a Vulkan 1.2 core struct, no extension
      float16 = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_FLOAT16_INT8_FEATURES};
      float16.shaderFloat16 = VK_TRUE;
      chain = &float16;
    }
    if (multiview_) {  // a Vulkan 1.1 core struct, the one feature
      multiview = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MULTIVIEW_FEATURES};
      multiview.multiview = VK_TRUE;
      multiview.pNext = const_cast<void*>(chain);
      chain = &multiview;
    }
    if (nonSeamless_) {
      nonSeamless.pNext = const_cast<void*>(chain);
      chain = &nonSeamless;
      info.enabledExtensionCount = 1;
      info.ppEnabledExtensionNames = &extension;
    }
    info.pNext = chain;
    vk(vkCreateDevice(physical_, &info, nullptr, &device_), "vkCreateDevice");
    vkGetDeviceQueue(device_, family_, 0, &queue_);
  }

  void createSharedObjects() {
    VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool.queueFamilyIndex = family_;
    vk(vkCreateCommandPool(device_, &pool, nullptr, &commandPool_), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = commandPool_;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    vk(vkAllocateCommandBuffers(device_, &alloc, &cmd_), "vkAllocateCommandBuffers");
    VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    vk(vkCreateFence(device_, &fence, nullptr, &fence_), "vkCreateFence");

    // Bindings as drivers/shaders/probe.glsl declares them.
    const VkShaderStageFlags both = VK_SHADER_STAGE_FRAGMENT_BIT | VK_SHADER_STAGE_COMPUTE_BIT;
    const VkDescriptorSetLayoutBinding bindings[] = {
        {0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, both | VK_SHADER_STAGE_VERTEX_BIT, nullptr},
        {1, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, both, nullptr},
        {2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, both, nullptr},
        {3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
        {4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, both, nullptr}};
    VkDescriptorSetLayoutCreateInfo layout{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    layout.bindingCount = 5;
    layout.pBindings = bindings;
    vk(vkCreateDescriptorSetLayout(device_, &layout, nullptr, &setLayout_), "descriptor layout");
    VkPipelineLayoutCreateInfo pl{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pl.setLayoutCount = 1;
    pl.pSetLayouts = &setLayout_;
    vk(vkCreatePipelineLayout(device_, &pl, nullptr, &pipelineLayout_), "pipeline layout");
    // The probe's set, and the render probe's draw's own (its cameras alone).
    const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 3},
                                          {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1},
                                          {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2}};
    VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dp.maxSets = 2;
    dp.poolSizeCount = 3;
    dp.pPoolSizes = sizes;
    vk(vkCreateDescriptorPool(device_, &dp, nullptr, &descriptorPool_), "descriptor pool");
    VkDescriptorSetAllocateInfo ds{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ds.descriptorPool = descriptorPool_;
    ds.descriptorSetCount = 1;
    ds.pSetLayouts = &setLayout_;
    vk(vkAllocateDescriptorSets(device_, &ds, &set_), "descriptor set");
    const VkDescriptorSetLayoutBinding cameras = {0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                                                  VK_SHADER_STAGE_VERTEX_BIT, nullptr};
    layout.bindingCount = 1;
    layout.pBindings = &cameras;
    vk(vkCreateDescriptorSetLayout(device_, &layout, nullptr, &renderSetLayout_),
       "descriptor layout");
    pl.pSetLayouts = &renderSetLayout_;
    vk(vkCreatePipelineLayout(device_, &pl, nullptr, &renderLayout_), "pipeline layout");
    ds.pSetLayouts = &renderSetLayout_;
    vk(vkAllocateDescriptorSets(device_, &ds, &renderSet_), "descriptor set");

    params_ =
        createBuffer(16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                     VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, 0);
    for (uint32_t a = 0; a < 2; ++a) renderPasses_[a] = createRenderPass(a + 1);
  }

  // Buffers and render targets for chunks of `samples`, rebuilt larger when a run needs more.
  void ensureCapacity(uint32_t samples) {
    const uint32_t rows = targetRows(samples);
    if (rows <= rows_) return;
    vkDeviceWaitIdle(device_);
    for (int a = 0; a < 2; ++a) {
      vkDestroyFramebuffer(device_, framebuffers_[a], nullptr);
      destroy(targets_[a]);
    }
    for (Buffer* b : {&inputs_, &outputs_, &readback_}) destroy(*b);
    rows_ = rows;
    targetBytes_ = VkDeviceSize(rows) * kTargetWidth * kVec4;
    const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    const VkMemoryPropertyFlags host =
        VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    inputs_ = createBuffer(kMaxInputVec4s * targetBytes_, storage, host, 0);
    outputs_ = createBuffer(2 * targetBytes_, storage, host, VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
    readback_ = createBuffer(2 * targetBytes_, VK_BUFFER_USAGE_TRANSFER_DST_BIT, host,
                             VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
    for (uint32_t a = 0; a < 2; ++a)
      targets_[a] =
          createImage(kTargetFormat, kTargetWidth, rows, 1,
                      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    for (uint32_t a = 0; a < 2; ++a) {
      const VkImageView views[2] = {targets_[0].view, targets_[1].view};
      VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
      fb.renderPass = renderPasses_[a];
      fb.attachmentCount = a + 1;
      fb.pAttachments = views;
      fb.width = kTargetWidth;
      fb.height = rows;
      fb.layers = 1;
      vk(vkCreateFramebuffer(device_, &fb, nullptr, &framebuffers_[a]), "vkCreateFramebuffer");
    }
  }

  // --- resources ------------------------------------------------------------------------

  uint32_t memoryType(uint32_t typeBits, VkMemoryPropertyFlags need, VkMemoryPropertyFlags want) {
    VkPhysicalDeviceMemoryProperties mem;
    vkGetPhysicalDeviceMemoryProperties(physical_, &mem);
    for (VkMemoryPropertyFlags flags : {need | want, need})
      for (uint32_t i = 0; i < mem.memoryTypeCount; ++i)
        if ((typeBits >> i & 1u) && (mem.memoryTypes[i].propertyFlags & flags) == flags) return i;
    throw DriverError("no suitable Vulkan memory type");
  }

  VkDeviceMemory allocate(VkMemoryRequirements req, VkMemoryPropertyFlags need,
                          VkMemoryPropertyFlags want) {
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = req.size;
    info.memoryTypeIndex = memoryType(req.memoryTypeBits, need, want);
    VkDeviceMemory memory;
    vk(vkAllocateMemory(device_, &info, nullptr, &memory), "vkAllocateMemory");
    return memory;
  }

  Buffer createBuffer(VkDeviceSize size, VkBufferUsageFlags usage, VkMemoryPropertyFlags need,
                      VkMemoryPropertyFlags want) {
    Buffer b;
    b.size = size;
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size;
    info.usage = usage;
    vk(vkCreateBuffer(device_, &info, nullptr, &b.buffer), "vkCreateBuffer");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device_, b.buffer, &req);
    b.memory = allocate(req, need, want);
    vk(vkBindBufferMemory(device_, b.buffer, b.memory, 0), "vkBindBufferMemory");
    vk(vkMapMemory(device_, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
    return b;
  }

  // Six layers: a cube map with a 2D array view of its layers too; else a 2D image, or with
  // `array` a 2D array. `mip`: its levels, and the levels its views show (the mip probe's).
  // `cubeArray`: 6 n layers viewed as a cube map array (and as a 2D array).
  Image createImage(VkFormat format, uint32_t w, uint32_t h, uint32_t layers,
                    VkImageUsageFlags usage, bool array = false, const MipChain& mip = {},
                    bool cubeArray = false) {
    const bool cube = layers == 6 || cubeArray;
    Image img;
    if (format == VK_FORMAT_D32_SFLOAT || format == VK_FORMAT_D16_UNORM)
      img.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.flags = cube ? VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT : 0;
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {w, h, 1};
    info.mipLevels = uint32_t(mip.levels);
    info.arrayLayers = layers;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = usage;
    vk(vkCreateImage(device_, &info, nullptr, &img.image), "vkCreateImage");
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(device_, img.image, &req);
    img.memory = allocate(req, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    vk(vkBindImageMemory(device_, img.image, img.memory, 0), "vkBindImageMemory");
    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = img.image;
    view.viewType = cubeArray     ? VK_IMAGE_VIEW_TYPE_CUBE_ARRAY
                    : layers == 6 ? VK_IMAGE_VIEW_TYPE_CUBE
                    : array       ? VK_IMAGE_VIEW_TYPE_2D_ARRAY
                                  : VK_IMAGE_VIEW_TYPE_2D;
    view.format = format;
    view.subresourceRange = {img.aspect, uint32_t(mip.base), uint32_t(mip.top() - mip.base + 1), 0,
                             layers};
    vk(vkCreateImageView(device_, &view, nullptr, &img.view), "vkCreateImageView");
    if (cube) {
      view.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
      vk(vkCreateImageView(device_, &view, nullptr, &img.layers), "vkCreateImageView");
    }
    return img;
  }

  void destroy(Buffer& b) {
    vkDestroyBuffer(device_, b.buffer, nullptr);
    vkFreeMemory(device_, b.memory, nullptr);
  }
  void destroy(Image& i) {
    vkDestroyImageView(device_, i.layers, nullptr);
    vkDestroyImageView(device_, i.view, nullptr);
    vkDestroyImage(device_, i.image, nullptr);
    vkFreeMemory(device_, i.memory, nullptr);
  }

  // `viewMask`: multiview over those layers of the attachments (the render probe's layered draw),
  // which then load what a clear left them (moved to COLOR_ATTACHMENT_OPTIMAL by the caller), so
  // that a layer no view writes reads as zero.
  VkRenderPass createRenderPass(uint32_t attachments, uint32_t viewMask = 0) {
    VkAttachmentDescription desc[2] = {};
    VkAttachmentReference refs[2] = {};
    for (uint32_t a = 0; a < attachments; ++a) {
      desc[a].format = kTargetFormat;
      desc[a].samples = VK_SAMPLE_COUNT_1_BIT;
      desc[a].loadOp = viewMask ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_DONT_CARE;
      desc[a].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
      desc[a].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
      desc[a].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
      desc[a].initialLayout =
          viewMask ? VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_UNDEFINED;
      desc[a].finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
      refs[a] = {a, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    }
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = attachments;
    subpass.pColorAttachments = refs;
    VkSubpassDependency after{};  // colour writes before the copy to the host buffer
    after.srcSubpass = 0;
    after.dstSubpass = VK_SUBPASS_EXTERNAL;
    after.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    after.dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    after.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    after.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    info.attachmentCount = attachments;
    info.pAttachments = desc;
    info.subpassCount = 1;
    info.pSubpasses = &subpass;
    info.dependencyCount = 1;
    info.pDependencies = &after;
    VkRenderPassMultiviewCreateInfo multiview{VK_STRUCTURE_TYPE_RENDER_PASS_MULTIVIEW_CREATE_INFO};
    multiview.subpassCount = 1;
    multiview.pViewMasks = &viewMask;
    if (viewMask) info.pNext = &multiview;
    VkRenderPass pass;
    vk(vkCreateRenderPass(device_, &info, nullptr, &pass), "vkCreateRenderPass");
    return pass;
  }

  // --- probes ---------------------------------------------------------------------------

  VkShaderModule shaderModule(const std::string& source, GlslStage stage) {
    const std::vector<uint32_t> spirv = glslToSpirv(source, stage);
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = spirv.size() * sizeof(uint32_t);
    info.pCode = spirv.data();
    VkShaderModule m;
    vk(vkCreateShaderModule(device_, &info, nullptr, &m), "vkCreateShaderModule");
    return m;
  }

  VkPipeline pipelineFor(const ProbeSetup& setup) {
    const auto key = std::make_tuple(setup.kind, setup.stage, setup.method, samplerType(setup));
    if (auto it = pipelines_.find(key); it != pipelines_.end()) return it->second;
    VkPipeline p;
    if (setup.stage == Stage::Compute) {
      VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
      info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
      info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
      info.stage.module = shaderModule(probeShaderSource(setup), GlslStage::Compute);
      info.stage.pName = "main";
      info.layout = pipelineLayout_;
      const VkResult r = vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &info, nullptr, &p);
      vkDestroyShaderModule(device_, info.stage.module, nullptr);
      vk(r, "vkCreateComputePipelines");
    } else {
      p = graphicsPipeline(probeShaderSource(setup, true), probeShaderSource(setup),
                           uint32_t(outputVec4s(setup.kind)));
    }
    return pipelines_[key] = p;
  }

  VkPipeline graphicsPipeline(const std::string& vertexSource, const std::string& fragmentSource,
                              uint32_t attachments, VkPipelineLayout layout = VK_NULL_HANDLE,
                              VkRenderPass pass = VK_NULL_HANDLE) {
    VkPipelineShaderStageCreateInfo stages[2] = {
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = shaderModule(vertexSource, GlslStage::Vertex);
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = shaderModule(fragmentSource, GlslStage::Fragment);
    stages[1].pName = "main";
    VkPipelineVertexInputStateCreateInfo vertexInput{
        VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo assembly{
        VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo viewport{
        VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = VK_CULL_MODE_NONE;
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample{
        VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineColorBlendAttachmentState blend[2] = {};
    for (auto& b : blend) b.colorWriteMask = 0xf;
    VkPipelineColorBlendStateCreateInfo colour{
        VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    colour.attachmentCount = attachments;
    colour.pAttachments = blend;
    const VkDynamicState dynamic[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dyn.dynamicStateCount = 2;
    dyn.pDynamicStates = dynamic;
    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vertexInput;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pColorBlendState = &colour;
    info.pDynamicState = &dyn;
    info.layout = layout ? layout : pipelineLayout_;
    info.renderPass = pass ? pass : renderPasses_[attachments - 1];
    VkPipeline p;
    const VkResult r = vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &info, nullptr, &p);
    for (auto& s : stages) vkDestroyShaderModule(device_, s.module, nullptr);
    vk(r, "vkCreateGraphicsPipelines");
    return p;
  }

  // The seed's 8-bit RGB where the device samples R8G8B8_UNORM, else RGBA8 with alpha 255.
  VkFormat rgb8Format() {
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(physical_, VK_FORMAT_R8G8B8_UNORM, &props);
    return (props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT)
               ? VK_FORMAT_R8G8B8_UNORM
               : VK_FORMAT_R8G8B8A8_UNORM;
  }

  const Image& cubeFor(const ProbeSetup& setup) {
    const auto key =
        std::make_tuple(setup.kind, cubeSize(setup.kind, setup.faceSize), setup.format, setup.mip,
                        setup.cubeLayers, setup.upload, setup.render, sourceKey(setup));
    if (auto it = cubes_.find(key); it != cubes_.end()) return it->second;
    if (setup.kind == ProbeKind::Render) return cubes_[key] = renderedCube(setup);
    const std::shared_ptr<const CubeImage> host = cubeTexels(setup);
    const CubeImage& img = *host;
    if (setup.cubeLayers > 0) {  // layer-face 6 l + f; the mip probe's chain level after level
      const std::vector<float> texels = cubeArrayTexels(img, setup.kind, setup.cubeLayers);
      std::vector<uint8_t> packed;
      const std::span<const uint8_t> bytes = texelBytes(texels, setup.format, packed);
      const uint32_t n = uint32_t(img.size), layers = uint32_t(kFaceCount * setup.cubeLayers);
      const MipChain mip = mipmapped(setup.kind) ? setup.mip : MipChain{};
      Image array = createImage(kFormats[int(setup.format)], n, n, layers,
                                VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, false,
                                mip, true);
      uploadLevels(array, bytes, img, mip.levels, uint32_t(setup.cubeLayers));
      return cubes_[key] = array;
    }
    // The texel format's own bytes (texelBytes); the seed's 8-bit RGB as rgb8Format() takes it.
    VkFormat format = kFormats[int(setup.format)];
    std::vector<uint8_t> packed;
    std::span<const uint8_t> bytes;
    if (img.format == CubeImage::Format::Rgb8) {
      format = rgb8Format();
      bytes = img.rgb8;
      if (format == VK_FORMAT_R8G8B8A8_UNORM) {
        for (size_t t = 0; t < img.rgb8.size(); t += 3)
          packed.insert(packed.end(), {img.rgb8[t], img.rgb8[t + 1], img.rgb8[t + 2], 255});
        bytes = packed;
      }
    } else {
      bytes = cubeBytes(img, setup.format, packed);
    }
    const uint32_t size = uint32_t(img.size);
    const MipChain mip = mipmapped(setup.kind) ? setup.mip : MipChain{};
    Image cube =
        createImage(format, size, size, 6,
                    VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, false, mip);
    uploadLevels(cube, bytes, img, mip.levels, 1, setup.upload == Upload::PerFace);
    return cubes_[key] = cube;
  }

  // The render probe's cube (probe.hpp's RenderPath), RGBA32F, drawn through the cameras (in the
  // input buffer, binding 0), the face each draw's instance: a render pass a face, its
  // framebuffer a 2D view of that layer; or a 2D image drawn and copied into each layer
  // (vkCmdCopyImage). Viewport (0, 0, n, n): row 0 is normalized y = -1, as GL's.
  Image renderedCube(const ProbeSetup& setup) {
    const uint32_t n = uint32_t(setup.faceSize);
    const std::array<glm::mat4, kFaceCount> cameras =
        setup.cameras ? *setup.cameras : cubeCameras();
    std::memcpy(inputs_.mapped, cameras.data(), sizeof cameras);
    const VkDescriptorBufferInfo in{inputs_.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = renderSet_;
    w.dstBinding = 0;
    w.descriptorCount = 1;
    w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w.pBufferInfo = &in;
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
    const bool copy = setup.render == RenderPath::Copy;
    const bool layered = setup.render == RenderPath::Layered;  // multiview, views = layers
    if (layered && !multiviewPass_) multiviewPass_ = createRenderPass(1, (1u << kFaceCount) - 1);
    const VkRenderPass pass = layered ? multiviewPass_ : renderPasses_[0];
    VkPipeline& pipeline = renderPipelines_[layered];
    if (!pipeline)
      pipeline = graphicsPipeline(renderShaderSource(RenderStage::Vertex, false, layered),
                                  renderShaderSource(RenderStage::Fragment, false, false), 1,
                                  renderLayout_, pass);
    Image cube = createImage(kTargetFormat, n, n, 6,
                             VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                                 VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                                 VK_IMAGE_USAGE_TRANSFER_SRC_BIT);  // the pass's final layout
    Image flat;
    if (copy)
      flat = createImage(kTargetFormat, n, n, 1,
                         VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    std::vector<VkImageView> views;
    std::vector<VkFramebuffer> framebuffers;
    for (int f = 0; f < (copy || layered ? 1 : kFaceCount); ++f) {
      VkImageView view = copy ? flat.view : cube.layers;
      if (!copy && !layered) {
        VkImageViewCreateInfo v{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        v.image = cube.image;
        v.viewType = VK_IMAGE_VIEW_TYPE_2D;
        v.format = kTargetFormat;
        v.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, uint32_t(f), 1};
        vk(vkCreateImageView(device_, &v, nullptr, &view), "vkCreateImageView");
        views.push_back(view);
      }
      VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
      fb.renderPass = pass;
      fb.attachmentCount = 1;
      fb.pAttachments = &view;
      fb.width = fb.height = n;
      fb.layers = 1;
      VkFramebuffer framebuffer;
      vk(vkCreateFramebuffer(device_, &fb, nullptr, &framebuffer), "vkCreateFramebuffer");
      framebuffers.push_back(framebuffer);
    }
    const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 6};
    begin();
    if (copy || layered)
      barrier(cube.image, all, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
              VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
              VK_PIPELINE_STAGE_TRANSFER_BIT);
    if (layered) {  // zero where no view writes, before the pass loads the layers
      const VkClearColorValue zero{};
      vkCmdClearColorImage(cmd_, cube.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &all);
      barrier(cube.image, all, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
              VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT,
              VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
              VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT);
    }
    for (uint32_t f = 0; f < uint32_t(layered ? 1 : kFaceCount); ++f) {
      VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
      rp.renderPass = pass;
      rp.framebuffer = framebuffers[copy || layered ? 0 : f];
      rp.renderArea = {{0, 0}, {n, n}};
      vkCmdBeginRenderPass(cmd_, &rp, VK_SUBPASS_CONTENTS_INLINE);
      vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
      vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, renderLayout_, 0, 1,
                              &renderSet_, 0, nullptr);
      const VkViewport vp{0.0f, 0.0f, float(n), float(n), 0.0f, 1.0f};
      vkCmdSetViewport(cmd_, 0, 1, &vp);
      vkCmdSetScissor(cmd_, 0, 1, &rp.renderArea);
      vkCmdDraw(cmd_, 3, 1, 0, f);  // instance f: camera f (layered: view f, one draw)
      vkCmdEndRenderPass(cmd_);     // the attachment left in TRANSFER_SRC_OPTIMAL
      if (!copy) continue;
      VkImageCopy region{};
      region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, f, 1};
      region.extent = {n, n, 1};
      vkCmdCopyImage(cmd_, flat.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, cube.image,
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
      // The copy reads the image before the next face's draw writes it.
      barrier(flat.image, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1},
              VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
              VK_ACCESS_TRANSFER_READ_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
              VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT);
    }
    barrier(cube.image, all,
            copy ? VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
            copy ? VK_ACCESS_TRANSFER_WRITE_BIT : VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
            VK_ACCESS_SHADER_READ_BIT,
            VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
            VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
    submitAndWait();
    for (VkFramebuffer fb : framebuffers) vkDestroyFramebuffer(device_, fb, nullptr);
    for (VkImageView v : views) vkDestroyImageView(device_, v, nullptr);
    if (copy) destroy(flat);
    checkValidation("drawing the render probe's cube");
    return cube;
  }

  // The first `levels` levels of a cube or cube map array of `cubes` cubes from `bytes`, laid
  // out level after level as the host image's (CubeImage::levelOffset), each level's layer-faces
  // in order: one copy a level (perFace: one a layer-face and level), left ready for sampling.
  // Every level made: all the bytes (a compressed cube's blocks are its one level).
  void uploadLevels(const Image& image, std::span<const uint8_t> bytes, const CubeImage& img,
                    int levels, uint32_t cubes, bool perFace = false) {
    const size_t texelBytes = bytes.size() / (img.levelOffset(img.levels) / 4 * cubes);
    const uint32_t layerFaces = uint32_t(kFaceCount) * cubes;
    std::vector<VkBufferImageCopy> copies;
    for (int l = 0; l < levels; ++l) {
      const uint32_t n = uint32_t(img.levelSize(l));
      for (uint32_t first = 0; first < layerFaces; first += perFace ? 1 : layerFaces) {
        VkBufferImageCopy copy{};  // layer 0 (+X) first
        copy.bufferOffset = (img.levelOffset(l) / 4 * cubes + size_t(first) * n * n) * texelBytes;
        copy.imageSubresource = {image.aspect, uint32_t(l), first, perFace ? 1 : layerFaces};
        copy.imageExtent = {n, n, 1};
        copies.push_back(copy);
      }
    }
    const size_t size =
        levels == img.levels ? bytes.size() : img.levelOffset(levels) / 4 * cubes * texelBytes;
    upload(image, bytes.data(), size, copies, uint32_t(levels));
  }

  // Tightly packed layers from host memory into the image, left ready for sampling.
  void upload(const Image& image, const void* bytes, size_t size, uint32_t w, uint32_t h,
              uint32_t layers) {
    VkBufferImageCopy copy{};  // layer 0 (+X for a cube) first
    copy.imageSubresource = {image.aspect, 0, 0, layers};
    copy.imageExtent = {w, h, 1};
    upload(image, bytes, size, {copy}, 1);
  }
  // `size` bytes from host memory into the image by `copies`, its first `levels` levels left
  // ready for sampling.
  void upload(const Image& image, const void* bytes, size_t size,
              const std::vector<VkBufferImageCopy>& copies, uint32_t levels) {
    if (staging_.size < size) {  // kept between uploads, grown on demand: only bytes pass
      destroy(staging_);         // through it, each upload overwrites what it reads
      staging_ = {};
      staging_ = createBuffer(
          size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
          VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, 0);
    }
    const Buffer& staging = staging_;
    std::memcpy(staging.mapped, bytes, size);
    begin();
    const VkImageSubresourceRange all{image.aspect, 0, levels, 0, VK_REMAINING_ARRAY_LAYERS};
    barrier(image.image, all, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
            VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
            VK_PIPELINE_STAGE_TRANSFER_BIT);
    vkCmdCopyBufferToImage(cmd_, staging.buffer, image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           uint32_t(copies.size()), copies.data());
    barrier(image.image, all, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_ACCESS_TRANSFER_WRITE_BIT,
            VK_ACCESS_SHADER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
            VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT);
    submitAndWait();
  }

  // A parameterization's own image (sampled at binding 4 in place of the cube's layers).
  const Image& mapFor(Parameterization p, int faceSize) {
    const auto key = std::make_pair(p, faceSize);
    if (auto it = maps_.find(key); it != maps_.end()) return it->second;
    const MapImage m = mapImageFor(p, faceSize);
    const MapLayout& l = m.layout;
    Image image = createImage(VK_FORMAT_R32G32B32A32_SFLOAT, uint32_t(l.width), uint32_t(l.height),
                              uint32_t(l.layers),
                              VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, true);
    upload(image, m.rgba32f.data(), m.rgba32f.size() * sizeof(float), uint32_t(l.width),
           uint32_t(l.height), uint32_t(l.layers));
    return maps_[key] = image;
  }

  void bindDescriptors(const Image& cube, VkImageView layersView, VkSampler sampler) {
    const VkDescriptorBufferInfo in{inputs_.buffer, 0, VK_WHOLE_SIZE};
    const VkDescriptorBufferInfo params{params_.buffer, 0, VK_WHOLE_SIZE};
    const VkDescriptorBufferInfo out{outputs_.buffer, 0, VK_WHOLE_SIZE};
    const VkDescriptorImageInfo image{sampler, cube.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    const VkDescriptorImageInfo layers{sampler, layersView,
                                       VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkWriteDescriptorSet w[5];
    for (uint32_t b = 0; b < 5; ++b) {
      w[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      w[b].dstSet = set_;
      w[b].dstBinding = b;
      w[b].descriptorCount = 1;
    }
    w[0].descriptorType = w[3].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    w[0].pBufferInfo = &in;
    w[3].pBufferInfo = &out;
    w[1].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    w[1].pBufferInfo = &params;
    w[2].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    w[2].pImageInfo = &image;
    w[4].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    w[4].pImageInfo = &layers;
    vkUpdateDescriptorSets(device_, 5, w, 0, nullptr);
  }

  // NEAREST or LINEAR (filtersLinear), seamless (Vulkan's cube maps always are) or, where that
  // matters (seamlessMatters), non-seamless through VK_EXT_non_seamless_cube_map; the cube's
  // wrap mode; the mip probe's chain: its mipmap mode and LOD clamps ("Image Level(s)
  // Selection"), every other the base level only. Made on first use in a case, released with
  // its images.
  VkSampler samplerFor(const ProbeSetup& setup) {
    const bool linear = filtersLinear(setup);
    const bool nonSeamless = !setup.seamless && seamlessMatters(setup);
    const MipChain mip = mipmapped(setup.kind) ? setup.mip : MipChain{1, 0, 0, 0.0f, 0.0f};
    const int compare = compares(setup.kind) ? int(setup.compare) : -1;
    VkSampler& sampler = samplers_[{linear, nonSeamless, mip, setup.wrap, compare}];
    if (sampler) return sampler;
    VkSamplerCreateInfo s{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    s.magFilter = s.minFilter = linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
    s.mipmapMode = mip.linear ? VK_SAMPLER_MIPMAP_MODE_LINEAR : VK_SAMPLER_MIPMAP_MODE_NEAREST;
    s.minLod = mip.minLod;
    s.maxLod = mip.maxLod;
    s.mipLodBias = mip.bias;
    static constexpr VkSamplerAddressMode kModes[kWrapCount] = {
        VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, VK_SAMPLER_ADDRESS_MODE_REPEAT,
        VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER};
    s.addressModeU = s.addressModeV = s.addressModeW = kModes[int(setup.wrap)];
    s.borderColor = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;  // a non-seamless face's border
    if (nonSeamless) s.flags = VK_SAMPLER_CREATE_NON_SEAMLESS_CUBE_MAP_BIT_EXT;
    if (compare >= 0) {  // "Depth Compare Operation"; VkCompareOp numbers them as CompareOp does
      static constexpr VkCompareOp kOps[kCompareOpCount] = {VK_COMPARE_OP_NEVER,
                                                            VK_COMPARE_OP_LESS,
                                                            VK_COMPARE_OP_EQUAL,
                                                            VK_COMPARE_OP_LESS_OR_EQUAL,
                                                            VK_COMPARE_OP_GREATER,
                                                            VK_COMPARE_OP_NOT_EQUAL,
                                                            VK_COMPARE_OP_GREATER_OR_EQUAL,
                                                            VK_COMPARE_OP_ALWAYS};
      s.compareEnable = VK_TRUE;
      s.compareOp = kOps[compare];
    }
    vk(vkCreateSampler(device_, &s, nullptr, &sampler), "vkCreateSampler");
    return sampler;
  }

  void releaseCaseState() override {
    vkDeviceWaitIdle(device_);
    for (auto& [key, c] : cubes_) destroy(c);
    cubes_.clear();
    for (auto& [key, m] : maps_) destroy(m);
    maps_.clear();
    for (auto& [key, sampler] : samplers_) vkDestroySampler(device_, sampler, nullptr);
    samplers_.clear();
  }

  void prepare(const ProbeSetup& setup, uint32_t chunkSamples) override {
    ensureCapacity(chunkSamples);
    pipeline_ = pipelineFor(setup);
    const Image& cube = cubeFor(setup);
    const auto map = parameterizationOf(setup.method);
    bindDescriptors(cube, map ? mapFor(*map, setup.faceSize).view : cube.layers, samplerFor(setup));
    checkValidation("preparing the probe");
  }

  // Records a draw of `vertices` vertices with `pipeline` into the first `attachments` render
  // targets over w x h (cleared first when `clear`), then their copy to the host buffer, rows
  // of w packed tightly, attachment after attachment.
  void recordDraw(VkPipeline pipeline, uint32_t attachments, uint32_t w, uint32_t h,
                  uint32_t vertices, bool clear) {
    VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    rp.renderPass = renderPasses_[attachments - 1];
    rp.framebuffer = framebuffers_[attachments - 1];
    rp.renderArea = {{0, 0}, {w, h}};
    vkCmdBeginRenderPass(cmd_, &rp, VK_SUBPASS_CONTENTS_INLINE);
    if (clear) {
      VkClearAttachment clears[2] = {};
      for (uint32_t a = 0; a < attachments; ++a) clears[a] = {VK_IMAGE_ASPECT_COLOR_BIT, a, {}};
      const VkClearRect rect{rp.renderArea, 0, 1};
      vkCmdClearAttachments(cmd_, attachments, clears, 1, &rect);
    }
    vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelineLayout_, 0, 1, &set_, 0,
                            nullptr);
    const VkViewport vp{0.0f, 0.0f, float(w), float(h), 0.0f, 1.0f};
    vkCmdSetViewport(cmd_, 0, 1, &vp);
    vkCmdSetScissor(cmd_, 0, 1, &rp.renderArea);
    vkCmdDraw(cmd_, vertices, 1, 0, 0);
    vkCmdEndRenderPass(cmd_);
    for (uint32_t a = 0; a < attachments; ++a) {
      VkBufferImageCopy copy{};
      copy.bufferOffset = a * targetBytes_;
      copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      copy.imageExtent = {w, h, 1};
      vkCmdCopyImageToBuffer(cmd_, targets_[a].image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                             readback_.buffer, 1, &copy);
    }
    hostReadBarrier(VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  }

  // The first n texels of each of `attachments` copied targets, interleaved per sample.
  void unpack(uint32_t attachments, size_t n, std::span<glm::vec4> out) {
    for (uint32_t a = 0; a < attachments; ++a) {
      const auto* image = reinterpret_cast<const glm::vec4*>(
          static_cast<const uint8_t*>(readback_.mapped) + a * targetBytes_);
      for (size_t s = 0; s < n; ++s) out[s * attachments + a] = image[s];
    }
  }

  void runChunk(const ProbeSetup& setup, uint32_t n, std::span<const glm::vec4> in,
                std::span<glm::vec4> out, DriverTimings& t) override {
    const uint32_t outVec4s = uint32_t(outputVec4s(setup.kind));
    auto start = Clock::now();
    std::memcpy(inputs_.mapped, in.data(), in.size_bytes());
    const uint32_t params[4] = {n, kTargetWidth, std::bit_cast<uint32_t>(setup.arrayLayer), 0};
    std::memcpy(params_.mapped, params, sizeof params);
    t.upload += since(start);

    start = Clock::now();
    begin();
    if (setup.stage == Stage::Fragment) {
      recordDraw(pipeline_, outVec4s, kTargetWidth, (n + kTargetWidth - 1) / kTargetWidth, 3,
                 false);
    } else {
      vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
      vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipelineLayout_, 0, 1, &set_, 0,
                              nullptr);
      vkCmdDispatch(cmd_, (n + 63) / 64, 1, 1);
      hostReadBarrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
    }
    submitAndWait();
    t.execute += since(start);

    start = Clock::now();
    if (setup.stage == Stage::Fragment)
      unpack(outVec4s, n, out);
    else
      std::memcpy(out.data(), outputs_.mapped, out.size_bytes());
    t.readback += since(start);
    checkValidation("a run");
  }

  void drawScene(const SceneDraw& draw, std::span<const glm::vec4> buffer,
                 std::span<glm::vec4> pixels, DriverTimings& t) override {
    auto start = Clock::now();
    std::memcpy(inputs_.mapped, buffer.data(), buffer.size_bytes());
    t.upload += since(start);

    start = Clock::now();
    const auto key = std::make_pair(draw.perVertex, draw.refract);
    VkPipeline& pipeline = scenePipelines_[key];
    if (!pipeline)
      pipeline = graphicsPipeline(sceneShaderSource(draw, true), sceneShaderSource(draw, false), 2);
    const uint32_t w = uint32_t(draw.width), h = uint32_t(draw.height);
    begin();
    recordDraw(pipeline, 2, w, h, uint32_t(draw.vertices.size() / 2), true);
    submitAndWait();
    t.execute += since(start);

    start = Clock::now();
    unpack(2, size_t(w) * h, pixels);
    t.readback += since(start);
    checkValidation("a scene");
  }

  // --- commands -------------------------------------------------------------------------

  void begin() {
    vk(vkResetCommandBuffer(cmd_, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk(vkBeginCommandBuffer(cmd_, &info), "vkBeginCommandBuffer");
  }

  void submitAndWait() {
    vk(vkEndCommandBuffer(cmd_), "vkEndCommandBuffer");
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd_;
    vk(vkResetFences(device_, 1, &fence_), "vkResetFences");
    vk(vkQueueSubmit(queue_, 1, &submit, fence_), "vkQueueSubmit");
    vk(vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  }

  void barrier(VkImage image, VkImageSubresourceRange range, VkImageLayout from, VkImageLayout to,
               VkAccessFlags srcAccess, VkAccessFlags dstAccess, VkPipelineStageFlags srcStage,
               VkPipelineStageFlags dstStage) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.oldLayout = from;
    b.newLayout = to;
    b.srcAccessMask = srcAccess;
    b.dstAccessMask = dstAccess;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = range;
    vkCmdPipelineBarrier(cmd_, srcStage, dstStage, 0, 0, nullptr, 0, nullptr, 1, &b);
  }

  void hostReadBarrier(VkPipelineStageFlags stage, VkAccessFlags access) {
    VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = access;
    b.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd_, stage, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &b, 0, nullptr, 0, nullptr);
  }

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  std::vector<std::string> validationErrors_;  // from the layer, since the last check
  uint32_t instanceVersion_ = VK_API_VERSION_1_0;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceLimits limits_{};
  uint32_t family_ = 0;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  VkCommandPool commandPool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
  // The render probe's draw: its cameras, a storage buffer at binding 0, alone.
  VkDescriptorSetLayout renderSetLayout_ = VK_NULL_HANDLE;
  VkPipelineLayout renderLayout_ = VK_NULL_HANDLE;
  VkPipelineLayout pipelineLayout_ = VK_NULL_HANDLE;
  VkDescriptorPool descriptorPool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE, renderSet_ = VK_NULL_HANDLE;
  // (linear, non-seamless, the mip chain, the wrap mode, the compare op or -1) -> sampler
  std::map<std::tuple<bool, bool, MipChain, Wrap, int>, VkSampler> samplers_;
  bool nonSeamless_ = false;             // VK_EXT_non_seamless_cube_map enabled
  bool float16_ = false;                 // shaderFloat16 enabled
  bool multiview_ = false;               // multiview enabled (the render probe's layered draw)
  VkBool32 compressionBc_ = VK_FALSE;    // textureCompressionBC enabled
  VkBool32 compressionEtc2_ = VK_FALSE;  // textureCompressionETC2 enabled
  VkBool32 cubeArray_ = VK_FALSE;        // imageCubeArray enabled
  bool linearFloat_ = false;             // RGBA32F can be filtered
  Buffer inputs_, params_, outputs_, readback_, staging_;
  Image targets_[2];
  VkRenderPass renderPasses_[2] = {};  // one and two colour attachments
  VkFramebuffer framebuffers_[2] = {};
  std::map<std::tuple<ProbeKind, Stage, Method, SamplerType>, VkPipeline> pipelines_;
  std::map<std::pair<bool, bool>, VkPipeline> scenePipelines_;  // per vertex?, refract?
  VkPipeline pipeline_ = VK_NULL_HANDLE;                        // the prepared probe's
  uint32_t rows_ = 0;             // render target rows the buffers now hold
  VkDeviceSize targetBytes_ = 0;  // one attachment of rows_ rows
  // kind, size, format, chain, cube layers (0: no array), upload path, render path, sourceKey
  std::map<std::tuple<ProbeKind, int, TexelFormat, MipChain, int, Upload, RenderPath, uint64_t>,
           Image>
      cubes_;
  std::map<bool, VkPipeline> renderPipelines_;   // the render probe's draw, layered?
  VkRenderPass multiviewPass_ = VK_NULL_HANDLE;  // its layered draw's
  std::map<std::pair<Parameterization, int>, Image> maps_;
};

}  // namespace

std::unique_ptr<Driver> createVulkanDriver(const DriverOptions& options, std::string_view slug) {
  const std::vector<VulkanDevice> devices = vulkanDevices();
  std::vector<std::string> names;
  for (const VulkanDevice& d : devices) {
    const bool wanted = !slug.empty() ? d.slug == slug
                                      : options.device.empty() || d.slug == options.device ||
                                            d.name.find(options.device) != std::string::npos;
    if (wanted) return std::make_unique<VulkanDriver>(d);
    names.push_back(fmt::format("vulkan/{} ({})", d.slug, d.name));
  }
  throw DriverError(fmt::format(
      "no Vulkan device {} '{}' (devices: {})", slug.empty() ? "name contains" : "is named",
      slug.empty() ? options.device : "vulkan/" + std::string(slug), fmt::join(names, "; ")));
}

std::vector<DriverOffer> vulkanDriverNames() {
  std::vector<DriverOffer> names;
  for (const VulkanDevice& d : vulkanDevices())
    names.push_back({"vulkan/" + d.slug, d.name, "", d.icd});
  return names;
}

}  // namespace envmap

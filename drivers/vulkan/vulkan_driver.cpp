// vulkan: any Vulkan ICD through the loader (which honours VK_ICD_FILENAMES / VK_DRIVER_FILES).
// Fragment stage: a full-screen triangle into RGBA32F colour attachments, copied to a host
// buffer. Compute stage: a storage buffer. Every submission is waited for before the next, so
// one descriptor set and one command buffer serve all runs. This file: start-up and shut-down.
#include "vulkan_driver.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

namespace envmap {
namespace {

std::string versionString(uint32_t v) {
  return fmt::format("{}.{}.{}", VK_API_VERSION_MAJOR(v), VK_API_VERSION_MINOR(v),
                     VK_API_VERSION_PATCH(v));
}

}  // namespace

void VulkanDriver::release() {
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

void VulkanDriver::pickDevice(const VulkanDevice& device) {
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
  if (VK_API_VERSION_MINOR(properties_.apiVersion) >= 2 && instanceVersion_ >= VK_API_VERSION_1_2) {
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

void VulkanDriver::createMessenger() {
  auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
      vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
  auto submit = reinterpret_cast<PFN_vkSubmitDebugUtilsMessageEXT>(
      vkGetInstanceProcAddr(instance_, "vkSubmitDebugUtilsMessageEXT"));
  if (!create || !submit) throw DriverError("validation: VK_EXT_debug_utils is missing");
  VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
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

void VulkanDriver::destroyMessenger() {
  if (!messenger_) return;
  auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
      vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
  if (destroy) destroy(instance_, messenger_, nullptr);
  messenger_ = VK_NULL_HANDLE;
}

void VulkanDriver::checkValidation(const char* where) {
  if (validationErrors_.empty()) return;
  const std::string first = validationErrors_.front();
  const size_t n = validationErrors_.size();
  validationErrors_.clear();
  throw DriverError(
      fmt::format("validation: {} error(s) in {}; the first: {}", n, where, first.substr(0, 600)));
}

void VulkanDriver::createDevice() {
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
  VkPhysicalDeviceMultiviewFeatures multiview{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MULTIVIEW_FEATURES};
  if (VK_API_VERSION_MINOR(properties_.apiVersion) >= 1 && instanceVersion_ >= VK_API_VERSION_1_1) {
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    f2.pNext = &multiview;
    vkGetPhysicalDeviceFeatures2(physical_, &f2);
    multiview_ = multiview.multiview;
  }
  VkPhysicalDeviceShaderFloat16Int8Features float16{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_FLOAT16_INT8_FEATURES};
  if (VK_API_VERSION_MINOR(properties_.apiVersion) >= 2 && instanceVersion_ >= VK_API_VERSION_1_2) {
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

void VulkanDriver::createSharedObjects() {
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

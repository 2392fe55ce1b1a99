// The Vulkan backend's driver (vulkan_driver.cpp: start-up and shut-down; vulkan_runs.cpp:
// buffers, images, pipelines and the runs; vulkan_cubes.cpp: the cube maps, their uploads and
// samplers), private to the backend: createVulkanDriver (backends.hpp) makes it.
#pragma once

#include <vulkan/vulkan.h>

#include <chrono>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "backends.hpp"
#include "glsl_to_spirv.hpp"
#include "vulkan_devices.hpp"

namespace envmap {

inline void vk(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw DriverError(fmt::format("{} failed: VkResult {}", what, int(r)));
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
  void release();

  void pickDevice(const VulkanDevice& device);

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
  void createMessenger();

  void destroyMessenger();

  // Any error the layer reported since the last check fails the run that caused it.
  void checkValidation(const char* where);

  // VK_EXT_non_seamless_cube_map where the device exposes it and its feature, for the
  // non-seamless LINEAR cases; shaderFloat16 (Vulkan 1.2) where the device has it, for the
  // float16 method; multiview (Vulkan 1.1) where the device has it, for the render probe's
  // layered draw; nothing else beyond Vulkan 1.0.
  void createDevice();

  void createSharedObjects();

  // Buffers and render targets for chunks of `samples`, rebuilt larger when a run needs more.
  void ensureCapacity(uint32_t samples);

  // --- resources ------------------------------------------------------------------------

  uint32_t memoryType(uint32_t typeBits, VkMemoryPropertyFlags need, VkMemoryPropertyFlags want);

  VkDeviceMemory allocate(VkMemoryRequirements req, VkMemoryPropertyFlags need,
                          VkMemoryPropertyFlags want);

  Buffer createBuffer(VkDeviceSize size, VkBufferUsageFlags usage, VkMemoryPropertyFlags need,
                      VkMemoryPropertyFlags want);

  // Six layers: a cube map with a 2D array view of its layers too; else a 2D image, or with
  // `array` a 2D array. `mip`: its levels, and the levels its views show (the mip probe's).
  // `cubeArray`: 6 n layers viewed as a cube map array (and as a 2D array).
  Image createImage(VkFormat format, uint32_t w, uint32_t h, uint32_t layers,
                    VkImageUsageFlags usage, bool array = false, const MipChain& mip = {},
                    bool cubeArray = false);

  void destroy(Buffer& b);
  void destroy(Image& i);

  // `viewMask`: multiview over those layers of the attachments (the render probe's layered draw),
  // which then load what a clear left them (moved to COLOR_ATTACHMENT_OPTIMAL by the caller), so
  // that a layer no view writes reads as zero.
  VkRenderPass createRenderPass(uint32_t attachments, uint32_t viewMask = 0);

  // --- probes ---------------------------------------------------------------------------

  VkShaderModule shaderModule(const std::string& source, GlslStage stage);

  VkPipeline pipelineFor(const ProbeSetup& setup);

  VkPipeline graphicsPipeline(const std::string& vertexSource, const std::string& fragmentSource,
                              uint32_t attachments, VkPipelineLayout layout = VK_NULL_HANDLE,
                              VkRenderPass pass = VK_NULL_HANDLE);

  // The seed's 8-bit RGB where the device samples R8G8B8_UNORM, else RGBA8 with alpha 255.
  VkFormat rgb8Format();

  const Image& cubeFor(const ProbeSetup& setup);

  // The render probe's cube (probe.hpp's RenderPath), RGBA32F, drawn through the cameras (in the
  // input buffer, binding 0), the face each draw's instance: a render pass a face, its
  // framebuffer a 2D view of that layer; or a 2D image drawn and copied into each layer
  // (vkCmdCopyImage). Viewport (0, 0, n, n): row 0 is normalized y = -1, as GL's.
  Image renderedCube(const ProbeSetup& setup);

  // The first `levels` levels of a cube or cube map array of `cubes` cubes from `bytes`, laid
  // out level after level as the host image's (CubeImage::levelOffset), each level's layer-faces
  // in order: one copy a level (perFace: one a layer-face and level), left ready for sampling.
  // Every level made: all the bytes (a compressed cube's blocks are its one level).
  void uploadLevels(const Image& image, std::span<const uint8_t> bytes, const CubeImage& img,
                    int levels, uint32_t cubes, bool perFace = false);

  // Tightly packed layers from host memory into the image, left ready for sampling.
  void upload(const Image& image, const void* bytes, size_t size, uint32_t w, uint32_t h,
              uint32_t layers);
  // `size` bytes from host memory into the image by `copies`, its first `levels` levels left
  // ready for sampling.
  void upload(const Image& image, const void* bytes, size_t size,
              const std::vector<VkBufferImageCopy>& copies, uint32_t levels);

  // A parameterization's own image (sampled at binding 4 in place of the cube's layers).
  const Image& mapFor(Parameterization p, int faceSize);

  void bindDescriptors(const Image& cube, VkImageView layersView, VkSampler sampler);

  // NEAREST or LINEAR (filtersLinear), seamless (Vulkan's cube maps always are) or, where that
  // matters (seamlessMatters), non-seamless through VK_EXT_non_seamless_cube_map; the cube's
  // wrap mode; the mip probe's chain: its mipmap mode and LOD clamps ("Image Level(s)
  // Selection"), every other the base level only. Made on first use in a case, released with
  // its images.
  VkSampler samplerFor(const ProbeSetup& setup);

  void releaseCaseState() override;

  void prepare(const ProbeSetup& setup, uint32_t chunkSamples) override;

  // Records a draw of `vertices` vertices with `pipeline` into the first `attachments` render
  // targets over w x h (cleared first when `clear`), then their copy to the host buffer, rows
  // of w packed tightly, attachment after attachment.
  void recordDraw(VkPipeline pipeline, uint32_t attachments, uint32_t w, uint32_t h,
                  uint32_t vertices, bool clear);

  // The first n texels of each of `attachments` copied targets, interleaved per sample.
  void unpack(uint32_t attachments, size_t n, std::span<glm::vec4> out);

  void runChunk(const ProbeSetup& setup, uint32_t n, std::span<const glm::vec4> in,
                std::span<glm::vec4> out, DriverTimings& t) override;

  void drawScene(const SceneDraw& draw, std::span<const glm::vec4> buffer,
                 std::span<glm::vec4> pixels, DriverTimings& t) override;

  // --- commands -------------------------------------------------------------------------

  void begin();

  void submitAndWait();

  void barrier(VkImage image, VkImageSubresourceRange range, VkImageLayout from, VkImageLayout to,
               VkAccessFlags srcAccess, VkAccessFlags dstAccess, VkPipelineStageFlags srcStage,
               VkPipelineStageFlags dstStage);

  void hostReadBarrier(VkPipelineStageFlags stage, VkAccessFlags access);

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

}  // namespace envmap

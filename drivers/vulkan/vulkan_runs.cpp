// The Vulkan backend's buffers, images, render passes and pipelines, and the runs: a chunk of
// samples drawn or dispatched, a scene drawn, each submission waited for.
#include "vulkan_driver.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

namespace envmap {

void VulkanDriver::ensureCapacity(uint32_t samples) {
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

uint32_t VulkanDriver::memoryType(uint32_t typeBits, VkMemoryPropertyFlags need,
                                  VkMemoryPropertyFlags want) {
  VkPhysicalDeviceMemoryProperties mem;
  vkGetPhysicalDeviceMemoryProperties(physical_, &mem);
  for (VkMemoryPropertyFlags flags : {need | want, need})
    for (uint32_t i = 0; i < mem.memoryTypeCount; ++i)
      if ((typeBits >> i & 1u) && (mem.memoryTypes[i].propertyFlags & flags) == flags) return i;
  throw DriverError("no suitable Vulkan memory type");
}

VkDeviceMemory VulkanDriver::allocate(VkMemoryRequirements req, VkMemoryPropertyFlags need,
                                      VkMemoryPropertyFlags want) {
  VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  info.allocationSize = req.size;
  info.memoryTypeIndex = memoryType(req.memoryTypeBits, need, want);
  VkDeviceMemory memory;
  vk(vkAllocateMemory(device_, &info, nullptr, &memory), "vkAllocateMemory");
  return memory;
}

Buffer VulkanDriver::createBuffer(VkDeviceSize size, VkBufferUsageFlags usage,
                                  VkMemoryPropertyFlags need, VkMemoryPropertyFlags want) {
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

Image VulkanDriver::createImage(VkFormat format, uint32_t w, uint32_t h, uint32_t layers,
                                VkImageUsageFlags usage, bool array, const MipChain& mip,
                                bool cubeArray) {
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

void VulkanDriver::destroy(Buffer& b) {
  vkDestroyBuffer(device_, b.buffer, nullptr);
  vkFreeMemory(device_, b.memory, nullptr);
}

void VulkanDriver::destroy(Image& i) {
  vkDestroyImageView(device_, i.layers, nullptr);
  vkDestroyImageView(device_, i.view, nullptr);
  vkDestroyImage(device_, i.image, nullptr);
  vkFreeMemory(device_, i.memory, nullptr);
}

VkRenderPass VulkanDriver::createRenderPass(uint32_t attachments, uint32_t viewMask) {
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

VkShaderModule VulkanDriver::shaderModule(const std::string& source, GlslStage stage) {
  const std::vector<uint32_t> spirv = glslToSpirv(source, stage);
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = spirv.size() * sizeof(uint32_t);
  info.pCode = spirv.data();
  VkShaderModule m;
  vk(vkCreateShaderModule(device_, &info, nullptr, &m), "vkCreateShaderModule");
  return m;
}

VkPipeline VulkanDriver::pipelineFor(const ProbeSetup& setup) {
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

VkPipeline VulkanDriver::graphicsPipeline(const std::string& vertexSource,
                                          const std::string& fragmentSource, uint32_t attachments,
                                          VkPipelineLayout layout, VkRenderPass pass) {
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
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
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

void VulkanDriver::releaseCaseState() {
  vkDeviceWaitIdle(device_);
  for (auto& [key, c] : cubes_) destroy(c);
  cubes_.clear();
  for (auto& [key, m] : maps_) destroy(m);
  maps_.clear();
  for (auto& [key, sampler] : samplers_) vkDestroySampler(device_, sampler, nullptr);
  samplers_.clear();
}

void VulkanDriver::prepare(const ProbeSetup& setup, uint32_t chunkSamples) {
  ensureCapacity(chunkSamples);
  pipeline_ = pipelineFor(setup);
  const Image& cube = cubeFor(setup);
  const auto map = parameterizationOf(setup.method);
  bindDescriptors(cube, map ? mapFor(*map, setup.faceSize).view : cube.layers, samplerFor(setup));
  checkValidation("preparing the probe");
}

void VulkanDriver::recordDraw(VkPipeline pipeline, uint32_t attachments, uint32_t w, uint32_t h,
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

void VulkanDriver::unpack(uint32_t attachments, size_t n, std::span<glm::vec4> out) {
  for (uint32_t a = 0; a < attachments; ++a) {
    const auto* image = reinterpret_cast<const glm::vec4*>(
        static_cast<const uint8_t*>(readback_.mapped) + a * targetBytes_);
    for (size_t s = 0; s < n; ++s) out[s * attachments + a] = image[s];
  }
}

void VulkanDriver::runChunk(const ProbeSetup& setup, uint32_t n, std::span<const glm::vec4> in,
                            std::span<glm::vec4> out, DriverTimings& t) {
  const uint32_t outVec4s = uint32_t(outputVec4s(setup.kind));
  auto start = Clock::now();
  std::memcpy(inputs_.mapped, in.data(), in.size_bytes());
  const uint32_t params[4] = {n, kTargetWidth, std::bit_cast<uint32_t>(setup.arrayLayer), 0};
  std::memcpy(params_.mapped, params, sizeof params);
  t.upload += since(start);

  start = Clock::now();
  begin();
  if (setup.stage == Stage::Fragment) {
    recordDraw(pipeline_, outVec4s, kTargetWidth, (n + kTargetWidth - 1) / kTargetWidth, 3, false);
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

void VulkanDriver::drawScene(const SceneDraw& draw, std::span<const glm::vec4> buffer,
                             std::span<glm::vec4> pixels, DriverTimings& t) {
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

void VulkanDriver::begin() {
  vk(vkResetCommandBuffer(cmd_, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vk(vkBeginCommandBuffer(cmd_, &info), "vkBeginCommandBuffer");
}

void VulkanDriver::submitAndWait() {
  vk(vkEndCommandBuffer(cmd_), "vkEndCommandBuffer");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd_;
  vk(vkResetFences(device_, 1, &fence_), "vkResetFences");
  vk(vkQueueSubmit(queue_, 1, &submit, fence_), "vkQueueSubmit");
  vk(vkWaitForFences(device_, 1, &fence_, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

void VulkanDriver::barrier(VkImage image, VkImageSubresourceRange range, VkImageLayout from,
                           VkImageLayout to, VkAccessFlags srcAccess, VkAccessFlags dstAccess,
                           VkPipelineStageFlags srcStage, VkPipelineStageFlags dstStage) {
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

void VulkanDriver::hostReadBarrier(VkPipelineStageFlags stage, VkAccessFlags access) {
  VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  b.srcAccessMask = access;
  b.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd_, stage, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &b, 0, nullptr, 0, nullptr);
}

}  // namespace envmap

// The Vulkan backend's cube maps (and the other parameterizations' maps): made fresh for each
// case's setup, uploaded by its path, bound with the sampler the setup names.
#include "vulkan_driver.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

namespace envmap {

VkFormat VulkanDriver::rgb8Format() {
  VkFormatProperties props;
  vkGetPhysicalDeviceFormatProperties(physical_, VK_FORMAT_R8G8B8_UNORM, &props);
  return (props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT)
             ? VK_FORMAT_R8G8B8_UNORM
             : VK_FORMAT_R8G8B8A8_UNORM;
}

const Image& VulkanDriver::cubeFor(const ProbeSetup& setup) {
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
    Image array =
        createImage(kFormats[int(setup.format)], n, n, layers,
                    VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, false, mip, true);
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

Image VulkanDriver::renderedCube(const ProbeSetup& setup) {
  const uint32_t n = uint32_t(setup.faceSize);
  const std::array<glm::mat4, kFaceCount> cameras = setup.cameras ? *setup.cameras : cubeCameras();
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
    vkCmdBindDescriptorSets(cmd_, VK_PIPELINE_BIND_POINT_GRAPHICS, renderLayout_, 0, 1, &renderSet_,
                            0, nullptr);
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

void VulkanDriver::uploadLevels(const Image& image, std::span<const uint8_t> bytes,
                                const CubeImage& img, int levels, uint32_t cubes, bool perFace) {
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

void VulkanDriver::upload(const Image& image, const void* bytes, size_t size, uint32_t w,
                          uint32_t h, uint32_t layers) {
  VkBufferImageCopy copy{};  // layer 0 (+X for a cube) first
  copy.imageSubresource = {image.aspect, 0, 0, layers};
  copy.imageExtent = {w, h, 1};
  upload(image, bytes, size, {copy}, 1);
}

void VulkanDriver::upload(const Image& image, const void* bytes, size_t size,
                          const std::vector<VkBufferImageCopy>& copies, uint32_t levels) {
  if (staging_.size < size) {  // kept between uploads, grown on demand: only bytes pass
    destroy(staging_);         // through it, each upload overwrites what it reads
    staging_ = {};
    staging_ =
        createBuffer(size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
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

const Image& VulkanDriver::mapFor(Parameterization p, int faceSize) {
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

void VulkanDriver::bindDescriptors(const Image& cube, VkImageView layersView, VkSampler sampler) {
  const VkDescriptorBufferInfo in{inputs_.buffer, 0, VK_WHOLE_SIZE};
  const VkDescriptorBufferInfo params{params_.buffer, 0, VK_WHOLE_SIZE};
  const VkDescriptorBufferInfo out{outputs_.buffer, 0, VK_WHOLE_SIZE};
  const VkDescriptorImageInfo image{sampler, cube.view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  const VkDescriptorImageInfo layers{sampler, layersView, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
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

VkSampler VulkanDriver::samplerFor(const ProbeSetup& setup) {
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

}  // namespace envmap

#include "heat.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace envmap::report {
namespace {

// 8-bit pixels as PNG, with zlib's fastest level and no row filters: the report writes
// hundreds of these, and the defaults spent most of its time on them for a few percent of size.
void writePng(const std::filesystem::path& png, int width, int height, int channels,
              const uint8_t* px) {
  auto out = OIIO::ImageOutput::create(png.string());
  if (!out) throw std::runtime_error(png.string() + ": OpenImageIO cannot write PNG");
  OIIO::ImageSpec spec(width, height, channels, OIIO::TypeDesc::UINT8);
  spec.attribute("png:compressionLevel", 1);
  spec.attribute("png:filter", 8);  // PNG_FILTER_NONE: no per-row filter search
  if (!out->open(png.string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, px) ||
      !out->close())
    throw std::runtime_error(png.string() + ": " + out->geterror());
}

}  // namespace

bool writeHeatMap(const std::filesystem::path& png, const FaceHeat& heat) {
  if (heat.cells.empty()) return false;
  constexpr int kScale = 4, kFace = kHeatBins * kScale, kW = 4 * kFace, kH = 3 * kFace;
  // Cell of each face in the cross: +X -X +Y -Y +Z -Z.
  constexpr int kCol[kFaceCount] = {2, 0, 1, 1, 1, 3}, kRow[kFaceCount] = {1, 1, 0, 2, 1, 1};
  constexpr uint8_t kColour[3][3] = {{40, 110, 255}, {255, 150, 20}, {230, 30, 30}};
  uint32_t most = 1;
  for (uint32_t n : heat.cells) most = std::max(most, n);
  std::vector<uint8_t> px(size_t(kW) * kH * 3, 255);
  for (int f = 0; f < kFaceCount; ++f)
    for (int tb = 0; tb < kHeatBins; ++tb)
      for (int sb = 0; sb < kHeatBins; ++sb) {
        // The most severe class present in the cell, its brightness from the count (log).
        uint8_t rgb[3] = {205, 205, 205};
        for (int cls = 2; cls >= 0; --cls)
          if (const uint32_t n = heat.at(cls, f, tb, sb)) {
            const double w = 0.35 + 0.65 * std::log1p(n) / std::log1p(most);
            for (int c = 0; c < 3; ++c) rgb[c] = uint8_t(255 - w * (255 - kColour[cls][c]));
            break;
          }
        for (int dy = 0; dy < kScale; ++dy)
          for (int dx = 0; dx < kScale; ++dx) {
            const int x = kCol[f] * kFace + sb * kScale + dx,
                      y = kRow[f] * kFace + tb * kScale + dy;
            std::copy(rgb, rgb + 3, &px[(size_t(y) * kW + x) * 3]);
          }
      }
  writePng(png, kW, kH, 3, px.data());
  return true;
}

void convertToPng(const std::filesystem::path& from, const std::filesystem::path& png) {
  auto in = OIIO::ImageInput::open(from.string());
  if (!in) throw std::runtime_error(from.string() + ": " + OIIO::geterror());
  const OIIO::ImageSpec spec = in->spec();
  std::vector<uint8_t> px(size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, px.data()))
    throw std::runtime_error(from.string() + ": " + in->geterror());
  in->close();
  writePng(png, spec.width, spec.height, spec.nchannels, px.data());
}

}  // namespace envmap::report

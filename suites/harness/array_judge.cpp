#include "array_judge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "envmap/layer.hpp"

namespace envmap {
namespace {

// Adds layer l to what r has read: the first, or a second (mixed).
void saw(LayerReading& r, int l) {
  if (r.layer < 0)
    r.layer = l;
  else if (l != r.layer && r.other < 0)
    r.other = l;
}

// The sample's layer coordinate: its input's w, or the case's where w is the mip probe's
// lambda or bias.
float layerCoordinate(const ProbeSetup& setup, const glm::vec4* in) {
  return mipmapped(setup.kind) ? setup.arrayLayer : in[0].w;
}

}  // namespace

LayerReading readLayer(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out) {
  LayerReading r;
  const int n = outputVec4s(setup.kind);
  for (int k = 0; k < n; ++k) r.plain[k] = r.asAllowed[k] = out[k];
  if (setup.kind == ProbeKind::Gather) {  // each tap's id: base + l 6 n^2
    const double ids = double(kFaceCount) * setup.faceSize * setup.faceSize;
    for (int k = 0; k < n; ++k)
      for (int c = 0; c < 4; ++c) {
        const double v = out[k][c];
        if (!(v >= 1.0 && v <= ids * setup.cubeLayers && v == std::floor(v))) continue;
        const int l = int((v - 1.0) / ids);
        saw(r, l);
        r.plain[k][c] = float(v - l * ids);
      }
    // A missing corner tap, the three others' average (or between them), lies within its
    // layer's ids too: moved with them.
    if (r.layer >= 0 && r.other < 0)
      for (int k = 0; k < n; ++k)
        for (int c = 0; c < 4; ++c) {
          const double v = out[k][c];
          if (v != std::floor(v) && v > 1.0 + r.layer * ids && v < (r.layer + 1) * ids)
            r.plain[k][c] = float(v - r.layer * ids);
        }
    for (int k = 0; k < n; ++k) r.asAllowed[k] = r.plain[k];
    return r;
  }
  if (mipmapped(setup.kind)) {  // the face channel f + 6 l (a blend of one layer's faces too)
    const LayerRange allowed = selectLayers(setup.arrayLayer, setup.cubeLayers);
    const double x = out[0].x;
    r.plain[0].x = r.asAllowed[0].x = float(x - kFaceCount * allowed.lo);
    if (setup.method == Method::QueryLod || !std::isfinite(x)) return r;  // no texel read
    const int l = int(std::floor((x + 0.5) / kFaceCount));
    if (l >= 0 && l < setup.cubeLayers) {
      saw(r, l);
      r.plain[0].x = float(x - kFaceCount * l);
    }
    return r;
  }
  // Lookup and linear: alpha 1 + l for a texel of layer l, or a blend of one layer's texels.
  // Any other alpha (a blend with a tap read as zero, or of two layers' texels), and any alpha
  // whose readback is no good lookup of the layer it names, is judged as the allowed layer's
  // nearest it: the plain judge says how far off it is.
  const double a = out[0].w, whole = std::nearbyint(a);
  const LayerRange allowed = selectLayers(in[0].w, setup.cubeLayers);
  const double nearest = std::clamp(whole - 1.0, double(allowed.lo), double(allowed.hi));
  r.asAllowed[0].w = float(a / (1.0 + nearest));
  if (whole >= 1.0 && whole <= setup.cubeLayers && std::fabs(a - whole) <= whole * 0x1p-8) {
    saw(r, int(whole) - 1);
    r.plain[0].w = float(a / whole);  // as layer 0's alpha 1, its relative error kept
  } else {
    r.plain[0].w = r.asAllowed[0].w;
  }
  return r;
}

std::optional<SampleVerdict> layerVerdict(const ProbeSetup& setup, const glm::vec4* in,
                                          const LayerReading& r) {
  if (r.layer < 0) return std::nullopt;
  const LayerRange allowed = selectLayers(layerCoordinate(setup, in), setup.cubeLayers);
  int off = allowed.distance(r.layer);
  if (r.other >= 0) off = std::max({off, allowed.distance(r.other), 1});  // one layer read
  if (off == 0) return std::nullopt;
  SampleVerdict v{Verdict::Fail, INFINITY, 0.0};
  v.failure = Failure::WrongLayer;
  v.measure = off;
  return v;
}

std::string describeLayer(const ProbeSetup& setup, const glm::vec4* in, const LayerReading& r) {
  const LayerRange allowed = selectLayers(layerCoordinate(setup, in), setup.cubeLayers);
  const std::string range = allowed.lo == allowed.hi
                                ? fmt::format("layer {}", allowed.lo)
                                : fmt::format("layers {} .. {}", allowed.lo, allowed.hi);
  const std::string read = r.layer < 0    ? std::string("no layer's id")
                           : r.other >= 0 ? fmt::format("layers {} and {}", r.layer, r.other)
                                          : fmt::format("layer {}", r.layer);
  return fmt::format("layer coordinate {} of {} cubes ({} allowed) read {}; ",
                     layerCoordinate(setup, in), setup.cubeLayers, range, read);
}

}  // namespace envmap

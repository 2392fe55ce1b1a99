// Cube map arrays (ProbeSetup::cubeLayers): the layer a readback names (cubeArrayTexels' ids,
// decoded here on their own), judged against the layers its coordinate selects (layer.hpp);
// the rest of the readback, its layer taken out, is judged as the plain cube's.
#pragma once

#include <optional>
#include <string>

#include <glm/vec4.hpp>

#include "judge.hpp"

namespace envmap {

struct LayerReading {
  int layer = -1;          // the layer the readback names; -1: none decodes (the plain judge says
                           // what it is)
  int other = -1;          // a second layer among its taps or channels, where it mixes two
  glm::vec4 plain[2];      // the readback as layer 0's ids
  glm::vec4 asAllowed[2];  // lookup and linear: as if of the allowed layer nearest its alpha
};

// The sample's outputs (outputVec4s of the kind) read as a layer and layer 0's ids: lookup and
// linear, alpha 1 + l (a blend of one layer's texels keeps it within 2^-8 relative; any other
// alpha is scaled as the allowed layer's nearest it, for the plain judge); gather, each tap's
// packed id less l 6 n^2; mip, the face channel f + 6 l less 6 l (textureQueryLod's readback
// names no layer). `in`: the sample's input (w: the layer coordinate; the mip probe's is the
// case's, ProbeSetup::arrayLayer).
LayerReading readLayer(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out);

// A failure (wrong-layer) where the layer read is not one the coordinate in[0].w selects, or
// the readback mixes two layers; nothing otherwise. Only a readback that is a good lookup of
// the layer it names fails so (judge.cpp): any other is judged as the allowed layer's.
std::optional<SampleVerdict> layerVerdict(const ProbeSetup& setup, const glm::vec4* in,
                                          const LayerReading& r);

// "layer coordinate q (layers lo .. hi allowed) read l; " for a failure message.
std::string describeLayer(const ProbeSetup& setup, const glm::vec4* in, const LayerReading& r);

}  // namespace envmap

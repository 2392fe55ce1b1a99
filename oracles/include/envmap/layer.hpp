// The layer of a cube map array a lookup's fourth coordinate selects. Vulkan's "Unnormalized
// Texel Coordinate Operations": l = clamp(RNE(a), 0, layerCount - 1), RNE rounding to the
// nearest whole number, ties to even, where the spec lets an implementation round a tie up
// (floor(a + 1/2)) instead; GL (ARB_texture_cube_map_array, core since GL 4.0 and ES 3.2) treats q
// "as an unnormalized floating-point value identifying the layer" and "cube map array texture
// lookups do not filter between layers". So: the nearest layer, at a tie either neighbour, clamped
// to the array. The coordinate arrives untouched (the shader passes the input through), so no
// precision widens the rule.
#pragma once

#include <algorithm>
#include <cmath>

namespace envmap {

struct LayerRange {
  int lo, hi;  // the layers allowed, lo <= hi
  bool contains(int l) const { return lo <= l && l <= hi; }
  // Layers from the range (0 inside it).
  int distance(int l) const { return l < lo ? lo - l : l > hi ? l - hi : 0; }
};

// The layers coordinate a may select in an array of `layers` cubes; every layer for NaN (the
// spec gives RNE no value there).
inline LayerRange selectLayers(float a, int layers) {
  const int top = layers - 1;
  if (std::isnan(a)) return {0, top};
  const double x = a, below = std::floor(x);
  auto clamped = [&](double l) { return int(std::clamp(l, 0.0, double(top))); };
  if (x - below == 0.5) return {clamped(below), clamped(below + 1.0)};  // a tie: either way
  return {clamped(std::nearbyint(x)), clamped(std::nearbyint(x))};
}

}  // namespace envmap

#include "envmap/gather.hpp"

#include <algorithm>
#include <cmath>

#include "envmap/float_bits.hpp"

namespace envmap {

GatherQuad gatherQuad(Face f, int i0, int j0, int size, bool seamless) {
  // The result's order: (i0, j1), (i1, j1), (i1, j0), (i0, j0).
  static constexpr int kDi[4] = {0, 1, 1, 0}, kDj[4] = {1, 1, 0, 0};
  GatherQuad q;
  for (int k = 0; k < 4; ++k) {
    int i = i0 + kDi[k], j = j0 + kDj[k];
    const bool outI = i < 0 || i >= size, outJ = j < 0 || j >= size;
    if (!seamless || (!outI && !outJ)) {
      q.taps[k] = {f, std::clamp(i, 0, size - 1), std::clamp(j, 0, size - 1)};
    } else if (outI && outJ) {
      q.missing = k;
      q.taps[k] = {f, -1, -1};
    } else {
      q.taps[k] = *adjacentTexel(f, i, j, size);
    }
  }
  return q;
}

GatherQuad exactGather(const glm::vec3& r, int size, bool seamless) {
  const Face f = selectFace(r);
  const FaceCoord st = faceCoord(r, f);
  return gatherQuad(f, floorToInt(st.s * size - 0.5), floorToInt(st.t * size - 0.5), size,
                    seamless);
}

GatherAcceptance acceptGather(const glm::vec3& r, int size, bool seamless,
                              const LinearPrecision& p) {
  GatherAcceptance acc;
  if (!isDefinedDirection(r)) return acc;
  acc.defined = true;
  acc.exact = exactGather(r, size, seamless);
  const double e = p.coordError * size + p.weightError;
  forEachReachableQuad(r, size, e, p.faceTie, [&](Face f, double, double, int i0, int j0) {
    const GatherQuad q =
        gatherQuad(f, std::clamp(i0, -1, size - 1), std::clamp(j0, -1, size - 1), size, seamless);
    if (std::find(acc.quads.begin(), acc.quads.end(), q) == acc.quads.end()) acc.quads.push_back(q);
  });
  return acc;
}

GatherAnswer answerGather(const glm::vec3& r, int size, bool seamless,
                          const Tiers<LinearPrecision>& tiers) {
  GatherAnswer a{acceptGather(r, size, seamless, tiers.strict), {}};
  if (a.strict.defined) a.spec = acceptGather(r, size, seamless, tiers.spec);
  return a;
}

}  // namespace envmap

// The hard cases' inputs for undefined inputs, LINEAR filtering and the other
// parameterizations (hard_inputs.hpp).
#include "hard_inputs.hpp"

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "envmap/float_bits.hpp"
#include "generators.hpp"

namespace envmap {

using dvec3 = glm::dvec3;

// ---- undefined inputs ---------------------------------------------------------------------

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

CaseInputs undefinedDirections() {
  Builder b(1);
  for (int signs = 0; signs < 8; ++signs)  // the zero vector, every sign of zero
    b.add({signs & 1 ? -0.0f : 0.0f, signs & 2 ? -0.0f : 0.0f, signs & 4 ? -0.0f : 0.0f, 0.0f});
  for (int c = 0; c < 3; ++c)
    for (float bad : {kNaN, -kNaN, kInf, -kInf}) {
      glm::vec4 v(0.5f, -0.25f, 0.75f, 0.0f);
      v[c] = bad;
      b.add(v);
    }
  for (float d : {1e-40f, -3e-39f, 1e-45f}) b.add({d, -d, d * 0.5f, 0.0f});  // all denormal
  b.add({kInf, kInf, kInf, 0.0f});
  b.add({kNaN, kInf, 0.0f, 0.0f});
  return b.done();
}

CaseInputs undefinedVectors(bool refracts) {
  Builder b(2);
  const glm::vec4 i(0.6f, -0.8f, 0.0f, refracts ? 1.5f : 0.0f), n(0.0f, 1.0f, 0.0f, 0.0f);
  for (int c = 0; c < 3; ++c)
    for (float bad : {kNaN, kInf, -kInf}) {
      glm::vec4 vi = i, vn = n;
      vi[c] = bad;
      b.add(vi, n);
      vn[c] = bad;
      b.add(i, vn);
    }
  if (refracts)
    for (float bad : {kNaN, kInf, -kInf}) b.add(glm::vec4(i.x, i.y, i.z, bad), n);
  return b.done();
}

// ---- LINEAR filtering ---------------------------------------------------------------------

CaseInputs texelCentres(int size) {
  Builder b(1);
  for (int f = 0; f < kFaceCount; ++f)
    for (int k = 0; k < 64; ++k) {
      const int i = (k * 5) % size, j = (k * 3 + 1) % size;
      b.add(vec(
          directionOnFace(Face(f), 2.0 * (i + 0.5) / size - 1.0, 2.0 * (j + 0.5) / size - 1.0)));
    }
  return b.done();
}

// s or t -> an edge of the face: d texels from it (d < 1/2 is past the last texel centre, where
// a seamless cube blends in the neighbouring face).
CaseInputs faceEdgeApproach(int size) {
  Builder b(1);
  sweep(b, 20, [&](double d) {
    for (int f = 0; f < kFaceCount; ++f)
      for (int k = 0; k < 8; ++k) {
        const double across = 2.0 * ((k * 3 + 0.5) / 8.0) - 1.0;  // somewhere along the edge
        const double near = 2.0 * (size - d) / size - 1.0;        // d texels inside the edge
        for (double e : {near, -near}) {
          b.add(vec(directionOnFace(Face(f), e, across)));
          b.add(vec(directionOnFace(Face(f), across, e)));
        }
      }
  });
  return b.done();
}

// (s, t) -> a corner of the face, d texels from both edges.
CaseInputs faceCornerApproach(int size) {
  Builder b(1);
  sweep(b, 20, [&](double d) {
    const double near = 2.0 * (size - d) / size - 1.0;
    for (int f = 0; f < kFaceCount; ++f)
      for (double sc : {near, -near})
        for (double tc : {near, -near}) b.add(vec(directionOnFace(Face(f), sc, tc)));
  });
  return b.done();
}

// The 8 exact cube corners and the 12 exact edge midpoints, at a few scales: ties of two or
// three major axes, where a LINEAR footprint spans two or three faces.
CaseInputs exactCornersAndEdges() {
  Builder b(1);
  for (float m : {1.0f, 0.125f, 7.0f}) {
    for (int corner = 0; corner < 8; ++corner)
      b.add({corner & 1 ? -m : m, corner & 2 ? -m : m, corner & 4 ? -m : m, 0.0f});
    for (int zero = 0; zero < 3; ++zero)  // the axis that is 0 at the edge's midpoint
      for (int signs = 0; signs < 4; ++signs) {
        glm::vec4 v(0.0f);
        v[(zero + 1) % 3] = signs & 1 ? -m : m;
        v[(zero + 2) % 3] = signs & 2 ? -m : m;
        b.add(v);
      }
  }
  return b.done();
}

// ---- other parameterizations -------------------------------------------------------------

// Directions at angle d from the unit axis `pole` (0 x, 1 y, 2 z, sign), at 16 azimuths.
CaseInputs aroundPole(int axis, double sign) {
  Builder b(1);
  sweep(b, 24, [&](double d) {
    for (int k = 0; k < 16; ++k) {
      const double phi = 2.0 * std::numbers::pi * (k + 0.25) / 16.0;
      dvec3 v;
      v[axis] = sign * std::cos(d);
      v[(axis + 1) % 3] = std::sin(d) * std::cos(phi);
      v[(axis + 2) % 3] = std::sin(d) * std::sin(phi);
      b.add(vec(v));
    }
  });
  return b.done();
}

// The equirectangular seam (x = 0 on the +Z side): d rad of longitude either side, at five
// latitudes.
CaseInputs seamSweep() {
  Builder b(1);
  sweep(b, 24, [&](double d) {
    for (double lat : {-1.2, -0.5, 0.0, 0.5, 1.2})
      for (double side : {-1.0, 1.0})
        b.add(
            vec({side * std::sin(d) * std::cos(lat), std::sin(lat), std::cos(d) * std::cos(lat)}));
  });
  return b.done();
}

// The dual paraboloid's rim (z = 0): d rad above and below it, at 16 azimuths.
CaseInputs rimSweep() {
  Builder b(1);
  sweep(b, 24, [&](double d) {
    for (int k = 0; k < 16; ++k)
      for (double side : {-1.0, 1.0}) {
        const double phi = 2.0 * std::numbers::pi * (k + 0.25) / 16.0;
        b.add(vec({std::cos(d) * std::cos(phi), std::cos(d) * std::sin(phi), side * std::sin(d)}));
      }
  });
  return b.done();
}

// The octahedral fold's edges on the back half: x (or y) d rad from 0, z < 0.
CaseInputs foldSweep() {
  Builder b(1);
  sweep(b, 24, [&](double d) {
    for (double psi : {-1.2, -0.6, 0.3, 0.9})
      for (int axis = 0; axis < 2; ++axis)
        for (double side : {-1.0, 1.0}) {
          dvec3 v(0.0, 0.0, -std::cos(d) * std::cos(psi));
          v[axis] = side * std::sin(d);
          v[1 - axis] = std::cos(d) * std::sin(psi);
          b.add(vec(v));
        }
  });
  return b.done();
}

}  // namespace envmap

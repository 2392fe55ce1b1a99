// The hard cases: deterministic inputs aimed where implementations disagree, and sweeps that
// approach each failure point geometrically.
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "case_builder.hpp"
#include "cases.hpp"
#include "envmap/float_bits.hpp"
#include "generators.hpp"
#include "hard_inputs.hpp"

namespace envmap {
namespace {

using dvec3 = glm::dvec3;

// ---- cube faces ---------------------------------------------------------------------------

// Visits the 12 edges: major axes a < b with signs, the third axis c, positions t along it.
template <typename Fn>
void forEdges(Fn&& fn) {
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      for (int sa = 0; sa < 2; ++sa)
        for (int sb = 0; sb < 2; ++sb)
          for (double t : {-0.75, -0.3, 0.0, 0.41, 0.9})
            fn(a, b, 3 - a - b, sa ? -1.0 : 1.0, sb ? -1.0 : 1.0, t);
}

CaseInputs faceEdges() {
  Builder b(1);
  forEdges([&](int a, int bb, int c, double sa, double sb, double t) {
    for (float m : {1.0f, 2.5f, 1e-20f, 1e20f}) {
      glm::vec4 base(0.0f);
      base[a] = float(sa * m), base[bb] = float(sb * m), base[c] = float(t * m);
      for (int k = -8; k <= 8; ++k) {
        glm::vec4 v = base;
        v[bb] = stepUlps(v[bb], k);
        b.add(v);
        if (k == 0) continue;
        v = base;
        v[a] = stepUlps(v[a], k);
        b.add(v);
      }
    }
  });
  return b.done();
}

CaseInputs faceEdgeSweep() {
  Builder b(1);
  sweep(b, 24, [&](double d) {
    forEdges([&](int a, int bb, int c, double sa, double sb, double t) {
      for (double side : {-1.0, 1.0}) {  // the other axis just below, then just above
        glm::vec4 v(0.0f);
        v[a] = float(sa), v[bb] = float(sb * (1.0 + side * d)), v[c] = float(t);
        b.add(v);
      }
    });
  });
  return b.done();
}

CaseInputs corners() {
  Builder b(1);
  for (int corner = 0; corner < 8; ++corner)
    for (float m : {1.0f, 3.0f, 1e-30f, 1e30f})
      for (int kx = -3; kx <= 3; ++kx)
        for (int ky = -3; ky <= 3; ++ky)
          for (int kz = -3; kz <= 3; ++kz) {
            const float x = corner & 1 ? -m : m, y = corner & 2 ? -m : m, z = corner & 4 ? -m : m;
            b.add({stepUlps(x, kx), stepUlps(y, ky), stepUlps(z, kz), 0.0f});
          }
  return b.done();
}

CaseInputs cornerSweep() {
  Builder b(1);
  sweep(b, 24, [&](double d) {
    for (int corner = 0; corner < 8; ++corner)
      for (int big = 0; big < 3; ++big)    // which axis leads
        for (double side : {-1.0, 1.0}) {  // the others just below it, or it just below them
          dvec3 v(1.0 + (side > 0 ? 0.0 : d), 1.0 - (side > 0 ? d : 0.0),
                  1.0 - (side > 0 ? d / 2 : 0.0));
          dvec3 p(v[(3 - big) % 3], v[(4 - big) % 3], v[(5 - big) % 3]);
          for (int k = 0; k < 3; ++k)
            if (corner >> k & 1) p[k] = -p[k];
          b.add(vec(p));
        }
  });
  return b.done();
}

CaseInputs signedZeros() {
  Builder b(1);
  for (int axis = 0; axis < 3; ++axis)
    for (float major : {1.0f, -1.0f, 1e-37f, -3e38f})
      for (int zeros = 0; zeros < 4; ++zeros) {  // the two minor components as +0 / -0
        glm::vec4 v(0.0f);
        v[axis] = major;
        v[(axis + 1) % 3] = zeros & 1 ? -0.0f : 0.0f;
        v[(axis + 2) % 3] = zeros & 2 ? -0.0f : 0.0f;
        b.add(v);
      }
  forEdges([&](int a, int bb, int c, double sa, double sb, double t) {
    if (t != 0.0) return;
    for (float z : {0.0f, -0.0f}) {
      glm::vec4 v(0.0f);
      v[a] = float(sa), v[bb] = float(sb), v[c] = z;
      b.add(v);
    }
  });
  return b.done();
}

// Directions whose exact s * size (or t * size) is a whole number k, and their ULP neighbours:
// the texel boundaries of one face size.
CaseInputs texelBoundaries(int size) {
  Builder b(1);
  const int stride = std::max(1, size / 64);
  for (int f = 0; f < kFaceCount; ++f)
    for (int k = 0; k <= size; k += stride)
      for (int along = 0; along < 2; ++along) {
        const int j = (k * 7 + 3) % size;  // a texel centre on the other axis
        const double edge = 2.0 * k / size - 1.0, centre = 2.0 * (j + 0.5) / size - 1.0;
        const glm::vec4 base = vec(along ? directionOnFace(Face(f), centre, edge)
                                         : directionOnFace(Face(f), edge, centre));
        for (int c = 0; c < 3; ++c) {
          if (c == axisOf(Face(f))) continue;
          for (int u = -8; u <= 8; ++u) {
            if (u == 0 && c != (axisOf(Face(f)) + 1) % 3) continue;
            glm::vec4 v = base;
            v[c] = stepUlps(v[c], u);
            b.add(v);
          }
        }
      }
  return b.done();
}

CaseInputs texelBoundarySweep(int size) {
  Builder b(1);
  sweep(b, 24, [&](double d) {
    for (int f = 0; f < kFaceCount; ++f)
      for (int k : {1, size / 4 + 1, size / 2, size - 1})
        for (int along = 0; along < 2; ++along)
          for (double side : {-1.0, 1.0}) {
            const double edge = 2.0 * (k + side * d) / size - 1.0,
                         centre = 2.0 * (k / 3 + 0.5) / size - 1.0;
            b.add(vec(along ? directionOnFace(Face(f), centre, edge)
                            : directionOnFace(Face(f), edge, centre)));
          }
  });
  return b.done();
}

// ---- reflection and refraction ------------------------------------------------------------

// I at angle theta from -N, in the plane of N and a tangent, for orientation o.
struct Orientation {
  dvec3 n, t;
  explicit Orientation(uint64_t o) : n(randomUnit(1000 + o)) {
    const dvec3 any = std::fabs(n.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
    t = glm::normalize(glm::cross(n, any));
  }
  dvec3 incident(double theta) const { return std::sin(theta) * t - std::cos(theta) * n; }
};

// The ratios at which total internal reflection exists (eta > 1): every preset pair from the
// denser medium, and a few from the dense range.
std::vector<float> tirEtas() {
  std::vector<float> out;
  for (float e : iorSweep(8))
    if (e > 1.0f) out.push_back(e);
  return out;
}

CaseInputs criticalAngle() {
  Builder b(2);
  for (float eta : tirEtas()) {
    const double critical = std::asin(1.0 / eta);
    for (int o = 0; o < 8; ++o) {
      const Orientation orient(o);
      for (int k = -16; k <= 16; ++k)
        b.add(vec(orient.incident(critical + k * 0x1p-24), eta), vec(orient.n));
    }
  }
  return b.done();
}

CaseInputs criticalAngleSweep() {
  Builder b(2);
  const std::vector<float> etas = tirEtas();
  sweep(b, 24, [&](double d) {
    for (float eta : etas) {
      const double critical = std::asin(1.0 / eta);
      for (int o = 0; o < 4; ++o)
        for (double side : {-1.0, 1.0}) {
          const Orientation orient(o);
          const double theta = std::min(critical + side * d, std::numbers::pi / 2);
          b.add(vec(orient.incident(theta), eta), vec(orient.n));
        }
    }
  });
  return b.done();
}

// dot(N, I) -> 0: I at pi/2 - d from -N. Refract cycles through every eta of the sweep.
CaseInputs grazingSweep(bool refracts) {
  Builder b(2);
  const std::vector<float> etas = iorSweep(16);
  size_t e = 0;
  sweep(b, 24, [&](double d) {
    for (int o = 0; o < 64; ++o) {
      const Orientation orient(o);
      b.add(
          vec(orient.incident(std::numbers::pi / 2 - d), refracts ? etas[e++ % etas.size()] : 0.0f),
          vec(orient.n));
    }
  });
  return b.done();
}

// Random I and N; eta from `etas` in turn.
CaseInputs randomPairs(size_t n, uint64_t seed, const std::vector<float>& etas) {
  Builder b(2);
  for (size_t s = 0; s < n; ++s)
    b.add(vec(randomUnit(seed + 2 * s), etas.empty() ? 0.0f : etas[s % etas.size()]),
          vec(randomUnit(seed + 2 * s + 1)));
  return b.done();
}

CaseInputs normalIncidence() {
  Builder b(2);
  const std::vector<float> etas = iorSweep(16);
  for (size_t s = 0; s < 512; ++s) {
    const glm::vec4 n = vec(randomUnit(5000 + s));
    b.add(-n + glm::vec4(0, 0, 0, etas[s % etas.size()]), n);
  }
  return b.done();
}

std::vector<float> presetEtas() {
  std::vector<float> etas = iorSweep(0);
  return etas;
}

// Inputs the formulas are fragile on: lengths far from 1, magnitudes whose products overflow
// or underflow, denormal components, and I on the same side as N (dot(N, I) > 0).
CaseInputs fragileInputs(bool refracts) {
  Builder b(2);
  const std::vector<float> etas = iorSweep(16);
  size_t e = 0;
  auto add = [&](const dvec3& i, const dvec3& n) {
    b.add(vec(i, refracts ? etas[e++ % etas.size()] : 0.0f), vec(n));
  };
  for (int o = 0; o < 16; ++o) {
    const dvec3 i = randomUnit(7000 + 2 * o), n = randomUnit(7001 + 2 * o);
    for (double si : {0x1p-30, 0x1p-10, 1.0, 0x1p10, 0x1p30})
      for (double sn : {0x1p-30, 0x1p-10, 1.0, 0x1p10, 0x1p30}) add(i * si, n * sn);
    for (double big : {1e18, 1e19, 3e19, 1e20}) add(i * big, n * big);    // dot near overflow
    for (double small : {1e-20, 1e-25, 1e-39, 1e-42}) add(i * small, n);  // underflow, denormals
    add(i, n * 1e-41);
    const Orientation orient(o);
    add(-orient.incident(0.3 + 0.05 * o), orient.n);  // dot(N, I) > 0
  }
  return b.done();
}

// Every exact tie between faces, nudged 1 .. 4 ULPs in one component, either way: the 8 corners
// (|x| = |y| = |z|) and the 12 edges (two major components equal, the third 0 or a fraction),
// at magnitudes 1 and 7 (the direction (0, -7, 7) nudged to y = -7.0000005 is where llvmpipe's
// LINEAR came back with other bits at other batch positions). Each direction is placed at four
// positions of the batch, starting at 0, 5, 10 and 3 modulo 16, so results that depend on the
// lane, the quad or the SIMD group show up; random directions fill the gaps.
CaseInputs nearTies() {
  std::vector<glm::vec4> ties;
  for (float m : {7.0f, 1.0f}) {
    for (int sx = 0; sx < 2; ++sx)  // corners
      for (int sy = 0; sy < 2; ++sy)
        for (int sz = 0; sz < 2; ++sz) {
          const glm::vec4 corner(sx ? -m : m, sy ? -m : m, sz ? -m : m, 0.0f);
          for (int axis = 0; axis < 3; ++axis)
            for (int k : {-4, -3, -2, -1, 1, 2, 3, 4}) {
              glm::vec4 v = corner;
              v[axis] = stepUlps(v[axis], k);
              ties.push_back(v);
            }
        }
    forEdges([&](int a, int b, int c, double sa, double sb, double t) {
      if (t != 0.0 && t != 0.41) return;
      glm::vec4 edge(0.0f);
      edge[a] = float(sa * m), edge[b] = float(sb * m), edge[c] = float(t * m);
      for (int axis : {a, b})
        for (int k : {-4, -3, -2, -1, 1, 2, 3, 4}) {
          glm::vec4 v = edge;
          v[axis] = stepUlps(v[axis], k);
          ties.push_back(v);
        }
    });
  }
  Builder out(1);
  uint64_t filler = 0;
  for (size_t residue : {0, 5, 10, 3}) {
    while (out.samples() % 16 != residue) out.add(vec(randomUnit(12000 + filler++)));
    for (const glm::vec4& v : ties) out.add(v);
  }
  return out.done();
}

CaseSpec spec(std::string name, ProbeKind kind, int size, std::string what,
              std::function<CaseInputs()> inputs, std::string distanceUnit = "",
              bool seamless = true) {
  return explicitCase(std::move(name), {kind, Stage::Fragment, size, seamless}, std::move(what),
                      std::move(inputs), std::move(distanceUnit));
}

}  // namespace

std::vector<CaseSpec> hardCases() {
  using K = ProbeKind;
  std::vector<CaseSpec> cases = {
      spec("lookup/face-edges", K::Lookup, 64,
           "two major components equal and 1..8 ULPs apart, along all 12 edges", faceEdges),
      spec("lookup/face-edge-sweep", K::Lookup, 64,
           "the second component 2^-1 .. 2^-24 (relative) below and above the first", faceEdgeSweep,
           "relative difference of the two largest components"),
      spec("lookup/corners", K::Lookup, 64, "|x| = |y| = |z| and every 3-ULP neighbour, 8 corners",
           corners),
      spec("lookup/corner-sweep", K::Lookup, 64, "the corners approached 2^-1 .. 2^-24",
           cornerSweep, "relative distance from |x| = |y| = |z|"),
      spec("lookup/signed-zeros", K::Lookup, 64, "face centres and edges with -0.0 components",
           signedZeros),
  };
  // Powers of two, odd and non-power-of-two sizes (7, 63, 100: no shift can stand in for the
  // scale), and the driver's largest within the budget (largestFaceSize).
  for (int size : {1, 2, 7, 63, 64, 100, 1024})
    cases.push_back(spec("lookup/texel-boundaries-" + std::to_string(size), K::Lookup, size,
                         "exact s * size or t * size whole, and 1..8 ULPs either side",
                         [size] { return texelBoundaries(size); }));
  cases.push_back(spec("lookup/texel-boundaries-largest", K::Lookup, budgetFaceSize(),
                       fmt::format("the same on the driver's largest cube face within {} MiB "
                                   "of RGBA32F texels",
                                   kLargestFaceBytes >> 20),
                       nullptr));
  cases.back().inputsAtLargest = texelBoundaries;
  cases.push_back(spec(
      "lookup/texel-boundary-sweep", K::Lookup, 64,
      "s * 64 at 2^-1 .. 2^-24 texels either side of a boundary",
      [] { return texelBoundarySweep(64); }, "texels from the boundary"));
  // Where each other parameterization fails: its singular points, seams and rims.
  const struct {
    Method method;
    const char* name;
    const char* what;
    std::function<CaseInputs()> inputs;
  } maps[] = {
      {Method::SphereMap, "back-sweep", "2^-1 .. 2^-24 rad from the singular back direction -Z",
       [] { return aroundPole(2, -1.0); }},
      {Method::Equirect, "pole-sweep", "2^-1 .. 2^-24 rad from the pole +Y",
       [] { return aroundPole(1, 1.0); }},
      {Method::Equirect, "seam-sweep", "2^-1 .. 2^-24 rad of longitude either side of the seam",
       seamSweep},
      {Method::DualParaboloid, "rim-sweep", "2^-1 .. 2^-24 rad above and below the rim z = 0",
       rimSweep},
      {Method::Octahedral, "fold-sweep", "2^-1 .. 2^-24 rad from the fold's edges x = 0, y = 0",
       foldSweep},
  };
  for (const auto& m : maps) {
    cases.push_back(spec(fmt::format("maps/{}/{}", methodName(m.method), m.name), K::Lookup, 64,
                         m.what, m.inputs, "radians from the failure point"));
    cases.back().setup.method = m.method;
  }
  cases.push_back(spec("lookup/near-ties", K::Lookup, 64,
                       "1 .. 4 ULPs from every exact corner and edge tie, each at 4 batch "
                       "positions",
                       nearTies));
  cases.push_back(spec("lookup/undefined", K::Lookup, 64,
                       "zero vectors (every sign), NaN and Inf components, all-denormal",
                       undefinedDirections));
  cases.back().characterize = true;

  for (K kind : {K::Refract, K::EnvmapRefract}) {
    const std::string p = std::string(probeName(kind)) + "/";
    cases.push_back(spec(p + "critical-angle", kind, 64,
                         "the critical angle of every eta > 1, in 2^-24 rad steps either side",
                         criticalAngle));
    cases.push_back(spec(p + "critical-angle-sweep", kind, 64,
                         "2^-1 .. 2^-24 rad either side of the critical angle", criticalAngleSweep,
                         "radians from the critical angle"));
    cases.push_back(spec(
        p + "grazing-sweep", kind, 64, "dot(N, I) = -sin(2^-1 .. 2^-24)",
        [] { return grazingSweep(true); }, "radians from grazing"));
  }
  cases.push_back(spec("refract/normal-incidence", K::Refract, 64, "I = -N: T = -N for any eta",
                       normalIncidence));
  cases.push_back(spec("refract/eta-one", K::Refract, 64, "eta = 1: straight through",
                       [] { return randomPairs(2048, 8000, {1.0f}); }));
  cases.push_back(spec("refract/materials", K::Refract, 64,
                       "the seed's materials, both directions of every pair",
                       [] { return randomPairs(4096, 9000, presetEtas()); }));
  for (K kind : {K::Reflect, K::EnvmapReflect})
    cases.push_back(spec(
        std::string(probeName(kind)) + "/grazing-sweep", kind, 64,
        "dot(N, I) = -sin(2^-1 .. 2^-24)", [] { return grazingSweep(false); },
        "radians from grazing"));
  for (K kind : {K::Reflect, K::Refract}) {
    const bool refracts = kind == K::Refract;
    const std::string p = std::string(probeName(kind)) + "/";
    cases.push_back(spec(p + "fragile-inputs", kind, 64,
                         "non-unit lengths 2^-30 .. 2^30, dot overflow, underflow, denormals, "
                         "dot(N, I) > 0",
                         [refracts] { return fragileInputs(refracts); }));
    cases.push_back(spec(p + "undefined", kind, 64, "NaN and Inf in I, N (and eta)",
                         [refracts] { return undefinedVectors(refracts); }));
    cases.back().characterize = true;
  }

  for (bool seamless : {true, false}) {
    const std::string p = seamless ? "linear/seamless-" : "linear/non-seamless-";
    cases.push_back(spec(
        p + "random", K::Linear, 8, "random directions, LINEAR",
        [] { return randomDirections(11000, 16384); }, "", seamless));
    cases.push_back(spec(
        p + "texel-centres", K::Linear, 8, "exact texel centres: the texel itself",
        [] { return texelCentres(8); }, "", seamless));
    cases.push_back(spec(
        p + "edge-sweep", K::Linear, 8, "2^-1 .. 2^-20 texels from a face edge, along all edges",
        [] { return faceEdgeApproach(8); }, "texels from the face edge", seamless));
    cases.push_back(spec(
        p + "corner-sweep", K::Linear, 8, "2^-1 .. 2^-20 texels from a face corner, both axes",
        [] { return faceCornerApproach(8); }, "texels from the face corner", seamless));
    cases.push_back(spec(p + "exact-corners-edges", K::Linear, 8,
                         "the 8 exact cube corners and 12 exact edge midpoints",
                         exactCornersAndEdges, "", seamless));
    cases.push_back(spec(p + "near-ties", K::Linear, 8,
                         "1 .. 4 ULPs from every exact corner and edge tie, each at 4 batch "
                         "positions",
                         nearTies, "", seamless));
    for (int size : {7, 63, 100}) {
      const std::string n = std::to_string(size);
      cases.push_back(spec(
          p + "edge-sweep-" + n, K::Linear, size,
          "2^-1 .. 2^-20 texels from a face edge, along all edges, faces of " + n,
          [size] { return faceEdgeApproach(size); }, "texels from the face edge", seamless));
      cases.push_back(spec(
          p + "corner-sweep-" + n, K::Linear, size,
          "2^-1 .. 2^-20 texels from a face corner, both axes, faces of " + n,
          [size] { return faceCornerApproach(size); }, "texels from the face corner", seamless));
    }
  }
  cases.push_back(spec("linear/seamless-edge-sweep-largest", K::Linear, budgetFaceSize(),
                       fmt::format("2^-1 .. 2^-20 texels from a face edge on the driver's "
                                   "largest cube face within {} MiB of RGBA32F texels",
                                   kLargestFaceBytes >> 20),
                       nullptr, "texels from the face edge"));
  cases.back().inputsAtLargest = faceEdgeApproach;
  cases.push_back(spec("linear-corners/exact-corners-edges", K::LinearCorners, 2,
                       "the 8 exact cube corners (three equal texels: the result must equal "
                       "them) and 12 exact edge midpoints",
                       exactCornersAndEdges));
  cases.push_back(spec(
      "linear-corners/corner-sweep", K::LinearCorners, 2,
      "three equal corner texels: the result must equal them", [] { return faceCornerApproach(2); },
      "texels from the face corner"));
  return cases;
}

}  // namespace envmap

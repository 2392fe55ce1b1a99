#include "envmap/lod.hpp"

#include "envmap/float_bits.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include <glm/common.hpp>

namespace envmap {
namespace {

double at(const glm::vec3& v, int axis) {
  return double(axis == 0 ? v.x : axis == 1 ? v.y : v.z);
}

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// d' = level_base + clamp(lambda, 0, q) for lambda already clamped to [lod_min, lod_max].
double levelCoordinate(double lambda, const MipSampler& s) {
  const double clamped = std::clamp(lambda, s.minLod, s.maxLod);
  return s.base + std::clamp(clamped, 0.0, double(s.top - s.base));
}

// The biases lambda' may add: sampler.bias + shaderOp.bias clamped to +-M, for any limit M >= 2
// (the least either spec allows), so past +-2 anything from +-2 to the sum; NaN: undefined.
std::pair<double, double> biasRange(const LodQuery& q, const MipSampler& s) {
  const double sum = s.bias + double(q.bias);
  if (std::isnan(sum)) return {NAN, NAN};
  if (sum > 2.0) return {2.0, sum};
  if (sum < -2.0) return {sum, -2.0};
  return {sum, sum};
}

}  // namespace

double lambdaOf(double rho) {
  return rho > 0.0 ? std::log2(rho) : -INFINITY;
}

LodPrecision LodPrecision::strict() {
  return {0x1p-8, 0x1p-8, false, 0x1p-18};
}

LodPrecision LodPrecision::spec(int mipmapPrecisionBits) {
  const double step = std::ldexp(1.0, -mipmapPrecisionBits);
  return {step, step, true, 0x1p-10};
}

FaceDerivatives faceDerivatives(const glm::vec3& dir, const glm::vec3& dPdx, const glm::vec3& dPdy,
                                Face f) {
  const FaceAxes a = faceAxes(f);
  const int r = axisOf(f);
  const double sc = a.sSign * at(dir, a.sAxis), tc = a.tSign * at(dir, a.tAxis);
  const double rc = a.rSign * at(dir, r);  // |rc| on its own face
  // d/dx (c / |rc|) = (|rc| dc/dx - c d|rc|/dx) / rc^2, halved for s = (c / |rc| + 1) / 2.
  auto d = [&](double c, int axis, int sign, const glm::vec3& g) {
    return 0.5 * (rc * sign * at(g, axis) - c * a.rSign * at(g, r)) / (rc * rc);
  };
  return {d(sc, a.sAxis, a.sSign, dPdx), d(tc, a.tAxis, a.tSign, dPdx),
          d(sc, a.sAxis, a.sSign, dPdy), d(tc, a.tAxis, a.tSign, dPdy)};
}

// The plain formula, within an ULP of the length as hypot is: derivatives of float inputs stay
// below 2^510 in double, so their squares do not overflow; lengths below 2^-537 (a lambda past
// -500, the base level either way) may underflow to 0.
DerivativeLengths derivativeLengths(const FaceDerivatives& d) {
  return {std::sqrt(d.sx * d.sx + d.tx * d.tx), std::sqrt(d.sy * d.sy + d.ty * d.ty)};
}

double exactLambdaOf(const DerivativeLengths& len, int baseSize) {
  return lambdaOf(std::max(len.x, len.y) * baseSize);
}

LambdaRange lambdaRange(const FaceDerivatives& d, const DerivativeLengths& len, int w,
                        const LodPrecision& p) {
  const double ux = std::fabs(d.sx) * w, vx = std::fabs(d.tx) * w;
  const double uy = std::fabs(d.sy) * w, vy = std::fabs(d.ty) * w;
  // rho_x's allowed range: the approximation rule, or the length alone (the scaled vector's
  // length, within rounding; exactly for a power-of-two w).
  const double loX = p.rhoApprox ? std::max(ux, vx) : len.x * w;
  const double hiX = p.rhoApprox ? std::sqrt(2.0) * (ux + vx) : len.x * w;
  const double loY = p.rhoApprox ? std::max(uy, vy) : len.y * w;
  const double hiY = p.rhoApprox ? std::sqrt(2.0) * (uy + vy) : len.y * w;
  return {lambdaOf(std::max(loX, loY) * (1.0 - p.derivError)),
          lambdaOf(std::max(hiX, hiY) * (1.0 + p.derivError))};
}

MipAcceptance acceptMip(const LodQuery& q, Face f, const MipSampler& s, const LodPrecision& p) {
  MipAcceptance a;
  if (!isDefinedDirection(q.dir)) return a;
  double lo, hi, exact;  // lambda_base: the tier's bounds and the exact one
  if (q.explicitLod) {
    if (std::isnan(q.lod)) return a;
    lo = hi = exact = double(q.lod);
  } else {
    if (!finite(q.dPdx) || !finite(q.dPdy)) return a;
    const FaceDerivatives d = faceDerivatives(q.dir, q.dPdx, q.dPdy, f);
    const DerivativeLengths len = derivativeLengths(d);
    const LambdaRange r = lambdaRange(d, len, s.levelSize(s.base), p);
    lo = r.lo, hi = r.hi, exact = exactLambdaOf(len, s.levelSize(s.base));
    if (std::isnan(lo) || std::isnan(hi)) return a;
  }
  const auto [biasLo, biasHi] = biasRange(q, s);
  if (std::isnan(biasLo)) return a;
  a.defined = true;
  // lambda' = lambda_base + bias (inf + -inf, a point footprint biased by inf, is taken as the
  // bias: the spec's sum has no value there, and the clamps below bring either to the chain).
  auto add = [](double l, double b) { return std::isnan(l + b) ? b : l + b; };
  a.lambdaLo = add(lo, biasLo) - p.lodError;
  a.lambdaHi = add(hi, biasHi) + p.lodError;
  a.exactLambda = add(exact, s.bias + double(q.bias));
  const double dLo = levelCoordinate(a.lambdaLo, s);
  const double dHi = levelCoordinate(a.lambdaHi, s);
  a.exactD = levelCoordinate(a.exactLambda, s);
  a.exactLevel = int(std::ceil(a.exactD + 0.5)) - 1;
  // NEAREST: the preferred rounding at the low end, the alternative at the high end.
  a.levelLo = std::clamp(int(std::ceil(dLo + 0.5)) - 1, s.base, s.top);
  a.levelHi = std::clamp(int(std::floor(dHi + 0.5)), s.base, s.top);
  // LINEAR: delta quantized either way.
  a.dLo = std::max(double(s.base), dLo - p.fractionStep);
  a.dHi = std::min(double(s.top), dHi + p.fractionStep);
  return a;
}

void widen(MipAcceptance& into, const MipAcceptance& a) {
  into.dLo = std::min(into.dLo, a.dLo), into.dHi = std::max(into.dHi, a.dHi);
  into.levelLo = std::min(into.levelLo, a.levelLo);
  into.levelHi = std::max(into.levelHi, a.levelHi);
  into.lambdaLo = std::min(into.lambdaLo, a.lambdaLo);
  into.lambdaHi = std::max(into.lambdaHi, a.lambdaHi);
}

QuadLevels acceptQuadMip(const QuadShading& quad, const MipSampler& s,
                         const Tiers<LodPrecision>& p) {
  if (quad.configs.empty()) return {};
  static constexpr int kRows[2][2] = {{0, 1}, {2, 3}}, kCols[2][2] = {{0, 2}, {1, 3}};
  // rho's three measures on face f: max(m_u, m_v), sqrt(2) (m_u + m_v), the length (per axis x
  // and y, the larger).
  auto measures = [&](const glm::vec3& P, const glm::vec3& dx, const glm::vec3& dy, Face f) {
    const FaceDerivatives d = faceDerivatives(P, dx, dy, f);
    const DerivativeLengths len = derivativeLengths(d);
    return std::array<double, 3>{
        std::max({std::fabs(d.sx), std::fabs(d.tx), std::fabs(d.sy), std::fabs(d.ty)}),
        std::max(std::fabs(d.sx) + std::fabs(d.tx), std::fabs(d.sy) + std::fabs(d.ty)),
        std::max(len.x, len.y)};
  };
  // What the radii can move rho, relative to its low end m0 (the mean value theorem on
  // ds/dx = (|rc| dsc - sc d|rc|) / (2 rc^2), each partial derivative at its largest within the
  // balls: |sc| <= |rc| + 2r, |rc| >= rc; rho's ends then move by at most twice it, as m0
  // counts face derivatives unscaled: sqrt(2) (m_u + m_v) at the high end, at least sqrt(2) m0,
  // a length by sqrt(2)), NaN where the balls reach the face's centre plane.
  auto radiiMove = [&](const std::array<double, 4>& radius, int k, int i, int j, Face f,
                       const glm::vec3& P0, const glm::vec3& dx0, const glm::vec3& dy0,
                       double m0) -> double {
    const double r = radius[size_t(k)] + ulpF32(float(majorMagnitude(P0)));
    double e = 0.0, big = 0.0;  // both ends' radii and two ULPs of the float32 difference
    for (const auto& [a, b, d] :
         {std::tuple{kRows[i][0], kRows[i][1], dx0}, {kCols[j][0], kCols[j][1], dy0}}) {
      const float m = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
      e = std::max(e, radius[size_t(a)] + radius[size_t(b)] + 2.0 * ulpF32(m));
      big = std::max(big, double(m));
    }
    big += e;
    const double rc = std::fabs(double(P0[axisOf(f)])) - r;
    if (!(rc > 0.0)) return NAN;
    const double move = e / rc * (1.0 + 1.5 * r / rc) + r * big * (3.0 + 4.0 * r / rc) / (rc * rc);
    return 2.0 * move / m0;
  };
  QuadLevels out;
  MipAcceptance spec, strict;  // the windows
  std::array<MipAcceptance, 4> exactSpec, exactStrict;
  bool first = true;
  for (int k = 0; k < 4; ++k) {
    FaceSet faces;  // every face fragment k's configurations select
    for (const auto& c : quad.configs) {
      const glm::vec3 P(c[size_t(k)]);
      if (!isDefinedDirection(P)) return {};
      faces.add(selectFace(P));
    }
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        const auto& nominal = quad.configs[0];
        const glm::vec3 P0(nominal[size_t(k)]);
        const glm::vec3 dx0(nominal[size_t(kRows[i][1])] - nominal[size_t(kRows[i][0])]);
        const glm::vec3 dy0(nominal[size_t(kCols[j][1])] - nominal[size_t(kCols[j][0])]);
        for (int f = 0; f < kFaceCount; ++f) {
          if (!faces.has(Face(f))) continue;
          const std::array<double, 3> m0 = measures(P0, dx0, dy0, Face(f));
          if (!(m0[0] > 0.0)) return {};
          double spread = 0.0;
          for (const auto& c : quad.configs) {
            const std::array<double, 3> m = measures(
                glm::vec3(c[size_t(k)]), glm::vec3(c[size_t(kRows[i][1])] - c[size_t(kRows[i][0])]),
                glm::vec3(c[size_t(kCols[j][1])] - c[size_t(kCols[j][0])]), Face(f));
            for (int n = 0; n < 3; ++n) spread = std::max(spread, std::fabs(m[n] / m0[n] - 1.0));
          }
          LodQuery q;
          q.dir = P0, q.dPdx = dx0, q.dPdy = dy0;
          MipAcceptance tier[2];
          for (int t = 0; t < 2; ++t) {
            const LodPrecision& base = t ? p.strict : p.spec;
            const double rel = 1.25 * spread + radiiMove(t ? quad.strictRadius : quad.specRadius, k,
                                                         i, j, Face(f), P0, dx0, dy0, m0[0]);
            LodPrecision pq = base;
            pq.derivError = base.derivError + rel + base.derivError * rel;
            if (!(pq.derivError < 1.0)) return {};  // NaN too
            tier[t] = acceptMip(q, Face(f), s, pq);
            if (!tier[t].defined) return {};
          }
          if (first) {
            spec = tier[0], strict = tier[1], first = false;
          } else {
            widen(spec, tier[0]), widen(strict, tier[1]);
          }
          // Fragment k's own exact level: its fine derivatives on the face it selects.
          if (i == k / 2 && j == k % 2 && f == int(selectFace(P0)))
            exactSpec[size_t(k)] = tier[0], exactStrict[size_t(k)] = tier[1];
        }
      }
  }
  out.defined = true;
  for (int k = 0; k < 4; ++k) {
    for (auto [into, window, exact] :
         {std::tuple{&out.spec[size_t(k)], &spec, &exactSpec[size_t(k)]},
          {&out.strict[size_t(k)], &strict, &exactStrict[size_t(k)]}}) {
      *into = *window;
      into->exactD = exact->exactD, into->exactLevel = exact->exactLevel;
      into->exactLambda = exact->exactLambda;
    }
  }
  return out;
}

}  // namespace envmap

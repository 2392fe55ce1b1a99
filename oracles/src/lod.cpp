#include "envmap/lod.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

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

}  // namespace envmap

// Interval arithmetic for float32 shader expressions, as balls (centre, radius): the centre is
// the exact value (evaluated in double from the float32 operands), the radius bounds how far any
// conformant float32 evaluation can be from it. Each operation adds the error its precision row
// allows; where the spec lets an implementation fuse a*b+c or reorder a sum, every legal form
// has the same centre, so the union of their balls is the ball with the largest radius.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/vec3.hpp>

#include "envmap/float_bits.hpp"

namespace envmap {

// Precision of float32 shader arithmetic, per operation, in ULPs of the exact result.
// GLSL 4.60 §4.7.1 (= Vulkan "Precision of Individual Operations"): a+b, a-b, a*b correctly
// rounded, with the rounding mode undefined; a/b 2.5 ULP; inversesqrt 2 ULP; sqrt inherited from
// 1.0/inversesqrt(); dot, reflect and refract inherited from their formulas; a*b+c may be fused
// unless `precise`; denormals may be flushed to zero. atan(y, x): GLSL 4.60 states no precision;
// Vulkan's "Precision of GLSL.std.450 Instructions" allows 4096 ULP (5 ULP in binary16), the
// row this suite applies on every API.
struct ArithmeticPrecision {
  double roundUlps;    // + - *: 0.5 = round to nearest, 1 = either neighbour
  double divUlps;      // x / y
  double invSqrtUlps;  // inversesqrt(x)
  bool flushDenorms;   // a denormal input or result may become zero
  // The format the arithmetic runs in, relative to float32: a ULP is ulpScale float32 ULPs,
  // inputs are rounded to it, and below minNormal it is denormal.
  double ulpScale = 1.0;
  double minNormal = kFloatMin;
  double atanUlps = 4096.0;  // atan(y, x)

  // What a good implementation does: round to nearest, 1 ULP division and inversesqrt, a
  // libm-grade 16 ULP atan. Flushing stays allowed: it is what GPUs do (llvmpipe among them).
  static ArithmeticPrecision strict() { return {0.5, 1.0, 1.0, true, 1.0, kFloatMin, 16.0}; }
  // What the spec text allows.
  static ArithmeticPrecision spec() { return {1.0, 2.5, 2.0, true}; }
  // Relaxed precision (Vulkan's RelaxedPrecision, GLSL mediump): the spec's rows in binary16,
  // 10 fraction bits, so a ULP is 2^13 float32 ULPs; normal from 2^-14; inputs rounded to it.
  static ArithmeticPrecision relaxed() { return {1.0, 2.5, 2.0, true, 0x1p13, 0x1p-14, 5.0}; }
};

struct Ball {
  double c = 0.0;  // exact value
  double r = 0.0;  // every conformant result lies in [c - r, c + r]
  bool contains(double x) const { return std::fabs(x - c) <= r; }
  double lo() const { return c - r; }
  double hi() const { return c + r; }
};
using BallVec = std::array<Ball, 3>;
inline glm::dvec3 centreOf(const BallVec& b) {
  return {b[0].c, b[1].c, b[2].c};
}
inline double radiusOf(const BallVec& b) {  // the largest component's
  return std::max({b[0].r, b[1].r, b[2].r});
}

// The smallest ball centred on a's centre holding both a and b.
inline Ball hull(Ball a, Ball b) {
  return {a.c, std::max(a.r, b.r + std::fabs(b.c - a.c))};
}

class BallArithmetic {
 public:
  explicit BallArithmetic(const ArithmeticPrecision& p) : p_(p) {}

  // An input as the arithmetic receives it: exact in float32, rounded to a narrower format;
  // a denormal may be flushed. Beyond binary16's range (65504) a relaxed input may overflow.
  Ball in(float x) const {
    const double v = x, a = std::fabs(v);
    if (p_.ulpScale > 1.0 && a > 65504.0) return {v, INFINITY};
    const double r = p_.ulpScale > 1.0 ? 0.5 * p_.ulpScale * ulpF32(a) : 0.0;
    return {v, p_.flushDenorms && x != 0.0f && a < p_.minNormal ? std::max(r, a) : r};
  }
  BallVec in(float x, float y, float z) const { return {in(x), in(y), in(z)}; }

  Ball add(Ball a, Ball b) const { return rounded(a.c + b.c, a.r + b.r, p_.roundUlps); }
  Ball sub(Ball a, Ball b) const { return rounded(a.c - b.c, a.r + b.r, p_.roundUlps); }
  Ball mul(Ball a, Ball b) const {
    const double r = std::fabs(a.c) * b.r + std::fabs(b.c) * a.r + a.r * b.r;
    return rounded(a.c * b.c, r, p_.roundUlps);
  }
  // 2 * a is exact in binary floating point (it only moves the exponent), barring overflow.
  Ball twice(Ball a) const { return rounded(2.0 * a.c, 2.0 * a.r, 0.0); }

  // a*b + c, fused (one rounding) or not (two): the fused ball lies inside the unfused one
  // (same centre, one error term fewer), so the union is the unfused ball.
  Ball mad(Ball a, Ball b, Ball c) const { return add(mul(a, b), c); }

  // dot(a, b) = a.x*b.x + a.y*b.y + a.z*b.z in each of the three summation orders, each
  // product fused into its sum or not: the union of all of them.
  Ball dot(const BallVec& a, const BallVec& b) const {
    const Ball p0 = mul(a[0], b[0]), p1 = mul(a[1], b[1]), p2 = mul(a[2], b[2]);
    const Ball s01 = add(add(p0, p1), p2);
    const Ball s02 = add(add(p0, p2), p1);
    const Ball s12 = add(add(p1, p2), p0);
    return {s01.c, std::max({s01.r, s02.r, s12.r})};
  }

  // sqrt(k) over k's non-negative part, as the spec defines it: 1.0 / inversesqrt(k), with
  // inversesqrt's relative error d1 and the division's d2, so
  // sqrt(k)(1 - d2)/(1 + d1) <= result <= sqrt(k)(1 + d2)/(1 - d1).
  Ball sqrt(Ball k) const {
    const double d1 = p_.invSqrtUlps * p_.ulpScale * 0x1p-23,
                 d2 = p_.divUlps * p_.ulpScale * 0x1p-23;
    const double lo = std::sqrt(std::max(k.lo(), 0.0)) * (1.0 - d2) / (1.0 + d1);
    const double hi = std::sqrt(std::max(k.hi(), 0.0)) * (1.0 + d2) / (1.0 - d1);
    const double c = std::sqrt(std::max(k.c, 0.0));
    return {c, std::max(c - lo, hi - c) + 0x1p-53 * c};
  }

  // a / b within divUlps; unbounded where b's ball reaches zero.
  Ball div(Ball a, Ball b) const {
    const double gap = std::fabs(b.c) - b.r, c = a.c / b.c;
    if (!(gap > 0.0)) return {std::isfinite(c) ? c : 0.0, INFINITY};
    return rounded(c, (a.r + std::fabs(c) * b.r) / gap, p_.divUlps);
  }
  // inversesqrt(k) within invSqrtUlps, over k's ball; unbounded where it reaches zero.
  Ball inverseSqrt(Ball k) const {
    if (!(k.lo() > 0.0)) return {k.c > 0.0 ? 1.0 / std::sqrt(k.c) : 0.0, INFINITY};
    const double d = p_.invSqrtUlps * p_.ulpScale * 0x1p-23, c = 1.0 / std::sqrt(k.c);
    const double lo = (1.0 - d) / std::sqrt(k.hi()), hi = (1.0 + d) / std::sqrt(k.lo());
    return {c, std::max(c - lo, hi - c) + 0x1p-52 * c};
  }
  // normalize(v), as GLSL 4.60 §8.5 inherits it: v * inversesqrt(dot(v, v)).
  BallVec normalize(const BallVec& v) const {
    const Ball s = inverseSqrt(dot(v, v));
    return {mul(v[0], s), mul(v[1], s), mul(v[2], s)};
  }
  // atan(y, x) within atanUlps: the angle of every point of the box y x x, which turns by at
  // most asin(|box radius| / |centre|) about the centre; any angle where the box holds the
  // origin. The ball may reach past +-pi, where the real angle wraps: callers that map it to a
  // coordinate wrap it too.
  Ball atan2(Ball y, Ball x) const {
    const double c = std::atan2(y.c, x.c);
    const double d = std::hypot(x.c, y.c), e = std::hypot(x.r, y.r);
    if (!(e < d)) return {c, INFINITY};
    return rounded(c, std::asin(e / d) * (1.0 + 0x1p-40), p_.atanUlps);
  }
  static Ball abs(Ball a) { return {std::fabs(a.c), a.r}; }

 private:
  // A result with exact value c, propagated radius r, rounded to float32 within `ulps` ULPs.
  // The double evaluation of c itself is within 2^-53 |c|. A result beyond FLT_MAX may
  // overflow to infinity; one that can reach the denormal range may be flushed to zero. An
  // unbounded radius stays unbounded (inf * 0 in a product's radius gives NaN: unbounded too).
  Ball rounded(double c, double r, double ulps) const {
    const double m = std::fabs(c) + r;
    if (!(m <= kFloatMax)) return {c, INFINITY};  // NaN too: an unbounded radius times 0
    // The format's ULP at m, no smaller than its denormal step (minNormal * 2^-fraction bits).
    const double ulp = p_.ulpScale * std::max(ulpF32(m), p_.minNormal * 0x1p-23);
    r += ulps * ulp + 0x1p-53 * std::fabs(c);
    if (p_.flushDenorms && std::fabs(c) - r < p_.minNormal) r = std::max(r, std::fabs(c));
    return {c, r};
  }

  ArithmeticPrecision p_;
};

}  // namespace envmap

// Layer 2 for reflect() and refract(): the balls of results a conformant float32 implementation
// may return (ball.hpp), and the verdict on a driver's result.
//
// reflect: GLSL 4.60 §8.5, precision inherited from I - 2.0 * dot(N, I) * N.
// refract: inherited from eta * I - (eta * dot(N, I) + sqrt(k)) * N,
//          k = 1.0 - eta * eta * (1.0 - dot(N, I) * dot(N, I)); k < 0 gives precisely 0.0.
// Near total internal reflection the driver's k can fall on either side of 0: when k's ball
// holds 0 the zero vector and the refracted ball are both accepted (never NaN); when k is
// surely negative only the zero vector is.
#pragma once

#include <array>
#include <optional>

#include <glm/vec3.hpp>

#include "envmap/ball.hpp"
#include "envmap/verdict.hpp"

namespace envmap {

BallVec reflectBounds(const glm::vec3& I, const glm::vec3& N, const ArithmeticPrecision& p);

struct RefractBounds {
  Ball k;
  BallVec t;              // the refracted vector for k's non-negative part
  bool zeroAllowed;       // the driver's k may be negative: the zero vector is allowed
  bool refractedAllowed;  // the driver's k may be >= 0: a vector in t is allowed
};
RefractBounds refractBounds(const glm::vec3& I, const glm::vec3& N, float eta,
                            const ArithmeticPrecision& p);
// The same formulas over inputs that are themselves balls (a scene's interpolated vectors).
BallVec reflectBall(const BallArithmetic& a, const BallVec& I, const BallVec& N);
RefractBounds refractBall(const BallArithmetic& a, const BallVec& I, const BallVec& N, Ball eta);

// Reflect and refract are defined for finite inputs of any length (GLSL 4.60 §8.5 asks for
// unit vectors only for the physical meaning); Inf and NaN inputs are undefined, and so are
// inputs where an intermediate result can overflow float32 (a non-finite radius: then
// inf - inf = NaN is as correctly rounded as anything).
bool isDefinedVectorInput(const glm::vec3& I, const glm::vec3& N, float eta = 1.0f);
bool canOverflow(const BallVec& b);

struct VectorVerdict {
  Verdict verdict;
  std::array<double, 3> ulps;        // |got - exact| per component, in float32 ULPs of exact
  std::array<double, 3> boundUnits;  // |got - exact| / spec-tier radius (<= 1: within spec)
  bool nan;                          // a component of got is NaN
  // The largest |got - exact| in ULPs of the largest |exact| component: normwise, so a
  // component near zero does not read as millions of ULPs.
  double normUlps;
  // refract: the driver took the other side of total internal reflection than the exact
  // value (the zero vector where k >= 0, or a vector where k < 0).
  bool otherBranch = false;
};

// With `quick`, a sample the quick look below settles builds only the spec ball, for its
// measures (the verdict is the quick one, which is the full one: tested); the same result,
// about half the work. Without, both balls, always (the reference the tests hold it to).
VectorVerdict judgeReflect(const glm::vec3& I, const glm::vec3& N, const glm::vec3& got,
                           const Tiers<ArithmeticPrecision>& tiers = {}, bool quick = false);
VectorVerdict judgeRefract(const glm::vec3& I, const glm::vec3& N, float eta, const glm::vec3& got,
                           const Tiers<ArithmeticPrecision>& tiers = {}, bool quick = false);

// A cheap first look, for judging millions of samples: the exact centre (computed as the bounds
// functions compute it) and, for reflect, a floor under each tier's radius: the sum of the
// radius's own rounding terms taken at the exact magnitudes (each term of the ball is at least
// that), so a result within the strict floor is within the strict ball, and
// error / spec floor >= the spec bound units. Nothing when only the full judgement can tell.
struct QuickVerdict {
  Verdict verdict;          // Exact or Allowed
  double boundUnitsAtMost;  // an upper bound of the spec bound units (0 when exact)
  double ulps;              // normwise ULPs, as judge*() reports them
};
std::optional<QuickVerdict> quickJudgeReflect(const glm::vec3& I, const glm::vec3& N,
                                              const glm::vec3& got,
                                              const Tiers<ArithmeticPrecision>& tiers = {});
// Refract: where the exact k < 0, the zero vector (exact); where k >= 0, a vector within a
// floor under each tier's radius of the refracted ball (refractRadiusFloor). That floor holds
// at the critical angle too (its sqrt(k) term shrinks to 0 there); the zero vector where
// k >= 0, the other side, is left to the full judgement.
std::optional<QuickVerdict> quickJudgeRefract(const glm::vec3& I, const glm::vec3& N, float eta,
                                              const glm::vec3& got,
                                              const Tiers<ArithmeticPrecision>& tiers = {});

// The floors themselves, per component, for the tests that hold them under the balls.
std::array<double, 3> reflectRadiusFloor(const glm::vec3& I, const glm::vec3& N,
                                         const ArithmeticPrecision& p);
std::array<double, 3> refractRadiusFloor(const glm::vec3& I, const glm::vec3& N, float eta,
                                         const ArithmeticPrecision& p);

}  // namespace envmap

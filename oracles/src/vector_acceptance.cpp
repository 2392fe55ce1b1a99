#include "envmap/vector_acceptance.hpp"

#include <cmath>

namespace envmap {
namespace {

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool isZero(const glm::vec3& v) {
  return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f;
}

bool inside(const BallVec& b, const glm::vec3& v) {
  return b[0].contains(v.x) && b[1].contains(v.y) && b[2].contains(v.z);
}

bool equalsRounded(const BallVec& b, const glm::vec3& v) {
  for (int i = 0; i < 3; ++i)
    if (float(b[i].c) != v[i]) return false;
  return true;
}

std::array<double, 3> centres(const BallVec& b) {
  return {b[0].c, b[1].c, b[2].c};
}

// Errors of `got` against the exact value `exact` (centres), the spec tier's radii `spec`.
VectorVerdict measure(Verdict v, const glm::vec3& got, const std::array<double, 3>& exact,
                      const BallVec& spec) {
  VectorVerdict out{v, {}, {}, std::isnan(got.x) || std::isnan(got.y) || std::isnan(got.z), 0.0};
  double largest = 0.0, worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double err = std::fabs(double(got[i]) - exact[i]);
    out.ulps[i] = err / ulpF32(exact[i]);
    out.boundUnits[i] = err == 0.0 ? 0.0 : err / spec[i].r;
    largest = std::max(largest, std::fabs(exact[i]));
    worst = std::isnan(err) ? INFINITY : std::max(worst, err);
  }
  out.normUlps = worst / ulpF32(largest);
  return out;
}

// `got` against an exact centre c, for the quick looks: |got - c| per component, the normwise
// ULPs (as measure() gives them), and whether got is c rounded to float32.
struct CentreError {
  std::array<double, 3> err;
  double ulps;
  bool exact;
};
CentreError centreError(const std::array<double, 3>& c, const glm::vec3& got) {
  CentreError e{{}, 0.0, true};
  double worst = 0.0, largest = 0.0;
  for (int i = 0; i < 3; ++i) {
    e.err[i] = std::fabs(double(got[i]) - c[i]);
    worst = std::max(worst, e.err[i]);
    largest = std::max(largest, std::fabs(c[i]));
    e.exact = e.exact && float(c[i]) == got[i];
  }
  e.ulps = worst / ulpF32(largest);
  return e;
}

// reflect's exact centre, in the order of operations reflectBounds uses, so the doubles agree.
struct ReflectCentre {
  std::array<double, 3> p;  // N_j * I_j
  double d, d2;             // dot(N, I), 2 dot(N, I)
  std::array<double, 3> c;  // I - d2 * N
};
ReflectCentre reflectCentre(const glm::vec3& I, const glm::vec3& N) {
  ReflectCentre r;
  for (int j = 0; j < 3; ++j) r.p[j] = double(N[j]) * double(I[j]);
  r.d = (r.p[0] + r.p[1]) + r.p[2];
  r.d2 = 2.0 * r.d;
  for (int i = 0; i < 3; ++i) r.c[i] = double(I[i]) - r.d2 * double(N[i]);
  return r;
}

// Each term below is one term of reflectBounds' radius, at a magnitude no larger than the
// ball's (|c| instead of |c| + r): the rounding of each product N_j I_j and of the sum, carried
// through 2 dot * N_i; the rounding of that product; the rounding of the final subtraction.
// Every term is one rounding error, so the floor is roundUlps times this sum of ULPs.
std::array<double, 3> floorUlps(const ReflectCentre& r, const glm::vec3& N) {
  const double dot = ulpF32(r.d) + ulpF32(r.p[0]) + ulpF32(r.p[1]) + ulpF32(r.p[2]);
  std::array<double, 3> f;
  for (int i = 0; i < 3; ++i) {
    const double n = std::fabs(double(N[i]));
    f[i] = ulpF32(r.c[i]) + ulpF32(r.d2 * n) + 2.0 * n * dot;
  }
  return f;
}

}  // namespace

std::array<double, 3> reflectRadiusFloor(const glm::vec3& I, const glm::vec3& N,
                                         const ArithmeticPrecision& p) {
  std::array<double, 3> f = floorUlps(reflectCentre(I, N), N);
  for (double& x : f) x *= p.roundUlps;
  return f;
}

std::optional<QuickVerdict> quickJudgeReflect(const glm::vec3& I, const glm::vec3& N,
                                              const glm::vec3& got,
                                              const Tiers<ArithmeticPrecision>& tiers) {
  if (!isDefinedVectorInput(I, N) || !finite(got)) return std::nullopt;
  const ReflectCentre r = reflectCentre(I, N);
  const auto [err, ulps, exact] = centreError(r.c, got);
  if (exact) return QuickVerdict{Verdict::Exact, 0.0, ulps};
  const std::array<double, 3> f = floorUlps(r, N);
  double units = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (err[i] > tiers.strict.roundUlps * f[i]) return std::nullopt;
    units = std::max(units, err[i] / (tiers.spec.roundUlps * f[i]));
  }
  return QuickVerdict{Verdict::Allowed, units, ulps};
}

namespace {

// refractBounds' centres, in its order of operations: dot, k = 1 - (eta eta)(1 - dot dot),
// v = eta dot + sqrt(k), t = eta I - v N.
struct RefractCentre {
  double e, d, k, root, v;
  std::array<double, 3> t;
};
RefractCentre refractCentre(const glm::vec3& I, const glm::vec3& N, float eta) {
  RefractCentre r;
  r.e = eta;
  r.d = (double(N.x) * I.x + double(N.y) * I.y) + double(N.z) * I.z;
  r.k = 1.0 - (r.e * r.e) * (1.0 - r.d * r.d);
  r.root = std::sqrt(std::max(r.k, 0.0));
  r.v = r.e * r.d + r.root;
  for (int i = 0; i < 3; ++i) r.t[i] = r.e * double(I[i]) - r.v * double(N[i]);
  return r;
}

// A floor under each component's radius of refractBounds' t for k >= 0, taken from terms its
// ball surely holds (each at a magnitude no larger than the ball's): the roundings of eta I_i,
// v N_i and their difference, the rounding of v carried through N_i, and sqrt(k)'s own
// relative error (1.0 / inversesqrt: the ball's upper end is at least sqrt(k) (1 + d2) /
// (1 - d1)), carried through N_i. It shrinks with sqrt(k) at the critical angle, and stays a
// floor there.
std::array<double, 3> refractFloor(const RefractCentre& r, const glm::vec3& I, const glm::vec3& N,
                                   const ArithmeticPrecision& p) {
  const double d1 = p.invSqrtUlps * p.ulpScale * 0x1p-23, d2 = p.divUlps * p.ulpScale * 0x1p-23;
  const double root = r.root * ((1.0 + d2) / (1.0 - d1) - 1.0);
  std::array<double, 3> f;
  for (int i = 0; i < 3; ++i) {
    const double n = std::fabs(double(N[i]));
    f[i] = p.roundUlps * (ulpF32(std::fabs(r.e * double(I[i]))) + ulpF32(std::fabs(r.v * n)) +
                          ulpF32(std::fabs(r.t[i])) + n * ulpF32(std::fabs(r.v))) +
           n * root;
  }
  return f;
}

}  // namespace

std::array<double, 3> refractRadiusFloor(const glm::vec3& I, const glm::vec3& N, float eta,
                                         const ArithmeticPrecision& p) {
  return refractFloor(refractCentre(I, N, eta), I, N, p);
}

std::optional<QuickVerdict> quickJudgeRefract(const glm::vec3& I, const glm::vec3& N, float eta,
                                              const glm::vec3& got,
                                              const Tiers<ArithmeticPrecision>& tiers) {
  if (!isDefinedVectorInput(I, N, eta) || !finite(got)) return std::nullopt;
  // Float32 tiers, and inputs small enough that no intermediate of the balls can overflow
  // (then the full judgement calls the sample undefined; binary16's range is far smaller).
  if (tiers.strict.ulpScale != 1.0 || tiers.spec.ulpScale != 1.0) return std::nullopt;
  constexpr float kLimit = 0x1p20f;
  for (int i = 0; i < 3; ++i)
    if (!(std::fabs(I[i]) <= kLimit) || !(std::fabs(N[i]) <= kLimit)) return std::nullopt;
  if (!(std::fabs(eta) <= kLimit)) return std::nullopt;
  const RefractCentre r = refractCentre(I, N, eta);
  if (r.k < 0.0) {
    if (!isZero(got)) return std::nullopt;
    return QuickVerdict{Verdict::Exact, 0.0, 0.0};
  }
  if (isZero(got)) return std::nullopt;  // the other side of the critical angle, or a failure
  const auto [err, ulps, exact] = centreError(r.t, got);
  if (exact) return QuickVerdict{Verdict::Exact, 0.0, ulps};
  const std::array<double, 3> strict = refractFloor(r, I, N, tiers.strict),
                              spec = refractFloor(r, I, N, tiers.spec);
  double units = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (!(err[i] <= strict[i])) return std::nullopt;
    units = std::max(units, err[i] / spec[i]);
  }
  return QuickVerdict{Verdict::Allowed, units, ulps};
}

BallVec reflectBall(const BallArithmetic& a, const BallVec& i, const BallVec& n) {
  const Ball d2 = a.twice(a.dot(n, i));  // 2.0 * dot(N, I)
  BallVec r;
  for (int c = 0; c < 3; ++c) r[c] = a.sub(i[c], a.mul(d2, n[c]));  // I - (2 dot) * N
  return r;
}

RefractBounds refractBall(const BallArithmetic& a, const BallVec& i, const BallVec& n, Ball e) {
  const Ball one{1.0, 0.0};
  const Ball d = a.dot(n, i);
  const Ball sin2 = a.sub(one, a.mul(d, d));  // 1 - dot * dot
  // k = 1 - (eta * eta) * sin2, or 1 - eta * (eta * sin2): the union of both orders.
  const Ball k = hull(a.sub(one, a.mul(a.mul(e, e), sin2)), a.sub(one, a.mul(e, a.mul(e, sin2))));
  const Ball v = a.mad(e, d, a.sqrt(k));  // eta * dot + sqrt(k)
  RefractBounds out{k, {}, k.lo() < 0.0, k.hi() >= 0.0};
  for (int c = 0; c < 3; ++c) out.t[c] = a.sub(a.mul(e, i[c]), a.mul(v, n[c]));
  return out;
}

BallVec reflectBounds(const glm::vec3& I, const glm::vec3& N, const ArithmeticPrecision& p) {
  const BallArithmetic a(p);
  return reflectBall(a, a.in(I.x, I.y, I.z), a.in(N.x, N.y, N.z));
}

RefractBounds refractBounds(const glm::vec3& I, const glm::vec3& N, float eta,
                            const ArithmeticPrecision& p) {
  const BallArithmetic a(p);
  return refractBall(a, a.in(I.x, I.y, I.z), a.in(N.x, N.y, N.z), a.in(eta));
}

bool isDefinedVectorInput(const glm::vec3& I, const glm::vec3& N, float eta) {
  return finite(I) && finite(N) && std::isfinite(eta);
}

bool canOverflow(const BallVec& b) {
  return !std::isfinite(b[0].r) || !std::isfinite(b[1].r) || !std::isfinite(b[2].r);
}

VectorVerdict judgeReflect(const glm::vec3& I, const glm::vec3& N, const glm::vec3& got,
                           const Tiers<ArithmeticPrecision>& tiers, bool quick) {
  // Both tiers' balls have the same centres (the tiers change only the radii).
  if (const auto q = quick ? quickJudgeReflect(I, N, got, tiers) : std::nullopt) {
    const BallVec spec = reflectBounds(I, N, tiers.spec);
    if (!canOverflow(spec)) return measure(q->verdict, got, centres(spec), spec);
  }
  const BallVec strict = reflectBounds(I, N, tiers.strict);
  const BallVec spec = reflectBounds(I, N, tiers.spec);
  const std::array<double, 3> exact = centres(strict);
  if (!isDefinedVectorInput(I, N) || canOverflow(spec))
    return measure(Verdict::Undefined, got, exact, spec);
  const Verdict v = classify(equalsRounded(strict, got), inside(strict, got), inside(spec, got));
  return measure(v, got, exact, spec);
}

VectorVerdict judgeRefract(const glm::vec3& I, const glm::vec3& N, float eta, const glm::vec3& got,
                           const Tiers<ArithmeticPrecision>& tiers, bool quick) {
  // Settled: a vector where k >= 0, or the zero vector where k < 0 (on its own branch).
  if (const auto q = quick ? quickJudgeRefract(I, N, eta, got, tiers) : std::nullopt) {
    const RefractBounds spec = refractBounds(I, N, eta, tiers.spec);
    if (!canOverflow(spec.t) && std::isfinite(spec.k.r))
      return measure(q->verdict, got,
                     isZero(got) ? std::array<double, 3>{0.0, 0.0, 0.0} : centres(spec.t), spec.t);
  }
  const RefractBounds strict = refractBounds(I, N, eta, tiers.strict);
  const RefractBounds spec = refractBounds(I, N, eta, tiers.spec);
  const bool exactTir = strict.k.c < 0.0;
  const std::array<double, 3> refracted = centres(spec.t);
  if (!isDefinedVectorInput(I, N, eta) || canOverflow(spec.t) || !std::isfinite(spec.k.r))
    return measure(Verdict::Undefined, got, refracted, spec.t);

  const bool zero = isZero(got);
  auto accepts = [&](const RefractBounds& b) {
    return (b.zeroAllowed && zero) || (b.refractedAllowed && inside(b.t, got));
  };
  const bool isExact = exactTir ? zero : equalsRounded(strict.t, got);
  const Verdict v = classify(isExact, accepts(strict), accepts(spec));
  // Errors are measured on the branch the driver took: a vector against the refracted ball
  // (k clamped at 0 where k's exact value is negative), the zero vector by how close k came to
  // the other side, in k's radius.
  if (!zero) {
    VectorVerdict out = measure(v, got, refracted, spec.t);
    out.otherBranch = exactTir;
    return out;
  }
  VectorVerdict out = measure(v, got, {0.0, 0.0, 0.0}, spec.t);
  out.otherBranch = !exactTir;
  if (!exactTir) {
    const double units = spec.zeroAllowed ? std::fabs(spec.k.c) / spec.k.r : INFINITY;
    out.boundUnits = {units, units, units};
    out.ulps = {0.0, 0.0, 0.0};
    out.normUlps = 0.0;
  }
  return out;
}

}  // namespace envmap

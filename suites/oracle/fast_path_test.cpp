// The fast paths change nothing: the floors lie under the balls, the batch kernels agree with
// the scalar functions, and a case judged with them equals the case judged without them.
#include <cmath>
#include <span>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "envmap/batch.hpp"
#include "envmap/compare.hpp"
#include "envmap/float_bits.hpp"
#include "envmap/gather.hpp"
#include "envmap/linear.hpp"
#include "envmap/lod.hpp"
#include "envmap/reference.hpp"
#include "envmap/vector_acceptance.hpp"
#include "gather_judge.hpp"
#include "generators.hpp"
#include "judge.hpp"
#include "mip_judge.hpp"

namespace envmap {
namespace {

glm::vec3 xyz(const glm::vec4& v) {
  return {v.x, v.y, v.z};
}

// Inputs of every scale, and results from exact to far off, so that every class occurs.
struct ReflectSamples {
  std::vector<glm::vec4> in, got;
  explicit ReflectSamples(size_t n) : in(randomInputs(ProbeKind::Reflect, n, 21)) {
    for (size_t s = 0; s < n; ++s) {
      const float scale = std::ldexp(1.0f, int(s % 41) - 20);
      in[2 * s] *= scale;
      glm::vec3 r = reflect(xyz(in[2 * s]), xyz(in[2 * s + 1]));
      r.x = stepUlps(r.x, int64_t(s % 7) - 3);  // -3 .. +3 ULPs
      if (s % 13 == 0) r.y = stepUlps(r.y, 1000);
      got.emplace_back(r, 0.0f);
    }
  }
};

TEST(FastPaths, ReflectFloorsLieUnderTheBalls) {
  const ReflectSamples samples(20000);
  for (const ArithmeticPrecision& p : {ArithmeticPrecision::strict(), ArithmeticPrecision::spec()})
    for (size_t s = 0; s < 20000; ++s) {
      const glm::vec3 I = xyz(samples.in[2 * s]), N = xyz(samples.in[2 * s + 1]);
      const BallVec b = reflectBounds(I, N, p);
      const std::array<double, 3> f = reflectRadiusFloor(I, N, p);
      for (int c = 0; c < 3; ++c) ASSERT_LE(f[c], b[c].r) << "sample " << s << " component " << c;
    }
}

TEST(FastPaths, QuickAndBatchReflectVerdictsAgreeWithTheFullOnes) {
  const size_t n = 20000;
  const ReflectSamples samples(n);
  const Tiers<ArithmeticPrecision> tiers;
  std::vector<uint8_t> cls(n);
  std::vector<double> units(n), ulps(n);
  classifyReflects(samples.in.data(), samples.got.data(), 1, n, tiers.strict.roundUlps,
                   tiers.spec.roundUlps, cls.data(), units.data(), ulps.data());
  int settled[3] = {};
  for (size_t s = 0; s < n; ++s) {
    const glm::vec3 I = xyz(samples.in[2 * s]), N = xyz(samples.in[2 * s + 1]);
    const glm::vec3 got = xyz(samples.got[s]);
    const VectorVerdict full = judgeReflect(I, N, got, tiers);
    const std::optional<QuickVerdict> quick = quickJudgeReflect(I, N, got, tiers);
    ASSERT_EQ(quick.has_value(), cls[s] != 0) << "sample " << s;
    ++settled[cls[s]];
    if (!quick) continue;
    ASSERT_EQ(quick->verdict, full.verdict) << "sample " << s;
    ASSERT_EQ(quick->verdict, cls[s] == 1 ? Verdict::Exact : Verdict::Allowed);
    const double fullUnits = std::max({full.boundUnits[0], full.boundUnits[1], full.boundUnits[2]});
    if (cls[s] == 2) {
      ASSERT_GE(quick->boundUnitsAtMost, fullUnits) << "an upper bound";
      ASSERT_EQ(units[s], quick->boundUnitsAtMost);
    }
    ASSERT_EQ(ulps[s], quick->ulps);
  }
  EXPECT_GT(settled[0], 0);  // each class occurs
  EXPECT_GT(settled[1], 0);
  EXPECT_GT(settled[2], 0);
}

void expectSameResult(const CaseResult& a, const CaseResult& b) {
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.counts, b.counts);
  EXPECT_EQ(a.maxBoundUnits, b.maxBoundUnits);
  EXPECT_EQ(a.maxUlps, b.maxUlps);
  ASSERT_EQ(a.worst.size(), b.worst.size());
  for (size_t w = 0; w < a.worst.size(); ++w) {
    EXPECT_EQ(a.worst[w].index, b.worst[w].index);
    EXPECT_EQ(a.worst[w].verdict.boundUnits, b.worst[w].verdict.boundUnits);
    EXPECT_EQ(a.worst[w].detail, b.worst[w].detail);
  }
}

// Refract inputs of every scale and eta, and rays at the critical angle (k ~ 0), with results
// exact, a few ULPs off, far off, and the zero vector.
struct RefractSamples {
  std::vector<glm::vec4> in, got;
  explicit RefractSamples(size_t n) : in(randomInputs(ProbeKind::Refract, n, 31)) {
    for (size_t s = 0; s < n; ++s) {
      glm::vec4& I = in[2 * s];
      glm::vec4& N = in[2 * s + 1];
      if (s % 3 == 0) {  // at the critical angle of eta = 1.33, within 2^-(s % 40) rad
        const float eta = 1.33f;
        const double critical = std::asin(1.0 / eta);
        const double a = critical + std::ldexp(s % 2 ? 1.0 : -1.0, -int(s % 40));
        I = glm::vec4(float(std::sin(a)), 0.0f, float(-std::cos(a)), eta);
        N = glm::vec4(0.0f, 0.0f, 1.0f, 0.0f);
      } else {
        I = glm::vec4(xyz(I) * std::ldexp(1.0f, int(s % 11) - 5), I.w);
      }
      const Refraction<double> t = refract(widen(xyz(I)), widen(xyz(N)), double(I.w));
      glm::vec3 r(float(t.t.x), float(t.t.y), float(t.t.z));
      if (!t.tir) r.x = stepUlps(r.x, int64_t(s % 5) - 2);  // -2 .. +2 ULPs
      if (s % 17 == 0) r.z = stepUlps(r.z, 5000);
      if (s % 23 == 0) r = glm::vec3(0.0f);
      got.emplace_back(r, 0.0f);
    }
  }
};

TEST(FastPaths, RefractFloorsLieUnderTheBallsAtTheCriticalAngleToo) {
  const RefractSamples samples(30000);
  for (const ArithmeticPrecision& p : {ArithmeticPrecision::strict(), ArithmeticPrecision::spec()})
    for (size_t s = 0; s < 30000; ++s) {
      const glm::vec3 I = xyz(samples.in[2 * s]), N = xyz(samples.in[2 * s + 1]);
      const float eta = samples.in[2 * s].w;
      const RefractBounds b = refractBounds(I, N, eta, p);
      if (b.k.c < 0.0) continue;
      const std::array<double, 3> f = refractRadiusFloor(I, N, eta, p);
      for (int c = 0; c < 3; ++c) ASSERT_LE(f[c], b.t[c].r) << "sample " << s << " component " << c;
    }
}

TEST(FastPaths, QuickRefractVerdictsAgreeWithTheFullOnes) {
  const size_t n = 30000;
  const RefractSamples samples(n);
  const Tiers<ArithmeticPrecision> tiers;
  int settled[kVerdictCount] = {}, critical = 0;
  for (size_t s = 0; s < n; ++s) {
    const glm::vec3 I = xyz(samples.in[2 * s]), N = xyz(samples.in[2 * s + 1]);
    const float eta = samples.in[2 * s].w;
    const glm::vec3 got = xyz(samples.got[s]);
    const VectorVerdict full = judgeRefract(I, N, eta, got, tiers);
    const std::optional<QuickVerdict> quick = quickJudgeRefract(I, N, eta, got, tiers);
    if (!quick) continue;
    ++settled[int(quick->verdict)];
    critical += s % 3 == 0 && quick->verdict == Verdict::Allowed;
    ASSERT_EQ(quick->verdict, full.verdict) << "sample " << s;
    ASSERT_FALSE(full.otherBranch) << "sample " << s;
    const double fullUnits = std::max({full.boundUnits[0], full.boundUnits[1], full.boundUnits[2]});
    if (quick->verdict == Verdict::Allowed) {
      ASSERT_GE(quick->boundUnitsAtMost, fullUnits);
    }
    ASSERT_EQ(quick->ulps, full.normUlps) << "sample " << s;
  }
  EXPECT_GT(settled[int(Verdict::Exact)], 1000);
  EXPECT_GT(settled[int(Verdict::Allowed)], 5000);
  EXPECT_GT(critical, 500) << "settled near the critical angle too";
}

TEST(FastPaths, BatchRefractClassesEqualTheQuickVerdicts) {
  RefractSamples samples(30000);
  // Inputs the quick look must refuse: not numbers, infinite, over its 2^20 bound; and results
  // that are not numbers or infinite.
  const float bad[] = {NAN, INFINITY, -INFINITY, 0x1p21f, -0x1p20f};
  for (size_t s = 0; s < 3000; s += 3) {
    const size_t c = s / 3 % 3;
    if (s % 2)
      samples.in[2 * s + (s / 2) % 2][int(c)] = bad[s / 7 % 5];
    else if (s % 4 == 0)
      samples.in[2 * s].w = bad[s / 5 % 5];
    else
      samples.got[s][int(c)] = bad[s / 11 % 3];
  }
  const size_t n = samples.got.size();
  const Tiers<ArithmeticPrecision> tiers;
  std::vector<uint8_t> cls(n);
  std::vector<double> units(n), ulps(n);
  classifyRefracts(samples.in.data(), samples.got.data(), 1, n, tiers.strict, tiers.spec,
                   cls.data(), units.data(), ulps.data());
  int settled[3] = {};
  for (size_t s = 0; s < n; ++s) {
    const glm::vec3 I = xyz(samples.in[2 * s]), N = xyz(samples.in[2 * s + 1]);
    const std::optional<QuickVerdict> quick =
        quickJudgeRefract(I, N, samples.in[2 * s].w, xyz(samples.got[s]), tiers);
    ++settled[cls[s]];
    ASSERT_EQ(cls[s], !quick ? 0 : quick->verdict == Verdict::Exact ? 1 : 2) << "sample " << s;
    if (!quick) continue;
    if (cls[s] == 2) {
      ASSERT_EQ(units[s], quick->boundUnitsAtMost) << "sample " << s;
    }
    ASSERT_EQ(ulps[s], quick->ulps) << "sample " << s;
  }
  EXPECT_GT(settled[0], 1000);  // each class occurs
  EXPECT_GT(settled[1], 1000);
  EXPECT_GT(settled[2], 5000);
}

void expectSameVector(const VectorVerdict& a, const VectorVerdict& b, size_t s) {
  auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  ASSERT_EQ(a.verdict, b.verdict) << "sample " << s;
  for (int c = 0; c < 3; ++c) {
    ASSERT_TRUE(same(a.boundUnits[c], b.boundUnits[c])) << "sample " << s;
    ASSERT_TRUE(same(a.ulps[c], b.ulps[c])) << "sample " << s;
  }
  ASSERT_TRUE(same(a.normUlps, b.normUlps)) << "sample " << s;
  ASSERT_EQ(a.nan, b.nan) << "sample " << s;
  ASSERT_EQ(a.otherBranch, b.otherBranch) << "sample " << s;
}

TEST(FastPaths, FullVerdictsAreTheSameWhereTheQuickLookSettlesThem) {
  RefractSamples refracts(30000);
  const float bad[] = {NAN, INFINITY, 0x1p21f, 1e-40f, 70000.0f};
  for (size_t s = 0; s < 2000; s += 5) refracts.in[2 * s + s % 2][int(s % 3)] = bad[s / 5 % 5];
  const ReflectSamples reflects(30000);
  for (const Tiers<ArithmeticPrecision>& tiers :
       {Tiers<ArithmeticPrecision>{},
        Tiers<ArithmeticPrecision>{ArithmeticPrecision::relaxed(), ArithmeticPrecision::relaxed()}})
    for (size_t s = 0; s < 30000; ++s) {
      const glm::vec3 I = xyz(refracts.in[2 * s]), N = xyz(refracts.in[2 * s + 1]);
      const float eta = refracts.in[2 * s].w;
      const glm::vec3 got = xyz(refracts.got[s]);
      expectSameVector(judgeRefract(I, N, eta, got, tiers, true),
                       judgeRefract(I, N, eta, got, tiers, false), s);
      const glm::vec3 rI = xyz(reflects.in[2 * s]), rN = xyz(reflects.in[2 * s + 1]);
      expectSameVector(judgeReflect(rI, rN, xyz(reflects.got[s]), tiers, true),
                       judgeReflect(rI, rN, xyz(reflects.got[s]), tiers, false), s);
    }
}

// A case judged with the fast paths, on one thread and on two, against the case judged
// without them: every count, maximum, worst sample, failure and alternative, and with
// `exactUnits` the bound-unit histogram too (where a quick verdict gives only an upper bound of
// a sample's bound units, judge.hpp, that histogram errs high).
void expectSameWithOrWithout(const ProbeSetup& setup, std::span<const glm::vec4> in,
                             std::span<const glm::vec4> got, bool exactUnits) {
  JudgeOptions slow;
  slow.quick = false;
  const CaseResult reference = judgeCase(setup, in, got, slow);
  EXPECT_GT(reference.count(Verdict::Fail), 0u);
  EXPECT_GT(reference.count(Verdict::Allowed), 0u);
  for (unsigned threads : {1u, 2u}) {
    const CaseResult quick = judgeCase(setup, in, got, JudgeOptions{}, 0, threads);
    expectSameResult(quick, reference);
    EXPECT_EQ(quick.maxTexels, reference.maxTexels);
    EXPECT_EQ(quick.failures, reference.failures);
    EXPECT_EQ(quick.alternatives, reference.alternatives);
    EXPECT_EQ(quick.heat.cells, reference.heat.cells);
    if (exactUnits) {
      EXPECT_EQ(quick.unitHistogram, reference.unitHistogram);
    }
  }
}

TEST(FastPaths, RefractCaseIsTheSameWithOrWithoutThem) {
  const RefractSamples samples(30000);
  expectSameWithOrWithout({ProbeKind::Refract, Stage::Compute, 64}, samples.in, samples.got, false);
}

// The environment-mapped probes: each readback is the vector and the texel it looked up, here
// the nearest texel of the vector, some of them one texel off (and for the zero vector of
// total internal reflection, whatever texel).
std::vector<glm::vec4> withTexels(std::span<const glm::vec4> vectors, int size) {
  std::vector<glm::vec4> out;
  for (size_t s = 0; s < vectors.size(); ++s) {
    Texel t = nearestTexel(xyz(vectors[s]), size);
    if (s % 13 == 0) t.j = (t.j + 1) % size;
    out.push_back(vectors[s]);
    out.emplace_back(float(t.face), float(t.i), float(t.j), 1.0f);
  }
  return out;
}

TEST(FastPaths, EnvmapCasesAreTheSameWithOrWithoutThem) {
  const RefractSamples refracts(30000);
  expectSameWithOrWithout({ProbeKind::EnvmapRefract, Stage::Compute, 64}, refracts.in,
                          withTexels(refracts.got, 64), false);
  const ReflectSamples reflects(30000);
  expectSameWithOrWithout({ProbeKind::EnvmapReflect, Stage::Fragment, 64}, reflects.in,
                          withTexels(reflects.got, 64), false);
}

// LINEAR lookups of the texel-id cube: directions anywhere (face edges and corners included),
// results at the exact blend, a sub-texel step off, far off, NaN.
struct LinearSamples {
  std::vector<glm::vec4> in, got;
  LinearSamples(size_t n, int size) : in(randomInputs(ProbeKind::Linear, n, 41)) {
    for (size_t s = 0; s < n; ++s) {
      const LinearAcceptance a =
          acceptLinear(xyz(in[s]), size, true, texelIdValue, LinearPrecision::strict());
      glm::vec4 g(a.exact);
      if (s % 3 == 1) g.y += std::ldexp(s % 2 ? 1.0f : -1.0f, -int(s % 24));  // to 1/2 texel off
      if (s % 11 == 4) g.z -= std::ldexp(1.0f, -int(s % 24));
      if (s % 7 == 0) g.z -= 0.75f;
      if (s % 101 == 0) g.x = NAN;
      got.push_back(g);
    }
  }
};

TEST(FastPaths, QuickLinearVerdictsEqualTheFullOnes) {
  const size_t n = 40000;
  for (int size : {2, 16, 64}) {
    const LinearSamples samples(n, size);
    const Tiers<LinearPrecision> tiers;
    int settled[kVerdictCount] = {};
    for (size_t s = 0; s < n; ++s) {
      const glm::vec3 r = xyz(samples.in[s]);
      for (bool seamless : {true, false}) {  // any quad, outer ones too
        const auto one = quickJudgeQuad(r, size, seamless, texelIdValue, samples.got[s], tiers);
        if (!one) continue;
        const LinearVerdict full =
            judgeLinear(r, size, seamless, texelIdValue, samples.got[s], tiers);
        ASSERT_EQ(one->verdict, full.verdict) << "size " << size << " sample " << s;
        ASSERT_EQ(one->boundUnits, full.boundUnits) << "size " << size << " sample " << s;
        ASSERT_EQ(one->texelError, full.texelError) << "size " << size << " sample " << s;
      }
      const std::optional<LinearVerdict> quick = quickJudgeLinear(r, size, samples.got[s], tiers);
      if (!quick) continue;
      ++settled[int(quick->verdict)];
      for (bool seamless : {true, false}) {
        const LinearVerdict full =
            judgeLinear(r, size, seamless, texelIdValue, samples.got[s], tiers);
        ASSERT_EQ(quick->verdict, full.verdict) << "size " << size << " sample " << s;
        ASSERT_EQ(quick->boundUnits, full.boundUnits) << "size " << size << " sample " << s;
        ASSERT_EQ(quick->texelError, full.texelError) << "size " << size << " sample " << s;
      }
    }
    if (size == 2) continue;  // a 2 x 2 face has one inner quad, touching every edge
    EXPECT_GT(settled[int(Verdict::Exact)] + settled[int(Verdict::Allowed)], int(n / 3));
    EXPECT_GT(settled[int(Verdict::Fail)], 100);
  }
}

TEST(FastPaths, BatchLinearClassesEqualTheQuickVerdicts) {
  for (int size : {2, 7, 16, 64}) {
    LinearSamples samples(20000, size);
    // Undefined directions, faces within a tier's tie, texel centres and quad edges (where the
    // footprint leaves the quad), and results that are not numbers.
    for (size_t s = 0; s < 2000; ++s) {
      glm::vec4& d = samples.in[s];
      const float edge = 2.0f * float(s % (size + 1)) / float(size) - 1.0f;
      switch (s % 5) {
        case 0:
          d = glm::vec4(s % 2 ? NAN : INFINITY, 0.5f, 0.25f, 0.0f);
          break;
        case 1:
          d = glm::vec4(1.0f, stepUlps(1.0f, -int64_t(s % 9)), 0.3f, 0.0f);
          break;
        case 2:
          d = glm::vec4(0.2f, edge, -1.0f, 0.0f);
          break;
        case 3:
          d = glm::vec4(stepUlps(edge, int64_t(s % 7) - 3), -1.0f, 0.1f, 0.0f);
          break;
        default:
          samples.got[s].w = NAN;
      }
    }
    const size_t n = samples.in.size();
    const Tiers<LinearPrecision> tiers;
    std::vector<uint8_t> cls(n);
    std::vector<double> units(n), texels(n);
    classifyLinears(samples.in.data(), samples.got.data(), n, size, tiers.strict, tiers.spec,
                    cls.data(), units.data(), texels.data());
    int settled[3] = {};
    for (size_t s = 0; s < n; ++s) {
      const std::optional<LinearVerdict> q =
          quickJudgeLinear(xyz(samples.in[s]), size, samples.got[s], tiers);
      const bool certain = q && (q->verdict == Verdict::Exact || q->verdict == Verdict::Allowed);
      ++settled[cls[s]];
      ASSERT_EQ(cls[s], !certain                       ? 0
                        : q->verdict == Verdict::Exact ? 1
                                                       : 2)
          << "size " << size << " sample " << s;
      if (!certain) continue;
      ASSERT_EQ(units[s], q->boundUnits) << "size " << size << " sample " << s;
      ASSERT_EQ(texels[s], q->texelError) << "size " << size << " sample " << s;
    }
    EXPECT_GT(settled[0], 2000);
    if (size == 2) continue;  // one inner quad, touching every edge
    EXPECT_GT(settled[1], 100);
    EXPECT_GT(settled[2], 2000);
  }
}

TEST(FastPaths, UniformAndOneQuadVerdictsEqualTheFullOnes) {
  // The corner cube (2 x 2 faces, each texel the signs of its centre), random directions and
  // ones at its corners, edges and face centres; results exact, a little off, far off.
  std::vector<glm::vec4> dirs = randomInputs(ProbeKind::LinearCorners, 30000, 43);
  for (size_t s = 0; s < 3000; ++s) {
    const float a = std::ldexp(1.0f, -int(s % 30)), b = s % 2 ? 1.0f : -1.0f;
    dirs[s] = s % 3 == 0   ? glm::vec4(b, 1.0f - a, -1.0f, 0.0f)  // a corner
              : s % 3 == 1 ? glm::vec4(1.0f, a * b, 0.5f, 0.0f)   // a face centre's line
                           : glm::vec4(a, 1.0f, b * 0.999f, 0.0f);
  }
  const Tiers<LinearPrecision> tiers;
  int settled[2] = {};  // quickJudgeUniform, quickJudgeQuad
  for (bool seamless : {true, false})
    for (size_t s = 0; s < dirs.size(); ++s) {
      const glm::vec3 r = xyz(dirs[s]);
      glm::vec4 got(acceptLinear(r, 2, seamless, cornerIdValue, tiers.strict).exact);
      if (s % 4 == 1) got.y = stepUlps(got.y, int64_t(s % 40) - 20);
      if (s % 4 == 2) got.z *= 0.75f;
      const LinearVerdict full = judgeLinear(r, 2, seamless, cornerIdValue, got, tiers);
      for (int path = 0; path < 2; ++path) {
        const auto quick = path == 0 ? quickJudgeUniform(r, 2, seamless, cornerIdValue, got, tiers)
                                     : quickJudgeQuad(r, 2, seamless, cornerIdValue, got, tiers);
        if (!quick) continue;
        ++settled[path];
        ASSERT_EQ(quick->verdict, full.verdict) << "path " << path << " sample " << s;
        ASSERT_EQ(quick->boundUnits, full.boundUnits) << "path " << path << " sample " << s;
        ASSERT_EQ(quick->texelError, full.texelError) << "path " << path << " sample " << s;
      }
    }
  EXPECT_GT(settled[0], 10000);
  EXPECT_GT(settled[1], 30000);
  // The texel-id cube has no quad of one value.
  EXPECT_FALSE(quickJudgeUniform({1.0f, 0.3f, 0.2f}, 16, true, texelIdValue, {}, tiers));
}

TEST(FastPaths, LinearCaseIsTheSameWithOrWithoutThem) {
  const LinearSamples samples(30000, 16);
  for (bool seamless : {true, false})
    expectSameWithOrWithout({ProbeKind::Linear, Stage::Fragment, 16, seamless}, samples.in,
                            samples.got, true);
  // The corner cube: its exact blends, some off by a little or a lot.
  const std::vector<glm::vec4> in = randomInputs(ProbeKind::LinearCorners, 30000, 44);
  std::vector<glm::vec4> got;
  for (size_t s = 0; s < in.size(); ++s) {
    glm::vec4 g(acceptLinear(xyz(in[s]), 2, true, cornerIdValue, LinearPrecision::strict()).exact);
    if (s % 3 == 1) g.x += std::ldexp(s % 2 ? 1.0f : -1.0f, -int(s % 24));
    got.push_back(g);
  }
  for (bool seamless : {true, false})
    expectSameWithOrWithout({ProbeKind::LinearCorners, Stage::Compute, 2, seamless}, in, got, true);
}

// The mip probe: readbacks at the exact level coordinate (the levels' reference texels, blended
// by delta where LINEAR), some a little off in delta (inside the spec, outside the strict
// tier), some a level off, some a texel off: the quick look settles the exact and the blends,
// and the case is the same to the bound unit without it.
// A 64 x 64 chain's readback at level coordinate d (at most level `top`): the reference texels
// of both levels blended by d's fraction, alpha d.
glm::vec4 mipReadback(const glm::vec3& dir, double d, int top) {
  const int hi = int(std::floor(d)), lo = std::min(top, hi + 1);
  const double delta = d - hi;
  const Texel t = nearestTexel(dir, std::max(1, 64 >> hi));
  const Texel u = nearestTexel(dir, std::max(1, 64 >> lo));
  return {float(t.face), float((1 - delta) * t.i + delta * u.i),
          float((1 - delta) * t.j + delta * u.j), float(d)};
}

TEST(FastPaths, MipCaseIsTheSameWithOrWithoutThem) {
  const size_t n = 20000;
  const std::vector<glm::vec4> in = randomInputs(ProbeKind::Mip, n, 47);
  for (const Method method : {Method::Lod, Method::Grad})
    for (const bool linear : {false, true}) {
      SCOPED_TRACE(fmt::format("{} linear {}", methodName(method), linear));
      ProbeSetup setup{ProbeKind::Mip, Stage::Compute, 64, true, method};
      setup.mip = {7, 0, 1000, -1000.0f, 1000.0f, linear};
      const MipSampler sampler{64, 0, 6, -1000.0, 1000.0, linear};
      std::vector<glm::vec4> got;
      for (size_t k = 0; k < n; ++k) {
        LodQuery q;
        q.dir = xyz(in[3 * k]);
        q.explicitLod = method == Method::Lod;
        q.lod = in[3 * k].w;
        q.dPdx = xyz(in[3 * k + 1]), q.dPdy = xyz(in[3 * k + 2]);
        const MipAcceptance a = acceptMip(q, selectFace(q.dir), sampler, LodPrecision::strict());
        double d = linear ? a.exactD : a.exactLevel;
        if (k % 7 == 1 && linear) d = std::min(6.0, d + 0x1p-6);  // past strict, inside spec
        if (k % 7 == 1 && !linear)  // the other level of a tie within the spec's window
          d = acceptMip(q, selectFace(q.dir), sampler, LodPrecision::spec()).levelHi;
        if (k % 11 == 2) d = std::min(6.0, std::floor(d) + 2.0);  // two levels off
        glm::vec4 g = mipReadback(q.dir, d, 6);
        if (k % 13 == 3) g.y += 1.0f;  // a texel off
        got.push_back(g);
      }
      expectSameWithOrWithout(setup, in, got, true);
    }
}

// The textureLod kernel settles exactly the samples quickMip settles, with its verdicts and
// bound units: exact levels, blends past the strict window, other levels, texels off, texel
// boundaries of every level, clamps and a bias, NaN and infinite lambdas and directions.
TEST(FastPaths, BatchMipLodClassesEqualTheQuickVerdicts) {
  const size_t n = 20000;
  std::vector<glm::vec4> in = randomInputs(ProbeKind::Mip, n, 53);
  for (size_t k = 0; k < 600; ++k) {
    glm::vec4& p = in[3 * k];
    const float b = 2.0f * float(k % 65) / 64.0f - 1.0f;  // texel boundaries of 64 .. 1
    switch (k % 6) {
      case 0:
        p = glm::vec4(stepUlps(b, int64_t(k % 5) - 2), 0.3f, -1.0f, float(k % 7));
        break;
      case 1:
        p = glm::vec4(1.0f, b, 0.25f, float(k % 7) + 0.5f);
        break;  // level ties
      case 2:
        p.w = k % 4 ? INFINITY : NAN;
        break;
      case 3:
        p = glm::vec4(NAN, 0.5f, 0.25f, 1.0f);
        break;
      default:
        p.w = -1e30f;
    }
  }
  for (const bool linear : {false, true})
    for (const float bias : {0.0f, 1.5f}) {
      SCOPED_TRACE(fmt::format("linear {} bias {}", linear, bias));
      ProbeSetup setup{ProbeKind::Mip, Stage::Compute, 64, true, Method::Lod};
      setup.mip = {7, 1, 5, -0.5f, 4.25f, linear, bias};
      const JudgeOptions opt;
      const MipSampler sampler = mipSampler(setup);
      std::vector<glm::vec4> got;
      for (size_t k = 0; k < n; ++k) {
        const LodQuery q = lodQuery(setup, &in[3 * k]);
        const MipAcceptance a = acceptMip(q, selectFace(q.dir), sampler, opt.lod.strict);
        double d = !a.defined ? 1.0 : linear ? a.exactD : a.exactLevel;
        if (k % 7 == 1) d = std::min(5.0, d + (linear ? 0x1p-6 : 1.0));  // past strict
        if (k % 11 == 2) d = std::floor(d) + 0.5;
        glm::vec4 g = mipReadback(q.dir, d, 5);
        if (k % 13 == 3) g.y += 1.0f;  // a texel off
        if (k % 17 == 4) g.x = float((int(g.x) + 1) % 6);
        got.push_back(g);
      }
      std::vector<uint8_t> cls(n);
      std::vector<double> units(n);
      classifyMipLods(in.data(), got.data(), n, sampler, opt.lod.strict, opt.lod.spec, cls.data(),
                      units.data());
      int settled[3] = {};
      for (size_t k = 0; k < n; ++k) {
        const std::optional<SampleVerdict> q = quickMip(setup, &in[3 * k], &got[k], opt);
        const bool certain = q && (q->verdict == Verdict::Exact || q->verdict == Verdict::Allowed);
        ++settled[cls[k]];
        ASSERT_EQ(cls[k], !certain ? 0 : q->verdict == Verdict::Exact ? 1 : 2) << "sample " << k;
        if (cls[k] == 2) ASSERT_EQ(units[k], q->boundUnits) << "sample " << k;
      }
      EXPECT_GT(settled[0], 1000);
      EXPECT_GT(settled[1], 1000);
      if (linear) EXPECT_GT(settled[2], 1000);
    }
}

TEST(FastPaths, BatchTexelsAgreeWithNearestTexel) {
  // Random directions, face edges and corners, texel boundaries, signed zeros, undefined ones.
  std::vector<glm::vec4> dirs = randomInputs(ProbeKind::Lookup, 20000, 22);
  for (float e : {1.0f, 0.5f, 0.25f, 0.0f, -0.0f, -0.5f})
    for (float f : {1.0f, -1.0f, 0.75f, -0.0f}) {
      dirs.emplace_back(1.0f, e, f, 0.0f);
      dirs.emplace_back(e, f, -1.0f, 0.0f);
      dirs.emplace_back(f, -1.0f, e, 0.0f);
    }
  dirs.emplace_back(0.0f, 0.0f, -0.0f, 0.0f);
  dirs.emplace_back(NAN, 1.0f, 0.0f, 0.0f);
  dirs.emplace_back(1e-40f, 0.0f, 0.0f, 0.0f);
  dirs.emplace_back(INFINITY, 1.0f, 0.0f, 0.0f);
  // On texel boundaries of 64 (and 2) texel faces, and one float either side of them.
  for (int k = 0; k <= 64; ++k) {
    const float b = 2.0f * float(k) / 64.0f - 1.0f, c = 0.6f * b;
    for (float e : {b, std::nextafter(b, -2.0f), std::nextafter(b, 2.0f)}) {
      dirs.emplace_back(1.0f, c, e, 0.0f);
      dirs.emplace_back(-e, -0.75f, c, 0.0f);
      dirs.emplace_back(c, -e, 1.0f, 0.0f);
      dirs.emplace_back(3.0f * e, 3.0f * b, -3.0f, 0.0f);
    }
  }
  for (int size : {1, 2, 7, 64}) {
    std::vector<glm::vec4> texels;
    for (size_t s = 0; s < dirs.size(); ++s) {
      Texel t = nearestTexel(xyz(dirs[s]), size);
      if (s % 5 == 0) t.i = (t.i + 1) % size;  // some wrong (or, at size 1, still right)
      glm::vec4 id(float(t.face), float(t.i), float(t.j), 1.0f);
      // Not texel ids at all: between two, off the face, not a number.
      const float odd[] = {id.y + 0.5f, -1.0f, float(size), NAN, id.y - 0.25f};
      if (s % 7 == 3) id[1 + s % 2] = odd[s / 7 % 5];
      texels.push_back(id);
    }
    std::vector<uint8_t> exact(dirs.size());
    markExactTexels(dirs.data(), 1, texels.data(), 1, dirs.size(), size, exact.data());
    for (size_t s = 0; s < dirs.size(); ++s) {
      const glm::vec3 d = xyz(dirs[s]);
      const Texel ref = nearestTexel(d, size);
      const bool want = isDefinedDirection(d) &&
                        texels[s] == glm::vec4(float(ref.face), float(ref.i), float(ref.j), 1.0f);
      ASSERT_EQ(bool(exact[s]), want) << "size " << size << " sample " << s;
    }
  }
}

// LINEAR depth comparisons (compare-linear): the batch kernel settles what the full judgement
// says, with its bound units, alternatives and heat map: directions anywhere (edges and corners
// too), references at a tap's depth, a fixed-point step and one ULP from it, denormal, NaN;
// results exact, at each tier's end, past it, NaN; D32F and D16, four compare functions, a
// cube map array's layer.
double depthOf32f(const Texel& t, int size, int layer) {
  return compareDepth(t, size, TexelFormat::D32f, layer);
}
double depthOf16(const Texel& t, int size, int layer) {
  return compareDepth(t, size, TexelFormat::D16, layer);
}

TEST(FastPaths, CompareLinearCasesAreTheSameWithOrWithoutThem) {
  const size_t n = 30000;
  for (const TexelFormat format : {TexelFormat::D32f, TexelFormat::D16})
    for (const CompareOp op :
         {CompareOp::LessOrEqual, CompareOp::Greater, CompareOp::NotEqual, CompareOp::Equal}) {
      SCOPED_TRACE(fmt::format("{} {}", formatName(format), compareOpName(op)));
      ProbeSetup setup{ProbeKind::CompareLinear, Stage::Fragment, 24};
      setup.format = format;
      setup.compare = op;
      const int layer = op == CompareOp::Greater ? 2 : 0;
      if (layer) setup.cubeLayers = 3, setup.arrayLayer = float(layer);
      const DepthFormat f{format == TexelFormat::D16 ? 16 : 0};
      const DepthValue depth(format == TexelFormat::D16 ? depthOf16 : depthOf32f, layer);
      std::vector<glm::vec4> in = randomInputs(ProbeKind::CompareLinear, n, 61);
      std::vector<glm::vec4> got;
      for (size_t s = 0; s < n; ++s) {
        glm::vec4& p = in[s];
        if (s % 4 == 1) {  // near an edge or a corner
          p.x = stepUlps(1.0f, -int64_t(s % 9));
          p.y = s % 8 == 1 ? stepUlps(1.0f, -int64_t(s % 5)) : p.y;
        }
        const double d = depth(nearestTexel(xyz(p), setup.faceSize), setup.faceSize);
        if (s % 6 == 2) p.w = float(d);                                          // at a tap's depth
        if (s % 6 == 3) p.w = stepUlps(float(d), int64_t(s % 3) - 1);            // one ULP from it
        if (s % 12 == 4) p.w = float(d + (s % 24 == 4 ? 0.5 : -0.5) / 65535.0);  // within a step
        if (s % 211 == 5) p.w = 0x1p-140f;                                       // denormal
        if (s % 307 == 6) p.w = NAN;
        const CompareLinearTiers t = compareLinearTiers(xyz(p), p.w, setup.faceSize, true, op, f,
                                                        depth, JudgeOptions{}.linear);
        double g = t.exact;
        if (s % 5 == 1) g = t.strict.lo;
        if (s % 5 == 2) g = t.strict.hi + 0x1p-12;  // past the strict tier
        if (s % 5 == 3) g = t.spec.hi;
        if (s % 5 == 4) g = stepUlps(float(t.exact), 1);  // allowed, bound units of its reach
        if (s % 7 == 0) g = 1.0 - t.exact;
        if (s % 101 == 0) g = NAN;
        got.emplace_back(float(g), 0.0f, 0.0f, 1.0f);
      }
      // The kernel settles most samples (the test above would hold if it settled none).
      std::vector<uint8_t> cls(n);
      std::vector<double> units(n);
      classifyCompareLinears(in.data(), got.data(), n, setup.faceSize, op, f,
                             depth.tabulated(setup.faceSize).table, JudgeOptions{}.linear.strict,
                             JudgeOptions{}.linear.spec, cls.data(), units.data());
      EXPECT_GT(std::count(cls.begin(), cls.end(), 1), long(n / 20));
      EXPECT_GT(std::count(cls.begin(), cls.end(), 2), long(n / 20));
      JudgeOptions full;
      full.quick = false;
      for (size_t s = 0; s < n && !HasFailure(); ++s) {  // each settled one as the full verdict
        if (!cls[s]) continue;
        const SampleVerdict v = judgeSample(setup, &in[s], &got[s], full);
        EXPECT_EQ(int(v.verdict), int(cls[s] == 1 ? Verdict::Exact : Verdict::Allowed)) << s;
        if (cls[s] == 2) EXPECT_EQ(v.boundUnits, units[s]) << s;
      }
      expectSameWithOrWithout(setup, in, got, true);
    }
}

// NEAREST depth comparisons (compare): the kernel settles exactly the exact results, as the
// full judgement does: directions anywhere and one ULP either side of texel boundaries (where
// the other texel's comparison is allowed), references at a texel's depth, NaN and denormal;
// results the exact comparison, the other one, NaN; D32F and D16.
TEST(FastPaths, CompareNearestCasesAreTheSameWithOrWithoutThem) {
  const size_t n = 30000;
  for (const TexelFormat format : {TexelFormat::D32f, TexelFormat::D16})
    for (const CompareOp op : {CompareOp::LessOrEqual, CompareOp::NotEqual}) {
      SCOPED_TRACE(fmt::format("{} {}", formatName(format), compareOpName(op)));
      ProbeSetup setup{ProbeKind::Compare, Stage::Fragment, 24};
      setup.format = format;
      setup.compare = op;
      const DepthFormat f{format == TexelFormat::D16 ? 16 : 0};
      const DepthValue depth(format == TexelFormat::D16 ? depthOf16 : depthOf32f);
      std::vector<glm::vec4> in = randomInputs(ProbeKind::Compare, n, 67);
      std::vector<glm::vec4> got;
      for (size_t s = 0; s < n; ++s) {
        glm::vec4& p = in[s];
        if (s % 3 == 1) {  // at a texel boundary of +Z, one ULP either side
          const float b = 2.0f * float(s % 25) / 24.0f - 1.0f;
          p = glm::vec4(stepUlps(b, int64_t(s / 3 % 3) - 1), p.y * 0.9f, 1.0f, p.w);
          if (s / 3 % 4 == 3) p.x = s % 2 ? -0x1p-140f : 0x1p-140f;  // the middle's exact side
        }
        const double d = depth(nearestTexel(xyz(p), setup.faceSize), setup.faceSize);
        if (s % 5 == 2) p.w = float(d);
        if (s % 211 == 5) p.w = 0x1p-140f;
        if (s % 307 == 6) p.w = NAN;
        if (s % 401 == 7) p = glm::vec4(0.0f, 0.0f, 0.0f, p.w);
        const bool passes = comparePasses(op, f.reference(p.w), d);
        float g = passes ? 1.0f : 0.0f;
        if (s % 4 == 3) g = 1.0f - g;  // the other result: a boundary's other texel, or wrong
        if (s % 101 == 0) g = NAN;
        got.emplace_back(g, 0.0f, 0.0f, 1.0f);
      }
      std::vector<uint8_t> cls(n);
      classifyCompareNearests(in.data(), got.data(), n, setup.faceSize, op, f,
                              depth.tabulated(setup.faceSize).table, cls.data());
      EXPECT_GT(std::count(cls.begin(), cls.end(), 1), long(n / 2));
      JudgeOptions full;
      full.quick = false;
      for (size_t s = 0; s < n && !HasFailure(); ++s)
        if (cls[s])
          EXPECT_EQ(int(judgeSample(setup, &in[s], &got[s], full).verdict), int(Verdict::Exact))
              << s;
      expectSameWithOrWithout(setup, in, got, true);
    }
}

// textureGather: the kernel settles exactly the exact footprints of inner quads, as the full
// judgement does: directions anywhere and near texel centres (where the next quad is allowed),
// readbacks the exact footprint, a footprint of a direction nudged along s, a tap one texel off,
// NaN; both methods' components.
TEST(FastPaths, GatherCasesAreTheSameWithOrWithoutThem) {
  const size_t n = 30000;
  const int size = 24;
  for (const Method method : {Method::Gather, Method::BlueAlpha}) {
    ProbeSetup setup{ProbeKind::Gather, Stage::Fragment, size};
    setup.method = method;
    const auto [c0, c1] = gatherComponents(method);
    std::vector<glm::vec4> in = randomInputs(ProbeKind::Gather, n, 71), got;
    for (size_t s = 0; s < n; ++s) {
      glm::vec4& p = in[s];
      if (s % 3 == 1) {  // on +Z, at a texel centre line one ULP either side
        const float c = (2.0f * float(s % size) + 1.0f) / float(size) - 1.0f;
        p = glm::vec4(stepUlps(c, int64_t(s / 3 % 3) - 1), p.y * 0.9f, 1.0f, 0.0f);
      }
      glm::vec3 r = xyz(p);
      if (s % 5 == 2) r.x += 1e-5f * std::fabs(r.z);  // another footprint, allowed or not
      const GatherQuad q = exactGather(r, size, true);
      glm::vec4 g[2];
      for (int o = 0; o < 2; ++o)
        for (int k = 0; k < 4; ++k) {
          double sum = 0.0;
          for (int m = 0; m < 4; ++m)
            if (m != q.missing) sum += gatherId(q.taps[m], o ? c1 : c0, size);
          g[o][k] = k == q.missing ? float(sum / 3.0) : gatherId(q.taps[k], o ? c1 : c0, size);
        }
      if (s % 7 == 3) g[1].y += float(size);  // a tap a row off
      if (s % 101 == 0) g[0].z = NAN;
      got.push_back(g[0]), got.push_back(g[1]);
    }
    std::vector<uint8_t> cls(n);
    classifyGatherBlock(setup, in.data(), got.data(), n, cls.data());
    EXPECT_GT(std::count(cls.begin(), cls.end(), 1), long(n / 2));
    JudgeOptions full;
    full.quick = false;
    for (size_t s = 0; s < n && !HasFailure(); ++s)
      if (cls[s])
        EXPECT_EQ(int(judgeSample(setup, &in[s], &got[2 * s], full).verdict), int(Verdict::Exact))
            << s;
    expectSameWithOrWithout(setup, in, got, true);
  }
}

TEST(FastPaths, JudgingWithOrWithoutThemOnAnyThreadsGivesTheSameCase) {
  const size_t n = 30000;
  const ReflectSamples samples(n);
  const ProbeSetup setup{ProbeKind::Reflect, Stage::Compute, 64};
  JudgeOptions slow;
  slow.quick = false;
  const CaseResult reference = judgeCase(setup, samples.in, samples.got, slow);
  EXPECT_GT(reference.count(Verdict::Fail), 0u);
  EXPECT_GT(reference.count(Verdict::Allowed), 0u);
  for (unsigned threads : {1u, 2u, 3u}) {
    SCOPED_TRACE(threads);
    expectSameResult(judgeCase(setup, samples.in, samples.got, JudgeOptions{}, 0, threads),
                     reference);
  }
}

TEST(FastPaths, LookupCaseIsTheSameWithOrWithoutThem) {
  const size_t n = 30000;
  const ProbeSetup setup{ProbeKind::Lookup, Stage::Fragment, 16};
  const std::vector<glm::vec4> in = randomInputs(ProbeKind::Lookup, n, 23);
  std::vector<glm::vec4> out;
  for (size_t s = 0; s < n; ++s) {
    Texel t = nearestTexel(xyz(in[s]), 16);
    if (s % 97 == 0) t.j = std::min(15, t.j + 1);  // allowed only at a boundary, else a failure
    out.emplace_back(float(t.face), float(t.i), float(t.j), 1.0f);
  }
  JudgeOptions slow;
  slow.quick = false;
  const CaseResult reference = judgeCase(setup, in, out, slow);
  EXPECT_GT(reference.count(Verdict::Fail), 0u);
  expectSameResult(judgeCase(setup, in, out, JudgeOptions{}, 0, 2), reference);
}

}  // namespace
}  // namespace envmap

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
#include "oracle/fast_paths.hpp"

namespace envmap {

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

// Random directions, face edges and corners, texel boundaries, signed zeros, undefined ones.
std::vector<glm::vec4> hardDirections() {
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
  return dirs;
}

TEST(FastPaths, BatchTexelsAgreeWithNearestTexel) {
  const std::vector<glm::vec4> dirs = hardDirections();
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

// The alternatives' heat cells, made for a block at once, are FaceHeat::add's.
TEST(FastPaths, BatchHeatCellsAreTheHeatMapsCells) {
  const std::vector<glm::vec4> dirs = hardDirections();
  std::vector<int> cells(dirs.size());
  heatCells(dirs.data(), 1, dirs.size(), kHeatBins, cells.data());
  for (size_t s = 0; s < dirs.size(); ++s) {
    FaceHeat scalar, batch;
    scalar.add(1, xyz(dirs[s]));
    batch.addCell(1, cells[s]);
    ASSERT_EQ(scalar.cells, batch.cells) << "sample " << s << " cell " << cells[s];
  }
  // Every other vec4 (directions that are outputs, two vec4s a sample).
  std::vector<glm::vec4> strided;
  for (const glm::vec4& d : dirs) strided.insert(strided.end(), {d, glm::vec4(NAN)});
  std::vector<int> again(dirs.size());
  heatCells(strided.data(), 2, dirs.size(), kHeatBins, again.data());
  EXPECT_EQ(again, cells);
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

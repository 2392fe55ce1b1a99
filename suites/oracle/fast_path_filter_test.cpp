// The fast paths of LINEAR filtering and textureLod change nothing (fast_path_test.cpp has
// the others): the quick and batch verdicts equal the full ones, and a case judged with them
// equals the case judged without them.
#include <cmath>
#include <span>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "envmap/batch.hpp"
#include "envmap/float_bits.hpp"
#include "envmap/linear.hpp"
#include "envmap/lod.hpp"
#include "generators.hpp"
#include "judge.hpp"
#include "mip_judge.hpp"
#include "oracle/fast_paths.hpp"
#include "probe_judges.hpp"

namespace envmap {
namespace {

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

// The LINEAR kernels settle exactly the samples the one-quad verdict settles (quickJudgeQuad,
// which the full judgement takes where it applies) but its failures, with its verdict, bound
// units and texel error: the texel-id cube of 2 .. 64 texels (inner quads in closed form, face
// edges and corners from the quads' taps) and of 100 (inner quads only: no table), and the
// corner cube, seamless and not.
TEST(FastPaths, BatchLinearClassesEqualTheOneQuadVerdicts) {
  struct Cube {
    int size;
    TexelValue value;
  };
  for (const Cube cube : {Cube{2, texelIdValue}, Cube{7, texelIdValue}, Cube{16, texelIdValue},
                          Cube{64, texelIdValue}, Cube{100, texelIdValue}, Cube{2, cornerIdValue}})
    for (const bool seamless : {true, false}) {
      const int size = cube.size;
      SCOPED_TRACE(fmt::format("size {} {}{}", size, seamless ? "seamless" : "not seamless",
                               cube.value == cornerIdValue ? " corner cube" : ""));
      LinearSamples samples(20000, size);
      // Undefined directions, faces within a tier's tie, texel centres and quad edges (where
      // the footprint leaves the quad), and results that are not numbers.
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
      const Tiers<LinearPrecision> tiers;
      for (size_t s = 2000; s < samples.in.size(); ++s) {  // this cube's exact blends, some off
        glm::vec4 g(
            acceptLinear(xyz(samples.in[s]), size, seamless, cube.value, tiers.strict).exact);
        if (s % 3 == 1) g.y += std::ldexp(s % 2 ? 1.0f : -1.0f, -int(s % 24));
        if (s % 7 == 0) g.z *= 0.75f;
        samples.got[s] = g;
      }
      const size_t n = samples.in.size();
      std::vector<uint8_t> cls(n);
      std::vector<double> units(n), texels(n);
      classifyLinears(samples.in.data(), samples.got.data(), n, size, seamless, cube.value,
                      tiers.strict, tiers.spec, cls.data(), units.data(), texels.data());
      int settled[4] = {}, outer = 0;
      for (size_t s = 0; s < n; ++s) {
        const glm::vec3 r = xyz(samples.in[s]);
        const std::optional<LinearVerdict> q =
            quickJudgeQuad(r, size, seamless, cube.value, samples.got[s], tiers);
        // Without a table, the texel-id cube's inner quads' Exact and Allowed verdicts.
        const bool tabled = size <= QuadTable::kMaxSize ||
                            (quickJudgeLinear(r, size, {}, tiers) && q &&
                             (q->verdict == Verdict::Exact || q->verdict == Verdict::Allowed));
        const bool certain = q && q->verdict != Verdict::Fail && tabled;
        ++settled[cls[s]];
        ASSERT_EQ(cls[s], !certain                         ? 0
                          : q->verdict == Verdict::Exact   ? 1
                          : q->verdict == Verdict::Allowed ? 2
                                                           : 3)
            << "sample " << s;
        if (!certain) continue;
        ASSERT_EQ(units[s], q->boundUnits) << "sample " << s;
        ASSERT_EQ(texels[s], q->texelError) << "sample " << s;
        outer += !quickJudgeLinear(r, size, {}, tiers).has_value();
      }
      EXPECT_GT(settled[0], 1000);
      EXPECT_GT(settled[1] + settled[2], 2000);
      if (size <= QuadTable::kMaxSize) {
        EXPECT_GT(outer, size <= 16 ? 1000 : 100);
      }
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
  std::vector<glm::vec4> in = randomInputs(ProbeKind::Mip, n, 47);
  for (size_t k = 0; k < n; ++k)  // a quad corner each, for texture()'s implicit derivatives
    in[3 * k + 1].w = float(k & 1), in[3 * k + 2].w = float((k >> 1) & 1);
  for (const Method method : {Method::Lod, Method::Grad, Method::Builtin, Method::Bias})
    for (const bool linear : {false, true}) {
      SCOPED_TRACE(fmt::format("{} linear {}", methodName(method), linear));
      ProbeSetup setup{ProbeKind::Mip, Stage::Compute, 64, true, method};
      setup.mip = {7, 0, 1000, -1000.0f, 1000.0f, linear};
      const MipSampler sampler{64, 0, 6, -1000.0, 1000.0, linear};
      std::vector<glm::vec4> got;
      for (size_t k = 0; k < n; ++k) {
        const LodQuery q = lodQuery(setup, &in[3 * k]);  // a shader bias for Method::Bias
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

LevelChoice levelChoice(Method m) {
  return m == Method::Lod       ? LevelChoice::Lod
         : m == Method::Grad    ? LevelChoice::Grad
         : m == Method::Builtin ? LevelChoice::Implicit
                                : LevelChoice::ImplicitBias;
}

// The strict tier's acceptance of query q on the face its direction selects.
MipAcceptance strictAcceptance(const ProbeSetup& setup, const LodQuery& q) {
  return acceptMip(q, selectFace(q.dir), mipSampler(setup), LodPrecision::strict());
}

// The mip kernel settles exactly the samples quickMip settles, for textureLod, textureGrad and
// texture() (a quad's union), with its verdicts and bound units: exact levels, blends past the
// strict window, other levels, texels off, texel boundaries of every level, clamps and a bias, NaN
// and infinite lambdas and directions; zero, denormal, huge, infinite and NaN gradients, and one of
// the two zero.
TEST(FastPaths, BatchMipLevelClassesEqualTheQuickVerdicts) {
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
  const float inf = INFINITY, nan = NAN;
  const float odd[] = {0.0f, -0.0f, 1e-40f, 1e-38f, 1e-20f, 1e-3f, 1e6f, 1e30f, inf, nan};
  for (size_t k = 600; k < 1800; ++k) {
    const float a = odd[k % 10], b = odd[(k / 10) % 10];
    in[3 * k + 1] = k % 3 ? glm::vec4(a, a, 0.0f, 0.0f) : glm::vec4(0.0f, a, 0.0f, 0.0f);
    in[3 * k + 2] = k % 2 ? glm::vec4(0.0f, b, b, 0.0f) : glm::vec4(0.0f);
  }
  for (size_t k = 0; k < n; ++k)  // a quad corner each, for texture()'s implicit derivatives
    in[3 * k + 1].w = float(k & 1), in[3 * k + 2].w = float((k >> 1) & 1);
  // texture(cube, P, bias): the shader's biases in [-1.9, 1.7) (P's w), the hostile ones kept.
  std::vector<glm::vec4> biased = in;
  for (size_t k = 1800; k < n; ++k) biased[3 * k].w = 0.4f * in[3 * k].w - 1.5f;
  for (size_t k = 600; k < 1800; k += 7)  // infinite biases, of zero derivatives too
    biased[3 * k].w = k % 2 ? INFINITY : -INFINITY;
  for (const Method method : {Method::Lod, Method::Grad, Method::Builtin, Method::Bias})
    for (const bool linear : {false, true})
      for (const float bias : {0.0f, 1.5f, 2.5f, -3.0f}) {
        const std::vector<glm::vec4>& ins = method == Method::Bias ? biased : in;
        SCOPED_TRACE(fmt::format("{} linear {} bias {}", methodName(method), linear, bias));
        ProbeSetup setup{ProbeKind::Mip, Stage::Compute, 64, true, method};
        setup.mip = {7, 1, 5, -0.5f, 4.25f, linear, bias};
        const JudgeOptions opt;
        const MipSampler sampler = mipSampler(setup);
        std::vector<glm::vec4> got;
        for (size_t k = 0; k < n; ++k) {
          const LodQuery q = lodQuery(setup, &ins[3 * k]);
          const MipAcceptance a = strictAcceptance(setup, q);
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
        classifyMipLevels(ins.data(), got.data(), n, sampler, levelChoice(method), opt.lod.strict,
                          opt.lod.spec, cls.data(), units.data());
        int settled[4] = {};
        for (size_t k = 0; k < n; ++k) {
          const std::optional<SampleVerdict> q = quickMip(setup, &ins[3 * k], &got[k], opt);
          const int expected = !q                                      ? 0
                               : q->verdict == Verdict::Exact          ? 1
                               : q->verdict == Verdict::Allowed        ? 2
                               : q->verdict == Verdict::QualityWarning ? 3
                                                                       : 0;
          ++settled[cls[k]];
          ASSERT_EQ(cls[k], expected) << "sample " << k;
          if (cls[k] >= 2) {
            ASSERT_EQ(units[k], q->boundUnits) << "sample " << k;
          }
        }
        EXPECT_GT(settled[0], 1000);
        EXPECT_GT(settled[1], 1000);
        if (linear) {
          EXPECT_GT(settled[2], 1000);
        }
        // Blends past the strict window (a bias past +-2 widens both windows alike).
        if (linear && std::fabs(bias) <= 2.0f) {
          EXPECT_GT(settled[3], 500);
        }
        if (linear) {
          EXPECT_GT(settled[2], 1000);
        }
      }
}

// A trilinear readback of direction dir at level coordinate d: each level's exact blend (the
// texel-coordinate blend on an inner quad; the neighbouring faces' texels across an edge, or
// the clamped ones without seamless filtering), blended by d's fraction.
glm::vec4 trilinearReadback(const glm::vec3& dir, double d, bool seamless) {
  const int hi = int(std::floor(d));
  const double delta = d - hi;
  auto level = [&](int l) {
    return acceptLinear(dir, std::max(1, 64 >> l), seamless, texelIdValue,
                        LinearPrecision::strict())
        .exact;
  };
  const glm::dvec4 a = level(hi), b = delta > 0.0 ? level(hi + 1) : a;
  return {float((1.0 - delta) * a.x + delta * b.x), float((1.0 - delta) * a.y + delta * b.y),
          float((1.0 - delta) * a.z + delta * b.z), float(d)};
}

// The trilinear kernel settles only what the full judgement decides the same way: its verdict
// (Exact, Allowed or QualityWarning), bound units and texel error, for textureLod, textureGrad
// and texture(), seamless or not, on inner and outer quads (face edges and corners, where the
// small levels put most footprints); the whole case is the same with or without it. Readbacks:
// exact blends, d past the strict window, whole levels (unblended), texels a little and far
// off, a wrong face, level coordinates 16 ULPs from a whole level, NaN.
TEST(FastPaths, BatchMipFilteredClassesEqualTheFullVerdicts) {
  const size_t n = 20000;
  std::vector<glm::vec4> in = randomInputs(ProbeKind::Mip, n, 59);
  for (size_t k = 0; k < n; ++k) {  // a quad corner each, for texture()'s implicit derivatives
    in[3 * k + 1].w = float(k & 1), in[3 * k + 2].w = float((k >> 1) & 1);
    if (k % 5 != 4) continue;
    // Near a face edge or corner: the level's outer quads, their seams and missing corners.
    glm::vec4& p = in[3 * k];
    const float e = 1.0f - std::ldexp(1.0f, -int(k % 9)), side = k % 2 ? 1.0f : -1.0f;
    p = k % 3 ? glm::vec4(side * e, p.y, 1.0f, p.w) : glm::vec4(-e, side * e, 1.0f, p.w);
  }
  for (const bool seamless : {true, false})
    for (const Method method : {Method::Lod, Method::Grad, Method::Builtin, Method::Bias}) {
      SCOPED_TRACE(methodName(method));
      SCOPED_TRACE(seamless ? "seamless" : "not seamless");
      ProbeSetup setup{ProbeKind::Mip, Stage::Compute, 64, seamless, method};
      setup.mip = {7, 0, 1000, -1000.0f, 1000.0f, true};
      setup.mip.bilinear = true;
      const JudgeOptions opt;
      const MipSampler sampler = mipSampler(setup);
      std::vector<glm::vec4> got;
      for (size_t k = 0; k < n; ++k) {
        const LodQuery q = lodQuery(setup, &in[3 * k]);
        const MipAcceptance a = strictAcceptance(setup, q);
        double d = a.defined ? a.exactD : 1.0;
        const size_t planted = k % 4 == 3 ? 3 + (k / 4) % 7 : k % 4;  // 0 .. 9
        if (planted == 2) d = std::min(6.0, d + 0x1p-6);              // past strict
        if (planted == 3) d = std::floor(d);                          // one level
        glm::vec4 g = trilinearReadback(q.dir, d, seamless);
        if (planted == 1) g.y += 1e-4f;  // within the strict box
        if (planted == 4) g.y += 1.0f;   // a texel off
        if (planted == 5) g.z = stepUlps(g.z, 3);
        if (planted == 6) g.x = float((int(g.x) + 1) % 6);
        if (planted == 7) g.w = stepUlps(std::round(g.w), 12);  // a whole level, 12 ULPs off
        if (planted == 8) g.w = NAN;
        if (planted == 9) g.z -= 0.01f;  // past the strict box
        got.push_back(g);
      }
      std::vector<uint8_t> cls(n);
      std::vector<double> units(n), texels(n);
      classifyMipFiltered(in.data(), got.data(), n, sampler, seamless, levelChoice(method),
                          opt.lod.strict, opt.lod.spec, opt.linear.strict, opt.linear.spec,
                          cls.data(), units.data(), texels.data());
      int settled[4] = {}, outer = 0;
      for (size_t k = 0; k < n; ++k) {
        ++settled[cls[k]];
        if (cls[k] == 0) continue;
        const SampleVerdict v = judgeMip(setup, &in[3 * k], &got[k], opt);
        const Verdict expected[] = {Verdict::Fail, Verdict::Exact, Verdict::Allowed,
                                    Verdict::QualityWarning};
        ASSERT_EQ(v.verdict, expected[cls[k]]) << "sample " << k;
        // Settled on an outer quad of the level it blends from: (u, v) in its first or last
        // half texel.
        const float d = std::isfinite(got[k].w) ? std::clamp(got[k].w, 0.0f, 6.0f) : 0.0f;
        const int size = std::max(1, 64 >> int(std::floor(d)));
        const FaceCoord st = faceCoord(xyz(in[3 * k]), selectFace(xyz(in[3 * k])));
        const double u = st.s * size - 0.5, w = st.t * size - 0.5;
        outer += u < 0.0 || w < 0.0 || u >= size - 1 || w >= size - 1;
        if (cls[k] == 1) continue;
        ASSERT_EQ(units[k], v.boundUnits) << "sample " << k;
        ASSERT_EQ(texels[k], v.texels) << "sample " << k;
      }
      EXPECT_GT(settled[0], 2000);
      EXPECT_GT(settled[1], 500);
      EXPECT_GT(settled[2], 2000);
      EXPECT_GT(settled[3], 500);
      EXPECT_GT(outer, 2000);
      expectSameWithOrWithout(setup, in, got, true);
    }
}

}  // namespace
}  // namespace envmap

// The sampler's fast paths change nothing (fast_path_test.cpp has the others): the batch
// kernels of depth compare, NEAREST and LINEAR, and of gather settle samples as the full
// judgement does, and a case judged with them equals the case judged without them.
#include <cmath>
#include <span>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "envmap/batch.hpp"
#include "envmap/compare.hpp"
#include "envmap/float_bits.hpp"
#include "envmap/gather.hpp"
#include "envmap/linear.hpp"
#include "gather_judge.hpp"
#include "generators.hpp"
#include "judge.hpp"
#include "oracle/fast_paths.hpp"
#include "probe_judges.hpp"

namespace envmap {
namespace {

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
        if (cls[s] == 2) {
          EXPECT_EQ(v.boundUnits, units[s]) << s;
        }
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
        if (cls[s]) {
          EXPECT_EQ(int(judgeSample(setup, &in[s], &got[s], full).verdict), int(Verdict::Exact))
              << s;
        }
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
      if (cls[s]) {
        EXPECT_EQ(int(judgeSample(setup, &in[s], &got[2 * s], full).verdict), int(Verdict::Exact))
            << s;
      }
    expectSameWithOrWithout(setup, in, got, true);
  }
}

}  // namespace
}  // namespace envmap

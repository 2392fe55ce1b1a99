#include "block_judge.hpp"

#include "probe_judges.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include <fmt/format.h>

namespace envmap {
namespace {

// Every texel of the compressed cube, face after face, row j after row: its blocks as encoded
// for the driver, decoded here; and the texels in the order of the sum of their four codes, to
// find the ones a readback can be (a texel within e of it in each channel is within 4 e in the
// sum). Kept per (format, size); a case's cube is 6 n^2 texels.
struct DecodedCube {
  std::vector<BlockTexel> texels;
  std::vector<std::pair<double, uint32_t>> bySum;  // (r + g + b + a, texel), ascending
};
double codeSum(const glm::dvec4& v) {
  return v.r + v.g + v.b + v.a;
}
const DecodedCube& decodedCube(TexelFormat f, int size) {
  static std::mutex mutex;
  static std::map<std::pair<TexelFormat, int>, std::unique_ptr<DecodedCube>> kept;
  const std::lock_guard lock(mutex);
  auto& slot = kept[{f, size}];
  if (slot) return *slot;
  auto decoded = std::make_unique<DecodedCube>();
  std::vector<BlockTexel>* cube = &decoded->texels;
  cube->resize(size_t(kFaceCount) * size * size);
  const BlockFormat b = *blockFormat(f);
  for (int face = 0; face < kFaceCount; ++face)
    for (int by = 0; by < size / 4; ++by)
      for (int bx = 0; bx < size / 4; ++bx) {
        const DecodedBlock d = decodeBlock(b, encodeBlock(f, face, bx, by).data());
        for (int y = 0; y < 4; ++y)
          for (int x = 0; x < 4; ++x)
            (*cube)[(size_t(face) * size + 4 * by + y) * size + 4 * bx + x] = d[size_t(4 * y + x)];
      }
  for (size_t k = 0; k < cube->size(); ++k)
    decoded->bySum.emplace_back(codeSum((*cube)[k].value), k);
  std::sort(decoded->bySum.begin(), decoded->bySum.end());
  slot = std::move(decoded);
  return *slot;
}

template <TexelFormat F>
glm::dvec4 blockValue(const Texel& t, int size) {
  // The LINEAR oracle asks for every tap of every footprint it weighs: the cube this thread
  // asked for last, without the lock.
  thread_local int lastSize = -1;
  thread_local const DecodedCube* last = nullptr;
  if (size != lastSize) last = &decodedCube(F, size), lastSize = size;
  return last->texels[(size_t(t.face) * size + t.j) * size + t.i].value / 255.0;
}

glm::dvec4 codes(const glm::vec4& v) {
  return glm::dvec4(v) * 255.0;
}

// The texels whose decoded value `got` is under precision p.
std::vector<Texel> matches(TexelFormat f, int size, const glm::vec4& got, const BlockPrecision& p) {
  const DecodedCube& cube = decodedCube(f, size);
  const BlockFormat b = *blockFormat(f);
  const glm::dvec4 c = codes(got);
  std::vector<Texel> out;
  const double sum = codeSum(c);
  if (!std::isfinite(sum)) return out;
  // Only texels whose sum lies within four times the widest tolerance can match.
  const double reach = 4.0 * (p.exact + std::max(p.endpoint, p.interpolant));
  for (auto it = std::lower_bound(cube.bySum.begin(), cube.bySum.end(),
                                  std::make_pair(sum - reach, uint32_t(0)));
       it != cube.bySum.end() && it->first <= sum + reach; ++it) {
    const size_t k = it->second;
    if (matchesBlockTexel(c, cube.texels[k], b, p))
      out.push_back({Face(k / (size_t(size) * size)), int(k % size), int(k / size % size)});
  }
  return out;
}

struct Reading {
  std::vector<Texel> texels;  // the texels it matches, strictly where any does
  bool strict = true;         // matched within the strict tier
};
Reading read(const ProbeSetup& setup, const glm::vec4& got) {
  Reading r{matches(setup.format, setup.faceSize, got, BlockPrecision::strict())};
  if (r.texels.empty())
    r = {matches(setup.format, setup.faceSize, got, BlockPrecision::spec()), false};
  return r;
}

ProbeSetup asIds(const ProbeSetup& setup) {
  ProbeSetup plain = setup;
  plain.format = TexelFormat::Rgba32f;
  return plain;
}
glm::vec4 idOf(const Texel& t) {
  return {float(int(t.face)), float(t.i), float(t.j), 1.0f};
}

// The matched texel the RGBA32F judge rates best, and its verdict.
std::pair<glm::vec4, SampleVerdict> best(const ProbeSetup& setup, const glm::vec4* in,
                                         const Reading& r, const JudgeOptions& opt) {
  const ProbeSetup plain = asIds(setup);
  std::pair<glm::vec4, SampleVerdict> out{glm::vec4(NAN), {}};
  bool first = true;
  for (const Texel& t : r.texels) {
    const glm::vec4 id = idOf(t);
    const SampleVerdict v = judgeSample(plain, in, &id, opt);
    const bool better = rank(v.verdict) < rank(out.second.verdict) ||
                        (v.verdict == out.second.verdict && v.boundUnits < out.second.boundUnits);
    if (first || better) out = {id, v}, first = false;
  }
  return out;
}

}  // namespace

TexelValue blockValues(TexelFormat f) {
  switch (f) {
    case TexelFormat::Bc1:
      return blockValue<TexelFormat::Bc1>;
    case TexelFormat::Bc3:
      return blockValue<TexelFormat::Bc3>;
    case TexelFormat::Bc7:
      return blockValue<TexelFormat::Bc7>;
    default:
      return blockValue<TexelFormat::Etc2Rgba8>;
  }
}

SampleVerdict judgeBlockTexel(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                              const JudgeOptions& opt) {
  const Reading r = read(setup, out[0]);
  if (r.texels.empty()) {  // no texel of the cube decodes to it
    const glm::vec4 none(NAN);
    return judgeSample(asIds(setup), in, &none, opt);
  }
  SampleVerdict v = best(setup, in, r, opt).second;
  bool strict = r.strict;
  if (v.verdict == Verdict::Fail && r.strict) {  // a texel the lookup allows, decoded loosely?
    const Reading loose{matches(setup.format, setup.faceSize, out[0], BlockPrecision::spec()),
                        false};
    const SampleVerdict l = best(setup, in, loose, opt).second;
    if (l.verdict != Verdict::Fail) v = l, strict = false;
  }
  if (!strict && (v.verdict == Verdict::Exact || v.verdict == Verdict::Allowed))
    v.verdict = Verdict::QualityWarning;  // the spec tier's decode, not the strict one's
  return v;
}

std::string describeBlockTexel(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                               const JudgeOptions& opt) {
  const Reading r = read(setup, out[0]);
  const glm::dvec4 c = codes(out[0]);
  const std::string got = fmt::format("{} codes ({:.4g}, {:.4g}, {:.4g}, {:.4g}), {} texel{}{}",
                                      formatName(setup.format), c.x, c.y, c.z, c.w, r.texels.size(),
                                      r.texels.size() == 1 ? "" : "s",
                                      r.strict ? "" : " within the spec tier's decode");
  const glm::vec4 id = r.texels.empty() ? glm::vec4(NAN) : best(setup, in, r, opt).first;
  return got + " decode to it, judged as " + describeSample(asIds(setup), in, &id, opt);
}

bool isBlockTexel(const ProbeSetup& setup, const glm::vec4& got) {
  return !read(setup, got).texels.empty();
}

double viewerBlockTexel(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                        const JudgeOptions& opt) {
  if (filtersLinear(setup)) return NAN;
  const Reading r = read(setup, out[0]);
  if (r.texels.empty()) return 180.0;
  const glm::vec4 id = best(setup, in, r, opt).first;
  return viewerDegrees(asIds(setup), in, &id, opt);
}

}  // namespace envmap

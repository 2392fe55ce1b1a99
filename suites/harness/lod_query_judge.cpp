// textureQueryLod on the mip chain (mip_judge.hpp): its (x, y), the level accessed and lambda',
// each judged in its tier's window (lod.hpp).
#include <algorithm>
#include <cmath>

#include "mip_judge.hpp"

namespace envmap {
namespace {

// How far v is from the exact value over the room the window [lo, hi] leaves on that side: <= 1
// inside, past 1 by how far outside (off).
double windowUnits(double v, double exact, double lo, double hi, double off) {
  if (!std::isfinite(v)) return INFINITY;
  if (v == exact) return 0.0;
  const double room = v > exact ? hi - exact : exact - lo;
  const double units = room > 0.0 ? std::fabs(v - exact) / room : INFINITY;
  return off == 0.0 ? std::min(units, 1.0) : std::max(units, 1.0 + off);
}

// textureQueryLod's (x, y): x the level accessed relative to the base (lod.hpp's "query"), y
// lambda' relative to the base, each in its tier's window.
struct QueryCheck {
  double xOff = 0.0, yOff = 0.0;
  bool ok() const { return xOff == 0.0 && yOff == 0.0; }
};
QueryCheck checkQuery(const glm::vec4& got, const MipAcceptance& a, const MipSampler& s) {
  auto off = [](double v, double lo, double hi) {
    return std::isfinite(v) ? std::max({0.0, lo - v, v - hi}) : INFINITY;
  };
  QueryCheck c;
  const double x = double(got.x) + s.base;
  c.xOff = s.linear ? off(x, a.dLo, a.dHi) : off(x, a.levelLo, a.levelHi);
  if (!s.linear && c.xOff == 0.0 && !isWholeNumber(got.x)) c.xOff = std::fabs(x - std::round(x));
  c.yOff = off(got.y, a.lambdaLo, a.lambdaHi);
  return c;
}

}  // namespace

SampleVerdict judgeQueryLod(const ProbeSetup& setup, const glm::vec4* in, const glm::vec4* out,
                            const JudgeOptions& opt) {
  const std::optional<MipWindows> w = windowsOn(setup, in, opt);
  if (!w) return {Verdict::Undefined, 0.0, 0.0};
  const auto& [q, s, spec, strict] = *w;
  const glm::vec4& got = out[0];
  const QueryCheck p = checkQuery(got, spec, s), t = checkQuery(got, strict, s);
  const double exactX =
      s.linear ? double(float(strict.exactD - s.base)) : double(strict.exactLevel - s.base);
  const bool exact = double(got.x) == exactX && double(got.y) == double(float(strict.exactLambda));
  SampleVerdict v{classify(exact, t.ok(), p.ok()), 0.0, 0.0};
  // x's units: LINEAR as a level coordinate's; NEAREST 0 at the exact level, 1 at another
  // allowed one, past 1 by the levels outside.
  const double xUnits =
      s.linear       ? windowUnits(got.x, exactX, spec.dLo - s.base, spec.dHi - s.base, p.xOff)
      : p.xOff > 0.0 ? 1.0 + p.xOff
                     : double(got.x != exactX);
  v.boundUnits = std::max(
      xUnits, windowUnits(got.y, strict.exactLambda, spec.lambdaLo, spec.lambdaHi, p.yOff));
  if (v.verdict != Verdict::Fail) return v;
  if (!std::isfinite(got.x) || !std::isfinite(got.y)) {
    v.failure = Failure::NanInf;
  } else if (p.xOff > 0.0) {
    v.failure = Failure::WrongLevel;
    v.measure = p.xOff;
  } else {
    v.failure = Failure::WrongLod;
    v.measure = p.yOff;
  }
  return v;
}

}  // namespace envmap

#include "envmap/cube.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "envmap/float_bits.hpp"
#include "envmap/names.hpp"

namespace envmap {
namespace {

constexpr std::array<std::string_view, kFaceCount> kFaceNames = {"+X", "-X", "+Y",
                                                                 "-Y", "+Z", "-Z"};

// Table 8.19, one row per face: sc = sSign * r[sAxis], tc = tSign * r[tAxis].
struct FaceRow {
  int sAxis, sSign, tAxis, tSign;
};
constexpr std::array<FaceRow, kFaceCount> kFaceTable = {{
    {2, -1, 1, -1},  // +X: sc = -rz, tc = -ry
    {2, +1, 1, -1},  // -X: sc = +rz, tc = -ry
    {0, +1, 2, +1},  // +Y: sc = +rx, tc = +rz
    {0, +1, 2, -1},  // -Y: sc = +rx, tc = -rz
    {0, +1, 1, -1},  // +Z: sc = +rx, tc = -ry
    {0, -1, 1, -1},  // -Z: sc = -rx, tc = -ry
}};

// Component `axis` of r without glm's switch on the index, whose branches random directions
// make unpredictable.
float component(const glm::vec3& r, int axis) {
  const float c[3] = {r.x, r.y, r.z};
  return c[axis];
}

// floor(u) clamped to [0, size - 1]; u is within a few texels of the face.
int clampIndex(double u, int size) {
  return std::clamp(floorToInt(u), 0, size - 1);
}

}  // namespace

double distanceToTexel(double u, int k) {
  return std::max({0.0, double(k) - u, u - double(k + 1)});
}

std::string_view faceName(Face f) {
  return kFaceNames[int(f)];
}

FaceAxes faceAxes(Face f) {
  const FaceRow& row = kFaceTable[int(f)];
  return {row.sAxis, row.sSign, row.tAxis, row.tSign, int(f) % 2 ? -1 : 1};
}

std::optional<Face> faceFromName(std::string_view name) {
  return fromName<Face>(kFaceNames, name);
}

std::string FaceSet::str() const {
  std::string out;
  for (int f = 0; f < kFaceCount; ++f) {
    if (!has(Face(f))) continue;
    if (!out.empty()) out += '|';
    out += kFaceNames[f];
  }
  return out;
}

double majorMagnitude(const glm::vec3& r) {
  return std::max({std::fabs(double(r.x)), std::fabs(double(r.y)), std::fabs(double(r.z))});
}

bool isDefinedDirection(const glm::vec3& r) {
  return std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.z) &&
         majorMagnitude(r) >= kFloatMin;
}

Face selectFace(const glm::vec3& r) {
  // Written without branches: random directions make them unpredictable.
  const float ax = std::fabs(r.x), ay = std::fabs(r.y), az = std::fabs(r.z);
  const bool z = az >= ax && az >= ay;  // z beats y and x
  const bool y = !z && ay >= ax;        // then y beats x
  const int axis = 2 * z + y;
  return faceOn(axis, std::signbit(component(r, axis)));
}

FaceSet tiedFaces(const glm::vec3& r) {
  const double ma = majorMagnitude(r);
  FaceSet set;
  for (int axis = 0; axis < 3; ++axis)
    if (std::fabs(double(r[axis])) == ma) set.add(faceOn(axis, std::signbit(r[axis])));
  return set;
}

FaceCoord faceCoord(const glm::vec3& r, Face f) {
  const FaceRow& row = kFaceTable[int(f)];
  const double ma = std::fabs(double(component(r, axisOf(f))));
  const double sc = row.sSign * double(component(r, row.sAxis));
  const double tc = row.tSign * double(component(r, row.tAxis));
  return {0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)};
}

glm::dvec3 directionOnFace(Face f, double sc, double tc) {
  switch (f) {
    case Face::PosX:
      return {1.0, -tc, -sc};
    case Face::NegX:
      return {-1.0, -tc, sc};
    case Face::PosY:
      return {sc, 1.0, tc};
    case Face::NegY:
      return {sc, -1.0, -tc};
    case Face::PosZ:
      return {sc, -tc, 1.0};
    case Face::NegZ:
      return {-sc, -tc, -1.0};
  }
  return {};
}

glm::dvec3 texelCentreDirection(const Texel& t, int size) {
  return directionOnFace(t.face, 2.0 * (t.i + 0.5) / size - 1.0, 2.0 * (t.j + 0.5) / size - 1.0);
}

int nearestIndex(double s, int size) {
  return clampIndex(s * size, size);
}

Texel nearestTexel(const glm::vec3& r, int size) {
  const Face f = selectFace(r);
  const FaceRow& row = kFaceTable[int(f)];
  const float ma = std::fabs(component(r, axisOf(f)));
  return {f, exactTexelIndex(row.sSign * component(r, row.sAxis), ma, size),
          exactTexelIndex(row.tSign * component(r, row.tAxis), ma, size)};
}

namespace {

struct TexelTable {
  TexelFn fn;
  int size, param;
  std::vector<double> values;
};
thread_local std::vector<std::unique_ptr<TexelTable>> tTexelTables;

}  // namespace

const double* texelTable(TexelFn fn, int size, int param) {
  for (const auto& t : tTexelTables)
    if (t->fn == fn && t->size == size && t->param == param) return t->values.data();
  if (tTexelTables.size() >= 8) tTexelTables.erase(tTexelTables.begin());
  auto t = std::make_unique<TexelTable>(TexelTable{fn, size, param, {}});
  t->values.resize(size_t(kFaceCount) * size * size);
  for (int f = 0; f < kFaceCount; ++f)
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i)
        t->values[(size_t(f) * size + j) * size + i] = fn({Face(f), i, j}, size, param);
  tTexelTables.push_back(std::move(t));
  return tTexelTables.back()->values.data();
}

LookupPrecision LookupPrecision::strict() {
  return {0x1p-22, 0.0, 0.0};
}

LookupPrecision LookupPrecision::spec(int subTexelPrecisionBits) {
  return {0x1p-20, std::ldexp(1.0, -subTexelPrecisionBits), 0x1p-20};
}

bool LookupAcceptance::contains(const Texel& t) const {
  for (int k = 0; k < rangeCount; ++k)
    if (ranges[k].contains(t)) return true;
  return false;
}

LookupAcceptance acceptLookup(const glm::vec3& r, int size, const LookupPrecision& p,
                              bool clampToFace) {
  LookupAcceptance acc;
  if (!isDefinedDirection(r)) return acc;
  acc.defined = true;
  acc.reference = nearestTexel(r, size);
  const double ma = majorMagnitude(r);
  const double e = p.texelError(size);
  for (int axis = 0; axis < 3; ++axis) {
    const double m = std::fabs(double(r[axis]));
    if (m < ma * (1.0 - p.faceTie)) continue;
    const Face f = faceOn(axis, std::signbit(r[axis]));
    acc.faces.add(f);
    const FaceCoord st = faceCoord(r, f);
    const double u = st.s * size, v = st.t * size;
    const int pad = clampToFace ? 0 : 1;
    auto index = [&](double x) { return std::clamp(floorToInt(x), -pad, size - 1 + pad); };
    acc.ranges[acc.rangeCount++] = {f, index(u - e), index(u + e), index(v - e), index(v + e)};
  }
  return acc;
}

LookupAnswer answerLookup(const glm::vec3& r, int size, const Tiers<LookupPrecision>& tiers) {
  return {acceptLookup(r, size, tiers.strict), acceptLookup(r, size, tiers.spec)};
}

LookupVerdict judgeLookup(const glm::vec3& r, int size, const Texel& got,
                          const Tiers<LookupPrecision>& tiers) {
  if (!isDefinedDirection(r)) return {Verdict::Undefined, 0.0, 0.0};
  if (got == nearestTexel(r, size)) return {Verdict::Exact, 0.0, 0.0};  // the common case
  const LookupAnswer answer = answerLookup(r, size, tiers);
  const LookupAcceptance &strict = answer.strict, &spec = answer.spec;

  // How far the exact coordinate, projected on the returned face, lies from the returned texel.
  const double ma = majorMagnitude(r);
  const double m = std::fabs(double(r[axisOf(got.face)]));
  const bool sameSign = got.face == faceOn(axisOf(got.face), std::signbit(r[axisOf(got.face)]));
  double distance = INFINITY, faceUnits = INFINITY;
  if (sameSign && m > 0.0) {
    const FaceCoord st = faceCoord(r, got.face);
    const double u = std::clamp(st.s * size, 0.0, double(size));
    const double v = std::clamp(st.t * size, 0.0, double(size));
    distance = std::max(distanceToTexel(u, got.i), distanceToTexel(v, got.j));
    const double gap = (ma - m) / ma;
    faceUnits = gap == 0.0 ? 0.0 : gap / tiers.spec.faceTie;
  }
  const double units = std::max(distance / tiers.spec.texelError(size), faceUnits);
  const Verdict v = classify(got == strict.reference, strict.contains(got), spec.contains(got));
  return {v, distance, units, answer};
}

}  // namespace envmap

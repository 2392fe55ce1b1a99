#include "json_io.hpp"

#include <fmt/format.h>

namespace envmap::report {

json number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

json counts(const std::array<uint64_t, kVerdictCount>& c) {
  json j = json::object();
  for (int v = 0; v < kVerdictCount; ++v) j[std::string(verdictName(Verdict(v)))] = c[v];
  return j;
}

json heatToJson(const FaceHeat& heat) {
  json j = json::array();
  for (int cls = 0; cls < 3 && !heat.cells.empty(); ++cls)
    for (int f = 0; f < kFaceCount; ++f)
      for (int tb = 0; tb < kHeatBins; ++tb)
        for (int sb = 0; sb < kHeatBins; ++sb)
          if (const uint32_t n = heat.at(cls, f, tb, sb)) j.push_back({cls, f, tb, sb, n});
  return j;
}
void heatFromJson(const json& v, FaceHeat& heat) {
  for (const json& h : arrayValue(v, "heat")) {
    if (!h.is_array() || h.size() != 5)
      throw std::runtime_error("a 'heat' entry is not [class, face, t bin, s bin, n]");
    const uint64_t cls = wholeValue(h[0], "heat class", 2), face = wholeValue(h[1], "heat face", 5),
                   tb = wholeValue(h[2], "heat t bin", kHeatBins - 1),
                   sb = wholeValue(h[3], "heat s bin", kHeatBins - 1),
                   n = wholeValue(h[4], "heat count", UINT32_MAX);
    if (heat.cells.empty()) heat.cells.assign(size_t(3) * kFaceCount * kHeatBins * kHeatBins, 0);
    heat.cells[((cls * kFaceCount + face) * kHeatBins + tb) * kHeatBins + sb] = uint32_t(n);
  }
}

json failuresToJson(const std::array<uint64_t, kFailureCount>& count,
                    const std::array<double, kFailureCount>& worst) {
  json j = json::object();
  for (int f = 1; f < kFailureCount; ++f)
    if (count[f])
      j[std::string(failureName(Failure(f)))] = {{"count", count[f]}, {"worst", number(worst[f])}};
  return j;
}
void failuresFrom(const json& v, const char* key, std::array<uint64_t, kFailureCount>& count,
                  std::array<double, kFailureCount>& worst) {
  if (!v.is_object()) throw std::runtime_error(fmt::format("'{}' is not an object", key));
  for (const auto& [name, f] : v.items()) {
    int k = 1;
    while (k < kFailureCount && failureName(Failure(k)) != name) ++k;
    if (k == kFailureCount)
      throw std::runtime_error("unknown failure kind '" + name.substr(0, 40) + "'");
    count[k] = whole(f, "count");
    worst[k] = numberValue(field(f, "worst"), "worst");
  }
}

const json& field(const json& j, const std::string& key) {
  if (!j.is_object()) throw std::runtime_error(fmt::format("expected an object holding '{}'", key));
  const auto it = j.find(key);
  if (it == j.end()) throw std::runtime_error(fmt::format("'{}' is missing", key));
  return *it;
}

uint64_t wholeValue(const json& v, const std::string& key, uint64_t hi) {
  uint64_t n = 0;
  if (v.is_number_unsigned())
    n = v.get<uint64_t>();
  else if (v.is_number_integer() && v.get<int64_t>() >= 0)
    n = uint64_t(v.get<int64_t>());
  else if (v.is_number_float() && v.get<double>() >= 0 && v.get<double>() < 0x1p53 &&
           std::floor(v.get<double>()) == v.get<double>())
    n = uint64_t(v.get<double>());
  else
    throw std::runtime_error(
        fmt::format("'{}' is {}, not a whole number >= 0", key, v.dump().substr(0, 40)));
  if (n > hi) throw std::runtime_error(fmt::format("'{}' is {}, more than {}", key, n, hi));
  return n;
}

uint64_t sizeValue(const json& v, const std::string& key, uint64_t hi) {
  const uint64_t n = wholeValue(v, key, hi);
  if (n == 0) throw std::runtime_error(fmt::format("'{}' is 0, not a size", key));
  return n;
}

std::string textValue(const json& v, const std::string& key) {
  if (!v.is_string())
    throw std::runtime_error(fmt::format("'{}' is {}, not a string", key, v.dump().substr(0, 40)));
  return v.get<std::string>();
}

bool flagValue(const json& v, const std::string& key) {
  if (!v.is_boolean()) throw std::runtime_error(fmt::format("'{}' is not true or false", key));
  return v.get<bool>();
}

double secondsValue(const json& v, const std::string& key) {
  if (!v.is_number() || !(v.get<double>() >= 0.0) || !std::isfinite(v.get<double>()))
    throw std::runtime_error(
        fmt::format("'{}' is {}, not a time in seconds", key, v.dump().substr(0, 40)));
  return v.get<double>();
}

double numberValue(const json& v, const std::string& key) {
  if (v.is_null()) return INFINITY;
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string& w = v.get_ref<const std::string&>();
    if (w == "inf") return INFINITY;
    if (w == "-inf") return -INFINITY;
    if (w == "nan") return NAN;
  }
  throw std::runtime_error(fmt::format("'{}': {} is not a number, \"inf\", \"-inf\" or \"nan\"",
                                       key, v.dump().substr(0, 40)));
}

const json& arrayValue(const json& v, const std::string& key) {
  if (!v.is_array()) throw std::runtime_error(fmt::format("'{}' is not an array", key));
  return v;
}

std::array<uint64_t, kVerdictCount> countsValue(const json& v, const std::string& key) {
  if (!v.is_object()) throw std::runtime_error(fmt::format("'{}' is not an object", key));
  std::array<uint64_t, kVerdictCount> c{};
  for (const auto& [name, n] : v.items()) {
    const std::optional<Verdict> k = verdictFromName(name);
    if (!k) throw std::runtime_error("unknown verdict '" + name.substr(0, 40) + "'");
    c[int(*k)] = wholeValue(n, name);
  }
  return c;
}

}  // namespace envmap::report

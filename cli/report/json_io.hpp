// The two directions of results.json's field lists (results.cpp): each record's fields are
// listed once, in a function template over an IO that is either a JsonWriter (the record into
// a JSON object) or a JsonReader (a JSON object, checked, into the record). So a key is spelled
// once, and what is written is what is read.
//
// A results file is input: the reader checks every field for its type and range, and an error
// names the field ("'samples' is 1e+30, not a whole number >= 0").
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "judge.hpp"

namespace envmap::report {

using nlohmann::json;

// JSON has no infinity or NaN: they are written as the strings "inf", "-inf" and "nan", the
// words the console prints (results.hpp).
json number(double x);
json counts(const std::array<uint64_t, kVerdictCount>& c);

// A case's heat map, [[class, face, t bin, s bin, n], ...] for the cells that are not 0; and
// failures by kind, {"wrong-texel": {"count", "worst"}, ...} for the kinds that occurred (a
// case's samples, a scene's lookups). Each read back, a malformed entry named.
json heatToJson(const FaceHeat& heat);
void heatFromJson(const json& v, FaceHeat& heat);
json failuresToJson(const std::array<uint64_t, kFailureCount>& count,
                    const std::array<double, kFailureCount>& worst);
void failuresFrom(const json& v, const char* key, std::array<uint64_t, kFailureCount>& count,
                  std::array<double, kFailureCount>& worst);

// Checked reads of one value; `key` names it in the error.
const json& field(const json& j, const std::string& key);  // j[key], which must be there
uint64_t wholeValue(const json& v, const std::string& key, uint64_t hi = UINT64_MAX);
uint64_t sizeValue(const json& v, const std::string& key, uint64_t hi);  // whole, >= 1
std::string textValue(const json& v, const std::string& key);
bool flagValue(const json& v, const std::string& key);
double secondsValue(const json& v, const std::string& key);  // finite, >= 0
// A number, or "inf", "-inf", "nan"; null (how files before these words wrote an unbounded
// error) reads as infinity.
double numberValue(const json& v, const std::string& key);
const json& arrayValue(const json& v, const std::string& key);
std::array<uint64_t, kVerdictCount> countsValue(const json& v, const std::string& key);
// The same, of the field `key` of object j.
inline std::string text(const json& j, const std::string& key) {
  return textValue(field(j, key), key);
}
inline std::string text(const json& j, const std::string& key, const std::string& otherwise) {
  return j.is_object() && j.contains(key) ? text(j, key) : otherwise;
}
inline uint64_t whole(const json& j, const std::string& key, uint64_t hi = UINT64_MAX) {
  return wholeValue(field(j, key), key, hi);
}
inline const json& array(const json& j, const std::string& key) {
  return arrayValue(field(j, key), key);
}

// A name from a table (probeFromName ...): `what` says which in the error ("unknown probe x").
template <typename T>
T named(const std::optional<T>& v, const std::string& what, const std::string& name) {
  if (!v) throw std::runtime_error("unknown " + what + " " + name.substr(0, 40));
  return *v;
}

// Writes a record's fields into a JSON object.
class JsonWriter {
 public:
  static constexpr bool reading = false;
  json j = json::object();

  // The common field kinds: text, flag, whole numbers, numbers (inf and nan as words), lists
  // of them, verdict counts, fixed-length histograms.
  void operator()(const std::string& key, const std::string& v) { j[key] = v; }
  void operator()(const std::string& key, bool v) { j[key] = v; }
  void operator()(const std::string& key, uint64_t v) { j[key] = v; }
  void operator()(const std::string& key, double v) { j[key] = number(v); }
  void operator()(const std::string& key, float v) { j[key] = number(v); }
  void operator()(const std::string& key, const std::vector<std::string>& v) { j[key] = v; }
  void operator()(const std::string& key, const std::vector<uint64_t>& v) { j[key] = v; }
  void operator()(const std::string& key, const std::array<uint64_t, kVerdictCount>& v) {
    j[key] = counts(v);
  }
  template <size_t N>
  void histogram(const std::string& key, const std::array<uint64_t, N>& v) {
    j[key] = v;
  }
  // Whole numbers at most hi; sizes (>= 1); seconds (written as they are).
  void whole(const std::string& key, int v, uint64_t) { j[key] = v; }
  void size(const std::string& key, int v, uint64_t) { j[key] = v; }
  void seconds(const std::string& key, double v) { j[key] = v; }
  // A name from a table: name(v) written, fromName read back.
  template <typename T, typename Name, typename FromName>
  void name(const std::string& key, const T& v, Name name, FromName, const char*) {
    j[key] = std::string(name(v));
  }
  // Whether to write a field that is not always there (`write`: where the record has it) or,
  // reading, whether the file has it: `if (io.present(c.wrap != ClampToEdge, "wrap")) ...`.
  bool present(bool write, const std::string&) const { return write; }
  // A field older files lack: read as `otherwise` (a value, or a function giving it) there.
  template <typename T, typename D>
  void optional(const std::string& key, const T& v, const D&) {
    (*this)(key, v);
  }
  // Written for readers of the file, computed again on reading: not read back.
  template <typename F>
  void derived(const std::string& key, F value) {
    j[key] = value();
  }
  // A value of its own shape: write() gives its JSON; read(value) takes it back.
  template <typename W, typename R>
  void custom(const std::string& key, W write, R) {
    j[key] = write();
  }
  // A nested object, its fields listed by fields(io).
  template <typename F>
  void object(const std::string& key, F fields) {
    JsonWriter w;
    fields(w);
    j[key] = std::move(w.j);
  }
  // A list of records, each listed by fields(io, element).
  template <typename T, typename F>
  void list(const std::string& key, const std::vector<T>& v, F fields) {
    j[key] = json::array();
    for (const T& e : v) {
      JsonWriter w;
      fields(w, const_cast<T&>(e));  // the writer only reads the element
      j[key].push_back(std::move(w.j));
    }
  }
};

// Reads a record's fields from a JSON object, checking each.
class JsonReader {
 public:
  static constexpr bool reading = true;
  explicit JsonReader(const json& j) : j_(j) {
    if (!j.is_object()) throw std::runtime_error("expected an object");
  }
  void operator()(const std::string& key, std::string& v) { v = textValue(at(key), key); }
  void operator()(const std::string& key, bool& v) { v = flagValue(at(key), key); }
  void operator()(const std::string& key, uint64_t& v) { v = wholeValue(at(key), key); }
  void operator()(const std::string& key, double& v) { v = numberValue(at(key), key); }
  void operator()(const std::string& key, float& v) { v = float(numberValue(at(key), key)); }
  void operator()(const std::string& key, std::vector<std::string>& v) {
    for (const json& e : arrayValue(at(key), key)) {
      if (!e.is_string())
        throw std::runtime_error("'" + key + "' holds a value that is not a string");
      v.push_back(e.get<std::string>());
    }
  }
  void operator()(const std::string& key, std::vector<uint64_t>& v) {
    for (const json& e : arrayValue(at(key), key)) v.push_back(wholeValue(e, key));
  }
  void operator()(const std::string& key, std::array<uint64_t, kVerdictCount>& v) {
    v = countsValue(at(key), key);
  }
  template <size_t N>
  void histogram(const std::string& key, std::array<uint64_t, N>& v) {
    const json& a = arrayValue(at(key), key);
    if (a.size() != N)
      throw std::runtime_error("'" + key + "' has " + std::to_string(a.size()) + " entries, not " +
                               std::to_string(N));
    for (size_t k = 0; k < N; ++k) v[k] = wholeValue(a[k], key);
  }
  void whole(const std::string& key, int& v, uint64_t hi) { v = int(wholeValue(at(key), key, hi)); }
  void size(const std::string& key, int& v, uint64_t hi) { v = int(sizeValue(at(key), key, hi)); }
  void seconds(const std::string& key, double& v) { v = secondsValue(at(key), key); }
  template <typename T, typename Name, typename FromName>
  void name(const std::string& key, T& v, Name, FromName fromName, const char* what) {
    const std::string n = textValue(at(key), key);
    v = named(fromName(n), what, n);
  }
  bool present(bool, const std::string& key) const { return j_.contains(key); }
  template <typename T, typename D>
  void optional(const std::string& key, T& v, const D& otherwise) {
    if (present(true, key))
      (*this)(key, v);
    else
      v = valueOf(otherwise);
  }
  template <typename F>
  void derived(const std::string&, F) {}
  template <typename W, typename R>
  void custom(const std::string& key, W, R read) {
    read(at(key));
  }
  template <typename F>
  void object(const std::string& key, F fields) {
    JsonReader r(objectAt(key));
    fields(r);
  }
  template <typename T, typename F>
  void list(const std::string& key, std::vector<T>& v, F fields) {
    for (const json& e : arrayValue(at(key), key)) {
      if (!e.is_object())
        throw std::runtime_error("'" + key + "' holds a value that is not an object");
      JsonReader r(e);
      fields(r, v.emplace_back());
    }
  }

 private:
  const json& at(const std::string& key) const { return field(j_, key); }
  const json& objectAt(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_object()) throw std::runtime_error("'" + key + "' is not an object");
    return v;
  }
  template <typename D>
  static auto valueOf(const D& d) {
    if constexpr (std::is_invocable_v<D>)
      return d();
    else
      return d;
  }
  const json& j_;
};

}  // namespace envmap::report

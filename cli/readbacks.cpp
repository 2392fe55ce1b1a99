#include "readbacks.hpp"

#include <algorithm>
#include <cstdlib>

#include <fmt/format.h>

#include "envmap/parameterization.hpp"
#include "input.hpp"

namespace envmap::cli {
namespace {

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  for (size_t start = 0;;) {
    const size_t comma = line.find(',', start);
    out.push_back(trim(std::string_view(line).substr(start, comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

namespace {

// A cube map array whose inputs carry the layer coordinate (the compare and mip probes' is the
// case's:
// --array-layer).
bool layerColumn(const ProbeSetup& setup) {
  return setup.cubeLayers > 0 && probeKindRow(setup.kind).layerColumn;
}

}  // namespace

int textColumns(const ProbeSetup& setup) {
  return inputColumns(setup.kind) + (layerColumn(setup) ? 1 : 0);
}

void appendInputs(const ProbeSetup& setup, const float* v, std::vector<glm::vec4>& in) {
  const ProbeKind kind = setup.kind;
  if (mipmapped(kind)) {  // P, lambda; dPdx; dPdy
    in.emplace_back(v[0], v[1], v[2], v[3]);
    in.emplace_back(v[4], v[5], v[6], 0.0f);
    in.emplace_back(v[7], v[8], v[9], 0.0f);
    return;
  }
  // eta (refract), D_ref (compare) or an array's layer coordinate in w
  const int columns = textColumns(setup);
  in.emplace_back(v[0], v[1], v[2], columns == 7 ? v[6] : columns == 4 ? v[3] : 0.0f);
  if (inputVec4s(kind) == 2) in.emplace_back(v[3], v[4], v[5], 0.0f);
}

bool rawReadback(const ProbeSetup& setup) {
  return probeKindRow(setup.kind).rawReadback || setup.cubeLayers > 0 ||
         isCompressedFormat(setup.format);  // judged by its decode
}

std::string probeCsvHeader(const ProbeSetup& setup) {
  const ProbeKindRow& row = probeKindRow(setup.kind);
  std::string h(row.inputHeader);
  if (layerColumn(setup)) h += ",layer";
  if (!row.vectorHeader.empty()) h += fmt::format(",{}", row.vectorHeader);
  if (!row.readbackHeader.empty()) return fmt::format("{},{}", h, row.readbackHeader);
  if (rawReadback(setup)) return h + ",r,g,b,a";
  return row.samplesCube ? h + ",face,i,j" : h;
}

// A CSV field as RFC 4180 writes it: quoted, inner quotes doubled, where it holds a comma, a
// quote or a line break (the detail column's vectors hold commas).
std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A parameterization's texel (method sphere-map ...) is layer,i,j of its image.
Readbacks readReadbacks(std::istream& text, const std::string& source, const ProbeSetup& setup,
                        int size) {
  const ProbeKind kind = setup.kind;
  const std::optional<Parameterization> map = parameterizationOf(setup.method);
  const MapLayout layout = map ? mapLayout(*map, setup.faceSize) : MapLayout{size, size, 6};
  const std::string header = probeCsvHeader(setup);
  const size_t columns = fields(header).size(), inputs = size_t(textColumns(setup));
  Readbacks r;
  bool sawHeader = false;
  std::string line;
  for (int n = 1; std::getline(text, line); ++n) {
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    line = trim(line);
    if (line.empty()) continue;
    auto bad = [&](const std::string& what) {
      return InputError(fmt::format("{}:{}: {}", source, n, what));
    };
    if (!sawHeader) {
      if (line != header)
        throw bad(fmt::format("{} is not the header of a {} readback: expected '{}'", shown(line),
                              probeName(kind), header));
      sawHeader = true;
      continue;
    }
    // Counted before splitting: a line of a million commas is one error, not a million fields.
    const size_t found = size_t(std::count(line.begin(), line.end(), ',')) + 1;
    if (found != columns)
      throw bad(fmt::format("expected {} columns ({}), found {}", columns, header, found));
    const std::vector<std::string> f = fields(line);
    auto number = [&](size_t k) {
      const std::optional<float> v = parseNumber(f[k]);
      if (!v)
        throw bad(fmt::format("column {} ({}): {} is not a number", k + 1, fields(header)[k],
                              shown(f[k])));
      return *v;
    };
    std::vector<float> v;
    for (size_t k = 0; k < inputs; ++k) v.push_back(number(k));
    appendInputs(setup, v.data(), r.in);
    size_t k = inputs;
    if (rawReadback(setup)) {
      for (int o = 0; o < outputVec4s(kind); ++o, k += 4)
        r.out.emplace_back(number(k), number(k + 1), number(k + 2), number(k + 3));
    } else {
      if (!samplesCube(kind) || inputVec4s(kind) == 2) {  // the vector came back
        r.out.emplace_back(number(k), number(k + 1), number(k + 2), 0.0f);
        k += 3;
      }
      if (samplesCube(kind)) {  // the texel came back: face,i,j or none,,
        if (f[k] == "none") {
          if (!f[k + 1].empty() || !f[k + 2].empty())
            throw bad("'none' (no texel of the cube map) takes empty i and j");
          r.out.emplace_back(-1.0f);  // a value the cube map does not hold
        } else {
          auto index = [&](const std::string& s, int count) {
            char* stop = nullptr;
            const long i = std::strtol(s.c_str(), &stop, 10);
            if (s.empty() || stop != s.c_str() + s.size() || i < 0 || i >= count)
              throw bad(fmt::format("texel index {} is not in 0..{}", shown(s), count - 1));
            return int(i);
          };
          if (map) {
            r.out.emplace_back(float(index(f[k], layout.layers)),
                               float(index(f[k + 1], layout.width)),
                               float(index(f[k + 2], layout.height)), 1.0f);
          } else {
            const std::optional<Face> face = faceFromName(f[k]);
            if (!face) throw bad(fmt::format("{} is not a face (+X .. -Z) or none", shown(f[k])));
            r.out.push_back(
                encodeTexel(kind, {*face, index(f[k + 1], size), index(f[k + 2], size)}, size));
          }
        }
      }
    }
    r.lines.push_back(n);
  }
  if (!sawHeader) throw InputError(fmt::format("{}: no header line ('{}')", source, header));
  return r;
}

}  // namespace envmap::cli

#include "oracle_command.hpp"

#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "envmap/cube.hpp"
#include "envmap/reference.hpp"
#include "input.hpp"
#include "options.hpp"

namespace envmap::cli {
namespace {

struct Options {
  std::string input = "-";
  int size = 64;
};

std::string lookupCsv(const std::vector<InputRow>& rows, int size) {
  std::string out = "x,y,z,face,s,t,i,j,candidates\n";
  for (const InputRow& row : rows) {
    const glm::vec3 r(row.values[0], row.values[1], row.values[2]);
    const Face face = selectFace(r);
    const FaceCoord st = faceCoord(r, face);
    out += fmt::format("{},{},{},{},", r.x, r.y, r.z, faceName(face));
    if (isDefinedDirection(r)) {
      const Texel t = nearestTexel(r, size);
      out += fmt::format("{:.17g},{:.17g},{},{},{}\n", st.s, st.t, t.i, t.j, tiedFaces(r).str());
    } else {
      out += "nan,nan,,,undefined\n";  // the spec leaves this lookup undefined
    }
  }
  return out;
}

std::string reflectCsv(const std::vector<InputRow>& rows) {
  std::string out = "ix,iy,iz,nx,ny,nz,rx,ry,rz\n";
  for (const InputRow& row : rows) {
    const auto& v = row.values;
    const Vec3<double> R = reflect(Vec3<double>(v[0], v[1], v[2]), Vec3<double>(v[3], v[4], v[5]));
    out += fmt::format("{},{},{},{},{},{},{:.17g},{:.17g},{:.17g}\n", v[0], v[1], v[2], v[3], v[4],
                       v[5], R.x, R.y, R.z);
  }
  return out;
}

std::string refractCsv(const std::vector<InputRow>& rows) {
  std::string out = "ix,iy,iz,nx,ny,nz,eta,tx,ty,tz,k,tir\n";
  for (const InputRow& row : rows) {
    const auto& v = row.values;
    const Refraction<double> T =
        refract(Vec3<double>(v[0], v[1], v[2]), Vec3<double>(v[3], v[4], v[5]), double(v[6]));
    out += fmt::format("{},{},{},{},{},{},{},{:.17g},{:.17g},{:.17g},{:.17g},{}\n", v[0], v[1],
                       v[2], v[3], v[4], v[5], v[6], T.t.x, T.t.y, T.t.z, T.k, T.tir ? 1 : 0);
  }
  return out;
}

// Reads every row before printing anything, so a bad line leaves no partial CSV on stdout.
template <typename Format>
void addSub(CLI::App& oracle, const char* name, const char* help, int columns, Format format,
            const std::shared_ptr<Options>& opt) {
  CLI::App* sub = oracle.add_subcommand(name, help);
  sub->add_option("input", opt->input, "input file, or - for standard input")
      ->capture_default_str();
  if (std::string(name) == "lookup")
    sub->add_option("--size", opt->size, "face size N in texels (N x N)")
        ->check(wholeIn(1, 1 << 15))
        ->capture_default_str();
  sub->callback([opt, columns, format] {
    const std::string csv = format(readRowsFrom(opt->input, columns), opt->size);
    std::fwrite(csv.data(), 1, csv.size(), stdout);
  });
}

}  // namespace

void addOracleCommand(CLI::App& app) {
  CLI::App* oracle = app.add_subcommand(
      "oracle", "what the spec says: exact references for inputs given one per line");
  oracle->require_subcommand(1);
  auto opt = std::make_shared<Options>();
  addSub(
      *oracle, "lookup", "cube face, s, t, NEAREST texel and tied faces for lines 'x y z'", 3,
      [](const auto& rows, int size) { return lookupCsv(rows, size); }, opt);
  addSub(
      *oracle, "reflect", "reflect(I, N) in double for lines 'ix iy iz nx ny nz'", 6,
      [](const auto& rows, int) { return reflectCsv(rows); }, opt);
  addSub(
      *oracle, "refract", "refract(I, N, eta) in double for lines 'ix iy iz nx ny nz eta'", 7,
      [](const auto& rows, int) { return refractCsv(rows); }, opt);
}

}  // namespace envmap::cli

#include "probe_command.hpp"

#include "exits.hpp"

#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "envmap/driver.hpp"
#include "input.hpp"
#include "options.hpp"
#include "readbacks.hpp"

namespace envmap::cli {
namespace {

struct Options {
  std::string driver, probe, stage = "fragment", device, input = "-";
  int size = 64;
  bool nonSeamless = false;
  std::string method = "builtin";
  std::string format;  // rgba32f, or d32f for the compare probes
  std::string compare = "less-or-equal";
  int levels = 0, base = 0, max = 1000;  // mip: levels 0 is the full chain
  float minLod = -1000.0f, maxLod = 1000.0f;
  bool mipLinear = false;
  float lodBias = 0.0f;
  bool levelLinear = false;
  std::string wrap = "clamp-to-edge";
  std::string upload = "storage";
  std::string render = "per-face";
  int layers = 0;
  float arrayLayer = 0.0f;
};

// The probe's layout (probe.hpp) from the text columns: x y z | ix iy iz nx ny nz [eta] |
// x y z lod dPdx dPdy.
std::vector<glm::vec4> packInputs(const ProbeSetup& setup, const std::vector<InputRow>& rows) {
  std::vector<glm::vec4> in;
  for (const InputRow& row : rows) appendInputs(setup, row.values.data(), in);
  return in;
}

std::string texelColumns(const ProbeSetup& setup, const glm::vec4& v, int size) {
  if (const auto map = parameterizationOf(setup.method)) {  // layer,i,j of the map's image
    const std::optional<MapTexel> t = decodeMapTexel(v, mapLayout(*map, setup.faceSize));
    return t ? fmt::format("{},{},{}", t->layer, t->i, t->j) : "none,,";
  }
  const ProbeKind kind = setup.kind;
  const std::optional<Texel> t = decodeTexel(kind, canonicalTexel(v, setup.format), size);
  if (!t) return "none,,";  // not a value the cube map holds
  return fmt::format("{},{},{}", faceName(t->face), t->i, t->j);
}

void runProbe(const Options& opt) {
  const ProbeKind kind = *probeFromName(opt.probe);
  ProbeSetup setup{kind,
                   *stageFromName(opt.stage),
                   opt.size,
                   !opt.nonSeamless,
                   *methodFromName(opt.method),
                   opt.format.empty() ? defaultFormat(kind) : *formatFromName(opt.format),
                   {opt.levels ? opt.levels : fullChain(opt.size), opt.base, opt.max, opt.minLod,
                    opt.maxLod, opt.mipLinear, opt.lodBias, opt.levelLinear}};
  setup.wrap = *wrapFromName(opt.wrap);
  setup.upload = *uploadFromName(opt.upload);
  setup.render = *renderPathFromName(opt.render);
  setup.compare = *compareOpFromName(opt.compare);
  setup.cubeLayers = opt.layers;
  setup.arrayLayer = opt.arrayLayer;
  const std::vector<InputRow> rows = readRowsFrom(opt.input, textColumns(setup));
  DriverStart start = createDriver(opt.driver, {opt.device});
  if (!start.driver) throw NotSupported(fmt::format("driver {}: {}", opt.driver, start.reason));
  if (auto why = start.driver->unsupported(setup))
    throw NotSupported(
        fmt::format("driver {}: probe {} not supported: {}", opt.driver, opt.probe, *why));
  const std::vector<glm::vec4> in = packInputs(setup, rows);
  std::vector<glm::vec4> out(rows.size() * outputVec4s(kind));
  if (!rows.empty()) start.driver->run(setup, in, out);

  std::string csv = probeCsvHeader(setup) + "\n";
  const int size = cubeSize(kind, opt.size), per = outputVec4s(kind);
  for (size_t s = 0; s < rows.size(); ++s) {
    for (size_t c = 0; c < rows[s].values.size(); ++c)
      csv += fmt::format("{}{}", c ? "," : "", rows[s].values[c]);
    const glm::vec4& o = out[s * per];
    if (rawReadback(setup)) {  // the blend itself, the taps gathered, an array's texel
      for (int k = 0; k < per; ++k) {
        const glm::vec4& v = out[s * per + k];
        csv += fmt::format(",{:.9g},{:.9g},{:.9g},{:.9g}", v.x, v.y, v.z, v.w);
      }
      csv += "\n";
      continue;
    }
    if (kind != ProbeKind::Lookup && kind != ProbeKind::Faces)
      csv += fmt::format(",{:.9g},{:.9g},{:.9g}", o.x, o.y, o.z);
    if (samplesCube(kind)) csv += "," + texelColumns(setup, out[s * per + per - 1], size);
    csv += "\n";
  }
  std::fwrite(csv.data(), 1, csv.size(), stdout);
}

}  // namespace

void addProbeCommand(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "probe", "what a driver returns: run one probe on inputs given one per line");
  sub->add_option("--driver", opt->driver, driverHelp("the driver to ask"))
      ->required()
      ->check(driverNameCheck());
  sub->add_option("--probe", opt->probe, "probe kind")
      ->required()
      ->check(CLI::IsMember(probeNames()));
  sub->add_option("--stage", opt->stage, "shader stage")
      ->check(CLI::IsMember(stageNames()))
      ->capture_default_str();
  sub->add_option("--size", opt->size, "cube face size N (N x N); faces is always 1x1")
      ->check(wholeIn(1, 1 << 14))
      ->capture_default_str();
  sub->add_option("--method", opt->method, "how the shader writes the operation (probe.hpp)")
      ->check(CLI::IsMember(methodNames()))
      ->capture_default_str();
  sub->add_option("--format", opt->format,
                  "lookup: the cube's texel format (its ids as the format holds them); compare: "
                  "its depth format (default rgba32f; d32f for compare)")
      ->check(CLI::IsMember(formatNames()));
  sub->add_option(
         "--compare", opt->compare,
         "compare probes: the compare function (GL TEXTURE_COMPARE_FUNC, Vulkan compareOp)")
      ->check(CLI::IsMember(compareOpNames()))
      ->capture_default_str();
  sub->add_flag("--non-seamless", opt->nonSeamless,
                "each face alone: its edge texels clamped, or wrapped by --wrap, instead of "
                "filtering across edges");
  sub->add_option("--levels", opt->levels, "mip: the levels made (0: the full chain)")
      ->check(wholeIn(0, 15));
  sub->add_option("--base-level", opt->base, "mip: the first level the sampler sees")
      ->check(wholeIn(0, 14));
  sub->add_option("--max-level", opt->max, "mip: the last level the sampler may see")
      ->check(wholeIn(0, 1000));
  sub->add_option("--min-lod", opt->minLod, "mip: lambda's lower clamp");
  sub->add_option("--max-lod", opt->maxLod, "mip: lambda's upper clamp");
  sub->add_option("--lod-bias", opt->lodBias,
                  "mip: the sampler's LOD bias (GL TEXTURE_LOD_BIAS, Vulkan mipLodBias)");
  sub->add_option("--upload", opt->upload,
                  "how the plain cube's texels get in: storage (TexStorage + TexSubImage; Vulkan "
                  "one copy a level), per-face (TexImage2D; Vulkan a copy a face), pixel-buffer "
                  "(GL), all-faces (GL 4.5 TextureSubImage3D)")
      ->check(CLI::IsMember(uploadNames()))
      ->capture_default_str();
  sub->add_option("--render", opt->render,
                  "render: how the cube is drawn through the six cameras: per-face (a framebuffer "
                  "a face), layered (GL gl_Layer), copy (a 2D image copied into each face)")
      ->check(CLI::IsMember(renderPathNames()))
      ->capture_default_str();
  sub->add_option("--wrap", opt->wrap, "the cube sampler's wrap mode (seamless cubes ignore it)")
      ->check(CLI::IsMember(wrapNames()))
      ->capture_default_str();
  sub->add_option("--layers", opt->layers,
                  "a cube map array of this many cubes (samplerCubeArray): lookup, linear and "
                  "gather take each line's layer coordinate after x y z; the compare and mip "
                  "probes --array-layer")
      ->check(wholeIn(0, 2048));
  sub->add_option(
      "--array-layer", opt->arrayLayer,
      "with --layers, the compare and mip probes: the layer coordinate of every lookup");
  sub->add_flag(
      "--level-linear", opt->levelLinear,
      "mip: LINEAR within each level (LINEAR_MIPMAP_NEAREST, or _LINEAR with --mip-linear)");
  sub->add_flag("--mip-linear", opt->mipLinear,
                "mip: blend the two nearest levels (NEAREST_MIPMAP_LINEAR)");
  sub->add_option(
      "--device", opt->device,
      "with --driver vulkan: the device named so (e.g. swiftshader) or whose name contains this");
  sub->add_option("input", opt->input,
                  "input file, or - for standard input; lines 'x y z' for lookup and faces, "
                  "'ix iy iz nx ny nz' for reflect, plus ' eta' for refract; 'x y z lod dPdx "
                  "dPdy' (10 numbers) for mip; 'x y z ref' for compare; 'x y z layer' for a cube "
                  "map array's lookup, linear and gather")
      ->capture_default_str();
  sub->callback([opt] { runProbe(*opt); });
}

}  // namespace envmap::cli

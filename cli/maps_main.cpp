// envmap-conform-maps: the map files' program, run by `envmap-conform map` (map_command.hpp),
// the one program of the suite that loads OpenImageIO besides the report renderer.
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "exits.hpp"
#include "map_check.hpp"
#include "map_content.hpp"
#include "map_file.hpp"
#include "options.hpp"

namespace envmap::cli {
namespace {

struct Options {
  std::string layout = "cross-h", path, content = "orientation";
  int size = 64, faceSize = 0;
  size_t lookups = 20000;
};

void make(const Options& o) {
  try {
    const PictureLayout layout = *layoutFromName(o.layout);
    const MapContent content = *contentFromName(o.content);
    // The orientation map labelled where its labels can be checked (map_check.hpp); a path
    // without a map format is writeMap's to refuse.
    const std::optional<MapFormat> format = mapFormatOf(o.path);
    const MapPaint paint = content == MapContent::Orientation && format
                               ? orientationPaint(*format, o.size)
                               : mapContent(content);
    const std::vector<std::string> notes = writeMap(o.path, layout, o.size, paint);
    fmt::print("wrote {}: the {} map, {}, faces of {}\n", o.path, o.content, o.layout, o.size);
    for (const std::string& n : notes) fmt::print("converted: {}\n", n);
  } catch (const MapFileError& e) {
    throw InputError(e.what());
  }
}

void check(const Options& o, bool layoutGiven) {
  LoadedMap map;
  try {
    map = loadMap(o.path, layoutGiven ? layoutFromName(o.layout) : std::nullopt, o.faceSize);
  } catch (const MapFileError& e) {
    throw InputError(e.what());
  }
  fmt::print("{}: {} {}, {} x {}{}\n", o.path, mapFormatName(map.format), layoutName(map.layout),
             map.pictureWidth, map.pictureHeight,
             map.layout == PictureLayout::Faces ? " each" : "");
  for (const std::string& c : map.conversions) fmt::print("converted: {}\n", c);
  const MapCheck c = checkOrientation(map, o.lookups);
  fmt::print("{}\n", c.summary());
  if (!c.pass()) throw RunFailed(1);
}

// The map as envmap-conform's scene reads it (cube_picture.hpp's stream), to stdout; what was
// converted to stderr, a line each.
void dump(const Options& o, bool layoutGiven) {
  if (isatty(fileno(stdout))) throw InputError("dump writes binary texels: pipe its output");
  LoadedMap map;
  try {
    map = loadMap(o.path, layoutGiven ? layoutFromName(o.layout) : std::nullopt, o.faceSize);
  } catch (const MapFileError& e) {
    throw InputError(e.what());
  }
  for (const std::string& c : map.conversions) fmt::print(stderr, "converted: {}\n", c);
  writeCubeStream(stdout, map.cube, std::string(mapFormatName(map.format)),
                  std::string(layoutName(map.layout)));
  if (std::fflush(stdout) != 0) throw InputError("dump: cannot write its output");
}

}  // namespace

void addMapCommands(CLI::App* map) {
  map->require_subcommand(1);
  auto o = std::make_shared<Options>();

  CLI::App* mk = map->add_subcommand(
      "make", "write a map the suite paints (the orientation map, a sky, a studio) in a layout");
  mk->add_option("--content", o->content,
                 "what it shows: orientation (each direction d as (d/|d| + 1)/2, what check "
                 "reads), sky (an analytic clear sky and sun), studio (sharp bright windows)")
      ->check(CLI::IsMember(contentNames()))
      ->capture_default_str();
  mk->add_option("--layout", o->layout, "the layout: " + layoutNames())
      ->check(layoutCheck())
      ->capture_default_str();
  mk->add_option("--size", o->size, "the faces' size n (latlong: 2n x n)")
      ->check(wholeIn(1, kMaxMapFace))
      ->capture_default_str();
  mk->add_option("--out", o->path,
                 "the file: .exr, .hdr, .png, .jpg; the faces layout's six name {face}")
      ->required();
  mk->callback([o] { make(*o); });

  CLI::App* ck = map->add_subcommand(
      "check", "read an orientation map and check that every face lands right (exit 1 if not)");
  ck->add_option("file", o->path, "the map (the faces layout: a path with {face})")->required();
  CLI::Option* layout = ck->add_option(
      "--layout", o->layout,
      "the layout (default: the file's envmap attribute, {face} in the path, or its shape)");
  layout->check(layoutCheck());
  ck->add_option("--face-size", o->faceSize, "the cube's faces when read (0: the layout's own)")
      ->check(wholeIn(0, kMaxMapFace))
      ->capture_default_str();
  ck->add_option("--lookups", o->lookups, "directions looked up through the face table")
      ->check(wholeIn(1, 100000000))
      ->capture_default_str();
  ck->callback([o, layout] { check(*o, layout->count() > 0); });

  // What `envmap-conform scene --map` runs to read a map without loading OpenImageIO itself.
  CLI::App* du = map->add_subcommand(
      "dump", "write a map's cube as the scene reads it (binary, to a pipe): envmap-conform's own");
  du->group("");  // not for users: no help entry
  du->add_option("file", o->path, "the map")->required();
  CLI::Option* duLayout = du->add_option("--layout", o->layout, "the layout");
  duLayout->check(layoutCheck());
  du->add_option("--face-size", o->faceSize, "the cube's faces (0: the layout's own)")
      ->check(wholeIn(0, kMaxMapFace));
  du->callback([o, duLayout] { dump(*o, duLayout->count() > 0); });
}

}  // namespace envmap::cli

int main(int argc, char** argv) {
  CLI::App app{
      "envmap-conform map: environment-map files: the suite's orientation maps, and "
      "the check of one read back"};
  app.name("envmap-conform map");
  envmap::cli::addMapCommands(&app);
  return envmap::cli::runMain(app, argc, argv, "map ", {"make", "check", "dump"});
}

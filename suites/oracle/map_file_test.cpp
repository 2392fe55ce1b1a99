// Map files (map_file.hpp, map_check.hpp): the orientation map written in every layout and
// format and read back onto the right faces the right way up; planted layout faults caught and
// named; bad files refused in one line.
#include <cmath>

#include <filesystem>
#include <fstream>
#include <string>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>

#include "cli_run.hpp"
#include "map_check.hpp"
#include "map_content.hpp"
#include "map_file.hpp"

namespace envmap {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::runCli;

constexpr std::array<std::string_view, kMapFormatCount> kExtensions = {".exr", ".hdr", ".png",
                                                                       ".jpg"};

std::string mapPath(const fs::path& dir, PictureLayout l, MapFormat f) {
  const std::string stem = std::string(layoutName(l)) +
                           (l == PictureLayout::Faces ? "-" + std::string(kFacePlaceholder) : "");
  return (dir / (stem + std::string(kExtensions[int(f)]))).string();
}

struct RoundTrip {
  PictureLayout layout;
  MapFormat format;
};
std::string roundTripName(const testing::TestParamInfo<RoundTrip>& info) {
  std::string s = std::string(layoutName(info.param.layout)) + "_" +
                  std::string(mapFormatName(info.param.format));
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}
std::vector<RoundTrip> allRoundTrips() {
  std::vector<RoundTrip> v;
  for (int l = 0; l < kPictureLayoutCount; ++l)
    for (int f = 0; f < kMapFormatCount; ++f) v.push_back({PictureLayout(l), MapFormat(f)});
  return v;
}

class MapRoundTrip : public testing::TestWithParam<RoundTrip> {};

// Written by the suite, read back: every texel within its format's and layout's precision of
// the direction through its centre, and every lookup through the face table on the right texel.
TEST_P(MapRoundTrip, LandsOnTheRightFacesTheRightWayUp) {
  const fs::path dir = test::freshDir("map_round_trip");
  fs::create_directories(dir);
  for (int n : {8, 48, 64}) {
    const std::string path = mapPath(dir, GetParam().layout, GetParam().format);
    writeMap(path, GetParam().layout, n, orientationPaint(GetParam().format, n));
    const LoadedMap map = loadMap(path);
    EXPECT_EQ(map.layout, GetParam().layout);
    EXPECT_EQ(map.format, GetParam().format);
    EXPECT_EQ(map.cube.size, GetParam().layout == PictureLayout::LatLong ? n / 2 : n);
    const MapCheck c = checkOrientation(map, 5000);
    EXPECT_TRUE(c.pass()) << c.summary();
    EXPECT_EQ(c.texels + c.labelEdges, 6u * map.cube.size * map.cube.size);
    EXPECT_EQ(c.lookups + c.lookupLabelEdges, 5000u);
    // Labelled from 32 pixels a face but in JPEG; their texels judged, those at an edge not
    // where the layout resamples (and none where it holds the texels).
    const bool labels = orientationLabelled(GetParam().format, n);
    if (!labels) {
      EXPECT_EQ(c.labelTexels + c.labelEdges + c.lookupLabelEdges, 0u);
    }
    if (labels && holdsTexels(GetParam().layout)) {
      EXPECT_GT(c.labelTexels, 0u) << c.summary();
      EXPECT_EQ(c.labelEdges, 0u) << c.summary();
    }
    if (labels) {
      EXPECT_GT(c.texels, 4u * map.cube.size * map.cube.size) << c.summary();
    }
    // 8-bit formats say that they were read as codes.
    const bool codes = GetParam().format == MapFormat::Png || GetParam().format == MapFormat::Jpeg;
    EXPECT_EQ(map.conversions.size(), codes ? 1u : 0u);
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(EveryLayoutAndFormat, MapRoundTrip, testing::ValuesIn(allRoundTrips()),
                         roundTripName);

// The face a direction is on, and its (sc, tc) there with |ma| = 1.
struct OnFace {
  Face face;
  double sc, tc;
};
OnFace onFace(const glm::dvec3& d) {
  const Face f = selectFace(glm::vec3(d));
  const FaceCoord st = faceCoord(glm::vec3(d), f);
  return {f, 2.0 * st.s - 1.0, 2.0 * st.t - 1.0};
}

struct Fault {
  const char* name;
  PictureLayout layout;
  MapFormat format;
  MapPaint paint;       // what the faulty writer paints where the direction d belongs
  const char* finding;  // what the check must say ("" where the faces are right but shifted)
};

std::vector<Fault> faults() {
  const auto mirrored = [](const glm::dvec3& d) {  // +X's picture mirrored left to right
    const OnFace o = onFace(d);
    return orientationColour(o.face == Face::PosX ? directionOnFace(o.face, -o.sc, o.tc) : d);
  };
  const auto swapped = [](const glm::dvec3& d) {  // +Y and -Y in each other's place
    const OnFace o = onFace(d);
    const Face g = o.face == Face::PosY ? Face::NegY : o.face == Face::NegY ? Face::PosY : o.face;
    return orientationColour(directionOnFace(g, o.sc, o.tc));
  };
  const auto turned = [](const glm::dvec3& d) {  // -Z turned 180 degrees
    const OnFace o = onFace(d);
    return orientationColour(o.face == Face::NegZ ? directionOnFace(o.face, -o.sc, -o.tc) : d);
  };
  const auto halfTexel = [](const glm::dvec3& d) {  // every face half a texel (n = 32) along s
    const OnFace o = onFace(d);
    return orientationColour(directionOnFace(o.face, o.sc + 1.0 / 32, o.tc));
  };
  const auto texelCentred = [](const glm::dvec3& d) {
    // OpenEXR's cube painted at GL's texel centres (i + 1/2) / n instead of its edge-sampled
    // 2p / (n - 1) - 1: the face coordinates shrink by (n - 1) / n, n = 32.
    const OnFace o = onFace(d);
    const double k = 31.0 / 32.0;
    return orientationColour(directionOnFace(o.face, k * o.sc, k * o.tc));
  };
  const auto labelUpsideDown = [](const glm::dvec3& d) {  // each label turned 180 degrees
    const OnFace o = onFace(d);
    return orientationColour(inFaceLabel(directionOnFace(o.face, -o.sc, -o.tc)) ? -d : d);
  };
  const auto longitudeMirrored = [](const glm::dvec3& d) {  // longitude running the other way
    return orientationColour(glm::dvec3(-d.x, d.y, d.z));
  };
  return {
      {"mirrored face", PictureLayout::CrossH, MapFormat::Png, mirrored,
       "+X holds its own picture, mirrored left to right"},
      {"swapped pair", PictureLayout::CrossV, MapFormat::Exr, swapped, "+Y holds -Y's picture"},
      {"turned face", PictureLayout::CrossV, MapFormat::Hdr, turned,
       "-Z holds its own picture, turned 180 degrees"},
      {"swapped six files", PictureLayout::Faces, MapFormat::Jpeg, swapped,
       "-Y holds +Y's picture"},
      {"half-texel shift", PictureLayout::CrossH, MapFormat::Exr, halfTexel, ""},
      {"labels upside down", PictureLayout::CrossH, MapFormat::Png, labelUpsideDown, ""},
      {"no labels", PictureLayout::Faces, MapFormat::Exr, orientationColour, ""},
      {"exr-cube at texel centres", PictureLayout::ExrCube, MapFormat::Exr, texelCentred, ""},
      {"exr-cube at texel centres, 8-bit", PictureLayout::ExrCube, MapFormat::Png, texelCentred,
       ""},
      {"latlong mirrored", PictureLayout::LatLong, MapFormat::Hdr, longitudeMirrored,
       "+X holds -X's picture, mirrored left to right"},
  };
}

TEST(MapFaults, EachPlantedFaultFailsAndIsNamed) {
  const fs::path dir = test::freshDir("map_faults");
  fs::create_directories(dir);
  for (const Fault& f : faults()) {
    SCOPED_TRACE(f.name);
    const std::string path = mapPath(dir, f.layout, f.format);
    writeMap(path, f.layout, f.layout == PictureLayout::LatLong ? 64 : 32, f.paint);
    const MapCheck c = checkOrientation(loadMap(path), 5000);
    EXPECT_FALSE(c.pass()) << c.summary();
    EXPECT_NE(c.summary().find(f.finding), std::string::npos) << c.summary();
  }
  fs::remove_all(dir);
}

// The bound of an 8-bit JPEG (PicturePrecision): the suite's writer on its own pictures.
TEST(MapFaults, JpegStaysWithinItsStatedChannelError) {
  const fs::path dir = test::freshDir("map_jpeg");
  fs::create_directories(dir);
  double worst = 0.0;
  for (int n : {8, 16, 32, 64, 128})
    for (PictureLayout l : {PictureLayout::CrossH}) {  // texels as they are: their exact colour
      const std::string path = mapPath(dir, l, MapFormat::Jpeg);
      writeMap(path, l, n, orientationColour);
      const LoadedMap map = loadMap(path);
      for (int f = 0; f < kFaceCount; ++f)
        for (int j = 0; j < map.cube.size; ++j)
          for (int i = 0; i < map.cube.size; ++i) {
            const Texel t{Face(f), i, j};
            const glm::vec3 e =
                glm::abs(glm::vec3(map.cube.at(t)) - orientationColour(texelCentreDirection(t, n)));
            worst = std::max<double>(worst, std::max({e.x, e.y, e.z}));
          }
    }
  EXPECT_LE(worst, PicturePrecision::of(MapFormat::Jpeg).channel);
  EXPECT_GT(worst, PicturePrecision::of(MapFormat::Png).channel);  // JPEG is lossy, as stated
  fs::remove_all(dir);
}

// The generated sky and studio keep their high dynamic range in EXR and HDR, and say what an
// 8-bit format clipped.
TEST(MapContent, SkyAndStudioKeepTheirRangeOrSayWhatWasClipped) {
  const fs::path dir = test::freshDir("map_content");
  fs::create_directories(dir);
  const glm::dvec3 sun(std::cos(35.0 * M_PI / 180) * std::sin(-30.0 * M_PI / 180),
                       std::sin(35.0 * M_PI / 180),
                       std::cos(35.0 * M_PI / 180) * std::cos(-30.0 * M_PI / 180));
  const std::string exr = (dir / "sky.exr").string();
  EXPECT_TRUE(writeMap(exr, PictureLayout::CrossH, 256, mapContent(MapContent::Sky)).empty());
  const LoadedMap sky = loadMap(exr);
  EXPECT_EQ(sky.cube.at(nearestTexel(glm::vec3(sun), 256)),
            glm::vec4(2000.0f, 2000.0f, 2000.0f, 1.0f));
  // The ground, 0.12 rounded to half float.
  EXPECT_EQ(sky.cube.at(nearestTexel(glm::vec3(0, -1, 0), 256)).r,
            glm::unpackHalf1x16(glm::packHalf1x16(0.12f)));
  const std::vector<std::string> png = writeMap(
      (dir / "studio.png").string(), PictureLayout::CrossH, 32, mapContent(MapContent::Studio));
  ASSERT_EQ(png.size(), 1u);
  EXPECT_NE(png[0].find("channel values above 1 clipped to 1 (png holds codes of 0 .. 1)"),
            std::string::npos)
      << png[0];
  const std::string hdr = (dir / "studio.hdr").string();
  EXPECT_TRUE(writeMap(hdr, PictureLayout::LatLong, 64, mapContent(MapContent::Studio)).empty());
  const LoadedMap studio = loadMap(hdr);  // the ceiling panel, 60, straight up
  EXPECT_NEAR(studio.cube.at(nearestTexel(glm::vec3(0, 1, 0), studio.cube.size)).g, 60.0f, 0.5f);
  for (int c = 0; c < kMapContentCount; ++c)
    EXPECT_EQ(contentFromName(contentName(MapContent(c))), MapContent(c));
  fs::remove_all(dir);
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Bad files: one line that names the file and the problem.
TEST(MapFiles, BadFilesAreRefusedInOneLineNamingTheFile) {
  const fs::path dir = test::freshDir("map_bad");
  fs::create_directories(dir);
  // `named`: the file the message must start with (the bad face of six; else `path`).
  auto refused = [](const std::string& path, const std::string& problem,
                    std::optional<PictureLayout> layout = std::nullopt, int faceSize = 0,
                    std::string named = "") {
    if (named.empty()) named = path;
    try {
      loadMap(path, layout, faceSize);
      ADD_FAILURE() << path << " was read";
    } catch (const MapFileError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_EQ(m.rfind(named, 0), 0u) << m;
      EXPECT_NE(m.find(problem), std::string::npos) << m;
    }
  };
  refused((dir / "missing.png").string(), "no such file");
  writeText(dir / "text.png", "not a picture\n");
  refused((dir / "text.png").string(), "not a picture OpenImageIO can read");
  writeText(dir / "notes.txt", "x");
  refused((dir / "notes.txt").string(), "not a map file");
  // Truncated: the first half of a good picture.
  for (std::string ext : {".png", ".exr", ".jpg", ".hdr"}) {
    const fs::path good = dir / ("good" + ext), cut = dir / ("cut" + ext);
    writeMap(good.string(), PictureLayout::CrossH, 32, orientationColour);
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    writeText(cut, bytes.substr(0, bytes.size() / 2));
    refused(cut.string(), "cannot be read whole (");
  }
  // A shape no layout has, a cross of the wrong shape, faces not square or not alike.
  writeMap((dir / "ll.png").string(), PictureLayout::LatLong, 20, orientationColour);  // 40 x 20
  refused((dir / "ll.png").string(), "is 40 x 20: a horizontal cross is 4n x 3n",
          PictureLayout::CrossH);
  {
    auto out = OIIO::ImageOutput::create((dir / "odd.png").string());
    OIIO::ImageSpec spec(100, 70, 3, OIIO::TypeDesc::UINT8);
    std::vector<unsigned char> px(100 * 70 * 3, 128);
    ASSERT_TRUE(out->open((dir / "odd.png").string(), spec) &&
                out->write_image(OIIO::TypeDesc::UINT8, px.data()) && out->close());
  }
  refused((dir / "odd.png").string(), "is 100 x 70: no layout has that shape");
  const std::string faces = (dir / "f-{face}.png").string();
  writeMap(faces, PictureLayout::Faces, 16, orientationColour);
  fs::copy_file(dir / "odd.png", dir / "f-nz.png", fs::copy_options::overwrite_existing);
  refused(faces, "is 100 x 70: a face is square", std::nullopt, 0,
          facePicturePath(faces, Face::NegZ));
  writeMap((dir / "g-{face}.png").string(), PictureLayout::Faces, 16, orientationColour);
  writeMap((dir / "h-{face}.png").string(), PictureLayout::Faces, 8, orientationColour);
  fs::copy_file(dir / "h-py.png", dir / "g-py.png", fs::copy_options::overwrite_existing);
  refused((dir / "g-{face}.png").string(), "the six faces differ in size", std::nullopt, 0,
          (dir / "g-py.png").string());
  fs::remove(dir / "h-pz.png");
  refused((dir / "h-{face}.png").string(), "no such file", std::nullopt, 0,
          (dir / "h-pz.png").string());
  // A file whose own envmap attribute says another layout than the one asked for.
  writeMap((dir / "ll.exr").string(), PictureLayout::LatLong, 16, orientationColour);
  refused((dir / "ll.exr").string(), "its envmap attribute says latlong, not exr-cube",
          PictureLayout::ExrCube);
  refused((dir / "good.png").string(), "holds its faces of 32 as they are, not faces of 16",
          std::nullopt, 16);
  // Huge: a PNG whose header says 100000 x 100000 (its CRC made right), refused before reading.
  {
    std::ifstream in(dir / "good.png", std::ios::binary);
    std::string png((std::istreambuf_iterator<char>(in)), {});
    ASSERT_EQ(png.substr(12, 4), "IHDR");
    for (int k : {16, 20}) {  // width, height: big-endian
      const uint32_t v = 100000;
      for (int b = 0; b < 4; ++b) png[k + b] = char((v >> (24 - 8 * b)) & 0xff);
    }
    uint32_t crc = 0xffffffffu;  // PNG's CRC-32 (ISO 3309) over the chunk type and data
    for (int k = 12; k < 12 + 4 + 13; ++k) {
      crc ^= uint8_t(png[k]);
      for (int b = 0; b < 8; ++b) crc = crc & 1 ? 0xedb88320u ^ (crc >> 1) : crc >> 1;
    }
    crc ^= 0xffffffffu;
    for (int b = 0; b < 4; ++b) png[29 + b] = char((crc >> (24 - 8 * b)) & 0xff);
    writeText(dir / "huge.png", png);
  }
  refused((dir / "huge.png").string(), "is 100000 x 100000: more pixels than a map of 4096");
  fs::remove_all(dir);
}

TEST(MapFiles, WritingIsWholeOrNothing) {
  const fs::path dir = test::freshDir("map_write");
  fs::create_directories(dir);
  EXPECT_THROW(writeMap((dir / "x.tif").string(), PictureLayout::CrossH, 8, orientationColour),
               MapFileError);
  EXPECT_THROW(writeMap((dir / "x.png").string(), PictureLayout::Faces, 8, orientationColour),
               MapFileError);  // six files need {face}
  EXPECT_THROW(
      writeMap((dir / "no" / "x-{face}.png").string(), PictureLayout::Faces, 8, orientationColour),
      MapFileError);
  EXPECT_TRUE(fs::is_empty(dir));  // nothing half-written, no part files left
  fs::remove_all(dir);
}

TEST(MapCli, MakeThenCheckAndBadInput) {
  const fs::path dir = test::freshDir("map_cli");
  fs::create_directories(dir);
  const std::string sky = (dir / "sky.exr").string();
  CliRun r = runCli("map make --layout latlong --size 32 --out '" + sky + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  r = runCli("map check '" + sky + "'");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("exr latlong, 64 x 32\nPASS: faces of 16"), std::string::npos) << r.out;
  // A planted fault: exit 1 and the finding.
  writeMap((dir / "bad.png").string(), PictureLayout::CrossH, 16, [](const glm::dvec3& d) {
    return orientationColour(glm::dvec3(d.x, -d.y, d.z));  // upside down
  });
  r = runCli("map check '" + (dir / "bad.png").string() + "'");
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("converted: 8-bit unsigned codes read as code / 255"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("FAIL: faces of 16"), std::string::npos) << r.out;
  // Bad input: one line, exit 2, nothing written.
  r = runCli("map check '" + (dir / "none.png").string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "envmap-conform: error: " + (dir / "none.png").string() + ": no such file\n");
  r = runCli("map make --layout cross --out x.png");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown layout 'cross'"), std::string::npos) << r.err;
  r = runCli("map make --size 0 --out '" + (dir / "z.png").string() + "'");
  EXPECT_EQ(r.status, 2) << r.err;
  r = runCli("map make --out '" + (dir / "none" / "z.png").string() + "'");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "z.png"));
  EXPECT_FALSE(fs::exists(dir / "none"));
  fs::remove_all(dir);
}

// scene --map: the map read by the maps program, drawn with its colours by a real driver and
// judged in colour beside the angle; bad input refused before anything is written.
TEST(MapCli, SceneOnAUserMapReportsColourErrorAndTheCheapestForAColourBudget) {
  const fs::path dir = test::freshDir("map_scene");
  fs::create_directories(dir);
  const std::string sky = (dir / "sky.exr").string();
  ASSERT_EQ(writeMap(sky, PictureLayout::LatLong, 32, mapContent(MapContent::Sky)).size(), 0u);
  const fs::path out = dir / "out";
  CliRun r =
      runCli("scene --map '" + sky + "' --driver gl-egl --levels 1 --sizes 8,16 " +
             "--shading per-fragment --filters nearest,linear,trilinear --repeats 1 " +
             "--width 48 " + "--height 48 --budget 'p99<=30de' --out '" + out.string() + "'");
  if (r.status == 3) GTEST_SKIP() << "gl-egl is not offered here: " << r.err;
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("map " + sky + ": exr latlong, faces of 16, high dynamic range"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("colour dE00 p99"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cheapest mirror setup meeting p99<=30de: "), std::string::npos) << r.out;
  const nlohmann::json j = test::readJson(out / "results.json");
  EXPECT_EQ(j["options"]["scene_map"], sky);
  size_t coloured = 0;
  for (const auto& s : j["scenes"]) {
    ASSERT_TRUE(s.contains("p99_colour_de")) << s["label"];
    EXPECT_GT(s["colour_scored"].get<uint64_t>(), 100u) << s["label"];
    EXPECT_GE(s["max_colour_de"].get<double>(), s["p99_colour_de"].get<double>());
    coloured += s["images"].get<std::string>().empty() ? 0 : 1;
  }
  // sizes x formats (rgba8, rgb10a2, rgba16f) x filters: the chains' colour frames drawn too.
  EXPECT_EQ(j["scenes"].size(), 2u * 3 * 3);
  EXPECT_GT(coloured, 0u);
  for (const auto& s : j["scenes"])
    if (!s["images"].get<std::string>().empty()) {
      EXPECT_TRUE(fs::exists(out / (s["images"].get<std::string>() + "-colour.ppm")));
    }

  // Bad input: one line naming the problem, exit 2, no output folder.
  const fs::path none = dir / "none";
  for (const std::string& bad :
       {"--map '" + (dir / "missing.exr").string() + "'", std::string("--budget 'p99<=1de'"),
        "--map '" + sky + "' --map-layout cross", "--map '" + sky + "' --map-layout cross-h"}) {
    r = runCli("scene " + bad + " --driver gl-egl --out '" + none.string() + "'");
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(none)) << bad;
  }
  EXPECT_NE(
      runCli("scene --map '" + (dir / "missing.exr").string() + "' --out '" + none.string() + "'")
          .err.find("--map: " + (dir / "missing.exr").string() + ": no such file"),
      std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace envmap

// Hostile input, table-driven: every bad option, file and results field gives one short line on
// stderr naming the input and the problem, exit status 2 (1 where a run is refused), and
// nothing new in or beside --out (hostile_files_test.cpp: files; signals_test.cpp: signals).
#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "report/hostile.hpp"

namespace envmap {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace test;

// A row's stdin: a function where the text is big (hundreds of MB), so that the table costs
// nothing until that row runs (every test process builds the whole table).
struct Text {
  std::function<std::string()> make;
  Text(std::string s = "") : make([s = std::move(s)] { return s; }) {}
  Text(const char* s) : Text(std::string(s)) {}
  template <class F, class = std::enable_if_t<std::is_invocable_r_v<std::string, F>>>
  Text(F f) : make(std::move(f)) {}
};

struct BadInput {
  std::string name;
  std::function<std::string()> args;  // the command line, made when the test runs
  std::string says;                   // a part of the one-line error
  int status = 2;
  Text stdinText = "";
  std::string env = "";
};

// ctest's names show the row's name, not the struct's bytes.
void PrintTo(const BadInput& b, std::ostream* os) {
  *os << b.name;
}

// The seeds the hostile tests alter, made afresh; ctest runs this before them (the fixture
// hostile_seeds in suites/CMakeLists.txt), so each test process reads them instead of making them.
TEST(HostileSeeds, ARealRunAndASceneStudy) {
  fs::remove_all(seedsDir() / "good");
  fs::remove_all(seedsDir() / "scene-good");
  makeSeeds(seedsDir());
}

class Hostile : public testing::TestWithParam<BadInput> {};

TEST_P(Hostile, OneLineNamingTheProblemAndNothingWritten) {
  const BadInput& b = GetParam();
  const fs::path out = dir() / ("out-" + b.name);
  std::string args = b.args();
  for (size_t at; (at = args.find("OUT")) != std::string::npos;) args.replace(at, 3, out.string());
  const test::CliRun r = runCli(args, b.stdinText.make(), b.env);
  EXPECT_EQ(r.status, b.status) << args << "\n" << r.out << r.err;
  EXPECT_NE(r.err.find(b.says), std::string::npos) << args << "\nstderr: " << r.err;
  const size_t errors = std::count(r.err.begin(), r.err.end(), '\n');
  EXPECT_LE(errors, 1u) << "one line: " << r.err;
  EXPECT_LT(r.err.size(), 400u) << "bounded: " << r.err.substr(0, 400);
  for (char c : r.err) EXPECT_TRUE(c == '\n' || (unsigned char)c >= 0x20) << "raw control byte";
  EXPECT_FALSE(fs::exists(out)) << "nothing written to --out";
  for (const auto& e : fs::directory_iterator(dir()))
    EXPECT_EQ(e.path().filename().string().rfind(".baseline-run", 0), std::string::npos)
        << "left behind: " << e.path();
}

const std::vector<BadInput> kBad = {
    // Results files are input: every field checked.
    {"heat-class",
     [] {
       return fmt::format("merge --out OUT {}", writeResults("heat-class", [](json& r) {
                            r["cases"][0]["heat"] = json::parse("[[3,0,0,0,1]]");
                          }));
     },
     "'heat class' is 3, more than 2"},
    {"heat-face",
     [] {
       return fmt::format("merge --out OUT {}", writeResults("heat-face", [](json& r) {
                            r["cases"][0]["heat"] = json::parse("[[0,1000000,0,0,1]]");
                          }));
     },
     "'heat face' is 1000000, more than 5"},
    {"heat-short",
     [] {
       return fmt::format("merge --out OUT {}", writeResults("heat-short", [](json& r) {
                            r["cases"][0]["heat"] = json::parse("[[0]]");
                          }));
     },
     "a 'heat' entry is not [class, face, t bin, s bin, n]"},
    {"samples-1e30",
     [] {
       return fmt::format("merge --out OUT {}", writeResults("samples", [](json& r) {
                            r["cases"][0]["samples"] = 1e30;
                          }));
     },
     "'samples' is 1e+30, not a whole number"},
    {"histogram-length",
     [] {
       return fmt::format("merge --out OUT {}", writeResults("hist", [](json& r) {
                            r["cases"][0]["histograms"]["ulps"] = json::array({1, 2});
                          }));
     },
     "'ulps' has 2 entries"},
    {"record-from-bad",
     [] {
       return fmt::format(
           "baseline record --driver gl-osmesa --from {} --out OUT",
           writeResults("rec", [](json& r) { r["cases"][1]["counts"]["exact"] = -1; }));
     },
     "cases[1]: 'exact' is -1"},
    {"comparisons-x",
     [] {
       return fmt::format("compare --baseline {} {}",
                          (fs::path(ENVMAP_GOLDENS) / "gl-osmesa.json").string(),
                          writeResults("cmp", [](json& r) { r["comparisons"] = "x"; }));
     },
     "'comparisons' is not an array"},
    {"results-folder", [] { return fmt::format("merge --out OUT {}", quoted(dir())); },
     "is a directory"},
    // Baselines too.
    {"baseline-negative",
     [] {
       return compareWithAltered(
           "neg", [](json& b) { b["cases"][0]["alternatives"] = json::array({-1}); });
     },
     "alternative -1 is not a sample index"},
    {"baseline-probe",
     [] {
       return compareWithAltered("base-probe", [](json& b) { b["cases"][0]["probe"] = "nosuch"; });
     },
     "cases[0]: 'probe' is \"nosuch\", not a known name"},
    {"baseline-face-size",
     [] {
       return compareWithAltered("base-face-size", [](json& b) { b["cases"][1]["face_size"] = 0; });
     },
     "cases[1]: 'face_size' is not a whole number in 1..16384"},
    {"baseline-seamless",
     [] {
       return compareWithAltered("base-seamless",
                                 [](json& b) { b["cases"][2]["seamless"] = "yes"; });
     },
     "cases[2]: 'seamless' is not true or false"},
    {"baseline-not-json",
     [] {
       std::ofstream(dir() / "broken.json") << "{ not json";
       return fmt::format("compare --baseline {} {}", quoted(dir() / "broken.json"),
                          writeResults("cmp3", [](json&) {}));
     },
     "broken.json: [json.exception.parse_error"},
    // Output paths, checked before anything runs.
    {"out-file", [] { return fmt::format("run --out {}", quoted(dir() / "file")); },
     "is a file, not a folder"},
    {"out-below-file", [] { return fmt::format("run --out {}", quoted(dir() / "file/sub")); },
     "is a file, not a folder"},
    {"out-empty", [] { return std::string("run --out ''"); }, "an empty path is not a folder"},
    {"merge-out-file",
     [] {
       return fmt::format("merge --out {} {}", quoted(dir() / "file"),
                          writeResults("m", [](json&) {}));
     },
     "is a file, not a folder"},
    {"bench-json-folder",
     [] {
       return fmt::format("bench --driver gl-osmesa --samples 1024 --repeats 1 --json {}",
                          quoted(dir() / "missing/b.json"));
     },
     "does not exist"},
    {"record-out-folder",
     [] { return fmt::format("baseline record --driver gl-osmesa --out {}", quoted(dir())); },
     "is a folder, not a file"},
    {"record-samples-0",
     [] { return std::string("baseline record --driver gl-osmesa --samples 0 --out OUT"); },
     "--samples: 0 is not in 1.."},
    {"record-nothing",
     [] {
       return fmt::format("baseline record --driver gl-osmesa --filter 'nothing*' --out {}",
                          quoted(dir() / "b.json"));
     },
     "no case matches"},
    // A run that did not complete is no baseline.
    {"record-crashed",
     [] {
       return fmt::format(
           "baseline record --driver gl-osmesa --filter 'lookup/texel-boundaries-2' --out {}",
           quoted(dir() / "crashed.json"));
     },
     "no baseline written", 1, "", "ENVMAP_INJECT_CRASH='*'"},
    // Goldens: validated before results.json is written.
    {"expected-status",
     [] {
       std::ofstream(dir() / "goldens/gl-osmesa-expected.txt") << "gl-osmesa.x.fragment,Broken\n";
       return fmt::format("run --driver gl-osmesa --goldens {} --out OUT",
                          quoted(dir() / "goldens"));
     },
     "gl-osmesa-expected.txt:1: 'gl-osmesa.x.fragment,Broken': expected 'test,Status'"},
    {"expected-empty-name",
     [] {
       std::ofstream(dir() / "goldens/gl-osmesa-expected.txt") << ",Fail\n";
       return fmt::format("run --driver gl-osmesa --goldens {} --out OUT",
                          quoted(dir() / "goldens"));
     },
     "the test name is empty"},
    {"flake-backtracking",
     [] {
       fs::remove(dir() / "goldens/gl-osmesa-expected.txt");
       std::ofstream(dir() / "goldens/gl-osmesa-flakes.txt") << "vulkan.**.compute\n";
       return fmt::format("run --driver gl-osmesa --goldens {} --out OUT",
                          quoted(dir() / "goldens"));
     },
     "gl-osmesa-flakes.txt:1: not a regular expression: 'bad repetition operator: **'"},
    {"flake-nesting",
     [] {
       std::ofstream(dir() / "goldens/gl-osmesa-flakes.txt")
           << std::string(100000, '(') << std::string(100000, ')') << "\n";
       return fmt::format("run --driver gl-osmesa --goldens {} --out OUT",
                          quoted(dir() / "goldens"));
     },
     "gl-osmesa-flakes.txt:1: a line of 200000 bytes (at most 1000)"},
    {"expected-folder",
     [] {
       fs::remove(dir() / "goldens/gl-osmesa-flakes.txt");
       fs::create_directories(dir() / "goldens/gl-osmesa-expected.txt");
       return fmt::format("run --driver gl-osmesa --goldens {} --out OUT",
                          quoted(dir() / "goldens"));
     },
     "is a folder, not a file"},
    // Numbers: whole, in range, nothing after them.
    {"seed-negative", [] { return std::string("run --seed -1 --out OUT"); },
     "--seed: '-1' is not a whole number"},
    {"seed-huge", [] { return std::string("run --seed 99999999999999999999999 --out OUT"); },
     "--seed: 99999999999999999999999 is not in 0..18446744073709551615"},
    {"shard-junk", [] { return std::string("run --shard 0/1junk --out OUT"); },
     "--shard '0/1junk': expected I/N"},
    {"size-word", [] { return std::string("oracle lookup --size abc -"); },
     "--size: 'abc' is not a whole number"},
    {"size-exponent", [] { return std::string("oracle lookup --size 1e3 -"); },
     "--size: '1e3' is not a whole number"},
    {"size-range", [] { return std::string("oracle lookup --size 100000 -"); },
     "--size: 100000 is not in 1..32768"},
    // Input lines.
    {"input-folder", [] { return fmt::format("oracle lookup {}", quoted(dir())); },
     "is a folder, not a file"},
    {"huge-token", [] { return std::string("oracle lookup -"); }, "<stdin>:1: 'xxxxxxxx", 2,
     [] { return std::string(1 << 20, 'x') + " 1 2\n"; }},
    {"control-bytes", [] { return std::string("oracle lookup -"); },
     "<stdin>:1: '\\x01\\x1b[2J' is not a number", 2, "\x01\x1b[2J 1 2\n"},
    // Readbacks for judge: its header, its faces and indices.
    {"judge-header", [] { return std::string("judge --probe lookup -"); },
     "<stdin>:1: 'x,y,z,r,g,b,a' is not the header of a lookup readback", 2, "x,y,z,r,g,b,a\n"},
    {"judge-face", [] { return std::string("judge --probe lookup --size 8 -"); },
     "<stdin>:2: '+W' is not a face", 2, "x,y,z,face,i,j\n1,0,0,+W,1,1\n"},
    {"judge-index", [] { return std::string("judge --probe lookup --size 8 -"); },
     "<stdin>:3: texel index '8' is not in 0..7", 2,
     "x,y,z,face,i,j\n1,0,0,+X,4,4\n1,0,0,+X,8,1\n"},
    {"judge-commas", [] { return std::string("judge --probe lookup -"); },
     "<stdin>:2: expected 6 columns (x,y,z,face,i,j), found 100000001", 2,
     [] { return "x,y,z,face,i,j\n" + std::string(100000000, ',') + "\n"; }},
    {"judge-method-bogus", [] { return std::string("judge --probe lookup --method bogus -"); },
     "--method: bogus not in"},
    {"judge-method-empty", [] { return std::string("judge --probe lookup --method '' -"); },
     "--method:  not in"},
    {"judge-out-empty", [] { return std::string("judge --probe lookup --out '' -"); },
     "--out: an empty path is not a folder"},
    // The compare probes' depth cube: its formats alone, its compare functions, its sizes.
    {"judge-compare-colour", [] { return std::string("judge --probe compare --format rgba32f -"); },
     "compare samples a depth cube: d32f or d16, not rgba32f"},
    {"judge-depth-lookup", [] { return std::string("judge --probe lookup --format d16 -"); },
     "d16 is a depth format: the compare probes' alone, not lookup's"},
    {"judge-compare-bogus", [] { return std::string("judge --probe compare --compare bogus -"); },
     "--compare: bogus not in"},
    {"judge-compare-size", [] { return std::string("judge --probe compare --size 200 -"); },
     "the compare cube's depths differ texel to texel for faces up to 104, not 200"},
    {"bench-json-empty", [] { return std::string("bench --driver gl-osmesa --json ''"); },
     "--json: an empty path is not a file"},
    // scene's numbers: whole decimal digits, finite.
    {"scene-levels-hex", [] { return std::string("scene --levels 0x1 --out OUT"); },
     "--levels: '0x1' is not a whole number"},
    {"scene-levels-plus", [] { return std::string("scene --levels +1 --out OUT"); },
     "--levels: '+1' is not a whole number"},
    {"scene-levels-space", [] { return std::string("scene --levels ' 1' --out OUT"); },
     "--levels: ' 1' is not a whole number"},
    {"scene-sizes-hex", [] { return std::string("scene --sizes 0x8 --out OUT"); },
     "--sizes: '0x8' is not a whole number"},
    {"scene-width-hex", [] { return std::string("scene --width 0x10 --out OUT"); },
     "--width: '0x10' is not a whole number"},
    {"scene-fov-nan", [] { return std::string("scene --fov nan --out OUT"); },
     "--fov: 'nan' is not a finite decimal number"},
    {"scene-fov-inf", [] { return std::string("scene --fov inf --out OUT"); },
     "--fov: 'inf' is not a finite decimal number"},
    {"scene-out-empty", [] { return std::string("scene --out ''"); },
     "--out: an empty path is not a folder"},
    // A scene in a results file: its images inside the results folder, its sizes not 0.
    {"scene-images-absolute",
     [] {
       return fmt::format("merge --out OUT {}", writeSceneResults("img-abs", [](json& r) {
                            r["scenes"][0]["images"] = "/tmp/elsewhere/x";
                          }));
     },
     "'images' is '/tmp/elsewhere/x', not a path inside the results folder"},
    {"scene-images-dotdot",
     [] {
       return fmt::format("merge --out OUT {}", writeSceneResults("img-up", [](json& r) {
                            r["scenes"][0]["images"] = "scenes/../../x";
                          }));
     },
     "'images' is 'scenes/../../x', not a path inside the results folder"},
    {"scene-map-size-0",
     [] {
       return fmt::format("merge --out OUT {}", writeSceneResults("map0", [](json& r) {
                            r["scenes"][0]["map_size"] = 0;
                          }));
     },
     "'map_size' is 0, not a size"},
    {"scene-width-0",
     [] {
       return fmt::format("merge --out OUT {}", writeSceneResults("width0", [](json& r) {
                            r["scenes"][0]["width"] = 0;
                          }));
     },
     "'width' is 0, not a size"},
    {"nul-byte", [] { return std::string("oracle reflect -"); },
     "<stdin>:2: '7\\x00x' is not a number", 2, std::string("1 2 3 4 5 6\n7\0x 1 2 3 4 5\n", 26)},
};

INSTANTIATE_TEST_SUITE_P(Inputs, Hostile, testing::ValuesIn(kBad), [](const auto& info) {
  std::string n = info.param.name;
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
});

}  // namespace
}  // namespace envmap

// Hostile input, table-driven: every bad option, file and results field gives one short line on
// stderr naming the input and the problem, exit status 2 (1 where a run is refused), and
// nothing new in or beside --out. Signals: Ctrl-C and SIGTERM stop a run within about a second
// and still write its outputs; a killed parent takes its worker with it.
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

namespace envmap {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::runCli;
using test::runShell;

const fs::path& dir() {
  static const fs::path d = [] {
    const fs::path p = fs::path(testing::TempDir()) / fmt::format("envmap_hostile_{}", getpid());
    fs::remove_all(p);
    fs::create_directories(p / "goldens");
    std::ofstream(p / "file") << "a file";
    return p;
  }();
  return d;
}

// A small real results.json, made once, for the results-file mutations.
const json& results() {
  static const json r = [] {
    const fs::path out = dir() / "good";
    const test::CliRun run =
        runCli(fmt::format("run --driver gl-osmesa --no-methods --samples 4096 --filter "
                           "'lookup/texel-boundary-sweep' --filter 'random/lookup-64' --out '{}'",
                           out.string()));
    EXPECT_EQ(run.status, 0) << run.err;
    std::ifstream in(out / "results.json");
    return json::parse(in);
  }();
  return r;
}

// A small real scene study's results (one cube frame), made once, for the scene fields.
const fs::path& sceneRun() {
  static const fs::path out = [] {
    const fs::path o = dir() / "scene-good";
    const test::CliRun run = runCli(fmt::format(
        "scene --driver gl-osmesa --object cube --material mirror --sizes 8 --formats rgba8 "
        "--filters nearest --shading per-vertex --width 32 --height 32 --repeats 1 --out '{}'",
        o.string()));
    EXPECT_EQ(run.status, 0) << run.err;
    return o;
  }();
  return out;
}

std::string writeJson(const std::string& name, json r, const std::function<void(json&)>& change) {
  change(r);
  const fs::path file = dir() / (name + ".json");
  std::ofstream(file) << r.dump();
  return file.string();
}

std::string writeResults(const std::string& name, const std::function<void(json&)>& change) {
  return writeJson(name, results(), change);
}

std::string writeSceneResults(const std::string& name, const std::function<void(json&)>& change) {
  return writeJson(name, test::readJson(sceneRun() / "results.json"), change);
}

// compare against gl-osmesa's golden, altered by `change`, written as <name>.json.
std::string compareWithAltered(const std::string& name, const std::function<void(json&)>& change) {
  const std::string baseline =
      writeJson(name, test::readJson(fs::path(ENVMAP_GOLDENS) / "gl-osmesa.json"), change);
  return fmt::format("compare --baseline '{}' {}", baseline,
                     writeResults(name + "-run", [](json&) {}));
}

struct BadInput {
  std::string name;
  std::function<std::string()> args;  // the command line, made when the test runs
  std::string says;                   // a part of the one-line error
  int status = 2;
  std::string stdinText = "";
  std::string env = "";
};

// ctest's names show the row's name, not the struct's bytes.
void PrintTo(const BadInput& b, std::ostream* os) {
  *os << b.name;
}

class Hostile : public testing::TestWithParam<BadInput> {};

TEST_P(Hostile, OneLineNamingTheProblemAndNothingWritten) {
  const BadInput& b = GetParam();
  const fs::path out = dir() / ("out-" + b.name);
  std::string args = b.args();
  for (size_t at; (at = args.find("OUT")) != std::string::npos;) args.replace(at, 3, out.string());
  const test::CliRun r = runCli(args, b.stdinText, b.env);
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

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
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
     std::string(1 << 20, 'x') + " 1 2\n"},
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
     "x,y,z,face,i,j\n" + std::string(100000000, ',') + "\n"},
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

// judge's output is CSV: a failing row's detail (vectors with commas) is one quoted field.
TEST(HostileFiles, JudgesOutputIsCsvWithTheDetailQuoted) {
  const test::CliRun r =
      runCli("judge --probe lookup --size 8 -", "x,y,z,face,i,j\n-4,3,-1,+Y,0,0\n");
  EXPECT_EQ(r.status, 1) << r.err;
  std::istringstream lines(r.out);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  EXPECT_EQ(header, "line,verdict,bound_units,detail");
  ASSERT_NE(row.find(",fail,"), std::string::npos) << row;
  // Three plain fields, then one quoted field holding the commas, to the end of the line.
  size_t at = 0;
  for (int k = 0; k < 3; ++k) at = row.find(',', at) + 1;
  ASSERT_LT(at, row.size());
  EXPECT_EQ(row[at], '"') << row;
  EXPECT_EQ(row.back(), '"') << row;
  EXPECT_NE(row.find(',', at), std::string::npos) << "the detail holds commas: " << row;
}

// A budget of 0 has no finite log: the report still renders, and quickly.
TEST(HostileFiles, ABudgetOfZeroStillRendersTheReport) {
  const fs::path out = dir() / "budget-zero";
  const auto start = std::chrono::steady_clock::now();
  const test::CliRun r = runCli(fmt::format(
      "scene --driver gl-osmesa --object cube --material mirror --sizes 8 --formats rgba8 "
      "--filters nearest --shading per-vertex --width 32 --height 32 --repeats 1 "
      "--budget 'p99<=0deg' --out {}",
      quoted(out)));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(fs::exists(out / "report.html")) << r.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 60.0);
}

// A baseline case whose id matches but whose setup does not is named as changed, field by field.
TEST(HostileFiles, ARedefinedCaseIsNotedInTheComparison) {
  const std::string from = writeResults("redefined-run", [](json&) {});
  const fs::path baseline = dir() / "redefined-baseline.json";
  const test::CliRun rec =
      runCli(fmt::format("baseline record --driver gl-osmesa --from {} --out {}",
                         quoted(fs::path(from)), quoted(baseline)));
  ASSERT_EQ(rec.status, 0) << rec.err;
  json b = test::readJson(baseline);
  b["cases"][0]["face_size"] = b["cases"][0]["face_size"].get<int>() + 1;
  std::ofstream(baseline) << b.dump();
  const test::CliRun cmp =
      runCli(fmt::format("compare --baseline {} {}", quoted(baseline), quoted(fs::path(from))));
  EXPECT_EQ(cmp.status, 0) << cmp.out << cmp.err;  // changed, not regressed
  EXPECT_NE(cmp.out.find("changed " + b["cases"][0]["id"].get<std::string>() + ": face_size "),
            std::string::npos)
      << cmp.out;
}

// merge keeps every scene, and its images.
TEST(HostileFiles, MergeKeepsTheScenes) {
  const fs::path out = dir() / "merged-scenes";
  const json in = test::readJson(sceneRun() / "results.json");
  ASSERT_FALSE(in.at("scenes").empty());
  const test::CliRun r =
      runCli(fmt::format("merge --out {} {}", quoted(out), quoted(sceneRun() / "results.json")));
  ASSERT_EQ(r.status, 0) << r.err;
  const json merged = test::readJson(out / "results.json");
  ASSERT_EQ(merged.at("scenes").size(), in.at("scenes").size());
  for (const json& s : merged.at("scenes"))
    if (!s.at("images").get<std::string>().empty())
      EXPECT_TRUE(fs::exists(out / (s.at("images").get<std::string>() + "-frame.png")))
          << s.at("images");
}

// A small file system of our own (a tmpfs, as root), unmounted when done; skips where none can
// be mounted.
struct SmallDisk {
  fs::path root;
  bool mounted = false;
  SmallDisk(const std::string& name, unsigned long flags) : root(dir() / name) {
    fs::create_directories(root);
    mounted = mount("tmpfs", root.c_str(), "tmpfs", flags, "size=4k") == 0;
  }
  ~SmallDisk() {
    if (mounted) umount2(root.c_str(), MNT_DETACH);
  }
};

// A full disk: the error names the file and the OS's reason, exit 1, no temporary left.
TEST(HostileFiles, AFullDiskIsADiskErrorAndLeavesNothingHalfWritten) {
  SmallDisk disk("full-disk", 0);
  if (!disk.mounted) GTEST_SKIP() << "cannot mount a 4 KiB tmpfs here (needs root)";
  const test::CliRun r =
      runCli(fmt::format("run --driver gl-osmesa --no-methods --no-scenes --filter 'lookup/*' "
                         "--out {}",
                         quoted(disk.root / "out")));
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("envmap-conform: disk error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  for (const auto& e : fs::recursive_directory_iterator(disk.root))
    EXPECT_NE(e.path().extension(), ".tmp") << "left behind: " << e.path();
}

// A read-only folder for bench --json: refused before the bench runs, with the reason.
TEST(HostileFiles, AReadOnlyFolderIsRefusedBeforeAnyWork) {
  SmallDisk disk("read-only", MS_RDONLY);
  if (!disk.mounted) GTEST_SKIP() << "cannot mount a read-only tmpfs here (needs root)";
  const auto start = std::chrono::steady_clock::now();
  const test::CliRun r =
      runCli(fmt::format("bench --driver gl-osmesa --samples 1024 --repeats 1 --json {}",
                         quoted(disk.root / "b.json")));
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("cannot write in"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Read-only file system"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << "nothing benched: " << r.out;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
}

// A byte-order mark before the first expectation does not hide it.
TEST(HostileFiles, AByteOrderMarkIsSkipped) {
  const fs::path goldens = dir() / "bom";
  fs::create_directories(goldens);
  std::ofstream(goldens / "gl-osmesa-expected.txt")
      << "\xEF\xBB\xBFgl-osmesa.lookup.texel-boundaries-2.fragment,Fail\n";
  const test::CliRun r =
      runCli(fmt::format("run --driver gl-osmesa --no-methods --stage fragment --filter "
                         "'lookup/texel-boundaries-2' --goldens {} --out {}",
                         quoted(goldens), quoted(dir() / "bom-out")),
             "", "ENVMAP_INJECT_FAIL='*'");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("expected-fail"), std::string::npos) << r.out;
}

// Runs `run` in a child, waits for `ready` in its results, sends `sig`.
struct Running {
  pid_t pid;
  fs::path out;
  Running(const std::string& name, const std::string& hang) : out(dir() / name) {
    pid = fork();
    if (pid == 0) {
      setenv("ENVMAP_INJECT_HANG", hang.c_str(), 1);
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, 1);
      execl(ENVMAP_CLI, ENVMAP_CLI, "run", "--driver", "gl-osmesa", "--no-methods", "--filter",
            "lookup/texel-boundaries-*", "--out", out.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  // The worker: the child of the run that is not the renderer.
  pid_t worker() const {
    for (int k = 0; k < 300; ++k) {
      const test::CliRun r = runShell(fmt::format("pgrep -P {}", pid));
      if (r.status == 0) return pid_t(std::stol(r.out));
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return 0;
  }
};

bool alive(pid_t p) {
  return kill(p, 0) == 0;
}

TEST(Signals, InterruptAndTerminateStopWithinASecondAndWriteTheOutputs) {
  for (int sig : {SIGINT, SIGTERM}) {
    Running run(fmt::format("signal-{}", sig), "gl-osmesa.lookup.texel-boundaries-64.*");
    const pid_t worker = run.worker();
    ASSERT_NE(worker, 0);
    // Wait until the worker hangs in its item: results.json lists a finished case.
    for (int k = 0; k < 300 && !fs::exists(run.out / "results.json"); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const auto sent = std::chrono::steady_clock::now();
    kill(run.pid, sig);
    int status = 0;
    waitpid(run.pid, &status, 0);
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    EXPECT_LT(took, 5.0) << "signal " << sig;  // about a second; the report takes its share
    EXPECT_EQ(WEXITSTATUS(status), 1);
    std::ifstream in(run.out / "results.json");
    const json r = json::parse(in);
    EXPECT_EQ(r.at("state"), "interrupted");
    EXPECT_TRUE(fs::exists(run.out / "junit.xml"));
    EXPECT_TRUE(fs::exists(run.out / "report.html"));
    EXPECT_FALSE(alive(worker)) << "the worker is gone";
  }
}

// SIGKILL while a method runs long: every case that had finished is in results.json (it is
// rewritten about a second after an item finishes, whatever runs next).
TEST(Signals, AKillDuringTheMethodsKeepsTheFinishedCases) {
  const fs::path out = dir() / "killed-in-methods";
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("ENVMAP_INJECT_HANG", "gl-osmesa.methods.*", 1);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    execl(ENVMAP_CLI, ENVMAP_CLI, "run", "--driver", "gl-osmesa", "--no-scenes", "--filter",
          "random/lookup-64", "--filter", "lookup/texel-boundaries-2", "--filter",
          "methods/reflect/builtin", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // The method hangs for good: results.json must come to hold both cases at both stages
  // finished while it hangs, within a few seconds.
  auto finished = [&] {
    std::ifstream in(out / "results.json");
    const json r = json::parse(in, nullptr, false);
    if (r.is_discarded() || !r.contains("cases") || r.at("cases").size() != 4) return false;
    for (const json& c : r.at("cases"))
      if (c.at("status") == "not-run") return false;
    return true;
  };
  bool all = false;
  for (int k = 0; k < 300 && !all; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    all = finished();
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  EXPECT_TRUE(all) << "results.json still lacks finished cases 30 s in";
  EXPECT_TRUE(finished());
  // The method that hung, and the one after it, are listed as not run.
  std::ifstream in(out / "results.json");
  const json r = json::parse(in, nullptr, false);
  ASSERT_FALSE(r.is_discarded());
  ASSERT_EQ(r.at("methods").size(), 2u) << "builtin reflect at both stages";
  for (const json& m : r.at("methods")) {
    EXPECT_EQ(m.at("status"), "not-run") << m.dump().substr(0, 200);
    EXPECT_EQ(m.at("note"), "not reached");
  }
}

TEST(Signals, AKilledRunTakesItsWorkerWithIt) {
  Running run("killed", "*");
  const pid_t worker = run.worker();
  ASSERT_NE(worker, 0);
  kill(run.pid, SIGKILL);
  waitpid(run.pid, nullptr, 0);
  bool gone = false;
  for (int k = 0; k < 100 && !gone; ++k) {
    gone = !alive(worker) ||
           runShell(fmt::format("ps -o stat= -p {}", worker)).out.find('Z') != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(gone) << "worker " << worker << " outlived its parent";
}

}  // namespace
}  // namespace envmap

// Hostile files: judge's CSV output, a zero budget, a redefined case, merged scenes, a full
// disk, a read-only folder and a byte order mark, each met as the suite promises.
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

}  // namespace
}  // namespace envmap

// The sanitizer configuration's leak check (ci/test --sanitize, label `sanitizer`): driver
// libraries' leaks are suppressed by name (ci/lsan.supp), a leak in the suite's own code still
// fails, and every command the CLI tests run ends with its own status under the sanitizers, on
// every driver here and on missing drivers and devices.
//
// Run under ci/test --sanitize's ASAN_OPTIONS and LSAN_OPTIONS, which ctest passes on.
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli_run.hpp"

namespace envmap {
namespace {

namespace fs = std::filesystem;
using test::CliRun;
using test::runCli;
using test::runShell;

// What a sanitizer prints when it fails a process.
bool sanitizerFailed(const CliRun& r) {
  for (const char* word : {"LeakSanitizer", "AddressSanitizer", "runtime error:"})
    if (r.err.find(word) != std::string::npos) return true;
  return false;
}

CliRun leakProbe(const std::string& args) {
  return runShell(fmt::format("'{}' {}", ENVMAP_LEAK_PROBE, args));
}

// The failure this check was made for: the Vulkan loader opens lavapipe, finds no such device
// and closes it; lavapipe's leak must still be named (and suppressed), not "<unknown module>".
TEST(Leaks, ADriverLibrarysLeakIsNamedAfterItsLibraryIsClosed) {
  const CliRun r = leakProbe("vulkan 'no such gpu'");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_FALSE(sanitizerFailed(r)) << r.err;
  EXPECT_EQ(r.err.find("<unknown module>"), std::string::npos) << r.err;
}

TEST(Leaks, ALeakInTheSuitesOwnCodeStillFails) {
  for (const char* driver : {"vulkan 'no such gpu'", "vulkan lavapipe", "gl-osmesa ''"}) {
    const CliRun r = leakProbe(fmt::format("{} plant", driver));
    EXPECT_EQ(r.status, 1) << driver << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find("ERROR: LeakSanitizer: detected memory leaks"), std::string::npos)
        << driver << "\n"
        << r.err;
    EXPECT_NE(r.err.find("Direct leak of 4096 byte(s) in 1 object(s)"), std::string::npos)
        << driver << "\n"
        << r.err;
  }
}

// One driver as the CLI tests name it: its --driver argument, the environment it needs, and
// the exit status every command must end with (0 where it starts, 3 where it cannot).
struct DriverCase {
  std::string label, args, env;
  int status;
};

std::string caseName(const testing::TestParamInfo<DriverCase>& info) {
  return info.param.label;
}
// ctest's names show the label, not the struct's bytes.
void PrintTo(const DriverCase& d, std::ostream* os) {
  *os << d.label;
}

class Commands : public testing::TestWithParam<DriverCase> {};

// probe, judge (fed by probe), bench, run and scene, each as small as it goes.
TEST_P(Commands, EndWithTheirOwnStatusUnderTheSanitizers) {
  const DriverCase& d = GetParam();
  if (d.status == 0 &&
      runCli(fmt::format("probe {} --probe lookup -", d.args), "0 0 1\n", d.env).status == 3)
    GTEST_SKIP() << d.label << " is not offered here";
  const fs::path dir = test::freshDir("sanitizer_" + d.label);
  const std::string cli = fmt::format("{} '{}'", d.env, ENVMAP_CLI);
  const std::vector<std::pair<std::string, std::string>> commands = {
      {"probe", fmt::format("echo '0 0 1' | {} probe {} --probe lookup -", cli, d.args)},
      {"judge", fmt::format("(echo '0 0 1' | {0} probe {1} --probe lookup - | {0} judge "
                            "--probe lookup --summary -)",
                            cli, d.args)},
      {"bench", fmt::format("{} bench {} --probe lookup --stage compute --samples 1024 "
                            "--repeats 1",
                            cli, d.args)},
      {"run", fmt::format("{} run {} --no-methods --no-scenes --filter 'random/lookup-64' "
                          "--samples 1024 --goldens '{}' --out '{}'",
                          cli, d.args, ENVMAP_GOLDENS, (dir / "run").string())},
      {"scene", fmt::format("{} scene {} --object cube --material mirror --sizes 8 "
                            "--formats rgba8 --filters nearest --shading per-vertex --width 32 "
                            "--height 32 --repeats 1 --out '{}'",
                            cli, d.args, (dir / "scene").string())},
  };
  for (const auto& [command, line] : commands) {
    const CliRun r = runShell(line);
    // judge's status is its own when probe could not start (no rows: nothing fails).
    const int want = command == "judge" && d.status == 3 ? -1 : d.status;
    if (want >= 0) EXPECT_EQ(r.status, want) << command << ": " << line << "\n" << r.err;
    EXPECT_FALSE(sanitizerFailed(r)) << command << ": " << line << "\n" << r.err;
  }
  fs::remove_all(dir);
}

const char* const kZink = "MESA_LOADER_DRIVER_OVERRIDE=zink LIBGL_ALWAYS_SOFTWARE=1";

INSTANTIATE_TEST_SUITE_P(
    EveryDriver, Commands,
    testing::Values(DriverCase{"gl_osmesa", "--driver gl-osmesa", "", 0},
                    DriverCase{"gl_egl", "--driver gl-egl", "", 0},
                    DriverCase{"gles_egl", "--driver gles-egl", "", 0},
                    DriverCase{"zink", "--driver gl-egl", kZink, 0},
                    DriverCase{"lavapipe", "--driver vulkan/lavapipe", "", 0},
                    DriverCase{"swiftshader", "--driver vulkan/swiftshader", "", 0},
                    DriverCase{"missing_device", "--driver vulkan --device 'no such gpu'", "", 3},
                    DriverCase{"unknown_device", "--driver vulkan/nosuch", "", 3},
                    DriverCase{"softpipe", "--driver gl-osmesa", "GALLIUM_DRIVER=softpipe", 3}),
    caseName);

}  // namespace
}  // namespace envmap

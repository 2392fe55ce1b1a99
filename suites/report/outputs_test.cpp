// Outputs that tell the truth first: a failing run reads FAIL on the report's first screen, with
// its failures, their diagnosis and a repro command that gives the same numbers; junit and
// deqp-runner's CSV files count methods and scenes; every name the tool prints is a filter;
// the goldens are found from any folder; the command line answers a user who typed nothing.
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace envmap {
namespace {

namespace fs = std::filesystem;
using test::readJson;
using test::runCli;

std::string textOf(const fs::path& file) {
  std::stringstream s;
  s << std::ifstream(file).rdbuf();
  return s.str();
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  return lines;
}

std::string unescape(std::string s) {
  for (const auto& [from, to] :
       {std::pair{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}})
    for (size_t at; (at = s.find(from)) != std::string::npos;) s.replace(at, strlen(from), to);
  return s;
}

// LINEAR acting as NEAREST: llvmpipe's own switch (LP_PERF=no_linear), read at start-up.
constexpr const char* kNoLinear = "LP_PERF=no_linear";

TEST(Outputs, AFilterIgnoredReadsFailFirstWithItsDiagnosisAndARepro) {
  const fs::path dir = test::freshDir("outputs_failing");
  const std::string run = fmt::format(
      "run --driver vulkan/lavapipe --filter 'linear/seamless-random' --filter "
      "'methods/lookup/linear' --no-scenes --samples 4096 --method-samples 4096 "
      "--method-repeats 1 --out '{}'",
      (dir / "run").string());
  const test::CliRun r = runCli(run, "", kNoLinear);
  ASSERT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("envmap-conform run: FAIL: 2 cases (2 fail), 2 methods (2 fail)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("  fail vulkan.lavapipe.linear.seamless-random.fragment: "),
            std::string::npos)
      << r.out;

  // junit and deqp-runner's files count the methods beside the cases.
  const std::string junit = textOf(dir / "run/junit.xml");
  EXPECT_NE(junit.find("tests=\"4\" failures=\"4\""), std::string::npos) << junit.substr(0, 300);
  EXPECT_NE(junit.find("filter ignored"), std::string::npos);
  const std::vector<std::string> results = linesOf(textOf(dir / "run/results.csv"));
  const std::vector<std::string> failures = linesOf(textOf(dir / "run/failures.csv"));
  EXPECT_EQ(results.size(), 4u);
  EXPECT_EQ(failures.size(), 4u);
  for (const std::string& line : failures)
    EXPECT_EQ(line.substr(line.find(','), 6), ",Fail,") << line;

  // The report: the verdict first, then the failures, each diagnosed.
  const std::string html = textOf(dir / "run/report.html");
  const size_t verdict = html.find("id=\"verdict\"");
  ASSERT_NE(verdict, std::string::npos);
  EXPECT_LT(verdict, html.find("<h2"));
  EXPECT_NE(html.find("<b>FAIL</b>", verdict), std::string::npos);
  const size_t section = html.find("<h2 id=\"failures\">Failures (4)</h2>");
  ASSERT_NE(section, std::string::npos);
  const size_t first = html.find("<li class=\"failure\">", section);
  ASSERT_NE(first, std::string::npos);
  const std::string entry = html.substr(first, html.find("</li>", first) - first);
  EXPECT_NE(entry.find("filter ignored: every failing sample returned one texel"),
            std::string::npos)
      << entry;
  EXPECT_EQ(html.find("Run complete"), std::string::npos) << "no word of a fine run";

  // Its repro command, run as printed, gives the same numbers.
  const size_t code = entry.find("<code class=\"repro\">");
  ASSERT_NE(code, std::string::npos) << entry;
  std::string repro = unescape(entry.substr(code + 20, entry.find("</code>", code) - code - 20));
  ASSERT_EQ(repro.rfind("envmap-conform run ", 0), 0u) << repro;
  repro = repro.substr(strlen("envmap-conform "));
  repro.replace(repro.rfind("--out repro"), strlen("--out repro"),
                fmt::format("--out '{}'", (dir / "repro").string()));
  const test::CliRun again = runCli(repro, "", kNoLinear);
  EXPECT_EQ(again.status, 1) << again.out << again.err;
  const nlohmann::json before = readJson(dir / "run/results.json"),
                       after = readJson(dir / "repro/results.json");
  ASSERT_EQ(after.at("cases").size(), 1u) << repro;
  EXPECT_FALSE(after.at("suite_version").get<std::string>().empty());
  const nlohmann::json& c = after.at("cases").at(0);
  bool found = false;
  for (const nlohmann::json& b : before.at("cases"))
    if (b.at("id") == c.at("id")) {
      found = true;
      for (const char* key : {"status", "samples", "counts", "digest", "failures"})
        EXPECT_EQ(b.at(key), c.at(key)) << key;
    }
  EXPECT_TRUE(found) << c.at("id");

  // --rerun-failures takes exactly the failing items again.
  const test::CliRun rerun =
      runCli(fmt::format("run --rerun-failures '{}' --list", (dir / "run/results.json").string()));
  ASSERT_EQ(rerun.status, 0) << rerun.err;
  std::vector<std::string> ids;
  for (const std::string& line : failures) ids.push_back(line.substr(0, line.find(',')));
  std::vector<std::string> listed = linesOf(rerun.out);
  std::sort(ids.begin(), ids.end()), std::sort(listed.begin(), listed.end());
  EXPECT_EQ(listed, ids);
  fs::remove_all(dir);
}

// llvmpipe's mipmapping switches, read at start-up: LP_PERF=no_mip_linear samples one level
// where LINEAR between levels blends two, no_mipmap reads the base level only. Both are out of
// spec, and the suite must say how: every case fails, diagnosed as what went wrong. Without
// them the same cases pass.
TEST(Outputs, MipmappingSwitchedOffFailsWithWhatWentWrong) {
  const struct {
    const char* env;
    const char* failure;    // results.json's failure class
    const char* diagnosis;  // the report's first words for the case
  } kSwitches[] = {{"LP_PERF=no_mip_linear", "unblended", "levels never blended: "},
                   {"LP_PERF=no_mipmap", "base-level-only", "no level chosen: "}};
  const fs::path dir = test::freshDir("outputs_mip");
  const std::string run =
      "run --driver vulkan/lavapipe --driver gl-egl --filter 'lod/linear-random' --filter "
      "'grad/linear-random' --no-scenes --no-methods --out '{}'";
  const test::CliRun fine = runCli(fmt::format(fmt::runtime(run), (dir / "fine").string()));
  ASSERT_EQ(fine.status, 0) << fine.out << fine.err;
  EXPECT_NE(fine.out.find("PASS: 8 cases"), std::string::npos) << fine.out;
  for (const auto& s : kSwitches) {
    const fs::path out = dir / s.failure;
    const test::CliRun r = runCli(fmt::format(fmt::runtime(run), out.string()), "", s.env);
    ASSERT_EQ(r.status, 1) << s.env << r.out << r.err;
    EXPECT_NE(r.out.find("FAIL: 8 cases (8 fail)"), std::string::npos) << s.env << r.out;
    const nlohmann::json results = readJson(out / "results.json");
    for (const nlohmann::json& c : results.at("cases")) {
      EXPECT_EQ(c.at("status"), "fail") << c.at("id");
      // The class of the most failing samples names the switch.
      std::string top;
      uint64_t most = 0;
      for (const auto& [name, f] : c.at("failures").items())
        if (f.at("count").get<uint64_t>() > most) most = f.at("count"), top = name;
      EXPECT_EQ(top, s.failure) << s.env << " " << c.at("id");
    }
    const std::string html = textOf(out / "report.html");
    EXPECT_NE(html.find(s.diagnosis), std::string::npos) << s.env;
  }
  fs::remove_all(dir);
}

// A variant (driverVariants()) is a driver of its own: offered beside its base, started under
// its settings in its own process, answering to its name, running the items it is about; in a
// process that has started a driver already it is refused (suites/drivers/driver_test.cpp).
TEST(Outputs, AVariantRunsUnderItsOwnSettingsInItsOwnProcess) {
  const test::CliRun list = runCli("run --driver vulkan/lavapipe+brilinear --list");
  ASSERT_EQ(list.status, 0) << list.err;
  const std::vector<std::string> names = linesOf(list.out);
  ASSERT_FALSE(names.empty());
  // Its items are exactly lavapipe's items of the mipmapped cube (its scope in
  // drivers/src/driver.cpp's driverVariants()), under its own name.
  const test::CliRun lavapipe = runCli("run --driver vulkan/lavapipe --list");
  ASSERT_EQ(lavapipe.status, 0) << lavapipe.err;
  const std::vector<std::string> prefixes = {"lod.",  "grad.",      "mip.",
                                             "bias.", "query-lod.", "methods.mip."};
  std::vector<std::string> expected;
  for (const std::string& n : linesOf(lavapipe.out)) {
    const std::string item = n.substr(strlen("vulkan.lavapipe."));
    const bool chainUpload =  // upload/*-mip-*: the upload paths' chains
        item.rfind("upload.", 0) == 0 && item.find("-mip-") != std::string::npos;
    if (chainUpload || std::any_of(prefixes.begin(), prefixes.end(),
                                   [&](const std::string& p) { return item.rfind(p, 0) == 0; }))
      expected.push_back("vulkan.lavapipe+brilinear." + item);
  }
  EXPECT_EQ(names, expected);
  // brilinear blends two levels only near the middle: out of spec where plain lavapipe passes.
  const fs::path dir = test::freshDir("outputs_variant");
  const std::string run =
      "run --driver {} --filter 'grad/linear-random' --no-scenes --no-methods --stage compute "
      "--out '{}'";
  const test::CliRun base =
      runCli(fmt::format(fmt::runtime(run), "vulkan/lavapipe", (dir / "base").string()));
  EXPECT_EQ(base.status, 0) << base.out << base.err;
  const test::CliRun variant = runCli(
      fmt::format(fmt::runtime(run), "vulkan/lavapipe+brilinear", (dir / "variant").string()));
  EXPECT_EQ(variant.status, 0) << variant.out << variant.err;  // listed in its expectations
  const nlohmann::json r = readJson(dir / "variant/results.json");
  EXPECT_EQ(r.at("drivers").at(0).at("name"), "vulkan/lavapipe+brilinear");
  EXPECT_EQ(r.at("cases").at(0).at("status"), "expected-fail");
  EXPECT_EQ(readJson(dir / "base/results.json").at("cases").at(0).at("status"), "quality-warning");
  fs::remove_all(dir);
}

// Every name --list prints (cases, methods, scene frames) selects that item when given back.
TEST(Outputs, EveryPrintedNameIsAFilter) {
  const test::CliRun list = runCli("run --driver vulkan/lavapipe --list");
  ASSERT_EQ(list.status, 0) << list.err;
  const std::vector<std::string> names = linesOf(list.out);
  ASSERT_GT(names.size(), 200u);
  size_t cases = 0, methods = 0, frames = 0;
  for (size_t k = 0; k < names.size(); k += 17) {  // a spread of them: each is a run to start
    const std::string& n = names[k];
    const test::CliRun one =
        runCli(fmt::format("run --driver vulkan/lavapipe --list --filter '{}'", n));
    ASSERT_EQ(one.status, 0) << n << ": " << one.err;
    const std::vector<std::string> got = linesOf(one.out);
    EXPECT_NE(std::find(got.begin(), got.end(), n), got.end()) << n;
    const bool frame = n.find(".scene.") != std::string::npos;
    if (!frame) {
      EXPECT_EQ(got.size(), 1u) << n;  // a frame selects its whole study
    }
    (frame ? frames : n.find(".methods.") != std::string::npos ? methods : cases) += 1;
  }
  EXPECT_GT(cases, 0u);
  EXPECT_GT(methods, 0u);
  EXPECT_GT(frames, 0u);
}

TEST(Outputs, GoldensAreFoundFromAnyFolderAndAMissingFolderIsNamed) {
  const fs::path dir = test::freshDir("outputs_goldens");
  fs::create_directories(dir);
  // From another folder, SwiftShader's known corner bug is still expected (exit 0).
  if (runCli("run --driver vulkan/swiftshader --list --filter 'lookup/corners'").status == 0) {
    const test::CliRun r = test::runShell(fmt::format(
        "cd '{}' && '{}' run --driver vulkan/swiftshader --filter 'lookup/corners' --no-methods "
        "--no-scenes --out out",
        dir.string(), ENVMAP_CLI));
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("expected-fail"), std::string::npos) << r.out;
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  }
  const test::CliRun missing = runCli("run --goldens /no/such/folder --filter 'lookup/corners'");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("--goldens '/no/such/folder': no such folder"), std::string::npos)
      << missing.err;
  // A program with no goldens beside it says so in one line, and runs on.
  fs::create_directories(dir / "bin");
  fs::copy_file(ENVMAP_CLI, dir / "bin/envmap-conform");
  const test::CliRun alone = test::runShell(fmt::format(
      "'{}' run --driver gl-osmesa --filter 'lookup/texel-boundary-sweep' --stage compute "
      "--no-methods --no-scenes --out '{}'",
      (dir / "bin/envmap-conform").string(), (dir / "out").string()));
  EXPECT_EQ(alone.status, 0) << alone.err;
  EXPECT_NE(alone.err.find("warning: no goldens folder in "), std::string::npos) << alone.err;
  fs::remove_all(dir);
}

// The GoogleTest program: every case x stage of one driver a test, filtered and listed as
// GoogleTest does, a failing case a failing test.
TEST(Outputs, TheGoogleTestProgramRunsEachCaseAsATest) {
  const std::string gtest = (fs::path(ENVMAP_CLI).parent_path() / "envmap-conform-gtest").string();
  const test::CliRun list =
      test::runShell(fmt::format("'{}' --driver=vulkan/lavapipe --gtest_list_tests", gtest));
  ASSERT_EQ(list.status, 0) << list.err;
  const test::CliRun cases = runCli("run --driver vulkan/lavapipe --no-methods --no-scenes --list");
  ASSERT_EQ(cases.status, 0) << cases.err;
  // --gtest_list_tests: "suite." lines, then "  test" lines (a stage each).
  size_t tests = 0;
  for (const std::string& line : linesOf(list.out)) tests += line.rfind("  ", 0) == 0;
  EXPECT_EQ(tests, linesOf(cases.out).size()) << "a test per case and stage";
  const test::CliRun one = test::runShell(
      fmt::format("'{}' --driver=vulkan/lavapipe --gtest_filter='lookup/corners.fragment'", gtest));
  EXPECT_EQ(one.status, 0) << one.out << one.err;
  EXPECT_NE(one.out.find("[  PASSED  ] 1 test"), std::string::npos) << one.out;
  const test::CliRun failing = test::runShell(fmt::format(
      "{} '{}' --driver=vulkan/lavapipe --samples=4096 --gtest_filter='linear/seamless_random.*'",
      kNoLinear, gtest));
  EXPECT_EQ(failing.status, 1) << failing.out << failing.err;
  EXPECT_NE(failing.out.find("filter ignored"), std::string::npos) << failing.out;
  EXPECT_NE(failing.out.find("[  FAILED  ] 2 tests"), std::string::npos) << failing.out;
  const test::CliRun none = test::runShell(fmt::format("'{}' --gtest_list_tests", gtest));
  EXPECT_EQ(none.status, 2) << "no driver named";
}

TEST(Outputs, TheCommandLineAnswersAUserWhoTypedNothing) {
  const test::CliRun none = runCli("");
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("a command is required; the commands: oracle, probe"), std::string::npos)
      << none.err;
  const test::CliRun bogus = runCli("nosuchcmd");
  EXPECT_EQ(bogus.status, 2);
  EXPECT_NE(bogus.err.find("'nosuchcmd' is not a command"), std::string::npos) << bogus.err;
  const test::CliRun version = runCli("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("envmap-conform ", 0), 0u) << version.out;
  const test::CliRun help = runCli("run --help");
  EXPECT_EQ(help.status, 0);
  for (const char* d : {"gl-osmesa", "gl-egl", "gles-egl", "vulkan"})
    EXPECT_NE(help.out.find(d), std::string::npos) << d;
  const test::CliRun report = test::runShell(fmt::format(
      "'{}' --help", (fs::path(ENVMAP_CLI).parent_path() / "envmap-conform-report").string()));
  EXPECT_EQ(report.status, 0) << report.err;
  EXPECT_NE(report.out.find("usage: envmap-conform-report"), std::string::npos);
}

}  // namespace
}  // namespace envmap

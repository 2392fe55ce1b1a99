// The `envmap-conform oracle` command line, run as a user runs it.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace {

struct CliRun {
  int status;
  std::string out, err;
};

CliRun run(const std::string& args, const std::string& stdinText = "") {
  // ctest runs tests in parallel: each gets files of its own.
  const std::string base = testing::TempDir() + "envmap_cli_" +
                           testing::UnitTest::GetInstance()->current_test_info()->name();
  const std::string in = base + ".in", err = base + ".err";
  std::ofstream(in) << stdinText;
  const std::string cmd = fmt::format("'{}' {} < '{}' 2> '{}'", ENVMAP_CLI, args, in, err);
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) out.append(buf, n);
  const int status = pclose(pipe);
  std::stringstream errText;
  errText << std::ifstream(err).rdbuf();
  return {WEXITSTATUS(status), out, errText.str()};
}

std::string data(const char* name) {
  return fmt::format("'{}/{}'", ENVMAP_TEST_DATA, name);
}

TEST(OracleCli, LookupFile) {
  const CliRun r = run("oracle lookup --size 8 " + data("lookup.txt"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out,
            "x,y,z,face,s,t,i,j,candidates\n"
            "-4,3,-1,-X,0.375,0.125,3,1,-X\n"
            "1,1,0.5,+Y,1,0.75,7,6,+X|+Y\n"
            "0.5,0,-1,-Z,0.25,0.5,2,4,-Z\n"
            "0,0,-0,-Z,nan,nan,,,undefined\n");
}

TEST(OracleCli, LookupRoundsInputsToFloat32) {
  // 0.1 is not a float32: the row echoes the float32 value the GPU would receive.
  const CliRun r = run("oracle lookup -", "0.1 0.2 1\n1.00000001 0 0\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\n0.1,0.2,1,+Z,0.55000000074505806,0.39999999850988388,35,25,+Z\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\n1,0,0,+X,0.5,0.5,32,32,+X\n"), std::string::npos) << r.out;
}

TEST(OracleCli, Reflect) {
  const CliRun r = run("oracle reflect", "1 -1 0  0 1 0\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "ix,iy,iz,nx,ny,nz,rx,ry,rz\n1,-1,0,0,1,0,1,1,0\n");
}

TEST(OracleCli, Refract) {
  // Straight down through eta 0.5, then grazing from glass (eta 1.5) into total reflection.
  const CliRun r = run("oracle refract -", "0 -1 0 0 1 0 0.5\n0.9 -0.1 0 0 1 0 1.5\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out,
            "ix,iy,iz,nx,ny,nz,eta,tx,ty,tz,k,tir\n"
            "0,-1,0,0,1,0,0.5,0,-1,0,1,0\n"
            "0.9,-0.1,0,0,1,0,1.5,0,0,0,-1.227499999329448,1\n");
}

TEST(OracleCli, MalformedLineNamesFileAndLineAndPrintsNoCsv) {
  const CliRun r = run("oracle lookup " + data("malformed.txt"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("malformed.txt:3: expected 3 numbers, found 2"), std::string::npos) << r.err;
  const CliRun word = run("oracle reflect -", "1 0 0 0 1 zero\n");
  EXPECT_EQ(word.status, 2);
  EXPECT_NE(word.err.find("<stdin>:1: 'zero' is not a number"), std::string::npos) << word.err;
}

TEST(OracleCli, BadUsageExitsTwo) {
  EXPECT_EQ(run("oracle lookup --size 0 -").status, 2);
  EXPECT_EQ(run("oracle frobnicate").status, 2);
  const CliRun missing = run("oracle lookup /nonexistent/input.txt");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("/nonexistent/input.txt: cannot open"), std::string::npos);
  const CliRun help = run("oracle lookup --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--size"), std::string::npos);
}

}  // namespace

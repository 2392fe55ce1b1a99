// The `envmap-conform oracle` command line, run as a user runs it.
#include <string>

#include "cli_run.hpp"

namespace {

using envmap::test::CliRun;
using envmap::test::runCli;

std::string data(const char* name) {
  return fmt::format("'{}/{}'", ENVMAP_TEST_DATA, name);
}

TEST(OracleCli, LookupFile) {
  const CliRun r = runCli("oracle lookup --size 8 " + data("lookup.txt"));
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
  const CliRun r = runCli("oracle lookup -", "0.1 0.2 1\n1.00000001 0 0\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\n0.1,0.2,1,+Z,0.55000000074505806,0.39999999850988388,35,25,+Z\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\n1,0,0,+X,0.5,0.5,32,32,+X\n"), std::string::npos) << r.out;
}

TEST(OracleCli, Reflect) {
  const CliRun r = runCli("oracle reflect", "1 -1 0  0 1 0\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "ix,iy,iz,nx,ny,nz,rx,ry,rz\n1,-1,0,0,1,0,1,1,0\n");
}

TEST(OracleCli, Refract) {
  // Straight down through eta 0.5, then grazing from glass (eta 1.5) into total reflection.
  const CliRun r = runCli("oracle refract -", "0 -1 0 0 1 0 0.5\n0.9 -0.1 0 0 1 0 1.5\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out,
            "ix,iy,iz,nx,ny,nz,eta,tx,ty,tz,k,tir\n"
            "0,-1,0,0,1,0,0.5,0,-1,0,1,0\n"
            "0.9,-0.1,0,0,1,0,1.5,0,0,0,-1.227499999329448,1\n");
}

TEST(OracleCli, MalformedLineNamesFileAndLineAndPrintsNoCsv) {
  const CliRun r = runCli("oracle lookup " + data("malformed.txt"));
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("malformed.txt:3: expected 3 numbers, found 2"), std::string::npos) << r.err;
  const CliRun word = runCli("oracle reflect -", "1 0 0 0 1 zero\n");
  EXPECT_EQ(word.status, 2);
  EXPECT_NE(word.err.find("<stdin>:1: 'zero' is not a number"), std::string::npos) << word.err;
}

TEST(OracleCli, BadUsageExitsTwo) {
  EXPECT_EQ(runCli("oracle lookup --size 0 -").status, 2);
  EXPECT_EQ(runCli("oracle frobnicate").status, 2);
  const CliRun missing = runCli("oracle lookup /nonexistent/input.txt");
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("/nonexistent/input.txt: cannot open"), std::string::npos);
  EXPECT_EQ(runCli("probe --driver nosuch --probe lookup -").status, 2);
  EXPECT_EQ(runCli("probe --driver gl-osmesa --probe nosuch -").status, 2);
  EXPECT_EQ(runCli("probe --driver gl-osmesa --probe lookup --stage geometry -").status, 2);
  const CliRun badLine = runCli("probe --driver vulkan --probe refract -", "1 0 0 0 1 0\n");
  EXPECT_EQ(badLine.status, 2);
  EXPECT_NE(badLine.err.find("<stdin>:1: expected 7 numbers, found 6"), std::string::npos);
  const CliRun help = runCli("oracle lookup --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--size"), std::string::npos);
}

}  // namespace

// The status table and what a run's outputs read from it (cli/report/outcome.hpp): one name a
// status, deqp-runner's words, the verdict, failures worst first, each failure kind's
// diagnosis, the repro command and deqp-runner's CSV lines.
#include <set>

#include <gtest/gtest.h>

#include "outcome.hpp"
#include "status.hpp"

namespace envmap {
namespace {

using report::CaseRecord;
using report::RunResults;

TEST(Statuses, OneNameEachReadBackAndDeqpRunnersWords) {
  std::set<std::string_view> names;
  // deqp-runner's RunnerStatus words (its results.csv), UnexpectedImprovement with its status.
  const std::set<std::string_view> deqp = {"Pass",    "Fail",         "Skip",
                                           "Crash",   "Flake",        "Warn",
                                           "Missing", "ExpectedFail", "UnexpectedImprovement(Pass)",
                                           "Timeout"};
  for (const StatusInfo& i : kStatuses) {
    EXPECT_TRUE(names.insert(i.name).second) << i.name;
    EXPECT_EQ(statusFromName(i.name), i.status) << i.name;
    EXPECT_TRUE(deqp.contains(i.deqp)) << i.deqp;
  }
  EXPECT_EQ(statusFromName("passed"), std::nullopt);
  // What fails a run: every failure the expectations did not foresee, and a stale expectation.
  std::set<Status> failing;
  for (const StatusInfo& i : kStatuses)
    if (i.failsRun) failing.insert(i.status);
  EXPECT_EQ(failing,
            (std::set<Status>{Status::Fail, Status::Nondeterministic, Status::PositionDependent,
                              Status::Crash, Status::Timeout, Status::UnexpectedPass}));
  for (Status s : {Status::Fail, Status::QualityWarning, Status::Crash, Status::Timeout})
    EXPECT_TRUE(isExpected(*expectedOf(s))) << s;
  EXPECT_EQ(expectedOf(Status::Pass), std::nullopt);
}

CaseRecord failing(Failure f, uint64_t n, double worst) {
  CaseRecord c;
  c.driver = "vulkan/lavapipe", c.name = "linear/seamless-random", c.status = Status::Fail;
  c.result.samples = 100, c.result.counts[int(Verdict::Fail)] = n;
  c.result.failures[int(f)] = n, c.result.failureWorst[int(f)] = worst;
  return c;
}

TEST(Outcome, EachFailureKindHasItsDiagnosis) {
  EXPECT_NE(report::diagnose(failing(Failure::Unfiltered, 100, 0.5)).find("filter ignored"),
            std::string::npos);
  EXPECT_NE(report::diagnose(failing(Failure::SeamsOff, 100, 3.0)).find("seams off"),
            std::string::npos);
  EXPECT_NE(report::diagnose(failing(Failure::WrongFace, 3, 54.7)).find("wrong face"),
            std::string::npos);
  EXPECT_NE(report::diagnose(failing(Failure::WrongTexel, 3, 0.9)).find("shifted"),
            std::string::npos);
  EXPECT_NE(report::diagnose(failing(Failure::WrongTexel, 3, 7.0)).find("mirrored or transposed"),
            std::string::npos);
  EXPECT_NE(report::diagnose(failing(Failure::NanInf, 3, 0)).find("NaN or Inf"), std::string::npos);
  EXPECT_NE(report::diagnose(failing(Failure::BeyondBound, 3, 4.0)).find("precision"),
            std::string::npos);
  // The largest class speaks, and says how many of the failing samples it holds.
  CaseRecord mixed = failing(Failure::WrongFace, 2, 10.0);
  mixed.result.failures[int(Failure::BeyondBound)] = 5;
  mixed.result.counts[int(Verdict::Fail)] = 7;
  EXPECT_NE(report::diagnose(mixed).find("precision: 5 of 7"), std::string::npos)
      << report::diagnose(mixed);
}

TEST(Outcome, FailuresWorstFirstTheVerdictAndDeqpRunnersLines) {
  RunResults run;
  run.state = "complete";
  run.options = {{"samples", 4096}, {"seed", 7}};
  run.cases.push_back(failing(Failure::Unfiltered, 100, 0.5));
  CaseRecord crash;
  crash.driver = "gl-osmesa", crash.name = "lookup/corners", crash.status = Status::Crash;
  crash.reason = "the driver's process killed by signal 11";
  run.cases.push_back(crash);
  CaseRecord pass;
  pass.driver = "gl-osmesa", pass.name = "lookup/faces", pass.status = Status::Pass;
  run.cases.push_back(pass);
  report::MethodRecord m;
  m.driver = "gl-osmesa", m.result.operation = "lookup", m.status = Status::ExpectedFail;
  run.methods.push_back(m);

  const std::vector<report::Test> tests = report::testsOf(run);
  ASSERT_EQ(tests.size(), 4u);
  EXPECT_EQ(report::verdictWord(run, tests), "FAIL");
  const auto failures = report::failuresOf(tests);
  ASSERT_EQ(failures.size(), 2u);
  EXPECT_EQ(failures[0]->status, Status::Crash) << "a crash first";
  EXPECT_EQ(failures[1]->id, "vulkan.lavapipe.linear.seamless-random.fragment");
  EXPECT_EQ(report::reproCommand(run, *failures[1]),
            "envmap-conform run --driver vulkan/lavapipe --filter "
            "vulkan.lavapipe.linear.seamless-random.fragment --samples 4096 --seed 7 --out repro");
  EXPECT_EQ(report::countsLine(report::tally(tests)),
            "3 cases (1 pass, 1 fail, 1 crash), 1 methods (1 expected-fail), 0 scenes");
  const std::string csv = report::resultsCsv(tests);
  EXPECT_NE(csv.find("vulkan.lavapipe.linear.seamless-random.fragment,Fail,"), std::string::npos);
  EXPECT_NE(csv.find("gl-osmesa.lookup.corners.fragment,Crash,"), std::string::npos);
  EXPECT_NE(csv.find("gl-osmesa.lookup.faces.fragment,Pass,"), std::string::npos);
  EXPECT_NE(csv.find(",ExpectedFail,"), std::string::npos);
  const std::string fails = report::failuresCsv(tests);
  EXPECT_EQ(std::count(fails.begin(), fails.end(), '\n'), 2) << fails;
  EXPECT_EQ(fails.find("Pass"), std::string::npos);
  run.state = "interrupted";
  EXPECT_EQ(report::verdictWord(run, tests), "INTERRUPTED");
}

}  // namespace
}  // namespace envmap

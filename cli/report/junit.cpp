#include "junit.hpp"

#include <map>

#include <fmt/format.h>

#include "outcome.hpp"

namespace envmap::report {

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') ? ' ' : c;
    }
  }
  return out;
}

namespace {

std::string testcase(const Test& t) {
  std::string body = fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"{:.6f}\">\n",
                                 xmlEscape(t.group), xmlEscape(t.leaf), t.seconds);
  const std::string status = statusName(t.status);
  const std::string message =
      status + ": " + t.headline + (t.diagnosis.empty() ? "" : "; " + t.diagnosis);
  if (failsRun(t.status))  // fail, crash, timeout, unexpected-pass, ...
    body += fmt::format("      <failure type=\"{}\" message=\"{}\">{}</failure>\n", status,
                        xmlEscape(message), xmlEscape(t.detail));
  else if (!wasRun(t.status))
    body += fmt::format("      <skipped message=\"{}\"/>\n", xmlEscape(message));
  if (!t.out.empty()) body += fmt::format("      <system-out>{}</system-out>\n", xmlEscape(t.out));
  return body + "    </testcase>\n";
}

}  // namespace

std::string junitXml(const RunResults& run) {
  std::map<std::string, std::vector<const Test*>> byDriver;
  const std::vector<Test> tests = testsOf(run);
  for (const Test& t : tests) byDriver[t.driver].push_back(&t);
  std::string suites;
  size_t total = 0, failures = 0, skipped = 0;
  for (const auto& [driver, mine] : byDriver) {
    size_t f = 0, s = 0;
    double time = 0.0;
    std::string body;
    for (const Test* t : mine) {
      time += t->seconds;
      f += failsRun(t->status);
      s += !wasRun(t->status);
      body += testcase(*t);
    }
    suites += fmt::format(
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" skipped=\"{}\" "
        "time=\"{:.6f}\">\n{}  </testsuite>\n",
        xmlEscape(driver), mine.size(), f, s, time, body);
    total += mine.size(), failures += f, skipped += s;
  }
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"envmap-conform\" "
      "tests=\"{}\" failures=\"{}\" skipped=\"{}\">\n{}</testsuites>\n",
      total, failures, skipped, suites);
}

}  // namespace envmap::report

#include "junit.hpp"

#include <map>

#include <fmt/format.h>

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

std::string junitXml(const RunResults& run) {
  std::map<std::string, std::vector<const CaseRecord*>> byDriver;
  for (const CaseRecord& c : run.cases) byDriver[c.driver].push_back(&c);
  std::string suites;
  size_t tests = 0, failures = 0, skipped = 0;
  for (const auto& [driver, cases] : byDriver) {
    size_t f = 0, s = 0;
    double time = 0.0;
    std::string body;
    for (const CaseRecord* c : cases) {
      const double t = c->result.seconds();
      time += t;
      body += fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"{:.6f}\">\n",
                          xmlEscape(driver + "." + c->name), stageName(c->setup.stage), t);
      if (failsRun(c->status)) {  // fail, crash, timeout, unexpected-pass
        ++f;
        const std::string message =
            c->status + ": " +
            (!c->reason.empty()      ? c->reason
             : c->result.samples > 0 ? c->result.headline() + "; " + c->result.summary()
                                     : std::string("no samples"));
        body += fmt::format("      <failure type=\"{}\" message=\"{}\">{}</failure>\n", c->status,
                            xmlEscape(message), xmlEscape(c->result.report()));
      } else if (c->status == "skipped" || c->status == "not-run") {
        ++s;
        body += fmt::format("      <skipped message=\"{}\"/>\n",
                            xmlEscape(c->status + ": " + c->reason));
      }
      std::string out =
          c->status == "skipped" || c->status == "not-run" ? "" : c->result.summary() + "\n";
      for (const std::string& n : c->result.notes) out += n + "\n";
      if (!out.empty()) body += fmt::format("      <system-out>{}</system-out>\n", xmlEscape(out));
      body += "    </testcase>\n";
    }
    suites += fmt::format(
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" skipped=\"{}\" time=\"{:.6f}\">\n{} "
        " "
        "</testsuite>\n",
        xmlEscape(driver), cases.size(), f, s, time, body);
    tests += cases.size(), failures += f, skipped += s;
  }
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"envmap-conform\" "
      "tests=\"{}\" "
      "failures=\"{}\" skipped=\"{}\">\n{}</testsuites>\n",
      tests, failures, skipped, suites);
}

}  // namespace envmap::report

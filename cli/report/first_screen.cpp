#include "first_screen.hpp"

#include <map>

#include <fmt/format.h>

#include "junit.hpp"

namespace envmap::report {
namespace {

const auto& esc = xmlEscape;

size_t total(const Counts& c) {
  size_t n = 0;
  for (size_t k : c) n += k;
  return n;
}

// "512 pass, 3 fail, 5 skipped": the statuses present, in the table's order, each coloured.
std::string countsHtml(const Counts& c) {
  std::string out;
  for (const auto& [status, n] : present(c))
    out += fmt::format("{}<span class=\"s-{}\">{} {}</span>", out.empty() ? "" : ", ",
                       statusName(status), n, statusName(status));
  return out.empty() ? "none" : out;
}

std::string verdictLine(const RunResults& run, const std::vector<Test>& tests, const Tally& t) {
  const std::array<Counts, kTestKinds> all = totals(t);
  const std::string word = verdictWord(run, tests);
  std::string parts;
  for (int k = 0; k < kTestKinds; ++k)
    parts += fmt::format("<li>{} {}: {}</li>", total(all[k]), testKindName(TestKind(k)),
                         countsHtml(all[k]));
  const size_t failing = failuresOf(tests).size();
  return fmt::format(
      "<div id=\"verdict\" class=\"verdict {}\"><b>{}</b> &middot; {} drivers &middot; {}"
      "<ul>{}</ul></div>\n",
      word == "PASS" ? "v-pass" : "v-fail", word, run.drivers.size(),
      failing ? fmt::format("<a href=\"#failures\">{} failing</a>", failing)
              : std::string("nothing fails the run"),
      parts);
}

std::string summaryTable(const RunResults& run, const Tally& t) {
  std::map<std::string, uint64_t> samples;
  std::map<std::string, double> seconds, setup;
  for (const CaseRecord& c : run.cases) {
    setup[c.driver] += c.result.driver.setup;
    samples[c.driver] += c.result.samples;
    seconds[c.driver] += c.result.seconds();
  }
  std::string rows;
  for (const DriverIdentity& d : run.drivers) {
    const auto it = t.find(d.name);
    std::string cells;
    for (int k = 0; k < kTestKinds; ++k)
      cells += fmt::format("<td>{}</td>", it == t.end() ? "none" : countsHtml(it->second[k]));
    rows += fmt::format(
        "<tr><td><a href=\"#driver-{}\">{}</a></td><td>{}<br><small>{} &middot; {}</small></td>{}"
        "<td>{}</td><td>{:.1f} s</td><td>{:.1f} s</td></tr>\n",
        esc(d.name), esc(d.name), esc(d.device), esc(d.api), esc(d.driverVersion), cells,
        samples[d.name], seconds[d.name], setup[d.name]);
  }
  for (const auto& [name, reason] : run.unavailable)
    rows += fmt::format("<tr><td>{}</td><td colspan=7>not available: {}</td></tr>\n", esc(name),
                        esc(reason));
  return "<table><tr><th>driver</th><th>identity</th><th>cases</th><th>methods</th>"
         "<th>scenes</th><th>samples verified</th><th>time</th><th>of it set-up</th></tr>\n" +
         rows + "</table>\n";
}

std::string failuresSection(const RunResults& run, const std::vector<Test>& tests) {
  const std::vector<const Test*> failing = failuresOf(tests);
  if (failing.empty()) return "<p>Nothing fails the run.</p>\n";
  std::string items;
  for (size_t k = 0; k < failing.size() && k < kFailuresShown; ++k) {
    const Test& t = *failing[k];
    items += fmt::format(
        "<li class=\"failure\"><span class=\"s-{}\">{}</span> <code>{}</code>"
        "<br>{}{}<br><code class=\"repro\">{}</code>{}</li>\n",
        statusName(t.status), statusName(t.status), esc(t.id), esc(t.headline),
        t.diagnosis.empty() ? "" : "<br><b>Diagnosis:</b> " + esc(t.diagnosis),
        esc(reproCommand(run, t)),
        t.kind == TestKind::Case ? fmt::format(" <a href=\"#{}\">details</a>", esc(t.id)) : "");
  }
  if (failing.size() > kFailuresShown)
    items += fmt::format("<li>and {} more: failures.csv lists every one</li>\n",
                         failing.size() - kFailuresShown);
  return "<ol class=\"failures\">\n" + items + "</ol>\n";
}

}  // namespace

std::string firstScreen(const RunResults& run, const std::vector<Test>& tests,
                        const std::string& under) {
  const Tally t = tally(tests);
  const size_t failing = failuresOf(tests).size();
  return verdictLine(run, tests, t) + under +
         fmt::format(
             "<nav id=\"contents\"><a href=\"#summary\">Summary</a> &middot; <a "
             "href=\"#failures\">Failures ({})</a> &middot; <a href=\"#methods\">Speed against "
             "accuracy</a> &middot; <a href=\"#stability\">Stability</a> &middot; <a "
             "href=\"#scene\">The seed's scene</a> &middot; <a href=\"#heat\">Where on the "
             "cube</a> &middot; <a href=\"#cases\">Cases</a></nav>\n",
             failing) +
         "<h2 id=\"summary\">Summary</h2>\n" + summaryTable(run, t) +
         fmt::format("<h2 id=\"failures\">Failures ({})</h2>\n", failing) +
         failuresSection(run, tests);
}

}  // namespace envmap::report

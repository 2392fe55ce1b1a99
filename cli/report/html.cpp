#include "html.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "charts.hpp"
#include "first_screen.hpp"
#include "heat.hpp"
#include "junit.hpp"
#include "methods.hpp"

namespace envmap::report {
namespace {

namespace fs = std::filesystem;
const auto& esc = xmlEscape;

// The colour a status shows in.
std::string cls(Status s) {
  return s == Status::Pass             ? "pass"
         : failsRun(s)                 ? "fail"
         : s == Status::QualityWarning ? "qw"
         : isExpected(s)               ? "xf"
                                       : "";
}

std::string g3(double v) {
  return fmt::format("{:.3g}", v);  // inf, -inf and nan as words
}

std::string evidence(const CaseRecord& c) {
  std::string t = fmt::format("{} on {} ({})\n{}\n\n{}\n", c.name, c.driver, c.what,
                              statusName(c.status), c.result.report());
  for (const std::string& n : c.result.notes) t += "note: " + n + "\n";
  for (const StepResult& s : c.result.series)
    t += fmt::format(
        "step {} {}: {} samples, fail {}, quality-warning {}, worst {} bound units, {} ULP, "
        "NaN/Inf {}\n",
        g3(s.distance), c.distanceUnit, s.samples, s.counts[int(Verdict::Fail)],
        s.counts[int(Verdict::QualityWarning)], g3(s.maxBoundUnits), g3(s.maxUlps), s.nanOrInf);
  return t;
}

// Per operation: the chart, then a table sorted by the front (its points fastest first, then
// the rest from the most accurate), methods at equal accuracy said so.
std::string methodsSection(const fs::path& dir, const RunResults& run) {
  if (run.methods.empty()) return "<p>No methods were measured in this run.</p>\n";
  std::string out;
  for (const std::string op : {"reflect", "refract", "lookup"}) {
    std::vector<const MethodRecord*> ms;
    for (const MethodRecord& m : run.methods)
      if (m.result.operation == op && m.result.samplesPerSecond > 0) ms.push_back(&m);
    if (ms.empty()) continue;
    const std::string file = "charts/speed-" + op + ".svg";
    speedAccuracyChart(dir / file, op, ms);
    out += fmt::format(
        "<h3>{}</h3>\n<figure><img src=\"{}\" width=880 height=640 alt=\"{} speed against "
        "accuracy\"></figure>\n",
        op, file, op);
    const std::vector<size_t> front = paretoFront(ms);
    std::vector<size_t> order = front, rest;
    for (size_t k = 0; k < ms.size(); ++k)
      if (std::find(front.begin(), front.end(), k) == front.end()) rest.push_back(k);
    std::stable_sort(rest.begin(), rest.end(), [&](size_t a, size_t b) {
      return chartedError(ms[a]->result) < chartedError(ms[b]->result);
    });
    order.insert(order.end(), rest.begin(), rest.end());
    // Equal accuracy: the same p99.9 and maximum to three significant digits.
    std::map<std::string, std::vector<std::string>> equal;
    auto accuracy = [](const MethodResult& r) {
      return g3(chartedError(r)) + "/" + g3(std::isnan(r.degrees.max) ? r.ulps.max : r.degrees.max);
    };
    for (const MethodRecord* m : ms)
      equal[accuracy(m->result)].push_back(
          fmt::format("{} {}", methodLabel(m->result.setup), stageName(m->result.setup.stage)));
    std::string rows;
    for (size_t k : order) {
      const MethodRecord& m = *ms[k];
      const MethodResult& r = m.result;
      const auto onFront = std::find(front.begin(), front.end(), k);
      const size_t same = equal[accuracy(r)].size();
      rows += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1f}M</td><td>{}</td><td>{}</"
          "td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</"
          "td></tr>\n",
          onFront != front.end() ? fmt::format("<b>front {}</b>", onFront - front.begin() + 1)
                                 : std::string(),
          esc(methodLabel(r.setup)), esc(m.driver), stageName(r.setup.stage),
          r.samplesPerSecond / 1e6, g3(r.degrees.p50), g3(r.degrees.p999), g3(r.degrees.max),
          r.texelDegrees > 0 ? g3(r.degrees.p999 / r.texelDegrees) : "&ndash;", g3(r.ulps.p999),
          g3(r.ulps.max), g3(r.boundUnits.p999), g3(r.boundUnits.max),
          same > 1 ? fmt::format("{} points", same) : "",
          m.status == Status::Pass
              ? statusName(m.status)
              : fmt::format("<span class={}>{}</span>{}", cls(m.status), statusName(m.status),
                            r.fails ? fmt::format(" ({} samples fail)", r.fails) : ""));
    }
    out +=
        "<table><tr><th></th><th>method</th><th>driver</th><th>stage</th><th>samples/s</th>"
        "<th>p50 deg</th><th>p99.9 deg</th><th>max deg</th><th>p99.9 texels</th>"
        "<th>p99.9 ULP</th><th>max ULP</th><th>p99.9 bound units</th><th>max bound units</th>"
        "<th>equal accuracy</th><th>verdict</th></tr>\n" +
        rows + "</table>\n";
    std::string groups;
    for (const auto& [acc, names] : equal) {
      if (names.size() < 2) continue;
      std::set<std::string> distinct(names.begin(), names.end());
      groups += fmt::format("<li>{} deg (p99.9/max): {} points, {}</li>\n", esc(acc), names.size(),
                            esc(fmt::format("{}", fmt::join(distinct, ", "))));
    }
    if (!groups.empty())
      out += "<p>Methods at equal accuracy (drawn on top of each other):</p><ul>\n" + groups +
             "</ul>\n";
  }
  return "<p>The viewer's error: degrees between the ideal direction and the one that came back "
         "(a lookup: the returned texel's centre; reflect and refract: the vector); texels: "
         "that over the angular size of one texel of the map. ULPs and bound units: the error "
         "against the exact reference and the spec's bound.</p>\n" +
         out;
}

std::string stabilitySection(const fs::path& dir, const RunResults& run) {
  std::map<std::string, std::vector<const CaseRecord*>> sweeps;
  for (const CaseRecord& c : run.cases)
    if (!c.result.series.empty()) sweeps[c.name].push_back(&c);
  // The scene's sweeps, charted as cases are: scene/<sweep>-sweep, the viewer's error against
  // the one-texel budget of its map.
  std::vector<CaseRecord> scene;
  scene.reserve(run.scenes.size());
  for (const SceneRecord& s : run.scenes) {
    if (s.result.series.empty()) continue;
    CaseRecord c;
    c.driver = s.driver;
    c.name = fmt::format("scene/{}-sweep", sweepName(s.result.setup.sweep));
    c.what = s.result.label + ": its pixels by distance to where the method fails";
    c.distanceUnit = std::string(sweepUnit(s.result.setup.sweep));
    c.setup = lookupOf(s.result.setup);
    c.result.setup = c.setup;
    c.result.series = s.result.series;
    scene.push_back(std::move(c));
  }
  for (const CaseRecord& c : scene) sweeps[c.name].push_back(&c);
  std::string out;
  for (const auto& [name, runs] : sweeps) {
    std::string file = "charts/stability-" + name + ".svg";
    for (char& ch : file)
      if (ch == '/' && &ch != &file[6]) ch = '.';
    stabilityChart(dir / file, name, runs.front()->distanceUnit, runs);
    out += fmt::format(
        "<figure><img src=\"{}\" width=880 height=640 "
        "alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
        file, esc(name), esc(runs.front()->what));
    // Lookups: where the viewer's error leaves the budget of one texel of the map.
    const ProbeSetup& setup = runs.front()->result.setup;
    if (setup.kind != ProbeKind::Lookup && setup.kind != ProbeKind::Linear) continue;
    const double budget = setupTexelDegrees(setup);
    double leaves = 0.0, worst = 0.0;  // the farthest step beyond the budget, on any run
    for (const CaseRecord* c : runs)
      for (const StepResult& st : c->result.series)
        if (std::isfinite(st.maxDegrees)) {
          worst = std::max(worst, st.maxDegrees);
          if (st.maxDegrees > budget) leaves = std::max(leaves, st.distance);
        }
    if (worst == 0.0) continue;
    const std::string viewer = file.substr(0, file.size() - 4) + "-viewer.svg";
    viewerChart(dir / viewer, name, runs.front()->distanceUnit, runs, budget);
    out += fmt::format(
        "<figure><img src=\"{}\" width=880 height=640 alt=\"{} viewer's error\"><figcaption>{}: "
        "the viewer's error "
        "{}, worst {} deg ({} texels)</figcaption></figure>\n",
        viewer, esc(name), esc(methodLabel(setup)),
        leaves > 0 ? fmt::format("leaves the one-texel budget ({} deg) from {} {} on", g3(budget),
                                 g3(leaves), esc(runs.front()->distanceUnit))
                   : fmt::format("stays within the one-texel budget ({} deg)", g3(budget)),
        g3(worst), g3(worst / budget));
  }
  // Collapsed: dozens of charts, each opened on demand (the first screen loads without them).
  return out.empty() ? "<p>No sweeps ran.</p>\n"
                     : "<details><summary>Every sweep's chart</summary>" + out + "</details>\n";
}

// A section per driver, collapsed unless one of its cases fails the run.
std::string casesSection(const fs::path& dir, const RunResults& run, std::string& heatmaps) {
  std::map<std::string, std::string> rowsOf;
  std::map<std::string, size_t> failing, count;
  std::vector<std::string> order;
  for (const CaseRecord& c : run.cases) {
    if (!count[c.driver]++) order.push_back(c.driver);
    failing[c.driver] += failsRun(c.status);
    std::string& rows = rowsOf[c.driver];
    const CaseResult& r = c.result;
    std::string link;
    if (!r.worst.empty() || !r.notes.empty() || !r.series.empty()) {
      const std::string file = "cases/" + c.id() + ".txt";
      writeAtomically(dir / file, evidence(c));
      link = fmt::format("<a href=\"{}\">evidence</a>", file);
    }
    if (writeHeatMap(dir / ("heat/" + c.id() + ".png"), r.heat))
      heatmaps += fmt::format(
          "<figure class=heat><img src=\"heat/{}.png\" width=384 height=288 "
          "alt=\"{}\"><figcaption>{} &middot; {} "
          "&middot; "
          "{} &middot; <a href=\"cases/{}.txt\">worst samples</a></figcaption></figure>\n",
          c.id(), esc(c.id()), esc(c.driver), esc(c.name), stageName(c.setup.stage), c.id());
    rows += fmt::format(
        "<tr id=\"{}\"><td class={}>{}</td><td>{}</td><td "
        "title=\"{}\">{}</td><td>{}</td><td>{}</td>"
        "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        c.id(), cls(c.status),
        esc(statusName(c.status) + (!c.reason.empty()        ? ": " + c.reason
                                    : r.count(Verdict::Fail) ? ": " + r.headline()
                                                             : "")),
        esc(c.driver), esc(c.what), esc(c.name), stageName(c.setup.stage), r.samples,
        r.count(Verdict::Exact), r.count(Verdict::Allowed), r.count(Verdict::QualityWarning),
        r.count(Verdict::Fail), r.count(Verdict::Undefined), g3(r.maxBoundUnits), link);
  }
  std::string out;
  for (const std::string& d : order)
    out += fmt::format(
        "<details id=\"driver-{}\"{}><summary>{}: {} cases, {} failing the run</summary>"
        "<table><tr><th>status</th><th>driver</th><th>case</th><th>stage</th><th>samples</th>"
        "<th>exact</th><th>allowed</th><th>quality warning</th><th>fail</th><th>undefined</th>"
        "<th>worst bound units</th><th></th></tr>\n{}</table></details>\n",
        esc(d), failing[d] ? " open" : "", esc(d), count[d], failing[d], rowsOf[d]);
  return out;
}

constexpr const char* kStyle = R"css(
body { font-family: sans-serif; margin: 2em; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; }
.pass { color: #1a7f37; } .qw { color: #b35900; } .fail { color: #c62828; font-weight: bold; }
.xf { color: #6a5acd; }
.verdict { font-size: 1.2em; padding: 0.5em 1em; border-left: 0.5em solid; margin: 1em 0; }
.verdict ul { margin: 0.3em 0; font-size: 0.85em; } .verdict b { font-size: 1.4em; }
.v-pass { border-color: #1a7f37; background: #eef8f0; } .v-fail { border-color: #c62828; background: #fdecec; }
.v-pass b { color: #1a7f37; } .v-fail b { color: #c62828; }
[class^="s-"] { white-space: nowrap; } .s-pass { color: #1a7f37; } .s-quality-warning { color: #b35900; }
.s-fail, .s-crash, .s-timeout, .s-unexpected-pass, .s-nondeterministic, .s-position-dependent { color: #c62828; font-weight: bold; }
[class^="s-expected"] { color: #6a5acd; }
ol.failures li { margin: 0.6em 0; } code.repro { background: #f4f4f4; padding: 0.1em 0.3em; user-select: all; }
nav#contents { margin: 0.5em 0 1em; } details summary { cursor: pointer; font-weight: bold; margin: 0.4em 0; }
figure { display: inline-block; margin: 0.5em; vertical-align: top; } figure img { max-width: 880px; height: auto; }
figcaption { max-width: 880px; font-size: 0.9em; }
figure.heat img { width: 384px; image-rendering: pixelated; border: 1px solid #ccc; }
)css";

// Marks the page loaded only when every image (chart, heat map) decoded: the browser test
// reads #load-check.
// Images load on demand: each <img> holds its file in data-src, and an IntersectionObserver
// gives it its src when it comes within a screen of the view (a closed <details> shows none).
// Then the load check: the page marked loaded with its load time, once every image, each
// decoded once from its file, proved to be there (the browser test reads #load-check).
constexpr const char* kScript = R"js(
const onDemand = new IntersectionObserver(entries => entries.forEach(e => {
  if (!e.isIntersecting) return;
  e.target.src = e.target.dataset.src;
  onDemand.unobserve(e.target);
}), {rootMargin: '800px'});
document.querySelectorAll('img[data-src]').forEach(i => onDemand.observe(i));
window.addEventListener('load', () => {
  const check = document.getElementById('load-check');
  check.dataset.loadMs = Math.round(performance.now());
  const images = Array.from(document.querySelectorAll('img[data-src]'));
  Promise.all(images.map(i => new Promise(done => {
    const probe = new Image();
    probe.onload = () => done(probe.naturalWidth > 0 ? null : i.dataset.src);
    probe.onerror = () => done(i.dataset.src);
    probe.src = i.dataset.src;
  }))).then(results => {
    const broken = results.filter(r => r !== null);
    check.dataset.ok = broken.length === 0 ? 'yes' : 'no';
    check.textContent = broken.length === 0
        ? `loaded in ${check.dataset.loadMs} ms; all ${images.length} images present`
        : `missing: ${broken.join(', ')}`;
  });
});
)js";

// The seed's scene: per driver and material the cheapest setup meeting the budget, the chart of
// error against frame time, then each kept frame's three images, and every candidate.
// The scene images as PNG, on every core (each conversion has its own file and OpenImageIO
// objects); the first error is rethrown.
void convertAll(const std::vector<std::pair<fs::path, fs::path>>& work) {
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex mutex;
  auto convert = [&] {
    for (size_t k; (k = next++) < work.size();) try {
        // Once converted, the PPM (the scene's intermediate) is gone; a later rendering of the
        // same folder keeps the PNG.
        if (!fs::exists(work[k].first) && fs::exists(work[k].second)) continue;
        convertToPng(work[k].first, work[k].second);
        fs::remove(work[k].first);
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
      }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 1; t < std::max(1u, std::thread::hardware_concurrency()); ++t)
    threads.emplace_back(convert);
  convert();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

std::string scenesSection(const fs::path& dir, const RunResults& run) {
  if (run.scenes.empty()) return "<p>No scene was drawn in this run.</p>\n";
  std::string why;
  const std::string text = run.options.value("scene_budget", std::string("p99.9<=1deg"));
  const SceneBudget budget = parseBudget(text, why).value_or(SceneBudget{});
  std::map<std::string, std::vector<const SceneRecord*>> byMaterial;
  for (const SceneRecord& s : run.scenes)
    if (!s.result.setup.seedMap && s.result.setup.sweep == SceneSweep::None &&
        wasRun(s.result.status))
      byMaterial[s.result.setup.material].push_back(&s);
  std::string rows, charts;
  for (const auto& [material, recs] : byMaterial) {
    const std::string file = "charts/scene-" + material + ".svg";
    sceneChart(dir / file, material, recs, budget);
    charts += fmt::format(
        "<figure><img src=\"{}\" width=880 height=640 alt=\"{} error against frame "
        "time\"></figure>\n",
        file, esc(material));
    std::map<std::string, std::vector<SceneResult>> byDriver;
    for (const SceneRecord* r : recs) byDriver[r->driver].push_back(r->result);
    for (const auto& [driver, results] : byDriver) {
      const auto best = cheapestSetup(results, budget);
      if (!best) {
        rows += fmt::format(
            "<tr><td>{}</td><td>{}</td><td colspan=8>no candidate meets the "
            "budget</td></tr>\n",
            esc(driver), esc(material));
        continue;
      }
      const SceneResult& r = results[*best];
      const SceneSetup& s = r.setup;
      rows += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{} {} {}</td>"
          "<td>{}</td><td>{}</td><td>{:.3f} ms</td><td>{}</td></tr>\n",
          esc(driver), esc(material), r.triangles, s.perVertex ? "per vertex" : "per fragment",
          esc(r.label), s.mapSize, formatName(s.format),
          s.mipmapped ? "trilinear chain"
          : s.linear  ? "LINEAR"
                      : "NEAREST",
          g3(budget.measure(r)), g3(r.degrees.max), 1e3 * r.frameSeconds, statusName(r.status));
    }
  }
  std::string gallery, all;
  std::vector<std::pair<fs::path, fs::path>> conversions;  // ppm, png
  for (const SceneRecord& s : run.scenes) {
    const SceneResult& r = s.result;
    all += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.3f} ms</td><td class={}>{}</td>"
        "<td>{}</td></tr>\n",
        esc(s.driver), esc(r.label), r.triangles, 1e3 * r.frameSeconds, cls(r.status),
        statusName(r.status), esc(r.headline()));
    if (s.images.empty()) continue;
    std::string imgs;
    for (const char* kind : {"frame", "oracle", "heat"}) {
      const std::string png = fmt::format("{}-{}.png", s.images, kind);
      conversions.emplace_back(dir / fmt::format("{}-{}.ppm", s.images, kind), dir / png);
      imgs += fmt::format("<img src=\"{}\" alt=\"{}\" width={} height={}>", esc(png), kind,
                          2 * r.setup.view.width, 2 * r.setup.view.height);
    }
    gallery += fmt::format("<tr><td>{}<br>{}<br><small>{}</small></td><td>{}</td></tr>\n",
                           esc(s.driver), esc(r.label), esc(r.headline()), imgs);
  }
  convertAll(conversions);
  return fmt::format(
      "<p>The seed's shaders draw a reflective or refractive object (its triangles facing the "
      "eye), R or T per vertex and interpolated as the seed does, or per fragment; every pixel "
      "is judged against the exact scene: which triangles may cover it (sub-pixel snapping), "
      "the vector perspective-correct interpolation allows, and the texel the lookup of the "
      "driver's own vector may return. The viewer's error: degrees from the exact surface's "
      "direction (the true sphere) to the texel the driver returned (180 where it shows "
      "background for the object or the other side of the critical angle).</p>\n"
      "<h3>The cheapest setup that meets {}</h3>\n<p>Fewest triangles, then per vertex, then "
      "the smallest map, then NEAREST.</p>\n<table><tr><th>driver</th><th>material</th>"
      "<th>triangles</th><th>shading</th><th>setup</th><th>map</th><th>{} {}</th>"
      "<th>max deg</th><th>frame</th><th>verdict</th></tr>\n{}</table>\n{}"
      "<h3>Frames</h3>\n<p>Left: what the driver drew (the environment at the texel it "
      "returned); middle: the exact surface; right: the error (green within half a texel, "
      "yellow at one, red from two; white: background or the other side of the critical "
      "angle; magenta: outside what the spec allows).</p>\n<details><summary>The kept frames"
      "</summary><table>{}</table></details>\n"
      "<details><summary>Every setup drawn ({})</summary><table><tr><th>driver</th>"
      "<th>setup</th><th>triangles</th><th>frame</th><th>verdict</th><th>headline</th></tr>\n"
      "{}</table></details>\n",
      esc(budget.text()), esc(budget.quantile), budget.unitName(), rows, charts, gallery,
      run.scenes.size(), all);
}

std::string comparisonsSection(const RunResults& run) {
  std::string out;
  for (const nlohmann::json& c : run.comparisons) {
    std::string rows;
    for (const auto& ch : c.at("cases"))
      if (ch.at("kind") != "unchanged")
        rows += fmt::format(
            "<tr><td class={}>{}</td><td><a href=\"#{}\">{}</a></td><td>{}</td></tr>\n",
            ch.at("kind") == "regressed" ? "fail"
            : ch.at("kind") == "fixed"   ? "pass"
                                         : "",
            esc(ch.at("kind")), esc(ch.at("id")), esc(ch.at("id")), esc(ch.at("detail")));
    std::string counts;
    for (const auto& [kind, n] : c.at("counts").items())
      counts += fmt::format(" &middot; {} {}", n.get<size_t>(), esc(kind));
    out += fmt::format("<p>Against <code>{}</code> ({}){}</p>\n", esc(c.at("baseline")),
                       esc(c.at("driver")), counts);
    if (c.at("baseline_version") != c.at("run_version"))
      out += fmt::format("<p>The baseline's driver is {}; this run's is {}.</p>\n",
                         esc(c.at("baseline_version")), esc(c.at("run_version")));
    if (!rows.empty())
      out +=
          "<table><tr><th>change</th><th>case</th><th>what moved</th></tr>\n" + rows + "</table>\n";
  }
  return out.empty() ? "" : "<h2>Against the baselines</h2>\n" + out;
}

}  // namespace

void writeReport(const fs::path& dir, const RunResults& run) {
  for (const char* sub : {"charts", "heat", "cases"}) fs::create_directories(dir / sub);
  std::string heatmaps;
  const std::string cases = casesSection(dir, run, heatmaps);
  const std::vector<Test> tests = testsOf(run);
  const std::string html = fmt::format(
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>envmap-conform report</title>"
      "<style>{}</style></head><body>\n<h1>envmap-conform report</h1>\n"
      "{}\n{}<h2 id=\"methods\">Speed against accuracy</h2>\n{}\n"
      "<h2 id=\"stability\">Stability where methods fail</h2>\n{}\n"
      "<h2 id=\"scene\">The seed's scene</h2>\n{}\n<h2 id=\"heat\">Where on the cube</h2>\n"
      "<p>Blue: another texel than the reference (allowed); orange: outside the strict tier; red: "
      "outside the spec tier. Faces unfolded: +Y above; -X, +Z, +X, -Z across; -Y below.</p>\n{}\n"
      "<h2 id=\"cases\">Cases</h2>\n{}\n<script>{}</script>\n</body></html>\n",
      kStyle,
      firstScreen(
          run, tests,
          fmt::format("<p>envmap-conform {} &middot; the run {} &middot; started {} "
                      "&middot; finished {} &middot; <span id=\"load-check\" "
                      "data-ok=\"pending\">loading</span></p>\n",
                      esc(run.suiteVersion.empty() ? "(version not recorded)" : run.suiteVersion),
                      run.state == "complete" ? "ran every item" : esc(run.state), esc(run.started),
                      esc(run.finished))),
      comparisonsSection(run), methodsSection(dir, run), stabilitySection(dir, run),
      scenesSection(dir, run),
      heatmaps.empty()
          ? "<p>No sample took another texel or left a tier.</p>"
          : "<details><summary>The heat maps, a case each</summary>" + heatmaps + "</details>",
      cases, kScript);
  // Every image on demand (kScript): its src becomes data-src.
  std::string onDemand;
  for (size_t at = 0, next; at < html.size(); at = next + 9) {
    next = html.find("<img src=", at);
    if (next == std::string::npos) {
      onDemand += html.substr(at);
      break;
    }
    onDemand += html.substr(at, next - at) + "<img data-src=";
  }
  writeAtomically(dir / "report.html", onDemand);
}

}  // namespace envmap::report

#include "judge_command.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "envmap/driver.hpp"
#include "input.hpp"
#include "judge.hpp"
#include "junit.hpp"
#include "options.hpp"
#include "probe_command.hpp"
#include "render.hpp"
#include "results.hpp"
#include "run_command.hpp"

namespace envmap::cli {
namespace {

struct JudgeArgs {
  std::string probe, stage = "fragment", method = "builtin", input = "-", out, name = "judge";
  int size = 64, subTexelBits = 0;
  bool nonSeamless = false, summary = false;
};

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out;
  for (size_t start = 0;;) {
    const size_t comma = line.find(',', start);
    out.push_back(trim(std::string_view(line).substr(start, comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

// A CSV field as RFC 4180 writes it: quoted, inner quotes doubled, where it holds a comma, a
// quote or a line break (the detail column's vectors hold commas).
std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The rows of a probe CSV as the probe's inputs and the readback they stand for.
struct Readbacks {
  std::vector<glm::vec4> in, out;
  std::vector<int> lines;  // each sample's line in the file
};

// A parameterization's texel (method sphere-map ...) is layer,i,j of its image.
Readbacks readCsv(std::istream& text, const std::string& source, const ProbeSetup& setup,
                  int size) {
  const ProbeKind kind = setup.kind;
  const std::optional<Parameterization> map = parameterizationOf(setup.method);
  const MapLayout layout = map ? mapLayout(*map, setup.faceSize) : MapLayout{size, size, 6};
  const std::string header = probeCsvHeader(kind);
  const size_t columns = fields(header).size(), inputs = size_t(inputColumns(kind));
  Readbacks r;
  bool sawHeader = false;
  std::string line;
  for (int n = 1; std::getline(text, line); ++n) {
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    line = trim(line);
    if (line.empty()) continue;
    auto bad = [&](const std::string& what) {
      return InputError(fmt::format("{}:{}: {}", source, n, what));
    };
    if (!sawHeader) {
      if (line != header)
        throw bad(fmt::format("{} is not the header of a {} readback: expected '{}'", shown(line),
                              probeName(kind), header));
      sawHeader = true;
      continue;
    }
    // Counted before splitting: a line of a million commas is one error, not a million fields.
    const size_t found = size_t(std::count(line.begin(), line.end(), ',')) + 1;
    if (found != columns)
      throw bad(fmt::format("expected {} columns ({}), found {}", columns, header, found));
    const std::vector<std::string> f = fields(line);
    auto number = [&](size_t k) {
      const std::optional<float> v = parseNumber(f[k]);
      if (!v)
        throw bad(fmt::format("column {} ({}): {} is not a number", k + 1, fields(header)[k],
                              shown(f[k])));
      return *v;
    };
    std::vector<float> v;
    for (size_t k = 0; k < inputs; ++k) v.push_back(number(k));
    r.in.emplace_back(v[0], v[1], v[2], inputs == 7 ? v[6] : 0.0f);
    if (inputVec4s(kind) == 2) r.in.emplace_back(v[3], v[4], v[5], 0.0f);
    size_t k = inputs;
    if (filtersLinear(kind)) {
      r.out.emplace_back(number(k), number(k + 1), number(k + 2), number(k + 3));
    } else {
      if (!samplesCube(kind) || inputVec4s(kind) == 2) {  // the vector came back
        r.out.emplace_back(number(k), number(k + 1), number(k + 2), 0.0f);
        k += 3;
      }
      if (samplesCube(kind)) {  // the texel came back: face,i,j or none,,
        if (f[k] == "none") {
          if (!f[k + 1].empty() || !f[k + 2].empty())
            throw bad("'none' (no texel of the cube map) takes empty i and j");
          r.out.emplace_back(-1.0f);  // a value the cube map does not hold
        } else {
          auto index = [&](const std::string& s, int count) {
            char* stop = nullptr;
            const long i = std::strtol(s.c_str(), &stop, 10);
            if (s.empty() || stop != s.c_str() + s.size() || i < 0 || i >= count)
              throw bad(fmt::format("texel index {} is not in 0..{}", shown(s), count - 1));
            return int(i);
          };
          if (map) {
            r.out.emplace_back(float(index(f[k], layout.layers)),
                               float(index(f[k + 1], layout.width)),
                               float(index(f[k + 2], layout.height)), 1.0f);
          } else {
            const std::optional<Face> face = faceFromName(f[k]);
            if (!face) throw bad(fmt::format("{} is not a face (+X .. -Z) or none", shown(f[k])));
            r.out.push_back(
                encodeTexel(kind, {*face, index(f[k + 1], size), index(f[k + 2], size)}, size));
          }
        }
      }
    }
    r.lines.push_back(n);
  }
  if (!sawHeader) throw InputError(fmt::format("{}: no header line ('{}')", source, header));
  return r;
}

void judgeFile(const JudgeArgs& opt) {
  const ProbeKind kind = *probeFromName(opt.probe);
  const ProbeSetup setup{kind, *stageFromName(opt.stage), opt.size, !opt.nonSeamless,
                         *methodFromName(opt.method)};
  if (!methodApplies(kind, setup.method))
    throw InputError(fmt::format("--method {} is not a way of writing {}", opt.method, opt.probe));
  if (!opt.out.empty()) checkOutDir(opt.out, "--out");
  const int size = cubeSize(kind, opt.size);
  Readbacks r;
  if (opt.input == "-") {
    r = readCsv(std::cin, "<stdin>", setup, size);
  } else {
    checkInFile(opt.input, "input");
    std::ifstream in(opt.input);
    r = readCsv(in, opt.input, setup, size);
  }
  DriverIdentity id{opt.name, "readbacks from " + opt.input, opt.name, "", opt.subTexelBits};
  const JudgeOptions judge = JudgeOptions::forDriver(id).forSetup(setup);
  CaseResult result = judgeCase(setup, r.in, r.out, judge, 0, 1);
  result.name = "judge/" + opt.probe;

  const size_t in = inputVec4s(kind), out = outputVec4s(kind);
  if (!opt.summary) {
    std::string csv = "line,verdict,bound_units,detail\n";
    for (size_t s = 0; s < r.lines.size(); ++s) {
      const SampleVerdict v = judgeSample(setup, &r.in[s * in], &r.out[s * out], judge);
      const bool plain = v.verdict == Verdict::Exact || v.verdict == Verdict::Undefined;
      csv += fmt::format(
          "{},{},{:.3g},{}\n", r.lines[s], verdictName(v.verdict), v.boundUnits,
          csvField(plain ? "" : describeSample(setup, &r.in[s * in], &r.out[s * out], judge)));
    }
    std::fwrite(csv.data(), 1, csv.size(), stdout);
  }
  const std::string status = report::statusOf(result);
  fmt::print("{}judge: {}: {} ({} samples; {})\n", opt.summary ? "" : "# ", opt.input, status,
             result.samples, result.headline());
  if (!opt.out.empty()) {
    report::RunResults run;
    run.state = "complete";
    run.started = run.finished = report::nowIso8601();
    run.options = {{"judge", opt.input}, {"probe", opt.probe}, {"size", opt.size}};
    run.drivers.push_back(id);
    report::CaseRecord c;
    c.driver = opt.name, c.name = result.name, c.setup = setup, c.status = status;
    c.what = "readbacks judged from " + opt.input;
    c.result = std::move(result);
    run.cases.push_back(std::move(c));
    const std::filesystem::path dir = opt.out;
    createOutDir(dir, "--out");
    report::writeAtomically(dir / "results.json", report::toJson(run).dump(1) + "\n");
    report::writeAtomically(dir / "junit.xml", report::junitXml(run));
    if (auto why = report::renderReport(dir / "results.json", dir))
      fmt::print(stderr, "envmap-conform: no report.html: {}\n", *why);
  }
  if (report::failsRun(status)) throw RunFailed(1);
}

}  // namespace

void addJudgeCommand(CLI::App& app) {
  auto opt = std::make_shared<JudgeArgs>();
  CLI::App* sub = app.add_subcommand(
      "judge", "judge readbacks made elsewhere, given in the CSV that `probe` prints");
  sub->add_option("--probe", opt->probe, "the probe the readbacks answer")
      ->required()
      ->check(CLI::IsMember(probeNames()));
  sub->add_option("--size", opt->size, "the cube face size N of the lookups")
      ->check(wholeIn(1, 1 << 14))
      ->capture_default_str();
  sub->add_option("--stage", opt->stage, "the stage that ran them (a label)")
      ->check(CLI::IsMember(stageNames()))
      ->capture_default_str();
  sub->add_option("--method", opt->method, "how the shader wrote it (mediump: relaxed tier)")
      ->check(CLI::IsMember(methodNames()))
      ->capture_default_str();
  sub->add_flag("--non-seamless", opt->nonSeamless, "linear probes: judge as clamped at edges");
  sub->add_option("--sub-texel-bits", opt->subTexelBits,
                  "the device's subTexelPrecisionBits (0: not reported, as GL)")
      ->check(wholeIn(0, 32))
      ->capture_default_str();
  sub->add_option("--name", opt->name, "the implementation's name in results")
      ->capture_default_str();
  sub->add_flag("--summary", opt->summary, "one line, not a verdict per row");
  sub->add_option("--out", opt->out, "write results.json, junit.xml and report.html here")
      ->check(nonEmptyPath("folder"));
  sub->add_option("input", opt->input, "the CSV (default: standard input)")->capture_default_str();
  sub->callback([opt] { judgeFile(*opt); });
}

}  // namespace envmap::cli

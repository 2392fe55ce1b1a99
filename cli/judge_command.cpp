#include "judge_command.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "envmap/driver.hpp"
#include "exits.hpp"
#include "input.hpp"
#include "judge.hpp"
#include "junit.hpp"
#include "options.hpp"
#include "readbacks.hpp"
#include "render.hpp"
#include "results.hpp"

namespace envmap::cli {
namespace {

struct JudgeArgs {
  std::string probe, stage = "fragment", method = "builtin", input = "-", out, name = "judge";
  std::string format, compare = "less-or-equal";  // format: rgba32f, d32f for compare
  std::string wrap = "clamp-to-edge";
  int layers = 0;
  float arrayLayer = 0.0f;
  int size = 64, subTexelBits = 0;
  bool nonSeamless = false, summary = false;
};

void judgeFile(const JudgeArgs& opt) {
  const ProbeKind kind = *probeFromName(opt.probe);
  const TexelFormat format = opt.format.empty() ? defaultFormat(kind) : *formatFromName(opt.format);
  ProbeSetup setup{
      kind,  *stageFromName(opt.stage), opt.size, !opt.nonSeamless, *methodFromName(opt.method),
      format};
  setup.compare = *compareOpFromName(opt.compare);
  setup.wrap = *wrapFromName(opt.wrap);
  setup.cubeLayers = opt.layers;
  setup.arrayLayer = opt.arrayLayer;
  if (!methodApplies(kind, setup.method))
    throw InputError(fmt::format("--method {} is not a way of writing {}", opt.method, opt.probe));
  // the format, the depth cube's size and the array
  if (!opt.format.empty() || compares(kind) || opt.layers > 0)
    if (auto why = unsupportedMethod(setup)) throw InputError(*why);
  if (!opt.out.empty()) checkOutDir(opt.out, "--out");
  const int size = cubeSize(kind, opt.size);
  Readbacks r;
  if (opt.input == "-") {
    r = readReadbacks(std::cin, "<stdin>", setup, size);
  } else {
    checkInFile(opt.input, "input");
    std::ifstream in(opt.input);
    r = readReadbacks(in, opt.input, setup, size);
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
  const Status status = report::statusOf(result);
  fmt::print("{}judge: {}: {} ({} samples; {})\n", opt.summary ? "" : "# ", opt.input,
             statusName(status), result.samples, result.headline());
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
    report::writeRunOutputs(dir, run);
  }
  if (failsRun(status)) throw RunFailed(1);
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
  sub->add_flag("--non-seamless", opt->nonSeamless,
                "judge as without seamless filtering: each face alone, its wrap mode applied");
  sub->add_option("--wrap", opt->wrap,
                  "the sampler's wrap mode, applied within the face with --non-seamless")
      ->check(CLI::IsMember(wrapNames()))
      ->capture_default_str();
  sub->add_option("--layers", opt->layers,
                  "a cube map array of this many cubes: lookup, linear and gather lines hold the "
                  "layer coordinate after x,y,z, as `probe --layers` writes them")
      ->check(wholeIn(0, 2048));
  sub->add_option(
      "--array-layer", opt->arrayLayer,
      "with --layers, the compare and mip probes: the layer coordinate of every lookup");
  sub->add_option("--format", opt->format,
                  "the cube's texel format (default rgba32f; the compare probes' d32f or d16)")
      ->check(CLI::IsMember(formatNames()));
  sub->add_option("--compare", opt->compare, "compare probes: the compare function")
      ->check(CLI::IsMember(compareOpNames()))
      ->capture_default_str();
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

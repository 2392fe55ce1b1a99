#include "charts.hpp"

#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

namespace envmap::report {
namespace {

// One PLplot SVG page; PLplot keeps global state, so charts are drawn one at a time.
class Page {
 public:
  explicit Page(const std::filesystem::path& svg) {
    plsdev("svg");
    plsfnam(svg.string().c_str());
    plsetopt("geometry", "880x640");
    plscolbg(255, 255, 255);
    plscol0(1, 40, 40, 40);    // axes and labels
    plscol0(2, 31, 119, 180);  // first driver
    plscol0(3, 214, 39, 40);   // failures, second driver
    plscol0(4, 44, 160, 44);
    plscol0(5, 255, 127, 14);
    plinit();
    plschr(0.0, 0.8);
  }
  ~Page() { plend(); }
};

int colourOf(size_t series) {
  return series % 2 ? 4 : 2;
}  // red (3) marks failures

// A legend line under the plot, in the series' colour.
void legend(int line, int colour, const std::string& text) {
  plcol0(colour);
  plmtex("b", 4.4 + 1.1 * line, 0.0, 0.0, text.c_str());
}

// Log10 of a positive value, pinned at `floor` for zero and small ones. Infinite and NaN values
// stay non-finite: Scale pins them at the top of the axis.
double lg(double v, double floor) {
  return std::isnan(v) ? v : std::log10(std::max(v, floor));
}

// A log10 axis range from the finite values, padded to whole decades; with no finite value,
// [-1, 1]. Non-finite values are drawn at `offScale()`, just under the top, marked as off scale.
struct Scale {
  double lo = -1.0, hi = 1.0;
  bool anyOff = false;
  explicit Scale(const std::vector<double>& v) {
    bool any = false;
    for (double x : v) {
      if (!std::isfinite(x)) {
        anyOff = true;
        continue;
      }
      lo = any ? std::min(lo, x) : x;
      hi = any ? std::max(hi, x) : x;
      any = true;
    }
    if (!any) lo = -1.0, hi = 1.0;
    lo = std::floor(lo - 0.25);
    hi = std::ceil(hi + 0.25) + (anyOff ? 1.0 : 0.0);  // a decade of room for the off-scale row
  }
  double offScale() const { return hi - 0.3; }
  double at(double x) const { return std::isfinite(x) ? x : offScale(); }
};

// The off-scale row: a dotted line just under the top, labelled, for infinite or NaN values.
void offScaleRow(const Scale& xs, const Scale& ys) {
  if (!ys.anyOff) return;
  PLFLT lx[2] = {xs.lo, xs.hi}, ly[2] = {ys.offScale(), ys.offScale()};
  plcol0(3);
  pllsty(3);
  plline(2, lx, ly);
  pllsty(1);
  plptex(xs.lo, ys.offScale() + 0.08, 1.0, 0.0, 0.0, "  off scale: infinite or NaN error");
}

// Logarithmic axes over log10 ranges, with room under the plot for the legend lines.
void axes(double x0, double x1, double y0, double y1) {
  pladv(0);
  plvpor(0.1, 0.95, 0.26, 0.92);
  plwind(x0, x1, y0, y1);
  plcol0(1);
  plbox("bcnstl", 0.0, 0, "bcnstvl", 0.0, 0);
}

}  // namespace

void speedAccuracyChart(const std::filesystem::path& svg, const std::string& operation,
                        const std::vector<const MethodRecord*>& methods) {
  const bool lookup = operation == "lookup";
  const double floor = lookup ? 1e-7 : 0.5;
  std::vector<double> x, y;
  for (const MethodRecord* m : methods) {
    x.push_back(lg(m->result.samplesPerSecond, 1.0));
    y.push_back(lg(lookup ? m->result.mismatchRate : m->result.p999Ulps, floor));
  }
  if (x.empty()) return;
  const Scale xs(x), ys(y);
  for (double& v : x) v = xs.at(v);
  for (double& v : y) v = ys.at(v);
  Page page(svg);
  axes(xs.lo, xs.hi, ys.lo, ys.hi);
  offScaleRow(xs, ys);
  pllab("", lookup ? "texel mismatch rate (1e-7: none)" : "p99.9 error, ULPs (normwise)",
        fmt::format("{}: speed against accuracy", operation).c_str());
  plmtex("b", 3.0, 0.5, 0.5, "samples per second (driver time only, median)");
  std::map<std::string, size_t> drivers;
  for (size_t k = 0; k < methods.size(); ++k) {
    const MethodRecord& m = *methods[k];
    const size_t d = drivers.emplace(m.driver, drivers.size()).first->second;
    plcol0(colourOf(d));
    PLFLT px = x[k], py = y[k];
    plpoin(1, &px, &py, m.result.setup.stage == Stage::Fragment ? 4 : 11);  // circle / diamond
  }
  int line = 0;
  for (const auto& [name, d] : drivers) legend(line++, colourOf(d), name);
  legend(line, 1, "circle: fragment, diamond: compute; dashed: the Pareto front, its points named");
  // The Pareto front: from the fastest point, each point more accurate than all faster ones.
  std::vector<size_t> order(methods.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return x[a] > x[b]; });
  std::vector<PLFLT> fx, fy;
  double best = INFINITY;
  plcol0(1);
  for (size_t k : order)
    if (y[k] < best) {
      best = y[k];
      fx.push_back(x[k]);
      fy.push_back(y[k]);
      const MethodResult& r = methods[k]->result;
      plptex(x[k], y[k], 1.0, 0.0, 0.0,
             fmt::format("  {} ({}, {})", methodName(r.setup.method), methods[k]->driver,
                         stageName(r.setup.stage))
                 .c_str());
    }
  plwidth(2.0);
  pllsty(2);
  plline(int(fx.size()), fx.data(), fy.data());
  pllsty(1);
}

void stabilityChart(const std::filesystem::path& svg, const std::string& caseName,
                    const std::string& distanceUnit, const std::vector<const CaseRecord*>& runs) {
  std::vector<double> xs, ys;
  for (const CaseRecord* c : runs)
    for (const StepResult& s : c->result.series) {
      xs.push_back(lg(s.distance, 1e-30));
      ys.push_back(lg(s.maxBoundUnits, 1e-6));
    }
  if (xs.empty()) return;
  const Scale sx(xs);
  Scale sy(ys);
  sy.hi = std::max(sy.hi, 1.0);
  Page page(svg);
  axes(sx.lo, sx.hi, sy.lo, sy.hi);
  offScaleRow(sx, sy);
  pllab("", "worst bound units per step (1e-6: exact)",
        fmt::format("{}: error against distance to the failure point", caseName).c_str());
  plmtex("b", 3.0, 0.5, 0.5, distanceUnit.c_str());
  PLFLT lx[2] = {sx.lo, sx.hi}, ly[2] = {0.0, 0.0};  // 1 bound unit: the spec's limit
  pllsty(2);
  plline(2, lx, ly);
  pllsty(1);
  std::map<std::string, size_t> drivers;
  for (const CaseRecord* c : runs) drivers.emplace(c->driver, drivers.size());
  for (const auto& [name, d] : drivers)
    legend(int(d), colourOf(d), name + " (solid: fragment, dashed: compute)");
  legend(int(drivers.size()), 3,
         "x: a step with failures; dashed across: 1 bound unit, the spec's limit");
  for (size_t k = 0; k < runs.size(); ++k) {
    const CaseRecord& c = *runs[k];
    std::vector<PLFLT> x, y;
    for (const StepResult& s : c.result.series) {
      x.push_back(sx.at(lg(s.distance, 1e-30)));
      y.push_back(sy.at(lg(s.maxBoundUnits, 1e-6)));
      if (s.counts[int(Verdict::Fail)] > 0) {
        plcol0(3);
        PLFLT px = x.back(), py = y.back();
        plpoin(1, &px, &py, 5);  // x: a failing step
      }
    }
    plcol0(colourOf(drivers[c.driver]));
    pllsty(c.setup.stage == Stage::Compute ? 2 : 1);
    plline(int(x.size()), x.data(), y.data());
    pllsty(1);
  }
}

}  // namespace envmap::report

#include "charts.hpp"

#include <plplot/plplot.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "methods.hpp"

namespace envmap::report {
namespace {

constexpr int kDriverColour0 = 4;  // colour map 0 entries 4 .. 11: the drivers

// One PLplot SVG page; PLplot keeps global state, so charts are drawn one at a time.
class Page {
 public:
  explicit Page(const std::filesystem::path& svg) {
    plsdev("svg");
    plsfnam(svg.string().c_str());
    plsetopt("geometry", "880x640");
    plscolbg(255, 255, 255);
    plscol0(1, 40, 40, 40);   // axes and labels
    plscol0(3, 214, 39, 40);  // failures
    // One colour per driver (colourOf), none of them the failures' red.
    static constexpr int kDriverRgb[][3] = {{31, 119, 180},  {44, 160, 44}, {255, 127, 14},
                                            {148, 103, 189}, {140, 86, 75}, {227, 119, 194},
                                            {127, 127, 127}, {23, 190, 207}};
    for (int k = 0; k < 8; ++k)
      plscol0(kDriverColour0 + k, kDriverRgb[k][0], kDriverRgb[k][1], kDriverRgb[k][2]);
    plinit();
    plschr(0.0, 0.8);
  }
  ~Page() { plend(); }
};

int colourOf(size_t series) {
  return kDriverColour0 + int(series % 8);
}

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

double chartedError(const MethodResult& m) {
  return std::isnan(m.degrees.p999) ? m.ulps.p999 : m.degrees.p999;
}

std::vector<size_t> paretoFront(const std::vector<const MethodRecord*>& methods) {
  std::vector<size_t> order(methods.size()), front;
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const MethodResult &x = methods[a]->result, &y = methods[b]->result;
    return x.samplesPerSecond != y.samplesPerSecond ? x.samplesPerSecond > y.samplesPerSecond
                                                    : chartedError(x) < chartedError(y);
  });
  double best = INFINITY;
  for (size_t k : order)
    if (const double e = chartedError(methods[k]->result); e < best) {
      best = e;
      front.push_back(k);
    }
  return front;
}

void speedAccuracyChart(const std::filesystem::path& svg, const std::string& operation,
                        const std::vector<const MethodRecord*>& methods) {
  const bool degrees = !methods.empty() && !std::isnan(methods[0]->result.degrees.p999);
  const double floor = degrees ? 1e-7 : 0.5;
  std::vector<double> x, y, top, all;
  for (const MethodRecord* m : methods) {
    const MethodResult& r = m->result;
    x.push_back(lg(r.samplesPerSecond, 1.0));
    y.push_back(lg(chartedError(r), floor));
    top.push_back(lg(degrees ? r.degrees.max : r.ulps.max, floor));
    all.push_back(y.back());
    all.push_back(top.back());
  }
  if (x.empty()) return;
  const Scale xs(x), ys(all);
  for (double& v : x) v = xs.at(v);
  for (double& v : y) v = ys.at(v);
  for (double& v : top) v = ys.at(v);
  Page page(svg);
  axes(xs.lo, xs.hi, ys.lo, ys.hi);
  offScaleRow(xs, ys);
  pllab("",
        degrees ? "viewer's error, degrees: p99.9 (bar to max)" : "p99.9 error, ULPs (normwise)",
        fmt::format("{}: speed against accuracy", operation).c_str());
  plmtex("b", 3.0, 0.5, 0.5, "samples per second (driver time only, median)");
  std::map<std::string, size_t> drivers;
  for (size_t k = 0; k < methods.size(); ++k) {
    const MethodRecord& m = *methods[k];
    const size_t d = drivers.emplace(m.driver, drivers.size()).first->second;
    plcol0(colourOf(d));
    PLFLT px = x[k], py = y[k], bx[2] = {x[k], x[k]}, by[2] = {y[k], top[k]};
    plline(2, bx, by);
    plpoin(1, &px, &py, m.result.setup.stage == Stage::Fragment ? 4 : 11);  // circle / diamond
  }
  int line = 0;
  std::string names;
  for (const auto& [name, d] : drivers) legend(line++, colourOf(d), name);
  legend(line++, 1,
         "circle: fragment, diamond: compute; dashed: the Pareto front, its points named");
  legend(line, 1, "points at equal accuracy overlap: the table below lists them");
  const std::vector<size_t> front = paretoFront(methods);
  std::vector<PLFLT> fx, fy;
  // Names right of their point (left of it in the right third), each at least a line below
  // the one above it where their spans overlap, so none covers another.
  const double lineHeight = (ys.hi - ys.lo) / 20.0;
  std::vector<std::array<double, 3>> placed;  // x0, x1, y of each name
  plcol0(1);
  for (size_t k : front) {
    fx.push_back(x[k]);
    fy.push_back(y[k]);
    const MethodResult& r = methods[k]->result;
    const std::string text = fmt::format(" {} ({}, {}) ", methodLabel(r.setup), methods[k]->driver,
                                         stageName(r.setup.stage));
    const double width = (xs.hi - xs.lo) * double(text.size()) / 70.0;  // 70 characters across
    // Right of the point where it fits, else left of it, else from the plot's left edge.
    const bool left = x[k] + width > xs.hi;
    const double anchor = left ? std::max(x[k], xs.lo + width) : x[k];
    const double x0 = left ? anchor - width : anchor, x1 = left ? anchor : anchor + width;
    // A line free of the names placed so far, going down from the point's height (up from
    // it when the bottom is reached); each pass moves one way only, so it ends.
    auto freeLine = [&](double step) {
      double ty = y[k];
      for (bool moved = true; moved;) {
        moved = false;
        for (const auto& p : placed)
          if (p[0] < x1 && x0 < p[1] && std::fabs(p[2] - ty) < 0.99 * lineHeight) {
            ty = step < 0 ? std::min(ty, p[2] - lineHeight) : std::max(ty, p[2] + lineHeight);
            moved = true;
          }
      }
      return ty;
    };
    double ty = freeLine(-1.0);
    if (ty < ys.lo + 0.5 * lineHeight) ty = freeLine(1.0);
    placed.push_back({x0, x1, ty});
    plptex(anchor, ty, 1.0, 0.0, left ? 1.0 : 0.0, text.c_str());
  }
  plwidth(2.0);
  pllsty(2);
  plline(int(fx.size()), fx.data(), fy.data());
  pllsty(1);
}

namespace {

// Error against distance, a line per (driver, stage), failing steps marked, `limit` drawn
// across: the common body of the sweep charts.
void seriesChart(const std::filesystem::path& svg, const std::string& title,
                 const std::string& yLabel, const std::string& distanceUnit,
                 const std::vector<const CaseRecord*>& runs, double (*value)(const StepResult&),
                 double floor, double limit, const std::string& limitText) {
  std::vector<double> xs, ys;
  for (const CaseRecord* c : runs)
    for (const StepResult& s : c->result.series) {
      xs.push_back(lg(s.distance, 1e-30));
      ys.push_back(lg(value(s), floor));
    }
  if (xs.empty()) return;
  const Scale sx(xs);
  Scale sy(ys);
  // The limit's line on the log axis, clamped to the floor like the values (a limit of 0
  // would be log10(0) = -inf: an axis without end).
  const double limitLg = lg(limit, floor);
  sy.hi = std::max(sy.hi, std::ceil(limitLg + 0.25));
  sy.lo = std::min(sy.lo, std::floor(limitLg - 0.25));
  Page page(svg);
  axes(sx.lo, sx.hi, sy.lo, sy.hi);
  offScaleRow(sx, sy);
  pllab("", yLabel.c_str(), title.c_str());
  plmtex("b", 3.0, 0.5, 0.5, distanceUnit.c_str());
  PLFLT lx[2] = {sx.lo, sx.hi}, ly[2] = {limitLg, limitLg};
  pllsty(2);
  plline(2, lx, ly);
  pllsty(1);
  std::map<std::string, size_t> drivers;
  for (const CaseRecord* c : runs) drivers.emplace(c->driver, drivers.size());
  for (const auto& [name, d] : drivers)
    legend(int(d), colourOf(d), name + " (solid: fragment, dashed: compute)");
  legend(int(drivers.size()), 3, "x: a step with failures; dashed across: " + limitText);
  for (size_t k = 0; k < runs.size(); ++k) {
    const CaseRecord& c = *runs[k];
    std::vector<PLFLT> x, y;
    for (const StepResult& s : c.result.series) {
      x.push_back(sx.at(lg(s.distance, 1e-30)));
      y.push_back(sy.at(lg(value(s), floor)));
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

}  // namespace

void stabilityChart(const std::filesystem::path& svg, const std::string& caseName,
                    const std::string& distanceUnit, const std::vector<const CaseRecord*>& runs) {
  seriesChart(
      svg, fmt::format("{}: error against distance to the failure point", caseName),
      "worst bound units per step (1e-6: exact)", distanceUnit, runs,
      [](const StepResult& s) { return s.maxBoundUnits; }, 1e-6, 1.0,
      "1 bound unit, the spec's limit");
}

void viewerChart(const std::filesystem::path& svg, const std::string& caseName,
                 const std::string& distanceUnit, const std::vector<const CaseRecord*>& runs,
                 double budgetDegrees) {
  seriesChart(
      svg, fmt::format("{}: the viewer's error against distance", caseName),
      "worst viewer's error per step, degrees", distanceUnit, runs,
      [](const StepResult& s) { return s.maxDegrees; }, 1e-7, budgetDegrees,
      fmt::format("the budget, one texel of the map ({:.3g} deg)", budgetDegrees));
}

void sceneChart(const std::filesystem::path& svg, const std::string& material,
                const std::vector<const SceneRecord*>& scenes, const SceneBudget& budget) {
  const double floor = 1e-3;
  std::vector<double> x, y;
  for (const SceneRecord* s : scenes) {
    x.push_back(lg(s->result.frameSeconds * 1e3, 1e-3));
    y.push_back(lg(budget.measure(s->result), floor));
  }
  if (x.empty()) return;
  const Scale xs(x);
  Scale ys(y);
  const double limitLg = lg(budget.limit, floor);  // a budget of 0: the floor, not -inf
  ys.hi = std::max(ys.hi, std::ceil(limitLg + 0.25));
  ys.lo = std::min(ys.lo, std::floor(limitLg - 0.25));
  Page page(svg);
  axes(xs.lo, xs.hi, ys.lo, ys.hi);
  offScaleRow(xs, ys);
  pllab("",
        fmt::format("viewer's error, {} {}", budget.quantile, budget.texels ? "texels" : "deg")
            .c_str(),
        fmt::format("the seed's scene, {}: error against frame time", material).c_str());
  plmtex("b", 3.0, 0.5, 0.5, "frame time, ms (the draw, median)");
  PLFLT lx[2] = {xs.lo, xs.hi}, ly[2] = {limitLg, limitLg};
  plcol0(3);
  pllsty(2);
  plline(2, lx, ly);
  pllsty(1);
  std::map<std::string, std::vector<size_t>> drivers;
  for (size_t k = 0; k < scenes.size(); ++k) drivers[scenes[k]->driver].push_back(k);
  size_t d = 0;
  for (const auto& [name, idx] : drivers) {
    plcol0(colourOf(d));
    std::vector<SceneResult> results;
    for (size_t k : idx) {
      PLFLT px = xs.at(x[k]), py = ys.at(y[k]);
      plpoin(1, &px, &py, scenes[k]->result.setup.perVertex ? 4 : 11);  // circle / diamond
      results.push_back(scenes[k]->result);
    }
    // The front: fastest first, each point more accurate than every faster one.
    std::vector<size_t> order = idx;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return x[a] < x[b]; });
    std::vector<PLFLT> fx, fy;
    double best = INFINITY;
    for (size_t k : order)
      if (y[k] < best) best = y[k], fx.push_back(xs.at(x[k])), fy.push_back(ys.at(y[k]));
    pllsty(2);
    plline(int(fx.size()), fx.data(), fy.data());
    pllsty(1);
    if (const auto c = cheapestSetup(results, budget)) {
      PLFLT px = xs.at(x[idx[*c]]), py = ys.at(y[idx[*c]]);
      plssym(0.0, 2.5);
      plpoin(1, &px, &py, 4);
      plssym(0.0, 1.0);
    }
    legend(int(d), colourOf(d),
           name + ": dashed, its Pareto front; large ring, the cheapest in budget");
    ++d;
  }
  legend(int(d), 1,
         "circle: per vertex, diamond: per fragment; dashed red: the budget " + budget.text());
}

}  // namespace envmap::report

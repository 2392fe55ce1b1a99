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

// The legend under the plot: each entry's line (solid 1, dashed 2; 0 none) and marker (a
// glyph, as the plot draws it; null none) in its colour, then its text.
struct LegendEntry {
  std::string text;
  int colour;
  int lineStyle = 0;
  const char* symbol = nullptr;
};

void mark(double x, double y, const char* glyph);

// Drawn last: it takes a viewport of its own under the plot, in one column or two.
void drawLegend(const std::vector<LegendEntry>& entries) {
  const int n = int(entries.size());
  if (n == 0) return;
  const int columns = n > 4 ? 2 : 1, rows = (n + columns - 1) / columns;
  plvpor(0.1, 0.95, 0.01, 0.17);
  plwind(0.0, 1.0, 0.0, 1.0);
  plschr(0.0, 0.65);
  for (int k = 0; k < n; ++k) {
    const LegendEntry& e = entries[k];
    const double x = 0.5 * (k / rows), y = 1.0 - (k % rows + 0.5) / std::max(rows, 4);
    plcol0(e.colour);
    if (e.lineStyle) {
      PLFLT lx[2] = {x, x + 0.045}, ly[2] = {y, y};
      pllsty(e.lineStyle);
      plwidth(1.5);
      plline(2, lx, ly);
      plwidth(1.0);
      pllsty(1);
    }
    if (e.symbol) mark(x + 0.0225, y, e.symbol);
    plptex(x + 0.055, y, 1.0, 0.0, 0.0, e.text.c_str());
  }
  plschr(0.0, 0.8);
}

// The markers: a glyph each, drawn with plstring so that the legend shows the same one.
constexpr const char* kCircle = "\u25cf";   // ●
constexpr const char* kDiamond = "\u25c6";  // ◆
constexpr const char* kCross = "\u2715";    // ✕
constexpr const char* kRing = "\u25cb";     // ○

void mark(double x, double y, const char* glyph) {
  PLFLT px = x, py = y;  // the glyph centred on the point
  plstring(1, &px, &py, glyph);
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
    // Fitted to the data in quarter decades, a little room each side, with at least one whole
    // decade inside so that the axis has a labelled tick.
    lo = std::floor((lo - 0.15) * 4.0) / 4.0;
    hi = std::ceil((hi + 0.15) * 4.0) / 4.0;
    if (std::ceil(lo) > std::floor(hi)) {
      if (std::ceil(lo) - hi < lo - std::floor(lo))
        hi = std::ceil(lo);
      else
        lo = std::floor(lo);
    }
    hi += anyOff ? 1.0 : 0.0;  // a decade of room for the off-scale row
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
  // Per driver: the choice is among the ways of writing the operation, not between drivers.
  std::map<std::string, std::vector<size_t>> byDriver;
  for (size_t k = 0; k < methods.size(); ++k) byDriver[methods[k]->driver].push_back(k);
  std::vector<size_t> front;
  for (auto& [driver, order] : byDriver) {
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
  }
  return front;
}

namespace {

// Where values of 0 go on a log axis: a decade below the smallest positive finite value (so
// the axis spans the data, not a fixed floor), or `otherwise` when there is none.
double zeroFloor(const std::vector<double>& values, double otherwise) {
  double least = INFINITY;
  for (double v : values)
    if (v > 0 && std::isfinite(v)) least = std::min(least, v);
  return std::isfinite(least) ? std::pow(10.0, std::floor(std::log10(least)) - 1.0) : otherwise;
}

// The row of the values that are 0, dotted and named, when there are any.
void zeroRow(const Scale& xs, double floorLg, bool any) {
  if (!any) return;
  PLFLT lx[2] = {xs.lo, xs.hi}, ly[2] = {floorLg, floorLg};
  plcol0(1);
  pllsty(3);
  plline(2, lx, ly);
  pllsty(1);
  plptex(xs.lo, floorLg + 0.08, 1.0, 0.0, 0.0, "  0 (exact)");
}

// Labels next to their points, kept off every marker and off each other: the first free spot
// of a few around the point, else the nearest free line below or above it.
class Labels {
 public:
  Labels(const Scale& xs, const Scale& ys, const std::vector<double>& x,
         const std::vector<double>& y)
      : xs_(xs), ys_(ys), line_((ys.hi - ys.lo) / 24.0), char_((xs.hi - xs.lo) / 90.0) {
    for (size_t k = 0; k < x.size(); ++k)  // each marker as an obstacle
      taken_.push_back({x[k] - char_, x[k] + char_, y[k] - 0.5 * line_, y[k] + 0.5 * line_});
  }
  void place(double x, double y, const std::string& text) {
    const double w = char_ * double(text.size()) + char_;
    const double dx[] = {1.2, 1.2, -1.2, -1.2, 0.0, 0.0}, dy[] = {0.6, -0.6, 0.6, -0.6, 1.2, -1.2};
    for (int k = 0; k < 6; ++k) {
      const double x0 = dx[k] >= 0 ? x + dx[k] * char_ : x + dx[k] * char_ - w,
                   yc = y + dy[k] * line_;
      if (x0 < xs_.lo || x0 + w > xs_.hi || yc < ys_.lo || yc > ys_.hi) continue;
      if (free(x0, x0 + w, yc)) return put(x0, w, yc, text);
    }
    const double x0 = std::clamp(x + 1.2 * char_, xs_.lo, xs_.hi - w);
    for (int step = 1; step < 48; ++step)
      for (double yc : {y - step * line_, y + step * line_})
        if (yc > ys_.lo && yc < ys_.hi && free(x0, x0 + w, yc)) return put(x0, w, yc, text);
    put(x0, w, y, text);
  }

 private:
  bool free(double x0, double x1, double yc) const {
    for (const auto& b : taken_)
      if (b[0] < x1 && x0 < b[1] && b[2] < yc + 0.5 * line_ && yc - 0.5 * line_ < b[3])
        return false;
    return true;
  }
  void put(double x0, double w, double yc, const std::string& text) {
    taken_.push_back({x0, x0 + w, yc - 0.5 * line_, yc + 0.5 * line_});
    plptex(x0, yc - 0.25 * line_, 1.0, 0.0, 0.0, text.c_str());
  }
  const Scale &xs_, &ys_;
  double line_, char_;
  std::vector<std::array<double, 4>> taken_;  // x0, x1, y0, y1
};

}  // namespace

void speedAccuracyChart(const std::filesystem::path& svg, const std::string& operation,
                        const std::vector<const MethodRecord*>& methods) {
  if (methods.empty()) return;
  const bool degrees = !std::isnan(methods[0]->result.degrees.p999);
  std::vector<double> raw;
  for (const MethodRecord* m : methods)
    raw.push_back(chartedError(m->result)),
        raw.push_back(degrees ? m->result.degrees.max : m->result.ulps.max);
  const double floor = zeroFloor(raw, degrees ? 1e-7 : 0.5);
  std::vector<double> x, y, top, all;
  bool zeros = false;
  for (const MethodRecord* m : methods) {
    const MethodResult& r = m->result;
    x.push_back(lg(r.samplesPerSecond, 1.0));
    y.push_back(lg(chartedError(r), floor));
    top.push_back(lg(degrees ? r.degrees.max : r.ulps.max, floor));
    zeros = zeros || chartedError(r) == 0.0;
    all.push_back(y.back());
    all.push_back(top.back());
  }
  const Scale xs(x), ys(all);
  for (double& v : x) v = xs.at(v);
  for (double& v : y) v = ys.at(v);
  for (double& v : top) v = ys.at(v);
  Page page(svg);
  axes(xs.lo, xs.hi, ys.lo, ys.hi);
  offScaleRow(xs, ys);
  zeroRow(xs, std::log10(floor), zeros);
  pllab("",
        degrees ? "viewer's error, degrees: p99.9 (bar to max)" : "p99.9 error, ULPs (normwise)",
        fmt::format("{}: speed against accuracy", operation).c_str());
  plmtex("b", 3.0, 0.5, 0.5, "samples per second (driver time only, median)");
  std::map<std::string, size_t> drivers;
  for (const MethodRecord* m : methods) drivers.emplace(m->driver, drivers.size());
  for (size_t k = 0; k < methods.size(); ++k) {
    const MethodRecord& m = *methods[k];
    plcol0(colourOf(drivers[m.driver]));
    PLFLT bx[2] = {x[k], x[k]}, by[2] = {y[k], top[k]};
    plline(2, bx, by);
    mark(x[k], y[k], m.result.setup.stage == Stage::Fragment ? kCircle : kDiamond);
  }
  // Each driver's front dashed in its colour, its points numbered as the table numbers them.
  const std::vector<size_t> front = paretoFront(methods);
  Labels labels(xs, ys, x, y);
  for (const auto& [name, d] : drivers) {
    std::vector<PLFLT> fx, fy;
    plcol0(colourOf(d));
    for (size_t n = 0; n < front.size(); ++n)
      if (methods[front[n]]->driver == name) {
        fx.push_back(x[front[n]]), fy.push_back(y[front[n]]);
        labels.place(x[front[n]], y[front[n]], fmt::format("{}", n + 1));
      }
    pllsty(2);
    plline(int(fx.size()), fx.data(), fy.data());
    pllsty(1);
  }
  std::vector<LegendEntry> legend;
  for (const auto& [name, d] : drivers) legend.push_back({name, colourOf(d), 2, nullptr});
  legend.push_back({"fragment", 1, 0, kCircle});
  legend.push_back({"compute", 1, 0, kDiamond});
  legend.push_back({"dashed: each driver's front (numbers: the table's)", 1, 0, nullptr});
  drawLegend(legend);
}

namespace {

// Error against distance, a line per (driver, stage), failing steps marked, `limit` drawn
// across: the common body of the sweep charts. Runs whose series are identical (the same
// steps, values and failures) are drawn once, and the legend names them together.
void seriesChart(const std::filesystem::path& svg, const std::string& title,
                 const std::string& yLabel, const std::string& distanceUnit,
                 const std::vector<const CaseRecord*>& runs, double (*value)(const StepResult&),
                 double defaultFloor, double limit, const std::string& limitText) {
  std::vector<double> raw, xs, ys;
  for (const CaseRecord* c : runs)
    for (const StepResult& s : c->result.series) raw.push_back(value(s));
  const double floor = std::min(zeroFloor(raw, defaultFloor), limit > 0 ? limit / 10 : 1.0);
  bool zeros = false;
  for (const CaseRecord* c : runs)
    for (const StepResult& s : c->result.series) {
      xs.push_back(lg(s.distance, 1e-30));
      ys.push_back(lg(value(s), floor));
      zeros = zeros || value(s) == 0.0;
    }
  if (xs.empty()) return;
  const Scale sx(xs);
  Scale sy(ys);
  // The limit's line on the log axis, clamped to the floor like the values (a limit of 0
  // would be log10(0) = -inf: an axis without end).
  const double limitLg = lg(limit, floor);
  sy.hi = std::max(sy.hi, limitLg + 0.25);
  sy.lo = std::min(sy.lo, limitLg - 0.25);
  Page page(svg);
  axes(sx.lo, sx.hi, sy.lo, sy.hi);
  offScaleRow(sx, sy);
  zeroRow(sx, std::log10(floor), zeros);
  pllab("", yLabel.c_str(), title.c_str());
  plmtex("b", 3.0, 0.5, 0.5, distanceUnit.c_str());
  PLFLT lx[2] = {sx.lo, sx.hi}, ly[2] = {limitLg, limitLg};
  plcol0(3);
  pllsty(2);
  plline(2, lx, ly);
  pllsty(1);
  std::map<std::string, size_t> drivers;
  for (const CaseRecord* c : runs) drivers.emplace(c->driver, drivers.size());
  // The runs grouped by their series, in the order they come.
  std::vector<std::pair<std::string, std::vector<const CaseRecord*>>> groups;
  for (const CaseRecord* c : runs) {
    std::string key;
    for (const StepResult& s : c->result.series)
      key += fmt::format("{:a} {:a} {};", s.distance, value(s), s.counts[int(Verdict::Fail)] > 0);
    auto it =
        std::find_if(groups.begin(), groups.end(), [&](const auto& g) { return g.first == key; });
    if (it == groups.end())
      groups.push_back({key, {c}});
    else
      it->second.push_back(c);
  }
  std::vector<LegendEntry> legend;
  bool anyFail = false;
  for (const auto& [key, members] : groups) {
    const CaseRecord& c = *members.front();
    std::vector<PLFLT> x, y;
    for (const StepResult& s : c.result.series) {
      x.push_back(sx.at(lg(s.distance, 1e-30)));
      y.push_back(sy.at(lg(value(s), floor)));
      if (s.counts[int(Verdict::Fail)] > 0) {
        plcol0(3);
        mark(x.back(), y.back(), kCross);
        anyFail = true;
      }
    }
    const int style = c.setup.stage == Stage::Compute ? 2 : 1;
    plcol0(colourOf(drivers[c.driver]));
    pllsty(style);
    plline(int(x.size()), x.data(), y.data());
    pllsty(1);
    // A driver with both stages in the group is named alone, else with its stage.
    std::map<std::string, std::vector<std::string>> stagesOf;
    std::vector<std::string> order;
    for (const CaseRecord* m : members) {
      if (!stagesOf.contains(m->driver)) order.push_back(m->driver);
      stagesOf[m->driver].emplace_back(stageName(m->setup.stage));
    }
    std::vector<std::string> names;
    for (const std::string& driver : order)
      names.push_back(stagesOf[driver].size() > 1
                          ? driver
                          : fmt::format("{} {}", driver, stagesOf[driver].front()));
    legend.push_back(
        {(members.size() > 1 ? fmt::format("identical, drawn once: {}", fmt::join(names, ", "))
                             : names.front()),
         colourOf(drivers[c.driver]), style, nullptr});
  }
  if (anyFail) legend.push_back({"a step with failures", 3, 0, kCross});
  legend.push_back({limitText, 3, 2, nullptr});
  drawLegend(legend);
}

}  // namespace

void stabilityChart(const std::filesystem::path& svg, const std::string& caseName,
                    const std::string& distanceUnit, const std::vector<const CaseRecord*>& runs) {
  seriesChart(
      svg, fmt::format("{}: error against distance to the failure point", caseName),
      "worst bound units per step", distanceUnit, runs,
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
  ys.hi = std::max(ys.hi, limitLg + 0.25);
  ys.lo = std::min(ys.lo, limitLg - 0.25);
  Page page(svg);
  axes(xs.lo, xs.hi, ys.lo, ys.hi);
  offScaleRow(xs, ys);
  pllab("", fmt::format("viewer's error, {} {}", budget.quantile, budget.unitName()).c_str(),
        fmt::format("the seed's scene, {}: error against frame time", material).c_str());
  plmtex("b", 3.0, 0.5, 0.5, "frame time, ms (the draw, median)");
  PLFLT lx[2] = {xs.lo, xs.hi}, ly[2] = {limitLg, limitLg};
  plcol0(3);
  pllsty(2);
  plline(2, lx, ly);
  pllsty(1);
  std::map<std::string, std::vector<size_t>> drivers;
  for (size_t k = 0; k < scenes.size(); ++k) drivers[scenes[k]->driver].push_back(k);
  std::vector<LegendEntry> legend;
  size_t d = 0;
  for (const auto& [name, idx] : drivers) {
    plcol0(colourOf(d));
    std::vector<SceneResult> results;
    for (size_t k : idx) {
      mark(xs.at(x[k]), ys.at(y[k]), scenes[k]->result.setup.perVertex ? kCircle : kDiamond);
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
      plschr(0.0, 2.2);
      mark(xs.at(x[idx[*c]]), ys.at(y[idx[*c]]), kRing);
      plschr(0.0, 0.8);
    }
    legend.push_back({name + ": dashed, its Pareto front", colourOf(d), 2, nullptr});
    ++d;
  }
  legend.push_back({"the cheapest setup within the budget", 1, 0, kRing});
  legend.push_back({"per vertex", 1, 0, kCircle});
  legend.push_back({"per fragment", 1, 0, kDiamond});
  legend.push_back({"the budget " + budget.text(), 3, 2, nullptr});
  drawLegend(legend);
}

}  // namespace envmap::report

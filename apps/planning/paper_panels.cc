#include "paper_panels.h"

#include "bench_stats.h"
#include "number_format.h"
#include "rope/charts/series_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>

namespace rope::paper {

namespace {

namespace ch = rope::charts;
using nlohmann::json;
using rope::sim::RunRecord;
using rope::sim::bench::mean;
using rope::sim::bench::num;
using rope::sim::bench::stddev;

// Text size of the figures' panels: their legends list up to seven methods.
constexpr double kPanelFont = 0.72;

ch::Rgb lighter(ch::Rgb c) {
  return {static_cast<std::uint8_t>((c.r + 2 * 255) / 3),
          static_cast<std::uint8_t>((c.g + 2 * 255) / 3),
          static_cast<std::uint8_t>((c.b + 2 * 255) / 3)};
}

ch::Rgb methodColor(const std::string& m) {
  static const std::map<std::string, std::size_t> k{{kRopeOnInformed, 5},
                                                    {"rrt-rope", 5},
                                                    {"rrt-rope-paper", 7},
                                                    {"rrt", 4},
                                                    {"rrt-star", 1},
                                                    {"rrt-connect-eps", 3},
                                                    {"informed-rrt-star", 0},
                                                    {"informed-rrt-star-noeps", 2},
                                                    {"a-star", 6},
                                                    {"partial-shortcut", 0},
                                                    {"partial-shortcut-noeps", 3},
                                                    {"partial-shortcut-rrt", 1},
                                                    {"node-pruning", 4},
                                                    {"elastic-strips", 2}};
  const auto it = k.find(m);
  return ch::paletteColor(it == k.end() ? 7 : it->second);
}

// A chart with nothing to draw gets a note, on a fixed range.
void noteIfEmpty(ch::Chart& c, bool empty, const std::string& what) {
  if (empty) c.addText(0.05, 0.5, "no exact runs: " + what);
}
ch::ChartOptions emptyRange(ch::ChartOptions o) {
  o.x.min = 0.0;
  o.x.max = 1.0;
  o.y.min = 0.0;
  o.y.max = 1.0;
  o.x.log = o.y.log = false;
  return o;
}

// A panel's options: the panels' font, its title and the axes' labels.
ch::ChartOptions panelOptions(const std::string& title, const std::string& x_label,
                              const std::string& y_label) {
  ch::ChartOptions o;
  o.font_scale = kPanelFont;
  o.title = title;
  o.x.label = x_label;
  o.y.label = y_label;
  return o;
}

// The panel of `o` when there are no exact runs of `what`.
ch::Chart emptyPanel(const ch::ChartOptions& o, const std::string& what) {
  ch::Chart c(emptyRange(o));
  noteIfEmpty(c, true, what);
  return c;
}

// The exact runs' processing times (at least 1 us, for the log axis) and costs.
void timesAndCosts(const std::vector<const RunRecord*>& rs, std::vector<double>& x,
                   std::vector<double>& y) {
  for (const auto* r : rs) {
    if (!isExact(*r)) continue;
    x.push_back(std::max(r->total_s, 1e-6));
    y.push_back(r->stats.cost_m);
  }
}

// ---- Fig. 6 ----------------------------------------------------------------------------------
// RRT-Rope on Informed RRT*'s path: its runs, and their moving average over the processing time
// with one s.d. shaded.
void addRopeOnInformed(ch::Chart& c, const Runs& runs, const std::string& world,
                       std::size_t window) {
  std::vector<double> x, y;
  timesAndCosts(pick(runs, "fig6", world, kRopeOnInformed), x, y);
  const ch::Rgb col = methodColor(kRopeOnInformed);
  if (!x.empty()) c.addPoints("", x, y, lighter(col), 0.35);
  if (x.size() < 2) return;
  const auto ma = ch::movingAverage(x, y, std::max<std::size_t>(2, std::min(window, x.size())));
  std::vector<double> lo, hi;
  for (std::size_t i = 0; i < ma.x.size(); ++i) {
    lo.push_back(ma.mean[i] - ma.sd[i]);
    hi.push_back(ma.mean[i] + ma.sd[i]);
  }
  if (ma.x.size() >= 2) {
    c.addBand("", ma.x, lo, hi, col, 0.25);
    c.addLine("RRT-Rope on Informed RRT*'s path (d = 0.6 m)", ma.x, ma.mean, col, 3.0);
  }
}

// An anytime planner's best cost at each budget, mean +/- s.d. over the seeds.
void addAnytime(ch::Chart& c, const Runs& runs, const std::string& world, const std::string& m) {
  std::vector<std::pair<double, double>> xy;
  for (const auto* r : pick(runs, "fig6", world, m)) {
    if (isExact(*r)) xy.emplace_back(r->value, r->stats.cost_m);
  }
  const auto g = groupByX(xy);
  const ch::Rgb col = methodColor(m);
  if (g.x.size() >= 2) {
    c.addBand("", g.x, g.lo, g.hi, col, 0.18);
    c.addLine(m, g.x, g.mean, col, 2.0);
  } else if (g.x.size() == 1) {
    c.addPoints(m, g.x, g.mean, col, 0.8);
  }
}

// A one-shot planner: one point per run, the mean larger.
void addOneShot(ch::Chart& c, const Runs& runs, const std::string& world, const std::string& m) {
  std::vector<double> x, y;
  timesAndCosts(pick(runs, "fig6", world, m), x, y);
  if (x.empty()) return;
  const ch::Rgb col = methodColor(m);
  c.addPoints("", x, y, lighter(col), 0.35);
  c.addPoints(m + " (mean)", {mean(x)}, {mean(y)}, col, 1.1);
}

// ---- Fig. 7 ----------------------------------------------------------------------------------
void addSeEllipse(ch::Chart& c, const std::string& legend, const MeanPoint& p, ch::Rgb col,
                  const std::string& text) {
  if (p.ts.empty()) return;
  if (p.ts.size() >= 2) {
    const auto e = ch::standardErrorEllipse(p.ts, p.cs, 1.0);
    // On the log time axis an ellipse must stay right of 0: else only its centre is drawn.
    if (e.cx - std::max(e.a, e.b) > 0.0) {
      c.addEllipse(legend, e.cx, e.cy, e.a, e.b, e.angle_rad, col, text, 0.2);
      c.addPoints("", {p.t_ms}, {p.cost}, col, 0.4);
      return;
    }
  }
  c.addPoints(legend, {p.t_ms}, {p.cost}, col, 0.8);
  if (!text.empty()) c.addText(p.t_ms, p.cost, " " + text, col);
}

// ---- Fig. 8 ----------------------------------------------------------------------------------
// The moving average of y over x with one s.d. shaded, taken on log10(y) (a geometric mean,
// the band times/divided by the geometric s.d.): the counts of Fig. 8 span decades, on a log axis.
void logBandOver(ch::Chart& c, const std::vector<double>& x, const std::vector<double>& y,
                 std::size_t window, ch::Rgb col, const std::string& label) {
  if (x.empty()) return;
  std::vector<double> ly;
  for (const double v : y) ly.push_back(std::log10(v));
  const auto ma = ch::movingAverage(x, ly, std::max<std::size_t>(1, std::min(window, x.size())));
  if (ma.x.size() < 2) return;
  std::vector<double> mid, lo, hi;
  for (std::size_t i = 0; i < ma.x.size(); ++i) {
    mid.push_back(std::pow(10.0, ma.mean[i]));
    lo.push_back(std::pow(10.0, ma.mean[i] - ma.sd[i]));
    hi.push_back(std::pow(10.0, ma.mean[i] + ma.sd[i]));
  }
  c.addBand("", ma.x, lo, hi, col, 0.22);
  c.addLine(label, ma.x, mid, col, 2.5);
}

// One preset's n_rope and m_rope over delta, in the palette colours `red` and `blue`.
void addCounts(ch::Chart& c, const std::vector<DeltaRow>& rows, const std::string& who,
               std::size_t window, std::size_t red, std::size_t blue) {
  std::vector<double> d, n, m;
  for (const auto& r : rows) {
    d.push_back(r.delta);
    n.push_back(std::max(r.n_rope, 1.0));
    m.push_back(std::max(r.m_rope, 1.0));
  }
  logBandOver(c, d, n, window, ch::paletteColor(red), "tree nodes n_rope, " + who);
  logBandOver(c, d, m, window, ch::paletteColor(blue), "path waypoints m_rope, " + who);
}

// Eq. 4 with the mean rope cost, ceil(c / delta) + 1 waypoints (the ends counted), and the
// fit of eq. 6 when it is positive at every delta.
void addEquations(ch::Chart& c, const std::vector<DeltaRow>& def) {
  std::map<double, std::vector<double>> cost_at;
  for (const auto& r : def) cost_at[r.delta].push_back(r.cost);
  std::vector<double> x, y;
  for (const auto& [d, cs] : cost_at) {
    x.push_back(d);
    y.push_back(std::ceil(mean(cs) / d) + 1.0);
  }
  if (x.size() >= 2) c.addLine("eq. 4: ceil(c_rope / delta) + 1", x, y, ch::Rgb{0, 0, 0}, 1.2);
  const Eq6Fit f = fitEq6(def);
  if (!std::isfinite(f.k2) || x.size() < 2) return;
  std::vector<double> fy;
  bool positive = true;
  for (const double d : x) {
    fy.push_back(f.k2 / d + f.k3 / (d * d));
    positive = positive && fy.back() > 0;
  }
  if (positive) {
    c.addLine("eq. 6 fit K2/d + K3/d^2 (R^2 " + num(f.r2, 3) + ")", x, fy, ch::Rgb{120, 120, 120},
              1.2);
  }
}

// ---- Fig. 9 ----------------------------------------------------------------------------------
// y over delta: the runs as dots, and their moving average of `window` runs with one s.d.
// shaded. With `log`, on log10(y) (a geometric mean, times/divided by the geometric s.d.), as
// the times span orders of magnitude over delta. Returns the moving average (of y itself).
ch::MovingStats addBand(ch::Chart& c, const std::vector<double>& delta,
                        const std::vector<double>& y, std::size_t window, ch::Rgb color,
                        const std::string& label, bool log) {
  std::vector<double> ly = y;
  if (log) {
    for (double& v : ly) v = std::log10(v);
  }
  auto ma = ch::movingAverage(delta, ly, window);
  std::vector<double> lo, hi;
  for (std::size_t i = 0; i < ma.x.size(); ++i) {
    lo.push_back(log ? std::pow(10.0, ma.mean[i] - ma.sd[i]) : ma.mean[i] - ma.sd[i]);
    hi.push_back(log ? std::pow(10.0, ma.mean[i] + ma.sd[i]) : ma.mean[i] + ma.sd[i]);
    if (log) ma.mean[i] = std::pow(10.0, ma.mean[i]);
  }
  c.addPoints("", delta, y, lighter(color), 0.35);
  if (ma.x.size() >= 2) {
    c.addBand("", ma.x, lo, hi, color, 0.22);
    c.addLine(label, ma.x, ma.mean, color, 2.5);
  }
  return ma;
}

// Where delta is written along the cost-time curve: a few places, none closer to another than
// 8% of the chart (log time across, cost up).
std::vector<std::size_t> deltaMarks(const ch::MovingStats& ma_total, const ch::MovingStats& ma_cost,
                                    const std::vector<double>& total_ms,
                                    const std::vector<double>& cost) {
  const std::size_t n = ma_total.x.size();
  const auto [t_lo, t_hi] = std::minmax_element(total_ms.begin(), total_ms.end());
  const auto [c_lo, c_hi] = std::minmax_element(cost.begin(), cost.end());
  const double span_t = std::max(1e-9, std::log10(*t_hi) - std::log10(*t_lo));
  const double span_c = std::max(1e-9, *c_hi - *c_lo);
  std::vector<std::size_t> marks;
  for (const std::size_t i : {std::size_t{0}, n - 1, n / 4, n / 2, (3 * n) / 4}) {
    bool clear = true;
    for (const std::size_t j : marks) {
      const double dt = (std::log10(ma_total.mean[i]) - std::log10(ma_total.mean[j])) / span_t;
      const double dc = (ma_cost.mean[i] - ma_cost.mean[j]) / span_c;
      clear = clear && std::hypot(dt, dc) > 0.08;
    }
    if (clear) marks.push_back(i);
  }
  return marks;
}

// Fig. 9's third panel: the runs' cost against their total time, and the two moving averages
// over delta against each other, delta written at a few places.
ch::Chart tradePanel(const std::string& world, const std::vector<double>& total_ms,
                     const std::vector<double>& cost, const ch::MovingStats& ma_total,
                     const ch::MovingStats& ma_cost) {
  ch::ChartOptions o =
      panelOptions(world + ": cost against time", "total time (ms)", "path cost (m)");
  o.x.log = true;
  ch::Chart c(o);
  c.addPoints("runs", total_ms, cost, ch::Rgb{170, 170, 170}, 0.35);
  if (ma_total.x.size() < 2) return c;
  c.addLine("moving average over delta", ma_total.mean, ma_cost.mean, ch::paletteColor(4), 3.0);
  for (const std::size_t i : deltaMarks(ma_total, ma_cost, total_ms, cost)) {
    c.addPoints("", {ma_total.mean[i]}, {ma_cost.mean[i]}, ch::paletteColor(4), 0.6);
    c.addText(ma_total.mean[i], ma_cost.mean[i], "  delta " + num(ma_total.x[i], 3) + " m",
              ch::paletteColor(4));
  }
  return c;
}

}  // namespace

ch::Chart fig6Panel(const Runs& runs, const std::string& world, std::size_t window) {
  ch::ChartOptions o = panelOptions(world, "processing time (s)", "path cost (m)");
  o.x.log = true;
  if (!anyExact(runs, "fig6", world)) return emptyPanel(o, "fig6");
  ch::Chart c(o);
  addRopeOnInformed(c, runs, world, window);
  for (const auto& m : kAnytime) addAnytime(c, runs, world, m);
  for (const auto& m : kOneShot) addOneShot(c, runs, world, m);
  return c;
}

ch::Chart fig7Panel(const Runs& runs, const std::string& world) {
  ch::ChartOptions o =
      panelOptions(world, "processing time, search + shortening (ms)", "path cost (m)");
  o.x.log = true;
  if (!anyExact(runs, "fig7", world)) return emptyPanel(o, "fig7");
  ch::Chart c(o);
  for (const auto& m : kShorteners) {
    const ch::Rgb col = methodColor(m);
    bool first = true;
    std::vector<double> lx, ly;
    for (const auto& [it, rs] : byValue(pick(runs, "fig7", world, m))) {
      const MeanPoint p = meanPoint(rs);
      if (p.ts.empty()) continue;
      addSeEllipse(c, first ? m : "", p, col, std::to_string(static_cast<long long>(it)));
      lx.push_back(p.t_ms);
      ly.push_back(p.cost);
      first = false;
    }
    if (lx.size() >= 2) c.addLine("", lx, ly, lighter(col), 1.0);
  }
  for (const auto& m : kRopes) {
    const MeanPoint p = meanPoint(pick(runs, "fig7", world, m));
    addSeEllipse(c, m == "rrt-rope" ? "RRT-Rope (default)" : "RRT-Rope (paper-exact)", p,
                 methodColor(m), "");
  }
  return c;
}

ch::Chart fig8Panel(const Runs& runs, const std::string& world, std::size_t window) {
  ch::ChartOptions o =
      panelOptions(world, "delta (m)", "count (log axis, geometric moving average)");
  o.y.log = true;
  const auto def = deltaRows(runs, world, "rrt-rope");
  const auto pap = deltaRows(runs, world, "rrt-rope-paper");
  if (def.empty() && pap.empty()) return emptyPanel(o, "delta");
  ch::Chart c(o);
  addCounts(c, def, "default", window, 5, 4);
  addCounts(c, pap, "paper-exact", window, 6, 1);
  if (!def.empty()) addEquations(c, def);
  return c;
}

Fig9Data fig9Data(const Runs& runs, const std::string& world) {
  Fig9Data d;
  d.world = world;
  for (const auto* r : pick(runs, "delta", world, "rrt-rope")) {
    if (!isExact(*r)) {
      ++d.failed;
      continue;
    }
    d.delta.push_back(r->value);
    d.find_ms.push_back(1e3 * r->stats.find_s);
    d.shorten_ms.push_back(1e3 * r->stats.shorten_s);
    d.total_ms.push_back(1e3 * r->total_s);
    d.cost.push_back(r->stats.cost_m);
  }
  return d;
}

std::vector<ch::Chart> fig9Panels(const Fig9Data& data, std::size_t window) {
  if (data.delta.size() < 2) {
    throw ch::ChartError("Fig. 9 needs at least 2 exact RRT-Rope runs on " + data.world + " (got " +
                         std::to_string(data.delta.size()) + ")");
  }
  auto find_ms = data.find_ms, shorten_ms = data.shorten_ms, total_ms = data.total_ms;
  // Times below 1 us (the clock's resolution) are drawn at 1 us on the log axes.
  for (auto* v : {&find_ms, &shorten_ms, &total_ms}) {
    for (double& t : *v) t = std::max(t, 1e-3);
  }
  const auto& delta = data.delta;
  ch::ChartOptions time_o =
      panelOptions(data.world + ": processing time (log axis, geometric moving average)",
                   "delta (m)", "time (ms)");
  time_o.y.log = true;
  ch::Chart time_c(time_o);
  addBand(time_c, delta, find_ms, window, ch::paletteColor(0), "path finding", true);
  addBand(time_c, delta, shorten_ms, window, ch::paletteColor(3), "shortening (rope)", true);
  const auto ma_total =
      addBand(time_c, delta, total_ms, window, ch::paletteColor(1), "total", true);

  ch::Chart cost_c(panelOptions(data.world + ": path cost", "delta (m)", "path cost (m)"));
  const auto ma_cost = addBand(cost_c, delta, data.cost, window, ch::paletteColor(2),
                               "path cost (moving average)", false);
  return {time_c, cost_c, tradePanel(data.world, total_ms, data.cost, ma_total, ma_cost)};
}

ch::Chart fig10Panel(const Runs& runs, const PaperConfig& cfg, const std::string& world) {
  const ch::ChartOptions o =
      panelOptions(world, "delta (m)", "standardised g_t = (g_t - mean) / s.d. over delta (s.d.)");
  const auto rows = deltaRows(runs, world, "rrt-rope");
  if (rows.empty()) return emptyPanel(o, "delta");
  ch::Chart c(o);
  for (std::size_t k = 0; k < cfg.speeds_mps.size(); ++k) {
    const double v = cfg.speeds_mps[k];
    const GCurve g = gCurve(rows, v);
    if (g.delta.size() < 2) continue;
    const double m = mean(g.g), s = stddev(g.g);
    std::vector<double> z;
    double z_star = 0;
    for (std::size_t i = 0; i < g.g.size(); ++i) {
      z.push_back(s > 0 ? (g.g[i] - m) / s : 0.0);
      if (g.delta[i] == g.delta_star) z_star = z.back();
    }
    const ch::Rgb col = ch::paletteColor(k);
    c.addLine("v = " + num(v) + " m/s, delta* = " + num(g.delta_star) + " m", g.delta, z, col, 2.0);
    c.addPoints("", {g.delta_star}, {z_star}, col, 1.0);
  }
  return c;
}

ch::Chart fig11Panel(const Runs& runs, const PaperConfig& cfg) {
  const ch::ChartOptions o =
      panelOptions("delta* against UAV speed", "UAV speed v (m/s)", "delta* (m)");
  ch::Chart c(o);
  bool any = false;
  for (std::size_t w = 0; w < cfg.worlds.size(); ++w) {
    const auto rows = deltaRows(runs, cfg.worlds[w], "rrt-rope");
    std::vector<double> x, y;
    for (const double v : cfg.speeds_mps) {
      const GCurve g = gCurve(rows, v);
      if (!std::isfinite(g.delta_star)) continue;
      x.push_back(v);
      y.push_back(g.delta_star);
    }
    if (x.empty()) continue;
    any = true;
    if (x.size() >= 2) c.addLine(cfg.worlds[w], x, y, ch::paletteColor(w), 2.5);
    c.addPoints(x.size() >= 2 ? "" : cfg.worlds[w], x, y, ch::paletteColor(w), 0.8);
  }
  if (!any) return emptyPanel(o, "delta");
  return c;
}

// The verdicts as a text panel: per claim its id and verdict in the verdict's colour (green
// holds, orange holds partly, vermillion does not hold, grey not measured), then the claim
// whole, wrapped to the panel's width.
ch::Chart verdictPanel(const json& verdicts) {
  ch::ChartOptions o;
  o.font_scale = kPanelFont;
  o.title = "The paper's claims and our verdicts";
  o.text_panel = true;
  o.legend = ch::LegendPosition::kNone;
  ch::Chart c(o);
  bool first = true;
  for (const auto& cl : verdicts.at("claims")) {
    const std::string v = cl.at("verdict").get<std::string>();
    const ch::Rgb col = v == "holds"           ? ch::paletteColor(2)
                        : v == "holds partly"  ? ch::paletteColor(3)
                        : v == "does not hold" ? ch::paletteColor(1)
                                               : ch::Rgb{110, 110, 110};
    c.addParagraph("(" + cl.at("id").get<std::string>() + ") " + v + " \u2014 " +
                       cl.at("figure").get<std::string>(),
                   col, first ? 0.0 : 0.5);
    c.addParagraph(cl.at("claim").get<std::string>(), ch::Rgb{40, 40, 40});
    first = false;
  }
  return c;
}

}  // namespace rope::paper

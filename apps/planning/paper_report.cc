#include "paper_report.h"

#include "rope/charts/series_statistics.h"
#include "rope/sim/core/atomic_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

namespace rope::paper {

namespace {

namespace ch = rope::charts;
namespace fs = std::filesystem;
using rope::planner::PlannerStatus;
using rope::sim::RunRecord;
using Runs = std::vector<RunRecord>;
using nlohmann::json;

// Text size of the figures' panels: their legends list up to seven methods.
constexpr double kPanelFont = 0.72;
constexpr const char* kRopeOnInformed = "rrt-rope on informed-rrt-star";
const std::vector<std::string> kAnytime{"rrt-star", "informed-rrt-star", "informed-rrt-star-noeps"};
const std::vector<std::string> kOneShot{"rrt", "rrt-connect-eps", "a-star"};
const std::vector<std::string> kShorteners{"partial-shortcut", "partial-shortcut-noeps",
                                           "partial-shortcut-rrt", "node-pruning",
                                           "elastic-strips"};
const std::vector<std::string> kRopes{"rrt-rope", "rrt-rope-paper"};

bool isExact(const RunRecord& r) { return r.status == PlannerStatus::kExact; }

std::vector<const RunRecord*> pick(const Runs& runs, const std::string& experiment,
                                   const std::string& world, const std::string& method) {
  std::vector<const RunRecord*> out;
  for (const auto& r : runs) {
    if (r.experiment == experiment && r.world == world && r.method == method) out.push_back(&r);
  }
  return out;
}

double mean(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}
double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (const double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}
double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Ranks (1-based, ties averaged).
std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * static_cast<double>(i + j) + 1.0;
    i = j + 1;
  }
  return r;
}
// Spearman's rank correlation; NaN when either side is constant or fewer than 3 samples.
double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() < 3 || x.size() != y.size()) return std::nan("");
  const auto rx = ranks(x), ry = ranks(y);
  const double mx = mean(rx), my = mean(ry);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx <= 0 || syy <= 0) return std::nan("");
  return sxy / std::sqrt(sxx * syy);
}

std::string num(double v, int precision = 3) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream o;
  o << std::setprecision(precision) << v;
  return o.str();
}
// "a/b/c" of the values.
std::string joined(const std::vector<double>& v) {
  std::ostringstream o;
  for (std::size_t i = 0; i < v.size(); ++i) o << (i ? "/" : "") << num(v[i]);
  return o.str();
}
std::string pct(double v) { return num(100.0 * v, 3) + "%"; }
json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

ch::Rgb lighter(ch::Rgb c) {
  return {static_cast<std::uint8_t>((c.r + 2 * 255) / 3),
          static_cast<std::uint8_t>((c.g + 2 * 255) / 3),
          static_cast<std::uint8_t>((c.b + 2 * 255) / 3)};
}

ch::Rgb methodColor(const std::string& m) {
  static const std::map<std::string, std::size_t> k{
      {kRopeOnInformed, 5}, {"rrt-rope", 5}, {"rrt-rope-paper", 7}, {"rrt", 4},
      {"rrt-star", 1}, {"rrt-connect-eps", 3}, {"informed-rrt-star", 0},
      {"informed-rrt-star-noeps", 2}, {"a-star", 6}, {"partial-shortcut", 0},
      {"partial-shortcut-noeps", 3}, {"partial-shortcut-rrt", 1}, {"node-pruning", 4},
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

// Mean and standard deviation bands of (x, y) samples grouped by x.
struct Grouped {
  std::vector<double> x, mean, lo, hi;
};
Grouped groupByX(const std::vector<std::pair<double, double>>& xy) {
  std::map<double, std::vector<double>> by;
  for (const auto& [x, y] : xy) by[x].push_back(y);
  Grouped g;
  for (const auto& [x, ys] : by) {
    g.x.push_back(x);
    const double m = mean(ys), s = stddev(ys);
    g.mean.push_back(m);
    g.lo.push_back(m - s);
    g.hi.push_back(m + s);
  }
  return g;
}

// ---- Fig. 6 ----------------------------------------------------------------------------------
ch::Chart fig6Panel(const Runs& runs, const std::string& world, std::size_t window) {
  ch::ChartOptions o;
  o.font_scale = kPanelFont;
  o.title = world;
  o.x.label = "processing time (s)";
  o.x.log = true;
  o.y.label = "path cost (m)";
  bool any = false;
  for (const auto& r : runs) any = any || (r.experiment == "fig6" && r.world == world && isExact(r));
  if (!any) {
    ch::Chart c(emptyRange(o));
    noteIfEmpty(c, true, "fig6");
    return c;
  }
  ch::Chart c(o);
  {  // RRT-Rope on Informed RRT*'s path: moving average over the processing time
    std::vector<double> x, y;
    for (const auto* r : pick(runs, "fig6", world, kRopeOnInformed)) {
      if (!isExact(*r)) continue;
      x.push_back(std::max(r->total_s, 1e-6));
      y.push_back(r->stats.cost_m);
    }
    const ch::Rgb col = methodColor(kRopeOnInformed);
    if (!x.empty()) c.addPoints("", x, y, lighter(col), 0.35);
    if (x.size() >= 2) {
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
  }
  for (const auto& m : kAnytime) {  // best cost at each budget, mean +/- s.d. over seeds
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
  for (const auto& m : kOneShot) {  // one point per run, the mean larger
    std::vector<double> x, y;
    for (const auto* r : pick(runs, "fig6", world, m)) {
      if (!isExact(*r)) continue;
      x.push_back(std::max(r->total_s, 1e-6));
      y.push_back(r->stats.cost_m);
    }
    if (x.empty()) continue;
    const ch::Rgb col = methodColor(m);
    c.addPoints("", x, y, lighter(col), 0.35);
    c.addPoints(m + " (mean)", {mean(x)}, {mean(y)}, col, 1.1);
  }
  return c;
}

// ---- Fig. 7 ----------------------------------------------------------------------------------
struct MeanPoint {
  double t_ms = 0, cost = 0;
  std::vector<double> ts, cs;
};
MeanPoint meanPoint(const std::vector<const RunRecord*>& rs) {
  MeanPoint p;
  for (const auto* r : rs) {
    if (!isExact(*r)) continue;
    p.ts.push_back(1e3 * std::max(r->total_s, 1e-6));
    p.cs.push_back(r->stats.cost_m);
  }
  p.t_ms = mean(p.ts);
  p.cost = mean(p.cs);
  return p;
}
std::map<double, std::vector<const RunRecord*>> byValue(const std::vector<const RunRecord*>& rs) {
  std::map<double, std::vector<const RunRecord*>> out;
  for (const auto* r : rs) out[r->value].push_back(r);
  return out;
}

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

ch::Chart fig7Panel(const Runs& runs, const std::string& world) {
  ch::ChartOptions o;
  o.font_scale = kPanelFont;
  o.title = world;
  o.x.label = "processing time, search + shortening (ms)";
  o.x.log = true;
  o.y.label = "path cost (m)";
  bool any = false;
  for (const auto& r : runs) any = any || (r.experiment == "fig7" && r.world == world && isExact(r));
  if (!any) {
    ch::Chart c(emptyRange(o));
    noteIfEmpty(c, true, "fig7");
    return c;
  }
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

// ---- Figs. 8-11: the delta experiment --------------------------------------------------------
struct DeltaRow {
  double delta, cost, total_s, n_before, n_rope, m_found, m_rope;
};
std::vector<DeltaRow> deltaRows(const Runs& runs, const std::string& world,
                                const std::string& method) {
  std::vector<DeltaRow> out;
  for (const auto* r : pick(runs, "delta", world, method)) {
    if (!isExact(*r)) continue;
    const auto& s = r->stats;
    out.push_back({r->value, s.cost_m, std::max(r->total_s, 1e-6),
                   static_cast<double>(s.nodes_a_found + s.nodes_b_found),
                   static_cast<double>(s.nodes_a + s.nodes_b),
                   static_cast<double>(s.waypoints_found), static_cast<double>(s.waypoints)});
  }
  return out;
}

// Least-squares n(delta) = k2 / delta + k3 / delta^2 over the rows (eq. 6's upper form); R^2.
struct Eq6Fit {
  double k2 = std::nan(""), k3 = std::nan(""), r2 = std::nan("");
};
Eq6Fit fitEq6(const std::vector<DeltaRow>& rows) {
  Eq6Fit f;
  if (rows.size() < 3) return f;
  double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
  for (const auto& r : rows) {
    const double u = 1.0 / r.delta, v = 1.0 / (r.delta * r.delta);
    a11 += u * u; a12 += u * v; a22 += v * v; b1 += u * r.n_rope; b2 += v * r.n_rope;
  }
  const double det = a11 * a22 - a12 * a12;
  if (std::abs(det) < 1e-300) return f;
  f.k2 = (b1 * a22 - b2 * a12) / det;
  f.k3 = (a11 * b2 - a12 * b1) / det;
  double ss_res = 0, ss_tot = 0, m = 0;
  for (const auto& r : rows) m += r.n_rope;
  m /= rows.size();
  for (const auto& r : rows) {
    const double p = f.k2 / r.delta + f.k3 / (r.delta * r.delta);
    ss_res += (r.n_rope - p) * (r.n_rope - p);
    ss_tot += (r.n_rope - m) * (r.n_rope - m);
  }
  f.r2 = ss_tot > 0 ? 1.0 - ss_res / ss_tot : std::nan("");
  return f;
}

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

ch::Chart fig8Panel(const Runs& runs, const std::string& world, std::size_t window) {
  ch::ChartOptions o;
  o.font_scale = kPanelFont;
  o.title = world;
  o.x.label = "delta (m)";
  o.y.label = "count (log axis, geometric moving average)";
  o.y.log = true;
  const auto def = deltaRows(runs, world, "rrt-rope");
  const auto pap = deltaRows(runs, world, "rrt-rope-paper");
  if (def.empty() && pap.empty()) {
    ch::Chart c(emptyRange(o));
    noteIfEmpty(c, true, "delta");
    return c;
  }
  ch::Chart c(o);
  const auto series = [&](const std::vector<DeltaRow>& rows, const std::string& who,
                          std::size_t red, std::size_t blue) {
    std::vector<double> d, n, m;
    for (const auto& r : rows) {
      d.push_back(r.delta);
      n.push_back(std::max(r.n_rope, 1.0));
      m.push_back(std::max(r.m_rope, 1.0));
    }
    logBandOver(c, d, n, window, ch::paletteColor(red), "tree nodes n_rope, " + who);
    logBandOver(c, d, m, window, ch::paletteColor(blue), "path waypoints m_rope, " + who);
  };
  series(def, "default", 5, 4);
  series(pap, "paper-exact", 6, 1);
  if (!def.empty()) {
    // Eq. 4 with the mean rope cost: ceil(c / delta) + 1 waypoints (the ends counted).
    std::map<double, std::vector<double>> cost_at;
    for (const auto& r : def) cost_at[r.delta].push_back(r.cost);
    std::vector<double> x, y;
    for (const auto& [d, cs] : cost_at) {
      x.push_back(d);
      y.push_back(std::ceil(mean(cs) / d) + 1.0);
    }
    if (x.size() >= 2) c.addLine("eq. 4: ceil(c_rope / delta) + 1", x, y, ch::Rgb{0, 0, 0}, 1.2);
    const Eq6Fit f = fitEq6(def);
    if (std::isfinite(f.k2) && x.size() >= 2) {
      std::vector<double> fy;
      bool positive = true;
      for (const double d : x) {
        fy.push_back(f.k2 / d + f.k3 / (d * d));
        positive = positive && fy.back() > 0;
      }
      if (positive) {
        c.addLine("eq. 6 fit K2/d + K3/d^2 (R^2 " + num(f.r2, 3) + ")", x, fy,
                  ch::Rgb{120, 120, 120}, 1.2);
      }
    }
  }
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

// g_t = c / v + t (eq. 7) per delta, averaged over the seeds; delta* its minimiser.
struct GCurve {
  std::vector<double> delta, g;
  double delta_star = std::nan(""), g_star = std::nan("");
};
GCurve gCurve(const std::vector<DeltaRow>& rows, double v) {
  std::map<double, std::vector<double>> by;
  for (const auto& r : rows) by[r.delta].push_back(r.cost / v + r.total_s);
  GCurve c;
  for (const auto& [d, gs] : by) {
    c.delta.push_back(d);
    c.g.push_back(mean(gs));
    if (!(c.g.back() >= c.g_star)) {
      c.g_star = c.g.back();
      c.delta_star = d;
    }
  }
  return c;
}

ch::Chart fig10Panel(const Runs& runs, const PaperConfig& cfg, const std::string& world) {
  ch::ChartOptions o;
  o.font_scale = kPanelFont;
  o.title = world;
  o.x.label = "delta (m)";
  o.y.label = "standardised g_t = (g_t - mean) / s.d. over delta (s.d.)";
  const auto rows = deltaRows(runs, world, "rrt-rope");
  if (rows.empty()) {
    ch::Chart c(emptyRange(o));
    noteIfEmpty(c, true, "delta");
    return c;
  }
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
  ch::ChartOptions o;
  o.font_scale = kPanelFont;
  o.title = "delta* against UAV speed";
  o.x.label = "UAV speed v (m/s)";
  o.y.label = "delta* (m)";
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
  if (!any) {
    ch::Chart e(emptyRange(o));
    noteIfEmpty(e, true, "delta");
    return e;
  }
  return c;
}

// ---- verdicts --------------------------------------------------------------------------------
std::string verdictOf(std::size_t held, std::size_t of) {
  if (of == 0) return "not measured";
  if (held == of) return "holds";
  if (held == 0) return "does not hold";
  return "holds partly";
}

json claimA(const Runs& runs, const PaperConfig& cfg) {
  json numbers = json::object();
  std::size_t held = 0, measured = 0, parts = 0;
  std::ostringstream ours;
  for (const auto& w : cfg.worlds) {
    std::map<double, std::vector<double>> rope;
    for (const auto* r : pick(runs, "fig6", w, kRopeOnInformed)) {
      if (isExact(*r)) rope[r->value].push_back(r->stats.cost_m);
    }
    if (rope.size() < 2) continue;
    ++measured;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    json per_budget = json::object();
    for (const auto& [b, cs] : rope) {
      const double m = median(cs);
      lo = std::min(lo, m);
      hi = std::max(hi, m);
      per_budget[num(b)] = m;
    }
    const double spread = (hi - lo) / lo;
    // Against every other planner at the same budget (anytime) or overall (one-shot).
    bool shortest = true;
    std::string beaten_by;
    for (const auto& m : kAnytime) {
      std::map<double, std::vector<double>> at;
      for (const auto* r : pick(runs, "fig6", w, m)) {
        if (isExact(*r)) at[r->value].push_back(r->stats.cost_m);
      }
      for (const auto& [b, cs] : at) {
        const auto it = rope.find(b);
        if (it != rope.end() && median(cs) < median(it->second)) {
          shortest = false;
          beaten_by = m + " at " + num(b) + " s";
        }
      }
    }
    // A one-shot planner against the rope at every budget: its worst median.
    const double rope_worst = hi;
    for (const auto& m : kOneShot) {
      std::vector<double> cs;
      for (const auto* r : pick(runs, "fig6", w, m)) {
        if (isExact(*r)) cs.push_back(r->stats.cost_m);
      }
      if (!cs.empty() && median(cs) < rope_worst) {
        shortest = false;
        beaten_by = m;
      }
    }
    const bool flat = spread <= 0.01;
    held += flat && shortest;
    parts += flat + shortest;
    numbers[w] = {{"rope_median_cost_by_budget_m", per_budget},
                  {"spread_of_medians", spread},
                  {"flat_within_1pct", flat},
                  {"shortest_at_every_budget", shortest},
                  {"beaten_by", beaten_by}};
    ours << w << ": medians spread " << pct(spread) << (shortest ? ", shortest" : ", beaten by " + beaten_by)
         << "; ";
  }
  std::string v = verdictOf(held, measured);
  if (v == "does not hold" && parts > 0) v = "holds partly";
  return {{"id", "a"},
          {"figure", "fig6"},
          {"claim", "RRT-Rope's final cost hardly depends on the initial path (rope on Informed "
                    "RRT*'s path taken from its first solution to the last budget), and is "
                    "shorter than RRT, RRT*, RRT-Connect, Informed RRT* with and without epsilon "
                    "and A* at the same processing time"},
          {"paper", "the rope's cost is almost constant over processing time with a low standard "
                    "deviation, and below every other planner (Fig. 6)"},
          {"test", "per world: the spread of the rope's median cost over the budgets is at most "
                   "1%, and no other planner's median cost is lower at the same budget (anytime) "
                   "or than the rope's at any budget (one-shot)"},
          {"ours", ours.str()},
          {"verdict", v},
          {"numbers", numbers}};
}

json claimB(const Runs& runs, const PaperConfig& cfg) {
  json numbers = json::object();
  std::size_t held = 0, measured = 0, partial = 0;
  std::ostringstream ours;
  for (const auto& w : cfg.worlds) {
    const MeanPoint rope = meanPoint(pick(runs, "fig7", w, "rrt-rope"));
    if (rope.ts.empty()) continue;
    ++measured;
    bool dominated = false;
    std::string dominated_by;
    double best_other = std::numeric_limits<double>::infinity();
    std::string best_other_name;
    double fastest_at_rope_cost_ms = std::numeric_limits<double>::infinity();
    for (const auto& m : kShorteners) {
      for (const auto& [it, rs] : byValue(pick(runs, "fig7", w, m))) {
        const MeanPoint p = meanPoint(rs);
        if (p.ts.empty()) continue;
        const std::string name = m + " x" + std::to_string(static_cast<long long>(it));
        if (p.cost <= rope.cost && p.t_ms <= rope.t_ms) {
          dominated = true;
          dominated_by = name;
        }
        if (p.cost < best_other) {
          best_other = p.cost;
          best_other_name = name;
        }
        if (p.cost <= rope.cost) fastest_at_rope_cost_ms = std::min(fastest_at_rope_cost_ms, p.t_ms);
      }
    }
    const bool lowest = rope.cost <= best_other;
    held += !dominated && lowest;
    partial += !dominated || lowest;
    numbers[w] = {{"rope_mean_time_ms", rope.t_ms},
                  {"rope_mean_cost_m", rope.cost},
                  {"best_other_mean_cost_m", jnum(best_other)},
                  {"best_other", best_other_name},
                  {"rope_not_dominated", !dominated},
                  {"dominated_by", dominated_by},
                  {"rope_cost_lowest", lowest},
                  {"fastest_other_reaching_rope_cost_ms", jnum(fastest_at_rope_cost_ms)}};
    ours << w << ": rope " << num(rope.t_ms) << " ms, " << num(rope.cost, 4) << " m; best other "
         << best_other_name << " " << num(best_other, 4) << " m"
         << (dominated ? ", rope dominated by " + dominated_by : "") << "; ";
  }
  std::string v = verdictOf(held, measured);
  if (v == "does not hold" && partial > 0) v = "holds partly";
  return {{"id", "b"},
          {"figure", "fig7"},
          {"claim", "RRT-Rope beats random node pruning, elastic strips, partial shortcut with "
                    "and without epsilon and partial shortcut on RRT in time and cost"},
          {"paper", "RRT-Rope has the best time and cost in each environment, 70% faster than "
                    "the next best at the same cost in Env. 2, about 1.8% above the optimum"},
          {"test", "per world: no shortener at any iteration count has a mean cost and a mean "
                   "time both at most the rope's, and the rope's mean cost is the lowest"},
          {"ours", ours.str()},
          {"verdict", v},
          {"numbers", numbers}};
}

json claimC(const Runs& runs, const PaperConfig& cfg) {
  json numbers = json::object();
  std::size_t held = 0, measured = 0;
  std::ostringstream ours;
  for (const auto& w : cfg.worlds) {
    for (const auto& method : kRopes) {
      const auto rows = deltaRows(runs, w, method);
      if (rows.size() < 3) continue;
      ++measured;
      std::size_t within = 0;
      std::vector<double> ratio;
      for (const auto& r : rows) {
        const double upper = r.n_before + r.m_found * (r.m_found + 1.0) / 2.0;
        within += r.n_rope >= r.n_before && r.n_rope <= upper;
        ratio.push_back(r.m_rope / (std::ceil(r.cost / r.delta) + 1.0));
      }
      const double frac5 = static_cast<double>(within) / rows.size();
      const double med_ratio = median(ratio);
      const Eq6Fit f = fitEq6(rows);
      const bool eq5 = frac5 >= 0.95;
      const bool eq4 = med_ratio >= 0.8 && med_ratio <= 1.2;
      const bool eq6 = f.r2 >= 0.9;
      held += eq5 && eq4 && eq6;
      numbers[w + " " + method] = {{"runs", rows.size()},
                                   {"eq5_share_within_bounds", frac5},
                                   {"eq4_median_m_rope_over_ceil_c_delta", jnum(med_ratio)},
                                   {"eq6_k2", jnum(f.k2)},
                                   {"eq6_k3", jnum(f.k3)},
                                   {"eq6_r2", jnum(f.r2)}};
      ours << w << " " << method << ": eq. 5 " << pct(frac5) << " of runs, m_rope / eq. 4 "
           << num(med_ratio) << ", eq. 6 R^2 " << num(f.r2) << "; ";
    }
  }
  return {{"id", "c"},
          {"figure", "fig8"},
          {"claim", "tree nodes n_rope and waypoints m_rope against delta follow eqs. 5-6 and 4"},
          {"paper", "n' <= n_rope <= n' + m(m+1)/2 (eq. 5), K1/delta <= n_rope <= K2/delta + "
                    "K3/delta^2 (eq. 6), m_rope = ceil(c(tau_rope)/delta) (eq. 4)"},
          {"test", "per world and preset: eq. 5 holds in >= 95% of runs, the median of m_rope / "
                   "(ceil(c/delta) + 1) is within [0.8, 1.2], and K2/delta + K3/delta^2 fits "
                   "n_rope with R^2 >= 0.9"},
          {"ours", ours.str()},
          {"verdict", verdictOf(held, measured)},
          {"numbers", numbers}};
}

json claimD(const Runs& runs, const PaperConfig& cfg) {
  json numbers = json::object();
  std::size_t held = 0, measured = 0;
  std::ostringstream ours;
  for (const auto& w : cfg.worlds) {
    const auto rows = deltaRows(runs, w, "rrt-rope");
    if (rows.size() < 3) continue;
    ++measured;
    std::vector<double> d, t, c;
    for (const auto& r : rows) {
      d.push_back(r.delta);
      t.push_back(r.total_s);
      c.push_back(r.cost);
    }
    const double rho_t = spearman(d, t), rho_c = spearman(d, c);
    const bool ok = rho_t <= -0.3 && rho_c >= 0.3;
    held += ok;
    numbers[w] = {{"spearman_delta_time", jnum(rho_t)}, {"spearman_delta_cost", jnum(rho_c)}};
    ours << w << ": rho(delta, time) " << num(rho_t, 2) << ", rho(delta, cost) " << num(rho_c, 2)
         << "; ";
  }
  return {{"id", "d"},
          {"figure", "fig9"},
          {"claim", "delta trades processing time for path cost"},
          {"paper", "processing time decreases with delta while the path cost grows (Fig. 9)"},
          {"test", "per world (default preset, every exact run): Spearman's rho of delta with the "
                   "total time <= -0.3 and with the cost >= 0.3"},
          {"ours", ours.str()},
          {"verdict", verdictOf(held, measured)},
          {"numbers", numbers}};
}

json claimE(const Runs& runs, const PaperConfig& cfg, const std::vector<double>& start_goal_m) {
  json numbers = json::object();
  std::ostringstream ours;
  std::size_t speed_ok = 0, measured = 0, default_ok = 0, default_measured = 0;
  std::map<std::string, std::vector<double>> star;  // world -> delta* per speed
  for (const auto& w : cfg.worlds) {
    const auto rows = deltaRows(runs, w, "rrt-rope");
    if (rows.empty()) continue;
    std::vector<double> ds;
    json per_speed = json::object();
    double worst_default_excess = 0.0;
    for (const double v : cfg.speeds_mps) {
      const GCurve g = gCurve(rows, v);
      ds.push_back(g.delta_star);
      // g_t at the delta nearest 0.8 m, over g_t at delta*.
      std::size_t near = 0;
      for (std::size_t i = 0; i < g.delta.size(); ++i) {
        if (std::abs(g.delta[i] - 0.8) < std::abs(g.delta[near] - 0.8)) near = i;
      }
      const double excess = g.g.empty() ? std::nan("") : g.g[near] / g.g_star - 1.0;
      worst_default_excess = std::max(worst_default_excess, excess);
      per_speed[num(v)] = {{"delta_star_m", jnum(g.delta_star)},
                           {"g_t_star_s", jnum(g.g_star)},
                           {"g_t_at_0.8_over_star", jnum(excess)}};
    }
    star[w] = ds;
    ++measured;
    bool nondecreasing = true;
    for (std::size_t i = 1; i < ds.size(); ++i) nondecreasing = nondecreasing && ds[i] >= ds[i - 1];
    const bool grows = nondecreasing && ds.size() >= 2 && ds.back() > ds.front();
    speed_ok += grows;
    ++default_measured;
    default_ok += worst_default_excess <= 0.01;
    numbers[w] = {{"per_speed", per_speed},
                  {"delta_star_grows_with_speed", grows},
                  {"worst_g_t_excess_at_0.8", worst_default_excess}};
    ours << w << ": delta* " << joined(ds) << " m at " << joined(cfg.speeds_mps) << " m/s, g_t at 0.8 m <= " << pct(worst_default_excess) << " above; ";
  }
  // delta* against the query's distance: per speed, Spearman over the worlds.
  std::size_t dist_ok = 0, dist_measured = 0;
  json by_distance = json::object();
  if (star.size() >= 3) {
    for (std::size_t k = 0; k < cfg.speeds_mps.size(); ++k) {
      std::vector<double> dist, ds;
      for (std::size_t w = 0; w < cfg.worlds.size(); ++w) {
        const auto it = star.find(cfg.worlds[w]);
        if (it == star.end() || w >= start_goal_m.size()) continue;
        dist.push_back(start_goal_m[w]);
        ds.push_back(it->second[k]);
      }
      const double rho = spearman(dist, ds);
      ++dist_measured;
      dist_ok += rho > 0;
      by_distance[num(cfg.speeds_mps[k])] = jnum(rho);
    }
    ours << "rho(distance, delta*) per speed: " << by_distance.dump() << "; ";
  }
  numbers["spearman_distance_delta_star_by_speed"] = by_distance;
  const std::size_t parts = (measured > 0 && speed_ok == measured) +
                            (dist_measured > 0 && dist_ok * 2 > dist_measured) +
                            (default_measured > 0 && default_ok == default_measured);
  const std::size_t any = (speed_ok > 0) + (dist_ok > 0) + (default_ok > 0);
  std::string v = measured == 0 ? "not measured" : parts == 3 ? "holds" : any > 0 ? "holds partly" : "does not hold";
  return {{"id", "e"},
          {"figure", "fig10, fig11"},
          {"claim", "delta* minimising g_t = c/v + t (eq. 7) grows with the start-goal distance "
                    "and with the UAV speed; about 0.8 m is a good default"},
          {"paper", "smaller delta* for slow UAVs, larger for fast ones and for longer queries; g "
                    "flat for delta in 0.5-1.5 m, 0.8 m a good constant"},
          {"test", "three parts: per world delta* never decreases with speed and ends above where "
                   "it starts; at most speeds, Spearman's rho of the straight start-goal distance "
                   "with delta* over the worlds is > 0; g_t at the delta nearest 0.8 m is within "
                   "1% of g_t at delta* at every speed and world"},
          {"ours", ours.str()},
          {"verdict", v},
          {"numbers", numbers}};
}

json claimF(const Runs& runs, const PaperConfig& cfg) {
  json numbers = json::object();
  std::size_t held = 0, measured = 0;
  std::ostringstream ours;
  for (const auto& w : cfg.worlds) {
    std::vector<double> noeps, eps;
    for (const auto* r : pick(runs, "fig7", w, "search rrt-connect")) {
      if (isExact(*r)) noeps.push_back(1e3 * r->stats.find_s);
    }
    for (const auto* r : pick(runs, "fig7", w, "search rrt-connect-eps")) {
      if (isExact(*r)) eps.push_back(1e3 * r->stats.find_s);
    }
    if (noeps.empty() || eps.empty()) continue;
    ++measured;
    const double a = median(noeps), b = median(eps);
    held += a < b;
    numbers[w] = {{"median_find_ms_without_epsilon", a}, {"median_find_ms_with_epsilon", b},
                  {"ratio", b / a}};
    ours << w << ": " << num(a) << " ms without epsilon, " << num(b) << " ms with; ";
  }
  return {{"id", "f"},
          {"figure", "fig7 (its searches)"},
          {"claim", "RRT-Connect without epsilon finds a first path faster than with it in large "
                    "uncluttered stopes"},
          {"paper", "omitting epsilon (branches to the sample, intermediate nodes every delta) "
                    "needs fewer random samples, hence less time (Sec. III)"},
          {"test", "per world: the median time to the first path of RRT-Connect without epsilon "
                   "is below that with epsilon = delta"},
          {"ours", ours.str()},
          {"verdict", verdictOf(held, measured)},
          {"numbers", numbers}};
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
    const ch::Rgb col = v == "holds" ? ch::paletteColor(2)
                        : v == "holds partly" ? ch::paletteColor(3)
                        : v == "does not hold" ? ch::paletteColor(1) : ch::Rgb{110, 110, 110};
    c.addParagraph("(" + cl.at("id").get<std::string>() + ") " + v + " \u2014 " +
                       cl.at("figure").get<std::string>(),
                   col, first ? 0.0 : 0.5);
    c.addParagraph(cl.at("claim").get<std::string>(), ch::Rgb{40, 40, 40});
    first = false;
  }
  return c;
}

}  // namespace

void writeFigure(const std::string& path, const std::vector<ch::Chart>& panels,
                 const ch::FigureOptions& f) {
  try {
    rope::sim::writeFileAtomicallyByName(path, [&](const std::string& temp) {
      ch::writeFigurePng(temp, panels, f);
      return true;
    });
  } catch (const ch::ChartError& e) {
    throw rope::sim::OutputError(path, e.what());
  }
}

std::string stampFooter(const rope::sim::RunStamp& stamp) {
  std::string f = "rope " + stamp.commit + " | " + stamp.host + " | " + stamp.cpu + " | " +
                  stamp.date_utc + " | " + stamp.command;
  if (f.size() > 230) f = f.substr(0, 227) + "...";
  return f;
}

std::vector<ch::Chart> fig9Panels(const Fig9Data& data, std::size_t window) {
  if (data.delta.size() < 2) {
    throw ch::ChartError("Fig. 9 needs at least 2 exact RRT-Rope runs on " + data.world +
                         " (got " + std::to_string(data.delta.size()) + ")");
  }
  auto find_ms = data.find_ms, shorten_ms = data.shorten_ms, total_ms = data.total_ms;
  // Times below 1 us (the clock's resolution) are drawn at 1 us on the log axes.
  for (auto* v : {&find_ms, &shorten_ms, &total_ms}) {
    for (double& t : *v) t = std::max(t, 1e-3);
  }
  const auto& delta = data.delta;
  const auto& cost = data.cost;
  // Times span orders of magnitude over delta: on log axes, their moving average and deviation
  // are taken on log10(time) (a geometric mean, times/divided by the geometric s.d.).
  const auto band = [&](ch::Chart& c, const std::vector<double>& y, ch::Rgb color,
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
  };
  ch::ChartOptions time_o;
  time_o.font_scale = kPanelFont;
  time_o.title = data.world + ": processing time (log axis, geometric moving average)";
  time_o.x.label = "delta (m)";
  time_o.y.label = "time (ms)";
  time_o.y.log = true;
  ch::Chart time_c(time_o);
  band(time_c, find_ms, ch::paletteColor(0), "path finding", true);
  band(time_c, shorten_ms, ch::paletteColor(3), "shortening (rope)", true);
  const auto ma_total = band(time_c, total_ms, ch::paletteColor(1), "total", true);

  ch::ChartOptions cost_o;
  cost_o.font_scale = kPanelFont;
  cost_o.title = data.world + ": path cost";
  cost_o.x.label = "delta (m)";
  cost_o.y.label = "path cost (m)";
  ch::Chart cost_c(cost_o);
  const auto ma_cost = band(cost_c, cost, ch::paletteColor(2), "path cost (moving average)", false);

  ch::ChartOptions trade_o;
  trade_o.font_scale = kPanelFont;
  trade_o.title = data.world + ": cost against time";
  trade_o.x.label = "total time (ms)";
  trade_o.x.log = true;
  trade_o.y.label = "path cost (m)";
  ch::Chart trade_c(trade_o);
  trade_c.addPoints("runs", total_ms, cost, ch::Rgb{170, 170, 170}, 0.35);
  if (ma_total.x.size() >= 2) {
    trade_c.addLine("moving average over delta", ma_total.mean, ma_cost.mean, ch::paletteColor(4), 3.0);
    // delta written along the curve at a few places, none closer to another than 8% of the
    // chart (log time across, cost up).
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
    for (const std::size_t i : marks) {
      std::ostringstream t;
      t << "delta " << std::setprecision(3) << ma_total.x[i] << " m";
      trade_c.addPoints("", {ma_total.mean[i]}, {ma_cost.mean[i]}, ch::paletteColor(4), 0.6);
      trade_c.addText(ma_total.mean[i], ma_cost.mean[i], "  " + t.str(), ch::paletteColor(4));
    }
  }
  return {time_c, cost_c, trade_c};
}

json computeVerdicts(const Runs& runs, const PaperConfig& config,
                     const std::vector<double>& start_goal_m) {
  json claims = json::array();
  claims.push_back(claimA(runs, config));
  claims.push_back(claimB(runs, config));
  claims.push_back(claimC(runs, config));
  claims.push_back(claimD(runs, config));
  claims.push_back(claimE(runs, config, start_goal_m));
  claims.push_back(claimF(runs, config));
  return {{"claims", claims}};
}

// The planners of the delta experiment that the delta model is fitted for.
constexpr std::array<const char*, 2> kModelPlanners{"rrt-rope", "rrt-rope-escape"};

json deltaModelJson(const Runs& runs, const PaperConfig& config,
                    const std::vector<double>& start_goal_m) {
  json points = json::array();
  for (const char* planner : kModelPlanners) {
    for (std::size_t wi = 0; wi < config.worlds.size() && wi < start_goal_m.size(); ++wi) {
      const std::string& w = config.worlds[wi];
      const auto rows = deltaRows(runs, w, planner);
      if (rows.empty()) continue;
      for (const double v : config.speeds_mps) {
        const GCurve g = gCurve(rows, v);
        if (!std::isfinite(g.delta_star)) continue;
        points.push_back({{"planner", planner},
                          {"world", w},
                          {"distance_m", start_goal_m[wi]},
                          {"speed_mps", v},
                          {"delta_m", g.delta_star},
                          {"g_t_s", g.g_star}});
      }
    }
  }
  return {{"format", "rope-delta-model"},
          {"version", 1},
          {"fitted_from",
           {{"experiment", "delta"},
            {"planners", kModelPlanners},
            {"seeds", config.delta_seeds},
            {"deltas_m", config.deltas},
            {"statistic", "per world and speed, the delta of least mean g_t = c / v + t over the "
                          "seeds' exact runs (eq. 7; t the run's find + shorten time)"}}},
          {"points", points}};
}

void writeFigures(const std::string& dir, const Runs& runs, const PaperConfig& cfg,
                  const json& verdicts, const rope::sim::RunStamp& stamp) {
  const fs::path d(dir);
  const std::string footer = stampFooter(stamp);
  const int cols = static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(cfg.worlds.size(), 3)));
  const int rows = static_cast<int>((cfg.worlds.size() + cols - 1) / cols);
  const auto page = [&](const std::string& title, int columns, int n_rows) {
    ch::FigureOptions f;
    f.columns = columns;
    f.width_px = std::max(1600, 800 * columns);
    f.height_px = 900 * n_rows;
    f.title = title;
    f.footer = footer;
    return f;
  };
  std::vector<ch::Chart> f6, f7, f8, f9, f10;
  std::map<std::size_t, ch::Chart> f9_trade;  // world index -> its cost-time panel
  for (std::size_t wi = 0; wi < cfg.worlds.size(); ++wi) {
    const std::string& w = cfg.worlds[wi];
    f6.push_back(fig6Panel(runs, w, cfg.fig6_seeds));
    f7.push_back(fig7Panel(runs, w));
    f8.push_back(fig8Panel(runs, w, 2 * cfg.delta_seeds));
    const Fig9Data data = fig9Data(runs, w);
    if (data.delta.size() >= 2) {
      auto panels = fig9Panels(data, 2 * cfg.delta_seeds);
      f9_trade.emplace(wi, panels[2]);
      for (auto& p : panels) f9.push_back(std::move(p));
    }
    f10.push_back(fig10Panel(runs, cfg, w));
  }
  writeFigure((d / "fig6.png").string(), f6,
            page("Fig. 6: path cost against processing time (moving average, +/- 1 s.d. shaded)",
                 cols, rows));
  writeFigure((d / "fig7.png").string(), f7,
            page("Fig. 7: shorteners at several iteration counts (standard-error ellipses of the "
                 "mean, iterations written beside) and RRT-Rope",
                 cols, rows));
  writeFigure((d / "fig8.png").string(), f8,
            page("Fig. 8: tree nodes n_rope and path waypoints m_rope against delta (moving "
                 "average, +/- 1 s.d.), with eqs. 4 and 6",
                 cols, rows));
  if (f9.empty()) {
    throw rope::sim::OutputError((d / "fig9.png").string(),
                                 "Fig. 9 needs at least 2 exact RRT-Rope runs in one world");
  }
  writeFigure((d / "fig9.png").string(), f9,
            page("Fig. 9: delta trades processing time for path cost (default RRT-Rope)", 3,
                 static_cast<int>(f9.size() / 3)));
  writeFigure((d / "fig10.png").string(), f10,
            page("Fig. 10: standardised g_t = c/v + t (eq. 7) against delta, one curve per UAV "
                 "speed",
                 cols, rows));
  const ch::Chart f11 = fig11Panel(runs, cfg);
  writeFigure((d / "fig11.png").string(), {f11},
            page("Fig. 11: delta* minimising g_t against UAV speed, per world", 1, 1));
  // The summary page: the first world with every figure (env2 when present), Fig. 11, verdicts.
  std::size_t k = 0;
  for (std::size_t i = 0; i < cfg.worlds.size(); ++i) {
    if (cfg.worlds[i] == "env2") k = i;
  }
  std::vector<ch::Chart> summary{f6[k], f7[k], f8[k]};
  if (const auto it = f9_trade.find(k); it != f9_trade.end()) summary.push_back(it->second);
  summary.push_back(f10[k]);
  summary.push_back(f11);
  summary.push_back(verdictPanel(verdicts));
  writeFigure((d / "paper.png").string(), summary,
            page("RRT-Rope (Petit and Lussier Desbiens, SMC 2021) regenerated on " + cfg.worlds[k] +
                     ": Figs. 6-11 and the verdicts of claims (a)-(f)",
                 4, 2));
}

}  // namespace rope::paper

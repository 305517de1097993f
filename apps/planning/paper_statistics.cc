#include "paper_statistics.h"

#include "bench_stats.h"

#include <algorithm>

namespace rope::paper {

using rope::planner::PlannerStatus;
using rope::sim::RunRecord;
using rope::sim::bench::mean;
using rope::sim::bench::stddev;

bool isExact(const RunRecord& r) { return r.status == PlannerStatus::kExact; }

std::vector<const RunRecord*> pick(const Runs& runs, const std::string& experiment,
                                   const std::string& world, const std::string& method) {
  std::vector<const RunRecord*> out;
  for (const auto& r : runs) {
    if (r.experiment == experiment && r.world == world && r.method == method) out.push_back(&r);
  }
  return out;
}

bool anyExact(const Runs& runs, const std::string& experiment, const std::string& world) {
  return std::any_of(runs.begin(), runs.end(), [&](const RunRecord& r) {
    return r.experiment == experiment && r.world == world && isExact(r);
  });
}

std::map<double, std::vector<const RunRecord*>> byValue(const std::vector<const RunRecord*>& rs) {
  std::map<double, std::vector<const RunRecord*>> out;
  for (const auto* r : rs) out[r->value].push_back(r);
  return out;
}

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

Eq6Fit fitEq6(const std::vector<DeltaRow>& rows) {
  Eq6Fit f;
  if (rows.size() < 3) return f;
  double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
  for (const auto& r : rows) {
    const double u = 1.0 / r.delta, v = 1.0 / (r.delta * r.delta);
    a11 += u * u;
    a12 += u * v;
    a22 += v * v;
    b1 += u * r.n_rope;
    b2 += v * r.n_rope;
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

}  // namespace rope::paper

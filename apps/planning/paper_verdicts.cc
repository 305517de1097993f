#include "paper_verdicts.h"

#include "bench_stats.h"
#include "number_format.h"
#include "paper_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

namespace rope::paper {

namespace {

using nlohmann::json;
using rope::sim::bench::midpointMedian;
using rope::sim::bench::num;
using rope::sim::bench::pct;
using rope::sim::bench::spearman;

// "a/b/c" of the values.
std::string joined(const std::vector<double>& v) {
  std::ostringstream o;
  for (std::size_t i = 0; i < v.size(); ++i) o << (i ? "/" : "") << num(v[i]);
  return o.str();
}
// A number of the verdicts, null when not finite (JSON has no NaN).
json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string verdictOf(std::size_t held, std::size_t of) {
  if (of == 0) return "not measured";
  if (held == of) return "holds";
  if (held == 0) return "does not hold";
  return "holds partly";
}

// ---- (a) ----------------------------------------------------------------------------------------
// The exact costs of Fig. 6's runs of `method` on `world`, per budget.
std::map<double, std::vector<double>> costsByBudget(const Runs& runs, const std::string& world,
                                                    const std::string& method) {
  std::map<double, std::vector<double>> out;
  for (const auto* r : pick(runs, "fig6", world, method)) {
    if (isExact(*r)) out[r->value].push_back(r->stats.cost_m);
  }
  return out;
}

// The last planner with a lower median cost than the rope's: an anytime one at the same budget,
// a one-shot one than the rope's worst median `rope_worst`. Empty when none is lower.
std::string beatenBy(const Runs& runs, const std::string& w,
                     const std::map<double, std::vector<double>>& rope, double rope_worst) {
  std::string beaten_by;
  for (const auto& m : kAnytime) {
    for (const auto& [b, cs] : costsByBudget(runs, w, m)) {
      const auto it = rope.find(b);
      if (it != rope.end() && midpointMedian(cs) < midpointMedian(it->second))
        beaten_by = m + " at " + num(b) + " s";
    }
  }
  for (const auto& m : kOneShot) {
    std::vector<double> cs;
    for (const auto* r : pick(runs, "fig6", w, m)) {
      if (isExact(*r)) cs.push_back(r->stats.cost_m);
    }
    if (!cs.empty() && midpointMedian(cs) < rope_worst) beaten_by = m;
  }
  return beaten_by;
}

json claimA(const Runs& runs, const PaperConfig& cfg) {
  json numbers = json::object();
  std::size_t held = 0, measured = 0, parts = 0;
  std::ostringstream ours;
  for (const auto& w : cfg.worlds) {
    const auto rope = costsByBudget(runs, w, kRopeOnInformed);
    if (rope.size() < 2) continue;
    ++measured;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    json per_budget = json::object();
    for (const auto& [b, cs] : rope) {
      const double m = midpointMedian(cs);
      lo = std::min(lo, m);
      hi = std::max(hi, m);
      per_budget[num(b)] = m;
    }
    const double spread = (hi - lo) / lo;
    const std::string beaten_by = beatenBy(runs, w, rope, hi);
    const bool shortest = beaten_by.empty();
    const bool flat = spread <= 0.01;
    held += flat && shortest;
    parts += flat + shortest;
    numbers[w] = {{"rope_median_cost_by_budget_m", per_budget},
                  {"spread_of_medians", spread},
                  {"flat_within_1pct", flat},
                  {"shortest_at_every_budget", shortest},
                  {"beaten_by", beaten_by}};
    ours << w << ": medians spread " << pct(spread)
         << (shortest ? ", shortest" : ", beaten by " + beaten_by) << "; ";
  }
  std::string v = verdictOf(held, measured);
  if (v == "does not hold" && parts > 0) v = "holds partly";
  return {{"id", "a"},
          {"figure", "fig6"},
          {"claim",
           "RRT-Rope's final cost hardly depends on the initial path (rope on Informed "
           "RRT*'s path taken from its first solution to the last budget), and is "
           "shorter than RRT, RRT*, RRT-Connect, Informed RRT* with and without epsilon "
           "and A* at the same processing time"},
          {"paper",
           "the rope's cost is almost constant over processing time with a low standard "
           "deviation, and below every other planner (Fig. 6)"},
          {"test",
           "per world: the spread of the rope's median cost over the budgets is at most "
           "1%, and no other planner's median cost is lower at the same budget (anytime) "
           "or than the rope's at any budget (one-shot)"},
          {"ours", ours.str()},
          {"verdict", v},
          {"numbers", numbers}};
}

// ---- (b) ----------------------------------------------------------------------------------------
// Fig. 7's shorteners at every iteration count against the rope's mean point on one world: the
// last that dominates it (cost and time both at most the rope's), the one of least mean cost,
// and the fastest that reaches the rope's cost.
struct Rivals {
  bool dominated = false;
  std::string dominated_by;
  double best_other = std::numeric_limits<double>::infinity();
  std::string best_other_name;
  double fastest_at_rope_cost_ms = std::numeric_limits<double>::infinity();
};
Rivals shortenerRivals(const Runs& runs, const std::string& w, const MeanPoint& rope) {
  Rivals v;
  for (const auto& m : kShorteners) {
    for (const auto& [it, rs] : byValue(pick(runs, "fig7", w, m))) {
      const MeanPoint p = meanPoint(rs);
      if (p.ts.empty()) continue;
      const std::string name = m + " x" + std::to_string(static_cast<long long>(it));
      if (p.cost <= rope.cost && p.t_ms <= rope.t_ms) {
        v.dominated = true;
        v.dominated_by = name;
      }
      if (p.cost < v.best_other) {
        v.best_other = p.cost;
        v.best_other_name = name;
      }
      if (p.cost <= rope.cost)
        v.fastest_at_rope_cost_ms = std::min(v.fastest_at_rope_cost_ms, p.t_ms);
    }
  }
  return v;
}

json claimB(const Runs& runs, const PaperConfig& cfg) {
  json numbers = json::object();
  std::size_t held = 0, measured = 0, partial = 0;
  std::ostringstream ours;
  for (const auto& w : cfg.worlds) {
    const MeanPoint rope = meanPoint(pick(runs, "fig7", w, "rrt-rope"));
    if (rope.ts.empty()) continue;
    ++measured;
    const Rivals rivals = shortenerRivals(runs, w, rope);
    const bool dominated = rivals.dominated;
    const std::string& dominated_by = rivals.dominated_by;
    const double best_other = rivals.best_other;
    const std::string& best_other_name = rivals.best_other_name;
    const double fastest_at_rope_cost_ms = rivals.fastest_at_rope_cost_ms;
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
          {"claim",
           "RRT-Rope beats random node pruning, elastic strips, partial shortcut with "
           "and without epsilon and partial shortcut on RRT in time and cost"},
          {"paper",
           "RRT-Rope has the best time and cost in each environment, 70% faster than "
           "the next best at the same cost in Env. 2, about 1.8% above the optimum"},
          {"test",
           "per world: no shortener at any iteration count has a mean cost and a mean "
           "time both at most the rope's, and the rope's mean cost is the lowest"},
          {"ours", ours.str()},
          {"verdict", v},
          {"numbers", numbers}};
}

// ---- (c), (d) -----------------------------------------------------------------------------------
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
      const double med_ratio = midpointMedian(ratio);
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
          {"paper",
           "n' <= n_rope <= n' + m(m+1)/2 (eq. 5), K1/delta <= n_rope <= K2/delta + "
           "K3/delta^2 (eq. 6), m_rope = ceil(c(tau_rope)/delta) (eq. 4)"},
          {"test",
           "per world and preset: eq. 5 holds in >= 95% of runs, the median of m_rope / "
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
          {"test",
           "per world (default preset, every exact run): Spearman's rho of delta with the "
           "total time <= -0.3 and with the cost >= 0.3"},
          {"ours", ours.str()},
          {"verdict", verdictOf(held, measured)},
          {"numbers", numbers}};
}

// ---- (e) ----------------------------------------------------------------------------------------
// Claim (e) on one world, per speed of the config: delta*, and g_t at the delta nearest 0.8 m
// over g_t at delta*.
struct SpeedPart {
  std::vector<double> ds;  ///< delta* per speed
  json per_speed = json::object();
  double worst_default_excess = 0.0;
};
SpeedPart speedPart(const std::vector<DeltaRow>& rows, const PaperConfig& cfg) {
  SpeedPart p;
  for (const double v : cfg.speeds_mps) {
    const GCurve g = gCurve(rows, v);
    p.ds.push_back(g.delta_star);
    std::size_t near = 0;
    for (std::size_t i = 0; i < g.delta.size(); ++i) {
      if (std::abs(g.delta[i] - 0.8) < std::abs(g.delta[near] - 0.8)) near = i;
    }
    const double excess = g.g.empty() ? std::nan("") : g.g[near] / g.g_star - 1.0;
    p.worst_default_excess = std::max(p.worst_default_excess, excess);
    p.per_speed[num(v)] = {{"delta_star_m", jnum(g.delta_star)},
                           {"g_t_star_s", jnum(g.g_star)},
                           {"g_t_at_0.8_over_star", jnum(excess)}};
  }
  return p;
}

// delta* against the query's distance: per speed, Spearman's rho over the worlds of `star`
// (world -> delta* per speed) into `by_distance`. Returns {speeds with rho > 0, speeds}.
std::pair<std::size_t, std::size_t> distancePart(
    const std::map<std::string, std::vector<double>>& star, const PaperConfig& cfg,
    const std::vector<double>& start_goal_m, json& by_distance) {
  std::size_t dist_ok = 0, dist_measured = 0;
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
  return {dist_ok, dist_measured};
}

json claimE(const Runs& runs, const PaperConfig& cfg, const std::vector<double>& start_goal_m) {
  json numbers = json::object();
  std::ostringstream ours;
  std::size_t speed_ok = 0, measured = 0, default_ok = 0, default_measured = 0;
  std::map<std::string, std::vector<double>> star;  // world -> delta* per speed
  for (const auto& w : cfg.worlds) {
    const auto rows = deltaRows(runs, w, "rrt-rope");
    if (rows.empty()) continue;
    const SpeedPart p = speedPart(rows, cfg);
    const std::vector<double>& ds = p.ds;
    star[w] = ds;
    ++measured;
    bool nondecreasing = true;
    for (std::size_t i = 1; i < ds.size(); ++i) nondecreasing = nondecreasing && ds[i] >= ds[i - 1];
    const bool grows = nondecreasing && ds.size() >= 2 && ds.back() > ds.front();
    speed_ok += grows;
    ++default_measured;
    default_ok += p.worst_default_excess <= 0.01;
    numbers[w] = {{"per_speed", p.per_speed},
                  {"delta_star_grows_with_speed", grows},
                  {"worst_g_t_excess_at_0.8", p.worst_default_excess}};
    ours << w << ": delta* " << joined(ds) << " m at " << joined(cfg.speeds_mps)
         << " m/s, g_t at 0.8 m <= " << pct(p.worst_default_excess) << " above; ";
  }
  std::size_t dist_ok = 0, dist_measured = 0;
  json by_distance = json::object();
  if (star.size() >= 3) {
    std::tie(dist_ok, dist_measured) = distancePart(star, cfg, start_goal_m, by_distance);
    ours << "rho(distance, delta*) per speed: " << by_distance.dump() << "; ";
  }
  numbers["spearman_distance_delta_star_by_speed"] = by_distance;
  const std::size_t parts = (measured > 0 && speed_ok == measured) +
                            (dist_measured > 0 && dist_ok * 2 > dist_measured) +
                            (default_measured > 0 && default_ok == default_measured);
  const std::size_t any = (speed_ok > 0) + (dist_ok > 0) + (default_ok > 0);
  std::string v = measured == 0 ? "not measured"
                  : parts == 3  ? "holds"
                  : any > 0     ? "holds partly"
                                : "does not hold";
  return {{"id", "e"},
          {"figure", "fig10, fig11"},
          {"claim",
           "delta* minimising g_t = c/v + t (eq. 7) grows with the start-goal distance "
           "and with the UAV speed; about 0.8 m is a good default"},
          {"paper",
           "smaller delta* for slow UAVs, larger for fast ones and for longer queries; g "
           "flat for delta in 0.5-1.5 m, 0.8 m a good constant"},
          {"test",
           "three parts: per world delta* never decreases with speed and ends above where "
           "it starts; at most speeds, Spearman's rho of the straight start-goal distance "
           "with delta* over the worlds is > 0; g_t at the delta nearest 0.8 m is within "
           "1% of g_t at delta* at every speed and world"},
          {"ours", ours.str()},
          {"verdict", v},
          {"numbers", numbers}};
}

// ---- (f) ----------------------------------------------------------------------------------------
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
    const double a = midpointMedian(noeps), b = midpointMedian(eps);
    held += a < b;
    numbers[w] = {{"median_find_ms_without_epsilon", a},
                  {"median_find_ms_with_epsilon", b},
                  {"ratio", b / a}};
    ours << w << ": " << num(a) << " ms without epsilon, " << num(b) << " ms with; ";
  }
  return {{"id", "f"},
          {"figure", "fig7 (its searches)"},
          {"claim",
           "RRT-Connect without epsilon finds a first path faster than with it in large "
           "uncluttered stopes"},
          {"paper",
           "omitting epsilon (branches to the sample, intermediate nodes every delta) "
           "needs fewer random samples, hence less time (Sec. III)"},
          {"test",
           "per world: the median time to the first path of RRT-Connect without epsilon "
           "is below that with epsilon = delta"},
          {"ours", ours.str()},
          {"verdict", verdictOf(held, measured)},
          {"numbers", numbers}};
}

}  // namespace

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

}  // namespace rope::paper

#include "paper_report.h"

#include "rope/sim/core/atomic_file.h"

#include <algorithm>
#include <filesystem>
#include <map>

namespace rope::paper {

namespace {

namespace ch = rope::charts;
namespace fs = std::filesystem;
using nlohmann::json;

// The panels of every world's figures, in the config's world order.
struct WorldPanels {
  std::vector<ch::Chart> f6, f7, f8, f9, f10;
  std::map<std::size_t, ch::Chart> f9_trade;  // world index -> its cost-time panel
};

WorldPanels worldPanels(const Runs& runs, const PaperConfig& cfg) {
  WorldPanels p;
  for (std::size_t wi = 0; wi < cfg.worlds.size(); ++wi) {
    const std::string& w = cfg.worlds[wi];
    p.f6.push_back(fig6Panel(runs, w, cfg.fig6_seeds));
    p.f7.push_back(fig7Panel(runs, w));
    p.f8.push_back(fig8Panel(runs, w, 2 * cfg.delta_seeds));
    const Fig9Data data = fig9Data(runs, w);
    if (data.delta.size() >= 2) {
      auto panels = fig9Panels(data, 2 * cfg.delta_seeds);
      p.f9_trade.emplace(wi, panels[2]);
      for (auto& panel : panels) p.f9.push_back(std::move(panel));
    }
    p.f10.push_back(fig10Panel(runs, cfg, w));
  }
  return p;
}

// A page of `columns` x `rows` panels under `title`, the run's stamp below.
ch::FigureOptions page(const std::string& title, int columns, int rows, const std::string& footer) {
  ch::FigureOptions f;
  f.columns = columns;
  f.width_px = std::max(1600, 800 * columns);
  f.height_px = 900 * rows;
  f.title = title;
  f.footer = footer;
  return f;
}

// The summary page paper.png: the first world with every figure (env2 when present), Fig. 11
// and the verdicts.
void writeSummary(const fs::path& d, const WorldPanels& p, const ch::Chart& f11,
                  const PaperConfig& cfg, const json& verdicts, const std::string& footer) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < cfg.worlds.size(); ++i) {
    if (cfg.worlds[i] == "env2") k = i;
  }
  std::vector<ch::Chart> summary{p.f6[k], p.f7[k], p.f8[k]};
  if (const auto it = p.f9_trade.find(k); it != p.f9_trade.end()) summary.push_back(it->second);
  summary.push_back(p.f10[k]);
  summary.push_back(f11);
  summary.push_back(verdictPanel(verdicts));
  writeFigure((d / "paper.png").string(), summary,
              page("RRT-Rope (Petit and Lussier Desbiens, SMC 2021) regenerated on " +
                       cfg.worlds[k] + ": Figs. 6-11 and the verdicts of claims (a)-(f)",
                   4, 2, footer));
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

void writeFigures(const std::string& dir, const Runs& runs, const PaperConfig& cfg,
                  const json& verdicts, const rope::sim::RunStamp& stamp) {
  const fs::path d(dir);
  const std::string footer = stampFooter(stamp);
  const int cols =
      static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(cfg.worlds.size(), 3)));
  const int rows = static_cast<int>((cfg.worlds.size() + cols - 1) / cols);
  const WorldPanels p = worldPanels(runs, cfg);
  writeFigure((d / "fig6.png").string(), p.f6,
              page("Fig. 6: path cost against processing time (moving average, +/- 1 s.d. shaded)",
                   cols, rows, footer));
  writeFigure((d / "fig7.png").string(), p.f7,
              page("Fig. 7: shorteners at several iteration counts (standard-error ellipses of the "
                   "mean, iterations written beside) and RRT-Rope",
                   cols, rows, footer));
  writeFigure((d / "fig8.png").string(), p.f8,
              page("Fig. 8: tree nodes n_rope and path waypoints m_rope against delta (moving "
                   "average, +/- 1 s.d.), with eqs. 4 and 6",
                   cols, rows, footer));
  if (p.f9.empty()) {
    throw rope::sim::OutputError((d / "fig9.png").string(),
                                 "Fig. 9 needs at least 2 exact RRT-Rope runs in one world");
  }
  writeFigure((d / "fig9.png").string(), p.f9,
              page("Fig. 9: delta trades processing time for path cost (default RRT-Rope)", 3,
                   static_cast<int>(p.f9.size() / 3), footer));
  writeFigure((d / "fig10.png").string(), p.f10,
              page("Fig. 10: standardised g_t = c/v + t (eq. 7) against delta, one curve per UAV "
                   "speed",
                   cols, rows, footer));
  const ch::Chart f11 = fig11Panel(runs, cfg);
  writeFigure((d / "fig11.png").string(), {f11},
              page("Fig. 11: delta* minimising g_t against UAV speed, per world", 1, 1, footer));
  writeSummary(d, p, f11, cfg, verdicts, footer);
}

}  // namespace rope::paper

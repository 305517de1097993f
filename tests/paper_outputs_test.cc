// rope_paper: the quick experiment on one world writes every chart (decoded whole
// by libpng), every verdict, runs.csv and an OMPL log that OMPL's ompl_benchmark_statistics.py
// reads (skipped with a message only where the script or python3 is absent); two shards merged
// give the records of one run (timings, and the costs that depend on a time budget, aside); bad
// shard and merge arguments exit 3 naming the flag or file.
#include "room_fixture.h"

#include "rope/sim/scenario/delta_model.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <png.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using rope::test::shell;
using rope::test::slurp;

std::vector<std::string> splitLine(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream in(line);
  std::string x;
  while (std::getline(in, x, ',')) f.push_back(x);
  if (!line.empty() && line.back() == ',') f.emplace_back();
  return f;
}

class PaperOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::current_path() / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "maps" / "room");
    ASSERT_TRUE(rope::test::writeRoomMap(dir_ / "maps" / "room" / "map.bt"));
    rope::test::writeRoomScenario(dir_);
  }
  // rope_paper on the room with `args`; its exit code, its output in dir_/<log>.
  int paper(const std::string& args, const std::string& log = "paper.txt") {
    const std::string bin = std::string(ROPE_BINARY_DIR) + "/bin/rope_paper";
    return shell(bin + " --worlds room --worlds-dir " + dir_.string() + " --map-dir " +
                 (dir_ / "maps").string() + " " + args + " >" + (dir_ / log).string() + " 2>&1");
  }
  fs::path dir_;
};

TEST_F(PaperOutputs, QuickRunWritesEveryChartAndVerdict) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(paper("--quick --seeds 2 --out " + out.string()), 0) << slurp(dir_ / "paper.txt");
  for (const char* f :
       {"fig6.png", "fig7.png", "fig8.png", "fig9.png", "fig10.png", "fig11.png", "paper.png"}) {
    const fs::path p = out / f;
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    ASSERT_NE(png_image_begin_read_from_file(&image, p.c_str()), 0) << p;
    image.format = PNG_FORMAT_RGB;
    std::vector<png_byte> rgb(PNG_IMAGE_SIZE(image));
    ASSERT_NE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr), 0) << p;
    EXPECT_GE(image.width, 800u) << p;
    EXPECT_GE(image.height, 700u) << p;
    // Not a blank page: a good share of the pixels are not white.
    std::size_t inked = 0;
    for (std::size_t i = 0; i + 2 < rgb.size(); i += 3)
      inked += rgb[i] < 200 || rgb[i + 1] < 200 || rgb[i + 2] < 200;
    EXPECT_GT(inked, rgb.size() / 3 / 200) << p;
  }
  // Six claims, each with a computed verdict, our numbers and the test applied.
  const auto v = nlohmann::json::parse(slurp(out / "verdicts.json"));
  ASSERT_EQ(v.at("claims").size(), 6u);
  const std::set<std::string> allowed{"holds", "holds partly", "does not hold"};
  std::string ids;
  for (const auto& c : v.at("claims")) {
    ids += c.at("id").get<std::string>();
    EXPECT_TRUE(allowed.count(c.at("verdict").get<std::string>())) << c.dump(2);
    EXPECT_FALSE(c.at("ours").get<std::string>().empty()) << c.dump(2);
    EXPECT_FALSE(c.at("test").get<std::string>().empty()) << c.dump(2);
    EXPECT_FALSE(c.at("numbers").empty()) << c.dump(2);
  }
  EXPECT_EQ(ids, "abcdef");
  EXPECT_NE(v.at("stamp").at("command").get<std::string>().find("rope_paper"), std::string::npos);
  // The delta model fitted on the delta runs: delta* per speed for the world's query, which
  // delta: auto reads back (rope/sim/scenario/delta_model.h), for each planner of the delta experiment.
  for (const char* planner : {"rrt-rope", "rrt-rope-escape"}) {
    const auto model = rope::sim::readDeltaModel((out / "delta_model.json").string(), planner);
    EXPECT_EQ(model.model.points.size(), v.at("config").at("speeds_mps").size()) << planner;
    EXPECT_EQ(model.planners, "rrt-rope, rrt-rope-escape");
  }
  const auto mj = nlohmann::json::parse(slurp(out / "delta_model.json"));
  EXPECT_NE(mj.at("fitted_from").at("stamp").at("command").get<std::string>().find("rope_paper"),
            std::string::npos);
  for (const auto& p : mj.at("points")) {
    EXPECT_EQ(p.at("world"), "room");
    const double d = p.at("delta_m").get<double>();
    const auto& deltas = v.at("config").at("deltas_m");
    EXPECT_NE(std::find(deltas.begin(), deltas.end(), d), deltas.end()) << d;
  }
  // runs.csv: the header and one line per run, every experiment present.
  const std::string csv = slurp(out / "runs.csv");
  EXPECT_EQ(csv.rfind("experiment,world,method,param,value,seed,status,cost_m,", 0), 0u);
  for (const char* e : {"\nfig6,room,", "\nfig7,room,", "\ndelta,room,"}) {
    EXPECT_NE(csv.find(e), std::string::npos) << e;
  }
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            1 + v.at("runs").get<std::size_t>());

  // The OMPL log, read by OMPL's own script into its database.
  const fs::path log = out / "ompl" / "room.log";
  ASSERT_TRUE(fs::exists(log));
  const std::string script = ROPE_OMPL_BENCHMARK_STATISTICS;
  const std::string python = ROPE_PYTHON3;
  if (script.empty() || !fs::exists(script) || python.empty()) {
    GTEST_SKIP() << "ompl_benchmark_statistics.py (Debian ompl-demos) or python3 not found: "
                    "install them with scripts/install-deps.sh";
  }
  const fs::path db = dir_ / "room.db";
  ASSERT_EQ(shell(script + " " + log.string() + " -d " + db.string() + " >" +
                  (dir_ / "parse.txt").string() + " 2>&1"),
            0)
      << slurp(dir_ / "parse.txt");
  std::ofstream(dir_ / "check.py")
      << "import sqlite3, sys\n"
         "c = sqlite3.connect(sys.argv[1])\n"
         "print('runs|%d' % c.execute('SELECT COUNT(*) FROM runs').fetchone()[0])\n"
         "print('planners|%d' % c.execute('SELECT COUNT(*) FROM plannerConfigs').fetchone()[0])\n";
  ASSERT_EQ(shell(python + " " + (dir_ / "check.py").string() + " " + db.string() + " >" +
                  (dir_ / "q.txt").string() + " 2>&1"),
            0)
      << slurp(dir_ / "q.txt");
  const std::string q = slurp(dir_ / "q.txt");
  EXPECT_NE(q.find("runs|" + std::to_string(v.at("runs").get<std::size_t>()) + "\n"),
            std::string::npos)
      << q;
  EXPECT_EQ(q.find("planners|0\n"), std::string::npos) << q;
}

TEST_F(PaperOutputs, TwoShardsMergedEqualOneRun) {
  const std::string common = "--quick --seeds 1 ";
  ASSERT_EQ(paper(common + "--out " + (dir_ / "one").string()), 0) << slurp(dir_ / "paper.txt");
  ASSERT_EQ(paper(common + "--shard 1/2 --out " + (dir_ / "s1").string(), "s1.txt"), 0)
      << slurp(dir_ / "s1.txt");
  ASSERT_EQ(paper(common + "--shard 2/2 --out " + (dir_ / "s2").string(), "s2.txt"), 0)
      << slurp(dir_ / "s2.txt");
  EXPECT_FALSE(fs::exists(dir_ / "s1" / "verdicts.json"));  // a shard writes its runs only
  ASSERT_EQ(paper("--merge " + (dir_ / "s2").string() + " " + (dir_ / "s1").string() + " --out " +
                      (dir_ / "merged").string(),
                  "m.txt"),
            0)
      << slurp(dir_ / "m.txt");
  for (const char* f : {"verdicts.json", "paper.png", "fig9.png", "ompl/room.log"}) {
    EXPECT_TRUE(fs::exists(dir_ / "merged" / f)) << f;
  }
  // The same records in the same order. Timings differ; so do the costs of runs stopped by a
  // time budget (Fig. 6's anytime planners and the rope on Informed RRT*'s path at a budget):
  // for those only the run's name is compared.
  std::istringstream a(slurp(dir_ / "one" / "runs.csv")), b(slurp(dir_ / "merged" / "runs.csv"));
  std::string la, lb, header;
  ASSERT_TRUE(std::getline(a, header));
  ASSERT_TRUE(std::getline(b, lb));
  ASSERT_EQ(header, lb);
  const auto cols = splitLine(header);
  const std::set<std::string> timing{"find_s", "shorten_s", "total_s"};
  std::size_t lines = 0, compared_whole = 0;
  while (std::getline(a, la)) {
    ASSERT_TRUE(std::getline(b, lb)) << "merged has fewer lines";
    const auto fa = splitLine(la), fb = splitLine(lb);
    ASSERT_EQ(fa.size(), cols.size());
    ASSERT_EQ(fb.size(), cols.size());
    const bool budgeted = fa[3] == "budget_s";
    for (std::size_t k = 0; k < cols.size(); ++k) {
      if (k >= 6 && (budgeted || timing.count(cols[k]))) continue;
      EXPECT_EQ(fa[k], fb[k]) << cols[k] << "\n" << la << "\n" << lb;
    }
    compared_whole += !budgeted;
    ++lines;
  }
  EXPECT_FALSE(std::getline(b, lb)) << "merged has more lines";
  EXPECT_GT(lines, 40u);
  EXPECT_GT(compared_whole, 40u);
}

TEST_F(PaperOutputs, BadShardsAndMergesExit3) {
  for (const char* bad : {"0/2", "3/2", "1/0", "x", "1/", "-1/2"}) {
    EXPECT_EQ(paper(std::string("--quick --shard ") + bad + " --out " + (dir_ / "o").string()), 3)
        << bad;
    EXPECT_NE(slurp(dir_ / "paper.txt").find("--shard"), std::string::npos) << bad;
  }
  // A directory that is no shard output, and a set of shards with one missing.
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(paper("--merge " + (dir_ / "empty").string() + " --out " + (dir_ / "o").string()), 3);
  EXPECT_NE(slurp(dir_ / "paper.txt").find("shard.json"), std::string::npos);
  ASSERT_EQ(paper("--quick --seeds 1 --shard 1/3 --out " + (dir_ / "s1").string(), "s1.txt"), 0)
      << slurp(dir_ / "s1.txt");
  EXPECT_EQ(paper("--merge " + (dir_ / "s1").string() + " --out " + (dir_ / "o").string()), 3);
  EXPECT_NE(slurp(dir_ / "paper.txt").find("3 shards"), std::string::npos)
      << slurp(dir_ / "paper.txt");
  EXPECT_FALSE(fs::exists(dir_ / "o" / "verdicts.json"));
  // A corrupted runs.csv names the file and the line.
  { std::ofstream(dir_ / "s1" / "runs.csv", std::ios::app) << "fig6,room,x,,1,2\n"; }
  ASSERT_EQ(paper("--quick --seeds 1 --shard 2/3 --out " + (dir_ / "s2").string(), "s2.txt"), 0);
  ASSERT_EQ(paper("--quick --seeds 1 --shard 3/3 --out " + (dir_ / "s3").string(), "s3.txt"), 0);
  EXPECT_EQ(paper("--merge " + (dir_ / "s1").string() + " " + (dir_ / "s2").string() + " " +
                  (dir_ / "s3").string() + " --out " + (dir_ / "o").string()),
            3);
  EXPECT_NE(slurp(dir_ / "paper.txt").find("runs.csv"), std::string::npos)
      << slurp(dir_ / "paper.txt");
  // An unknown world names its scenario file; the OMPL logs of an earlier run are gone.
  fs::create_directories(dir_ / "o" / "ompl");
  std::ofstream(dir_ / "o" / "ompl" / "room.log") << "an earlier run's log\n";
  EXPECT_EQ(shell(std::string(ROPE_BINARY_DIR) +
                  "/bin/rope_paper --quick --worlds nowhere "
                  "--worlds-dir " +
                  dir_.string() + " --map-dir " + (dir_ / "maps").string() + " --out " +
                  (dir_ / "o").string() + " >" + (dir_ / "w.txt").string() + " 2>&1"),
            3);
  EXPECT_NE(slurp(dir_ / "w.txt").find("nowhere"), std::string::npos) << slurp(dir_ / "w.txt");
  EXPECT_FALSE(fs::exists(dir_ / "o" / "ompl" / "room.log"));
}

// Settings from a YAML file and from flags: a bad value names the file (or the command line) and
// the field, and nothing is run.
TEST_F(PaperOutputs, BadSettingsNameTheFileAndTheField) {
  struct Case {
    std::string yaml, field;
  };
  for (const Case& c : std::vector<Case>{{"fig7_seeds: 0\n", "fig7_seeds"},
                                         {"fig6_budgets_s: [0, -1]\n", "fig6_budgets_s"},
                                         {"deltas_m: [0.5, 0.5]\n", "deltas_m"},
                                         {"speeds_mps: fast\n", "speeds_mps"},
                                         {"fig7_iterations: [10, 2.5]\n", "fig7_iterations"},
                                         {"worlds: []\n", "worlds"},
                                         {"seeds: 3\n", "seeds"},
                                         {"time_limit_s: [1]\n", "time_limit_s"},
                                         {"[1, 2\n", "YAML"}}) {
    std::ofstream(dir_ / "settings.yaml") << c.yaml;
    EXPECT_EQ(paper("--quick --config " + (dir_ / "settings.yaml").string() + " --out " +
                    (dir_ / "o").string()),
              3)
        << c.yaml;
    const std::string err = slurp(dir_ / "paper.txt");
    EXPECT_NE(err.find("settings.yaml"), std::string::npos) << c.yaml << err;
    EXPECT_NE(err.find(c.field), std::string::npos) << c.yaml << err;
    EXPECT_EQ(err.find("jobs"), std::string::npos) << "ran anyway: " << err;
  }
  for (const auto& [flag, field] : std::vector<std::pair<std::string, std::string>>{
           {"--deltas 0", "deltas_m"},
           {"--speeds 1,nan", "--speeds"},
           {"--fig7-iterations 0", "--fig7-iterations"},
           {"--time-limit 0", "--time-limit"}}) {
    EXPECT_EQ(paper("--quick " + flag + " --out " + (dir_ / "o").string()), 3) << flag;
    EXPECT_NE(slurp(dir_ / "paper.txt").find(field), std::string::npos)
        << flag << slurp(dir_ / "paper.txt");
  }
  // A file that sets a few fields keeps the mode's others.
  std::ofstream(dir_ / "settings.yaml") << "fig6_budgets_s: [0, 0.05]\nfig7_iterations: [20]\n"
                                           "deltas_m: [0.4, 0.8, 1.2]\nspeeds_mps: [1, 4]\n";
  ASSERT_EQ(paper("--quick --seeds 1 --config " + (dir_ / "settings.yaml").string() + " --out " +
                  (dir_ / "o").string()),
            0)
      << slurp(dir_ / "paper.txt");
  const auto v = nlohmann::json::parse(slurp(dir_ / "o" / "verdicts.json"));
  EXPECT_EQ(v.at("config").at("deltas_m").size(), 3u);
  EXPECT_EQ(v.at("config").at("fig7_iterations").size(), 1u);
  EXPECT_EQ(v.at("config").at("fig7_seeds").get<int>(), 1);
  EXPECT_EQ(v.at("config").at("time_limit_s").get<double>(), 10.0);
}

}  // namespace

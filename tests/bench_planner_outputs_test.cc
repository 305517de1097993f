// rope_bench_planner's added outputs on a small room. --ompl-log, read back by OMPL's own
// ompl_benchmark_statistics.py (Debian ompl-demos) into its SQLite database: every run of every
// planner is there, with the stamp (commit, host, CPU, date, command); skipped, with a message,
// only where the script or python3 is absent (scripts/install-deps.sh installs both). --fig9
// (with --delta-sweep): a valid PNG of the paper's Fig. 9, written whole or not at all.
#include "room_fixture.h"

#include <gtest/gtest.h>
#include <png.h>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using rope::test::shell;
using rope::test::slurp;

class BenchPlannerOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::current_path() / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "maps" / "room");
    fs::create_directories(dir_ / "out");
    ASSERT_TRUE(rope::test::writeRoomMap(dir_ / "maps" / "room" / "map.bt"));
    rope::test::writeRoomScenario(dir_);
  }
  fs::path dir_;
};

TEST_F(BenchPlannerOutputs, OmplBenchmarkStatisticsReadsEveryRun) {
  const std::string script = ROPE_OMPL_BENCHMARK_STATISTICS;
  const std::string python = ROPE_PYTHON3;
  if (script.empty() || !fs::exists(script) || python.empty()) {
    GTEST_SKIP() << "ompl_benchmark_statistics.py (Debian ompl-demos) or python3 not found: "
                    "install them with scripts/install-deps.sh";
  }
  const fs::path log = dir_ / "out" / "room.log";
  const fs::path csv = dir_ / "out" / "room.csv";
  const std::string bench = std::string(ROPE_BINARY_DIR) + "/bin/rope_bench_planner";
  const std::string args = " --worlds room --worlds-dir " + dir_.string() + " --map-dir " +
                           (dir_ / "maps").string() + " --best-known-dir " +
                           (dir_ / "best").string() +
                           " --seeds 3 --deltas 0.3,0.6 --rope-variants 2"
                           " --peers ompl-rrtconnect-simplifymax --csv " +
                           csv.string() + " --ompl-log " + log.string();
  ASSERT_EQ(shell(bench + args + " >" + (dir_ / "bench.txt").string() + " 2>&1"), 0)
      << slurp(dir_ / "bench.txt");
  ASSERT_TRUE(fs::exists(log));
  const std::string text = slurp(log);
  EXPECT_NE(text.find("--ompl-log " + log.string()), std::string::npos) << "command missing";

  const fs::path db = dir_ / "out" / "room.db";
  ASSERT_EQ(shell(script + " " + log.string() + " -d " + db.string() + " >" +
                  (dir_ / "parse.txt").string() + " 2>&1"),
            0)
      << slurp(dir_ / "parse.txt");
  // The database, read with Python's sqlite3: runs per planner, solved runs, progress rows,
  // and the stamp.
  std::ofstream(dir_ / "check.py")
      << "import sqlite3, sys\n"
         "c = sqlite3.connect(sys.argv[1])\n"
         "for name, n, solved, cost in c.execute('SELECT p.name, COUNT(*), SUM(r.solved), "
         "MIN(r.solution_length) FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id "
         "GROUP BY p.name ORDER BY p.name'):\n"
         "    print('planner|%s|%d|%d|%.3f' % (name, n, solved, cost))\n"
         "print('progress|%d' % c.execute('SELECT COUNT(*) FROM progress').fetchone()[0])\n"
         "for row in c.execute('SELECT name, version, hostname, cpuinfo, date, rope_commit, "
         "rope_command, runcount FROM experiments'):\n"
         "    print('experiment|' + '|'.join(str(v).strip() for v in row))\n";
  const fs::path q = dir_ / "query.txt";
  ASSERT_EQ(shell(python + " " + (dir_ / "check.py").string() + " " + db.string() + " >" +
                  q.string() + " 2>&1"),
            0)
      << slurp(q);
  const std::string out = slurp(q);
  // 3 seeds each, all solved in the open room (the straight line is 6 m; the door adds little).
  for (const char* p : {"planner|ompl-rrtconnect-simplifymax|3|3|", "planner|rrt-rope d=0.3|3|3|",
                        "planner|rrt-rope d=0.3 r=2|3|3|", "planner|rrt-rope d=0.6|3|3|"}) {
    EXPECT_NE(out.find(p), std::string::npos) << p << "\n" << out;
  }
  EXPECT_EQ(out.find("progress|0\n"), std::string::npos) << "no progress rows\n" << out;
  EXPECT_NE(out.find("experiment|rope_bench_planner_room|rope "), std::string::npos) << out;
  EXPECT_NE(out.find("logical CPUs)"), std::string::npos) << out;
  EXPECT_NE(out.find("rope_bench_planner --worlds room"), std::string::npos) << out;
  EXPECT_NE(out.find("|3\n"), std::string::npos) << "runcount\n" << out;

  // The CSV is the same as without --ompl-log: one line per run, same header.
  const std::string csv_text = slurp(csv);
  EXPECT_EQ(csv_text.rfind("world,method,planner,delta_m,seed,status,cost_m,", 0), 0u);
  EXPECT_EQ(std::count(csv_text.begin(), csv_text.end(), '\n'), 1 + 4 * 3);
}

// A log that cannot be written leaves nothing behind and exits 7, like the CSV.
TEST_F(BenchPlannerOutputs, UnwritableLogExits7) {
  const std::string bench = std::string(ROPE_BINARY_DIR) + "/bin/rope_bench_planner";
  const std::string args = " --worlds room --worlds-dir " + dir_.string() + " --map-dir " +
                           (dir_ / "maps").string() + " --best-known-dir " +
                           (dir_ / "best").string() + " --seeds 1 --deltas 0.6 --peers ''";
  EXPECT_EQ(shell(bench + args + " --ompl-log /dev/full >/dev/null 2>&1"), 7);
  EXPECT_EQ(shell(bench + args + " --ompl-log " + (dir_ / "no" / "such" / "x.log").string() +
                  " >/dev/null 2>&1"),
            7);
}

#ifdef ROPE_HAVE_CHARTS
TEST_F(BenchPlannerOutputs, Fig9FromADeltaSweep) {
  const std::string bench = std::string(ROPE_BINARY_DIR) + "/bin/rope_bench_planner";
  const std::string args = " --worlds room --worlds-dir " + dir_.string() + " --map-dir " +
                           (dir_ / "maps").string() + " --best-known-dir " +
                           (dir_ / "best").string() + " --seeds 3 --peers ''";
  const fs::path fig = dir_ / "out" / "fig9.png";
  const fs::path csv = dir_ / "out" / "runs.csv";
  ASSERT_EQ(shell(bench + args + " --delta-sweep 0.2:1.0:5 --fig9 " + fig.string() + " --csv " +
                  csv.string() + " >" + (dir_ / "bench.txt").string() + " 2>&1"),
            0)
      << slurp(dir_ / "bench.txt");
  // The sweep: 0.2, 0.4, 0.6, 0.8, 1 m, three seeds each.
  const std::string csv_text = slurp(csv);
  for (const char* d : {",rrt-rope d=0.2,", ",rrt-rope d=0.4,", ",rrt-rope d=0.6,",
                        ",rrt-rope d=0.8,", ",rrt-rope d=1,"}) {
    EXPECT_NE(csv_text.find(d), std::string::npos) << d;
  }
  EXPECT_EQ(std::count(csv_text.begin(), csv_text.end(), '\n'), 1 + 5 * 3);
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  ASSERT_NE(png_image_begin_read_from_file(&image, fig.c_str()), 0) << fig;
  image.format = PNG_FORMAT_RGB;
  std::vector<png_byte> rgb(PNG_IMAGE_SIZE(image));
  ASSERT_NE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr), 0);
  EXPECT_EQ(image.width, 2400u);
  EXPECT_EQ(image.height, 800u);
  EXPECT_NE(slurp(dir_ / "bench.txt").find("Fig. 9 of room: " + fig.string()), std::string::npos);

  // Bad sweeps: exit 3 naming the flag; a figure that cannot be written: exit 7, none left.
  for (const char* bad : {"0.2:1.0", "1.0:0.2:5", "0.2:1.0:1", "a:1:5", "0:1:5"}) {
    fs::remove(fig);
    EXPECT_EQ(shell(bench + args + " --delta-sweep " + bad + " --fig9 " + fig.string() + " 2>" +
                    (dir_ / "err.txt").string() + " >/dev/null"),
              3)
        << bad;
    EXPECT_NE(slurp(dir_ / "err.txt").find("--delta-sweep"), std::string::npos) << bad;
    EXPECT_FALSE(fs::exists(fig));
  }
  EXPECT_EQ(shell(bench + args + " --deltas 0.6 --fig9 /dev/full >/dev/null 2>&1"), 7);
  EXPECT_EQ(shell(bench + args + " --deltas 0.6 --fig9 " + (dir_ / "none" / "f.png").string() +
                  " >/dev/null 2>&1"),
            7);
}
#endif

}  // namespace

// scripts/plot_errors.py: the AUC in its legend is the one `twoview report` prints for the same
// result lines (failures count as misses), and it draws the picture.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/support/cli_test_util.h"

namespace twoview::testing {
namespace {

TEST(PlotErrors, LegendAucEqualsTheReports) {
  TempDir dir;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 25);
  {
    std::ofstream out(dir / "r.jsonl");
    for (int k = 0; k < 40; ++k) {
      const double e = u(rng);
      out << "{\"dataset\":\"d\",\"pair\":\"" << k << "\",\"method\":\"m\",\"status\":\""
          << (k % 9 ? "ok" : "failed") << "\",\"time_ms\":1,\"errors\":{\"pose_deg\":" << e
          << ",\"rotation_deg\":" << e / 2 << ",\"translation_deg\":" << e << "}}\n";
    }
  }
  const CommandResult report = RunTwoview("report " + dir / "r.jsonl" + " --format csv");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  std::istringstream lines(report.out);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  std::vector<std::string> f;
  std::stringstream ss(row);
  for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
  ASSERT_GE(f.size(), 7u);  // dataset, method, median R, median t, auc5, auc10, auc20

  const std::string scripts = std::string(TWOVIEW_SOURCE_DIR) + "/scripts";
  const std::string py =
      "/usr/bin/python3 -c \"import sys, json; sys.path.insert(0, '" + scripts +
      "'); import plot_errors as p; e = [p.error_of(json.loads(l), 'pose_deg') for l in open('" +
      dir / "r.jsonl" +
      "')]; print(' '.join('%.6f' % a for a in p.pose_auc(e, [5, 10, 20])))\" > " + dir / "auc.txt";
  ASSERT_EQ(std::system(py.c_str()), 0);
  std::istringstream auc(ReadAll(dir / "auc.txt"));
  for (int k = 0; k < 3; ++k) {
    double a = 0;
    auc >> a;
    EXPECT_NEAR(a, std::stod(f[4 + k]), 1e-3) << "AUC@" << (k == 0 ? 5 : k == 1 ? 10 : 20);
  }
  const std::string plot = "/usr/bin/python3 " + scripts + "/plot_errors.py " + dir / "r.jsonl" +
                           " --output " + dir / "c.png" + " > /dev/null";
  ASSERT_EQ(std::system(plot.c_str()), 0);
  EXPECT_GT(std::filesystem::file_size(dir / "c.png"), 1000u);
}

}  // namespace
}  // namespace twoview::testing

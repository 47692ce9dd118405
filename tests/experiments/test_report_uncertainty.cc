// Report columns from the pose uncertainty (sigR, sigt, in68, in95) and the ground truth's
// noise floor (floor), from result lines.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "experiments/reports/report_columns.h"
#include "experiments/reports/report_table.h"

namespace twoview {
namespace {

nlohmann::json Line(int pair, bool ok, double sigma_r, double sigma_t, double d2, double floor) {
  nlohmann::json j = {{"dataset", "d"},    {"pair", "p" + std::to_string(pair)},
                      {"method", "m"},     {"status", ok ? "ok" : "degenerate"},
                      {"time_ms", 1.0},    {"method_index", 0},
                      {"dataset_index", 0}};
  j["errors"] = {{"rotation_deg", 1.0},
                 {"translation_deg", 2.0},
                 {"pose_deg", 2.0},
                 {"noise_floor_deg", floor}};
  if (!ok) return j;
  j["errors"]["pose_mahalanobis_sq"] = d2;
  j["uncertainty"] = {{"sigma_rotation_deg", sigma_r}, {"sigma_translation_deg", sigma_t}};
  return j;
}

TEST(ReportUncertainty, MediansOfTheBoundsAndCoverageOfTheOkPairs) {
  // Squared distances 1..10 and 12, 20: below the 5-dof 68.27 % quantile (5.8876): 1..5 (5 of
  // 12); below the 95 % one (11.0705): 1..10 (10 of 12). The degenerate line is left out.
  std::vector<nlohmann::json> lines;
  const std::vector<double> d2 = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 20};
  for (size_t i = 0; i < d2.size(); ++i)
    lines.push_back(Line(static_cast<int>(i), true, 0.1 * (i + 1), 1.0 * (i + 1), d2[i], 0.5));
  lines.push_back(Line(99, false, 0, 0, 0, 4.0));
  const std::vector<GroupSummary> g = SummarizeResults(lines, {"method"});
  ASSERT_EQ(g.size(), 1u);
  EXPECT_NEAR(report::Value(g[0], "sigR"), 0.65, 1e-12);  // median of 0.1..1.2
  EXPECT_NEAR(report::Value(g[0], "sigt"), 6.5, 1e-12);
  EXPECT_NEAR(report::Value(g[0], "in68"), 100.0 * 5 / 12, 1e-9);
  EXPECT_NEAR(report::Value(g[0], "in95"), 100.0 * 10 / 12, 1e-9);
  // The floor is the ground truth's, over every line that has one (13: twelve 0.5, one 4).
  EXPECT_NEAR(report::Value(g[0], "floor"), 0.5, 1e-12);
  EXPECT_EQ(report::Text(report::Value(g[0], "in95"), "in95", "markdown"), "83.3");
}

TEST(ReportUncertainty, LinesWithoutUncertaintyGiveEmptyCells) {
  nlohmann::json j = Line(0, true, 0.1, 1.0, 1.0, 0.5);
  j.erase("uncertainty");
  j["errors"].erase("pose_mahalanobis_sq");
  j["errors"].erase("noise_floor_deg");
  const std::vector<GroupSummary> g = SummarizeResults({j}, {"method"});
  for (const char* id : {"sigR", "sigt", "in68", "in95", "floor"})
    EXPECT_EQ(report::Text(report::Value(g[0], id), id, "markdown"), "-") << id;
}

}  // namespace
}  // namespace twoview

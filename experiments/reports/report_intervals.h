// Intervals of report columns: a seeded bootstrap over each group's pairs (resample the pairs
// with replacement, recompute the statistic; statistics.h), the percentile interval of the
// resampled values. Pose columns (rot, trans, rotmean, transmean, auc5, auc10, auc20) resample
// the group's pose lines, failures included as +inf errors exactly as the point values count
// them; depth columns (means) resample the evaluated pairs. Every group draws the same
// resamples for the same number of pairs, so equal data give equal intervals whatever the
// other rows.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "experiments/reports/report_table.h"
#include "experiments/reports/statistics.h"

namespace twoview {

// True for a column that gets an interval: the pose statistics above and the depth means.
bool HasInterval(const std::string& column_id);

// Per group (same order), column id -> interval in the column's unit (AUC in %), for the
// listed columns that have one and the groups with per-pair values (not published rows).
// None when spec.ci_percent is 0.
std::vector<std::map<std::string, Interval>> GroupIntervals(const std::vector<GroupSummary>& groups,
                                                            const std::vector<std::string>& columns,
                                                            const BootstrapSpec& spec);

// The line under a Markdown or LaTeX table that says what the brackets are.
std::string IntervalNote(const BootstrapSpec& spec, const std::string& format);

}  // namespace twoview

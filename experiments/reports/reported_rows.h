// Published rows (`twoview report --reported`): a table of numbers copied from a paper, as a
// CSV file with report column ids as headers, shown beside measured rows and marked
// "reported". The paper's own tables are docs/paper/*.csv (`paper:NAME`).
//
// Format: '#' lines are comments; the first other line is the header; fields are separated by
// commas and may be quoted ("a, b"; "" for a quote). Columns: `dataset`, `method` and `source`
// (where the row comes from) are required; a column named by a report column id (absrel, rot,
// l1inv, terr, ... see report_columns.h) holds numbers, with "-" or an empty field for a
// number the paper does not give; any other column (type, input, mask, ...) is descriptive and
// may be used in --group-by.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "experiments/reports/report_table.h"

namespace twoview {

struct ReportedRow {
  std::map<std::string, std::string> fields;  // dataset, method, source, descriptive columns
  std::map<std::string, double> values;       // column id -> number (absent: not given)
};

struct ReportedTable {
  std::string path;
  std::vector<std::string> metric_columns;  // in the file's order
  std::vector<ReportedRow> rows;
};

// "paper:NAME" -> <docs/paper>/NAME.csv (TWOVIEW_PAPER_DIR, or the environment variable of that
// name when set); any other text is a file path.
std::string ReportedTablePath(const std::string& spec);
// Reads and checks a table; throws std::invalid_argument naming the file and line.
ReportedTable ReadReportedTable(const std::string& spec);

// One GroupSummary per row (reported = true) with the key of `group_by`: dataset, method or a
// descriptive column of the file, "-" when the file has no such column.
std::vector<GroupSummary> ReportedGroups(const ReportedTable& table,
                                         const std::vector<std::string>& group_by);

}  // namespace twoview

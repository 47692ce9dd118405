// The columns of report tables: their ids (--columns), headers, direction, the value of a
// group and its printed text. Shared by the table formatter and the published rows.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "experiments/reports/report_table.h"

namespace twoview::report {

struct Column {
  std::string id, md, latex, csv;
  bool higher_better;
  // False for columns that describe the data rather than rank the methods (pairs, the
  // ground truth's noise floor, uncertainty bounds and their coverage): never bold.
  bool ranked = true;
};
const std::vector<Column>& AllColumns();
bool IsColumn(const std::string& id);
// Throws std::invalid_argument naming the id and listing the known ones.
const Column& FindColumn(const std::string& id);
// Column id -> key of a depth line's `depth_metrics` (means over the group's pairs).
const std::map<std::string, std::string>& DepthKeys();

// The group's value of a column; NaN when it has none. Values given in GroupSummary::values
// (published rows, VO errors) come first; a published row has no other value.
double Value(const GroupSummary& g, const std::string& id);
// Printed text: "-" for NaN, "inf" ($\infty$ in LaTeX), digits per column.
std::string Text(double v, const std::string& id, const std::string& format);

}  // namespace twoview::report

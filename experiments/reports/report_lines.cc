// Result lines of studies: reading results files, selecting methods, group-by fields
// (declared in report_table.h).
#include <algorithm>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "experiments/io/result_line.h"
#include "experiments/reports/report_table.h"
#include "geometry/util/file_read.h"
#include "geometry/util/input_error.h"
#include "geometry/util/nearest_name.h"

namespace twoview {
namespace {

std::string ResultKey(const nlohmann::json& line) {
  return GroupField(line, "dataset") + "\x1f" + GroupField(line, "pair") + "\x1f" +
         GroupField(line, "method");
}

// Standard input, up to the size limit of any input file.
std::string ReadStdin() {
  std::string text;
  char buf[1 << 16];
  while (std::cin.read(buf, sizeof buf) || std::cin.gcount() > 0) {
    text.append(buf, static_cast<size_t>(std::cin.gcount()));
    if (text.size() > kMaxInputFileBytes)
      throw InputError("results from stdin", "more than the input size limit");
  }
  return text;
}

// Reads the lines of the files; with `require_lines`, a file without one is an error.
std::vector<nlohmann::json> ReadLines(const std::vector<std::string>& paths, int* duplicates,
                                      bool require_lines) {
  std::vector<nlohmann::json> lines;
  std::set<std::string> seen;
  int dup = 0;
  for (const std::string& path : paths) {
    std::istringstream in(path == "-" ? ReadStdin() : ReadFileBytes(path, "results file " + path));
    std::string text;
    int read = 0;
    for (int n = 1; std::getline(in, text); ++n) {
      if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
      nlohmann::json j =
          ParseResultLine(text, path + ":" + std::to_string(n));  // typed, ranges checked
      ++read;
      if (!seen.insert(ResultKey(j)).second) {
        ++dup;
        continue;
      }
      lines.push_back(std::move(j));
    }
    if (require_lines && read == 0)
      throw InputError(path == "-" ? "results from stdin" : "results file " + path,
                       "no result lines");
  }
  if (duplicates) *duplicates = dup;
  return lines;
}

}  // namespace

std::vector<nlohmann::json> ReadResultLines(const std::vector<std::string>& paths,
                                            int* duplicates) {
  return ReadLines(paths, duplicates, false);
}

std::vector<nlohmann::json> ReadReportLines(const std::vector<std::string>& paths,
                                            int* duplicates) {
  return ReadLines(paths, duplicates, true);
}

std::vector<nlohmann::json> SelectMethods(const std::vector<nlohmann::json>& lines,
                                          const std::vector<std::string>& methods) {
  std::map<std::string, int> position;
  for (size_t i = 0; i < methods.size(); ++i) position.emplace(methods[i], static_cast<int>(i));
  std::vector<nlohmann::json> out;
  std::set<std::string> found;
  for (const nlohmann::json& line : lines) {
    const auto it = position.find(GroupField(line, "method"));
    if (it == position.end()) continue;
    found.insert(it->first);
    out.push_back(line);
    out.back()["method_index"] = it->second;
  }
  std::vector<std::string> names;
  for (const nlohmann::json& line : lines) names.push_back(GroupField(line, "method"));
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  for (const std::string& m : methods)
    if (!found.count(m))
      throw InputError("--methods", "no result line of method '" + m + "'" + DidYouMean(m, names));
  return out;
}

std::string GroupField(const nlohmann::json& line, const std::string& field) {
  const nlohmann::json* v = nullptr;
  if (field.rfind("params.", 0) == 0) {
    const auto p = line.find("params");
    if (p != line.end() && p->is_object()) {
      const auto it = p->find(field.substr(7));
      if (it != p->end()) v = &*it;
    }
  } else {
    const auto it = line.find(field);
    if (it != line.end()) v = &*it;
  }
  if (!v && field == "gap") {
    const auto f0 = line.find("frame0"), f1 = line.find("frame1");
    if (f0 != line.end() && f1 != line.end() && f0->is_number_integer() && f1->is_number_integer())
      return std::to_string(f1->get<long long>() - f0->get<long long>());
  }
  if (!v || v->is_null()) return "-";
  return v->is_string() ? v->get<std::string>() : v->dump();
}

std::vector<std::string> KnownGroupFields(const std::vector<nlohmann::json>& lines) {
  std::vector<std::string> known = {"dataset", "method", "status"};
  std::set<std::string> top, params;
  bool gap = false;
  for (const nlohmann::json& line : lines) {
    for (auto it = line.begin(); it != line.end(); ++it)
      if (!it->is_object() && !it->is_array()) top.insert(it.key());
    const auto p = line.find("params");
    if (p != line.end() && p->is_object())
      for (auto it = p->begin(); it != p->end(); ++it) params.insert("params." + it.key());
    gap = gap || GroupField(line, "gap") != "-";
  }
  if (gap) known.push_back("gap");
  for (const std::string& f : top)
    if (std::find(known.begin(), known.end(), f) == known.end()) known.push_back(f);
  known.insert(known.end(), params.begin(), params.end());
  return known;
}

void CheckGroupBy(const std::vector<nlohmann::json>& lines,
                  const std::vector<std::string>& group_by,
                  const std::vector<std::string>& also_known, const std::string& option) {
  std::vector<std::string> known = KnownGroupFields(lines);
  for (const std::string& f : also_known)
    if (std::find(known.begin(), known.end(), f) == known.end()) known.push_back(f);
  for (const std::string& field : group_by) {
    if (std::find(known.begin(), known.end(), field) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    const std::optional<std::string> near = NearestName(field, known);
    throw InputError(option, "unknown field '" + field + "' (" +
                                 (near ? "did you mean '" + *near + "'?; " : "") +
                                 "known: " + list + ")");
  }
}

}  // namespace twoview

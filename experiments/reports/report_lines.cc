// Result lines of studies: reading results files, selecting methods, group-by fields
// (declared in report_table.h).
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "experiments/io/result_line.h"
#include "experiments/reports/report_table.h"
#include "geometry/util/file_read.h"
#include "geometry/util/input_error.h"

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

}  // namespace

std::vector<nlohmann::json> ReadResultLines(const std::vector<std::string>& paths,
                                            int* duplicates) {
  std::vector<nlohmann::json> lines;
  std::set<std::string> seen;
  int dup = 0;
  for (const std::string& path : paths) {
    std::istringstream in(path == "-" ? ReadStdin() : ReadFileBytes(path, "results file " + path));
    std::string text;
    for (int n = 1; std::getline(in, text); ++n) {
      if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
      nlohmann::json j =
          ParseResultLine(text, path + ":" + std::to_string(n));  // typed, ranges checked
      if (!seen.insert(ResultKey(j)).second) {
        ++dup;
        continue;
      }
      lines.push_back(std::move(j));
    }
  }
  if (duplicates) *duplicates = dup;
  return lines;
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
  for (const std::string& m : methods)
    if (!found.count(m))
      throw std::invalid_argument("--methods: no result line of method '" + m + "'");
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
  if (!v || v->is_null()) return "-";
  return v->is_string() ? v->get<std::string>() : v->dump();
}

}  // namespace twoview

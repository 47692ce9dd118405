// Result lines of studies: reading results files, selecting methods, group-by fields
// (declared in report_table.h).
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>

#include "experiments/reports/report_table.h"

namespace twoview {
namespace {

std::string ResultKey(const nlohmann::json& line) {
  return GroupField(line, "dataset") + "\x1f" + GroupField(line, "pair") + "\x1f" +
         GroupField(line, "method");
}

}  // namespace

std::vector<nlohmann::json> ReadResultLines(const std::vector<std::string>& paths, int* duplicates) {
  std::vector<nlohmann::json> lines;
  std::set<std::string> seen;
  int dup = 0;
  for (const std::string& path : paths) {
    std::ifstream file;
    if (path != "-") {
      file.open(path);
      if (!file) throw std::invalid_argument("cannot open results file " + path);
    }
    std::istream& in = path == "-" ? std::cin : file;
    std::string text;
    for (int n = 1; std::getline(in, text); ++n) {
      if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(text);
      } catch (const std::exception& e) {
        throw std::invalid_argument(path + ":" + std::to_string(n) + ": not a JSON result line (" + e.what() + ")");
      }
      if (!j.is_object() || !j.contains("method") || !j.contains("pair") || !j.contains("dataset"))
        throw std::invalid_argument(path + ":" + std::to_string(n) +
                                    ": a result line needs \"dataset\", \"pair\" and \"method\"");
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
    if (!found.count(m)) throw std::invalid_argument("--methods: no result line of method '" + m + "'");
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

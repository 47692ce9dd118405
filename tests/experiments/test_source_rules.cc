// Rules of the house that a reviewer would otherwise check by hand, read from the source tree:
// library messages name option keys, never the command line's flags; no code outside a
// plug-in's own file switches on its name (its facts live in its registry entry).
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "baselines/baseline.h"
#include "geometry/solvers/essential_solver.h"
#include "learned/depth/depth_estimator.h"
#include "learned/flow/flow_matcher.h"
#include "learned/masks/mask_component.h"
#include "learned/sparse/sparse_matcher.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Sources(const std::vector<std::string>& folders) {
  std::vector<fs::path> files;
  for (const std::string& f : folders)
    for (const auto& e :
         fs::recursive_directory_iterator(std::string(TWOVIEW_SOURCE_DIR) + "/" + f))
      if (e.path().extension() == ".cc" || e.path().extension() == ".h") files.push_back(e.path());
  return files;
}

std::vector<std::string> Lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The string literals of a line (comments after // dropped).
std::vector<std::string> Literals(const std::string& line) {
  static const std::regex literal(R"re("((?:[^"\\]|\\.)*)")re");
  const size_t comment = line.find("//");
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(line.begin(), line.end(), literal);
       it != std::sregex_iterator(); ++it) {
    if (comment != std::string::npos && static_cast<size_t>(it->position()) > comment) break;
    out.push_back((*it)[1]);
  }
  return out;
}

TEST(SourceRules, NoFlagNamesInLibraryStrings) {
  // A flag: --word[-word...] not followed by '_' or '.' (COLMAP's --database_path and
  // --SiftExtraction.use_gpu are the colmap program's own flags, which baselines/ passes on).
  static const std::regex flag(R"re(--[a-z][a-z0-9]*(-[a-z0-9]+)*(?![_.A-Za-z0-9]))re");
  int checked = 0;
  for (const fs::path& file : Sources({"geometry", "learned", "baselines"})) {
    const std::vector<std::string> lines = Lines(file);
    for (size_t n = 0; n < lines.size(); ++n) {
      for (const std::string& s : Literals(lines[n])) {
        ++checked;
        EXPECT_FALSE(std::regex_search(s, flag))
            << file.string() << ":" << n + 1 << ": \"" << s << "\"";
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(SourceRules, NoSwitchOnPluginNamesOutsideTheirEntries) {
  std::set<std::string> names;
  for (const std::string& n : FlowMatchers().Names()) names.insert(n);
  for (const std::string& n : SparseMatchers().Names()) names.insert(n);
  for (const std::string& n : MaskComponents().Names()) names.insert(n);
  for (const std::string& n : DepthEstimators().Names()) names.insert(n);
  for (const std::string& n : Baselines().Names()) names.insert(n);
  for (const std::string& n : EssentialSolvers().Names()) names.insert(n);
  ASSERT_GT(names.size(), 25u);
  // "none" is also the word of every option that turns a stage off (refine_pose: none, ...).
  names.erase("none");
  for (const fs::path& file : Sources({"geometry", "learned", "baselines", "experiments"})) {
    const std::string text = [&] {
      std::ostringstream s;
      s << std::ifstream(file).rdbuf();
      return s.str();
    }();
    for (const std::string& name : names) {
      const std::string q = "\"" + name + "\"";
      // A plug-in's own files (the entry's, or one named after it: plane_sweep_options.cc for
      // plane-sweep) may compare a spec with its name.
      std::string stem = name;
      for (char& c : stem)
        if (c == '-') c = '_';
      if (file.filename().string().rfind(stem, 0) == 0) continue;
      if (text.find("TWOVIEW_REGISTER") != std::string::npos && text.find(q) != std::string::npos)
        continue;
      for (const std::string& op : {"== ", "!= "}) {
        EXPECT_EQ(text.find(op + q), std::string::npos) << file.string() << ": " << op << q;
        EXPECT_EQ(text.find(q + " " + op.substr(0, 2)), std::string::npos)
            << file.string() << ": " << q << " " << op;
      }
    }
  }
}

}  // namespace
}  // namespace twoview

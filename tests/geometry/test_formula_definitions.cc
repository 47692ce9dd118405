// Formulas with one definition: a scan of the library sources (geometry/, learned/,
// baselines/, experiments/, python/src/) for a second copy of the Sampson denominator or of
// F = K1^-T E K0^-1. Tests may keep their own independent computations.
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace twoview {
namespace {

namespace fs = std::filesystem;

// Sampson's denominator: a squared term times a focal weight 1/f^2, as every copy so far
// wrote it (`a0 * a0 * m.inv_fx1_sq`, `a.x() * a.x() * m_.inv_fx1_sq`, `a0 * a0 * w1x_`).
const std::regex kSampsonDenominator(
    R"(([A-Za-z_][\w.]*(\(\))?) \* \1 \* [\w.>-]*(inv_f[xy][01]_sq|w[01][xy]_?)\b)");
// F from E: the inverse transposed intrinsics on the left.
const std::regex kFundamentalFromEssential(R"(inverse\(\)\.transpose\(\))");

// Source files (relative to the source tree) with a line matching `re`.
std::set<std::string> FilesMatching(const std::regex& re) {
  std::set<std::string> found;
  const fs::path root(TWOVIEW_SOURCE_DIR);
  for (const char* dir : {"geometry", "learned", "baselines", "experiments", "python/src"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".h" && ext != ".cc")) continue;
      std::ifstream in(entry.path());
      std::string line;
      while (std::getline(in, line)) {
        if (std::regex_search(line, re)) {
          found.insert(fs::relative(entry.path(), root).generic_string());
          break;
        }
      }
    }
  }
  return found;
}

TEST(FormulaDefinitions, PatternsCatchTheFormsTheCopiesHad) {
  for (const char* line :
       {"  const double den = a0 * a0 * m.inv_fx1_sq + a1 * a1 * m.inv_fy1_sq +",
        "      const double den = a0 * a0 * d_.m_.inv_fx1_sq + a1 * a1 *",
        "    const double den = a.x() * a.x() * m_.inv_fx1_sq + a.y() * a.y() *",
        "    const double den = a0 * a0 * w1x_ + a1 * a1 * w1y_ + b0 * b0 * w0x_",
        "  s.den = s.a0 * s.a0 * w.inv_fx1_sq + s.a1 * s.a1 * w.inv_fy1_sq +"}) {
    EXPECT_TRUE(std::regex_search(std::string(line), kSampsonDenominator)) << line;
  }
  EXPECT_FALSE(
      std::regex_search(std::string("return dx * dx / m.inv_fx1_sq;"), kSampsonDenominator));
  EXPECT_TRUE(
      std::regex_search(std::string("cam1.K().inverse().transpose() * E * cam0.K().inverse()"),
                        kFundamentalFromEssential));
}

TEST(FormulaDefinitions, SampsonDenominatorIsWrittenInOneFile) {
  EXPECT_EQ(FilesMatching(kSampsonDenominator),
            std::set<std::string>{"geometry/estimators/sampson_error.h"});
}

TEST(FormulaDefinitions, FundamentalFromEssentialIsWrittenInOneFile) {
  EXPECT_EQ(FilesMatching(kFundamentalFromEssential),
            std::set<std::string>{"geometry/solvers/essential_matrix.cc"});
}

}  // namespace
}  // namespace twoview

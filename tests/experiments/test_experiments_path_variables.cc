// ${NAME} in dataset entries of study configs.
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "experiments/datasets/path_variables.h"

namespace twoview::datasets {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ExpandVariables(text, "dataset 'x'");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PathVariables, ExpandsFromTheEnvironment) {
  setenv("TWOVIEW_TEST_ROOT", "/data/root", 1);
  EXPECT_EQ(ExpandVariables("${TWOVIEW_TEST_ROOT}/kitti/${TWOVIEW_TEST_ROOT}", "x"),
            "/data/root/kitti//data/root");
  EXPECT_EQ(ExpandVariables("no variables, $HOME stays", "x"), "no variables, $HOME stays");
  const nlohmann::json entry = {
      {"path", "${TWOVIEW_TEST_ROOT}/a"}, {"n", 3}, {"list", {"${TWOVIEW_TEST_ROOT}", 1}}};
  const nlohmann::json out = ExpandVariablesIn(entry, "x");
  EXPECT_EQ(out["path"], "/data/root/a");
  EXPECT_EQ(out["n"], 3);
  EXPECT_EQ(out["list"][0], "/data/root");
}

TEST(PathVariables, ErrorsNameTheEntryAndTheVariable) {
  unsetenv("TWOVIEW_TEST_UNSET");
  EXPECT_NE(
      ErrorOf("${TWOVIEW_TEST_UNSET}/a").find("dataset 'x': ${TWOVIEW_TEST_UNSET} is not set"),
      std::string::npos);
  EXPECT_NE(ErrorOf("${TWOVIEW_DATA_UNSET_X").find("unclosed"), std::string::npos);
  EXPECT_NE(ErrorOf("${1A}").find("bad variable name"), std::string::npos);
  EXPECT_NE(ErrorOf("${}").find("bad variable name"), std::string::npos);
  setenv("TWOVIEW_TEST_EMPTY", "", 1);
  EXPECT_NE(ErrorOf("${TWOVIEW_TEST_EMPTY}").find("is not set"), std::string::npos);
}

}  // namespace
}  // namespace twoview::datasets

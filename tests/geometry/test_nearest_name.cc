// "Did you mean": the nearest name is offered for typos and only for typos.
#include "geometry/util/nearest_name.h"

#include <gtest/gtest.h>

#include "geometry/util/registry.h"

namespace twoview {
namespace {

TEST(NearestName, EditDistanceCountsEachKindOfTypoOnce) {
  EXPECT_EQ(EditDistance("threshold", "threshold"), 0);
  EXPECT_EQ(EditDistance("treshold", "threshold"), 1);    // deletion
  EXPECT_EQ(EditDistance("thresholdd", "threshold"), 1);  // insertion
  EXPECT_EQ(EditDistance("thresholx", "threshold"), 1);   // substitution
  EXPECT_EQ(EditDistance("htreshold", "threshold"), 1);   // neighbours swapped
  EXPECT_EQ(EditDistance("POSE", "pose"), 0);             // case ignored
  EXPECT_EQ(EditDistance("", "abc"), 3);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
}

TEST(NearestName, OffersOnlyNamesNearEnoughToBeATypo) {
  const std::vector<std::string> commands = {"depth",  "eval-depth", "flow",  "pose",
                                             "report", "solve",      "study", "synth"};
  EXPECT_EQ(NearestName("pse", commands).value_or(""), "pose");
  EXPECT_EQ(NearestName("stduy", commands).value_or(""), "study");
  EXPECT_EQ(NearestName("eval-dpeth", commands).value_or(""), "eval-depth");
  EXPECT_FALSE(NearestName("foo", commands).has_value());
  EXPECT_FALSE(NearestName("x", commands).has_value());
  EXPECT_FALSE(NearestName("pose", commands).has_value());  // an exact name is no typo
  EXPECT_EQ(DidYouMean("treshold-px", {"seed", "threshold-px"}), " (did you mean 'threshold-px'?)");
  EXPECT_EQ(DidYouMean("bogus", {"dataset", "method", "gap"}), "");
}

struct Named {
  std::string name, help;
};

TEST(NearestName, RegistryErrorsSuggestTheNearestEntry) {
  Registry<Named> r("mask");
  r.Add({"sift", ""});
  r.Add({"grid", ""});
  try {
    r.Get("sfit", "--mask");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--mask: unknown mask 'sfit' (did you mean 'sift'?; known: grid, sift)");
  }
  try {
    r.Get("zzzz", "--mask");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--mask: unknown mask 'zzzz' (known: grid, sift)");
  }
}

}  // namespace
}  // namespace twoview

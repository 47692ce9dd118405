// UTF-8 validation of text that goes into JSON (nlohmann::json throws when dumping invalid
// UTF-8; a fuzzed study config found it).
#include <string>

#include <gtest/gtest.h>

#include "geometry/util/input_error.h"
#include "geometry/util/utf8.h"

namespace twoview {
namespace {

TEST(Utf8, AcceptsWellFormedText) {
  for (const std::string s :
       {"", "plain ascii", "caf\xc3\xa9", "\xe2\x82\xac 5", "\xf0\x9f\x98\x80", "\xf4\x8f\xbf\xbf"})
    EXPECT_TRUE(IsValidUtf8(s)) << s;
}

TEST(Utf8, RejectsMalformedSequencesAndNamesTheOffset) {
  for (const std::string s : {"\xff", "a\xc3", "\xc0\xaf", "\xe0\x80\xaf", "\xed\xa0\x80",
                              "\xf4\x90\x80\x80", "\x80", "\xe2\x82", "ok\xf0\x9f\x98"})
    EXPECT_FALSE(IsValidUtf8(s)) << s;
  try {
    CheckUtf8("name: caf\xe9", "c.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "c.yaml: not valid UTF-8 (at byte 9)");
  }
}

}  // namespace
}  // namespace twoview

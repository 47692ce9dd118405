// Options declared once: the table sets, checks and prints fields, and the estimator's table
// carries every option of the pose path.
#include <gtest/gtest.h>

#include "geometry/pose/estimate_relative_pose.h"
#include "geometry/util/options.h"
#include "geometry/util/registry.h"

namespace twoview {
namespace {

enum class Color { kRed, kBlue };
struct Inner {
  double scale = 1.5;
  static const OptionTable<Inner>& Table() {
    static const auto t = OptionTable<Inner>().Add("scale", &Inner::scale, "a scale", Positive());
    return t;
  }
};
struct Toy {
  int count = 3;
  bool flag = true;
  uint64_t seed = 0;
  std::string name = "x";
  Color color = Color::kBlue;
  Inner inner;
  static const OptionTable<Toy>& Table() {
    static const auto t = OptionTable<Toy>()
                              .Add("count", &Toy::count, "how many", AtLeast(1))
                              .Add("flag", &Toy::flag, "a flag")
                              .Add("seed", &Toy::seed, "a seed")
                              .Add("name", &Toy::name, "a name")
                              .AddChoice("color", &Toy::color,
                                         {{"red", Color::kRed}, {"blue", Color::kBlue}}, "a colour")
                              .Alias("colour")
                              .Include(&Toy::inner, Inner::Table())
                              .Require({"count"}, [](const Toy& o) {
                                return o.count < 100 || o.flag ? "" : "must be < 100 without flag";
                              });
    return t;
  }
};

TEST(OptionTable, DefaultsComeFromTheStruct) {
  const auto& infos = Toy::Table().Infos();
  ASSERT_EQ(infos.size(), 6u);
  EXPECT_EQ(infos[0].key, "count");
  EXPECT_EQ(infos[0].default_text, "3");
  EXPECT_EQ(infos[1].default_text, "true");
  EXPECT_EQ(infos[4].choices, (std::vector<std::string>{"red", "blue"}));
  EXPECT_EQ(infos[5].key, "scale");
  EXPECT_EQ(infos[5].default_text, "1.5");
  EXPECT_EQ(OptionFlag("threshold_px"), "--threshold-px");
}

TEST(OptionTable, SetsParsesAndChecks) {
  Toy t;
  const auto& table = Toy::Table();
  table.Set(&t, "count", "7");
  table.Set(&t, "flag", "off");
  table.Set(&t, "seed", "18446744073709551615");
  table.Set(&t, "colour", "red");  // alias
  table.Set(&t, "scale", "0.25");
  EXPECT_EQ(t.count, 7);
  EXPECT_FALSE(t.flag);
  EXPECT_EQ(t.seed, 18446744073709551615ull);
  EXPECT_EQ(t.color, Color::kRed);
  EXPECT_EQ(t.inner.scale, 0.25);
  EXPECT_EQ(table.Get(t, "color"), "red");
  EXPECT_THROW(table.Set(&t, "count", "0"), OptionValueError);    // check
  EXPECT_THROW(table.Set(&t, "count", "2.5"), OptionValueError);  // not an integer
  EXPECT_THROW(table.Set(&t, "seed", "-1"), OptionValueError);    // no wrap-around
  EXPECT_THROW(table.Set(&t, "scale", "nan"), OptionValueError);
  EXPECT_THROW(table.Set(&t, "color", "green"), OptionValueError);
  EXPECT_THROW(table.Set(&t, "flag", "maybe"), OptionValueError);
  EXPECT_EQ(t.count, 7);  // a failed Set leaves the field
  try {
    table.Set(&t, "color", "green");
  } catch (const OptionValueError& e) {
    EXPECT_STREQ(e.what(), "must be one of red, blue, got 'green'");
  }
}

TEST(OptionTable, ValidateNamesTheKeyAsTheCallerWritesIt) {
  Toy t;
  t.inner.scale = -1;
  try {
    Toy::Table().Validate(t, [](const std::string& k) { return "method 2: " + k; });
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "method 2: scale: must be positive, got -1");
  }
  t.inner.scale = 1;
  t.count = 200;
  t.flag = false;
  try {
    Toy::Table().Validate(t, OptionFlag);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--count: must be < 100 without flag");
  }
}

TEST(OptionTable, DoublesPrintShortestRoundTrip) {
  EXPECT_EQ(option_text::Format(0.9999), "0.9999");
  EXPECT_EQ(option_text::Format(1.0), "1");
  EXPECT_EQ(option_text::Format(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(option_text::ParseDouble(option_text::Format(1.0 / 3)), 1.0 / 3);
}

TEST(RelativePoseOptions, OneFlatTableForThePosePath) {
  const auto& table = RelativePoseOptions::Table();
  for (const char* key :
       {"threshold_px", "seed", "confidence", "max_iterations", "solver", "refine", "refine_loss",
        "loss_scale_px", "min_inliers", "planar_inlier_ratio"}) {
    EXPECT_TRUE(table.Has(key)) << key;
  }
  EXPECT_TRUE(table.Has("loss"));  // older key
  RelativePoseOptions o;
  table.Set(&o, "solver", "nister");
  EXPECT_EQ(o.solver, "nister");
  EXPECT_THROW(table.Set(&o, "solver", "magic"), OptionValueError);
  table.Set(&o, "refine_loss", "huber");
  EXPECT_EQ(o.refine.loss, RobustLoss::kHuber);
  o.ransac.confidence = 1.0;
  EXPECT_THROW(table.Validate(o), std::invalid_argument);
}

struct ToyEntry {
  std::string name, help;
};

TEST(Registry, SortedLookupAndKnownList) {
  Registry<ToyEntry> r("toy");
  r.Add({"zeta", "last"});
  r.Add({"alpha", "first"});
  EXPECT_EQ(r.Names(), (std::vector<std::string>{"alpha", "zeta"}));
  EXPECT_EQ(r.Get("zeta", "x").help, "last");
  EXPECT_EQ(r.Find("beta"), nullptr);
  EXPECT_THROW(r.Add({"alpha", "again"}), std::logic_error);
  try {
    r.Get("beta", "--toy");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--toy: unknown toy 'beta' (did you mean 'zeta'?; known: alpha, zeta)");
  }
}

}  // namespace
}  // namespace twoview

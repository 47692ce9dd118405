// The `pairs:` option of sequence readers (experiments/datasets/pair_selection.h): counts, ids
// and order on an 11-image Strecha-style set written here, a KITTI sequence with a missing
// frame, the shared TUM 1 Hz sequence when present, and the errors of bad specs.
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "experiments/datasets/dataset.h"
#include "experiments/datasets/pair_selection.h"

namespace twoview {
namespace {

namespace fs = std::filesystem;
using datasets::PairSelection;
using Pairs = std::vector<std::pair<int, int>>;
const std::string kShared = TWOVIEW_SHARED_DATA;

std::string TempDir(const std::string& name) {
  const std::string dir =
      fs::path(testing::TempDir() + "/twoview_pairs_" + name).lexically_normal().string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void Write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

Pairs Select(const std::string& spec, const std::vector<int>& frames) {
  return datasets::SelectPairs(datasets::ParsePairSelection(spec, "test"), frames, "test");
}

std::vector<int> Range(int n) {
  std::vector<int> v;
  for (int i = 0; i < n; ++i) v.push_back(i);
  return v;
}

// 11 cameras 0000..0010 on a line, 1 m apart, looking along +z (the layout of fountain-P11).
std::string StrechaSet() {
  const std::string dir = TempDir("strecha");
  for (int i = 0; i < 11; ++i) {
    std::ostringstream cam;
    cam << "2000 0 1000\n0 2000 700\n0 0 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
        << i << " 0 0\n2000 1400\n";
    char name[32];
    std::snprintf(name, sizeof(name), "%04d.jpg.camera", i);
    Write(dir + "/gt_dense_cameras/" + name, cam.str());
  }
  return dir;
}

std::vector<std::string> Ids(const std::vector<DatasetPair>& pairs) {
  std::vector<std::string> ids;
  for (const DatasetPair& p : pairs) ids.push_back(p.id);
  return ids;
}

TEST(PairSelection, CountsAndOrderOfElevenFrames) {
  const std::vector<int> f = Range(11);
  EXPECT_EQ(Select("adjacent", f).size(), 10u);
  EXPECT_EQ(Select("all", f).size(), 55u);
  EXPECT_EQ(Select("within:2", f).size(), 19u);  // 10 of gap 1 + 9 of gap 2
  EXPECT_EQ(Select("gap:3", f).size(), 8u);
  EXPECT_EQ(Select("within:10", f), Select("all", f));
  EXPECT_EQ(Select("gap:1", f), Select("adjacent", f));
  EXPECT_TRUE(Select("gap:11", f).empty());
  // By first frame, then second.
  const Pairs within2 = Select("within:2", f);
  EXPECT_EQ(Pairs(within2.begin(), within2.begin() + 5),
            (Pairs{{0, 1}, {0, 2}, {1, 2}, {1, 3}, {2, 3}}));
  EXPECT_EQ(Select("gap:3", f).front(), (std::pair<int, int>{0, 3}));
  EXPECT_EQ(Select("gap:3", f).back(), (std::pair<int, int>{7, 10}));
  EXPECT_EQ(Select("all", f)[10], (std::pair<int, int>{1, 2}));
}

TEST(PairSelection, GapsCountFramesWithoutGroundTruth) {
  // Frame 4 has no ground truth: adjacent steps over it, gap:K and within:K count it.
  const std::vector<int> f = {1, 2, 3, 5, 6};
  EXPECT_EQ(Select("adjacent", f), (Pairs{{0, 1}, {1, 2}, {2, 3}, {3, 4}}));
  EXPECT_EQ(Select("gap:1", f), (Pairs{{0, 1}, {1, 2}, {3, 4}}));
  EXPECT_EQ(Select("gap:2", f), (Pairs{{0, 2}, {2, 3}}));  // frames 1-3, 3-5
  EXPECT_EQ(Select("within:2", f), (Pairs{{0, 1}, {0, 2}, {1, 2}, {2, 3}, {3, 4}}));
  EXPECT_NE(ErrorOf([] {
              Select("adjacent", {1, 3, 2});
            }).find("must increase"),
            std::string::npos);
}

TEST(PairSelection, BadSpecsNameTheValue) {
  for (const std::string bad : {"gap:0", "within:x", "sometimes", "gap:", "gap:-1", "gap: 3",
                                "within:1.5", "", "ALL", "gap:9999999999"}) {
    const std::string e = ErrorOf([&] { datasets::ParsePairSelection(bad, "dataset 'd': pairs"); });
    EXPECT_NE(
        e.find("dataset 'd': pairs: expected adjacent, gap:K, within:K or all (K >= 1), got '" +
               bad + "'"),
        std::string::npos)
        << bad << ": " << e;
  }
  EXPECT_EQ(datasets::ToString(datasets::ParsePairSelection("within:12", "x")), "within:12");
  // Listed up front: `all` of 500 frames (124 750 pairs) is over the cap.
  EXPECT_NE(ErrorOf([] { Select("all", Range(500)); }).find("more than 100000 pairs"),
            std::string::npos);
  EXPECT_EQ(Select("within:3", Range(500)).size(), 499u + 498u + 497u);
}

TEST(PairSelection, StrechaSetIdsFramesAndErrors) {
  const std::string dir = StrechaSet();
  auto load = [&](const std::string& pairs) {
    nlohmann::json entry = {{"type", "strecha"}, {"name", "fake"}, {"path", dir}};
    if (!pairs.empty()) entry["pairs"] = pairs;
    return LoadDataset(entry, "");
  };
  EXPECT_EQ(load("").size(), 10u);  // adjacent
  EXPECT_EQ(load("all").size(), 55u);
  const auto within2 = load("within:2");
  ASSERT_EQ(within2.size(), 19u);
  const std::vector<std::string> ids = Ids(within2);
  EXPECT_EQ(std::vector<std::string>(ids.begin(), ids.begin() + 4),
            (std::vector<std::string>{"0000__0001", "0000__0002", "0001__0002", "0001__0003"}));
  EXPECT_EQ(within2[3].frame0, 1);
  EXPECT_EQ(within2[3].frame1, 3);
  EXPECT_NEAR(within2[3].gt_baseline, 2.0, 1e-12);  // cameras 1 m apart
  const auto gap3 = load("gap:3");
  ASSERT_EQ(gap3.size(), 8u);
  EXPECT_EQ(gap3.front().id, "0000__0003");
  EXPECT_EQ(gap3.back().id, "0007__0010");
  for (const DatasetPair& p : gap3) {
    EXPECT_EQ(p.frame1 - p.frame0, 3) << p.id;
    EXPECT_NEAR(p.gt_baseline, 3.0, 1e-12) << p.id;
    // Camera 1 is 3 m along +x of camera 0: X1 = X0 - (3, 0, 0), so t = (-1, 0, 0).
    EXPECT_NEAR(p.cam1_from_cam0->t.x(), -1.0, 1e-12) << p.id;
  }
  for (const std::string bad : {"gap:0", "within:x", "sometimes"}) {
    const std::string e = ErrorOf([&] { load(bad); });
    EXPECT_NE(e.find("dataset 'fake': option 'pairs': expected adjacent"), std::string::npos) << e;
    EXPECT_NE(e.find("'" + bad + "'"), std::string::npos) << e;
  }
  // Strecha never had `gap`: it is an unknown key there.
  EXPECT_NE(ErrorOf([&] {
              LoadDataset({{"type", "strecha"}, {"path", dir}, {"gap", 2}}, "");
            }).find("option 'gap' is unknown"),
            std::string::npos);
}

TEST(PairSelection, KittiFrameNumbersAndLegacyGap) {
  const std::string root = TempDir("kitti");
  const std::string seq = root + "/sequences/07";
  Write(seq + "/calib.txt", "P0: 700 0 600 0 0 700 180 0 0 0 1 0\n");
  // Poses with a leading frame index; frame 3 is missing. Camera moves 1 m along z a frame.
  std::ostringstream poses;
  for (int f : {0, 1, 2, 4, 5}) poses << f << " 1 0 0 0 0 1 0 0 0 0 1 " << f << "\n";
  Write(root + "/poses/07.txt", poses.str());
  auto load = [&](const nlohmann::json& extra) {
    nlohmann::json entry = {{"type", "kitti"}, {"name", "k"}, {"path", seq}};
    entry.update(extra);
    return LoadDataset(entry, "");
  };
  const auto adjacent = load(nlohmann::json::object());
  ASSERT_EQ(adjacent.size(), 4u);
  EXPECT_EQ(adjacent[2].id, "000002__000004");  // steps over the missing frame
  EXPECT_EQ(adjacent[2].frame1, 4);
  EXPECT_NEAR(adjacent[2].gt_baseline, 2.0, 1e-12);
  const auto gap2 = load({{"pairs", "gap:2"}});
  EXPECT_EQ(Ids(gap2), (std::vector<std::string>{"000000__000002", "000002__000004"}));
  EXPECT_EQ(Ids(load({{"gap", 2}})), Ids(gap2));  // the older option
  EXPECT_EQ(Ids(load({{"pairs", "within:2"}})),
            (std::vector<std::string>{"000000__000001", "000000__000002", "000001__000002",
                                      "000002__000004", "000004__000005"}));
  EXPECT_NE(ErrorOf([&] {
              load({{"gap", 2}, {"pairs", "all"}});
            }).find("not both"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              load({{"gap", 0}});
            }).find("option 'gap' must be at least 1"),
            std::string::npos);
}

TEST(PairSelection, TumOneHertzSequenceWiderPairs) {
  const std::string rel = "tum_fr3_long_office_household/seq_1hz";
  if (!fs::exists(kShared + "/" + rel + "/rgb.txt"))
    GTEST_SKIP() << "shared data " << kShared << "/" << rel << " is absent (set up ../shared/data)";
  auto load = [&](const nlohmann::json& extra) {
    nlohmann::json entry = {{"type", "tum"}, {"path", rel}};
    entry.update(extra);
    return LoadDataset(entry, kShared);
  };
  // Frames 1..10 have ground truth (frame 0 precedes it).
  const auto adjacent = load(nlohmann::json::object());
  ASSERT_EQ(adjacent.size(), 9u);
  EXPECT_EQ(Ids(load({{"pairs", "adjacent"}})), Ids(adjacent));
  EXPECT_EQ(Ids(load({{"pairs", "gap:1"}})), Ids(adjacent));
  EXPECT_EQ(load({{"pairs", "all"}}).size(), 45u);
  const auto within3 = load({{"pairs", "within:3"}});
  ASSERT_EQ(within3.size(), 9u + 8u + 7u);
  EXPECT_EQ(within3[0].id, "1341847981.726650__1341847982.730674");
  EXPECT_EQ(within3[2].frame0, 1);
  EXPECT_EQ(within3[2].frame1, 4);  // frames index rgb.txt in time order
  // The older `gap: K` is pairs: gap:K: same ids in the same order.
  const auto gap3 = load({{"pairs", "gap:3"}});
  ASSERT_EQ(gap3.size(), 7u);
  EXPECT_EQ(Ids(load({{"gap", 3}})), Ids(gap3));
  EXPECT_EQ(gap3[0].frame0, 1);
  EXPECT_EQ(gap3[0].frame1, 4);
  EXPECT_EQ(gap3[0].id, within3[2].id);
  // Wider gaps, wider baselines: 3 s apart is farther than 1 s apart on average.
  double b1 = 0, b3 = 0;
  for (const auto& p : adjacent) b1 += p.gt_baseline / adjacent.size();
  for (const auto& p : gap3) b3 += p.gt_baseline / gap3.size();
  EXPECT_GT(b3, 1.5 * b1);
  const std::string e = ErrorOf([&] { load({{"name", "tum1"}, {"pairs", "within:x"}}); });
  EXPECT_NE(e.find("dataset 'tum1': option 'pairs'"), std::string::npos) << e;
}

}  // namespace
}  // namespace twoview

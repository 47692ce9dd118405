// scripts/fetch_data.py against a local file:// mirror of the official URLs: unverified files
// are refused unless allowed, a recorded SHA-256 is checked, archives are unpacked into the
// layout the study configs read (a TUM sequence with seq_1hz and clip_30hz_rgbd), and the
// result loads as a dataset.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "experiments/datasets/dataset.h"
#include "tests/support/cli_test_util.h"

namespace twoview::testing {
namespace {

namespace fs = std::filesystem;

const std::string kTumUrl =
    "https://cvg.cit.tum.de/rgbd/dataset/freiburg3/"
    "rgbd_dataset_freiburg3_long_office_household.tgz";

CommandResult Shell(const std::string& command) {
  TempDir dir;
  const std::string out = dir / "out", err = dir / "err";
  const int status = std::system((command + " >" + out + " 2>" + err).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadAll(out), ReadAll(err)};
}

std::string Fetch(const std::string& args) {
  return "/usr/bin/python3 " + std::string(TWOVIEW_SOURCE_DIR) + "/scripts/fetch_data.py " + args;
}

int Lines(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += !line.empty() && line[0] != '#';
  return n;
}

TEST(FetchData, MirrorRoundTrip) {
  TempDir dir;
  const CommandResult mirror = Shell("/usr/bin/python3 " + std::string(TWOVIEW_SOURCE_DIR) +
                                     "/tests/support/make_fetch_mirror.py " + dir / "mirror");
  ASSERT_EQ(mirror.exit_code, 0) << mirror.err;
  std::string tum_sha = mirror.out.substr(0, 64);
  const std::string m = " --mirror file://" + dir / "mirror";

  // Unverified: refused, nothing written.
  CommandResult r = Shell(Fetch("tum-fr3-office --to " + dir / "data" + m));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("unverified"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "data/tum_fr3_long_office_household"));

  // A wrong recorded sum fails; the right one passes without --allow-unverified.
  r = Shell(Fetch("tum-fr3-office --to " + dir / "data" + m + " --sha256 " + kTumUrl + "=" +
                  std::string(64, '0')));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("mismatch"), std::string::npos) << r.err;
  r = Shell(
      Fetch("tum-fr3-office --to " + dir / "data" + m + " --sha256 " + kTumUrl + "=" + tum_sha));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string seq = dir / "data/tum_fr3_long_office_household";
  EXPECT_EQ(Lines(seq + "/seq_1hz/rgb.txt"), 11);
  EXPECT_EQ(Lines(seq + "/clip_30hz_rgbd/rgb.txt"), 16);
  EXPECT_EQ(Lines(seq + "/clip_30hz_rgbd/depth.txt"), 16);
  EXPECT_NE(ReadAll(dir / "data/SHA256SUMS").find(tum_sha + "  " + kTumUrl), std::string::npos);

  // The layout loads as the study configs name it (ground truth found in the folder above).
  const auto pairs = LoadDataset({{"type", "tum"}, {"name", "t"}, {"path", seq + "/seq_1hz"}}, "");
  EXPECT_EQ(pairs.size(), 10u);

  // Unverified files with --allow-unverified: fetched, with a warning and the sum recorded.
  r = Shell(Fetch("middlebury-flow --allow-unverified --to " + dir / "data" + m));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("WARNING"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "data/middlebury_flow/Venus/frame10.png"));
  EXPECT_TRUE(fs::exists(dir / "data/middlebury_flow/Venus/flow10.flo"));
  EXPECT_NE(ReadAll(dir / "data/SHA256SUMS").find("(unverified)"), std::string::npos);
  r = Shell(Fetch("scannet-pairs --allow-unverified --to " + dir / "data" + m));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadAll(dir / "data/scannet_superglue/scannet_test_pairs_with_gt.txt"),
            "a.jpg b.jpg 0 0\n");

  r = Shell(Fetch("scannet-sample --allow-unverified --to " + dir / "data" + m));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "data/scannet_superglue/images/s0_b.jpg"));

  // A missing file names its URL; an unknown set lists the known ones.
  r = Shell(Fetch("strecha-fountain --allow-unverified --to " + dir / "data" + m));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("fountain_dense_images.tar.gz"), std::string::npos) << r.err;
  r = Shell(Fetch("nope --to " + dir / "data"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("tum-fr3-office"), std::string::npos) << r.err;
}

// Without a network: the failed download says where each file goes by hand and how to check
// it; --layout-only lays out a sequence unpacked by hand; --verify checks a local copy.
TEST(FetchData, OfflineHintsLayoutAndVerify) {
  TempDir dir;
  const CommandResult mirror = Shell("/usr/bin/python3 " + std::string(TWOVIEW_SOURCE_DIR) +
                                     "/tests/support/make_fetch_mirror.py " + dir / "mirror");
  ASSERT_EQ(mirror.exit_code, 0) << mirror.err;
  const std::string data = dir / "data";
  CommandResult r = Shell(Fetch("tum-fr3-office --allow-unverified --to " + data +
                                " --mirror file://" + dir / "nowhere"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("place them by hand"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-> unpack the .tgz into " + data + "/tum_fr3_long_office_household"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--layout-only"), std::string::npos) << r.err;

  // The sequence unpacked by hand (here: from the mirror's archive), then laid out.
  const std::string seq = data + "/tum_fr3_long_office_household";
  fs::create_directories(seq);
  const std::string tgz = dir /
                          "mirror/cvg.cit.tum.de/rgbd/dataset/freiburg3/"
                          "rgbd_dataset_freiburg3_long_office_household.tgz";
  ASSERT_EQ(Shell("tar -xzf " + tgz + " -C " + seq + " --strip-components 1").exit_code, 0);
  r = Shell(Fetch("--verify " + data + " tum-fr3-office"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("tum-fr3-office         INCOMPLETE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("missing: tum_fr3_long_office_household/seq_1hz/rgb.txt"), std::string::npos)
      << r.out;
  r = Shell(Fetch("tum-fr3-office --to " + data + " --layout-only"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("tum-fr3-office         complete"), std::string::npos) << r.out;
  EXPECT_EQ(Lines(seq + "/seq_1hz/rgb.txt"), 11);

  // Every set: the present ones checked, the absent ones named; a deleted image is listed.
  r = Shell(Fetch("--verify " + data));
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("strecha-fountain       absent"), std::string::npos) << r.out;
  fs::remove(seq + "/groundtruth.txt");
  r = Shell(Fetch("--verify " + data));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("missing: tum_fr3_long_office_household/groundtruth.txt"), std::string::npos)
      << r.out;
  r = Shell(Fetch("--verify " + dir / "none"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no such folder"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace twoview::testing

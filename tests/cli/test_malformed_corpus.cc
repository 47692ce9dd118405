// The error contract over the malformed-input corpus (tests/support/malformed_corpus.h): for
// every case the command exits 2 (not a signal, a hang or exit 1 "internal error") with one
// line on stderr naming the input, creates no file and leaves every existing file as it was.
#include <string>

#include <gtest/gtest.h>

#include "tests/support/malformed_corpus.h"

namespace twoview {
namespace {

using namespace twoview::testing;

const std::vector<CorpusCase>& Corpus() {
  static const std::vector<CorpusCase> cases = MalformedCorpus();
  return cases;
}

// Valid companions the commands need besides the malformed file, and sentinels that the
// commands name as outputs (they must stay as they are).
void WriteCompanions(const ScratchDir& dir) {
  WritePoseJson(dir / "pose.json");
  WriteBytes(dir / "existing.json", "sentinel\n");
  WriteBytes(dir / "existing.flo", "sentinel\n");
  cv::Mat d(4, 4, CV_32F, cv::Scalar(2.0f));
  std::string pfm = "Pf\n4 4\n-1.0\n";
  pfm.append(reinterpret_cast<const char*>(d.data), 64);
  WriteBytes(dir / "ok.pfm", pfm);
  WriteBytes(dir / "ok.kitti",
             "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n1 0 0 2 0 1 0 0 0 0 1 0\n");
  WriteBytes(dir / "gt.tum", "1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n3 2 0 0 0 0 0 1\n");
  WriteBytes(dir / "far.tum", "100 0 0 0 0 0 0 1\n101 1 0 0 0 0 0 1\n102 2 0 0 0 0 0 1\n");
  WriteBytes(dir / "ok.yaml",
             "datasets: [{type: synthetic, count: 2, num_points: 40}]\nmethods: [{}]\n");
  WriteBytes(dir / "list.txt", "a.png b.png 1 2 x\n");  // a malformed list for the dataset readers
}

class MalformedCorpusTest : public ::testing::TestWithParam<size_t> {};

TEST_P(MalformedCorpusTest, ExitsTwoNamingTheInputAndWritesNothing) {
  const CorpusCase& c = Corpus()[GetParam()];
  ScratchDir dir;
  WriteCompanions(dir);
  if (!c.file.empty()) {
    if (c.bytes == "<dir>")
      std::filesystem::create_directory(dir / c.file);
    else
      WriteBytes(dir / c.file, c.bytes);
  }
  std::string args = c.args;
  for (size_t p; (p = args.find("BAD")) != std::string::npos;) args.replace(p, 3, c.file);
  const auto before = Snapshot(dir.path.string());
  const LimitedRun r = RunTwoviewIn(dir.path.string(), args, 60);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_EQ(r.StderrLines(), 1) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(c.token), std::string::npos) << args << "\n" << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_EQ(SnapshotDiff(before, Snapshot(dir.path.string())), "") << args;
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedCorpusTest, ::testing::Range<size_t>(0, Corpus().size()),
                         [](const ::testing::TestParamInfo<size_t>& info) {
                           return Corpus()[info.param].name;
                         });

}  // namespace
}  // namespace twoview

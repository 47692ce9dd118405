// DoG keypoint locations: known blobs, agreement with cv::SIFT, the output contract, errors,
// and the `dog` mask source.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "learned/masks/dog_kernels.h"
#include "learned/masks/dog_locations.h"
#include "learned/masks/keypoint_locations.h"
#include "learned/masks/match_mask.h"

namespace twoview {
namespace {

struct Blob {
  double x, y, sigma, amplitude;
};

// Gaussian blobs (bright and dark) of known sigma at sub-pixel centres on a flat 8-bit image.
cv::Mat BlobImage(const std::vector<Blob>& blobs, int w, int h) {
  cv::Mat img(h, w, CV_8U);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double v = 90;
      for (const Blob& b : blobs) {
        v += b.amplitude *
             std::exp(-((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (2 * b.sigma * b.sigma));
      }
      img.at<uchar>(y, x) = cv::saturate_cast<uchar>(v);
    }
  }
  return img;
}

double Nearest(const Vec2List& pts, const Eigen::Vector2d& q) {
  double best = 1e9;
  for (const auto& p : pts) best = std::min(best, (p - q).norm());
  return best;
}

// Share of `ref` within tol pixels of a point of `pts`, after moving `ref` by `shift`.
double Recall(const Vec2List& ref, const Vec2List& pts, double tol, double shift = 0) {
  int hit = 0;
  for (const auto& q : ref) hit += Nearest(pts, q + Eigen::Vector2d(shift, shift)) <= tol;
  return ref.empty() ? 0 : static_cast<double>(hit) / ref.size();
}

cv::Mat SampleFrame() {
  const cv::Mat img = cv::imread(std::string(TWOVIEW_SOURCE_DIR) + "/data/sample/tum_fr3/rgb0.png");
  EXPECT_FALSE(img.empty());
  return img;
}

// Blobs from 1.5 to 8 px (octaves -1 to 1), centres off the pixel grid so that only the
// sub-pixel refinement puts the locations within 0.3 px (cv::SIFT's are 0.29-0.38 px off
// here: its points sit 0.25 px right of and below the blobs).
const std::vector<Blob> kBlobs = {{40.3, 40.7, 1.5, 150},    {110.55, 42.2, 2.0, -40},
                                  {190.8, 45.45, 3.0, 150},  {290.25, 60.6, 4.0, -45},
                                  {70.65, 150.35, 5.0, 150}, {200.4, 160.9, 6.0, 150},
                                  {330.7, 170.15, 8.0, -50}, {40.5, 210.5, 2.5, 120}};

// The dispatched vector extremum test against the pixel-at-a-time one, on rows of few
// distinct values (ties with neighbours everywhere: >= and <= must match exactly), with
// both signs above the threshold, on every start and end column mod the lane count and on
// rows narrower than a few vectors.
TEST(DogKernels, VectorExtremumTestEqualsScalarOne) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> level(-3, 3);
  constexpr int kCols = 157;
  int passing = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<std::vector<float>> data(9, std::vector<float>(kCols));
    // Sparse peaks above a noise floor, so that some pixels pass all 26 comparisons.
    for (auto& row : data)
      for (float& v : row) v = 0.5f * level(rng);
    for (int c = 2; c < kCols - 2; c += 3 + trial % 5)
      data[4][c] = (c % 2 ? 4.f : -4.f) * (1 + trial % 3);
    const float* rows[9];
    for (int k = 0; k < 9; ++k) rows[k] = data[k].data();
    const int c0 = 1 + trial % 17, c1 = kCols - 1 - trial % 13;
    const float threshold = 0.25f * (trial % 4);
    std::vector<int> a(kCols), b(kCols);
    const int na = dog_internal::DogExtremaRow(rows, c0, c1, threshold, a.data());
    const int nb = dog_internal::DogExtremaRowScalar(rows, c0, c1, threshold, b.data());
    ASSERT_EQ(na, nb) << "trial " << trial << " on " << dog_internal::DogKernelTarget();
    EXPECT_TRUE(std::equal(a.begin(), a.begin() + na, b.begin())) << "trial " << trial;
    passing += nb;
    for (int w = 0; w <= 40; ++w) {  // narrow rows: below, at and just past a vector's width
      const int m = dog_internal::DogExtremaRow(rows, c0, c0 + w, threshold, a.data());
      ASSERT_EQ(m, dog_internal::DogExtremaRowScalar(rows, c0, c0 + w, threshold, b.data()))
          << "width " << w;
      EXPECT_TRUE(std::equal(a.begin(), a.begin() + m, b.begin())) << "width " << w;
    }
  }
  EXPECT_GT(passing, 2000);  // the test exercises passing pixels, not only rejections
}

TEST(DogLocations, FindsGaussianBlobsWithinAThirdOfAPixel) {
  const cv::Mat img = BlobImage(kBlobs, 400, 260);
  std::vector<float> resp;
  const Vec2List pts = DetectDogLocations(img, DogOptions(), &resp);
  for (const Blob& b : kBlobs) {
    EXPECT_LT(Nearest(pts, {b.x, b.y}), 0.3) << "blob sigma " << b.sigma;  // measured <= 0.05
  }
  EXPECT_LE(pts.size(), kBlobs.size() + 2);  // no clutter on a flat background
  // Scales from sigma (first_octave 0) miss the small blobs and keep the others.
  DogOptions coarse;
  coarse.first_octave = 0;
  const Vec2List big = DetectDogLocations(img, coarse);
  EXPECT_GT(Nearest(big, {40.3, 40.7}), 5.0);
  EXPECT_LT(Nearest(big, {190.8, 45.45}), 0.3);
  EXPECT_LT(Nearest(big, {330.7, 170.15}), 0.3);
}

// On the shipped TUM frame: 81 % of cv::SIFT's locations (strongest 2000; it finds 1039)
// are within 1 px of ours (measured 0.811; 0.26 without the sigma/2 octave, 0.014 for as
// many random points). The misses are extrema that cv::SIFT's bilinear doubling makes or
// breaks (its octaves are sampled 0.25 px off ours), at every scale.
TEST(DogLocations, RecallsMostOfCvSiftsLocationsOnARealFrame) {
  const cv::Mat img = SampleFrame();
  const Vec2List sift = DetectSiftLocations(img, 2000, 0);
  DogOptions o;
  o.max_keypoints = 2000;
  const Vec2List dog = DetectDogLocations(img, o);
  ASSERT_GT(sift.size(), 900u);
  EXPECT_GT(dog.size(), sift.size());
  EXPECT_GT(Recall(sift, dog, 1.0), 0.75);
  EXPECT_GT(Recall(dog, sift, 1.0), 0.55);  // ours near one of cv::SIFT's (measured 0.622)
  DogOptions coarse = o;
  coarse.first_octave = 0;
  EXPECT_LT(Recall(sift, DetectDogLocations(img, coarse), 1.0), 0.4);
}

// On the doubled image with OpenCV's kernel size the detector is cv::SIFT's (OpenCV 4.6, whose
// pyramid is float; later versions' fixed-point pyramid may need a looser bound): the same
// locations (0.25 px apart, cv::SIFT's doubling offset) and responses.
TEST(DogLocations, UpsampledReproducesCvSift) {
  const cv::Mat img = SampleFrame();
  std::vector<float> sift_resp, resp;
  const Vec2List sift = DetectSiftLocations(img, 0, 0, &sift_resp);
  DogOptions o;
  o.upsample = true;
  o.kernel_radius = 4;
  const Vec2List dog = DetectDogLocations(img, o, &resp);
  EXPECT_NEAR(double(dog.size()), double(sift.size()), 0.01 * sift.size());
  EXPECT_GT(Recall(sift, dog, 0.01, -0.25), 0.99);
  EXPECT_NEAR(resp.front(), sift_resp.front(), 1e-6);
}

TEST(DogLocations, StrongestFirstCapMinResponseAndUniqueLocations) {
  const cv::Mat img = SampleFrame();
  std::vector<float> resp;
  const Vec2List all = DetectDogLocations(img, DogOptions(), &resp);
  ASSERT_EQ(resp.size(), all.size());
  ASSERT_GT(all.size(), 1000u);
  EXPECT_TRUE(std::is_sorted(resp.rbegin(), resp.rend()));  // non-increasing
  std::set<std::pair<double, double>> unique;
  for (const auto& p : all) unique.insert({p.x(), p.y()});
  EXPECT_EQ(unique.size(), all.size());
  for (const auto& p : all) {  // inside the image, off its 3-pixel border
    EXPECT_TRUE(p.x() >= 2.5 && p.y() >= 2.5 && p.x() <= img.cols - 3.5 && p.y() <= img.rows - 3.5)
        << p.transpose();
  }

  DogOptions capped;
  capped.max_keypoints = 300;
  const Vec2List top = DetectDogLocations(img, capped);
  ASSERT_EQ(top.size(), 300u);
  EXPECT_TRUE(std::equal(top.begin(), top.end(), all.begin()));

  DogOptions strong;
  strong.min_response = resp[resp.size() / 2];
  std::vector<float> strong_resp;
  const Vec2List half = DetectDogLocations(img, strong, &strong_resp);
  EXPECT_NEAR(double(half.size()), all.size() / 2.0, 2.0);
  EXPECT_TRUE(std::equal(half.begin(), half.end(), all.begin()));
  for (float r : strong_resp) EXPECT_GE(r, strong.min_response);
}

TEST(DogLocations, SameResultForAnyThreadCountAndColourOrGray) {
  const cv::Mat img = SampleFrame();
  DogOptions serial, parallel;
  serial.threads = 1;
  parallel.threads = 3;
  const Vec2List a = DetectDogLocations(img, serial);
  EXPECT_EQ(DetectDogLocations(img, parallel), a);
  cv::Mat gray, bgra;
  cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  cv::cvtColor(img, bgra, cv::COLOR_BGR2BGRA);
  EXPECT_EQ(DetectDogLocations(gray, serial), a);
  EXPECT_EQ(DetectDogLocations(bgra, serial), a);
  // The planes kept from earlier calls (other sizes and options) do not leak into a result.
  DogOptions up = serial;
  up.upsample = true;
  DetectDogLocations(img, up);
  DetectDogLocations(img(cv::Rect(10, 20, 300, 200)), serial);
  EXPECT_EQ(DetectDogLocations(img, serial), a);
}

void ExpectThrowNaming(const cv::Mat& img, const DogOptions& o, const std::string& what) {
  try {
    DetectDogLocations(img, o);
    ADD_FAILURE() << "no exception for " << what;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(DogLocations, BadInputThrowsNamingIt) {
  const cv::Mat ok(64, 64, CV_8U, cv::Scalar(100));
  ExpectThrowNaming(cv::Mat(), DogOptions(), "image is empty");
  ExpectThrowNaming(cv::Mat(64, 64, CV_32F, cv::Scalar(1)), DogOptions(), "8-bit");
  ExpectThrowNaming(cv::Mat(64, 64, CV_8UC2, cv::Scalar(1, 2)), DogOptions(), "image");
  DogOptions o;
  o.octave_layers = 0;
  ExpectThrowNaming(ok, o, "octave_layers");
  o = DogOptions();
  o.first_octave = 1;
  ExpectThrowNaming(ok, o, "first_octave");
  o = DogOptions();
  o.sigma = 0;
  ExpectThrowNaming(ok, o, "sigma");
  o = DogOptions();
  o.max_keypoints = -1;
  ExpectThrowNaming(ok, o, "max_keypoints");
  o = DogOptions();
  o.threads = -2;
  ExpectThrowNaming(ok, o, "threads");
  // Tiny and flat images are valid and give no location.
  DogOptions coarse;
  coarse.first_octave = 0;
  for (const cv::Size size : {cv::Size(1, 1), cv::Size(2, 3), cv::Size(7, 5), cv::Size(12, 12)}) {
    const cv::Mat tiny(size, CV_8U, cv::Scalar(3));
    EXPECT_TRUE(DetectDogLocations(tiny, DogOptions()).empty()) << size;
    EXPECT_TRUE(DetectDogLocations(tiny, coarse).empty()) << size;
  }
  EXPECT_TRUE(DetectDogLocations(ok, DogOptions()).empty());
}

TEST(DogMask, SourceLikeSiftWithDogLocations) {
  const cv::Mat img = SampleFrame();
  FlowField f;
  f.flow = cv::Mat(img.rows, img.cols, CV_32FC2, cv::Scalar(1.0f, 0.0f));
  MaskContext ctx;
  ctx.image0 = &img;
  DogOptions o;
  o.max_keypoints = 200;
  o.min_response = 0.02;
  const Vec2List expected = DetectDogLocations(img, o);
  const MaskSpec spec = MaskSpec::Parse("dog:max=200,response=0.02+border:px=4");
  const MaskResult m = ApplyMask(spec, f, ctx);
  EXPECT_EQ(m.parameters, "dog:max=200,response=0.02+border:px=4");
  ASSERT_EQ(m.kept_after.front().first, "dog");
  EXPECT_EQ(m.kept_after.front().second, static_cast<int>(expected.size()));
  const PreparedMask prep = PrepareMask(spec, img);
  ASSERT_TRUE(prep.has_locations);
  EXPECT_EQ(prep.locations, expected);
  MaskContext pctx;
  pctx.prepared = &prep;
  EXPECT_EQ(ApplyMask(spec, f, pctx).locations, m.locations);
  EXPECT_EQ(ApplyMask(MaskSpec::Parse("dog"), f, ctx).parameters, "dog:max=2000,response=0");
  EXPECT_THROW(ApplyMask(MaskSpec::Parse("dog"), f, MaskContext()), std::invalid_argument);
  for (const char* bad : {"dog:foo=1", "dog:max=0", "dog:response=-1", "fb+dog", "dog+sift"}) {
    EXPECT_THROW(MaskSpec::Parse(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace twoview
